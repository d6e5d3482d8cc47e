"""Which way an axis points in task space, learned from labelled pairs.

A labelled pair ``(τ, τ', l)`` says, on every axis ``a``, a signed level ``s_a`` in ``-3..3``
about the displacement ``δ = τ' − τ`` (range-scaled). The axis's direction ``w_a`` is the unit
vector along which ``u_a = w_a · δ`` explains the levels, found in two steps:

coordinates
    which coordinates ``w_a`` involves, by the Bayesian information criterion of logistic
    regressions (without intercept) of the sign of ``s_a`` on ``δ``: the best single coordinate
    first, then, one at a time, the coordinate that improves the criterion most, while it does;
    the regression on all coordinates is a candidate too. An axis that follows one coordinate
    (both shipped tasks) gets that coordinate exactly rather than a direction tilted by the
    chance of thirty samples.
direction
    where ``w_a`` involves two or more coordinates, its direction among them is refitted on
    every pair, silent ones included, by a cumulative-logit (ordinal) regression of the signed
    level on ``δ`` (McCullagh 1980),

        P(s_a > k | δ) = σ(w · δ − θ_k),    θ_{−3} < ... < θ_2,

    with a small ridge on ``w``. The sign alone says on which side of a plane ``δ`` lies, and a
    pair that says nothing is no sign at all; the level says how far along ``w`` it lies and a
    silent pair that it lies near the plane ``w · δ = 0``: with ``15 d`` pairs the direction of an
    axis that mixes every coordinate is found to a few degrees rather than ten or more.
"""

from __future__ import annotations

from math import lgamma

import numpy as np
from scipy.optimize import minimize
from scipy.special import expit

__all__ = ["axis_direction", "ordinal_direction"]

SIGN_C = 10.0
"""Inverse L2 weight of the sign regressions (scikit-learn's ``C``)."""

RIDGE = 0.1
"""L2 weight on ``w`` of the ordinal regression (``δ`` range-scaled): noiseless levels are
separable, and the ridge keeps ``w`` finite without tilting it."""


def _sign_fit(projections: np.ndarray, positive: np.ndarray) -> tuple[np.ndarray, float]:
    """A logistic regression without intercept of ``positive`` on ``projections``, with the
    L2 penalty of scikit-learn's ``LogisticRegression(C=SIGN_C)`` (minimise
    ``½‖w‖² + C Σ log(1 + exp(−y x·w))``, ``y = ±1``): its coefficients and its negative
    log-likelihood.

    The objective is strictly convex, so Newton's method with backtracking finds its one
    minimum to machine precision in a few steps; on the few dozen pairs and few coordinates
    of a level model this is a hundred times cheaper than the general solver.
    """
    x = np.asarray(projections, dtype=float)
    y = np.where(positive, 1.0, -1.0)
    w = np.zeros(x.shape[1])

    def objective(v: np.ndarray) -> float:
        return 0.5 * float(v @ v) + SIGN_C * float(np.logaddexp(0.0, -y * (x @ v)).sum())

    value = objective(w)
    for _ in range(100):
        wrong = expit(-y * (x @ w))  # the probability of the other sign
        gradient = w - SIGN_C * (x.T @ (y * wrong))
        hessian = np.eye(len(w)) + SIGN_C * (x.T * (wrong * (1.0 - wrong))) @ x
        step = np.linalg.solve(hessian, gradient)
        size = 1.0
        while size > 1e-10:
            trial = w - size * step
            trial_value = objective(trial)
            if trial_value <= value:
                break
            size /= 2.0
        else:
            break
        w, value = trial, trial_value
        if np.max(np.abs(size * step)) < 1e-10:
            break
    p = np.clip(expit(x @ w), 1e-12, 1 - 1e-12)
    nll = -np.sum(np.where(positive, np.log(p), np.log(1 - p)))
    return w, float(nll)


def _chosen_coordinates(deltas: np.ndarray, signs: np.ndarray) -> tuple[list[int], np.ndarray]:
    """The coordinates the sign regressions choose (see the module docstring) and the chosen
    regression's coefficients (on every coordinate, zero elsewhere)."""
    n = deltas.shape[1]
    positive = signs > 0
    cost = np.log(len(signs))

    def fitted(columns):
        coefficients, nll = _sign_fit(deltas[:, columns], positive)
        w = np.zeros(n)
        w[columns] = coefficients
        return w, 2 * nll + len(columns) * cost

    best, best_score = np.zeros(n), np.inf
    chosen: list[int] = []
    while len(chosen) < n:
        trials = [fitted(chosen + [c]) + (c,) for c in range(n) if c not in chosen]
        w, score, c = min(trials, key=lambda trial: trial[1])
        if score >= best_score or np.linalg.norm(w) == 0:
            break
        best, best_score = w, score
        chosen.append(c)
    if n > 1 and len(chosen) < n:
        w, score = fitted(list(range(n)))
        if score < best_score and np.linalg.norm(w) > 0:
            best, chosen = w, list(range(n))
    return chosen, best


