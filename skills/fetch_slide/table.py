"""The Fetch Slide table seen from above: where things lie in a picture, and how they are drawn.

The robot stands at the bottom of every picture, looking up the table, so the words a person
uses about a picture are the robot's: "higher" is away from the robot (world +x) and "left" is
the robot's left (world +y, which the picture shows on the left). :func:`picture_axes` is that
mapping, used by the pictures and by the simulated worker alike.

:func:`draw_table` draws the table with a 10 cm grid, the robot, the puck's start, a scale bar
and the words higher / lower / left / right at the picture's edges; :func:`draw_puck`,
:func:`draw_target` and :func:`draw_strike` put things on it, and :func:`add_legend` names them
below the picture, outside the table.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from adverbs.skills.fetch_slide.env import PUCK_RADIUS, PUCK_START, SUCCESS_RADIUS, TABLE_X, TABLE_Y

ROBOT_BASE_X = 0.42
"""Where the robot's base ends in world x (it stands below the table's near edge)."""

PUCK_COLOUR = "#1f3a93"
"""The colour of the puck in every Fetch Slide picture."""
TARGET_COLOUR = "#d62728"
TABLE_COLOUR = "#e3d4b8"
STRIKE_COLOUR = "#4d4d4d"
FADED_ALPHA = 0.35
GRID = 0.10
"""Metres between the table's grid lines (and the length of the scale bar)."""

LEFT, RIGHT = -TABLE_Y[1], -TABLE_Y[0]
"""The table's edges in picture coordinates (horizontal)."""
GRIPPER_START = (1.0133, 0.7492)
"""Where the gripper stands, in world (x, y), when every strike begins."""
MARGIN = 0.09
VIEW = ((LEFT - MARGIN, RIGHT + MARGIN), (ROBOT_BASE_X - 0.13, TABLE_X[1] + MARGIN))
"""(horizontal, vertical) limits of every picture of the table, in picture coordinates (m)."""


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


def to_world(point: Sequence[float]) -> np.ndarray:
    """Picture (right, up) plotting coordinates -> world (x, y); the inverse of
    :func:`to_picture`.
    """
    point = np.asarray(point, dtype=float)
    return np.stack([point[..., 1], -point[..., 0]], axis=-1)


def in_words(delta_xy: Sequence[float], places: int = 0) -> str:
    """A world displacement as a person reads it off a picture: ``"12 cm higher and 3 cm to the
    left"`` (an axis that moved less than half the last place is left out)."""
    up, right = picture_axes(delta_xy)
    parts = []
    for value, positive, negative in (
        (up, "higher", "lower"),
        (right, "to the right", "to the left"),
    ):
        cm = round(100 * float(value), places)
        if cm:
            parts.append(f"{abs(cm):.{places}f} cm {positive if cm > 0 else negative}")
    return " and ".join(parts) or "no change"


def _edge_words(ax) -> None:
    """higher / lower / left / right at the picture's edges, as the person says them."""
    (h0, h1), (v0, v1) = VIEW
    middle = 0.5 * (LEFT + RIGHT)
    style = dict(fontsize=10, color="#333333", weight="bold", zorder=6)
    ax.text(
        middle,
        0.5 * (TABLE_X[1] + v1),
        "↑ higher (away from the robot)",
        ha="center",
        va="center",
        **style,
    )
    ax.text(
        0.5 * (h0 + LEFT),
        0.5 * (TABLE_X[0] + TABLE_X[1]),
        "← left",
        rotation=90,
        ha="center",
        va="center",
        **style,
    )
    ax.text(
        0.5 * (RIGHT + h1),
        0.5 * (TABLE_X[0] + TABLE_X[1]),
        "right →",
        rotation=270,
        ha="center",
        va="center",
        **style,
    )
    low = 0.5 * (v0 + TABLE_X[0])
    ax.text(LEFT + 0.01, low + 0.02, "↓ lower", ha="left", va="bottom", **style)
    ax.text(
        LEFT + 0.01,
        low,
        "(towards the robot)",
        ha="left",
        va="top",
        fontsize=8,
        color="#333333",
        zorder=6,
    )


