"""The simulated person as the oracle asks them: levels at many candidate targets, which
coordinates each axis speaks of, and a phrase's evidence at candidate targets.

The oracle knows the person: it asks the task's own labeller what it would say about the
execution just seen for candidate targets. A labeller with ``sample_levels`` answers many
candidates (and many draws of its noise) at once; one with ``levels`` and ``raw``, or only
``describe`` (whose phrases go through the grammar), is asked one candidate and one copy at a
time (:class:`PersonLevels` hides the difference).

:func:`axis_dependence` finds which coordinates of the target each axis's level depends on by
asking a noiseless copy of the person about random pairs while one coordinate of the target at
a time sweeps its range: an axis whose level changes with a coordinate depends on it. This is
what tells the oracle whether its belief may factorise
(:func:`adverbs.skills.searchers.beliefs.choose_belief`).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from adverbs.skills.core.protocols import TaskSpace
from adverbs.skills.searchers.levels import phrase_levels

__all__ = ["PersonLevels", "PersonEvidence", "axis_dependence"]


class PersonLevels:
    """``levels(first, seconds, copies, rng) -> (copies, m, axes)``: what copies of the person
    say about each of ``seconds`` seen after ``first``, in the grammar's axis order.

    Parameters
    ----------
    labellers : sequence of Labeller
        The person: one labeller with ``sample_levels`` (it draws its own copies), or one
        labeller per copy otherwise.
    grammar : grammar
        Reads ``describe``'s phrases.
    """

    def __init__(self, labellers: Sequence, grammar) -> None:
        self.labellers = list(labellers)
        self.grammar = grammar
        self.vectorised = hasattr(self.labellers[0], "sample_levels")
        self.calls = 0
        self._readings: dict[str | None, tuple[int, ...]] = {}

    def read(self, phrase: str | None) -> tuple[int, ...]:
        """The signed levels of a phrase (``None``: nothing said), parsed once per phrase."""
        if phrase not in self._readings:
            self._readings[phrase] = (
                (0,) * len(self.grammar.axes)
                if phrase is None
                else tuple(int(v) for v in phrase_levels(self.grammar.parse(phrase).vector))
            )
        return self._readings[phrase]

    def __call__(self, first, seconds, copies: int, rng: np.random.Generator) -> np.ndarray:
        seconds = np.atleast_2d(np.asarray(seconds, dtype=float))
        if self.vectorised:
            self.calls += len(seconds) * copies
            return np.asarray(self.labellers[0].sample_levels(first, seconds, copies, rng))
        people = self.labellers[:copies]
        self.calls += len(seconds) * len(people)
        return np.array([[self._one(person, first, c) for c in seconds] for person in people])

    def _one(self, labeller, first, candidate) -> tuple[int, ...]:
        if hasattr(labeller, "levels") and hasattr(labeller, "raw"):
            # The raw levels of a labeller that speaks on the paper's scale are its signed levels.
            return tuple(int(v) for v in labeller.raw(labeller.levels(first, candidate)))
        return self.read(labeller.describe(first, candidate))


def axis_dependence(
    levels: Callable, space: TaskSpace, rng: np.random.Generator, pairs: int = 12, values: int = 9
) -> np.ndarray:
    """Which target coordinates each axis's level depends on: ``(axes, n)`` booleans.

    For ``pairs`` random pairs ``(first, second)``, each coordinate of ``second`` in turn takes
    ``values`` values across its range; axis ``a`` depends on coordinate ``c`` when its level
    changes with it. ``levels`` is a noiseless person's (:class:`PersonLevels`).
    """
    n = space.dim
    dependence = None
    for _ in range(pairs):
        first, second = space.sample(rng), space.sample(rng)
        sweep = np.linspace(space.lower, space.upper, values)
        candidates = np.repeat(second[None, :], n * values + 1, axis=0)
        for c in range(n):
            candidates[1 + c * values : 1 + (c + 1) * values, c] = sweep[:, c]
        said = np.asarray(levels(first, candidates, 1, rng))[0]
        if dependence is None:
            dependence = np.zeros((said.shape[1], n), dtype=bool)
        for c in range(n):
            block = said[1 + c * values : 1 + (c + 1) * values]
            dependence[:, c] |= np.any(block != said[0], axis=0)
    assert dependence is not None
    return dependence


class PersonEvidence:
    """A heard phrase's evidence at candidate targets, from copies of the person.

    Each axis counts apart, so a candidate wrong on more axes is less likely still: with one
    copy (a noiseless person) an axis that the person would have said otherwise costs a factor
    ``smallest``; with several, an axis's likelihood is the share of copies that say its heard
    level, plus half a copy, ``(hits_a + ½) / (copies + 1)``. (A phrase of many axes is rarely
    said whole by any copy of a noisy person; its axes one by one are.) No log-likelihood
    exceeds ``upper`` = 0.
    """

    upper = 0.0

    def __init__(self, levels, result, heard, copies: int, rng, smallest: float) -> None:
        self.levels = levels
        self.result = np.asarray(result, dtype=float)
        self.heard = np.asarray(heard, dtype=int)
        self.copies = int(copies)
        self.rng = rng
        self.log_smallest = float(np.log(smallest))

    def __call__(self, points: np.ndarray, groups=None) -> np.ndarray:
        said = self.levels(self.result, points, self.copies, self.rng)
        wanted = [np.arange(len(self.heard))] if groups is None else [list(g) for g in groups]
        if self.copies == 1:
            per_axis = self.log_smallest * (said[0] != self.heard)
        else:
            hits = (said == self.heard).sum(axis=0)
            per_axis = np.log((hits + 0.5) / (self.copies + 1))
        columns = [per_axis[:, group].sum(axis=1) for group in wanted]
        out = np.stack(columns, axis=1)
        return out[:, 0] if groups is None else out
