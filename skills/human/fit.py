"""Groundings from label files, and the grounding a teaching session starts with.

A grounding fitted here is the same estimator the experiments fit
(:func:`adverbs.skills.labels.labelled.fit_grounding`), trained on any label file, simulated or
written by people with ``adverbs label``, and saved with
:meth:`adverbs.grounding.estimator.AdverbGrounding.save`, which records the grammar's axes so that
the model refuses to load against another grammar.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from adverbs.skills.core.protocols import Task
from adverbs.skills.labels.labelled import fit_grounding, generate_pairs, load_labels

DEFAULT_LABEL_SEED = 0


def fit_label_file(
    task: Task, grammar, labels: str | Path, regressor: str | None = None, random_state: int = 0
):
    """Fit a grounding on the labelled pairs of ``labels``.

    Returns
    -------
    grounding : AdverbGrounding
    pairs : list of LabelledPair
        The pairs it was fitted on.

    Raises
    ------
    adverbs.skills.labels.labelled.LabelFileError
        The file is unreadable, malformed, labelled for another grammar's axes or holds a
        phrase the grammar rejects (the message names the file and line).
    """
    pairs = load_labels(labels, grammar, task.task_space)
    regressor = regressor or task.default_regressor
    grounding = fit_grounding(
        pairs, grammar, task.task_space, regressor=regressor, random_state=random_state
    )
    return grounding, pairs


def simulated_grounding(
    task: Task, grammar, seed: int = DEFAULT_LABEL_SEED, regressor: str | None = None
):
    """A grounding fitted on the task's noiseless simulated labels of ``seed``.

    ``task.training_pairs`` pairs are drawn and labelled as the experiments do, with the
    task's default regressor unless another is named.
    """
    rng = np.random.default_rng(seed)
    pairs = generate_pairs(task, rng=rng)
    return fit_grounding(
        pairs,
        grammar,
        task.task_space,
        regressor=regressor or task.default_regressor,
        random_state=seed,
    )


PAIRS_PER_FOLD = 2
"""The fewest pairs a held-out fold may hold (so that each held-out score is of more than one)."""


def holdout_skipped(pairs, folds: int = 5) -> str | None:
    """Why :func:`holdout_errors` gives no score for ``pairs``, or ``None`` when it gives one."""
    needed = PAIRS_PER_FOLD * folds
    if len(pairs) >= needed:
        return None
    return (
        f"{len(pairs)} labelled pair{'' if len(pairs) == 1 else 's'} are too few for "
        f"{folds}-fold cross-validation, which needs at least {needed} ({PAIRS_PER_FOLD} "
        f"per fold)"
    )


def holdout_errors(
    task: Task, grammar, pairs, regressor: str | None = None, folds: int = 5, random_state: int = 0
) -> dict | None:
    """How well a grounding fitted on part of ``pairs`` predicts the steps of the rest.

    Cross-validated mean absolute error of δτ per task coordinate (``mean_abs_error``), beside
    that of predicting no step at all (``no_step_mean_abs_error``), so a person can see whether
    their labels teach anything; the model file records it. ``None`` when there are too few
    pairs to split (:func:`holdout_skipped` says why).
    """
    from sklearn.model_selection import KFold

    from adverbs.skills.labels.labelled import training_arrays

    if holdout_skipped(pairs, folds):
        return None
    X, y = training_arrays(pairs, grammar)
    errors = np.zeros_like(y)
    for train, test in KFold(folds, shuffle=True, random_state=random_state).split(X):
        subset = [pairs[i] for i in train]
        grounding = fit_grounding(
            subset,
            grammar,
            task.task_space,
            regressor=regressor or task.default_regressor,
            random_state=random_state,
        )
        errors[test] = np.abs(grounding.predict(X[test]) - y[test])
    return {
        "folds": folds,
        "mean_abs_error": errors.mean(axis=0).tolist(),
        "no_step_mean_abs_error": np.abs(y).mean(axis=0).tolist(),
    }


def holdout_report(task: Task, held_out: dict) -> str:
    """One line for :func:`holdout_errors`' figures."""
    names = task.task_space.names
    parts = [
        f"{name} {m:.3g} (no step: {b:.3g})"
        for name, m, b in zip(names, held_out["mean_abs_error"], held_out["no_step_mean_abs_error"])
    ]
    return f"{held_out['folds']}-fold held-out mean |δτ error|: " + ", ".join(parts)


def axis_directions(task: Task, grammar, probe: float = 0.25) -> np.ndarray:
    """How each axis's positive word moves each task coordinate, as the task's own noiseless
    simulated person uses the words: shape ``(axes, coordinates)``, entries +1, -1 or 0.

    The person compares the centre of the task space with a point a fraction ``probe`` of one
    coordinate's range above and below it; the vectors of their phrases give the signs
    (Ball-Throw: "faster" lowers ``t_goal``, "higher" raises ``y_goal``).
    """
    space = task.task_space
    labeller = task.make_labeller(0.0, np.random.default_rng(0))
    centre = 0.5 * (space.lower + space.upper)
    signs = np.zeros((len(grammar.axes), space.dim))
    for coordinate in range(space.dim):
        for direction in (+1.0, -1.0):
            moved = centre.copy()
            moved[coordinate] += direction * probe * space.span[coordinate]
            phrase = labeller.describe(centre, moved)
            if phrase:
                signs[:, coordinate] += direction * grammar.embed(phrase)
    return np.sign(signs)


def _probe_points(space, per_axis: int = 5, samples: int = 200) -> np.ndarray:
    """A grid over the task space (``per_axis`` points a coordinate, up to three coordinates),
    or a seeded uniform sample beyond that."""
    if space.dim <= 3:
        axes = [np.linspace(lo, hi, per_axis) for lo, hi in zip(space.lower, space.upper)]
        return np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, space.dim)
    return space.sample(np.random.default_rng(0), samples)


def sign_warnings(task: Task, grammar, grounding) -> list[str]:
    """One warning per axis on which ``grounding`` moves the task the wrong way.

    For each axis, the grounding's mean step for its positive word ("higher") and for its
    negative word ("lower"), over a grid of the task space, must differ in the direction the
    task's own simulated person gives that word (:func:`axis_directions`) on every coordinate
    the word moves; a grounding fitted on labels with the words swapped fails this.
    """
    space = task.task_space
    directions = axis_directions(task, grammar)
    taus = _probe_points(space)
    units = tuple(space.units) + ("",) * space.dim
    warnings = []
    for a, (axis, (positive, negative)) in enumerate(grammar.poles.items()):
        means = []
        for word in (positive, negative):
            vector = np.tile(grammar.embed(word), (len(taus), 1))
            means.append(grounding.predict(np.hstack([taus, vector]), clip=False).mean(axis=0))
        for coordinate in np.flatnonzero(directions[a]):
            expected = directions[a, coordinate]
            if (means[0][coordinate] - means[1][coordinate]) * expected > 0:
                continue
            name, unit = space.names[coordinate], units[coordinate]
            unit = f" {unit}" if unit else ""
            warnings.append(
                f"axis {axis}: in this grounding '{positive}' moves {name} by "
                f"{means[0][coordinate]:+.3g}{unit} and '{negative}' by "
                f"{means[1][coordinate]:+.3g}{unit} on average over {len(taus)} task "
                f"parameters, but '{positive}' should {'raise' if expected > 0 else 'lower'} "
                f"{name} (as the task's simulated person uses the word); check the labels "
                f"that say {positive} or {negative}"
            )
    return warnings
