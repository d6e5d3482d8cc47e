r"""Hypothesis strategies for the language of a conversation: repairs, references to the last
step, quantities with units.

Each draws a phrase together with what the laws of :mod:`adverbs.language.meanings` say it
means, computed from the lexicon entries (their meanings, the units the grammar declares), never
from the parser:

:func:`repairs`
    ``(text, raw)``: "X, M, Y" for a command X, a repair marker M and a command or a
    coordination of two Y; on the axes Y names Y's values, elsewhere X's.
:func:`references`
    ``(previous, text, raw)``: a phrase that refers to the last step said after ``previous``
    ("once more", "half way back", "a bit less", ...), with the multiple of the previous raw
    vector the law gives.
:func:`quantities`
    ``(text, raw, amounts)``: "N UNIT DIRECTION" (or "DIRECTION by N UNIT") with the amount the
    unit gives on the direction's axis.
"""

from __future__ import annotations

from fractions import Fraction

try:
    from hypothesis import assume
    from hypothesis import strategies as st
except ImportError as missing:  # strategies, every one: nothing here works without it
    raise ImportError(
        "adverbs.testing.conversation needs hypothesis (pip install 'adverbs[test]')"
    ) from missing

from adverbs.testing.builders import Vocabulary, build_phrase

__all__ = ["repairs", "references", "quantities", "NUMBERS"]

NUMBERS = (
    ("1", Fraction(1)),
    ("2", Fraction(2)),
    ("3", Fraction(3)),
    ("5", Fraction(5)),
    ("0.5", Fraction(1, 2)),
    ("2.5", Fraction(5, 2)),
    ("1/4", Fraction(1, 4)),
    ("two", Fraction(2)),
    ("three", Fraction(3)),
    ("ten", Fraction(10)),
    ("a", Fraction(1)),
    ("half a", Fraction(1, 2)),
    ("a quarter of a", Fraction(1, 4)),
    ("a couple of", Fraction(2)),
    ("about 4", Fraction(4)),
    ("roughly 3", Fraction(3)),
)
"""Numbers as a person writes them, with their values."""


def _drawn(draw):
    return (
        lambda options: draw(st.sampled_from(options)),
        lambda low, high: draw(st.integers(low, high)),
    )


def _single(vocabulary: Vocabulary):
    """Adverbs that move one axis, with their displacement."""
    return [(t, s) for t, s in vocabulary.adverbs if sum(1 for v in s if v) == 1]


def repairs(grammar):
    """Repairs "X, M, Y" with the raw vector the repair law gives; ``Y`` may be a coordination,
    which replaces what came before as a whole ("up and right, I mean up and left")."""
    vocabulary = Vocabulary.from_grammar(grammar)
    markers = list(vocabulary.repairs)

    @st.composite
    def draw_repair(draw):
        before = build_phrase(
            vocabulary, *_drawn(draw), max_conjuncts=2, verbs=False, endings=False, flips=False
        )
        after = build_phrase(
            vocabulary, *_drawn(draw), max_conjuncts=2, verbs=False, endings=False, flips=False
        )
        marker = draw(st.sampled_from(markers))
        named = [i for i, v in enumerate(after.raw) if v]
        raw = tuple(after.raw[i] if i in named else before.raw[i] for i in range(len(before.raw)))
        pieces = [*before.pieces, ",", marker, ",", *after.pieces]
        return f"{before.text}, {marker}, {after.text}", raw, pieces

    return (
        draw_repair()
        .filter(lambda case: any(case[1]) and not vocabulary.run_together(case[2]))
        .map(lambda case: case[:2])
    )


def _law(meaning, previous_raw, sign=0, size=Fraction(0)):
    """What a reference to the last step means after ``previous_raw``."""
    if meaning is None:  # the elided step, compared by degree words
        factor = 1 + sign * size / 2
    elif meaning.comparative:
        factor = 1 + Fraction(meaning.comparative) / 2
    else:
        factor = Fraction(meaning.factor)
    return tuple(factor * v for v in previous_raw)


def references(grammar):
    """``(previous, text, raw)``: a reference to the last step and what it means after it."""
    vocabulary = Vocabulary.from_grammar(grammar)
    contexts = list(vocabulary.contexts)
    repeating = [t for t, s in vocabulary.post_degrees if s == 1 and t != "more"]
    comparatives = [("more", Fraction(1))] + [(t, s) for t, s in vocabulary.less]
    directed = {words for words, _ in vocabulary.adverbs}
    comparatives = [(t, s) for t, s in comparatives if t not in directed]
    # "further" is a degree word and, on Fetch Slide, a direction: "further more" is higher.
    degrees = [(t, s) for t, s in vocabulary.degrees if t not in directed]

    @st.composite
    def draw_reference(draw):
        previous = build_phrase(
            vocabulary, *_drawn(draw), max_conjuncts=2, verbs=False, endings=False
        )
        # The previous phrase must read as built: "a little" then "tiny bit" is one entry.
        assume(not vocabulary.run_together(previous.pieces))
        kind = draw(st.sampled_from(["entry", "comparative", "repetition"]))
        if kind == "repetition" and repeating:
            text = draw(st.sampled_from(repeating))
            return previous.text, text, previous.raw, [text]
        if kind == "entry" or not comparatives:
            text, meaning = draw(st.sampled_from(contexts))
            return previous.text, text, _law(meaning, previous.raw), [text]
        degree = draw(st.sampled_from([("", Fraction(1)), *degrees]))
        word, scale = draw(st.sampled_from(comparatives))
        sign = 1 if scale > 0 else -1
        pieces = [p for p in (degree[0], word) if p]
        raw = _law(None, previous.raw, sign, abs(scale) * degree[1])
        return previous.text, " ".join(pieces), raw, pieces

    return (
        draw_reference()
        .filter(lambda case: any(case[2]) and not vocabulary.run_together(case[3]))
        .map(lambda case: case[:3])
    )


def quantities(grammar):
    """``(text, raw, amounts)``: a quantity of a unit of the axis's kind, within its range."""
    vocabulary = Vocabulary.from_grammar(grammar)
    units = grammar.units
    measures = grammar.measures
    options = []
    for text, shift in _single(vocabulary):
        axis = next(i for i, v in enumerate(shift) if v)
        measure = measures[axis]
        if measure is None:
            continue
        for words, name in units.words.items():
            unit = units.units[name]
            if unit.base == measure.base:
                options.append((text, shift, axis, " ".join(words), unit, measure))

    @st.composite
    def draw_quantity(draw):
        text, shift, axis, unit_word, unit, measure = draw(st.sampled_from(options))
        number, value = draw(st.sampled_from(NUMBERS))
        amount = value * unit.factor / measure.factor
        if shift[axis] < 0:
            amount = -amount
        said = f"{number} {unit_word}"
        phrase = draw(st.sampled_from([f"{said} {text}", f"{text} by {said}", f"{text} {said}"]))
        amounts = tuple(amount if i == axis else None for i in range(len(shift)))
        return phrase, tuple(shift), amounts, abs(amount) <= measure.maximum

    return draw_quantity().filter(lambda case: case[3]).map(lambda case: case[:3])
