"""``adverbs repl`` driven through pipes, as a script would drive it."""

from __future__ import annotations

import contextlib
import io
import json
import os
import re
import shutil
import subprocess
import sys
import sysconfig
import time
from pathlib import Path

import pytest

from adverbs import load_grammar
from adverbs.cli.main import main
from adverbs.cli.repl import PhraseShell, complete, lexicon_phrases

CHECKOUT = Path(__file__).resolve().parents[1]
# The installed command, as a user runs it: ``python -m adverbs`` started in the repository would
# import the checkout's adverbs/ folder instead of the installed package.
ADVERBS = shutil.which("adverbs", path=sysconfig.get_path("scripts"))
assert ADVERBS, f"no adverbs command in {sysconfig.get_path('scripts')}"
GRIPPER = CHECKOUT / "examples" / "gripper.ccg"


def session_process(*lines: str, grammar: str = "fetch-slide") -> subprocess.CompletedProcess:
    """A session of ``adverbs repl`` as its own process, its input piped in."""
    return subprocess.run(
        [ADVERBS, "repl", "--grammar", grammar],
        input="".join(line + "\n" for line in lines),
        capture_output=True,
        text=True,
        timeout=60,
        cwd=CHECKOUT,
    )


def session(*lines: str, grammar: str = "fetch-slide") -> subprocess.CompletedProcess:
    """The same session run in this process (faster), input from a pipe-like stream."""
    out, err = io.StringIO(), io.StringIO()
    saved = sys.stdin
    sys.stdin = io.StringIO("".join(line + "\n" for line in lines))
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            status = main(["repl", "--grammar", grammar])
    finally:
        sys.stdin = saved
    return subprocess.CompletedProcess(lines, status, out.getvalue(), err.getvalue())


def test_a_piped_session_answers_phrases_like_parse_without_prompt_noise():
    result = session_process("a little higher and much more to the left")
    assert result.returncode == 0, result.stderr
    parsed = subprocess.run(
        [ADVERBS, "parse", "-g", "fetch-slide", "a little higher and much more to the left"],
        capture_output=True,
        text=True,
        timeout=60,
        cwd=CHECKOUT,
    )
    assert result.stdout == parsed.stdout
    assert "adverbs>" not in result.stdout and result.stderr == ""


def test_axes_and_lexicon_with_file_and_line():
    result = session(":axes", ":lexicon to the")
    out = result.stdout
    assert re.search(r"1\s+vertical\s+\+ higher\s+- lower", out)
    assert re.search(r"2\s+horizontal\s+\+ right\s+- left", out)
    lines = (CHECKOUT / "grammars" / "fetch-slide.ccg").read_text().splitlines()
    line = next(i for i, text in enumerate(lines, 1) if text.startswith("left,"))
    assert re.search(rf"to the left\s+S\\S\s+2·left\s+\S*fetch-slide\.ccg:{line}\b", out)
    assert re.search(r"^to the right\s+S\\S\s+2·right\s", out, re.M)
    # Only entries holding "to the" are listed.
    listed = [line.split("  ")[0] for line in out.splitlines() if "·" in line]
    assert listed and all("to the" in words for words in listed)


def test_the_whole_lexicon_lists_core_entries_with_their_source():
    out = session(":lexicon").stdout
    lines = (CHECKOUT / "grammars" / "core.ccg").read_text().splitlines()
    line = next(i for i, text in enumerate(lines, 1) if text.startswith("much,"))
    assert re.search(rf"^much\s+\(S\\S\)/\(S\\S\)\s+×3/2\s+\S*core\.ccg:{line}$", out, re.M)


def test_derivations_switch_off_and_on():
    out = session(":derivations off", "much higher", ":derivations on", "much lower").stdout
    first, second = out.split("derivations on")
    assert "derivations off" in first and "derivation:" not in first
    assert "meaning: 3·higher" in first
    assert "derivation:" in second and "meaning: 3·lower" in second


