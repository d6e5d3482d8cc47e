"""``adverbs agreement``: label files of the same pairs compared pair by pair."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from adverbs import load_grammar
from adverbs.skills.human.agreement import agreement_report, format_agreement
from adverbs.skills.human.label import pair_sequence
from adverbs.skills.labels.labelled import LabelFileError
from adverbs.skills.tasks.registry import get_task

TASK = get_task("ball-throw")
GRAMMAR = load_grammar(TASK.grammar)

# pair: (reference's answer, other's answer); None is "same", a missing key no answer at all.
REFERENCE = {
    0: "a little faster",
    1: "much higher",
    2: "slower and a little lower",
    3: "faster",
    4: "lower",
    5: None,
}
OTHER = {0: "faster", 1: "higher", 2: None, 3: "slower", 4: "a little lower", 5: None, 6: "higher"}


def pairs_of(seed: int, count: int) -> list[tuple[list[float], list[float]]]:
    drawn = []
    for index, tau, tau_prime in pair_sequence(TASK.task_space, seed):
        if index == count:
            return drawn
        drawn.append(([float(v) for v in tau], [float(v) for v in tau_prime]))


def write_labels(
    path: Path, answers: dict[int, str | None], seed: int = 0, who: str = "P", **override
) -> Path:
    """A label file as ``adverbs label`` writes it, one line per answer."""
    drawn = pairs_of(seed, max(answers) + 1)
    lines = []
    for index, phrase in answers.items():
        tau, tau_prime = drawn[index]
        record = {
            "tau": tau,
            "tau_prime": tau_prime,
            "grammar": GRAMMAR.name,
            "axes": list(GRAMMAR.axes),
            "pair": index,
            "seed": seed,
            "labeller": who,
        }
        record.update(override)
        if phrase is None:
            lines.append("# " + json.dumps({**record, "same": True}))
        else:
            delta = [b - a for a, b in zip(tau, tau_prime)]
            lines.append(json.dumps({"phrase": phrase, **record, "delta": delta}))
    path.write_text("".join(line + "\n" for line in lines))
    return path


@pytest.fixture
def cli(capsys):
    from adverbs.cli.main import main

    def run(*args: str):
        try:
            code = main(list(args))
        except SystemExit as exit:
            code = exit.code
        out, err = capsys.readouterr()
        return code, out, err

    return run


def test_figures_match_a_hand_computed_case(tmp_path):
    """Speed levels (reference vs other) over pairs 0, 1, 3, 4: 1/2, 0/0, 2/-2, 0/0; height:
    0/0, 3/2, 0/0, -2/-1. Kappa by hand: speed (1/2 - 5/16) / (1 - 5/16) = 3/11,
    height (1/2 - 1/4) / (1 - 1/4) = 1/3."""
    reference = write_labels(tmp_path / "ref.jsonl", REFERENCE, who="sim")
    other = write_labels(tmp_path / "p01.jsonl", OTHER, who="P01")
    report = agreement_report(TASK, GRAMMAR, [reference, other])
    assert report["seed"] == 0 and report["axes"] == ["speed", "height"]
    assert report["reference"] == {
        "path": str(reference),
        "labeller": "sim",
        "labels": 5,
        "same": 1,
        "self": None,
    }
    (figures,) = report["files"]
    counts = (
        "labels",
        "same",
        "common",
        "compared",
        "same_here_only",
        "same_reference_only",
        "same_both",
        "only_here",
        "only_reference",
    )
    assert [figures[k] for k in counts] == [5, 2, 6, 4, 1, 0, 1, 1, 0]
    speed, height = figures["axes"]["speed"], figures["axes"]["height"]
    assert [speed[k]["agree"] for k in ("sign", "exact", "within_one")] == [3, 2, 3]
    assert [height[k]["agree"] for k in ("sign", "exact", "within_one")] == [4, 2, 4]
    assert speed["sign"]["fraction"] == 0.75
    assert speed["kappa"] == pytest.approx(3 / 11)
    assert height["kappa"] == pytest.approx(1 / 3)
    assert [p["pair"] for p in figures["pairs"]] == [0, 1, 3, 4]
    assert figures["pairs"][2] == {
        "pair": 3,
        "phrase": "slower",
        "reference_phrase": "faster",
        "levels": [-2, 0],
        "reference_levels": [2, 0],
    }
    text = format_agreement(report)
    assert "pairs in common: 6, 4 with a phrase on both sides" in text
    assert "speed   3/4 (75%)   2/4 (50%)   3/4 (75%)   0.27" in text
    assert "height  4/4 (100%)  2/4 (50%)   4/4 (100%)  0.33" in text


def test_the_command_prints_text_and_json_and_takes_another_reference(tmp_path, cli):
    reference = write_labels(tmp_path / "ref.jsonl", REFERENCE)
    other = write_labels(tmp_path / "p01.jsonl", OTHER)
    code, out, err = cli("agreement", "ball-throw", str(reference), str(other))
    assert code == 0, err
    assert f"{other} (P):" in out and "0.27" in out
    code, out, err = cli(
        "agreement", "ball-throw", str(reference), str(other), "--reference", str(other), "--json"
    )
    assert code == 0, err
    report = json.loads(out)
    assert report["reference"]["path"] == str(other)
    assert [f["path"] for f in report["files"]] == [str(reference)]
    assert report["files"][0]["same_reference_only"] == 1
    assert report["files"][0]["axes"]["speed"]["kappa"] == pytest.approx(3 / 11)


def test_simulated_labels_of_the_same_seed_agree_fully(tmp_path, cli):
    for name in ("a", "b"):
        code, _, err = cli(
            "label",
            "ball-throw",
            "--simulated",
            "--pairs",
            "6",
            "--seed",
            "2",
            "--out",
            str(tmp_path / f"{name}.jsonl"),
            "--no-pictures",
        )
        assert code == 0, err
    code, out, err = cli(
        "agreement", "ball-throw", str(tmp_path / "a.jsonl"), str(tmp_path / "b.jsonl"), "--json"
    )
    assert code == 0, err
    (figures,) = json.loads(out)["files"]
    assert figures["compared"] == 6 and figures["common"] == 6 + figures["same_both"]
    for axis in ("speed", "height"):
        assert figures["axes"][axis]["exact"]["fraction"] == 1.0
        assert figures["axes"][axis]["kappa"] in (1.0, None)


def test_a_file_of_another_grammar_is_refused_naming_file_and_line(tmp_path, cli):
    reference = write_labels(tmp_path / "ref.jsonl", REFERENCE)
    foreign = tmp_path / "fetch.jsonl"
    foreign.write_text(
        json.dumps(
            {
                "phrase": "higher",
                "tau": [0.1, 0.2],
                "tau_prime": [0.2, 0.3],
                "grammar": "fetch-slide",
                "axes": ["vertical", "horizontal"],
                "pair": 0,
                "seed": 0,
            }
        )
        + "\n"
    )
    code, out, err = cli("agreement", "ball-throw", str(reference), str(foreign))
    assert code == 2 and out == ""
    assert f"{foreign}:1:" in err and "fetch-slide" in err and "Traceback" not in err
    renamed = write_labels(tmp_path / "renamed.jsonl", {0: "faster"}, grammar="ball-throw-2")
    with pytest.raises(LabelFileError, match=r"renamed.jsonl:1: labelled with the 'ball-throw-2'"):
        agreement_report(TASK, GRAMMAR, [reference, renamed])


def test_files_of_another_seed_or_other_pairs_are_refused(tmp_path):
    reference = write_labels(tmp_path / "ref.jsonl", REFERENCE)
    seed1 = write_labels(tmp_path / "seed1.jsonl", {0: "faster", 1: None}, seed=1)
    with pytest.raises(
        LabelFileError,
        match=r"seed1.jsonl:1: labelled on the pairs of seed 1, "
        r"but the reference .*ref.jsonl has seed 0",
    ):
        agreement_report(TASK, GRAMMAR, [reference, seed1])
    moved = write_labels(tmp_path / "moved.jsonl", {0: "faster", 1: "slower"})
    lines = moved.read_text().splitlines()
    record = json.loads(lines[1])
    record["pair"] = 2
    moved.write_text(lines[0] + "\n" + json.dumps(record) + "\n")
    with pytest.raises(LabelFileError, match=r"moved.jsonl:2: pair 2 is not the pair seed 0 draws"):
        agreement_report(TASK, GRAMMAR, [reference, moved])


def test_malformed_files_are_refused_and_left_unchanged(tmp_path, cli):
    reference = write_labels(tmp_path / "ref.jsonl", REFERENCE)
    twice = write_labels(tmp_path / "twice.jsonl", {0: "faster", 1: "slower"})
    first = twice.read_text().splitlines()[0]
    twice.write_text(twice.read_text() + first + "\n")
    with pytest.raises(
        LabelFileError,
        match=r"twice.jsonl:3: pair 0 is answered a second time "
        r"\(first on line 1\)",
    ):
        agreement_report(TASK, GRAMMAR, [reference, twice])
    cut = tmp_path / "cut.jsonl"
    text = reference.read_text()
    cut.write_text(text[: text.rindex("#") + 20])
    before = cut.read_bytes()
    code, _, err = cli("agreement", "ball-throw", str(reference), str(cut))
    assert code == 2 and f"{cut}:6: the last line has no line end" in err
    assert cut.read_bytes() == before
    bad_phrase = write_labels(tmp_path / "bad.jsonl", {0: "fastr"})
    code, _, err = cli("agreement", "ball-throw", str(reference), str(bad_phrase))
    assert code == 2 and f"{bad_phrase}:1: phrase 'fastr'" in err
    code, _, err = cli("agreement", "ball-throw", str(reference))
    assert code == 2 and "give a second file or --reference FILE" in err
