"""Synthetic skills of ``d`` coordinates, registered as a researcher's own package would.

Every task's parameter is ``τ ∈ [0, 1]^d`` and its outcome lies in the same box; a simulated
person compares two outcomes on ``d`` axes of their own (the grammar file
``synthetic/synth{d}.ccg``: brighter/dimmer, warmer/cooler, louder/quieter, ...) with
Algorithm 1's scale against the lamp example's thresholds, 5 %, 20 % and 40 % of the range
(nothing, "a little", the bare adverb, "much"). A search has converged when the noiseless
person has nothing to say. Four families, each for any ``d`` from 2 to 8:

``synth{d}``
    separable: ``r_i = τ_i + s_i 0.05 sin(3π τ_i)`` (``s_i`` alternating ``+1, -1``) and the
    person's axis ``i`` is coordinate ``i``.
``synth{d}-mixed``
    the same skill, but the person's axes mix the coordinates: they see ``Q (r' − r)`` for a
    fixed rotation ``Q`` (drawn once per ``d``, each axis leaning 20–50° away from any
    coordinate), as a person who stands at an angle to a workspace does.
``synth{d}-coupled``
    the skill's outcome couples the coordinates: ``r_i = τ_i ** exp(−κ (τ_{i+1} − ½))`` for
    ``i < d`` (``κ = 0.8``), the last coordinate as in ``synth{d}``. Each ``r_i`` rises with
    ``τ_{i+1}`` (by up to a third of the range), the box maps onto itself, so every target is
    reachable; the person speaks of each outcome coordinate.

``synth{d}-warped``
    held out, never tuned on: the person sees through another rotation (drawn from another
    seed) and each outcome coordinate is pushed by its neighbour,
    ``r_i = τ_i + 0.06 sin(2π τ_{i-1})``; the benchmark runs it with ``--families warped``.

A name ending in ``-words`` gives a person who only speaks (``describe``, as the lamp
example's), so that nothing but words reaches the searches and the oracle.

Noise ``σ`` (``make_labeller(σ, rng)``): the person perceives each seen difference ``z`` as
``z · exp(σ ε) + σ · 0.05 · ε'`` and, with probability ``σ / 2``, leaves out one of the axes
that deserve a word.

:func:`register` makes the tasks known to this process and to every worker it starts
(:func:`adverbs.skills.tasks.register_task`).
"""

from __future__ import annotations

import re
from functools import cache
from pathlib import Path

import numpy as np

from adverbs.skills.core import Outcome, Task, TaskSpace
from adverbs.skills.labels.wording import (
    LARGE,
    SMALL,
    checked,
    degree_words,
    levels_of,
    omit_one_of_many,
    seen_by_copies,
)

__all__ = ["make_task", "register", "task_names", "FAMILIES", "DIMENSIONS", "THRESHOLDS"]

FAMILIES = ("", "-mixed", "-coupled", "-warped")
DIMENSIONS = (2, 3, 4, 6, 8)
THRESHOLDS = (0.05, 0.20, 0.40)
COUPLING = 0.8
GRAMMARS = Path(__file__).resolve().parent / "synthetic"
_NAME = re.compile(r"synth([2-8])(-mixed|-coupled|-warped)?(-words)?")
WARP = 0.06


def task_names(dims=DIMENSIONS, families=FAMILIES, words: bool = False) -> list[str]:
    """The names of the tasks of ``dims`` and ``families`` (``"synth4-mixed"``, ...)."""
    suffix = "-words" if words else ""
    return [f"synth{d}{family}{suffix}" for family in families for d in dims]


@cache
def mixing(dim: int, seed: int = 1000) -> np.ndarray:
    """The fixed rotation the ``-mixed`` person sees through: rows are the person's axes.

    Drawn from a seed of its own until every axis leans at least 20° away from every coordinate
    (and at most 50° from its nearest), so that no axis is nearly a coordinate.
    """
    rng = np.random.default_rng(seed + dim)
    for _ in range(10_000):
        q, r = np.linalg.qr(np.eye(dim) + 0.8 * rng.standard_normal((dim, dim)))
        q = q * np.sign(np.diag(r))[None, :]
        nearest = np.degrees(np.arccos(np.clip(np.abs(q).max(axis=1), 0, 1)))
        if nearest.min() >= 20.0 and nearest.max() <= 50.0 and np.all(np.diag(q) > 0):
            return q.T
    raise RuntimeError(f"no rotation of {dim} coordinates met the bounds")


class SyntheticSkill:
    """``τ ∈ [0, 1]^d`` to an outcome in the same box (see the module docstring)."""

    def __init__(self, dim: int, coupled: bool = False, warped: bool = False) -> None:
        self.task_space = TaskSpace(
            names=tuple(f"x{i + 1}" for i in range(dim)), low=(0.0,) * dim, high=(1.0,) * dim
        )
        self.coupled, self.warped = coupled, warped
        self.signs = np.where(np.arange(dim) % 2 == 0, 1.0, -1.0)

    def outcome(self, tau: np.ndarray) -> np.ndarray:
        tau = np.asarray(tau, dtype=float)
        result = tau + self.signs * 0.05 * np.sin(3 * np.pi * tau)
        if self.coupled:
            exponent = np.exp(-COUPLING * (tau[..., 1:] - 0.5))
            result[..., :-1] = np.clip(tau[..., :-1], 0.0, 1.0) ** exponent
        if self.warped:
            # Each coordinate pushed by its neighbour's: r_i = τ_i + w sin(2π τ_{i-1}).
            result = tau + WARP * np.sin(2 * np.pi * np.roll(tau, 1, axis=-1))
        return np.clip(result, 0.0, 1.0)

    def execute(self, tau) -> Outcome:
        tau = self.task_space.check(tau)
        return Outcome(tau=tau, result=self.outcome(tau))


