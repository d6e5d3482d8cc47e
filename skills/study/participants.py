"""What participants do, each call one transaction of the store.

:class:`Study` joins participants (:meth:`~Study.join`: a new participant, their pairs assigned
in the same transaction, or the one the link names coming back), tells a page what to show
(:meth:`~Study.state`) and takes their consent, answers, rejected attempts and undos. A call
names the version of the page it answers (``shown``); one answering a version that is no longer
the participant's (a second click, a second window, a second undo) changes nothing and is
refused with :class:`Refusal` (409). The server holds nothing of a participant between calls:
everything is in the store, so a restart, or a ``kill -9``, loses nothing and every page goes on
where it was.
"""

from __future__ import annotations

import base64
import hashlib
import hmac
import json
import secrets
import sqlite3
import time
from dataclasses import dataclass
from typing import Any

from adverbs.skills.human.answers import error_record, reading_record
from adverbs.skills.storage.journal import now
from adverbs.skills.study.config import StudyConfig
from adverbs.skills.study.pages import INSTRUCTIONS, page_state
from adverbs.skills.study.pictures import Shelf
from adverbs.skills.study.plan import (
    CHECK,
    PAIR,
    PRACTICE,
    Item,
    Standing,
    balanced_pairs,
    next_item,
    participant_order,
    passes,
)
from adverbs.skills.study.platforms import Arrival
from adverbs.skills.study.store import StudyStore, standing_events

__all__ = ["Study", "Refusal", "Progress", "standing_of", "TOKEN_BYTES"]

TOKEN_BYTES = 24


class Refusal(Exception):
    """A call refused: the HTTP ``status``, a ``message``, and what the page should show."""

    def __init__(self, status: int, message: str, body: dict[str, Any] | None = None) -> None:
        super().__init__(message)
        self.status, self.message, self.body = status, message, body or {}


@dataclass(frozen=True)
class Progress:
    """A participant read from the store: their row, their pairs in order, their events, the
    answers standing and what comes next."""

    row: sqlite3.Row
    order: list[int]
    events: list[Any]  # sqlite3.Row or dict: each maps the events table's columns
    standing: list[Standing]
    item: Item | None


def standing_of(events) -> list[Standing]:
    """The answers standing after ``events`` (answers, and withdrawals of the last one)."""
    return [
        Standing(Item(event["item_kind"], event["item_number"]), event["phrase"])
        for event in standing_events(events)
    ]


