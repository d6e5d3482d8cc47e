"""A person in the loop on Fetch Place: ``adverbs label``, ``adverbs fit`` and ``adverbs teach``
over plain pipes, with three axes in every label, model and step."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sysconfig

import numpy as np
import pytest

from adverbs.skills.human.transcript import read_transcript
from adverbs.skills.labels.labelled import generate_pairs
from adverbs.skills.tasks.registry import get_task

ADVERBS = shutil.which("adverbs", path=sysconfig.get_path("scripts"))
ENV = {**os.environ, "OMP_NUM_THREADS": "1", "ADVERBS_HISTORY": "", "PYTHONUNBUFFERED": "1"}
TASK = get_task("fetch-place")


def records(path):
    """The labelled pairs of a label file: its records without a ``kind``."""
    lines = [json.loads(line) for line in path.read_text().splitlines() if line.strip()]
    return [record for record in lines if "kind" not in record]


@pytest.fixture(scope="module")
def model(tmp_path_factory):
    """A grounding fitted on 40 simulated labels, as a user makes one."""
    from adverbs.cli.main import main

    folder = tmp_path_factory.mktemp("model")
    labels, model = folder / "sim.jsonl", folder / "model.json"
    assert main(["label", "fetch-place", "--simulated", "--pairs", "40", "--out", str(labels)]) == 0
    assert main(["fit", "fetch-place", "--labels", str(labels), "--out", str(model)]) == 0
    return model


def test_a_person_labels_pairs_in_words_of_three_axes(tmp_path, cli):
    labels = tmp_path / "me.jsonl"
    run = cli(
        "label",
        "fetch-place",
        "--pairs",
        "2",
        "--repeat-every",
        "0",
        "--order",
        "seed",
        "--out",
        str(labels),
        input="much higher and a bit closer\n\nhigher and faster\nlower, to the left and further\n",
    )
    assert run.returncode == 0, run.stderr
    assert "second: the block is" in run.stdout and "cm higher" in run.stdout
    assert "'faster' belongs to no axis of fetch-place (it is a word of ball-throw)" in run.stdout
    saved = records(labels)
    assert [r["phrase"] for r in saved] == [
        "much higher and a bit closer",
        "lower, to the left and further",
    ]
    assert all(r["axes"] == ["height", "side", "reach"] and len(r["tau"]) == 3 for r in saved)
    pictures = sorted((tmp_path / "me-pictures").glob("pair-*.png"))
    assert len(pictures) == 3 and pictures[0].read_bytes()[:4] == b"\x89PNG"


def test_simulated_labels_of_a_seed_are_the_pairs_the_experiments_draw(tmp_path, cli):
    labels = tmp_path / "sim.jsonl"
    run = cli(
        "label", "fetch-place", "--simulated", "--pairs", "6", "--seed", "3", "--out", str(labels)
    )
    assert run.returncode == 0, run.stderr
    expected = generate_pairs(TASK, 6, rng=np.random.default_rng(3))
    assert [(r["phrase"], tuple(r["tau"]), tuple(r["tau_prime"])) for r in records(labels)] == [
        (p.phrase, p.tau, p.tau_prime) for p in expected
    ]


def test_teach_moves_the_block_the_way_each_phrase_says(tmp_path, model):
    """The paper's update steps by the grounding's reading of each phrase: each of the three
    directions moves the place along its own coordinate more than along any other."""
    phrases = {"much higher": (2, +1), "a lot closer": (0, -1), "much more to the left": (1, +1)}
    out = tmp_path / "session"
    run = subprocess.run(
        [
            ADVERBS,
            "teach",
            "fetch-place",
            "--model",
            str(model),
            "--update",
            "asg",
            "--no-target",
            "--no-pictures",
            "--start",
            "1.3",
            "0.75",
            "0.55",
            "--out",
            str(out),
        ],
        input="".join(f"{phrase}\n" for phrase in phrases) + "good\n",
        text=True,
        capture_output=True,
        env=ENV,
        timeout=120,
    )
    assert run.returncode == 0, run.stderr
    transcript = read_transcript(out)
    assert transcript["status"] == "good" and transcript["corrections"] == 3
    taus = [np.array(step["tau"]) for step in transcript["steps"]]
    for (phrase, (coordinate, sign)), before, after in zip(phrases.items(), taus, taus[1:]):
        step = after - before
        assert np.sign(step[coordinate]) == sign, (phrase, step)
        assert abs(step[coordinate]) == np.abs(step).max(), (phrase, step)


def test_a_scripted_person_teaches_the_place_until_the_target_is_reached(tmp_path, model):
    """The noiseless worker reads each execution from the transcript and says how the target
    lies from it; the session ends when the block lies within 5 cm of the target."""
    person = TASK.make_labeller(0.0, np.random.default_rng(0))
    out = tmp_path / "session"
    process = subprocess.Popen(
        [
            ADVERBS,
            "teach",
            "fetch-place",
            "--model",
            str(model),
            "--seed",
            "5",
            "--no-pictures",
            "--out",
            str(out),
        ],
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        bufsize=1,
        env=ENV,
    )
    said = []
    for line in process.stdout:
        if line.startswith("execution "):
            transcript = read_transcript(out)
            if transcript["steps"][-1]["converged"]:
                continue
            seen = np.array(transcript["steps"][-1]["result"])
            said.append(person.describe(seen, np.array(transcript["target"])) or "good")
            process.stdin.write(said[-1] + "\n")
            process.stdin.flush()
    process.stdin.close()
    assert process.wait(timeout=120) == 0, process.stderr.read()
    transcript = read_transcript(out)
    assert transcript["status"] == "reached", said
    final = transcript["steps"][-1]
    assert TASK.converged(np.array(final["result"]), np.array(transcript["target"]))
    assert 1 <= transcript["corrections"] <= 6


def test_the_task_is_listed_with_its_axes_and_task_space(cli):
    run = cli("tasks", "--json")
    assert run.returncode == 0, run.stderr
    rows = {row["name"]: row for row in map(json.loads, run.stdout.splitlines())}
    place = rows["fetch-place"]
    assert place["grammar"] == "fetch-place" and place["pictures"] is True
    assert place["axes"] == ["height", "side", "reach"]
    assert [(c["name"], c["low"], c["high"]) for c in place["task_space"]] == [
        ("x", 1.192, 1.492),
        ("y", 0.599, 0.899),
        ("z", 0.425, 0.875),
    ]
