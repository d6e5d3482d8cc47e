"""An experiment keeps its finished trials and resumes: Ctrl-C, a killed process and a lost
worker each leave a journal from which the same command ends with the results of an
uninterrupted run; another run's folder is refused, naming what differs, or taken afresh with
--force; the folder ends holding one run's files."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from adverbs.cli.main import main

# 16 Ball-Throw trials of every method at one noise level: about 4 s of CPU.
COMMAND = ["experiment", "ball-throw", "--trials", "16", "--noise", "0", "--no-plots"]


def _results(folder: Path) -> dict:
    results = json.loads((folder / "results.json").read_text())
    results.pop("run")  # timings: the only part that differs from run to run
    return results


def _trials_in(journal: Path) -> int:
    if not journal.exists():
        return 0
    return sum(1 for line in journal.read_text().splitlines() if line.startswith('{"trial"'))


@pytest.fixture(scope="module")
def uninterrupted(tmp_path_factory) -> dict:
    folder = tmp_path_factory.mktemp("whole")
    assert main([*COMMAND, "--out", str(folder)]) == 0
    return _results(folder)


def _stopped(folder: Path, how: signal.Signals, jobs: int, after: int = 3, backend: str = "local"):
    """Run the experiment in a child process and send it ``how`` once ``after`` trials are
    in its journal; return the child's exit status and stderr."""
    child = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "adverbs",
            *COMMAND,
            "--jobs",
            str(jobs),
            "--backend",
            backend,
            "--out",
            str(folder),
        ],
        cwd=folder.parent,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    journal = folder / "trials.jsonl"
    deadline = time.monotonic() + 120
    while _trials_in(journal) < after and child.poll() is None and time.monotonic() < deadline:
        time.sleep(0.02)
    child.send_signal(how)
    _, err = child.communicate(timeout=120)
    return child.returncode, err


@pytest.mark.parametrize("jobs, backend", [(1, "local"), (2, "local"), (2, "dask")])
def test_ctrl_c_keeps_the_finished_trials_and_the_rerun_ends_as_an_uninterrupted_run(
    tmp_path, capsys, uninterrupted, jobs, backend
):
    status, err = _stopped(tmp_path, signal.SIGINT, jobs, backend=backend)
    kept = _trials_in(tmp_path / "trials.jsonl")
    assert status == 130, err
    assert 3 <= kept < 16, err
    assert f"interrupted: {kept} of 16 trials are kept in {tmp_path / 'trials.jsonl'}" in err
    assert not (tmp_path / "results.json").exists()
    assert "Traceback" not in err and "Warning" not in err

    assert main([*COMMAND, "--out", str(tmp_path)]) == 0
    assert f"{kept} done before" in capsys.readouterr().err
    assert _results(tmp_path) == uninterrupted
    assert _trials_in(tmp_path / "trials.jsonl") == 16


def test_a_killed_run_resumes_to_the_same_results(tmp_path, uninterrupted):
    status, _ = _stopped(tmp_path, signal.SIGKILL, jobs=1, after=5)
    assert status == -signal.SIGKILL
    kept = _trials_in(tmp_path / "trials.jsonl")
    # A kill may cut the last line short; the rerun drops it (with a warning) and runs it again.
    with open(tmp_path / "trials.jsonl", "a") as journal:
        journal.write('{"trial": {"index": 9, "sta')
    # Run from elsewhere than the checkout, whose adverbs/ folder would shadow the package.
    rerun = subprocess.run(
        [sys.executable, "-m", "adverbs", *COMMAND, "--out", str(tmp_path)],
        capture_output=True,
        text=True,
        timeout=300,
        cwd=tmp_path.parent,
    )
    assert rerun.returncode == 0, rerun.stderr
    assert "dropped a partially written last line" in rerun.stderr
    assert f"{kept} done before" in rerun.stderr
    assert _results(tmp_path) == uninterrupted


