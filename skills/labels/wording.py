"""How a simulated person puts a difference into words on the paper's degree scale.

Both simulated people (Ball-Throw's Algorithm 1, Fetch Slide's crowd worker) measure the
difference between two executions on each adverb axis, turn it into a level 0-3 against three
thresholds, and say each level with the grammar's words: level 1 with a small degree word ("a
little higher"), 2 with the bare adverb ("higher"), 3 with a large degree word ("much higher");
Spiegel & Konidaris 2022, Algorithm 1.
"""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction

import numpy as np

SMALL = Fraction(1, 2)
"""The scale of a small degree word: it makes a bare adverb's 2 into 1."""
LARGE = Fraction(3, 2)
"""The scale of a large degree word: it makes a bare adverb's 2 into 3."""


def level(magnitude: float, thresholds: Sequence[float]) -> int:
    """0, 1, 2 or 3 for a difference of ``magnitude`` against (none, bare, much) thresholds.

    At most ``none`` is not worth a word (0); above ``much`` is "much" (3); above ``bare`` the
    bare adverb (2); anything between is "a little" (1).
    """
    none, bare, much = thresholds
    if magnitude <= none:
        return 0
    if magnitude > much:
        return 3
    if magnitude > bare:
        return 2
    return 1


def levels_of(magnitudes, thresholds) -> np.ndarray:
    """:func:`level` of every entry of ``magnitudes`` (an array), against thresholds that
    broadcast against it (``thresholds[k]`` is the k-th of none, bare, much)."""
    magnitudes = np.asarray(magnitudes, dtype=float)
    none, bare, much = (np.asarray(t, dtype=float) for t in thresholds)
    # The thresholds are ordered, so the level is how many of them the magnitude exceeds.
    out = (magnitudes > none).astype(np.int64)
    out += magnitudes > bare
    out += magnitudes > much
    return out


def seen_by_copies(seen, copies: int, relative, absolute, rng) -> np.ndarray:
    """What ``copies`` draws of a person's perception make of the displacements ``seen``
    (shape ``(m, axes)``): ``seen · exp(relative · z₁) + absolute · z₂`` with standard normal
    ``z₁, z₂`` per copy and axis, shape ``(copies, m, axes)``.

    Each copy's draw is shared by all ``m`` displacements (common random numbers): every
    displacement still sees ``copies`` independent draws, so a share of copies estimates its
    likelihood as well as independent draws would, at a fraction of the random numbers, and
    the estimate varies smoothly from one candidate target to the next.
    """
    seen = np.atleast_2d(np.asarray(seen, dtype=float))
    axes = seen.shape[-1]
    if not np.any(relative) and not np.any(absolute):
        return np.broadcast_to(seen, (copies,) + seen.shape)
    scale = np.exp(relative * rng.standard_normal((copies, 1, axes)))
    shift = absolute * rng.standard_normal((copies, 1, axes))
    # Computed axis by axis, displacements innermost: numpy is slow on a short last axis.
    out = np.empty((axes, copies, len(seen)))
    for a in range(axes):
        np.multiply(seen[:, a], scale[:, :, a], out=out[a])
        out[a] += shift[:, :, a]
    return np.moveaxis(out, 0, -1)


def omit_one_of_many(levels, probability: float, rng, per_copy: bool = False) -> np.ndarray:
    """:func:`omit_one` for an array of level tuples (last axis), each drawn apart: with
    ``probability``, one of the axes said is left out where two or more are, any one alike.

    With ``per_copy`` the draws are one per entry of the first axis (a copy of the person,
    see :func:`seen_by_copies`), shared by everything that copy says.
    """
    levels = np.asarray(levels)
    if not probability:
        return levels.copy()
    axes = levels.shape[-1]
    shared = per_copy and levels.ndim > 1
    shape = levels.shape[:1] + (1,) * (levels.ndim - 2) + (axes,) if shared else levels.shape
    # Axis by axis on an axis-major copy: numpy is slow along a short last axis.
    by_axis = np.moveaxis(levels, -1, 0).copy()
    said = [by_axis[a] != 0 for a in range(axes)]
    speaking = sum(s.astype(np.int8) for s in said)
    omit = (speaking >= 2) & (rng.random(shape[:-1]) < probability)
    # The axis left out: the said one with the largest of uniform keys.
    keys = rng.random(shape)
    best = np.full(omit.shape, -1.0)
    dropped = np.zeros(omit.shape, dtype=np.int8)
    for a in range(axes):
        larger = said[a] & (keys[..., a] > best)
        np.copyto(best, np.broadcast_to(keys[..., a], best.shape), where=larger)
        np.copyto(dropped, a, where=larger)
    for a in range(axes):
        np.copyto(by_axis[a], 0, where=omit & (dropped == a))
    return np.moveaxis(by_axis, 0, -1)


