"""What the label and teach pages share: participants' pages by token, their calls, their pictures.

A :class:`PageApp` holds one page per participant (:class:`Page`), each reached at
``/s/TOKEN/``, a random token printed with the URL (or handed out when a participant gives
their name on the study page), so a page is reached only by whoever was given its address.
Every call runs under one lock: a session's file is written by one call at a time, and the
skills (MuJoCo's, say) and the plotting library are used by one thread at a time.

Calls of a page (all JSON; ``shown`` is the number of the pair or execution the page answers,
so a second window that answers what another window has answered already is told so):

- ``GET /s/TOKEN/state``: what the page shows now;
- ``POST /s/TOKEN/check {"text"}``: how the grammar reads a phrase being typed;
- ``POST /s/TOKEN/answer {"text", "shown"}``: the phrase (or session word) committed;
- ``GET /s/TOKEN/picture/NAME``: a picture the page was given.
"""

from __future__ import annotations

import re
import secrets
import threading
from pathlib import Path
from typing import Any, TypeVar

from adverbs import AdverbError
from adverbs.skills.human.answers import error_record, interpret
from adverbs.skills.human.web.server import Answer, NotFound, redirect, static_file

__all__ = ["Page", "PageApp", "check_phrase", "rejection", "valid_name", "NAME_RULE"]

NAME_RULE = "1 to 40 letters, digits, '-', '_' or '.', beginning with a letter or digit"
_NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.-]{0,39}")


def valid_name(name: Any) -> bool:
    """Whether ``name`` can name a participant and their file."""
    return isinstance(name, str) and _NAME.fullmatch(name) is not None


def rejection(error: AdverbError, text: str | None = None) -> dict[str, Any]:
    """A refused phrase for the page: ``{"kind": "rejected", "error_kind": "UnknownWordError",
    "message": ..., "column": ...}``."""
    record = error_record(error)
    return {
        "kind": "rejected",
        "error_kind": record.pop("kind"),
        **record,
        **({} if text is None else {"text": text}),
    }


def check_phrase(text: str, grammar) -> dict[str, Any]:
    """How ``text`` reads: ``{"kind": "phrase", "reading": "1·higher + 3·left"}``, a rejected
    phrase's ``message`` and ``column``, or the session word it is."""
    answer = interpret(text, grammar)
    if answer.kind == "phrase":
        return {"kind": "phrase", "reading": str(answer.reading.meaning)}
    if answer.error is not None:
        return rejection(answer.error)
    return {"kind": answer.kind}


class Page:
    """One participant's page: a session and what it shows (subclasses say which)."""

    template = ""

    def __init__(self, grammar) -> None:
        self.token = secrets.token_urlsafe(18)
        self.grammar = grammar
        self.shown = 0  # the number of what is shown now; a call about another is stale
        self.pictures: dict[str, Path] = {}  # the pictures this page may fetch, by name
        self.message = ""
        self.status = "in progress"

    @property
    def done(self) -> bool:
        return self.status != "in progress"

    def state(self) -> dict[str, Any]:
        raise NotImplementedError

    def answer(self, text: str) -> dict[str, Any]:
        """Take a committed line; return what became of it (``{"kind": ...}``)."""
        raise NotImplementedError

    def check(self, text: str) -> dict[str, Any]:
        """How ``text`` reads as it is typed (:func:`check_phrase`)."""
        return check_phrase(text, self.grammar)

    def call(self, name: str, body: dict[str, Any]) -> dict[str, Any]:
        """A call other than ``check`` and ``answer`` (``same``, ``undo``)."""
        raise NotFound(name)

    def close(self) -> None:
        """Release the session (its file's lock)."""

    def offer(self, path: Path | None) -> str | None:
        """The address of a picture, which this page may then fetch."""
        if path is None:
            return None
        self.pictures[path.name] = path
        return f"/s/{self.token}/picture/{path.name}?v={self.shown}"


PageType = TypeVar("PageType", bound=Page)


class PageApp:
    """Pages by token, behind one lock; ``finished`` is set once the app has nothing left to
    serve (a single participant's session ended)."""

    def __init__(self, study: bool = False) -> None:
        self.study = study
        self.pages: dict[str, Page] = {}
        self.lock = threading.Lock()
        self.finished = threading.Event()

    def add(self, page: PageType) -> PageType:
        self.pages[page.token] = page
        return page

    @property
    def entry(self) -> str:
        """The address to open: the study page, or the one participant's page."""
        if self.study or not self.pages:
            return "/"
        return f"/s/{next(iter(self.pages))}/"

    def join(self, name: Any) -> dict[str, Any]:
        raise NotFound("join")

    def ended(self, page: Page) -> None:
        """A page's session ended: release it; a single participant's app is finished."""
        page.close()
        if not self.study:
            self.finished.set()

    def close(self) -> None:
        with self.lock:
            for page in self.pages.values():
                page.close()

    def route(self, method: str, parts: list[str], query, body) -> Answer:
        if method == "GET" and not parts:
            return static_file("join.html") if self.study else redirect(self.entry)
        if method == "GET" and len(parts) == 2 and parts[0] == "static":
            return static_file(parts[1])
        if method == "POST" and parts == ["join"] and self.study:
            with self.lock:
                joined = self.join(body.get("name") if isinstance(body, dict) else None)
            return Answer(joined, status=400 if "error" in joined else 200)
        if len(parts) < 2 or parts[0] != "s" or parts[1] not in self.pages:
            raise NotFound("/".join(parts))
        page = self.pages[parts[1]]
        rest = parts[2:]
        if method == "GET" and not rest:
            return static_file(page.template)
        if method == "GET" and rest == ["state"]:
            with self.lock:
                return Answer(page.state())
        if method == "GET" and len(rest) == 2 and rest[0] == "picture":
            return self._picture(page, rest[1])
        if method == "POST" and len(rest) == 1 and isinstance(body, dict):
            return self._call(page, rest[0], body)
        raise NotFound("/".join(parts))

    def _picture(self, page: Page, name: str) -> Answer:
        path = page.pictures.get(name)
        if path is None:
            raise NotFound(name)
        try:
            return Answer(path.read_bytes(), content_type="image/png")
        except OSError:
            raise NotFound(name) from None

    def _call(self, page: Page, name: str, body: dict[str, Any]) -> Answer:
        text = body.get("text", "")
        if not isinstance(text, str):
            return Answer({"error": "'text' must be text"}, status=400)
        if name == "check":
            return Answer(page.check(text))
        with self.lock:
            if page.done:
                return Answer({"result": {"kind": "ended"}, "state": page.state()}, status=409)
            if body.get("shown") != page.shown:
                return Answer({"result": {"kind": "stale"}, "state": page.state()}, status=409)
            try:
                result = page.answer(text) if name == "answer" else page.call(name, body)
            except AdverbError as error:  # a phrase the session refused after all
                result = rejection(error, text)
            except OSError as error:  # the file cannot be written (a full disk, say)
                return Answer(
                    {
                        "error": f"the answer could not be saved: {error.strerror or error}",
                        "state": page.state(),
                    },
                    status=500,
                )
            if page.done:
                self.ended(page)
            return Answer({"result": result, "state": page.state()})
