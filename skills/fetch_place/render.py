"""Pictures of Fetch Place placements, as a person is shown them: the table from above and from
the side, side by side (:mod:`adverbs.skills.fetch_place.views` draws both views, from
positions alone: MuJoCo's own renderer needs a GL library).

:func:`execution_picture` is one execution (``adverbs teach``): the block where it was placed,
where it was placed last time (faded), the target and the gripper's path. :func:`pair_picture`
is the labeller's view (``adverbs label``): the FIRST placement faded and the SECOND solid, an
arrow from one to the other, titled with the question. :func:`search_picture` is one search:
each execution's block numbered in order, the phrase that asked for each step beside it.
The words beside a picture (:func:`describe`) speak of the same directions.

Every function writes its PNG file atomically (through
:func:`adverbs.skills.runtime.plotting.save_png`).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from adverbs.skills.fetch_place.env import BLOCK_START
from adverbs.skills.fetch_place.views import (
    FADED_ALPHA,
    RESTING_Z,
    SIDE,
    TOP,
    VIEWS,
    add_legend,
    draw_arm,
    draw_arrow,
    draw_block,
    draw_path,
    draw_scene,
    draw_target,
    in_words,
    limits,
    to_view,
)
from adverbs.skills.runtime.plotting import label_steps, new_figure, save_png

__all__ = [
    "execution_picture",
    "pair_picture",
    "search_picture",
    "describe",
    "describe_target",
    "describe_step",
    "execution_figure",
    "pair_figure",
]

DPI = 100
QUESTION = (
    "How does the SECOND placement differ from the FIRST? "
    "(higher/lower, left/right, further/closer)"
)
"""The label page's question over a pair of pictures."""
START = np.array([*BLOCK_START, RESTING_Z])


def describe(result: Sequence[float]) -> str:
    """Where the block was placed, in the pictures' words: ``"the block is 38 cm higher, 5 cm
    to the left and 2 cm closer than at its start"``."""
    return f"the block is {in_words(np.asarray(result, dtype=float) - START)} than at its start"


def describe_target(target: Sequence[float]) -> str:
    """Where the target lies, in the pictures' words, from the block's start."""
    return f"{in_words(np.asarray(target, dtype=float) - START)} than the block's start"


def describe_step(delta: Sequence[float]) -> str:
    """A step of the place in the pictures' words (``"place it 10 cm higher and 2 cm
    closer"``)."""
    words = in_words(delta)
    return "place it where it was" if words == "no change" else f"place it {words}"


def _figure(height: float = 6.2, extra_width: float = 0.0):
    """A figure with the view from above and the view from the side, at one scale."""
    spans = [limits(view) for view in VIEWS]
    widths = [h1 - h0 for (h0, h1), _ in spans]
    tallest = max(v1 - v0 for _, (v0, v1) in spans)
    fig = new_figure((height * sum(widths) / tallest * 1.1 + extra_width, height + 1.1))
    fig.set_layout_engine("constrained")
    axes = fig.subplots(1, 2, width_ratios=widths)
    return fig, dict(zip(VIEWS, axes))


def execution_figure(block, target=None, gripper_path=None, title=None, previous=None):
    """The figure :func:`execution_picture` writes (a :class:`matplotlib.figure.Figure`)."""
    fig, axes = _figure()
    kinds = ["block"]
    for view, ax in axes.items():
        draw_scene(ax, view)
        if gripper_path is not None and len(gripper_path):
            draw_arm(ax, view, gripper_path[-1])
            draw_path(ax, view, gripper_path)
        if previous is not None:
            draw_block(ax, view, previous, alpha=FADED_ALPHA)
            draw_arrow(ax, view, previous, block)
        if target is not None:
            draw_target(ax, view, target)
        draw_block(ax, view, block)
    kinds += ["last"] if previous is not None else []
    kinds += ["target"] if target is not None else []
    kinds += ["path"] if gripper_path is not None and len(gripper_path) else []
    add_legend(fig, kinds + ["start"])
    fig.suptitle(f"{title}\n{describe(block)}" if title else describe(block), fontsize=12)
    return fig


def execution_picture(
    path: str | Path,
    block: Sequence[float],
    target: Sequence[float] | None = None,
    gripper_path: np.ndarray | None = None,
    title: str | None = None,
    dpi: int = DPI,
    previous: Sequence[float] | None = None,
) -> Path:
    """One execution: the block where it was placed, and optionally the target, the gripper's
    path and where the block was placed the time before (faded, with an arrow to this one)."""
    return save_png(execution_figure(block, target, gripper_path, title, previous), path, dpi)


def pair_figure(first, second, title: str | None = None):
    """The figure :func:`pair_picture` writes (a :class:`matplotlib.figure.Figure`)."""
    fig, axes = _figure()
    for view, ax in axes.items():
        draw_scene(ax, view)
        draw_block(ax, view, first, alpha=FADED_ALPHA, label="FIRST")
        draw_arrow(ax, view, first, second)
        draw_block(ax, view, second, label="SECOND")
    add_legend(fig, ["block", "first", "start"])
    fig.suptitle(title or QUESTION, fontsize=13)
    return fig


def pair_picture(
    path: str | Path,
    first: Sequence[float],
    second: Sequence[float],
    dpi: int = DPI,
    title: str | None = None,
) -> Path:
    """The labeller's view: the FIRST placement (faded) and the SECOND, from above and from
    the side. The question (the title, :data:`QUESTION` unless ``title`` is given) is how the
    second block lies relative to the first."""
    return save_png(pair_figure(first, second, title), path, dpi)


def search_picture(
    path: str | Path,
    results: Sequence[Sequence[float]],
    target: Sequence[float],
    phrases: Sequence[str | None] = (),
    title: str | None = "one adverb-guided search",
    dpi: int = DPI,
) -> Path:
    """One search from above and from the side: each execution's block numbered in order, an
    arrow from each to the next, the phrase that asked for each step (``phrases[i]`` for the
    step from execution ``i``) beside the side view, and the target."""
    fig, axes = _figure(extra_width=4.5)  # room for the phrases beside the side view
    placed = np.asarray(results, dtype=float).reshape(-1, 3)
    shades = np.linspace(FADED_ALPHA, 1.0, len(placed))
    for view, ax in axes.items():
        draw_scene(ax, view)
        draw_target(ax, view, target)
        for i, (xyz, shade) in enumerate(zip(placed, shades)):
            draw_block(ax, view, xyz, alpha=float(shade), label=str(i))
            if i + 1 < len(placed):
                draw_arrow(ax, view, xyz, placed[i + 1], alpha=0.9)
    label_steps(axes[SIDE], to_view(SIDE, placed), list(phrases), outside=True)
    add_legend(fig, ["block", "target", "start"])
    if title:
        fig.suptitle(title, fontsize=12)
    axes[TOP].set_title("from above")
    return save_png(fig, path, dpi)
