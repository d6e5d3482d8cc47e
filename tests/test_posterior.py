"""The posterior adverb search, its level model, the oracle and their behaviour users rely on.

Seeds here (100 and up) are not those the documentation's figures use (0).
"""

from __future__ import annotations

import numpy as np
import pytest

from adverbs import load_grammar
from adverbs.skills.ball_throw.task import make_task
from adverbs.skills.core.search import run_search
from adverbs.skills.labels.labelled import fit_grounding, generate_pairs
from adverbs.skills.searchers.grid import GridBelief, default_points_per_axis, grid_points
from adverbs.skills.searchers.levels import (
    PhraseLevelModel,
    fit_level_model,
    grounding_arrays,
    pair_arrays,
    phrase_levels,
)
from adverbs.skills.searchers.oracle import OracleSearch
from adverbs.skills.searchers.posterior import PosteriorSearch

TASK = make_task()
GRAMMAR = load_grammar("ball-throw")
SPACE = TASK.task_space


def _pairs(seed, n=30, noise=0.0):
    return generate_pairs(TASK, n=n, noise=noise, rng=np.random.default_rng(seed))


@pytest.fixture(scope="module")
def model():
    taus, deltas, levels = pair_arrays(_pairs(100), GRAMMAR, SPACE)
    return PhraseLevelModel().fit(taus, deltas, levels)


def test_phrase_levels_read_the_grammars_vector():
    assert phrase_levels(GRAMMAR.parse("a little faster and much higher").vector).tolist() == [1, 3]
    assert phrase_levels(GRAMMAR.parse("slower").vector).tolist() == [-2, 0]
    # Stacked degrees are clipped to "much", and a non-zero entry is never read as nothing.
    assert phrase_levels(GRAMMAR.parse("much much lower").vector).tolist() == [0, -3]
    assert phrase_levels([1 / 6, 0.0]).tolist() == [1, 0]


def test_the_level_model_learns_the_axes_and_the_degrees(model):
    # Ball-Throw's speed axis is the time coordinate reversed, its height axis the height.
    assert np.allclose(model.directions_, [[-1, 0], [0, 1]])
    # Much later than the throw seen means much slower; a tiny difference means nothing said.
    tau = SPACE.to_unit([2.0, 0.0])
    far = model.log_proba(tau, np.array([2.5, 0.0]) / SPACE.span)[0]
    near = model.log_proba(tau, np.array([0.01, 0.1]) / SPACE.span)[0]
    assert far[0].argmax() == 0  # level -3 on speed: "much slower"
    assert near[0].argmax() == 3 and near[1].argmax() == 3  # level 0 on both axes
    assert np.allclose(np.exp(far).sum(axis=1), 1.0)


def test_both_magnitude_models_fit_and_give_probabilities():
    taus, deltas, levels = pair_arrays(_pairs(101, n=10), GRAMMAR, SPACE)
    for magnitude in ("ordinal", "multinomial"):
        fitted = PhraseLevelModel(magnitude=magnitude).fit(taus, deltas, levels)
        p = np.exp(fitted.log_proba(taus, deltas))
        assert np.all(np.isfinite(p)) and np.allclose(p.sum(axis=2), 1.0)
    with pytest.raises(ValueError, match="unknown magnitude model"):
        PhraseLevelModel(magnitude="forest").fit(taus, deltas, levels)


def test_the_level_model_learns_from_the_pairs_a_grounding_was_fitted_on():
    pairs = _pairs(102)
    grounding = fit_grounding(pairs, GRAMMAR, SPACE, "linear")
    from_grounding = grounding_arrays(grounding, SPACE)
    for a, b in zip(from_grounding, pair_arrays(pairs, GRAMMAR, SPACE)):
        assert np.allclose(a, b)
    assert fit_level_model(grounding, SPACE).n_axes_ == 2


@pytest.mark.parametrize("spread, radius", [(1.0, 0.1), (0.15, 0.05)])
def test_the_posterior_concentrates_on_the_target_with_a_noiseless_person(model, spread, radius):
    # Executions anywhere in the task space, or around the target as a search's come to be.
    rng = np.random.default_rng(103)
    person = TASK.make_labeller(0.0, rng)
    target = np.array([2.6, 4.0])
    search = PosteriorSearch(model, GRAMMAR, SPACE, start=[1.5, -10.0])
    near = np.linalg.norm((search.belief.points - target) / SPACE.span, axis=1) < radius
    prior_mass = search.belief.weights[near].sum()
    for _ in range(12):
        tau = SPACE.clip(target + spread * SPACE.span * rng.uniform(-0.5, 0.5, 2))
        search.tell(tau[None, :], [person.describe(tau, target)])
    mass = search.belief.weights[near].sum()
    assert mass > 0.9 and mass > 10 * prior_mass
    assert np.linalg.norm((search.mean - target) / SPACE.span) < radius / 2


def test_contradictory_phrases_never_empty_the_posterior(model):
    search = PosteriorSearch(model, GRAMMAR, SPACE, start=[2.5, 0.0])
    tau = np.array([[2.5, 0.0]])
    phrases = [
        "much faster",
        "much slower",
        "much higher",
        "much lower",
        None,
        "a little faster and much lower",
        "much slower and much higher",
    ] * 6
    for phrase in phrases:
        search.tell(tau, [phrase])
        weights = search.belief.weights
        assert np.all(np.isfinite(weights)) and np.isclose(weights.sum(), 1.0)
        assert SPACE.contains(search.mean)
    # The belief has not collapsed onto a cell: contradictions leave it spread.
    assert weights.max() < 0.5


