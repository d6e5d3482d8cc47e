"""Pictures of Fetch Place, drawn from positions: from above "further" is up the picture and
the robot's left is on the left; from the side "higher" is up and "further" to the right."""

from __future__ import annotations

import numpy as np
import pytest

from adverbs.skills.fetch_place import render
from adverbs.skills.fetch_place.views import BLOCK_COLOUR, place_axes

CENTRE = (1.30, 0.75, 0.60)


def _block_in_each_view(path, figure):
    """Where the block is drawn in the PNG at ``path``: (row, column) in the view from above
    and in the view from the side (the legend below shows a block too)."""
    import matplotlib.image as mpimg
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    image = mpimg.imread(path)[..., :3]
    FigureCanvasAgg(figure).draw()
    assert image.shape[:2] == (round(figure.bbox.height), round(figure.bbox.width))
    colour = np.array([int(BLOCK_COLOUR[i : i + 2], 16) for i in (1, 3, 5)]) / 255.0
    found = []
    for ax in figure.axes[:2]:
        box = ax.get_window_extent()
        top = int(image.shape[0] - box.y1)
        panel = image[top : int(image.shape[0] - box.y0), int(box.x0) : int(box.x1)]
        rows, cols = np.nonzero(np.all(np.abs(panel - colour) < 0.02, axis=-1))
        assert rows.size > 10, "the block is not in the view"
        found.append(np.array([rows.mean() + top, cols.mean() + int(box.x0)]))
    return found


def _drawn(tmp_path, name, block):
    path = render.execution_picture(tmp_path / f"{name}.png", block)
    return _block_in_each_view(path, render.execution_figure(block))


def test_each_direction_moves_the_block_where_its_word_says(tmp_path):
    (above, side) = _drawn(tmp_path, "centre", CENTRE)
    (above_high, side_high) = _drawn(tmp_path, "high", np.add(CENTRE, (0, 0, 0.15)))
    (above_left, side_left) = _drawn(tmp_path, "left", np.add(CENTRE, (0, 0.15, 0)))
    (above_far, side_far) = _drawn(tmp_path, "far", np.add(CENTRE, (0.15, 0, 0)))
    # higher: up the side view, not moved from above
    assert side_high[0] < side[0] - 10 and abs(side_high[1] - side[1]) < 2
    assert np.allclose(above_high, above, atol=2)
    # to the robot's left (world +y): to the left from above, not moved from the side
    assert above_left[1] < above[1] - 10 and abs(above_left[0] - above[0]) < 2
    assert np.allclose(side_left, side, atol=2)
    # further from the robot (world +x): up the view from above, right in the side view
    assert above_far[0] < above[0] - 10 and abs(above_far[1] - above[1]) < 2
    assert side_far[1] > side[1] + 10 and abs(side_far[0] - side[0]) < 2


def test_the_words_beside_a_picture_name_the_same_directions():
    assert place_axes([0.1, -0.2, 0.3]).tolist() == [0.3, 0.2, 0.1]
    assert render.describe_step([0.1, 0.0, -0.02]) == "place it 2 cm lower and 10 cm further"
    assert render.describe_step([-0.05, 0.03, 0.0]) == "place it 3 cm to the left and 5 cm closer"
    assert render.describe(render.START + (0.0, -0.04, 0.3)).startswith(
        "the block is 30 cm higher and 4 cm to the right"
    )
    assert render.describe_step([0.0, 0.0, 0.001]) == "place it where it was"


@pytest.mark.parametrize("kind", ["execution", "pair", "search"])
def test_every_picture_is_a_whole_png(tmp_path, kind):
    first, second = (1.25, 0.65, 0.45), (1.45, 0.85, 0.80)
    if kind == "execution":
        path = render.execution_picture(
            tmp_path / "x.png",
            second,
            target=(1.4, 0.8, 0.8),
            gripper_path=np.linspace(first, second, 51),
            title="execution 1",
            previous=first,
        )
    elif kind == "pair":
        path = render.pair_picture(tmp_path / "x.png", first, second)
    else:
        path = render.search_picture(
            tmp_path / "x.png", [first, second], (1.46, 0.86, 0.81), ["much higher", None]
        )
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert not list(tmp_path.glob(".*tmp*"))
