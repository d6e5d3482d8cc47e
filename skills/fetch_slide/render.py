"""Pictures of the Fetch Slide table seen from above, as a person is shown them.

The robot stands at the bottom of every picture, looking up the table, so "higher" is away
from the robot and "left" is the robot's left (:mod:`adverbs.skills.fetch_slide.table` holds
that mapping and the drawing of the table). Every picture has the same view of the whole table,
a 10 cm grid, a scale bar, the words higher / lower / left / right at its edges and a legend
below it; the words beside a picture (:func:`describe`) speak of the same directions.

:func:`table_picture` is one execution (``adverbs teach``): the puck where it stopped, where it
stopped last time (faded), the target and the strike's path. :func:`pair_picture` is the
labeller's view (``adverbs label``): the FIRST and the SECOND execution side by side, titled
with the question, the first puck faded in the second panel. :func:`search_picture` is one
search (the paper's Fig. 2b) and :func:`accuracy_map` the skill's accuracy.

Every function writes its PNG file atomically (through
:func:`adverbs.skills.runtime.plotting.save_png`).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike

from adverbs.skills.fetch_slide.env import PUCK_START
from adverbs.skills.fetch_slide.table import (
    FADED_ALPHA,
    PUCK_COLOUR,
    VIEW,
    add_legend,
    draw_arrow,
    draw_puck,
    draw_strike,
    draw_table,
    draw_target,
    in_words,
    picture_axes,
    to_picture,
    to_world,
)
from adverbs.skills.runtime.plotting import label_steps, new_figure, save_png

__all__ = [
    "table_picture",
    "pair_picture",
    "search_picture",
    "accuracy_map",
    "describe",
    "describe_target",
    "describe_step",
    "table_figure",
    "pair_figure",
    "picture_axes",
    "to_picture",
    "to_world",
    "PUCK_COLOUR",
]

DPI = 100
QUESTION = "How does the SECOND differ from the FIRST? (higher/lower, left/right)"
"""The question a label picture asks in its title."""
PANEL = (VIEW[0][1] - VIEW[0][0], VIEW[1][1] - VIEW[1][0])
"""Width and height of the view, in metres."""


def describe(result: ArrayLike) -> str:
    """Where the puck stopped, in the picture's words: ``"the puck stopped 38 cm higher and
    5 cm to the left of where it started"``."""
    return (
        f"the puck stopped {in_words(np.asarray(result, dtype=float)[:2] - PUCK_START)} "
        f"of where it started"
    )


def describe_target(target: ArrayLike) -> str:
    """Where the target lies, in the picture's words, from the puck's start."""
    return f"{in_words(np.asarray(target, dtype=float)[:2] - PUCK_START)} of the puck's start"


def describe_step(delta: ArrayLike) -> str:
    """A step of the aim in the picture's words (``"aim 10 cm higher and 2 cm to the right"``)."""
    return f"aim {in_words(delta)}"


def _figure(panels: int, height: float, least_width: float = 7.2):
    width = max(least_width, height * panels * PANEL[0] / PANEL[1] * 1.08)
    fig = new_figure((width, height + 0.9))
    fig.set_layout_engine("constrained")
    return fig, list(np.atleast_1d(fig.subplots(1, panels)))


def table_figure(puck, target=None, gripper_path=None, title: str | None = None, previous=None):
    """The figure :func:`table_picture` writes (a :class:`matplotlib.figure.Figure`)."""
    fig, (ax,) = _figure(1, 7.6)
    draw_table(ax, f"{title}\n{describe(puck)}" if title else describe(puck))
    kinds = ["puck"]
    if previous is not None:
        draw_puck(ax, previous, alpha=FADED_ALPHA)
        draw_arrow(ax, previous, puck)
        kinds.append("last")
    if target is not None:
        draw_target(ax, target)
        kinds.append("target")
    if gripper_path is not None and len(gripper_path):
        draw_strike(ax, gripper_path)
        kinds.append("strike")
    draw_puck(ax, puck)
    add_legend(fig, kinds + ["start"])
    return fig


