"""The task registry: every command looks tasks up when it runs, a script's register_task is as
good as a shipped task, a broken task is reported with its package, and a task without a
renderer works in text."""

from __future__ import annotations

import dataclasses
import functools
import json
import re

import pytest

from adverbs.skills.core.protocols import Task
from adverbs.skills.tasks.registry import (
    TaskLoadError,
    UnknownTaskError,
    get_task,
    register_task,
    task_names,
    task_source,
)


def known_tasks(err: str, command: str) -> list[str]:
    """The known tasks an unknown task's error lists."""
    match = re.search(rf"adverbs {command}: error: unknown task 'juggling'; known tasks: (.*)", err)
    assert match, err
    return match.group(1).split(", ")


@pytest.mark.parametrize(
    "command",
    [
        ["teach", "juggling"],
        ["label", "juggling", "--pairs", "2", "--out", "{tmp}/l.jsonl"],
        ["fit", "juggling", "--labels", "{tmp}/l.jsonl", "--out", "{tmp}/m.model"],
        ["experiment", "juggling", "--out", "{tmp}/run"],
        ["agreement", "juggling", "{tmp}/a.jsonl", "{tmp}/b.jsonl"],
        ["build-skill", "juggling", "--out", "{tmp}/s.npz"],
    ],
)
def test_every_command_refuses_an_unknown_task_listing_the_known_ones(cli, tmp_path, command):
    code, _, err = cli(*[part.format(tmp=tmp_path) for part in command])
    assert code == 2
    listed = known_tasks(err, command[0])
    assert {"ball-throw", "fetch-slide"} <= set(listed) and listed == sorted(listed)
    assert not list(tmp_path.iterdir())


def test_build_skill_names_what_it_can_build(cli, tmp_path):
    code, _, err = cli("build-skill", "ball-throw", "--out", str(tmp_path / "s.npz"))
    assert code == 2
    assert "task 'ball-throw' has no skill that build-skill builds (it builds: fetch-slide)" in err


def _plain_throw() -> Task:
    # Ball-Throw without pictures: a task whose renderer is None.
    from adverbs.skills.ball_throw.task import make_task

    return dataclasses.replace(make_task(), name="plain-throw", renderer=None)


def test_a_registered_task_is_known_to_every_command_and_works_in_text(cli, tmp_path):
    from adverbs.skills.ball_throw.task import make_task

    # A factory the worker processes can unpickle: this test module is no module they can
    # import, but dataclasses.replace and a Task of importable functions are.
    register_task(
        "plain-throw",
        functools.partial(dataclasses.replace, make_task(), name="plain-throw", renderer=None),
    )
    assert "plain-throw" in task_names()
    assert task_source("plain-throw").origin == "register_task"
    code, out, err = cli(
        "teach",
        "plain-throw",
        "--seed",
        "3",
        "--out",
        str(tmp_path / "s"),
        input="much faster\ngood\n",
    )
    assert code == 0, err
    assert "note: plain-throw has no renderer (Task.renderer); going on with text only" in err
    assert "execution 0: t_goal" in out  # the task-space numbers stand in for words
    assert not list((tmp_path / "s").glob("*.png"))
    code, out, err = cli(
        "label", "plain-throw", "--pairs", "1", "--out", str(tmp_path / "l.jsonl"), input="faster\n"
    )
    assert code == 0, err
    assert "first:  t_goal" in out
    code, out, err = cli(
        "experiment",
        "plain-throw",
        "--trials",
        "2",
        "--noise",
        "0",
        "--methods",
        "asg",
        "pi2cma",
        "--jobs",
        "2",
        "--out",
        str(tmp_path / "run"),
    )
    assert code == 0, err
    assert {p.name for p in (tmp_path / "run").glob("*.png")} == {
        "error_curves.png",
        "search.png",
    }  # one noise level: no plot against noise
    assert json.loads((tmp_path / "run" / "results.json").read_text())["task"] == "plain-throw"


