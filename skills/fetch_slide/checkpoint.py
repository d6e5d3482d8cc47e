"""The checkpoint of a build: one JSON line per finished goal, so an interrupted build resumes.

The first line is the build's header (its
:class:`~adverbs.skills.fetch_slide.goal_search.BuildConfig`), each further line the record of
one finished goal (:func:`~adverbs.skills.fetch_slide.goal_search.search_goal`), appended
through :mod:`adverbs.skills.storage.journal` the moment the goal is done. The checkpoint is
locked while a build appends to it, so a second build on it is refused naming the first; a file
that is not a checkpoint (a label file, a model) is refused before anything in it is read or
repaired.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

from adverbs.skills.core.errors import SkillError
from adverbs.skills.fetch_slide.goal_search import BuildConfig
from adverbs.skills.storage.file_kinds import check_output_kind
from adverbs.skills.storage.journal import JournalError, JsonLinesJournal

__all__ = ["CheckpointError", "open_checkpoint"]


class CheckpointError(SkillError, ValueError):
    """A checkpoint file is malformed or belongs to another build."""


def open_checkpoint(
    path: Path, config: BuildConfig, say: Callable[[str], None] | None = None
) -> tuple[JsonLinesJournal, dict[int, dict[str, Any]]]:
    """Make ``path`` ready for this build's goals; return it and the goals it already holds.

    The first line is the build's header (its config), the others one finished goal each. A
    last line cut short by an interruption is dropped (its goal is searched again, or, when it
    was the header, the header is written again), each repair reported through ``say``. Another
    build's file, or one whose first line is no header, is refused.

    Returns
    -------
    journal : JsonLinesJournal
        The checkpoint, to append finished goals to.
    done : dict
        The goal records it holds, by grid index.

    The journal is returned locked: close it when the build ends.

    Raises
    ------
    CheckpointError
        A line is not a JSON object, the header is missing or another build's, or a goal
        record lacks its index or samples (file and line in the message).
    adverbs.io.paths.OutputPathError
        The file is not a checkpoint.
    adverbs.skills.storage.file_lock.FileLockedError
        Another build is writing it.
    """
    # An unreached goal's best distance is infinite.
    journal = JsonLinesJournal(path, non_finite=True).lock(
        hint="wait for that build to end, or pass another --checkpoint"
    )
    try:
        return _read(journal, path, config, say)
    except BaseException:
        journal.close()
        raise


def _read(journal: JsonLinesJournal, path: Path, config: BuildConfig, say):
    check_output_kind(path, "--checkpoint", "a build checkpoint", {"checkpoint", "cut"})
    try:
        entries, repairs = journal.recover()
    except JournalError as error:
        raise CheckpointError(str(error)) from None
    for message in repairs:
        if say is not None:
            say(message)
    entries = [entry for entry in entries if not entry.comment]
    if not entries:
        journal.append({"config": config.to_json()})
        return journal, {}
    header, *goals = entries
    if "config" not in header.record:
        raise CheckpointError(
            f"{path}:{header.line}: the first line of a checkpoint must be its build's header "
            f'{{"config": ...}}, found a line with {sorted(header.record)}; pass another '
            "--checkpoint"
        )
    if header.record["config"] != config.to_json():
        raise CheckpointError(
            f"{path}:{header.line}: the checkpoint belongs to a build with "
            f"{header.record['config']}, not {config.to_json()}; pass another --checkpoint or "
            "the same settings"
        )
    done: dict[int, dict[str, Any]] = {}
    for entry in goals:
        if "index" not in entry.record or "samples" not in entry.record:
            raise CheckpointError(f"{path}:{entry.line}: a goal record needs 'index' and 'samples'")
        index = entry.record["index"]
        if not isinstance(index, int) or isinstance(index, bool) or index < 0:
            raise CheckpointError(
                f"{path}:{entry.line}: 'index' must be a goal number, got {index!r}"
            )
        done[index] = entry.record
    return journal, done
