"""PI²-CMA in its black-box form (Stulp & Sigaud 2012, "Path integral policy improvement with
covariance matrix adaptation"; the episodic variant of dmpbbo).

One update with K rollouts, eliteness h, mean θ and covariance Σ:

1. sample θ_k ~ N(θ, Σ), k = 1..K, and execute each for a cost J_k;
2. weights P_k = exp(-h (J_k - J_min) / (J_max - J_min)), normalised to sum to one
   (uniform when all costs are equal);
3. Σ ← Σ_k P_k (θ_k - θ)(θ_k - θ)ᵀ around the *old* mean θ;
4. θ ← Σ_k P_k θ_k.

Exploration is bounded by clipping the eigenvalues of Σ (clipping only the diagonal of a full
covariance can leave it indefinite).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

__all__ = [
    "PI2CMA",
    "probability_weights",
    "weighted_covariance",
    "clip_eigenvalues",
    "sample_gaussian",
    "as_box",
    "as_generator",
]


def probability_weights(costs: ArrayLike, eliteness: float) -> np.ndarray:
    """The PI² weights ``P_k = exp(-h (J_k - J_min)/(J_max - J_min))``, summing to one.

    Lower cost is better. When every cost is the same the range is zero and the weights are
    uniform (every sample is equally elite).
    """
    costs = np.asarray(costs, dtype=float)
    if costs.ndim != 1 or costs.size == 0:
        raise ValueError(f"costs must be a non-empty 1-D sequence, got shape {costs.shape}")
    if not np.all(np.isfinite(costs)):
        raise ValueError(f"every cost must be finite, got {costs.tolist()}")
    spread = costs.max() - costs.min()
    if spread <= 0.0:
        return np.full(costs.size, 1.0 / costs.size)
    weights = np.exp(-eliteness * (costs - costs.min()) / spread)
    return weights / weights.sum()


def weighted_covariance(samples: np.ndarray, weights: np.ndarray, centre: np.ndarray) -> np.ndarray:
    """``Σ_k P_k (θ_k - c)(θ_k - c)ᵀ``: the weighted scatter of the samples around ``centre``."""
    offsets = np.asarray(samples, dtype=float) - np.asarray(centre, dtype=float)
    return (offsets * weights[:, None]).T @ offsets


def clip_eigenvalues(
    covariance: np.ndarray,
    min_var: float | None,
    max_var: float | None,
    scale: np.ndarray | None = None,
) -> np.ndarray:
    """Clip the eigenvalues of ``D⁻¹ Σ D⁻¹`` into ``[min_var, max_var]``, ``D = diag(scale)``.

    With ``scale`` None the clipping happens in the covariance's own units. The result is
    symmetric positive semi-definite (positive definite when ``min_var > 0``).
    """
    cov = 0.5 * (covariance + covariance.T)
    if min_var is None and max_var is None:
        return cov
    d = np.ones(cov.shape[0]) if scale is None else np.asarray(scale, dtype=float)
    scaled = cov / np.outer(d, d)
    values, vectors = np.linalg.eigh(scaled)
    values = np.clip(
        values, 0.0 if min_var is None else min_var, np.inf if max_var is None else max_var
    )
    clipped = (vectors * values) @ vectors.T
    clipped = 0.5 * (clipped + clipped.T)
    return clipped * np.outer(d, d)


def as_box(bounds, n: int) -> tuple[np.ndarray, np.ndarray] | None:
    """``(low, high)`` as two float vectors of length ``n`` (None stays None)."""
    if bounds is None:
        return None
    low, high = (np.broadcast_to(np.asarray(b, dtype=float), (n,)).copy() for b in bounds)
    if np.any(low >= high):
        raise ValueError("bounds need low < high in every coordinate")
    return low, high


def as_generator(seed) -> np.random.Generator:
    """A numpy Generator: ``seed`` itself when it is one, else ``default_rng(seed)``."""
    return seed if isinstance(seed, np.random.Generator) else np.random.default_rng(seed)


def sample_gaussian(
    rng: np.random.Generator,
    mean: np.ndarray,
    covariance: np.ndarray,
    k: int,
    bounds: tuple[np.ndarray, np.ndarray] | None = None,
) -> np.ndarray:
    """``k`` samples of N(mean, covariance), clipped into ``bounds``: shape ``(k, n)``."""
    samples = rng.multivariate_normal(mean, covariance, size=k, method="eigh")
    if bounds is not None:
        samples = np.clip(samples, *bounds)
    return samples


def _as_vector(value, n: int, name: str) -> np.ndarray:
    arr = np.asarray(value, dtype=float)
    if arr.ndim == 0:
        arr = np.full(n, float(arr))
    if arr.shape != (n,):
        raise ValueError(f"{name} must be a scalar or have {n} entries, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)) or np.any(arr <= 0):
        raise ValueError(f"{name} must be positive and finite, got {arr.tolist()}")
    return arr


class PI2CMA:
    """Black-box PI²-CMA with an ask/tell interface (lower cost is better).

    Parameters
    ----------
    mean : array_like, shape (n,)
        The initial mean θ.
    std : float or array_like, shape (n,)
        The initial standard deviation, one for all coordinates or one each; the initial
        covariance is ``diag(std²)``. Ignored when ``covariance`` is given.
    covariance : array_like, shape (n, n), optional
        A full initial covariance.
    rollouts : int
        K, the samples per update.
    eliteness : float
        h in the weights ``exp(-h (J - J_min)/(J_max - J_min))``.
    min_std, max_std : float or array_like, optional
        Bounds on exploration: the eigenvalues of Σ are clipped to ``[min_std², max_std²]``
        after every update. Per-coordinate bounds must be proportional to one scale vector
        ``d`` (for instance both a fraction of each coordinate's range); the eigenvalues of
        ``D⁻¹ Σ D⁻¹`` are then clipped.
    bounds : (low, high), optional
        Asked samples are clipped into this box.
    seed : int or numpy.random.Generator, optional
        The source of every sample.

    Attributes
    ----------
    mean : ndarray, shape (n,)
    covariance : ndarray, shape (n, n)
    updates : int
        How many times ``tell`` has run.
    """

    feedback = "cost"

    def __init__(
        self,
        mean: ArrayLike,
        std: float | ArrayLike = 1.0,
        covariance: np.ndarray | None = None,
        rollouts: int = 10,
        eliteness: float = 10.0,
        min_std: float | ArrayLike | None = None,
        max_std: float | ArrayLike | None = None,
        bounds: tuple[ArrayLike, ArrayLike] | None = None,
        seed: int | np.random.Generator | None = None,
    ) -> None:
        self.mean = np.array(mean, dtype=float)
        if self.mean.ndim != 1 or self.mean.size == 0 or not np.all(np.isfinite(self.mean)):
            raise ValueError(f"mean must be a finite non-empty vector, got {mean!r}")
        n = self.mean.size
        if covariance is None:
            self.covariance = np.diag(_as_vector(std, n, "std") ** 2)
        else:
            cov = np.array(covariance, dtype=float)
            if cov.shape != (n, n) or not np.allclose(cov, cov.T):
                raise ValueError(f"covariance must be a symmetric {n}x{n} matrix")
            if np.linalg.eigvalsh(cov).min() < -1e-12:
                raise ValueError("covariance must be positive semi-definite")
            self.covariance = cov
        if int(rollouts) != rollouts or rollouts < 1:
            raise ValueError(f"rollouts must be a positive integer, got {rollouts!r}")
        self.rollouts = int(rollouts)
        if not np.isfinite(eliteness) or eliteness < 0:
            raise ValueError(f"eliteness must be a non-negative number, got {eliteness!r}")
        self.eliteness = float(eliteness)
        self._scale, self._min_var, self._max_var = self._exploration_bounds(min_std, max_std, n)
        self.bounds = as_box(bounds, n)
        self.rng = as_generator(seed)
        self.covariance = clip_eigenvalues(
            self.covariance, self._min_var, self._max_var, self._scale
        )
        self.updates = 0

    @staticmethod
    def _exploration_bounds(min_std, max_std, n):
        if min_std is None and max_std is None:
            return None, None, None
        lo = None if min_std is None else _as_vector(min_std, n, "min_std")
        hi = None if max_std is None else _as_vector(max_std, n, "max_std")
        scale = lo if lo is not None else hi
        lo_ratio = None if lo is None else lo / scale
        hi_ratio = None if hi is None else hi / scale
        for name, ratio in (("min_std", lo_ratio), ("max_std", hi_ratio)):
            if ratio is not None and not np.allclose(ratio, ratio[0]):
                raise ValueError(
                    f"per-coordinate min_std and max_std must be proportional, {name} is not"
                )
        if lo_ratio is not None and hi_ratio is not None and lo_ratio[0] > hi_ratio[0]:
            raise ValueError("min_std must not exceed max_std")
        return (
            scale,
            None if lo_ratio is None else float(lo_ratio[0]) ** 2,
            None if hi_ratio is None else float(hi_ratio[0]) ** 2,
        )

    def ask(self) -> np.ndarray:
        """Draw K samples θ_k ~ N(θ, Σ), clipped into ``bounds``: shape ``(rollouts, n)``."""
        return sample_gaussian(self.rng, self.mean, self.covariance, self.rollouts, self.bounds)

    def tell(self, thetas: np.ndarray, costs: ArrayLike) -> None:
        """Update the mean and covariance from executed samples and their costs."""
        thetas = np.asarray(thetas, dtype=float)
        costs = np.asarray(costs, dtype=float)
        if thetas.ndim != 2 or thetas.shape[1] != self.mean.size:
            raise ValueError(f"thetas must have shape (k, {self.mean.size}), got {thetas.shape}")
        if costs.shape != (thetas.shape[0],):
            raise ValueError(f"one cost per sample: {thetas.shape[0]} samples, {costs.size} costs")
        weights = probability_weights(costs, self.eliteness)
        covariance = weighted_covariance(thetas, weights, self.mean)
        self.covariance = clip_eigenvalues(covariance, self._min_var, self._max_var, self._scale)
        self.mean = weights @ thetas
        self.updates += 1

    @property
    def std(self) -> np.ndarray:
        """The standard deviation along each coordinate, ``sqrt(diag Σ)``."""
        return np.sqrt(np.diag(self.covariance))

    def __repr__(self) -> str:
        return (
            f"PI2CMA(n={self.mean.size}, rollouts={self.rollouts}, eliteness={self.eliteness:g}, "
            f"updates={self.updates})"
        )
