"""The Fetch Place scene in two views, drawn from positions: the table from above and from the
side.

A person judges a place by the words of the robot's own frame: "higher" is up from the table
(world +z), "right" the robot's right (world -y) and "further" away from the robot (world +x).
:func:`place_axes` is that mapping, used by the pictures and by the simulated worker alike.

From above, the robot stands at the bottom of the picture, looking up the table, so "further" is
up the picture and "left" is on the left (as in Fetch Slide's pictures). From the side, the
table is seen from the robot's right, the robot on the left, so "further" is to the right of the
picture and "higher" up it. Each view has a 10 cm grid, a scale bar and the words of its two
directions at its edges; things on it are drawn by :func:`draw_block`, :func:`draw_target`
and :func:`draw_path`, and named by :func:`add_legend` below the picture.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from adverbs.skills.fetch_place.env import (
    BLOCK_HALF,
    BLOCK_START,
    SUCCESS_RADIUS,
    TABLE_TOP,
    TABLE_X,
    TABLE_Y,
)

TOP, SIDE = "top", "side"
VIEWS = (TOP, SIDE)
BLOCK_COLOUR = "#1f3a93"
TARGET_COLOUR = "#d62728"
TABLE_COLOUR = "#e3d4b8"
PATH_COLOUR = "#4d4d4d"
ROBOT_COLOUR = "#7f7f7f"
FADED_ALPHA = 0.35
GRID = 0.10
"""Metres between grid lines (and the length of the scale bar)."""
RESTING_Z = TABLE_TOP + BLOCK_HALF
"""The block centre's height when it rests on the table."""
ROBOT_X = (0.55, 0.85)
"""The robot's body in world x (its base is centred at x = 0.69, y = 0.744)."""
ROBOT_Y = (0.60, 0.89)
SHOULDER = (0.72, 0.73)
"""The arm's shoulder, world (x, z)."""
TOP_VIEW = ((-TABLE_Y[1] - 0.07, -TABLE_Y[0] + 0.07), (ROBOT_X[1] - 0.1, TABLE_X[1] + 0.09))
"""(horizontal, vertical) limits of the view from above, in picture coordinates (m)."""
SIDE_VIEW = ((ROBOT_X[1] - 0.12, TABLE_X[1] + 0.09), (TABLE_TOP - 0.08, 0.97))
"""(horizontal, vertical) limits of the view from the side (m)."""


def place_axes(delta: ArrayLike) -> np.ndarray:
    """A world displacement ``(dx, dy, dz)`` in the person's words: ``(up, right, further) =
    (dz, -dy, dx)``, the grammar's axis order (height, side, reach)."""
    d = np.asarray(delta, dtype=float)
    return np.stack([d[..., 2], -d[..., 1], d[..., 0]], axis=-1)


def to_view(view: str, xyz: ArrayLike) -> np.ndarray:
    """World ``(x, y, z)`` -> plotting coordinates of ``view``: from above ``(-y, x)`` (right,
    up), from the side ``(x, z)``."""
    p = np.asarray(xyz, dtype=float)
    if view == TOP:
        return np.stack([-p[..., 1], p[..., 0]], axis=-1)
    return np.stack([p[..., 0], p[..., 2]], axis=-1)


def limits(view: str):
    return TOP_VIEW if view == TOP else SIDE_VIEW


def in_words(delta: ArrayLike, places: int = 0) -> str:
    """A world displacement as a person reads it off the pictures: ``"12 cm higher, 3 cm to the
    left and 5 cm further"`` (an axis that moved less than half the last place is left out)."""
    parts = []
    for value, positive, negative in zip(
        place_axes(delta), ("higher", "to the right", "further"), ("lower", "to the left", "closer")
    ):
        cm = round(100 * float(value), places)
        if cm:
            parts.append(f"{abs(cm):.{places}f} cm {positive if cm > 0 else negative}")
    if not parts:
        return "no change"
    return parts[0] if len(parts) == 1 else ", ".join(parts[:-1]) + " and " + parts[-1]


def _words(ax, view: str) -> None:
    """The two directions of ``view`` at its edges, as the person says them."""
    (h0, h1), (v0, v1) = limits(view)
    style = dict(fontsize=10, color="#333333", weight="bold", zorder=6, ha="center", va="center")
    if view == TOP:
        middle = 0.5 * (TABLE_X[0] + TABLE_X[1])
        ax.text(0.5 * (h0 + h1), v1 - 0.035, "↑ further (away from the robot)", **style)
        ax.text(h0 + 0.03, middle, "← left", rotation=90, **style)
        ax.text(h1 - 0.03, middle, "right →", rotation=270, **style)
        ax.text(-TABLE_Y[0] - 0.02, TABLE_X[0] - 0.04, "↓ closer", **{**style, "ha": "right"})
        return
    ax.text(h0 + 0.02, v1 - 0.03, "↑ higher", **{**style, "ha": "left"})
    ax.text(h0 + 0.02, v0 + 0.03, "↓ lower", **{**style, "ha": "left"})
    ax.text(TABLE_X[0] + 0.12, v1 - 0.03, "← closer", **style)
    ax.text(h1 - 0.12, v1 - 0.03, "further →", **style)


