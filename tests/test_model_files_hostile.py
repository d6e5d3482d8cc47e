"""Crafted and damaged model files: each gets one clear error naming the file and the key (or
line and column), from the Python API and from the command line, never a traceback.

Every file is generated here from a real model file, in ``tmp_path``; none is committed.
"""

from __future__ import annotations

import json
import re

import numpy as np
import pytest

from adverbs import load_grammar
from adverbs.errors import ModelFileError
from adverbs.grounding.estimator import load_grounding
from adverbs.skills.ball_throw.task import make_task
from adverbs.skills.labels.labelled import fit_grounding, generate_pairs

GRAMMAR = load_grammar("ball-throw")


@pytest.fixture(scope="module")
def model_text(tmp_path_factory):
    task = make_task()
    pairs = generate_pairs(task, n=30, rng=np.random.default_rng(0))
    grounding = fit_grounding(pairs, GRAMMAR, task.task_space, "mlp", random_state=0)
    path = tmp_path_factory.mktemp("model") / "ball.model"
    grounding.save(
        path,
        phrases=[p.phrase for p in pairs],
        held_out={"folds": 5, "mean_abs_error": [0.3, 2.4], "no_step_mean_abs_error": [1.1, 11.6]},
    )
    return path.read_text()


def _edit(change):
    """A case built by changing the parsed document of a real model file."""

    def build(text: str) -> str:
        document = json.loads(text)
        change(document)
        return json.dumps(document)

    return build


def _set(keys, value):
    def change(document):
        *parents, last = keys
        for key in parents:
            document = document[key]
        document[last] = value

    return _edit(change)


def _drop(keys):
    def change(document):
        *parents, last = keys
        for key in parents:
            document = document[key]
        del document[last]

    return _edit(change)


def _first_tau(replacement: str):
    """The first number of the first pair's tau, written as ``replacement`` in the text."""

    def build(text: str) -> str:
        start = text.index('"tau": [') + len('"tau": [')
        end = text.index(",", start)
        return text[:start] + replacement + text[end:]

    return build


def _more_pairs(document):
    pairs = document["training"]["pairs"]
    document["training"]["pairs"] = (pairs * 40)[:1001]


def _gp_of_501_pairs(document):
    """A valid recipe in every other way: its hash and fitted steps match its 501 pairs."""
    from adverbs.grounding.model_file import training_arrays, training_sha256
    from adverbs.grounding.regressors import regressor_params

    training = document["training"]
    training["pairs"] = (training["pairs"] * 17)[:501]
    training["fitted_steps"] = (training["fitted_steps"] * 17)[:501]
    training["sha256"] = training_sha256(*training_arrays(document))
    document["regressor"] = {"name": "gp", "random_state": 0, "params": regressor_params("gp", 0)}


