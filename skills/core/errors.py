"""The one error base of :mod:`adverbs.skills`, under the toolkit's :class:`~adverbs.AdverbError`.

Every error a user can cause here derives from :class:`SkillError`: a task parameter outside its
space (:class:`~adverbs.skills.core.protocols.TaskParameterError`), a throw that never reaches the
wall (:class:`~adverbs.skills.ball_throw.physics.NoImpactError`), a malformed or foreign label file
(:class:`~adverbs.skills.labels.label_file.LabelFileError`), journal
(:class:`~adverbs.skills.storage.journal_lines.JournalError`), a journal another process is writing
(:class:`~adverbs.skills.storage.file_lock.FileLockedError`), teaching transcript
(:class:`~adverbs.skills.human.transcript.TranscriptError`), build checkpoint
(:class:`~adverbs.skills.fetch_slide.checkpoint.CheckpointError`) or skill file
(:class:`~adverbs.skills.fetch_slide.skill.SkillFileError`), and a task name nobody registered
(:class:`~adverbs.skills.tasks.registry.UnknownTaskError`). Each keeps the built-in base its callers
catch (``ValueError``, ``LookupError``). The command line turns any :class:`AdverbError` into its
message and exit status 2 in one place (:func:`adverbs.cli.main.main`); anything else is a bug and
surfaces as a traceback.
"""

from __future__ import annotations

from adverbs.errors import AdverbError

__all__ = ["SkillError"]


class SkillError(AdverbError):
    """Base of every error of :mod:`adverbs.skills` that bad input causes."""
