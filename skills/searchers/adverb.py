"""Adverb search: a searcher told phrases instead of costs (Spiegel & Konidaris 2022, §3).

The search starts at a random ``τ₀`` and, after each phrase ``l`` about the execution of ``τ``,
moves by the grounding's step::

    τ ← τ + Λ(l, τ)                                    (the paper's update, ``"asg"``)

The plain update oscillates where a learned step is larger than the person's no-adverb zone:
"a little higher" overshoots, "a little lower" overshoots back. ``"halving"`` reads the
history of phrases within the search: when an axis's sign flips, the last step along it
overshot the target, so that axis's share of every later step is halved::

    δ = Λ(l, τ) − Σ_i (1 − s_i) Λ(l_i e_i, τ),   s_i ← s_i / 2 on each sign flip of axis i

where ``Λ(l_i e_i, τ)`` is the step the grounding predicts for the phrase's axis ``i`` alone.
Without a flip every ``s_i = 1`` and the step is the paper's.

``"projected"`` is ``"halving"`` that also reads the axes a phrase leaves out: a person who says
only "a little faster" is content with the height, but a grounding fitted on thirty tuples,
few of which name one axis alone, often moves the height as well. The step is projected onto
the directions of the axes the phrase names::

    d_i = (Λ(|l_i| e_i, τ) − Λ(−|l_i| e_i, τ)) / 2,

(the grounding's own effect of axis ``i``, in range-scaled coordinates), so the silent axes'
coordinates stay put. A phrase naming as many independent axes as τ has coordinates is not
changed by it.

*Quantities.* A phrase that measures an axis ("4 cm to the right") gives a displacement, not a
degree: with the task's map of axes onto coordinates (``coordinates``,
:func:`adverbs.skills.core.measures.axis_coordinates`), the step along that coordinate is the
amount, whatever the update, and the grounding steps the rest::

    δ_j = f_a · amount_a       for the coordinate j that axis a moves (f_a: its factor)

A phrase said after another (an :class:`~adverbs.parsing.reading.Utterance`) is read in that context
("half way back"), as every searcher reads it through ``grammar.parse``.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from adverbs.skills.core.measures import measured_displacement
from adverbs.skills.searchers.told_phrases import PhraseSearch

__all__ = ["AdverbSearch", "UPDATES"]

UPDATES = ("asg", "halving", "projected")
"""The updates an :class:`AdverbSearch` knows, by name."""


class AdverbSearch(PhraseSearch):
    """Ask/tell search over task space told phrases (``feedback = "phrase"``).

    Parameters
    ----------
    grounding : fitted :class:`adverbs.grounding.estimator.AdverbGrounding`
        Λ over ``[τ, l]``: ``step(τ, l)`` keeps ``τ`` in the task space, ``predict(X,
        clip=False)`` gives unclipped steps for many rows; ``low`` and ``high`` bound the
        task space.
    grammar : grammar
        Turns each phrase into its vector (every phrase goes through ``grammar.parse``).
    start : array_like
        τ₀.
    update : {"asg", "halving", "projected"}
        The paper's plain update or one of the updates that read the phrases' history (see
        the module docstring).
    shrink : float
        The factor ``s_i`` is multiplied by on each sign flip (0.5 halves).
    coordinates : sequence, optional
        Per grammar axis, ``(task coordinate index, factor)`` or ``None``
        (:func:`adverbs.skills.core.measures.axis_coordinates`): where an amount steps.
        Without it amounts are not used.
    """

    def __init__(
        self,
        grounding,
        grammar,
        start: ArrayLike,
        update: str = "asg",
        shrink: float = 0.5,
        coordinates: Sequence | None = None,
    ) -> None:
        if update not in UPDATES:
            raise ValueError(f"unknown update {update!r}; known updates: {', '.join(UPDATES)}")
        if not 0.0 < shrink <= 1.0:
            raise ValueError(f"shrink must lie in (0, 1], got {shrink!r}")
        self.grounding = grounding
        self.grammar = grammar
        self.update = update
        self.shrink = float(shrink)
        self._tau = np.array(start, dtype=float)
        n_axes = len(grammar.axes)
        self.scale = np.ones(n_axes)
        self._last_sign = np.zeros(n_axes)
        self.corrections = 0
        self.history: list[tuple[np.ndarray, str | None]] = []
        self.coordinates = None if coordinates is None else tuple(coordinates)
        self.last_reading = None

    def tell(self, taus: np.ndarray, feedback: Sequence[Any]) -> None:
        """Take the phrase about the asked execution (``None``: nothing to say, stay put)."""
        tau, phrase = self._told(taus, feedback)
        if phrase is None:
            return
        reading = self.grammar.parse(phrase)
        self.corrections += 1
        self.last_reading = reading
        delta = self.step(tau, reading.vector)
        if self.coordinates is not None:
            moved = measured_displacement(reading.amounts, self.coordinates)
            if moved:
                delta = delta.copy()
                for index, value in moved.items():
                    delta[index] = value
                delta = self._clipped(tau, delta)
        self._tau = tau + delta

    def _clipped(self, tau: np.ndarray, delta: np.ndarray) -> np.ndarray:
        lower = getattr(self.grounding, "low", None)
        upper = getattr(self.grounding, "high", None)
        if lower is None and upper is None:
            return delta
        lo = -np.inf if lower is None else np.asarray(lower, dtype=float)
        hi = np.inf if upper is None else np.asarray(upper, dtype=float)
        return np.clip(tau + delta, lo, hi) - tau

    def step(self, tau: np.ndarray, vector: np.ndarray) -> np.ndarray:
        """The step for one phrase vector at ``tau`` under this search's update."""
        if self.update == "asg":
            return self.grounding.step(tau, vector)
        sign = np.sign(vector)
        flipped = (sign != 0) & (self._last_sign != 0) & (sign != self._last_sign)
        self.scale[flipped] *= self.shrink
        self._last_sign = np.where(sign != 0, sign, self._last_sign)
        named = np.flatnonzero(sign != 0)
        shrunk = [axis for axis in named if self.scale[axis] < 1.0]
        # One batch for the grounding: the phrase, each shrunk axis alone, and (projected)
        # each named axis at plus and minus its degree.
        phrases = [vector]
        for axis in shrunk:
            alone = np.zeros_like(vector)
            alone[axis] = vector[axis]
            phrases.append(alone)
        if self.update == "projected":
            for axis in named:
                unit = np.zeros_like(vector)
                unit[axis] = abs(vector[axis])
                phrases.extend([unit, -unit])
        rows = np.hstack([np.tile(tau, (len(phrases), 1)), np.array(phrases)])
        steps = self.grounding.predict(rows, clip=False)
        delta = steps[0].copy()
        for k, axis in enumerate(shrunk, start=1):
            delta -= (1.0 - self.scale[axis]) * steps[k]
        lower = getattr(self.grounding, "low", None)
        upper = getattr(self.grounding, "high", None)
        if self.update == "projected":
            effects = steps[1 + len(shrunk) :]
            directions = 0.5 * (effects[0::2] - effects[1::2])
            delta = _project(delta, directions, lower, upper)
        return self._clipped(tau, delta)


def _project(delta: np.ndarray, directions: np.ndarray, lower, upper) -> np.ndarray:
    """``delta`` projected onto the span of ``directions`` (rows), in range-scaled coordinates."""
    if len(directions) == 0:
        return delta
    scale = np.ones_like(delta)
    if lower is not None and upper is not None:
        scale = np.asarray(upper, dtype=float) - np.asarray(lower, dtype=float)
    basis = (directions / scale).T
    if np.linalg.matrix_rank(basis) >= delta.size:
        return delta
    coefficients, *_ = np.linalg.lstsq(basis, delta / scale, rcond=None)
    return (basis @ coefficients) * scale
