"""Who a participant is, from the link their platform sent them with.

- *Prolific* appends ``PROLIFIC_PID`` (the participant), ``STUDY_ID`` and ``SESSION_ID`` (this
  attempt) to the study's address; the names can be changed in the study file.
- *MTurk* (an ExternalQuestion) appends ``workerId``, ``assignmentId``, ``hitId`` and
  ``turkSubmitTo``; while the worker only previews the task, ``assignmentId`` is
  ``ASSIGNMENT_ID_NOT_AVAILABLE``: the page shows the task and accepts no answer. The finished
  page submits to ``turkSubmitTo/mturk/externalSubmit``, which must be MTurk's own address or its
  sandbox's.
- *A link* of the study's own: whoever opens the study's address gets a participant of their
  own and a private link to it (for a lab or a mailing list); limits on joins apply.

The participant's id is their credential together with the attempt's: a participant who comes
back with the same id and session (or assignment) returns to their own page; the same id with
another session is refused, so knowing somebody's platform id is not enough to answer for them.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass

from adverbs.skills.study.config import PREVIEW, Platform

__all__ = ["Arrival", "ArrivalError", "arrival", "MTURK_SUBMIT", "entry_link"]

ID = re.compile(r"[A-Za-z0-9_.-]{1,64}")
MTURK_SUBMIT = ("https://www.mturk.com", "https://workersandbox.mturk.com")
PLACEHOLDERS = {"prolific": ("{{%PROLIFIC_PID%}}", "{{%STUDY_ID%}}", "{{%SESSION_ID%}}")}


class ArrivalError(ValueError):
    """A link whose parameters cannot name a participant."""


@dataclass(frozen=True)
class Arrival:
    """A participant arriving: their platform id (``None`` for a study's own link), the study
    and session ids, MTurk's submit address, and whether this is only a preview."""

    participant: str | None
    study: str | None = None
    session: str | None = None
    submit_to: str | None = None
    preview: bool = False


def _one(query: Mapping[str, object], name: str) -> str | None:
    if not name:
        return None
    value = query.get(name)
    if value is None or value == "":
        return None
    if not isinstance(value, str):
        raise ArrivalError(f"the link's {name} must be text")
    if not ID.fullmatch(value):
        raise ArrivalError(
            f"the link's {name} must be 1 to 64 letters, digits, '.', '-' or '_', got "
            f"{len(value)} character(s)"
        )
    return value


def arrival(platform: Platform, query: Mapping[str, object]) -> Arrival:
    """The arrival a link's parameters (``query``: name -> value) describe.

    Raises
    ------
    ArrivalError
        A parameter the platform sends is missing or malformed.
    """
    if platform.name == "link":
        return Arrival(None)
    session_name = platform.session_parameter
    if platform.name == "mturk" and query.get(session_name) == PREVIEW:
        return Arrival(None, preview=True)
    participant = _one(query, platform.participant_parameter)
    if participant is None:
        raise ArrivalError(
            f"this study is reached through {platform.name.capitalize()}: the link lacks its "
            f"{platform.participant_parameter}"
        )
    session = _one(query, session_name)
    if session is None and session_name:
        raise ArrivalError(f"the link lacks its {session_name}")
    submit_to = None
    if platform.submit_parameter:
        given = query.get(platform.submit_parameter)
        if isinstance(given, str) and given:
            submit_to = given.rstrip("/")
            if submit_to not in MTURK_SUBMIT:
                raise ArrivalError(
                    f"the link's {platform.submit_parameter} must be {' or '.join(MTURK_SUBMIT)}"
                )
    return Arrival(participant, _one(query, platform.study_parameter), session, submit_to)


def entry_link(platform: Platform, base_url: str) -> str:
    """The address to give the platform: the study's address with the platform's
    placeholders (Prolific's), or as it is (MTurk appends its own; a link study has none)."""
    if platform.name != "prolific":
        return base_url
    names = (platform.participant_parameter, platform.study_parameter, platform.session_parameter)
    values = PLACEHOLDERS["prolific"]
    query = "&".join(f"{name}={value}" for name, value in zip(names, values) if name)
    return f"{base_url}?{query}"
