"""The Fetch Place skill: a scripted pick-and-place controller over place positions.

Task space: the place ``tau = (x, y, z)`` in metres, the env's own goal region
(:data:`TASK_SPACE`): 15 cm either way of the gripper's start in x and y, and from the table
(the block resting on it) to 45 cm above it, as ``FetchPickAndPlace-v4`` draws its goals.
An execution's result is where the block is at the end of the 50-step episode.

The controller (:class:`PlaceController`) moves the gripper by proportional steps, each action
clipped to the env's [-1, 1]:

1. reach: :data:`REACH_STEPS` steps towards :data:`HOVER` above the block, fingers open
   (gain :data:`APPROACH_GAIN` on the gripper's distance to its aim);
2. descend: :data:`DESCEND_STEPS` steps onto the block, fingers open;
3. close: :data:`CLOSE_STEPS` steps holding still, fingers closing;
4. carry: the rest of the episode, fingers closed, stepping by :data:`CARRY_GAIN` times the
   *block's* distance to ``tau``. The gain is high because the gripper trails the mocap it
   is pulled by; steered on the block's position the controller also takes out the grasp's
   offset between block and gripper.

The first three phases do not depend on ``tau`` and the block always starts at one place, so
the grasp is simulated once per env (a :class:`~adverbs.skills.fetch_place.env.Snapshot`) and
every execution carries the block from there: bit-identical to running the whole episode
(``tests/test_fetch_place_env.py``), in about two thirds of the time.

Accuracy (``python benchmarks/fetch_place_accuracy.py``, which prints the figures over many
places): a median of a fraction of a millimetre; the largest errors, a few millimetres, lie at
the far top corners of the region, at the edge of the arm's reach.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from adverbs.skills.core.protocols import Outcome, TaskSpace
from adverbs.skills.fetch_place.env import Episode, FetchPlace, Snapshot, process_env

PLACE_LOW = (1.192, 0.599, 0.425)
PLACE_HIGH = (1.492, 0.899, 0.875)
TASK_SPACE = TaskSpace(names=("x", "y", "z"), low=PLACE_LOW, high=PLACE_HIGH, units=("m",) * 3)
"""The env's goal region: the gripper's start (1.342, 0.749) +- 0.15 m in x and y, z from the
block resting on the table (0.425) to 45 cm above that."""

HOVER = 0.05
"""Metres above the block the gripper first aims for."""
REACH_STEPS = 8
"""Steps of the reach towards :data:`HOVER` above the block."""
DESCEND_STEPS = 6
"""Steps of the descent onto the block."""
CLOSE_STEPS = 3
"""Steps holding still while the fingers close."""
GRASP_STEPS = REACH_STEPS + DESCEND_STEPS + CLOSE_STEPS
APPROACH_GAIN = 20.0
"""Action per metre of the gripper's distance to its aim, while it grasps."""
CARRY_GAIN = 40.0
"""Action per metre of the block's distance to the place, while it carries."""
OPEN, CLOSED = 1.0, -1.0


class PlaceController:
    """``controller(step, gripper, block) -> action`` of one place (see the module docstring).

    Parameters
    ----------
    place : array_like, shape (3,)
        Where the block should go.
    """

    def __init__(self, place: ArrayLike) -> None:
        self.place = np.asarray(place, dtype=float)
        self._action = np.zeros(4)

    def __call__(self, step: int, gripper: np.ndarray, block: np.ndarray) -> np.ndarray:
        action = self._action
        if step < GRASP_STEPS:
            aim = block + (0.0, 0.0, HOVER) if step < REACH_STEPS else block
            action[:3] = APPROACH_GAIN * (aim - gripper)
            action[3] = OPEN if step < REACH_STEPS + DESCEND_STEPS else CLOSED
        else:
            action[:3] = CARRY_GAIN * (self.place - block)
            action[3] = CLOSED
        return np.clip(action, -1.0, 1.0)


class FetchPlaceSkill:
    """The parameterized Fetch Place skill: ``tau`` (a place) -> scripted pick and place.

    Parameters
    ----------
    env : FetchPlace, optional
        The env to act in; by default this process's env.
    """

    task_space: TaskSpace = TASK_SPACE

    def __init__(self, env: FetchPlace | None = None) -> None:
        self._env = env
        self._grasp: Snapshot | None = None

    @property
    def env(self) -> FetchPlace:
        if self._env is None:
            self._env = process_env()
        return self._env

    def grasp(self) -> Snapshot:
        """The simulation once the block is grasped (the same for every place), made once."""
        if self._grasp is None:
            env = self.env
            middle = np.asarray(self.task_space.lower + self.task_space.span / 2)
            start = env.run(middle, PlaceController(middle), n_steps=GRASP_STEPS)
            self._grasp = env.snapshot(GRASP_STEPS, start.block, start.gripper)
        return self._grasp

    def run(self, tau: ArrayLike) -> Episode:
        """One whole episode placing the block at ``tau`` (continued from the grasp)."""
        place = np.asarray(tau, dtype=float)
        return self.env.run(place, PlaceController(place), start=self.grasp())

    def execute(self, tau: ArrayLike) -> Outcome:
        """Place the block at ``tau``; the result is where the block is at the episode's end."""
        checked = self.task_space.check(tau)
        episode = self.run(checked)
        block = episode.final_block.copy()
        return Outcome(
            tau=checked,
            result=block,
            info={
                "distance": float(np.linalg.norm(block - checked)),
                "held": bool(np.linalg.norm(block - episode.gripper[-1]) < 0.03),
                "trajectory": {"block": episode.block, "gripper": episode.gripper},
            },
        )

    def __repr__(self) -> str:
        return "FetchPlaceSkill(scripted pick and place)"
