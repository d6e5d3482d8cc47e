"""``adverbs study serve`` as a process of its own: sockets that stall get their timeouts,
``kill -9`` in the middle of answers and a restart lose nothing, and the command's own
refusals (an address nobody can reach, a port taken, a second server of one study)."""

from __future__ import annotations

import json
import socket
import sqlite3
import threading
import time

import httpx

from adverbs import load_grammar
from adverbs.skills.labels.label_file import read_label_records
from adverbs.skills.tasks.registry import get_task

TASK = get_task("ball-throw")
GRAMMAR = load_grammar(TASK.grammar)


def prolific(pid: str) -> dict[str, str]:
    return {"PROLIFIC_PID": pid, "STUDY_ID": "study1", "SESSION_ID": f"s-{pid}"}


def exchange(port: int, pieces: list[bytes], pause: float = 0.0, wait: float = 8.0):
    """Send ``pieces`` (``pause`` seconds apart) and read until the server closes: the
    response's status (``None`` for none) and the seconds it took."""
    started = time.monotonic()
    with socket.create_connection(("127.0.0.1", port), timeout=wait) as sock:
        try:
            for piece in pieces:
                sock.sendall(piece)
                time.sleep(pause)
        except OSError:  # the server closed while a slow client was still sending
            pass
        received = b""
        try:
            while chunk := sock.recv(65536):
                received += chunk
        except (ConnectionResetError, TimeoutError):
            pass
    status = int(received.split()[1]) if received.startswith(b"HTTP/1.1 ") else None
    return status, time.monotonic() - started, received


def test_stalled_heads_and_bodies_get_their_timeouts(new_study, served):
    server = served(new_study())
    host = f"Host: 127.0.0.1:{server.port}\r\n".encode()
    status, seconds, _ = exchange(server.port, [])  # connects, sends nothing
    assert status == 408 and seconds < 5
    head = [b"GET / HTTP/1.1\r\n", host] + [b"X-Slow: 1\r\n"] * 20
    status, seconds, _ = exchange(server.port, head, pause=0.3)  # a header every 0.3 s
    assert status == 408 and seconds < 5
    promised = (
        b"POST /join HTTP/1.1\r\n"
        + host
        + (b'Content-Type: application/json\r\nContent-Length: 200\r\n\r\n{"query": ')
    )
    status, seconds, received = exchange(server.port, [promised])
    assert status == 408 and b"did not arrive within" in received and seconds < 5
    huge = (
        b"POST /join HTTP/1.1\r\n"
        + host
        + (b"Content-Type: application/json\r\nContent-Length: 999999999\r\n\r\n")
    )
    status, _, _ = exchange(server.port, [huge])
    assert status == 413
    status, _, received = exchange(
        server.port, [b"GET /p/%00/state HTTP/1.1\r\n" + host + b"Connection: close\r\n\r\n"]
    )
    assert status == 404 and b'"error"' in received
    status, _, _ = exchange(server.port, [b"\x00\xff garbage\r\n\r\n"])
    assert status == 400
    # Still serving, and the researcher's terminal saw no traceback.
    assert httpx.get(f"{server.url}health").json() == {"ok": True}
    code, said, errors = server.stop()
    assert code == 0 and "stopped: 0 participant(s)" in said
    assert "Traceback" not in errors, errors


def _participant(base: str, pid: str, acknowledged: list, stop: threading.Event) -> None:
    """Answer everything shown, recording each answer the server acknowledged."""
    with httpx.Client(base_url=base, timeout=10) as client:
        try:
            page = "/" + client.post("/join", json={"query": prolific(pid)}).json()["url"]
            state = client.get(page + "state").json()
            state = client.post(page + "consent", json={"agree": True, "shown": 0}).json()["state"]
            while state["screen"] != "done" and not stop.is_set():
                answer = client.post(
                    page + "answer", json={"text": "much faster", "shown": state["shown"]}
                )
                if answer.status_code != 200:
                    return
                acknowledged.append((pid, state["shown"]))
                state = answer.json()["state"]
        except httpx.HTTPError:  # the server was killed under us
            return


