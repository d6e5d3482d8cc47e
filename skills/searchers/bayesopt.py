"""Bayesian optimisation (a Gaussian process and expected improvement) behind ask/tell.

On a task space of two or three coordinates this is what a user would reach for before
PI²-CMA: each execution updates a Gaussian process of the cost, and the next is the point of
largest expected improvement over the best cost seen (Jones, Schonlau & Welch 1998). The
``bayesian-optimization`` package does the work (its Matérn 5/2 process with fitted length
scale and noise-free observations, and its optimiser of the acquisition); this class only
adapts it to the searchers' interface, in range-scaled coordinates so that one length scale
means the same on every axis.

One sample per ask: the search loop's ``K × updates`` is then the number of reward samples.
``mean`` is the best task parameter seen so far (the start before any is told).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from bayes_opt import BayesianOptimization, acquisition
from bayes_opt.target_space import TargetSpace
from numpy.typing import ArrayLike, NDArray

__all__ = ["BayesOpt"]


class BayesOpt:
    """Expected-improvement Bayesian optimisation told costs (``feedback = "cost"``).

    Parameters
    ----------
    start : array_like, shape (n,)
        The first sample (the search loop has run it once as the initial mean, but does not
        tell a searcher that cost).
    bounds : (low, high)
        The box searched.
    seed : int or numpy.random.Generator
        Seeds the package's random state (its acquisition optimiser's restarts).
    xi : float
        Expected improvement's margin: larger explores more.
    random_points, starts : int
        How the acquisition's maximum is sought: expected improvement at ``random_points``
        uniform points, then L-BFGS-B from the ``starts`` best of them. The package's defaults
        are 10,000 and 10; three starts find what ten find at 40 % of the cost (on 100
        Ball-Throw trials 16 searches changed, and paper-episodes moved by -0.05 ± 0.09:
        ``benchmarks/bo_acquisition.py``), the starts being the acquisition's L-BFGS-B runs
        with numerical gradients that took most of the row's time.
    fit_restarts : int
        Restarts of the Gaussian process's hyperparameter fit from random length scales,
        besides the one from the kernel's initial ones (the package's default, 5, kept: with
        one restart Ball-Throw's searches take 2.0 ± 0.5 paper-episodes more, for 10 % less
        CPU).
    """

    feedback = "cost"
    rollouts = 1

    def __init__(
        self,
        start: ArrayLike,
        bounds: tuple[ArrayLike, ArrayLike],
        seed: int | np.random.Generator | None = None,
        xi: float = 0.01,
        random_points: int = 10_000,
        starts: int = 3,
        fit_restarts: int = 5,
    ) -> None:
        self.lower = np.asarray(bounds[0], dtype=float)
        self.upper = np.asarray(bounds[1], dtype=float)
        start = np.asarray(start, dtype=float)
        if start.shape != self.lower.shape or not np.all(self.upper > self.lower):
            raise ValueError(
                f"start {start.tolist()} and bounds must have one entry per coordinate, "
                "with low < high"
            )
        if (
            not np.all(np.isfinite(start))
            or np.any(start < self.lower)
            or np.any(start > self.upper)
        ):
            raise ValueError(f"start {start.tolist()} lies outside the bounds")
        if isinstance(seed, np.random.Generator):
            seed = int(seed.integers(2**31 - 1))
        # Zero-padded names keep the package's coordinate order the caller's for any dimension.
        self._names = [f"x{i:03d}" for i in range(start.size)]
        self.optimizer = BayesianOptimization(
            f=None,
            pbounds={name: (0.0, 1.0) for name in self._names},
            acquisition_function=_ExpectedImprovement(float(xi), random_points, starts),
            random_state=seed,
            verbose=0,
            allow_duplicate_points=True,
        )
        if fit_restarts < 0:
            raise ValueError(f"fit_restarts must be at least 0, got {fit_restarts}")
        self.optimizer.set_gp_params(n_restarts_optimizer=int(fit_restarts))
        self._start = start
        self._best = start.copy()
        self._best_cost = np.inf
        self.updates = 0

    def _to_unit(self, x: np.ndarray) -> np.ndarray:
        return (x - self.lower) / (self.upper - self.lower)

    def _from_unit(self, u: np.ndarray) -> np.ndarray:
        return np.clip(
            self.lower + np.asarray(u, dtype=float) * (self.upper - self.lower),
            self.lower,
            self.upper,
        )

    def ask(self) -> np.ndarray:
        """The next sample, shape ``(1, n)``: the start first, then expected improvement's."""
        if self.updates == 0:
            return self._start[None, :].copy()
        suggestion = self.optimizer.suggest()
        unit = np.array([suggestion[name] for name in self._names], dtype=float)
        return self._from_unit(unit)[None, :]

    def tell(self, thetas: np.ndarray, costs: ArrayLike) -> None:
        thetas = np.atleast_2d(np.asarray(thetas, dtype=float))
        costs = [float(c) for c in np.asarray(costs, dtype=float)]
        if len(costs) != len(thetas):
            raise ValueError(f"one cost per sample: {len(thetas)} asked, {len(costs)} told")
        for theta, cost in zip(thetas, costs):
            if not np.isfinite(cost):
                raise ValueError(f"costs must be finite, got {cost!r}")
            unit = self._to_unit(theta)
            self.optimizer.register(
                params={n: float(v) for n, v in zip(self._names, unit)}, target=-cost
            )
            if cost < self._best_cost:
                self._best_cost, self._best = cost, theta.copy()
        self.updates += 1

    @property
    def mean(self) -> np.ndarray:
        return self._best.copy()


class _ExpectedImprovement(acquisition.ExpectedImprovement):
    """The package's expected improvement, its maximum sought with ``random_points`` uniform
    points and ``starts`` L-BFGS-B runs (its optimiser takes these as ``suggest`` arguments,
    which :class:`bayes_opt.BayesianOptimization` never passes)."""

    def __init__(self, xi: float, random_points: int, starts: int) -> None:
        if random_points < 1 or not 0 <= starts <= random_points:
            raise ValueError(
                "the acquisition needs random_points >= 1 and 0 <= starts <= random_points, "
                f"got {random_points} and {starts}"
            )
        super().__init__(xi=xi)
        self.random_points, self.starts = int(random_points), int(starts)

    def suggest(
        self,
        gp: Any,
        target_space: TargetSpace,
        n_random: int = 10_000,
        n_smart: int = 10,
        fit_gp: bool = True,
        random_state: int | np.random.RandomState | None = None,
    ) -> NDArray[np.floating]:
        return super().suggest(
            gp,
            target_space,
            n_random=self.random_points,
            n_smart=self.starts,
            fit_gp=fit_gp,
            random_state=random_state,
        )
