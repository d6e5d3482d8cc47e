"""Every console transcript of the documentation runs as shown, so none can drift.

A fenced block marked ``console`` in ``README.md`` or in a page under ``docs/`` is a transcript:
a line starting with ``$ `` is a command (a line ending in ``\\`` goes on to the next), every
other line is the output expected from the command above it, standard output and standard
error as a terminal shows them. A line ``...`` of its own stands for any number of lines, and
``...`` inside a line for any text; trailing spaces are ignored. The commands of one page run in
order in one ``bash`` (so ``echo $?`` and ``cd`` work as in a terminal) in a fresh temporary
folder holding copies of the checkout's ``examples/`` and ``grammars/``, with the installed
``adverbs`` first on ``PATH``, standard input empty, and a home of its own. Later blocks of a
page see the files that earlier ones made. Pages are independent of one another and run side
by side, as many at a time as there are cores.

A page that runs ``pip install`` gets a ``pip`` that installs into a folder of the page's own
(without dependencies: the page's packages need only what this environment has), and that
folder on ``PYTHONPATH``, so what it installs is seen by its commands and stays there.

A failure names the page and line of the command, the first expected line that differs and
what the command printed instead.
"""

from __future__ import annotations

import functools
import os
import re
import shutil
import signal
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

import pytest

CHECKOUT = Path(__file__).resolve().parents[1]
# Generated pages and build output hold no transcripts of their own.
SKIPPED = ("docs/_build/", "docs/reference/modules/")
FENCE = re.compile(r"^(?P<indent> *)(?P<fence>`{3,}|~{3,})\s*(?P<info>[^`\s]*)")
PROMPT = "$ "
PAGE_TIMEOUT = 240  # seconds for all the commands of one page
COPIED = ("examples", "grammars")


@dataclass(frozen=True)
class Command:
    text: str
    line: int  # 1-based line of the page where the command starts
    expected: tuple[tuple[int, str], ...]  # (line of the page, expected line)


def pages() -> list[Path]:
    found = [CHECKOUT / "README.md", *sorted((CHECKOUT / "docs").rglob("*.md"))]
    return [
        page
        for page in found
        if page.is_file() and not str(page.relative_to(CHECKOUT)).startswith(SKIPPED)
    ]


def console_blocks(text: str) -> list[list[tuple[int, str]]]:
    """The lines (with their 1-based numbers) of each ``console`` block of a Markdown page."""
    blocks, lines = [], text.splitlines()
    index = 0
    while index < len(lines):
        opening = FENCE.match(lines[index])
        index += 1
        if not opening:
            continue
        indent, fence = len(opening["indent"]), opening["fence"]
        body = []
        while index < len(lines) and not lines[index].strip().startswith(fence):
            # A block inside a list item is indented as the item is; its lines lose that much.
            line = lines[index]
            margin = len(line) - len(line.lstrip(" "))
            body.append((index + 1, line[min(indent, margin) :]))
            index += 1
        index += 1  # the closing fence
        if opening["info"] == "console":
            blocks.append(body)
    return blocks


def commands_of(page: Path) -> list[Command]:
    commands: list[Command] = []
    for block in console_blocks(page.read_text(encoding="utf-8")):
        text, start, expected = None, 0, []
        lines = iter(block)
        for number, line in lines:
            if line.startswith(PROMPT):
                if text is not None:
                    commands.append(Command(text, start, tuple(expected)))
                text, start, expected = line[len(PROMPT) :], number, []
                while text.endswith("\\"):
                    following = next(lines, None)
                    if following is None:
                        break
                    text = text[:-1] + following[1].strip()
            elif text is None:
                if line.strip():
                    raise AssertionError(
                        f"{page}:{number}: a console block must start with a '$ ' command"
                    )
            else:
                expected.append((number, line))
        if text is not None:
            commands.append(Command(text, start, tuple(expected)))
    return commands


def transcript_pages() -> list[Path]:
    return [page for page in pages() if commands_of(page)]


# -- matching ----------------------------------------------------------------------------------


def _is_gap(line: str) -> bool:
    return line.strip() == "..."


@functools.lru_cache(maxsize=4096)
def _pattern(line: str) -> re.Pattern[str]:
    return re.compile(".*".join(re.escape(part) for part in line.split("...")), re.DOTALL)