class Study:
    """A study being served: its settings, grammar, store and pictures."""

    def __init__(self, config: StudyConfig, grammar, store: StudyStore, shelf: Shelf) -> None:
        self.config, self.grammar, self.store, self.shelf = config, grammar, store, shelf
        # Kept with the store, so the pages' picture addresses outlive a restart.
        self._key = hashlib.sha256(f"pictures {store.researcher_secret()}".encode()).digest()

    # Reading ------------------------------------------------------------------------------

    def _progress(self, db: sqlite3.Connection, token: str) -> Progress:
        row = db.execute("SELECT * FROM participants WHERE token = ?", (token,)).fetchone()
        if row is None:
            raise Refusal(404, "no participant has this link")
        order = StudyStore.assigned(db, row["id"])
        events = StudyStore.events_of(db, row["id"])
        standing = standing_of(events)
        item = None
        if row["consent"] == "agreed":
            item = next_item(self.config, row["code"], order, standing)
        return Progress(row, order, events, standing, item)

    def progress(self, token: str) -> Progress:
        """The participant's progress as the store holds it now."""
        with self.store.reading() as db:
            return self._progress(db, token)

    def state(self, token: str, message: str = "") -> dict[str, Any]:
        """What the participant's page shows now."""
        with self.store.reading() as db:
            return self._page(self._progress(db, token), message)

    def _page(self, progress: Progress, message: str = "") -> dict[str, Any]:
        token = progress.row["token"]
        return page_state(
            self.config,
            self.grammar,
            self.shelf,
            progress,
            lambda digest: f"picture/{digest}?s={self.signature(token, digest)}",
            message,
        )

    def signature(self, token: str, digest: str) -> str:
        """What binds a picture's address to one participant's link: their page is given it
        with each pair, and no other link's address of that picture carries it."""
        mac = hmac.new(self._key, f"{token} {digest}".encode(), hashlib.sha256).digest()
        return base64.urlsafe_b64encode(mac[:18]).decode("ascii")

    def picture(self, token: str, digest: str, signature: str) -> bytes:
        """A picture given to this participant's page (found without the store)."""
        image = self.shelf.images.get(digest)
        if image is None or not hmac.compare_digest(signature, self.signature(token, digest)):
            raise Refusal(404, "no such picture for this link")
        return image

    def preview_image(self) -> bytes | None:
        """The picture MTurk's preview shows: the first practice pair's, or the first pair's."""
        return self.shelf.image(Item(PRACTICE if self.config.practice else PAIR, 0).picture)

    def preview(self) -> dict[str, Any]:
        """What a worker previewing the task on MTurk sees (nothing is stored)."""
        return {
            "screen": "preview",
            "title": self.config.title,
            "consent": self.config.consent,
            "instructions": self.config.instructions or INSTRUCTIONS,
            "picture": "preview/picture" if self.preview_image() is not None else None,
        }

    def known(self, token: str) -> None:
        """Refuse a link no participant has."""
        row = (
            self.store.connection()
            .execute("SELECT 1 FROM participants WHERE token = ?", (token,))
            .fetchone()
        )
        if row is None:
            raise Refusal(404, "no participant has this link")

    # Joining ------------------------------------------------------------------------------

    def join(self, arrival: Arrival) -> dict[str, Any]:
        """The link of the participant ``arrival`` names: theirs when they have joined, else a
        new participant's, with their pairs.

        Raises
        ------
        Refusal
            403: the platform id came with another session; 503: the study is full.
        """
        platform = self.config.platform.name
        clock = time.time()
        with self.store.writing() as db:
            if arrival.participant is not None:
                row = db.execute(
                    "SELECT token, session_id FROM participants WHERE platform = ? AND "
                    "platform_id = ?",
                    (platform, arrival.participant),
                ).fetchone()
                if row is not None:
                    if row["session_id"] != arrival.session:
                        raise Refusal(
                            403,
                            "this participant id has joined the study in another session; "
                            "go on in that session, or write to the researcher",
                        )
                    return {"url": f"p/{row['token']}/"}
            joined = db.execute("SELECT COUNT(*), MAX(id) FROM participants").fetchone()
            if joined[0] >= self.config.limits.max_participants:
                raise Refusal(503, "the study is full: it has all the participants it needs")
            number = (joined[1] or 0) + 1
            code = f"P{number:04d}"
            token = secrets.token_urlsafe(TOKEN_BYTES)
            cursor = db.execute(
                "INSERT INTO participants (code, token, platform, platform_id, study_id, "
                "session_id, submit_to, joined_at, active, shown_at) "
                "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                (
                    code,
                    token,
                    platform,
                    arrival.participant,
                    arrival.study,
                    arrival.session,
                    arrival.submit_to,
                    now(),
                    clock,
                    clock,
                ),
            )
            participant = cursor.lastrowid
            since = clock - 60 * self.config.limits.abandon_after_minutes
            pairs = balanced_pairs(self.config, StudyStore.held(db, since), number)
            order = participant_order(self.config, code, pairs)
            db.executemany(
                "INSERT INTO assignments VALUES (?, ?, ?)",
                [(participant, position, pair) for position, pair in enumerate(order)],
            )
        return {"url": f"p/{token}/"}

    # Changing -----------------------------------------------------------------------------

    def _begin(self, db: sqlite3.Connection, token: str, shown: int) -> Progress:
        progress = self._progress(db, token)
        if progress.row["version"] != shown:
            raise Refusal(
                409,
                "that was answered already (in another window, or by a second click); "
                "here is what comes next",
                {"result": {"kind": "stale"}, "state": self._page(progress)},
            )
        return progress

    def _change(
        self, db: sqlite3.Connection, progress: Progress, event: dict[str, Any], clock: float
    ) -> Progress:
        """Append an event that changes the participant's page, and what follows from it."""
        row = progress.row
        fields = {"participant": row["id"], "version": row["version"], "at": now(), **event}
        names = ", ".join(fields)
        cursor = db.execute(
            f"INSERT INTO events ({names}) VALUES ({', '.join('?' for _ in fields)})",
            tuple(fields.values()),
        )
        events = [*progress.events, {**fields, "id": cursor.lastrowid}]
        standing = standing_of(events)
        failed = sum(
            1
            for s in standing
            if s.item.kind == CHECK
            and not passes(self.grammar, self.config.checks[s.item.number], s.phrase)
        )
        consent = row["consent"]
        if event["kind"] == "consent":
            consent = event["phrase"]
        item = None
        if consent == "agreed":
            item = next_item(self.config, row["code"], progress.order, standing)
        completed = row["completed_at"]
        if consent == "agreed" and item is None and completed is None:
            completed = now()
            db.execute(
                "INSERT INTO events (participant, at, kind) VALUES (?, ?, 'complete')",
                (row["id"], completed),
            )
        db.execute(
            "UPDATE participants SET version = version + 1, shown_at = ?, active = ?, "
            "consent = ?, failed_checks = ?, excluded = ?, completed_at = ? WHERE id = ?",
            (
                clock,
                clock,
                consent,
                failed,
                int(failed > self.config.max_failed_checks),
                completed,
                row["id"],
            ),
        )
        updated = db.execute("SELECT * FROM participants WHERE id = ?", (row["id"],)).fetchone()
        return Progress(updated, progress.order, events, standing, item)

    def consent(self, token: str, shown: int, agree: bool) -> dict[str, Any]:
        """Take the participant's consent, or their refusal (which ends their part)."""
        with self.store.writing() as db:
            progress = self._begin(db, token, shown)
            if progress.row["consent"] is not None:
                raise Refusal(409, "consent was given already", {"state": self._page(progress)})
            answer = "agreed" if agree else "declined"
            progress = self._change(
                db, progress, {"kind": "consent", "phrase": answer}, time.time()
            )
        return {"result": {"kind": answer}, "state": self._page(progress)}

    def _current(self, progress: Progress) -> Item:
        if progress.row["consent"] != "agreed":
            raise Refusal(409, "there is nothing to answer before consent", self._body(progress))
        if progress.item is None:
            raise Refusal(
                409, "every pair is answered: the study is finished", self._body(progress)
            )
        return progress.item

    def _body(self, progress: Progress) -> dict[str, Any]:
        return {"result": {"kind": "ended"}, "state": self._page(progress)}

    def answer(self, token: str, shown: int, phrase: str | None, reading) -> dict[str, Any]:
        """Take a phrase the grammar read (``reading``) or "same" (``phrase`` ``None``)."""
        clock = time.time()
        with self.store.writing() as db:
            progress = self._begin(db, token, shown)
            item = self._current(progress)
            event: dict[str, Any] = {
                "kind": "answer",
                "item_kind": item.kind,
                "item_number": item.number,
                "phrase": phrase,
                "reading": None if reading is None else json.dumps(reading_record(reading)),
                "seconds": round(max(0.0, clock - progress.row["shown_at"]), 3),
            }
            known = self._known_answer(item)
            if item.kind == CHECK and known is not None:
                event["passed"] = int(passes(self.grammar, known, phrase))
            progress = self._change(db, progress, event, clock)
        said = "no difference worth a word" if phrase is None else f"'{phrase}'"
        message = f"Saved: {said}."
        if item.kind == PRACTICE and known is not None and known.expect is not None:
            fits = passes(self.grammar, known, phrase)
            message = f"Practice: you said {said}. " + (
                "That fits." if fits else f"A phrase such as '{known.expect}' fits this pair."
            )
        kind = "same" if phrase is None else "phrase"
        return {"result": {"kind": kind}, "state": self._page(progress, message)}

    def _known_answer(self, item: Item):
        if item.kind == CHECK:
            return self.config.checks[item.number]
        if item.kind == PRACTICE:
            return self.config.practice[item.number]
        return None

    def reject(self, token: str, shown: int, text: str, error) -> dict[str, Any]:
        """Keep an attempt the grammar refused (its text cut to the study's phrase length)."""
        clock = time.time()
        cut = text[: self.config.limits.max_phrase_length]
        record = error if isinstance(error, dict) else error_record(error)
        with self.store.writing() as db:
            progress = self._begin(db, token, shown)
            item = self._current(progress)
            db.execute(
                "INSERT INTO events (participant, at, kind, item_kind, item_number, phrase, "
                "error, seconds) VALUES (?, ?, 'rejected', ?, ?, ?, ?, ?)",
                (
                    progress.row["id"],
                    now(),
                    item.kind,
                    item.number,
                    cut,
                    json.dumps(record),
                    round(max(0.0, clock - progress.row["shown_at"]), 3),
                ),
            )
            db.execute(
                "UPDATE participants SET active = ? WHERE id = ?", (clock, progress.row["id"])
            )
        return {
            "result": {"kind": "rejected", **_page_error(record)},
            "state": self._page(progress),
        }

    def undo(self, token: str, shown: int) -> dict[str, Any]:
        """Withdraw the last answer standing; its item is shown again."""
        with self.store.writing() as db:
            progress = self._begin(db, token, shown)
            if progress.row["consent"] != "agreed" or progress.row["completed_at"] is not None:
                raise Refusal(409, "there is no answer to take back", self._body(progress))
            if not progress.standing:
                raise Refusal(
                    409, "there is no answer to take back yet", {"state": self._page(progress)}
                )
            withdrawn = standing_events(progress.events)[-1]["id"]
            progress = self._change(
                db, progress, {"kind": "withdrawn", "withdraws": withdrawn}, time.time()
            )
        taken = progress.item
        what = "your last answer" if taken is None else "your last answer; that pair is shown again"
        return {
            "result": {"kind": "undo", "undone": True},
            "state": self._page(progress, f"Took back {what}."),
        }


def _page_error(record: dict[str, Any]) -> dict[str, Any]:
    """A rejected phrase's error as the page shows it."""
    return {
        "error_kind": record.get("kind"),
        "message": record.get("message"),
        **({"column": record["column"]} if "column" in record else {}),
    }
