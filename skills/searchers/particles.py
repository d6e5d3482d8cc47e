"""A sampled belief over the target: sequential Monte Carlo with tempering and MCMC moves.

Where the person's axes mix the coordinates (or the skill's outcome does), the posterior does
not factorise, and a grid over ``n`` coordinates costs ``points ** n`` cells. ``N`` particles
``c_i`` on the unit box hold it instead, with equal weights after every phrase. A phrase of
log-likelihood ``ℓ(c)`` is folded in by adaptive tempering (Del Moral, Doucet & Jasra 2006):

    π_β(c) ∝ π_{k−1}(c) exp(β ℓ(c)),    0 = β_0 < β_1 < ... < β_J = 1,

each ``β_{j+1}`` found by bisection so that the effective sample size of the incremental
weights ``exp((β_{j+1} − β_j) ℓ)`` is a half of ``N``. After each step the particles are
resampled (systematic resampling) and moved by random-walk Metropolis steps that leave
``π_{β_{j+1}}`` invariant: the proposal's covariance is the particles' own times ``s²``, with
``s`` adapted towards a quarter of the moves accepted, and a proposal that leaves the box is
reflected back into it (the reflected proposal stays symmetric). The jitter that keeps the
particles apart thus respects every phrase heard; a phrase as unlikely as can be only takes
more tempering steps, and the belief never empties.

Evaluating ``π`` at a proposal needs every phrase so far. Evidence along axes (a log-likelihood
that depends on ``c`` only through each axis's projection ``z_a = w_a · c``,
:class:`~adverbs.skills.searchers.evidence.AxisEvidence`) is tabulated once per phrase on a
fine 1-D grid per axis and summed into one table per axis, ``log π(c) = Σ_a F_a(w_a · c)``:
one look-up per axis, whatever the number of phrases. Any other evidence (the oracle's
person) is kept and evaluated at the proposals.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from adverbs.skills.core.protocols import TaskSpace

__all__ = [
    "ParticleBelief",
    "effective_sample_size",
    "systematic_resample",
    "next_temperature",
    "reflect",
    "AxisTables",
]

MAX_STEPS = 60
"""Tempering steps per phrase at most; the last one goes straight to ``β = 1``."""


def effective_sample_size(log_weights: np.ndarray) -> float:
    """``(Σ w)² / Σ w²`` of weights given as logarithms."""
    w = np.exp(log_weights - np.max(log_weights))
    return float(w.sum() ** 2 / (w @ w))


def systematic_resample(log_weights: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """Indices of ``N`` draws from the weights by systematic resampling (one uniform draw)."""
    w = np.exp(log_weights - np.max(log_weights))
    cumulative = np.cumsum(w / w.sum())
    cumulative[-1] = 1.0
    n = len(w)
    return np.searchsorted(cumulative, (rng.random() + np.arange(n)) / n)


def next_temperature(
    log_likelihood: np.ndarray, beta: float, fraction: float = 0.5, iterations: int = 14
) -> float:
    """The largest ``β' ∈ (β, 1]`` whose incremental weights ``exp((β' − β) ℓ)`` keep an
    effective sample size of at least ``fraction · N`` (bisection)."""
    target = fraction * len(log_likelihood)
    if effective_sample_size((1.0 - beta) * log_likelihood) >= target:
        return 1.0
    low, high = 0.0, 1.0 - beta
    for _ in range(iterations):
        middle = 0.5 * (low + high)
        if effective_sample_size(middle * log_likelihood) >= target:
            low = middle
        else:
            high = middle
    return beta + max(low, 1e-6 * (1.0 - beta))


def reflect(points: np.ndarray) -> np.ndarray:
    """Points folded back into the unit box at its faces (then clipped, for long jumps)."""
    points = np.abs(points)
    points = np.where(points > 1.0, 2.0 - points, points)
    return np.clip(points, 0.0, 1.0)


class AxisTables:
    """Log-likelihood tables along each axis's projection ``z_a = w_a · c`` of the unit box.

    Parameters
    ----------
    directions : ndarray, shape (axes, n)
    points : int
        Grid points per axis over the range of ``z_a`` on the box.
    """

    def __init__(self, directions: np.ndarray, points: int = 1025) -> None:
        self.directions = np.asarray(directions, dtype=float)
        self.low = np.minimum(self.directions, 0.0).sum(axis=1)
        high = np.maximum(self.directions, 0.0).sum(axis=1)
        self.step = np.maximum(high - self.low, 1e-12) / (points - 1)
        self.grid = self.low[None, :] + np.arange(points)[:, None] * self.step[None, :]
        self.values = np.zeros((len(self.directions), points))

    def matches(self, directions: np.ndarray) -> bool:
        return directions.shape == self.directions.shape and np.allclose(
            directions, self.directions, atol=1e-12
        )

    def tabulate(self, axis_log_likelihood: Callable[[np.ndarray], np.ndarray]) -> np.ndarray:
        """One observation's per-axis log-likelihood on the grid: shape ``(axes, points)``."""
        return np.asarray(axis_log_likelihood(self.grid), dtype=float).T

    def lookup(self, table: np.ndarray, points: np.ndarray) -> np.ndarray:
        """``Σ_a table_a(w_a · c)`` at unit-box ``points`` (linear interpolation); a stack of
        tables (shape ``(k, axes, points)``) gives one sum per table, shape ``(k, m)``."""
        stacked = table.reshape((-1, *table.shape[-2:]))
        k, axes, size = stacked.shape
        position = (points @ self.directions.T - self.low) / self.step
        index = np.clip(position.astype(int), 0, size - 2)
        frac = np.clip(position - index, 0.0, 1.0)
        flat = index + (np.arange(axes) * size)[None, :]
        out = np.empty((k, len(points)))
        for i in range(k):
            values = stacked[i].ravel()
            left = values.take(flat)
            out[i] = (left + frac * (values.take(flat + 1) - left)).sum(axis=1)
        return out if table.ndim == 3 else out[0]


