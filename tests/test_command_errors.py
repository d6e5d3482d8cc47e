"""Every command refuses bad numbers and unwritable outputs before any work, in one line."""

from __future__ import annotations

import errno
import io
import sys

import pytest

from adverbs.cli.main import main

LABELS = "labels.jsonl"


@pytest.fixture
def run(capsys, monkeypatch, tmp_path):
    """``adverbs ARGS`` in this process, in ``tmp_path``, with an empty stdin: (status, stderr)."""
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("ADVERBS_HISTORY", "")

    def run(*args: str) -> tuple[int, str]:
        monkeypatch.setattr(sys, "stdin", io.StringIO(""))
        status = main(list(args))
        return status, capsys.readouterr().err

    return run


def error_lines(err: str) -> list[str]:
    """Stderr without argparse's usage block."""
    return [
        line for line in err.splitlines() if line.strip() and not line.startswith(("usage:", " "))
    ]


def assert_refused(status: int, err: str, *names: str) -> None:
    assert status == 2
    assert "Traceback" not in err
    lines = error_lines(err)
    assert len(lines) == 1, err
    for name in names:
        assert name in lines[0], lines[0]


COMMANDS = {
    "experiment": ["experiment", "ball-throw", "--trials", "1", "--no-plots", "--out", "out"],
    "teach": ["teach", "ball-throw", "--no-pictures", "--out", "session"],
    "label": [
        "label",
        "ball-throw",
        "--pairs",
        "2",
        "--simulated",
        "--no-pictures",
        "--out",
        LABELS,
    ],
    "fit": ["fit", "ball-throw", "--labels", LABELS, "--out", "model.json"],
    "build-skill": ["build-skill", "fetch-slide", "--out", "skill.json"],
}


@pytest.mark.parametrize("command", sorted(COMMANDS))
@pytest.mark.parametrize("value", ["-1", "4294967296", "two"])
def test_a_seed_out_of_range_is_refused_naming_the_option(run, tmp_path, command, value):
    status, err = run(*COMMANDS[command], "--seed", value)
    assert_refused(status, err, "--seed", value)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    "command, option, value",
    [
        ("experiment", "--jobs", "0"),
        ("experiment", "--jobs", "-1"),
        ("experiment", "--trials", "0"),
        ("build-skill", "--jobs", "0"),
        ("build-skill", "--goals", "-5"),
        ("build-skill", "--budget", "0"),
        ("teach", "--max-steps", "0"),
        ("label", "--pairs", "0"),
        ("label", "--noise", "-0.1"),
        ("experiment", "--noise", "nan"),
    ],
)
def test_a_count_out_of_range_is_refused_naming_the_option(run, tmp_path, command, option, value):
    status, err = run(*COMMANDS[command], option, value)
    assert_refused(status, err, option, value)
    # build-skill --jobs 0 used to leave its checkpoint behind
    assert list(tmp_path.iterdir()) == []


@pytest.fixture
def not_a_folder(tmp_path):
    """A path under a regular file: no user, root included, can write there."""
    blocker = tmp_path / "blocker"
    blocker.write_text("a file, not a folder\n")
    return blocker / "inside"


def outputs_under(not_a_folder, command: str) -> list[str]:
    arguments = list(COMMANDS[command])
    out = arguments.index("--out") + 1
    arguments[out] = str(not_a_folder / arguments[out])
    return arguments


@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_an_unwritable_out_is_refused_before_any_work(run, tmp_path, not_a_folder, command):
    (tmp_path / LABELS).write_text("")
    status, err = run(*outputs_under(not_a_folder, command))
    assert_refused(status, err, "--out", str(not_a_folder))
    assert "not a folder" in err
    # refused before any work (one line: no "fitting a grounding", no progress) and nothing made
    assert sorted(p.name for p in tmp_path.iterdir()) == ["blocker", LABELS]


@pytest.mark.parametrize("command", ["fit", "label", "build-skill"])
def test_an_out_file_that_is_a_folder_is_refused(run, tmp_path, command):
    arguments = list(COMMANDS[command])
    arguments[arguments.index("--out") + 1] = str(tmp_path)
    status, err = run(*arguments)
    assert_refused(status, err, "--out", str(tmp_path), "folder")


def test_an_unwritable_checkpoint_is_refused(run, tmp_path, not_a_folder):
    status, err = run(*COMMANDS["build-skill"], "--checkpoint", str(not_a_folder / "c.jsonl"))
    assert_refused(status, err, "--checkpoint", str(not_a_folder))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["blocker"]


