"""The experiment over a Task: end to end, reproducible for any --jobs, clear errors."""

from __future__ import annotations

import json

import numpy as np
import pytest

from adverbs.cli.main import main
from adverbs.skills.experiment import ExperimentConfig, format_table, run_experiment

CONTRACT = (
    "episodes_mean",
    "episodes_median",
    "episodes_std",
    "paper_episodes_mean",
    "converged_fraction",
)


def test_runs_end_to_end_and_writes_the_contract(tmp_path, capsys):
    out = tmp_path / "run"
    status = main(
        ["experiment", "ball-throw", "--trials", "4", "--noise", "0", "0.2", "--out", str(out)]
    )
    assert status == 0
    printed = capsys.readouterr()
    assert "PI²-CMA" in printed.out and "34.1" in printed.out and "is worth" in printed.out
    assert "trials 4/4" in printed.err
    results = json.loads((out / "results.json").read_text())
    assert results["task"] == "ball-throw" and results["seed"] == 0 and results["trials"] == 4
    for method in ("asg", "pi2cma", "cmaes"):
        for key in CONTRACT:
            assert np.isfinite(results["methods"][method][key])
    assert (
        results["methods"]["asg"]["paper_episodes_mean"]
        < results["methods"]["pi2cma"]["paper_episodes_mean"]
    )
    assert set(results["by_noise"]) == {"0", "0.2"}
    for name in ("error_curves.png", "search.png", "episodes_vs_noise.png"):
        assert (out / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert not [p for p in out.iterdir() if p.name.endswith(".tmp")]


def test_same_seed_same_numbers_for_any_jobs():
    def run(jobs):
        config = ExperimentConfig(
            task="ball-throw",
            trials=4,
            seed=3,
            noise=(0.0, 0.3),
            jobs=jobs,
            methods=("asg", "asg-projected", "pi2cma", "cmaes"),
        )
        results = run_experiment(config, progress=None)
        results.pop("run")
        return results

    one, two = run(1), run(2)
    assert json.dumps(one, sort_keys=True) == json.dumps(two, sort_keys=True)
    other = run_experiment(
        ExperimentConfig(task="ball-throw", trials=4, seed=4, noise=(0.0,), methods=("pi2cma",)),
        progress=None,
    )
    assert other["per_trial"][0]["target"] != one["per_trial"][0]["target"]
    assert "ASG" in format_table(one)


@pytest.mark.parametrize(
    "arguments, message",
    [
        (
            ["--regressor", "forest"],
            "unknown regressor 'forest'; known regressors: gp, knn, linear, mlp, svr",
        ),
        (["--methods", "sgd"], "unknown method"),
        (["--noise", "-1"], "argument --noise: must be a finite number of at least 0, got -1"),
        (["--jobs", "0"], "argument --jobs: must be at least 1, got 0"),
    ],
)
def test_bad_arguments_get_clear_errors(tmp_path, capsys, arguments, message):
    status = main(["experiment", "ball-throw", "--trials", "1", "--out", str(tmp_path), *arguments])
    assert status == 2
    assert message in capsys.readouterr().err
    assert not (tmp_path / "results.json").exists()


def test_bad_noise_levels_get_clear_errors_through_the_api():
    for noise in ((-1.0,), (0.0, float("nan"))):
        with pytest.raises(ValueError, match="noise levels must be non-negative numbers"):
            run_experiment(
                ExperimentConfig(task="ball-throw", trials=1, noise=noise, methods=("pi2cma",)),
                progress=None,
            )


def test_unknown_task(tmp_path, capsys):
    assert main(["experiment", "juggling", "--out", str(tmp_path)]) == 2
    assert (
        "unknown task 'juggling'; known tasks: ball-throw, fetch-place, fetch-slide"
        in capsys.readouterr().err
    )


def test_a_label_file_serves_every_trial_and_a_bad_one_is_named(tmp_path, capsys):
    from adverbs import load_grammar
    from adverbs.skills.ball_throw.task import make_task
    from adverbs.skills.labels.labelled import generate_pairs, save_labels

    grammar = load_grammar("ball-throw")
    labels = save_labels(
        tmp_path / "labels.jsonl",
        generate_pairs(make_task(), rng=np.random.default_rng(0)),
        grammar,
    )
    status = main(
        [
            "experiment",
            "ball-throw",
            "--trials",
            "2",
            "--noise",
            "0",
            "--methods",
            "asg",
            "--labels",
            str(labels),
            "--out",
            str(tmp_path / "run"),
            "--no-plots",
        ]
    )
    assert status == 0
    capsys.readouterr()
    lines = labels.read_text().splitlines()
    lines[3] = lines[3].replace('"speed", "height"', '"height", "side"')
    labels.write_text("\n".join(lines) + "\n")
    status = main(
        [
            "experiment",
            "ball-throw",
            "--trials",
            "2",
            "--labels",
            str(labels),
            "--out",
            str(tmp_path / "bad"),
        ]
    )
    assert status == 2
    assert f"{labels}:4: labelled for axes" in capsys.readouterr().err


def _adverb_numbers(results, level):
    """Every adverb run's counts at ``level``, trial by trial (traces left out: only the first
    level listed keeps them)."""
    index = results["noise"].index(level)
    kept = ("episodes", "paper_episodes", "converged", "paper_converged", "final_error")
    return [
        {name: {k: run[k] for k in kept} for name, run in trial["adverb"][index].items()}
        for trial in results["per_trial"]
    ]


def test_a_noise_level_gives_the_same_numbers_whatever_other_levels_are_listed():
    def run(noise):
        config = ExperimentConfig(
            task="ball-throw", trials=3, seed=0, noise=noise, methods=("asg", "asg-halving")
        )
        return run_experiment(config, progress=None)

    alone, first, last = run((0.2,)), run((0.2, 0.0)), run((0.0, 0.3, 0.2))
    assert _adverb_numbers(alone, 0.2) == _adverb_numbers(first, 0.2) == _adverb_numbers(last, 0.2)
    assert alone["by_noise"]["0.2"] == first["by_noise"]["0.2"] == last["by_noise"]["0.2"]
    assert _adverb_numbers(first, 0.0) == _adverb_numbers(last, 0.0)
    # the noisy person really is another person: the streams differ between levels
    assert _adverb_numbers(last, 0.3) != _adverb_numbers(last, 0.2)


def test_a_label_file_is_left_alone_when_no_adverb_method_runs(tmp_path, capsys):
    bad = tmp_path / "labels.jsonl"
    bad.write_text("this is not JSON\n")
    status = main(
        [
            "experiment",
            "ball-throw",
            "--trials",
            "2",
            "--noise",
            "0",
            "--methods",
            "pi2cma",
            "--labels",
            str(bad),
            "--out",
            str(tmp_path / "run"),
            "--no-plots",
        ]
    )
    assert status == 0
    results = json.loads((tmp_path / "run" / "results.json").read_text())
    assert set(results["methods"]) == {"pi2cma"}
    capsys.readouterr()
    status = main(
        [
            "experiment",
            "ball-throw",
            "--trials",
            "2",
            "--noise",
            "0",
            "--methods",
            "asg",
            "--labels",
            str(bad),
            "--out",
            str(tmp_path / "asg"),
            "--no-plots",
        ]
    )
    assert status == 2
    assert f"{bad}:1" in capsys.readouterr().err
