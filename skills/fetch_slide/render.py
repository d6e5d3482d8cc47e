"""Pictures of the Fetch Slide table seen from above, as a person is shown them.

The robot stands at the bottom of every picture, looking up the table, so the words a person
uses about a picture are the robot's: "higher" is away from the robot (world +x) and "left" is
the robot's left (world +y, which the picture shows on the left). :func:`picture_axes` is that
mapping, used by the pictures and by the simulated worker alike.

Every function writes its PNG file atomically (through :func:`adverbs.skills.plotting.save_png`).
"""

from __future__ import annotations

from pathlib import Path
from typing import Sequence

import numpy as np

from adverbs.skills.fetch_slide.env import PUCK_RADIUS, PUCK_START, TABLE_X, TABLE_Y
from adverbs.skills.plotting import new_figure, save_png

ROBOT_BASE_X = 0.42
"""Where the robot's base ends in world x (it stands below the table's near edge)."""

PUCK_COLOUR = "#1f3a93"
TARGET_COLOUR = "#d62728"
TABLE_COLOUR = "#d9c7a7"


def picture_axes(delta_xy: Sequence[float]) -> np.ndarray:
    """A world displacement (dx, dy) seen in a picture: (up, right) = (dx, -dy).

    Up is away from the robot (+x); right is the robot's right (-y).
    """
    delta = np.asarray(delta_xy, dtype=float)
    return np.stack([delta[..., 0], -delta[..., 1]], axis=-1)


def to_picture(xy: Sequence[float]) -> np.ndarray:
    """World (x, y) -> picture (horizontal, vertical) plotting coordinates (right, up)."""
    xy = np.asarray(xy, dtype=float)
    return np.stack([-xy[..., 1], xy[..., 0]], axis=-1)


def _figure(panels: int = 1, size: float = 3.2):
    width = (TABLE_Y[1] - TABLE_Y[0]) + 0.1
    height = (TABLE_X[1] - ROBOT_BASE_X) + 0.1
    fig = new_figure((size * panels * width / height + 0.2 * panels, size))
    axes = fig.subplots(1, panels, squeeze=False)
    return fig, list(axes[0])


def draw_table(ax, title: str | None = None) -> None:
    """The table top, the robot at the bottom, and the puck's start, in picture coordinates."""
    from matplotlib.patches import Circle, FancyBboxPatch, Rectangle

    left, right = -TABLE_Y[1], -TABLE_Y[0]
    ax.add_patch(
        Rectangle((left, TABLE_X[0]), right - left, TABLE_X[1] - TABLE_X[0],
                  facecolor=TABLE_COLOUR, edgecolor="#8a7350", linewidth=1.2, zorder=0)
    )
    centre = -0.75
    ax.add_patch(
        FancyBboxPatch((centre - 0.12, ROBOT_BASE_X - 0.08), 0.24, 0.14,
                       boxstyle="round,pad=0.01", facecolor="#7f7f7f", edgecolor="#4d4d4d",
                       zorder=1)
    )
    ax.text(centre, ROBOT_BASE_X - 0.01, "robot", ha="center", va="center", fontsize=7,
            color="white", zorder=2)
    start = to_picture(PUCK_START)
    ax.add_patch(Circle(start, PUCK_RADIUS, facecolor="none", edgecolor="#555555",
                        linestyle=":", linewidth=0.8, zorder=2))
    ax.set_xlim(left - 0.05, right + 0.05)
    ax.set_ylim(ROBOT_BASE_X - 0.1, TABLE_X[1] + 0.05)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    if title:
        ax.set_title(title, fontsize=9)


def draw_puck(ax, xy: Sequence[float], colour: str = PUCK_COLOUR, label: str | None = None) -> None:
    from matplotlib.patches import Circle

    ax.add_patch(Circle(to_picture(xy), PUCK_RADIUS, facecolor=colour, edgecolor="black",
                        linewidth=0.6, zorder=4, label=label))


def draw_target(ax, xy: Sequence[float]) -> None:
    from matplotlib.patches import Circle

    centre = to_picture(xy)
    ax.add_patch(Circle(centre, 0.05, facecolor="none", edgecolor=TARGET_COLOUR,
                        linestyle="--", linewidth=0.8, zorder=3))
    ax.plot(*centre, marker="x", color=TARGET_COLOUR, markersize=6, zorder=3)


