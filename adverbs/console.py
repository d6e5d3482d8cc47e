"""Reading a person's lines, in a terminal or from a pipe: the one prompt of every command.

``adverbs repl`` and the prompts of ``adverbs teach`` and ``adverbs label`` read through
:class:`LineReader`. In a terminal the line is read through GNU readline (or libedit): the arrow
keys edit the line and walk the history, Tab completes, and the history is kept across sessions
in ``~/.adverbs_history`` (:mod:`adverbs.history`; ``$ADVERBS_HISTORY`` names another file, an
empty value keeps none), saved after every line so that an interrupted session keeps it.
Without a terminal (piped or redirected input, as in a scripted session) no prompt is written,
nothing is echoed, and the end of input is an ordinary return value, so the same code serves a
person and a script.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path
from typing import IO, Callable, Iterable

from adverbs.history import HISTORY_LENGTH, history_path, load_history, save_history

__all__ = ["LineReader", "is_terminal", "prefix_completion", "setup_readline"]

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
        The history file in a terminal; ``None`` uses :func:`adverbs.history.history_path`.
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
            interactive = (self.stdin is sys.stdin and self.stdout is sys.stdout
                           and is_terminal(self.stdin) and is_terminal(self.stdout))
        self.interactive = interactive
        self._readline = None
        if self.interactive:
            self._readline = setup_readline(completion or prefix_completion(self.words),
                                            delimiters, self.history_file)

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
