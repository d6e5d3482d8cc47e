"""``adverbs teach --web``: the teaching loop of :mod:`adverbs.skills.human.teach` as a web page.

The page drives a :class:`~adverbs.skills.human.teaching.TeachingSession`, the one the terminal
drives: the same session folder, transcript, lock and continuation. It shows the latest
execution's picture (the execution beside the target) beside the previous one's, with their
summaries and the target in words unless numbers are hidden; the phrase typed is read by the
grammar as it is typed, after the last phrase accepted ("once more" reads against it), Enter
says it, and the skill executes the step; ``good`` (a button as
well as a word) ends the session, as does the target reached or the step limit.
"""

from __future__ import annotations

from typing import Any

from adverbs import Utterance
from adverbs.skills.human.teach import help_text
from adverbs.skills.human.teaching import TeachingSession
from adverbs.skills.human.web.app import Page, PageApp, check_phrase, rejection

__all__ = ["TeachPage", "TeachApp"]


class TeachPage(Page):
    """One teaching session on a page."""

    template = "teach.html"

    def __init__(
        self, session: TeachingSession, max_steps: int = 30, hide_numbers: bool = False
    ) -> None:
        super().__init__(session.grammar)
        self.session, self.max_steps, self.hide_numbers = session, max_steps, hide_numbers
        self.executed = 0
        self._execute()

    def _execute(self) -> None:
        """Execute what is in hand (or show the last execution again), or stop at the limit."""
        session = self.session
        if session.pending is None and self.executed == self.max_steps:
            self._finish("step limit", f"Stopped after {self.max_steps} executions.")
            return
        step, again = session.next_execution()
        self.executed += not again
        self.shown += 1
        if step["converged"]:
            self._finish("reached", f"Target reached after {session.corrections} correction(s).")

    def _finish(self, status: str, message: str) -> None:
        self.session.finish(status)
        self.status, self.message = status, message

    def _view(self, step: dict[str, Any] | None) -> dict[str, Any] | None:
        if step is None:
            return None
        picture = None
        if step.get("picture") and self.session.drawer.enabled:
            picture = self.offer(self.session.out / step["picture"])
        return {
            "execution": step["execution"],
            "picture": picture,
            "summary": None if self.hide_numbers else step["summary"],
        }

    def state(self) -> dict[str, Any]:
        session = self.session
        steps = session.transcript.steps
        target = session.target
        return {
            "page": "teach",
            "task": session.task.name,
            "folder": str(session.out),
            "instructions": help_text(self.grammar, target is not None),
            "poles": [list(pair) for pair in self.grammar.poles.values()],
            "latest": self._view(steps[-1] if steps else None),
            "previous": self._view(steps[-2] if len(steps) > 1 else None),
            "target": (
                None
                if target is None or self.hide_numbers
                else session.drawer.describe_target(target)
            ),
            "corrections": session.corrections,
            "shown": self.shown,
            "status": self.status,
            "message": self.message,
        }

    def answer(self, text: str) -> dict[str, Any]:
        reply = self.session.tell(text)
        if reply.error is not None:
            self.message = ""
            return rejection(reply.error, text)
        if reply.kind == "good":
            self._finish("good", f"Good: taught in {self.session.corrections} correction(s).")
        elif reply.kind == "quit":
            self._finish("quit", "Stopped; run the same command again to go on.")
        elif reply.kind == "help":
            self.message = help_text(self.grammar, self.session.target is not None)
        elif reply.kind in ("same", "undo"):
            self.message = "Say how the next execution should change, or 'good' when it is right."
        else:
            assert reply.step is not None  # a phrase, which moved the search
            meaning = str(reply.reading.meaning)
            step = ", ".join(f"{d:+.3g}" for d in reply.step)
            words = self.session.drawer.describe_step(reply.step)
            self.message = (
                meaning
                if self.hide_numbers
                else (f"{meaning}: δτ = [{step}]" + (f" ({words})" if words else ""))
            )
            try:
                self._execute()
            except Exception:
                self._finish("failed", "The skill failed to execute; the transcript is kept.")
                raise
            return {"kind": "phrase", "reading": meaning}
        return {"kind": reply.kind}

    def check(self, text: str) -> dict[str, Any]:
        return check_phrase(Utterance(text, previous=self.session.previous), self.grammar)

    def call(self, name: str, body: dict[str, Any]) -> dict[str, Any]:
        if name == "good":
            return self.answer("good")
        return super().call(name, body)

    def close(self) -> None:
        if not self.done:
            self._finish("interrupted", "Stopped.")
        self.session.close()


class TeachApp(PageApp):
    """The one teaching page of ``adverbs teach --web``."""
