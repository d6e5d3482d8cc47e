"""Reading a person's lines, in a terminal or from a pipe: the one prompt of every command.

``adverbs repl`` and the prompts of ``adverbs teach`` and ``adverbs label`` read through
:class:`LineReader`. In a terminal the line is read through GNU readline (or libedit): the arrow
keys edit the line and walk the history, Tab completes, and the history is kept across sessions
in ``~/.adverbs_history`` (:mod:`adverbs.console.history`; ``$ADVERBS_HISTORY`` names another file,
an empty value keeps none), saved after every line so that an interrupted session keeps it. Without
a terminal (piped or redirected input, as in a scripted session) no prompt is written, nothing is
echoed, and the end of input is an ordinary return value, so the same code serves a person and a
script.

Input is UTF-8 whatever the locale says: a piped line is read as bytes up to a line feed (the
one line end of every file the toolkit reads) and decoded strictly, and a line that is not
UTF-8 raises :class:`UndecodableLineError` naming the line and the byte, after which the next
line is read as usual. (Python's own decoding of standard input either raises on the first such
byte and ends the program, under a UTF-8 locale, or smuggles the bytes on as lone surrogates
that fail later, under the C locale.)

Output goes the other way through :class:`EscapingStream`, which the command line puts around
standard output and standard error: every control character is escaped
(:func:`adverbs.console.printing.escape_controls`), and a character the terminal's encoding cannot
show is written as a backslash escape instead of ending the program.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import IO

from adverbs.console.history import HISTORY_LENGTH, history_path, load_history, save_history
from adverbs.console.printing import escape_controls
from adverbs.errors import AdverbError

__all__ = [
    "LineReader",
    "UndecodableLineError",
    "EscapingStream",
    "is_terminal",
    "prefix_completion",
    "setup_readline",
]

Completion = Callable[[str, str], list]
"""``completion(text, line_before_cursor)``: the replacements for ``text``, the word being typed
(the part of the line since the last delimiter)."""


def is_terminal(stream: IO[str]) -> bool:
    """Whether ``stream`` is a terminal (a closed or stream-less object is not)."""
    try:
        return stream.isatty()
    except (AttributeError, ValueError):
        return False


def prefix_completion(words: Iterable[str]) -> Completion:
    """Complete the word being typed to any of ``words`` it begins (case ignored)."""
    known = sorted(set(words))

    def complete(text: str, line_before_cursor: str) -> list[str]:
        return [word + " " for word in known if word.startswith(text.lower())]

    return complete


def setup_readline(completion: Completion, delimiters: str, history_file: Path | None):
    """Load readline with ``history_file`` and Tab bound to ``completion``.

    Returns
    -------
    module or None
        The ``readline`` module, or ``None`` where Python has none (the prompt then works
        without editing and history).
    """
    try:
        import readline
    except ImportError:
        return None
    readline.set_history_length(HISTORY_LENGTH)
    load_history(readline, history_file)
    matches: list[str] = []

    def complete(text: str, state: int) -> str | None:
        # readline asks for one match at a time, state 0 first; the list is built once per Tab.
        if state == 0:
            before = readline.get_line_buffer()[: readline.get_endidx()]
            matches[:] = completion(text, before)
        return matches[state] if state < len(matches) else None

    readline.set_completer(complete)
    readline.set_completer_delims(delimiters)
    if "libedit" in (readline.__doc__ or ""):
        readline.parse_and_bind("bind ^I rl_complete")
    else:
        readline.parse_and_bind("tab: complete")
    return readline


class UndecodableLineError(AdverbError):
    """A line of input that is not UTF-8 text; the reader goes on with the next line.

    ``line`` is its 1-based number among the lines read (``None`` when a terminal's line
    editor refused it before any byte could be seen), ``column`` the 1-based position of the
    first byte that cannot be decoded, ``text`` the line with such bytes as ``\\xNN``.
    """

    def __init__(
        self, line: int | None, column: int | None = None, byte: int | None = None, text: str = ""
    ):
        self.line, self.column, self.byte, self.text = line, column, byte, text
        where = "a line typed" if line is None else f"line {line} of the input"
        detail = "" if byte is None else f" (byte 0x{byte:02x} at column {column})"
        self.message = f"{where} is not UTF-8 text{detail}"
        super().__init__(self.message)


def _decoded(raw: bytes, number: int) -> str:
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as error:
        column = len(raw[: error.start].decode("utf-8", "replace")) + 1
        raise UndecodableLineError(
            number, column, raw[error.start], raw.decode("utf-8", "backslashreplace")
        ) from None


def _without_line_end(raw):
    return raw[:-1] if raw[-1:] in (b"\n", "\n") else raw


class EscapingStream:
    """A text stream whose every write is escaped for a terminal (see the module docstring).

    Anything else (``flush``, ``isatty``, ``fileno``, ``encoding``) goes to the wrapped stream.
    """

    def __init__(self, stream: IO[str]) -> None:
        self.stream = stream

    def write(self, text: str) -> int:
        shown = escape_controls(text)
        try:
            self.stream.write(shown)
        except UnicodeEncodeError:
            encoding = getattr(self.stream, "encoding", None) or "ascii"
            self.stream.write(shown.encode(encoding, "backslashreplace").decode(encoding))
        return len(text)

    def __getattr__(self, name: str):
        return getattr(self.stream, name)


class LineReader:
    """Reads lines from a person, with history and editing when a terminal is attached.

    Parameters
    ----------
    stdin, stdout : text streams, optional
        Where lines come from and prompts go (``sys.stdin`` and ``sys.stdout`` by default).
    words : iterable of str
        Words offered by Tab completion in a terminal (the grammar's words and the commands),
        when no ``completion`` is given.
    history_path : path, optional
        The history file in a terminal; ``None`` uses :func:`adverbs.console.history.history_path`.
    completion : callable, optional
        ``completion(text, line_before_cursor)`` -> the replacements for the word being typed.
    delimiters : str
        The characters that end a word for completion.
    interactive : bool, optional
        Whether to prompt and use readline; by default, when both ends are the process's own
        terminal.

    Notes
    -----
    Readline is loaded only for a terminal, because ``input`` uses it only then; a pipe is read
    with ``readline()`` so that a prompt never lands in a script's output.
    """

    def __init__(
        self,
        stdin: IO[str] | None = None,
        stdout: IO[str] | None = None,
        words: Iterable[str] = (),
        history_path: str | os.PathLike[str] | None = None,
        completion: Completion | None = None,
        delimiters: str = " \t\n,!?.",
        interactive: bool | None = None,
    ) -> None:
        self.stdin = stdin if stdin is not None else sys.stdin
        self.stdout = stdout if stdout is not None else sys.stdout
        self.words = sorted(set(words))
        self.history_path = Path(history_path) if history_path else None
        if interactive is None:
            interactive = (
                self.stdin is sys.stdin
                and self.stdout is sys.stdout
                and is_terminal(self.stdin)
                and is_terminal(self.stdout)
            )
        self.interactive = interactive
        self.lines_read = 0
        self._readline = None
        if self.interactive:
            self._readline = setup_readline(
                completion or prefix_completion(self.words), delimiters, self.history_file
            )

    @property
    def history_file(self) -> Path | None:
        return self.history_path if self.history_path is not None else history_path()

    def read(self, prompt: str = "> ") -> str | None:
        """Return the next line without its line ending, or ``None`` at the end of input.

        Ctrl-C raises ``KeyboardInterrupt`` as usual; Ctrl-D in a terminal is the end of input.
        A line that is not UTF-8 raises :class:`UndecodableLineError`; the next call reads the
        line after it.
        """
        if self.interactive:
            try:
                line = input(prompt)
            except EOFError:
                self.stdout.write("\n")
                self.stdout.flush()
                return None
            except UnicodeDecodeError:
                self.lines_read += 1
                raise UndecodableLineError(None) from None
            self.lines_read += 1
            self._save_history()
            return self._checked(line)
        binary = getattr(self.stdin, "buffer", None)
        raw = binary.readline() if binary is not None else self.stdin.readline()
        if not raw:
            return None
        self.lines_read += 1
        raw = _without_line_end(raw)
        if isinstance(raw, bytes):
            line = _decoded(raw, self.lines_read)
        else:
            line = self._checked(raw)
        return line[:-1] if line.endswith("\r") else line

    def _checked(self, line: str) -> str:
        # Under the C locale Python hands undecodable bytes on as lone surrogates.
        try:
            line.encode("utf-8")
        except UnicodeEncodeError:
            try:
                raw = line.encode("utf-8", "surrogateescape")
            except UnicodeEncodeError:
                raw = line.encode("utf-8", "surrogatepass")
            return _decoded(raw, self.lines_read)
        return line

    def _save_history(self) -> None:
        if self._readline is not None:
            save_history(self._readline, self.history_file)
