"""The lamp as an adverbs :class:`~adverbs.skills.core.Task`, registered through the
``adverbs.tasks`` entry point (see this package's ``pyproject.toml``).

Error: the distance between the light given and the light wanted, each axis scaled by its range
(500 lux, 3200 K). Convergence: the noiseless person has nothing to say, both axes within 5 %
of their range; any error below 0.05 is converged.
"""

from __future__ import annotations

from functools import cache
from importlib.resources import files

import numpy as np

from adverbs.skills.core import Task
from adverbs_lamp.labeller import THRESHOLDS, LampLabeller, levels
from adverbs_lamp.render import LampRenderer
from adverbs_lamp.skill import TASK_SPACE, LampSkill

# The grammar file inside this package, found wherever the package is installed.
GRAMMAR = str(files("adverbs_lamp") / "lamp.ccg")


def error(result: np.ndarray, target: np.ndarray) -> float:
    """Range-scaled distance ``‖(result - target) / span‖₂``."""
    diff = (np.asarray(result, dtype=float) - np.asarray(target, dtype=float)) / TASK_SPACE.span
    return float(np.sqrt(diff @ diff))


def converged(result: np.ndarray, target: np.ndarray) -> bool:
    """The noiseless person sees no difference worth a word between the light and the target."""
    return levels(result, target) == (0, 0)


@cache
def _grammar():
    from adverbs import load_grammar

    return load_grammar(GRAMMAR)


def make_labeller(noise: float, rng: np.random.Generator) -> LampLabeller:
    return LampLabeller(_grammar(), noise=noise, rng=rng)


def make_task() -> Task:
    return Task(
        name="lamp",
        grammar=GRAMMAR,
        make_skill=LampSkill,
        make_labeller=make_labeller,
        error=error,
        converged=converged,
        convergence_error=THRESHOLDS[0],
        task_space=TASK_SPACE,
        default_regressor="mlp",
        training_pairs=30,
        rollouts_per_update=6,
        trials=12,
        max_corrections=15,
        max_episodes=300,
        exploration=(0.25, 0.05, 0.5),
        error_label="range-scaled distance",
        renderer=LampRenderer,
    )
