"""Labelled pairs ``(l, τ, τ', δτ)``: the training data of an adverb-skill grounding.

Spiegel & Konidaris (2022, §3): draw pairs ``(τ, τ')`` uniformly from the task space, execute
both, let a person say in words how the second execution differs from the first, and keep
``δτ = τ' - τ``. Pairs the person has nothing to say about carry no phrase and are drawn
again, so a set of N pairs holds N phrases.

A label file is JSON Lines, one pair a line::

    {"phrase": "a little faster and much higher", "tau": [2.1, -3.0],
     "tau_prime": [1.7, 9.5], "delta": [-0.4, 12.5],
     "grammar": "ball-throw", "axes": ["speed", "height"]}

``phrase`` is the text the person wrote (it is parsed on loading, so labels from real people
drop in unchanged), ``delta`` must equal ``tau_prime - tau``, and ``axes`` must be the axes of
the grammar the file is loaded against. Blank lines and lines starting with ``#`` are skipped.
:mod:`adverbs.skills.labels.label_file` reads and checks the files (the fields ``adverbs label``
adds, duplicates, bounds); this module draws, saves and fits.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from pathlib import Path

import numpy as np

from adverbs.io.atomic import write_bytes
from adverbs.skills.core.protocols import Task, TaskSpace
from adverbs.skills.labels.label_file import LabelFileError, LabelledPair, read_label_file
from adverbs.skills.storage.journal import record_line

__all__ = [
    "LabelledPair",
    "LabelFileError",
    "generate_pairs",
    "save_labels",
    "load_labels",
    "training_arrays",
    "fit_grounding",
]


def generate_pairs(
    task: Task,
    n: int | None = None,
    noise: float = 0.0,
    *,
    rng: np.random.Generator,
    skill=None,
    labeller=None,
    max_draws: int | None = None,
) -> list[LabelledPair]:
    """Draw ``n`` labelled pairs (default ``task.training_pairs``) uniformly from the task space.

    Both task parameters of a pair are executed and the labeller compares the two outcomes.

    Parameters
    ----------
    task : Task
        Its task space is sampled, its skill executed and its labeller asked.
    n : int, optional
        Number of pairs (default ``task.training_pairs``).
    noise : float
        Label noise of the task's simulated labeller (unused when ``labeller`` is given).
    rng : numpy.random.Generator
        Every draw comes from it (the pairs and the default labeller's noise), so the same
        generator state gives the same pairs; there is deliberately no unseeded default.
    skill, labeller : optional
        Default ``task.make_skill()`` and ``task.make_labeller(noise, rng)``.
    max_draws : int, optional
        Pairs drawn at most before giving up (default ``100 * n``).
    """
    if not isinstance(rng, np.random.Generator):
        raise TypeError(f"rng must be a numpy.random.Generator, got {type(rng).__name__}")
    n = task.training_pairs if n is None else int(n)
    if n < 1:
        raise ValueError(f"the number of pairs must be positive, got {n}")
    skill = task.make_skill() if skill is None else skill
    labeller = task.make_labeller(noise, rng) if labeller is None else labeller
    max_draws = 100 * n if max_draws is None else max_draws
    pairs: list[LabelledPair] = []
    for _ in range(max_draws):
        if len(pairs) == n:
            break
        tau, tau_prime = task.task_space.sample(rng), task.task_space.sample(rng)
        first, second = skill.execute(tau), skill.execute(tau_prime)
        phrase = labeller.describe(first.result, second.result)
        if phrase is not None:
            pairs.append(LabelledPair(phrase, tuple(map(float, tau)), tuple(map(float, tau_prime))))
    if len(pairs) < n:
        raise RuntimeError(
            f"the labeller had something to say about {len(pairs)} of {max_draws} pairs"
        )
    return pairs


def save_labels(path: str | Path, pairs: Iterable[LabelledPair], grammar) -> Path:
    """Write pairs as JSON Lines atomically, each line recording the grammar's name and axes."""
    path = Path(path)
    write_bytes(
        path,
        b"".join(
            record_line(
                {
                    "phrase": pair.phrase,
                    "tau": list(pair.tau),
                    "tau_prime": list(pair.tau_prime),
                    "delta": list(pair.delta),
                    "grammar": grammar.name,
                    "axes": list(grammar.axes),
                }
            )
            for pair in pairs
        ),
    )
    return path


def load_labels(
    path: str | Path, grammar, task_space: TaskSpace | None = None
) -> list[LabelledPair]:
    """The labelled pairs of a label file, every line checked against ``grammar`` (and
    ``task_space``) by :func:`adverbs.skills.labels.label_file.read_label_file`.

    Raises
    ------
    LabelFileError
        A malformed line, a phrase the grammar rejects, another grammar's axes, a ``delta``
        that is not ``tau_prime - tau``, a τ outside the task space, a pair answered twice or
        not the pair its seed draws, with the file and line; or a file with no labelled pair.
    """
    answers = read_label_file(path, grammar, task_space)
    pairs = [pair for pair in (answer.labelled for answer in answers) if pair is not None]
    if not pairs:
        raise LabelFileError(path, None, "the label file holds no labelled pair")
    return pairs


def training_arrays(pairs: Sequence[LabelledPair], grammar) -> tuple[np.ndarray, np.ndarray]:
    """``X = [τ, l]`` and ``y = δτ`` for :class:`adverbs.grounding.estimator.AdverbGrounding`."""
    X = np.array([np.concatenate([p.tau, grammar.parse(p.phrase).vector]) for p in pairs])
    y = np.array([p.delta for p in pairs])
    return X, y


def fit_grounding(
    pairs: Sequence[LabelledPair],
    grammar,
    task_space: TaskSpace,
    regressor="mlp",
    random_state=None,
):
    """A grounding fitted on ``pairs`` whose steps stay inside ``task_space``."""
    from adverbs.grounding.estimator import AdverbGrounding

    X, y = training_arrays(pairs, grammar)
    grounding = AdverbGrounding(
        regressor=regressor,
        low=tuple(task_space.low),
        high=tuple(task_space.high),
        axes=tuple(grammar.axes),
        grammar=grammar.name,
        random_state=random_state,
    )
    return grounding.fit(X, y)
