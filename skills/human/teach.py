"""Teaching a skill in words: the paper's loop with a person in it (Spiegel & Konidaris 2022, §3).

The skill executes ``τ_0``; the person sees the outcome beside the target and says how the next
execution should differ ("a little faster and much higher"); the phrase goes through the
grammar, the adverb search (:class:`adverbs.skills.searchers.adverb.AdverbSearch`, the experiments'
searcher) turns it into a step, by default the paper's ``τ_{t+1} = τ_t + Λ(l, τ_t)`` (clipped
into the task space), and the skill executes again, until the person says ``good`` or, when the
program knows the target, the task's own convergence test holds.

Every step is written to the transcript at once (``transcript.json`` in the session folder,
replaced atomically), so an interrupted session keeps everything said up to the interruption.

Transcript (JSON)::

    {"format": "adverbs-teach-transcript", "version": 1,
     "task": "ball-throw", "grammar": "ball-throw", "axes": ["speed", "height"],
     "task_space": {"names": [...], "low": [...], "high": [...], "units": [...]},
     "seed": 0, "target": [3.1, -5.0] or null, "target_source": "drawn" | "given" | "unknown",
     "start": [2.0, 3.0], "grounding": {"source": "file" | "simulated labels", ...},
     "update": "posterior" | "asg" | "halving" | "projected",
     "started_at": "...", "updated_at": "...",
     "status": "in progress" | "good" | "reached" | "quit" | "end of input"
               | "interrupted" | "step limit" | "failed",
     "corrections": 2,
     "steps": [
       {"execution": 0, "tau": [...], "result": [...], "summary": "...",
        "picture": "step-00.png" or null, "error": 0.31 or null, "converged": false or null,
        "phrases": [
          {"text": "fastr", "accepted": false,
           "error": {"kind": "UnknownWordError", "message": "...", "column": 1}},
          {"text": "a little faster", "accepted": true, "meaning": "1·faster",
           "raw": ["1", "0"], "vector": [0.333, 0.0], "delta_tau": [...], "next_tau": [...]}],
        "verdict": "corrected" | "good" | "reached" | "quit" | ...},
       ...]}

``steps[i].phrases`` lists every line the person typed about execution ``i`` in order, the
rejected ones included; the accepted phrase is the last one of a corrected step. ``"failed"``
is the status of a session ended by an error (a grounding that cannot predict, a skill that
cannot execute); the error itself goes to the caller.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass, field
from datetime import datetime, timezone
from pathlib import Path
from typing import IO, Any

import numpy as np

from adverbs.atomic import write_json
from adverbs.console import LineReader
from adverbs.skills.core import Task
from adverbs.skills.human.answers import (
    error_record, example_phrases, explain, interpret, reading_record,
)
from adverbs.skills.human.pictures import Pictures
from adverbs.skills.searchers.adverb import UPDATES, AdverbSearch

TEACH_UPDATES = ("posterior",) + UPDATES
"""How a phrase becomes the next execution: ``"posterior"`` (the default, the experiments'
best: :mod:`adverbs.skills.searchers.posterior`, learned from the grounding's own pairs) or one
of :data:`adverbs.skills.searchers.adverb.UPDATES` (``"asg"`` is the paper's)."""

TRANSCRIPT_FORMAT = "adverbs-teach-transcript"
TRANSCRIPT_VERSION = 1
ENDED_WELL = ("good", "reached")


def now() -> str:
    return datetime.now(timezone.utc).isoformat(timespec="seconds")


def _floats(values) -> list[float]:
    return [float(v) for v in np.asarray(values, dtype=float).ravel()]


@dataclass
class Transcript:
    """A teaching session as it happens, saved after every change.

    Parameters
    ----------
    path : path
        The JSON file, rewritten atomically by :meth:`save`.
    header : dict
        What the session is about (task, grammar, target, grounding, ...).
    """

    path: Path
    header: dict[str, Any]
    document: dict[str, Any] = field(init=False)

    def __post_init__(self) -> None:
        self.path = Path(self.path)
        self.document = {
            "format": TRANSCRIPT_FORMAT,
            "version": TRANSCRIPT_VERSION,
            **self.header,
            "started_at": now(),
            "updated_at": now(),
            "status": "in progress",
            "corrections": 0,
            "steps": [],
        }
        self.save()

    @property
    def steps(self) -> list[dict[str, Any]]:
        return self.document["steps"]

    def save(self) -> None:
        self.document["updated_at"] = now()
        write_json(self.path, self.document, indent=2, ensure_ascii=False)

    def execution(self, record: dict[str, Any]) -> None:
        self.steps.append({**record, "phrases": [], "verdict": None})
        self.save()

    def phrase(self, record: dict[str, Any]) -> None:
        self.steps[-1]["phrases"].append({**record, "at": now()})
        if record.get("accepted"):
            self.steps[-1]["verdict"] = "corrected"
            self.document["corrections"] += 1
        self.save()

    def finish(self, status: str) -> None:
        self.document["status"] = status
        if self.steps and self.steps[-1]["verdict"] is None:
            self.steps[-1]["verdict"] = status
        self.save()


def make_search(update: str, grounding, grammar, space, start):
    """The search that turns each phrase into the next execution (see :data:`TEACH_UPDATES`)."""
    if update not in TEACH_UPDATES:
        raise ValueError(f"unknown update {update!r}; known updates: {', '.join(TEACH_UPDATES)}")
    if update == "posterior":
        from adverbs.skills.searchers.levels import fit_level_model
        from adverbs.skills.searchers.posterior import PosteriorSearch

        return PosteriorSearch(fit_level_model(grounding, space), grammar, space, start)
    return AdverbSearch(grounding, grammar, start, update=update)


def help_text(grammar, knows_target: bool) -> str:
    """What the person can say, in two lines."""
    poles = "; ".join(f"{positive}/{negative}" for positive, negative in grammar.poles.values())
    examples = " or ".join(f"'{e}'" for e in example_phrases(grammar))
    verb = grammar.verbs[0] if grammar.verbs else "execution"
    first = (f"Say how the next {verb} should differ from this one ({poles}; 'a little' and "
             f"'much' set the degree)" + (f", e.g. {examples}." if examples else "."))
    ending = (" (the session also ends once the target counts as reached by the experiments' "
              "own test)") if knows_target else ""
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
        The session folder: ``transcript.json``, ``step-NN.png``, ``current.png``.
    target : array or None
        The task parameter the person aims at, drawn in the pictures; ``None`` when only the
        person knows it (then only ``good`` ends the session).
    start : array
        ``τ_0``.
    reader : LineReader
        Where the person's lines come from.
    max_steps : int
        Executions after which the session stops (status ``"step limit"``).
    update : {"posterior", "asg", "halving", "projected"}
        How a phrase becomes the next execution (:data:`TEACH_UPDATES`); ``"asg"`` is the
        paper's ``τ + Λ(l, τ)``, ``"posterior"`` the belief over the target learned from the
        pairs the grounding was fitted on.

    Returns
    -------
    status : str
        ``"good"``, ``"reached"``, ``"quit"``, ``"end of input"``, ``"interrupted"`` or
        ``"step limit"``.
    transcript : Transcript
    """
    stdout = stdout if stdout is not None else sys.stdout
    stderr = stderr if stderr is not None else sys.stderr
    out = Path(out)
    space = task.task_space
    tau = space.check(start)
    search = make_search(update, grounding, grammar, space, tau)
    skill = task.make_skill()
    drawer = Pictures(task.name, space, out, enabled=pictures, stderr=stderr)
    transcript = Transcript(out / "transcript.json", {
        "task": task.name,
        "grammar": grammar.name,
        "axes": list(grammar.axes),
        "task_space": {"names": list(space.names), "low": _floats(space.low),
                       "high": _floats(space.high), "units": list(space.units)},
        "target": None if target is None else _floats(target),
        "start": _floats(start),
        "update": update,
        **(header or {}),
    })

    def say(text: str = "") -> None:
        print(text, file=stdout, flush=True)

    say(help_text(grammar, target is not None))
    say(f"transcript: {transcript.path}")
    if pictures:
        say(f"pictures: {out / 'current.png'} always shows the latest execution")
    status = "step limit"
    try:
        for index in range(max_steps):
            outcome = skill.execute(tau)
            summary = drawer.describe(outcome)
            error = converged = None
            if target is not None:
                error = float(task.error(outcome.result, target))
                converged = bool(task.converged(outcome.result, target))
            picture = drawer.execution(outcome, target, f"step-{index:02d}",
                                       title=f"execution {index}")
            transcript.execution({
                "execution": index, "tau": _floats(outcome.tau), "result": _floats(outcome.result),
                "summary": summary, "picture": None if picture is None else picture.name,
                "error": error, "converged": converged,
            })
            line = f"execution {index}: {summary}"
            if target is not None:
                line += f" | target: {drawer.describe_target(target)} | error {error:.3g}"
            say(line)
            if picture is not None:
                say(f"  picture: {picture}")
            if converged:
                say(f"target reached after {transcript.document['corrections']} correction(s).")
                status = "reached"
                break
            verdict = _ask(grammar, reader, transcript, search, space, tau, target, say)
            if isinstance(verdict, str):
                status = verdict
                break
            tau = verdict
        else:
            say(f"stopped after {max_steps} executions (--max-steps).")
    except KeyboardInterrupt:
        status = "interrupted"
        say()
    except Exception:
        transcript.finish("failed")
        raise
    transcript.finish(status)
    if status == "good":
        say(f"good: taught in {transcript.document['corrections']} correction(s).")
    say(f"session {status}; transcript saved to {transcript.path}")
    return status, transcript


def _ask(grammar, reader, transcript, search, space, tau, target, say):
    """Read lines until one is a phrase (return the next τ) or ends the session (return why)."""
    while True:
        text = reader.read("phrase> ")
        if text is None:
            return "end of input"
        answer = interpret(text, grammar)
        if answer.kind in ("good", "quit"):
            return answer.kind
        if answer.kind == "help":
            say(help_text(grammar, target is not None))
            continue
        if answer.kind == "same":
            if text.strip():
                say("  say how it should change, or 'good' when it is right.")
            continue
        if answer.kind == "rejected":
            say(explain(text, answer.error))
            transcript.phrase({"text": text, "accepted": False,
                               "error": error_record(answer.error)})
            continue
        search.tell(tau[None, :], [text])
        next_tau = space.clip(search.mean)
        transcript.phrase({"text": text, "accepted": True, **reading_record(answer.reading),
                           "delta_tau": _floats(next_tau - tau), "next_tau": _floats(next_tau)})
        say(f"  {answer.reading.meaning}: δτ = [{', '.join(f'{d:+.3g}' for d in next_tau - tau)}]")
        return next_tau