def test_load_another_grammar_file_and_an_extra_axis():
    out = session(
        f":load {GRIPPER}",
        "much tighter",
        ":load ball-throw",
        f":extend {GRIPPER}",
        ":axes",
        ":json on",
        "faster and a bit looser",
    ).stdout
    assert "loaded grammar gripper" in out and "meaning: 3·tighter" in out
    assert re.search(r"3\s+force\s+\+ tighter\s+- looser", out)
    answer = json.loads(out.strip().splitlines()[-1])
    assert answer["axes"] == ["speed", "height", "force"] and answer["raw"] == [2, 0, -1]


def test_a_broken_grammar_file_keeps_the_old_grammar(tmp_path):
    broken = tmp_path / "broken.ccg"
    broken.write_text("axis force harder / softer\n")
    out = session(f":load {broken}", "much higher").stdout
    assert f"{broken}:1:" in out and out.startswith("error:")
    assert "meaning: 3·higher" in out


def test_errors_json_help_unknown_commands_and_quit():
    out = session(":json on", "higer", ":bogus", ":help", ":quit", "higher").stdout.splitlines()
    assert json.loads(out[0]) == {"json": True}
    error = json.loads(out[1])["error"]
    assert error["type"] == "UnknownWordError" and error["suggestions"][0] == "higher"
    assert out[2] == "unknown command ':bogus'; :help lists the commands"
    help_text = "\n".join(out[3:])
    for command in ("help", "axes", "lexicon", "derivations", "load", "quit"):
        assert f":{command}" in help_text
    assert not any(line.startswith("{") for line in out[3:]), "nothing after :quit is answered"


def test_end_of_input_ends_the_session():
    result = session_process(":axes", "higher")
    assert result.returncode == 0 and result.stdout.count("phrase: ") == 1


def test_a_registered_command_joins_the_table():
    class Shell(PhraseShell):
        pass

    Shell.register_command(
        "count",
        lambda shell, argument: str(len(argument.split())),
        usage=":count WORDS",
        summary="count words",
    )
    shell = Shell(load_grammar("ball-throw"), interactive=False)
    assert shell.handle(":count a b c") == "3"
    assert ":count WORDS" in shell.handle(":help")
    assert "count" not in PhraseShell.commands


def test_tab_completion_of_lexicon_words_and_commands():
    entries = lexicon_phrases(load_grammar("fetch-slide"))
    commands = list(PhraseShell.commands)
    completed = complete("much more to th", entries, commands)
    assert {
        "the bottom",
        "the far end",
        "the left",
        "the near end",
        "the right",
        "the robot's left",
        "the robot's right",
        "the top",
    } <= set(completed)
    assert completed == sorted(completed) and all(c.startswith("th") for c in completed)
    assert {"lil", "lil bit", "little", "little bit"} <= set(complete("a li", entries, commands))
    assert {"left", "right", "top", "bottom"} <= set(
        complete("much more to the ", entries, commands)
    )
    assert "left" in complete("to the l", entries, commands)
    assert all(c.startswith("l") for c in complete("to the l", entries, commands))
    assert "higher" in complete("Hig", entries, commands)
    assert "hit the puck" in complete("h", entries, commands)
    assert complete(":de", entries, commands) == [":derivations"]
    assert complete("zz", entries, commands) == []


def test_a_bare_command_name_works_when_it_is_no_lexicon_word():
    out = session("help", "higher", "quit", "lower").stdout
    assert "Commands:" in out and "meaning: 2·higher" in out
    assert "lower" not in out.split("meaning: 2·higher")[1]


def _read_until(descriptor: int, marker: bytes, timeout: float = 20.0) -> bytes:
    import select

    received = b""
    deadline = time.monotonic() + timeout
    while marker not in received and time.monotonic() < deadline:
        ready, _, _ = select.select([descriptor], [], [], 0.1)
        if ready:
            try:
                chunk = os.read(descriptor, 4096)
            except OSError:
                break
            if not chunk:
                break
            received += chunk
    return received


