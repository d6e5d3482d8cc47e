"""Tasks by name: the registry that maps a task's command-line name to the factory that builds
its :class:`~adverbs.skills.core.Task` (shipped tasks, other packages' ``adverbs.tasks`` entry
points, and tasks registered in this process). The names below are
:mod:`adverbs.skills.tasks.registry`'s."""

from __future__ import annotations

from adverbs.skills.tasks.registry import (
    ENTRY_POINT_GROUP,
    SHIPPED,
    TaskLoadError,
    TaskSource,
    UnknownTaskError,
    adopt,
    get_task,
    register_task,
    task_names,
    task_source,
    task_sources,
)

__all__ = [
    "SHIPPED",
    "ENTRY_POINT_GROUP",
    "TaskSource",
    "UnknownTaskError",
    "TaskLoadError",
    "register_task",
    "task_source",
    "task_sources",
    "task_names",
    "get_task",
    "adopt",
]
