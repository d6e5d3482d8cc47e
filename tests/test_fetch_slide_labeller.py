"""The simulated crowd worker: parseable phrases with the right signs, seeded noise."""

from __future__ import annotations

import numpy as np
import pytest

from adverbs import load_grammar
from adverbs.skills.fetch_slide.labeller import THRESHOLDS, CrowdWorker, levels_between
from adverbs.skills.fetch_slide.skill import TASK_SPACE


@pytest.fixture(scope="module")
def grammar():
    return load_grammar("fetch-slide")


def _raw(grammar, phrase):
    reading = grammar.parse(phrase)
    return dict(zip(grammar.axes, (int(v) for v in reading.raw)))


@pytest.mark.parametrize(
    "second, vertical, horizontal",
    [
        ((1.60, 0.75), +3, 0),  # 30 cm away from the robot: much higher
        ((1.25, 0.75), -1, 0),  # 5 cm toward the robot: a little lower
        ((1.30, 0.63), 0, +2),  # 12 cm to the robot's right (world -y): to the right
        ((1.30, 0.80), 0, -1),  # 5 cm to the robot's left (world +y): a little to the left
        ((1.45, 1.00), +2, -3),
    ],
)
def test_noiseless_worker_names_each_direction_as_the_picture_shows_it(
    grammar, second, vertical, horizontal
):
    worker = CrowdWorker(grammar)
    phrase = worker.describe((1.30, 0.75), second)
    assert _raw(grammar, phrase) == {"vertical": vertical, "horizontal": horizontal}


def test_a_difference_too_small_to_see_gets_no_phrase(grammar):
    worker = CrowdWorker(grammar)
    assert worker.describe((1.3, 0.75), (1.3 + THRESHOLDS[0] / 2, 0.75 - THRESHOLDS[0] / 2)) is None


def test_signs_agree_with_the_displacement_for_random_pairs(grammar):
    rng = np.random.default_rng(1)
    worker = CrowdWorker(grammar)
    for _ in range(200):
        first, second = TASK_SPACE.sample(rng), TASK_SPACE.sample(rng)
        phrase = worker.describe(first, second)
        dx, dy = second - first
        if phrase is None:
            assert max(abs(dx), abs(dy)) <= THRESHOLDS[0]
            continue
        raw = _raw(grammar, phrase)
        assert raw == dict(zip(("vertical", "horizontal"), levels_between(first, second)))
        if abs(dx) > THRESHOLDS[0]:
            assert np.sign(raw["vertical"]) == np.sign(dx)
        if abs(dy) > THRESHOLDS[0]:
            assert np.sign(raw["horizontal"]) == -np.sign(dy)


def test_noisy_workers_write_parseable_varied_phrases_reproducibly(grammar):
    def phrases(seed):
        rng = np.random.default_rng(seed)
        worker = CrowdWorker(
            grammar, perception=0.02, threshold_spread=0.3, omission=0.3, synonyms=1.0, rng=rng
        )
        pairs = np.random.default_rng(7)
        return [
            worker.describe(TASK_SPACE.sample(pairs), TASK_SPACE.sample(pairs)) for _ in range(150)
        ]

    said = phrases(0)
    assert said == phrases(0)
    assert said != phrases(1)
    words = [p for p in said if p]
    for phrase in words:
        grammar.parse(phrase)
    assert len(set(words)) > 20
    assert any("slightly" in p or "a bit" in p or "a tad" in p for p in words)


def test_bad_noise_levels_are_refused(grammar):
    with pytest.raises(ValueError, match="omission"):
        CrowdWorker(grammar, omission=1.5)
    with pytest.raises(ValueError, match="perception"):
        CrowdWorker(grammar, perception=-0.1)
