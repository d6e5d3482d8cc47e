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

:meth:`AdverbGrounding.save` writes a grounding with a named regressor as its recipe (the
training tuples, the regressor and its seed, the grammar and axes) in the JSON format of
:mod:`adverbs.grounding.model_file`; :func:`load_grounding` reads one and fits it again, which gives
the same model. No model file is ever unpickled.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from scipy.sparse import issparse
from sklearn.base import BaseEstimator, RegressorMixin, clone
from sklearn.compose import TransformedTargetRegressor
from sklearn.exceptions import ConvergenceWarning, DataConversionWarning, NotFittedError
from sklearn.pipeline import make_pipeline
from sklearn.preprocessing import StandardScaler
from sklearn.utils.validation import validate_data

import adverbs.grounding.model_file as model_file
import adverbs.grounding.recipe as recipe
from adverbs.errors import GroundingError, ModelFileError
from adverbs.grounding.recipe import RefitWarning
from adverbs.grounding.regressors import (
    REGRESSOR_FAILURES,
    REGRESSORS,
    make_regressor,
    regressor_params,
)

__all__ = [
    "AdverbGrounding",
    "GroundingError",
    "ModelFileError",
    "NotFittedGroundingError",
    "RefitWarning",
    "REGRESSORS",
    "make_regressor",
    "regressor_params",
    "load_grounding",
]


class NotFittedGroundingError(GroundingError, NotFittedError):
    """A grounding asked for a step before it was fitted (scikit-learn's ``NotFittedError``)."""


class AdverbGrounding(RegressorMixin, BaseEstimator):
    """Λ(l, τ) → δτ as a scikit-learn regressor over ``X = [τ, l]``.

    Parameters
    ----------
    regressor : str or estimator
        A name from :data:`REGRESSORS` or an unfitted scikit-learn regressor (cloned). Only a
        grounding with a named regressor can be saved.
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
    n_features_in_ : int
        Columns of ``X``: ``n_tau_`` plus the axes.
    X_train_, y_train_ : ndarray
        The tuples it was fitted on (``save`` writes them); ``y_train_`` as given, 1-D or 2-D.
    model_ : estimator
        The fitted pipeline (standardised inputs and outputs around the regressor).
    """

    def __init__(
        self,
        regressor: str | BaseEstimator = "mlp",
        low: Sequence[float] | None = None,
        high: Sequence[float] | None = None,
        axes: tuple[str, ...] | None = None,
        grammar: str | None = None,
        random_state: int | None = None,
    ) -> None:
        self.regressor = regressor
        self.low = low
        self.high = high
        self.axes = axes
        self.grammar = grammar
        self.random_state = random_state

    def __sklearn_tags__(self):
        tags = super().__sklearn_tags__()
        tags.target_tags.single_output = True
        tags.target_tags.multi_output = True
        tags.input_tags.sparse = False
        return tags

    def _regressor(self) -> BaseEstimator:
        if isinstance(self.regressor, str):
            return make_regressor(self.regressor, self.random_state)
        if not hasattr(self.regressor, "fit") or not hasattr(self.regressor, "predict"):
            raise GroundingError(
                f"regressor must be a name or an estimator, got {self.regressor!r}"
            )
        return clone(self.regressor)

    def _validate(self, X, y=None, fitting: bool = False):
        """``validate_data`` with its errors as :class:`GroundingError` (still ValueErrors)."""
        if issparse(X) or issparse(y):
            raise GroundingError(
                "AdverbGrounding takes dense arrays, not sparse input: its "
                "inputs are a few dense columns [τ, l]; convert with .toarray()"
            )
        try:
            if fitting:
                # Two samples and two columns at least: one task coordinate and one axis.
                return validate_data(
                    self,
                    X,
                    y,
                    dtype=np.float64,
                    y_numeric=True,
                    multi_output=True,
                    ensure_min_samples=2,
                    ensure_min_features=2,
                )
            return validate_data(self, X, dtype=np.float64, reset=False)
        except ValueError as error:
            raise GroundingError(str(error)) from None

    def fit(self, X, y) -> AdverbGrounding:
        """Fit on ``X = [τ, l]`` (shape ``(m, n_tau + n_axes)``) and ``y = δτ`` (``(m, n_tau)``,
        or ``(m,)`` for one task coordinate, which ``predict`` then returns 1-D too)."""
        X, y = self._validate(X, y, fitting=True)
        y = np.asarray(y, dtype=np.float64)
        targets = y[:, None] if y.ndim == 1 else y
        if X.shape[1] <= targets.shape[1]:
            raise GroundingError(
                f"X has {X.shape[1]} feature(s), but a grounding needs the {targets.shape[1]} "
                f"task coordinate(s) of y plus at least one phrase axis"
            )
        if self.axes is not None and X.shape[1] - targets.shape[1] != len(self.axes):
            raise GroundingError(
                f"X has {X.shape[1] - targets.shape[1]} phrase columns, the grammar has "
                f"{len(self.axes)} axes"
            )
        regressor = self._regressor()
        neighbours = getattr(regressor, "n_neighbors", None)
        if isinstance(neighbours, int) and X.shape[0] < neighbours:
            raise GroundingError(
                f"the {self._regressor_name()} regressor averages {neighbours} neighbours, so it "
                f"needs at least {neighbours} tuples; got {X.shape[0]}"
            )
        self.n_tau_ = targets.shape[1]
        self.n_tuples_ = X.shape[0]
        self.X_train_, self.y_train_ = X.copy(), y.copy()
        self.model_ = TransformedTargetRegressor(
            regressor=make_pipeline(StandardScaler(), regressor), transformer=StandardScaler()
        )
        try:
            with warnings.catch_warnings():
                # An iteration cap reached on thirty tuples is not worth a warning to the user,
                # nor the one-column target a 1-D y becomes (multi-output regressors need 2-D).
                warnings.simplefilter("ignore", ConvergenceWarning)
                warnings.simplefilter("ignore", DataConversionWarning)
                self.model_.fit(X, targets)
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

    def __sklearn_is_fitted__(self) -> bool:
        return hasattr(self, "model_")

    def _check_fitted(self) -> None:
        if not hasattr(self, "model_"):
            raise NotFittedGroundingError(
                "this AdverbGrounding is not fitted yet: call fit first (or load a model file)"
            )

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

    def _steps(self, X: np.ndarray, clip: bool) -> np.ndarray:
        """Steps for validated rows ``X``, shape ``(m, n_tau)``, clipped into the task space."""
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

    def fit_tuples(self, taus, vectors, deltas) -> AdverbGrounding:
        """Fit on tuples ``(τ, l, δτ)`` given as three arrays."""
        return self.fit(
            np.hstack([np.atleast_2d(taus), np.atleast_2d(vectors)]), np.atleast_2d(deltas)
        )

    def predict(self, X, clip: bool = True) -> np.ndarray:
        """δτ for each row ``[τ, l]`` of ``X``, clipped so that ``τ + δτ`` lies in the task space
        (``clip=False`` gives the regressor's own step, for callers that clip later); 1-D when
        the grounding was fitted on a 1-D ``y``."""
        self._check_fitted()
        delta = self._steps(self._validate(X), clip)
        return delta[:, 0] if self.y_train_.ndim == 1 else delta

    def step(self, tau: Sequence[float], vector: Sequence[float]) -> np.ndarray:
        """Λ(l, τ) for one task parameter and one phrase vector, shape ``(n_tau,)``."""
        self._check_fitted()
        # The hot path of a search: a shape and finiteness check in place of validate_data.
        row = np.concatenate(
            [np.asarray(tau, dtype=float).ravel(), np.asarray(vector, dtype=float).ravel()]
        )
        if row.shape[0] != self.n_features_in_:
            raise GroundingError(
                f"a step needs {self.n_tau_} task coordinates and "
                f"{self.n_features_in_ - self.n_tau_} phrase values, got "
                f"{np.size(tau)} and {np.size(vector)}"
            )
        if not np.all(np.isfinite(row)):
            raise GroundingError(f"a step needs finite τ and phrase values, got {row.tolist()}")
        return self._steps(row[None, :], clip=True)[0]

    def save(
        self,
        path: str | Path,
        *,
        phrases: Sequence[str] | None = None,
        held_out: dict | None = None,
    ) -> Path:
        """Write the grounding's recipe to ``path`` atomically (see
        :mod:`adverbs.grounding.model_file`).

        Parameters
        ----------
        path : str or Path
        phrases : sequence of str, optional
            The phrase of each training tuple, recorded beside its vector.
        held_out : dict, optional
            ``folds``, ``mean_abs_error`` and ``no_step_mean_abs_error`` (one per task
            coordinate), the cross-validated error ``adverbs fit`` measured.
        """
        self._check_fitted()
        document = recipe.recipe_document(self, phrases, held_out)
        try:
            return model_file.write_document(path, document)
        except ModelFileError as error:
            raise GroundingError(
                f"cannot save this grounding: {error.key}: {error.message}"
            ) from None


