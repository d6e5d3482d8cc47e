"""Output paths never destroy data silently: a file of another kind is refused, an existing
model is kept unless --force, a second teaching session into one folder continues the first or
is refused, and a file keeps the permissions of the one it replaces."""

from __future__ import annotations

import json
import os
import stat
from pathlib import Path

import pytest

from adverbs.io.atomic import write_text
from adverbs.skills.human.transcript import read_transcript


@pytest.fixture
def labels(tmp_path, cli) -> Path:
    path = tmp_path / "P01.jsonl"
    code, _, err = cli("label", "ball-throw", "--simulated", "--pairs", "12", "--out", str(path))
    assert code == 0, err
    return path


# fit --out ------------------------------------------------------------------------------------


def test_fit_out_onto_its_own_labels_or_any_label_file_loses_nothing(tmp_path, cli, labels):
    before = labels.read_bytes()
    code, out, err = cli("fit", "ball-throw", "--labels", str(labels), "--out", str(labels))
    assert code == 2 and "fitted" not in out
    assert f"--out {labels}: this is a label file" in err and "choose another --out" in err
    other = tmp_path / "other.jsonl"
    other.write_bytes(before)
    code, _, err = cli("fit", "ball-throw", "--labels", str(labels), "--out", str(other), "--force")
    assert code == 2 and "this is a label file" in err
    assert labels.read_bytes() == before and other.read_bytes() == before


def test_an_existing_model_is_kept_unless_force(tmp_path, cli, labels):
    model = tmp_path / "P01.model"
    assert (
        cli(
            "fit",
            "ball-throw",
            "--labels",
            str(labels),
            "--regressor",
            "linear",
            "--out",
            str(model),
        )[0]
        == 0
    )
    first = model.read_bytes()
    code, _, err = cli(
        "fit", "ball-throw", "--labels", str(labels), "--regressor", "svr", "--out", str(model)
    )
    assert code == 2 and "a model file written by 'adverbs fit' is there already" in err
    assert "--force" in err and model.read_bytes() == first
    code, _, err = cli(
        "fit",
        "ball-throw",
        "--labels",
        str(labels),
        "--regressor",
        "svr",
        "--out",
        str(model),
        "--force",
    )
    assert code == 0, err
    assert json.loads(model.read_text())["regressor"]["name"] == "svr"


def test_build_skill_out_onto_a_label_file_is_refused(tmp_path, cli, labels):
    before = labels.read_bytes()
    code, _, err = cli(
        "build-skill",
        "fetch-slide",
        "--goals",
        "4",
        "--budget",
        "40",
        "--out",
        str(labels),
        "--checkpoint",
        str(tmp_path / "c.jsonl"),
    )
    assert code == 2 and f"--out {labels}: this is a label file" in err
    assert labels.read_bytes() == before and not (tmp_path / "c.jsonl").exists()
    code, _, err = cli(
        "build-skill",
        "fetch-slide",
        "--goals",
        "4",
        "--budget",
        "40",
        "--out",
        str(tmp_path / "s.npz"),
        "--checkpoint",
        str(labels),
    )
    assert code == 2 and f"--checkpoint {labels}: this is a label file" in err
    assert labels.read_bytes() == before


# Permissions ----------------------------------------------------------------------------------


@pytest.fixture
def umask():
    previous = os.umask(0o022)

    def set_to(mask: int) -> None:
        os.umask(mask)

    yield set_to
    os.umask(previous)


def mode(path: Path) -> int:
    return stat.S_IMODE(path.stat().st_mode)


def test_a_replaced_file_keeps_its_mode_and_a_new_one_gets_the_umasks(tmp_path, umask, cli, labels):
    umask(0o022)
    fresh = tmp_path / "fresh.json"
    write_text(fresh, "{}\n")
    assert mode(fresh) == 0o644
    umask(0o077)
    private = tmp_path / "private.json"
    write_text(private, "{}\n")
    assert mode(private) == 0o600
    write_text(fresh, '{"again": true}\n')  # replaced under another umask: keeps 0644
    assert mode(fresh) == 0o644
    shared = tmp_path / "shared.model"
    assert (
        cli(
            "fit",
            "ball-throw",
            "--labels",
            str(labels),
            "--regressor",
            "linear",
            "--out",
            str(shared),
        )[0]
        == 0
    )
    assert mode(shared) == 0o600
    shared.chmod(0o664)
    assert (
        cli(
            "fit",
            "ball-throw",
            "--labels",
            str(labels),
            "--regressor",
            "linear",
            "--out",
            str(shared),
            "--force",
        )[0]
        == 0
    )
    assert mode(shared) == 0o664
    umask(0o022)
    label_file = tmp_path / "new.jsonl"
    assert (
        cli("label", "ball-throw", "--simulated", "--pairs", "2", "--out", str(label_file))[0] == 0
    )
    assert mode(label_file) == 0o644


