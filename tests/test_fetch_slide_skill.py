"""The shipped Fetch Slide skill, its file format, and a build that resumes."""

from __future__ import annotations

import json

import numpy as np
import pytest

from adverbs.skills.core.protocols import Skill, TaskParameterError
from adverbs.skills.fetch_slide import build, goal_search
from adverbs.skills.fetch_slide.skill import (
    N_PARAMETERS,
    TASK_SPACE,
    FetchSlideSkill,
    SkillFileError,
    StrikePolicy,
    unpack,
)


@pytest.fixture(scope="module")
def shipped():
    return FetchSlideSkill.load()


def test_the_shipped_skill_loads_with_its_provenance(shipped):
    assert isinstance(shipped, Skill)
    assert shipped.thetas.shape == (len(shipped.outcomes), N_PARAMETERS)
    provenance = shipped.provenance
    assert provenance["command"].startswith("adverbs build-skill fetch-slide")
    assert provenance["goals_done"] == len(provenance["per_goal"]) > 0
    assert {"mujoco", "gymnasium_robotics", "numpy"} <= set(provenance["versions"])


def test_one_execution_lands_the_puck_where_the_provenance_says(shipped):
    check = shipped.provenance["check"]
    outcome = shipped.execute(check["tau"])
    assert not outcome.info["off_table"]
    assert np.linalg.norm(outcome.result - np.asarray(check["rest"])) < 0.005
    assert outcome.info["trajectory"]["puck"].shape == (51, 3)


def test_the_skill_refuses_goals_outside_its_task_space(shipped):
    with pytest.raises(TaskParameterError, match="x = 0.5"):
        shipped.execute([0.5, 0.75])
    with pytest.raises(TaskParameterError, match="coordinates"):
        shipped.parameters([1.4])


def test_a_corrupt_skill_file_gets_a_clear_error(tmp_path):
    path = tmp_path / "broken.npz"
    path.write_bytes(b"not a zip file")
    with pytest.raises(SkillFileError, match="broken.npz"):
        FetchSlideSkill.load(path)
    with pytest.raises(SkillFileError, match="no such skill file"):
        FetchSlideSkill.load(tmp_path / "missing.npz")


def test_save_and_load_round_trip(tmp_path, shipped):
    small = FetchSlideSkill(shipped.outcomes[:50], shipped.thetas[:50], provenance={"a": 1})
    small.save(tmp_path / "s.npz")
    again = FetchSlideSkill.load(tmp_path / "s.npz")
    np.testing.assert_array_equal(again.thetas, small.thetas)
    assert again.provenance == {"a": 1}
    tau = TASK_SPACE.sample(np.random.default_rng(0))
    np.testing.assert_array_equal(again.parameters(tau), small.parameters(tau))


def test_a_demonstration_strikes_the_puck_toward_its_goal():
    policy = StrikePolicy()
    goal = np.array([1.6, 0.75])
    episode = policy.run(policy.demonstration(goal, 0.8), goal)
    moved = episode.final_puck[:2] - np.asarray(policy.env.puck_start)
    assert moved[0] > 0.2 and abs(moved[1]) < 0.05
    weights, dmp_goal, duration = unpack(policy.demonstration(goal, 0.8))
    assert duration == pytest.approx(0.8)


def test_an_interrupted_build_resumes_to_the_same_skill(tmp_path, monkeypatch):
    # Three demonstrations and one update per goal keep the build to seconds.
    monkeypatch.setattr(goal_search, "DEMONSTRATIONS", goal_search.DEMONSTRATIONS[12:15])
    config = build.BuildConfig(goals=4, seed=3, budget=7, rollouts=4)
    whole = build.build(config, tmp_path / "a.npz", tmp_path / "a.jsonl", progress=lambda m: None)
    lines = (tmp_path / "a.jsonl").read_text().splitlines()
    assert json.loads(lines[0])["config"] == config.to_json() and len(lines) == 5
    # An interruption after two goals, in the middle of writing the third.
    (tmp_path / "b.jsonl").write_text("\n".join(lines[:3]) + "\n" + lines[3][:100])
    said = []
    resumed = build.build(config, tmp_path / "b.npz", tmp_path / "b.jsonl", progress=said.append)
    assert "b.jsonl:4: dropped a partially written last line" in said[0]
    assert "2 done, 2 to search" in said[1]
    np.testing.assert_array_equal(resumed.outcomes, whole.outcomes)
    np.testing.assert_array_equal(resumed.thetas, whole.thetas)
    other = build.BuildConfig(goals=4, seed=4, budget=7, rollouts=4)
    with pytest.raises(build.CheckpointError, match="belongs to a build"):
        build.build(other, tmp_path / "c.npz", tmp_path / "b.jsonl", progress=lambda m: None)