LOST_WORKER = textwrap.dedent('''
    """A task registered in __main__ whose skill kills its worker process once (while a marker
    file exists), after some executions."""
    import dataclasses, json, os, sys

    from adverbs.errors import AdverbError
    from adverbs.skills.ball_throw.skill import BallThrowSkill
    from adverbs.skills.ball_throw.task import make_task
    from adverbs.skills.experiment import ExperimentConfig, run_experiment
    from adverbs.skills.tasks.registry import register_task

    PARENT = os.getpid()
    MARKER = sys.argv[2]


    class FragileThrow:
        def __init__(self):
            self.inner = BallThrowSkill()
            self.task_space = self.inner.task_space
            self.executions = 0

        def execute(self, tau):
            self.executions += 1
            if self.executions > 400 and os.getpid() != PARENT:
                try:
                    os.remove(MARKER)
                except FileNotFoundError:
                    pass
                else:
                    os._exit(1)
            return self.inner.execute(tau)


    def fragile_throw():
        return dataclasses.replace(make_task(), name="fragile-throw", make_skill=FragileThrow)


    if __name__ == "__main__":
        register_task("fragile-throw", fragile_throw)
        config = ExperimentConfig(task="fragile-throw", trials=12, noise=(0.0,), jobs=2,
                                  methods=("asg-projected", "pi2cma"))
        try:
            results = run_experiment(config, progress=None, out=sys.argv[1])
        except AdverbError as error:
            print(error, file=sys.stderr)
            sys.exit(3)
        resumed = results.pop("run")["resumed_trials"]
        print(json.dumps({"resumed": resumed, "results": results}))
''')


def test_a_lost_worker_keeps_the_finished_trials_of_a_task_registered_in_main(tmp_path):
    script = tmp_path / "fragile.py"
    script.write_text(LOST_WORKER)
    marker = tmp_path / "marker"
    marker.touch()

    def run(folder):
        return subprocess.run(
            [sys.executable, str(script), str(folder), str(marker)],
            capture_output=True,
            text=True,
            timeout=300,
            cwd=tmp_path,
        )

    lost = run(tmp_path / "run")
    assert lost.returncode == 3, lost.stderr
    assert not marker.exists()  # a worker did die
    assert "a worker process was lost" in lost.stderr
    kept = _trials_in(tmp_path / "run" / "trials.jsonl")
    assert f"{kept} of 12 trials are kept" in lost.stderr and 0 < kept < 12

    again = run(tmp_path / "run")
    assert again.returncode == 0, again.stderr
    resumed = json.loads(again.stdout)
    assert resumed["resumed"] == kept
    whole = run(tmp_path / "whole")  # the marker is gone: nothing dies
    assert whole.returncode == 0, whole.stderr
    assert resumed["results"] == json.loads(whole.stdout)["results"]


def test_another_run_into_the_folder_is_refused_naming_what_differs(tmp_path, capsys):
    small = [
        "experiment",
        "ball-throw",
        "--trials",
        "2",
        "--noise",
        "0",
        "--methods",
        "pi2cma",
        "--out",
        str(tmp_path),
    ]
    assert main(small) == 0
    first = _results(tmp_path)
    capsys.readouterr()
    assert main([*small, "--seed", "4", "--trials", "3"]) == 2
    err = capsys.readouterr().err
    assert "holds the trials of another run: seed 0 there, 4 now; trials 2 there, 3 now" in err
    assert "pass --force to start afresh" in err
    assert _results(tmp_path) == first  # nothing touched

    labels = tmp_path / "labels.jsonl"
    assert main(["label", "ball-throw", "--simulated", "--pairs", "30", "--out", str(labels)]) == 0
    capsys.readouterr()
    assert (
        main([*small[:-2], "--methods", "asg", "--labels", str(labels), "--out", str(tmp_path)])
        == 2
    )
    err = capsys.readouterr().err
    assert 'methods ["pi2cma"] there, ["asg"] now; labels none there' in err

    assert main([*small, "--seed", "4", "--force"]) == 0
    assert "--force: removed the earlier run's" in capsys.readouterr().err
    assert _results(tmp_path)["seed"] == 4


