"""The study file, ``DIR/study.toml``: what a study shows, to whom, and how it ends.

:func:`load_study` reads it into a frozen :class:`StudyConfig`. Every mistake is refused with
the file, line and column it is at (:class:`StudyFileError`): TOML that does not parse, a key
nobody reads (with the key meant, when one is close), a value of the wrong type or outside its
range. The keys and their defaults are those :mod:`adverbs.skills.study.init` writes, each with a
comment saying what it does; a key left out takes its default.
"""

from __future__ import annotations

import re
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any
from urllib.parse import urlsplit

if sys.version_info >= (3, 11):
    import tomllib
else:  # Python 3.10
    import tomli as tomllib

from adverbs.skills.study.errors import StudyError, StudyFileError
from adverbs.skills.study.toml_reader import TableReader, key_positions

__all__ = [
    "StudyError",
    "StudyFileError",
    "StudyConfig",
    "KnownAnswer",
    "Limits",
    "Platform",
    "load_study",
    "STUDY_FILE",
    "PLATFORMS",
]

STUDY_FILE = "study.toml"
PLATFORMS = {
    # name: participant, study, session parameters, and MTurk's submit address
    "prolific": ("PROLIFIC_PID", "STUDY_ID", "SESSION_ID", ""),
    "mturk": ("workerId", "hitId", "assignmentId", "turkSubmitTo"),
    "link": ("", "", "", ""),
}
PREVIEW = "ASSIGNMENT_ID_NOT_AVAILABLE"
CODE = re.compile(r"[A-Za-z0-9_-]{1,64}")
PARAMETER = re.compile(r"[A-Za-z_][A-Za-z0-9_.-]{0,63}")


@dataclass(frozen=True)
class KnownAnswer:
    """A pair shown as practice or as a known-answer check: τ, τ' and the phrase that fits
    (``expect``; a practice pair may have none)."""

    tau: tuple[float, ...]
    tau_prime: tuple[float, ...]
    expect: str | None


@dataclass(frozen=True)
class Limits:
    """What one participant, one address and the whole study may ask of the server."""

    max_participants: int = 500
    abandon_after_minutes: float = 60.0
    joins_per_minute: int = 30
    requests_per_second: float = 10.0
    burst: int = 40
    max_phrase_length: int = 200
    header_timeout_seconds: float = 10.0
    body_timeout_seconds: float = 10.0
    keep_alive_seconds: float = 5.0


@dataclass(frozen=True)
class Platform:
    """Where participants come from and the names of the link's parameters."""

    name: str = "prolific"
    participant_parameter: str = "PROLIFIC_PID"
    study_parameter: str = "STUDY_ID"
    session_parameter: str = "SESSION_ID"
    submit_parameter: str = ""


@dataclass(frozen=True)
class StudyConfig:
    """A study file's settings (see the commented file :mod:`~adverbs.skills.study.init`
    writes)."""

    path: Path
    task: str
    seed: int = 0
    pairs: int = 50
    pairs_per_participant: int = 10
    assignment: str = "balanced"
    order: str = "shuffled"
    repeat_every: int = 10
    completion_code: str = ""
    show_numbers: bool = False
    title: str = "Labelling study"
    redirect_url: str = ""
    redirect_after_seconds: float = 5.0
    excluded_code: str = ""
    max_failed_checks: int = 0
    checks: tuple[KnownAnswer, ...] = ()
    practice: tuple[KnownAnswer, ...] = ()
    consent: str = ""
    instructions: str = ""
    thanks: str = ""
    platform: Platform = field(default_factory=Platform)
    limits: Limits = field(default_factory=Limits)

    @property
    def folder(self) -> Path:
        return self.path.parent

    def plan(self) -> dict[str, Any]:
        """The settings that decide who sees which pairs: a study that has participants keeps
        them (:meth:`adverbs.skills.study.store.StudyStore.keep_plan`)."""
        return {
            "task": self.task,
            "seed": self.seed,
            "pairs": self.pairs,
            "pairs_per_participant": self.pairs_per_participant,
            "assignment": self.assignment,
            "order": self.order,
            "repeat_every": self.repeat_every,
            "checks": [[list(c.tau), list(c.tau_prime), c.expect] for c in self.checks],
            "practice": [[list(p.tau), list(p.tau_prime), p.expect] for p in self.practice],
            "platform": self.platform.name,
        }

    def code_for(self, excluded: bool) -> str:
        """The completion code a participant is given."""
        return self.excluded_code if excluded and self.excluded_code else self.completion_code

    def redirect_for(self, code: str) -> str | None:
        """Where the finished page sends the participant (``None``: nowhere)."""
        return self.redirect_url.replace("{code}", code) if self.redirect_url else None


def _known_answers(reader: TableReader, key: str, expected: bool) -> tuple[KnownAnswer, ...]:
    tables = reader.take(key, list, [])
    name = f"{reader.table}.{key}" if reader.table else key
    answers = []
    for index, table in enumerate(tables):
        if not isinstance(table, dict):
            reader.fail(key, f"must be tables ([[{name}]]), got {table!r}")
        item = TableReader(reader.path, reader.positions, table, name, index)
        tau, tau_prime = item.vector("tau"), item.vector("tau_prime")
        if len(tau) != len(tau_prime):
            item.fail("tau_prime", f"must have {len(tau)} numbers, as tau has")
        expect = item.text("expect", "", 200) or None
        if expected and expect is None:
            item.fail("expect", "is missing: a check needs the phrase that fits it")
        item.finish()
        answers.append(KnownAnswer(tau, tau_prime, expect))
    return tuple(answers)