class ParticleBelief:
    """Particles over the task space, folded with each phrase by tempered SMC.

    Parameters
    ----------
    space : TaskSpace
    count : int
        ``N``, the number of particles.
    rng : numpy.random.Generator
        Every draw (the prior's particles, resampling, moves); the same stream gives the same
        belief.
    moves : int
        Random-walk Metropolis steps after each tempering step.

    Attributes
    ----------
    unit : ndarray, shape (N, n)
        The particles on the unit box.
    """

    def __init__(
        self,
        space: TaskSpace,
        count: int = 2000,
        rng: np.random.Generator | None = None,
        moves: int = 3,
    ) -> None:
        if int(count) != count or count < 2:
            raise ValueError(f"a particle belief needs at least 2 particles, got {count!r}")
        if int(moves) != moves or moves < 0:
            raise ValueError(f"moves must be a non-negative integer, got {moves!r}")
        self.space = space
        self.rng = rng if rng is not None else np.random.default_rng(0)
        self.moves = int(moves)
        self.unit = self.rng.random((int(count), space.dim))
        self.tables: AxisTables | None = None
        self._table: np.ndarray | None = None
        self._at_table = np.zeros(int(count))
        self._others: list = []
        self._at_others = np.zeros((int(count), 0))
        self.scale = 2.38 / np.sqrt(space.dim)
        self.steps: list[int] = []

    @property
    def points(self) -> np.ndarray:
        """The particles in task-space units."""
        return self.space.from_unit(self.unit)

    @property
    def weights(self) -> np.ndarray:
        return np.full(len(self.unit), 1.0 / len(self.unit))

    @property
    def mean(self) -> np.ndarray:
        return self.space.from_unit(self.unit.mean(axis=0))

    def covariance(self) -> np.ndarray:
        return np.cov(self.points, rowvar=False).reshape(self.space.dim, self.space.dim)

    def draw(self, count: int, rng: np.random.Generator) -> np.ndarray:
        return self.points[rng.choice(len(self.unit), size=count)]

    @property
    def log_target(self) -> np.ndarray:
        """``log π`` (unnormalised) at the particles."""
        return self._at_table + self._at_others.sum(axis=1)

    def _new(self, evidence):
        """The new phrase's log-likelihood as a function of unit-box points, and its table."""
        directions = getattr(evidence, "directions", None)
        if hasattr(evidence, "axis_log_likelihood") and directions is not None:
            if self.tables is None:
                self.tables = AxisTables(directions)
            if self.tables.matches(np.asarray(directions)):
                table = self.tables.tabulate(evidence.axis_log_likelihood)
                tables = self.tables
                return (lambda unit: tables.lookup(table, unit)), table
        return (lambda unit: np.asarray(evidence(self.space.from_unit(unit), None))), None

    def observe(self, evidence) -> None:
        """Fold in one observation: ``evidence(points)`` its log-likelihood at task-space
        points (an :class:`~adverbs.skills.searchers.evidence.AxisEvidence` is tabulated)."""
        new, table = self._new(evidence)
        log_likelihood = new(self.unit)
        if not np.all(np.isfinite(log_likelihood)):
            raise ValueError("log-likelihoods must be finite (floor the probabilities)")
        beta, steps = 0.0, 0
        while beta < 1.0:
            steps += 1
            following = 1.0 if steps >= MAX_STEPS else next_temperature(log_likelihood, beta)
            chosen = systematic_resample((following - beta) * log_likelihood, self.rng)
            self.unit = self.unit[chosen]
            self._at_table = self._at_table[chosen]
            self._at_others = self._at_others[chosen]
            log_likelihood = log_likelihood[chosen]
            beta = following
            log_likelihood = self._move(new, table, beta, log_likelihood)
        self.steps.append(steps)
        if table is not None:
            self._table = table if self._table is None else self._table + table
            self._at_table = self._at_table + log_likelihood
        else:
            self._others.append(evidence)
            self._at_others = np.column_stack([self._at_others, log_likelihood])

    def _move(self, new, table, beta: float, log_likelihood: np.ndarray) -> np.ndarray:
        """Random-walk Metropolis steps leaving ``π_{k−1} exp(β ℓ)`` invariant; returns ``ℓ``
        at the moved particles.

        Untabulated evidence is evaluated newest first, and only at proposals that may still
        be accepted: an evidence with an ``upper`` bound on its log-likelihood bounds what the
        rest can add, so a proposal already below the acceptance draw is rejected unasked
        (the same decisions as evaluating everything, at a fraction of the person's calls).
        """
        n = self.space.dim
        cov = np.cov(self.unit, rowvar=False).reshape(n, n) + 1e-12 * np.eye(n)
        root = np.linalg.cholesky(cov)
        uppers = np.array([getattr(e, "upper", np.inf) for e in self._others])
        for _ in range(self.moves):
            step = self.rng.standard_normal(self.unit.shape) @ (root.T * self.scale)
            proposal = reflect(self.unit + step)
            threshold = np.log(self.rng.random(len(proposal)))
            at_table, fresh = self._tabled(proposal, new, table)
            ratio = (at_table - self._at_table) + beta * (fresh - log_likelihood)
            room = (uppers[None, :] - self._at_others).sum(axis=1) if len(uppers) else 0.0
            at_others = self._at_others.copy()
            alive = np.flatnonzero(ratio + room >= threshold)
            for k in reversed(range(len(self._others))):
                if not len(alive):
                    break
                value = np.asarray(self._others[k](self.space.from_unit(proposal[alive]), None))
                at_others[alive, k] = value
                ratio[alive] += value - self._at_others[alive, k]
                room = room - (uppers[k] - self._at_others[:, k])
                alive = alive[ratio[alive] + room[alive] >= threshold[alive]]
            accept = np.zeros(len(proposal), dtype=bool)
            accept[alive] = True
            self.unit[accept] = proposal[accept]
            self._at_table[accept] = at_table[accept]
            self._at_others[accept] = at_others[accept]
            log_likelihood = np.where(accept, fresh, log_likelihood)
            # Robbins-Monro towards a quarter accepted; the scale of a step is fixed before it.
            self.scale = float(np.clip(self.scale * np.exp(accept.mean() - 0.25), 1e-3, 3.0))
        return log_likelihood

    def _tabled(self, unit: np.ndarray, new, table) -> tuple[np.ndarray, np.ndarray]:
        """The tables' sum and the new phrase's log-likelihood at unit-box points (one look-up
        of both when the new phrase is tabulated too)."""
        if self.tables is None or self._table is None:
            return np.zeros(len(unit)), new(unit)
        if table is None:
            return self.tables.lookup(self._table, unit), new(unit)
        both = self.tables.lookup(np.stack([self._table, table]), unit)
        return both[0], both[1]
