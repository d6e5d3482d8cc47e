"""A two-trial Fetch Slide experiment with small budgets: its records hold what they claim,
the budgets hold, the same seed gives the same numbers, pictures included."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

from adverbs.skills import experiment
from adverbs.skills.fetch_slide.task import converged, error, make_task, plot_search_from_above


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


def test_a_two_trial_experiment_keeps_its_promises(tmp_path):
    from adverbs.skills.tasks.registry import register_task

    small = dataclasses.replace(
        make_task(), name="fetch-slide-small", training_pairs=12, max_episodes=16, max_corrections=3
    )
    register_task("fetch-slide-small", lambda: small)
    config = experiment.ExperimentConfig(
        task="fetch-slide-small",
        trials=2,
        seed=5,
        noise=(0.0,),
        methods=("asg", "asg-projected", "pi2cma"),
        jobs=1,
    )
    results = experiment.run_experiment(config, progress=None)
    assert results["task"] == "fetch-slide-small" and results["trials"] == 2
    assert set(results["methods"]) == {"asg", "asg-projected", "pi2cma"}
    assert results["budget"] == {"max_episodes": 16, "max_corrections": 3}

    adverb_runs = [run for trial in results["per_trial"] for run in trial["adverb"][0].values()]
    assert any(run["converged"] for run in adverb_runs)
    for run in adverb_runs:
        # converged exactly when the last execution left the puck within 5 cm of the target
        assert run["converged"] == (run["final_error"] < 0.05)
        # one execution per phrase, plus the first; never more phrases than the budget
        assert run["paper_episodes"] == run["episodes"] - 1 <= small.max_corrections
    for trial in results["per_trial"]:
        run = trial["reward"]["pi2cma"]
        executions = run["trace"][-1][0]
        assert executions <= small.max_episodes
        assert run["paper_episodes"] % small.rollouts_per_update == 0
        assert run["paper_episodes"] <= executions and run["episodes"] <= executions

    # the first trial keeps its path: executing its last task parameter again lands the puck
    # where the record says, within 5 cm of the target when the search converged
    first = results["per_trial"][0]
    skill = small.make_skill()
    for name in ("asg", "asg-projected"):
        run = first["adverb"][0][name]
        outcome = skill.execute(np.asarray(run["taus"][-1]))
        assert error(outcome.result, np.asarray(first["target"])) == pytest.approx(
            run["final_error"], abs=1e-6
        )
        assert converged(outcome.result, np.asarray(first["target"])) == run["converged"]

    # the same seed gives the same numbers (and a trial's do not depend on how many run)
    again = experiment.run_experiment(dataclasses.replace(config, trials=1), progress=None)
    assert json.dumps(again["per_trial"][0], sort_keys=True) == json.dumps(first, sort_keys=True)

    path = experiment.write_results(tmp_path, results)
    assert json.loads(path.read_text())["per_trial"] == json.loads(json.dumps(results["per_trial"]))
    pictures = plot_search_from_above(results, tmp_path)
    assert [p.name for p in pictures] == ["search_from_above.png"]
    assert pictures[0].read_bytes()[:4] == b"\x89PNG"
