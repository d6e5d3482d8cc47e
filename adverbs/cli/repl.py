"""``adverbs repl``: an interactive prompt for adverb phrases.

A line is either a phrase, answered as ``adverbs parse`` answers it, or a command starting with
``:`` (``:help`` lists them; a command name alone on a line, such as ``quit``, works too when it
is not a word of the lexicon). On a terminal the prompt has line editing, history (kept in
``~/.adverbs_history``, or the file named by ``ADVERBS_HISTORY``; an empty value keeps none) and
tab completion of lexicon words, multiword entries included. The last phrase accepted is the
context of the next, as in a conversation: "once more", "half way back" or "a bit less" refer
to it (the answer then says so); ``:after PHRASE`` sets the context, ``:after off`` clears it,
``:after`` shows it. With piped input there is no
prompt and no banner, so a session can be scripted: every line of input gives exactly its
answer on standard output (a line that is not UTF-8 an error naming it).

New commands plug in through :meth:`PhraseShell.register_command`::

    def apply(shell, argument):
        return f"applied {argument!r}"

    PhraseShell.register_command("apply", apply, usage=":apply PHRASE at TAU",
                                 summary="apply a phrase to a skill parameter")
"""

from __future__ import annotations

import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TextIO

from adverbs import AdverbError, load_grammar
from adverbs.console import printing
from adverbs.console.lines import LineReader, UndecodableLineError

PROMPT = "adverbs> "


@dataclass(frozen=True)
class Command:
    """A REPL command: ``function(shell, argument) -> str`` plus its help."""

    name: str
    function: Callable[[PhraseShell, str], str]
    usage: str
    summary: str


def lexicon_phrases(grammar) -> list[str]:
    """Every lexicon entry of ``grammar`` as the words a user types (lower case)."""
    phrases = {" ".join(entry.words).lower() for entry in grammar.lexicon}
    return sorted(phrases)


def complete(line_before_cursor: str, entries: Sequence[str], commands: Sequence[str]) -> list[str]:
    """Completions for the word being typed at the end of ``line_before_cursor``.

    A command name is completed after a leading ``:``. Inside a phrase, a multiword entry is
    completed as a whole from wherever the user is in it: after "much more to th" the
    completion of "th" is "the left". Matching ignores case.
    """
    stripped = line_before_cursor.lstrip()
    if stripped.startswith(":") and " " not in stripped:
        prefix = stripped[1:].lower()
        return sorted(":" + name for name in commands if name.startswith(prefix))
    words = line_before_cursor.lower().split(" ")
    current, typed = words[-1], [w for w in words[:-1] if w]
    complete_entries = set(entries)
    found: dict[str, int] = {}
    inside_an_entry = False
    for entry in entries:
        entry_words = entry.split()
        for done in range(len(entry_words)):
            if done > len(typed) or (done and typed[-done:] != entry_words[:done]):
                continue
            if entry_words[done].startswith(current):
                rest = " ".join(entry_words[done:])
                found[rest] = max(found.get(rest, 0), done)
                if done and " ".join(entry_words[:done]) not in complete_entries:
                    inside_an_entry = True
    # Half a multiword entry ("to the") can only go on as that entry.
    return sorted(text for text, done in found.items() if done or not inside_an_entry)


