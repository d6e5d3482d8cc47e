"""Teaching a skill in words: the paper's loop with a person in it (Spiegel & Konidaris 2022, §3).

The skill executes ``τ_0``; the person sees the outcome beside the target and says how the next
execution should differ ("a little faster and much higher"); the phrase goes through the
grammar, the adverb search (:class:`adverbs.skills.searchers.adverb.AdverbSearch`, the experiments'
searcher) turns it into a step, by default the paper's ``τ_{t+1} = τ_t + Λ(l, τ_t)`` (clipped
into the task space), and the skill executes again, until the person says ``good`` or, when the
program knows the target, the task's own convergence test holds.

Every line typed and every execution is appended to the session's transcript at once
(``transcript.jsonl`` in the session folder, :mod:`adverbs.skills.human.transcript`), so an
interrupted session keeps everything said up to the interruption.

*Continuing a session.* A session folder that holds a session stopped otherwise than by
``good`` or the target (``quit``, the end of input, Ctrl-C, the step limit, a crash) is
continued when the command repeats its settings (task, seed, target, start, update, grounding;
:mod:`adverbs.skills.human.teaching` says how). A folder with a finished session, or one of
other settings, is refused with what to do instead; nothing in it is changed. ``max_steps``
counts the executions of one run.

This module is the terminal's loop over a :class:`~adverbs.skills.human.teaching.TeachingSession`;
another front end drives the same session object.
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from pathlib import Path
from typing import IO, Any

import numpy as np

from adverbs.console.lines import LineReader, UndecodableLineError
from adverbs.skills.core.protocols import Task
from adverbs.skills.human.answers import example_phrases, explain
from adverbs.skills.human.teaching import TeachingSession
from adverbs.skills.human.transcript import ENDED_WELL, Transcript

__all__ = ["teach", "run_session", "continuing", "help_text", "ENDED_WELL"]


def help_text(grammar, knows_target: bool) -> str:
    """What the person can say, in three lines."""
    poles = "; ".join(f"{positive}/{negative}" for positive, negative in grammar.poles.values())
    examples = " or ".join(f"'{e}'" for e in example_phrases(grammar))
    verb = grammar.verbs[0] if grammar.verbs else "execution"
    first = (
        f"Say how the next {verb} should differ from this one ({poles}; 'a little' and "
        f"'much' set the degree)" + (f", e.g. {examples}." if examples else ".")
    )
    units = getattr(grammar, "units", None)
    first += "\n'once more', 'half way back' and 'a bit less' refer to the last correction" + (
        f"; quantities are understood too (units: {units.describe()})." if units else "."
    )
    ending = (
        (" (the session also ends once the target counts as reached by the experiments' own test)")
        if knows_target
        else ""
    )
    return f"{first}\nType 'good' when it is right{ending}, 'quit' to stop, 'help' for this."


def teach(
    task: Task,
    grammar,
    grounding,
    out: str | Path,
    target: np.ndarray | None,
    start: np.ndarray,
    reader: LineReader,
    header: dict[str, Any] | None = None,
    pictures: bool = True,
    max_steps: int = 30,
    stdout: IO[str] | None = None,
    stderr: IO[str] | None = None,
    update: str = "posterior",
    hide_numbers: bool = False,
) -> tuple[str, Transcript]:
    """Run one teaching session and return its final status and transcript.

    Parameters
    ----------
    task : Task
        The skill and its convergence test.
    grammar : Grammar
        Every phrase goes through it.
    grounding : AdverbGrounding
        Turns a phrase vector at ``τ`` into a step ``δτ``.
    out : path
        The session folder: ``transcript.jsonl``, ``step-NN.png``, ``current.png``; a session
        there is continued (see the module docstring).
    target : array or None
        The task parameter the person aims at, drawn in the pictures; ``None`` when only the
        person knows it (then only ``good`` ends the session).
    start : array
        ``τ_0``.
    reader : LineReader
        Where the person's lines come from.
    max_steps : int
        Executions after which this run stops (status ``"step limit"``).
    hide_numbers : bool
        Show the pictures only: no summary, target or step in numbers.
    update : {"posterior", "asg", "halving", "projected"}
        How a phrase becomes the next execution
        (:data:`adverbs.skills.human.teaching.TEACH_UPDATES`); ``"asg"`` is the paper's
        ``τ + Λ(l, τ)``, ``"posterior"`` the belief over the target learned from the pairs the
        grounding was fitted on.

    Returns
    -------
    status : str
        ``"good"``, ``"reached"``, ``"quit"``, ``"end of input"``, ``"interrupted"`` or
        ``"step limit"``.
    transcript : Transcript
    """
    stdout = stdout if stdout is not None else sys.stdout
    stderr = stderr if stderr is not None else sys.stderr

    def say(text: str = "") -> None:
        print(text, file=stdout, flush=True)

    def drive(session: TeachingSession) -> str:
        return _loop(session, reader, max_steps, say, hide_numbers)

    settings = {"header": header, "pictures": pictures, "update": update, "stderr": stderr}
    return run_session(drive, task, grammar, grounding, out, target, start, **settings)


def run_session(
    drive: Callable[[TeachingSession], str], *args: Any, **kwargs: Any
) -> tuple[str, Transcript]:
    """Open a :class:`~adverbs.skills.human.teaching.TeachingSession` (``args`` and ``kwargs``
    are its own: the folder, the task, ...; a session there is continued), let a front end
    ``drive`` it until it ends, release the folder, and return how it ended and its transcript.

    The terminal's loop (:func:`teach`) and the web page
    (:func:`adverbs.skills.human.web.run.teach_on_the_web`) each drive a session so.
    """
    with TeachingSession(*args, **kwargs) as session:
        return drive(session), session.transcript


def continuing(session: TeachingSession) -> str:
    """What is said when a session goes on from its folder."""
    return (
        f"continuing the session in {session.out}: {len(session.transcript.steps)} "
        f"execution(s), {session.corrections} correction(s) so far"
    )


def _loop(
    session: TeachingSession, reader: LineReader, max_steps: int, say, hide_numbers: bool = False
) -> str:
    """Execute, show, ask, step, until the session ends; return how it ended."""
    out, target, transcript = session.out, session.target, session.transcript
    if transcript.resumed and transcript.steps:
        say(continuing(session))
    say(help_text(session.grammar, target is not None))
    say(f"transcript: {transcript.path}")
    if session.drawer.enabled:
        say(f"pictures: {out / 'current.png'} always shows the latest execution")
    status = "step limit"
    executed = 0
    try:
        while True:
            if session.pending is None and executed == max_steps:
                say(f"stopped after {max_steps} executions (--max-steps).")
                break
            step, again = session.next_execution()
            executed += not again
            line = f"execution {step['execution']}{' (again)' if again else ''}"
            if not hide_numbers:
                line += f": {step['summary']}"
            if target is not None and not hide_numbers:
                line += (
                    f" | target: {session.drawer.describe_target(target)} | error "
                    f"{step['error']:.3g}"
                )
            say(line)
            if step["picture"] is not None and session.drawer.enabled:
                say(f"  picture: {out / step['picture']}")
            if step["converged"]:
                say(f"target reached after {session.corrections} correction(s).")
                status = "reached"
                break
            ended = _ask(session, reader, say, hide_numbers)
            if ended:
                status = ended
                break
    except KeyboardInterrupt:
        status = "interrupted"
        say()
    except Exception:
        session.finish("failed")
        raise
    session.finish(status)
    if status == "good":
        say(f"good: taught in {session.corrections} correction(s).")
    say(f"session {status}; transcript saved to {transcript.path}")
    return status


def _ask(session: TeachingSession, reader: LineReader, say, hide_numbers: bool) -> str | None:
    """Read lines until one is a phrase (``None``: the session stepped) or ends the session
    (return why)."""
    while True:
        try:
            text = reader.read("phrase> ")
        except UndecodableLineError as error:
            say(f"  error: {error.message}; say it again in UTF-8")
            session.refuse(error)
            continue
        if text is None:
            return "end of input"
        reply = session.tell(text)
        if reply.kind in ("good", "quit"):
            return reply.kind
        if reply.kind == "help":
            say(help_text(session.grammar, session.target is not None))
        elif reply.kind in ("same", "undo"):
            if text.strip():
                say("  say how it should change, or 'good' when it is right.")
        elif reply.error is not None:
            say(explain(text, reply.error))
        else:
            assert reply.step is not None  # a phrase, which moved the search
            words = session.drawer.describe_step(reply.step)
            step = (
                ""
                if hide_numbers
                else (
                    f": δτ = [{', '.join(f'{d:+.3g}' for d in reply.step)}]"
                    + (f" ({words})" if words else "")
                )
            )
            say(f"  {reply.reading.meaning}{step}")
            return None