# teach into a folder that holds a session -----------------------------------------------------

TEACH = ("teach", "ball-throw", "--seed", "3", "--update", "asg", "--no-pictures")


def steps_of(folder: Path) -> list[tuple]:
    return [
        (tuple(s["tau"]), tuple(s["result"]), tuple(p["text"] for p in s["phrases"]))
        for s in read_transcript(folder)["steps"]
    ]


def test_a_second_teach_into_the_same_folder_continues_the_session_and_loses_nothing(tmp_path, cli):
    whole, parts = tmp_path / "whole", tmp_path / "parts"
    said = ["much faster and lowr", "much faster and lower", "a little faster", "a little lower"]
    code, _, _ = cli(*TEACH, "--out", str(whole), input="\n".join(said) + "\n")
    assert code == 0
    code, _, _ = cli(*TEACH, "--out", str(parts), input="\n".join(said[:3]) + "\nquit\n")
    assert code == 1
    first_run = (parts / "transcript.jsonl").read_bytes()
    code, out, _ = cli(*TEACH, "--out", str(parts), input=said[3] + "\n")
    assert code == 0, out
    assert "continuing the session" in out and "execution 2 (again)" in out
    assert (parts / "transcript.jsonl").read_bytes().startswith(first_run)  # appended only
    assert steps_of(parts) == steps_of(whole)
    transcript = read_transcript(parts)
    assert transcript["status"] == "reached" and transcript["corrections"] == 3
    assert [run["status"] for run in transcript["runs"]] == ["quit", "reached"]
    assert transcript["steps"][0]["phrases"][0]["accepted"] is False


def test_a_folder_with_a_finished_or_other_session_is_refused_and_left_alone(tmp_path, cli):
    folder = tmp_path / "session"
    assert cli(*TEACH, "--out", str(folder), input="much higher\nquit\n")[0] == 1
    before = (folder / "transcript.jsonl").read_bytes()
    code, _, err = cli(
        "teach",
        "ball-throw",
        "--seed",
        "4",
        "--no-pictures",
        "--out",
        str(folder),
        input="higher\n",
    )
    assert code == 2 and "holds a session with other settings" in err
    assert "seed 3 there, 4 now" in err and "to continue it, rerun its command" in err
    code, _, err = cli(*TEACH, "--no-target", "--out", str(folder), input="higher\n")
    assert code == 2 and "target_source 'drawn' there, 'unknown' now" in err
    assert (folder / "transcript.jsonl").read_bytes() == before
    assert cli(*TEACH, "--out", str(folder), input="good\n")[0] == 0
    ended = (folder / "transcript.jsonl").read_bytes()
    code, _, err = cli(*TEACH, "--out", str(folder), input="higher\n")
    assert code == 2 and "holds a session that ended well (good" in err
    assert (folder / "transcript.jsonl").read_bytes() == ended


def test_teach_refuses_a_folder_of_pictures_or_an_old_transcript(tmp_path, cli):
    pictures = tmp_path / "pictures"
    pictures.mkdir()
    (pictures / "step-00.png").write_bytes(b"\x89PNG\r\n\x1a\n")
    code, _, err = cli(*TEACH, "--out", str(pictures), input="good\n")
    assert code == 2 and "holds pictures of a teaching session" in err
    assert sorted(p.name for p in pictures.iterdir()) == ["step-00.png"]
    old = tmp_path / "old"
    old.mkdir()
    (old / "transcript.json").write_text('{"format": "adverbs-teach-transcript"}\n')
    code, _, err = cli(*TEACH, "--out", str(old), input="good\n")
    assert code == 2 and "transcript.json of an earlier version" in err
    assert sorted(p.name for p in old.iterdir()) == ["transcript.json"]
