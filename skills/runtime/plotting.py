"""Figures as PNG files: the experiments' plots and the pictures a person judges.

Every figure is a :class:`matplotlib.figure.Figure` made by :func:`new_figure`, never through
pyplot, so drawing touches no global state, opens no window and needs no backend set-up, in a
worker process or a person's session alike. :func:`save_png` writes it whole or not at all
(through :mod:`adverbs.io.atomic`), so a reader never sees half a picture and an interrupted
write leaves no debris.
"""

from __future__ import annotations

import os
from pathlib import Path

from adverbs.io.atomic import replacing

__all__ = ["new_figure", "save_png", "label_steps"]


def new_figure(figsize: tuple[float, float]):
    """An empty figure of ``figsize`` inches (matplotlib is imported only when one is drawn)."""
    from matplotlib.figure import Figure

    return Figure(figsize=figsize)


def save_png(figure, path: str | os.PathLike[str], dpi: int) -> Path:
    """Write ``figure`` as a PNG of ``dpi`` dots per inch at ``path``; return the path.

    The folder is made when missing; on any failure ``path`` is left as it was.
    """
    path = Path(path)
    with replacing(path) as handle:
        figure.savefig(handle, format="png", dpi=dpi)
    return path


def label_steps(
    ax, points, phrases, outside: bool = False, gap: float = 0.06, fontsize: float = 9
) -> None:
    """Write ``phrases[i]``, the words that asked for the step from ``points[i]`` to
    ``points[i + 1]``, beside that step: in a column inside ``ax`` on the side away from the
    path (or, ``outside``, to the right of ``ax``), in the order of the steps' heights, none
    over another, each joined to its step's middle by a thin line. The axes' limits must be set
    already (linear axes)."""
    import numpy as np

    points = np.asarray(points, dtype=float).reshape(-1, 2)
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    steps = [
        (i, 0.5 * (points[i] + points[i + 1]))
        for i, phrase in enumerate(phrases)
        if phrase and i + 1 < len(points)
    ]
    if not steps:
        return
    on_left = not outside and np.mean([(m[0] - x0) / (x1 - x0) for _, m in steps]) > 0.5
    column = 1.03 if outside else 0.03 if on_left else 0.97
    steps.sort(key=lambda step: step[1][1])
    heights: list[float] = []
    for _, middle in steps:
        height = float(np.clip((middle[1] - y0) / (y1 - y0), 0.05, 0.95))
        heights.append(height if not heights else max(height, heights[-1] + gap))
    if heights[-1] > 0.95:  # pushed past the top: move the column down, or squeeze it
        heights = list(np.asarray(heights) - (heights[-1] - 0.95))
        if heights[0] < 0.05:
            heights = list(np.linspace(0.05, 0.95, len(heights)))
    for (i, middle), height in zip(steps, heights):
        ax.annotate(
            f"{i}→{i + 1}: “{phrases[i]}”",
            xy=middle,
            xycoords="data",
            xytext=(column, height),
            textcoords="axes fraction",
            ha="left" if on_left or outside else "right",
            va="center",
            fontsize=fontsize,
            zorder=7,
            bbox=dict(facecolor="white", alpha=0.9, edgecolor="#999999", boxstyle="round,pad=0.25"),
            arrowprops=dict(arrowstyle="-", color="#555555", linewidth=0.8, shrinkA=0, shrinkB=3),
        )
