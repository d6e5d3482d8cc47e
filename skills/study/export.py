"""``adverbs study export DIR --out OUT``: the study's label files and tables.

OUT gets, for every participant who answered anything:

- ``CODE.jsonl`` (``excluded/CODE.jsonl`` for a participant the known-answer checks excluded):
  their label file, written through :class:`~adverbs.skills.human.label_session.LabelSession`,
  the writer ``adverbs label`` uses, so ``adverbs fit``, ``adverbs agreement`` and every other
  reader take it as any label file. Their answers, repeats, rejected attempts and undos are
  replayed in the order given, each stamped with the time it was given and the seconds it took;
  the answers to practice pairs and checks that stand are comment records (``practice``,
  ``check``) that decide nothing for a reader;
- ``pooled.jsonl``: one label per pair, the first phrase given for it by a participant who was
  not excluded (labelled with that participant's code), for fitting a grounding on the study's
  pairs as the paper did on its 50;
- ``answers.csv``: every answer, rejected attempt and undo, one row each;
- ``participants.csv``: one row per participant, with their platform ids, progress and
  exclusion.

The export is written into a folder beside OUT and renamed to OUT when complete, so OUT is
never half written; an OUT that holds anything is refused. Exporting the same store twice gives
the same files.
"""

from __future__ import annotations

import csv
import io
import json
import os
import shutil
from collections.abc import Callable
from pathlib import Path
from typing import Any

from adverbs.io.atomic import write_text
from adverbs.skills.core.protocols import Task
from adverbs.skills.human.label_session import LabelSession
from adverbs.skills.labels.label_file import REJECTED
from adverbs.skills.study.config import StudyConfig, StudyError
from adverbs.skills.study.plan import CHECK, PAIR, PRACTICE, REPEAT, Item, passes, pictured
from adverbs.skills.study.status import summarise
from adverbs.skills.study.store import StudyStore, decoded, standing_events

__all__ = ["export_study", "ANSWER_COLUMNS", "PARTICIPANT_COLUMNS"]

PARTICIPANT_COLUMNS = (
    "code",
    "platform_id",
    "session_id",
    "joined_at",
    "consent",
    "completed_at",
    "last_active",
    "pairs",
    "answered",
    "labels",
    "repeats",
    "checks",
    "checks_passed",
    "excluded",
    "rejected",
    "withdrawn",
    "median_seconds",
)

ANSWER_COLUMNS = (
    "participant",
    "platform_id",
    "excluded",
    "event",
    "item",
    "number",
    "phrase",
    "meaning",
    "passed",
    "error",
    "seconds",
    "at",
    "withdrawn_later",
)


def export_study(
    config: StudyConfig, store: StudyStore, task: Task, grammar, out: str | Path
) -> dict[str, Any]:
    """Write the export (see the module docstring); returns what was written.

    Raises
    ------
    StudyError
        OUT exists and holds something.
    """
    out = Path(out)
    if out.exists() and (not out.is_dir() or any(out.iterdir())):
        raise StudyError(f"--out {out}: it exists and is not an empty folder; choose another")
    work = out.with_name(f".{out.name}.partial-{os.getpid()}")
    if work.exists():
        shutil.rmtree(work)
    work.mkdir(parents=True)
    try:
        written = _write(config, store, task, grammar, work)
        if out.exists():
            out.rmdir()
        work.rename(out)
    except BaseException:
        shutil.rmtree(work, ignore_errors=True)
        raise
    return written


def _write(config: StudyConfig, store: StudyStore, task: Task, grammar, folder: Path) -> dict:
    participants, _, events = store.everything()
    by_participant: dict[int, list] = {}
    for event in events:
        by_participant.setdefault(event["participant"], []).append(event)
    files: list[Path] = []
    firsts: dict[int, tuple[Any, str]] = {}
    rows: list[dict[str, Any]] = []
    for row in participants:
        mine = by_participant.get(row["id"], [])
        if not any(e["kind"] in ("answer", "rejected") for e in mine):
            continue
        place = folder / "excluded" if row["excluded"] else folder
        path = place / f"{row['code']}.jsonl"
        _label_file(config, task, grammar, path, row["code"], mine)
        files.append(path.relative_to(folder))
        standing = {e["id"] for e in standing_events(mine)}
        for event in mine:
            if event["kind"] not in ("answer", "rejected", "withdrawn"):
                continue
            rows.append(_answer_row(row, event, standing))
            if (
                not row["excluded"]
                and event["id"] in standing
                and event["item_kind"] == PAIR
                and event["phrase"] is not None
            ):
                firsts.setdefault(event["item_number"], (event, row["code"]))
    if firsts:
        _pooled(config, task, grammar, folder / "pooled.jsonl", firsts)
    _csv(folder / "answers.csv", ANSWER_COLUMNS, rows)
    people = summarise(config, store, grammar)["participants"]
    _csv(folder / "participants.csv", PARTICIPANT_COLUMNS, people)
    return {"label_files": [str(f) for f in files], "pooled_pairs": len(firsts), "rows": len(rows)}


