"""The ``adverbs parse`` and ``adverbs grammars`` contract, through a real process."""

from __future__ import annotations

import contextlib
import io
import json
import shutil
import subprocess
import sys
import sysconfig
from fractions import Fraction
from pathlib import Path

import pytest

from adverbs import load_grammar
from adverbs.cli.main import main
from adverbs.console.printing import answer_phrase

CHECKOUT = Path(__file__).resolve().parents[1]
# The installed command, as a user runs it: ``python -m adverbs`` started in the repository would
# import the checkout's adverbs/ folder instead of the installed package.
ADVERBS = shutil.which("adverbs", path=sysconfig.get_path("scripts"))
assert ADVERBS, f"no adverbs command in {sysconfig.get_path('scripts')}"
GRIPPER = CHECKOUT / "examples" / "gripper.ccg"
PAPER = "A little higher and much more to the left"


def adverbs_process(*arguments: str, stdin: str | None = None) -> subprocess.CompletedProcess:
    """The command run as its own process, the way other tools call it."""
    return subprocess.run(
        [ADVERBS, *arguments], input=stdin, capture_output=True, text=True, timeout=60, cwd=CHECKOUT
    )


def adverbs(*arguments: str, stdin: str | None = None) -> subprocess.CompletedProcess:
    """The command run in this process (faster), with the same streams and exit status."""
    out, err = io.StringIO(), io.StringIO()
    saved = sys.stdin
    sys.stdin = io.StringIO(stdin or "")
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                status = main(list(arguments))
            except SystemExit as exit:
                status = exit.code
    finally:
        sys.stdin = saved
    return subprocess.CompletedProcess(arguments, status, out.getvalue(), err.getvalue())


def test_parse_shows_tokens_derivation_meaning_and_both_vectors():
    result = adverbs("parse", "--grammar", "fetch-slide", PAPER)
    assert result.returncode == 0, result.stderr
    out = result.stdout
    for token, category in [("A little", r"(S\S)/(S\S)"), ("to the left", r"S\S"), ("and", "conj")]:
        assert any(token in line and category in line for line in out.splitlines()), token
    assert "<Φ>" in out and ">" in out
    assert "meaning: 1·higher + 3·left" in out
    rows = {
        line.split()[0]: line.split()[1:]
        for line in out.splitlines()
        if line.strip().startswith(("vertical", "horizontal"))
    }
    assert rows["vertical"][:2] == ["1", "1/3"]
    assert rows["horizontal"][:2] == ["-3", "-1"]


def test_parse_json_gives_one_object_with_the_contracts_fields():
    result = adverbs("parse", "--grammar", "fetch-slide", "--json", PAPER)
    assert result.returncode == 0, result.stderr
    lines = result.stdout.splitlines()
    assert len(lines) == 1
    answer = json.loads(lines[0])
    assert answer["phrase"] == PAPER
    assert answer["axes"] == ["vertical", "horizontal"]
    assert answer["raw"] == [1, -3] and all(isinstance(v, int) for v in answer["raw"])
    assert answer["normalized"] == [1 / 3, -1.0]
    assert answer["exact"] == {
        "raw": ["1", "-3"],
        "normalized": ["1/3", "-1"],
        "amounts": [None, None],
    }
    assert answer["amounts"] == [None, None] and answer["units"] == ["m", "m"]
    assert "context" not in answer
    assert answer["meaning"] == "1·higher + 3·left"
    derivation = answer["derivation"]
    assert derivation["category"] == r"(S\S)[conj]" and derivation["rule"] == "<Φ>"
    assert [t["text"] for t in answer["tokens"]] == [
        "A little",
        "higher",
        "and",
        "much",
        "more",
        "to the left",
    ]


def test_a_fractional_raw_value_is_a_float_with_its_exact_text_beside_it():
    answer = json.loads(adverbs("parse", "-g", "ball-throw", "--json", "much much higher").stdout)
    assert answer["raw"] == [0, 4.5]
    assert answer["exact"]["raw"] == ["0", "9/2"]
    assert answer["normalized"] == [0.0, 1.0]


