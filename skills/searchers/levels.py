"""What a person says for a displacement: per axis, a probability for each signed level.

A labelled pair ``(τ, τ', l)`` is a sample of what a person says at ``τ`` about ``τ'``: on
every adverb axis ``a`` the phrase's vector gives a signed level ``s_a`` in ``-3..3`` (0:
nothing said, 1: "a little", 2: the bare adverb, 3: "much"; Spiegel & Konidaris 2022,
Algorithm 1's scale, read back from the grammar's vector). :class:`PhraseLevelModel` learns
``P(s_a | τ, δ)`` with ``δ = τ' − τ`` from the pairs alone, per axis in three parts:

direction
    the coordinates it involves by logistic regressions of the sign of ``s_a`` on ``δ``
    (range-scaled), its direction among them by an ordinal regression of ``s_a`` on ``δ``
    (:mod:`adverbs.skills.searchers.directions`) give the axis's direction ``w_a``;
    ``u_a = w_a · δ`` is the displacement along the axis (for Ball-Throw's speed axis,
    ``−δt``; for a task whose axes mix the coordinates, their mix);
magnitude
    ``|s_a|`` from ``log |u_a|`` and ``τ``: the thresholds between levels grow with
    ``τ`` in both shipped tasks' people, and on a log scale they are offsets. Either an
    ordinal (cumulative-logit) model, ``P(|s| ≥ j) = σ(α log|u| − c_j − v_j · τ)`` with
    ``c_1 < c_2 < c_3``, or a multinomial logistic regression on the same features;
sign
    the sign of ``s_a`` is that of ``u_a`` but for a rate ``ε_a`` of flips counted on the
    pairs (a misjudged small displacement), never below ``1 / (2 (n + 1))``.

Inputs are range-scaled (``τ`` on the unit box, ``δ`` divided by the range), so one setting
of the penalties serves any task's units.
"""

from __future__ import annotations

import warnings

import numpy as np
from numpy.typing import ArrayLike
from sklearn.base import BaseEstimator
from sklearn.exceptions import ConvergenceWarning
from sklearn.linear_model import LogisticRegression
from threadpoolctl import threadpool_limits

from adverbs.language.semantics import SCALE_OF_MAXIMUM
from adverbs.skills.searchers.directions import axis_direction
from adverbs.skills.searchers.ordinal import (
    TINY,
    TOP,
    class_probabilities,
    fit_ordinal,
    log_magnitude,
    ordinal_cumulative,
    ordinal_level_proba,
    ordinal_shift,
)

__all__ = [
    "PhraseLevelModel",
    "phrase_levels",
    "pair_arrays",
    "grounding_arrays",
    "fit_level_model",
    "MAGNITUDES",
    "LEVELS",
]

MAGNITUDES = ("ordinal", "multinomial")
THRESHOLD_COORDINATES = ("own", "all")
LEVELS = np.arange(-TOP, TOP + 1)
"""The signed levels, in the order of the last axis of :meth:`PhraseLevelModel.log_proba`."""


def phrase_levels(vector: ArrayLike) -> np.ndarray:
    """The signed level on each axis of a phrase's (normalised) vector: ``-3..3``.

    A non-zero entry is never read as 0: "a little more higher" (a raw 1/2) is level 1.
    """
    v = np.asarray(vector, dtype=float) * SCALE_OF_MAXIMUM
    magnitude = np.clip(np.rint(np.abs(v)), 1, TOP)
    return np.where(np.abs(v) > 1e-9, np.sign(v) * magnitude, 0).astype(int)