def _scale_bar(ax, view: str) -> None:
    (h0, h1), (v0, v1) = limits(view)
    end = h1 - 0.03
    height = v0 + 0.03 if view == TOP else v0 + 0.035
    ax.plot([end - GRID, end], [height, height], color="black", linewidth=3, zorder=6)
    ax.text(
        end - GRID / 2,
        height + 0.012,
        f"{100 * GRID:.0f} cm",
        ha="center",
        va="bottom",
        fontsize=9,
        zorder=6,
    )


def _grid(ax, horizontal, vertical, colour: str = "white") -> None:
    for x in np.arange(horizontal[0] + GRID, horizontal[1] - 1e-9, GRID):
        ax.plot([x, x], vertical, color=colour, linewidth=0.6, alpha=0.8, zorder=0.5)
    for y in np.arange(vertical[0] + GRID, vertical[1] - 1e-9, GRID):
        ax.plot(horizontal, [y, y], color=colour, linewidth=0.6, alpha=0.8, zorder=0.5)


def draw_scene(ax, view: str, title: str | None = None) -> None:
    """The table and the robot in ``view``, the block's start, the edge words and a scale bar;
    the axes get the same limits in every picture of that view."""
    from matplotlib.patches import Rectangle

    if view == TOP:
        table = (-TABLE_Y[1], TABLE_X[0]), TABLE_Y[1] - TABLE_Y[0], TABLE_X[1] - TABLE_X[0]
        ax.add_patch(Rectangle(*table, facecolor=TABLE_COLOUR, edgecolor="#8a7350", zorder=0))
        _grid(ax, (-TABLE_Y[1], -TABLE_Y[0]), TABLE_X)
        robot = (-ROBOT_Y[1], ROBOT_X[0]), ROBOT_Y[1] - ROBOT_Y[0], ROBOT_X[1] - ROBOT_X[0]
        label_at = (-(ROBOT_Y[0] + ROBOT_Y[1]) / 2, ROBOT_X[1] - 0.05)
        rotation = 0
    else:
        top = TABLE_TOP
        ax.add_patch(
            Rectangle(
                (TABLE_X[0], top - 0.2),
                TABLE_X[1] - TABLE_X[0],
                0.2,
                facecolor=TABLE_COLOUR,
                edgecolor="#8a7350",
                zorder=0,
            )
        )
        _grid(ax, (ROBOT_X[1] + 0.0001, SIDE_VIEW[0][1]), (top, SIDE_VIEW[1][1]), "#d3dbe6")
        ax.add_patch(Rectangle((TABLE_X[0], top - 0.2), 0.001, 0.2, color="#8a7350", zorder=0))
        robot = (ROBOT_X[0], 0.0), ROBOT_X[1] - ROBOT_X[0], SHOULDER[1] + 0.08
        label_at = (ROBOT_X[1] - 0.06, TABLE_TOP + 0.12)
        rotation = 90
    ax.add_patch(Rectangle(*robot, facecolor=ROBOT_COLOUR, edgecolor="#4d4d4d", zorder=1))
    ax.text(
        *label_at,
        "robot",
        ha="center",
        va="center",
        fontsize=10,
        color="white",
        rotation=rotation,
        zorder=2,
    )
    start = to_view(view, (*BLOCK_START, RESTING_Z))
    ax.add_patch(
        Rectangle(
            _corner(start),
            2 * BLOCK_HALF,
            2 * BLOCK_HALF,
            facecolor="none",
            edgecolor="#555555",
            linestyle=":",
            linewidth=1.0,
            zorder=2,
        )
    )
    if view == SIDE:
        ax.set_facecolor("#f4f7fb")
    _words(ax, view)
    _scale_bar(ax, view)
    (h0, h1), (v0, v1) = limits(view)
    ax.set_xlim(h0, h1)
    ax.set_ylim(v0, v1)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    ax.set_title(title or ("from above" if view == TOP else "from the side"), fontsize=11)


def _on_view(view: str, point: np.ndarray) -> tuple[np.ndarray, bool]:
    (h0, h1), (v0, v1) = limits(view)
    inside = np.clip(point, (h0 + BLOCK_HALF, v0 + BLOCK_HALF), (h1 - BLOCK_HALF, v1 - BLOCK_HALF))
    return inside, bool(np.any(inside != point))


