"""A skill package that adverbs has never seen (examples/lamp) registers itself through the
``adverbs.tasks`` entry point alone and works with every command.

The package is installed for real, ``pip install --no-deps --target SITE`` from a copy of
``examples/lamp`` (its own pyproject.toml, built by pip in an isolated build environment), and
SITE is put on ``PYTHONPATH`` of fresh interpreters that run the commands, so the entry point is
read from the installed ``*.dist-info/entry_points.txt`` as it is for any installed package,
in the command and in its worker processes. Nothing of the lamp is imported by this test
process.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

CHECKOUT = Path(__file__).resolve().parents[1]
PNG = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def site(tmp_path_factory) -> Path:
    work = tmp_path_factory.mktemp("lamp")
    source = work / "source"
    shutil.copytree(
        CHECKOUT / "examples" / "lamp",
        source,
        ignore=shutil.ignore_patterns("build", "*.egg-info", "__pycache__"),
    )
    target = work / "site"
    install = subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "install",
            "--quiet",
            "--no-deps",
            "--target",
            str(target),
            str(source),
        ],
        capture_output=True,
        text=True,
        timeout=300,
        cwd=work,
    )
    assert install.returncode == 0, install.stdout + install.stderr
    assert (
        next(target.glob("adverbs_lamp-*.dist-info")) / "entry_points.txt"
    ).read_text().split() == ["[adverbs.tasks]", "lamp", "=", "adverbs_lamp.task:make_task"]
    return target


def adverbs(site: Path, cwd: Path, *arguments: str, stdin: str = "") -> subprocess.CompletedProcess:
    environment = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME")}
    environment.update(PYTHONPATH=str(site), MPLBACKEND="Agg")
    return subprocess.run(
        [sys.executable, "-m", "adverbs", *arguments],
        input=stdin,
        capture_output=True,
        text=True,
        timeout=600,
        cwd=cwd,
        env=environment,
    )


def test_the_lamp_is_listed_with_its_package_grammar_and_axes(site, tmp_path):
    listed = adverbs(site, tmp_path, "tasks", "--json")
    assert listed.returncode == 0, listed.stderr
    rows = {row["name"]: row for row in map(json.loads, listed.stdout.splitlines())}
    lamp = rows["lamp"]
    assert lamp["package"] == "adverbs-lamp 0.1.0"
    assert lamp["source"] == "adverbs_lamp.task:make_task"
    assert lamp["grammar"] == "lamp" and lamp["axes"] == ["brightness", "warmth"]
    # the grammar file is the one installed inside the package, found by importlib.resources
    assert Path(lamp["grammar_file"]) == site / "adverbs_lamp" / "lamp.ccg"
    assert [c["name"] for c in lamp["task_space"]] == ["brightness", "colour_temperature"]
    assert lamp["pictures"] is True
    assert rows["ball-throw"]["package"].startswith("adverbs ")
    text = adverbs(site, tmp_path, "tasks").stdout
    assert "lamp" in text and "adverbs-lamp 0.1.0" in text and "brightness, warmth" in text
    assert f"grammar files:\n  lamp: {site / 'adverbs_lamp' / 'lamp.ccg'}" in text


def test_an_experiment_on_the_lamp_runs_in_two_worker_processes(site, tmp_path):
    run = adverbs(
        site,
        tmp_path,
        "experiment",
        "lamp",
        "--jobs",
        "2",
        "--trials",
        "6",
        "--noise",
        "0",
        "0.2",
        "--out",
        "results",
    )
    assert run.returncode == 0, run.stderr
    assert "lamp: 6 trials, seed 0, regressor mlp, noise 0" in run.stdout
    assert "with 2 job(s)" in run.stdout
    results = json.loads((tmp_path / "results" / "results.json").read_text())
    assert results["task"] == "lamp" and len(results["per_trial"]) == 6
    assert set(results["methods"]) == {
        "asg",
        "asg-halving",
        "asg-projected",
        "asg-posterior",
        "oracle",
        "pi2cma",
        "cmaes",
        "cem",
        "bo",
    }
    assert any(results["methods"][m]["converged_fraction"] > 0 for m in results["methods"])
    # the generic plots and the lamp's own, drawn by its renderer's plots()
    for name in ("error_curves.png", "search.png", "episodes_vs_noise.png", "lamp_search.png"):
        assert (tmp_path / "results" / name).read_bytes()[:8] == PNG, name


def test_the_simulated_person_labels_lamp_pairs_in_the_lamps_words(site, tmp_path):
    run = adverbs(
        site, tmp_path, "label", "lamp", "--simulated", "--pairs", "6", "--out", "labels.jsonl"
    )
    assert run.returncode == 0, run.stderr
    records = [json.loads(line) for line in (tmp_path / "labels.jsonl").read_text().splitlines()]
    labels = [record for record in records if "kind" not in record]  # the labelled pairs
    assert len(labels) == 6
    assert {label["grammar"] for label in labels} == {"lamp"}
    assert all(label["axes"] == ["brightness", "warmth"] for label in labels)
    words = " ".join(label["phrase"] for label in labels)
    assert any(w in words for w in ("brighter", "dimmer")) and any(
        w in words for w in ("warmer", "cooler")
    )
    fitted = adverbs(
        site, tmp_path, "fit", "lamp", "--labels", "labels.jsonl", "--out", "lamp.model"
    )
    assert fitted.returncode == 0, fitted.stderr


def test_a_person_teaches_the_lamp_and_sees_its_pictures(site, tmp_path):
    said = "much brighter and warmer\nhigher\na little dimmer\ngood\n"
    run = adverbs(site, tmp_path, "teach", "lamp", "--seed", "2", "--out", "session", stdin=said)
    assert run.returncode == 0, run.stdout + run.stderr
    assert "(brighter/dimmer; warmer/cooler;" in run.stdout
    assert "'higher' belongs to no axis of lamp" in run.stdout
    assert "lux at" in run.stdout  # the renderer's words
    from adverbs.skills.human.transcript import read_transcript

    transcript = read_transcript(tmp_path / "session" / "transcript.jsonl")
    assert transcript["task"] == "lamp" and transcript["status"] == "good"
    assert [step["summary"] for step in transcript["steps"]][0].endswith("white)")
    for step in ("step-00.png", "step-01.png", "step-02.png", "current.png"):
        assert (tmp_path / "session" / step).read_bytes()[:8] == PNG, step


def test_an_unknown_task_names_the_installed_ones(site, tmp_path):
    run = adverbs(site, tmp_path, "teach", "lamps")
    assert run.returncode == 2
    assert (
        "unknown task 'lamps'; known tasks: ball-throw, fetch-place, fetch-slide, lamp"
        in run.stderr
    )
