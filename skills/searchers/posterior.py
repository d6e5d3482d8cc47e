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

A quantity ("4 cm to the right") is a measurement with a person's estimation error: with the
task's ``coordinates`` (:func:`adverbs.skills.core.measures.axis_coordinates`) its amount is a
displacement of the task coordinate its axis moves, seen along the axis's direction ``w_a``
(range-scaled: ``m_a``), and the phrase's likelihood gains the term
``log N(w_a · (τ* − τ_k); m_a, (r |m_a| + σ₀)²)``
(:func:`adverbs.skills.searchers.evidence.amount_log_likelihood`), beside the level's.

The belief is held on a grid, on one small grid per block of coordinates, or by particles
(:mod:`adverbs.skills.searchers.beliefs` chooses from the task: the level model's axis
directions say which coordinates each axis speaks of). The likelihood is the observation
model of :mod:`adverbs.skills.searchers.evidence`: the level term above, and any further
terms a caller gives.

The next execution is the belief's mean (``choose="mean"``), or the point among the mean and
the heaviest grid points (or draws of the belief) that the model gives the highest probability
of the person having nothing to say (``choose="accept"``), i.e.
``Σ_c p(c) Π_a P(s_a = 0 | x, c − x)``.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from adverbs.skills.core.protocols import TaskSpace
from adverbs.skills.searchers.beliefs import choose_belief, make_belief
from adverbs.skills.searchers.evidence import (
    Observation,
    ObservationModel,
    Term,
    amount_log_likelihood,
)
from adverbs.skills.searchers.grid import GridBelief
from adverbs.skills.searchers.levels import phrase_levels
from adverbs.skills.searchers.told_phrases import PhraseSearch

__all__ = ["PosteriorSearch", "CHOICES"]

CHOICES = ("mean", "accept")


class PosteriorSearch(PhraseSearch):
    """Ask/tell adverb search over a belief about the target (``feedback = "phrase"``).

    Parameters
    ----------
    model : fitted PhraseLevelModel
        ``axis_log_proba(τ_unit, u, levels)`` for every axis, and the axes' ``directions_``.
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
    belief : {"auto", "grid", "factored", "particles"}
        The belief (:func:`adverbs.skills.searchers.beliefs.choose_belief` for ``"auto"``).
    rng : numpy.random.Generator, optional
        The particles' draws (default: a fixed seed, so the search is deterministic).
    particles : int
        Particles of a particle belief.
    terms : sequence of Term
        Likelihood terms besides the level model's (:mod:`~adverbs.skills.searchers.evidence`).
    coordinates : sequence, optional
        Per axis, ``(coordinate index, factor)`` of the task coordinate a measured amount
        moves (``None`` for an axis measured in nothing); without it amounts are not read.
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
        belief: str = "auto",
        rng: np.random.Generator | None = None,
        particles: int = 2000,
        terms: Sequence[Term] = (),
        coordinates: Sequence[tuple[int, float] | None] | None = None,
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
        self.rng = rng if rng is not None else np.random.default_rng(0)
        self.coordinates = None if coordinates is None else tuple(coordinates)
        extra = (*terms, amount_log_likelihood) if self.coordinates else tuple(terms)
        self.observations = ObservationModel.from_level_model(model, self.floor, extra)
        dependence = self.observations.dependence()
        self.belief_kind = choose_belief(space.dim, dependence, belief)
        self.belief = make_belief(
            self.belief_kind, space, dependence, self.rng, points_per_axis, particles
        )
        self._tau = space.check(start)
        self.corrections = 0
        self.history: list[tuple[np.ndarray, str | None]] = []

    def tell(self, taus: np.ndarray, feedback: Sequence[Any]) -> None:
        """Take the phrase about the asked execution (``None``: the person said nothing)."""
        tau, phrase = self._told(taus, feedback)
        tau = self.space.clip(tau)
        amounts = None
        if phrase is None:
            levels = np.zeros(len(self.grammar.axes), dtype=int)
        else:
            reading = self.grammar.parse(phrase)
            levels = phrase_levels(reading.vector)
            amounts = self._measured(reading.amounts)
            self.corrections += 1
        self.observe(tau, Observation(tuple(int(v) for v in levels), amounts))

    def _measured(self, amounts) -> tuple[float, ...] | None:
        """A phrase's amounts as range-scaled displacements along the axes' directions (NaN
        where it measures nothing); ``None`` when it measures nothing at all."""
        if not self.coordinates or all(a is None for a in amounts):
            return None
        directions = self.observations.directions
        out = []
        for axis, amount in enumerate(amounts):
            where = self.coordinates[axis] if axis < len(self.coordinates) else None
            if amount is None or where is None:
                out.append(float("nan"))
                continue
            coordinate, factor = where
            out.append(
                float(directions[axis, coordinate] * factor * float(amount))
                / float(self.space.span[coordinate])
            )
        return tuple(out)

    def observe(self, tau: np.ndarray, observation: Observation) -> None:
        """Fold in an observation about the execution of ``tau`` and choose the next one."""
        self.belief.observe(self.observations.evidence(self.space, tau, observation))
        self._tau = self._next()

    def _next(self) -> np.ndarray:
        mean = np.clip(self.belief.mean, self.space.lower, self.space.upper)
        if self.choose == "mean":
            return mean
        if isinstance(self.belief, GridBelief):
            support = self.belief.support(0.999, max_points=4000)
            weights = self.belief.weights[support]
            cells = self.belief.points[support]
            heaviest = cells[: self.candidates]
        else:
            cells = self.belief.draw(2000, self.rng)
            weights = np.full(len(cells), 1.0)
            heaviest = cells[: self.candidates]
        weights = weights / weights.sum()
        options = np.vstack([mean[None, :], heaviest])
        options_unit = self.space.to_unit(options)
        cells_unit = self.space.to_unit(cells)
        directions = self.observations.directions
        silent_levels = np.zeros(len(directions), dtype=int)
        scores = np.empty(len(options))
        for i, x in enumerate(options_unit):
            log_p = self.model.axis_log_proba(x, (cells_unit - x) @ directions.T, silent_levels)
            scores[i] = weights @ np.exp(log_p.sum(axis=1))
        return options[int(np.argmax(scores))]