def test_kill_9_in_the_middle_and_a_restart_lose_nothing(new_study, served, cli, tmp_path):
    folder = new_study(pairs_per_participant=4, repeat_every=2)
    server = served(folder)
    acknowledged: list[tuple[str, int]] = []
    stop = threading.Event()
    people = [f"w{i}" for i in range(8)]
    threads = [
        threading.Thread(target=_participant, args=(server.url, pid, acknowledged, stop))
        for pid in people
    ]
    for thread in threads:
        thread.start()
    deadline = time.monotonic() + 60
    while len(acknowledged) < 20 and time.monotonic() < deadline:
        time.sleep(0.01)
    server.kill()  # in the middle of the answers
    stop.set()
    for thread in threads:
        thread.join(timeout=30)
    assert len(acknowledged) >= 20
    db = sqlite3.connect(folder / "study.sqlite3")
    stored = set(
        db.execute(
            "SELECT p.platform_id, e.version FROM events e JOIN participants p "
            "ON p.id = e.participant WHERE e.kind = 'answer'"
        )
    )
    assert set(acknowledged) <= stored  # every answer acknowledged was on disk
    db.close()

    again = served(folder)  # every participant resumes where the store has them
    assert again.researcher.split("/researcher/")[1] == server.researcher.split("/researcher/")[1]
    with httpx.Client(base_url=again.url, timeout=10) as client:
        for pid in people:
            joined = client.post("/join", json={"query": prolific(pid)})
            if joined.status_code != 200:
                continue  # killed before their join was acknowledged
            page = "/" + joined.json()["url"]
            state = client.get(page + "state").json()
            mine = [shown for who, shown in acknowledged if who == pid]
            assert not mine or state["shown"] > max(mine)
            while state["screen"] in ("consent", "practice", "pair"):
                call = "consent" if state["screen"] == "consent" else "answer"
                body = {"agree": True} if call == "consent" else {"text": "much faster"}
                answer = client.post(page + call, json={**body, "shown": state["shown"]})
                assert answer.status_code == 200, answer.text
                state = answer.json()["state"]
            assert state["screen"] == "done"
    code, _, err = again.stop()
    assert code == 0 and "Traceback" not in err
    code, _, err = cli("study", "export", str(folder), "--out", str(tmp_path / "out"))
    assert code == 0, err
    for path in sorted((tmp_path / "out").glob("P*.jsonl")):
        records = read_label_records(path, GRAMMAR, TASK.task_space)  # no pair answered twice
        assert len(records.answers) == 4 and len(records.repeats) == 2, path


def test_the_command_refuses_what_it_cannot_serve(new_study, served, cli):
    folder = new_study()
    code, _, err = cli("study", "serve", str(folder), "--host", "0.0.0.0")
    assert code == 2 and "give --base-url" in err
    code, _, err = cli("study", "serve", str(folder), "--base-url", "ftp://example.org/")
    assert code == 2 and "--base-url must be an http(s) address" in err
    server = served(folder, "--base-url", "https://study.example.org/lab/")
    link = next(line for line in server.said if line.startswith("participants' link"))
    assert "https://study.example.org/lab/?PROLIFIC_PID={{%PROLIFIC_PID%}}" in link
    proxied = httpx.get(f"{server.url}health", headers={"host": "study.example.org"})
    assert proxied.status_code == 200
    foreign = httpx.get(f"{server.url}health", headers={"host": "other.example.org"})
    assert foreign.status_code == 403
    code, _, err = cli("study", "serve", str(folder), "--port", "0")
    assert code == 2 and "being written by another process" in err
    assert "stop the server of this study first" in err
    code, _, err = cli("study", "serve", str(new_study("other")), "--port", str(server.port))
    assert code == 2 and f"cannot listen on 127.0.0.1:{server.port}" in err
    code, out, _ = cli("study", "status", str(folder), "--json")
    assert code == 0 and json.loads(out)["totals"]["participants"] == 0