def pair_arrays(pairs, grammar, space) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(τ, δ, levels)`` of labelled pairs: τ on the unit box, δ range-scaled, every phrase
    through ``grammar.parse``."""
    taus = np.array([space.to_unit(p.tau) for p in pairs], dtype=float)
    deltas = np.array([np.asarray(p.delta, dtype=float) / space.span for p in pairs])
    levels = np.array([phrase_levels(grammar.parse(p.phrase).vector) for p in pairs])
    return taus, deltas, levels


def grounding_arrays(grounding, space) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(τ, δ, levels)`` of the pairs a fitted grounding was trained on (its ``X_train_ =
    [τ, l]`` and ``y_train_ = δτ``), scaled as :func:`pair_arrays` scales them."""
    X = np.asarray(grounding.X_train_, dtype=float)
    deltas = np.asarray(grounding.y_train_, dtype=float).reshape(len(X), -1)
    n = space.dim
    if X.shape[1] <= n or deltas.shape[1] != n:
        raise ValueError(
            f"the grounding was trained on {X.shape[1]} inputs and {deltas.shape[1]} "
            f"outputs, not on a {n}-coordinate task space and its axes"
        )
    levels = np.array([phrase_levels(vector) for vector in X[:, n:]])
    return space.to_unit(X[:, :n]), deltas / space.span, levels


def fit_level_model(grounding, space, **params) -> PhraseLevelModel:
    """A :class:`PhraseLevelModel` fitted on the pairs ``grounding`` was trained on: the
    posterior search learns from exactly the labels the paper's update learns from."""
    return PhraseLevelModel(**params).fit(*grounding_arrays(grounding, space))


