"""Every label file ``adverbs label`` writes is JSON Lines: ``pandas.read_json(lines=True)``,
``json.loads`` of each line and ``adverbs.read_labels`` load it. Files of the older format,
whose records other than labelled pairs were ``#`` lines, still load, and labelling going on in
one keeps its format."""

from __future__ import annotations

import json
from pathlib import Path

import pandas
import pytest

import adverbs
from adverbs import load_grammar
from adverbs.skills.labels import frames
from adverbs.skills.labels.convert import convert_label_file, label_records
from adverbs.skills.labels.label_file import LabelFileError, pair_at, read_label_records
from adverbs.skills.storage.file_kinds import file_kind
from adverbs.skills.tasks.registry import get_task

TASK = get_task("ball-throw")
GRAMMAR = load_grammar(TASK.grammar)


def loads_everywhere(path: Path) -> tuple[list[dict], pandas.DataFrame]:
    """The file's records by json.loads line by line, and by pandas; both must agree."""
    data = path.read_bytes()
    assert data.endswith(b"\n")
    records = [json.loads(line) for line in data.split(b"\n")[:-1]]
    assert records and all(isinstance(record, dict) for record in records)
    frame = pandas.read_json(path, lines=True)
    assert len(frame) == len(records)
    return records, frame


def label(cli, path: Path, *options: str, input: str = ""):
    return cli("label", "ball-throw", "--no-pictures", "--out", str(path), *options, input=input)


def test_a_simulated_person_s_file_loads_with_pandas_and_read_labels(tmp_path, cli):
    path = tmp_path / "sim.jsonl"
    code, _, err = label(cli, path, "--simulated", "--pairs", "12")
    assert code == 0, err
    records, frame = loads_everywhere(path)
    standing = adverbs.read_labels(path)
    assert list(standing.columns) == list(frames.ANSWER_COLUMNS)
    assert standing["phrase"].notna().sum() == 12
    assert (standing["same"] == standing["phrase"].isna()).all()
    # The labelled pairs are the records without a kind, as hand-written ones are.
    pairs = [r for r in records if "kind" not in r]
    assert [r["phrase"] for r in pairs] == list(standing["phrase"].dropna())
    assert standing["delta"].iloc[0] == pytest.approx(
        [b - a for a, b in zip(pairs[0]["tau"], pairs[0]["tau_prime"])]
    )
    assert file_kind(path).name == "labels"


PERSON = "\n".join(
    [
        "much higher",  # pair 1
        "fastr",  # rejected: nothing written but the attempt
        "",  # "same" for pair 2
        "undo",  # takes the "same" back: pair 2 is shown again
        "a little faster",  # pair 2
        "lower",  # pair 3, then a repeat is due
        "higher",  # the repeat
        "slower",  # pair 4
    ]
)


def test_a_person_s_file_with_a_plan_undo_same_and_rejections_is_json_lines(tmp_path, cli):
    path = tmp_path / "P01.jsonl"
    code, _, err = label(
        cli,
        path,
        "--pairs",
        "4",
        "--who",
        "P01",
        "--order",
        "shuffled",
        "--repeat-every",
        "3",
        input=PERSON + "\n",
    )
    assert code == 0, err
    records, frame = loads_everywhere(path)
    assert records[0]["kind"] == "study" and records[0]["labeller"] == "P01"
    kinds = [record.get("kind") for record in records]
    assert {"study", "rejected", "same", "withdrawn", "repeat"} <= set(kinds)
    assert not path.read_text().startswith("#") and "\n#" not in path.read_text()
    # A naive reader sees every record; the standing answers are what read_labels gives.
    assert len(frame) == len(records) > 4
    standing = adverbs.read_labels(path, GRAMMAR, TASK.task_space)
    assert list(standing["phrase"]) == ["much higher", "a little faster", "lower", "slower"]
    assert not standing["same"].any()
    every = adverbs.read_labels(path, all_records=True)
    assert list(every["kind"]) == [kind or "label" for kind in kinds]
    assert list(every["line"]) == list(range(1, len(records) + 1))


def _to_older_format(new: Path, old: Path) -> None:
    """The file as the older writer wrote it: every record but a labelled pair a '#' line."""
    lines = []
    for line in new.read_text().splitlines():
        record = json.loads(line)
        lines.append(("# " if "kind" in record else "") + line)
    old.write_text("\n".join(lines) + "\n")


def test_a_file_of_the_older_format_reads_alike_and_keeps_its_format_on_resume(tmp_path, cli):
    new = tmp_path / "new.jsonl"
    code, _, err = label(
        cli,
        new,
        "--pairs",
        "4",
        "--who",
        "P01",
        "--order",
        "shuffled",
        "--repeat-every",
        "3",
        input=PERSON + "\n",
    )
    assert code == 0, err
    old = tmp_path / "old.jsonl"
    _to_older_format(new, old)
    with pytest.raises(ValueError):
        pandas.read_json(old, lines=True)
    read_new = read_label_records(new, GRAMMAR, TASK.task_space)
    read_old = read_label_records(old, GRAMMAR, TASK.task_space)
    assert read_old.answers == read_new.answers and read_old.repeats == read_new.repeats
    assert read_old.study == read_new.study and read_old.withdrawn == read_new.withdrawn
    assert read_old.commented and not read_new.commented
    assert file_kind(old).name == "labels"
    pandas.testing.assert_frame_equal(adverbs.read_labels(old), adverbs.read_labels(new))

    before = old.read_text()
    code, _, err = label(
        cli, old, "--pairs", "6", "--who", "P01", input="same\nhigher\nlower\nfaster\n"
    )
    assert code == 0, err
    assert "older format" in err and "keeps one format" in err
    text = old.read_text()
    assert text.startswith(before)
    for line in text[len(before) :].splitlines():
        record = json.loads(line[2:] if line.startswith("# ") else line)
        # No record of a kind is written as plain JSON into a file of '#' lines.
        assert line.startswith("# ") == ("kind" in record), line
    assert adverbs.read_labels(old)["phrase"].notna().sum() == 6

    copy = tmp_path / "copy.jsonl"
    assert convert_label_file(old, copy) == len(text.splitlines())
    loads_everywhere(copy)
    converted = read_label_records(copy, GRAMMAR, TASK.task_space)
    assert converted.answers == read_label_records(old, GRAMMAR, TASK.task_space).answers
    with pytest.raises(LabelFileError, match="exists already"):
        convert_label_file(old, copy)


