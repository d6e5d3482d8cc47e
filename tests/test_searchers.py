"""PI²-CMA, the CMA-ES and CEM wrappers, the adverb searcher and the one search loop."""

from __future__ import annotations

import numpy as np
import pytest

from adverbs import load_grammar
from adverbs.skills.ball_throw.task import make_task
from adverbs.skills.core.search import run_search
from adverbs.skills.searchers import CEM, CMAES, PI2CMA
from adverbs.skills.searchers.adverb import AdverbSearch
from adverbs.skills.searchers.pi2cma import clip_eigenvalues, probability_weights

OPTIMUM = np.array([1.0, -2.0, 0.5])


def quadratic(x):
    return np.sum((np.atleast_2d(x) - OPTIMUM) ** 2 * [1.0, 4.0, 0.5], axis=1)


def minimise(searcher, updates):
    for _ in range(updates):
        thetas = searcher.ask()
        searcher.tell(thetas, quadratic(thetas))
    return searcher.mean


@pytest.mark.parametrize("seed", range(4))
def test_pi2cma_converges_on_a_quadratic(seed):
    # h = 10 puts nearly all weight on the best sample, so without a floor the covariance
    # collapses before the mean arrives; the floor (bounded exploration) lets it arrive.
    searcher = PI2CMA(np.zeros(3), std=1.0, rollouts=10, eliteness=10.0, min_std=1e-2, seed=seed)
    mean = minimise(searcher, 150)
    np.testing.assert_allclose(mean, OPTIMUM, atol=1e-2)
    assert searcher.updates == 150 and searcher.feedback == "cost"


def test_pi2cma_is_reproducible_per_seed_and_accepts_a_generator():
    a = minimise(PI2CMA(np.zeros(3), std=1.0, seed=7), 20)
    b = minimise(PI2CMA(np.zeros(3), std=1.0, seed=7), 20)
    c = minimise(PI2CMA(np.zeros(3), std=1.0, seed=8), 20)
    d = minimise(PI2CMA(np.zeros(3), std=1.0, seed=np.random.default_rng(7)), 20)
    np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(a, d)
    assert not np.array_equal(a, c)


def test_pi2cma_update_is_stulp_and_sigaud():
    searcher = PI2CMA([0.0, 0.0], std=1.0, rollouts=3, eliteness=10.0, seed=0)
    thetas = np.array([[1.0, 0.0], [0.0, 2.0], [-1.0, -1.0]])
    costs = np.array([0.0, 1.0, 0.5])
    weights = np.exp(-10.0 * (costs - 0.0) / 1.0)
    weights /= weights.sum()
    old_mean = searcher.mean.copy()
    searcher.tell(thetas, costs)
    np.testing.assert_allclose(searcher.mean, weights @ thetas)
    offsets = thetas - old_mean  # around the OLD mean
    np.testing.assert_allclose(searcher.covariance, (offsets * weights[:, None]).T @ offsets)


def test_equal_costs_give_uniform_weights():
    np.testing.assert_allclose(probability_weights([2.0, 2.0, 2.0, 2.0], 10.0), 0.25)
    with pytest.raises(ValueError, match="finite"):
        probability_weights([1.0, np.nan], 10.0)


def test_exploration_bounds_clip_eigenvalues_and_samples_stay_in_bounds():
    searcher = PI2CMA(
        [0.0, 0.0],
        std=[0.1, 10.0],
        min_std=0.5,
        max_std=2.0,
        bounds=([-1.0, -1.0], [1.0, 1.0]),
        seed=0,
    )
    values = np.linalg.eigvalsh(searcher.covariance)
    assert values.min() >= 0.25 - 1e-12 and values.max() <= 4.0 + 1e-12
    samples = searcher.ask()
    assert samples.shape == (10, 2)
    assert np.all(samples >= -1.0) and np.all(samples <= 1.0)
    # A collapsed update is lifted back to the floor, and stays positive definite.
    searcher.tell(np.zeros((10, 2)), np.arange(10.0))
    assert np.linalg.eigvalsh(searcher.covariance).min() >= 0.25 - 1e-12
    # Full covariances are clipped by eigenvalue, not by diagonal.
    full = np.array([[4.0, 3.9], [3.9, 4.0]])
    clipped = clip_eigenvalues(full, 0.25, 1.0)
    assert np.linalg.eigvalsh(clipped).min() >= 0.25 - 1e-12
    assert np.linalg.eigvalsh(clipped).max() <= 1.0 + 1e-12


