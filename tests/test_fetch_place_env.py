"""The Fetch Place env: a fixed block start, deterministic episodes, the env's own dynamics."""

from __future__ import annotations

import numpy as np
import pytest

from adverbs.skills.fetch_place.env import BLOCK_START, FetchPlace, process_env
from adverbs.skills.fetch_place.skill import PlaceController

GOAL = (1.3, 0.8, 0.6)


def _wiggle(step: int, gripper: np.ndarray, block: np.ndarray) -> np.ndarray:
    # Down onto the table beside the block with open fingers, then closing while moving sideways.
    return np.array([0.0, 0.3, -1.0, 1.0]) if step < 8 else np.array([0.5, -1.0, 0.4, -1.0])


@pytest.fixture(scope="module")
def env():
    return process_env()


def test_the_block_starts_where_it_is_told_at_rest(env):
    env.reset(GOAL)
    np.testing.assert_allclose(env.block_position()[:2], BLOCK_START, atol=1e-6)
    assert env.block_position()[2] == pytest.approx(env.table_height)
    assert np.all(env.data.qvel[env._object_qvel : env._object_qvel + 6] == 0)


def test_stepping_equals_the_wrapped_gymnasium_env_step(env):
    """The direct stepping is faithful: bit-identical to ``env.step`` of FetchPickAndPlace-v4,
    fingers included."""
    rng = np.random.default_rng(0)
    actions = np.concatenate(
        [np.tile([0.0, -1.0, -0.5, 1.0], (6, 1)), rng.uniform(-1, 1, (14, 4))], axis=0
    )
    mine = env.run(GOAL, lambda k, g, b: actions[k], n_steps=len(actions))
    env.reset(GOAL)  # places the block; the wrapped env then takes over the same data
    gym_env = env.env
    gym_env.unwrapped.goal = env.goal.copy()
    blocks, grippers = [], []
    for action in actions:
        obs, reward, *_ = gym_env.step(action)
        grippers.append(obs["observation"][0:3].copy())
        blocks.append(obs["observation"][3:6].copy())
    np.testing.assert_array_equal(mine.block[1:], np.array(blocks))
    np.testing.assert_array_equal(mine.gripper[1:], np.array(grippers))
    distance = np.linalg.norm(obs["achieved_goal"] - obs["desired_goal"])
    assert distance == pytest.approx(mine.distance)


def test_an_episode_continued_from_a_snapshot_is_the_whole_episode(env):
    carry = PlaceController(GOAL)
    whole = env.run(GOAL, carry)
    start = env.run((1.2, 0.7, 0.5), carry, n_steps=20)  # the block grasped by now
    snapshot = env.snapshot(20, start.block, start.gripper)
    env.run((1.4, 0.6, 0.8), _wiggle)  # anything in between
    continued = env.run(GOAL, carry, start=snapshot)
    np.testing.assert_array_equal(continued.block, whole.block)
    np.testing.assert_array_equal(continued.gripper, whole.gripper)
    assert np.linalg.norm(whole.final_block - whole.block[0]) > 0.01  # the block was moved


def test_episodes_are_deterministic_across_resets_and_fresh_envs(env):
    first = env.run(GOAL, _wiggle)
    fresh = FetchPlace().run(GOAL, _wiggle)
    np.testing.assert_array_equal(first.block, fresh.block)
    np.testing.assert_array_equal(first.gripper, fresh.gripper)
    assert first.distance == pytest.approx(np.linalg.norm(first.final_block - np.asarray(GOAL)))


@pytest.mark.parametrize("goal", [[np.nan, 0.7, 0.5], [1.3, 0.7]])
def test_a_goal_must_be_a_place(env, goal):
    with pytest.raises(ValueError, match="goal"):
        env.reset(goal)
