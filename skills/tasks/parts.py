"""What the task modules of the bodies share: one grammar per process, a renderer whose words
and pictures are one render module's, and the experiment's plot of the shown trial's search.

A body's render module gives the words of a :class:`~adverbs.skills.core.protocols.Renderer`
as ``describe(result)``, ``describe_target(target)`` and ``describe_step(delta)``; a robot
body's gives its pictures as ``execution_picture(path, result, target, gripper_path, title,
previous)``, ``pair_picture(path, first, second, title)`` and ``search_picture(path, results,
target, phrases, title)``. The module is imported only when a picture or a word is asked for,
so that listing the tasks never loads a body's drawing code.
"""

from __future__ import annotations

from collections.abc import Callable
from functools import cache
from pathlib import Path
from types import ModuleType

__all__ = ["task_grammar", "plot_shown_search", "ModuleRenderer", "RobotRenderer"]


@cache
def task_grammar(name: str):
    """The grammar ``name``, read once per process: a crowd of simulated people shares one
    (immutable) grammar."""
    from adverbs import load_grammar

    return load_grammar(name)


def plot_shown_search(
    results: dict,
    out_dir: str | Path,
    search_picture: Callable[..., Path],
    method: str = "asg",
    name: str = "search_from_above.png",
) -> list[Path]:
    """``search_picture`` of one trial's adverb search by ``method``, written as ``name`` in
    ``out_dir``, titled with the trial, the method and how many phrases were said; none when
    the trial's record holds no search by ``method``.

    The trial is ``results["shown_trial"]`` (trial 0 when unset); its record holds each
    execution's result and what the person said.
    """
    trial = int(results.get("shown_trial") or 0)
    runs = results["per_trial"][trial].get("adverb") or [{}]
    run = runs[0].get(method)
    if not run or "results" not in run:
        return []
    said = sum(phrase is not None for phrase in run["phrases"])
    path = Path(out_dir) / name
    search_picture(
        path,
        run["results"],
        results["per_trial"][trial]["target"],
        run["phrases"],
        title=f"trial {trial}, {method}: {said} phrase{'' if said == 1 else 's'}"
        + ("" if run["converged"] else " (not converged)"),
    )
    return [path]


class ModuleRenderer:
    """The words of a :class:`~adverbs.skills.core.protocols.Renderer`, from the body's render
    module (:meth:`render`, which a body's renderer gives)."""

    @staticmethod
    def render() -> ModuleType:
        """The body's render module."""
        raise NotImplementedError

    def describe(self, outcome) -> str:
        return self.render().describe(outcome.result)

    def describe_target(self, target) -> str:
        return self.render().describe_target(target)

    def describe_step(self, delta) -> str:
        return self.render().describe_step(delta)


class RobotRenderer(ModuleRenderer):
    """A robot body's pictures and words: each execution with the gripper's path the skill
    kept (``outcome.info["trajectory"]["gripper"]``), a pair side by side, and the shown
    trial's search as the experiment's own plot (:func:`plot_shown_search`)."""

    def execution(self, outcome, target, path, title=None, previous=None):
        trajectory = outcome.info.get("trajectory") or {}
        gripper = trajectory.get("gripper") if isinstance(trajectory, dict) else None
        return self.render().execution_picture(
            path,
            outcome.result,
            target,
            gripper_path=gripper,
            title=title,
            previous=None if previous is None else previous.result,
        )

    def pair(self, first, second, path, title=None):
        return self.render().pair_picture(path, first.result, second.result, title=title)

    def plots(self, results: dict, out_dir: str | Path) -> list[Path]:
        return plot_shown_search(results, out_dir, self.render().search_picture)
