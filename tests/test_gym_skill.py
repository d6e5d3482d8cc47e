"""A Gymnasium environment plus a parameterized policy is a Skill: Pendulum-v1 held at an angle.

The recipe of docs/guide/own-skill.md ("A Gymnasium environment as a skill") is this test's
skill: the task parameter is the angle to hold the pendulum at, Θ(τ) gives a PD controller's set
point and gains, and the outcome is the angle the pendulum settles at. Gravity pulls it past the
set point (the controller has no gravity term), so the skill misses by a margin a search must
make up.
"""

from __future__ import annotations

import math

import gymnasium
import numpy as np

from adverbs.skills.core.protocols import Skill, TaskSpace
from adverbs.skills.core.search import run_search
from adverbs.skills.runtime.gym_skill import GymnasiumSkill
from adverbs.skills.searchers import PI2CMA

ANGLES = TaskSpace(names=("angle",), low=(-0.25,), high=(0.25,), units=("rad",))


def hold_at(theta, observation, step):
    """A PD controller toward the set point ``theta[0]`` with gains ``theta[1:]``."""
    set_point, kp, kd = theta
    angle = math.atan2(observation[1], observation[0])
    return np.array([kp * (set_point - angle) - kd * observation[2]], dtype=np.float32)


def settled_angle(episode):
    cos, sin, _ = episode.observations[-1]
    return [math.atan2(sin, cos)]


def pendulum_skill() -> GymnasiumSkill:
    return GymnasiumSkill(
        make_env=lambda: gymnasium.make("Pendulum-v1"),
        parameters=lambda tau: np.array([tau[0], 20.0, 4.0]),
        policy=hold_at,
        outcome=settled_angle,
        task_space=ANGLES,
        seed=0,
        reset_options={"x_init": 0.05, "y_init": 0.05},  # start near upright
        max_steps=120,
    )


def test_a_gymnasium_env_and_a_policy_make_a_deterministic_skill():
    skill = pendulum_skill()
    assert isinstance(skill, Skill)
    first = skill.execute([0.1])
    again = skill.execute([0.1])
    np.testing.assert_array_equal(first.result, again.result)
    assert first.info["steps"] == 120 and first.info["theta"] == [0.1, 20.0, 4.0]
    # Gravity pulls the pendulum past its set point, on either side of upright.
    assert 0.11 < first.result[0] < 0.2
    assert skill.execute([-0.1]).result[0] < -0.11
    assert abs(skill.execute([0.0]).result[0]) < 1e-3
    skill.close()


def test_a_search_over_the_task_space_makes_up_for_the_skills_miss():
    skill = pendulum_skill()
    target = np.array([0.2])
    assert abs(skill.execute(target).result[0] - 0.2) > 0.03  # the skill alone misses

    def error(result, goal):
        return float(abs(result[0] - goal[0]))

    def converged(result, goal):
        return error(result, goal) < 0.005

    searcher = PI2CMA(
        target,
        std=0.05,
        rollouts=6,
        min_std=0.005,
        bounds=(ANGLES.lower, ANGLES.upper),
        seed=np.random.default_rng(0),
    )
    result = run_search(searcher, skill, target, error, converged, max_episodes=200)
    assert result.converged
    assert result.trace[-1][1] < 0.005
