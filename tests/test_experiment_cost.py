"""What makes the experiment cheap without changing its numbers: trials on every core by
default, one grounding and one level model shared by the rows that use them, where the CPU
went, and Bayesian optimisation's acquisition settings."""

from __future__ import annotations

import json
import os

import numpy as np
import pytest

from adverbs.cli.main import build_parser, main
from adverbs.skills.commands.backend import backend_from
from adverbs.skills.core.search import run_search
from adverbs.skills.experiment import METHODS, ExperimentConfig, run_experiment
from adverbs.skills.experiment.config import ADVERB_METHODS, STREAMS
from adverbs.skills.experiment.run import cpu_by_part
from adverbs.skills.experiment.trial import _child, _noise_key, fixed_level_model, run_trial
from adverbs.skills.runtime import parallel
from adverbs.skills.searchers.bayesopt import BayesOpt
from adverbs.skills.tasks.registry import get_task


def test_the_cores_this_process_may_use(monkeypatch):
    monkeypatch.setattr(os, "sched_getaffinity", lambda pid: {0, 3, 5}, raising=False)
    assert parallel.available_cores() == 3
    monkeypatch.delattr(os, "sched_getaffinity", raising=False)
    monkeypatch.setattr(os, "cpu_count", lambda: None)
    assert parallel.available_cores() == 1
    monkeypatch.setattr(os, "cpu_count", lambda: 6)
    assert parallel.available_cores() == 6


def test_experiment_jobs_default_to_the_cores_and_build_skill_s_to_one(monkeypatch):
    monkeypatch.setattr("adverbs.skills.commands.backend.available_cores", lambda: 5)
    parser = build_parser()

    def jobs(*argv):
        return backend_from(parser.parse_args(list(argv))).jobs

    assert jobs("experiment", "ball-throw") == 5
    assert jobs("experiment", "ball-throw", "--jobs", "1") == 1
    assert jobs("build-skill", "fetch-slide") == 1


def test_the_output_says_how_many_jobs_ran_and_where_the_cpu_went(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr("adverbs.skills.commands.backend.available_cores", lambda: 3)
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
            "bo",
            "--no-plots",
            "--out",
            str(tmp_path),
        ]
    )
    assert status == 0
    printed = capsys.readouterr()
    # three cores, but two trials: no third worker starts only to wait
    assert "with 2 job(s)" in printed.err
    assert "with 2 job(s); the trials took" in printed.out
    assert "Bayesian optimisation" in printed.out.splitlines()[-1]
    run = json.loads((tmp_path / "results.json").read_text())["run"]
    assert run["jobs"] == 2
    parts = run["cpu_time_s_by_part"]
    assert {"trial", "asg", "bo", "grounding", "set-up"} == set(parts)
    assert all(seconds >= 0 for seconds in parts.values())
    # the parts split the whole
    assert sum(v for k, v in parts.items() if k != "trial") == pytest.approx(parts["trial"])


def test_cpu_by_part_sums_the_trials_largest_first():
    total = cpu_by_part([{"trial": 2.0, "bo": 1.5}, {"trial": 3.0, "bo": 0.5, "oracle": 2.5}])
    assert total == {"trial": 5.0, "oracle": 2.5, "bo": 2.0}
    assert list(total) == ["trial", "oracle", "bo"]


def test_every_row_gives_the_same_numbers_for_any_jobs():
    def run(jobs):
        config = ExperimentConfig(
            task="ball-throw", trials=3, seed=5, noise=(0.0, 0.3), methods=METHODS, jobs=jobs
        )
        results = run_experiment(config, progress=None)
        assert results.pop("run")["jobs"] == jobs
        return json.dumps(results, sort_keys=True)

    assert run(1) == run(2)


def test_rows_of_a_trial_share_its_grounding_and_each_gives_what_it_gives_alone():
    adverb = tuple(ADVERB_METHODS)
    together = run_trial("ball-throw", 2, 7, (0.0, 0.2), "mlp", adverb)
    for name in adverb:
        alone = run_trial("ball-throw", 2, 7, (0.0, 0.2), "mlp", (name,))
        for level in range(2):
            assert alone["adverb"][level][name] == together["adverb"][level][name]
    # One grounding per noise level, fitted once whatever the number of rows using it.
    assert together["cpu_s"]["grounding"] > 0


