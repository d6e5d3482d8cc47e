"""The registry of tasks: a task's command-line name to the factory that builds its
:class:`adverbs.skills.core.Task`, imported only when that task is asked for."""

from __future__ import annotations

from functools import lru_cache
from importlib import import_module

from adverbs.skills.core import Task
from adverbs.skills.errors import SkillError

TASKS = {
    "ball-throw": "adverbs.skills.ball_throw.task:make_task",
    "fetch-slide": "adverbs.skills.fetch_slide.task:make_task",
}


class UnknownTaskError(SkillError, LookupError):
    """No task of that name is registered."""


@lru_cache(maxsize=None)
def get_task(name: str) -> Task:
    """The Task registered under ``name`` (built once per process)."""
    try:
        target = TASKS[name]
    except KeyError:
        raise UnknownTaskError(f"unknown task {name!r}; known tasks: {', '.join(sorted(TASKS))}") from None
    module, _, attribute = target.partition(":")
    try:
        factory = getattr(import_module(module), attribute)
    except (ImportError, AttributeError) as exc:
        raise UnknownTaskError(f"task {name!r} is unavailable: cannot load {target} ({exc})") from None
    return factory()