def test_per_coordinate_bounds_must_share_one_scale():
    searcher = PI2CMA(
        [0.0, 0.0], std=[1.0, 100.0], min_std=[0.01, 1.0], max_std=[0.5, 50.0], seed=0
    )
    np.testing.assert_allclose(searcher.std, [0.5, 50.0])
    with pytest.raises(ValueError, match="proportional"):
        PI2CMA([0.0, 0.0], min_std=[0.01, 1.0], max_std=[0.5, 0.5])


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"mean": [np.nan, 0.0]}, "finite"),
        ({"mean": [0.0, 0.0], "rollouts": 0}, "rollouts"),
        ({"mean": [0.0, 0.0], "std": -1.0}, "std"),
        ({"mean": [0.0, 0.0], "covariance": [[1.0, 2.0], [0.0, 1.0]]}, "symmetric"),
    ],
)
def test_pi2cma_rejects_bad_settings(kwargs, match):
    with pytest.raises(ValueError, match=match):
        PI2CMA(**kwargs)


def test_cmaes_converges_on_a_quadratic_and_is_reproducible():
    def run(seed):
        return minimise(CMAES(np.zeros(3), std=1.0, popsize=10, seed=seed), 80)

    a, b, c = run(3), run(3), run(4)
    np.testing.assert_allclose(a, OPTIMUM, atol=1e-3)
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, c)


def test_cmaes_respects_bounds_and_leaves_the_global_generator_alone():
    np.random.seed(123)
    before = np.random.get_state()[1].copy()
    searcher = CMAES([0.0, 0.0], std=5.0, bounds=([-1.0, -1.0], [1.0, 1.0]), seed=0)
    for _ in range(5):
        samples = searcher.ask()
        assert np.all(np.abs(samples) <= 1.0)
        searcher.tell(samples, quadratic(np.hstack([samples, np.zeros((len(samples), 1))])))
    assert np.all(np.abs(searcher.mean) <= 1.0)
    np.testing.assert_array_equal(np.random.get_state()[1], before)


def test_cem_moves_towards_the_optimum():
    searcher = CEM(np.zeros(3), std=1.0, rollouts=20, min_std=0.05, seed=0)
    start = quadratic(searcher.mean)[0]
    assert quadratic(minimise(searcher, 40))[0] < 0.01 * start


# --- the search loop and the adverb searcher -------------------------------------------------


class FixedStep:
    """A grounding that answers every phrase vector ``l`` with ``l * unit``."""

    low, high = (1.0, -15.0), (4.0, 15.0)

    def __init__(self, unit):
        self.unit = np.asarray(unit, dtype=float)

    def step(self, tau, vector):
        return np.asarray(vector, dtype=float) * self.unit

    def predict(self, X, clip=False):
        X = np.asarray(X, dtype=float)
        return np.array([self.step(row[:2], row[2:]) for row in X])


@pytest.fixture(scope="module")
def ball_throw():
    return make_task(), load_grammar("ball-throw")


def test_reward_search_counts_episodes_both_ways(ball_throw):
    task, _ = ball_throw
    skill = task.make_skill()
    target = np.array([2.0, 3.0])
    at_target = PI2CMA(target, std=0.1, seed=0)
    result = run_search(at_target, skill, target, task.error, task.converged)
    assert (result.episodes, result.paper_episodes, result.converged) == (1, 0, True)

    start = np.array([3.5, -12.0])
    searcher = PI2CMA(
        start,
        std=task.task_space.span / 4,
        min_std=task.task_space.span / 100,
        bounds=(task.task_space.lower, task.task_space.upper),
        seed=1,
    )
    result = run_search(searcher, skill, target, task.error, task.converged, max_episodes=2000)
    assert result.converged and result.paper_converged
    updates = len(result.means) - 1
    assert result.paper_episodes == 10 * updates
    # every rollout and every mean evaluation is an execution
    assert len(result.errors) == 1 + 11 * updates
    assert result.episodes <= len(result.errors)
    assert task.converged(result.taus[result.episodes - 1], target)
    assert not any(task.converged(t, target) for t in result.taus[: result.episodes - 1])


