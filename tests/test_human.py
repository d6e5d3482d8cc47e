"""A person in the loop: ``adverbs teach``, ``adverbs label`` and ``adverbs fit``, driven by
scripted people through plain pipes, as a real session would be."""

from __future__ import annotations

import io
import json
import os
import shutil
import signal
import subprocess
import sysconfig
import time
from pathlib import Path

import numpy as np
import pytest

from adverbs import load_grammar
from adverbs.skills.human.label import pair_sequence
from adverbs.skills.human.transcript import read_transcript
from adverbs.skills.labels.labelled import generate_pairs, load_labels
from adverbs.skills.storage.journal import JournalError, JsonLinesJournal
from adverbs.skills.tasks.registry import get_task

# The installed command, as a user runs it: ``python -m adverbs`` started in the repository would
# import the checkout's adverbs/ folder instead of the installed package.
ADVERBS = shutil.which("adverbs", path=sysconfig.get_path("scripts"))
assert ADVERBS, f"no adverbs command in {sysconfig.get_path('scripts')}"

ENV = {**os.environ, "OMP_NUM_THREADS": "1", "ADVERBS_HISTORY": "", "PYTHONUNBUFFERED": "1"}


def adverbs(*args: str, input: str = "", cwd: Path | None = None, timeout: float = 120):
    """Run ``adverbs ARGS`` in a fresh process, as a user would, with ``input`` piped in."""
    return subprocess.run(
        [ADVERBS, *args],
        input=input,
        text=True,
        capture_output=True,
        env=ENV,
        cwd=cwd,
        timeout=timeout,
    )


def spawn(*args: str, cwd: Path | None = None) -> subprocess.Popen:
    return subprocess.Popen(
        [ADVERBS, *args],
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        bufsize=1,
        env=ENV,
        cwd=cwd,
    )


def records_of(path: Path) -> list[dict]:
    """Every record of a label file, which is JSON Lines: one object a line."""
    return [json.loads(line) for line in path.read_text().splitlines()]


def label_lines(path: Path) -> list[dict]:
    """The labelled pairs: the records without a kind."""
    return [record for record in records_of(path) if "kind" not in record]


def comment_lines(path: Path, kind: str) -> list[dict]:
    return [record for record in records_of(path) if record.get("kind") == kind]


def same_lines(path: Path) -> list[dict]:
    return comment_lines(path, "same")


# teach ----------------------------------------------------------------------------------------


