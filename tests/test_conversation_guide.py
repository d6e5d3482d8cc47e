"""The console transcripts of ``docs/guide/conversation.md`` run as shown.

A line starting with ``$ `` is a command, run in order in one ``bash`` in a fresh folder that
holds copies of the checkout's ``examples/`` and ``grammars/``, with the installed ``adverbs``
first on ``PATH``; the lines after it are its expected output (standard output, then standard
error); a line ``...`` stands for any number of lines and ``...`` inside a line for any text.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

CHECKOUT = Path(__file__).resolve().parents[1]
PAGE = CHECKOUT / "docs" / "guide" / "conversation.md"


def commands() -> list[tuple[int, str, list[str]]]:
    found, inside = [], False
    for number, line in enumerate(PAGE.read_text(encoding="utf-8").splitlines(), start=1):
        if line.startswith("```"):
            inside = line.strip() == "```console"
            continue
        if not inside:
            continue
        if line.startswith("$ "):
            found.append((number, line[2:], []))
        elif found:
            found[-1][2].append(line.rstrip())
    return found


def matches(expected: list[str], actual: list[str]) -> bool:
    if not expected:
        return not actual
    if expected[0].strip() == "...":
        return any(matches(expected[1:], actual[k:]) for k in range(len(actual) + 1))
    pattern = ".*".join(re.escape(part) for part in expected[0].split("..."))
    return (
        bool(actual)
        and re.fullmatch(pattern, actual[0]) is not None
        and matches(expected[1:], actual[1:])
    )


def test_the_page_has_transcripts():
    assert len(commands()) >= 10


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    where = tmp_path_factory.mktemp("conversation-guide")
    for name in ("examples", "grammars"):
        shutil.copytree(CHECKOUT / name, where / name)
    return where


def test_every_transcript_of_the_page_runs_as_shown(folder):
    bin_dir = str(Path(sys.executable).parent)
    env = dict(os.environ, PATH=bin_dir + os.pathsep + os.environ["PATH"], HOME=str(folder))
    for number, command, expected in commands():
        done = subprocess.run(
            ["bash", "-c", command],
            cwd=folder,
            env=env,
            capture_output=True,
            text=True,
            stdin=subprocess.DEVNULL,
            timeout=120,
        )
        actual = [line.rstrip() for line in (done.stdout + done.stderr).rstrip("\n").split("\n")]
        actual = [] if actual == [""] else actual
        assert matches(expected, actual), (
            f"{PAGE.name}:{number}: {command}\nexpected:\n"
            + "\n".join(expected)
            + "\ngot:\n"
            + "\n".join(actual)
        )
