"""The built-in commands of ``adverbs repl`` (:mod:`adverbs.cli.repl`): each a function
``(shell, argument) -> str`` with its usage and summary."""

from __future__ import annotations

import json

from adverbs import AdverbError
from adverbs.console import printing


def _on_off(argument: str, current: bool, what: str) -> bool:
    word = argument.lower()
    if word in ("", "toggle"):
        return not current
    if word in ("on", "yes", "true", "1"):
        return True
    if word in ("off", "no", "false", "0"):
        return False
    raise ValueError(f"{what}: expected 'on' or 'off', got {argument!r}")


def _help(shell, argument: str) -> str:
    if argument:
        command = shell.commands.get(argument.lstrip(":").lower())
        if command is None:
            return f"unknown command ':{argument.lstrip(':')}'; :help lists the commands"
        return f"{command.usage}\n  {command.summary}"
    width = max(len(c.usage) for c in shell.commands.values())
    lines = ["Type an adverb phrase to see its derivation, meaning and vectors.", "Commands:"]
    lines += [f"  {c.usage.ljust(width)}  {c.summary}" for c in shell.commands.values()]
    return "\n".join(lines)


def _quit(shell, argument: str) -> str:
    shell.finished = True
    return ""


def _axes(shell, argument: str) -> str:
    return printing.format_axes(shell.grammar)


def _lexicon(shell, argument: str) -> str:
    return printing.format_lexicon(shell.grammar, only=argument or None)


def _derivations(shell, argument: str) -> str:
    try:
        shell.show_derivation = _on_off(argument, shell.show_derivation, ":derivations")
    except ValueError as error:
        return str(error)
    return f"derivations {'on' if shell.show_derivation else 'off'}"


def _json(shell, argument: str) -> str:
    try:
        shell.as_json = _on_off(argument, shell.as_json, ":json")
    except ValueError as error:
        return str(error)
    return json.dumps({"json": shell.as_json}) if shell.as_json else "json off"


def _load(shell, argument: str) -> str:
    if not argument:
        return "usage: :load NAME|PATH"
    shell.use_grammar(argument)
    return f"loaded {printing.format_grammar_line(shell.grammar)}"


def _extend(shell, argument: str) -> str:
    if not argument:
        return "usage: :extend PATH"
    shell.use_grammar(shell.grammar_spec, [*shell.extras, argument])
    return f"loaded {printing.format_grammar_line(shell.grammar)}"


def _after(shell, argument: str) -> str:
    if not argument:
        if shell.previous is None:
            return "no last correction: the next phrase is read on its own"
        return f"after: {shell.previous.phrase} ({shell.previous.meaning})"
    if argument.lower() in ("off", "none", "clear"):
        shell.previous = None
        return "no last correction: the next phrase is read on its own"
    shell.previous = shell.grammar.parse(argument)
    return f"after: {shell.previous.phrase} ({shell.previous.meaning})"


def _grammar(shell, argument: str) -> str:
    text = printing.format_grammar_line(shell.grammar)
    extras = "".join(f"\n  extra axis file: {path}" for path in shell.extras)
    return f"{text}\n  loaded from: {shell.grammar_spec}{extras}"


def _describe_grounding(shell) -> str:
    grounding = shell.grounding
    regressor = grounding.regressor
    name = regressor if isinstance(regressor, str) else type(regressor).__name__
    text = f"grounding {shell.model_path}: {name} over the axes {', '.join(grounding.axes)}"
    if grounding.low is not None and grounding.high is not None:
        box = " × ".join(f"[{lo:g}, {hi:g}]" for lo, hi in zip(grounding.low, grounding.high))
        text += f"; steps stay inside {box}"
    return text


def _model(shell, argument: str) -> str:
    if argument:
        shell.use_grounding(argument)
        return f"loaded {_describe_grounding(shell)}"
    if shell.grounding is None:
        return "no grounding loaded; usage: :model FILE (a grounding saved by 'adverbs fit')"
    return _describe_grounding(shell)


def _apply(shell, argument: str) -> str:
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
        reading = shell.grammar.parse(phrase, shell.previous)
    except AdverbError as error:
        return printing.format_error(phrase, error)
    step = grounding.step(tau, reading.vector)
    moved = ", ".join(f"{t + d:.4g}" for t, d in zip(tau, step))
    return (
        f"{reading.meaning} at τ = [{', '.join(f'{t:.4g}' for t in tau)}]: "
        f"δτ = [{', '.join(f'{d:+.4g}' for d in step)}], τ' = [{moved}]"
    )


BUILT_IN = [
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
    (
        "after",
        _after,
        ":after [PHRASE|off]",
        "show, set or clear the last correction ('once more', 'a bit less' refer to it)",
    ),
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
]
"""``(name, function, usage, summary)`` of each command, ``quit`` last."""
