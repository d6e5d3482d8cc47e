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
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Iterable, Sequence

import numpy as np

from adverbs.atomic import write_text
from adverbs.skills.core import Task, TaskSpace
from adverbs.skills.errors import SkillError

__all__ = ["LabelledPair", "LabelFileError", "generate_pairs", "save_labels", "load_labels",
           "training_arrays", "fit_grounding"]


class LabelFileError(SkillError, ValueError):
    """A label file that cannot be read: ``path`` and 1-based ``line`` say where."""

    def __init__(self, path: str | Path, line: int | None, message: str, column: int | None = None):
        self.path = str(path)
        self.line = line
        self.column = column
        self.message = message
        where = self.path if line is None else f"{self.path}:{line}"
        if column is not None:
            where += f":{column}"
        super().__init__(f"{where}: {message}")


@dataclass(frozen=True)
class LabelledPair:
    """One training tuple: ``phrase`` says how the execution of ``tau_prime`` differs from
    that of ``tau``; ``delta = tau_prime - tau``."""

    phrase: str
    tau: tuple[float, ...]
    tau_prime: tuple[float, ...]

    @property
    def delta(self) -> tuple[float, ...]:
        return tuple(b - a for a, b in zip(self.tau, self.tau_prime))


def generate_pairs(task: Task, n: int | None = None, noise: float = 0.0, *,
                   rng: np.random.Generator, skill=None, labeller=None,
                   max_draws: int | None = None) -> list[LabelledPair]:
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
        raise RuntimeError(f"the labeller had something to say about {len(pairs)} of {max_draws} pairs")
    return pairs


def save_labels(path: str | Path, pairs: Iterable[LabelledPair], grammar) -> Path:
    """Write pairs as JSON Lines atomically, each line recording the grammar's name and axes."""
    path = Path(path)
    lines = []
    for pair in pairs:
        lines.append(json.dumps({
            "phrase": pair.phrase,
            "tau": list(pair.tau),
            "tau_prime": list(pair.tau_prime),
            "delta": list(pair.delta),
            "grammar": grammar.name,
            "axes": list(grammar.axes),
        }))
    write_text(path, "".join(line + "\n" for line in lines))
    return path


def _vector(value, name: str, path, lineno: int, dim: int | None) -> tuple[float, ...]:
    if not isinstance(value, list) or not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value):
        raise LabelFileError(path, lineno, f"{name!r} must be a list of numbers, got {value!r}")
    if dim is not None and len(value) != dim:
        raise LabelFileError(path, lineno, f"{name!r} must have {dim} entries, got {len(value)}")
    if not all(np.isfinite(value)):
        raise LabelFileError(path, lineno, f"{name!r} must be finite, got {value!r}")
    return tuple(float(v) for v in value)


def load_labels(path: str | Path, grammar, task_space: TaskSpace | None = None) -> list[LabelledPair]:
    """Read a label file, checking every line against ``grammar`` (and ``task_space``).

    Every phrase is parsed; a malformed line, a phrase the grammar rejects, another grammar's
    axes, a ``delta`` that is not ``tau_prime - tau`` or a τ outside the task space raises
    :class:`LabelFileError` with the file and line.
    """
    from adverbs import AdverbError

    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise LabelFileError(path, None, f"cannot read the label file ({exc.strerror})") from None
    except UnicodeDecodeError:
        raise LabelFileError(path, None, "the label file is not UTF-8 text") from None
    axes = list(grammar.axes)
    dim = None if task_space is None else task_space.dim
    pairs: list[LabelledPair] = []
    for lineno, line in enumerate(text.splitlines(), start=1):
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        try:
            record = json.loads(line)
        except json.JSONDecodeError as exc:
            raise LabelFileError(path, lineno, f"not a JSON object ({exc.msg})", exc.colno) from None
        if not isinstance(record, dict):
            raise LabelFileError(path, lineno, "each line must be a JSON object")
        missing = [k for k in ("phrase", "tau", "tau_prime", "axes") if k not in record]
        if missing:
            raise LabelFileError(path, lineno, f"missing field(s) {', '.join(missing)}")
        if record["axes"] != axes:
            raise LabelFileError(
                path, lineno,
                f"labelled for axes {record['axes']!r} (grammar {record.get('grammar')!r}), "
                f"not for the {grammar.name!r} grammar's axes {axes!r}",
            )
        phrase = record["phrase"]
        if not isinstance(phrase, str):
            raise LabelFileError(path, lineno, f"'phrase' must be text, got {phrase!r}")
        tau = _vector(record["tau"], "tau", path, lineno, dim)
        tau_prime = _vector(record["tau_prime"], "tau_prime", path, lineno, len(tau))
        pair = LabelledPair(phrase, tau, tau_prime)
        if "delta" in record:
            delta = _vector(record["delta"], "delta", path, lineno, len(tau))
            if not np.allclose(delta, pair.delta, rtol=1e-6, atol=1e-6):
                raise LabelFileError(path, lineno, f"'delta' {list(delta)} is not tau_prime - tau {list(pair.delta)}")
        if task_space is not None:
            for name, value in (("tau", tau), ("tau_prime", tau_prime)):
                if not task_space.contains(value):
                    raise LabelFileError(path, lineno, f"{name!r} {list(value)} lies outside the task space")
        try:
            grammar.parse(phrase)
        except AdverbError as exc:
            column = getattr(exc, "column", None)
            raise LabelFileError(path, lineno, f"phrase {phrase!r}: {getattr(exc, 'message', exc)}"
                                 + (f" (column {column} of the phrase)" if column else "")) from None
        pairs.append(pair)
    if not pairs:
        raise LabelFileError(path, None, "the label file holds no labelled pair")
    return pairs


def training_arrays(pairs: Sequence[LabelledPair], grammar) -> tuple[np.ndarray, np.ndarray]:
    """``X = [τ, l]`` and ``y = δτ`` for :class:`adverbs.grounding.AdverbGrounding`."""
    X = np.array([np.concatenate([p.tau, grammar.parse(p.phrase).vector]) for p in pairs])
    y = np.array([p.delta for p in pairs])
    return X, y


def fit_grounding(pairs: Sequence[LabelledPair], grammar, task_space: TaskSpace,
                  regressor="mlp", random_state=None):
    """A grounding fitted on ``pairs`` whose steps stay inside ``task_space``."""
    from adverbs.grounding import AdverbGrounding

    X, y = training_arrays(pairs, grammar)
    grounding = AdverbGrounding(
        regressor=regressor, low=tuple(task_space.low), high=tuple(task_space.high),
        axes=tuple(grammar.axes), grammar=grammar.name, random_state=random_state,
    )
    return grounding.fit(X, y)
