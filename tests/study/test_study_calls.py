"""The study's calls, served in this process through the server's own guard and application: a
participant from the platform's link to the completion code and the label files exported,
links that reach nobody else's data, stale calls answered 409, hostile requests answered with
an HTTP error, the limits, exclusions, MTurk and private links."""

from __future__ import annotations

import filecmp
import json
import sqlite3
import time

import pytest

from adverbs import load_grammar
from adverbs.skills.human.web.server import static_file
from adverbs.skills.labels.label_file import read_label_records
from adverbs.skills.study.plan import CHECK, PAIR, PRACTICE, REPEAT
from adverbs.skills.study.store import StudyStore
from adverbs.skills.tasks.registry import get_task

TASK = get_task("ball-throw")
GRAMMAR = load_grammar(TASK.grammar)


def prolific(pid: str, session: str | None = None) -> dict[str, str]:
    return {"PROLIFIC_PID": pid, "STUDY_ID": "study1", "SESSION_ID": session or f"s-{pid}"}


def token(page: str) -> str:
    return page.strip("/").split("/")[1]


def begin(s, pid: str) -> tuple[str, dict]:
    page = s.join(prolific(pid))
    state = s.state(page)
    assert state["screen"] == "consent"
    answer = s.call(page, "consent", agree=True, shown=state["shown"])
    assert answer.status_code == 200, answer.text
    return page, answer.json()["state"]


def answer_all(s, page: str, state: dict, phrase=lambda item: "higher") -> dict:
    while state["screen"] in ("practice", "pair"):
        item = s.study.progress(token(page)).item
        answer = s.call(page, "answer", text=phrase(item), shown=state["shown"])
        assert answer.status_code == 200, answer.text
        state = answer.json()["state"]
    return state


def test_a_participant_from_the_link_to_the_code_and_their_label_file(in_process, cli, tmp_path):
    s = in_process()
    page = s.join(prolific("5f1a2b"))
    assert s.client.get(page).headers["content-type"].startswith("text/html")
    state = s.state(page)
    assert state["screen"] == "consent" and "invited to a study" in state["consent"]
    state = s.call(page, "consent", agree=True, shown=state["shown"]).json()["state"]
    assert state["screen"] == "practice" and state["practice"] == {"number": 1, "of": 1}
    picture = s.client.get(page + state["picture"])
    assert picture.headers["content-type"] == "image/png" and picture.content[:4] == b"\x89PNG"

    said = s.call(page, "answer", text="much fastr", shown=state["shown"]).json()
    assert said["result"]["kind"] == "rejected" and said["result"]["column"] == 6
    practice = s.config.practice[0].expect
    state = s.call(page, "answer", text=practice, shown=state["shown"]).json()["state"]
    assert state["screen"] == "pair" and state["message"].startswith("Practice: you said")
    # "same", taken back, then a phrase; a phrase too long is refused and kept, cut.
    first = s.study.progress(token(page)).item
    state = s.call(page, "same", shown=state["shown"]).json()["state"]
    assert state["progress"] == {"answered": 1, "of": 3}
    state = s.call(page, "undo", shown=state["shown"]).json()["state"]
    assert s.study.progress(token(page)).item == first and state["progress"]["answered"] == 0
    long = "much higher " * 30
    said = s.call(page, "answer", text=long, shown=state["shown"]).json()
    assert (
        said["result"]["kind"] == "rejected"
        and "at most 200 characters" in said["result"]["message"]
    )
    check = s.config.checks[0].expect
    phrases = {PAIR: "higher", CHECK: check, REPEAT: "a little lower"}
    state = answer_all(s, page, state, lambda item: phrases[item.kind])
    assert state["screen"] == "done"
    assert state["done"]["code"] == "DONE1234"
    assert state["done"]["redirect"] == "https://app.prolific.com/submissions/complete?cc=DONE1234"
    again = s.call(page, "answer", text="higher", shown=state["shown"])
    assert again.status_code == 409 and again.json()["result"]["kind"] == "ended"

    out = tmp_path / "out"
    code, printed, err = cli("study", "export", str(s.config.folder), "--out", str(out))
    assert code == 0, err
    assert sorted(p.name for p in out.iterdir()) == [
        "P0001.jsonl",
        "answers.csv",
        "participants.csv",
        "pooled.jsonl",
    ]
    records = read_label_records(out / "P0001.jsonl", GRAMMAR, TASK.task_space)
    assert [a.phrase for a in records.answers] == ["higher"] * 3
    assert sorted(a.pair for a in records.answers) == sorted(s.study.progress(token(page)).order)
    assert records.withdrawn == 1 and len(records.repeats) == 1
    assert records.repeats[0].phrase == "a little lower"
    assert records.study["labeller"] == "P0001" and records.study["block"] == 4
    rejected = {r["phrase"]: r for r in records.rejected}
    assert rejected["much fastr"]["practice"] == 0 and rejected["much fastr"]["pair"] is None
    assert long[:200] in rejected and len(rejected[long[:200]]["phrase"]) == 200
    assert all(a.seconds is not None and a.seconds >= 0 for a in records.answers)
    lines = [json.loads(line.removeprefix("# ")) for line in (out / "P0001.jsonl").open()]
    stored = [
        row[0]
        for row in sqlite3.connect(s.store.path).execute(
            "SELECT at FROM events WHERE kind = 'answer' AND item_kind = 'pair' ORDER BY id"
        )
    ]
    assert [r["labelled_at"] for r in lines if r.get("phrase") and "kind" not in r] == stored[1:]
    checks = [r for r in lines if r.get("kind") == "check"]
    assert len(checks) == 1 and checks[0]["passed"] is True and checks[0]["phrase"] == check

    code, printed, err = cli("agreement", "ball-throw", str(out / "P0001.jsonl"))
    assert code == 0 and "with itself, on 1 pair(s) shown again" in printed, err
    code, printed, err = cli("study", "export", str(s.config.folder), "--out", str(out))
    assert code == 2 and "not an empty folder" in err
    code, _, err = cli("study", "export", str(s.config.folder), "--out", str(tmp_path / "again"))
    assert code == 0, err
    same = filecmp.dircmp(out, tmp_path / "again")
    assert not same.diff_files and not same.left_only and not same.right_only
    code, printed, _ = cli("study", "status", str(s.config.folder))
    assert code == 0 and "1 finished" in printed and "P0001" in printed and "5f1a2b" in printed
    assert not s.logged and not (s.config.folder / "errors.log").exists()


