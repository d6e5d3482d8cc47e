"""The cumulative-logit (ordinal) model of a level's size, as free functions.

For one axis with displacement ``u`` along it at execution ``τ`` (unit box), ``x = log(|u| +
10⁻⁴)`` and ``P(|s| ≥ j) = σ(η_j)``, ``η_j = α x − c_j − v_j · τ``, ``j = 1..3``, with
``c_1 < c_2 < c_3`` kept ordered by ``c_j = c_1 + Σ_{i ≤ j} exp(g_i)``. The parameters are
``[α, c_1, g_2, g_3, v_1, v_2, v_3]``; the features ``f`` that stand for ``τ`` here are the
level model's choice (:mod:`adverbs.skills.searchers.levels`), each ``v_j`` of their length;
:mod:`adverbs.skills.searchers.levels` fits one such model per axis.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import minimize
from scipy.special import expit

from adverbs.language.semantics import SCALE_OF_MAXIMUM

__all__ = [
    "TOP",
    "TINY",
    "log_magnitude",
    "ordinal_cumulative",
    "ordinal_level_proba",
    "ordinal_shift",
    "class_probabilities",
    "ordinal_loss",
    "fit_ordinal",
]

TOP = int(SCALE_OF_MAXIMUM)
TINY = 1e-6


def log_magnitude(u: np.ndarray) -> np.ndarray:
    return np.log(np.abs(u) + 1e-4)


def ordinal_cumulative(params: np.ndarray, x: np.ndarray, tau: np.ndarray) -> np.ndarray:
    """``P(|s| ≥ j)`` for ``j = 1..TOP`` (shape ``(m, TOP)``), non-increasing in ``j``."""
    n = tau.shape[1]
    alpha = params[0]
    offsets = np.cumsum(np.concatenate([params[1:2], np.exp(params[2 : TOP + 1])]))
    slopes = params[TOP + 1 :].reshape(TOP, n)
    eta = alpha * x[:, None] - offsets[None, :] - tau @ slopes.T
    return np.minimum.accumulate(expit(eta), axis=1)


def ordinal_level_proba(
    alpha: np.ndarray, shift: np.ndarray, u: np.ndarray, size: np.ndarray
) -> np.ndarray:
    """``P(|s_a| = size_a)`` of the cumulative-logit model for every axis at once.

    ``alpha`` has one slope per axis, ``shift`` the thresholds ``c_j + v_j · f`` of one
    execution per axis and sign of ``u`` (shape ``(axes, 3, TOP)``: for ``u < 0``, ``u = 0``,
    ``u > 0``), ``u`` the displacements (shape ``(m, axes)``).
    """
    side = (np.sign(u) + 1).astype(int)
    chosen_shift = shift[np.arange(u.shape[1])[None, :], side]
    eta = alpha[None, :, None] * log_magnitude(u)[:, :, None] - chosen_shift
    cumulative = np.minimum.accumulate(expit(eta), axis=2)
    ones = np.ones(cumulative.shape[:2] + (1,))
    upper = np.concatenate([ones, cumulative], axis=2)
    lower = np.concatenate([cumulative, 0 * ones], axis=2)
    pick = size[None, :, None]
    chosen = np.take_along_axis(upper, pick, 2) - np.take_along_axis(lower, pick, 2)
    return np.clip(chosen[:, :, 0], TINY, 1.0)


def ordinal_shift(params: np.ndarray, features: np.ndarray) -> np.ndarray:
    """The thresholds ``c_j + v_j · f`` for feature rows ``f`` (shape ``(k, p)``): ``(k, TOP)``."""
    offsets = np.cumsum(np.concatenate([params[1:2], np.exp(params[2 : TOP + 1])]))
    slopes = params[TOP + 1 :].reshape(TOP, features.shape[1])
    return offsets[None, :] + features @ slopes.T


def class_probabilities(cumulative: np.ndarray) -> np.ndarray:
    upper = np.hstack([np.ones((len(cumulative), 1)), cumulative])
    lower = np.hstack([cumulative, np.zeros((len(cumulative), 1))])
    return np.clip(upper - lower, TINY, 1.0)


def ordinal_loss(
    params: np.ndarray, x: np.ndarray, tau: np.ndarray, magnitude: np.ndarray, penalty: float
) -> tuple[float, np.ndarray]:
    """The penalised negative log-likelihood of sizes ``magnitude`` and its gradient.

    The gradient follows the chain ``loss ← P(|s| = j) ← P(|s| ≥ j) ← η_k ← params`` exactly,
    through the running minimum that keeps ``P(|s| ≥ j)`` non-increasing (each ``j`` takes its
    value, and its gradient, from the ``k ≤ j`` of the smallest ``σ(η_k)``) and the clipping of
    probabilities at ``10⁻⁶`` (no gradient where clipped).
    """
    m, n = tau.shape
    alpha = params[0]
    gaps = np.exp(params[2 : TOP + 1])
    offsets = np.cumsum(np.concatenate([params[1:2], gaps]))
    slopes = params[TOP + 1 :].reshape(TOP, n)
    raw = expit(alpha * x[:, None] - offsets[None, :] - tau @ slopes.T)
    source = np.zeros((m, TOP), dtype=int)
    cumulative = raw.copy()
    for j in range(1, TOP):
        keep = cumulative[:, j - 1] <= raw[:, j]
        cumulative[:, j] = np.where(keep, cumulative[:, j - 1], raw[:, j])
        source[:, j] = np.where(keep, source[:, j - 1], j)
    rows = np.arange(m)
    upper = np.where(magnitude > 0, cumulative[rows, np.maximum(magnitude - 1, 0)], 1.0)
    lower = np.where(magnitude < TOP, cumulative[rows, np.minimum(magnitude, TOP - 1)], 0.0)
    probability = upper - lower
    clipped = probability < TINY
    probability = np.clip(probability, TINY, 1.0)
    loss = -np.log(probability).sum() + penalty * (
        alpha**2 / 100.0 + 1e-2 * params[1] ** 2 + np.sum(slopes**2)
    )
    weight = np.where(clipped, 0.0, -1.0 / probability)
    d_eta = np.zeros((m, TOP))
    slope_of = raw * (1.0 - raw)
    for sign, chosen, present in (
        (1.0, np.maximum(magnitude - 1, 0), magnitude > 0),
        (-1.0, np.minimum(magnitude, TOP - 1), magnitude < TOP),
    ):
        k = source[rows, chosen]
        np.add.at(d_eta, (rows[present], k[present]), (sign * weight * slope_of[rows, k])[present])
    d_offsets = -d_eta.sum(axis=0)
    grad = np.empty_like(params)
    grad[0] = (d_eta * x[:, None]).sum()
    grad[1] = d_offsets.sum()
    grad[2 : TOP + 1] = gaps * np.cumsum(d_offsets[::-1])[::-1][1:]
    grad[TOP + 1 :] = (-(d_eta.T @ tau)).ravel()
    grad[0] += penalty * alpha / 50.0
    grad[1] += penalty * 2e-2 * params[1]
    grad[TOP + 1 :] += penalty * 2.0 * params[TOP + 1 :]
    return float(loss), grad


def fit_ordinal(
    x: np.ndarray, tau: np.ndarray, magnitude: np.ndarray, penalty: float
) -> np.ndarray:
    """Maximum penalised likelihood of the cumulative-logit model (see the module docstring).

    ``penalty`` is an L2 weight on ``α`` and the τ slopes (and, lightly, the first offset), so
    that separable labels from a noiseless person give sharp but finite thresholds.
    """
    n = tau.shape[1]
    spread = np.quantile(x, [0.25, 0.5, 0.75])
    start = np.concatenate(
        [[2.0, 2.0 * spread[0]], np.log(np.maximum(np.diff(2.0 * spread), 0.1)), np.zeros(TOP * n)]
    )
    magnitude = np.asarray(magnitude, dtype=int)
    result = minimize(
        ordinal_loss, start, args=(x, tau, magnitude, penalty), jac=True, method="L-BFGS-B"
    )
    return result.x
