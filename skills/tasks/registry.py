"""The registry of tasks: a task's command-line name to the factory that builds its
:class:`adverbs.skills.core.protocols.Task`.

A task comes from one of three places, looked up in this order:

1. :func:`register_task` in this process (a script or a notebook);
2. the tasks that ship with adverbs (:data:`SHIPPED`);
3. the ``adverbs.tasks`` entry-point group of every installed distribution: a name and
   ``module:attribute``, a callable that returns the ``Task``. A package adds a skill this way
   without editing ours::

       [project.entry-points."adverbs.tasks"]
       lamp = "adverbs_lamp.task:make_task"

Worker processes (joblib's, a Dask cluster's) do not share the registry of the process that
starts them: :func:`task_source` gives a small :class:`TaskSource` that travels with every
job, and :func:`adopt` builds the task from it in the worker, so a factory registered in
``__main__`` or a notebook (pickled by value with cloudpickle) reaches every worker too.
A task is built once per process and source.
"""

from __future__ import annotations

import re
import threading
import uuid
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cache
from importlib import import_module
from importlib.metadata import entry_points

from adverbs.skills.core.errors import SkillError
from adverbs.skills.core.protocols import Task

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

SHIPPED = {
    "ball-throw": "adverbs.skills.ball_throw.task:make_task",
    "fetch-slide": "adverbs.skills.fetch_slide.task:make_task",
}
"""The tasks adverbs ships, by name, each with its factory's entry point."""
ENTRY_POINT_GROUP = "adverbs.tasks"
"""The entry-point group through which packages add tasks."""
_NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.-]*")


class UnknownTaskError(SkillError, LookupError):
    """No task of that name is registered."""


class TaskLoadError(SkillError, LookupError):
    """A task is registered but cannot be built (its module is missing, its factory failed or
    returned something other than a Task)."""


@dataclass(frozen=True)
class TaskSource:
    """Where one task comes from, small enough to send with every job to a worker.

    Attributes
    ----------
    name : str
        The task's command-line name.
    origin : str
        Who provides it, for people: ``"adverbs 0.2.0"``, a distribution's name and version, or
        ``"register_task"``.
    target : str or None
        ``"module:attribute"`` of the factory, imported where the task is built (shipped and
        entry-point tasks).
    factory : callable or None
        The factory itself (tasks given to :func:`register_task`); it travels pickled with
        the job.
    token : str
        Tells two registrations of one name apart (a notebook cell run again), so a worker
        never builds a stale one from its cache.
    """

    name: str
    origin: str
    target: str | None = None
    factory: Callable[[], Task] | None = field(default=None, compare=False, repr=False)
    token: str = ""

    def describe(self) -> str:
        return self.target or getattr(self.factory, "__qualname__", repr(self.factory))


_lock = threading.Lock()
_registered: dict[str, TaskSource] = {}
_built: dict[TaskSource, Task] = {}


def _adverbs_origin() -> str:
    from adverbs import __version__

    return f"adverbs {__version__}"


@cache
def _installed() -> tuple[dict[str, TaskSource], dict[str, list[str]]]:
    """The entry-point tasks of every installed distribution, and the names provided twice
    (name -> the providers), which are refused rather than picked at random."""
    found: dict[str, TaskSource] = {}
    providers: dict[str, list[str]] = {}
    for entry in entry_points(group=ENTRY_POINT_GROUP):
        dist = getattr(entry, "dist", None)
        origin = f"{dist.name} {dist.version}" if dist is not None else entry.value
        providers.setdefault(entry.name, []).append(origin)
        found.setdefault(entry.name, TaskSource(entry.name, origin, target=entry.value))
    clashes = {name: who for name, who in providers.items() if len(who) > 1}
    return found, clashes


def task_sources() -> dict[str, TaskSource]:
    """Every task this process knows, by name (registered, shipped, installed), sorted."""
    installed, _ = _installed()
    shipped = {
        name: TaskSource(name, _adverbs_origin(), target=target) for name, target in SHIPPED.items()
    }
    merged = {**installed, **shipped, **_registered}
    return dict(sorted(merged.items()))


