"""The floor: an adverb search that knows the simulated person (the ``oracle`` row).

It is no method a user could run: it asks the task's own simulated labeller what it would say
about the execution just seen for every candidate target on a grid of the task space, and keeps
the targets that would have produced every phrase heard so far (no execution of a candidate is
needed: a target is a point of task space and an execution's outcome lies in the same
coordinates). The next execution is the centre (the mean) of those targets, less the skill's
miss at the execution just seen (its outcome minus what was asked). The number of
phrases it needs is what these phrases allow at best, and every method is read as a ratio to it.

With a noisy person the oracle is given several independent copies of the labeller, drawn from
the task's own noise model (for Fetch Slide each copy is a worker with its own thresholds), and
the likelihood of a phrase at a candidate is the fraction of copies that say it (plus half a
copy, so no candidate reaches zero); the next execution is the posterior mean.

The labeller is asked through ``levels`` and ``raw`` when it has them (both shipped labellers
do: no words are built), else through ``describe``, whose phrases go through the grammar.
Only candidates still within ``exp(-12)`` of the heaviest are asked again; the others keep the
smallest likelihood, so the cost after the first phrase is that of the targets still alive.

A labeller without ``sample_levels`` is asked one candidate and one copy at a time, in Python
(a plugin's labeller with only ``describe`` parses a phrase per call): its oracle keeps to
:data:`SLOW_CALLS` calls per phrase, with at most :data:`SLOW_COPIES` copies and a grid
coarsened to fit, so the floor stays a few seconds per trial at the price of a coarser
estimate. A task that wants the exact floor gives its labeller a vectorised ``sample_levels``.

Beyond two coordinates the belief is chosen from the person
(:mod:`adverbs.skills.searchers.beliefs`): a noiseless copy is asked about random pairs while
one coordinate of the target at a time sweeps its range
(:func:`adverbs.skills.searchers.person.axis_dependence`). A person whose every axis speaks of
one coordinate (or of two) gets a factored belief, one fine grid per block, asked at one probe
per grid cell whatever ``d``; a person whose axes mix more coordinates gets particles. The
skill's miss is then taken again at the next execution, now from the belief's mean.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from adverbs.skills.core.protocols import TaskSpace
from adverbs.skills.searchers.beliefs import choose_belief, make_belief
from adverbs.skills.searchers.grid import MAX_CELLS, GridBelief, default_points_per_axis
from adverbs.skills.searchers.levels import phrase_levels
from adverbs.skills.searchers.person import PersonEvidence, PersonLevels, axis_dependence
from adverbs.skills.searchers.told_phrases import PhraseSearch

__all__ = ["OracleSearch"]

ALIVE = -12.0
"""Log weight (relative to the heaviest candidate) below which a candidate is not asked again."""

SLOW_CALLS = 20_000
"""Labeller calls per phrase the oracle makes at most when the labeller is not vectorised."""

SLOW_COPIES = 8
"""Copies of a noisy person the oracle draws at most when the labeller is not vectorised."""

SLOW_PARTICLES = 200
"""Particles of the oracle's particle belief when the labeller is not vectorised."""

NOISY_PARTICLES = 1000
"""Particles of the oracle's particle belief for a noisy person."""

NOISY_GRID_DRAWS = 400_000
"""Draws of a noisy person per phrase at most on the grid (copies × cells): a noisy person's
likelihood is smooth, so a grid of 6,250 cells at 64 copies (79 points per axis at two
coordinates) holds it as well as one of 25,000 cells, at a quarter of the cost."""

PARTICLE_COPIES = 16
"""Copies of a noisy person per particle at most: every move asks them at every particle
again, for every phrase heard, and their share at 16 copies is estimate enough."""


