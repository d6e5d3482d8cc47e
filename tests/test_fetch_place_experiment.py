"""A Fetch Place experiment of a few trials: the adverb searches converge in a few phrases where
PI²-CMA needs tens of reward samples, the records hold what they claim, the same seed gives
the same numbers, and the command writes results.json and the figures."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

from adverbs.skills import experiment
from adverbs.skills.fetch_place.task import converged, error, make_task


def test_the_task_is_set_up_as_fetch_slides():
    task = make_task()
    assert task.name == "fetch-place" and task.grammar == "fetch-place"
    assert task.task_space.dim == 3 and task.task_space.names == ("x", "y", "z")
    assert task.rollouts_per_update == 5 and task.default_regressor == "gp"
    assert task.convergence_error == 0.05
    assert converged(np.array([1.3, 0.7, 0.5]), np.array([1.33, 0.73, 0.52]))
    assert not converged(np.array([1.3, 0.7, 0.5]), np.array([1.3, 0.7, 0.551]))
    assert error(np.array([1.3, 0.7, 0.5]), np.array([1.32, 0.7, 0.5])) == pytest.approx(0.02)


@pytest.fixture(scope="module")
def small():
    from adverbs.skills.tasks.registry import register_task

    task = dataclasses.replace(
        make_task(), name="fetch-place-small", training_pairs=24, max_episodes=120
    )
    register_task("fetch-place-small", lambda: task)
    return task


def test_a_three_trial_experiment_converges_and_keeps_its_promises(small):
    config = experiment.ExperimentConfig(
        task="fetch-place-small",
        trials=3,
        seed=2,
        noise=(0.0,),
        methods=("asg-halving", "asg-posterior", "oracle", "pi2cma"),
    )
    results = experiment.run_experiment(config, progress=None)
    stats = results["methods"]
    for name in ("asg-posterior", "oracle"):
        assert stats[name]["converged_fraction"] == 1.0
        assert stats[name]["paper_episodes_mean"] <= 4
    assert stats["pi2cma"]["converged_fraction"] == 1.0
    assert (
        stats["pi2cma"]["paper_episodes_mean"] > 3 * stats["asg-posterior"]["paper_episodes_mean"]
    )

    first = results["per_trial"][0]
    skill = small.make_skill()
    for run in first["adverb"][0].values():
        # converged exactly when the last execution left the block within 5 cm of the target
        assert run["converged"] == (run["final_error"] < 0.05)
        assert run["paper_episodes"] == run["episodes"] - 1 <= small.max_corrections
        # executing the last place asked for again puts the block where the record says
        outcome = skill.execute(np.asarray(run["taus"][-1]))
        assert error(outcome.result, np.asarray(first["target"])) == pytest.approx(
            run["final_error"], abs=1e-9
        )
        # one phrase about every execution but the last, which converged
        assert len(run["phrases"]) == len(run["results"]) - 1 == run["paper_episodes"]
    pi2cma = first["reward"]["pi2cma"]
    assert pi2cma["paper_episodes"] % small.rollouts_per_update == 0

    # the same seed gives the same numbers, whatever the number of trials and of jobs
    again = experiment.run_experiment(dataclasses.replace(config, trials=2, jobs=2), progress=None)
    for trial, same in zip(results["per_trial"], again["per_trial"]):
        assert json.dumps(same, sort_keys=True) == json.dumps(trial, sort_keys=True)


def test_the_command_prints_the_table_and_writes_the_results_and_figures(small, tmp_path, cli):
    out = tmp_path / "run"
    run = cli(
        "experiment",
        "fetch-place-small",
        "--trials",
        "1",
        "--noise",
        "0",
        "--methods",
        "asg",
        "oracle",
        "pi2cma",
        "--out",
        str(out),
    )
    assert run.returncode == 0, run.stderr
    assert "fetch-place-small: 1 trials, seed 0, regressor gp, noise 0" in run.stdout
    assert "PI²-CMA" in run.stdout and "oracle (knows the person)" in run.stdout
    results = json.loads((out / "results.json").read_text())
    assert results["task"] == "fetch-place-small" and len(results["per_trial"]) == 1
    for name in ("error_curves.png", "search_from_above.png"):
        assert (out / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", name


def test_the_command_runs_a_worker_who_says_centimetres_with_quantities(small, tmp_path, cli):
    from adverbs import load_grammar

    grammar = load_grammar("fetch-place")
    out = tmp_path / "run"
    args = ["fetch-place-small", "--trials", "1", "--noise", "0", "--methods", "asg"]
    run = cli("experiment", *args, "--quantities", "--no-plots", "--out", str(out))
    assert run.returncode == 0, run.stderr
    assert "ASG with quantities" in run.stdout
    results = json.loads((out / "results.json").read_text())
    runs = results["per_trial"][0]["adverb"][0]
    said = [p for p in runs["asg-quantities"]["phrases"] if p]
    assert said and all(" cm " in p for p in said)
    assert all(any(a is not None for a in grammar.parse(p).amounts) for p in said)
    assert runs["asg-quantities"]["converged"]