def test_a_phrase_given_as_several_arguments_is_joined_with_spaces():
    answer = json.loads(
        adverbs("parse", "-g", "ball-throw", "--json", "a", "little", "faster").stdout
    )
    assert answer["phrase"] == "a little faster" and answer["raw"] == [1, 0]


def test_a_rejected_phrase_gives_an_error_object_and_exit_status_1():
    result = adverbs("parse", "-g", "ball-throw", "--json", "much higer")
    assert result.returncode == 1
    answer = json.loads(result.stdout)
    assert answer["phrase"] == "much higer"
    assert answer["error"]["type"] == "UnknownWordError"
    assert answer["error"]["column"] == 6
    assert "higher" in answer["error"]["suggestions"]
    assert "higer" in answer["error"]["message"]
    assert "Traceback" not in result.stderr


def test_a_rejected_phrase_in_text_points_at_its_column():
    result = adverbs("parse", "-g", "ball-throw", "faster and to the left")
    assert result.returncode == 1
    lines = result.stdout.splitlines()
    assert lines[0].startswith("error:") and "ForeignWordError" in lines[0]
    assert lines[1] == "  faster and to the left"
    assert lines[2].index("^") == 2 + len("faster and ")


def test_batch_mode_answers_every_line_in_turn():
    phrases = ["a little faster", "higer", "", "much slower and higher!", "higher and lower"]
    result = adverbs_process("parse", "-g", "ball-throw", "--json", stdin="\n".join(phrases) + "\n")
    assert result.returncode == 1
    answers = [json.loads(line) for line in result.stdout.splitlines()]
    assert [a["phrase"] for a in answers] == phrases
    assert answers[0]["raw"] == [1, 0]
    assert answers[1]["error"]["type"] == "UnknownWordError"
    assert answers[2]["error"]["type"] == "EmptyPhraseError"
    assert answers[3]["raw"] == [-3, 2]
    assert answers[4]["error"]["type"] == "CancelledPhraseError"


def test_batch_mode_exits_0_when_every_phrase_parsed():
    result = adverbs("parse", "-g", "fetch-slide", stdin="higher\nhit it a bit to the right\n")
    assert result.returncode == 0, result.stdout
    assert result.stdout.count("phrase: ") == 2
    assert "meaning: 1·right" in result.stdout


def test_the_text_output_can_leave_the_derivation_out():
    result = adverbs("parse", "-g", "fetch-slide", "--no-derivation", PAPER)
    assert result.returncode == 0
    assert "derivation" not in result.stdout and "<Φ>" not in result.stdout
    assert "meaning: 1·higher + 3·left" in result.stdout


def test_an_axis_file_by_path_and_as_an_extra():
    alone = json.loads(
        adverbs("parse", "-g", str(GRIPPER), "--json", "grip it a little tighter").stdout
    )
    assert alone["axes"] == ["force"] and alone["raw"] == [1]
    extra = json.loads(
        adverbs(
            "parse", "-g", "ball-throw", "--extra", str(GRIPPER), "--json", "faster and much looser"
        ).stdout
    )
    assert extra["axes"] == ["speed", "height", "force"] and extra["raw"] == [2, 0, -3]


def test_a_malformed_grammar_file_gives_file_line_column_and_exit_status_2(tmp_path):
    broken = tmp_path / "broken.ccg"
    broken.write_text(
        "grammar broken\ninclude core\naxis force: harder / softer\nharder := S\\S {force +2\n"
    )
    result = adverbs_process("parse", "-g", str(broken), "harder")
    assert result.returncode == 2
    assert f"{broken}:4:" in result.stderr
    assert "expected" in result.stderr
    assert "Traceback" not in result.stderr
    assert result.stdout == ""


def test_an_unknown_grammar_and_a_missing_option_exit_with_2():
    unknown = adverbs("parse", "-g", "no-such-skill", "higher")
    assert unknown.returncode == 2 and "no-such-skill" in unknown.stderr
    assert "ball-throw" in unknown.stderr
    assert adverbs("parse", "higher").returncode == 2


