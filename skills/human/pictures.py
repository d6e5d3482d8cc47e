"""The pictures a person judges, drawn by the task's own renderer.

A :class:`~adverbs.skills.core.protocols.Task` names its renderer in ``task.renderer``, a callable
that returns an object of the :class:`~adverbs.skills.core.protocols.Renderer` protocol:
``execution(outcome, target, path, title=None)`` (one execution beside the target, ``target``
possibly ``None``), ``pair(first, second, path, title=None)`` (two executions side by side, the
second to be described relative to the first), and optionally ``describe(outcome)``,
``describe_target(target)`` and ``describe_step(delta)``, one line in words each. An ``execution``
that takes a ``previous`` keyword is given the execution before (an
:class:`~adverbs.skills.core.protocols.Outcome`), which it draws faded; one that does not is called
without it. A task without a renderer works in text.

A picture that cannot be drawn costs the person the picture, never the session: the failure is
reported once on stderr and the text summary carries on. Likewise a ``describe`` that fails on
a result is reported once and the summary falls back to the task-space numbers.
"""

from __future__ import annotations

import inspect
import sys
from pathlib import Path
from typing import IO, Any

import numpy as np
from numpy.typing import ArrayLike

from adverbs.io.atomic import write_bytes
from adverbs.skills.core.protocols import Outcome, Task, TaskSpace

DESCRIBE_FAILURES = (ValueError, TypeError, LookupError, ArithmeticError)
"""What a renderer's ``describe`` raises for a result it cannot put into words (a result of
another length or of non-numbers)."""


def format_point(values: ArrayLike, space: TaskSpace) -> str:
    """``t_goal 2.00 s, y_goal +3.00 m``: a point of task space in its names and units."""
    units = tuple(space.units) + ("",) * (space.dim - len(space.units))
    return ", ".join(
        f"{name} {float(v):+.3g}{(' ' + unit) if unit else ''}"
        for name, v, unit in zip(space.names, np.asarray(values, dtype=float), units)
    )


class Pictures:
    """Draws executions of one task into a folder, through the task's renderer.

    Parameters
    ----------
    task : Task
        Its ``renderer`` draws the pictures and words; its task space gives the text summaries.
    folder : path
        Where the PNGs go.
    enabled : bool
        ``False`` draws nothing (the text summaries still use the renderer's words).
    stderr : text stream
        Where a failure to draw is reported.
    """

    def __init__(
        self, task: Task, folder: str | Path, enabled: bool = True, stderr: IO[str] | None = None
    ) -> None:
        self.task_name = task.name
        self.space = task.task_space
        self.folder = Path(folder)
        self.enabled = enabled
        self.stderr = stderr if stderr is not None else sys.stderr
        self._renderer: Any = None
        self._reported: set[str] = set()
        if task.renderer is None:
            if enabled:
                self._report(
                    "pictures",
                    f"{task.name} has no renderer (Task.renderer)",
                    "going on with text only",
                )
            return
        try:
            self._renderer = task.renderer()
        except Exception as error:  # any failure inside another package's renderer
            self._report(
                "pictures",
                f"no pictures for {task.name}: making its renderer failed "
                f"({type(error).__name__}: {error})",
                "going on with text only",
            )

    def _report(self, kind: str, message: str, going_on: str) -> None:
        """Say once per ``kind`` of failure what failed and how the session goes on."""
        if kind not in self._reported:
            print(f"note: {message}; {going_on}", file=self.stderr)
        self._reported.add(kind)

    def _in_words(self, function: str, values) -> str | None:
        """The renderer's ``function(values)``, or ``None`` when it has none or it fails."""
        describe = getattr(self._renderer, function, None)
        if describe is None:
            return None
        try:
            return str(describe(values))
        except DESCRIBE_FAILURES as error:
            self._report(
                function,
                f"the {self.task_name} renderer's {function} failed "
                f"({type(error).__name__}: {error})",
                "going on with the task-space numbers",
            )
            return None

    def describe(self, outcome: Outcome) -> str:
        """One line about what ``outcome`` achieved."""
        words = self._in_words("describe", outcome)
        text = words if words is not None else format_point(outcome.result, self.space)
        if outcome.info.get("off_table"):
            text += " (pushed off the table)"
        return text

    def describe_step(self, delta: np.ndarray) -> str | None:
        """A step ``δτ`` in the renderer's words, or ``None`` when it has none for steps."""
        return self._in_words("describe_step", delta)

    def describe_target(self, target: np.ndarray) -> str:
        """One line about what ``target`` asks for."""
        words = self._in_words("describe_target", target)
        if words is not None:
            return words
        return format_point(target, self.space)

    def execution(
        self,
        outcome: Outcome,
        target: np.ndarray | None,
        name: str,
        title: str | None = None,
        previous: Outcome | None = None,
    ) -> Path | None:
        """Draw ``outcome`` beside ``target`` (and ``previous``, faded, when the renderer
        draws it) as ``name``.png (and ``current.png``)."""
        before = {} if previous is None else {"previous": previous}
        return self._draw(
            lambda path: self._call("execution", outcome, target, path, title=title, **before), name
        )

    def pair(
        self, first: Outcome, second: Outcome, name: str, title: str | None = None
    ) -> Path | None:
        """Draw two outcomes side by side as ``name``.png (and ``current.png``)."""
        return self._draw(lambda path: self._call("pair", first, second, path, title=title), name)

    def _call(self, method: str, *arguments, **keywords):
        """The renderer's ``method``, given only the optional keywords it takes."""
        render = getattr(self._renderer, method, None)
        if render is None:
            raise LookupError(f"the {self.task_name} renderer has no {method}")
        parameters = inspect.signature(render).parameters
        if not any(p.kind is p.VAR_KEYWORD for p in parameters.values()):
            optional = ("previous", "title")
            keywords = {k: v for k, v in keywords.items() if k in parameters or k not in optional}
        return render(*arguments, **keywords)

    def _draw(self, render, name: str) -> Path | None:
        if not self.enabled or self._renderer is None:
            return None
        path = self.folder / f"{name}.png"
        try:
            render(path)
        except Exception as error:  # any failure inside a plotting library
            self._report(
                "pictures",
                f"drawing {path} failed ({type(error).__name__}: {error})",
                "going on with text only",
            )
            return None
        current = self.folder / "current.png"
        try:
            write_bytes(current, path.read_bytes())
        except OSError as error:
            self._report(
                "current",
                f"cannot update {current} ({error.strerror or error})",
                f"each picture is still written as its own file, such as {path.name}",
            )
        return path