def test_an_experiment_out_folder_made_only_when_written(run, tmp_path):
    status, err = run(
        "experiment",
        "ball-throw",
        "--trials",
        "1",
        "--methods",
        "pi2cma",
        "--noise",
        "0",
        "--no-plots",
        "--out",
        "deep/er/out",
    )
    assert status == 0, err
    assert (tmp_path / "deep" / "er" / "out" / "results.json").is_file()


def test_a_failed_write_after_the_run_names_the_file_and_keeps_the_table(
    run, tmp_path, monkeypatch, capsys
):
    import adverbs.skills.experiment

    def full_disk(out_dir, results):
        path = tmp_path / "out" / "results.json"
        raise OSError(errno.ENOSPC, "No space left on device", str(path))

    monkeypatch.setattr(adverbs.skills.experiment, "write_results", full_disk)
    monkeypatch.setattr(sys, "stdin", io.StringIO(""))
    status = main(
        [
            "experiment",
            "ball-throw",
            "--trials",
            "1",
            "--methods",
            "pi2cma",
            "--noise",
            "0",
            "--no-plots",
            "--out",
            "out",
        ]
    )
    out, err = capsys.readouterr()
    assert status == 2 and "Traceback" not in err
    last = err.splitlines()[-1]  # after the run's progress lines
    assert str(tmp_path / "out" / "results.json") in last and "No space left" in last
    assert "PI²-CMA" in out


# A bug is not bad input: it must surface as a traceback, not as a one-word message.


def test_a_bug_in_a_human_command_is_not_reported_as_bad_input(run, monkeypatch):
    import adverbs.skills.commands.human

    def broken(name):
        raise KeyError(40)

    monkeypatch.setattr(adverbs.skills.commands.human, "make_task", broken)
    with pytest.raises(KeyError):
        run(*COMMANDS["label"])


def test_a_bug_in_the_experiment_is_not_reported_as_bad_input(run, monkeypatch):
    import adverbs.skills.experiment

    def broken(config, progress="stderr", **keywords):
        raise ValueError("an internal inconsistency")

    monkeypatch.setattr(adverbs.skills.experiment, "run_experiment", broken)
    with pytest.raises(ValueError, match="internal inconsistency"):
        run("experiment", "ball-throw", "--trials", "1", "--methods", "pi2cma", "--no-plots")


def test_an_os_error_naming_no_file_is_not_reported_as_bad_input(run, tmp_path, monkeypatch):
    import adverbs.skills.human.fit

    def broken(*args, **kwargs):
        raise OSError("a socket closed")

    (tmp_path / LABELS).write_text("")
    monkeypatch.setattr(adverbs.skills.human.fit, "fit_label_file", broken)
    with pytest.raises(OSError, match="socket"):
        run(*COMMANDS["fit"])


def test_bad_input_still_gets_its_message(run, tmp_path):
    (tmp_path / LABELS).write_text("not json\n")
    status, err = run(*COMMANDS["fit"])
    assert_refused(status, err, f"{LABELS}:1")


def test_every_error_of_the_skills_derives_from_one_base():
    from adverbs.errors import AdverbError
    from adverbs.skills.ball_throw.physics import NoImpactError
    from adverbs.skills.core.errors import SkillError
    from adverbs.skills.core.protocols import TaskParameterError
    from adverbs.skills.fetch_slide.checkpoint import CheckpointError
    from adverbs.skills.fetch_slide.skill import SkillFileError
    from adverbs.skills.labels.labelled import LabelFileError
    from adverbs.skills.storage.journal import JournalError
    from adverbs.skills.tasks.registry import UnknownTaskError

    assert issubclass(SkillError, AdverbError)
    for error in (
        NoImpactError,
        TaskParameterError,
        CheckpointError,
        SkillFileError,
        JournalError,
        LabelFileError,
    ):
        assert issubclass(error, SkillError) and issubclass(error, ValueError), error
    assert issubclass(UnknownTaskError, SkillError) and issubclass(UnknownTaskError, LookupError)


@pytest.mark.parametrize("command", ["teach", "label", "fit"])
def test_the_command_line_reports_any_skill_error_in_one_line(run, monkeypatch, tmp_path, command):
    import adverbs.skills.commands.human
    from adverbs.skills.core.errors import SkillError

    def refused(name):
        raise SkillError("a task nobody can run here")

    (tmp_path / LABELS).write_text("")
    monkeypatch.setattr(adverbs.skills.commands.human, "make_task", refused)
    status, err = run(*COMMANDS[command])
    assert_refused(status, err, f"adverbs {command}: error: a task nobody can run here")
