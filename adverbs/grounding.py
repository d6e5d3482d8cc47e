"""Adverb-skill groundings: Λ(l, τ) → δτ learned by regression (Spiegel & Konidaris 2022, §3).

A grounding is fitted on tuples ``(l, τ, δτ)``: ``τ`` a task parameter, ``l`` the vector of a
phrase that says how the execution of ``τ + δτ`` differs from that of ``τ``. A search then
updates ``τ ← τ + Λ(l, τ)``.

:class:`AdverbGrounding` is a scikit-learn estimator over inputs ``X = [τ, l]`` (task
coordinates first, then the grammar's axes) and outputs ``y = δτ``. It wraps any regressor,
named (``"mlp"``, ``"svr"``, ``"knn"``, ``"gp"``, ``"linear"``) or given as an estimator.
Inputs and outputs are standardised, so one setting of each regressor serves any task's units.
Given the task space (``low``, ``high``), a predicted step never leaves it: ``τ + δτ`` is
clipped into the box.
"""

from __future__ import annotations

import pickle
import warnings
from pathlib import Path
from typing import Any, Sequence

import numpy as np
from sklearn.base import BaseEstimator, RegressorMixin, clone
from sklearn.compose import TransformedTargetRegressor
from sklearn.exceptions import ConvergenceWarning
from sklearn.pipeline import make_pipeline
from sklearn.preprocessing import StandardScaler

from adverbs.atomic import write_bytes
from adverbs.errors import AdverbError

__all__ = ["AdverbGrounding", "GroundingError", "REGRESSORS", "make_regressor", "load_grounding"]

FILE_FORMAT = "adverbs-grounding"
FILE_VERSION = 1


class GroundingError(AdverbError, ValueError):
    """A grounding cannot be built, fitted, saved or loaded as asked (says what and where)."""


def _mlp(random_state):
    from sklearn.neural_network import MLPRegressor

    # Thirty tuples are few for a network: L-BFGS fits them to convergence, and an L2 penalty
    # of 1 on standardised data keeps the learned step smooth between them.
    return MLPRegressor(
        hidden_layer_sizes=(50,), solver="lbfgs", alpha=1.0, max_iter=3000,
        random_state=random_state,
    )


def _svr(random_state):
    from sklearn.multioutput import MultiOutputRegressor
    from sklearn.svm import SVR

    return MultiOutputRegressor(SVR(C=3.0, epsilon=0.05, gamma="scale"))


def _knn(random_state):
    from sklearn.neighbors import KNeighborsRegressor

    return KNeighborsRegressor(n_neighbors=3, weights="distance")


def _gp(random_state):
    from sklearn.gaussian_process import GaussianProcessRegressor
    from sklearn.gaussian_process.kernels import RBF, ConstantKernel, WhiteKernel

    kernel = ConstantKernel(1.0) * RBF(length_scale=1.0) + WhiteKernel(0.1)
    return GaussianProcessRegressor(kernel=kernel, normalize_y=False, random_state=random_state)


def _linear(random_state):
    from sklearn.linear_model import Ridge

    return Ridge(alpha=1e-3)


REGRESSOR_FAILURES = (ValueError, TypeError, ArithmeticError, IndexError)
"""What a regressor raises for data it cannot fit or predict from (numpy's LinAlgError is a
ValueError); each becomes a :class:`GroundingError` naming the regressor."""

REGRESSORS = {"mlp": _mlp, "svr": _svr, "knn": _knn, "gp": _gp, "linear": _linear}
"""Named regressors: a feed-forward network (the paper's Ball-Throw choice), a multi-output
support-vector machine (the paper's Fetch Slide choice), k nearest neighbours, a Gaussian
process and ridge regression."""


def make_regressor(name: str, random_state=None) -> BaseEstimator:
    """A fresh regressor by name, or a :class:`GroundingError` naming the known ones."""
    try:
        factory = REGRESSORS[name]
    except (KeyError, TypeError):
        known = ", ".join(sorted(REGRESSORS))
        raise GroundingError(f"unknown regressor {name!r}; known regressors: {known}") from None
    return factory(random_state)


