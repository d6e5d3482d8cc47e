"""The study's store: ``DIR/study.sqlite3``, SQLite in write-ahead-log mode.

Tables:

- ``meta``: the store's schema version, the study settings that decide who sees which pairs
  (kept from the first participant on, :meth:`StudyStore.keep_plan`) and the researcher's
  secret;
- ``participants``: one row per participant: their code (``P0001``), the token of their link,
  their platform, study and session ids, when they joined, consented, finished and were last
  active, ``version`` (how many answers and withdrawals they have given: a call answering
  another version is stale) and ``shown_at`` (when the item on their page was put there);
- ``assignments``: the pairs each participant holds, in the order they see them;
- ``events``: everything a participant did, in order: consent, answers (of practice pairs,
  pairs, repeats and checks, with the phrase's reading, whether a check passed, and the seconds
  from showing to answer), rejected attempts (their phrase, cut to the study's phrase length,
  and the grammar's error), withdrawals (naming the answer withdrawn) and the end.

Every change is one transaction (``BEGIN IMMEDIATE``), committed with ``synchronous=FULL``:
once a call has answered, its change survives the server's ``kill -9`` and a power cut. Each
thread has its own connection (:meth:`StudyStore.connection`); readers never wait for the one
writer SQLite allows at a time, and writers wait for each other only for the length of a
transaction (``busy_timeout``), never for a whole request.
"""

from __future__ import annotations

import json
import secrets
import sqlite3
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from adverbs.skills.study.config import StudyConfig, StudyError

__all__ = ["StudyStore", "StoreError", "STORE_FILE", "SCHEMA", "standing_events", "decoded"]

STORE_FILE = "study.sqlite3"
SCHEMA_VERSION = "1"
SCHEMA = """
CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS participants (
    id INTEGER PRIMARY KEY,
    code TEXT NOT NULL UNIQUE,
    token TEXT NOT NULL UNIQUE,
    platform TEXT NOT NULL,
    platform_id TEXT,
    study_id TEXT,
    session_id TEXT,
    submit_to TEXT,
    joined_at TEXT NOT NULL,
    consent TEXT,
    completed_at TEXT,
    active REAL NOT NULL,
    version INTEGER NOT NULL DEFAULT 0,
    shown_at REAL NOT NULL,
    failed_checks INTEGER NOT NULL DEFAULT 0,
    excluded INTEGER NOT NULL DEFAULT 0,
    UNIQUE (platform, platform_id)
);
CREATE TABLE IF NOT EXISTS assignments (
    participant INTEGER NOT NULL REFERENCES participants (id),
    position INTEGER NOT NULL,
    pair INTEGER NOT NULL,
    PRIMARY KEY (participant, position)
);
CREATE INDEX IF NOT EXISTS assignments_by_pair ON assignments (pair);
CREATE TABLE IF NOT EXISTS events (
    id INTEGER PRIMARY KEY,
    participant INTEGER NOT NULL REFERENCES participants (id),
    version INTEGER,
    at TEXT NOT NULL,
    kind TEXT NOT NULL,
    item_kind TEXT,
    item_number INTEGER,
    phrase TEXT,
    reading TEXT,
    error TEXT,
    passed INTEGER,
    withdraws INTEGER REFERENCES events (id),
    seconds REAL
);
CREATE INDEX IF NOT EXISTS events_by_participant ON events (participant, id);
CREATE UNIQUE INDEX IF NOT EXISTS one_change_per_version
    ON events (participant, version) WHERE version IS NOT NULL;
"""
BUSY_MILLISECONDS = 15_000


class StoreError(StudyError):
    """A store that cannot be opened or does not belong to this study."""


