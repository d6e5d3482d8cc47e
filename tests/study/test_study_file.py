"""The study file (``adverbs study init``, every mistake placed at its line and column) and the
plan it makes: balanced pairs, what a participant is shown next, when a check is passed."""

from __future__ import annotations

import itertools

import pytest

from adverbs import load_grammar
from adverbs.skills.study.config import KnownAnswer, StudyConfig, load_study
from adverbs.skills.study.plan import (
    CHECK,
    PAIR,
    PRACTICE,
    REPEAT,
    Item,
    Standing,
    balanced_pairs,
    next_item,
    participant_order,
    passes,
)
from adverbs.skills.tasks.registry import get_task

GRAMMAR = load_grammar(get_task("ball-throw").grammar)


def test_init_writes_a_commented_study_file_that_reads_back(tmp_path, cli):
    code, out, err = cli("study", "init", str(tmp_path / "s"), "--task", "ball-throw")
    assert code == 0, err
    text = (tmp_path / "s" / "study.toml").read_text()
    for key in (
        "pairs_per_participant = 10",
        "completion_code = ",
        "[[checks.pair]]",
        "[[practice]]",
        'consent = """',
        'name = "prolific"',
        "PROLIFIC_PID",
    ):
        assert key in text
    lines = text.splitlines()
    for key in (
        "pairs_per_participant",
        "completion_code",
        "assignment",
        "repeat_every",
        "max_participants",
        "max_failed",
        "redirect_url",
        "show_numbers",
    ):
        at = next(i for i, line in enumerate(lines) if line.startswith(f"{key} = "))
        assert lines[at - 1].startswith("#"), f"{key} has no comment saying what it does"
    config = load_study(tmp_path / "s")
    assert config.task == "ball-throw" and config.pairs == 50 and len(config.checks) == 2
    assert config.redirect_for(config.completion_code).endswith(f"cc={config.completion_code}")
    # The checks are obvious: every axis their phrase names is at "much".
    assert all(c.expect and "much" in c.expect for c in config.checks)
    code, _, err = cli("study", "init", str(tmp_path / "s"), "--task", "ball-throw")
    assert code == 2 and "exists already; a study file is never overwritten" in err
    code, _, err = cli("study", "init", str(tmp_path / "t"), "--task", "no-such-task")
    assert code == 2 and "no-such-task" in err and not (tmp_path / "t").exists()


@pytest.mark.parametrize(
    "change, where, message",
    [
        ("pairs = 50", "1:9", "not valid TOML"),  # the line replaced below: `pairs = = 50`
        ("pair_per_participant = 3", "", "unknown key; did you mean 'pairs_per_participant'?"),
        ('pairs = "ten"', "", "pairs: must be a whole number, got 'ten'"),
        ("pairs_per_participant = 80", "", "is 80, more than the 50 pairs"),
        ("repeat_every = true", "", "repeat_every: must be a whole number, got True"),
        ('completion_code = "a b"', "", "completion_code: must be 1 to 64 letters"),
        ('order = "random"', "", "order: must be one of 'shuffled', 'seed'"),
    ],
)
def test_a_mistake_in_the_study_file_is_refused_at_its_line(tmp_path, cli, change, where, message):
    folder = tmp_path / "s"
    cli("study", "init", str(folder), "--task", "ball-throw")
    path = folder / "study.toml"
    lines = path.read_text().splitlines()
    key = change.split(" =")[0]
    if message == "not valid TOML":
        number = next(i for i, line in enumerate(lines) if line.startswith("pairs = "))
        lines[number] = "pairs = = 50"
    else:
        existing = [i for i, line in enumerate(lines) if line.startswith(f"{key} = ")]
        number = existing[0] if existing else lines.index("pairs = 50") + 1
        if existing:
            lines[number] = change
        else:
            lines.insert(number, change)
    path.write_text("\n".join(lines) + "\n")
    code, _, err = cli("study", "status", str(folder))
    assert code == 2
    assert f"{path}:{number + 1}:" in err and message in err, err