def test_a_fit_reads_the_pooled_labels_of_several_participants(in_process, cli, tmp_path):
    s = in_process(pairs_per_participant=2, repeat_every=0)
    for pid in ("a1", "b2", "c3"):
        page, state = begin(s, pid)
        answer_all(
            s,
            page,
            state,
            lambda item: (
                s.config.checks[0].expect
                if item.kind == CHECK
                else "faster and higher"
                if item.number % 2
                else "lower"
            ),
        )
    code, _, err = cli("study", "export", str(s.config.folder), "--out", str(tmp_path / "out"))
    assert code == 0, err
    pooled = read_label_records(tmp_path / "out" / "pooled.jsonl", GRAMMAR, TASK.task_space)
    assert sorted(a.pair for a in pooled.answers) == [0, 1, 2, 3]  # 3 x 2 over 4 pairs
    assert {a.labeller for a in pooled.answers} <= {"P0001", "P0002", "P0003"}
    code, _, err = cli(
        "fit",
        "ball-throw",
        "--labels",
        str(tmp_path / "out" / "pooled.jsonl"),
        "--regressor",
        "linear",
        "--out",
        str(tmp_path / "model.json"),
    )
    assert code == 0, err


def test_a_link_reaches_its_own_participant_only(in_process):
    s = in_process()
    first, state = begin(s, "alice")
    second, _ = begin(s, "bob")
    assert first != second and len(token(first)) >= 32
    assert s.call(first, "answer", text="higher", shown=state["shown"]).status_code == 200
    # The same platform id with another session is refused; with its own, it is let back in.
    refused = s.client.post("/join", json={"query": prolific("alice", "another")})
    assert refused.status_code == 403 and "another session" in refused.json()["error"]
    assert s.join(prolific("alice")) == first
    mine = state["picture"]
    assert s.client.get(first + mine).status_code == 200
    for path in (
        "/p/" + "x" * 32 + "/state",
        "/p/" + "x" * 32 + "/",
        "/p/short/state",
        "/p/" + "x" * 32 + "/" + mine,
        second + mine,
        second + mine.split("?")[0],
    ):
        answer = s.client.get(path)
        assert answer.status_code == 404 and "error" in answer.json(), path
    assert s.call("/p/" + "y" * 32 + "/", "answer", text="higher", shown=0).status_code == 404
    bob = s.state(second)
    assert bob["progress"]["answered"] == 0 and token(first) not in json.dumps(bob)
    assert s.client.get("/researcher/wrong-secret/").status_code == 404
    view = s.client.get(f"/researcher/{s.secret}/status.json").json()
    assert [p["code"] for p in view["participants"]] == ["P0001", "P0002"]


