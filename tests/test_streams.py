"""Standard input and output under any locale: a line that is not UTF-8 is refused with its
number and the next lines are answered; control characters from files and typed input reach
the terminal escaped."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import sysconfig

import pytest

ADVERBS = shutil.which("adverbs", path=sysconfig.get_path("scripts"))
BASE = {
    k: v
    for k, v in os.environ.items()
    if k not in ("PYTHONIOENCODING", "PYTHONUTF8") and not k.startswith("LC_")
}
BASE.update(OMP_NUM_THREADS="1", ADVERBS_HISTORY="", PYTHONUNBUFFERED="1")
BAD = b"caf\xe9 higher"  # Latin-1, not UTF-8


@pytest.fixture(scope="module")
def strict_utf8(tmp_path_factory) -> dict[str, str]:
    """An environment whose locale is UTF-8 with strict decoding of standard input: a locale
    built with localedef where the system has it, else Python told so directly."""
    env = dict(BASE, LC_ALL="en_US.UTF-8")
    if shutil.which("localedef"):
        folder = tmp_path_factory.mktemp("locales")
        built = subprocess.run(
            ["localedef", "-i", "en_US", "-f", "UTF-8", str(folder / "en_US.UTF-8")],
            capture_output=True,
        )
        if built.returncode in (0, 1) and (folder / "en_US.UTF-8").exists():
            env["LOCPATH"] = str(folder)
    probe = subprocess.run(
        [sys.executable, "-c", "import sys; print(sys.stdin.errors)"],
        env=env,
        capture_output=True,
        text=True,
    )
    if probe.stdout.strip() != "strict":
        env = dict(BASE, PYTHONIOENCODING="utf-8:strict")
    return env


@pytest.fixture(params=["C locale", "strict UTF-8 locale"])
def env(request, strict_utf8) -> dict[str, str]:
    return dict(BASE, LC_ALL="C") if request.param == "C locale" else strict_utf8


def run(env, *args: str, input: bytes):
    done = subprocess.run([ADVERBS, *args], input=input, capture_output=True, env=env, timeout=120)
    return done.returncode, done.stdout.decode("utf-8"), done.stderr.decode("utf-8")


NOT_UTF8 = "line 2 of the input is not UTF-8 text (byte 0xe9 at column 4)"


def test_parse_refuses_the_line_and_answers_the_next(env):
    code, out, err = run(
        env,
        "parse",
        "-g",
        "ball-throw",
        "--no-derivation",
        input=b"higher\n" + BAD + b"\nmuch lower\n",
    )
    assert code == 1 and "Traceback" not in err, err
    assert f"error: {NOT_UTF8}; the line is skipped" in out
    assert "meaning: 2·higher" in out and "meaning: 3·lower" in out
    code, out, _ = run(
        env, "parse", "-g", "ball-throw", "--json", input=b"higher\n" + BAD + b"\nmuch lower\n"
    )
    answers = [json.loads(line) for line in out.splitlines()]
    assert [a.get("meaning") for a in answers] == ["2·higher", None, "3·lower"]
    assert answers[1]["phrase"] == "caf\\xe9 higher"
    assert (
        answers[1]["error"]["type"] == "UndecodableLineError" and answers[1]["error"]["line"] == 2
    )


def test_repl_refuses_the_line_and_answers_the_next(env):
    code, out, err = run(env, "repl", "-g", "ball-throw", input=b"higher\n" + BAD + b"\n:axes\n")
    assert code == 0 and "Traceback" not in err, err
    assert f"error: {NOT_UTF8}; the line is skipped" in out
    assert "meaning: 2·higher" in out and "axes of ball-throw" in out


def test_label_asks_again_and_keeps_the_next_answer(env, tmp_path):
    labels = tmp_path / "labels.jsonl"
    code, out, err = run(
        env,
        "label",
        "ball-throw",
        "--pairs",
        "1",
        "--no-pictures",
        "--out",
        str(labels),
        input=BAD + b"\nhigher\n",
    )
    assert code == 0 and "Traceback" not in err, err
    assert "line 1 of the input is not UTF-8 text (byte 0xe9 at column 4)" in out
    lines = labels.read_text("utf-8").splitlines()
    records = [json.loads(line) for line in lines]  # JSON Lines: one object a line
    assert [r["phrase"] for r in records if "kind" not in r] == ["higher"]
    (refused,) = [r for r in records if r.get("kind") == "rejected"]  # kept, as the study wants
    assert refused["phrase"] == "caf\\xe9 higher"
    assert refused["error"]["kind"] == "UndecodableLineError"


def test_teach_records_the_refused_line_and_goes_on(env, tmp_path):
    from adverbs.skills.human.transcript import read_transcript

    out_folder = tmp_path / "session"
    code, out, err = run(
        env,
        "teach",
        "ball-throw",
        "--no-target",
        "--no-pictures",
        "--out",
        str(out_folder),
        input=BAD + b"\nmuch higher\ngood\n",
    )
    assert code == 0 and "Traceback" not in err, err
    assert "line 1 of the input is not UTF-8 text" in out
    phrases = read_transcript(out_folder)["steps"][0]["phrases"]
    assert [(p["text"], p["accepted"]) for p in phrases] == [
        ("caf\\xe9 higher", False),
        ("much higher", True),
    ]
    assert phrases[0]["error"]["kind"] == "UndecodableLineError"


# Control characters -------------------------------------------------------------------------


def test_typed_control_characters_reach_the_terminal_escaped(env):
    code, out, _ = run(
        env,
        "parse",
        "-g",
        "ball-throw",
        "--no-derivation",
        input="much\u0085higher\n\x1b]52;c;aGk=\x07faster\n".encode(),
    )
    assert "\x1b" not in out and "\x85" not in out and "\x07" not in out
    assert "phrase: much\\u0085higher" in out and "meaning: 3·higher" in out
    code, out, _ = run(
        env, "parse", "-g", "ball-throw", "--json", input="much\u0085higher\n".encode()
    )
    assert json.loads(out)["phrase"] == "much\u0085higher" and "\x85" not in out


def test_a_grammar_files_words_reach_the_terminal_escaped(tmp_path, env):
    grammar = tmp_path / "evil.ccg"
    grammar.write_bytes(
        b"grammar evil\ninclude core\naxis speed: faster / slower\n"
        b"faster := S\\S {speed +2}\nslower := S\\S {speed -2}\n"
        b'"\xc2\x9b31mred\xe2\x80\xae" := S\\S {speed +1}\n'
    )
    code, out, err = run(env, "repl", "-g", str(grammar), input=b":lexicon red\n")
    assert code == 0, err
    assert "\u009b" not in out and "\u202e" not in out
    assert "\\u009b31mred\\u202e" in out
    grammar.write_bytes(b"grammar evil\naxis speed: fast\x1b]0;title\x07er / slower\n")
    code, out, err = run(env, "parse", "-g", str(grammar), input=b"faster\n")
    assert code == 2 and "\x1b" not in err and str(grammar) in err


def test_an_escape_from_a_model_file_reaches_the_terminal_escaped(tmp_path, env):
    labels, model = tmp_path / "labels.jsonl", tmp_path / "evil.model"
    assert (
        run(
            env,
            "label",
            "ball-throw",
            "--simulated",
            "--pairs",
            "12",
            "--out",
            str(labels),
            input=b"",
        )[0]
        == 0
    )
    assert (
        run(
            env,
            "fit",
            "ball-throw",
            "--labels",
            str(labels),
            "--regressor",
            "linear",
            "--out",
            str(model),
            input=b"",
        )[0]
        == 0
    )
    document = json.loads(model.read_text("utf-8"))
    document["regressor"]["x\x1b]0;title\x07\u202e"] = 1  # a key the error names
    model.write_text(json.dumps(document, ensure_ascii=False), "utf-8")
    code, _, err = run(env, "repl", "-g", "ball-throw", "--model", str(model), input=b"")
    assert code == 2 and "unknown key" in err, err
    assert "\x1b" not in err and "\u202e" not in err
    assert "regressor.x\\u001b]0;title\\u0007\\u202e: unknown key" in err