def _platform(reader: TableReader) -> Platform:
    table = reader.table_of("platform")
    name = table.choice("name", "prolific", tuple(PLATFORMS))
    defaults = PLATFORMS[name]
    names = [
        table.pattern(key, default, PARAMETER, "a URL parameter name")
        for key, default in zip(
            ("participant_parameter", "study_parameter", "session_parameter", "submit_parameter"),
            defaults,
        )
    ]
    if name != "link" and not names[0]:
        table.fail("participant_parameter", f"a {name} study needs the participant's parameter")
    table.finish()
    return Platform(name, *names)


def _limits(reader: TableReader) -> Limits:
    table = reader.table_of("limits")
    base = Limits()
    limits = Limits(
        max_participants=table.whole("max_participants", base.max_participants, 1, 1_000_000),
        abandon_after_minutes=table.number(
            "abandon_after_minutes", base.abandon_after_minutes, 0.0, 1e6
        ),
        joins_per_minute=table.whole("joins_per_minute", base.joins_per_minute, 1, 100_000),
        requests_per_second=table.number("requests_per_second", base.requests_per_second, 0.1, 1e4),
        burst=table.whole("burst", base.burst, 1, 100_000),
        max_phrase_length=table.whole("max_phrase_length", base.max_phrase_length, 10, 4000),
        header_timeout_seconds=table.number(
            "header_timeout_seconds", base.header_timeout_seconds, 0.1, 600
        ),
        body_timeout_seconds=table.number(
            "body_timeout_seconds", base.body_timeout_seconds, 0.1, 600
        ),
        keep_alive_seconds=table.number("keep_alive_seconds", base.keep_alive_seconds, 0.1, 600),
    )
    table.finish()
    return limits


def _redirect(reader: TableReader, key: str) -> str:
    url = reader.text(key, "", 2000)
    if url:
        parts = urlsplit(url)
        if parts.scheme not in ("https", "http") or not parts.netloc:
            reader.fail(key, f"must be an http(s) address, got {url!r}")
    return url


def load_study(folder: str | Path) -> StudyConfig:
    """The settings of ``folder/study.toml``.

    Raises
    ------
    StudyFileError
        The file is missing, unreadable, not TOML, or holds a key or value it should not,
        with the line and column.
    """
    path = Path(folder) / STUDY_FILE
    try:
        text = path.read_bytes().decode("utf-8")
    except FileNotFoundError:
        raise StudyFileError(
            path, None, None, "no study file here; make one with 'adverbs study init'"
        ) from None
    except UnicodeDecodeError as error:
        raise StudyFileError(path, None, None, f"not UTF-8 text ({error.reason})") from None
    except OSError as error:
        raise StudyFileError(path, None, None, f"cannot read it ({error.strerror})") from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        message = str(error)
        at = re.search(r"\(at line (\d+), column (\d+)\)", message)
        line, column = (int(at.group(1)), int(at.group(2))) if at else (None, None)
        message = re.sub(r"\s*\(at line \d+, column \d+\)", "", message) or "not TOML"
        message = message[0].lower() + message[1:]
        raise StudyFileError(path, line, column, f"not valid TOML: {message}") from None
    return _settings(path, data, key_positions(text))


def _settings(path: Path, data: dict, positions) -> StudyConfig:
    top = TableReader(path, positions, data)
    task = top.text("task", "", 200)
    if not task:
        top.fail("task", "is missing: name the task, as 'adverbs tasks' lists them")
    pairs = top.whole("pairs", 50, 1, 100_000)
    per_participant = top.whole("pairs_per_participant", min(10, pairs), 1, 100_000)
    if per_participant > pairs:
        top.fail("pairs_per_participant", f"is {per_participant}, more than the {pairs} pairs")
    code = top.pattern(
        "completion_code", "", CODE, "1 to 64 letters, digits, '-' or '_' (as platforms take it)"
    )
    if not code:
        top.fail("completion_code", "is missing: the code a participant is given at the end")
    completion = top.table_of("completion")
    checks = top.table_of("checks")
    text = top.table_of("text")
    config = StudyConfig(
        path=path,
        task=task,
        seed=top.whole("seed", 0, 0, 2**32 - 1),
        pairs=pairs,
        pairs_per_participant=per_participant,
        assignment=top.choice("assignment", "balanced", ("balanced", "same")),
        order=top.choice("order", "shuffled", ("shuffled", "seed")),
        repeat_every=top.whole("repeat_every", 10, 0, 100_000),
        completion_code=code,
        show_numbers=top.take("show_numbers", bool, False),
        title=top.text("title", "Labelling study", 200),
        redirect_url=_redirect(completion, "redirect_url"),
        redirect_after_seconds=completion.number("redirect_after_seconds", 5.0, 0.0, 3600),
        excluded_code=completion.pattern(
            "excluded_code", "", CODE, "1 to 64 letters, digits, '-' or '_'"
        ),
        max_failed_checks=checks.whole("max_failed", 0, 0, 100_000),
        checks=_known_answers(checks, "pair", expected=True),
        practice=_known_answers(top, "practice", expected=False),
        consent=text.text("consent", ""),
        instructions=text.text("instructions", ""),
        thanks=text.text("thanks", ""),
        platform=_platform(top),
        limits=_limits(top),
    )
    for reader in (completion, checks, text):
        reader.finish()
    top.finish()
    return config
