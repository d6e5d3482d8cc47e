"""A two-trial Fetch Slide experiment with small budgets runs end to end, pictures included."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

from skills import experiment
from skills.fetch_slide.task import converged, error, make_task, plot_search_from_above


def test_the_task_states_the_papers_setting():
    task = make_task()
    assert task.name == "fetch-slide" and task.grammar == "fetch-slide"
    assert task.training_pairs == 50 and task.rollouts_per_update == 5
    assert task.default_regressor == "svr" and task.trials == 18
    assert task.paper["pi2cma"] == 16.3 and task.paper["asg"] == 3.6
    assert task.convergence_error == 0.05
    assert converged(np.array([1.4, 0.7]), np.array([1.4, 0.749]))
    assert not converged(np.array([1.4, 0.7]), np.array([1.4, 0.751]))
    assert error(np.array([1.4, 0.7]), np.array([1.43, 0.74])) == pytest.approx(0.05)


def test_a_two_trial_experiment_runs_end_to_end(tmp_path, monkeypatch):
    small = dataclasses.replace(make_task(), training_pairs=12, max_episodes=16, max_corrections=3)
    monkeypatch.setattr(experiment, "_task", lambda name: small)
    config = experiment.ExperimentConfig(task="fetch-slide", trials=2, seed=5, noise=(0.0,),
                                         methods=("asg", "pi2cma"), jobs=1)
    results = experiment.run_experiment(config, progress=None)
    assert results["task"] == "fetch-slide" and results["trials"] == 2
    assert set(results["methods"]) == {"asg", "pi2cma"}
    for stats in results["methods"].values():
        assert {"episodes_mean", "paper_episodes_mean", "converged_fraction"} <= set(stats)
    path = experiment.write_results(tmp_path, results)
    assert json.loads(path.read_text())["task"] == "fetch-slide"
    pictures = plot_search_from_above(results, tmp_path)
    assert [p.name for p in pictures] == ["search_from_above.png"]
    assert pictures[0].read_bytes()[:4] == b"\x89PNG"
