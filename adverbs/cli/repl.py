"""``adverbs repl``: an interactive prompt for adverb phrases.

A line is either a phrase, answered as ``adverbs parse`` answers it, or a command starting with
``:`` (``:help`` lists them; a command name alone on a line, such as ``quit``, works too when it
is not a word of the lexicon). On a terminal the prompt has line editing, history (kept in
``~/.adverbs_history``, or the file named by ``ADVERBS_HISTORY``; an empty value keeps none) and
tab completion of lexicon words, multiword entries included. With piped input there is no
prompt and no banner, so a session can be scripted: every line of input gives exactly its
answer on standard output (a line that is not UTF-8 an error naming it).

New commands plug in through :meth:`PhraseShell.register_command`::

    def apply(shell, argument):
        return f"applied {argument!r}"

    PhraseShell.register_command("apply", apply, usage=":apply PHRASE at TAU",
                                 summary="apply a phrase to a skill parameter")
"""

from __future__ import annotations

import json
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
        answer, _accepted = printing.answer_phrase(
            self.grammar, line, as_json=self.as_json, show_derivation=self.show_derivation
        )
        return answer

    def _write(self, text: str) -> None:
        print(text, file=self.stdout, flush=True)

    # Grammar switching ------------------------------------------------------------------------

    def use_grammar(self, spec: str, extras: Sequence[str] = ()) -> None:
        """Replace the grammar; on an error the old grammar stays."""
        grammar = printing.load_with_extras(load_grammar, spec, list(extras))
        self.grammar, self.grammar_spec, self.extras = grammar, spec, list(extras)
        self._entries = lexicon_phrases(grammar)

    def use_grounding(self, path: str) -> None:
        """Load the grounding saved at ``path`` for ``:apply``; it must fit the grammar's axes."""
        from adverbs.grounding.estimator import load_grounding

        self.grounding = load_grounding(path, grammar=self.grammar)
        self.model_path = path


def _on_off(argument: str, current: bool, what: str) -> bool:
    word = argument.lower()
    if word in ("", "toggle"):
        return not current
    if word in ("on", "yes", "true", "1"):
        return True
    if word in ("off", "no", "false", "0"):
        return False
    raise ValueError(f"{what}: expected 'on' or 'off', got {argument!r}")


def _help(shell: PhraseShell, argument: str) -> str:
    if argument:
        command = shell.commands.get(argument.lstrip(":").lower())
        if command is None:
            return f"unknown command ':{argument.lstrip(':')}'; :help lists the commands"
        return f"{command.usage}\n  {command.summary}"
    width = max(len(c.usage) for c in shell.commands.values())
    lines = ["Type an adverb phrase to see its derivation, meaning and vectors.", "Commands:"]
    lines += [f"  {c.usage.ljust(width)}  {c.summary}" for c in shell.commands.values()]
    return "\n".join(lines)


def _quit(shell: PhraseShell, argument: str) -> str:
    shell.finished = True
    return ""


def _axes(shell: PhraseShell, argument: str) -> str:
    return printing.format_axes(shell.grammar)


def _lexicon(shell: PhraseShell, argument: str) -> str:
    return printing.format_lexicon(shell.grammar, only=argument or None)


def _derivations(shell: PhraseShell, argument: str) -> str:
    try:
        shell.show_derivation = _on_off(argument, shell.show_derivation, ":derivations")
    except ValueError as error:
        return str(error)
    return f"derivations {'on' if shell.show_derivation else 'off'}"


def _json(shell: PhraseShell, argument: str) -> str:
    try:
        shell.as_json = _on_off(argument, shell.as_json, ":json")
    except ValueError as error:
        return str(error)
    return json.dumps({"json": shell.as_json}) if shell.as_json else "json off"


def _load(shell: PhraseShell, argument: str) -> str:
    if not argument:
        return "usage: :load NAME|PATH"
    shell.use_grammar(argument)
    return f"loaded {printing.format_grammar_line(shell.grammar)}"


def _extend(shell: PhraseShell, argument: str) -> str:
    if not argument:
        return "usage: :extend PATH"
    shell.use_grammar(shell.grammar_spec, [*shell.extras, argument])
    return f"loaded {printing.format_grammar_line(shell.grammar)}"


