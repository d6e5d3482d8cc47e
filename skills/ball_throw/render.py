"""Pictures of Ball-Throw executions for a person to judge.

A throw is drawn from what the execution achieved: the ball leaves the origin, flies under
gravity ``g = 10`` and meets the wall at distance 1 at height ``y`` after ``t`` seconds (the
paper's section 4.1). Knowing ``t`` and ``y`` fixes the launch velocity,
``[1/t, 5t + y/t]``, the paper's Θ(τ), so the flight drawn is the one that produced the hit.

:func:`render_execution` draws one execution beside a target (the picture ``adverbs teach``
shows); :func:`render_pair` draws two executions side by side on the same axes (the picture
``adverbs label`` shows, asking how the second throw differs from the first). Both write a PNG
atomically and return its path (through :func:`adverbs.skills.plotting.save_png`).
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Sequence

import numpy as np

from adverbs.skills.ball_throw.physics import GRAVITY, WALL_DISTANCE
from adverbs.skills.ball_throw.skill import TASK_SPACE
from adverbs.skills.plotting import new_figure, save_png

TIME_RANGE = (TASK_SPACE.low[0], TASK_SPACE.high[0])
HEIGHT_RANGE = (TASK_SPACE.low[1], TASK_SPACE.high[1])

_FIRST, _SECOND, _TARGET, _WALL = "#1f77b4", "#ff7f0e", "#2ca02c", "#555555"


def flight(hit_time: float, hit_height: float, samples: int = 200) -> tuple[np.ndarray, ...]:
    """The path of a ball that meets the wall at ``hit_height`` after ``hit_time`` seconds.

    Returns
    -------
    s, x, h : ndarray
        Time since launch, distance from the thrower, height; ``s[-1] == hit_time``,
        ``x[-1] == WALL_DISTANCE`` and ``h[-1] == hit_height``.
    """
    t = float(hit_time)
    if not np.isfinite(t) or t <= 0:
        raise ValueError(f"a throw needs a positive flight time, got {hit_time!r}")
    vx = WALL_DISTANCE / t
    vy = (hit_height + 0.5 * GRAVITY * t * t) / t
    s = np.linspace(0.0, t, samples)
    return s, vx * s, vy * s - 0.5 * GRAVITY * s * s


def describe(result: Sequence[float]) -> str:
    """One line about where and when a throw met the wall."""
    t, y = (float(v) for v in result[:2])
    return f"hit the wall at height {y:+.2f} after {t:.2f} s"


def describe_target(target: Sequence[float]) -> str:
    """One line about the throw a target asks for."""
    t, y = (float(v) for v in target[:2])
    return f"height {y:+.2f} after {t:.2f} s"


def _height_limits(results: Sequence[Sequence[float]], targets: Sequence[Sequence[float]]):
    heights = [HEIGHT_RANGE[0], HEIGHT_RANGE[1]]
    for t, y in results:
        heights.extend(flight(t, y)[2].tolist())
    heights.extend(float(target[1]) for target in targets)
    lo, hi = min(heights), max(heights)
    pad = 0.05 * (hi - lo)
    return lo - pad, hi + pad


def _draw_side_view(ax, results, colours, names, target, limits) -> None:
    ax.axvline(WALL_DISTANCE, color=_WALL, linewidth=4, zorder=1)
    ax.plot([0], [0], marker="o", color="black", markersize=5, zorder=3)
    for (t, y), colour, name in zip(results, colours, names):
        _, x, h = flight(t, y)
        ax.plot(x, h, color=colour, linewidth=2, label=name, zorder=2)
        ax.plot([WALL_DISTANCE], [y], marker="o", color=colour, markersize=9, zorder=4)
    if target is not None:
        ax.plot([WALL_DISTANCE], [target[1]], marker="*", color=_TARGET, markersize=18,
                markeredgecolor="black", label="target", zorder=5, linestyle="none")
    ax.set_xlim(-0.05, WALL_DISTANCE + 0.12)
    ax.set_ylim(*limits)
    ax.set_xlabel("distance from the thrower")
    ax.set_ylabel("height")
    ax.set_title("side view: the flight to the wall")
    ax.legend(loc="upper left", fontsize=8)


def _draw_time_view(ax, results, colours, names, target, limits) -> None:
    (t0, t1), (y0, y1) = TIME_RANGE, HEIGHT_RANGE
    ax.fill_between([t0, t1], y0, y1, color="#eeeeee", zorder=0, label="reachable")
    for (t, y), colour, name in zip(results, colours, names):
        s, _, h = flight(t, y)
        ax.plot(s, h, color=colour, linewidth=1, alpha=0.5, zorder=1)
        ax.plot([t], [y], marker="o", color=colour, markersize=10, zorder=3,
                label=f"{name}: {t:.2f} s, {y:+.2f}")
    if target is not None:
        ax.plot([target[0]], [target[1]], marker="*", color=_TARGET, markersize=18,
                markeredgecolor="black", zorder=4, linestyle="none",
                label=f"target: {target[0]:.2f} s, {target[1]:+.2f}")
    ax.set_xlim(0, t1 + 0.25)
    ax.set_ylim(*limits)
    ax.set_xlabel("time of the hit (s)   ← faster · slower →")
    ax.set_ylabel("height of the hit   (↑ higher)")
    ax.set_title("when and where the ball hit")
    ax.legend(loc="upper left", fontsize=8)


DPI = 90


def render_execution(
    result: Sequence[float],
    target: Sequence[float] | None,
    path: str | os.PathLike[str],
    title: str | None = None,
) -> Path:
    """Draw one throw (and the target, when known) and write it as a PNG at ``path``.

    Parameters
    ----------
    result : sequence of 2 floats
        ``[t, y]``: when and at what height the ball met the wall (an outcome's ``result``).
    target : sequence of 2 floats or None
        The task parameter the person wants, drawn as a star.
    title : str, optional
        Put before the one-line description of the throw ("execution 3").
    """
    result = [float(v) for v in result[:2]]
    target = None if target is None else [float(v) for v in target[:2]]
    limits = _height_limits([result], [] if target is None else [target])
    fig = new_figure((10, 4.5))
    side, times = fig.subplots(1, 2)
    _draw_side_view(side, [result], [_FIRST], ["this throw"], target, limits)
    _draw_time_view(times, [result], [_FIRST], ["this throw"], target, limits)
    fig.suptitle(f"{title}: {describe(result)}" if title else describe(result))
    fig.tight_layout()
    return save_png(fig, path, DPI)


def render_pair(
    first: Sequence[float],
    second: Sequence[float],
    path: str | os.PathLike[str],
    title: str | None = None,
) -> Path:
    """Draw two throws side by side on shared axes and write them as a PNG at ``path``.

    The left picture is the first throw, the right one the second, where the first hit is
    repeated faintly; a label says how the second differs from the first. ``title`` replaces
    the question written above the pictures.
    """
    first = [float(v) for v in first[:2]]
    second = [float(v) for v in second[:2]]
    limits = _height_limits([first, second], [])
    fig = new_figure((10, 4.5))
    left, right = fig.subplots(1, 2, sharey=True)
    _draw_time_view(left, [first], [_FIRST], ["first"], None, limits)
    _draw_time_view(right, [second], [_SECOND], ["second"], None, limits)
    for ax, (t, y) in ((left, first), (right, second)):
        ax.plot([0], [0], marker="o", color="black", markersize=5)
        ax.axvline(t, color=_WALL, linewidth=0.5, linestyle=":")
    # The first hit, faint, in the second picture: the difference is what the person names.
    right.plot([first[0]], [first[1]], marker="o", markersize=8, color=_FIRST, alpha=0.3,
               linestyle="none", label="first, for comparison")
    right.legend(loc="upper left", fontsize=8)
    left.set_title("first throw")
    right.set_title("second throw")
    fig.suptitle(title or "How does the SECOND throw differ from the FIRST? (faster/slower, higher/lower)")
    fig.tight_layout()
    return save_png(fig, path, DPI)
