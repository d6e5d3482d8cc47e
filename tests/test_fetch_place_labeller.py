"""The simulated Fetch Place worker: the visible difference in the robot's words, on the paper's
degree scale, every phrase parseable; its noise seeded, and vectorised as the oracle counts on."""

from __future__ import annotations

import itertools
from collections import Counter
from fractions import Fraction

import numpy as np
import pytest

from adverbs import load_grammar
from adverbs.skills.fetch_place.labeller import THRESHOLDS, CrowdWorker
from adverbs.skills.fetch_place.skill import TASK_SPACE
from adverbs.skills.labels.wording import omit_one_of_many

FIRST = (1.30, 0.75, 0.60)


@pytest.fixture(scope="module")
def grammar():
    return load_grammar("fetch-place")


def _raw(grammar, phrase):
    return dict(zip(grammar.axes, (int(v) for v in grammar.parse(phrase).raw)))


@pytest.mark.parametrize(
    "delta, phrase",
    [
        ((0.0, 0.0, 0.10), "higher"),
        ((0.0, 0.0, -0.04), "a little lower"),
        ((0.0, 0.0, 0.25), "much higher"),
        ((0.0, -0.10, 0.0), "to the right"),  # world -y is the robot's right
        ((0.0, 0.05, 0.0), "a little to the left"),
        ((0.12, 0.0, 0.0), "further away"),  # world +x is away from the robot
        ((-0.20, 0.0, 0.0), "much closer"),
        ((0.05, -0.2, 0.1), "higher, much more to the right and a little further away"),
    ],
)
def test_the_noiseless_worker_says_what_the_second_placement_did(grammar, delta, phrase):
    worker = CrowdWorker(grammar)
    said = worker.describe(FIRST, np.add(FIRST, delta))
    assert _raw(grammar, said) == _raw(grammar, phrase)


def test_a_difference_too_small_to_see_gets_no_phrase(grammar):
    worker = CrowdWorker(grammar)
    small = THRESHOLDS[0] * 0.9
    assert worker.describe(FIRST, np.add(FIRST, (small, -small, small))) is None
    assert worker.describe(FIRST, np.add(FIRST, (0.0, 0.0, THRESHOLDS[0] * 1.1))) is not None


def test_levels_follow_the_thresholds_on_every_axis_for_random_pairs(grammar):
    rng = np.random.default_rng(1)
    worker = CrowdWorker(grammar)
    none, bare, much = THRESHOLDS
    for _ in range(200):
        first, second = TASK_SPACE.sample(rng), TASK_SPACE.sample(rng)
        dx, dy, dz = second - first
        phrase = worker.describe(first, second)
        raw = _raw(grammar, phrase) if phrase else dict.fromkeys(grammar.axes, 0)
        for axis, seen in (("height", dz), ("side", -dy), ("reach", dx)):
            size = abs(seen)
            expected = 0 if size <= none else 1 if size <= bare else 2 if size <= much else 3
            assert raw[axis] == np.sign(seen) * expected


def test_every_level_triple_is_said_in_words_the_grammar_reads_back(grammar):
    for seed in range(4):
        worker = CrowdWorker(grammar, synonyms=1.0, rng=np.random.default_rng(seed))
        for levels in itertools.product(range(-3, 4), repeat=3):
            phrase = worker.words(levels)
            if not any(levels):
                assert phrase is None
                continue
            assert tuple(_raw(grammar, phrase).values()) == levels, phrase


def test_noisy_workers_write_parseable_varied_phrases_reproducibly(grammar):
    def phrases(seed):
        worker = CrowdWorker(
            grammar,
            perception=0.02,
            threshold_spread=0.3,
            omission=0.3,
            synonyms=1.0,
            rng=np.random.default_rng(seed),
        )
        pairs = np.random.default_rng(7)
        return [
            worker.describe(TASK_SPACE.sample(pairs), TASK_SPACE.sample(pairs)) for _ in range(150)
        ]

    said = phrases(0)
    assert said == phrases(0) and said != phrases(1)
    words = [p for p in said if p]
    assert len(set(words)) > 50
    assert any("closer to the robot" in p or "nearer" in p for p in words)


def test_omission_leaves_out_one_axis_of_those_said_only(grammar):
    rng = np.random.default_rng(3)
    levels = np.array([[2, -1, 3], [0, 2, 0], [1, 0, -2]] * 3000).reshape(3000, 3, 3)
    left = omit_one_of_many(levels, 0.4, rng)
    dropped = (levels != 0) & (left == 0)
    assert np.all(left[dropped.sum(axis=-1) == 0] == levels[dropped.sum(axis=-1) == 0])
    assert dropped.sum(axis=-1).max() == 1  # never more than one axis
    assert not dropped[:, 1].any()  # a lone axis is never left out
    assert abs(dropped[:, 0].any(axis=-1).mean() - 0.4) < 0.03
    # Each of three axes said is the one left out alike.
    shares = Counter(np.argmax(dropped[:, 0], axis=-1)[dropped[:, 0].any(axis=-1)])
    assert all(abs(shares[axis] / sum(shares.values()) - 1 / 3) < 0.05 for axis in range(3))


def test_a_noiseless_measuring_worker_says_the_rounded_truth_in_centimetres(grammar):
    worker = CrowdWorker(grammar, quantities=True, estimation=0.0)
    phrase = worker.describe(FIRST, np.add(FIRST, (0.05, -0.2, 0.1)))
    assert phrase == "10 cm higher, 20 cm to the right and 5 cm further away"
    reading = grammar.parse(phrase)
    assert reading.amounts == (Fraction(1, 10), Fraction(1, 5), Fraction(1, 20))
    assert worker.describe(FIRST, np.add(FIRST, (-0.037, 0.012, 0.0))) == "3.5 cm closer"
    assert worker.describe(FIRST, np.add(FIRST, (0.01, 0.01, -0.015))) is None
    # never more than the grammar's measure of the axis: 45 cm of height
    assert worker.describe(FIRST, np.add(FIRST, (0.0, 0.0, -0.6))) == "45 cm lower"
    with pytest.raises(ValueError, match="estimation"):
        CrowdWorker(grammar, quantities=True, estimation=-0.1)


@pytest.mark.parametrize("seed", range(3))
def test_a_measuring_worker_is_off_by_about_a_persons_estimation_error(grammar, seed):
    rng = np.random.default_rng(seed)
    worker = CrowdWorker(grammar, quantities=True, omission=0.2, synonyms=0.5, rng=rng)
    errors = []
    for _ in range(60):
        first, second = TASK_SPACE.sample(rng), TASK_SPACE.sample(rng)
        phrase = worker.describe(first, second)
        if phrase is None:
            continue
        dx, dy, dz = second - first
        seen = dict(zip(("height", "side", "reach"), (dz, -dy, dx)))
        said = dict(zip(grammar.axes, grammar.parse(phrase).amounts))
        for axis, amount in said.items():
            if amount is not None and abs(seen[axis]) < 0.3:
                assert np.sign(float(amount)) == np.sign(seen[axis]), phrase
                errors.append(abs(float(amount) - seen[axis]) / abs(seen[axis]))
    assert errors and 0.04 < float(np.median(errors)) < 0.25


def test_bad_noise_levels_are_refused(grammar):
    with pytest.raises(ValueError, match="omission"):
        CrowdWorker(grammar, omission=1.5)
    with pytest.raises(ValueError, match="perception"):
        CrowdWorker(grammar, perception=-0.1)
    with pytest.raises(ValueError, match="no axis"):
        CrowdWorker(load_grammar("fetch-slide"))