def _open(config: StudyConfig, task: Task, grammar, path: Path, who: str) -> LabelSession:
    path.parent.mkdir(parents=True, exist_ok=True)
    return LabelSession.open(
        path,
        grammar,
        task.task_space,
        config.seed,
        who=who,
        order=config.order,
        repeat_every=config.repeat_every,
        block=config.pairs,
    )


def _label_file(config, task, grammar, path: Path, code: str, events) -> None:
    """Replay one participant's events into their label file."""
    standing = {e["id"] for e in standing_events(events)}
    answers = {e["id"]: e for e in events if e["kind"] == "answer"}
    session = _open(config, task, grammar, path, code)
    try:
        for event in events:
            session.clock = _stamp(event["at"])
            item = Item(event["item_kind"], event["item_number"]) if event["item_kind"] else None
            seconds = event["seconds"]
            if event["kind"] == "answer" and item is not None:
                _answer(config, task, grammar, session, item, event, event["id"] in standing)
            elif event["kind"] == "rejected" and item is not None:
                fields: dict[str, Any] = {
                    "phrase": event["phrase"],
                    "error": decoded(event["error"]),
                    "repeat": item.kind == REPEAT,
                    "seconds": seconds,
                }
                if item.kind in (PRACTICE, CHECK):
                    fields[item.kind] = item.number
                number = item.number if item.kind in (PAIR, REPEAT) else None
                session.add_comment(REJECTED, number, **fields)
            elif event["kind"] == "withdrawn":
                target = answers.get(event["withdraws"])
                if target is not None and target["item_kind"] in (PAIR, REPEAT):
                    session.undo()
    finally:
        session.close()


def _stamp(at: str) -> Callable[[], str]:
    """A clock that tells the time an event was given."""
    return lambda: at


def _answer(config, task, grammar, session: LabelSession, item: Item, event, stands: bool):
    phrase, seconds = event["phrase"], event["seconds"]
    if item.kind == PAIR:
        tau, tau_prime = pictured(config, item, task.task_space)
        if phrase is None:
            session.add_same(item.number, tau, tau_prime, seconds=seconds)
        else:
            session.add_label(item.number, tau, tau_prime, phrase, seconds=seconds)
    elif item.kind == REPEAT:
        session.add_repeat(item.number, phrase, seconds=seconds)
    elif stands:
        known = (config.checks if item.kind == CHECK else config.practice)[item.number]
        fields: dict[str, Any] = {
            item.kind: item.number,
            "phrase": phrase,
            "tau": list(known.tau),
            "tau_prime": list(known.tau_prime),
            "expect": known.expect,
            "seconds": seconds,
        }
        if item.kind == CHECK:
            fields["passed"] = passes(grammar, known, phrase)
        session.add_comment(item.kind, None, **fields)


def _pooled(config, task, grammar, path: Path, firsts: dict) -> None:
    session = LabelSession.open(
        path, grammar, task.task_space, config.seed, who="pooled", order="seed", repeat_every=0
    )
    try:
        for number in sorted(firsts):
            event, code = firsts[number]
            session.clock = _stamp(event["at"])
            tau, tau_prime = pictured(config, Item(PAIR, number), task.task_space)
            session.add_label(
                number, tau, tau_prime, event["phrase"], who=code, seconds=event["seconds"]
            )
    finally:
        session.close()


def _answer_row(row, event, standing: set[int]) -> dict[str, Any]:
    reading = decoded(event["reading"])
    error = decoded(event["error"])
    return {
        "participant": row["code"],
        "platform_id": row["platform_id"] or "",
        "excluded": bool(row["excluded"]),
        "event": event["kind"],
        "item": event["item_kind"] or "",
        "number": "" if event["item_number"] is None else event["item_number"],
        "phrase": event["phrase"] if event["phrase"] is not None else "",
        "meaning": reading["meaning"] if reading else "",
        "passed": "" if event["passed"] is None else bool(event["passed"]),
        "error": error["message"] if error else "",
        "seconds": "" if event["seconds"] is None else event["seconds"],
        "at": event["at"],
        "withdrawn_later": event["kind"] == "answer" and event["id"] not in standing,
    }


def _csv(path: Path, columns, rows) -> None:
    text = io.StringIO()
    writer = csv.DictWriter(text, fieldnames=list(columns), lineterminator="\n")
    writer.writeheader()
    for row in rows:
        writer.writerow({key: _cell(row.get(key)) for key in columns})
    write_text(path, text.getvalue())


def _cell(value: Any) -> Any:
    if isinstance(value, str) and value[:1] in ("=", "+", "-", "@"):
        # A cell a spreadsheet would run as a formula is kept as text.
        return "'" + value
    if isinstance(value, (list, dict)):
        return json.dumps(value)
    return "" if value is None else value