def test_a_second_click_a_second_window_and_a_second_undo_are_answered_409(in_process):
    s = in_process()
    page, state = begin(s, "carol")
    shown = state["shown"]
    assert s.call(page, "answer", text="much faster", shown=shown).status_code == 200
    twice = s.call(page, "answer", text="much faster", shown=shown)
    assert twice.status_code == 409 and twice.json()["result"]["kind"] == "stale"
    state = twice.json()["state"]
    state = s.call(page, "answer", text="higher", shown=state["shown"]).json()["state"]
    undo = s.call(page, "undo", shown=state["shown"])
    assert undo.status_code == 200 and undo.json()["result"]["undone"] is True
    second = s.call(page, "undo", shown=state["shown"])
    assert second.status_code == 409
    events = [e["kind"] for e in s.study.progress(token(page)).events]
    assert events.count("withdrawn") == 1 and events.count("answer") == 2
    fresh, state = begin(s, "dave")
    nothing = s.call(fresh, "undo", shown=state["shown"])
    assert nothing.status_code == 409 and "no answer to take back" in nothing.json()["error"]


TRAVERSALS = [
    "/static/../study.toml",
    "/static/..%2fstudy.toml",
    "/static/%2e%2e/study.toml",
    "/static/%2e%2e%2fstudy.sqlite3",
    "/static/....//study.toml",
    "/static/.%00./study.toml",
    "/static/study.js%00.png",
    "/static/%00",
    "/p/%00/state",
    "/p/..%2f..%2fetc%2fpasswd/",
    "/static/..\\study.toml",
    "/static//etc/passwd",
    "/static/%252e%252e%252fstudy.toml",
    "/pictures/x.png",
    "/study.toml",
    "/study.sqlite3",
    "/errors.log",
    "/static/entry.html",
    "/static/study.html",
    "/static/parts/pair.html",
    "/static/parts%2fpair.html",
    "/researcher/%00/",
    "/static/%c0%ae%c0%ae/study.toml",
]


@pytest.mark.parametrize(
    "body, content_type, status, message",
    [
        (b"[" * 20 + b"]" * 20, "application/json", 400, "nested more than"),
        (b'{"q": ' * 2000 + b"{}" + b"}" * 2000, "application/json", 400, "nested more than"),
        (b"[" * 30000 + b"]" * 30000, "application/json", 413, "at most"),
        (
            b'{"text": "higher", "shown": ' + b"9" * 5000 + b"}",
            "application/json",
            400,
            "5000 digits",
        ),
        (b'{"text": "\\ud800higher", "shown": 1}', "application/json", 400, "lone surrogate"),
        (b'{"text": "higher", "shown": true}', "application/json", 400, "got True"),
        (b'{"text": "higher", "shown": NaN}', "application/json", 400, "'shown' must be"),
        (b'{"text": "a", "text": "b", "shown": 1}', "application/json", 400, "appears twice"),
        (b'["higher"]', "application/json", 400, "a JSON object"),
        (b"\xff\xfe", "application/json", 400, "not UTF-8"),
        (b'{"text": "higher", "shown": 1}', "text/plain", 415, "a JSON POST"),
        (b'{"text": "' + b"a" * 20000 + b'", "shown": 1}', "application/json", 413, "at most"),
    ],
)
def test_a_hostile_call_gets_an_http_error_with_a_message(
    in_process, body, content_type, status, message
):
    s = in_process()
    page, state = begin(s, "eve")
    answer = s.client.post(page + "answer", content=body, headers={"content-type": content_type})
    assert answer.status_code == status and message in answer.json()["error"], answer.text
    assert s.study.progress(token(page)).row["version"] == state["shown"]  # nothing changed
    assert not s.logged and not (s.config.folder / "errors.log").exists()