class PhraseShell:
    """The read-answer loop over one grammar.

    Parameters
    ----------
    grammar : Grammar
        The grammar phrases are parsed with (``:load`` replaces it).
    grammar_spec : str
        How the grammar was named on the command line, shown by ``:grammar``.
    extras : list of str
        Extra axis files loaded over the grammar.
    stdin, stdout : text streams, optional
        Where lines come from and answers go (default: the process's).
    interactive : bool, optional
        Whether to show a prompt and use readline; by default, when ``stdin`` is a terminal.
    grounding : AdverbGrounding, optional
        The grounding ``:apply`` uses (``:model`` replaces it).
    """

    commands: dict[str, Command] = {}

    def __init__(
        self,
        grammar,
        *,
        grammar_spec: str | None = None,
        extras: Sequence[str] = (),
        stdin: TextIO | None = None,
        stdout: TextIO | None = None,
        interactive: bool | None = None,
        grounding=None,
        model_path: str | None = None,
    ):
        self.grammar = grammar
        self.grammar_spec = grammar_spec or grammar.name
        self.extras = list(extras)
        self.stdin = stdin if stdin is not None else sys.stdin
        self.stdout = stdout if stdout is not None else sys.stdout
        self.interactive = self.stdin.isatty() if interactive is None else interactive
        self.show_derivation = True
        self.as_json = False
        self.finished = False
        self.grounding = grounding
        self.model_path = model_path
        self.previous = None
        self._entries = lexicon_phrases(grammar)

    @classmethod
    def register_command(
        cls,
        name: str,
        function: Callable[[PhraseShell, str], str],
        *,
        usage: str | None = None,
        summary: str = "",
    ) -> None:
        """Add (or replace) the command ``:name`` (on a subclass, for that subclass only)."""
        if "commands" not in cls.__dict__:
            cls.commands = dict(cls.commands)
        cls.commands[name] = Command(name, function, usage or f":{name}", summary)

    # The loop -------------------------------------------------------------------------------

    def run(self) -> int:
        """Answer lines until ``:quit`` or end of input; return the exit status (0)."""
        reader = self.line_reader()
        if self.interactive:
            self._write(
                f"{printing.format_grammar_line(self.grammar)}\n"
                "Type a phrase, or :help for the commands."
            )
        while not self.finished:
            try:
                line = reader.read(PROMPT)
            except KeyboardInterrupt:
                # Ctrl-C drops the line being typed, as in a shell; Ctrl-D or :quit leaves.
                self._write("")
                continue
            except UndecodableLineError as error:
                self._write(f"error: {error.message}; the line is skipped")
                continue
            if line is None:
                break
            answer = self.handle(line)
            if answer:
                self._write(answer)
        return 0

    def line_reader(self) -> LineReader:
        """The reader of this session's lines: the shared prompt, completing lexicon words."""
        # readline replaces only the word being typed (words end at spaces only), so a
        # multiword completion such as "the left" for "th" finishes the whole entry.
        return LineReader(
            self.stdin,
            self.stdout,
            completion=self._complete,
            delimiters=" \t\n",
            interactive=self.interactive,
        )

    def _complete(self, text: str, line_before_cursor: str) -> list[str]:
        return complete(line_before_cursor, self._entries, list(self.commands))

    def handle(self, line: str) -> str:
        """The answer to one input line (a phrase or a ``:command``)."""
        text = line.strip()
        if not text:
            return ""
        if text.lower() in self.commands and text.lower() not in self._entries:
            text = ":" + text
        if text.startswith(":"):
            name, _, argument = text[1:].partition(" ")
            command = self.commands.get(name.lower())
            if command is None:
                return f"unknown command ':{name}'; :help lists the commands"
            try:
                return command.function(self, argument.strip())
            except AdverbError as error:
                return f"error: {error}"
        reading, answer, _accepted = printing.answer_reading(
            self.grammar,
            line,
            as_json=self.as_json,
            show_derivation=self.show_derivation,
            previous=self.previous,
            context_when_used=True,
        )
        if reading is not None:
            self.previous = reading
        return answer

    def _write(self, text: str) -> None:
        print(text, file=self.stdout, flush=True)

    # Grammar switching ------------------------------------------------------------------------

    def use_grammar(self, spec: str, extras: Sequence[str] = ()) -> None:
        """Replace the grammar; on an error the old grammar stays."""
        grammar = printing.load_with_extras(load_grammar, spec, list(extras))
        self.grammar, self.grammar_spec, self.extras = grammar, spec, list(extras)
        self._entries = lexicon_phrases(grammar)
        self.previous = None

    def use_grounding(self, path: str) -> None:
        """Load the grounding saved at ``path`` for ``:apply``; it must fit the grammar's axes."""
        from adverbs.grounding.estimator import load_grounding

        self.grounding = load_grounding(path, grammar=self.grammar)
        self.model_path = path


from adverbs.cli.repl_commands import BUILT_IN  # noqa: E402  (they take a PhraseShell)

for _name, _function, _usage, _summary in BUILT_IN:
    PhraseShell.register_command(_name, _function, usage=_usage, summary=_summary)
PhraseShell.register_command("exit", BUILT_IN[-1][1], usage=":exit", summary="leave, as :quit does")
del _name, _function, _usage, _summary
