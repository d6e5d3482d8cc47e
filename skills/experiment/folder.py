"""The output folder of an experiment: its trial journal, the check that a rerun is the same
run, and the files the run owns there.

``DIR/trials.jsonl`` is a journal (:mod:`adverbs.skills.storage.journal`): its first line holds the
run's settings, ``{"experiment": {...}, "format": "adverbs-experiment-trials", "version": 1}``;
each further line one finished trial,
``{"trial": {...}}``, appended the moment the trial comes back from its worker; after the
results and plots are written, a line ``{"outputs": [...]}`` names them. So Ctrl-C, a lost
worker or a killed process keeps every finished trial, and the same command again runs only
the missing ones; the results are then those of an uninterrupted run, since every trial draws
its numbers from the seed and its index alone.

A run with other settings (seed, trials, methods, regressor, noise, the content of the labels
or model file, the task, the versions that compute it) is refused, naming what differs, before
any work; ``force`` starts afresh instead, removing the old journal, ``results.json`` and the
plots the journal names. A folder holding a ``results.json`` but no journal (a run that cannot
be checked) is refused likewise. At the end of every run the files an earlier run wrote there
and this one did not redraw (a plot of a method no longer run, or every plot after
``--no-plots``) are removed, so the folder shows one run. Only files the journal names are ever
removed, and only inside the folder. One run at a time writes into a folder: the journal is
locked while a run writes it (:mod:`adverbs.skills.storage.file_lock`), and a second run is refused
naming the process that holds it.
"""

from __future__ import annotations

import hashlib
import json
import os
from collections.abc import Callable
from pathlib import Path
from typing import Any

from adverbs.skills.core.errors import SkillError
from adverbs.skills.storage.file_kinds import TRIAL_JOURNAL, check_output_kind
from adverbs.skills.storage.journal import JournalError, JsonLinesJournal
from adverbs.skills.storage.journal_lines import split_entries

__all__ = ["JOURNAL", "RESULTS", "ExperimentFolderError", "ExperimentFolder", "fingerprint"]

JOURNAL = "trials.jsonl"
RESULTS = "results.json"
VERSION = 1
COMPARED = (
    "task",
    "seed",
    "trials",
    "methods",
    "regressor",
    "noise",
    "labels",
    "model",
    "keep_traces",
    "pairs",
    "versions",
)
LOCKED_HINT = "wait for that run to end, or choose another --out"


class ExperimentFolderError(SkillError, ValueError):
    """The output folder holds another run or a damaged journal."""


def fingerprint(path: str | os.PathLike[str] | None) -> dict[str, str] | None:
    """A label or model file as its path and the SHA-256 of its bytes (what is compared)."""
    if path is None:
        return None
    digest = hashlib.sha256(Path(path).read_bytes()).hexdigest()
    return {"path": str(path), "sha256": digest}


def _shown(key: str, value: Any) -> str:
    if key in ("labels", "model") and isinstance(value, dict):
        return f"{value.get('path')} (sha256 {str(value.get('sha256'))[:12]})"
    return "none" if value is None else json.dumps(value)


def differences(old: dict, new: dict) -> list[str]:
    """What differs between the settings in a journal and this run's, one phrase per key."""
    found = []
    for key in COMPARED:
        before, now = old.get(key), new.get(key)
        if key in ("labels", "model"):
            same = (before or {}).get("sha256") == (now or {}).get("sha256")
        else:
            same = before == now
        if not same:
            found.append(f"{key} {_shown(key, before)} there, {_shown(key, now)} now")
    return found