class PhraseLevelModel(BaseEstimator):
    """``P(s_a | τ, δ)`` for every axis ``a`` and signed level ``s_a`` (see the module docstring).

    Parameters
    ----------
    magnitude : {"ordinal", "multinomial"}
        How the level's size is learned from ``log |u|`` and ``τ``.
    penalty : float
        L2 weight of the ordinal model's slopes; the multinomial model's ``C`` is its inverse.
    magnitude_floor : float
        The weight of a uniform level in every magnitude probability: a size the pairs never
        showed (a skipped axis, a misjudged difference) stays possible. Signs get no such
        floor beyond ``min_flip_rate``: a person rarely says the wrong way, and when phrases
        disagree the belief should keep the region their signs allow.
    min_flip_rate : float
        The smallest rate of signs against the axis's direction.
    threshold_coordinates : {"own", "all"}
        The coordinates of ``τ`` the ordinal thresholds move with: those the axis's direction
        involves (a person judges a height by the height seen), or every one.
    asymmetric : bool
        Whether the ordinal thresholds may differ for displacements of either sign (a skill
        whose outcome bends: the same level of "higher" and "lower" takes different steps
        of ``τ``), with features ``[τ_c, sign(u), sign(u) τ_c]``.

    Attributes
    ----------
    directions_ : ndarray, shape (axes, n)
        Each axis's direction in range-scaled task space.
    flip_rate_ : ndarray, shape (axes,)
        Each axis's rate of signs against its direction.
    """

    def __init__(
        self,
        magnitude: str = "ordinal",
        penalty: float = 0.3,
        magnitude_floor: float = 0.1,
        min_flip_rate: float = 1e-3,
        threshold_coordinates: str = "all",
        asymmetric: bool = False,
    ) -> None:
        self.magnitude = magnitude
        self.penalty = penalty
        self.magnitude_floor = magnitude_floor
        self.min_flip_rate = min_flip_rate
        self.threshold_coordinates = threshold_coordinates
        self.asymmetric = asymmetric

    def fit(self, taus: np.ndarray, deltas: np.ndarray, levels: np.ndarray) -> PhraseLevelModel:
        """Fit on unit-box ``taus``, range-scaled ``deltas`` (both ``(m, n)``) and signed
        ``levels`` (``(m, axes)``)."""
        if self.magnitude not in MAGNITUDES:
            raise ValueError(
                f"unknown magnitude model {self.magnitude!r}; known: {', '.join(MAGNITUDES)}"
            )
        if self.threshold_coordinates not in THRESHOLD_COORDINATES:
            raise ValueError(
                f"unknown threshold_coordinates {self.threshold_coordinates!r}; known: "
                f"{', '.join(THRESHOLD_COORDINATES)}"
            )
        taus, deltas = np.atleast_2d(taus).astype(float), np.atleast_2d(deltas).astype(float)
        levels = np.atleast_2d(np.asarray(levels, dtype=int))
        if not (len(taus) == len(deltas) == len(levels)) or taus.shape != deltas.shape:
            raise ValueError(
                f"taus, deltas and levels need one row per pair, got shapes "
                f"{taus.shape}, {deltas.shape}, {levels.shape}"
            )
        if len(taus) < 2:
            raise ValueError(f"a level model needs at least 2 labelled pairs, got {len(taus)}")
        self.n_tau_, self.n_axes_ = taus.shape[1], levels.shape[1]
        # Problems of a few dozen rows and parameters: a second BLAS thread only waits on the
        # first, and on a busy machine that waiting costs ten times the fit.
        with threadpool_limits(limits=1):
            self._fit_axes(taus, deltas, levels)
        return self

    def _fit_axes(self, taus: np.ndarray, deltas: np.ndarray, levels: np.ndarray) -> None:
        self.directions_ = np.zeros((self.n_axes_, self.n_tau_))
        self.flip_rate_ = np.zeros(self.n_axes_)
        self.magnitude_models_ = []
        self.threshold_coordinates_ = []
        for axis in range(self.n_axes_):
            s = levels[:, axis]
            said = s != 0
            self.directions_[axis] = axis_direction(deltas, s)
            u = deltas @ self.directions_[axis]
            flips = int(np.sum(said & (np.sign(u) != np.sign(s))))
            self.flip_rate_[axis] = max(flips / (said.sum() + 1.0), float(self.min_flip_rate))
            own = np.flatnonzero(np.abs(self.directions_[axis]) > 1e-12)
            if self.threshold_coordinates == "all" or not len(own):
                own = np.arange(self.n_tau_)
            self.threshold_coordinates_.append(own)
            features = self._features(axis, taus, np.sign(u))
            self.magnitude_models_.append(
                self._fit_magnitude(log_magnitude(u), taus, features, np.abs(s))
            )

    def _features(self, axis: int, taus: np.ndarray, signs: np.ndarray) -> np.ndarray:
        """What the ordinal thresholds of ``axis`` move with, one row per ``τ``."""
        base = taus[:, self.threshold_coordinates_[axis]]
        if not self.asymmetric:
            return base
        signs = np.broadcast_to(np.asarray(signs, dtype=float), (len(base),))
        return np.column_stack([base, signs, signs[:, None] * base])

    def _shift(self, axis: int, tau: np.ndarray) -> np.ndarray:
        """The ordinal thresholds of ``axis`` at one execution, for ``u < 0, = 0, > 0``."""
        features = self._features(axis, np.tile(tau, (3, 1)), np.array([-1.0, 0.0, 1.0]))
        return ordinal_shift(self.magnitude_models_[axis][1], features)

    def _fit_magnitude(self, x, taus, features, magnitude):
        if self.magnitude == "ordinal":
            return ("ordinal", fit_ordinal(x, features, magnitude, float(self.penalty)))
        present = np.unique(magnitude)
        if len(present) == 1:
            return ("constant", int(present[0]))
        features = np.column_stack([x, taus])
        classifier = LogisticRegression(C=1.0 / float(self.penalty), max_iter=2000)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", ConvergenceWarning)
            classifier.fit(features, magnitude)
        return ("multinomial", classifier)

    def magnitude_proba(self, axis: int, taus: np.ndarray, deltas: np.ndarray) -> np.ndarray:
        """``P(|s_a| = j)`` for ``j = 0..TOP``: shape ``(m, TOP + 1)``."""
        taus, deltas = np.broadcast_arrays(np.atleast_2d(taus), np.atleast_2d(deltas))
        kind, model = self.magnitude_models_[axis]
        u = deltas @ self.directions_[axis]
        x = log_magnitude(u)
        if kind == "ordinal":
            features = self._features(axis, taus, np.sign(u))
            out = class_probabilities(ordinal_cumulative(model, x, features))
        else:
            out = np.zeros((len(x), TOP + 1))
            if kind == "constant":
                out[:, model] = 1.0
            else:
                out[:, model.classes_] = model.predict_proba(np.column_stack([x, taus]))
        floor = float(self.magnitude_floor)
        return (1.0 - floor) * out + floor / (TOP + 1)

    def axis_log_proba(self, tau: np.ndarray, u: np.ndarray, levels: np.ndarray) -> np.ndarray:
        """``log P(s_a = levels_a | τ, u_a)`` for one execution ``τ`` (unit box, shape ``(n,)``)
        and many displacements ``u`` along the axes (shape ``(m, axes)``, ``u_a = w_a · δ``):
        shape ``(m, axes)``.

        The same probabilities as :meth:`log_proba` at the one level heard on each axis, for
        all axes at once: the kernel every belief evaluates a phrase with.
        """
        tau = np.asarray(tau, dtype=float).reshape(-1)
        u = np.atleast_2d(np.asarray(u, dtype=float))
        levels = np.asarray(levels, dtype=int).reshape(-1)
        size = np.abs(levels)
        out = np.empty(u.shape)
        ordinal = [a for a, (kind, _) in enumerate(self.magnitude_models_) if kind == "ordinal"]
        if ordinal:
            alpha = np.array([self.magnitude_models_[a][1][0] for a in ordinal])
            shift = np.array([self._shift(a, tau) for a in ordinal])
            out[:, ordinal] = ordinal_level_proba(alpha, shift, u[:, ordinal], size[ordinal])
        for axis, (kind, model) in enumerate(self.magnitude_models_):
            if kind != "ordinal":
                x = log_magnitude(u[:, axis])
                if kind == "constant":
                    out[:, axis] = float(size[axis] == model)
                else:
                    features = np.column_stack([x, np.broadcast_to(tau, (len(x), len(tau)))])
                    p = np.zeros((len(x), TOP + 1))
                    p[:, model.classes_] = model.predict_proba(features)
                    out[:, axis] = p[:, size[axis]]
        floor = float(self.magnitude_floor)
        out = (1.0 - floor) * out + floor / (TOP + 1)
        agree = np.where(u > 0, 1.0, np.where(u < 0, 0.0, 0.5))
        eps = self.flip_rate_[None, :]
        positive = agree * (1 - eps) + (1 - agree) * eps
        sign = np.where(levels > 0, positive, np.where(levels < 0, 1 - positive, 1.0))
        return np.log(np.clip(out * sign, TINY, 1.0))

    def log_proba(self, taus: np.ndarray, deltas: np.ndarray) -> np.ndarray:
        """``log P(s_a = level | τ, δ)``: shape ``(m, axes, 2 TOP + 1)``, levels as :data:`LEVELS`.

        ``taus`` on the unit box and ``deltas`` range-scaled, broadcast against each other.
        """
        taus, deltas = np.broadcast_arrays(np.atleast_2d(taus), np.atleast_2d(deltas))
        out = np.empty((len(taus), self.n_axes_, len(LEVELS)))
        for axis in range(self.n_axes_):
            size = self.magnitude_proba(axis, taus, deltas)
            u = deltas @ self.directions_[axis]
            agree = np.where(u > 0, 1.0, np.where(u < 0, 0.0, 0.5))[:, None]
            eps = self.flip_rate_[axis]
            positive = agree * (1 - eps) + (1 - agree) * eps
            out[:, axis, TOP] = size[:, 0]
            out[:, axis, TOP + 1 :] = size[:, 1:] * positive
            out[:, axis, :TOP] = (size[:, 1:] * (1 - positive))[:, ::-1]
        return np.log(np.clip(out, TINY, 1.0))
