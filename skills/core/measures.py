"""Where a grammar's measured axes lie in a task's coordinates, and the displacement a phrase's
amounts measure there.

A task says how each measured axis of its grammar maps onto one of its task coordinates
(:attr:`adverbs.skills.core.protocols.Task.axis_coordinates`): the coordinate's name and the
change of that coordinate per unit of the axis's positive direction. Ball-Throw's ``speed``
axis is measured in seconds sooner, so one unit of it is ``-1`` s of ``t_goal``; Fetch Slide's
``horizontal`` axis is the picture's right, the robot's ``-y``. A task's outcomes are in the
same coordinates as its parameters, so the same map says how far an outcome should move.

A task that declares nothing has no measured axes here: its searchers read amounts as nothing
more than the degree words beside them.
"""

from __future__ import annotations

from collections.abc import Sequence

from adverbs.skills.core.errors import SkillError

__all__ = ["AxisCoordinateError", "axis_coordinates", "measured_displacement"]


class AxisCoordinateError(SkillError, ValueError):
    """A task's ``axis_coordinates`` name an axis or coordinate that does not exist."""


def axis_coordinates(task, grammar) -> tuple[tuple[int, float] | None, ...]:
    """Per axis of ``grammar``: ``(index of the task coordinate, factor)``, or ``None``."""
    declared = dict(getattr(task, "axis_coordinates", None) or {})
    names = list(task.task_space.names)
    unknown = [axis for axis in declared if axis not in grammar.axes]
    if unknown:
        raise AxisCoordinateError(
            f"task {task.name!r} maps axes {unknown} onto its coordinates, but grammar "
            f"{grammar.name!r} has the axes {', '.join(grammar.axes)}"
        )
    found: list[tuple[int, float] | None] = []
    for axis in grammar.axes:
        if axis not in declared:
            found.append(None)
            continue
        coordinate, factor = declared[axis]
        if coordinate not in names:
            raise AxisCoordinateError(
                f"task {task.name!r} maps axis {axis!r} onto {coordinate!r}, which is none of "
                f"its coordinates ({', '.join(names)})"
            )
        found.append((names.index(coordinate), float(factor)))
    return tuple(found)


def measured_displacement(amounts: Sequence, coordinates: Sequence) -> dict[int, float]:
    """Task coordinate index -> displacement, for the axes whose amount a phrase measures."""
    moved: dict[int, float] = {}
    for amount, where in zip(amounts, coordinates):
        if amount is None or where is None:
            continue
        index, factor = where
        moved[index] = moved.get(index, 0.0) + float(amount) * factor
    return moved
