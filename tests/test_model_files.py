"""Model files: a grounding saved as its JSON recipe, refitted on load, never unpickled.

Every hostile file is generated here, in ``tmp_path``; none is committed.
"""

from __future__ import annotations

import hashlib
import json
import pickle
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest
import sklearn

from adverbs import load_grammar
from adverbs.errors import ModelFileError
from adverbs.grounding.estimator import (
    REGRESSORS,
    AdverbGrounding,
    GroundingError,
    RefitWarning,
    load_grounding,
    regressor_params,
)
from adverbs.skills.ball_throw.task import make_task
from adverbs.skills.labels.labelled import fit_grounding, generate_pairs, training_arrays

GRAMMAR = load_grammar("ball-throw")


@pytest.fixture(scope="module")
def setting():
    task = make_task()
    pairs = generate_pairs(task, n=30, rng=np.random.default_rng(0))
    X, y = training_arrays(pairs, GRAMMAR)
    rng = np.random.default_rng(7)
    probe = np.hstack(
        [
            task.task_space.sample(rng, 200),
            rng.choice([-1.0, -2 / 3, -1 / 3, 0.0, 1 / 3, 2 / 3, 1.0], size=(200, 2)),
        ]
    )
    return task, pairs, X, y, probe


@pytest.fixture(scope="module")
def saved(setting, tmp_path_factory):
    """A fitted MLP grounding and the model file it was saved to, with its phrases."""
    task, pairs, _, _, _ = setting
    grounding = fit_grounding(pairs, GRAMMAR, task.task_space, "mlp", random_state=0)
    path = tmp_path_factory.mktemp("model") / "ball.model"
    grounding.save(path, phrases=[p.phrase for p in pairs])
    return grounding, path


# Round trips ----------------------------------------------------------------------------------


@pytest.mark.parametrize("name", sorted(REGRESSORS))
def test_a_loaded_model_predicts_bit_for_bit_what_the_saved_one_did(tmp_path, setting, name):
    task, pairs, X, _, probe = setting
    grounding = fit_grounding(pairs, GRAMMAR, task.task_space, name, random_state=3)
    path = grounding.save(tmp_path / f"{name}.model")
    with warnings.catch_warnings():
        warnings.simplefilter("error", RefitWarning)
        loaded = load_grounding(path, grammar=GRAMMAR)
    assert loaded is not grounding and loaded.get_params() == grounding.get_params()
    for rows in (X, probe):
        for clip in (True, False):
            np.testing.assert_array_equal(
                loaded.predict(rows, clip=clip), grounding.predict(rows, clip=clip)
            )
    np.testing.assert_array_equal(
        loaded.step([2.5, 3.0], [1 / 3, 0.0]), grounding.step([2.5, 3.0], [1 / 3, 0.0])
    )
    # The recipe is a fixed point: saving the loaded grounding writes the same bytes.
    assert loaded.save(tmp_path / "again.model").read_bytes() == path.read_bytes()


def test_one_dimensional_targets_and_no_task_space_round_trip(tmp_path, setting):
    _, _, X, y, probe = setting
    grounding = AdverbGrounding("svr", axes=("speed", "height")).fit(X[:, 1:], y[:, 1])
    loaded = load_grounding(grounding.save(tmp_path / "one.model"), axes=("speed", "height"))
    assert loaded.predict(probe[:, 1:]).shape == (200,)
    np.testing.assert_array_equal(loaded.predict(probe[:, 1:]), grounding.predict(probe[:, 1:]))
    document = json.loads((tmp_path / "one.model").read_text())
    assert document["task_space"] is None and document["training"]["delta_1d"] is True