def test_paths_other_sites_and_hosts_are_refused(in_process):
    s = in_process()
    page, state = begin(s, "frank")
    for path in TRAVERSALS:
        answer = s.client.get(path)
        assert answer.status_code in (404, 405) and "error" in answer.json(), path
    call = {"text": "higher", "shown": state["shown"]}
    for headers in (
        {"origin": "https://evil.example"},
        {"sec-fetch-site": "cross-site"},
        {"host": "evil.example"},
    ):
        answer = s.client.post(page + "answer", json=call, headers=headers)
        assert (
            answer.status_code == 403
            and "refused" in answer.json()["error"]
            or ("own address" in answer.json()["error"])
        ), headers
    big = s.client.get("/", headers={"x-big": "a" * 20000})
    assert big.status_code == 431
    same_site = s.client.post(page + "answer", json=call, headers={"origin": "http://testserver"})
    assert same_site.status_code == 200
    csp = same_site.headers["content-security-policy"]
    assert "frame-ancestors 'none'" in csp and same_site.headers["referrer-policy"] == "no-referrer"
    assert not s.logged


def test_the_script_shared_with_the_label_pages_is_served_with_the_study_headers(in_process):
    s = in_process()
    answer = s.client.get("/static/phrase.js")
    assert answer.status_code == 200
    assert answer.headers["content-type"].startswith("text/javascript")
    assert "script-src 'self'" in answer.headers["content-security-policy"]
    assert answer.headers["x-content-type-options"] == "nosniff"
    assert answer.content == static_file("phrase.js").body  # the very file the label page loads
    assert b"textContent" in answer.content and b"innerHTML" not in answer.content


def test_rates_joins_and_participants_are_limited(in_process):
    s = in_process(burst=6, requests_per_second=1, joins_per_minute=2, max_participants=3)
    page, _ = begin(s, "gina")  # two calls of the six
    codes = [s.call(page, "check", text="higher").status_code for _ in range(8)]
    assert codes[:3] == [200] * 3 and codes[-1] == 429
    limited = s.call(page, "check", text="higher")
    assert "too many calls" in limited.json()["error"]
    begin(s, "hank")
    full = s.client.post("/join", json={"query": prolific("ivan")})
    assert full.status_code == 429 and "new participants from this address" in full.json()["error"]
    s2 = in_process("other", max_participants=1)
    begin(s2, "judy")
    full = s2.client.post("/join", json={"query": prolific("karl")})
    assert full.status_code == 503 and "the study is full" in full.json()["error"]
    missing = s2.client.post("/join", json={"query": {"STUDY_ID": "x"}})
    assert missing.status_code == 400 and "PROLIFIC_PID" in missing.json()["error"]
    bad = s2.client.post("/join", json={"query": prolific("a b")})
    assert bad.status_code == 400 and "PROLIFIC_PID must be 1 to 64" in bad.json()["error"]


def test_a_participant_failing_the_check_is_excluded_and_exported_apart(in_process, cli, tmp_path):
    s = in_process(repeat_every=0)
    page, state = begin(s, "liam")
    answers = {PRACTICE: "higher", PAIR: "higher", CHECK: "same"}
    state = answer_all(s, page, state, lambda item: answers[item.kind])
    assert state["done"]["code"] == "FAILED99"
    page, state = begin(s, "mia")
    answer_all(
        s, page, state, lambda item: s.config.checks[0].expect if item.kind == CHECK else "lower"
    )
    code, printed, _ = cli("study", "status", str(s.config.folder))
    assert "excluded (failed" in printed and "P0001: passed 0 of 1 check(s)" in printed
    code, _, err = cli("study", "export", str(s.config.folder), "--out", str(tmp_path / "out"))
    assert code == 0, err
    assert (tmp_path / "out" / "excluded" / "P0001.jsonl").exists()
    pooled = read_label_records(tmp_path / "out" / "pooled.jsonl", GRAMMAR, TASK.task_space)
    assert {a.labeller for a in pooled.answers} == {"P0002"}
    rows = (tmp_path / "out" / "participants.csv").read_text().splitlines()
    assert rows[1].startswith("P0001,liam,") and ",True," in rows[1]


