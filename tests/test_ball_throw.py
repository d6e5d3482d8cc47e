"""The Ball-Throw skill, its Gymnasium env and the simulated person (Algorithm 1, corrected)."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from adverbs import load_grammar
from adverbs.skills.ball_throw import ENV_ID, physics
from adverbs.skills.ball_throw.labeller import BallThrowLabeller, algorithm1, nothing_to_say
from adverbs.skills.ball_throw.skill import TASK_SPACE, BallThrowSkill, launch_velocity
from adverbs.skills.ball_throw.task import converged, error, make_task
from adverbs.skills.core.protocols import TaskParameterError


@pytest.fixture(scope="module")
def grammar():
    return load_grammar("ball-throw")


def test_simulated_throw_meets_the_wall_where_and_when_tau_asks():
    skill = BallThrowSkill()
    rng = np.random.default_rng(3)
    for tau in TASK_SPACE.sample(rng, 200):
        outcome = skill.execute(tau)
        np.testing.assert_allclose(outcome.result, tau, atol=1e-9)


def test_the_flight_is_executed_from_the_velocity_not_copied_from_tau():
    velocity = launch_velocity([2.0, 3.0])
    np.testing.assert_allclose(velocity, [0.5, 11.5])
    points = physics.trajectory(velocity, samples=5)
    np.testing.assert_allclose(points[0], [0.0, 0.0])
    np.testing.assert_allclose(points[-1], [1.0, 3.0], atol=1e-12)
    # A slower horizontal launch takes longer to reach the wall.
    assert physics.impact([0.25, 20.0]).time == pytest.approx(4.0)
    with pytest.raises(physics.NoImpactError, match="towards the wall"):
        physics.impact([-1.0, 3.0])


@pytest.mark.parametrize("tau", [[0.5, 0.0], [2.0, 15.5], [np.nan, 0.0], [2.0]])
def test_tau_outside_the_task_space_is_refused_with_the_coordinate_named(tau):
    with pytest.raises(TaskParameterError, match="t_goal|y_goal|coordinates"):
        BallThrowSkill().execute(tau)


# (first, second, expected (speed, height) levels): Algorithm 1 with its errata fixed.
ALGORITHM_1_CASES = [
    # nothing to say: within 0.05 + 0.15 (4 - t) seconds and 0.5 + 0.15 (y + 15) metres
    ([4.0, -15.0], [4.04, -14.6], (0, 0)),
    ([1.0, 15.0], [1.49, 19.4], (0, 0)),
    # time: later arrival is slower (erratum 2: the sign flip applies to the time)
    ([2.0, 0.0], [2.5, 0.0], (-1, 0)),
    ([2.0, 0.0], [1.5, 0.0], (1, 0)),
    ([2.0, 0.0], [3.0, 0.0], (-2, 0)),  # 1.0 > 0.6 + 0.3, <= 1.2 + 0.34
    ([2.0, 0.0], [3.6, 0.0], (-3, 0)),  # 1.6 > 1.54
    # height: the middle test compares |δy| with 6 + 0.15 (y + 15) (erratum 1)
    ([2.0, 0.0], [2.0, 5.0], (0, 1)),  # 2.75 < 5 <= 8.25
    ([2.0, 0.0], [2.0, 10.0], (0, 2)),  # 8.25 < 10 <= 14.55
    ([2.0, 0.0], [2.0, -15.0], (0, -3)),  # 15 > 14.55
    # erratum 1 bites: a large time difference must not lift a small height difference to 2
    ([2.0, 0.0], [3.0, 5.0], (-2, 1)),
    # erratum 2 bites: a later and higher throw is "slower and higher", not "faster and lower"
    ([1.5, -10.0], [2.5, 5.0], (-2, 3)),
]


@pytest.mark.parametrize("first, second, expected", ALGORITHM_1_CASES)
def test_algorithm_1_corrected(first, second, expected):
    assert algorithm1(first, second) == expected


@pytest.mark.parametrize("first, second, expected", ALGORITHM_1_CASES)
def test_labeller_writes_words_that_parse_back_to_algorithm_1(grammar, first, second, expected):
    labeller = BallThrowLabeller(grammar)
    phrase = labeller.describe(first, second)
    if expected == (0, 0):
        assert phrase is None
        assert nothing_to_say(first, second)
        return
    assert isinstance(phrase, str) and phrase.strip()
    raw = tuple(int(v) for v in grammar.parse(phrase).raw)
    assert raw == labeller.raw(expected)


def test_canonical_words(grammar):
    labeller = BallThrowLabeller(grammar)
    assert labeller.words((1, 3)) == "a little faster and much higher"
    assert labeller.words((-2, 0)) == "slower"
    assert labeller.words((0, -1)) == "a little lower"


def test_noise_is_seedable_and_synonyms_keep_the_meaning(grammar):
    pairs = [
        (
            TASK_SPACE.sample(np.random.default_rng(i)),
            TASK_SPACE.sample(np.random.default_rng(100 + i)),
        )
        for i in range(60)
    ]

    def phrases(seed):
        labeller = BallThrowLabeller(
            grammar, misjudge=0.3, skip=0.3, synonyms=1.0, rng=np.random.default_rng(seed)
        )
        return [labeller.describe(a, b) for a, b in pairs]

    assert phrases(5) == phrases(5)
    assert phrases(5) != phrases(6)
    synonyms_only = BallThrowLabeller(grammar, synonyms=1.0, rng=np.random.default_rng(0))
    words = set()
    for a, b in pairs:
        phrase = synonyms_only.describe(a, b)
        if phrase is None:
            continue
        words.add(phrase)
        raw = tuple(int(v) for v in grammar.parse(phrase).raw)
        assert raw == synonyms_only.raw(algorithm1(a, b))
    assert any(not w.startswith(("a little ", "much ")) for w in words)


def test_skip_drops_one_of_two_axes(grammar):
    labeller = BallThrowLabeller(grammar, skip=1.0, rng=np.random.default_rng(0))
    for _ in range(10):
        levels = labeller.levels([2.0, 0.0], [3.6, 14.0])
        assert sorted(map(abs, levels)) in ([0, 2], [0, 3])


def test_noise_levels_are_validated(grammar):
    with pytest.raises(ValueError, match="misjudge"):
        BallThrowLabeller(grammar, misjudge=-1)
    with pytest.raises(ValueError, match="probabilities"):
        BallThrowLabeller(grammar, skip=2)


def test_error_is_range_scaled_and_convergence_is_nothing_to_say():
    assert error([1.0, -15.0], [4.0, 15.0]) == pytest.approx(np.sqrt(2))
    assert error([2.0, 0.0], [2.3, 3.0]) == pytest.approx(np.hypot(0.1, 0.1))
    assert converged([2.0, 0.0], [2.05, 1.0])
    assert not converged([2.0, 0.0], [2.5, 1.0])
    task = make_task()
    # Below the task's convergence error every pair is converged, wherever it lies.
    rng = np.random.default_rng(0)
    for tau in TASK_SPACE.sample(rng, 200):
        offset = rng.normal(size=2)
        offset *= 0.99 * task.convergence_error / np.linalg.norm(offset)
        target = np.clip(tau + offset * TASK_SPACE.span, TASK_SPACE.lower, TASK_SPACE.upper)
        assert converged(tau, target)


@pytest.mark.filterwarnings("ignore:.*symmetric and normalized space")
def test_gymnasium_env_is_registered_and_follows_the_api():
    from gymnasium.utils.env_checker import check_env

    env = gym.make(ENV_ID)
    check_env(env.unwrapped, skip_render_check=True)
    observation, info = env.reset(seed=1, options={"target": [2.0, 3.0]})
    np.testing.assert_allclose(observation, [2.0, 3.0])
    _, reward, terminated, truncated, info = env.step(np.array([2.0, 3.0]))
    assert terminated and not truncated
    assert reward == pytest.approx(0.0, abs=1e-12) and info["converged"]
    env.reset(seed=1)
    _, reward, *_ = env.step(np.array([1.0, -15.0]))
    assert reward < 0


def test_env_can_be_made_by_module_prefix():
    env = gym.make(f"adverbs.skills.ball_throw:{ENV_ID}")
    observation, _ = env.reset(seed=0)
    assert TASK_SPACE.contains(observation)


times = st.floats(1.0, 4.0, allow_nan=False)
heights = st.floats(-15.0, 15.0, allow_nan=False)


@settings(max_examples=200)
@given(times, heights, times, heights)
def test_every_phrase_parses_back_to_the_levels_meant(t1, y1, t2, y2):
    grammar = load_grammar("ball-throw")
    labeller = BallThrowLabeller(grammar)
    levels = algorithm1([t1, y1], [t2, y2])
    phrase = labeller.describe([t1, y1], [t2, y2])
    assert (phrase is None) == (levels == (0, 0))
    if phrase is not None:
        assert tuple(int(v) for v in grammar.parse(phrase).raw) == labeller.raw(levels)
    # the sign says which way the second throw lies
    if levels[0]:
        assert (levels[0] > 0) == (t2 < t1)
    if levels[1]:
        assert (levels[1] > 0) == (y2 > y1)
