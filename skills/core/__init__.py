"""The protocols every skill, labeller, renderer and searcher implements, the one search loop
that runs any searcher against any skill, and the error base of :mod:`adverbs.skills`.

A task package needs only the names here: ``Task``, ``TaskSpace``, ``Outcome`` and the
protocols.
"""

from __future__ import annotations

from adverbs.skills.core.errors import SkillError
from adverbs.skills.core.protocols import (
    Labeller,
    Outcome,
    Renderer,
    Searcher,
    Skill,
    Task,
    TaskParameterError,
    TaskSpace,
)
from adverbs.skills.core.search import SearchResult, run_search

__all__ = [
    "SkillError",
    "TaskParameterError",
    "TaskSpace",
    "Outcome",
    "Skill",
    "Labeller",
    "Searcher",
    "Renderer",
    "Task",
    "SearchResult",
    "run_search",
]
