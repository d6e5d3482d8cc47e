"""Pictures of Ball-Throw executions for a person to judge.

A throw is drawn from what the execution achieved: the ball leaves the origin, flies under
gravity ``g = 10`` and meets the wall at distance 1 m at height ``y`` after ``t`` seconds (the
paper's section 4.1). Knowing ``t`` and ``y`` fixes the launch velocity,
``[1/t, 5t + y/t]``, the paper's Θ(τ), so the flight drawn is the one that produced the hit.

Every picture has the same axes, whatever the throw (:data:`SIDE_LIMITS`,
:data:`TIME_LIMITS`, :data:`HIT_LIMITS`, all from the task space's bounds), so two pictures of
one session compare at a glance. Timing is drawn as well as height: dots along each flight
every :data:`TICK` seconds, a bar of the time each throw took to reach the wall, and the hit in
the plane of time and height, so a throw that is only early looks different from a perfect one.
The legend sits below the panels, never over a throw.

:func:`render_execution` draws one execution beside a target and the previous execution,
faded (the picture ``adverbs teach`` shows); :func:`render_pair` draws two executions side by
side, the first faded in the second panel (the picture ``adverbs label`` shows, asking how the
second throw differs from the first). Both write a PNG atomically and return its path (through
:func:`adverbs.skills.runtime.plotting.save_png`).
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike

from adverbs.skills.ball_throw.physics import GRAVITY, WALL_DISTANCE
from adverbs.skills.ball_throw.skill import TASK_SPACE
from adverbs.skills.runtime.plotting import new_figure, save_png

TIME_RANGE = (float(TASK_SPACE.low[0]), float(TASK_SPACE.high[0]))
HEIGHT_RANGE = (float(TASK_SPACE.low[1]), float(TASK_SPACE.high[1]))
TICK = 0.5
"""Seconds between the dots drawn along a flight."""

_THIS, _SECOND, _TARGET, _FADED, _WALL = "#1f77b4", "#ff7f0e", "#2ca02c", "#9a9a9a", "#555555"
DPI = 100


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


def _highest_flight() -> float:
    """The highest point any throw of the task space reaches (its apex, or the wall)."""
    times = np.linspace(*TIME_RANGE, 301)
    return max(float(flight(t, y)[2].max()) for t in times for y in HEIGHT_RANGE)


def _padded(low: float, high: float, fraction: float = 0.05) -> tuple[float, float]:
    pad = fraction * (high - low)
    return low - pad, high + pad


SIDE_LIMITS = ((-0.05, WALL_DISTANCE + 0.1), _padded(HEIGHT_RANGE[0], _highest_flight()))
"""(x, y) limits of the side view: from the thrower to past the wall, from the lowest hit to the
highest flight of the task space."""
TIME_LIMITS = (0.0, TIME_RANGE[1] + 0.25)
"""Limits of the time bars, from the launch to past the slowest throw (s)."""
HIT_LIMITS = (_padded(*TIME_RANGE), _padded(*HEIGHT_RANGE))
"""(time, height) limits of the panel of hits: the task space."""


def describe(result: ArrayLike) -> str:
    """One line about where and when a throw met the wall."""
    t, y = (float(v) for v in np.asarray(result, dtype=float)[:2])
    return f"hit the wall at height {y:+.2f} m after {t:.2f} s"


def describe_target(target: ArrayLike) -> str:
    """One line about the throw a target asks for."""
    t, y = (float(v) for v in np.asarray(target, dtype=float)[:2])
    return f"height {y:+.2f} m after {t:.2f} s"


def describe_step(delta: ArrayLike) -> str:
    """A step of the task parameter in words: ``"0.35 s earlier and 3.35 m higher"``."""
    dt, dy = (float(v) for v in np.asarray(delta, dtype=float)[:2])
    parts = []
    if round(dt, 2):
        parts.append(f"{abs(dt):.2f} s {'earlier' if dt < 0 else 'later'}")
    if round(dy, 2):
        parts.append(f"{abs(dy):.2f} m {'higher' if dy > 0 else 'lower'}")
    return "aim " + (" and ".join(parts) or "unchanged")


def _throw(values) -> list[float] | None:
    return None if values is None else _hit(values)


def _hit(values) -> list[float]:
    return [float(v) for v in values[:2]]


def _draw_flight(ax, hit, colour, label, style="-", alpha=1.0, width=2.0) -> None:
    """One flight in the side view, a dot every :data:`TICK` seconds and its hit on the wall."""
    t, y = hit
    s, x, h = flight(t, y)
    ax.plot(
        x, h, color=colour, linestyle=style, linewidth=width, alpha=alpha, label=label, zorder=2
    )
    ticks = np.arange(TICK, t, TICK)
    vx = WALL_DISTANCE / t
    vy = (y + 0.5 * GRAVITY * t * t) / t
    ax.plot(
        vx * ticks,
        vy * ticks - 0.5 * GRAVITY * ticks**2,
        linestyle="none",
        marker="o",
        markersize=3.5,
        color=colour,
        alpha=alpha,
        zorder=3,
    )
    ax.plot(
        [WALL_DISTANCE],
        [y],
        marker="o",
        markersize=8,
        color=colour,
        alpha=alpha,
        zorder=4,
        markeredgecolor="black" if alpha == 1.0 else "none",
    )


def _side_view(ax, title: str) -> None:
    ax.axvline(WALL_DISTANCE, color=_WALL, linewidth=5, zorder=1)
    ax.text(
        WALL_DISTANCE + 0.02,
        SIDE_LIMITS[1][0] + 1,
        "wall",
        rotation=90,
        fontsize=8,
        color=_WALL,
        va="bottom",
    )
    ax.axhline(0, color="#cccccc", linewidth=0.8, zorder=0)
    ax.plot([0], [0], marker="o", color="black", markersize=5, zorder=3)
    ax.set_xlim(*SIDE_LIMITS[0])
    ax.set_ylim(*SIDE_LIMITS[1])
    ax.set_xlabel("distance from the thrower (m)")
    ax.set_ylabel("↓ lower      height (m)      higher ↑")
    ax.set_title(title, fontsize=10)


def _time_bar(ax, marks) -> None:
    """When each throw reached the wall, one row each (the last on top): ``marks`` are
    (name, time, colour, marker, alpha)."""
    for row, (_, t, colour, marker, alpha) in enumerate(marks):
        ax.plot([0, t], [row, row], color=colour, alpha=alpha, linewidth=2, zorder=1)
        ax.plot(
            [t],
            [row],
            marker=marker,
            color=colour,
            alpha=alpha,
            linestyle="none",
            markersize=14 if marker == "*" else 9,
            zorder=3,
            markeredgecolor="black" if alpha == 1.0 else "none",
        )
        ax.text(t + 0.12, row, f"{t:.2f} s", va="center", fontsize=8, color=_WALL)
    ax.set_xlim(*TIME_LIMITS)
    ax.set_ylim(-0.7, 2.7)
    ax.set_yticks(range(len(marks)), [mark[0] for mark in marks], fontsize=8)
    ax.set_xlabel("← faster      time to reach the wall (s)      slower →")


def _hit_plane(ax, hit, target, previous) -> None:
    """The hits in the plane of time and height: the task space, fixed."""
    ax.add_patch(_box())
    if previous is not None:
        ax.plot(*previous, marker="o", markersize=10, color=_FADED, linestyle="none", zorder=2)
        ax.annotate(
            "",
            hit,
            previous,
            zorder=2,
            arrowprops=dict(arrowstyle="->", color=_FADED, linewidth=1.2, shrinkA=6, shrinkB=7),
        )
    if target is not None:
        ax.plot(
            *target,
            marker="*",
            markersize=18,
            color=_TARGET,
            markeredgecolor="black",
            linestyle="none",
            zorder=4,
        )
    ax.plot(
        *hit,
        marker="o",
        markersize=10,
        color=_THIS,
        markeredgecolor="black",
        linestyle="none",
        zorder=3,
    )
    ax.set_xlim(*HIT_LIMITS[0])
    ax.set_ylim(*HIT_LIMITS[1])
    ax.set_xlabel("← faster      time of the hit (s)      slower →")
    ax.set_ylabel("↓ lower      height of the hit (m)      higher ↑")
    ax.set_title("when and where the ball hit the wall")


def _box():
    from matplotlib.patches import Rectangle

    (t0, t1), (y0, y1) = TIME_RANGE, HEIGHT_RANGE
    return Rectangle((t0, y0), t1 - t0, y1 - y0, facecolor="#f2f2f2", edgecolor="#cccccc", zorder=0)


def _legend(fig, entries) -> None:
    """A legend below the panels: ``entries`` are (label, colour, line style, marker, alpha)."""
    from matplotlib.lines import Line2D

    handles = [
        Line2D(
            [],
            [],
            color=colour,
            linestyle=style,
            marker=marker,
            alpha=alpha,
            markersize=12 if marker == "*" else 7,
            linewidth=2,
            markeredgecolor="black" if marker == "*" else colour,
        )
        for _, colour, style, marker, alpha in entries
    ]
    fig.legend(
        handles,
        [entry[0] for entry in entries],
        loc="outside lower center",
        ncol=min(len(entries), 4),
        fontsize=9,
        frameon=False,
    )


def _figure(size):
    fig = new_figure(size)
    fig.set_layout_engine("constrained")
    return fig


def execution_figure(result, target=None, title: str | None = None, previous=None):
    """The figure :func:`render_execution` writes (a :class:`matplotlib.figure.Figure`)."""
    hit, target, previous = _hit(result), _throw(target), _throw(previous)
    fig = _figure((11.0, 5.6))
    grid = fig.add_gridspec(2, 2, height_ratios=(5, 1), width_ratios=(1.1, 1))
    side, bar = fig.add_subplot(grid[0, 0]), fig.add_subplot(grid[1, 0])
    plane = fig.add_subplot(grid[:, 1])
    _side_view(side, "side view: the flight to the wall")
    marks = []
    entries = [("this throw", _THIS, "-", "o", 1.0)]
    if previous is not None:
        _draw_flight(side, previous, _FADED, "previous throw", alpha=0.6, width=1.5)
        marks.append(("previous", previous[0], _FADED, "o", 0.6))
        entries.append(("previous throw", _FADED, "-", "o", 0.6))
    if target is not None:
        _draw_flight(side, target, _TARGET, "the target's flight", style="--", width=1.2)
        side.plot(
            [WALL_DISTANCE],
            [target[1]],
            marker="*",
            markersize=18,
            color=_TARGET,
            markeredgecolor="black",
            linestyle="none",
            zorder=5,
        )
        marks.append(("target", target[0], _TARGET, "*", 1.0))
        entries.append(("target", _TARGET, "--", "*", 1.0))
    _draw_flight(side, hit, _THIS, "this throw")
    marks.append(("this throw", hit[0], _THIS, "o", 1.0))
    _time_bar(bar, marks)
    _hit_plane(plane, hit, target, previous)
    entries.append((f"dots: the ball every {TICK:g} s", "#444444", "none", "o", 1.0))
    _legend(fig, entries)
    fig.suptitle(f"{title}: {describe(hit)}" if title else describe(hit))
    return fig


def render_execution(
    result: ArrayLike,
    target: ArrayLike | None,
    path: str | os.PathLike[str],
    title: str | None = None,
    previous: ArrayLike | None = None,
) -> Path:
    """Draw one throw (the target when known, the previous throw faded) as a PNG at ``path``.

    Parameters
    ----------
    result : sequence of 2 floats
        ``[t, y]``: when and at what height the ball met the wall (an outcome's ``result``).
    target : sequence of 2 floats or None
        The task parameter the person wants: its flight dashed and its hit a star.
    title : str, optional
        Put before the one-line description of the throw ("execution 3").
    previous : sequence of 2 floats, optional
        The execution before this one, drawn faded with an arrow to this one.
    """
    return save_png(execution_figure(result, target, title, previous), path, DPI)


def pair_figure(first, second, title: str | None = None):
    """The figure :func:`render_pair` writes (a :class:`matplotlib.figure.Figure`)."""
    first, second = _throw(first), _throw(second)
    fig = _figure((11.0, 5.6))
    grid = fig.add_gridspec(2, 2, height_ratios=(5, 1))
    for column, (name, hit, colour) in enumerate(
        (("FIRST", first, _THIS), ("SECOND", second, _SECOND))
    ):
        side, bar = fig.add_subplot(grid[0, column]), fig.add_subplot(grid[1, column])
        _side_view(side, f"{name} throw\n{describe(hit)}")
        marks = []
        if column == 1:
            # The first throw, faint, behind the second: the difference is what the person names.
            _draw_flight(side, first, _FADED, "first throw", alpha=0.6, width=1.5)
            marks.append(("first", first[0], _FADED, "o", 0.6))
        _draw_flight(side, hit, colour, f"{name.lower()} throw")
        marks.append((name.lower(), hit[0], colour, "o", 1.0))
        _time_bar(bar, marks)
    _legend(
        fig,
        [
            ("first throw", _THIS, "-", "o", 1.0),
            ("second throw", _SECOND, "-", "o", 1.0),
            ("first throw, faded behind the second", _FADED, "-", "o", 0.6),
            (f"dots: the ball every {TICK:g} s", "#444444", "none", "o", 1.0),
        ],
    )
    fig.suptitle(
        title or "How does the SECOND throw differ from the FIRST? (faster/slower, higher/lower)"
    )
    return fig


def render_pair(
    first: ArrayLike, second: ArrayLike, path: str | os.PathLike[str], title: str | None = None
) -> Path:
    """Draw two throws side by side on the same axes and write them as a PNG at ``path``.

    The left panel is the first throw, the right one the second, with the first repeated
    faintly behind it. ``title`` replaces the question written above the panels.
    """
    return save_png(pair_figure(first, second, title), path, DPI)