def test_a_scripted_person_teaches_ball_throw_until_the_target_is_reached(tmp_path):
    """The person reads each step from the transcript (written before the prompt) and answers
    as Algorithm 1 would, after one misspelt phrase; the session ends at the target."""
    task = get_task("ball-throw")
    person = task.make_labeller(0.0, np.random.default_rng(0))
    out = tmp_path / "session"
    process = spawn("teach", "ball-throw", "--seed", "4", "--out", str(out))
    said = []
    for line in process.stdout:
        if line.startswith("execution "):
            transcript = read_transcript(out)
            if transcript["steps"][-1]["converged"]:
                continue
            seen = np.array(transcript["steps"][-1]["result"])
            phrase = person.describe(seen, np.array(transcript["target"])) or "good"
            if not said:
                process.stdin.write("fastr and higher\n")
            said.append(phrase)
            process.stdin.write(phrase + "\n")
            process.stdin.flush()
    process.stdin.close()
    assert process.wait(timeout=60) == 0, process.stderr.read()
    assert "simulated labels" in process.stderr.read()

    transcript = read_transcript(out)
    assert transcript["status"] == "reached"
    steps = transcript["steps"]
    final = steps[-1]
    assert final["converged"] is True and final["phrases"] == []
    assert task.converged(np.array(final["result"]), np.array(transcript["target"]))
    assert transcript["corrections"] == len(steps) - 1 >= 1
    first = steps[0]["phrases"]
    assert first[0]["text"] == "fastr and higher" and first[0]["accepted"] is False
    assert first[0]["error"]["kind"] == "UnknownWordError" and first[0]["error"]["column"] == 1
    for before, after in zip(steps, steps[1:]):
        accepted = before["phrases"][-1]
        assert accepted["accepted"] and before["verdict"] == "corrected"
        assert accepted["next_tau"] == after["tau"]
        assert np.allclose(np.add(before["tau"], accepted["delta_tau"]), after["tau"])
    assert [p["text"] for s in steps for p in s["phrases"] if p["accepted"]] == said
    for step in steps:
        picture = out / step["picture"]
        assert picture.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_teach_ends_on_good_and_keeps_everything_said_when_input_ends(tmp_path, cli):
    model = tmp_path / "model.json"
    assert (
        cli(
            "label",
            "ball-throw",
            "--simulated",
            "--pairs",
            "30",
            "--out",
            str(tmp_path / "sim.jsonl"),
        ).returncode
        == 0
    )
    assert (
        cli(
            "fit",
            "ball-throw",
            "--labels",
            str(tmp_path / "sim.jsonl"),
            "--regressor",
            "svr",
            "--out",
            str(model),
        ).returncode
        == 0
    )

    good = adverbs(
        "teach",
        "ball-throw",
        "--model",
        str(model),
        "--no-target",
        "--no-pictures",
        "--start",
        "2",
        "0",
        "--out",
        str(tmp_path / "good"),
        input="much higher\nnot a phrase\n\na little faster\ngood\n",
    )
    assert good.returncode == 0, good.stderr
    transcript = read_transcript(tmp_path / "good")
    assert transcript["status"] == "good" and transcript["target"] is None
    assert transcript["grounding"] == {"source": "file", "path": str(model), "regressor": "svr"}
    texts = [[p["text"] for p in s["phrases"]] for s in transcript["steps"]]
    assert texts == [["much higher"], ["not a phrase", "a little faster"], []]
    assert transcript["steps"][1]["tau"][1] > 0  # "much higher" moved the throw up
    assert transcript["steps"][-1]["verdict"] == "good"
    assert "error:" in good.stdout and "phrase>" not in good.stdout

    cut = adverbs(
        "teach",
        "ball-throw",
        "--model",
        str(model),
        "--no-pictures",
        "--seed",
        "1",
        "--out",
        str(tmp_path / "cut"),
        input="much lower\n",
    )
    assert cut.returncode == 1
    transcript = read_transcript(tmp_path / "cut")
    assert transcript["status"] == "end of input"
    assert transcript["steps"][0]["phrases"][0]["text"] == "much lower"
    assert len(transcript["steps"]) == 2


def test_teach_interrupted_by_ctrl_c_keeps_the_transcript(tmp_path):
    out = tmp_path / "session"
    process = spawn("teach", "ball-throw", "--seed", "2", "--no-pictures", "--out", str(out))
    executions = 0
    for line in process.stdout:
        if line.startswith("execution "):
            executions += 1
            if executions == 1:
                process.stdin.write("much higher\n")
                process.stdin.flush()
            else:
                break
    process.send_signal(signal.SIGINT)
    _, err = process.communicate(timeout=30)
    assert process.returncode == 130 and "Traceback" not in err
    transcript = read_transcript(out)
    assert transcript["status"] == "interrupted"
    assert [[p["text"] for p in s["phrases"]] for s in transcript["steps"]] == [["much higher"], []]


def test_teach_reports_a_corrupt_model_file_and_a_bad_target(tmp_path, cli):
    corrupt = tmp_path / "corrupt.pkl"
    corrupt.write_bytes(b"\x80\x04not a pickle at all")
    result = cli("teach", "ball-throw", "--model", str(corrupt), "--out", str(tmp_path / "s"))
    assert result.returncode == 2
    assert str(corrupt) in result.stderr and "Traceback" not in result.stderr
    outside = cli("teach", "ball-throw", "--target", "9", "0", "--out", str(tmp_path / "s"))
    assert outside.returncode == 2 and "t_goal = 9 lies outside [1, 4]" in outside.stderr


# label ----------------------------------------------------------------------------------------


