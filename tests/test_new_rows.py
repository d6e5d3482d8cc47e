"""The experiment's rows beyond the paper's: the posterior search, the oracle (the floor) and
Bayesian optimisation; fewer labelled pairs; a task from outside the project."""

from __future__ import annotations

import importlib.util
import json
import sys
from pathlib import Path

import numpy as np
import pytest

from adverbs.cli.main import main
from adverbs.skills import tasks
from adverbs.skills.ball_throw.task import make_task
from adverbs.skills.core.search import run_search
from adverbs.skills.experiment import ExperimentConfig, run_experiment
from adverbs.skills.searchers.bayesopt import BayesOpt

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def test_bayesian_optimisation_finds_ball_throw_targets_and_is_deterministic():
    task = make_task()
    skill = task.make_skill()
    space = task.task_space

    def search(seed):
        rng = np.random.default_rng(seed)
        start, target = space.sample(rng), space.sample(rng)
        searcher = BayesOpt(start, (space.lower, space.upper), seed=rng)
        return run_search(searcher, skill, target, task.error, task.converged, max_episodes=200)

    results = [search(seed) for seed in (120, 121, 122)]
    assert all(r.paper_converged for r in results)
    assert all(space.contains(tau) for r in results for tau in r.taus)
    assert search(120).taus == results[0].taus
    with pytest.raises(ValueError, match="outside the bounds"):
        BayesOpt([9.0, 0.0], (space.lower, space.upper))


def test_the_new_rows_are_reproducible_and_read_against_the_floor(tmp_path):
    def run(jobs):
        config = ExperimentConfig(
            task="ball-throw",
            trials=3,
            seed=123,
            noise=(0.0, 0.2),
            methods=("asg", "asg-posterior", "oracle", "bo"),
            jobs=jobs,
            pairs=(30, 10),
        )
        results = run_experiment(config, progress=None)
        results.pop("run")
        return results

    one = run(1)
    assert json.dumps(one, sort_keys=True) == json.dumps(run(2), sort_keys=True)
    assert set(one["floor"]) == {"0", "0.2"}
    floor = one["floor"]["0"]["paper_episodes_mean"]
    assert one["ratio_to_floor"]["0"]["asg-posterior"] == pytest.approx(
        one["methods"]["asg-posterior"]["paper_episodes_mean"] / floor
    )
    assert set(one["by_pairs"]) == {"30", "10"} and "oracle" not in one["by_pairs"]["10"]
    assert "bo/asg-posterior" in one["adverb_worth"]
    assert not any(key.endswith("/oracle") for key in one["adverb_worth"])


def test_pairs_on_the_command_line_draw_the_labels_needed_figure(tmp_path, capsys):
    out = tmp_path / "run"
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
            "asg-posterior",
            "oracle",
            "--pairs",
            "10",
            "20",
            "--out",
            str(out),
        ]
    )
    assert status == 0
    printed = capsys.readouterr().out
    assert (
        "10 labelled pairs" in printed and "÷ oracle" in printed and "by labelled pairs" in printed
    )
    assert (out / "labels_needed.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert (
        main(
            [
                "experiment",
                "ball-throw",
                "--trials",
                "1",
                "--pairs",
                "1",
                "--out",
                str(tmp_path / "bad"),
            ]
        )
        == 2
    )
    assert "at least 2 labelled pairs" in capsys.readouterr().err


def test_a_task_from_outside_the_project_is_taught_by_the_posterior_search():
    folder = EXAMPLES / "spotlight"
    spec = importlib.util.spec_from_file_location("spotlight_task", folder / "spotlight_task.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules["spotlight_task"] = module
    spec.loader.exec_module(module)
    tasks.register_task("spotlight", module.make_task)
    results = run_experiment(
        ExperimentConfig(
            task="spotlight", trials=10, seed=124, noise=(0.0,), methods=("asg-posterior",)
        ),
        progress=None,
    )
    assert results["methods"]["asg-posterior"]["converged_fraction"] >= 0.9
