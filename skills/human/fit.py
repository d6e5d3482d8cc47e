"""Groundings from label files, and the grounding a teaching session starts with.

A grounding fitted here is the same estimator the experiments fit
(:func:`adverbs.skills.labels.fit_grounding`), trained on any label file, simulated or written by
people with ``adverbs label``, and saved with :meth:`adverbs.grounding.AdverbGrounding.save`,
which records the grammar's axes so that the model refuses to load against another grammar.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from adverbs.skills.core import Task
from adverbs.skills.labels import fit_grounding, generate_pairs, load_labels

DEFAULT_LABEL_SEED = 0


def fit_label_file(task: Task, grammar, labels: str | Path, regressor: str | None = None,
                   random_state: int = 0):
    """Fit a grounding on the labelled pairs of ``labels``.

    Returns
    -------
    grounding : AdverbGrounding
    pairs : list of LabelledPair
        The pairs it was fitted on.

    Raises
    ------
    adverbs.skills.labels.LabelFileError
        The file is unreadable, malformed, labelled for another grammar's axes or holds a
        phrase the grammar rejects (the message names the file and line).
    """
    pairs = load_labels(labels, grammar, task.task_space)
    regressor = regressor or task.default_regressor
    grounding = fit_grounding(pairs, grammar, task.task_space, regressor=regressor,
                              random_state=random_state)
    return grounding, pairs


def simulated_grounding(task: Task, grammar, seed: int = DEFAULT_LABEL_SEED,
                        regressor: str | None = None):
    """A grounding fitted on the task's noiseless simulated labels of ``seed``.

    ``task.training_pairs`` pairs are drawn and labelled as the experiments do, with the
    task's default regressor unless another is named.
    """
    rng = np.random.default_rng(seed)
    pairs = generate_pairs(task, rng=rng)
    return fit_grounding(pairs, grammar, task.task_space,
                         regressor=regressor or task.default_regressor, random_state=seed)


def holdout_errors(task: Task, grammar, pairs, regressor: str | None = None, folds: int = 5,
                   random_state: int = 0) -> dict | None:
    """How well a grounding fitted on part of ``pairs`` predicts the steps of the rest.

    Cross-validated mean absolute error of δτ per task coordinate (``mean_abs_error``), beside
    that of predicting no step at all (``no_step_mean_abs_error``), so a person can see whether
    their labels teach anything; the model file records it. ``None`` when there are too few
    pairs to split.
    """
    from sklearn.model_selection import KFold

    from adverbs.skills.labels import training_arrays

    if len(pairs) < 2 * folds:
        return None
    X, y = training_arrays(pairs, grammar)
    errors = np.zeros_like(y)
    for train, test in KFold(folds, shuffle=True, random_state=random_state).split(X):
        subset = [pairs[i] for i in train]
        grounding = fit_grounding(subset, grammar, task.task_space,
                                  regressor=regressor or task.default_regressor,
                                  random_state=random_state)
        errors[test] = np.abs(grounding.predict(X[test]) - y[test])
    return {"folds": folds, "mean_abs_error": errors.mean(axis=0).tolist(),
            "no_step_mean_abs_error": np.abs(y).mean(axis=0).tolist()}


def holdout_report(task: Task, held_out: dict) -> str:
    """One line for :func:`holdout_errors`' figures."""
    names = task.task_space.names
    parts = [f"{name} {m:.3g} (no step: {b:.3g})" for name, m, b in
             zip(names, held_out["mean_abs_error"], held_out["no_step_mean_abs_error"])]
    return f"{held_out['folds']}-fold held-out mean |δτ error|: " + ", ".join(parts)
