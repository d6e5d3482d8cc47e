"""The scripted Fetch Place skill puts the block where it is asked to, across the task space."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from adverbs.skills.core.protocols import TaskParameterError
from adverbs.skills.fetch_place.skill import TASK_SPACE, FetchPlaceSkill


@pytest.fixture(scope="module")
def skill():
    return FetchPlaceSkill()


def test_the_block_lands_within_millimetres_of_every_place(skill):
    places = np.vstack(
        [
            TASK_SPACE.sample(np.random.default_rng(3), 16),
            list(itertools.product(*zip(TASK_SPACE.low, TASK_SPACE.high))),
        ]
    )
    errors = []
    for tau in places:
        outcome = skill.execute(tau)
        assert outcome.result.shape == (3,)
        assert outcome.info["held"]
        errors.append(np.linalg.norm(outcome.result - tau))
        assert outcome.info["distance"] == pytest.approx(errors[-1])
    errors = np.array(errors)
    assert np.median(errors) < 0.002 and errors.max() < 0.008


def test_the_result_is_where_the_block_ends_and_it_was_carried_there(skill):
    tau = np.array([1.45, 0.85, 0.8])
    outcome = skill.execute(tau)
    block = outcome.info["trajectory"]["block"]
    np.testing.assert_array_equal(block[-1], outcome.result)
    assert block[0][2] == pytest.approx(0.425, abs=1e-3)  # it started on the table
    assert outcome.result[2] > 0.79  # and is held high in the air at the end
    np.testing.assert_array_equal(skill.execute(tau).result, outcome.result)


def test_a_place_outside_the_region_is_refused_with_its_coordinate(skill):
    with pytest.raises(TaskParameterError, match="z = 1.2"):
        skill.execute([1.3, 0.7, 1.2])
    with pytest.raises(TaskParameterError, match="3 coordinates"):
        skill.execute([1.3, 0.7])