def test_the_paper_s_update_steps_along_the_grounding_its_noise_level_draws():
    """The shared grounding is the one the trial's streams give: fitting it by hand on the
    same pairs and searching with it gives the row's steps."""
    from adverbs import load_grammar
    from adverbs.skills.labels.labelled import fit_grounding, generate_pairs
    from adverbs.skills.searchers.adverb import AdverbSearch

    task = get_task("ball-throw")
    skill, grammar, level, seed, index = task.make_skill(), load_grammar(task.grammar), 0.1, 4, 1
    trial = _child(np.random.SeedSequence(seed), index)
    draw = np.random.default_rng(_child(trial, 0))
    start, target = task.task_space.sample(draw), task.task_space.sample(draw)
    label_rng = np.random.default_rng(_child(trial, 2, _noise_key(level), 0))
    pairs = generate_pairs(task, n=task.training_pairs, noise=level, rng=label_rng, skill=skill)
    grounding = fit_grounding(
        pairs, grammar, task.task_space, "mlp", random_state=int(label_rng.integers(2**31 - 1))
    )
    person = task.make_labeller(
        level, np.random.default_rng(_child(trial, 2, _noise_key(level), 1 + STREAMS["asg"]))
    )
    by_hand = run_search(
        AdverbSearch(grounding, grammar, start, update="asg"),
        skill,
        target,
        task.error,
        task.converged,
        labeller=person,
        max_corrections=task.max_corrections,
    )
    row = run_trial("ball-throw", index, seed, (level,), "mlp", ("asg", "asg-projected"))
    assert row["adverb"][0]["asg"]["taus"] == by_hand.taus
    assert row["adverb"][0]["asg"]["paper_episodes"] == by_hand.paper_episodes


def test_a_fixed_grounding_s_level_model_fitted_once_gives_the_per_trial_fits_numbers():
    from adverbs import load_grammar
    from adverbs.skills.labels.labelled import fit_grounding, generate_pairs

    task = get_task("ball-throw")
    grammar = load_grammar(task.grammar)
    pairs = generate_pairs(task, n=20, noise=0.0, rng=np.random.default_rng(3))
    grounding = fit_grounding(pairs, grammar, task.task_space, "mlp", random_state=3)
    model = fixed_level_model(grounding, task, ("asg", "asg-posterior"))
    assert model is not None
    assert fixed_level_model(grounding, task, ("asg",)) is None
    assert fixed_level_model(None, task, ("asg-posterior",)) is None
    methods = ("asg-posterior",)
    refitted = run_trial("ball-throw", 0, 2, (0.0, 0.3), "mlp", methods, grounding)
    shared = run_trial("ball-throw", 0, 2, (0.0, 0.3), "mlp", methods, grounding, level_model=model)
    assert shared["adverb"] == refitted["adverb"]
    assert "level model" in refitted["cpu_s"] and "level model" not in shared["cpu_s"]


def _suggestions(searcher, cost, n: int) -> list[list[float]]:
    asked = []
    for _ in range(n):
        theta = searcher.ask()
        asked.append(theta[0].tolist())
        searcher.tell(theta, [cost(theta[0])])
    return asked


def test_bayes_opt_with_the_package_s_acquisition_settings_suggests_what_the_package_does():
    from bayes_opt import BayesianOptimization, acquisition

    lower, upper = np.array([0.0, -1.0]), np.array([2.0, 1.0])

    def cost(theta):
        return float(np.sum((theta - [1.3, 0.2]) ** 2))

    ours = BayesOpt([0.5, 0.5], (lower, upper), seed=11, random_points=10_000, starts=10)
    package = BayesianOptimization(
        f=None,
        pbounds={"x000": (0.0, 1.0), "x001": (0.0, 1.0)},
        acquisition_function=acquisition.ExpectedImprovement(xi=0.01),
        random_state=11,
        verbose=0,
        allow_duplicate_points=True,
    )
    expected = [[0.5, 0.5]]
    package.register(params={"x000": 0.25, "x001": 0.75}, target=-cost(np.array([0.5, 0.5])))
    for _ in range(4):
        unit = package.suggest()
        theta = lower + np.array([unit["x000"], unit["x001"]]) * (upper - lower)
        expected.append(theta.tolist())
        package.register(params=unit, target=-cost(theta))
    assert np.array(_suggestions(ours, cost, 5)) == pytest.approx(np.array(expected), abs=1e-12)


def test_bayes_opt_refuses_acquisition_settings_that_cannot_run():
    for random_points, starts in ((0, 0), (10, 11), (10, -1)):
        with pytest.raises(ValueError, match="random_points"):
            BayesOpt([0.0, 0.0], ([-1, -1], [1, 1]), random_points=random_points, starts=starts)
