"""A belief over the hidden target τ* held as weights on a regular grid of the task space.

Both shipped tasks have 2-D task spaces, where a grid is exact enough and cheap: 151 × 151
cells cost about a millisecond per phrase for a vectorised likelihood. The cost is the number
of cells, ``points ** n`` for ``n`` coordinates, so a grid serves up to three or four
coordinates (31⁴ ≈ 10⁶ cells); beyond that a particle set (sequential importance resampling
with a small jitter) holds the same belief in a fixed number of points, and the searchers that
use this module only need its ``points``, ``update`` and ``weights``.

Weights are kept as logarithms and renormalised after every update, so a long run of unlikely
phrases never underflows to an empty or NaN belief.
"""

from __future__ import annotations

import numpy as np

from adverbs.skills.core.protocols import TaskSpace

__all__ = ["GridBelief", "grid_points", "default_points_per_axis", "log_normalise"]

MAX_CELLS = 25_000
"""Cells a default grid holds at most, whatever the number of coordinates."""


def default_points_per_axis(dim: int, max_cells: int = MAX_CELLS) -> int:
    """Points per coordinate so that the grid holds at most ``max_cells`` cells (at least 5)."""
    if dim < 1:
        raise ValueError(f"a task space has at least one coordinate, got {dim}")
    return max(5, int(np.floor(max_cells ** (1.0 / dim) + 1e-9)))


def log_normalise(log_weights: np.ndarray) -> np.ndarray:
    """Log weights shifted so that the largest is 0 (the same belief, never underflowing)."""
    return log_weights - log_weights.max()


def grid_points(space: TaskSpace, points_per_axis: int) -> np.ndarray:
    """Every point of a regular grid spanning the box, bounds included: shape ``(points**n, n)``."""
    if int(points_per_axis) != points_per_axis or points_per_axis < 2:
        raise ValueError(f"a grid needs at least 2 points per axis, got {points_per_axis!r}")
    axes = [np.linspace(lo, hi, int(points_per_axis)) for lo, hi in zip(space.low, space.high)]
    mesh = np.meshgrid(*axes, indexing="ij")
    return np.stack([m.ravel() for m in mesh], axis=1)


class GridBelief:
    """Weights over grid points of a task space, updated by log-likelihoods.

    Parameters
    ----------
    space : TaskSpace
        The box the grid spans; the prior is uniform over it (the experiments draw the target
        uniformly).
    points_per_axis : int, optional
        Default: as many as fit in :data:`MAX_CELLS` cells.

    Attributes
    ----------
    points : ndarray, shape (cells, n)
        The grid points in task-space coordinates.
    log_weights : ndarray, shape (cells,)
        Unnormalised log weights, the largest always 0.
    """

    def __init__(self, space: TaskSpace, points_per_axis: int | None = None) -> None:
        self.space = space
        per_axis = (
            default_points_per_axis(space.dim) if points_per_axis is None else points_per_axis
        )
        self.points_per_axis = int(per_axis)
        self.points = grid_points(space, self.points_per_axis)
        self.log_weights = np.zeros(len(self.points))

    def update(self, log_likelihood: np.ndarray) -> None:
        """Multiply the weights by ``exp(log_likelihood)`` (one value per grid point).

        Non-finite values are refused: a likelihood model must floor its probabilities, so
        that no phrase can empty the belief.
        """
        log_likelihood = np.asarray(log_likelihood, dtype=float)
        if log_likelihood.shape != self.log_weights.shape:
            raise ValueError(
                f"one log-likelihood per grid point ({self.log_weights.shape}), "
                f"got shape {log_likelihood.shape}"
            )
        if not np.all(np.isfinite(log_likelihood)):
            raise ValueError("log-likelihoods must be finite (floor the probabilities)")
        self.log_weights = log_normalise(self.log_weights + log_likelihood)

    def observe(self, evidence) -> None:
        """Fold in one observation: ``evidence(points)`` gives its log-likelihood at points."""
        self.update(evidence(self.points, None))

    def marginal(self, coordinate: int) -> tuple[np.ndarray, np.ndarray]:
        """The grid values of one coordinate and the posterior's weights on them."""
        values, where = np.unique(self.points[:, coordinate], return_inverse=True)
        return values, np.bincount(where, weights=self.weights)

    def extend(self, points: np.ndarray, log_weights: np.ndarray) -> None:
        """Add points (inside the box) with their log weights, relative to the current ones."""
        points = np.atleast_2d(np.asarray(points, dtype=float))
        log_weights = np.asarray(log_weights, dtype=float).reshape(len(points))
        if points.shape[1] != self.points.shape[1] or not np.all(np.isfinite(log_weights)):
            raise ValueError("new points need the grid's coordinates and finite log weights")
        self.points = np.vstack([self.points, points])
        self.log_weights = log_normalise(np.concatenate([self.log_weights, log_weights]))

    @property
    def weights(self) -> np.ndarray:
        """Normalised weights, summing to 1."""
        w = np.exp(self.log_weights)
        return w / w.sum()

    @property
    def mean(self) -> np.ndarray:
        """The posterior mean of τ*."""
        return self.weights @ self.points

    def covariance(self) -> np.ndarray:
        w = self.weights
        centred = self.points - w @ self.points
        return (centred * w[:, None]).T @ centred

    def support(self, mass: float = 0.999, max_points: int | None = None) -> np.ndarray:
        """Indices of the heaviest points that together hold at least ``mass`` of the weight."""
        w = self.weights
        order = np.argsort(-w, kind="stable")
        cumulative = np.cumsum(w[order])
        count = int(np.searchsorted(cumulative, mass) + 1)
        if max_points is not None:
            count = min(count, int(max_points))
        return order[: max(1, count)]