def _grammar(shell: PhraseShell, argument: str) -> str:
    text = printing.format_grammar_line(shell.grammar)
    extras = "".join(f"\n  extra axis file: {path}" for path in shell.extras)
    return f"{text}\n  loaded from: {shell.grammar_spec}{extras}"


def _describe_grounding(shell: PhraseShell) -> str:
    grounding = shell.grounding
    regressor = grounding.regressor
    name = regressor if isinstance(regressor, str) else type(regressor).__name__
    text = f"grounding {shell.model_path}: {name} over the axes {', '.join(grounding.axes)}"
    if grounding.low is not None and grounding.high is not None:
        box = " × ".join(f"[{lo:g}, {hi:g}]" for lo, hi in zip(grounding.low, grounding.high))
        text += f"; steps stay inside {box}"
    return text


def _model(shell: PhraseShell, argument: str) -> str:
    if argument:
        shell.use_grounding(argument)
        return f"loaded {_describe_grounding(shell)}"
    if shell.grounding is None:
        return "no grounding loaded; usage: :model FILE (a grounding saved by 'adverbs fit')"
    return _describe_grounding(shell)


def _apply(shell: PhraseShell, argument: str) -> str:
    phrase, at, where = argument.rpartition(" at ")
    if not at or not phrase.strip() or not where.strip():
        return "usage: :apply PHRASE at TAU, e.g. ':apply a little higher at 2.5, 3'"
    grounding = shell.grounding
    if grounding is None:
        return "no grounding loaded: start with 'adverbs repl --model FILE' or use :model FILE"
    if tuple(grounding.axes) != tuple(shell.grammar.axes):
        return (
            f"the grounding was fitted for the axes {', '.join(grounding.axes)}, the "
            f"grammar has {', '.join(shell.grammar.axes)}; :load its grammar or :model "
            f"another file"
        )
    try:
        tau = [
            float(v) for v in where.replace("[", " ").replace("]", " ").replace(",", " ").split()
        ]
    except ValueError:
        return f"TAU must be numbers, got {where.strip()!r}"
    if len(tau) != grounding.n_tau_:
        return f"TAU needs {grounding.n_tau_} numbers, got {len(tau)}"
    if grounding.low is not None and grounding.high is not None:
        for index, (value, lo, hi) in enumerate(zip(tau, grounding.low, grounding.high), 1):
            if not lo <= value <= hi:
                return f"TAU's coordinate {index} = {value:g} lies outside [{lo:g}, {hi:g}]"
    phrase = phrase.strip()
    try:
        reading = shell.grammar.parse(phrase)
    except AdverbError as error:
        return printing.format_error(phrase, error)
    step = grounding.step(tau, reading.vector)
    moved = ", ".join(f"{t + d:.4g}" for t, d in zip(tau, step))
    return (
        f"{reading.meaning} at τ = [{', '.join(f'{t:.4g}' for t in tau)}]: "
        f"δτ = [{', '.join(f'{d:+.4g}' for d in step)}], τ' = [{moved}]"
    )


for _name, _function, _usage, _summary in [
    ("help", _help, ":help [COMMAND]", "list the commands, or explain one"),
    ("axes", _axes, ":axes", "list the axes with their pole words"),
    (
        "lexicon",
        _lexicon,
        ":lexicon [WORD]",
        "list the lexicon entries (or those containing WORD) with category, meaning, file:line",
    ),
    ("derivations", _derivations, ":derivations [on|off]", "show or hide derivations"),
    ("json", _json, ":json [on|off]", "answer phrases with JSON objects, as 'parse --json'"),
    ("grammar", _grammar, ":grammar", "show the current grammar"),
    ("load", _load, ":load NAME|PATH", "switch to another grammar (by name or file)"),
    ("extend", _extend, ":extend PATH", "load an extra axis file over the current grammar"),
    (
        "model",
        _model,
        ":model [FILE]",
        "load a grounding saved by 'adverbs fit' (or show the one loaded)",
    ),
    (
        "apply",
        _apply,
        ":apply PHRASE at TAU",
        "show the step δτ the grounding gives for PHRASE at the task parameter TAU",
    ),
    ("quit", _quit, ":quit", "leave (end of input does too)"),
]:
    PhraseShell.register_command(_name, _function, usage=_usage, summary=_summary)
PhraseShell.register_command("exit", _quit, usage=":exit", summary="leave, as :quit does")
del _name, _function, _usage, _summary