def test_grammars_lists_the_shipped_grammars_with_axes_and_verbs():
    result = adverbs("grammars")
    assert result.returncode == 0
    out = result.stdout
    assert "ball-throw" in out and "fetch-slide" in out
    assert "speed" in out and "height" in out and "vertical" in out and "horizontal" in out
    assert "throw it" in out and "hit the puck" in out
    listed = {g["name"]: g for g in json.loads(adverbs("grammars", "--json").stdout)}
    assert listed["ball-throw"]["axes"] == ["speed", "height"]
    assert listed["fetch-slide"]["poles"]["horizontal"] == ["right", "left"]
    assert "throw" in listed["ball-throw"]["verbs"]


class _TwoReadings:
    """A grammar whose phrases all read two ways (no shipped grammar is ambiguous)."""

    def __init__(self, grammar, first: str, second: str):
        self._grammar = grammar
        self._readings = [grammar.parse(first), grammar.parse(second)]

    def __getattr__(self, name):
        return getattr(self._grammar, name)

    def parse_all(self, text, previous=None):
        return list(self._readings)


def test_several_readings_are_all_shown_and_count_as_rejected():
    grammar = _TwoReadings(load_grammar("ball-throw"), "much higher", "a little faster")
    text, accepted = answer_phrase(grammar, "much higher", as_json=False)
    assert not accepted
    assert "2 readings with different meanings" in text
    assert "3·higher" in text and "1·faster" in text
    answer, accepted = answer_phrase(grammar, "much higher", as_json=True)
    answer = json.loads(answer)
    assert not accepted
    assert answer["error"]["type"] == "AmbiguousPhraseError"
    assert [r["raw"] for r in answer["readings"]] == [[0, 3], [1, 0]]


@pytest.mark.parametrize("phrase", ["much higher", "throw it a little faster and lower."])
def test_json_output_agrees_with_the_api(phrase):
    answer = json.loads(adverbs("parse", "-g", "ball-throw", "--json", phrase).stdout)
    reading = load_grammar("ball-throw").parse(phrase)
    assert [Fraction(v) for v in answer["exact"]["raw"]] == list(reading.raw)
    assert answer["normalized"] == [float(v) for v in reading.vector]


def test_a_plug_in_command_that_cannot_load_leaves_the_others_working(monkeypatch):
    from importlib.metadata import EntryPoint

    import adverbs.cli.main as cli

    broken = EntryPoint(
        name="broken", value="no_such_module.commands:register", group="adverbs.commands"
    )
    monkeypatch.setattr(cli, "entry_points", lambda group: [broken])
    assert adverbs("parse", "-g", "ball-throw", "--json", "higher").returncode == 0
    result = adverbs("broken")
    assert result.returncode == 2
    assert "no_such_module" in result.stderr and "Traceback" not in result.stderr


def test_main_returns_the_status_of_a_usage_error_instead_of_exiting(capsys):
    assert main(["grammars", "--no-such-option"]) == 2
    assert "unrecognized arguments: --no-such-option" in capsys.readouterr().err
    assert main(["grammars", "--help"]) == 0


@pytest.mark.parametrize(
    "arguments, message",
    [
        (
            ["build-skill", "fetch-slide", "--seed", "-1"],
            "argument --seed: a seed is a whole number",
        ),
        (["experiment", "ball-throw", "--jobs", "0"], "argument --jobs: must be at least 1, got 0"),
    ],
)
def test_a_bad_number_is_refused_by_the_real_process(arguments, message):
    result = adverbs_process(*arguments)
    assert result.returncode == 2
    assert message in result.stderr and "Traceback" not in result.stderr


def test_the_argument_types_say_what_was_expected():
    import argparse

    from adverbs.cli.options import (
        MAX_SEED,
        non_negative_float,
        non_negative_int,
        positive_int,
        seed,
    )

    assert positive_int("3") == 3 and non_negative_int("0") == 0 and seed(str(MAX_SEED)) == MAX_SEED
    assert non_negative_float("0.25") == 0.25
    for parse, text, message in [
        (positive_int, "0", "at least 1"),
        (positive_int, "1.5", "whole number"),
        (non_negative_int, "-1", "negative"),
        (seed, "-1", "from 0 to"),
        (seed, str(MAX_SEED + 1), "from 0 to"),
        (non_negative_float, "-0.5", "at least 0"),
        (non_negative_float, "inf", "finite"),
    ]:
        with pytest.raises(argparse.ArgumentTypeError, match=message):
            parse(text)