@pytest.mark.skipif(not hasattr(os, "openpty"), reason="needs a pseudo-terminal")
def test_on_a_terminal_the_prompt_completes_words_and_recalls_history():
    import pty

    leader, follower = pty.openpty()
    environment = dict(os.environ, ADVERBS_HISTORY="", TERM="xterm")
    process = subprocess.Popen(
        [ADVERBS, "repl", "-g", "fetch-slide"],
        stdin=follower,
        stdout=follower,
        stderr=follower,
        cwd=CHECKOUT,
        env=environment,
        close_fds=True,
    )
    os.close(follower)
    try:
        assert b"adverbs> " in _read_until(leader, b"adverbs> ")
        os.write(leader, b"much more to th\t")
        _read_until(leader, b"e", timeout=2)
        os.write(leader, b"lef\t\n")
        first = _read_until(leader, b"adverbs> ")
        assert b"phrase: much more to the left" in first and b"meaning: 3\xc2\xb7left" in first
        os.write(leader, b"\x1b[A\n")
        again = _read_until(leader, b"adverbs> ")
        assert b"phrase: much more to the left" in again
        os.write(leader, b":quit\n")
        assert process.wait(timeout=20) == 0
    finally:
        if process.poll() is None:
            process.kill()
        os.close(leader)


class ScriptedReadline:
    """The part of the readline module a history file is written and read through."""

    def __init__(self, lines=(), fail=False):
        self.lines, self.fail, self.length = list(lines), fail, -1

    def set_history_length(self, length):
        self.length = length

    def write_history_file(self, name):
        if self.fail:
            raise OSError(28, "No space left on device", name)
        kept = self.lines[-self.length :] if self.length >= 0 else self.lines
        Path(name).write_text("".join(line + "\n" for line in kept))

    def read_history_file(self, name):
        self.lines = Path(name).read_text().splitlines()


def test_the_history_is_replaced_whole_and_a_failure_leaves_no_debris(tmp_path, monkeypatch):
    import tempfile

    from adverbs.console.history import load_history, save_history

    scratch = tmp_path / "scratch"
    scratch.mkdir()
    monkeypatch.setattr(tempfile, "tempdir", str(scratch))
    home = tmp_path / "home"
    path = home / ".adverbs_history"
    assert save_history(ScriptedReadline(["higher", "much lower", "faster"]), path, length=2)
    assert path.read_text() == "much lower\nfaster\n"
    again = ScriptedReadline()
    load_history(again, path)
    assert again.lines == ["much lower", "faster"]
    load_history(again, home / "missing")  # no history yet: nothing happens
    assert again.lines == ["much lower", "faster"]

    assert not save_history(ScriptedReadline(["lost"], fail=True), path)
    assert path.read_text() == "much lower\nfaster\n"
    blocked = tmp_path / "a file" / ".adverbs_history"
    blocked.parent.write_text("not a folder")
    assert not save_history(ScriptedReadline(["lost"]), blocked)
    assert sorted(p.name for p in home.iterdir()) == [".adverbs_history"]
    assert list(scratch.iterdir()) == []
    assert not save_history(ScriptedReadline(["kept nowhere"]), None)


def test_the_repl_and_the_teaching_prompt_share_one_history_file(tmp_path, monkeypatch):
    from adverbs.console.lines import LineReader

    path = tmp_path / "history"
    monkeypatch.setenv("ADVERBS_HISTORY", str(path))
    repl = PhraseShell(
        load_grammar("fetch-slide"), stdin=io.StringIO(""), stdout=io.StringIO()
    ).line_reader()
    assert isinstance(repl, LineReader) and repl.history_file == path
    repl._readline = ScriptedReadline(["to the left"])
    repl._save_history()
    assert path.read_text() == "to the left\n"
    reader = LineReader(stdin=io.StringIO(""), stdout=io.StringIO())
    assert reader.history_file == path
    reader._readline = ScriptedReadline(["to the left", "a little higher"])
    reader._save_history()
    assert path.read_text() == "to the left\na little higher\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["history"]
    monkeypatch.setenv("ADVERBS_HISTORY", " ")
    assert reader.history_file is None
    reader._save_history()
    assert path.read_text() == "to the left\na little higher\n"
