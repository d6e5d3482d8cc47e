"""Figures as PNG files: the experiments' plots and the pictures a person judges.

Every figure is a :class:`matplotlib.figure.Figure` made by :func:`new_figure`, never through
pyplot, so drawing touches no global state, opens no window and needs no backend set-up, in a
worker process or a person's session alike. :func:`save_png` writes it whole or not at all
(through :mod:`adverbs.atomic`), so a reader never sees half a picture and an interrupted
write leaves no debris.
"""

from __future__ import annotations

import os
from pathlib import Path

from adverbs.atomic import replacing

__all__ = ["new_figure", "save_png"]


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
