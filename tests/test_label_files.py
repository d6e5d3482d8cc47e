"""Label files people keep and exchange: one line definition for writer and readers, one answer
per pair, pair numbers checked against the seed, hostile files refused in seconds, one writer
at a time, and no line the toolkit did not write ever deleted.

Every hostile file is made here, by the test that feeds it."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sysconfig
import time
from pathlib import Path

import numpy as np
import pytest

from adverbs import load_grammar
from adverbs.skills.labels.label_file import pair_at, pair_sequence, read_label_file
from adverbs.skills.labels.labelled import LabelFileError, load_labels
from adverbs.skills.tasks.registry import get_task

ADVERBS = shutil.which("adverbs", path=sysconfig.get_path("scripts"))
ENV = {**os.environ, "OMP_NUM_THREADS": "1", "ADVERBS_HISTORY": "", "PYTHONUNBUFFERED": "1"}
TASK = get_task("ball-throw")
GRAMMAR = load_grammar("ball-throw")


def adverbs(*args: str, input: str | bytes = "", timeout: float = 60, env=None):
    """``adverbs ARGS`` in a fresh process; the timeout turns a hang into a failure."""
    return subprocess.run(
        [ADVERBS, *args],
        input=input,
        text=isinstance(input, str),
        capture_output=True,
        env=env or ENV,
        timeout=timeout,
    )


def records(path: Path) -> list[dict]:
    """The JSON records of a label file, comments included, split at line feeds only."""
    lines = path.read_bytes().split(b"\n")
    return [json.loads(line.lstrip(b"# ")) for line in lines if line.strip()]


def simulated(path: Path, pairs: int = 12, seed: int = 0) -> Path:
    done = adverbs(
        "label",
        "ball-throw",
        "--simulated",
        "--pairs",
        str(pairs),
        "--seed",
        str(seed),
        "--out",
        str(path),
    )
    assert done.returncode == 0, done.stderr
    return path


# One line definition --------------------------------------------------------------------------


def test_what_label_writes_with_line_separators_and_escapes_fit_and_agreement_read(tmp_path):
    """U+2028 and U+0085 end a line for str.splitlines, ESC drives a terminal: in a phrase or
    --who they are written escaped, one record a line, and every reader takes them back."""
    labels = tmp_path / "odd.jsonl"
    phrases = ["much faster\u2028and lower", "a little\u0085higher", "slower"]
    who = "P\u2028\u0085\x1b]0;x\x07\u202e"
    done = adverbs(
        "label",
        "ball-throw",
        "--pairs",
        "3",
        "--who",
        who,
        "--no-pictures",
        "--out",
        str(labels),
        input="".join(p + "\n" for p in phrases),
    )
    assert done.returncode == 0, done.stderr
    data = labels.read_bytes()
    assert data.count(b"\n") == 4  # the study record (the name drew the order), 3 labels
    for raw in ("\u2028", "\u0085", "\x1b", "\u202e"):
        assert raw.encode("utf-8") not in data
    labelled = [r for r in records(labels) if r.get("kind") != "study"]
    assert [r["phrase"] for r in labelled] == phrases
    assert {r["labeller"] for r in records(labels)} == {who}
    assert len(str(data, "utf-8").splitlines()) == 4  # even the wider definition sees 4 lines

    fit = adverbs(
        "fit",
        "ball-throw",
        "--labels",
        str(labels),
        "--regressor",
        "linear",
        "--out",
        str(tmp_path / "odd.model"),
    )
    assert fit.returncode == 0, fit.stderr
    assert "on 3 labelled pairs" in fit.stdout
    simulated(tmp_path / "sim.jsonl", pairs=3)
    agreement = adverbs("agreement", "ball-throw", str(tmp_path / "sim.jsonl"), str(labels))
    assert agreement.returncode == 0, agreement.stderr
    assert "\x1b" not in agreement.stdout and "\u202e" not in agreement.stdout
    assert "\\u001b]0;x\\u0007\\u202e" in agreement.stdout  # the name, shown escaped
    as_json = adverbs("agreement", "ball-throw", str(tmp_path / "sim.jsonl"), str(labels), "--json")
    assert "\x1b" not in as_json.stdout and "\u2028" not in as_json.stdout
    report = json.loads(as_json.stdout)  # escaped the JSON way, so the same value comes back
    assert report["files"][0]["labeller"] == who
    assert sorted(p["phrase"] for p in report["files"][0]["pairs"]) == sorted(phrases)


# One answer per pair ----------------------------------------------------------------------------


def doubled(source: Path, target: Path, line: int, change=None) -> Path:
    """``source`` with its line ``line`` (1-based) appended again, changed by ``change``."""
    lines = source.read_bytes().split(b"\n")[:-1]
    extra = lines[line - 1]
    if change is not None:
        extra = json.dumps(change(json.loads(extra))).encode()
    target.write_bytes(b"\n".join(lines + [extra]) + b"\n")
    return target


def test_fit_experiment_and_agreement_refuse_a_pair_answered_twice_alike(tmp_path):
    source = simulated(tmp_path / "sim.jsonl")
    count = len(source.read_bytes().split(b"\n")) - 1
    twice = doubled(source, tmp_path / "twice.jsonl", 2)
    other = doubled(source, tmp_path / "other.jsonl", 2, lambda r: {**r, "phrase": "much slower"})
    expected = {twice: "the same answer again", other: "there, 'much slower' here"}
    for path, detail in expected.items():
        for args in (
            ["fit", "ball-throw", "--labels", str(path), "--out", str(tmp_path / "m.model")],
            [
                "experiment",
                "ball-throw",
                "--labels",
                str(path),
                "--trials",
                "1",
                "--methods",
                "asg",
                "--no-plots",
                "--out",
                str(tmp_path / "run"),
            ],
            ["agreement", "ball-throw", str(source), str(path)],
        ):
            run = adverbs(*args)
            assert run.returncode == 2, (args, run.stderr)
            assert f"{path}:{count + 1}: pair " in run.stderr, run.stderr
            assert "is answered a second time (first on line 2)" in run.stderr
            assert detail in run.stderr and "Traceback" not in run.stderr
    assert not (tmp_path / "m.model").exists()


def test_a_pair_both_labelled_and_called_same_is_a_contradiction(tmp_path):
    drawn = pair_at(TASK.task_space, 0, 0)
    base = {
        "tau": drawn[0].tolist(),
        "tau_prime": drawn[1].tolist(),
        "grammar": "ball-throw",
        "axes": ["speed", "height"],
        "pair": 0,
        "seed": 0,
    }
    path = tmp_path / "both.jsonl"
    path.write_text(
        json.dumps({"phrase": "much faster and lower", **base})
        + "\n# "
        + json.dumps({"kind": "same", "same": True, **base})
        + "\n"
    )
    with pytest.raises(
        LabelFileError,
        match=r"both.jsonl:2: pair 0 is answered a second time "
        r"\(first on line 1\): 'much faster and lower' "
        r"there, called 'same' here",
    ):
        load_labels(path, GRAMMAR, TASK.task_space)


def test_hand_written_pairs_without_numbers_are_compared_by_tau(tmp_path):
    line = {
        "phrase": "faster",
        "tau": [2.0, 0.0],
        "tau_prime": [1.0, 0.0],
        "axes": ["speed", "height"],
    }
    path = tmp_path / "hand.jsonl"
    path.write_text(json.dumps(line) + "\n" + json.dumps({**line, "phrase": "slower"}) + "\n")
    with pytest.raises(
        LabelFileError,
        match=r"hand.jsonl:2: the pair tau \[2.0, 0.0\], "
        r"tau_prime \[1.0, 0.0\] is answered a second time",
    ):
        load_labels(path, GRAMMAR, TASK.task_space)


# Pair numbers -------------------------------------------------------------------------------


def test_any_pair_of_a_seed_is_found_without_drawing_those_before_it():
    space = TASK.task_space
    for seed in (0, 7, 2**32 - 1):
        sequence = pair_sequence(space, seed)
        drawn = [next(sequence) for _ in range(300)]
        for index, tau, tau_prime in drawn:
            jumped = pair_at(space, seed, index)
            assert np.array_equal(jumped[0], tau) and np.array_equal(jumped[1], tau_prime)
    _, far, far_prime = next(pair for pair in pair_sequence(space, 3) if pair[0] == 20_000)
    jumped = pair_at(space, 3, 20_000)
    assert np.array_equal(jumped[0], far) and np.array_equal(jumped[1], far_prime)


def test_a_pair_that_is_not_the_seeds_is_refused(tmp_path):
    path = simulated(tmp_path / "sim.jsonl", pairs=3)
    lines = path.read_bytes().split(b"\n")
    record = json.loads(lines[0])
    assert record["pair"] == 0
    record["pair"] = 100
    lines[0] = json.dumps(record).encode()
    path.write_bytes(b"\n".join(lines))
    with pytest.raises(
        LabelFileError,
        match=r"sim.jsonl:1: pair 100 is not the pair seed 0 "
        r"draws for this task",
    ):
        read_label_file(path, GRAMMAR, TASK.task_space)


# Hostile files ------------------------------------------------------------------------------


def hostile(tmp_path: Path, name: str, good: bytes) -> Path:
    """A label file whose second line is the hostile one of ``name``."""
    path = tmp_path / f"{name}.jsonl"
    if name == "deep":
        bad = b'{"phrase": ' + b"[" * 100_000 + b"]" * 100_000 + b"}"
    elif name == "digits":
        bad = good.replace(b'"pair": 0', b'"pair": 1' + b"0" * 5000)
    else:  # "billion"
        bad = good.replace(b'"pair": 0', b'"pair": ' + str(10**9).encode())
    path.write_bytes(good + b"\n" + bad + b"\n")
    return path


MESSAGES = {
    "deep": ":2:27: JSON nested more than 16 deep",
    "digits": ":2: 'pair' holds an integer of 5001 digits (more than 20)",
    "billion": ":2: pair 1000000000 is not the pair seed 0 draws for this task",
}


@pytest.mark.parametrize("name", sorted(MESSAGES))
def test_hostile_label_files_end_in_clear_errors_through_every_reader(tmp_path, name):
    good = simulated(tmp_path / "sim.jsonl", pairs=1).read_bytes().split(b"\n")[0]
    path = hostile(tmp_path, name, good)
    before = path.read_bytes()
    commands = [
        ["fit", "ball-throw", "--labels", str(path), "--out", str(tmp_path / "m.model")],
        ["agreement", "ball-throw", str(tmp_path / "sim.jsonl"), str(path)],
        [
            "experiment",
            "ball-throw",
            "--labels",
            str(path),
            "--trials",
            "1",
            "--methods",
            "asg",
            "--no-plots",
            "--out",
            str(tmp_path / "run"),
        ],
        ["label", "ball-throw", "--pairs", "3", "--simulated", "--out", str(path)],
    ]
    for args in commands:
        run = adverbs(*args, timeout=30)
        assert run.returncode == 2, (args, run.stderr)
        assert f"{path}{MESSAGES[name]}" in run.stderr, (args, run.stderr)
        assert "Traceback" not in run.stderr
    assert path.read_bytes() == before


def test_a_hostile_build_checkpoint_ends_in_a_clear_error(tmp_path):
    config = (
        b'{"config": {"goals": 4, "seed": 0, "budget": 40, "rollouts": 8, '
        b'"tolerance": 0.05, "version": 1}}\n'
    )
    for name, text, message in [
        (
            "deep",
            config + b'{"index": ' + b"[" * 100_000 + b"]" * 100_000 + b"}\n",
            ":2:26: JSON nested more than 16 deep",
        ),
        (
            "digits",
            config + b'{"index": 1' + b"0" * 5000 + b', "samples": []}\n',
            ":2: 'index' holds an integer of 5001 digits (more than 20)",
        ),
    ]:
        checkpoint = tmp_path / f"{name}.jsonl"
        checkpoint.write_bytes(text)
        run = adverbs(
            "build-skill",
            "fetch-slide",
            "--goals",
            "4",
            "--budget",
            "40",
            "--checkpoint",
            str(checkpoint),
            "--out",
            str(tmp_path / "s.npz"),
            timeout=60,
        )
        assert run.returncode == 2, run.stderr
        assert f"{checkpoint}{message}" in run.stderr and "Traceback" not in run.stderr
        assert checkpoint.read_bytes() == text


# The last line ------------------------------------------------------------------------------


def test_only_a_record_the_toolkit_began_is_dropped_from_the_end(tmp_path, cli):
    labels = simulated(tmp_path / "sim.jsonl", pairs=2)
    whole = labels.read_bytes()
    # A person's note without its line end is kept, and ended.
    labels.write_bytes(whole + b"# checked these two on Monday")
    code, _, err = cli("label", "ball-throw", "--pairs", "2", "--simulated", "--out", str(labels))
    assert code == 0 and "kept a note without a line end" in err
    assert labels.read_bytes() == whole + b"# checked these two on Monday\n"
    # Text that no record begins with is left as it is, and the file refused.
    labels.write_bytes(whole + b"checked: fine")
    code, _, err = cli("label", "ball-throw", "--pairs", "3", "--simulated", "--out", str(labels))
    assert code == 2 and f"{labels}:3: the last line has no line end and is not a record" in err
    assert labels.read_bytes() == whole + b"checked: fine"
    # The start of a record cut off by a crash is dropped.
    labels.write_bytes(whole + b'# {"kind": "same", "same": tr')
    code, _, err = cli("label", "ball-throw", "--pairs", "2", "--simulated", "--out", str(labels))
    assert code == 0 and "dropped a partially written last line" in err
    assert labels.read_bytes() == whole


@pytest.mark.parametrize(
    "content, looks_like",
    [
        (b"buy milk", "a one-line text file"),
        (b"first\nsecond\nthird\n", "a text file of 3 lines"),
        (b'{\n "format": "adverbs-grounding",\n "version": 2\n}\n', "a model file"),
        (
            b'{"kind": "session", "format": "adverbs-teach-journal", "version": 2}\n',
            "a teaching transcript",
        ),
        (b"\x80\x04\x95 pickled", "a pickle"),
        (b"\xff\xfe\x00binary\x00data", "binary data"),
    ],
)
def test_label_out_refuses_a_file_that_is_not_a_label_file(tmp_path, cli, content, looks_like):
    path = tmp_path / "notes.txt"
    path.write_bytes(content)
    code, _, err = cli("label", "ball-throw", "--pairs", "2", "--simulated", "--out", str(path))
    assert code == 2 and f"--out {path}: this is {looks_like}" in err, err
    assert "not a label file" in err
    assert path.read_bytes() == content


# One writer ---------------------------------------------------------------------------------


def wait_for(predicate, seconds: float = 60) -> None:
    deadline = time.monotonic() + seconds
    while not predicate():
        assert time.monotonic() < deadline, "gave up waiting"
        time.sleep(0.05)


def test_two_label_processes_on_one_file_leave_no_pair_twice(tmp_path):
    labels = tmp_path / "shared.jsonl"
    # In the seed's order without repeats, so that another labeller may go on with the file.
    first = subprocess.Popen(
        [
            ADVERBS,
            "label",
            "ball-throw",
            "--pairs",
            "6",
            "--no-pictures",
            "--order",
            "seed",
            "--repeat-every",
            "0",
            "--out",
            str(labels),
        ],
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=ENV,
    )
    try:
        assert first.stdout.readline().startswith("How does the SECOND")  # it holds the lock
        refused = adverbs(
            "label", "ball-throw", "--pairs", "6", "--simulated", "--out", str(labels)
        )
        assert refused.returncode == 2
        assert f"{labels} is being written by another process (pid {first.pid}:" in refused.stderr
        assert "adverbs label ball-throw --pairs 6" in refused.stderr
        assert "--wait" in refused.stderr
        waiting = subprocess.Popen(
            [
                ADVERBS,
                "label",
                "ball-throw",
                "--pairs",
                "6",
                "--simulated",
                "--wait",
                "--out",
                str(labels),
            ],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
            env=ENV,
        )
        wait_for(lambda: waiting.poll() is not None or _said_waiting(waiting))
        first.stdin.write("higher\nmuch lower\n")
        first.stdin.close()
        assert first.wait(timeout=60) == 1  # the end of its input: 2 of 6 labels
        out, err = waiting.communicate(timeout=60)
        assert waiting.returncode == 0, err
        assert f"waiting for {labels}, which another process is writing (pid {first.pid}" in err
        assert "resuming" in out and "holds 6 labels" in out
    finally:
        first.kill()
    answers = read_label_file(labels, GRAMMAR, TASK.task_space)
    pairs = [a.pair for a in answers]
    assert len(pairs) == len(set(pairs)) and sum(a.phrase is not None for a in answers) == 6
    assert [a.phrase for a in answers[:2]] == ["higher", "much lower"]
    assert [a.labeller for a in answers] == ["person"] * 2 + ["simulated (noise 0)"] * 4


def _said_waiting(process) -> bool:
    # The waiting process says so on stderr before it blocks; peek without consuming it.
    import select

    ready, _, _ = select.select([process.stderr], [], [], 0)
    return bool(ready)


def test_a_lock_is_released_by_a_killed_writer_and_an_unused_new_file_is_removed(tmp_path):
    labels = tmp_path / "new.jsonl"
    writer = subprocess.Popen(
        [ADVERBS, "label", "ball-throw", "--pairs", "3", "--no-pictures", "--out", str(labels)],
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=ENV,
    )
    assert writer.stdout.readline().startswith("How does the SECOND")
    writer.kill()
    writer.wait(timeout=30)
    writer.stdout.close(), writer.stderr.close(), writer.stdin.close()
    done = adverbs("label", "ball-throw", "--pairs", "3", "--simulated", "--out", str(labels))
    assert done.returncode == 0, done.stderr
    quit = adverbs(
        "label",
        "ball-throw",
        "--pairs",
        "3",
        "--no-pictures",
        "--out",
        str(tmp_path / "unused.jsonl"),
        input="quit\n",
    )
    assert quit.returncode == 1 and not (tmp_path / "unused.jsonl").exists()