def draw_block(ax, view: str, xyz, alpha: float = 1.0, label: str | None = None) -> None:
    """The block, a 5 cm cube, at world ``xyz``; one beyond the view sits at its edge, marked."""
    from matplotlib.patches import Rectangle

    centre, moved = _on_view(view, to_view(view, xyz))
    ax.add_patch(
        Rectangle(
            _corner(centre),
            2 * BLOCK_HALF,
            2 * BLOCK_HALF,
            facecolor=BLOCK_COLOUR,
            alpha=alpha,
            edgecolor="black" if alpha == 1.0 else "none",
            linewidth=0.8,
            zorder=4,
        )
    )
    if label:
        ax.annotate(
            label,
            centre,
            textcoords="offset points",
            xytext=(9, 7),
            fontsize=9,
            alpha=max(alpha, 0.6),
            zorder=6,
        )
    if moved:
        ax.annotate(
            "out of view",
            centre,
            textcoords="offset points",
            xytext=(-12, -16),
            fontsize=8,
            color=TARGET_COLOUR,
            zorder=6,
        )


def draw_arm(ax, view: str, gripper) -> None:
    """The arm, faint, from its shoulder over the table to the gripper at ``gripper``."""
    shoulder = (SHOULDER[0], (ROBOT_Y[0] + ROBOT_Y[1]) / 2, SHOULDER[1])
    line = to_view(view, np.array([shoulder, gripper], dtype=float))
    ax.plot(*line.T, color=ROBOT_COLOUR, linewidth=7, alpha=0.45, solid_capstyle="round", zorder=1)


def draw_target(ax, view: str, xyz) -> None:
    """The target: a cross in the dashed circle of the success radius (a 5 cm sphere)."""
    from matplotlib.patches import Circle

    centre = to_view(view, xyz)
    ax.add_patch(
        Circle(
            (float(centre[0]), float(centre[1])),
            SUCCESS_RADIUS,
            facecolor="none",
            edgecolor=TARGET_COLOUR,
            linestyle="--",
            linewidth=1.4,
            zorder=3,
        )
    )
    ax.plot(*centre, marker="x", color=TARGET_COLOUR, markersize=9, markeredgewidth=2, zorder=5)


def draw_path(ax, view: str, gripper) -> None:
    """The gripper's path during the episode."""
    line = to_view(view, np.asarray(gripper, dtype=float))
    ax.plot(line[:, 0], line[:, 1], color=PATH_COLOUR, linewidth=1.2, zorder=3)


def draw_arrow(ax, view: str, start, end, alpha: float = 0.6) -> None:
    """An arrow from one place of the block to the next."""
    ax.annotate(
        "",
        _on_view(view, to_view(view, end))[0],
        _on_view(view, to_view(view, start))[0],
        zorder=4,
        arrowprops=dict(
            arrowstyle="->", color="#333333", alpha=alpha, linewidth=1.1, shrinkA=9, shrinkB=9
        ),
    )


LEGEND = {
    "block": "block, where it was placed",
    "last": "where it was placed last time",
    "first": "the FIRST block, faded",
    "target": "target (dashed: 5 cm, close enough)",
    "path": "the gripper's path",
    "start": "the block's start",
}
"""What each thing drawn is, as the legend under the pictures names it."""


def add_legend(fig, kinds: Sequence[str], columns: int = 3) -> None:
    """Name the things drawn (keys of :data:`LEGEND`) below the pictures."""
    from matplotlib.lines import Line2D

    square: dict[str, Any] = dict(marker="s", color="none", markersize=10, linestyle="none")
    look: dict[str, dict[str, Any]] = {
        "block": dict(square, markerfacecolor=BLOCK_COLOUR, markeredgecolor="black"),
        "last": dict(
            square, markerfacecolor=BLOCK_COLOUR, alpha=FADED_ALPHA, markeredgecolor="none"
        ),
        "target": dict(
            marker="x",
            color="none",
            markeredgecolor=TARGET_COLOUR,
            markersize=9,
            markeredgewidth=2,
            linestyle="none",
        ),
        "path": dict(color=PATH_COLOUR, linewidth=1.2),
        "start": dict(square, markerfacecolor="none", markeredgecolor="#555555"),
    }
    look["first"] = look["last"]
    handles = [Line2D([], [], **look[kind]) for kind in kinds]
    fig.legend(
        handles,
        [LEGEND[kind] for kind in kinds],
        loc="outside lower center",
        ncol=columns,
        fontsize=10,
        frameon=False,
    )


def _corner(centre: np.ndarray) -> tuple[float, float]:
    """The lower left corner of the block's square drawn around ``centre``."""
    return float(centre[0] - BLOCK_HALF), float(centre[1] - BLOCK_HALF)
