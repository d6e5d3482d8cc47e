"""The Ball-Throw parameterized skill (Spiegel & Konidaris 2022, section 4.1).

The task parameter ``τ = [t_goal, y_goal]`` asks for the ball to meet the wall at height
``y_goal`` at time ``t_goal``; the skill turns it into a launch velocity

    Θ(τ) = [1 / t_goal, 5 t_goal + y_goal / t_goal]

(the paper's equation, with g = 10 and the wall at distance 1) and throws the ball.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from adverbs.skills.ball_throw import physics
from adverbs.skills.core.protocols import Outcome, TaskSpace

TASK_SPACE = TaskSpace(
    names=("t_goal", "y_goal"), low=(1.0, -15.0), high=(4.0, 15.0), units=("s", "m")
)
"""The Ball-Throw task space: the time (s) and height (m) at which the ball meets the wall."""


def launch_velocity(tau: Sequence[float]) -> np.ndarray:
    """Θ(τ) = [1/t_goal, 5 t_goal + y_goal/t_goal]: the horizontal and vertical velocity."""
    t_goal, y_goal = np.asarray(tau, dtype=float)
    return np.array([1.0 / t_goal, 5.0 * t_goal + y_goal / t_goal])


class BallThrowSkill:
    """Executes a task parameter by throwing the ball and reporting where and when it hit.

    ``execute`` raises :class:`adverbs.skills.core.protocols.TaskParameterError` for a τ outside the
    task space.
    """

    task_space = TASK_SPACE

    def execute(self, tau: Sequence[float]) -> Outcome:
        tau = self.task_space.check(tau)
        velocity = launch_velocity(tau)
        hit = physics.impact(velocity)
        return Outcome(
            tau=tau, result=np.array([hit.time, hit.height]), info={"velocity": velocity}
        )

    def __repr__(self) -> str:
        return "BallThrowSkill()"
