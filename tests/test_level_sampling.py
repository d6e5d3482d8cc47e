"""The simulated people's vectorised noise (``sample_levels``), which the oracle counts on,
against their own ``levels``, one call at a time."""

from __future__ import annotations

from collections import Counter

import numpy as np
import pytest

from adverbs.skills.tasks.registry import get_task


@pytest.mark.parametrize("task_name", ["ball-throw", "fetch-slide", "fetch-place"])
def test_a_noiseless_person_says_the_same_either_way(task_name):
    task = get_task(task_name)
    person = task.make_labeller(0.0, np.random.default_rng(110))
    rng = np.random.default_rng(111)
    for first in task.task_space.sample(rng, 5):
        seconds = task.task_space.sample(rng, 200)
        many = person.sample_levels(first, seconds, 1, rng)[0]
        one = [person.raw(person.levels(first, second)) for second in seconds]
        assert [tuple(row) for row in many] == one


@pytest.mark.parametrize("task_name", ["ball-throw", "fetch-slide", "fetch-place"])
def test_a_noisy_person_says_each_phrase_as_often_either_way(task_name):
    task = get_task(task_name)
    rng = np.random.default_rng(112)
    first, second = task.task_space.sample(rng, 2)
    # Close enough for the noise to matter.
    second = task.task_space.clip(first + 0.05 * task.task_space.span)
    person = task.make_labeller(0.3, np.random.default_rng(113))
    many = Counter(map(tuple, person.sample_levels(first, second[None, :], 4000, rng)[:, 0]))
    people = (task.make_labeller(0.3, np.random.default_rng(1000 + k)) for k in range(2000))
    one = Counter(tuple(p.raw(p.levels(first, second))) for p in people)
    assert len(one) > 1  # the noise does change what is said here
    for levels in set(many) | set(one):
        assert abs(many[levels] / 4000 - one[levels] / 2000) < 0.05
