"""Journals: what a line is, what is repaired, and the label and teaching sessions other front
ends use."""

from __future__ import annotations

import json

import numpy as np
import pytest

from adverbs import load_grammar
from adverbs.io.bounded_json import is_prefix
from adverbs.skills.human.label_session import LabelSession
from adverbs.skills.labels.label_file import pair_at, read_label_file
from adverbs.skills.storage.file_lock import FileLockedError
from adverbs.skills.storage.journal import JournalError, JsonLinesJournal, read_journal, record_line
from adverbs.skills.tasks.registry import get_task

TASK = get_task("ball-throw")
GRAMMAR = load_grammar("ball-throw")


def test_a_record_is_one_line_of_ascii_controls_and_bidi_escaped():
    text = "a\u2028b\u2029c\u0085d\x1b[31me\u202ef\r\n\tg é"
    line = record_line({"text": text}, comment=True)
    assert line.endswith(b"\n") and line.count(b"\n") == 1
    assert line.startswith(b"# {")
    decoded = line.decode("utf-8")
    assert len(decoded.splitlines()) == 1  # even str.splitlines sees one line
    assert not any(c in decoded for c in "\u2028\u2029\u0085\x1b\u202e\r")
    assert "é" in decoded  # other text stays readable
    assert json.loads(decoded[2:]) == {"text": text}
    with pytest.raises(ValueError):
        record_line({"x": float("nan")})
    assert b"Infinity" in record_line({"x": float("inf")}, non_finite=True)


@pytest.mark.parametrize(
    "text, cut",
    [
        ('{"phrase": "much low', True),
        ('{"tau": [1.5, -2', True),
        ('{"a": 1, "b": tr', True),
        ('{"a": "x\\u00', True),
        ('{"a": 1e', True),
        ('{"d": -Infin', True),
        ("{", True),
        ('{"a": 1}', False),
        ("buy milk", False),
        ("{ my note", False),
        ('{"a": 1 x', False),
        ('{"a": [1,]', False),
        ('{"a": "\x01', False),
        ('{"a": 01', False),
    ],
)
def test_the_start_of_a_json_text_is_told_from_text_no_json_begins(text, cut):
    assert is_prefix(text) is cut


def test_every_cut_of_a_record_is_the_start_of_one():
    line = record_line(
        {
            "phrase": "a little\u2028faster",
            "tau": [2.5, -3e-05],
            "same": True,
            "x": None,
            "nested": {"k": [1, {"z": 'é\\"'}]},
        }
    ).decode()[:-1]
    assert all(is_prefix(line[:i]) for i in range(len(line)))


def test_a_comment_is_a_note_unless_it_holds_json_beyond_the_bounds(tmp_path):
    path = tmp_path / "j.jsonl"
    path.write_bytes(b'{"a": 1}\n# just words\n# {"kind": "remark"}\n# \xff latin-1\n# {broken\n')
    entries = read_journal(path)
    assert [(e.line, e.record, e.comment) for e in entries] == [
        (1, {"a": 1}, False),
        (2, {}, True),
        (3, {"kind": "remark"}, True),
        (4, {}, True),
        (5, {}, True),
    ]
    path.write_bytes(b'{"a": 1}\n# ' + b"[" * 40 + b"]" * 40 + b"\n")
    with pytest.raises(JournalError, match=r"j\.jsonl:2:\d+: JSON nested more than 16 deep"):
        read_journal(path)
    path.write_bytes(b'{"a": 1}\n{"a": ' + b"9" * 30 + b"}\n")
    with pytest.raises(JournalError, match=r"j\.jsonl:2: 'a' holds an integer of 30 digits"):
        read_journal(path)


