"""Pictures of the table: the robot at the bottom, "higher" away from it, "left" its left."""

from __future__ import annotations

import numpy as np

from adverbs.skills.fetch_slide import render


def _puck_centre(path):
    """Where the puck is drawn in the PNG at ``path``, inside the table's panel (the legend
    below it shows a puck too)."""
    import matplotlib.image as mpimg
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    image = mpimg.imread(path)[..., :3]
    fig = render.table_figure((1.4, 0.75))
    FigureCanvasAgg(fig).draw()
    box = fig.axes[0].get_window_extent()
    assert image.shape[:2] == (round(fig.bbox.height), round(fig.bbox.width))
    top = int(image.shape[0] - box.y1)
    panel = image[top : int(image.shape[0] - box.y0), int(box.x0) : int(box.x1)]
    colour = np.array([int(render.PUCK_COLOUR[i : i + 2], 16) for i in (1, 3, 5)]) / 255.0
    rows, cols = np.nonzero(np.all(np.abs(panel - colour) < 0.02, axis=-1))
    assert rows.size > 10, "the puck is not in the picture"
    return rows.mean() + top, cols.mean() + int(box.x0)


def test_picture_axes_map_world_displacements_to_up_and_right():
    np.testing.assert_array_equal(render.picture_axes([0.1, 0.0]), [0.1, 0.0])
    np.testing.assert_array_equal(render.picture_axes([0.0, 0.1]), [0.0, -0.1])
    point = np.array([1.4, 0.9])
    np.testing.assert_allclose(render.to_world(render.to_picture(point)), point)


def test_farther_from_the_robot_is_higher_and_the_robots_left_is_left(tmp_path):
    centre = _puck_centre(render.table_picture(tmp_path / "a.png", (1.4, 0.75)))
    far = _puck_centre(render.table_picture(tmp_path / "b.png", (1.7, 0.75)))
    left = _puck_centre(render.table_picture(tmp_path / "c.png", (1.4, 1.0)))
    assert far[0] < centre[0] - 10 and abs(far[1] - centre[1]) < 2  # up the picture
    assert left[1] < centre[1] - 10 and abs(left[0] - centre[0]) < 2  # to the left


def test_the_labellers_view_and_the_search_figure_are_pngs(tmp_path):
    pair = render.pair_picture(tmp_path / "pair.png", (1.3, 0.7), (1.5, 0.9))
    search = render.search_picture(
        tmp_path / "search.png",
        [(1.3, 0.7), (1.5, 0.9)],
        (1.55, 0.95),
        ["much higher and to the left", None],
    )
    for path in (pair, search):
        assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert not list(tmp_path.glob(".*tmp*"))