def load_grounding(
    path: str | Path, grammar: Any = None, axes: Sequence[str] | None = None
) -> AdverbGrounding:
    """Read a model file written by :meth:`AdverbGrounding.save` and fit its recipe again.

    Given a grammar (or its ``axes``), refuses a grounding fitted for another grammar or other
    axes, naming both. A pickle is refused unread; any file that is not a model file, or is
    damaged or crafted, gives a :class:`ModelFileError` naming it and the key at fault.
    """
    path = Path(path)
    # 1. The document, read within bounds and checked key by key: JSON data, nothing that runs.
    document = model_file.check_document(model_file.read_document(path), path)
    # 2. Fitted for this grammar, by a regressor this version builds alike: refused now, not at
    #    the first step.
    recorded, regressor = recipe.check_recipe(document, path, grammar, axes)
    # 3. Fit the recipe again.
    space = document["task_space"] or {"low": None, "high": None}
    grounding = AdverbGrounding(
        regressor["name"],
        low=None if space["low"] is None else tuple(space["low"]),
        high=None if space["high"] is None else tuple(space["high"]),
        axes=recorded,
        grammar=document["grammar"],
        random_state=regressor["random_state"],
    )
    try:
        grounding.fit(*model_file.training_arrays(document))
    except GroundingError as error:
        raise ModelFileError(
            path, f"its training pairs cannot be fitted again ({error})", key="training.pairs"
        ) from None
    # 4. The same model as the one saved, bit for bit, or a warning saying how far it is off.
    recipe.warn_if_refit_differs(document, grounding, path)
    return grounding
