"""The Ball-Throw experiment as a :class:`adverbs.skills.core.protocols.Task`.

Error: the distance between outcome and target with both coordinates scaled by their range,
``‖(r - τ*) / (high - low)‖₂`` (3 s and 30 m), so a second and two metres weigh alike and the
reward of the reward-based searchers is its negative.

Reward-based searchers start with a standard deviation of a quarter of each range, never
explore less than a tenth of it nor more than half.

Convergence: the noiseless simulated person has nothing to say about the execution against the
target, every axis within Algorithm 1's no-adverb threshold (see
:mod:`adverbs.skills.ball_throw.labeller`). The same test ends every method's search. The no-adverb
box is at least 0.05 s by 0.5 m, i.e. 1/60 of each range, so any error below 1/60 is converged;
that value is the line drawn on the error plots.
"""

from __future__ import annotations

from types import ModuleType

import numpy as np

from adverbs.skills.core.protocols import Task
from adverbs.skills.tasks.parts import ModuleRenderer, task_grammar

GRAMMAR = "ball-throw"
CONVERGENCE_ERROR = 1.0 / 60.0


def error(result: np.ndarray, target: np.ndarray) -> float:
    """Range-scaled distance ``‖(result - target) / span‖₂``."""
    from adverbs.skills.ball_throw.skill import TASK_SPACE

    diff = (np.asarray(result, dtype=float) - np.asarray(target, dtype=float)) / TASK_SPACE.span
    return float(np.sqrt(diff @ diff))


def converged(result: np.ndarray, target: np.ndarray) -> bool:
    """The noiseless Algorithm 1 has nothing to say about ``result`` against ``target``."""
    from adverbs.skills.ball_throw.labeller import nothing_to_say

    return nothing_to_say(result, target)


def make_skill():
    from adverbs.skills.ball_throw.skill import BallThrowSkill

    return BallThrowSkill()


def make_labeller(noise: float, rng: np.random.Generator):
    """Algorithm 1 with one noise level: ``misjudge = noise``, ``skip = noise / 2``,
    ``synonyms = min(1, 2 noise)``."""
    from adverbs.skills.ball_throw.labeller import BallThrowLabeller

    noise = float(noise)
    return BallThrowLabeller(
        task_grammar(GRAMMAR),
        misjudge=noise,
        skip=min(1.0, noise / 2),
        synonyms=min(1.0, 2 * noise),
        rng=rng,
    )


def make_measuring_labeller(noise: float, rng: np.random.Generator):
    """Algorithm 1 at one noise level (as :func:`make_labeller`) saying seconds and metres,
    each off by a person's estimation error (15 %)."""
    from adverbs.skills.ball_throw.labeller import BallThrowLabeller

    noise = float(noise)
    return BallThrowLabeller(
        task_grammar(GRAMMAR),
        misjudge=noise,
        skip=min(1.0, noise / 2),
        synonyms=min(1.0, 2 * noise),
        rng=rng,
        quantities=True,
    )


class BallThrowRenderer(ModuleRenderer):
    """Ball-Throw's pictures and words (the :class:`~adverbs.skills.core.protocols.Renderer`
    protocol), drawn by :mod:`adverbs.skills.ball_throw.render`."""

    @staticmethod
    def render() -> ModuleType:
        from adverbs.skills.ball_throw import render

        return render

    def execution(self, outcome, target, path, title=None, previous=None):
        return self.render().render_execution(
            outcome.result,
            target,
            path,
            title=title,
            previous=None if previous is None else previous.result,
        )

    def pair(self, first, second, path, title=None):
        return self.render().render_pair(first.result, second.result, path, title=title)


def make_task() -> Task:
    from adverbs.skills.ball_throw.skill import TASK_SPACE

    return Task(
        name="ball-throw",
        grammar=GRAMMAR,
        make_skill=make_skill,
        make_labeller=make_labeller,
        error=error,
        converged=converged,
        convergence_error=CONVERGENCE_ERROR,
        task_space=TASK_SPACE,
        default_regressor="mlp",
        training_pairs=30,
        rollouts_per_update=10,
        paper={"pi2cma": 34.1, "asg": 2.1, "adverb_worth": 16.4},
        trials=100,
        # Initial exploration a quarter of each range; the floor of a
        # tenth of each range is the best of the floors tried (0.001 to 0.25 of the range):
        # PI²-CMA's h = 10 weights collapse the covariance within a few updates, and a low
        # floor leaves the mean to crawl (100 trials, seed 0, paper_episodes: 0.01 -> 53.2,
        # 0.1 -> 29.2, 0.2 -> 28.6).
        exploration=(0.25, 0.1, 0.5),
        error_label="range-scaled distance",
        renderer=BallThrowRenderer,
        # One second sooner (the speed axis's unit, faster) is one second less of t_goal.
        axis_coordinates={"speed": ("t_goal", -1.0), "height": ("y_goal", 1.0)},
        make_measuring_labeller=make_measuring_labeller,
    )
