"""What a word is, in words, and which entries are safe to suggest for a word nobody knows.

A suggestion must never change what a phrase means by more than the typo did: candidates that
flip a direction or take back what was said (a repair marker, "reverse that") are never
suggested, and candidates that disagree (opposite signs on an axis,
degree words of different sizes) are not suggested at all (see :mod:`adverbs.parsing.diagnostics`).
"""

from __future__ import annotations

from fractions import Fraction

from adverbs.grammar.lexicon import is_scale_category
from adverbs.language.categories import (
    CONJ,
    CONTRAST,
    DESCRIPTION,
    FRAME,
    MODIFIED,
    POSITIVE,
    REPAIR,
    Functor,
    S,
    is_adverb,
)
from adverbs.language.meanings import Previous
from adverbs.language.semantics import Scale, Shift

__all__ = ["kind_name", "edit_distance", "flips", "signature", "agree"]


def kind_name(category) -> str:
    """What a category is, in words."""
    if category == CONJ:
        return "a coordinator"
    if category == CONTRAST or (isinstance(category, Functor) and category.argument == CONTRAST):
        return "'not' before the opposite direction"
    if category == FRAME:
        return "a frame such as 'it was'"
    if category.plain == S:
        return "a verb"
    if is_adverb(category):
        return {
            POSITIVE: "a plain form (after 'too', 'less' or 'not as')",
            DESCRIPTION: "a description",
        }.get(category.feature, "an adverb")
    if is_scale_category(category):
        if is_adverb(category.argument) and category.argument.feature == POSITIVE:
            return "'too', 'less' or 'not as'"
        if is_adverb(category.result) and category.result.feature == MODIFIED:
            return "a degree word after the direction"
        if not is_adverb(category.result):
            return "a word such as 'very' or a comma before a degree word"
        return "a degree word"
    return str(category)


def edit_distance(a: str, b: str) -> int:
    """Edits (insert, delete, substitute, swap two neighbours) from ``a`` to ``b``."""
    previous2, previous = None, list(range(len(b) + 1))
    for i, ca in enumerate(a, 1):
        current = [i] + [0] * len(b)
        for j, cb in enumerate(b, 1):
            current[j] = min(previous[j] + 1, current[j - 1] + 1, previous[j - 1] + (ca != cb))
            if previous2 is not None and i > 1 and j > 1 and ca == b[j - 2] and a[i - 2] == cb:
                current[j] = min(current[j], previous2[j - 2] + 1)
        previous2, previous = previous, current
    return previous[-1]


def flips(entries) -> bool:
    """Whether an entry reverses a direction or takes back what was said (a repair marker,
    "reverse that"): a guess there would reverse the meaning."""
    return any(
        e.category in (CONTRAST, REPAIR)
        or (isinstance(e.meaning, Scale) and e.meaning.value < 0)
        or (
            isinstance(e.meaning, Previous)
            and ((e.meaning.factor or 0) < 0 or e.meaning.comparative < 0)
        )
        for e in entries
    )


def signature(entries):
    """What a candidate would mean: signs per axis of its adverbs, or its degree's size."""
    signs: dict[int, set[bool]] = {}
    scales: set[Fraction] = set()
    for entry in entries:
        if isinstance(entry.meaning, Shift):
            for axis, n in enumerate(entry.meaning.numerators):
                if n:
                    signs.setdefault(axis, set()).add(n > 0)
        elif isinstance(entry.meaning, Scale):
            scales.add(entry.meaning.value)
    return signs, scales


def agree(candidates) -> bool:
    """Whether candidate entries all mean the same way: one sign per axis, one degree size."""
    signs: dict[int, set[bool]] = {}
    scales: set[Fraction] = set()
    for entries in candidates:
        own_signs, own_scales = signature(entries)
        for axis, values in own_signs.items():
            signs.setdefault(axis, set()).update(values)
        scales |= own_scales
    return all(len(values) == 1 for values in signs.values()) and len(scales) <= 1