def test_label_stopped_by_end_of_input_loses_nothing_and_a_rerun_resumes(tmp_path, cli):
    labels = tmp_path / "labels.jsonl"
    first = adverbs(
        "label",
        "ball-throw",
        "--pairs",
        "4",
        "--out",
        str(labels),
        "--seed",
        "7",
        "--order",
        "seed",
        "--no-pictures",
        input="a little faster\nfaster and hihger\nsame\nmuch lower\n",
    )
    assert first.returncode == 1, first.stderr
    assert "unknown word 'hihger'" in first.stdout
    assert [r["phrase"] for r in label_lines(labels)] == ["a little faster", "much lower"]
    assert [r["pair"] for r in same_lines(labels)] == [1]

    second = cli(
        "label",
        "ball-throw",
        "--pairs",
        "4",
        "--out",
        str(labels),
        "--seed",
        "7",
        "--no-pictures",
        input="higher\n\nslower\nlower\n",
    )
    assert second.returncode == 0, second.stderr
    assert "resuming" in second.stdout and "holds 4 labels" in second.stdout
    records = label_lines(labels)
    assert [r["phrase"] for r in records] == ["a little faster", "much lower", "higher", "slower"]
    assert [r["pair"] for r in records] == [0, 2, 3, 5]
    assert [r["pair"] for r in same_lines(labels)] == [1, 4]
    sequence = pair_sequence(get_task("ball-throw").task_space, 7)
    pairs = {i: (tau, tau_prime) for i, tau, tau_prime in (next(sequence) for _ in range(6))}
    for record in records:
        tau, tau_prime = pairs[record["pair"]]
        assert record["tau"] == tau.tolist() and record["tau_prime"] == tau_prime.tolist()
    task = get_task("ball-throw")
    loaded = load_labels(labels, load_grammar("ball-throw"), task.task_space)
    assert [p.phrase for p in loaded] == [r["phrase"] for r in records]

    done = cli("label", "ball-throw", "--pairs", "4", "--out", str(labels), "--seed", "7")
    assert done.returncode == 0 and "already holds 4 labels" in done.stdout
    other_seed = cli("label", "ball-throw", "--pairs", "5", "--out", str(labels), "--seed", "8")
    assert other_seed.returncode == 2 and "seed 7" in other_seed.stderr


def test_label_interrupted_by_ctrl_c_keeps_every_label_given(tmp_path, cli):
    labels = tmp_path / "labels.jsonl"
    process = spawn(
        "label",
        "ball-throw",
        "--pairs",
        "5",
        "--out",
        str(labels),
        "--no-pictures",
        "--order",
        "seed",
    )
    for phrase in ("a little higher", "much slower"):
        process.stdin.write(phrase + "\n")
        process.stdin.flush()
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline:
        if labels.exists() and len(label_lines(labels)) == 2:
            break
        time.sleep(0.05)
    process.send_signal(signal.SIGINT)
    _, err = process.communicate(timeout=30)
    assert process.returncode == 130, err
    assert "Traceback" not in err
    assert [r["phrase"] for r in label_lines(labels)] == ["a little higher", "much slower"]
    assert labels.read_text().endswith("\n")

    rerun = cli(
        "label",
        "ball-throw",
        "--pairs",
        "3",
        "--out",
        str(labels),
        "--no-pictures",
        input="faster\n",
    )
    assert rerun.returncode == 0
    assert [r["pair"] for r in label_lines(labels)] == [0, 1, 2]


def test_a_label_cut_short_by_a_crash_is_dropped_with_a_warning(tmp_path, cli):
    labels = tmp_path / "labels.jsonl"
    assert (
        cli(
            "label",
            "ball-throw",
            "--pairs",
            "2",
            "--out",
            str(labels),
            "--no-pictures",
            input="higher\n",
        ).returncode
        == 1
    )
    whole = labels.read_bytes()
    labels.write_bytes(whole + b'{"phrase": "much low')
    rerun = cli(
        "label",
        "ball-throw",
        "--pairs",
        "2",
        "--out",
        str(labels),
        "--no-pictures",
        input="lower\n",
    )
    assert rerun.returncode == 0
    assert "dropped a partially written last line" in rerun.stderr
    assert f"{labels}:3" in rerun.stderr  # after the study record and the first label
    assert [r["phrase"] for r in label_lines(labels)] == ["higher", "lower"]