def table_picture(
    path: str | Path,
    puck: Sequence[float],
    target: Sequence[float] | None = None,
    gripper_path: np.ndarray | None = None,
    title: str | None = None,
    dpi: int = 100,
) -> Path:
    """One picture: the puck where it rests, optionally the target and the gripper's path."""
    fig, (ax,) = _figure()
    draw_table(ax, title)
    if gripper_path is not None:
        line = to_picture(np.asarray(gripper_path)[:, :2])
        ax.plot(line[:, 0], line[:, 1], color="#555555", linewidth=0.8, zorder=3)
    if target is not None:
        draw_target(ax, target)
    draw_puck(ax, puck)
    fig.tight_layout()
    return save_png(fig, path, dpi)


def pair_picture(
    path: str | Path, first: Sequence[float], second: Sequence[float], dpi: int = 100
) -> Path:
    """The labeller's view: two pictures side by side, the first execution's puck and the second's.

    The question to the worker is how the puck in picture 2 lies relative to the puck in
    picture 1 (higher, lower, left, right, and how much).
    """
    fig, axes = _figure(panels=2)
    for ax, puck, name in zip(axes, (first, second), ("1", "2")):
        draw_table(ax, f"picture {name}")
        draw_puck(ax, puck)
    fig.tight_layout()
    return save_png(fig, path, dpi)


def search_picture(
    path: str | Path,
    results: Sequence[Sequence[float]],
    target: Sequence[float],
    phrases: Sequence[str | None] = (),
    title: str | None = "one adverb-guided search",
    dpi: int = 120,
) -> Path:
    """One search seen from above (the paper's Fig. 2b): each execution's puck, the phrase it
    drew and the target; executions numbered in order and joined by arrows."""
    fig, (ax,) = _figure(size=4.5)
    draw_table(ax, title)
    draw_target(ax, target)
    world = np.asarray(results, dtype=float).reshape(-1, 2)
    points = to_picture(world)
    shades = np.linspace(0.35, 1.0, len(points)) if len(points) else []
    for i, (xy, point, shade) in enumerate(zip(world, points, shades)):
        draw_puck(ax, xy, colour=(0.12, 0.23, 0.58, shade))
        ax.annotate(str(i), point, textcoords="offset points", xytext=(6, 4), fontsize=7, zorder=5)
        if i + 1 < len(points):
            ax.annotate("", points[i + 1], point, zorder=4,
                        arrowprops=dict(arrowstyle="->", color="#333333", linewidth=0.8))
    lines = [f"{i}: {p}" for i, p in enumerate(phrases) if p]
    if lines:
        ax.text(0.06, 0.975, "\n".join(lines), transform=ax.transAxes, fontsize=6.5, va="top",
                ha="left", zorder=6,
                bbox=dict(facecolor="white", alpha=0.85, edgecolor="none", pad=2))
    fig.tight_layout()
    return save_png(fig, path, dpi)


def to_world(point: Sequence[float]) -> np.ndarray:
    """Picture (right, up) plotting coordinates -> world (x, y); the inverse of :func:`to_picture`."""
    point = np.asarray(point, dtype=float)
    return np.stack([point[..., 1], -point[..., 0]], axis=-1)


def accuracy_map(
    path: str | Path,
    taus: np.ndarray,
    distances: np.ndarray,
    training: np.ndarray | None = None,
    title: str = "distance from where the puck stops to the goal",
    dpi: int = 120,
) -> Path:
    """The skill's accuracy over the goal region: each goal coloured by its error (cm)."""
    fig, (ax,) = _figure(size=4.5)
    draw_table(ax, title)
    if training is not None and len(training):
        pts = to_picture(np.asarray(training))
        ax.scatter(pts[:, 0], pts[:, 1], s=0.5, color="#444444", alpha=0.3, zorder=3,
                   label="training outcomes")
    pts = to_picture(np.asarray(taus))
    cm = 100 * np.asarray(distances)
    sc = ax.scatter(pts[:, 0], pts[:, 1], c=cm, cmap="viridis_r", s=18, vmin=0,
                    vmax=max(0.5, float(np.percentile(cm, 99))), zorder=4, edgecolors="none")
    fig.colorbar(sc, ax=ax, label="error (cm)", shrink=0.7)
    fig.tight_layout()
    return save_png(fig, path, dpi)