class AdverbGrounding(RegressorMixin, BaseEstimator):
    """Λ(l, τ) → δτ as a scikit-learn regressor over ``X = [τ, l]``.

    Parameters
    ----------
    regressor : str or estimator
        A name from :data:`REGRESSORS` or an unfitted scikit-learn regressor (cloned).
    low, high : sequence of float, optional
        The task space; when given, ``predict`` clips each step so that ``τ + δτ`` stays in it.
    axes : tuple of str, optional
        The grammar's axes, the order of the phrase part of ``X`` (recorded by ``save``).
    grammar : str, optional
        The grammar's name (recorded by ``save``).
    random_state : int, optional
        Seeds the regressor where it has randomness (the MLP's initial weights).

    Attributes
    ----------
    n_tau_ : int
        Task coordinates, learned from ``y``.
    n_tuples_ : int
        The tuples it was fitted on.
    model_ : estimator
        The fitted pipeline (standardised inputs and outputs around the regressor).
    """

    def __init__(self, regressor: str | BaseEstimator = "mlp", low: Sequence[float] | None = None,
                 high: Sequence[float] | None = None, axes: tuple[str, ...] | None = None,
                 grammar: str | None = None, random_state: int | None = None) -> None:
        self.regressor = regressor
        self.low = low
        self.high = high
        self.axes = axes
        self.grammar = grammar
        self.random_state = random_state

    def _regressor(self) -> BaseEstimator:
        if isinstance(self.regressor, str):
            return make_regressor(self.regressor, self.random_state)
        if not hasattr(self.regressor, "fit") or not hasattr(self.regressor, "predict"):
            raise GroundingError(f"regressor must be a name or an estimator, got {self.regressor!r}")
        return clone(self.regressor)

    def fit(self, X, y) -> "AdverbGrounding":
        """Fit on ``X = [τ, l]`` (shape ``(m, n_tau + n_axes)``) and ``y = δτ`` (``(m, n_tau)``)."""
        X = np.asarray(X, dtype=float)
        y = np.asarray(y, dtype=float)
        if y.ndim == 1:
            y = y[:, None]
        if X.ndim != 2 or y.ndim != 2 or X.shape[0] != y.shape[0] or X.shape[0] < 2:
            raise GroundingError(
                f"fit needs X of shape (m, n_tau + n_axes) and y of shape (m, n_tau) with m >= 2, "
                f"got {X.shape} and {y.shape}"
            )
        if X.shape[1] <= y.shape[1]:
            raise GroundingError(f"X has {X.shape[1]} columns, fewer than τ's {y.shape[1]} plus the axes")
        if self.axes is not None and X.shape[1] - y.shape[1] != len(self.axes):
            raise GroundingError(
                f"X has {X.shape[1] - y.shape[1]} phrase columns, the grammar has {len(self.axes)} axes"
            )
        if not (np.all(np.isfinite(X)) and np.all(np.isfinite(y))):
            raise GroundingError("fit data must be finite")
        regressor = self._regressor()
        neighbours = getattr(regressor, "n_neighbors", None)
        if isinstance(neighbours, int) and X.shape[0] < neighbours:
            raise GroundingError(
                f"the {self._regressor_name()} regressor averages {neighbours} neighbours, so it "
                f"needs at least {neighbours} tuples; got {X.shape[0]}"
            )
        self.n_tau_ = y.shape[1]
        self.n_features_in_ = X.shape[1]
        self.n_tuples_ = X.shape[0]
        self.model_ = TransformedTargetRegressor(
            regressor=make_pipeline(StandardScaler(), regressor),
            transformer=StandardScaler(),
        )
        try:
            with warnings.catch_warnings():
                # An iteration cap reached on thirty tuples is not worth a warning to the user.
                warnings.simplefilter("ignore", ConvergenceWarning)
                self.model_.fit(X, y)
        except REGRESSOR_FAILURES as error:
            del self.model_
            raise self._failure("cannot be fitted on {tuples} tuples", error) from None
        # A regressor can accept data it cannot predict from (a nearest-neighbour model told
        # fewer tuples than neighbours): one trial step here, so that no saved grounding fails
        # on its first phrase.
        try:
            self._predict_standardised(X[:1])
        except REGRESSOR_FAILURES as error:
            del self.model_
            raise self._failure("cannot predict after fitting on {tuples} tuples", error) from None
        return self

    def _regressor_name(self) -> str:
        return self.regressor if isinstance(self.regressor, str) else type(self.regressor).__name__

    def _failure(self, doing: str, error: Exception) -> GroundingError:
        """``doing`` may name ``{tuples}``, the number of tuples the regressor was given."""
        tuples = getattr(self, "n_tuples_", "an unknown number of")
        return GroundingError(
            f"the {self._regressor_name()} regressor {doing.format(tuples=tuples)} "
            f"({type(error).__name__}: {error})"
        )

    def _predict_standardised(self, X: np.ndarray) -> np.ndarray:
        # The same arithmetic as model_.predict, without re-validating the input at every
        # layer: a search asks for one step at a time, where the checks cost more than the model.
        pipeline = self.model_.regressor_
        inputs = pipeline[0]
        Z = (X - inputs.mean_) / inputs.scale_
        raw = np.asarray(pipeline[-1].predict(Z), dtype=float).reshape(len(X), self.n_tau_)
        outputs = self.model_.transformer_
        return raw * outputs.scale_ + outputs.mean_

    def fit_tuples(self, taus, vectors, deltas) -> "AdverbGrounding":
        """Fit on tuples ``(τ, l, δτ)`` given as three arrays."""
        return self.fit(np.hstack([np.atleast_2d(taus), np.atleast_2d(vectors)]), np.atleast_2d(deltas))

    def predict(self, X, clip: bool = True) -> np.ndarray:
        """δτ for each row ``[τ, l]`` of ``X``, clipped so that ``τ + δτ`` lies in the task space
        (``clip=False`` gives the regressor's own step, for callers that clip later)."""
        if not hasattr(self, "model_"):
            raise GroundingError("this grounding is not fitted yet: call fit first")
        X = np.asarray(X, dtype=float)
        if X.ndim != 2 or X.shape[1] != self.n_features_in_:
            raise GroundingError(f"predict needs rows of {self.n_features_in_} values, got shape {X.shape}")
        try:
            delta = self._predict_standardised(X)
        except REGRESSOR_FAILURES as error:
            raise self._failure("fitted on {tuples} tuples cannot predict", error) from None
        if clip and (self.low is not None or self.high is not None):
            tau = X[:, : self.n_tau_]
            low = -np.inf if self.low is None else np.asarray(self.low, dtype=float)
            high = np.inf if self.high is None else np.asarray(self.high, dtype=float)
            delta = np.clip(tau + delta, low, high) - tau
        return delta

    def step(self, tau: Sequence[float], vector: Sequence[float]) -> np.ndarray:
        """Λ(l, τ) for one task parameter and one phrase vector."""
        row = np.concatenate([np.asarray(tau, dtype=float), np.asarray(vector, dtype=float)])
        return self.predict(row[None, :])[0]

    def save(self, path: str | Path) -> Path:
        """Write the fitted grounding to ``path`` atomically, recording the grammar's axes."""
        if not hasattr(self, "model_"):
            raise GroundingError("only a fitted grounding can be saved")
        if self.axes is None:
            raise GroundingError("set axes (the grammar's axes) before saving a grounding")
        path = Path(path)
        payload = {
            "format": FILE_FORMAT,
            "version": FILE_VERSION,
            "grammar": self.grammar,
            "axes": tuple(self.axes),
            "estimator": self,
        }
        write_bytes(path, pickle.dumps(payload, protocol=pickle.HIGHEST_PROTOCOL))
        return path