def test_simulated_labels_of_a_seed_are_the_pairs_the_experiments_draw(tmp_path, cli):
    labels = tmp_path / "sim.jsonl"
    assert (
        cli(
            "label",
            "ball-throw",
            "--simulated",
            "--pairs",
            "10",
            "--seed",
            "3",
            "--out",
            str(labels),
        ).returncode
        == 0
    )
    task = get_task("ball-throw")
    expected = generate_pairs(task, 10, rng=np.random.default_rng(3))
    records = label_lines(labels)
    assert [(r["phrase"], tuple(r["tau"]), tuple(r["tau_prime"])) for r in records] == [
        (p.phrase, p.tau, p.tau_prime) for p in expected
    ]
    assert all(r["labeller"] == "simulated (noise 0)" for r in records)


# fit ------------------------------------------------------------------------------------------


def test_fit_on_labels_then_experiment_with_the_model(tmp_path, cli):
    labels, model = tmp_path / "labels.jsonl", tmp_path / "model.json"
    assert (
        cli("label", "ball-throw", "--simulated", "--pairs", "30", "--out", str(labels)).returncode
        == 0
    )
    fit = cli(
        "fit", "ball-throw", "--labels", str(labels), "--regressor", "svr", "--out", str(model)
    )
    assert fit.returncode == 0, fit.stderr
    assert "on 30 labelled pairs" in fit.stdout and "held-out" in fit.stdout
    run = cli(
        "experiment",
        "ball-throw",
        "--model",
        str(model),
        "--trials",
        "3",
        "--methods",
        "asg",
        "--noise",
        "0",
        "--no-plots",
        "--out",
        str(tmp_path / "x"),
    )
    assert run.returncode == 0, run.stderr
    results = json.loads((tmp_path / "x" / "results.json").read_text())
    assert results["model"] == str(model) and results["trials"] == 3
    assert "asg" in results["methods"]
    run = cli(
        "experiment",
        "ball-throw",
        "--labels",
        str(labels),
        "--trials",
        "2",
        "--methods",
        "asg",
        "--noise",
        "0",
        "--no-plots",
        "--out",
        str(tmp_path / "y"),
    )
    assert run.returncode == 0, run.stderr
    assert json.loads((tmp_path / "y" / "results.json").read_text())["labels"] == str(labels)


def test_fit_refuses_labels_of_another_grammar_and_malformed_lines(tmp_path, cli):
    foreign = tmp_path / "fetch.jsonl"
    foreign.write_text(
        json.dumps(
            {
                "phrase": "to the left",
                "tau": [1.3, 0.7],
                "tau_prime": [1.2, 0.8],
                "grammar": "fetch-slide",
                "axes": ["vertical", "lateral"],
            }
        )
        + "\n"
    )
    result = cli("fit", "ball-throw", "--labels", str(foreign), "--out", str(tmp_path / "m"))
    assert result.returncode == 2 and "Traceback" not in result.stderr
    assert f"{foreign}:1" in result.stderr and "axes" in result.stderr
    assert not (tmp_path / "m").exists()
    resumed = cli("label", "ball-throw", "--pairs", "1", "--out", str(foreign))
    assert resumed.returncode == 2 and f"{foreign}:1" in resumed.stderr

    broken = tmp_path / "broken.jsonl"
    broken.write_text('{"phrase": "higher"}\n{not json\n{"phrase": "lower"}\n')
    result = cli("fit", "ball-throw", "--labels", str(broken), "--out", str(tmp_path / "m"))
    assert result.returncode == 2 and f"{broken}:1" in result.stderr


# the journal ----------------------------------------------------------------------------------


