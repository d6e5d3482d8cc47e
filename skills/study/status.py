"""The researcher's view of a study: progress per participant and per pair, and exclusions.

:func:`summarise` reads the store at one moment into plain records; :func:`status_text`
prints them for ``adverbs study status`` and the researcher's page, :func:`status_json` gives
them as JSON (``adverbs study status --json``, ``/researcher/SECRET/status.json``).
"""

from __future__ import annotations

import statistics
from datetime import datetime, timezone
from typing import Any

from adverbs.skills.study.config import StudyConfig
from adverbs.skills.study.plan import CHECK, PAIR, REPEAT, passes
from adverbs.skills.study.store import StudyStore, standing_events

__all__ = ["summarise", "status_text", "status_json"]


def _when(clock: float) -> str:
    return datetime.fromtimestamp(clock, timezone.utc).isoformat(timespec="seconds")


def summarise(config: StudyConfig, store: StudyStore | None, grammar) -> dict[str, Any]:
    """Every participant's and every pair's progress (see the module docstring); a study
    without a store (nobody has joined) has none."""
    participants, assignments, events = store.everything() if store is not None else ([], {}, [])
    by_participant: dict[int, list] = {}
    for event in events:
        by_participant.setdefault(event["participant"], []).append(event)
    people: list[dict[str, Any]] = []
    held: dict[int, int] = {}
    answered: dict[int, int] = {}
    labelled: dict[int, int] = {}
    for row in participants:
        mine = by_participant.get(row["id"], [])
        standing = standing_events(mine)
        pairs = [e for e in standing if e["item_kind"] == PAIR]
        checks = [e for e in standing if e["item_kind"] == CHECK]
        passed = sum(
            1
            for e in checks
            if passes(grammar, config.checks[e["item_number"]], e["phrase"])
            if e["item_number"] < len(config.checks)
        )
        seconds = [e["seconds"] for e in pairs if e["seconds"] is not None]
        excluded = bool(row["excluded"])
        people.append(
            {
                "code": row["code"],
                "platform_id": row["platform_id"],
                "session_id": row["session_id"],
                "joined_at": row["joined_at"],
                "consent": row["consent"],
                "completed_at": row["completed_at"],
                "last_active": _when(row["active"]),
                "pairs": len(assignments.get(row["id"], [])),
                "answered": len(pairs),
                "labels": sum(1 for e in pairs if e["phrase"] is not None),
                "repeats": sum(1 for e in standing if e["item_kind"] == REPEAT),
                "checks": len(checks),
                "checks_passed": passed,
                "excluded": excluded,
                "rejected": sum(1 for e in mine if e["kind"] == "rejected"),
                "withdrawn": sum(1 for e in mine if e["kind"] == "withdrawn"),
                "median_seconds": round(statistics.median(seconds), 1) if seconds else None,
            }
        )
        counts = not excluded and row["consent"] != "declined"
        for pair in assignments.get(row["id"], []):
            held[pair] = held.get(pair, 0) + counts
        for event in pairs if counts else ():
            number = event["item_number"]
            answered[number] = answered.get(number, 0) + 1
            labelled[number] = labelled.get(number, 0) + (event["phrase"] is not None)
    pair_rows = [
        {
            "pair": pair,
            "held": held.get(pair, 0),
            "answered": answered.get(pair, 0),
            "labels": labelled.get(pair, 0),
        }
        for pair in range(config.pairs)
    ]
    return {
        "study": str(config.folder),
        "task": config.task,
        "pairs": config.pairs,
        "pairs_per_participant": config.pairs_per_participant,
        "assignment": config.assignment,
        "participants": people,
        "per_pair": pair_rows,
        "totals": {
            "participants": len(people),
            "finished": sum(1 for p in people if p["completed_at"]),
            "declined": sum(1 for p in people if p["consent"] == "declined"),
            "excluded": sum(1 for p in people if p["excluded"]),
            "answers": sum(p["answered"] for p in people),
            "labels": sum(p["labels"] for p in people),
            "rejected": sum(p["rejected"] for p in people),
        },
    }


def status_json(config: StudyConfig, store: StudyStore | None, grammar) -> dict[str, Any]:
    """The study's progress as one JSON object, for ``adverbs study status --json``."""
    return summarise(config, store, grammar)


def _spread(values: list[int]) -> str:
    if not values:
        return "none"
    low, high = min(values), max(values)
    return f"{low}" if low == high else f"{low} to {high}"


def status_text(config: StudyConfig, store: StudyStore | None, grammar) -> str:
    """The status as the researcher reads it."""
    summary = summarise(config, store, grammar)
    totals, people = summary["totals"], summary["participants"]
    labelling = totals["participants"] - totals["finished"] - totals["declined"]
    lines = [
        f"study {summary['study']}: {config.task}, {config.pairs} pairs, "
        f"{config.pairs_per_participant} per participant ({config.assignment})",
        f"participants: {totals['participants']} ({totals['finished']} finished, "
        f"{labelling} labelling, {totals['declined']} declined), {totals['excluded']} excluded",
        f"answers: {totals['answers']} ({totals['labels']} labels), "
        f"{totals['rejected']} rejected attempt(s)",
    ]
    if people:
        lines += ["", "participant  platform id               answered  labels  checks  status"]
        for p in people:
            if p["consent"] == "declined":
                state = "declined"
            else:
                state = "finished" if p["completed_at"] else f"active {p['last_active']}"
            if p["excluded"]:
                state += ", excluded"
            lines.append(
                f"{p['code']:<12} {(p['platform_id'] or '-'):<25} "
                f"{p['answered']:>3}/{p['pairs']:<5} {p['labels']:>6}  "
                f"{p['checks_passed']:>2}/{p['checks']:<4} {state}"
            )
    rows = summary["per_pair"]
    lines += [
        "",
        f"pairs: each held by {_spread([r['held'] for r in rows])} participant(s), "
        f"answered {_spread([r['answered'] for r in rows])} time(s) (pair: answered/held)",
    ]
    lines += [
        "  " + "  ".join(f"{r['pair']:>3}: {r['answered']}/{r['held']}" for r in rows[i : i + 8])
        for i in range(0, len(rows), 8)
    ]
    excluded = [p for p in people if p["excluded"]]
    if excluded:
        lines += ["", "excluded (failed more than the known-answer checks allow):"]
        lines += [
            f"  {p['code']}: passed {p['checks_passed']} of {p['checks']} check(s)"
            for p in excluded
        ]
    return "\n".join(lines) + "\n"