def test_the_file_is_the_documented_recipe(setting, saved):
    task, pairs, X, y, _ = setting
    grounding, path = saved
    document = json.loads(path.read_text())  # plain JSON: any reader can open it
    assert set(document) == {
        "format",
        "version",
        "grammar",
        "axes",
        "task_space",
        "regressor",
        "training",
        "versions",
    }
    assert (document["format"], document["version"]) == ("adverbs-grounding", 2)
    assert (document["grammar"], document["axes"]) == ("ball-throw", ["speed", "height"])
    assert document["task_space"] == {"low": [1.0, -15.0], "high": [4.0, 15.0]}
    assert document["regressor"] == {
        "name": "mlp",
        "random_state": 0,
        "params": regressor_params("mlp", 0),
    }
    assert document["regressor"]["params"]["alpha"] == 1.0
    recorded = document["training"]["pairs"]
    assert [p["phrase"] for p in recorded] == [p.phrase for p in pairs]
    assert [p["tau"] + p["vector"] for p in recorded] == X.tolist()
    assert [p["delta"] for p in recorded] == y.tolist()
    digest = hashlib.sha256(X.astype("<f8").tobytes() + y.astype("<f8").tobytes()).hexdigest()
    assert document["training"]["sha256"] == digest
    np.testing.assert_array_equal(
        document["training"]["fitted_steps"], grounding.predict(X, clip=False)
    )
    assert document["versions"]["scikit-learn"] == sklearn.__version__
    assert document["versions"]["numpy"] == np.__version__


def test_fit_then_repl_apply_gives_the_steps_it_gave_before(tmp_path, cli):
    """``label --simulated`` → ``fit`` → ``repl --model … :apply``, as in
    docs/guide/person-in-the-loop.md; the steps are the ones the same commands printed when
    models were pickles."""
    labels, model = tmp_path / "simulated.jsonl", tmp_path / "simulated.model"
    assert (
        cli(
            "label",
            "ball-throw",
            "--simulated",
            "--pairs",
            "30",
            "--seed",
            "0",
            "--no-pictures",
            "--out",
            str(labels),
        ).returncode
        == 0
    )
    fit = cli("fit", "ball-throw", "--labels", str(labels), "--out", str(model))
    assert fit.returncode == 0, fit.stderr
    assert fit.stdout.splitlines()[1] == (
        "5-fold held-out mean |δτ error|: t_goal 0.282 (no step: 1.12), y_goal 2.41 (no step: 11.6)"
    )
    lines = (
        ":apply a little higher at 2.5, 3\n:apply much faster and lower at 3, -10\n"
        ":apply slightly slower and much higher at 1.5, -14\n"
    )
    run = cli("repl", "-g", "ball-throw", "--model", str(model), input=lines)
    assert run.returncode == 0, run.stderr
    assert run.stdout.splitlines() == [
        "1·higher at τ = [2.5, 3]: δτ = [+0.01186, +5.766], τ' = [2.512, 8.766]",
        "3·faster + 2·lower at τ = [3, -10]: δτ = [-1.647, -5], τ' = [1.353, -15]",
        "1·slower + 3·higher at τ = [1.5, -14]: δτ = [+0.8146, +21.59], τ' = [2.315, 7.592]",
    ]
    document = json.loads(model.read_text())
    held = document["held_out"]
    assert held["folds"] == 5
    assert [f"{v:.3g}" for v in held["mean_abs_error"]] == ["0.282", "2.41"]
    assert [f"{v:.3g}" for v in held["no_step_mean_abs_error"]] == ["1.12", "11.6"]
    phrases = [
        json.loads(line)["phrase"]
        for line in labels.read_text().splitlines()
        if line.startswith("{")
    ]
    assert [p["phrase"] for p in document["training"]["pairs"]] == phrases

    knn = tmp_path / "knn.model"
    assert (
        cli(
            "fit", "ball-throw", "--labels", str(labels), "--regressor", "knn", "--out", str(knn)
        ).returncode
        == 0
    )
    run = cli("repl", "-g", "ball-throw", "--model", str(knn), input=lines)
    assert run.stdout.splitlines()[0] == (
        "1·higher at τ = [2.5, 3]: δτ = [+0.2815, +8.54], τ' = [2.781, 11.54]"
    )


# What a model was fitted for -----------------------------------------------------------------


def _foreign_model(tmp_path, setting) -> Path:
    """A model file of the fetch-slide grammar (its numbers are ball-throw's; only the
    grammar and axes it records matter here)."""
    _, _, X, y, _ = setting
    grounding = AdverbGrounding("linear", axes=("vertical", "horizontal"), grammar="fetch-slide")
    return grounding.fit(X, y).save(tmp_path / "fetch.model")


