"""Which belief over the target a search holds, chosen from the task or forced by the user.

Three beliefs hold ``p(τ* | phrases)``, all updated by the same evidence
(:mod:`~adverbs.skills.searchers.evidence`) and read through their ``mean``:

``grid``
    weights on a regular grid of the whole box (:mod:`~adverbs.skills.searchers.grid`), exact
    up to its resolution; ``points ** n`` cells, 158 per coordinate at ``n = 2``, 29 at ``n = 3``;
``factored``
    a product of small grids, one per block of coordinates that the axes' evidence ties
    together (:mod:`~adverbs.skills.searchers.factored`); exact when the evidence factorises,
    as it does when every axis speaks of one coordinate; cost linear in the blocks;
``particles``
    tempered sequential Monte Carlo (:mod:`~adverbs.skills.searchers.particles`), for any
    evidence; a fixed number of particles whatever ``n``.

``auto`` picks from the task's dimension ``n`` and the *dependence* of the axes on the
coordinates (which coordinates each axis's evidence depends on: the level model's axis
directions for the posterior search, the person's answers when one coordinate at a time is
changed for the oracle):

1. ``n ≤ 2``: the grid (exact and cheap; both shipped tasks);
2. the axes leave blocks of at most two coordinates: factored;
3. ``n ≤ 3``: the grid;
4. otherwise: particles.
"""

from __future__ import annotations

import numpy as np

from adverbs.skills.core.protocols import TaskSpace
from adverbs.skills.searchers.factored import FactoredBelief, blocks_of
from adverbs.skills.searchers.grid import GridBelief
from adverbs.skills.searchers.particles import ParticleBelief

__all__ = ["BELIEFS", "choose_belief", "make_belief", "BeliefChoiceError"]

BELIEFS = ("auto", "grid", "factored", "particles")
LARGEST_FACTORED_BLOCK = 2
"""Coordinates a block of an automatically chosen factored belief holds at most."""


class BeliefChoiceError(ValueError):
    """A belief that cannot hold this task's evidence was asked for (the message says why)."""


def _dependence(dim: int, dependence) -> np.ndarray | None:
    if dependence is None:
        return None
    dependence = np.asarray(dependence, dtype=bool)
    if dependence.ndim != 2 or dependence.shape[1] != dim:
        raise ValueError(f"a dependence matrix has one column per coordinate ({dim})")
    return dependence


def choose_belief(dim: int, dependence=None, requested: str = "auto") -> str:
    """The belief for a task of ``dim`` coordinates whose axes depend on the coordinates as
    ``dependence`` says (``(axes, dim)`` booleans; None: unknown, taken as all coupled).

    ``requested`` other than ``"auto"`` is honoured, but a factored belief is refused when the
    axes couple more coordinates than a block's grid holds.
    """
    if requested not in BELIEFS:
        raise BeliefChoiceError(f"unknown belief {requested!r}; known: {', '.join(BELIEFS)}")
    dependence = _dependence(dim, dependence)
    largest = dim if dependence is None else _largest_block(dependence)
    if requested == "factored" and largest > 3:
        raise BeliefChoiceError(
            f"a factored belief needs axes that each speak of few coordinates; here they tie "
            f"{largest} coordinates together: use 'particles' (or 'grid' for 3 or fewer)"
        )
    if requested != "auto":
        return requested
    if dim <= 2:
        return "grid"
    if largest <= LARGEST_FACTORED_BLOCK:
        return "factored"
    return "grid" if dim <= 3 else "particles"


def _largest_block(dependence: np.ndarray) -> int:
    return max((len(b.coordinates) for b in blocks_of(dependence)), default=0)


def make_belief(
    kind: str,
    space: TaskSpace,
    dependence=None,
    rng: np.random.Generator | None = None,
    points_per_axis: int | None = None,
    particles: int = 2000,
):
    """A fresh belief of ``kind`` (``"grid"``, ``"factored"`` or ``"particles"``; ``"auto"``
    chooses with :func:`choose_belief`), uniform over ``space``."""
    dependence = _dependence(space.dim, dependence)
    kind = choose_belief(space.dim, dependence, kind)
    if kind == "grid":
        return GridBelief(space, points_per_axis)
    if kind == "factored":
        if dependence is None:
            dependence = np.ones((1, space.dim), dtype=bool)
        return FactoredBelief(space, blocks_of(dependence))
    return ParticleBelief(space, particles, rng if rng is not None else np.random.default_rng(0))
