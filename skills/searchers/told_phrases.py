"""What every searcher told phrases shares: one execution asked at a time, and a history.

The adverb searches (:mod:`~adverbs.skills.searchers.adverb`,
:mod:`~adverbs.skills.searchers.posterior`, :mod:`~adverbs.skills.searchers.oracle`) differ in
how a phrase moves ``τ``; they ask and are told in the same way, pycma's ask/tell with a
population of one.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

__all__ = ["PhraseSearch"]


class PhraseSearch:
    """Base of the searchers told phrases (``feedback = "phrase"``).

    A subclass sets ``self._tau`` (the next execution) and ``self.history`` in its
    ``__init__`` and calls ``_told`` (which keeps the history) first in its ``tell``.
    """

    feedback = "phrase"
    _tau: np.ndarray
    history: list[tuple[np.ndarray, str | None]]

    @property
    def mean(self) -> np.ndarray:
        """The current estimate: the execution asked next."""
        return self._tau.copy()

    def ask(self) -> np.ndarray:
        """The one execution to try next, shape ``(1, n)``."""
        return self._tau[None, :].copy()

    def _told(self, taus: np.ndarray, feedback: Sequence[Any]) -> tuple[np.ndarray, str | None]:
        """The execution told about and its phrase (``None``: nothing said), kept in ``history``."""
        if len(feedback) != 1:
            raise ValueError(f"an adverb search asks one execution at a time, told {len(feedback)}")
        tau = np.asarray(taus, dtype=float).reshape(-1)
        self.history.append((tau.copy(), feedback[0]))
        return tau, feedback[0]
