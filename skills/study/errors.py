"""The errors of a study, under the one error base of :mod:`adverbs.skills`."""

from __future__ import annotations

from pathlib import Path

from adverbs.skills.core.errors import SkillError

__all__ = ["StudyError", "StudyFileError"]


class StudyError(SkillError):
    """A study that cannot be run, served or exported as asked."""


class StudyFileError(StudyError, ValueError):
    """A study file that cannot be read: ``path``, 1-based ``line`` and ``column`` say where."""

    def __init__(self, path: str | Path, line: int | None, column: int | None, message: str):
        self.path, self.line, self.column, self.message = str(path), line, column, message
        where = self.path
        if line is not None:
            where += f":{line}" + (f":{column}" if column is not None else "")
        super().__init__(f"{where}: {message}")