def load_grounding(path: str | Path, grammar: Any = None, axes: Sequence[str] | None = None
                   ) -> AdverbGrounding:
    """Read a grounding written by :meth:`AdverbGrounding.save`.

    Given a grammar (or its ``axes``), refuses a grounding fitted for other axes. A file that
    is not a grounding, or is cut short, gives a :class:`GroundingError` naming it.
    """
    path = Path(path)
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise GroundingError(f"{path}: cannot read the grounding file ({exc.strerror})") from None
    try:
        payload = pickle.loads(data)
    except Exception as exc:  # a truncated or foreign file fails in many ways inside pickle
        raise GroundingError(f"{path}: not a grounding file or corrupt ({type(exc).__name__})") from None
    if not isinstance(payload, dict) or payload.get("format") != FILE_FORMAT:
        raise GroundingError(f"{path}: not a grounding file")
    if payload.get("version") != FILE_VERSION:
        raise GroundingError(f"{path}: grounding file version {payload.get('version')!r}, expected {FILE_VERSION}")
    estimator = payload.get("estimator")
    if not isinstance(estimator, AdverbGrounding) or not hasattr(estimator, "model_"):
        raise GroundingError(f"{path}: the file holds no fitted grounding")
    expected = tuple(grammar.axes) if grammar is not None else (tuple(axes) if axes is not None else None)
    recorded = tuple(payload["axes"])
    if expected is not None and expected != recorded:
        name = f" {payload.get('grammar')!r}" if payload.get("grammar") else ""
        raise GroundingError(
            f"{path}: the grounding was fitted for the grammar{name} with axes {recorded}, "
            f"not for axes {expected}"
        )
    return estimator
