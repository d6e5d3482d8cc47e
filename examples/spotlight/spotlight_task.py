"""A toy task from outside the project: a stage spotlight, taught in words.

It exists to check that the adverb searches work on a task no one tuned them for. Its layout
differs from both shipped tasks on purpose:

- the task parameter is the lamp's ``(pan, tilt)`` in degrees, but the person speaks about the
  spot on the floor, as seen from where they stand (behind and to the left of the lamp): each
  of their axes ("further away"/"nearer", "to the right"/"to the left") mixes both coordinates, and
  how much a degree moves the spot grows steeply with the tilt;
- the grammar names its axes in the other order (depth first);
- the person's thresholds are fixed distances on the floor (15 cm, 60 cm, 1.5 m);
- the labeller only speaks (it has ``describe`` and nothing else that the searches could use);
- the lamp is not exact: its pan overshoots by 4 % and its tilt sits half a degree low.

``make_task()`` returns the :class:`adverbs.skills.core.Task`.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from adverbs import load_grammar
from adverbs.skills.core import Outcome, Task, TaskSpace
from adverbs.skills.labels.wording import LARGE, SMALL, checked, degree_words, level

GRAMMAR = str(Path(__file__).with_name("spotlight.ccg"))
TASK_SPACE = TaskSpace(
    names=("pan", "tilt"), low=(-50.0, 20.0), high=(50.0, 70.0), units=("deg", "deg")
)
HEIGHT = 4.0
VIEWER = np.array([-1.5, -2.0])
THRESHOLDS = (0.15, 0.6, 1.5)


def spot(tau) -> np.ndarray:
    """Where the light falls on the floor (x to the right of the lamp, y ahead), in metres."""
    pan, tilt = np.radians(np.asarray(tau, dtype=float))
    reach = HEIGHT * np.tan(tilt)
    return np.array([reach * np.sin(pan), reach * np.cos(pan)])


def seen(first, second) -> np.ndarray:
    """How the second spot lies from the first in the viewer's (depth, side) axes."""
    a, b = spot(first), spot(second)
    ahead = (a - VIEWER) / np.linalg.norm(a - VIEWER)
    right = np.array([ahead[1], -ahead[0]])
    return np.array([(b - a) @ ahead, (b - a) @ right])


class Lamp:
    task_space = TASK_SPACE

    def execute(self, tau) -> Outcome:
        tau = self.task_space.check(tau)
        achieved = self.task_space.clip([tau[0] * 1.04, tau[1] - 0.5])
        return Outcome(tau=tau, result=achieved)


class Viewer:
    """A person who says how the target spot lies from the one they see."""

    def __init__(self, grammar, rng=None):
        self.grammar = grammar
        self.small = degree_words(grammar, ("a little",), SMALL)[0]
        self.large = degree_words(grammar, ("much",), LARGE)[0]

    def describe(self, first, second):
        depth, side = seen(first, second)
        parts, raw = [], []
        for value, (positive, negative) in (
            (depth, ("further away", "nearer")),
            (side, ("to the right", "to the left")),
        ):
            size = level(abs(value), THRESHOLDS)
            raw.append(int(np.sign(value)) * size)
            if size:
                word = positive if value > 0 else negative
                parts.append(
                    word if size == 2 else f"{self.small if size == 1 else self.large} {word}"
                )
        return checked(self.grammar, " and ".join(parts) or None, tuple(raw))


def error(result, target) -> float:
    """Distance between the spots on the floor, in metres."""
    return float(np.linalg.norm(spot(result) - spot(target)))


def converged(result, target) -> bool:
    """The person has nothing to say."""
    return bool(np.all(np.abs(seen(result, target)) <= THRESHOLDS[0]))


def make_task() -> Task:
    grammar = load_grammar(GRAMMAR)
    return Task(
        name="spotlight",
        grammar=GRAMMAR,
        make_skill=Lamp,
        make_labeller=lambda noise, rng: Viewer(grammar, rng),
        error=error,
        converged=converged,
        convergence_error=THRESHOLDS[0],
        task_space=TASK_SPACE,
        default_regressor="mlp",
        training_pairs=30,
        rollouts_per_update=10,
        trials=100,
        error_label="distance between spots (m)",
    )
