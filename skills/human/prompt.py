"""Reading a person's lines, in a terminal or from a pipe.

In a terminal the line is read through GNU readline (or libedit): the arrow keys edit the line
and walk the history, Tab completes the words the grammar knows, and the history is kept across
sessions in ``~/.adverbs_history``, shared with ``adverbs repl`` (``$ADVERBS_HISTORY`` names
another file; an empty value keeps none). Without a terminal (piped
or redirected input, as in a scripted session) no prompt is written, nothing is echoed, and the
end of input is an ordinary return value, so the same code serves a person and a script.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path
from typing import IO, Iterable

from adverbs.history import HISTORY_LENGTH, history_path, load_history, save_history


def _isatty(stream: IO[str]) -> bool:
    try:
        return stream.isatty()
    except (AttributeError, ValueError):
        return False


class LineReader:
    """Reads lines from a person, with history and editing when a terminal is attached.

    Parameters
    ----------
    stdin, stdout : text streams, optional
        Where lines come from and prompts go (``sys.stdin`` and ``sys.stdout`` by default).
    words : iterable of str
        Words offered by Tab completion in a terminal (the grammar's words and the commands).
    history_path : path, optional
        The history file in a terminal; ``None`` uses :func:`adverbs.history.history_path`.

    Notes
    -----
    Readline is loaded only when both ends are a terminal, because ``input`` uses it only then;
    a pipe is read with ``readline()`` so that a prompt never lands in a script's output.
    """

    def __init__(
        self,
        stdin: IO[str] | None = None,
        stdout: IO[str] | None = None,
        words: Iterable[str] = (),
        history_path: str | os.PathLike[str] | None = None,
    ) -> None:
        self.stdin = stdin if stdin is not None else sys.stdin
        self.stdout = stdout if stdout is not None else sys.stdout
        self.words = sorted(set(words))
        self.history_path = Path(history_path) if history_path else None
        self.interactive = (
            self.stdin is sys.stdin
            and self.stdout is sys.stdout
            and _isatty(self.stdin)
            and _isatty(self.stdout)
        )
        self._readline = None
        if self.interactive:
            self._readline = _setup_readline(self.words, self.history_file)

    @property
    def history_file(self) -> Path | None:
        return self.history_path if self.history_path is not None else history_path()

    def read(self, prompt: str = "> ") -> str | None:
        """Return the next line without its line ending, or ``None`` at the end of input.

        Ctrl-C raises ``KeyboardInterrupt`` as usual; Ctrl-D in a terminal is the end of input.
        """
        if self.interactive:
            try:
                line = input(prompt)
            except EOFError:
                self.stdout.write("\n")
                self.stdout.flush()
                return None
            self._save_history()
            return line
        line = self.stdin.readline()
        if not line:
            return None
        return line.rstrip("\r\n")

    def _save_history(self) -> None:
        if self._readline is not None:
            save_history(self._readline, self.history_file)


def _setup_readline(words: list[str], history_file: Path | None):
    try:
        import readline
    except ImportError:
        return None
    readline.set_history_length(HISTORY_LENGTH)
    load_history(readline, history_file)

    def complete(text: str, state: int) -> str | None:
        matches = [w + " " for w in words if w.startswith(text.lower())]
        return matches[state] if state < len(matches) else None

    readline.set_completer(complete)
    readline.set_completer_delims(" \t\n,!?.")
    if "libedit" in (readline.__doc__ or ""):
        readline.parse_and_bind("bind ^I rl_complete")
    else:
        readline.parse_and_bind("tab: complete")
    return readline
