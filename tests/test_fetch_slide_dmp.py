"""The discrete DMP: it reaches its goal, and the vectorised rollout is the step-by-step one."""

from __future__ import annotations

import numpy as np
import pytest

from adverbs.skills.fetch_slide import dmp


def test_reaches_its_goal_within_1e_4():
    rng = np.random.default_rng(3)
    weights = rng.normal(0.0, 0.2, size=(2, 5))
    y0, goal = np.array([1.0, 0.7]), np.array([1.4, 0.55])
    path = dmp.rollout(y0, goal, weights, duration=0.5, n_steps=50, dt=0.04)
    assert path.shape == (51, 2)
    np.testing.assert_array_equal(path[0], y0)
    assert np.max(np.abs(path[-1] - goal)) < 1e-4


def test_without_forcing_it_converges_monotonically_like_a_critically_damped_spring():
    path = dmp.rollout([0.0], [1.0], np.zeros((1, 5)), duration=1.0, n_steps=50, dt=0.04)[:, 0]
    assert np.all(np.diff(path) >= -1e-12)
    assert path.max() <= 1.0 + 1e-9


@pytest.mark.parametrize("duration, substeps", [(0.3, 10), (0.8, 4), (2.0, 1)])
def test_vectorised_rollout_equals_step_by_step_integration(duration, substeps):
    rng = np.random.default_rng(int(duration * 10))
    weights = rng.normal(0.0, 0.3, size=(2, 5))
    y0, goal = np.array([1.01, 0.75]), np.array([1.3, 0.9])
    fast = dmp.rollout(y0, goal, weights, duration, 50, 0.04, substeps)
    slow = dmp.rollout_stepwise(y0, goal, weights, duration, 50, 0.04, substeps)
    np.testing.assert_allclose(fast, slow, rtol=0, atol=1e-10)


def test_a_batch_of_rollouts_equals_each_rollout_alone():
    rng = np.random.default_rng(0)
    weights = rng.normal(0.0, 0.3, size=(4, 2, 5))
    goals = rng.uniform(0.5, 1.5, size=(4, 2))
    durations = np.array([0.3, 0.5, 0.9, 1.4])
    batch = dmp.rollout([1.0, 0.7], goals, weights, durations, 30, 0.04)
    for k in range(4):
        alone = dmp.rollout([1.0, 0.7], goals[k], weights[k], durations[k], 30, 0.04)
        np.testing.assert_allclose(batch[k], alone, atol=1e-14)


def test_fitted_weights_reproduce_a_demonstration():
    s = np.linspace(0.0, 1.0, 400)
    minimum_jerk = 10 * s**3 - 15 * s**4 + 6 * s**5
    demo = np.stack([1.0 + 0.3 * minimum_jerk, 0.7 + 0.05 * np.sin(np.pi * s)], axis=1)
    weights, goal = dmp.fit_weights(demo, n_basis=10)
    np.testing.assert_allclose(goal, demo[-1])
    duration = 1.0
    path = dmp.rollout(demo[0], goal, weights, duration, n_steps=25, dt=0.04, substeps=20)
    t = np.arange(26) * 0.04 / duration
    expected = np.stack([np.interp(t, s, demo[:, i]) for i in range(2)], axis=1)
    assert np.max(np.abs(path - expected)) < 0.01


def test_bad_duration_is_refused():
    with pytest.raises(ValueError, match="duration"):
        dmp.rollout([0.0], [1.0], np.zeros((1, 5)), duration=0.0, n_steps=5, dt=0.04)
