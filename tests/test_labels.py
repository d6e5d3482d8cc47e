"""Labelled pairs: generation, JSON Lines files, and clear errors for bad files."""

from __future__ import annotations

import json

import numpy as np
import pytest

from adverbs import load_grammar
from adverbs.skills.ball_throw.labeller import algorithm1
from adverbs.skills.ball_throw.task import make_task
from adverbs.skills.labels.labelled import (
    LabelFileError,
    LabelledPair,
    generate_pairs,
    load_labels,
    save_labels,
)


@pytest.fixture(scope="module")
def task():
    return make_task()


@pytest.fixture(scope="module")
def grammar():
    return load_grammar("ball-throw")


def test_generates_the_task_default_number_of_labelled_pairs(task, grammar):
    pairs = generate_pairs(task, rng=np.random.default_rng(0))
    assert len(pairs) == task.training_pairs == 30
    for pair in pairs:
        assert task.task_space.contains(pair.tau) and task.task_space.contains(pair.tau_prime)
        np.testing.assert_allclose(pair.delta, np.subtract(pair.tau_prime, pair.tau))
        raw = tuple(int(v) for v in grammar.parse(pair.phrase).raw)
        assert raw == algorithm1(pair.tau, pair.tau_prime)
    again = generate_pairs(task, rng=np.random.default_rng(0))
    assert again == pairs


def test_generating_pairs_needs_a_seeded_generator(task):
    with pytest.raises(TypeError, match="rng"):
        generate_pairs(task, n=2)
    with pytest.raises(TypeError, match="numpy.random.Generator"):
        generate_pairs(task, n=2, rng=None)


def test_save_and_load_round_trip(tmp_path, task, grammar):
    pairs = generate_pairs(task, n=5, rng=np.random.default_rng(1))
    path = save_labels(tmp_path / "labels.jsonl", pairs, grammar)
    lines = path.read_text().splitlines()
    assert len(lines) == 5
    record = json.loads(lines[0])
    assert set(record) == {"phrase", "tau", "tau_prime", "delta", "grammar", "axes"}
    assert record["axes"] == ["speed", "height"] and isinstance(record["phrase"], str)
    assert load_labels(path, grammar, task.task_space) == pairs


def test_hand_written_labels_drop_in(tmp_path, grammar):
    path = tmp_path / "people.jsonl"
    path.write_text(
        "# labels from a person\n"
        '{"phrase": "A bit slower and way higher!", "tau": [2, -3], "tau_prime": [2.4, 12], '
        '"axes": ["speed", "height"]}\n\n'
    )
    (pair,) = load_labels(path, grammar)
    assert pair == LabelledPair("A bit slower and way higher!", (2.0, -3.0), (2.4, 12.0))


GOOD = {
    "phrase": "faster",
    "tau": [2.0, 0.0],
    "tau_prime": [1.0, 0.0],
    "delta": [-1.0, 0.0],
    "grammar": "ball-throw",
    "axes": ["speed", "height"],
}


@pytest.mark.parametrize(
    "bad_line, message",
    [
        ('{"phrase": "faster", "tau": [2.0, 0.0]', "not a JSON object"),
        ("[1, 2, 3]", "must be a JSON object"),
        (
            json.dumps({**GOOD, "axes": ["height", "side"], "grammar": "fetch-slide"}),
            "axes \\['height', 'side'\\] \\(grammar 'fetch-slide'\\)",
        ),
        (json.dumps({k: v for k, v in GOOD.items() if k != "tau_prime"}), "missing field"),
        (json.dumps({**GOOD, "tau": [2.0, "zero"]}), "'tau' must be a list of numbers"),
        (json.dumps({**GOOD, "delta": [1.0, 0.0]}), "'delta' .* is not tau_prime - tau"),
        (json.dumps({**GOOD, "tau": [9.0, 0.0], "delta": [-8.0, 0.0]}), "outside the task space"),
        (json.dumps({**GOOD, "phrase": "to the left"}), "phrase 'to the left'"),
        (json.dumps({**GOOD, "phrase": "fastr"}), "phrase 'fastr'.*column 1"),
    ],
)
def test_a_bad_line_names_the_file_and_line(tmp_path, task, grammar, bad_line, message):
    path = tmp_path / "labels.jsonl"
    path.write_text(json.dumps(GOOD) + "\n" + bad_line + "\n")
    with pytest.raises(LabelFileError, match=message) as caught:
        load_labels(path, grammar, task.task_space)
    assert caught.value.line == 2
    assert str(caught.value).startswith(f"{path}:2")


def test_missing_and_empty_files(tmp_path, grammar):
    with pytest.raises(LabelFileError, match="cannot read"):
        load_labels(tmp_path / "none.jsonl", grammar)
    empty = tmp_path / "empty.jsonl"
    empty.write_text("\n")
    with pytest.raises(LabelFileError, match="no labelled pair"):
        load_labels(empty, grammar)