class SyntheticPerson:
    """Algorithm 1 on the person's own axes: ``describe``, ``levels``, ``raw`` and the
    vectorised ``sample_levels`` that the oracle asks."""

    def __init__(self, grammar, frame: np.ndarray, noise: float = 0.0, rng=None) -> None:
        if not np.isfinite(noise) or noise < 0:
            raise ValueError(f"noise must be a non-negative number, got {noise!r}")
        self.grammar = grammar
        self.frame = np.asarray(frame, dtype=float)
        self.noise = float(noise)
        self.rng = rng if rng is not None else np.random.default_rng(0)
        self._small = degree_words(grammar, ("a little",), SMALL)[0]
        self._large = degree_words(grammar, ("much",), LARGE)[0]

    def _said(self, first, seconds, copies: int, rng) -> np.ndarray:
        """Signed levels of shape ``(copies, m, axes)`` for each of ``seconds`` after ``first``."""
        delta = np.atleast_2d(np.asarray(seconds, dtype=float)) - np.asarray(first, dtype=float)
        seen = seen_by_copies(
            delta @ self.frame.T, copies, self.noise, self.noise * THRESHOLDS[0], rng
        )
        said = np.sign(seen).astype(int) * levels_of(np.abs(seen), THRESHOLDS)
        return omit_one_of_many(said, min(1.0, self.noise / 2), rng, per_copy=True)

    def sample_levels(self, first, seconds, copies: int, rng) -> np.ndarray:
        return self._said(first, seconds, copies, rng)

    def levels(self, first, second) -> tuple[int, ...]:
        return tuple(int(v) for v in self._said(first, second, 1, self.rng)[0, 0])

    def raw(self, levels) -> tuple[int, ...]:
        return tuple(int(v) for v in levels)

    def words(self, levels) -> str | None:
        parts = []
        for axis, value in zip(self.grammar.axes, levels):
            if value:
                pole = self.grammar.poles[axis][0 if value > 0 else 1]
                degree = {1: self._small + " ", 2: "", 3: self._large + " "}[abs(int(value))]
                parts.append(degree + pole)
        return " and ".join(parts) or None

    def describe(self, first, second) -> str | None:
        levels = self.levels(first, second)
        return checked(self.grammar, self.words(levels), levels)


class SpeakingPerson:
    """A :class:`SyntheticPerson` that offers nothing but its words."""

    def __init__(self, person: SyntheticPerson) -> None:
        self._person = person

    def describe(self, first, second) -> str | None:
        return self._person.describe(first, second)


@cache
def _grammar(dim: int):
    from adverbs import load_grammar

    return load_grammar(str(GRAMMARS / f"synth{dim}.ccg"))


def make_task(name: str, pairs: int | None = None) -> Task:
    """The task ``name`` (``synth4``, ``synth6-mixed``, ``synth8-coupled-words``, ...);
    ``pairs`` labelled pairs train the adverb searches (default ``15 d``)."""
    match = _NAME.fullmatch(name)
    if match is None:
        raise ValueError(f"not a synthetic task: {name!r} (synth2..synth8, -mixed, -coupled)")
    dim = int(match.group(1))
    family, words = match.group(2) or "", bool(match.group(3))
    frame = {"-mixed": mixing(dim), "-warped": mixing(dim, seed=2000)}.get(family, np.eye(dim))
    grammar_path = str(GRAMMARS / f"synth{dim}.ccg")

    def make_labeller(noise, rng):
        person = SyntheticPerson(_grammar(dim), frame, noise, rng)
        return SpeakingPerson(person) if words else person

    def converged(result, target) -> bool:
        seen = frame @ (np.asarray(target, dtype=float) - np.asarray(result, dtype=float))
        return bool(np.all(np.abs(seen) <= THRESHOLDS[0]))

    def error(result, target) -> float:
        return float(np.linalg.norm(np.asarray(result, dtype=float) - np.asarray(target)))

    coupled, warped = family == "-coupled", family == "-warped"
    skill = SyntheticSkill(dim, coupled, warped)
    return Task(
        name=name,
        grammar=grammar_path,
        make_skill=lambda: SyntheticSkill(dim, coupled, warped),
        make_labeller=make_labeller,
        error=error,
        converged=converged,
        convergence_error=THRESHOLDS[0],
        task_space=skill.task_space,
        default_regressor="mlp",
        training_pairs=int(pairs) if pairs is not None else 15 * dim,
        rollouts_per_update=max(6, 4 + int(3 * np.log(dim))),
        trials=20,
        max_corrections=30,
        max_episodes=500,
        exploration=(0.25, 0.05, 0.5),
        error_label="distance to the target",
    )


def register(names, pairs: int | None = None) -> None:
    """Register every task of ``names`` with :func:`adverbs.skills.tasks.register_task`."""
    from functools import partial

    from adverbs.skills.tasks import register_task

    for name in names:
        register_task(name, partial(make_task, name, pairs))
