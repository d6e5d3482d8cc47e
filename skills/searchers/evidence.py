"""What a phrase is evidence of: the observation model of the searches that hold a belief.

A phrase said about the execution of ``τ_k`` is an :class:`Observation`: the signed level on
every axis, and (where a phrase carries them) measured amounts. The person speaks per axis, so
its likelihood at a candidate target ``c`` is a sum over axes of terms that see ``c`` only
through the displacement along each axis,

    u_a = w_a · (c − τ_k)            (unit-box coordinates; ``w_a`` the axis's direction)

    log p(obs | τ_k, c) = Σ_a Σ_t ℓ_t(u; τ_k, obs)_a

where every term ``ℓ_t`` is a function ``(displacements (m, axes), execution (n,),
observation) -> (m, axes)`` of log-likelihoods. The beliefs
(:mod:`~adverbs.skills.searchers.beliefs`) evaluate the terms wherever they need them: at grid
cells, at particles, on one 1-D grid per axis. Two terms ship:

:class:`LevelTerm`
    the level model's ``P(s_a | τ_k, u_a)`` (:mod:`~adverbs.skills.searchers.levels`), floored,
    ``log((1 − η) P + η / 7)``, so that no phrase zeroes a region (Spiegel & Konidaris 2022's
    scale of seven signed levels);
:func:`amount_log_likelihood`
    a measured amount along an axis ("4 cm further right", given range-scaled as ``m_a``) read
    as a precise observation of ``u_a`` with a relative error ``r``:
    ``log N(u_a; m_a, (r |m_a| + σ₀)²)``; axes without an amount add nothing.

A new kind of evidence is one more such function in :attr:`ObservationModel.terms`.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from adverbs.skills.core.protocols import TaskSpace
from adverbs.skills.searchers.levels import LEVELS

__all__ = [
    "Observation",
    "LevelTerm",
    "amount_log_likelihood",
    "ObservationModel",
    "AxisEvidence",
    "Term",
]

Term = Callable[[np.ndarray, np.ndarray, "Observation"], np.ndarray]
"""``(displacements (m, axes), execution (n,) on the unit box, observation) -> (m, axes)``."""


@dataclass(frozen=True)
class Observation:
    """What one phrase says about the execution it follows.

    Attributes
    ----------
    levels : tuple of int
        The signed level ``-3..3`` on every axis (0: nothing said).
    amounts : tuple of float, optional
        A measured displacement along each axis, range-scaled (NaN where the phrase gives
        none); ``None`` when it gives none at all.
    """

    levels: tuple[int, ...]
    amounts: tuple[float, ...] | None = field(default=None)


@dataclass(frozen=True)
class LevelTerm:
    """The level model's likelihood of the heard levels, floored by ``floor`` (``η``)."""

    model: Any
    floor: float = 1e-3

    def __call__(self, u: np.ndarray, execution: np.ndarray, obs: Observation) -> np.ndarray:
        said = self.model.axis_log_proba(execution, u, np.asarray(obs.levels))
        return np.log((1.0 - self.floor) * np.exp(said) + self.floor / len(LEVELS))


def amount_log_likelihood(
    u: np.ndarray,
    execution: np.ndarray,
    obs: Observation,
    relative_error: float = 0.15,
    smallest_error: float = 0.005,
) -> np.ndarray:
    """``log N(u_a; m_a, (r |m_a| + σ₀)²)`` on every axis with a measured amount ``m_a``.

    Parameters
    ----------
    u : ndarray, shape (m, axes)
        Displacements along the axes from the execution to each candidate target.
    execution : ndarray, shape (n,)
        Unused: an amount is measured from the execution, whatever it was.
    obs : Observation
        ``obs.amounts`` range-scaled; NaN or ``None`` where nothing was measured.
    relative_error : float
        ``r``: a person estimates a displacement within 10–20 % of its size.
    smallest_error : float
        ``σ₀``: a floor of the error (range-scaled), so that "no distance at all" is no
        singular observation.
    """
    out = np.zeros(np.shape(u))
    if obs.amounts is None:
        return out
    amounts = np.asarray(obs.amounts, dtype=float)
    measured = np.isfinite(amounts)
    sigma = relative_error * np.abs(amounts[measured]) + smallest_error
    z = (u[:, measured] - amounts[measured]) / sigma
    out[:, measured] = -0.5 * z**2 - np.log(sigma * np.sqrt(2 * np.pi))
    return out


@dataclass(frozen=True)
class ObservationModel:
    """The axes' directions and the terms that make up a phrase's likelihood.

    Attributes
    ----------
    directions : ndarray, shape (axes, n)
        ``w_a`` in unit-box coordinates (the level model's ``directions_``).
    terms : tuple of Term
    """

    directions: np.ndarray
    terms: tuple[Term, ...]

    @classmethod
    def from_level_model(cls, model, floor: float = 1e-3, extra: Sequence[Term] = ()):
        """The level model's term (and any ``extra`` ones) along the model's directions."""
        return cls(np.asarray(model.directions_, dtype=float), (LevelTerm(model, floor), *extra))

    def dependence(self) -> np.ndarray:
        """Which coordinates each axis's evidence depends on: shape ``(axes, n)``, boolean."""
        return np.abs(self.directions) > 1e-12

    def evidence(self, space: TaskSpace, execution: np.ndarray, obs: Observation):
        """The evidence of ``obs`` heard about the execution of ``execution`` (task space)."""
        return AxisEvidence(self, space, space.to_unit(execution), obs)


class AxisEvidence:
    """One observation's log-likelihood wherever a belief asks for it.

    ``evidence(points, groups)`` gives, for task-space ``points`` (shape ``(m, n)``), the
    log-likelihood of the axes of each group: shape ``(m, len(groups))``; with ``groups``
    None, of every axis: shape ``(m,)``. The particle belief
    reads the same evidence through :meth:`axis_log_likelihood` on the axes' projections
    ``z = p @ directions.T`` of unit-box points ``p`` (one table per axis).
    """

    def __init__(self, model: ObservationModel, space: TaskSpace, execution_unit, obs) -> None:
        self.model = model
        self.space = space
        self.execution = np.asarray(execution_unit, dtype=float)
        self.observation = obs
        self.directions = model.directions
        self.offsets = model.directions @ self.execution

    def axis_log_likelihood(self, z: np.ndarray) -> np.ndarray:
        """Per-axis log-likelihoods at projections ``z`` (shape ``(m, axes)``)."""
        u = np.asarray(z, dtype=float) - self.offsets
        total = np.zeros(u.shape)
        for term in self.model.terms:
            total += term(u, self.execution, self.observation)
        return total

    def __call__(self, points: np.ndarray, groups: Sequence[Sequence[int]] | None = None):
        z = self.space.to_unit(np.atleast_2d(points)) @ self.directions.T
        per_axis = self.axis_log_likelihood(z)
        if groups is None:
            return per_axis.sum(axis=1)
        return np.stack([per_axis[:, list(g)].sum(axis=1) for g in groups], axis=1)
