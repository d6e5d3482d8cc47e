"""CMA-ES (Hansen's ``cma`` package) and the cross-entropy method behind the same ask/tell
interface as :class:`adverbs.skills.searchers.pi2cma.PI2CMA`, told costs (lower is better)."""

from __future__ import annotations

import warnings

import numpy as np
from numpy.typing import ArrayLike

from adverbs.skills.searchers.pi2cma import (
    as_box,
    as_generator,
    clip_eigenvalues,
    sample_gaussian,
    weighted_covariance,
)

__all__ = ["CMAES", "CEM"]


class CMAES:
    """CMA-ES through ``cma.CMAEvolutionStrategy`` with a seedable generator.

    Parameters
    ----------
    mean : array_like, shape (n,)
        The initial mean ``x0``.
    std : float or array_like, shape (n,)
        The initial standard deviation per coordinate (``sigma0 = 1`` with ``CMA_stds = std``).
    popsize : int, optional
        Samples per generation; pycma's default ``4 + floor(3 ln n)`` when None.
    bounds : (low, high), optional
        Handed to pycma's boundary handling, so asked samples lie inside the box.
    seed : int or numpy.random.Generator, optional
        Every sample comes from this generator (pycma's ``randn`` option), never from numpy's
        global state.
    options : dict, optional
        Further pycma options.
    """

    feedback = "cost"

    def __init__(
        self,
        mean: ArrayLike,
        std: float | ArrayLike = 1.0,
        popsize: int | None = None,
        bounds: tuple[ArrayLike, ArrayLike] | None = None,
        seed: int | np.random.Generator | None = None,
        options: dict | None = None,
    ) -> None:
        import cma

        x0 = np.array(mean, dtype=float)
        if x0.ndim != 1 or x0.size < 2 or not np.all(np.isfinite(x0)):
            raise ValueError(f"mean must be a finite vector of at least 2 entries, got {mean!r}")
        n = x0.size
        stds = np.broadcast_to(np.asarray(std, dtype=float), (n,)).copy()
        if np.any(stds <= 0) or not np.all(np.isfinite(stds)):
            raise ValueError(f"std must be positive and finite, got {stds.tolist()}")
        self.bounds = as_box(bounds, n)
        self.rng = as_generator(seed)
        rng = self.rng
        opts = {
            "CMA_stds": stds.tolist(),
            "seed": float("nan"),
            "randn": lambda *shape: rng.standard_normal(shape),
            "verbose": -9,
            "verb_log": 0,
            "verb_disp": 0,
            "tolflatfitness": 10**9,
        }
        if popsize is not None:
            opts["popsize"] = int(popsize)
        if self.bounds is not None:
            opts["bounds"] = [self.bounds[0].tolist(), self.bounds[1].tolist()]
        opts.update(options or {})
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            self.es = cma.CMAEvolutionStrategy(x0, 1.0, opts)
        self.popsize = int(self.es.popsize)
        self.updates = 0

    @property
    def rollouts(self) -> int:
        return self.popsize

    def ask(self) -> np.ndarray:
        """One generation of samples, shape ``(popsize, n)``."""
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            self._asked = self.es.ask()
        samples = np.array(self._asked, dtype=float)
        if self.bounds is not None:
            samples = np.clip(samples, *self.bounds)
        return samples

    def tell(self, thetas: np.ndarray, costs: ArrayLike) -> None:
        costs = [float(c) for c in np.asarray(costs, dtype=float)]
        if len(costs) != len(self._asked):
            raise ValueError(
                f"one cost per asked sample: {len(self._asked)} asked, {len(costs)} told"
            )
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            self.es.tell(self._asked, costs)
        self.updates += 1

    @property
    def mean(self) -> np.ndarray:
        """The distribution mean in the caller's coordinates (inside the bounds)."""
        into_bounds = None
        if self.bounds is not None and self.es.boundary_handler is not None:
            into_bounds = self.es.boundary_handler.transform
        mean = np.array(self.es.gp.pheno(self.es.mean, into_bounds=into_bounds), dtype=float)
        if self.bounds is not None:
            mean = np.clip(mean, *self.bounds)
        return mean


class CEM:
    """The cross-entropy method: equal weights on the ``elites`` best samples, mean and
    covariance refitted around the new mean (Mannor et al. 2003). Without a floor on the
    exploration (``min_std``) it collapses early.

    Parameters as in :class:`~adverbs.skills.searchers.pi2cma.PI2CMA`; ``elites`` is the number of
    best samples kept per update (default ``rollouts // 2``); ``smoothing`` in (0, 1] blends
    each refit with the previous distribution, ``θ ← α θ_new + (1 - α) θ``, and likewise
    for the covariance (1 is the plain method).
    """

    feedback = "cost"

    def __init__(
        self,
        mean: ArrayLike,
        std: float | ArrayLike = 1.0,
        rollouts: int = 10,
        elites: int | None = None,
        min_std: float | ArrayLike | None = None,
        bounds: tuple[ArrayLike, ArrayLike] | None = None,
        seed: int | np.random.Generator | None = None,
        smoothing: float = 1.0,
    ) -> None:
        self.mean = np.array(mean, dtype=float)
        n = self.mean.size
        if not 0.0 < smoothing <= 1.0:
            raise ValueError(f"smoothing must lie in (0, 1], got {smoothing!r}")
        self.smoothing = float(smoothing)
        stds = np.broadcast_to(np.asarray(std, dtype=float), (n,)).copy()
        if np.any(stds <= 0):
            raise ValueError(f"std must be positive, got {stds.tolist()}")
        self.covariance = np.diag(stds**2)
        self.rollouts = int(rollouts)
        self.elites = max(1, self.rollouts // 2 if elites is None else int(elites))
        if self.elites > self.rollouts:
            raise ValueError("elites must not exceed rollouts")
        self._floor = (
            None
            if min_std is None
            else np.broadcast_to(np.asarray(min_std, dtype=float), (n,)).copy()
        )
        self.bounds = as_box(bounds, n)
        self.rng = as_generator(seed)
        self.updates = 0

    def ask(self) -> np.ndarray:
        return sample_gaussian(self.rng, self.mean, self.covariance, self.rollouts, self.bounds)

    def tell(self, thetas: np.ndarray, costs: ArrayLike) -> None:
        thetas = np.asarray(thetas, dtype=float)
        order = np.argsort(np.asarray(costs, dtype=float), kind="stable")[: self.elites]
        elite = thetas[order]
        weights = np.full(len(elite), 1.0 / len(elite))
        alpha = self.smoothing
        self.mean = alpha * (weights @ elite) + (1.0 - alpha) * self.mean
        covariance = weighted_covariance(elite, weights, self.mean)
        covariance = alpha * covariance + (1.0 - alpha) * self.covariance
        if self._floor is not None:
            covariance = clip_eigenvalues(covariance, 1.0, None, self._floor)
        self.covariance = covariance
        self.updates += 1
