"""The Fetch Place experiment as a :class:`adverbs.skills.core.protocols.Task`.

Task space: the place ``tau = (x, y, z)`` in metres
(:data:`adverbs.skills.fetch_place.skill.TASK_SPACE`); an execution's result is where the block
is at the end of the episode. The person's target is hidden from the robot, which learns it only
from the phrases.

Error: the distance in metres between the block and the target, the dense reward of the env
negated; reward-based searchers minimise it (PI²-CMA with 5 rollouts per update, as on Fetch
Slide).

Convergence: the env's own success test, the block within 5 cm of the target (its
``distance_threshold``), for every method. The noiseless worker has nothing to say about a block
within 2 cm of the target on every axis, a box well inside that sphere.
"""

from __future__ import annotations

from pathlib import Path
from types import ModuleType

import numpy as np

from adverbs.skills.core.protocols import Task
from adverbs.skills.fetch_place.env import SUCCESS_RADIUS
from adverbs.skills.tasks.parts import RobotRenderer, plot_shown_search, task_grammar

GRAMMAR = "fetch-place"


def error(result: np.ndarray, target: np.ndarray) -> float:
    """Distance in metres between the block and the target (the env's dense cost)."""
    diff = np.asarray(result, dtype=float)[:3] - np.asarray(target, dtype=float)[:3]
    return float(np.sqrt(diff @ diff))


def converged(result: np.ndarray, target: np.ndarray) -> bool:
    """The env's success test: the block lies within 5 cm of the target."""
    return error(result, target) < SUCCESS_RADIUS


def make_skill():
    from adverbs.skills.fetch_place.skill import FetchPlaceSkill

    return FetchPlaceSkill()


def make_labeller(noise: float, rng: np.random.Generator):
    """The crowd worker at one noise level, as Fetch Slide's: ``perception = 0.05 noise`` m,
    ``threshold_spread = noise``, ``omission = noise / 2``, ``synonyms = min(1, 2 noise)``."""
    from adverbs.skills.fetch_place.labeller import CrowdWorker

    return CrowdWorker.at_noise(task_grammar(GRAMMAR), noise, rng)


def make_measuring_labeller(noise: float, rng: np.random.Generator):
    """The crowd worker at one noise level (as :func:`make_labeller`) who says centimetres,
    each off by a person's estimation error (15 %)."""
    from adverbs.skills.fetch_place.labeller import CrowdWorker

    return CrowdWorker.at_noise(task_grammar(GRAMMAR), noise, rng, quantities=True)


def plot_search_from_above(results: dict, out_dir: str | Path, method: str = "asg") -> list[Path]:
    """One trial's adverb search seen from above and from the side, one block per execution,
    each phrase the worker said written beside the step it asked for.

    The trial is ``results["shown_trial"]`` (trial 0 when unset); its record holds where each
    block was placed and what the worker said.
    """
    from adverbs.skills.fetch_place.render import search_picture

    return plot_shown_search(results, out_dir, search_picture, method)


class FetchPlaceRenderer(RobotRenderer):
    """Fetch Place's pictures and words (the :class:`~adverbs.skills.core.protocols.Renderer`
    protocol): the table from above and from the side, drawn by
    :mod:`adverbs.skills.fetch_place.render`, and one search in both views as the experiment's
    own plot."""

    @staticmethod
    def render() -> ModuleType:
        from adverbs.skills.fetch_place import render

        return render


def make_task() -> Task:
    from adverbs.skills.fetch_place.skill import TASK_SPACE

    return Task(
        name="fetch-place",
        grammar=GRAMMAR,
        make_skill=make_skill,
        make_labeller=make_labeller,
        error=error,
        converged=converged,
        convergence_error=SUCCESS_RADIUS,
        task_space=TASK_SPACE,
        # The Gaussian process fits its kernel to the pairs; Fetch Slide's SVR, its settings
        # fixed, steps the wrong way for small corrections near the region's edges here (18
        # trials, seed 0, noise 0, paper_episodes of asg / asg-halving / asg-projected: svr
        # 4.39 / 2.67 / 3.94, mlp 2.17 / 1.89 / 1.83, gp 2.11 / 1.67 / 1.67).
        default_regressor="gp",
        training_pairs=50,
        rollouts_per_update=5,
        trials=18,
        # The floor that gives PI²-CMA its fewest reward samples here, the strongest baseline of
        # those tried (python benchmarks/exploration_floor.py fetch-place: 18 trials, seed 0,
        # paper_episodes: floor 0.01 -> 100.0, 0.05 -> 47.2, 0.1 -> 34.7, 0.15 -> 30.8,
        # 0.2 -> 24.2, 0.25 -> 30.3, 0.3 -> 35.8).
        exploration=(0.25, 0.2, 0.5),
        error_label="distance to the target (m)",
        renderer=FetchPlaceRenderer,
        # As the worker sees a displacement (views.place_axes): up is +z, the robot's right
        # is -y, further from the robot is +x.
        axis_coordinates={"height": ("z", 1.0), "side": ("y", -1.0), "reach": ("x", 1.0)},
        make_measuring_labeller=make_measuring_labeller,
    )