class ExperimentFolder:
    """One experiment's output folder.

    Parameters
    ----------
    folder : path
    settings : dict
        This run's settings (the keys of ``COMPARED``), JSON-ready.
    trials : int
        How many trials the run has (a journal's trial index must lie below).
    force : bool
        Start afresh when the folder holds another run, instead of refusing.
    say : callable, optional
        Told about repairs and about what ``force`` removed.
    """

    def __init__(
        self,
        folder: str | os.PathLike[str],
        settings: dict,
        trials: int,
        force: bool = False,
        say: Callable[[str], None] | None = None,
    ) -> None:
        self.folder = Path(folder)
        self.journal_path = self.folder / JOURNAL
        self.settings = settings
        self.trials = trials
        self.force = force
        self.say = say or (lambda message: None)
        # A search that never converged may end on an infinite error.
        self._journal = JsonLinesJournal(self.journal_path, non_finite=True)
        self._stale = False
        self._header: dict | None = None  # written with the first trial
        self._made_folder = False

    # Before any work: nothing is changed ------------------------------------------------------

    def check(self) -> None:
        """Refuse (``ExperimentFolderError``) a folder holding another run, unless ``force``,
        and (``OutputPathError``) a ``trials.jsonl`` or ``results.json`` that is no file of
        this kind."""
        check_output_kind(
            self.journal_path, "--out", "the trial journal of a run", {"trials", "cut"}
        )
        check_output_kind(self.folder / RESULTS, "--out", "a run's results", {"results"})
        if not self.journal_path.exists():
            if (self.folder / RESULTS).exists():
                self._refuse(
                    f"{self.folder} holds {RESULTS} but no {JOURNAL}, so its run "
                    "cannot be checked or resumed"
                )
            return
        try:
            entries, _ = split_entries(self.journal_path.read_bytes(), self.journal_path, True)
        except JournalError as error:
            raise ExperimentFolderError(
                f"{error}; pass --force to start afresh, or choose another --out"
            ) from None
        entries = [entry for entry in entries if not entry.comment]
        if not entries:
            return
        found = differences(entries[0].record.get("experiment") or {}, self.settings)
        if found:
            self._refuse(
                f"{self.journal_path} holds the trials of another run: " + "; ".join(found)
            )

    def _refuse(self, message: str) -> None:
        if self.force:
            self._stale = True
            return
        raise ExperimentFolderError(
            f"{message}. Rerun with the same settings to go on, pass --force to start afresh "
            f"(its trials, results and plots are removed), or choose another --out"
        )

    # The run ----------------------------------------------------------------------------------

    def open(self) -> dict[int, dict]:
        """Lock the journal for this run and return the trials already done, by index.

        With ``force`` and another run there, that run's journal, results and plots go first.
        Close with :meth:`release`.
        """
        self.check()
        self._made_folder = not self.folder.exists()
        self._journal.lock(hint=LOCKED_HINT)
        try:
            self.check()  # again, now that no other run can change the journal
            if self._stale:
                self._clear()
            return self._done()
        except BaseException:
            self._journal.close()
            raise

    def _entries(self):
        try:
            entries, repairs = self._journal.recover()
        except JournalError as error:
            raise ExperimentFolderError(f"{error}; pass --force to start afresh") from None
        for message in repairs:
            self.say(f"warning: {message}")
        return [entry for entry in entries if not entry.comment]

    def _done(self) -> dict[int, dict]:
        entries = self._entries()
        if not entries:
            # Written with the first trial, so a run that fails before any (a scheduler out
            # of reach) leaves no journal, nor a folder it made.
            self._header = {
                "experiment": self.settings,
                "format": TRIAL_JOURNAL,
                "version": VERSION,
            }
            return {}
        done: dict[int, dict] = {}
        for entry in entries[1:]:
            trial = entry.record.get("trial")
            if trial is None:
                continue
            index = trial.get("index") if isinstance(trial, dict) else None
            if (
                not isinstance(index, int)
                or isinstance(index, bool)
                or not 0 <= index < self.trials
                or not {"start", "target", "reward", "adverb"} <= set(trial)
            ):
                raise ExperimentFolderError(
                    f"{self.journal_path}:{entry.line}: not a trial of this run; pass --force "
                    "to start afresh"
                )
            done.setdefault(index, trial)
        return done

    def kept(self) -> set[int]:
        """The indices of the trials the journal holds now."""
        return {
            entry.record["trial"].get("index")
            for entry in self._entries()
            if isinstance(entry.record.get("trial"), dict)
        }

    def keep(self, trial: dict) -> None:
        """Append one finished trial; it is on disk when this returns."""
        records = [{"trial": trial}]
        if self._header is not None:
            records.insert(0, self._header)
        self._journal.extend(records)
        self._header = None

    def release(self) -> None:
        """Let go of the journal (another run may write it from now on); a journal and folder
        this run made and wrote nothing to are removed."""
        self._journal.close()
        if self._made_folder:
            try:
                self.folder.rmdir()  # only when empty
            except OSError:
                pass

    def _clear(self) -> None:
        names = self._recorded()
        # The old journal goes while it is locked, and this run locks its new one.
        self.journal_path.unlink()
        self._journal.close()
        for name in sorted(names | {RESULTS}):
            self._remove(name)
        self._journal = JsonLinesJournal(self.journal_path, non_finite=True).lock(hint=LOCKED_HINT)
        self.say(
            f"--force: removed the earlier run's {JOURNAL}, {RESULTS} and plots from {self.folder}"
        )
        self._stale = False

    # After the results are written ------------------------------------------------------------

    def _recorded(self) -> set[str]:
        names: set[str] = set()
        for entry in self._entries():
            outputs = entry.record.get("outputs")
            if isinstance(outputs, list):
                names.update(name for name in outputs if isinstance(name, str))
        return names

    def _remove(self, name: str) -> Path | None:
        # Only a plain file directly inside the folder: a crafted journal naming ../x or an
        # absolute path removes nothing.
        path = self.folder / name
        if Path(name).name != name or name in ("", ".", "..", JOURNAL) or not path.is_file():
            return None
        path.unlink()
        return path

    def record_outputs(self, written: list[Path]) -> list[Path]:
        """Name this run's files in the journal and remove those an earlier run wrote that
        this one did not; return the removed ones."""
        names = sorted({Path(p).name for p in written})
        with self._journal.lock(hint=LOCKED_HINT):
            removed = [
                path
                for name in sorted(self._recorded() - set(names))
                if (path := self._remove(name)) is not None
            ]
            self._journal.append({"outputs": names})
        return removed