class OracleSearch(PhraseSearch):
    """Ask/tell search that knows the person (``feedback = "phrase"``).

    Parameters
    ----------
    make_labeller : callable (rng) -> Labeller
        Builds a copy of the simulated person (the task's ``make_labeller`` at the search's
        noise level); never the search's own labeller, whose random stream would be disturbed.
    grammar : grammar
        Reads the phrases heard (and ``describe``'s phrases for a labeller without ``levels``).
    space : TaskSpace
    start : array_like
        ``τ_0``.
    outcome_of : callable (τ) -> result
        What the execution of ``τ`` achieved (the person compares it with the target).
    copies : int
        Draws of the person's noise per candidate: 1 for a noiseless person.
    rng : numpy.random.Generator
        The source of the copies' noise.
    points_per_axis : int, optional
        The grid's resolution (default: at most 25,000 cells, :data:`NOISY_GRID_DRAWS` draws
        of a noisy person per phrase, or :data:`SLOW_CALLS` labeller calls per phrase for a
        labeller without ``sample_levels``).
    belief : {"auto", "grid", "factored", "particles"}
        The belief over targets (see the module docstring; ``"auto"`` keeps the grid at two
        coordinates or fewer).
    noiseless : callable (rng) -> Labeller, optional
        A noiseless copy of the person, asked which coordinates each axis speaks of; without
        it a noisy person's axes are taken as coupled.
    particles : int
        Particles of a particle belief (:data:`SLOW_PARTICLES` for a labeller without
        ``sample_levels``).
    inverse_steps : int
        Executions of ``outcome_of`` per phrase, at most, that refine the next execution of a
        factored or particle belief (see ``_aim``); the grid takes the miss once.
    """

    def __init__(
        self,
        make_labeller: Callable[[np.random.Generator], Any],
        grammar,
        space: TaskSpace,
        start: ArrayLike,
        outcome_of: Callable[[np.ndarray], np.ndarray],
        copies: int = 1,
        rng: np.random.Generator | None = None,
        points_per_axis: int | None = None,
        belief: str = "auto",
        noiseless: Callable[[np.random.Generator], Any] | None = None,
        particles: int = 2000,
        inverse_steps: int = 3,
    ) -> None:
        if int(copies) != copies or copies < 1:
            raise ValueError(f"copies must be a positive integer, got {copies!r}")
        self.copies = int(copies)
        self.inverse_steps = int(inverse_steps)
        self.rng = rng if rng is not None else np.random.default_rng(0)
        first = make_labeller(self.rng)
        self._vectorised = hasattr(first, "sample_levels")
        if not self._vectorised:
            self.copies = min(self.copies, SLOW_COPIES)
            if points_per_axis is None:
                points_per_axis = default_points_per_axis(space.dim, SLOW_CALLS // self.copies)
        elif points_per_axis is None and self.copies > 1:
            points_per_axis = default_points_per_axis(
                space.dim, min(MAX_CELLS, NOISY_GRID_DRAWS // self.copies)
            )
        self.labellers = [first] + (
            [] if self._vectorised else [make_labeller(self.rng) for _ in range(self.copies - 1)]
        )
        self.grammar = grammar
        self.space = space
        self.outcome_of = outcome_of
        self.person = PersonLevels(self.labellers, grammar)
        self.belief_kind = self._choose(belief, noiseless)
        if self.belief_kind == "grid":
            self.belief = GridBelief(space, points_per_axis)
        else:
            count = particles if self._vectorised else min(particles, SLOW_PARTICLES)
            if self.belief_kind == "particles" and self.copies > 1:
                self.copies = min(self.copies, PARTICLE_COPIES)
                count = min(count, NOISY_PARTICLES)
            self.belief = make_belief(
                self.belief_kind, space, self.dependence, self.rng, particles=count
            )
        self._tau = space.check(start)
        self._readings: dict[str, tuple[int, ...]] = {}
        # A noiseless person rules a target out (a millionth of its weight is kept, so the
        # belief never empties on a grid too coarse for a thin region); a noisy one makes it
        # less likely by the share of copies that say the phrase, plus half a copy.
        self.smallest = 1e-6 if self.copies == 1 else 0.5 / (self.copies + 1)
        self.history: list[tuple[np.ndarray, str | None]] = []
        self._heard: list[tuple[np.ndarray, np.ndarray]] = []

    def _choose(self, belief: str, noiseless) -> str:
        """The belief's kind, from the person's dependence on the coordinates (asked of a
        noiseless copy) unless two coordinates or a forced grid make asking needless."""
        self.dependence = None
        if belief == "grid" or (belief == "auto" and self.space.dim <= 2):
            return choose_belief(self.space.dim, None, belief)
        probe = noiseless(self.rng) if noiseless is not None else None
        if probe is None and self.copies == 1:
            probe = self.labellers[0]
        if probe is not None:
            self.dependence = axis_dependence(
                PersonLevels([probe], self.grammar), self.space, self.rng
            )
        return choose_belief(self.space.dim, self.dependence, belief)

    def tell(self, taus: np.ndarray, feedback: Sequence[Any]) -> None:
        tau, phrase = self._told(taus, feedback)
        heard = np.array(self._read(phrase))
        result = np.asarray(self.outcome_of(tau), dtype=float)
        if self.belief_kind != "grid":
            self.belief.observe(
                PersonEvidence(self.person, result, heard, self.copies, self.rng, self.smallest)
            )
            self._tau = self._aim(self.belief.mean, tau, result)
            return
        alive = np.flatnonzero(self.belief.log_weights > ALIVE)
        hits = np.zeros(len(alive))
        for chunk in np.array_split(
            np.arange(len(alive)), max(1, len(alive) * self.copies // 200_000)
        ):
            hits[chunk] = self._hits(result, self.belief.points[alive[chunk]], heard)
        self._heard.append((result, heard))
        likelihood = np.full(len(self.belief.points), self.smallest)
        if self.copies == 1:
            likelihood[alive] = np.where(hits > 0, 1.0, self.smallest)
        else:
            likelihood[alive] = (hits + 0.5) / (self.copies + 1)
        self.belief.update(np.log(likelihood))
        if self.copies == 1 and not np.any(hits > 0):
            self._between_grid_points(self.belief.points[alive])
        # The skill may miss what it is asked for: its miss at the execution just seen is taken
        # as its miss at the next (no error for an exact skill such as Ball-Throw's).
        self._tau = self.space.clip(self.belief.mean - (result - tau))

    def _aim(self, goal: np.ndarray, tau: np.ndarray, result: np.ndarray) -> np.ndarray:
        """The execution whose outcome is ``goal``: the skill's miss at ``tau`` taken off, then
        up to :attr:`inverse_steps` fixed-point steps ``τ ← τ − (outcome(τ) − goal)`` through
        ``outcome_of``, each kept only while it brings the outcome closer (a skill whose
        outcome couples the coordinates misses by different amounts at different τ)."""
        aim = self.space.clip(goal - (result - tau))
        best = np.inf
        for _ in range(self.inverse_steps):
            miss = np.asarray(self.outcome_of(aim), dtype=float) - goal
            size = float(np.max(np.abs(miss) / self.space.span))
            if size >= best or size < 1e-3:
                break
            best, aim = size, self.space.clip(aim - miss)
        return aim

    def _between_grid_points(self, last_alive: np.ndarray, draws: int = 4000) -> None:
        """When no grid point is consistent with every phrase, the consistent targets lie
        between grid points (a region thinner than a cell): look for them among points drawn
        around the last consistent ones, and add those that every phrase so far allows."""
        spacing = self.space.span / (self.belief.points_per_axis - 1)
        low = np.maximum(last_alive.min(axis=0) - spacing, self.space.lower)
        high = np.minimum(last_alive.max(axis=0) + spacing, self.space.upper)
        candidates = self.rng.uniform(low, high, size=(draws, self.space.dim))
        consistent = np.ones(draws, dtype=bool)
        for result, heard in self._heard:
            consistent &= self._hits(result, candidates, heard) > 0
        if consistent.any():
            # The grid points were all just told they are inconsistent (weight `smallest`).
            self.belief.extend(
                candidates[consistent], np.full(int(consistent.sum()), -np.log(self.smallest))
            )

    def _hits(self, result: np.ndarray, candidates: np.ndarray, heard: np.ndarray) -> np.ndarray:
        """How many copies of the person say ``heard`` about each candidate target."""
        if self._vectorised:
            said = self.labellers[0].sample_levels(result, candidates, self.copies, self.rng)
            # One comparison per axis: a reduction along the short last axis is slow in numpy.
            same = said[..., 0] == heard[0]
            for axis in range(1, len(heard)):
                same &= said[..., axis] == heard[axis]
            return same.sum(axis=0)
        return np.array(
            [
                sum(
                    self._levels(labeller, result, c) == tuple(heard) for labeller in self.labellers
                )
                for c in candidates
            ],
            dtype=float,
        )

    def _read(self, phrase: str | None) -> tuple[int, ...]:
        if phrase is None:
            return (0,) * len(self.grammar.axes)
        if phrase not in self._readings:
            self._readings[phrase] = tuple(
                int(v) for v in phrase_levels(self.grammar.parse(phrase).vector)
            )
        return self._readings[phrase]

    def _levels(self, labeller, result: np.ndarray, candidate: np.ndarray) -> tuple[int, ...]:
        """The signed levels ``labeller`` gives for ``candidate`` seen from ``result``."""
        if hasattr(labeller, "levels") and hasattr(labeller, "raw"):
            # The raw levels of a labeller that speaks on the paper's scale are its signed levels.
            return tuple(int(v) for v in labeller.raw(labeller.levels(result, candidate)))
        return self._read(labeller.describe(result, candidate))