def test_the_journal_keeps_comments_and_refuses_a_corrupt_middle_line(tmp_path):
    journal = JsonLinesJournal(tmp_path / "j.jsonl")
    journal.append({"a": 1})
    journal.append({"same": True}, comment=True)
    with open(journal.path, "a") as handle:
        handle.write("# a note in words\n")
    entries, warnings = journal.recover()
    assert [(e.record, e.comment) for e in entries] == [
        ({"a": 1}, False),
        ({"same": True}, True),
        ({}, True),
    ]
    assert warnings == []
    with open(journal.path, "a") as handle:
        handle.write('{"a": 2}')  # complete, only the newline missing
    entries, warnings = journal.recover()
    assert entries[-1].record == {"a": 2} and "missing final newline" in warnings[0]
    assert journal.path.read_text().endswith('{"a": 2}\n')
    with open(journal.path, "a") as handle:
        handle.write('oops\n{"a": 3}\n')
    before = journal.path.read_bytes()
    with pytest.raises(JournalError, match=r"j\.jsonl:5"):
        journal.recover()
    assert journal.path.read_bytes() == before


# pictures -------------------------------------------------------------------------------------


def test_a_drawn_throw_is_the_flight_that_meets_the_wall_where_and_when_it_hit(tmp_path):
    from adverbs.skills.ball_throw.physics import trajectory
    from adverbs.skills.ball_throw.render import flight, render_execution, render_pair
    from adverbs.skills.ball_throw.skill import launch_velocity

    for hit in ([1.0, -15.0], [2.5, 3.0], [4.0, 15.0]):
        s, x, h = flight(*hit)
        assert (s[-1], x[-1]) == (hit[0], 1.0) and h[-1] == pytest.approx(hit[1], abs=1e-12)
        simulated = trajectory(launch_velocity(hit), samples=len(s))
        assert np.allclose(np.stack([x, h], axis=1), simulated, atol=1e-9)
    one = render_execution([2.0, 3.0], [3.1, -5.0], tmp_path / "one.png", title="execution 0")
    two = render_pair([2.0, 3.0], [1.3, 10.0], tmp_path / "pair.png")
    for picture in (one, two):
        assert picture.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["one.png", "pair.png"]


# the REPL -------------------------------------------------------------------------------------


def test_repl_apply_shows_the_step_a_saved_grounding_gives(tmp_path, cli):
    from adverbs.grounding.estimator import load_grounding

    labels, model = tmp_path / "labels.jsonl", tmp_path / "model.json"
    assert (
        cli("label", "ball-throw", "--simulated", "--pairs", "30", "--out", str(labels)).returncode
        == 0
    )
    assert (
        cli(
            "fit", "ball-throw", "--labels", str(labels), "--regressor", "svr", "--out", str(model)
        ).returncode
        == 0
    )
    lines = (
        ":apply much higher at 2.5, 0\n:apply a little fastr at 2 0\n"
        ":apply higher at 9 0\n:load fetch-slide\n:apply higher at 1.3 0.7\n"
    )
    run = cli("repl", "-g", "ball-throw", "--model", str(model), input=lines)
    assert run.returncode == 0, run.stderr
    answers = run.stdout.splitlines()
    step = load_grounding(model).step([2.5, 0.0], load_grammar("ball-throw").embed("much higher"))
    assert answers[0] == (
        f"3·higher at τ = [2.5, 0]: δτ = [{step[0]:+.4g}, {step[1]:+.4g}], "
        f"τ' = [{2.5 + step[0]:.4g}, {step[1]:.4g}]"
    )
    assert step[1] > 0
    assert "unknown word 'fastr'" in run.stdout and "lies outside [1, 4]" in run.stdout
    assert "fitted for the axes speed, height" in answers[-1]
    wrong = cli("repl", "-g", "fetch-slide", "--model", str(model))
    assert wrong.returncode == 2 and "fitted for the grammar 'ball-throw'" in wrong.stderr