CASES = {
    # What kind of file it is.
    "empty": (lambda t: "", "not a model file"),
    "plain text": (lambda t: "hello\n", "not a model file"),
    "a JSON list": (lambda t: "[1, 2]", "not a model file"),
    "a zip archive": (lambda t: "PK\x03\x04\x14\x00", "not a model file"),
    "cut short": (lambda t: t[: len(t) // 2], r":\d+:\d+: not valid JSON"),
    "another format": (
        _set(["format"], "skops"),
        "format: must be 'adverbs-grounding', got 'skops'",
    ),
    "version 1": (_set(["version"], 1), "version: this version of adverbs reads version 2, got 1"),
    "version as text": (_set(["version"], "2"), "version: .* got '2'"),
    "an unknown key": (_set(["comment"], "hi"), "comment: unknown key; expected format, version"),
    "a key twice": (
        lambda t: t.replace(
            '"grammar": "ball-throw"', '"grammar": "ball-throw", "grammar": "fetch-slide"'
        ),
        "the key 'grammar' appears twice in one object",
    ),
    # Missing keys.
    "no axes": (_drop(["axes"]), "axes: missing"),
    "no training": (_drop(["training"]), "training: missing"),
    "no regressor name": (_drop(["regressor", "name"]), r"regressor\.name: missing"),
    "a pair without delta": (
        _drop(["training", "pairs", 2, "delta"]),
        r"training\.pairs\[2\]\.delta: missing",
    ),
    "no fitted steps": (_drop(["training", "fitted_steps"]), r"training\.fitted_steps: missing"),
    # Axes of the wrong type.
    "axes as text": (_set(["axes"], "speed, height"), "axes: must be a list, got text"),
    "axes of numbers": (_set(["axes"], [1, 2]), r"axes\[0\]: must be text, got an integer"),
    "axes as an object": (_set(["axes"], {"speed": 0}), "axes: must be a list, got an object"),
    "no axis": (_set(["axes"], []), "axes: must name at least one axis"),
    "an axis twice": (_set(["axes"], ["speed", "speed"]), "axes: names an axis twice"),
    "axes null": (_set(["axes"], None), "axes: must be a list, got null"),
    # Wrong types anywhere else.
    "grammar a number": (_set(["grammar"], 7), "grammar: must be text or null, got an integer"),
    "training a list": (_set(["training"], []), "training: must be an object, got a list"),
    "tau as text": (
        _set(["training", "pairs", 0, "tau"], "2.5, 3"),
        r"training\.pairs\[0\]\.tau: must be a list, got text",
    ),
    "tau of booleans": (
        _set(["training", "pairs", 0, "tau"], [True, False]),
        r"training\.pairs\[0\]\.tau\[0\]: must be a number, got true",
    ),
    "a short tau": (
        _set(["training", "pairs", 3, "tau"], [2.5]),
        r"training\.pairs\[3\]\.tau: must have 2 entries, got 1",
    ),
    "a long vector": (
        _set(["training", "pairs", 3, "vector"], [1, 0, 0]),
        r"training\.pairs\[3\]\.vector: must have 2 entries, got 3",
    ),
    "a phrase as a number": (
        _set(["training", "pairs", 1, "phrase"], 5),
        r"training\.pairs\[1\]\.phrase: must be text or null, got an integer",
    ),
    "a phrase of 10000 characters": (
        _set(["training", "pairs", 1, "phrase"], "higher " * 1500),
        r"training\.pairs\[1\]\.phrase: text of 10500 characters",
    ),
    "random_state as text": (
        _set(["regressor", "random_state"], "0"),
        r"regressor\.random_state: must be an integer, got text",
    ),
    "an unseeded MLP": (
        _set(["regressor", "random_state"], None),
        r"regressor\.random_state: null, but the mlp regressor is fitted again "
        r"to the same model only from a seed",
    ),
    "a negative random_state": (
        _set(["regressor", "random_state"], -1),
        r"regressor\.random_state: must be between 0 and 4294967295, got -1",
    ),
    "an unknown regressor": (
        _set(["regressor", "name"], "forest"),
        r"regressor\.name: unknown regressor 'forest'; known regressors: gp",
    ),
    "a parameter holding an object": (
        _set(["regressor", "params", "alpha"], {"a": 1}),
        r"regressor\.params\.alpha: must be null, true, false, a "
        r"number, text or a list of those, got an object",
    ),
    "delta_1d as text": (
        _set(["training", "delta_1d"], "no"),
        r"training\.delta_1d: must be true or false, got text",
    ),
    "a hash that is not hex": (
        _set(["training", "sha256"], "xyz"),
        r"training\.sha256: must be 64 lower-case hexadecimal digits",
    ),
    "fitted steps one short": (
        _edit(lambda d: d["training"]["fitted_steps"].pop()),
        r"training\.fitted_steps: must have 30 entries, got 29",
    ),
    "a single pair": (
        _edit(lambda d: d["training"].update(pairs=d["training"]["pairs"][:1])),
        r"training\.pairs: a grounding needs at least 2 pairs, got 1",
    ),
    "an inverted task space": (
        _set(["task_space"], {"low": [4.0, 15.0], "high": [1.0, -15.0]}),
        "task_space: a low bound above its high bound",
    ),
    "a task space of text": (
        _set(["task_space", "low"], "1, -15"),
        r"task_space\.low: must be a list, got text",
    ),
    "held-out folds of 1": (
        _set(["held_out", "folds"], 1),
        r"held_out\.folds: must be between 2 and 30, got 1",
    ),
    "versions as a list": (_set(["versions"], ["1.9"]), "versions: must be an object, got a list"),
    # Edited pairs: the recorded hash no longer matches.
    "an edited pair": (
        _edit(lambda d: d["training"]["pairs"][0]["delta"].__setitem__(0, 0.5)),
        r"training\.sha256: does not match the training pairs: the file was edited",
    ),
    # Numbers JSON should not hold, or that no model holds.
    "NaN": (
        _first_tau("NaN"),
        r"training\.pairs\[0\]\.tau\[0\]: must be a number, got NaN, "
        r"which is not a finite number",
    ),
    "Infinity": (_first_tau("Infinity"), r"tau\[0\]: must be a number, got Infinity"),
    "-Infinity": (_first_tau("-Infinity"), r"tau\[0\]: must be a number, got -Infinity"),
    "1e999": (
        _first_tau("1e999"),
        r"tau\[0\]: must be a finite number of magnitude at most "
        r"1e\+15, got inf",
    ),
    "1e300": (_first_tau("1e300"), r"tau\[0\]: must be a finite number .* got 1e\+300"),
    "an integer of 5001 digits": (
        _first_tau("9" * 5001),
        r"training\.pairs\[0\]\.tau\[0\]: must be a number, got an "
        r"integer of 5001 digits \(more than 20\)",
    ),
    "a random_state of 5001 digits": (
        lambda t: re.sub(r'"random_state": 0,', '"random_state": ' + "1" * 5001 + ",", t, count=1),
        r"regressor\.random_state: must be an integer, got an "
        r"integer of 5001 digits",
    ),
    "a number of 100000 digits": (
        _first_tau("1." + "0" * 100000),
        r"tau\[0\]: must be a number, got a number written with 100002 "
        r"characters",
    ),
    # Huge arrays and deep nesting.
    "1001 pairs": (_edit(_more_pairs), r"training\.pairs: a list of 1001 entries, more than 1000"),
    "501 pairs for a Gaussian process": (
        _edit(_gp_of_501_pairs),
        r"training\.pairs: the gp "
        r"regressor is fitted again from at most 500 pairs, and "
        r"this file holds 501",
    ),
    "a vector of 100000 entries": (
        _set(["training", "pairs", 0, "vector"], [0.0] * 100000),
        r"training\.pairs\[0\]\.vector: a list of 100000 entries, "
        r"more than 16",
    ),
    "nested 100000 deep": (
        lambda t: t.replace(
            '"axes": ["speed", "height"]', '"axes": ' + "[" * 100000 + "]" * 100000, 1
        ),
        r":5:\d+: JSON nested more than 16 deep",
    ),
    "nested 100000 deep, unclosed": (
        lambda t: '{"a": ' + "[" * 100000,
        r":1:\d+: JSON nested more than 16 deep",
    ),
    "17 MiB": (lambda t: t[:-2] + " " * (17 * 2**20) + "}\n", "larger than 16 MiB"),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_a_crafted_model_file_gets_one_clear_error(tmp_path, model_text, cli, case):
    build, expected = CASES[case]
    path = tmp_path / "crafted.model"
    path.write_text(build(model_text), encoding="utf-8")
    with pytest.raises(ModelFileError) as caught:
        load_grounding(path, grammar=GRAMMAR)
    message = str(caught.value)
    assert message.startswith(str(path)) and re.search(expected, message), message
    code, out, err = cli("repl", "-g", "ball-throw", "--model", str(path))
    assert code == 2 and out == ""
    assert err.startswith(f"adverbs repl: error: {path}") and re.search(expected, err), err
    assert "Traceback" not in err and len(err.splitlines()) == 1


def test_the_cases_start_from_a_model_file_that_loads(tmp_path, model_text):
    path = tmp_path / "real.model"
    path.write_text(model_text)
    assert load_grounding(path, grammar=GRAMMAR).n_tuples_ == 30
    # Brackets, braces and escaped quotes inside a phrase are text, not nesting.
    document = json.loads(model_text)
    document["training"]["pairs"][0]["phrase"] = '[[[[{{{{ "quoted" \\ ' * 30
    path.write_text(json.dumps(document))
    assert load_grounding(path, grammar=GRAMMAR).n_tuples_ == 30


def test_unreadable_and_non_utf8_files_name_the_file(tmp_path, model_text):
    with pytest.raises(
        ModelFileError,
        match=r"missing\.model: cannot read the model file "
        r"\(No such file or directory\)",
    ):
        load_grounding(tmp_path / "missing.model")
    with pytest.raises(ModelFileError, match="cannot read the model file"):
        load_grounding(tmp_path)
    latin = tmp_path / "latin.model"
    latin.write_bytes(b'{"format": "adverbs-grounding",\n "grammar": "\xe9t\xe9"}')
    with pytest.raises(ModelFileError, match=r"latin\.model:2:14: not UTF-8 text"):
        load_grounding(latin)


def test_a_label_file_given_as_a_model_is_named_for_what_it_is(tmp_path):
    labels = tmp_path / "P01.jsonl"
    labels.write_text('{"phrase": "higher", "tau": [2, 0], "tau_prime": [2, 5]}\n' * 2)
    with pytest.raises(
        ModelFileError,
        match=r"P01\.jsonl: this is a label file \(JSON Lines\), "
        r"not a model file; fit a model on it with 'adverbs fit",
    ):
        load_grounding(labels)
    labels.write_text('{"phrase": "higher", "tau": [2, 0], "tau_prime": [2, 5]}\n')
    with pytest.raises(ModelFileError, match=r"P01\.jsonl: this is a label file"):
        load_grounding(labels)


def test_hostile_files_end_in_clear_errors_in_teach_and_experiment_too(tmp_path, model_text, cli):
    for case in ("nested 100000 deep", "an integer of 5001 digits", "axes as text"):
        path = tmp_path / "crafted.model"
        build, expected = CASES[case]
        path.write_text(build(model_text))
        for args in (
            (
                "teach",
                "ball-throw",
                "--model",
                str(path),
                "--no-pictures",
                "--out",
                str(tmp_path / "teach"),
            ),
            (
                "experiment",
                "ball-throw",
                "--model",
                str(path),
                "--trials",
                "1",
                "--methods",
                "asg",
                "--noise",
                "0",
                "--no-plots",
                "--out",
                str(tmp_path / "run"),
            ),
        ):
            code, _, err = cli(*args)
            assert code == 2 and re.search(expected, err), (case, args[0], err)
            assert str(path) in err and "Traceback" not in err
