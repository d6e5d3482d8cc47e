"""Adverb search that reads every phrase as evidence about the target (``asg-posterior``).

The paper's update ``τ ← τ + Λ(l, τ)`` (Spiegel & Konidaris 2022, §3) forgets each phrase once
it has moved. Here every phrase ``l_k`` said about the execution of ``τ_k`` is a sample of
what a person says at ``τ_k`` about the target ``τ*``, exactly as a labelled pair
``(τ, τ', l)`` is one about ``τ'``. With the per-axis level model learned from the pairs
(:class:`adverbs.skills.searchers.levels.PhraseLevelModel`), the belief over ``τ*`` after ``k``
phrases is

    p(τ* | l_1..l_k) ∝ Π_k Π_a [(1 − η) P(s_{k,a} | τ_k, τ* − τ_k) + η / 7]

on a grid of the task space (:mod:`adverbs.skills.searchers.grid`), where ``s_{k,a}`` is the signed
level of axis ``a`` in the phrase's vector (every phrase goes through ``grammar.parse``). The
floor ``η`` is what makes label noise harmless: a misjudged phrase lowers a region's weight by
at most ``η / 7`` per axis and never zeroes it, so phrases that contradict one another leave
the belief spread over what they jointly allow rather than empty. A turn in which the person
says nothing is evidence too (every axis level 0).

The next execution is the belief's mean (``choose="mean"``), or the point among the mean and
the heaviest grid points that the model gives the highest probability of the person having
nothing to say (``choose="accept"``), i.e. ``Σ_c p(c) Π_a P(s_a = 0 | x, c − x)``.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from adverbs.skills.core.protocols import TaskSpace
from adverbs.skills.searchers.grid import GridBelief
from adverbs.skills.searchers.levels import LEVELS, TOP, phrase_levels
from adverbs.skills.searchers.told_phrases import PhraseSearch

__all__ = ["PosteriorSearch", "CHOICES"]

CHOICES = ("mean", "accept")


class PosteriorSearch(PhraseSearch):
    """Ask/tell adverb search over a grid belief (``feedback = "phrase"``).

    Parameters
    ----------
    model : fitted PhraseLevelModel
        ``log_proba(τ_unit, δ_scaled)`` for every axis and signed level.
    grammar : grammar
        Every phrase goes through ``grammar.parse``; its axes are the model's.
    space : TaskSpace
    start : array_like
        ``τ_0``.
    floor : float
        ``η`` in (0, 1): the weight of a uniform level in every axis's likelihood.
    choose : {"mean", "accept"}
        How the next execution is picked (see the module docstring).
    points_per_axis : int, optional
        The grid's resolution (default: at most 25,000 cells).
    candidates : int
        Grid points (by weight) considered by ``choose="accept"`` besides the mean.
    """

    def __init__(
        self,
        model,
        grammar,
        space: TaskSpace,
        start: ArrayLike,
        floor: float = 1e-3,
        choose: str = "mean",
        points_per_axis: int | None = None,
        candidates: int = 48,
    ) -> None:
        if choose not in CHOICES:
            raise ValueError(f"unknown choice {choose!r}; known: {', '.join(CHOICES)}")
        if not 0.0 < floor < 1.0:
            raise ValueError(f"floor must lie in (0, 1), got {floor!r}")
        if getattr(model, "n_axes_", len(grammar.axes)) != len(grammar.axes):
            raise ValueError(
                f"the level model has {model.n_axes_} axes, the grammar {len(grammar.axes)}"
            )
        self.model = model
        self.grammar = grammar
        self.space = space
        self.floor = float(floor)
        self.choose = choose
        self.candidates = int(candidates)
        self.belief = GridBelief(space, points_per_axis)
        self._grid_unit = space.to_unit(self.belief.points)
        self._tau = space.check(start)
        self.corrections = 0
        self.history: list[tuple[np.ndarray, str | None]] = []

    def tell(self, taus: np.ndarray, feedback: Sequence[Any]) -> None:
        """Take the phrase about the asked execution (``None``: the person said nothing)."""
        tau, phrase = self._told(taus, feedback)
        tau = self.space.clip(tau)
        if phrase is None:
            levels = np.zeros(len(self.grammar.axes), dtype=int)
        else:
            levels = phrase_levels(self.grammar.parse(phrase).vector)
            self.corrections += 1
        self.belief.update(self.log_likelihood(tau, levels))
        self._tau = self._next()

    def log_likelihood(self, tau: np.ndarray, levels: np.ndarray) -> np.ndarray:
        """``log p(levels | τ, c)`` for every grid point ``c``, floored (module docstring)."""
        tau_unit = self.space.to_unit(tau)
        deltas = self._grid_unit - tau_unit
        log_p = self.model.log_proba(tau_unit[None, :], deltas)
        said = log_p[:, np.arange(log_p.shape[1]), np.asarray(levels) + TOP]
        floored = np.log((1.0 - self.floor) * np.exp(said) + self.floor / len(LEVELS))
        return floored.sum(axis=1)

    def _next(self) -> np.ndarray:
        mean = self.space.clip(self.belief.mean)
        if self.choose == "mean":
            return mean
        support = self.belief.support(0.999, max_points=4000)
        weights = self.belief.weights[support]
        weights = weights / weights.sum()
        heaviest = support[: self.candidates]
        options = np.vstack([mean[None, :], self.belief.points[heaviest]])
        options_unit = self.space.to_unit(options)
        cells_unit = self._grid_unit[support]
        scores = np.empty(len(options))
        for i, x in enumerate(options_unit):
            log_p = self.model.log_proba(x[None, :], cells_unit - x)
            silent = np.exp(log_p[:, :, TOP].sum(axis=1))
            scores[i] = weights @ silent
        return options[int(np.argmax(scores))]