def grammar_order(grammar, axes: Sequence[str]) -> list[int]:
    """Where each of ``axes`` sits in the grammar's axis order."""
    return [grammar.axes.index(axis) for axis in axes]


def degree_words(grammar, candidates: Sequence[str], scale: Fraction) -> tuple[str, ...]:
    """The ``candidates`` that ``grammar``'s lexicon has as degree words of ``scale``, in order.

    The first one is the person's usual word; the others are their synonyms. Raises
    ``ValueError`` when the grammar has none of them.
    """
    scales = {
        " ".join(entry.words): entry.meaning.value
        for entry in grammar.lexicon
        if entry.kind == "degree"
    }
    words = tuple(word for word in candidates if scales.get(word.lower()) == scale)
    if not words:
        raise ValueError(
            f"grammar {grammar.name!r} has none of {list(candidates)} as a degree word of "
            f"scale {scale}"
        )
    return words


def in_grammar_order(grammar, axes: Sequence[str], levels: Sequence[int]) -> tuple[int, ...]:
    """Signed ``levels`` over ``axes`` placed in the grammar's axis order (0 on other axes).

    This is the raw vector the grammar must give for the person's words.
    """
    out = [0] * len(grammar.axes)
    for axis, value in zip(axes, levels):
        out[grammar.axes.index(axis)] = int(value)
    return tuple(out)


def omit_one(levels: tuple[int, int], probability: float, rng) -> tuple[int, int]:
    """With ``probability``, when both axes deserve a word, leave one of them out (either one
    equally likely): a person who mentions only what struck them most."""
    first, second = levels
    if probability and first and second and rng.random() < probability:
        if rng.random() < 0.5:
            first = 0
        else:
            second = 0
    return first, second


def checked(grammar, phrase: str | None, raw: Sequence[int]) -> str | None:
    """``phrase`` after putting it through ``grammar``, which must read it as ``raw``.

    Every phrase a simulated person says goes through the grammar, so the labels exercise the
    same parser as a real person's words; a phrase that means something else than the levels
    intended is a bug in the person's wording and raises ``RuntimeError``.
    """
    if phrase is None:
        return None
    reading = grammar.parse(phrase)
    if tuple(int(v) for v in reading.raw) != tuple(raw):
        raise RuntimeError(f"the phrase {phrase!r} reads as {reading.meaning}, not {tuple(raw)}")
    return phrase


def omit_one_of_several(levels: Sequence[int], probability: float, rng) -> tuple[int, ...]:
    """With ``probability``, when two or more axes deserve a word, leave one of them out (each
    of those equally likely): :func:`omit_one` for any number of axes, drawing the axis left
    out as one integer rather than a coin."""
    levels = tuple(int(v) for v in levels)
    said = [i for i, value in enumerate(levels) if value]
    if probability and len(said) >= 2 and rng.random() < probability:
        dropped = said[int(rng.integers(len(said)))]
        levels = tuple(0 if i == dropped else value for i, value in enumerate(levels))
    return levels


def in_grammar_axes(grammar, axes: Sequence[str], levels: np.ndarray) -> np.ndarray:
    """:func:`in_grammar_order` for an array of level tuples over ``axes`` (its last axis):
    the same array over the grammar's axes, 0 on the others."""
    out = np.zeros(levels.shape[:-1] + (len(grammar.axes),), dtype=int)
    out[..., grammar_order(grammar, axes)] = levels
    return out


def joined(parts: Sequence[str]) -> str:
    """Parts of a phrase as a person lists them: "a", "a and b", "a, b and c"."""
    if len(parts) == 1:
        return parts[0]
    return ", ".join(parts[:-1]) + " and " + parts[-1]


def check_noise(noise: dict[str, float], probabilities: Sequence[str], estimation: float) -> None:
    """Raise ``ValueError`` unless every one of a simulated person's ``noise`` levels is a
    non-negative number, those named in ``probabilities`` at most 1, and ``estimation`` (the
    relative error of a quantity said) a non-negative number."""
    for name, value in noise.items():
        if not np.isfinite(value) or value < 0:
            raise ValueError(f"{name} must be a non-negative number, got {value!r}")
    if any(noise[name] > 1 for name in probabilities):
        raise ValueError(f"{' and '.join(probabilities)} are probabilities in [0, 1]")
    if not np.isfinite(estimation) or estimation < 0:
        raise ValueError(f"estimation must be a non-negative number, got {estimation!r}")
