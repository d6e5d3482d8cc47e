"""Trials and skill builds on a Dask cluster give the numbers of one process.

A local cluster of two single-threaded workers (threads of this process, so a test's
monkeypatches reach them) stands in for a real one, reached through --scheduler ADDRESS like
any other; without --scheduler the command starts its own cluster of worker processes.
"""

from __future__ import annotations

import json
import sys

import numpy as np
import pytest
from distributed import LocalCluster

from adverbs.cli.main import main

COMMAND = [
    "experiment",
    "ball-throw",
    "--trials",
    "6",
    "--noise",
    "0",
    "0.2",
    "--seed",
    "3",
    "--no-plots",
]


@pytest.fixture(scope="module")
def scheduler():
    with LocalCluster(
        n_workers=2, threads_per_worker=1, processes=False, dashboard_address="127.0.0.1:0"
    ) as cluster:
        yield cluster.scheduler_address


def _results(folder) -> dict:
    results = json.loads((folder / "results.json").read_text())
    run = results.pop("run")
    return results, run


@pytest.fixture(scope="module")
def one_process(tmp_path_factory):
    folder = tmp_path_factory.mktemp("one")
    assert main([*COMMAND, "--jobs", "1", "--out", str(folder)]) == 0
    return _results(folder)[0]


def test_an_experiment_on_a_dask_scheduler_gives_the_numbers_of_one_process(
    tmp_path, capsys, scheduler, one_process
):
    assert (
        main([*COMMAND, "--backend", "dask", "--scheduler", scheduler, "--out", str(tmp_path)]) == 0
    )
    results, run = _results(tmp_path)
    assert run["backend"] == f"the Dask scheduler at {scheduler}"
    assert results["methods"] == one_process["methods"]
    assert results["per_trial"] == one_process["per_trial"]
    assert results == one_process
    assert f"with the Dask scheduler at {scheduler}" in capsys.readouterr().out


def test_without_a_scheduler_a_local_cluster_of_worker_processes_runs_the_trials(
    tmp_path, one_process
):
    assert main([*COMMAND, "--backend", "dask", "--jobs", "2", "--out", str(tmp_path)]) == 0
    results, run = _results(tmp_path)
    assert run["backend"] == "a local Dask cluster of 2 worker(s)"
    assert results == one_process


def test_a_build_on_a_dask_scheduler_gives_the_skill_of_one_process(
    tmp_path, monkeypatch, scheduler
):
    from adverbs.skills.fetch_slide import build, goal_search
    from adverbs.skills.runtime.parallel import Backend

    # Three demonstrations and one update per goal keep the build to seconds; the cluster's
    # workers are threads of this process, so they see the same demonstrations.
    monkeypatch.setattr(goal_search, "DEMONSTRATIONS", goal_search.DEMONSTRATIONS[12:15])
    config = build.BuildConfig(goals=4, seed=3, budget=7, rollouts=4)
    alone = build.build(config, tmp_path / "a.npz", tmp_path / "a.jsonl", progress=lambda m: None)
    said = []
    spread = build.build(
        config,
        tmp_path / "b.npz",
        tmp_path / "b.jsonl",
        progress=said.append,
        backend=Backend("dask", 2, scheduler),
    )
    assert f"with the Dask scheduler at {scheduler}" in said[0]
    np.testing.assert_array_equal(spread.thetas, alone.thetas)
    np.testing.assert_array_equal(spread.outcomes, alone.outcomes)


def test_without_dask_the_backend_says_how_to_install_it(tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "distributed", None)  # import distributed now fails
    for command in (
        ["experiment", "ball-throw", "--trials", "1"],
        ["build-skill", "fetch-slide", "--goals", "4"],
    ):
        status = main([*command, "--backend", "dask", "--out", str(tmp_path / "x")])
        assert status == 2
        assert (
            '--backend dask needs Dask, which is not installed: pip install "adverbs[dask]"'
            in capsys.readouterr().err
        )
    assert not list(tmp_path.iterdir())


def test_a_scheduler_without_the_dask_backend_is_refused(tmp_path, capsys):
    status = main(
        [
            "experiment",
            "ball-throw",
            "--trials",
            "1",
            "--scheduler",
            "tcp://127.0.0.1:8786",
            "--out",
            str(tmp_path),
        ]
    )
    assert status == 2
    assert "--scheduler needs --backend dask" in capsys.readouterr().err
