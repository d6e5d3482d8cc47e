"""The Fetch Slide experiment as a :class:`adverbs.skills.core.protocols.Task`.

Task space: the puck goal ``tau = (x, y)`` in metres
(:data:`adverbs.skills.fetch_slide.skill.TASK_SPACE`); an execution's result is where the puck came
to rest.

Error: the distance in metres between where the puck rests and the target, the env's dense
reward negated; reward-based searchers minimise it.

Convergence: the env's own success test, the puck resting within 5 cm of the target (its
``distance_threshold``), for every method.
"""

from __future__ import annotations

from pathlib import Path
from types import ModuleType

import numpy as np

from adverbs.skills.core.protocols import Task
from adverbs.skills.fetch_slide.env import SUCCESS_RADIUS
from adverbs.skills.tasks.parts import RobotRenderer, plot_shown_search, task_grammar

GRAMMAR = "fetch-slide"


def error(result: np.ndarray, target: np.ndarray) -> float:
    """Distance in metres between where the puck rests and the target (the env's dense cost)."""
    diff = np.asarray(result, dtype=float)[:2] - np.asarray(target, dtype=float)[:2]
    return float(np.sqrt(diff @ diff))


def converged(result: np.ndarray, target: np.ndarray) -> bool:
    """The env's success test: the puck rests within 5 cm of the target."""
    return error(result, target) < SUCCESS_RADIUS


def make_skill():
    from adverbs.skills.fetch_slide.skill import FetchSlideSkill

    return FetchSlideSkill.load()


def make_labeller(noise: float, rng: np.random.Generator):
    """The crowd worker at one noise level: ``perception = 0.05 noise`` m,
    ``threshold_spread = noise``, ``omission = noise / 2``, ``synonyms = min(1, 2 noise)``."""
    from adverbs.skills.fetch_slide.labeller import CrowdWorker

    return CrowdWorker.at_noise(task_grammar(GRAMMAR), noise, rng)


def make_measuring_labeller(noise: float, rng: np.random.Generator):
    """The crowd worker at one noise level (as :func:`make_labeller`) who says centimetres,
    each off by a person's estimation error (15 %)."""
    from adverbs.skills.fetch_slide.labeller import CrowdWorker

    return CrowdWorker.at_noise(task_grammar(GRAMMAR), noise, rng, quantities=True)


def plot_search_from_above(results: dict, out_dir: str | Path, method: str = "asg") -> list[Path]:
    """The paper's Fig. 2b: one trial's adverb search seen from above, one puck per execution,
    each phrase the worker said written beside the step it asked for.

    The trial is ``results["shown_trial"]`` (trial 0 when unset); its record holds where each
    puck rested and what the worker said.
    """
    from adverbs.skills.fetch_slide.render import search_picture

    return plot_shown_search(results, out_dir, search_picture, method)


class FetchSlideRenderer(RobotRenderer):
    """Fetch Slide's pictures and words (the :class:`~adverbs.skills.core.protocols.Renderer`
    protocol): the table seen from above, drawn by :mod:`adverbs.skills.fetch_slide.render`, and the
    search seen from above as the experiment's own plot."""

    @staticmethod
    def render() -> ModuleType:
        from adverbs.skills.fetch_slide import render

        return render


def make_task() -> Task:
    from adverbs.skills.fetch_slide.skill import TASK_SPACE

    return Task(
        name="fetch-slide",
        grammar=GRAMMAR,
        make_skill=make_skill,
        make_labeller=make_labeller,
        error=error,
        converged=converged,
        convergence_error=SUCCESS_RADIUS,
        task_space=TASK_SPACE,
        default_regressor="svr",
        training_pairs=50,
        rollouts_per_update=5,
        paper={"pi2cma": 16.3, "asg": 3.6, "adverb_worth": 4.6},
        trials=18,
        # The same exploration as Ball-Throw's: a floor of a tenth of each range gives PI²-CMA
        # its best figures here too (18 trials, seed 0, paper_episodes: floor 0.01 -> 62.5,
        # 0.05 -> 34.7, 0.1 -> 26.1): the strongest baseline of those tried.
        exploration=(0.25, 0.1, 0.5),
        error_label="distance to the target (m)",
        renderer=FetchSlideRenderer,
        # The picture's up is the world's +x, its right the robot's right, -y.
        axis_coordinates={"vertical": ("x", 1.0), "horizontal": ("y", -1.0)},
        make_measuring_labeller=make_measuring_labeller,
    )