def test_a_table_key_and_a_check_outside_the_task_space_are_placed(tmp_path, cli):
    folder = tmp_path / "s"
    cli("study", "init", str(folder), "--task", "ball-throw")
    path = folder / "study.toml"
    text = path.read_text()
    path.write_text(text.replace("max_participants = 500", "max_participants = 0"))
    code, _, err = cli("study", "export", str(folder), "--out", str(tmp_path / "out"))
    line = text.splitlines().index("max_participants = 500") + 1
    assert code == 2 and f"{path}:{line}:1: limits.max_participants: must be a whole" in err
    tau_line = next(i for i, s in enumerate(text.splitlines()) if s.startswith("tau = ")) + 1
    lines = text.splitlines()
    lines[tau_line - 1] = "tau = [9.0, 0.0]"
    path.write_text("\n".join(lines) + "\n")
    code, _, err = cli("study", "export", str(folder), "--out", str(tmp_path / "out"))
    assert code == 2 and f"{path}:{tau_line}:1: checks.pair 1: tau: [9.0, 0.0] lies outside" in err
    assert not (tmp_path / "out").exists()


def _config(**values) -> StudyConfig:
    base = {"path": None, "task": "ball-throw", "completion_code": "X"}
    return StudyConfig(**{**base, **values})


@pytest.mark.parametrize("pairs, k, n", [(50, 10, 23), (50, 50, 7), (7, 3, 11), (50, 1, 60)])
def test_each_new_participant_gets_the_pairs_held_by_fewest(pairs, k, n):
    config = _config(pairs=pairs, pairs_per_participant=k)
    held: dict[int, int] = {}
    for participant in range(1, n + 1):
        mine = balanced_pairs(config, held, participant)
        assert len(set(mine)) == k
        for pair in mine:
            held[pair] = held.get(pair, 0) + 1
        counts = [held.get(pair, 0) for pair in range(pairs)]
        assert max(counts) - min(counts) <= 1, counts
    assert sum(held.values()) == n * k
    assert balanced_pairs(
        _config(pairs=pairs, pairs_per_participant=k, assignment="same"), held, n + 1
    ) == list(range(k))


def test_each_participant_sees_their_pairs_in_an_order_of_their_own():
    config = _config(pairs=50, pairs_per_participant=10)
    mine = list(range(0, 50, 5))
    orders = {code: participant_order(config, code, mine) for code in ("P0001", "P0002")}
    assert all(sorted(order) == mine for order in orders.values())
    assert orders["P0001"] != orders["P0002"]
    assert participant_order(config, "P0001", mine) == orders["P0001"]


def test_practice_then_pairs_with_a_check_and_repeats_and_undo_goes_back():
    known = KnownAnswer((2.0, 0.0), (1.0, 0.0), "much faster")
    config = _config(
        pairs=6, pairs_per_participant=4, repeat_every=2, checks=(known,), practice=(known,)
    )
    order = [3, 0, 5, 1]
    shown, standing = [], []
    answers = itertools.cycle(["higher", None, "lower", "faster"])
    while (item := next_item(config, "P0001", order, standing)) is not None:
        shown.append((item.kind, item.number))
        standing.append(Standing(item, next(answers)))
        assert len(shown) < 20
    kinds = [kind for kind, _ in shown]
    assert kinds[0] == PRACTICE
    assert [n for k, n in shown if k == PAIR] == order
    assert kinds.index(CHECK) == 1 + 2  # after 2 of the 4 pairs (4 / (1 + 1))
    repeats = [n for k, n in shown if k == REPEAT]
    labelled = [s.item.number for s in standing if s.item.kind == PAIR and s.phrase]
    assert repeats and set(repeats) <= set(labelled) and len(set(repeats)) == len(repeats)
    # Undo: the item withdrawn is the one shown next.
    last = standing.pop()
    assert next_item(config, "P0001", order, standing) == last.item


@pytest.mark.parametrize(
    "expect, answer, fits",
    [
        ("much faster", "faster and a little lower", True),
        ("much faster", "a little faster", True),
        ("much faster", "slower", False),
        ("much faster", "higher", False),
        ("much faster", None, False),
        ("much faster", "fastr", False),
        ("much slower and much higher", "slower and higher", True),
        ("much slower and much higher", "slower", False),
    ],
)
def test_a_check_is_passed_when_the_answer_moves_every_expected_axis_the_same_way(
    expect, answer, fits
):
    assert passes(GRAMMAR, KnownAnswer((2.0, 0.0), (1.0, 0.0), expect), answer) is fits


def test_an_item_names_the_picture_it_shows():
    assert Item(REPEAT, 3).picture == Item(PAIR, 3).picture == "pair-3"
    assert Item(CHECK, 0).picture != Item(PRACTICE, 0).picture
