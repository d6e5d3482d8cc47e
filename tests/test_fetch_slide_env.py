"""The Fetch Slide env: a fixed puck start, deterministic episodes, the env's own dynamics."""

from __future__ import annotations

import os

import numpy as np
import pytest

from adverbs.skills.fetch_slide.env import PUCK_START, FetchSlide, process_env
from adverbs.skills.runtime.fetch_robot import THREAD_VARIABLES, pin_threads

GOAL = (1.5, 0.8)


def _strike(step: int, gripper: np.ndarray) -> np.ndarray:
    # Full speed along +x for a third of a second, then stop: hits the puck straight on.
    return np.array([1.0, 0.05, 0.0]) if step < 8 else np.zeros(3)


@pytest.fixture(scope="module")
def env():
    return process_env()


def test_the_puck_starts_where_it_is_told_at_rest(env):
    env.reset(GOAL)
    np.testing.assert_allclose(env.puck_position()[:2], PUCK_START, atol=1e-6)
    assert np.all(env.data.qvel[env._object_qvel : env._object_qvel + 6] == 0)


def test_episodes_are_deterministic_across_resets_and_fresh_envs(env):
    first = env.run(GOAL, _strike)
    again = env.run(GOAL, _strike)
    fresh = FetchSlide().run(GOAL, _strike)
    assert np.linalg.norm(first.final_puck[:2] - np.asarray(PUCK_START)) > 0.05
    np.testing.assert_array_equal(first.puck, again.puck)
    np.testing.assert_array_equal(first.puck, fresh.puck)
    np.testing.assert_array_equal(first.gripper, fresh.gripper)


def test_stepping_equals_the_wrapped_gymnasium_env_step(env):
    """The direct stepping is faithful: bit-identical to ``env.step`` of FetchSlideDense-v4."""
    rng = np.random.default_rng(0)
    actions = np.concatenate([np.tile([1.0, 0.0, 0.0, 0.0], (10, 1)), rng.uniform(-1, 1, (15, 4))])
    mine = env.run(GOAL, lambda k, g: actions[k], n_steps=len(actions))
    env.reset(GOAL)  # places the puck; the wrapped env then takes over the same data
    gym_env = env.env
    gym_env.unwrapped.goal = env.goal.copy()
    theirs = []
    for a in actions:
        obs, reward, terminated, truncated, info = gym_env.step(a)
        theirs.append(obs["observation"][3:6].copy())
    np.testing.assert_array_equal(mine.puck[1:], np.array(theirs))
    assert reward == pytest.approx(-mine.distance)


def test_the_final_puck_is_at_rest_and_the_distance_is_the_envs(env):
    episode = env.run(GOAL, _strike)
    assert np.linalg.norm(episode.puck[-1] - episode.puck[-2]) < 1e-4
    assert episode.distance == pytest.approx(np.linalg.norm(episode.final_puck - episode.goal))
    assert not episode.off_table


def test_a_puck_pushed_off_the_table_is_reported():
    edge = FetchSlide(puck_start=(1.013, 0.65))
    episode = edge.run(GOAL, lambda k, g: np.array([0.0, -1.0, 0.0]))
    assert episode.off_table
    assert episode.final_puck[2] < 0.3
    still = edge.run(GOAL, lambda k, g: np.zeros(3))
    assert not still.off_table


def test_a_goal_must_be_a_position(env):
    with pytest.raises(ValueError, match="goal"):
        env.reset([np.nan, 0.7])


def test_pin_threads_limits_the_blas_already_loaded_to_one_thread(monkeypatch):
    from threadpoolctl import threadpool_info, threadpool_limits

    for name in THREAD_VARIABLES:
        monkeypatch.delenv(name, raising=False)
    with threadpool_limits(2, user_api="blas"):
        # The pools read the environment only when they load, so widen them first.
        widened = [pool for pool in threadpool_info() if pool["user_api"] == "blas"]
        assert widened and all(pool["num_threads"] == 2 for pool in widened)
        pin_threads()
        blas = [pool for pool in threadpool_info() if pool["user_api"] == "blas"]
        assert blas and all(pool["num_threads"] == 1 for pool in blas)
        assert all(os.environ[name] == "1" for name in THREAD_VARIABLES)


def _python(code: str, path: str | None = None):
    import subprocess
    import sys
    import tempfile

    env = {**os.environ, "OMP_NUM_THREADS": "1"}
    if path:
        env["PYTHONPATH"] = path
    # From elsewhere than the checkout: "python -c" puts the working folder first on sys.path,
    # and the checkout's adverbs/ folder is not the installed package.
    with tempfile.TemporaryDirectory() as elsewhere:
        return subprocess.run(
            [sys.executable, "-c", code],
            capture_output=True,
            text=True,
            env=env,
            timeout=120,
            cwd=elsewhere,
        )


def test_building_the_env_prints_no_adroit_notice():
    run = _python("from adverbs.skills.fetch_slide.env import FetchSlide; FetchSlide()")
    assert run.returncode == 0, run.stderr
    assert "Adroit" not in run.stderr and run.stderr == ""


def test_only_the_adroit_notice_is_silenced(tmp_path):
    """Whatever else gymnasium_robotics writes at import still reaches stderr."""
    from adverbs.skills.runtime.fetch_robot import ADROIT_NOTICE

    package = tmp_path / "gymnasium_robotics"
    package.mkdir()
    (package / "__init__.py").write_text(
        "import sys\n__version__ = '0'\n"
        f"print({ADROIT_NOTICE + ' in v1.2.1 ... for more details'!r}, file=sys.stderr)\n"
        "print('a warning of its own', file=sys.stderr)\n"
    )
    run = _python(
        "from adverbs.skills.runtime.fetch_robot import import_gymnasium_robotics as i\n"
        "print(i().__version__)",
        path=str(tmp_path),
    )
    assert run.returncode == 0, run.stderr
    assert (run.stdout, run.stderr) == ("0\n", "a warning of its own\n")