def test_the_folder_holds_one_run_and_only_its_own_files_are_removed(tmp_path, capsys):
    run = [
        "experiment",
        "ball-throw",
        "--trials",
        "2",
        "--noise",
        "0",
        "0.2",
        "--out",
        str(tmp_path),
    ]
    assert main(run) == 0
    plots = {"error_curves.png", "search.png", "episodes_vs_noise.png"}
    assert plots <= {p.name for p in tmp_path.iterdir()}
    mine = tmp_path / "notes.png"
    mine.write_text("the user's own file")
    outside = tmp_path.parent / f"{tmp_path.name}-outside.png"
    outside.write_text("not in the folder")
    with open(tmp_path / "trials.jsonl", "a") as journal:  # a crafted record
        journal.write(json.dumps({"outputs": [f"../{outside.name}", str(outside)]}) + "\n")
    capsys.readouterr()

    assert main([*run, "--no-plots"]) == 0  # the same run again: nothing to compute
    out = capsys.readouterr().out
    assert "removed what an earlier run drew and this one did not" in out
    assert {p.name for p in tmp_path.iterdir()} == {"results.json", "trials.jsonl", "notes.png"}
    assert mine.exists() and outside.exists()
    modes = {p.name: p.stat().st_mode & 0o777 for p in tmp_path.iterdir()}
    assert modes["trials.jsonl"] == modes["results.json"]


def test_a_results_file_without_a_journal_is_refused(tmp_path, capsys):
    # results.json as a run before the journals wrote it
    (tmp_path / "results.json").write_text(
        json.dumps({"task": "ball-throw", "trials": 2, "methods": {}, "per_trial": []}, indent=1)
    )
    command = [
        "experiment",
        "ball-throw",
        "--trials",
        "1",
        "--methods",
        "pi2cma",
        "--noise",
        "0",
        "--out",
        str(tmp_path),
    ]
    assert main(command) == 2
    assert "holds results.json but no trials.jsonl" in capsys.readouterr().err
    assert main([*command, "--force"]) == 0
    assert json.loads((tmp_path / "results.json").read_text())["trials"] == 1
    (tmp_path / "other").mkdir()
    (tmp_path / "other" / "results.json").write_text('{"my": "notes"}\n')
    assert main([*command[:-1], str(tmp_path / "other"), "--force"]) == 2
    assert "results.json: this is JSON Lines of another kind" in capsys.readouterr().err


def test_two_runs_never_write_into_one_folder_at_once(tmp_path, capsys):
    from adverbs.skills.experiment.folder import ExperimentFolder
    from adverbs.skills.storage.journal import read_journal

    command = [
        "experiment",
        "ball-throw",
        "--trials",
        "1",
        "--methods",
        "pi2cma",
        "--noise",
        "0",
        "--out",
        str(tmp_path),
    ]
    assert main(command) == 0
    settings = read_journal(tmp_path / "trials.jsonl", non_finite=True)[0].record["experiment"]
    running = ExperimentFolder(tmp_path, settings, trials=1)
    assert set(running.open()) == {0}  # as a run of the same settings holds it
    capsys.readouterr()
    assert main(command) == 2
    err = capsys.readouterr().err
    assert (
        f"{tmp_path / 'trials.jsonl'} is being written by another process (pid {os.getpid()}"
    ) in err
    assert "wait for that run to end, or choose another --out" in err
    running.release()
    assert main(command) == 0


def test_a_file_of_another_kind_is_never_taken_for_the_journal(tmp_path, capsys):
    labels = tmp_path / "trials.jsonl"
    assert main(["label", "ball-throw", "--simulated", "--pairs", "2", "--out", str(labels)]) == 0
    before = labels.read_bytes()
    capsys.readouterr()
    command = [
        "experiment",
        "ball-throw",
        "--trials",
        "1",
        "--methods",
        "pi2cma",
        "--noise",
        "0",
        "--out",
        str(tmp_path),
    ]
    assert main([*command, "--force"]) == 2
    assert (
        "this is a label file (labelled pairs, JSON Lines), not the trial journal"
        in capsys.readouterr().err
    )
    assert labels.read_bytes() == before


def test_a_run_that_fails_before_its_first_trial_leaves_no_folder(tmp_path):
    import dataclasses

    from adverbs.skills.ball_throw.task import make_task
    from adverbs.skills.experiment import ExperimentConfig, run_experiment
    from adverbs.skills.tasks.registry import register_task

    def no_simulator():
        raise RuntimeError("the simulator is not installed")

    register_task(
        "unsimulated-throw",
        lambda: dataclasses.replace(make_task(), name="unsimulated-throw", make_skill=no_simulator),
    )
    out = tmp_path / "run"
    with pytest.raises(RuntimeError, match="the simulator is not installed"):
        run_experiment(
            ExperimentConfig(task="unsimulated-throw", trials=2, noise=(0.0,), methods=("pi2cma",)),
            progress=None,
            out=out,
        )
    assert not out.exists()