def _ordinal_loss(params: np.ndarray, x: np.ndarray, rank: np.ndarray, cuts: int):
    """Negative log-likelihood (and gradient) of the cumulative-logit model with linear
    predictor ``x @ w`` and ordered thresholds ``θ_k = t_0 + Σ_{i ≤ k} exp(g_i)``."""
    p = x.shape[1]
    w, t0, g = params[:p], params[p], params[p + 1 :]
    steps = np.exp(g)
    theta = t0 + np.concatenate([[0.0], np.cumsum(steps)])
    eta = x @ w
    upper_cut = np.concatenate([[-np.inf], theta])[rank]  # θ_{r−1}: P(s > r − 1)
    lower_cut = np.concatenate([theta, [np.inf]])[rank]  # θ_r: P(s > r)
    a, b = eta - upper_cut, eta - lower_cut
    fa, fb = expit(a), expit(b)
    prob = np.maximum(fa - fb, 1e-300)
    da, db = fa * (1 - fa), fb * (1 - fb)
    loss = -np.sum(np.log(prob)) + 0.5 * RIDGE * (w @ w)
    d_eta = (da - db) / prob
    grad_w = -(x.T @ d_eta) + RIDGE * w
    # dlog p / dθ_{r−1} = −f(a) / p, dlog p / dθ_r = f(b) / p
    d_theta = np.zeros(cuts)
    np.add.at(d_theta, rank[rank > 0] - 1, -(-da / prob)[rank > 0])
    np.add.at(d_theta, rank[rank < cuts], -(db / prob)[rank < cuts])
    grad_t0 = d_theta.sum()
    grad_g = np.array([d_theta[k:].sum() * steps[k - 1] for k in range(1, cuts)])
    return loss, np.concatenate([grad_w, [grad_t0], grad_g])


def _ordinal_fit(
    deltas: np.ndarray, levels: np.ndarray, start: np.ndarray | None = None
) -> tuple[np.ndarray, float]:
    """The cumulative-logit regression of signed ``levels`` on ``deltas``: ``w`` (not
    normalised) and the negative log-likelihood (ridge excluded)."""
    present, rank = np.unique(np.asarray(levels, dtype=int), return_inverse=True)
    rank = rank.ravel()
    cuts = len(present) - 1
    n = deltas.shape[1]
    if cuts < 1:
        return np.zeros(n), 0.0
    w0 = np.zeros(n) if start is None else np.asarray(start, dtype=float)
    # Thresholds start where the levels' shares put them under the starting predictor.
    shares = np.cumsum(np.bincount(rank, minlength=len(present)))[:-1] / len(rank)
    eta0 = deltas @ w0
    theta0 = np.quantile(eta0, shares) if np.ptp(eta0) > 0 else np.log(shares / (1 - shares))
    theta0 = np.maximum.accumulate(theta0 + 1e-3 * np.arange(cuts))
    params = np.concatenate([w0, theta0[:1], np.log(np.maximum(np.diff(theta0), 1e-3))])
    result = minimize(
        _ordinal_loss,
        params,
        args=(deltas, rank, cuts),
        jac=True,
        method="L-BFGS-B",
        options={"maxiter": 500},
    )
    w = result.x[:n]
    return w, float(result.fun - 0.5 * RIDGE * (w @ w))


def ordinal_direction(
    deltas: np.ndarray, levels: np.ndarray, start: np.ndarray | None = None
) -> np.ndarray:
    """The unit ``w`` of a cumulative-logit regression of signed ``levels`` on ``deltas``
    (every pair, silent ones included; see the module docstring)."""
    w, _ = _ordinal_fit(np.atleast_2d(np.asarray(deltas, dtype=float)), levels, start)
    norm = np.linalg.norm(w)
    return w / norm if norm > 0 else w


def axis_direction(deltas: np.ndarray, levels: np.ndarray) -> np.ndarray:
    """The unit direction of an axis whose signed ``levels`` were said about ``deltas``
    (range-scaled, shape ``(m, n)``); zero when the pairs say nothing on the axis."""
    deltas = np.atleast_2d(np.asarray(deltas, dtype=float))
    levels = np.asarray(levels, dtype=int)
    n = deltas.shape[1]
    said = levels != 0
    signs = np.sign(levels[said])
    if not said.any():
        return np.zeros(n)
    positive = signs > 0
    if positive.all() or not positive.any():
        w = np.where(positive[0], 1.0, -1.0) * deltas[said].mean(axis=0)
        norm = np.linalg.norm(w)
        return w / norm if norm > 0 else w
    chosen, best = _chosen_coordinates(deltas[said], signs)
    if n > 1:
        chosen, refined = _grown(deltas, levels, chosen, best)
        if refined is not None:
            best = refined
    return best / np.linalg.norm(best)


def _grown(deltas: np.ndarray, levels: np.ndarray, chosen: list[int], start: np.ndarray):
    """The sign regressions' coordinates grown by those the ordinal regression on every
    coordinate weighs most, one at a time while the extended information criterion (Chen &
    Chen 2008: BIC plus ``2 log C(n, k)`` for choosing ``k`` of ``n``) improves, and the
    ordinal direction on them; all coordinates are a candidate too. ``None`` for the direction
    when one coordinate stays (its sign regression already says all there is)."""
    n = deltas.shape[1]
    cost = np.log(len(levels))

    def criterion(nll: float, k: int) -> float:
        return 2 * nll + k * cost + 2 * (lgamma(n + 1) - lgamma(k + 1) - lgamma(n - k + 1))

    def fitted(columns):
        w_part, nll = _ordinal_fit(deltas[:, columns], levels, start[columns])
        w = np.zeros(n)
        w[columns] = w_part
        return w, criterion(nll, len(columns))

    w_all, every = fitted(list(range(n)))
    chosen = list(chosen)
    w, score = fitted(chosen)
    weighed = [int(c) for c in np.argsort(-np.abs(w_all)) if c not in chosen]
    for c in weighed[:-1]:
        w_more, more = fitted(chosen + [c])
        if more >= score:
            break
        w, score = w_more, more
        chosen.append(c)
    if every < score:
        w, chosen = w_all, list(range(n))
    if len(chosen) < 2 or np.linalg.norm(w) == 0:
        return chosen, None
    return chosen, w