def table_picture(
    path: str | Path,
    puck: ArrayLike,
    target: ArrayLike | None = None,
    gripper_path: np.ndarray | None = None,
    title: str | None = None,
    dpi: int = DPI,
    previous: ArrayLike | None = None,
) -> Path:
    """One execution: the puck where it rests, and optionally the target, the gripper's path
    and where the puck stopped the previous time (faded, with an arrow to this time's)."""
    return save_png(table_figure(puck, target, gripper_path, title, previous), path, dpi)


execution_picture = table_picture
"""The name every robot body's render module gives its picture of one execution
(:class:`adverbs.skills.tasks.parts.RobotRenderer`)."""


def pair_figure(first, second, title: str | None = None):
    """The figure :func:`pair_picture` writes (a :class:`matplotlib.figure.Figure`)."""
    fig, axes = _figure(2, 7.0)
    draw_table(axes[0], "FIRST")
    draw_puck(axes[0], first)
    draw_table(axes[1], "SECOND (the FIRST faded)")
    # The first puck, faint, in the second panel: the difference is what the person names.
    draw_puck(axes[1], first, alpha=FADED_ALPHA)
    draw_arrow(axes[1], first, second)
    draw_puck(axes[1], second)
    add_legend(fig, ["puck", "first", "start"], columns=3)
    fig.suptitle(title or QUESTION, fontsize=13)
    return fig


def pair_picture(
    path: str | Path, first: ArrayLike, second: ArrayLike, dpi: int = DPI, title: str | None = None
) -> Path:
    """The labeller's view: the FIRST and the SECOND execution's puck side by side.

    The question to the worker (the title, :data:`QUESTION` unless ``title`` is given) is how
    the puck in the second panel lies relative to the puck in the first (higher, lower, left,
    right, and how much); the second panel repeats the first puck faded.
    """
    return save_png(pair_figure(first, second, title), path, dpi)


def search_picture(
    path: str | Path,
    results: ArrayLike,
    target: ArrayLike,
    phrases: Sequence[str | None] = (),
    title: str | None = "one adverb-guided search",
    dpi: int = DPI,
) -> Path:
    """One search seen from above (the paper's Fig. 2b): each execution's puck numbered in
    order, an arrow from each to the next, the phrase that asked for each step written beside
    it (``phrases[i]`` for the step from execution ``i``), and the target."""
    fig, (ax,) = _figure(1, 7.6, least_width=11.0)  # room for the phrases beside the table
    draw_table(ax, title)
    draw_target(ax, target)
    world = np.asarray(results, dtype=float).reshape(-1, 2)
    points = to_picture(world)
    shades = np.linspace(FADED_ALPHA, 1.0, len(points))
    for i, (xy, shade) in enumerate(zip(world, shades)):
        draw_puck(ax, xy, alpha=float(shade), label=str(i))
        if i + 1 < len(points):
            draw_arrow(ax, xy, world[i + 1], alpha=0.9)
    label_steps(ax, points, list(phrases), outside=True)
    add_legend(fig, ["puck", "target", "start"], columns=3)
    return save_png(fig, path, dpi)


def accuracy_map(
    path: str | Path,
    taus: np.ndarray,
    distances: np.ndarray,
    training: np.ndarray | None = None,
    title: str = "distance from where the puck stops to the goal",
    dpi: int = 120,
) -> Path:
    """The skill's accuracy over the goal region: each goal coloured by its error (cm)."""
    fig, (ax,) = _figure(1, 7.6)
    draw_table(ax, title)
    if training is not None and len(training):
        pts = to_picture(np.asarray(training))
        ax.scatter(
            pts[:, 0],
            pts[:, 1],
            s=0.5,
            color="#444444",
            alpha=0.3,
            zorder=3,
            label="training outcomes",
        )
    pts = to_picture(np.asarray(taus))
    cm = 100 * np.asarray(distances)
    sc = ax.scatter(
        pts[:, 0],
        pts[:, 1],
        c=cm,
        cmap="viridis_r",
        s=18,
        vmin=0,
        vmax=max(0.5, float(np.percentile(cm, 99))),
        zorder=4,
        edgecolors="none",
    )
    fig.colorbar(sc, ax=ax, label="error (cm)", shrink=0.7)
    return save_png(fig, path, dpi)