def first_difference(expected: list[str], actual: list[str]) -> tuple[int, int] | None:
    """None when ``actual`` matches ``expected``; otherwise (index of the first expected line
    that could not be matched, index of the actual line it was tried against), taking the
    alignment that matched the most expected lines."""
    failures: list[tuple[int, int]] = []

    @functools.cache
    def match(i: int, j: int) -> bool:
        if i == len(expected):
            if j == len(actual):
                return True
            failures.append((i, j))
            return False
        if _is_gap(expected[i]):
            return any(match(i + 1, k) for k in range(j, len(actual) + 1))
        if j < len(actual) and _pattern(expected[i]).fullmatch(actual[j]):
            return match(i + 1, j + 1)
        failures.append((i, j))
        return False

    if match(0, 0):
        return None
    return max(failures)


def _clean(lines: list[str]) -> list[str]:
    lines = [line.rstrip() for line in lines]
    while lines and not lines[-1]:
        lines.pop()
    return lines


# -- running -----------------------------------------------------------------------------------

MARK = "\x1eadverbs-transcript-mark\x1e"


def _script(commands: list[Command]) -> str:
    # After each command, a mark with its index on a line of its own; the command's exit
    # status is restored for the next one, so that `echo $?` shows it.
    lines = ['cd "$TRANSCRIPT_FOLDER" || exit 99']
    for index, command in enumerate(commands):
        lines += [command.text, f"__status=$?; printf '\\n{MARK}%s\\n' {index}; (exit $__status)"]
    return "\n".join(lines) + "\n"


def _page_pip(folder: Path) -> tuple[Path, Path]:
    """A ``pip`` for the page that installs into a folder of the page's own, without
    dependencies (the page's packages need only what this environment has), and that folder,
    which goes on ``PYTHONPATH``."""
    site, bin_folder = folder / ".page-site", folder / ".page-bin"
    site.mkdir()
    bin_folder.mkdir()
    wrapper = bin_folder / "pip"
    wrapper.write_text(
        "#!/bin/sh\n"
        'if [ "$1" = install ]; then\n'
        f'    shift; exec "{sys.executable}" -m pip install --no-deps --target "{site}" "$@"\n'
        "fi\n"
        f'exec "{sys.executable}" -m pip "$@"\n'
    )
    wrapper.chmod(0o755)
    return bin_folder, site


def run_page(page: Path, commands: list[Command], folder: Path) -> list[list[str]]:
    """Each command's output lines, in order."""
    for name in COPIED:
        shutil.copytree(
            CHECKOUT / name, folder / name, ignore=shutil.ignore_patterns("__pycache__", "build")
        )
    home = folder / ".home"
    home.mkdir()
    installed = Path(sys.executable).parent
    if shutil.which("adverbs", path=str(installed)) is None:
        pytest.fail(f"no 'adverbs' beside {sys.executable}: install the package in this venv")
    path, python_path = [str(installed)], []
    if any(re.search(r"(^|[\s;&|])pip install\b", command.text) for command in commands):
        pip_folder, site = _page_pip(folder)
        path.insert(0, str(pip_folder))
        python_path.append(str(site))
    environment = {
        key: value
        for key, value in os.environ.items()
        if key not in ("PYTHONPATH", "PYTHONHOME", "VIRTUAL_ENV")
    }
    environment.update(
        PATH=os.pathsep.join([*path, environment.get("PATH", "/usr/bin:/bin")]),
        HOME=str(home),
        PYTHONPATH=os.pathsep.join(python_path),
        TRANSCRIPT_FOLDER=str(folder),
        PYTHONUNBUFFERED="1",
        PYTHONDONTWRITEBYTECODE="1",
        MPLBACKEND="Agg",
        OMP_NUM_THREADS="1",
        LC_ALL="C.UTF-8",
        PIP_DISABLE_PIP_VERSION_CHECK="1",
    )
    script = folder / ".transcript.sh"
    script.write_text(_script(commands), encoding="utf-8")
    process = subprocess.Popen(
        ["bash", str(script)],
        cwd=folder,
        env=environment,
        stdin=subprocess.DEVNULL,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        start_new_session=True,
    )
    try:
        output, _ = process.communicate(timeout=PAGE_TIMEOUT)
    except subprocess.TimeoutExpired:
        os.killpg(process.pid, signal.SIGKILL)
        output, _ = process.communicate()
        done = output.decode("utf-8", "replace").count(MARK)
        command = commands[min(done, len(commands) - 1)]
        pytest.fail(
            f"{page}:{command.line}: the page's commands took over {PAGE_TIMEOUT} s; "
            f"still running: $ {command.text}"
        )
    chunks = output.decode("utf-8", "replace").split(MARK)
    outputs = []
    for index, chunk in enumerate(chunks[: len(commands)]):
        if index:  # the rest of the mark's line: the command's index
            chunk = chunk.partition("\n")[2]
        outputs.append(_clean(chunk.removesuffix("\n").split("\n")))
    if len(outputs) < len(commands):
        missing = commands[len(outputs)]
        pytest.fail(f"{page}:{missing.line}: the shell stopped before $ {missing.text}")
    return outputs