def _scale_bar(ax) -> None:
    """A bar of :data:`GRID` metres below the table's right-hand corner, labelled in cm."""
    end = RIGHT - 0.02
    height = 0.5 * (VIEW[1][0] + TABLE_X[0]) - 0.03
    ax.plot(
        [end - GRID, end],
        [height, height],
        color="black",
        linewidth=3,
        solid_capstyle="butt",
        zorder=6,
    )
    for x in (end - GRID, end):
        ax.plot([x, x], [height - 0.012, height + 0.012], color="black", linewidth=1.2, zorder=6)
    ax.text(
        end - GRID / 2,
        height + 0.02,
        f"{100 * GRID:.0f} cm",
        ha="center",
        va="bottom",
        fontsize=9,
        zorder=6,
    )


def draw_table(ax, title: str | None = None) -> None:
    """The table top with its grid, the robot at the bottom, the puck's start, the edge words and
    a scale bar, in picture coordinates; the axes get the same limits in every picture."""
    from matplotlib.patches import Circle, FancyBboxPatch, Rectangle

    ax.add_patch(
        Rectangle(
            (LEFT, TABLE_X[0]),
            RIGHT - LEFT,
            TABLE_X[1] - TABLE_X[0],
            facecolor=TABLE_COLOUR,
            edgecolor="#8a7350",
            linewidth=1.5,
            zorder=0,
        )
    )
    for x in np.arange(LEFT + GRID, RIGHT - 1e-9, GRID):
        ax.plot([x, x], TABLE_X, color="white", linewidth=0.6, alpha=0.8, zorder=0.5)
    for y in np.arange(TABLE_X[0] + GRID, TABLE_X[1] - 1e-9, GRID):
        ax.plot([LEFT, RIGHT], [y, y], color="white", linewidth=0.6, alpha=0.8, zorder=0.5)
    centre = -PUCK_START[1]
    # The arm reaches from the base over the table to where the gripper starts every strike.
    ax.plot(
        [centre, -GRIPPER_START[1]],
        [ROBOT_BASE_X, GRIPPER_START[0]],
        color="#7f7f7f",
        linewidth=7,
        alpha=0.45,
        solid_capstyle="round",
        zorder=1,
    )
    ax.add_patch(
        FancyBboxPatch(
            (centre - 0.13, ROBOT_BASE_X - 0.09),
            0.26,
            0.16,
            boxstyle="round,pad=0.01",
            facecolor="#7f7f7f",
            edgecolor="#4d4d4d",
            zorder=1,
        )
    )
    ax.text(
        centre,
        ROBOT_BASE_X - 0.01,
        "robot",
        ha="center",
        va="center",
        fontsize=10,
        color="white",
        zorder=2,
    )
    ax.add_patch(
        Circle(
            to_picture(PUCK_START),
            PUCK_RADIUS,
            facecolor="none",
            edgecolor="#555555",
            linestyle=":",
            linewidth=1.0,
            zorder=2,
        )
    )
    _edge_words(ax)
    _scale_bar(ax)
    ax.set_xlim(*VIEW[0])
    ax.set_ylim(*VIEW[1])
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    if title:
        ax.set_title(title, fontsize=11)


def _on_view(point: np.ndarray) -> tuple[np.ndarray, bool]:
    """``point`` (picture coordinates) moved onto the view's edge when it lies beyond it."""
    (h0, h1), (v0, v1) = VIEW
    inside = np.array(
        [
            np.clip(point[0], h0 + PUCK_RADIUS, h1 - PUCK_RADIUS),
            np.clip(point[1], v0 + PUCK_RADIUS, v1 - PUCK_RADIUS),
        ]
    )
    return inside, bool(np.any(inside != point))