def test_a_note_added_to_a_label_file_decides_nothing_on_a_rerun(tmp_path, cli):
    labels = tmp_path / "labels.jsonl"
    assert (
        cli(
            "label",
            "ball-throw",
            "--pairs",
            "3",
            "--out",
            str(labels),
            "--seed",
            "5",
            "--order",
            "seed",
            "--no-pictures",
            input="higher\nsame\n",
        ).returncode
        == 1
    )
    with open(labels, "a") as handle:
        handle.write('{"kind": "note", "pair": 40, "note": "skip this one"}\n')
        handle.write('{"kind": "note", "pair": 2, "note": "looked odd"}\n')
        handle.write('{"kind": "remark", "pair": 3, "same": "maybe"}\n')
    rerun = cli(
        "label",
        "ball-throw",
        "--pairs",
        "3",
        "--out",
        str(labels),
        "--seed",
        "5",
        "--no-pictures",
        input="lower\nmuch faster\n",
    )
    assert rerun.returncode == 0, rerun.stderr
    assert "resuming" in rerun.stdout and "holds 3 labels" in rerun.stdout
    records = label_lines(labels)
    assert [(r["pair"], r["phrase"]) for r in records] == [
        (0, "higher"),
        (2, "lower"),
        (3, "much faster"),
    ]
    assert '{"kind": "note", "pair": 40, "note": "skip this one"}' in labels.read_text()


def test_a_failing_describe_is_reported_once_and_the_numbers_stand_in(tmp_path, monkeypatch):
    import adverbs.skills.ball_throw.render as render
    from adverbs.skills.core.protocols import Outcome
    from adverbs.skills.human.pictures import Pictures, format_point

    def refuses(values):
        raise ValueError(f"cannot describe {len(values)} values")

    monkeypatch.setattr(render, "describe", refuses)
    monkeypatch.setattr(render, "describe_target", refuses)
    space = get_task("ball-throw").task_space
    stderr = io.StringIO()
    drawer = Pictures(get_task("ball-throw"), tmp_path, enabled=False, stderr=stderr)
    outcome = Outcome(np.array([2.0, 3.0]), np.array([2.0, 3.0]))
    assert drawer.describe(outcome) == format_point([2.0, 3.0], space)
    assert drawer.describe(outcome) == format_point([2.0, 3.0], space)
    assert drawer.describe_target(np.array([3.0, 1.0])) == format_point([3.0, 1.0], space)
    notes = stderr.getvalue().splitlines()
    assert notes == [
        "note: the ball-throw renderer's describe failed (ValueError: cannot describe 2 "
        "values); going on with the task-space numbers",
        "note: the ball-throw renderer's describe_target failed (ValueError: cannot "
        "describe 2 values); going on with the task-space numbers",
    ]


def test_the_help_leaves_out_an_example_the_grammar_cannot_say():
    from adverbs import RealiseError
    from adverbs.skills.human.answers import example_phrases

    class NoSmallDegree:
        axes = ("speed", "height")

        def realise(self, raw):
            if 1 in [abs(v) for v in raw]:
                raise RealiseError("the grammar has no degree word of scale 1/2")
            return "slower"

    assert example_phrases(NoSmallDegree()) == ["slower"]
    grammar = load_grammar("ball-throw")
    assert [grammar.parse(e).raw for e in example_phrases(grammar)] == [(1, 3), (-2, 0)]


@pytest.fixture(scope="module")
def ball_throw_grounding():
    from adverbs.skills.labels.labelled import fit_grounding

    task = get_task("ball-throw")
    grammar = load_grammar("ball-throw")
    pairs = generate_pairs(task, 30, rng=np.random.default_rng(0))
    return task, grammar, fit_grounding(pairs, grammar, task.task_space, "svr", random_state=0)


def _taught(tmp_path, task, grammar, grounding, lines, update):
    from adverbs.console.lines import LineReader
    from adverbs.skills.human.teach import teach

    reader = LineReader(
        stdin=io.StringIO("".join(line + "\n" for line in lines)), stdout=io.StringIO()
    )
    return teach(
        task,
        grammar,
        grounding,
        tmp_path / update,
        None,
        np.array([2.5, 0.0]),
        reader,
        pictures=False,
        stdout=io.StringIO(),
        stderr=io.StringIO(),
        update=update,
    )