def test_a_search_that_is_told_contradictions_still_converges_afterwards(model):
    person = TASK.make_labeller(0.0, np.random.default_rng(104))
    target = np.array([3.2, -6.0])
    search = PosteriorSearch(model, GRAMMAR, SPACE, start=[1.5, 10.0])
    for phrase in ["much faster", "much slower", "much higher"]:  # a confused start
        search.tell(search.ask(), [phrase])
    result = run_search(
        search,
        TASK.make_skill(),
        target,
        TASK.error,
        TASK.converged,
        labeller=person,
        max_corrections=20,
    )
    assert result.converged


def test_the_posterior_search_is_deterministic(model):
    def trace():
        search = PosteriorSearch(model, GRAMMAR, SPACE, start=[1.2, 12.0], choose="accept")
        result = run_search(
            search,
            TASK.make_skill(),
            np.array([3.1, -2.0]),
            TASK.error,
            TASK.converged,
            labeller=TASK.make_labeller(0.3, np.random.default_rng(5)),
        )
        return result.taus

    assert trace() == trace()


def _oracle(start, noise=0.0, seed=0):
    skill = TASK.make_skill()
    return OracleSearch(
        lambda rng: TASK.make_labeller(noise, rng),
        GRAMMAR,
        SPACE,
        start,
        outcome_of=lambda tau: skill.execute(tau).result,
        copies=1 if noise == 0 else 32,
        rng=np.random.default_rng(seed),
    )


def test_the_oracle_converges_within_five_phrases_on_a_grid_of_targets():
    skill = TASK.make_skill()
    person = TASK.make_labeller(0.0, np.random.default_rng(0))
    counts = []
    for target in grid_points(SPACE, 4):
        for start in ([1.0, -15.0], [4.0, 15.0], [2.5, 0.0]):
            result = run_search(
                _oracle(start),
                skill,
                target,
                TASK.error,
                TASK.converged,
                labeller=person,
                max_corrections=20,
            )
            assert result.converged
            counts.append(result.paper_episodes)
    assert max(counts) <= 5


def test_the_oracle_finds_targets_in_a_region_thinner_than_a_grid_cell():
    # "lower" from 1.85 m puts the target above -13.016 m, and "a little lower" from -12.04 m
    # below -12.98 m: 4 cm of height, a fifth of a grid cell.
    start, target = np.array([3.8177, 1.8483]), np.array([2.97806, -13.00777])
    person = TASK.make_labeller(0.0, np.random.default_rng(0))
    result = run_search(
        _oracle(start),
        TASK.make_skill(),
        target,
        TASK.error,
        TASK.converged,
        labeller=person,
        max_corrections=20,
    )
    assert result.converged and result.paper_episodes <= 5


def test_the_oracle_with_a_noisy_person_keeps_every_target_possible():
    search = _oracle([2.0, 0.0], noise=0.3, seed=105)
    for phrase in ["much faster", "much slower", "much faster", "much slower"]:
        search.tell(search.ask(), [phrase])
    assert np.all(search.belief.weights > 0) and np.isclose(search.belief.weights.sum(), 1.0)


def test_a_grid_belief_is_uniform_first_and_refuses_non_finite_evidence():
    belief = GridBelief(SPACE, 11)
    assert belief.points.shape == (121, 2) and np.allclose(belief.weights, 1 / 121)
    assert np.allclose(belief.mean, (SPACE.lower + SPACE.upper) / 2)
    with pytest.raises(ValueError, match="finite"):
        belief.update(np.full(121, -np.inf))
    belief.update(np.full(121, -1e6))  # uniformly unlikely evidence changes nothing
    assert np.allclose(belief.weights, 1 / 121)
    assert default_points_per_axis(2) == 158 and default_points_per_axis(3) == 29


def test_a_quantity_moves_the_posterior_by_about_its_amount(model):
    """ "2 m higher" after a throw: the belief's mean lands about 2 m above the throw's height,
    where "higher" alone leaves it wherever the level model's step for a bare level puts it."""
    from adverbs.skills.core.measures import axis_coordinates

    start = np.array([2.0, 0.0])
    coordinates = axis_coordinates(TASK, GRAMMAR)
    moved = {}
    for said in ("2 m higher", "6 m higher", "higher"):
        search = PosteriorSearch(model, GRAMMAR, SPACE, start, coordinates=coordinates)
        search.tell(start[None, :], [said])
        moved[said] = search.ask()[0] - start
    assert abs(moved["2 m higher"][1] - 2.0) < 0.5 and abs(moved["2 m higher"][0]) < 0.2
    assert abs(moved["6 m higher"][1] - 6.0) < 1.2
    assert abs(moved["higher"][1] - moved["2 m higher"][1]) > 0.5
    # Without the task's coordinates a quantity is read as its level alone.
    plain = PosteriorSearch(model, GRAMMAR, SPACE, start)
    plain.tell(start[None, :], ["2 m higher"])
    assert np.allclose(plain.ask()[0] - start, moved["higher"])
