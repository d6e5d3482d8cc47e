"""A labelling study in the terminal: each person's order, repeats, undo, rejected attempts, times,
``--hide-numbers``; and how every reader takes withdrawals and repeats."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from adverbs import load_grammar
from adverbs.skills.human.study import StudyPlan
from adverbs.skills.labels.label_file import (
    LabelFileError,
    pair_at,
    read_label_file,
    read_label_records,
)
from adverbs.skills.labels.labelled import load_labels
from adverbs.skills.tasks.registry import get_task

TASK = get_task("ball-throw")
GRAMMAR = load_grammar(TASK.grammar)


def label(cli, path: Path, *options: str, input: str = ""):
    return cli("label", "ball-throw", "--no-pictures", "--out", str(path), *options, input=input)


def test_each_person_sees_the_pairs_in_an_order_of_their_own_the_same_on_resume(tmp_path, cli):
    phrases = ["higher", "lower", "faster", "slower", "much higher", "a little lower"]
    orders = {}
    for who in ("P01", "P02"):
        path = tmp_path / f"{who}.jsonl"
        code, _, err = label(
            cli, path, "--pairs", "6", "--who", who, input="\n".join(phrases[:2]) + "\n"
        )
        assert code == 1, err
        code, out, err = label(
            cli, path, "--pairs", "6", "--who", who, input="\n".join(phrases[2:]) + "\n"
        )
        assert code == 0 and "resuming" in out, err
        answers = read_label_file(path, GRAMMAR, TASK.task_space)
        orders[who] = [a.pair for a in answers]
        plan = StudyPlan("shuffled", who, 0, 6, 10)
        assert orders[who] == [plan.pair_at_position(i) for i in range(6)]
        assert sorted(orders[who]) == list(range(6))  # the same pairs as everyone's
        assert [a.phrase for a in answers] == phrases
    assert orders["P01"] != orders["P02"]

    code, _, err = label(cli, tmp_path / "P01.jsonl", "--pairs", "8", "--who", "P02")
    assert code == 2 and "the file is 'P01''s" in err and "--who 'P01'" in err
    code, _, err = label(
        cli, tmp_path / "P01.jsonl", "--pairs", "8", "--who", "P01", "--order", "seed"
    )
    assert code == 2 and "the file was begun with --order shuffled" in err


def test_every_kth_label_is_followed_by_a_pair_labelled_before(tmp_path, cli):
    path = tmp_path / "P03.jsonl"
    said = ["higher", "lower", "faster", "much slower", "a little higher", "slower", "lower"]
    code, out, err = label(
        cli,
        path,
        "--pairs",
        "4",
        "--who",
        "P03",
        "--repeat-every",
        "2",
        input="\n".join(said) + "\n",
    )
    assert code == 0, err
    records = read_label_records(path, GRAMMAR, TASK.task_space)
    labelled = [a.pair for a in records.answers]
    # After labels 2 and 4 a repeat; each repeats a pair labelled before, never the last one.
    assert [a.phrase for a in records.answers] == [
        "higher",
        "lower",
        "much slower",
        "a little higher",
    ]
    assert [a.phrase for a in records.repeats] == ["faster", "slower"]
    first, second = (a.pair for a in records.repeats)
    assert first == labelled[0] and second in labelled[:3] and second != first
    history = [(a.pair, a.repeat) for a in records.history]
    assert [repeat for _, repeat in history] == [False, False, True, False, False, True]
    # Repeats are no training data: fit reads the four labels, once each.
    assert len(load_labels(path, GRAMMAR, TASK.task_space)) == 4
    assert records.study == {
        **records.study,
        "order": "shuffled",
        "labeller": "P03",
        "block": 4,
        "repeat_every": 2,
        "seed": 0,
    }

    code, out, _ = cli("agreement", "ball-throw", str(path))
    assert code == 0
    assert "with itself, on 2 pair(s) shown again: 2 with a phrase both times" in out
    code, out, _ = cli("agreement", "ball-throw", str(path), "--json")
    mine = json.loads(out)["reference"]["self"]
    assert mine["repeated"] == 2
    assert {"pair": first, "phrase": "higher", "repeat_phrase": "faster"} in mine["pairs"]


def test_undo_rejected_attempts_times_and_hidden_numbers_in_the_terminal(tmp_path, cli):
    path = tmp_path / "P04.jsonl"
    code, out, err = cli(
        "label",
        "ball-throw",
        "--out",
        str(path),
        "--pairs",
        "2",
        "--who",
        "P04",
        "--order",
        "seed",
        "--hide-numbers",
        input="undo\nmuch hihger\nhigher\nundo\nlower\nsame\nfaster\n",
    )
    assert code == 0, err
    assert f"picture: {tmp_path / 'P04-pictures' / 'pair-000.png'}" in out
    assert "there is no answer to take back yet" in out
    assert "took back your answer 'higher'; that pair is shown again" in out
    assert "hit the wall" not in out and "first:" not in out  # no numbers shown
    records = read_label_records(path, GRAMMAR, TASK.task_space)
    assert [(a.pair, a.phrase) for a in records.answers] == [(0, "lower"), (1, None), (2, "faster")]
    assert records.withdrawn == 1
    (rejected,) = records.rejected
    assert rejected["phrase"] == "much hihger" and rejected["pair"] == 0
    assert rejected["error"] == {
        "kind": "UnknownWordError",
        "column": 6,
        "message": "unknown word 'hihger'; did you mean 'higher'?",
    }
    assert all(isinstance(a.seconds, float) and a.seconds >= 0 for a in records.answers)
    assert isinstance(rejected["seconds"], float)


def _line(record: dict, comment: bool = False) -> str:
    return ("# " if comment else "") + json.dumps(record) + "\n"


def _answer(pair: int, phrase: str | None, seed: int = 0, **more) -> tuple[dict, bool]:
    tau, tau_prime = (v.tolist() for v in pair_at(TASK.task_space, seed, pair))
    record = {
        "tau": tau,
        "tau_prime": tau_prime,
        "grammar": "ball-throw",
        "axes": ["speed", "height"],
        "pair": pair,
        "seed": seed,
        **more,
    }
    if phrase is None and not more.get("kind"):
        return {"kind": "same", "same": True, **record}, True
    return {"phrase": phrase, **record}, bool(more.get("kind"))


def test_every_reader_honours_a_withdrawal_and_refuses_one_of_nothing(tmp_path, cli):
    path = tmp_path / "undone.jsonl"
    lines = [
        _answer(0, "much faster"),
        _answer(1, "higher"),
        ({"kind": "withdrawn", "withdraws": "answer", "pair": 0, "seed": 0}, True),
        _answer(0, "much slower"),
        _answer(2, "lower"),
        _answer(3, None),
    ]
    path.write_text("".join(_line(r, c) for r, c in lines))
    answers = read_label_file(path, GRAMMAR, TASK.task_space)
    assert [(a.pair, a.phrase) for a in answers] == [
        (1, "higher"),
        (0, "much slower"),
        (2, "lower"),
        (3, None),
    ]
    assert [p.phrase for p in load_labels(path, GRAMMAR, TASK.task_space)] == [
        "higher",
        "much slower",
        "lower",
    ]
    code, out, err = cli(
        "fit",
        "ball-throw",
        "--labels",
        str(path),
        "--regressor",
        "linear",
        "--out",
        str(tmp_path / "m.model"),
    )
    assert code == 0 and "on 3 labelled pairs" in out, err
    other = tmp_path / "other.jsonl"
    other.write_text(
        "".join(_line(*_answer(i, p)) for i, p in ((0, "slower"), (1, "higher"), (2, "lower")))
    )
    code, out, err = cli("agreement", "ball-throw", str(other), str(path), "--json")
    assert code == 0, err
    assert {p["pair"]: p["phrase"] for p in json.loads(out)["files"][0]["pairs"]} == {
        0: "much slower",
        1: "higher",
        2: "lower",
    }

    # A withdrawal of nothing, or of an answer whose repeat stands, is refused where it is.
    nothing = tmp_path / "nothing.jsonl"
    nothing.write_text(
        _line(*_answer(1, "higher"))
        + _line({"kind": "withdrawn", "withdraws": "answer", "pair": 0, "seed": 0}, True)
    )
    with pytest.raises(
        LabelFileError,
        match=r"nothing.jsonl:2: withdraws the answer of pair 0, "
        r"which has none standing",
    ):
        read_label_file(nothing, GRAMMAR, TASK.task_space)
    repeated = tmp_path / "repeated.jsonl"
    repeated.write_text(
        _line(*_answer(1, "higher"))
        + _line(*_answer(1, "much higher", kind="repeat"))
        + _line({"kind": "withdrawn", "withdraws": "answer", "pair": 1, "seed": 0}, True)
    )
    with pytest.raises(LabelFileError, match=r"repeated.jsonl:3: .*its repeat on line 2 stands"):
        read_label_file(repeated, GRAMMAR, TASK.task_space)
    orphan = tmp_path / "orphan.jsonl"
    orphan.write_text(_line(*_answer(4, "lower", kind="repeat")))
    with pytest.raises(
        LabelFileError,
        match=r"orphan.jsonl:1: a repeat of pair 4, which has "
        r"no answer before it",
    ):
        read_label_file(orphan, GRAMMAR, TASK.task_space)


def test_a_file_begun_before_study_records_goes_on_in_the_seed_order(tmp_path, cli):
    path = tmp_path / "old.jsonl"
    path.write_text(_line(*_answer(0, "higher")) + _line(*_answer(1, None)))
    code, out, err = label(cli, path, "--pairs", "3", "--who", "P05", input="lower\nfaster\n")
    assert code == 0 and "resuming" in out, err
    records = read_label_records(path, GRAMMAR, TASK.task_space)
    assert [a.pair for a in records.answers] == [0, 1, 2, 3] and records.study is None
    code, _, err = label(cli, path, "--pairs", "4", "--order", "shuffled")
    assert code == 2 and "the file was begun with --order seed" in err


def test_agreement_as_csv_one_row_per_file_comparison_and_axis(tmp_path, cli):
    reference, mine = tmp_path / "ref.jsonl", tmp_path / "=cmd.jsonl"
    reference.write_text(
        "".join(_line(*_answer(i, p)) for i, p in ((0, "faster"), (1, "higher"), (2, "lower")))
    )
    mine.write_text(
        "".join(
            _line(*_answer(i, p, labeller="@P06"))
            for i, p in ((0, "a little faster"), (1, "higher"), (2, "lower and slower"))
        )
        + _line(*_answer(1, "much higher", kind="repeat"))
    )
    code, out, err = cli("agreement", "ball-throw", str(reference), str(mine), "--csv")
    assert code == 0, err
    rows = out.splitlines()
    assert rows[0] == (
        "file,labeller,compared_with,axis,pairs,sign,sign_fraction,same_level,"
        "same_level_fraction,within_one,within_one_fraction,kappa"
    )
    # speed levels 1, 0, -2 against 2, 0, 0: kappa (1/3 - 2/9) / (1 - 2/9) = 1/7
    assert rows[1] == (
        f"{mine},'@P06,{reference},speed,3,2,0.666667,1,0.333333,2,0.666667,0.142857"
    )
    assert rows[2].startswith(f"{mine},'@P06,{reference},height,3,3,1,3,1,3,1,")
    assert rows[3] == f"{mine},'@P06,itself,speed,1,1,1,1,1,1,1,"
    assert len(rows) == 5
    code, _, err = cli("agreement", "ball-throw", str(reference), str(mine), "--csv", "--json")
    assert code == 2 and "not allowed with argument" in err


def test_teach_with_hidden_numbers_shows_the_pictures_only(tmp_path, cli):
    out = tmp_path / "session"
    code, said, err = cli(
        "teach",
        "ball-throw",
        "--seed",
        "3",
        "--out",
        str(out),
        "--hide-numbers",
        input="much higher\ngood\n",
    )
    assert code == 0, err
    assert "execution 0\n" in said and "execution 1\n" in said
    assert f"picture: {out / 'step-01.png'}" in said
    assert "hit the wall" not in said and "δτ" not in said and "target:" not in said
    assert "  3·higher\n" in said  # the reading, without the step in numbers
    code, _, err = cli(
        "teach", "ball-throw", "--out", str(tmp_path / "x"), "--hide-numbers", "--no-pictures"
    )
    assert code == 2 and "leave nothing to judge by" in err


@pytest.mark.parametrize(
    "options, message",
    [
        (["--study", "s"], "--study serves a web page: add --web"),
        (["--web", "--study", "s", "--out", "f.jsonl"], "give neither --out nor --who"),
        ([], "give the label file: --out FILE (or --web --study DIR)"),
        (["--out", "f.jsonl", "--port", "8000"], "--port applies to --web only"),
        (["--out", "f.jsonl", "--web", "--simulated"], "--simulated labels without a page"),
        (
            ["--out", "f.jsonl", "--web", "--port", "70000"],
            "a port is a whole number from 0 to 65535",
        ),
    ],
)
def test_label_refuses_options_that_do_not_go_together(
    tmp_path, cli, monkeypatch, options, message
):
    monkeypatch.chdir(tmp_path)
    code, _, err = cli("label", "ball-throw", "--pairs", "3", *options)
    assert code == 2 and message in err, err
    assert not list(tmp_path.iterdir())  # nothing written
