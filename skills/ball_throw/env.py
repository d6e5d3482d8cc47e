"""Ball-Throw as a Gymnasium environment: one-step episodes whose action is the task parameter.

``reset`` draws a hidden target ``τ*`` uniformly from the task space (or takes
``options={"target": ...}``) and observes it; ``step(τ)`` throws the ball with the skill's
launch velocity ``Θ(τ)`` and ends the episode. The reward is the negative range-scaled distance
between where and when the ball met the wall and the target, the cost the reward-based searchers
minimise. Registered as ``adverbs/BallThrow-v0`` when :mod:`adverbs.skills.ball_throw` is imported.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from adverbs.skills.ball_throw.skill import TASK_SPACE, BallThrowSkill
from adverbs.skills.ball_throw.task import converged, error


class BallThrowEnv(gym.Env):
    """One throw per episode. Observation: the target ``[t_goal, y_goal]``; action: ``τ``."""

    metadata = {"render_modes": []}

    def __init__(self) -> None:
        self.skill = BallThrowSkill()
        low, high = TASK_SPACE.lower.astype(np.float64), TASK_SPACE.upper.astype(np.float64)
        self.action_space = spaces.Box(low, high, dtype=np.float64)
        self.observation_space = spaces.Box(low, high, dtype=np.float64)
        self._target: np.ndarray | None = None

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        if options and "target" in options:
            self._target = TASK_SPACE.check(options["target"])
        else:
            self._target = TASK_SPACE.sample(self.np_random)
        return self._target.copy(), {}

    def step(self, action):
        if self._target is None:
            raise RuntimeError("call reset() before step()")
        outcome = self.skill.execute(np.asarray(action, dtype=float))
        reward = -error(outcome.result, self._target)
        info = {
            "result": outcome.result,
            "velocity": outcome.info["velocity"],
            "converged": converged(outcome.result, self._target),
        }
        return self._target.copy(), float(reward), True, False, info
