"""The beliefs over the target: grid, factored and particles, and how a search chooses one.

The synthetic tasks are the scaling benchmark's (``benchmarks/synthetic_tasks.py``), loaded as a
researcher's own module would be. Seeds here (200 and up) are not the benchmark's.
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import numpy as np
import pytest

from adverbs import load_grammar
from adverbs.skills.ball_throw.task import make_task
from adverbs.skills.core.search import run_search
from adverbs.skills.labels.labelled import generate_pairs
from adverbs.skills.searchers.beliefs import BeliefChoiceError, choose_belief, make_belief
from adverbs.skills.searchers.evidence import Observation, ObservationModel, amount_log_likelihood
from adverbs.skills.searchers.factored import Block, FactoredBelief, blocks_of
from adverbs.skills.searchers.grid import GridBelief
from adverbs.skills.searchers.levels import PhraseLevelModel, pair_arrays
from adverbs.skills.searchers.oracle import OracleSearch
from adverbs.skills.searchers.particles import ParticleBelief
from adverbs.skills.searchers.person import PersonLevels, axis_dependence
from adverbs.skills.searchers.posterior import PosteriorSearch

BALL = make_task()
BALL_GRAMMAR = load_grammar("ball-throw")
SPACE = BALL.task_space
BENCHMARKS = Path(__file__).resolve().parent.parent / "benchmarks"


def _synthetic():
    if "synthetic_tasks" not in sys.modules:
        spec = importlib.util.spec_from_file_location(
            "synthetic_tasks", BENCHMARKS / "synthetic_tasks.py"
        )
        module = importlib.util.module_from_spec(spec)
        sys.modules["synthetic_tasks"] = module
        spec.loader.exec_module(module)
    return sys.modules["synthetic_tasks"]


@pytest.fixture(scope="module")
def ball_model():
    pairs = generate_pairs(BALL, n=30, rng=np.random.default_rng(200))
    return PhraseLevelModel().fit(*pair_arrays(pairs, BALL_GRAMMAR, SPACE))


def _phrases_about(target, rng, count, spread=0.5):
    person = BALL.make_labeller(0.0, rng)
    for _ in range(count):
        tau = SPACE.clip(target + spread * SPACE.span * rng.uniform(-1, 1, 2))
        said = person.levels(tau, target)
        yield tau, Observation(tuple(int(v) for v in person.raw(said)))


def test_a_factored_belief_equals_the_grids_marginals_on_a_separable_task(ball_model):
    # Ball-Throw's axes are its coordinates: the posterior is a product, and a factored belief
    # on the grid's own values holds exactly the grid's marginals.
    observations = ObservationModel.from_level_model(ball_model)
    assert blocks_of(observations.dependence()) == [Block((0,), (0,)), Block((1,), (1,))]
    grid = GridBelief(SPACE, 61)
    factored = FactoredBelief(SPACE, blocks_of(observations.dependence()), {1: 61})
    for tau, said in _phrases_about(np.array([2.7, 5.0]), np.random.default_rng(201), 6):
        evidence = observations.evidence(SPACE, tau, said)
        grid.observe(evidence)
        factored.observe(evidence)
    for coordinate in (0, 1):
        values, expected = grid.marginal(coordinate)
        got_values, got = factored.marginal(coordinate)
        assert np.allclose(values, got_values) and np.allclose(got, expected, atol=1e-9)
    assert np.allclose(factored.mean, grid.mean)
    assert np.allclose(factored.covariance(), grid.covariance(), atol=1e-9)


def test_the_particle_beliefs_mean_converges_to_the_grids(ball_model):
    observations = ObservationModel.from_level_model(ball_model)
    grid = GridBelief(SPACE)
    particles = ParticleBelief(SPACE, 4000, np.random.default_rng(202))
    for tau, said in _phrases_about(np.array([1.9, -4.0]), np.random.default_rng(203), 4):
        evidence = observations.evidence(SPACE, tau, said)
        grid.observe(evidence)
        particles.observe(evidence)
    spread = np.sqrt(np.diag(grid.covariance()))
    assert np.all(np.abs(particles.mean - grid.mean) < 0.1 * spread + 1e-3 * SPACE.span)
    assert np.allclose(np.sqrt(np.diag(particles.covariance())), spread, rtol=0.2)


@pytest.mark.parametrize("kind", ["grid", "factored", "particles"])
def test_no_belief_empties_or_turns_nan_after_a_long_run_of_unlikely_phrases(ball_model, kind):
    search = PosteriorSearch(
        ball_model, BALL_GRAMMAR, SPACE, [2.5, 0.0], belief=kind, rng=np.random.default_rng(204)
    )
    tau = np.array([[2.5, 0.0]])
    for phrase in ["much faster", "much slower", "much higher and much faster", None] * 12:
        search.tell(tau, [phrase])
        assert SPACE.contains(search.mean)
    if kind == "particles":
        assert len(search.belief.unit) == 2000 and np.all(np.isfinite(search.belief.unit))
    else:
        weights = (
            search.belief.weights
            if kind == "grid"
            else np.concatenate([search.belief.block_weights(b) for b in range(2)])
        )
        assert np.all(np.isfinite(weights)) and np.all(weights >= 0)
    assert np.all(np.isfinite(search.belief.covariance()))


def test_beliefs_refuse_non_finite_evidence():
    blocks = [Block((0,), (0,)), Block((1,), (1,))]
    with pytest.raises(ValueError, match="finite"):
        FactoredBelief(SPACE, blocks).observe(lambda points, groups: np.full((501, 2), np.nan))
    with pytest.raises(ValueError, match="finite"):
        ParticleBelief(SPACE, 10).observe(lambda points, groups: np.full(10, -np.inf))
    with pytest.raises(ValueError, match="distinct coordinates"):
        FactoredBelief(SPACE, [Block((0,), (0,)), Block((0,), (1,))])


def test_the_choice_of_belief_follows_the_axes():
    aligned = np.eye(6, dtype=bool)
    pairs = np.kron(np.eye(3), np.ones((2, 2))).astype(bool)
    mixed = np.ones((6, 6), dtype=bool)
    assert choose_belief(2, np.ones((2, 2), dtype=bool)) == "grid"
    assert choose_belief(6, aligned) == "factored"
    assert choose_belief(6, pairs) == "factored"
    assert choose_belief(6, mixed) == "particles"
    assert choose_belief(3, np.ones((3, 3), dtype=bool)) == "grid"
    assert choose_belief(6, None) == "particles"
    assert choose_belief(6, aligned, "particles") == "particles"
    with pytest.raises(BeliefChoiceError, match="tie 6 coordinates"):
        choose_belief(6, mixed, "factored")
    with pytest.raises(BeliefChoiceError, match="unknown belief"):
        choose_belief(6, mixed, "histogram")
    assert [b.coordinates for b in blocks_of(pairs)] == [(0, 1), (2, 3), (4, 5)]
    assert isinstance(make_belief("auto", SPACE), GridBelief)


def test_the_oracle_reads_which_coordinates_each_axis_speaks_of():
    synthetic = _synthetic()
    for name, expected in (("synth4", np.eye(4, dtype=bool)), ("synth4-mixed", None)):
        task = synthetic.make_task(name)
        person = PersonLevels([task.make_labeller(0.0, None)], load_grammar(task.grammar))
        found = axis_dependence(person, task.task_space, np.random.default_rng(205))
        assert np.array_equal(found, expected) if expected is not None else found.all()


def _fitted(task, seed, noise=0.0):
    grammar = load_grammar(task.grammar)
    pairs = generate_pairs(task, noise=noise, rng=np.random.default_rng(seed))
    return grammar, PhraseLevelModel().fit(*pair_arrays(pairs, grammar, task.task_space))


@pytest.mark.parametrize("name, kind", [("synth6", "factored"), ("synth6-mixed", "particles")])
def test_the_searches_find_a_six_axis_target_in_a_few_phrases(name, kind):
    task = _synthetic().make_task(name)
    grammar, model = _fitted(task, 206)
    skill, space = task.make_skill(), task.task_space
    rng = np.random.default_rng(207)
    for trial in range(3):
        start, target = space.sample(rng), space.sample(rng)
        posterior = PosteriorSearch(model, grammar, space, start, rng=np.random.default_rng(trial))
        oracle = OracleSearch(
            lambda stream: task.make_labeller(0.0, stream),
            grammar,
            space,
            start,
            outcome_of=lambda tau: skill.execute(tau).result,
            rng=np.random.default_rng(trial),
        )
        assert posterior.belief_kind == oracle.belief_kind == kind
        for search in (posterior, oracle):
            result = run_search(
                search,
                skill,
                target,
                task.error,
                task.converged,
                labeller=task.make_labeller(0.0, rng),
                max_corrections=30,
            )
            assert result.converged and result.paper_episodes <= 7


def test_a_particle_search_gives_the_same_numbers_for_the_same_seed():
    task = _synthetic().make_task("synth4-mixed")
    grammar, model = _fitted(task, 208, noise=0.2)
    skill = task.make_skill()

    def path(seed):
        search = PosteriorSearch(
            model, grammar, task.task_space, [0.2] * 4, rng=np.random.default_rng(seed)
        )
        person = task.make_labeller(0.2, np.random.default_rng(209))
        return run_search(
            search, skill, np.array([0.7, 0.1, 0.5, 0.9]), task.error, task.converged, person
        ).taus

    assert path(3) == path(3)
    assert path(3) != path(4)


def test_a_measured_amount_is_one_more_term_of_the_likelihood(ball_model):
    # "a little higher: 0.2 of the range", the amount measured within 15 %.
    observations = ObservationModel.from_level_model(ball_model, extra=[amount_log_likelihood])
    belief = make_belief("factored", SPACE, observations.dependence())
    tau = np.array([2.0, -5.0])
    said = Observation((0, 1), amounts=(np.nan, 0.2))
    belief.observe(observations.evidence(SPACE, tau, said))
    values, weights = belief.marginal(1)
    expected = tau[1] + 0.2 * SPACE.span[1]
    assert abs(weights @ values - expected) < 0.02 * SPACE.span[1]
    assert np.sqrt(weights @ (values - expected) ** 2) < 0.05 * SPACE.span[1]
    # The speed axis heard only its level (nothing to say): most of its mass stays near τ.
    speed_values, speed_weights = belief.marginal(0)
    assert speed_weights[np.abs(speed_values - tau[0]) < 0.4].sum() > 0.8
    # A phrase without amounts adds nothing.
    u = np.array([[0.0, 0.2], [0.0, 0.3]])
    assert not np.any(amount_log_likelihood(u, tau, Observation((0, 0))))


def test_the_vectorised_likelihood_is_the_level_models_own(ball_model):
    rng = np.random.default_rng(210)
    tau, deltas = rng.random(2), rng.uniform(-1, 1, (300, 2))
    full = ball_model.log_proba(tau[None, :], deltas)
    for levels in ([0, 0], [1, -3], [-2, 2], [3, 0]):
        heard = full[:, [0, 1], np.array(levels) + 3]
        fast = ball_model.axis_log_proba(tau, deltas @ ball_model.directions_.T, levels)
        assert np.allclose(fast, heard, atol=1e-12)


def test_the_ordinal_models_gradient_is_exact():
    from scipy.optimize import approx_fprime

    from adverbs.skills.searchers.ordinal import ordinal_loss

    rng = np.random.default_rng(211)
    x, tau, sizes = rng.normal(-2, 1, 80), rng.random((80, 3)), rng.integers(0, 4, 80)
    for _ in range(4):
        params = np.concatenate([[2 + rng.random()], rng.normal(0, 1, 12)])
        loss, gradient = ordinal_loss(params, x, tau, sizes, 0.3)
        numeric = approx_fprime(params, lambda p: ordinal_loss(p, x, tau, sizes, 0.3)[0], 1e-7)
        assert np.allclose(gradient, numeric, rtol=1e-3, atol=1e-3)
