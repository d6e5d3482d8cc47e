"""A belief over the target that factorises over groups of coordinates: one small grid each.

The person speaks per axis, and where each axis's evidence depends on few coordinates (an
axis that is one coordinate, as in both shipped tasks and most skills: "higher" moves the
height), the coordinates fall into independent *blocks*: connected components of the
bipartite graph between axes and the coordinates they depend on. With a prior uniform over
the box (a product), every observation's likelihood is a product over blocks,

    p(obs | c) = Π_b p(obs_b | c_b),

so the posterior is exactly a product of one posterior per block,

    p(c | obs_1..k) = Π_b p_b(c_b | obs_1..k),   p_b ∝ Π_k p(obs_{k,b} | c_b),

each held on a grid over the block's own coordinates (fine in one or two coordinates: 501
points for one, 151 × 151 for two). The cost per phrase is the cells of the largest block,
not ``points ** n``: linear in the number of blocks, so in ``d`` for a separable skill.

A block's evidence is evaluated at *probe points*: probe ``g`` carries cell ``g`` of every block
in that block's coordinates at once (each block's axes see only their own coordinates, so one
point serves all blocks). One evaluation of a phrase at ``max_b cells_b`` points updates every
block; for the oracle this is one call of the person per probe, whatever ``d``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from adverbs.skills.core.protocols import TaskSpace
from adverbs.skills.searchers.grid import grid_points, log_normalise

__all__ = ["Block", "FactoredBelief", "blocks_of", "BLOCK_POINTS"]

BLOCK_POINTS = {1: 501, 2: 151, 3: 29}
"""Grid points per coordinate of a block of 1, 2 or 3 coordinates (at most 25,000 cells)."""


@dataclass(frozen=True)
class Block:
    """Coordinates whose belief is held together, and the axes whose evidence they carry."""

    coordinates: tuple[int, ...]
    axes: tuple[int, ...]


def blocks_of(dependence: np.ndarray) -> list[Block]:
    """The blocks of a dependence matrix (``dependence[a, c]``: axis ``a``'s evidence depends on
    coordinate ``c``): connected components over coordinates, in order of their first
    coordinate. Coordinates no axis depends on form no block (their belief stays the prior);
    axes that depend on no coordinate belong to none (their evidence is the same everywhere).
    """
    dependence = np.asarray(dependence, dtype=bool)
    n_axes, n = dependence.shape
    parent = list(range(n))

    def root(c: int) -> int:
        while parent[c] != c:
            parent[c] = parent[parent[c]]
            c = parent[c]
        return c

    for axis in range(n_axes):
        coordinates = np.flatnonzero(dependence[axis])
        for c in coordinates[1:]:
            parent[root(int(c))] = root(int(coordinates[0]))
    coordinates_of: dict[int, list[int]] = {}
    for c in range(n):
        if dependence[:, c].any():
            coordinates_of.setdefault(root(c), []).append(c)
    axes_of: dict[int, list[int]] = {}
    for axis in range(n_axes):
        if dependence[axis].any():
            axes_of.setdefault(root(int(np.flatnonzero(dependence[axis])[0])), []).append(axis)
    blocks = [
        Block(tuple(coordinates), tuple(axes_of[key]))
        for key, coordinates in sorted(coordinates_of.items(), key=lambda item: item[1][0])
    ]
    return blocks


class FactoredBelief:
    """A product of grid beliefs, one per block of coordinates (see the module docstring).

    Parameters
    ----------
    space : TaskSpace
    blocks : sequence of Block
        Disjoint groups of coordinates and the axes that speak of them (:func:`blocks_of`).
    points_per_axis : dict, optional
        Grid points per coordinate by block size (default :data:`BLOCK_POINTS`).

    Attributes
    ----------
    cells : list of ndarray
        Each block's grid, shape ``(cells_b, len(coordinates_b))``, in task-space units.
    log_weights : list of ndarray
        Each block's unnormalised log weights, the largest 0.
    """

    def __init__(
        self,
        space: TaskSpace,
        blocks: Sequence[Block],
        points_per_axis: dict[int, int] | None = None,
    ) -> None:
        per_axis = dict(BLOCK_POINTS if points_per_axis is None else points_per_axis)
        self.space = space
        self.blocks = tuple(blocks)
        seen = [c for block in self.blocks for c in block.coordinates]
        if len(seen) != len(set(seen)) or any(not 0 <= c < space.dim for c in seen):
            raise ValueError(f"blocks must hold distinct coordinates of the space, got {seen}")
        if any(len(b.coordinates) not in per_axis for b in self.blocks):
            raise ValueError(
                f"a factored belief holds blocks of {sorted(per_axis)} coordinates; got "
                f"{[len(b.coordinates) for b in self.blocks]} (the axes couple more: use particles)"
            )
        self.cells = [
            grid_points(_subspace(space, b.coordinates), per_axis[len(b.coordinates)])
            for b in self.blocks
        ]
        self.log_weights = [np.zeros(len(cells)) for cells in self.cells]
        self._probes = self._probe_points()

    def _probe_points(self) -> np.ndarray:
        count = max((len(cells) for cells in self.cells), default=1)
        probes = np.tile((self.space.lower + self.space.upper) / 2, (count, 1))
        for block, cells in zip(self.blocks, self.cells):
            index = np.minimum(np.arange(count), len(cells) - 1)
            probes[:, list(block.coordinates)] = cells[index]
        return probes

    @property
    def probes(self) -> np.ndarray:
        """The points at which a phrase's evidence is evaluated, shape ``(max cells, n)``."""
        return self._probes

    def observe(self, evidence) -> None:
        """Fold in one observation: ``evidence(points, groups)`` gives, at task-space points,
        the log-likelihood of each group of axes (here: each block's axes)."""
        if not self.blocks:
            return
        log_likelihood = np.asarray(
            evidence(self._probes, [block.axes for block in self.blocks]), dtype=float
        )
        if not np.all(np.isfinite(log_likelihood)):
            raise ValueError("log-likelihoods must be finite (floor the probabilities)")
        for b, cells in enumerate(self.cells):
            combined = self.log_weights[b] + log_likelihood[: len(cells), b]
            self.log_weights[b] = log_normalise(combined)

    def block_weights(self, b: int) -> np.ndarray:
        w = np.exp(self.log_weights[b])
        return w / w.sum()

    @property
    def mean(self) -> np.ndarray:
        """The posterior mean: each block's own mean; the prior's centre elsewhere."""
        mean = (self.space.lower + self.space.upper) / 2
        for b, (block, cells) in enumerate(zip(self.blocks, self.cells)):
            mean[list(block.coordinates)] = self.block_weights(b) @ cells
        return mean

    def covariance(self) -> np.ndarray:
        """Block-diagonal: coordinates of different blocks are independent."""
        cov = np.diag(self.space.span**2 / 12.0)
        for b, (block, cells) in enumerate(zip(self.blocks, self.cells)):
            w = self.block_weights(b)
            centred = cells - w @ cells
            index = np.ix_(block.coordinates, block.coordinates)
            cov[index] = (centred * w[:, None]).T @ centred
        return cov

    def marginal(self, coordinate: int) -> tuple[np.ndarray, np.ndarray]:
        """The grid values of one coordinate and the posterior's weights on them."""
        for b, (block, cells) in enumerate(zip(self.blocks, self.cells)):
            if coordinate in block.coordinates:
                column = cells[:, block.coordinates.index(coordinate)]
                values, where = np.unique(column, return_inverse=True)
                return values, np.bincount(where, weights=self.block_weights(b))
        raise ValueError(f"coordinate {coordinate} lies in no block (no axis speaks of it)")

    def draw(self, count: int, rng: np.random.Generator) -> np.ndarray:
        """``count`` independent draws of the target (task space), block by block."""
        points = self.space.sample(rng, count)
        for b, (block, cells) in enumerate(zip(self.blocks, self.cells)):
            points[:, list(block.coordinates)] = cells[
                rng.choice(len(cells), size=count, p=self.block_weights(b))
            ]
        return points


def _subspace(space: TaskSpace, coordinates: Sequence[int]) -> TaskSpace:
    return TaskSpace(
        names=tuple(space.names[c] for c in coordinates),
        low=tuple(space.low[c] for c in coordinates),
        high=tuple(space.high[c] for c in coordinates),
    )