def test_pairs_held_by_participants_who_left_go_to_newcomers(in_process):
    s = in_process(pairs_per_participant=2, abandon_after_minutes=1)
    nora, _ = begin(s, "nora")
    db = sqlite3.connect(s.store.path)
    with db:
        db.execute("UPDATE participants SET active = active - 120")
    assert StudyStore.held(db, time.time() - 60) == {}  # nora holds nothing for the balance
    omar, _ = begin(s, "omar")
    pia, _ = begin(s, "pia")
    mine = {page: set(s.study.progress(token(page)).order) for page in (nora, omar, pia)}
    assert not mine[omar] & mine[pia] and len(mine[omar] | mine[pia]) == 4
    assert s.join(prolific("nora")) == nora and len(mine[nora]) == 2  # she can still finish


def test_a_study_whose_pairs_changed_after_participants_joined_is_refused(
    in_process, edit_study, cli
):
    s = in_process()
    begin(s, "quinn")
    edit_study(s.config.path, title='"A new title"')
    code, _, err = cli("study", "export", str(s.config.folder), "--out", str(s.config.folder / "x"))
    assert code == 0, err
    edit_study(s.config.path, pairs=5)
    from adverbs.skills.study.config import load_study
    from adverbs.skills.study.store import StoreError

    with pytest.raises(StoreError, match="pairs changed since the first participant joined"):
        s.store.keep_plan(load_study(s.config.folder))


def test_mturk_preview_accepts_nothing_and_the_end_submits_to_mturk(in_process):
    s = in_process(
        name='"mturk"',
        participant_parameter='"workerId"',
        study_parameter='"hitId"',
        session_parameter='"assignmentId"',
        submit_parameter='"turkSubmitTo"',
        redirect_url='""',
        repeat_every=0,
    )
    preview = s.client.post(
        "/join", json={"query": {"assignmentId": "ASSIGNMENT_ID_NOT_AVAILABLE", "hitId": "H"}}
    )
    assert preview.status_code == 200 and preview.json()["preview"] is True
    assert s.client.get("/" + preview.json()["state"]["picture"]).content[:4] == b"\x89PNG"
    assert s.store.everything()[0] == []  # a preview joins nobody
    query = {
        "workerId": "W1",
        "assignmentId": "A1",
        "hitId": "H",
        "turkSubmitTo": "https://workersandbox.mturk.com",
    }
    page = s.join(query)
    state = s.state(page)
    assert (
        "https://workersandbox.mturk.com" in s.client.get(page).headers["content-security-policy"]
    )
    state = s.call(page, "consent", agree=True, shown=state["shown"]).json()["state"]
    state = answer_all(s, page, state, lambda item: s.config.checks[0].expect)
    assert state["done"]["mturk"] == {
        "action": "https://workersandbox.mturk.com/mturk/externalSubmit",
        "assignmentId": "A1",
    }
    assert state["done"]["redirect"] is None
    elsewhere = s.client.post(
        "/join", json={"query": {**query, "workerId": "W2", "turkSubmitTo": "https://evil.example"}}
    )
    assert elsewhere.status_code == 400 and "turkSubmitTo must be" in elsewhere.json()["error"]


def test_a_study_of_its_own_links_gives_everyone_a_participant(in_process):
    s = in_process(name='"link"')
    first, second = s.join({}), s.join({})
    assert first != second
    state = s.state(first)
    declined = s.call(first, "consent", agree=False, shown=state["shown"]).json()["state"]
    assert declined["screen"] == "declined"
    assert s.call(first, "answer", text="higher", shown=declined["shown"]).status_code == 409