def test_recover_repairs_only_what_the_journal_wrote(tmp_path):
    journal = JsonLinesJournal(tmp_path / "j.jsonl")
    journal.append({"a": 1})
    whole = journal.path.read_bytes()
    for tail, kept in [
        (b'{"a": 2', b""),
        (b"# ", b""),
        (b'{"a": 2}', b'{"a": 2}\n'),
        (b"# a note", b"# a note\n"),
    ]:
        journal.path.write_bytes(whole + tail)
        _, warnings = journal.recover()
        assert journal.path.read_bytes() == whole + kept and len(warnings) == 1
    journal.path.write_bytes(whole + b"a line a person typed")
    with pytest.raises(JournalError, match=r"j\.jsonl:2: the last line has no line end"):
        journal.recover()
    assert journal.path.read_bytes() == whole + b"a line a person typed"


def test_a_label_session_appends_answers_under_its_lock_and_reads_back(tmp_path):
    path = tmp_path / "web.jsonl"
    with LabelSession.open(path, GRAMMAR, TASK.task_space, seed=4) as session:
        with pytest.raises(FileLockedError, match="is being written by another process"):
            LabelSession.open(path, GRAMMAR, TASK.task_space, seed=4)
        index, tau, tau_prime = session.next_pair()
        assert index == 0 and all(
            (a == b).all() for a, b in zip((tau, tau_prime), pair_at(TASK.task_space, 4, 0))
        )
        session.add_comment(
            "rejected", index, "web", text="fastr", error={"kind": "UnknownWordError", "column": 1}
        )
        session.add_label(index, tau, tau_prime, "a little faster", "web")
        index, tau, tau_prime = session.next_pair()
        session.add_same(index, tau, tau_prime, "web")
        with pytest.raises(ValueError, match="answered already"):
            session.add_same(index, tau, tau_prime, "web")
        assert session.next_pair()[0] == 2 and session.labels == 1
    kinds = [(e.comment, e.record.get("kind")) for e in read_journal(path)]
    assert kinds == [(False, "rejected"), (False, None), (False, "same")]
    answers = read_label_file(path, GRAMMAR, TASK.task_space)
    assert [(a.pair, a.phrase) for a in answers] == [(0, "a little faster"), (1, None)]
    again = LabelSession.open(path, GRAMMAR, TASK.task_space, seed=4)
    assert again.answered == {0: True, 1: False}
    again.close()


def test_a_teaching_session_driven_step_by_step_is_continued_where_it_stopped(tmp_path):
    from adverbs.skills.human.fit import simulated_grounding
    from adverbs.skills.human.teaching import TeachingSession
    from adverbs.skills.human.transcript import read_transcript

    grounding = simulated_grounding(TASK, GRAMMAR)
    start, target = np.array([2.0, 0.0]), np.array([3.0, 5.0])
    folder = tmp_path / "web-session"
    with TeachingSession(
        TASK, GRAMMAR, grounding, folder, target, start, pictures=False
    ) as session:
        step, again = session.next_execution()
        assert (step["execution"], again) == (0, False)
        assert session.tell("fastr").kind == "rejected"
        reply = session.tell("much higher")
        assert reply.kind == "phrase" and reply.step[1] > 0
        assert session.tell("help").kind == "help"  # a session word is not recorded
        step, _ = session.next_execution()
        session.finish("quit")
    with TeachingSession(
        TASK, GRAMMAR, grounding, folder, target, start, pictures=False
    ) as session:
        step, again = session.next_execution()
        assert (step["execution"], again) == (1, True)  # asked about again, not re-executed
        assert session.tell("a little lower").kind == "phrase"
        step, again = session.next_execution()
        assert (step["execution"], again) == (2, False)
        session.finish("good")
    transcript = read_transcript(folder)
    assert [[p["text"] for p in s["phrases"]] for s in transcript["steps"]] == [
        ["fastr", "much higher"],
        ["a little lower"],
        [],
    ]
    assert transcript["status"] == "good" and transcript["corrections"] == 2
    assert [s["verdict"] for s in transcript["steps"]] == ["corrected", "corrected", "good"]