def task_names() -> list[str]:
    """The names of every task known: shipped, installed and registered."""
    return list(task_sources())


def shadowed() -> dict[str, list[str]]:
    """Entry-point tasks that are not used: name -> why (a clash or a shipped name)."""
    installed, clashes = _installed()
    notes = {
        name: [f"provided by {', '.join(who)}: uninstall all but one"]
        for name, who in clashes.items()
    }
    for name, source in installed.items():
        if name in SHIPPED:
            notes.setdefault(name, []).append(
                f"the entry point of {source.origin} is ignored: {name} ships with adverbs"
            )
    return notes


def task_source(name: str) -> TaskSource:
    """The source of task ``name``; :class:`UnknownTaskError` lists the known ones."""
    with _lock:
        registered = _registered.get(name)
    if registered is not None:
        return registered
    if name in SHIPPED:
        return TaskSource(name, _adverbs_origin(), target=SHIPPED[name])
    installed, clashes = _installed()
    if name in clashes:
        raise TaskLoadError(
            f"task {name!r} is provided by more than one package "
            f"({', '.join(clashes[name])}); uninstall all but one"
        )
    if name in installed:
        return installed[name]
    raise UnknownTaskError(f"unknown task {name!r}; known tasks: {', '.join(task_names())}")


def register_task(name: str, factory: Callable[[], Task]) -> TaskSource:
    """Make ``factory`` (a callable returning a :class:`~adverbs.skills.core.protocols.Task` named
    ``name``) the task ``name`` in this process and in every worker it starts.

    Registering a name again replaces the earlier registration (a notebook cell run twice); a
    shipped or installed task's name is refused, so a script never changes what another
    package's task means.
    """
    if not isinstance(name, str) or not _NAME.fullmatch(name):
        raise ValueError(f"a task name is letters, digits, '-', '_' or '.', got {name!r}")
    if not callable(factory):
        raise TypeError(
            f"register_task({name!r}, ...) needs a callable returning a Task, "
            f"got {type(factory).__name__}"
        )
    installed, _ = _installed()
    if name in SHIPPED or name in installed:
        origin = _adverbs_origin() if name in SHIPPED else installed[name].origin
        raise ValueError(
            f"task {name!r} is provided by {origin}; register yours under another name"
        )
    source = TaskSource(name, "register_task", factory=factory, token=uuid.uuid4().hex)
    with _lock:
        _registered[name] = source
    return source


def adopt(source: TaskSource) -> Task:
    """The task of ``source``, built in this process; a worker calls it with the source the
    job brought, so that :func:`get_task` finds the same task here afterwards."""
    if source.factory is not None:
        with _lock:
            _registered[source.name] = source
    return _build(source)


def get_task(name: str) -> Task:
    """The Task registered under ``name`` (built once per process)."""
    return _build(task_source(name))


def _build(source: TaskSource) -> Task:
    with _lock:
        task = _built.get(source)
    if task is not None:
        return task
    factory = source.factory
    where = f"task {source.name!r} (from {source.origin})"
    if factory is None:
        module, _, attribute = (source.target or "").partition(":")
        if not module or not attribute:
            raise TaskLoadError(f"{where}: {source.target!r} names no module:attribute")
        try:
            factory = import_module(module)
            for name in attribute.split("."):
                factory = getattr(factory, name)
        except Exception as error:  # a missing or broken module of another package
            raise TaskLoadError(
                f"{where} is unavailable: cannot load {source.target} "
                f"({type(error).__name__}: {error})"
            ) from error
    try:
        task = factory()
    except Exception as error:  # any failure inside another package's factory
        raise TaskLoadError(
            f"{where}: building it failed: {type(error).__name__}: {error}"
        ) from error
    if not isinstance(task, Task):
        raise TaskLoadError(
            f"{where}: {source.describe()} returned a "
            f"{type(task).__name__}, not an adverbs.skills.core.protocols.Task"
        )
    if task.name != source.name:
        raise TaskLoadError(
            f"{where}: {source.describe()} returned a task named "
            f"{task.name!r}; the names must agree"
        )
    with _lock:
        _built[source] = task
    return task
