"""What ``adverbs fit`` tells a person about their labels: when it cannot score them on held-out
pairs and why, and an axis whose words move the skill the wrong way."""

from __future__ import annotations

import json
import re

import pytest

from adverbs import load_grammar
from adverbs.skills.human.fit import axis_directions, fit_label_file, sign_warnings
from adverbs.skills.tasks.registry import get_task

SWAPPED = {"higher": "lower", "lower": "higher", "left": "right", "right": "left"}


def _swap(source, target, words):
    """``source`` with ``words`` swapped for their opposites in every phrase."""
    pattern = re.compile(r"\b(" + "|".join(words) + r")\b")
    lines = []
    for line in source.read_text().splitlines():
        record = json.loads(line)
        if "kind" not in record:  # a labelled pair
            record["phrase"] = pattern.sub(lambda m: SWAPPED[m.group(1)], record["phrase"])
            line = json.dumps(record)
        lines.append(line)
    target.write_text("\n".join(lines) + "\n")
    return target


@pytest.fixture(scope="module")
def simulated(tmp_path_factory):
    from adverbs.cli.main import main

    path = tmp_path_factory.mktemp("labels") / "simulated.jsonl"
    assert main(["label", "ball-throw", "--simulated", "--pairs", "30", "--out", str(path)]) == 0
    return path


def test_the_words_move_the_task_as_the_tasks_own_person_uses_them():
    ball = get_task("ball-throw")
    # rows: speed (faster), height (higher); columns: t_goal, y_goal
    assert axis_directions(ball, load_grammar(ball.grammar)).tolist() == [[-1, 0], [0, 1]]
    fetch = get_task("fetch-slide")
    # rows: vertical (higher), horizontal (right); columns: x (away from the robot), y (its left)
    assert axis_directions(fetch, load_grammar(fetch.grammar)).tolist() == [[1, 0], [0, -1]]


def test_fit_warns_about_an_axis_whose_words_were_swapped(simulated, tmp_path, cli):
    code, out, err = cli(
        "fit", "ball-throw", "--labels", str(simulated), "--out", str(tmp_path / "right.model")
    )
    assert code == 0 and "warning" not in err
    flipped = _swap(simulated, tmp_path / "flipped.jsonl", ["higher", "lower"])
    code, out, err = cli(
        "fit", "ball-throw", "--labels", str(flipped), "--out", str(tmp_path / "flipped.model")
    )
    assert code == 0, err
    warnings = [line for line in err.splitlines() if line.startswith("warning:")]
    assert len(warnings) == 1
    assert warnings[0].startswith(
        "warning: axis height: in this grounding 'higher' moves y_goal by -"
    )
    assert "'higher' should raise y_goal" in warnings[0] and "speed" not in warnings[0]
    assert (tmp_path / "flipped.model").exists()  # a warning, not a refusal


def test_every_regressor_fitted_on_the_simulated_labels_passes_the_check(simulated):
    task = get_task("ball-throw")
    grammar = load_grammar(task.grammar)
    for regressor in ("mlp", "svr", "knn", "gp", "linear"):
        grounding, _ = fit_label_file(task, grammar, simulated, regressor)
        assert sign_warnings(task, grammar, grounding) == [], regressor


def test_fit_says_why_it_gives_no_held_out_score(simulated, tmp_path, cli):
    few = tmp_path / "few.jsonl"
    few.write_text("\n".join(simulated.read_text().splitlines()[:7]) + "\n")
    code, out, err = cli(
        "fit",
        "ball-throw",
        "--labels",
        str(few),
        "--regressor",
        "linear",
        "--out",
        str(tmp_path / "few.model"),
    )
    assert code == 0, err
    assert "held-out mean" not in out
    assert (
        "note: no held-out score: 7 labelled pairs are too few for 5-fold "
        "cross-validation, which needs at least 10 (2 per fold)"
    ) in err
    code, out, err = cli(
        "fit", "ball-throw", "--labels", str(simulated), "--out", str(tmp_path / "all.model")
    )
    assert "5-fold held-out mean" in out and "no held-out score" not in err
