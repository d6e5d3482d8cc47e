"""A discrete dynamic movement primitive (Ijspeert, Nakanishi, Hoffmann, Pastor & Schaal 2013).

The equations, numbered as in the paper:

- transformation system (eq. 1): ``tau * dz/dt = alpha_z (beta_z (g - y) - z) + f(x)`` and
  ``tau * dy/dt = z``;
- forcing term (eq. 2): ``f(x) = (sum_i psi_i(x) w_i / sum_i psi_i(x)) x``, with Gaussian bases
  ``psi_i(x) = exp(-h_i (x - c_i)^2)`` (eq. 3);
- canonical system (eq. 4): ``tau * dx/dt = -alpha_x x``, ``x(0) = 1``.

The forcing term is kept in metres: this module uses ``f(x) = alpha_z beta_z x sum psi w / sum
psi``, so a weight is a displacement of the attractor in metres. The usual scaling by
``g - y0`` is left out on purpose: a planar strike whose goal has nearly the start's coordinate
would make that coordinate's weights useless.

Numerics. In phase time ``s = t / tau`` the system no longer depends on ``tau``. The canonical
system is solved in closed form, ``x(s) = exp(-alpha_x s)``, and the transformation system is
integrated by explicit Euler with ``substeps`` steps per control interval. Because the
transformation system is linear with constant coefficients, the Euler recurrence for
``e = y - g`` is the second-order linear filter::

    e[k+2] = (2 - h alpha_z) e[k+1] - (1 - h alpha_z + h^2 alpha_z beta_z) e[k] + h^2 f[k]

(``h`` the Euler step in phase time), which :func:`rollout` evaluates for every dimension and
every rollout at once with :func:`scipy.signal.lfilter`, after the basis activations of all
sub-steps have been computed in one array operation. :func:`rollout_stepwise` is the same
integration written step by step; both agree to rounding error.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.signal import lfilter, lfiltic

ALPHA_Z = 25.0
BETA_Z = ALPHA_Z / 4.0
ALPHA_X = 4.0


def basis_centres(n_basis: int, alpha_x: float = ALPHA_X) -> tuple[np.ndarray, np.ndarray]:
    """Centres ``c_i`` and widths ``h_i`` of the Gaussian bases (eq. 3), evenly spaced in phase
    time.

    Parameters
    ----------
    n_basis : int
        Number of basis functions per dimension.
    alpha_x : float
        Decay rate of the canonical system (eq. 4).

    Returns
    -------
    centres, widths : ndarray, shape (n_basis,)
        Centres in phase ``x`` and inverse squared widths, each basis overlapping its neighbours.
    """
    if n_basis < 1:
        raise ValueError(f"a DMP needs at least one basis function, got {n_basis}")
    centres = np.exp(-alpha_x * np.linspace(0.0, 1.0, n_basis))
    if n_basis == 1:
        return centres, np.ones(1)
    gaps = np.diff(centres)
    widths = 1.0 / np.concatenate([gaps, gaps[-1:]]) ** 2
    return centres, widths


def phase(s: np.ndarray, alpha_x: float = ALPHA_X) -> np.ndarray:
    """The canonical system (eq. 4) in closed form: ``x(s) = exp(-alpha_x s)``, ``s = t / tau``."""
    return np.exp(-alpha_x * np.asarray(s, dtype=float))


def forcing_features(x: np.ndarray, centres: np.ndarray, widths: np.ndarray) -> np.ndarray:
    """Normalised, phase-gated basis activations ``x psi_i(x) / sum_j psi_j(x)`` (eqs. 2-3).

    Parameters
    ----------
    x : ndarray, shape (n,)
        Phase values.
    centres, widths : ndarray, shape (n_basis,)

    Returns
    -------
    ndarray, shape (n, n_basis)
        The forcing term at ``x`` is ``alpha_z beta_z * features @ w``.
    """
    x = np.asarray(x, dtype=float)[:, None]
    psi = np.exp(-widths * (x - centres) ** 2)
    return x * psi / np.maximum(psi.sum(axis=1, keepdims=True), 1e-300)


def _euler_step_in_phase(duration: float, dt: float, substeps: int) -> float:
    if not np.isfinite(duration) or duration <= 0:
        raise ValueError(f"a DMP duration must be positive, got {duration}")
    if substeps < 1:
        raise ValueError(f"substeps must be at least 1, got {substeps}")
    return dt / (substeps * duration)


def rollout(
    y0: np.ndarray,
    goal: np.ndarray,
    weights: np.ndarray,
    duration: float | np.ndarray,
    n_steps: int,
    dt: float,
    substeps: int = 10,
    n_basis: int | None = None,
) -> np.ndarray:
    """Positions of a DMP at the control instants ``t = 0, dt, ..., n_steps dt`` (eqs. 1-4).

    The DMP starts at rest at ``y0``. Several rollouts are computed together.

    Parameters
    ----------
    y0 : ndarray, shape (d,) or (r, d)
        Start position.
    goal : ndarray, shape (d,) or (r, d)
        Goal ``g``.
    weights : ndarray, shape (d, n_basis) or (r, d, n_basis)
        Forcing-term weights in metres.
    duration : float or ndarray of shape (r,)
        The temporal scaling ``tau`` in seconds.
    n_steps : int
        Number of control intervals.
    dt : float
        Control interval in seconds.
    substeps : int
        Euler steps per control interval.

    Returns
    -------
    ndarray, shape (n_steps + 1, d) or (r, n_steps + 1, d)
    """
    weights = np.asarray(weights, dtype=float)
    single = weights.ndim == 2
    weights = weights[None] if single else weights
    r, d, nb = weights.shape
    y0 = np.broadcast_to(np.asarray(y0, dtype=float), (r, d))
    goal = np.broadcast_to(np.asarray(goal, dtype=float), (r, d))
    durations = np.broadcast_to(np.asarray(duration, dtype=float), (r,))
    centres, widths = basis_centres(nb)
    n_sub = n_steps * substeps
    out = np.empty((r, n_steps + 1, d))
    for j in range(r):
        h = _euler_step_in_phase(float(durations[j]), dt, substeps)
        features = forcing_features(phase(h * np.arange(n_sub)), centres, widths)
        forcing = ALPHA_Z * BETA_Z * (features @ weights[j].T)  # (n_sub, d)
        a1 = -(2.0 - h * ALPHA_Z)
        a2 = 1.0 - h * ALPHA_Z + h * h * ALPHA_Z * BETA_Z
        e0 = y0[j] - goal[j]
        # e[1] = e[0] + h z[0] with z[0] = 0; e[k+2] follows from f[k].
        e = np.empty((n_sub + 1, d))
        e[0] = e0
        e[1] = e0
        zi = np.stack([lfiltic([h * h], [1.0, a1, a2], [e0[i], e0[i]]) for i in range(d)], axis=1)
        e[2:] = lfilter([h * h], [1.0, a1, a2], forcing[: n_sub - 1], axis=0, zi=zi)[0]
        out[j] = e[::substeps] + goal[j]
    return out[0] if single else out


def rollout_stepwise(
    y0: np.ndarray,
    goal: np.ndarray,
    weights: np.ndarray,
    duration: float,
    n_steps: int,
    dt: float,
    substeps: int = 10,
) -> np.ndarray:
    """:func:`rollout` for one DMP, integrated one explicit Euler step at a time (eq. 1).

    Slow; it defines what :func:`rollout` computes and serves to check it.
    """
    y = np.asarray(y0, dtype=float).copy()
    goal = np.asarray(goal, dtype=float)
    weights = np.asarray(weights, dtype=float)
    z = np.zeros_like(y)
    centres, widths = basis_centres(weights.shape[1])
    h = _euler_step_in_phase(duration, dt, substeps)
    out = [y.copy()]
    for k in range(n_steps * substeps):
        x = np.exp(-ALPHA_X * h * k)
        psi = np.exp(-widths * (x - centres) ** 2)
        f = ALPHA_Z * BETA_Z * x * (weights @ psi) / psi.sum()
        dz = ALPHA_Z * (BETA_Z * (goal - y) - z) + f
        y = y + h * z
        z = z + h * dz
        if (k + 1) % substeps == 0:
            out.append(y.copy())
    return np.array(out)


def fit_weights(
    demonstration: np.ndarray, n_basis: int, regularization: float = 1e-8
) -> tuple[np.ndarray, np.ndarray]:
    """Weights and goal that imitate a demonstrated path (Ijspeert et al. 2013, sec. 2.1.3).

    The target forcing term follows from eq. 1 solved for ``f`` along the demonstration; the
    weights are its regularised least-squares fit on the features of :func:`forcing_features`.

    Parameters
    ----------
    demonstration : ndarray, shape (n, d)
        Positions sampled evenly in phase time ``s = t / tau`` over ``[0, 1]``, starting at
        rest. In phase time the fit does not depend on ``tau``: the same weights replay the path
        faster or slower when the duration changes.
    n_basis : int
    regularization : float
        Ridge penalty on the weights.

    Returns
    -------
    weights : ndarray, shape (d, n_basis)
    goal : ndarray, shape (d,)
        The demonstration's last position.
    """
    demo = np.asarray(demonstration, dtype=float)
    n = demo.shape[0]
    s = np.linspace(0.0, 1.0, n)  # phase time t / tau over the demonstration
    ds = s[1] - s[0]
    yd = np.gradient(demo, ds, axis=0)
    ydd = np.gradient(yd, ds, axis=0)
    goal = demo[-1]
    target = (ydd - ALPHA_Z * (BETA_Z * (goal - demo) - yd)) / (ALPHA_Z * BETA_Z)
    centres, widths = basis_centres(n_basis)
    features = forcing_features(phase(s), centres, widths)
    gram = features.T @ features + regularization * np.eye(n_basis)
    weights = np.linalg.solve(gram, features.T @ target).T
    return weights, goal


@dataclass(frozen=True)
class DMP:
    """A discrete DMP over ``d`` dimensions with ``n_basis`` bases per dimension.

    Parameters
    ----------
    n_basis : int
    dt : float
        Control interval in seconds.
    n_steps : int
        Control intervals per rollout.
    substeps : int
        Euler steps per control interval.
    """

    n_basis: int = 5
    dt: float = 0.04
    n_steps: int = 50
    substeps: int = 10

    def rollout(self, y0, goal, weights, duration) -> np.ndarray:
        """Positions at the control instants; see :func:`rollout`."""
        return rollout(y0, goal, weights, duration, self.n_steps, self.dt, self.substeps)

    def fit(self, demonstration) -> tuple[np.ndarray, np.ndarray]:
        """Weights and goal imitating ``demonstration``; see :func:`fit_weights`."""
        return fit_weights(demonstration, self.n_basis)
