"""A teaching session step by step, for any front end: the terminal loop of ``adverbs teach``
(:mod:`adverbs.skills.human.teach`) or another (a web page).

A :class:`TeachingSession` holds the session folder's lock from its creation to
:meth:`~TeachingSession.close`. :meth:`~TeachingSession.next_execution` gives the execution to
ask about (executing the task parameter in hand, drawing and recording it); each line the
person says goes to :meth:`~TeachingSession.tell`, which reads it as a session word or a phrase
of the grammar, records it in the transcript and, for a phrase, moves to the search's next
execution (:func:`make_search`: by default the posterior search, every phrase so far evidence
about the target, :mod:`adverbs.skills.searchers.posterior`; ``update="asg"`` is the paper's
``τ_{t+1} = τ_t + Λ(l, τ_t)``, clipped into the task space); :meth:`~TeachingSession.finish`
records how the session ended.

*A conversation.* Each phrase is said after the last one accepted
(:class:`~adverbs.parsing.reading.Utterance`): "once more", "half way back", "a bit less" read
against it, in the session as in the search; the transcript records it. A phrase that measures an
axis ("4 cm to the right") steps by that amount along the coordinate the task maps the axis onto,
with the paper's update and its variants (:mod:`adverbs.skills.searchers.adverb`).

*Continuing.* When the folder holds a session this one may continue
(:meth:`adverbs.skills.human.transcript.Transcript.open`), the accepted phrases are told to the
search again in order, which rebuilds its state (the halving update's shrunk axes) and checks
that the grounding still gives the steps recorded; then the last execution is asked about again
if nobody corrected it, or the step last said is executed.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass
from pathlib import Path
from typing import IO, Any

import numpy as np

from adverbs import AdverbError, Utterance
from adverbs.console.lines import UndecodableLineError
from adverbs.skills.core.measures import axis_coordinates
from adverbs.skills.core.protocols import Outcome, Task
from adverbs.skills.human.answers import error_record, interpret, reading_record
from adverbs.skills.human.pictures import Pictures
from adverbs.skills.human.transcript import Transcript, TranscriptError
from adverbs.skills.searchers.adverb import UPDATES, AdverbSearch

__all__ = ["TeachingSession", "Reply", "TEACH_UPDATES", "make_search"]

TEACH_UPDATES = ("posterior",) + UPDATES
"""How a phrase becomes the next execution: ``"posterior"`` (the default, the experiments'
best, learned from the pairs the grounding was fitted on) or one of
:data:`adverbs.skills.searchers.adverb.UPDATES` (``"asg"`` is the paper's)."""


def make_search(update: str, grounding, grammar, space, start, coordinates=None):
    """The search that turns each phrase into the next execution (see :data:`TEACH_UPDATES`);
    ``coordinates`` are where amounts step
    (:func:`adverbs.skills.core.measures.axis_coordinates`)."""
    if update not in TEACH_UPDATES:
        raise ValueError(f"unknown update {update!r}; known updates: {', '.join(TEACH_UPDATES)}")
    if update == "posterior":
        from adverbs.skills.searchers.levels import fit_level_model
        from adverbs.skills.searchers.posterior import PosteriorSearch

        return PosteriorSearch(
            fit_level_model(grounding, space), grammar, space, start, coordinates=coordinates
        )
    return AdverbSearch(grounding, grammar, start, update=update, coordinates=coordinates)


def _floats(values) -> list[float]:
    return [float(v) for v in np.asarray(values, dtype=float).ravel()]


@dataclass(frozen=True)
class Reply:
    """What one line told to a session did.

    ``kind`` is ``"phrase"`` (``reading`` and ``step`` set: the search moved by ``step``),
    ``"rejected"`` (``error`` set) or a session word: ``"good"``, ``"quit"``, ``"help"``,
    ``"same"``. Only a phrase or a rejected line is recorded.
    """

    kind: str
    text: str
    reading: Any = None
    error: AdverbError | None = None
    step: np.ndarray | None = None


class TeachingSession:
    """One teaching session in ``out``, new or continued (see the module docstring).

    Raises
    ------
    TranscriptError, adverbs.skills.storage.file_lock.FileLockedError
        From :meth:`Transcript.open`, or when a continued session's steps are not those the
        grounding gives.
    """

    def __init__(
        self,
        task: Task,
        grammar,
        grounding,
        out: str | Path,
        target: np.ndarray | None,
        start: np.ndarray,
        header: dict[str, Any] | None = None,
        pictures: bool = True,
        update: str = "posterior",
        stderr: IO[str] | None = None,
    ):
        self.task, self.grammar, self.target = task, grammar, target
        self.out = Path(out)
        space = task.task_space
        self.tau = space.check(start)
        self.search = make_search(
            update, grounding, grammar, space, self.tau, axis_coordinates(task, grammar)
        )
        self.previous: Any = None
        self.skill = task.make_skill()
        self.drawer = Pictures(
            task, self.out, enabled=pictures, stderr=stderr if stderr is not None else sys.stderr
        )
        self.transcript = Transcript.open(
            self.out,
            {
                "task": task.name,
                "grammar": grammar.name,
                "axes": list(grammar.axes),
                "task_space": {
                    "names": list(space.names),
                    "low": _floats(space.low),
                    "high": _floats(space.high),
                    "units": list(space.units),
                },
                "target": None if target is None else _floats(target),
                "start": _floats(start),
                "update": update,
                **(header or {}),
            },
        )
        self.pending: dict[str, Any] | None = None
        try:
            if self.transcript.steps:
                self._replay()
        except BaseException:
            self.close()
            raise

    def __enter__(self) -> TeachingSession:
        return self

    def __exit__(self, *exc_info) -> None:
        self.close()

    def close(self) -> None:
        """Release the session folder's lock."""
        self.transcript.close()

    @property
    def corrections(self) -> int:
        return self.transcript.document["corrections"]

    def _replay(self) -> None:
        space = self.task.task_space
        for step in self.transcript.steps:
            accepted = [p for p in step["phrases"] if p.get("accepted")]
            if not accepted:
                continue
            phrase = accepted[-1]
            said = Utterance(phrase["text"], previous=self.previous)
            self.search.tell(np.asarray(step["tau"], dtype=float)[None, :], [said])
            self.previous = self.grammar.parse(said)
            again = space.clip(self.search.mean)
            if not np.allclose(again, phrase["next_tau"], rtol=0, atol=1e-9):
                raise TranscriptError(
                    f"{self.transcript.path}: for {phrase['text']!r} at execution "
                    f"{step['execution']} the grounding now steps to {_floats(again)}, the "
                    f"session went to {phrase['next_tau']}: it was taught with another "
                    f"grounding; rerun with its --model, or choose another --out"
                )
        last = self.transcript.steps[-1]
        if last["verdict"] == "corrected":
            self.tau = np.asarray(last["phrases"][-1]["next_tau"], dtype=float)
        else:
            self.tau = np.asarray(last["tau"], dtype=float)
            self.pending = last

    def next_execution(self) -> tuple[dict[str, Any], bool]:
        """The execution to ask about, as the transcript holds it, and whether it is one shown
        before (the last execution of a continued session that nobody corrected)."""
        if self.pending is not None:
            step, self.pending = self.pending, None
            return step, True
        index = len(self.transcript.steps)
        previous = None
        if self.transcript.steps:  # drawn faded beside this execution
            last = self.transcript.steps[-1]
            previous = Outcome(
                np.asarray(last["tau"], dtype=float), np.asarray(last["result"], dtype=float)
            )
        outcome = self.skill.execute(self.tau)
        error = converged = None
        if self.target is not None:
            error = float(self.task.error(outcome.result, self.target))
            converged = bool(self.task.converged(outcome.result, self.target))
        picture = self.drawer.execution(
            outcome, self.target, f"step-{index:02d}", title=f"execution {index}", previous=previous
        )
        self.transcript.execution(
            {
                "execution": index,
                "tau": _floats(outcome.tau),
                "result": _floats(outcome.result),
                "summary": self.drawer.describe(outcome),
                "picture": None if picture is None else picture.name,
                "error": error,
                "converged": converged,
            }
        )
        return self.transcript.steps[-1], False

    def tell(self, text: str) -> Reply:
        """Take one line the person said about the latest execution (after the last phrase
        accepted)."""
        said = Utterance(text, previous=self.previous)
        answer = interpret(said, self.grammar)
        if answer.error is not None:
            self.transcript.phrase(
                {"text": text, "accepted": False, "error": error_record(answer.error)}
            )
            return Reply("rejected", text, error=answer.error)
        if answer.kind != "phrase":
            return Reply(answer.kind, text)
        space = self.task.task_space
        self.search.tell(self.tau[None, :], [said])
        next_tau = space.clip(self.search.mean)
        step = next_tau - self.tau
        record = {"text": text, "accepted": True, **reading_record(answer.reading)}
        if answer.reading.used_context:
            record["after"] = self.previous.phrase
        self.transcript.phrase(
            {**record, "delta_tau": _floats(step), "next_tau": _floats(next_tau)}
        )
        self.tau = next_tau
        self.previous = answer.reading
        return Reply("phrase", text, reading=answer.reading, step=step)

    def refuse(self, error: UndecodableLineError) -> None:
        """Record a line that could not be read (not UTF-8), shown as its ``\\\\xNN`` text."""
        self.transcript.phrase(
            {
                "text": error.text,
                "accepted": False,
                "error": {
                    "kind": type(error).__name__,
                    "message": error.message,
                    "column": error.column,
                },
            }
        )

    def finish(self, status: str) -> None:
        """Record how the session (this run of it) ended."""
        self.transcript.finish(status)
