"""The pictures a person judges: big enough, the same axes for every picture of a session,
timing as well as height, legends that never cover what they name, the previous attempt faded,
and words of the picture's own directions."""

from __future__ import annotations

import io

import numpy as np

from adverbs.skills.ball_throw import render as throw
from adverbs.skills.core.protocols import Outcome
from adverbs.skills.fetch_slide import render as table
from adverbs.skills.fetch_slide.env import TABLE_X
from adverbs.skills.fetch_slide.table import LEFT, RIGHT, to_picture
from adverbs.skills.human.pictures import Pictures
from adverbs.skills.tasks.registry import get_task


def _drawn(fig):
    """Lay ``fig`` out as it is written (Agg, the PNG writer), so that extents are the PNG's."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    FigureCanvasAgg(fig).draw()
    return fig


def _limits(fig):
    return [(ax.get_xlim(), ax.get_ylim()) for ax in fig.axes]


def _legend_clear_of_every_axes(fig):
    _drawn(fig)
    assert fig.legends, "the figure has no legend"
    renderer = fig.canvas.get_renderer()
    for legend in fig.legends:
        box = legend.get_window_extent(renderer)
        for ax in fig.axes:
            assert not box.overlaps(ax.get_window_extent(renderer)), (
                f"the legend covers the axes titled {ax.get_title()!r}"
            )


def _pixels(path):
    import matplotlib.image as mpimg

    return mpimg.imread(path)[..., :3]


def _crop(image, fig, ax):
    """The part of ``image`` (the PNG of ``fig``) inside ``ax``."""
    box = ax.get_window_extent(fig.canvas.get_renderer())
    height = image.shape[0]
    return image[int(height - box.y1) : int(height - box.y0), int(box.x0) : int(box.x1)]


# Ball-Throw ------------------------------------------------------------------------------------

SESSION = [
    ([3.4, 2.46], None),
    ([1.69, -7.55], [3.4, 2.46]),
    ([1.0, 15.0], [1.69, -7.55]),
    ([4.0, -15.0], [1.0, 15.0]),
]


def test_every_throw_picture_of_a_session_has_the_same_axes():
    target = [1.26, -7.9]
    pictures = [
        throw.execution_figure(hit, target, f"execution {i}", previous)
        for i, (hit, previous) in enumerate(SESSION)
    ]
    first = _limits(_drawn(pictures[0]))
    for fig in pictures[1:]:
        assert _limits(_drawn(fig)) == first
    pairs = [_drawn(throw.pair_figure(a, b)) for (a, _), (b, _) in zip(SESSION, SESSION[1:])]
    for fig in pairs[1:]:
        assert _limits(fig) == _limits(pairs[0])
    # the side view of a pair is the side view of a teaching picture: one scale for both
    assert _limits(pairs[0])[0] == first[0]
    assert first[0] == (throw.SIDE_LIMITS[0], throw.SIDE_LIMITS[1])


def test_the_fixed_axes_hold_every_throw_of_the_task_space():
    (x0, x1), (y0, y1) = throw.SIDE_LIMITS
    for t in np.linspace(*throw.TIME_RANGE, 31):
        for y in np.linspace(*throw.HEIGHT_RANGE, 31):
            _, x, h = throw.flight(t, y)
            assert x0 < x.min() and x.max() < x1 and y0 < h.min() and h.max() < y1


def test_a_throw_that_is_only_early_looks_different_from_a_perfect_one(tmp_path):
    target = [2.5, -3.0]
    perfect = throw.render_execution(target, target, tmp_path / "perfect.png")
    early = throw.render_execution([1.8, -3.0], target, tmp_path / "early.png")
    fig = _drawn(throw.execution_figure(target, target))
    assert fig.dpi == throw.DPI
    side, bar, plane = fig.axes
    for ax in (side, bar, plane):
        changed = np.any(
            np.abs(_crop(_pixels(perfect), fig, ax) - _crop(_pixels(early), fig, ax)) > 0.1, axis=-1
        )
        assert changed.sum() > 50, (
            f"the early throw looks the same in {ax.get_title() or 'the time bar'}"
        )


def test_the_throw_legends_sit_outside_the_axes():
    _legend_clear_of_every_axes(
        throw.execution_figure([2.0, 3.0], [3.1, -5.0], "execution 1", [3.4, 2.46])
    )
    _legend_clear_of_every_axes(throw.pair_figure([2.0, 3.0], [1.3, 10.0]))


def test_the_previous_throw_is_drawn_faded_beside_this_one(tmp_path):
    faded = np.array([int(throw._FADED[i : i + 2], 16) for i in (1, 3, 5)]) / 255
    without = _pixels(throw.render_execution([2.0, 3.0], [3.1, -5.0], tmp_path / "a.png"))
    with_previous = _pixels(
        throw.render_execution([2.0, 3.0], [3.1, -5.0], tmp_path / "b.png", previous=[3.4, 2.46])
    )

    def grey(image):
        return int(np.all(np.abs(image - faded) < 0.03, axis=-1).sum())

    assert grey(with_previous) > grey(without) + 200
    assert "previous" in " ".join(
        t.get_text() for t in throw.execution_figure([2, 3], None, previous=[3, 2]).legends[0].texts
    )


def test_a_throw_pair_asks_the_question_and_fades_the_first_in_the_second_panel():
    fig = throw.pair_figure([2.0, 3.0], [1.3, 10.0])
    assert "SECOND" in fig.get_suptitle() and "FIRST" in fig.get_suptitle()
    side_first, _, side_second, _ = fig.axes
    assert len(side_second.lines) > len(side_first.lines)  # the first throw repeated, faded
    assert any(line.get_alpha() is not None and line.get_alpha() < 1 for line in side_second.lines)


def test_throw_words_carry_units_and_directions():
    assert throw.describe([2.0, 3.0]) == "hit the wall at height +3.00 m after 2.00 s"
    assert throw.describe_step([-0.348, 3.35]) == "aim 0.35 s earlier and 3.35 m higher"


# Fetch Slide -----------------------------------------------------------------------------------

GRIPPER = np.array([[1.0133, 0.7492, 0.42], [1.05, 0.75, 0.42], [1.16, 0.76, 0.42]])


def test_the_table_pictures_are_big_enough_to_judge(tmp_path):
    from PIL import Image

    one = table.table_picture(
        tmp_path / "one.png", (1.5, 0.7), (1.55, 0.65), GRIPPER, "execution 1", previous=(1.4, 0.9)
    )
    pair = table.pair_picture(tmp_path / "pair.png", (1.3, 0.7), (1.5, 0.9))
    for path in (one, pair):
        with Image.open(path) as image:
            assert max(image.size) >= 600, f"{path.name} is {image.size}"


def test_the_table_picture_names_what_it_shows_outside_the_table():
    fig = table.table_figure((1.5, 0.7), (1.55, 0.65), GRIPPER, "execution 1", (1.4, 0.9))
    _legend_clear_of_every_axes(fig)
    names = [t.get_text() for t in fig.legends[0].texts]
    for thing in ("puck", "last time", "target", "strike path"):
        assert any(thing in name for name in names), f"no legend entry for the {thing}"


def test_the_directions_are_written_at_the_edges_and_a_scale_in_cm():
    fig = table.table_figure((1.5, 0.7))
    (ax,) = fig.axes
    texts = {t.get_text(): t.get_position() for t in ax.texts}

    def at(word):
        return next(position for text, position in texts.items() if word in text)

    assert at("higher")[1] > TABLE_X[1] and at("lower")[1] < TABLE_X[0]
    assert at("left")[0] < LEFT and at("right")[0] > RIGHT
    assert "10 cm" in texts
    bars = [
        line
        for line in ax.lines
        if np.ptp(line.get_ydata()) == 0
        and abs(np.ptp(line.get_xdata()) - 0.10) < 1e-9
        and line.get_linewidth() >= 2
    ]
    assert bars, "no scale bar of 10 cm"


def test_the_robot_stands_at_the_bottom_of_the_picture():
    fig = table.table_figure((1.5, 0.7))
    (ax,) = fig.axes
    robot = next(t for t in ax.texts if t.get_text() == "robot")
    assert robot.get_position()[1] < TABLE_X[0]


def test_the_previous_puck_is_faded_and_a_pair_fades_the_first_in_the_second_panel():
    first, second = (1.3, 0.7), (1.5, 0.9)

    def pucks(ax):
        return {
            tuple(np.round(p.center, 6)): p.get_alpha()
            for p in ax.patches
            if hasattr(p, "center") and p.get_facecolor()[3] > 0
        }

    fig = table.table_figure(second, previous=first)
    seen = pucks(fig.axes[0])
    assert seen[tuple(np.round(to_picture(first), 6))] < 1
    fig = table.pair_figure(first, second)
    assert "SECOND" in fig.get_suptitle() and "FIRST" in fig.get_suptitle()
    left, right = (pucks(ax) for ax in fig.axes)
    assert left.get(tuple(np.round(to_picture(first), 6))) in (None, 1.0)
    assert right[tuple(np.round(to_picture(first), 6))] < 1
    assert right[tuple(np.round(to_picture(second), 6))] in (None, 1.0)


def test_the_words_beside_a_table_picture_speak_of_higher_lower_left_right():
    drawer = Pictures(get_task("fetch-slide"), ".", enabled=False)
    outcome = Outcome(np.array([1.5, 0.8]), np.array([1.5, 0.8]), {"off_table": False})
    words = drawer.describe(outcome)
    assert words == "the puck stopped 39 cm higher and 5 cm to the left of where it started"
    assert (
        drawer.describe_target(np.array([1.3, 0.6]))
        == "19 cm higher and 15 cm to the right of the puck's start"
    )
    assert drawer.describe_step(np.array([-0.1, 0.02])) == "aim 10 cm lower and 2 cm to the left"
    fallen = Outcome(np.array([1.9, 0.2]), np.array([1.9, 0.2]), {"off_table": True})
    assert drawer.describe(fallen).endswith("(pushed off the table)")


# the session's drawer -------------------------------------------------------------------------


def test_the_drawer_gives_the_previous_execution_to_a_renderer_that_draws_it(tmp_path):
    import dataclasses

    calls = []

    class WithPrevious:
        def execution(self, outcome, target, path, title=None, previous=None):
            calls.append(previous)
            path.write_bytes(b"png")

    class WithoutPrevious:
        def execution(self, outcome, target, path, title=None):
            calls.append("no previous keyword")
            path.write_bytes(b"png")

    first = Outcome(np.array([2.0, 3.0]), np.array([2.0, 3.0]))
    second = Outcome(np.array([2.5, 1.0]), np.array([2.5, 1.0]))
    drawer = Pictures(dataclasses.replace(get_task("ball-throw"), renderer=WithPrevious), tmp_path)
    drawer.execution(first, None, "step-00")
    drawer.execution(second, None, "step-01", previous=first)
    drawer = Pictures(
        dataclasses.replace(get_task("ball-throw"), renderer=WithoutPrevious), tmp_path
    )
    drawer.execution(second, None, "step-02", previous=first)
    assert calls[0] is None and calls[1] is first and calls[2] == "no previous keyword"
    assert (tmp_path / "step-02.png").read_bytes() == b"png"


def test_a_teaching_session_draws_each_step_beside_the_one_before(tmp_path):
    from adverbs import load_grammar
    from adverbs.console.lines import LineReader
    from adverbs.skills.human.fit import simulated_grounding
    from adverbs.skills.human.teach import teach

    task = get_task("ball-throw")
    grammar = load_grammar(task.grammar)
    lines = iter(["much faster and lower", "a little faster"])
    reader = LineReader(stdin=io.StringIO("\n".join(lines) + "\n"))
    out = io.StringIO()
    status, transcript = teach(
        task,
        grammar,
        simulated_grounding(task, grammar),
        tmp_path,
        np.array([1.26, -7.9]),
        np.array([3.4, 2.46]),
        reader,
        stdout=out,
        stderr=io.StringIO(),
        update="asg",
    )
    pictures = [step["picture"] for step in transcript.steps]
    assert pictures[:2] == ["step-00.png", "step-01.png"]
    assert "(aim 1.72 s earlier and 10.02 m lower)" in out.getvalue()
    first, second = (_pixels(tmp_path / name) for name in pictures[:2])
    assert first.shape == second.shape
    faded = np.array([int(throw._FADED[i : i + 2], 16) for i in (1, 3, 5)]) / 255
    grey = [int(np.all(np.abs(image - faded) < 0.03, axis=-1).sum()) for image in (first, second)]
    assert grey[1] > grey[0] + 200  # execution 1 shows execution 0 faded; execution 0 nothing