class StudyStore:
    """The store of one study folder, opened (and created) at ``folder/study.sqlite3``.

    Raises
    ------
    StoreError
        The file is no SQLite database, or a store of another schema.
    """

    def __init__(self, folder: str | Path, create: bool = True) -> None:
        self.path = Path(folder) / STORE_FILE
        if not create and not self.path.exists():
            raise StoreError(f"{self.path}: no store yet: nobody has joined the study")
        self._local = threading.local()
        self._connections: list[sqlite3.Connection] = []
        self._guard = threading.Lock()  # the list of connections only, never a request
        try:
            self.connection().executescript(SCHEMA)
            with self.writing() as db:
                row = db.execute("SELECT value FROM meta WHERE key = 'schema'").fetchone()
                if row is None:
                    db.execute("INSERT INTO meta VALUES ('schema', ?)", (SCHEMA_VERSION,))
                elif row[0] != SCHEMA_VERSION:
                    raise StoreError(
                        f"{self.path}: a store of schema {row[0]}, not {SCHEMA_VERSION}: "
                        f"this adverbs cannot read it"
                    )
        except sqlite3.DatabaseError as error:
            self.close()
            raise StoreError(f"{self.path}: not a study store ({error})") from None

    # Connections and transactions ---------------------------------------------------------

    def connection(self) -> sqlite3.Connection:
        """This thread's connection (made on first use)."""
        db = getattr(self._local, "db", None)
        if db is None:
            db = sqlite3.connect(self.path, isolation_level=None, timeout=BUSY_MILLISECONDS / 1e3)
            db.row_factory = sqlite3.Row
            db.execute(f"PRAGMA busy_timeout = {BUSY_MILLISECONDS}")
            mode = db.execute("PRAGMA journal_mode = WAL").fetchone()[0]
            if mode.lower() != "wal":
                db.close()
                raise StoreError(f"{self.path}: SQLite refused write-ahead logging ({mode})")
            db.execute("PRAGMA synchronous = FULL")
            db.execute("PRAGMA foreign_keys = ON")
            self._local.db = db
            with self._guard:
                self._connections.append(db)
        return db

    @contextmanager
    def writing(self) -> Iterator[sqlite3.Connection]:
        """One write transaction: committed when the block ends, rolled back if it raises."""
        db = self.connection()
        db.execute("BEGIN IMMEDIATE")
        try:
            yield db
        except BaseException:
            db.execute("ROLLBACK")
            raise
        db.execute("COMMIT")

    @contextmanager
    def reading(self) -> Iterator[sqlite3.Connection]:
        """One read transaction: every query in it sees the same moment of the store."""
        db = self.connection()
        db.execute("BEGIN")
        try:
            yield db
        finally:
            db.execute("COMMIT")

    def close(self) -> None:
        with self._guard:
            for db in self._connections:
                try:
                    db.close()
                except sqlite3.ProgrammingError:  # made in a thread that has ended
                    pass
            self._connections.clear()
        self._local = threading.local()

    # The study's own rows -----------------------------------------------------------------

    def meta(self, key: str) -> str | None:
        row = self.connection().execute("SELECT value FROM meta WHERE key = ?", (key,)).fetchone()
        return None if row is None else row[0]

    def keep_plan(self, config: StudyConfig) -> None:
        """Record the settings that decide who sees which pairs, or refuse settings changed
        since participants joined.

        Raises
        ------
        StoreError
            Naming each setting that differs from the one the participants joined under.
        """
        plan = config.plan()
        with self.writing() as db:
            row = db.execute("SELECT value FROM meta WHERE key = 'plan'").fetchone()
            joined = db.execute("SELECT COUNT(*) FROM participants").fetchone()[0]
            if row is not None and joined:
                kept = json.loads(row[0])
                changed = [key for key in plan if kept.get(key) != plan[key]]
                if changed:
                    raise StoreError(
                        f"{config.path}: {', '.join(changed)} changed since the first "
                        f"participant joined ({joined} have): the participants' pairs depend on "
                        f"them; put them back, or begin a new study in another folder"
                    )
            db.execute(
                "INSERT OR REPLACE INTO meta VALUES ('plan', ?)",
                (json.dumps(plan, sort_keys=True),),
            )

    def researcher_secret(self) -> str:
        """The secret of the researcher's view, made on first use."""
        with self.writing() as db:
            row = db.execute("SELECT value FROM meta WHERE key = 'secret'").fetchone()
            if row is not None:
                return str(row[0])
            secret = secrets.token_urlsafe(24)
            db.execute("INSERT INTO meta VALUES ('secret', ?)", (secret,))
            return secret

    # Reading ------------------------------------------------------------------------------

    @staticmethod
    def assigned(db: sqlite3.Connection, participant: int) -> list[int]:
        rows = db.execute(
            "SELECT pair FROM assignments WHERE participant = ? ORDER BY position", (participant,)
        )
        return [row[0] for row in rows]

    @staticmethod
    def events_of(db: sqlite3.Connection, participant: int) -> list[sqlite3.Row]:
        return db.execute(
            "SELECT * FROM events WHERE participant = ? ORDER BY id", (participant,)
        ).fetchall()

    @staticmethod
    def held(db: sqlite3.Connection, active_since: float) -> dict[int, int]:
        """pair -> how many participants hold it for the balance: neither excluded, nor
        declined, nor inactive since ``active_since`` without having finished."""
        rows = db.execute(
            "SELECT a.pair, COUNT(*) FROM assignments a JOIN participants p "
            "ON p.id = a.participant WHERE p.excluded = 0 AND "
            "(p.consent IS NULL OR p.consent = 'agreed') AND "
            "(p.completed_at IS NOT NULL OR p.active >= ?) GROUP BY a.pair",
            (active_since,),
        )
        return {row[0]: row[1] for row in rows}

    def everything(self) -> tuple[list[sqlite3.Row], dict[int, list[int]], list[sqlite3.Row]]:
        """Every participant, assignment and event, read at one moment (for the status and
        the export)."""
        with self.reading() as db:
            participants = db.execute("SELECT * FROM participants ORDER BY id").fetchall()
            assignments: dict[int, list[int]] = {}
            for row in db.execute("SELECT * FROM assignments ORDER BY participant, position"):
                assignments.setdefault(row["participant"], []).append(row["pair"])
            events = db.execute("SELECT * FROM events ORDER BY id").fetchall()
        return participants, assignments, events


def standing_events(events) -> list:
    """The answer events standing after ``events``, in order: each withdrawal takes back the
    last answer standing before it."""
    stack: list = []
    for event in events:
        if event["kind"] == "answer":
            stack.append(event)
        elif event["kind"] == "withdrawn" and stack:
            stack.pop()
    return stack


def decoded(text: str | None) -> Any:
    """A JSON column's value."""
    return None if text is None else json.loads(text)