def test_register_task_refuses_what_it_cannot_keep_apart():
    with pytest.raises(ValueError, match="task 'ball-throw' is provided by adverbs"):
        register_task("ball-throw", _plain_throw)
    with pytest.raises(ValueError, match="a task name is letters"):
        register_task("two words", _plain_throw)
    with pytest.raises(TypeError, match="needs a callable returning a Task"):
        register_task("not-callable", 42)


def test_a_task_that_cannot_be_built_is_reported_with_where_it_comes_from(cli):
    register_task("not-a-task", lambda: "a string")
    with pytest.raises(
        TaskLoadError,
        match=r"task 'not-a-task' \(from register_task\): .* "
        r"returned a str, not an adverbs.skills.core.protocols.Task",
    ):
        get_task("not-a-task")
    register_task("misnamed", _plain_throw)
    with pytest.raises(TaskLoadError, match="returned a task named 'plain-throw'"):
        get_task("misnamed")

    def broken():
        raise RuntimeError("the robot is unplugged")

    register_task("unbuildable", broken)
    code, _, err = cli("experiment", "unbuildable")
    assert code == 2
    assert (
        "task 'unbuildable' (from register_task): building it failed: RuntimeError: the robot "
        "is unplugged"
    ) in err
    code, out, err = cli("tasks")
    assert code == 1
    assert "unbuildable: task 'unbuildable' (from register_task): building it failed" in out
    with pytest.raises(UnknownTaskError):
        task_source("juggling")


def test_registering_a_name_again_replaces_it_in_this_process_and_its_workers():
    first = register_task(
        "throw-again", lambda: dataclasses.replace(_plain_throw(), name="throw-again", trials=3)
    )
    assert get_task("throw-again").trials == 3
    second = register_task(
        "throw-again", lambda: dataclasses.replace(_plain_throw(), name="throw-again", trials=5)
    )
    assert first != second and first.token != second.token
    assert get_task("throw-again").trials == 5


def test_adverbs_tasks_lists_the_shipped_tasks(cli):
    code, out, _ = cli("tasks")
    assert code in (0, 1)  # 1 when a test registered a broken task in this process
    lines = out.splitlines()
    assert lines[0].split() == ["task", "package", "grammar", "axes", "task", "space", "pictures"]
    ball = next(line for line in lines if line.startswith("ball-throw"))
    assert "ball-throw" in ball and "speed, height" in ball and "t_goal [1, 4] s" in ball
    assert ball.rstrip().endswith("yes")


def test_a_renderer_that_cannot_be_made_costs_the_pictures_not_the_session(cli, tmp_path):
    def no_display():
        raise OSError("no display")

    register_task(
        "blind-throw",
        lambda: dataclasses.replace(_plain_throw(), name="blind-throw", renderer=no_display),
    )
    code, out, err = cli(
        "teach", "blind-throw", "--seed", "3", "--out", str(tmp_path / "s"), input="good\n"
    )
    assert code == 0, err
    assert (
        "note: no pictures for blind-throw: making its renderer failed (OSError: no "
        "display); going on with text only"
    ) in err
    assert "execution 0: t_goal" in out


def test_an_entry_point_that_cannot_be_loaded_is_reported_with_its_package():
    from adverbs.skills.tasks.registry import TaskSource, adopt

    missing = TaskSource("ghost", "adverbs-ghost 1.0", target="adverbs_ghost.task:make_task")
    with pytest.raises(
        TaskLoadError,
        match=r"task 'ghost' \(from adverbs-ghost 1.0\) is "
        r"unavailable: cannot load adverbs_ghost.task:"
        r"make_task \(ModuleNotFoundError",
    ):
        adopt(missing)
    import adverbs.skills.ball_throw.task  # noqa: F401 (so the package has its attribute)

    nested = TaskSource("nested", "adverbs", target="adverbs.skills.ball_throw:task.make_task")
    with pytest.raises(TaskLoadError, match="returned a task named 'ball-throw'"):
        adopt(nested)  # the dotted attribute was followed to the factory
    with pytest.raises(TaskLoadError, match="names no module:attribute"):
        adopt(TaskSource("bare", "somewhere", target="adverbs_ghost"))