def test_the_older_format_s_notes_and_bare_same_records_convert_to_records_of_a_kind(tmp_path):
    tau, tau_prime = pair_at(TASK.task_space, 0, 0)
    pair = {"pair": 0, "seed": 0, "tau": list(tau), "tau_prime": list(tau_prime)}
    old = tmp_path / "old.jsonl"
    old.write_text(
        "# looked at the screen twice\n"
        + "# "
        + json.dumps({"same": True, **pair})
        + "\n"
        + "# "
        + json.dumps({"pair": 3, "note": "looked odd"})
        + "\n"
    )
    assert [
        {k: v for k, v in record.items() if k not in ("tau", "tau_prime")}
        for record in label_records(old)
    ] == [
        {"line": 1, "kind": "note", "text": "looked at the screen twice"},
        {"line": 2, "kind": "same", "same": True, "pair": 0, "seed": 0},
        {"line": 3, "kind": "note", "pair": 3, "note": "looked odd"},
    ]
    copy = tmp_path / "copy.jsonl"
    convert_label_file(old, copy)
    loads_everywhere(copy)
    (same,) = read_label_records(copy, GRAMMAR, TASK.task_space).answers
    assert same.phrase is None and same.pair == 0


def test_a_hand_written_file_loads_once_its_grammar_is_named(tmp_path):
    tau, tau_prime = pair_at(TASK.task_space, 0, 0)
    path = tmp_path / "hand.jsonl"
    path.write_text(
        json.dumps(
            {
                "phrase": "a bit higher",
                "tau": list(tau),
                "tau_prime": list(tau_prime),
                "axes": list(GRAMMAR.axes),
            }
        )
        + "\n"
    )
    with pytest.raises(LabelFileError, match=r"records no grammar: name one"):
        adverbs.read_labels(path)
    frame = adverbs.read_labels(path, "ball-throw")
    assert list(frame["phrase"]) == ["a bit higher"] and frame["pair"].isna().all()


def test_a_malformed_line_is_refused_naming_the_file_and_line(tmp_path):
    path = tmp_path / "bad.jsonl"
    path.write_text('{"kind": "study", "order": "seed"}\n{"phrase": \n')
    with pytest.raises(LabelFileError) as raised:
        adverbs.read_labels(path, all_records=True)
    assert raised.value.line == 2 and str(path) in str(raised.value)


def test_without_pandas_read_labels_names_the_extra(tmp_path, monkeypatch):
    monkeypatch.setattr(frames, "HAVE_PANDAS", False)
    with pytest.raises(ImportError, match=r"pip install 'adverbs\[pandas\]'"):
        adverbs.read_labels(tmp_path / "any.jsonl")


def test_fit_experiment_and_agreement_read_a_file_of_the_older_format_as_its_copy(tmp_path, cli):
    new = tmp_path / "new.jsonl"
    assert (
        cli("label", "ball-throw", "--simulated", "--pairs", "30", "--out", str(new)).returncode
        == 0
    )
    old = tmp_path / "old.jsonl"
    _to_older_format(new, old)
    assert old.read_text() != new.read_text()  # a "same" answer at least is a '#' line
    trained = {}
    for path in (new, old):
        model = tmp_path / f"{path.stem}.model.json"
        done = cli("fit", "ball-throw", "--labels", str(path), "--out", str(model))
        assert done.returncode == 0, done.stderr
        trained[path.stem] = json.loads(model.read_text())["training"]
    assert trained["old"] == trained["new"]
    done = cli(
        "experiment",
        "ball-throw",
        "--trials",
        "1",
        "--noise",
        "0",
        "--methods",
        "asg",
        "--labels",
        str(old),
        "--out",
        str(tmp_path / "run"),
        "--no-plots",
    )
    assert done.returncode == 0, done.stderr
    done = cli("agreement", "ball-throw", str(new), str(old), "--json")
    assert done.returncode == 0, done.stderr
    assert "30 labels" in cli("agreement", "ball-throw", str(new), str(old)).stdout


def test_what_the_web_page_and_a_study_server_write_through_the_session_is_json_lines(tmp_path):
    from adverbs.skills.human.label_session import LabelSession

    path = tmp_path / "web.jsonl"
    with LabelSession.open(
        path, GRAMMAR, TASK.task_space, 0, who="W01", order="shuffled", repeat_every=2
    ) as session:
        session.answer(session.show(), "higher")
        session.reject(session.show(), "fastr", {"kind": "UnknownWordError", "column": 1})
        session.answer(session.show(), None)
        assert session.undo() is not None
        session.answer(session.show(), "a little slower")
        session.answer(session.show(), "much lower")  # the repeat due after two labels
        session.add_comment("remark", None, text="the screen flickered")
    records, _ = loads_everywhere(path)
    assert [record.get("kind") for record in records] == [
        "study",
        None,
        "rejected",
        "same",
        "withdrawn",
        None,
        "repeat",
        "remark",
    ]
    assert list(adverbs.read_labels(path)["phrase"]) == ["higher", "a little slower"]
