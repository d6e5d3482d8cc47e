"""Units and measured axes in grammar files: what a declaration means, and every malformed one
refused with its file, line and column."""

from __future__ import annotations

from fractions import Fraction

import pytest

from adverbs import GrammarFileError, QuantityError, load_grammar

HEAD = (
    "grammar tiny\n"
    "include core\n"
    "axis height: higher / lower\n"
    "axis side: right / left\n"
    "higher := S\\S {height +2}\n"
    "lower := S\\S {height -2}\n"
    "right := S\\S {side +2}\n"
    "left := S\\S {side -2}\n"
)


def grammar_with(tmp_path, text: str):
    path = tmp_path / "tiny.ccg"
    path.write_text(HEAD + text, encoding="utf-8")
    return load_grammar(path), path


def test_units_convert_along_their_chain_and_an_axis_reads_them_in_its_unit(tmp_path):
    grammar, _ = grammar_with(
        tmp_path,
        "unit m: m, metre, metres\nunit cm = 1/100 m: cm\nunit in = 0.0254 m: inch, inches\n"
        "unit ft = 12 in: ft, feet\nmeasure height in cm up to 200\n",
    )
    assert grammar.parse("2 feet higher").amounts == (Fraction(6096, 100), None)
    assert grammar.parse("half a metre lower").amounts == (Fraction(-50), None)
    assert grammar.measures[1] is None
    with pytest.raises(QuantityError) as caught:
        grammar.parse("3 cm to the right".replace("to the ", ""))
    assert caught.value.column == 3 and "takes no quantity" in caught.value.message
    with pytest.raises(QuantityError) as caught:
        grammar.parse("3 m higher")
    assert caught.value.column == 1 and "200 cm" in caught.value.message


@pytest.mark.parametrize(
    "text, line, column, message",
    [
        ("unit m: m\nunit m: metres\n", 10, 6, "declared twice"),
        ("unit cm = 1/100 m: cm\n", 9, 17, "not declared before it"),
        ("unit m: m\nunit cm = -1/100 m: cm\n", 10, 11, "must be positive"),
        ("unit m: m\nunit cm = 0 m: cm\n", 10, 11, "must be positive"),
        ("unit m: m, metres\nunit cm = 1/100 m: cm, metres\n", 10, 24, "names two units"),
        ("unit m: m, higher\n", 9, 12, "also a lexicon entry"),
        ("unit m: m\nmeasure depth in m up to 1\n", 10, 9, "unknown axis 'depth'"),
        ("unit m: m\nmeasure height in furlongs up to 1\n", 10, 19, "no unit 'furlongs'"),
        ("unit m: m\nmeasure height in m up to 0\n", 10, 27, "must be positive"),
        ("unit m: m\nmeasure height in m up to 1\nmeasure height in m up to 2\n", 11, 9, "twice"),
        ("unit m: m\nmeasure height in m up 1\n", 10, 24, "expected"),
        ("unit m m\n", 9, 8, "expected"),
        ("once := S\\S {previous}\n", 9, 14, "non-zero multiple"),
        ("once := S\\S {previous most}\n", 9, 23, "'more' or 'less'"),
        ("once := S\\S {height +2 | side -2}\n", 9, 26, "only a reference to the last step"),
        ("once := (S\\S)/(S\\S) {previous 1}\n", 9, 1, "S\\S or (S\\S)[d]"),
    ],
)
def test_a_malformed_unit_measure_or_reference_is_refused_with_file_line_column(
    tmp_path, text, line, column, message
):
    with pytest.raises(GrammarFileError) as caught:
        grammar_with(tmp_path, text)
    error = caught.value
    assert error.path.endswith("tiny.ccg")
    assert (error.line, error.column) == (line, column), error
    assert message in error.message


def test_a_grammar_without_units_refuses_quantities_naming_none(tmp_path):
    grammar, _ = grammar_with(tmp_path, "")
    with pytest.raises(Exception) as caught:
        grammar.parse("3 cm higher")
    assert caught.value.column == 3 and "declares no units" in caught.value.message
    with pytest.raises(Exception) as caught:
        grammar.parse("3 higher")
    assert caught.value.column == 1 and "declares no units" in caught.value.message


def test_the_shipped_ranges_are_the_tasks_ranges():
    from adverbs.skills.core.measures import axis_coordinates
    from adverbs.skills.tasks.registry import get_task

    for name in ("ball-throw", "fetch-slide"):
        task, grammar = get_task(name), load_grammar(name)
        spans = dict(zip(task.task_space.names, task.task_space.span))
        for axis, measure, where in zip(
            grammar.axes, grammar.measures, axis_coordinates(task, grammar)
        ):
            assert measure is not None and where is not None, (name, axis)
            coordinate = task.task_space.names[where[0]]
            assert float(measure.maximum) == pytest.approx(spans[coordinate], abs=5e-3)


@pytest.mark.parametrize("text, column", [("4 cm 5 cm left", 1), ("4 cm left by 3 cm", 11)])
def test_a_direction_takes_one_quantity(text, column):
    with pytest.raises(QuantityError) as caught:
        load_grammar("fetch-slide").parse(text)
    assert caught.value.column == column and "quantity already" in caught.value.message
