"""A grounding as a recipe: the model-file document a fitted grounding is saved as, the checks
that a loaded recipe was fitted for this grammar and refits to the same model, and the warning
when it does not quite (see :mod:`adverbs.grounding.model_file` for the format)."""

from __future__ import annotations

import numbers
import platform
import warnings
from collections.abc import Sequence
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path
from typing import Any

import numpy as np
import sklearn

import adverbs.grounding.model_file as model_file
from adverbs.errors import GroundingError, ModelFileError
from adverbs.grounding.regressors import MAX_REFIT_TUPLES, RANDOM_FITS, REGRESSORS, regressor_params

__all__ = ["RefitWarning", "recipe_document", "check_recipe", "warn_if_refit_differs"]


class RefitWarning(UserWarning):
    """A loaded model file, fitted again, does not give exactly the steps it gave when saved."""


def recipe_document(
    grounding: Any, phrases: Sequence[str] | None = None, held_out: dict | None = None
) -> dict:
    """The model-file document of a fitted :class:`~adverbs.grounding.estimator.AdverbGrounding`:
    its training tuples, its named regressor and seed, its grammar and axes.

    Raises :class:`~adverbs.errors.GroundingError` for a grounding that cannot be saved as a
    recipe (no axes, an unnamed regressor, an unseeded random fit, too many tuples).
    """
    if grounding.axes is None:
        raise GroundingError("set axes (the grammar's axes) before saving a grounding")
    if not isinstance(grounding.regressor, str):
        raise GroundingError(
            f"only a grounding with a named regressor ({', '.join(sorted(REGRESSORS))}) "
            f"can be saved: a model file names its regressor, which is fitted again on load"
        )
    seed = grounding.random_state
    if seed is not None and not isinstance(seed, numbers.Integral):
        raise GroundingError(f"random_state must be an integer or None to be saved, got {seed!r}")
    params = regressor_params(grounding.regressor, seed)
    if seed is None and grounding.regressor in RANDOM_FITS:
        raise GroundingError(
            f"set random_state (an integer) before saving a {grounding.regressor} "
            f"grounding: loading fits it again, and only a seeded fit gives "
            f"the same model"
        )
    most = MAX_REFIT_TUPLES.get(grounding.regressor, model_file.MAX_PAIRS)
    if grounding.n_tuples_ > most:
        raise GroundingError(
            f"a model file of the {grounding.regressor} regressor holds at most "
            f"{most} tuples (loading fits them again); this grounding has "
            f"{grounding.n_tuples_}"
        )
    if phrases is not None and len(phrases) != grounding.n_tuples_:
        raise GroundingError(f"{len(phrases)} phrases for {grounding.n_tuples_} training tuples")
    n_tau = grounding.n_tau_
    targets = grounding.y_train_.reshape(grounding.n_tuples_, n_tau)
    pairs = []
    for i, row in enumerate(grounding.X_train_):
        pair = {
            "tau": row[:n_tau].tolist(),
            "vector": row[n_tau:].tolist(),
            "delta": targets[i].tolist(),
        }
        if phrases is not None:
            pair["phrase"] = phrases[i]
        pairs.append(pair)
    try:
        bounds = {
            name: None
            if bound is None
            else np.broadcast_to(np.asarray(bound, dtype=float), (n_tau,)).tolist()
            for name, bound in (("low", grounding.low), ("high", grounding.high))
        }
    except ValueError:
        raise GroundingError(
            f"low and high must give {n_tau} bounds each, "
            f"got {grounding.low!r} and {grounding.high!r}"
        ) from None
    document = {
        "format": model_file.FORMAT,
        "version": model_file.VERSION,
        "grammar": grounding.grammar,
        "axes": list(grounding.axes),
        "task_space": None if grounding.low is None and grounding.high is None else bounds,
        "regressor": {
            "name": grounding.regressor,
            "random_state": None if seed is None else int(seed),
            "params": params,
        },
        "training": {
            "pairs": pairs,
            "delta_1d": grounding.y_train_.ndim == 1,
            "sha256": model_file.training_sha256(grounding.X_train_, grounding.y_train_),
            "fitted_steps": grounding._predict_standardised(grounding.X_train_).tolist(),
        },
        "versions": versions(),
    }
    if held_out is not None:
        document["held_out"] = held_out
    return document