def test_a_build_cut_off_while_writing_its_header_resumes(tmp_path, monkeypatch):
    monkeypatch.setattr(goal_search, "DEMONSTRATIONS", goal_search.DEMONSTRATIONS[12:15])
    config = build.BuildConfig(goals=4, seed=3, budget=7, rollouts=4)
    checkpoint = tmp_path / "a.jsonl"
    header = json.dumps({"config": config.to_json()})
    checkpoint.write_text(header[:20])
    first = build.build(config, tmp_path / "a.npz", checkpoint, progress=lambda m: None)
    lines = checkpoint.read_text().splitlines()
    assert lines[0] == header and len(lines) == 5
    said = []
    again = build.build(config, tmp_path / "b.npz", checkpoint, progress=said.append)
    assert "4 done, 0 to search" in said[0]
    np.testing.assert_array_equal(again.thetas, first.thetas)
    # A second resume after the goals are in sees the same file, header first.
    said.clear()
    build.build(config, tmp_path / "c.npz", checkpoint, progress=said.append)
    assert "4 done, 0 to search" in said[0]
    assert checkpoint.read_text().splitlines() == lines
    assert not [p.name for p in tmp_path.iterdir() if p.name.endswith(".tmp")]


def test_a_checkpoint_without_a_header_is_refused_where_it_goes_wrong(tmp_path):
    config = build.BuildConfig(goals=4, seed=3, budget=7, rollouts=4)
    checkpoint = tmp_path / "a.jsonl"
    checkpoint.write_text(json.dumps({"index": 0, "samples": []}) + "\n")
    with pytest.raises(build.CheckpointError, match=r"a\.jsonl:1: the first line .* header"):
        build.build(config, tmp_path / "a.npz", checkpoint, progress=lambda m: None)
    checkpoint.write_text(json.dumps({"config": config.to_json()}) + "\n{not json\n\n")
    with pytest.raises(build.CheckpointError, match=r"a\.jsonl:2:2: not a JSON object"):
        build.build(config, tmp_path / "a.npz", checkpoint, progress=lambda m: None)


@pytest.mark.parametrize(
    "option, value, message",
    [
        ("--budget", "5", "--budget must be at least"),
        ("--goals", "2", "--goals must be at least 4"),
    ],
)
def test_build_skill_refuses_settings_that_cannot_build(tmp_path, capsys, option, value, message):
    from adverbs.cli.main import main

    status = main(["build-skill", "fetch-slide", option, value, "--out", str(tmp_path / "s.npz")])
    assert status == 2
    assert message in capsys.readouterr().err
    assert not list(tmp_path.iterdir())


def test_build_skill_writes_into_a_folder_of_the_users_by_default(tmp_path, monkeypatch, capsys):
    from adverbs.cli.main import main
    from adverbs.skills.fetch_slide.skill import SHIPPED_SKILL, _shipped_path

    built = {}

    def record(config, out, checkpoint, **keywords):
        built.update(out=out, checkpoint=checkpoint)
        return None  # as when no rollout moved the puck: nothing is written

    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(build, "build", record)
    assert main(["build-skill", "fetch-slide", "--goals", "4"]) == 1
    folder = tmp_path / "fetch-slide-skill"
    assert (tmp_path / built["out"]).resolve() == folder / SHIPPED_SKILL
    assert (tmp_path / built["checkpoint"]).resolve().parent == folder
    assert str(built["out"]) in capsys.readouterr().err
    shipped = _shipped_path(SHIPPED_SKILL).parent.resolve()
    assert shipped not in (tmp_path / built["out"]).resolve().parents