def test_reward_search_that_runs_out_of_budget_is_not_converged(ball_throw):
    task, _ = ball_throw
    searcher = PI2CMA(
        [1.0, -15.0], std=1e-3, seed=0, bounds=(task.task_space.lower, task.task_space.upper)
    )
    result = run_search(
        searcher,
        task.make_skill(),
        np.array([4.0, 15.0]),
        task.error,
        task.converged,
        max_episodes=25,
    )
    assert not result.converged and not result.paper_converged
    # 1 + 2 rounds of (10 rollouts + 1 mean): a third round would need 34 > 25 executions
    assert result.episodes == len(result.errors) == 23
    assert result.paper_episodes == 20 and len(result.means) == 3


@pytest.mark.parametrize(
    "budget, executions", [(1, 1), (11, 1), (12, 12), (22, 12), (23, 23), (24, 23)]
)
def test_reward_search_never_runs_past_its_budget(ball_throw, budget, executions):
    task, _ = ball_throw
    searcher = PI2CMA(
        [1.0, -15.0], std=1e-3, seed=0, bounds=(task.task_space.lower, task.task_space.upper)
    )
    result = run_search(
        searcher,
        task.make_skill(),
        np.array([4.0, 15.0]),
        task.error,
        task.converged,
        max_episodes=budget,
    )
    assert len(result.errors) == len(result.taus) == result.episodes == executions <= budget
    assert result.trace[-1][0] == executions


def test_reward_search_rejects_a_budget_below_one_execution(ball_throw):
    task, _ = ball_throw
    searcher = PI2CMA([1.0, -15.0], std=1e-3, seed=0)
    with pytest.raises(ValueError, match="max_episodes"):
        run_search(
            searcher,
            task.make_skill(),
            np.array([4.0, 15.0]),
            task.error,
            task.converged,
            max_episodes=0,
        )


def test_adverb_search_with_a_step_that_overshoots_halves_it(ball_throw):
    task, grammar = ball_throw
    skill = task.make_skill()
    target = np.array([2.0, -12.0])
    # "a little lower" moves 4 m down from -9.5 to -13.5, "a little higher" 4 m back up: the
    # plain update oscillates around -12 forever, while the no-adverb zone is about 1 m wide.
    grounding = FixedStep([0.0, 12.0])
    plain = run_search(
        AdverbSearch(grounding, grammar, [2.0, -9.5], "asg"),
        skill,
        target,
        task.error,
        task.converged,
        task.make_labeller(0.0, np.random.default_rng(0)),
        max_corrections=10,
    )
    assert not plain.converged and plain.paper_episodes == 10
    halving = AdverbSearch(grounding, grammar, [2.0, -9.5], "halving")
    result = run_search(
        halving,
        skill,
        target,
        task.error,
        task.converged,
        task.make_labeller(0.0, np.random.default_rng(0)),
        max_corrections=10,
    )
    assert result.converged and result.paper_episodes < 10
    assert result.episodes == result.paper_episodes + 1
    assert halving.scale[1] < 1.0 and halving.scale[0] == 1.0


def test_adverb_search_projection_keeps_a_silent_axis_still(ball_throw):
    task, grammar = ball_throw

    class CrossTalk(FixedStep):
        def step(self, tau, vector):
            v = np.asarray(vector, dtype=float)
            return np.array([-1.0 * v[0], 9.0 * v[1] + 4.0 * abs(v[0])])

    tau = np.array([2.0, 0.0])
    phrase = "a little faster"
    plain = AdverbSearch(CrossTalk([0, 0]), grammar, tau, "halving")
    plain.tell(tau[None, :], [phrase])
    projected = AdverbSearch(CrossTalk([0, 0]), grammar, tau, "projected")
    projected.tell(tau[None, :], [phrase])
    assert plain.mean[1] != pytest.approx(0.0)
    assert projected.mean[1] == pytest.approx(0.0, abs=1e-9)
    assert projected.mean[0] == pytest.approx(plain.mean[0])


def test_adverb_search_rejects_unknown_updates(ball_throw):
    _, grammar = ball_throw
    with pytest.raises(ValueError, match="known updates"):
        AdverbSearch(FixedStep([1, 1]), grammar, [2.0, 0.0], "bisect")
