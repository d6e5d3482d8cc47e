"""The testbed: phrases with their expected raw vectors, and phrases that must be rejected.

Each ``tests/testbed/*.txt`` names its grammar (``grammar: NAME``) and holds one case a line:
``PHRASE => RAW... [; AMOUNT...]`` or ``PHRASE !! ErrorType [@ COLUMN]`` (see
``fetch-slide.txt``). After ``;`` come the amounts a quantity gives, one per axis in its unit,
``_`` where none (without ``;`` every amount must be none). A phrase said after another
correction starts with that correction in braces: ``{much higher} a bit less => 0 9/4``. An
error type that has subclasses (``PhraseError``) accepts any of them; a column, when given, is
where the error must point, and it always lies inside the phrase.
"""

from __future__ import annotations

import ast
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest

import adverbs
from adverbs.language.semantics import normalize

TESTBED = Path(__file__).parent / "testbed"


@dataclass(frozen=True)
class Case:
    grammar: str
    phrase: str
    raw: tuple[Fraction, ...] | None
    error: str | None
    column: int | None
    where: str
    amounts: tuple[Fraction | None, ...] | None = None
    previous: str | None = None


def _phrase(text: str) -> str:
    text = text.strip()
    if text.startswith('"'):
        return ast.literal_eval(text)
    return text


def read_testbed(path: Path) -> list[Case]:
    grammar = None
    cases = []
    for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), start=1):
        stripped = line.strip()
        if not stripped or stripped.startswith("#"):
            continue
        where = f"{path.name}:{number}"
        if stripped.startswith("grammar:"):
            grammar = stripped.split(":", 1)[1].strip()
            continue
        assert grammar is not None, f"{where}: a case before any 'grammar:' line"
        previous = None
        if stripped.startswith("{"):
            previous, _, stripped = stripped[1:].partition("}")
            stripped = stripped.strip()
        if "!!" in stripped and (
            not stripped.startswith('"') or stripped.rindex('"') < stripped.index("!!")
        ):
            phrase, expectation = stripped.rsplit("!!", 1)
            error, _, column = expectation.partition("@")
            cases.append(
                Case(
                    grammar,
                    _phrase(phrase),
                    None,
                    error.strip(),
                    int(column) if column.strip() else None,
                    where,
                    previous=previous,
                )
            )
        else:
            phrase, expectation = stripped.rsplit("=>", 1)
            values, _, amounts = expectation.partition(";")
            raw = tuple(Fraction(value) for value in values.split())
            measured = tuple(None if a == "_" else Fraction(a) for a in amounts.split())
            cases.append(
                Case(
                    grammar,
                    _phrase(phrase),
                    raw,
                    None,
                    None,
                    where,
                    measured if amounts.strip() else (None,) * len(raw),
                    previous,
                )
            )
    return cases


CASES = [case for path in sorted(TESTBED.glob("*.txt")) for case in read_testbed(path)]
GRAMMARS: dict[str, adverbs.Grammar] = {}


def grammar_of(case: Case) -> adverbs.Grammar:
    if case.grammar not in GRAMMARS:
        GRAMMARS[case.grammar] = adverbs.load_grammar(case.grammar)
    return GRAMMARS[case.grammar]


def test_testbed_covers_both_shipped_grammars():
    assert {case.grammar for case in CASES} == set(adverbs.list_grammars())
    assert sum(case.error is None for case in CASES) > 40
    assert sum(case.error is not None for case in CASES) > 30


@pytest.mark.parametrize("name", ["ball-throw", "fetch-slide"])
def test_the_realistic_testbed_is_large_enough(name):
    cases = read_testbed(TESTBED / f"realistic-{name}.txt")
    assert sum(case.error is None for case in cases) >= 300
    assert sum(case.error is not None for case in cases) >= 50


@pytest.mark.parametrize(
    "case", [c for c in CASES if c.error is None], ids=lambda c: f"{c.where} {c.phrase!r}"
)
def test_accepted_phrase_has_its_raw_vector(case):
    grammar = grammar_of(case)
    reading = grammar.parse(case.phrase, previous=case.previous)
    assert reading.raw == case.raw
    assert reading.amounts == case.amounts
    assert all(isinstance(value, Fraction) for value in reading.raw)
    assert reading.normalized == normalize(case.raw)
    np.testing.assert_allclose(
        reading.vector, [float(v) for v in normalize(case.raw)], rtol=0, atol=1e-15
    )
    np.testing.assert_array_equal(grammar.embed(case.phrase, case.previous), reading.vector)
    assert [r.raw for r in grammar.parse_all(case.phrase, case.previous)] == [case.raw]
    assert reading.derivation.root.meaning is not None


@pytest.mark.parametrize(
    "case", [c for c in CASES if c.error is not None], ids=lambda c: f"{c.where} {c.phrase!r}"
)
def test_rejected_phrase_has_its_error(case):
    grammar = grammar_of(case)
    error_type = getattr(adverbs, case.error)
    for attempt in (grammar.parse, grammar.parse_all, grammar.embed):
        with pytest.raises(error_type) as caught:
            attempt(case.phrase, case.previous)
        error = caught.value
        if error_type.__subclasses__():
            assert isinstance(error, error_type)
        else:
            assert type(error).__name__ == case.error
        assert error.phrase == case.phrase
        assert 1 <= error.column <= max(len(case.phrase), 1)
        if case.column is not None:
            assert error.column == case.column, error.message
        assert error.message