def test_a_model_of_another_grammar_or_other_axes_is_refused_at_load_naming_both(
    tmp_path, setting, saved, cli
):
    _, path = saved
    with pytest.raises(
        ModelFileError,
        match=r"fitted for the grammar 'ball-throw' with axes "
        r"\('speed', 'height'\), not for the grammar "
        r"'fetch-slide' with axes \('vertical', 'horizontal'\)",
    ):
        load_grounding(path, grammar=load_grammar("fetch-slide"))
    with pytest.raises(ModelFileError, match=r"not for axes \('height', 'side'\)"):
        load_grounding(path, axes=("height", "side"))
    renamed = json.loads(path.read_text())
    renamed["grammar"] = "my-throw"  # same axes, another grammar
    other = tmp_path / "renamed.model"
    other.write_text(json.dumps(renamed))
    with pytest.raises(
        ModelFileError, match="grammar 'my-throw' .* not for the grammar 'ball-throw'"
    ):
        load_grounding(other, grammar=GRAMMAR)

    foreign = _foreign_model(tmp_path, setting)
    expected = (
        "fitted for the grammar 'fetch-slide' with axes ('vertical', 'horizontal'), not "
        "for the grammar 'ball-throw' with axes ('speed', 'height')"
    )
    for args in (
        ("repl", "-g", "ball-throw", "--model", str(foreign)),
        (
            "teach",
            "ball-throw",
            "--model",
            str(foreign),
            "--no-pictures",
            "--out",
            str(tmp_path / "teach"),
        ),
        (
            "experiment",
            "ball-throw",
            "--model",
            str(foreign),
            "--trials",
            "1",
            "--methods",
            "asg",
            "--noise",
            "0",
            "--no-plots",
            "--out",
            str(tmp_path / "e"),
        ),
    ):
        run = cli(*args, input=":apply higher at 2 0\n")
        assert run.returncode == 2, (args[0], run.stderr)
        assert str(foreign) in run.stderr and expected in run.stderr, run.stderr
        assert run.stdout == "" and "Traceback" not in run.stderr
    assert not (tmp_path / "e" / "results.json").exists()


def test_a_file_whose_regressor_this_version_builds_otherwise_is_refused(tmp_path, saved):
    _, path = saved
    document = json.loads(path.read_text())
    document["regressor"]["params"]["alpha"] = 0.5
    changed = tmp_path / "alpha.model"
    changed.write_text(json.dumps(document))
    with pytest.raises(
        ModelFileError,
        match=r"regressor\.params\.alpha: the file's mlp regressor "
        r"has alpha=0\.5, this version builds it with alpha=1\.0",
    ):
        load_grounding(changed)


def test_a_refit_that_differs_from_the_saved_model_is_reported(tmp_path, saved):
    """What a machine with another numerical library would see: the saved steps and the refit
    ones differ, and the warning says by how much and which versions wrote the file."""
    _, path = saved
    document = json.loads(path.read_text())
    document["training"]["fitted_steps"][4][1] += 1e-9
    document["versions"]["numpy"] = "1.26.4"
    drifted = tmp_path / "drifted.model"
    drifted.write_text(json.dumps(document))
    with pytest.warns(
        RefitWarning,
        match=r"differ from the saved ones by up to 1e-09 "
        r"\(saved with .*numpy 1\.26\.4",
    ):
        load_grounding(drifted, grammar=GRAMMAR)


# Saving ----------------------------------------------------------------------------------------


def test_saving_is_atomic_and_refuses_what_it_cannot_record(tmp_path, setting, saved, monkeypatch):
    import adverbs.grounding.regressors
    import adverbs.io.atomic

    grounding, path = saved
    target = tmp_path / "keep.model"
    target.write_bytes(path.read_bytes())
    before = target.read_bytes()

    def interrupted(fd):
        raise KeyboardInterrupt

    with monkeypatch.context() as patch:
        patch.setattr(adverbs.io.atomic.os, "fsync", interrupted)
        with pytest.raises(KeyboardInterrupt):
            grounding.save(target, phrases=["higher"] * 30)
    assert target.read_bytes() == before and sorted(p.name for p in tmp_path.iterdir()) == [
        "keep.model"
    ]

    with pytest.raises(
        GroundingError,
        match=r"cannot save this grounding: held_out\.folds: "
        r"must be between 2 and 30, got 1",
    ):
        grounding.save(
            target,
            held_out={
                "folds": 1,
                "mean_abs_error": [0.1, 1.0],
                "no_step_mean_abs_error": [1.0, 10.0],
            },
        )
    assert target.read_bytes() == before and len(list(tmp_path.iterdir())) == 1
    _, _, X, y, _ = setting
    with pytest.raises(GroundingError, match="not fitted yet"):
        AdverbGrounding("linear", axes=("speed", "height")).save(target)
    with pytest.raises(GroundingError, match="only a grounding with a named regressor"):
        AdverbGrounding(grounding._regressor(), axes=("speed", "height")).fit(X, y).save(target)
    with pytest.raises(GroundingError, match="set random_state .* before saving a mlp grounding"):
        AdverbGrounding("mlp", axes=("speed", "height")).fit(X, y).save(target)
    with pytest.raises(GroundingError, match="set axes"):
        AdverbGrounding("linear").fit(X, y).save(target)
    with pytest.raises(GroundingError, match="29 phrases for 30 training tuples"):
        grounding.save(target, phrases=["higher"] * 29)
    monkeypatch.setitem(adverbs.grounding.regressors.MAX_REFIT_TUPLES, "mlp", 20)
    with pytest.raises(
        GroundingError,
        match="a model file of the mlp regressor holds at most 20 tuples .*; this grounding has 30",
    ):
        grounding.save(target)
    assert target.read_bytes() == before