def _show(lines: list[str]) -> str:
    return "\n".join(f"    {line}" for line in lines) or "    (nothing)"


@pytest.fixture(scope="module")
def page_runs(request, tmp_path_factory):
    """The selected pages' runs, as many at a time as there are cores (pages are independent:
    each has its own folder), so the test takes about its CPU time divided by the cores."""
    selected = [
        item.callspec.params["page"]
        for item in request.session.items
        if getattr(item, "originalname", None) == "test_transcript"
    ]
    pool = ThreadPoolExecutor(max_workers=max(1, min(len(selected), os.cpu_count() or 1)))
    runs = {
        page: pool.submit(run_page, page, commands_of(page), tmp_path_factory.mktemp("page"))
        for page in selected
    }
    yield runs
    pool.shutdown(wait=True, cancel_futures=True)


@pytest.mark.parametrize(
    "page", transcript_pages(), ids=lambda page: str(page.relative_to(CHECKOUT))
)
def test_transcript(page, page_runs):
    commands = commands_of(page)
    outputs = page_runs[page].result()
    where = page.relative_to(CHECKOUT)
    for command, actual in zip(commands, outputs):
        expected = _clean([line for _, line in command.expected])
        difference = first_difference(expected, actual)
        if difference is None:
            continue
        i, j = difference
        if i < len(expected):
            line = command.expected[i][0]
            wanted = f"expected line {line}: {expected[i]!r}"
        else:
            line = command.expected[-1][0] if command.expected else command.line
            wanted = "expected the output to end there"
        got = f"got: {actual[j]!r}" if j < len(actual) else "got: the end of the output"
        pytest.fail(
            f"{where}:{line}: $ {command.text}\n  {wanted}\n  {got}\n"
            f"  the command printed:\n{_show(actual)}",
            pytrace=False,
        )


# -- the checker's own behaviour ---------------------------------------------------------------


def test_gaps_match_any_lines_and_any_text():
    assert first_difference(["a", "...", "d"], ["a", "b", "c", "d"]) is None
    assert first_difference(["a", "...", "b"], ["a", "b"]) is None
    assert first_difference(["wall time ... s"], ["wall time 12.3 s"]) is None
    assert first_difference(["  ..."], ["  first: x", "  second: y"]) is None
    assert first_difference(["a", "c"], ["a", "b"]) == (1, 1)
    assert first_difference(["a"], ["a", "extra"]) == (1, 1)
    assert first_difference(["x ... y"], ["x y z"]) == (0, 0)


def test_blocks_are_read_with_their_lines_and_indentation(tmp_path):
    page = tmp_path / "page.md"
    page.write_text(
        "text\n\n```console\n$ echo one\none\n$ printf 'a\\\n"
        "b\\n'\nab\n```\n\n1. item\n\n   ```console\n   $ true\n   ```\n\n```text\n$ no\n```\n"
    )
    commands = commands_of(page)
    assert [c.text for c in commands] == ["echo one", "printf 'ab\\n'", "true"]
    assert [c.line for c in commands] == [4, 6, 14]
    assert commands[0].expected == ((5, "one"),)
    assert commands[1].expected == ((8, "ab"),)


def test_a_difference_names_the_page_line_and_the_output(tmp_path):
    page = tmp_path / "page.md"
    page.write_text("```console\n$ echo hello; false\nhello\n$ echo $?\n1\n$ echo bye\nhi\n```\n")
    commands = commands_of(page)
    outputs = run_page(page, commands, tmp_path / "run")
    assert outputs == [["hello"], ["1"], ["bye"]]
    assert first_difference(["hi"], outputs[2]) == (0, 0)


@pytest.fixture
def empty_folder(tmp_path):
    folder = tmp_path / "run"
    folder.mkdir()
    return folder


def test_commands_run_in_one_shell_in_the_page_folder(tmp_path, empty_folder):
    page = tmp_path / "page.md"
    page.write_text(
        "```console\n$ cd examples && export X=1\n```\n\n"
        "```console\n$ pwd; echo $X; ls gripper.ccg\n...\n```\n"
    )
    commands = commands_of(page)
    outputs = run_page(page, commands, empty_folder)
    assert outputs[1] == [str(empty_folder / "examples"), "1", "gripper.ccg"]
