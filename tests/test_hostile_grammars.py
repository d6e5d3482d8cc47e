"""Hostile grammar files, generated here: each loads, or is refused with file, line and column,
and never ends in a traceback from deep inside Python (a RecursionError, say); the REPL keeps
its grammar after ``:extend`` with any of them. ``benchmarks/hostile_grammars.py`` times them."""

from __future__ import annotations

from pathlib import Path

import pytest

import adverbs
from adverbs.cli.repl import PhraseShell

AXIS = "axis a: up / down\nup := S\\S {a +2}\ndown := S\\S {a -2}\n"


def overlapping(tmp_path: Path, words: int) -> Path:
    """Entries "zoom", "zoom zoom", ... up to ``words`` words, all verbs."""
    entries = ", ".join('"' + " ".join(["zoom"] * k) + '"' for k in range(1, words + 1))
    path = tmp_path / f"overlap{words}.ccg"
    path.write_text(f"grammar overlap\ninclude core\n{AXIS}{entries} := S {{verb}}\n")
    return path


def nested(tmp_path: Path) -> Path:
    path = tmp_path / "nested.ccg"
    path.write_text(f"grammar nested\n{AXIS}x := " + "(" * 600 + "S\\S" + ")" * 600 + " {a +1}\n")
    return path


def chained(tmp_path: Path) -> Path:
    path = tmp_path / "chained.ccg"
    path.write_text(f"grammar chained\n{AXIS}x := S" + "/S" * 300 + " {verb}\n")
    return path


def included(tmp_path: Path, depth: int = 1200) -> Path:
    for index in range(depth):
        body = f"include c{index + 1}.ccg\n" if index < depth - 1 else "start S\\S\n" + AXIS
        (tmp_path / f"c{index}.ccg").write_text(f"grammar c{index}\n{body}")
    return tmp_path / "c0.ccg"


def many_categories(tmp_path: Path) -> Path:
    path = tmp_path / "many.ccg"
    path.write_text(
        f"grammar many\n{AXIS}"
        + "".join(f"w{i} := (S\\S)/(S\\S)[f{i}] {{scale 2}}\n" for i in range(100))
    )
    return path


def refusal(path: Path) -> adverbs.GrammarFileError:
    with pytest.raises(adverbs.GrammarFileError) as caught:
        adverbs.load_grammar(str(path))
    return caught.value


def test_overlapping_multiword_entries_load_and_parse_by_longest_match(tmp_path):
    grammar = adverbs.load_grammar(str(overlapping(tmp_path, 16)))
    assert grammar.parse("zoom zoom zoom up").raw == (2,)
    assert grammar.parse(" ".join(["zoom"] * 16) + " down").raw == (-2,)


def test_an_entry_of_more_words_than_any_correction_is_refused_at_its_line(tmp_path):
    path = overlapping(tmp_path, 24)
    error = refusal(path)
    assert (Path(error.path), error.line, error.column) == (path, 6, 1)
    assert "17 words" in error.message and "16" in error.message


def test_a_category_nested_600_deep_is_refused_inside_the_category(tmp_path):
    path = nested(tmp_path)
    error = refusal(path)
    assert (Path(error.path), error.line) == (path, 5) and 6 <= error.column <= 6 + 600
    assert "nested parentheses" in error.message and len(error.message) < 200


def test_a_category_of_300_slashes_is_refused_inside_the_category(tmp_path):
    path = chained(tmp_path)
    error = refusal(path)
    assert (Path(error.path), error.line) == (path, 5) and error.column > 6
    assert "slashes" in error.message


def test_an_include_chain_1200_files_deep_is_refused_at_the_include_too_deep(tmp_path):
    error = refusal(included(tmp_path))
    assert Path(error.path).name == "c31.ccg" and (error.line, error.column) == (2, 9)
    assert "32" in error.message


def test_a_short_include_chain_loads(tmp_path):
    assert adverbs.load_grammar(str(included(tmp_path, depth=20))).parse("up").raw == (2,)


def test_a_lexicon_of_too_many_categories_is_refused(tmp_path):
    path = many_categories(tmp_path)
    error = refusal(path)
    assert (
        "categories" in error.message
        and (Path(error.path), error.column) == (path, 1)
        and error.line > 5
    )


@pytest.mark.parametrize(
    "make",
    [lambda p: overlapping(p, 24), nested, chained, included, many_categories],
    ids=["overlapping", "nested", "chained", "included", "many categories"],
)
def test_the_repl_survives_extend_with_a_hostile_file(tmp_path, make):
    shell = PhraseShell(adverbs.load_grammar("fetch-slide"), grammar_spec="fetch-slide")
    answer = shell.handle(f":extend {make(tmp_path)}")
    assert answer.startswith("error:") and "Traceback" not in answer
    assert shell.grammar.name == "fetch-slide" and shell.extras == []
    assert "meaning: 1·higher" in shell.handle("a little higher")