# Pickles ---------------------------------------------------------------------------------------


class _RunsCode:
    """Unpickling this runs Python code: it writes ``marker``."""

    def __init__(self, marker: Path):
        self.marker = str(marker)

    def __reduce__(self):
        return exec, (f"import pathlib; pathlib.Path({self.marker!r}).write_text('code ran')",)


def _evil_pickles(tmp_path, grounding) -> tuple[Path, list[Path]]:
    """Pickles that run code when unpickled, each also carrying a working model in the old
    pickle format, so that an unpickling loader would go on as if nothing happened."""
    marker = tmp_path / "marker"
    payload = {
        "format": "adverbs-grounding",
        "version": 1,
        "grammar": "ball-throw",
        "axes": ("speed", "height"),
        "estimator": grounding,
        "x": _RunsCode(marker),
    }
    files = []
    for protocol in (0, 1, 2, 4, pickle.HIGHEST_PROTOCOL):
        path = tmp_path / f"evil-{protocol}.model"
        path.write_bytes(pickle.dumps(payload, protocol=protocol))
        files.append(path)
    return marker, files


def test_the_evil_pickles_do_run_code_when_unpickled(tmp_path, saved):
    """The payload is live: a loader that unpickled it would write the marker."""
    grounding, _ = saved
    marker, files = _evil_pickles(tmp_path, grounding)
    for path in files:
        code = f"import pickle, pathlib; pickle.loads(pathlib.Path({str(path)!r}).read_bytes())"
        subprocess.run([sys.executable, "-c", code], check=True, cwd=Path(__file__).parent)
        assert marker.read_text() == "code ran"
        marker.unlink()


def test_a_pickle_is_refused_unread_by_load_repl_teach_and_experiment(tmp_path, saved, cli):
    grounding, _ = saved
    marker, files = _evil_pickles(tmp_path, grounding)
    for path in files + [_cut_pickle(tmp_path)]:
        with pytest.raises(ModelFileError, match="this looks like a pickle"):
            load_grounding(path, grammar=GRAMMAR)
        for args in (
            ("repl", "-g", "ball-throw", "--model", str(path)),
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
            run = cli(*args, input=":apply higher at 2 0\n")
            assert run.returncode == 2, (args[0], run.stderr)
            assert f"{path}: this looks like a pickle (protocol " in run.stderr
            assert (
                "model files are JSON recipes since adverbs 0.2.0, and a pickle is never "
                "loaded because unpickling can run code; refit it with 'adverbs fit"
            ) in run.stderr
            assert "Traceback" not in run.stderr
    assert not marker.exists()


def _cut_pickle(tmp_path) -> Path:
    path = tmp_path / "cut.model"
    path.write_bytes(b"\x80\x04not a pickle at all")
    return path


def test_the_pickle_message_names_the_protocol(tmp_path, saved):
    grounding, _ = saved
    _, files = _evil_pickles(tmp_path, grounding)
    for path, protocol in zip(files, ("0 or 1", "0 or 1", "2", "4", str(pickle.HIGHEST_PROTOCOL))):
        with pytest.raises(ModelFileError, match=rf"pickle \(protocol {protocol}\)"):
            load_grounding(path)