def test_teach_steps_as_the_adverb_search_it_is_given(tmp_path, ball_throw_grounding):
    """The paper's update moves by Λ(l, τ); the halving update, after "much higher" then
    "a little lower" (the height's sign flipped), moves by half of Λ along the height."""
    task, grammar, grounding = ball_throw_grounding
    lines = ["much higher", "a little lower", "good"]
    for update in ("asg", "halving"):
        status, transcript = _taught(tmp_path, task, grammar, grounding, lines, update)
        assert status == "good" and transcript.document["update"] == update
        steps = transcript.steps
        for step in steps[:2]:
            phrase = step["phrases"][-1]
            plain = grounding.step(step["tau"], grammar.embed(phrase["text"]))
            assert phrase["delta_tau"] == pytest.approx(
                plain if update == "asg" or phrase["text"] == "much higher" else 0.5 * plain,
                abs=1e-9,
            )
        assert steps[0]["phrases"][-1]["delta_tau"][1] > 0 > steps[1]["phrases"][-1]["delta_tau"][1]


def test_teach_by_default_reads_every_phrase_as_evidence_about_the_target(
    tmp_path, ball_throw_grounding
):
    """The default update keeps a belief over the target: "much higher" then "a little lower"
    lands between the two executions, never back below the first."""
    task, grammar, grounding = ball_throw_grounding
    status, transcript = _taught(
        tmp_path, task, grammar, grounding, ["much higher", "a little lower", "good"], "posterior"
    )
    assert status == "good" and transcript.document["update"] == "posterior"
    first, second, third = (step["tau"][1] for step in transcript.steps)
    assert first < third < second


def test_fit_refuses_too_few_labels_for_the_regressor_and_saves_nothing(tmp_path, cli):
    labels, model = tmp_path / "two.jsonl", tmp_path / "model.json"
    assert (
        cli("label", "ball-throw", "--simulated", "--pairs", "2", "--out", str(labels)).returncode
        == 0
    )
    fit = cli(
        "fit", "ball-throw", "--labels", str(labels), "--regressor", "knn", "--out", str(model)
    )
    assert fit.returncode == 2 and "Traceback" not in fit.stderr
    assert "knn regressor" in fit.stderr and "at least 3 tuples; got 2" in fit.stderr
    assert not model.exists() and "fitted a" not in fit.stdout


def test_teach_with_a_model_that_cannot_predict_fails_cleanly_and_closes_the_transcript(
    tmp_path, cli, ball_throw_grounding, monkeypatch
):
    from adverbs.grounding.estimator import AdverbGrounding
    from adverbs.skills.labels.labelled import training_arrays

    task, grammar, _ = ball_throw_grounding
    X, y = training_arrays(generate_pairs(task, 5, rng=np.random.default_rng(1)), grammar)
    broken = AdverbGrounding(
        "knn",
        low=task.task_space.low,
        high=task.task_space.high,
        axes=grammar.axes,
        grammar=grammar.name,
    ).fit(X, y)
    broken.model_.regressor_[-1].n_neighbors = 6  # a regressor that stops predicting after fit
    # No model file can hold it (loading fits the recipe again, and fit checks the regressor),
    # so it reaches teach as a loaded grounding.
    model = tmp_path / "broken.model"
    monkeypatch.setattr(
        "adverbs.grounding.estimator.load_grounding", lambda path, grammar=None: broken
    )
    out = tmp_path / "session"
    # The paper's update asks the grounding for every step (the default update reads only its
    # pairs).
    run = cli(
        "teach",
        "ball-throw",
        "--model",
        str(model),
        "--no-pictures",
        "--no-target",
        "--update",
        "asg",
        "--out",
        str(out),
        input="much higher\n",
    )
    assert run.returncode == 2 and "Traceback" not in run.stderr
    assert "knn regressor fitted on 5 tuples cannot predict" in run.stderr
    transcript = read_transcript(out)
    assert transcript["status"] == "failed"
    assert transcript["steps"][0]["verdict"] == "failed"
