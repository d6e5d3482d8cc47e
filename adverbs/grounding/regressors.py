"""The named regressors a grounding wraps, and their parameters as a model file records them.

Each name gives a fresh, unfitted scikit-learn regressor; the settings are chosen for the few
dozen labelled tuples a person gives (Spiegel & Konidaris 2022 fit their groundings on 30 and
50), on standardised inputs and outputs (see :class:`adverbs.grounding.estimator.AdverbGrounding`).
"""

from __future__ import annotations

import numbers
from typing import Any

import numpy as np
from sklearn.base import BaseEstimator

from adverbs.errors import GroundingError

__all__ = [
    "REGRESSORS",
    "REGRESSOR_FAILURES",
    "RANDOM_FITS",
    "MAX_REFIT_TUPLES",
    "make_regressor",
    "regressor_params",
]


def _mlp(random_state):
    from sklearn.neural_network import MLPRegressor

    # Thirty tuples are few for a network: L-BFGS fits them to convergence, and an L2 penalty
    # of 1 on standardised data keeps the learned step smooth between them.
    return MLPRegressor(
        hidden_layer_sizes=(50,),
        solver="lbfgs",
        alpha=1.0,
        max_iter=3000,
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


RANDOM_FITS = frozenset({"mlp"})
"""The named regressors whose fit draws random numbers (the MLP's initial weights): fitted again
from a model file, they give the same model only from the same seed."""

MAX_REFIT_TUPLES = {"gp": 500}
"""The most tuples a model file of a regressor may hold where the format's own bound is too many
to fit again in seconds on loading: a Gaussian process's fit grows with their cube (500 random
tuples take a few seconds, 1000 close to a minute)."""


def make_regressor(name: str, random_state=None) -> BaseEstimator:
    """A fresh regressor by name, or a :class:`GroundingError` naming the known ones."""
    try:
        factory = REGRESSORS[name]
    except (KeyError, TypeError):
        known = ", ".join(sorted(REGRESSORS))
        raise GroundingError(f"unknown regressor {name!r}; known regressors: {known}") from None
    return factory(random_state)


def _param_value(value):
    """A regressor parameter as JSON: scalars as they are, estimators and kernels as repr."""
    if value is None or isinstance(value, (bool, str)):
        return value
    if isinstance(value, numbers.Integral):
        return int(value)
    if isinstance(value, numbers.Real):
        return float(value) if np.isfinite(float(value)) else repr(value)
    if isinstance(value, (tuple, list)) and all(
        v is None or isinstance(v, (bool, str, numbers.Real)) for v in value
    ):
        return [_param_value(v) for v in value]
    return repr(value)


def regressor_params(name: str, random_state=None) -> dict[str, Any]:
    """The parameters of the named regressor as a model file records them."""
    params = make_regressor(name, random_state).get_params(deep=True)
    return {key: _param_value(params[key]) for key in sorted(params)}