def check_recipe(
    document: dict, path: str | Path, grammar: Any = None, axes: Sequence[str] | None = None
) -> tuple[tuple[str, ...], dict]:
    """The axes and the regressor recipe of a checked model-file document, once it is known
    to be fitted for ``grammar`` (or ``axes``) and to refit to the model it was saved from.

    Raises :class:`~adverbs.errors.ModelFileError` naming the file and the key at fault.
    """
    # Fitted for this grammar: refused now, not at the first step.
    recorded = tuple(document["axes"])
    if grammar is not None or axes is not None:
        expected = tuple(grammar.axes if grammar is not None else axes)
        name = getattr(grammar, "name", None)
        other_grammar = None not in (name, document["grammar"]) and name != document["grammar"]
        if expected != recorded or other_grammar:
            raise ModelFileError(
                path,
                f"the grounding was fitted for "
                f"{fitted_for(document['grammar'], recorded)}, not for "
                f"{fitted_for(name, expected)}",
            )
    # The regressor this version builds under that name must be the one the file records.
    recipe = document["regressor"]
    if recipe["name"] not in REGRESSORS:
        raise ModelFileError(
            path,
            f"unknown regressor {recipe['name']!r}; known regressors: "
            f"{', '.join(sorted(REGRESSORS))}",
            key="regressor.name",
        )
    most = MAX_REFIT_TUPLES.get(recipe["name"], model_file.MAX_PAIRS)
    if len(document["training"]["pairs"]) > most:
        raise ModelFileError(
            path,
            f"the {recipe['name']} regressor is fitted again from at most "
            f"{most} pairs, and this file holds "
            f"{len(document['training']['pairs'])}",
            key="training.pairs",
        )
    current = regressor_params(recipe["name"], recipe["random_state"])
    if recipe["random_state"] is None and recipe["name"] in RANDOM_FITS:
        raise ModelFileError(
            path,
            f"null, but the {recipe['name']} regressor is fitted again to "
            f"the same model only from a seed",
            key="regressor.random_state",
        )
    for key, value in recipe["params"].items():
        if key in current and current[key] != value:
            raise ModelFileError(
                path,
                f"the file's {recipe['name']} regressor has {key}={value!r}, this version "
                f"builds it with {key}={current[key]!r}, so fitting it again would give "
                f"another model; {model_file.REFIT}",
                key=f"regressor.params.{key}",
            )
    return recorded, recipe


def warn_if_refit_differs(document: dict, grounding: Any, path: str | Path) -> None:
    """Warn with a :class:`RefitWarning` when ``grounding``, fitted again from ``document``,
    does not give the saved steps bit for bit, saying by how much and with which libraries."""
    saved = np.array(document["training"]["fitted_steps"], dtype=float)
    refitted = grounding._predict_standardised(grounding.X_train_)
    if not np.array_equal(saved, refitted):
        then = ", ".join(f"{k} {v}" for k, v in document["versions"].items())
        now = ", ".join(f"{k} {v}" for k, v in versions().items())
        warnings.warn(
            RefitWarning(
                f"{path}: fitted again, the grounding's steps at its training pairs differ "
                f"from the saved ones by up to {np.max(np.abs(saved - refitted)):.3g} "
                f"(saved with {then}; here {now})"
            ),
            stacklevel=3,
        )


def _installed(distribution: str) -> str:
    try:
        return version(distribution)
    except PackageNotFoundError:  # a checkout used without installing it
        return "unknown"


def versions() -> dict[str, str]:
    return {
        "adverbs": _installed("adverbs"),
        "scikit-learn": sklearn.__version__,
        "numpy": np.__version__,
        "python": platform.python_version(),
    }


def fitted_for(grammar: str | None, axes: Sequence[str]) -> str:
    return (
        f"the grammar {grammar!r} with axes {tuple(axes)}"
        if grammar is not None
        else f"axes {tuple(axes)}"
    )