def draw_puck(
    ax, xy: Sequence[float], colour=PUCK_COLOUR, alpha: float = 1.0, label: str | None = None
) -> None:
    """A puck resting at world ``xy``; a puck beyond the picture sits at its edge, marked."""
    from matplotlib.patches import Circle

    centre, moved = _on_view(to_picture(np.asarray(xy, dtype=float)[:2]))
    ax.add_patch(
        Circle(
            centre,
            PUCK_RADIUS,
            facecolor=colour,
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
            "off the table",
            centre,
            textcoords="offset points",
            xytext=(-12, -16),
            fontsize=8,
            color=TARGET_COLOUR,
            zorder=6,
        )


def draw_target(ax, xy: Sequence[float]) -> None:
    """The target: a cross inside the dashed circle of the success radius (5 cm)."""
    from matplotlib.patches import Circle

    centre = to_picture(np.asarray(xy, dtype=float)[:2])
    ax.add_patch(
        Circle(
            centre,
            SUCCESS_RADIUS,
            facecolor="none",
            edgecolor=TARGET_COLOUR,
            linestyle="--",
            linewidth=1.4,
            zorder=3,
        )
    )
    ax.plot(*centre, marker="x", color=TARGET_COLOUR, markersize=9, markeredgewidth=2, zorder=3)


def draw_strike(ax, gripper_path) -> None:
    """The gripper's path over the table during the strike."""
    line = to_picture(np.asarray(gripper_path, dtype=float)[:, :2])
    ax.plot(line[:, 0], line[:, 1], color=STRIKE_COLOUR, linewidth=1.4, zorder=3)
    ax.plot(*line[-1], marker="o", markersize=3, color=STRIKE_COLOUR, zorder=3)


def draw_arrow(ax, start_xy: Sequence[float], end_xy: Sequence[float], alpha: float = 0.6) -> None:
    """An arrow between two pucks (from where one stopped to where the next did)."""
    ax.annotate(
        "",
        _on_view(to_picture(np.asarray(end_xy, dtype=float)[:2]))[0],
        _on_view(to_picture(np.asarray(start_xy, dtype=float)[:2]))[0],
        zorder=4,
        arrowprops=dict(
            arrowstyle="->", color="#333333", alpha=alpha, linewidth=1.1, shrinkA=9, shrinkB=9
        ),
    )


LEGEND = {
    "puck": "puck, where it stopped",
    "last": "where it stopped last time",
    "first": "the FIRST puck, faded",
    "target": "target (dashed: 5 cm, close enough)",
    "strike": "strike path (the gripper)",
    "start": "the puck's start",
}
"""What each kind of mark drawn on the table is called in the legend."""


def add_legend(fig, kinds: Sequence[str], columns: int = 2) -> None:
    """Name the things drawn (keys of :data:`LEGEND`) below the picture, outside the table."""
    from matplotlib.lines import Line2D

    look = {
        "puck": dict(
            marker="o",
            color="none",
            markerfacecolor=PUCK_COLOUR,
            markeredgecolor="black",
            markersize=11,
        ),
        "last": dict(
            marker="o",
            color="none",
            markerfacecolor=PUCK_COLOUR,
            alpha=FADED_ALPHA,
            markeredgecolor="none",
            markersize=11,
        ),
        "target": dict(
            marker="x", color="none", markeredgecolor=TARGET_COLOUR, markersize=9, markeredgewidth=2
        ),
        "strike": dict(color=STRIKE_COLOUR, linewidth=1.4),
        "start": dict(
            marker="o",
            color="none",
            markerfacecolor="none",
            markeredgecolor="#555555",
            markersize=11,
            linestyle="none",
        ),
    }
    look["first"] = look["last"]
    handles = [
        Line2D([], [], **{"linestyle": "none", **look[kind]})
        if kind != "strike"
        else Line2D([], [], **look[kind])
        for kind in kinds
    ]
    fig.legend(
        handles,
        [LEGEND[kind] for kind in kinds],
        loc="outside lower center",
        ncol=columns,
        fontsize=10,
        frameon=False,
    )
