"""``adverbs label --web``: the labelling of :mod:`adverbs.skills.human.label` as a web page.

Each participant's page drives a :class:`~adverbs.skills.human.label_session.LabelSession`,
the one the terminal drives: the same file, lock, resume, order, repeats, times and rejected
attempts. A page shows the question, the pair's picture (the two executions side by side) and,
unless numbers are hidden, the two summaries; the phrase typed is read by the grammar as it is
typed, and Enter commits it; ``same`` and ``undo`` are buttons as well as words.

With a study folder, the first page asks for the participant's name and gives each name its
own file, ``FOLDER/NAME.jsonl``, its pairs in the order drawn for that name
(:mod:`adverbs.skills.human.study`), so several people can label at once, each in their own
browser. A name given again returns to that name's page while it is open (the same person in
a new window), and to the file's next pair once it was stopped.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import IO, Any

from adverbs import AdverbError
from adverbs.skills.core.protocols import Task
from adverbs.skills.human.answers import interpret
from adverbs.skills.human.label import QUESTION, said_undone
from adverbs.skills.human.label_session import LabelSession, Shown
from adverbs.skills.human.pictures import Pictures
from adverbs.skills.human.web.app import NAME_RULE, Page, PageApp, rejection, valid_name

__all__ = ["LabelPage", "LabelApp"]


class LabelPage(Page):
    """One participant labelling: their session and the pair shown."""

    template = "label.html"

    def __init__(
        self,
        session: LabelSession,
        task: Task,
        grammar,
        n: int,
        pictures: bool = True,
        hide_numbers: bool = False,
        stderr: IO[str] | None = None,
    ) -> None:
        super().__init__(grammar)
        self.session, self.task, self.n, self.hide_numbers = session, task, n, hide_numbers
        path = session.path
        self.drawer = Pictures(
            task,
            path.with_name(path.stem + "-pictures"),
            enabled=pictures,
            stderr=stderr if stderr is not None else sys.stderr,
        )
        self.skill = task.make_skill()
        self.current: Shown | None = None
        self.picture: str | None = None
        self.summaries: list[str] | None = None
        self._prepare()

    def _prepare(self) -> None:
        """Put the next pair before the person, or end when the file is complete."""
        if self.session.done(self.n):
            self.status, self.current, self.picture = "complete", None, None
            self.message = f"All {self.n} labels are saved in {self.session.path}. Thank you!"
            return
        shown = self.session.show()
        first, second = self.skill.execute(shown.tau), self.skill.execute(shown.tau_prime)
        picture = self.drawer.pair(first, second, f"pair-{shown.index:03d}", title=QUESTION)
        self.shown += 1
        self.picture = self.offer(picture)
        self.summaries = (
            None
            if self.hide_numbers
            else [self.drawer.describe(first), self.drawer.describe(second)]
        )
        self.current = shown.restarted()

    @property
    def _pair(self) -> Shown:
        # A page in progress always shows a pair, and the app takes no answer for a page that
        # is done.
        assert self.current is not None, "no pair is shown"
        return self.current

    def state(self) -> dict[str, Any]:
        session = self.session
        return {
            "page": "label",
            "task": self.task.name,
            "who": session.who,
            "file": str(session.path),
            "question": QUESTION,
            "poles": [list(pair) for pair in self.grammar.poles.values()],
            "label": min(session.labels + 1, self.n),
            "labels": session.labels,
            "of": self.n,
            "shown": self.shown,
            "picture": self.picture,
            "summaries": self.summaries,
            "can_undo": bool(session.history),
            "status": self.status,
            "message": self.message,
        }

    def answer(self, text: str) -> dict[str, Any]:
        if not text.strip():
            return {"kind": "empty"}
        answer = interpret(text, self.grammar)
        if answer.error is not None:
            self.session.reject(self._pair, text, answer.error)
            self.message = ""
            return rejection(answer.error, text)
        if answer.kind in ("same", "undo"):
            return self.call(answer.kind, {})
        if answer.kind == "quit":
            self.status = "quit"
            self.message = (
                f"Stopped: {self.session.path} holds {self.session.labels} of "
                f"{self.n} labels; come back to go on where you stopped."
            )
            return {"kind": "quit"}
        if answer.kind in ("help", "good"):
            self.message = (
                f"{QUESTION} Type a phrase such as 'a little higher' and press "
                f"Enter; Same if you see no difference; Undo takes back your last "
                f"answer."
            )
            return {"kind": answer.kind}
        phrase = text.strip()
        try:
            self.session.answer(self._pair, phrase)
        except AdverbError as error:
            return rejection(error, text)
        self.message = f"Saved '{phrase}' ({answer.reading.meaning})."
        self._prepare()
        return {"kind": "phrase", "reading": str(answer.reading.meaning)}

    def call(self, name: str, body: dict[str, Any]) -> dict[str, Any]:
        if name == "same":
            self.session.answer(self._pair, None)
            self.message = "Saved: no difference worth a word."
            self._prepare()
            return {"kind": "same"}
        if name == "undo":
            undone = self.session.undo()
            self.message = said_undone(undone).capitalize() + "."
            if undone is not None:
                self._prepare()
            return {"kind": "undo", "undone": undone is not None}
        return super().call(name, body)

    def close(self) -> None:
        self.session.close()


class LabelApp(PageApp):
    """The label pages of one command: one participant's, or a study folder's (one per name).

    ``open_session`` opens a participant's label file: ``open_session(path, who)`` ->
    :class:`LabelSession` (raising what :meth:`LabelSession.open` raises).
    """

    def __init__(
        self,
        task: Task,
        grammar,
        n: int,
        open_session,
        folder: Path | None = None,
        pictures: bool = True,
        hide_numbers: bool = False,
        stderr: IO[str] | None = None,
    ) -> None:
        super().__init__(study=folder is not None)
        self.task, self.grammar, self.n, self.open_session = task, grammar, n, open_session
        self.folder, self.pictures, self.hide_numbers = folder, pictures, hide_numbers
        self.stderr = stderr
        self.by_name: dict[str, LabelPage] = {}

    def open_page(self, path: Path, who: str) -> LabelPage:
        session = self.open_session(path, who)
        try:
            page = LabelPage(
                session,
                self.task,
                self.grammar,
                self.n,
                self.pictures,
                self.hide_numbers,
                self.stderr,
            )
        except BaseException:
            session.close()
            raise
        self.by_name[who] = page
        return self.add(page)

    def join(self, name: Any) -> dict[str, Any]:
        if self.folder is None:  # one participant's page: nobody joins
            return super().join(name)
        if not valid_name(name):
            return {"error": f"a name is {NAME_RULE}"}
        page = self.by_name.get(name)
        if page is None or page.done:
            if page is not None:
                del self.pages[page.token]
            try:
                page = self.open_page(self.folder / f"{name}.jsonl", name)
            except (AdverbError, OSError) as error:
                return {"error": str(error)}
            if page.done:
                self.ended(page)
        return {"url": f"/s/{page.token}/"}
