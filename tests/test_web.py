"""``adverbs label --web`` and ``adverbs teach --web`` used to the end in a real browser.

The commands run as a user runs them, each in its own process; headless Chromium (Debian's
``chromium`` package, which ``.ci/run`` installs) is driven through Playwright, with the
keyboard alone: typing, Enter, Alt+S (same), Alt+U (undo), Alt+G (good). The browser tests skip
only when chromium is missing; the HTTP checks need no browser.
"""

from __future__ import annotations

import http.client
import json
import os
import queue
import re
import shutil
import signal
import subprocess
import sysconfig
import threading
from pathlib import Path
from urllib.parse import urlsplit

import pytest

from adverbs import load_grammar
from adverbs.skills.human.study import StudyPlan
from adverbs.skills.human.transcript import read_transcript
from adverbs.skills.human.web.pages import PartError, compose, page
from adverbs.skills.labels.label_file import read_label_records
from adverbs.skills.tasks.registry import get_task

ADVERBS = shutil.which("adverbs", path=sysconfig.get_path("scripts"))
ENV = {**os.environ, "OMP_NUM_THREADS": "1", "ADVERBS_HISTORY": "", "PYTHONUNBUFFERED": "1"}
CHROMIUM = shutil.which("chromium")
CHROMIUM_ARGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--no-first-run",
    "--disable-sync",
]
TASK = get_task("ball-throw")
GRAMMAR = load_grammar(TASK.grammar)


class Served:
    """``adverbs ARGS --web --port 0`` in its own process, with the address it printed."""

    def __init__(self, *args: str, cwd: Path | None = None, startup: float = 180) -> None:
        self.process = subprocess.Popen(
            [ADVERBS, *args, "--web", "--port", "0"],
            stdin=subprocess.DEVNULL,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
            env=ENV,
            cwd=cwd,
        )
        self.lines: queue.Queue = queue.Queue()
        self.said: list[str] = []
        threading.Thread(target=self._read, daemon=True).start()
        self.url = None
        try:
            while self.url is None:
                line = self.lines.get(timeout=startup)
                assert line is not None, f"the command ended first: {self.process.stderr.read()}"
                if line.startswith("open http://127.0.0.1:"):
                    self.url = line.split()[1]
        except BaseException:
            self.process.kill()
            raise
        address = urlsplit(self.url)
        self.host, self.port, self.entry = address.hostname, address.port, address.path

    def _read(self) -> None:
        for line in self.process.stdout:
            self.said.append(line)
            self.lines.put(line)
        self.lines.put(None)

    def wait(self, timeout: float = 60) -> tuple[int, str, str]:
        code = self.process.wait(timeout=timeout)
        return code, "".join(self.said), self.process.stderr.read()

    def interrupt(self) -> tuple[int, str, str]:
        self.process.send_signal(signal.SIGINT)
        return self.wait()

    def close(self) -> None:
        if self.process.poll() is None:
            self.process.kill()
            self.process.wait()


@pytest.fixture
def served():
    running = []

    def serve(*args: str, **keywords) -> Served:
        running.append(Served(*args, **keywords))
        return running[-1]

    yield serve
    for server in running:
        server.close()


@pytest.fixture(scope="module")
def browser():
    if CHROMIUM is None:
        pytest.skip(
            "Debian's chromium is not installed ('apt-get install -y chromium'): the "
            "web page tests drive a real browser"
        )
    from playwright.sync_api import sync_playwright

    with sync_playwright() as playwright:
        launched = playwright.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        yield launched
        launched.close()


def error_column(text: str) -> int:
    from adverbs import AdverbError

    with pytest.raises(AdverbError) as refused:
        GRAMMAR.parse(text)
    return refused.value.column


def expect(locator):
    from playwright.sync_api import expect as playwright_expect

    return playwright_expect(locator)


def adverbs(*args: str):
    return subprocess.run([ADVERBS, *args], capture_output=True, text=True, env=ENV, timeout=120)


def retype(page, text: str) -> None:
    """Replace what the phrase field holds, with the keyboard, a key at a time."""
    page.keyboard.press("Control+A")
    page.keyboard.press("Backspace")
    page.keyboard.type(text, delay=15)


def picture_loaded(page, selector: str) -> None:
    page.wait_for_function(
        "selector => document.querySelector(selector).naturalWidth > 0", arg=selector
    )


# label --------------------------------------------------------------------------------------


def test_a_person_labels_ball_throw_in_the_browser_to_the_end(tmp_path, browser, served):
    labels = tmp_path / "alice.jsonl"
    server = served(
        "label",
        "ball-throw",
        "--pairs",
        "3",
        "--seed",
        "2",
        "--who",
        "alice",
        "--repeat-every",
        "2",
        "--out",
        str(labels),
    )
    page = browser.new_page()
    page.goto(server.url)
    progress, phrase, message = (
        page.locator("#progress"),
        page.locator("#phrase"),
        page.locator("#message"),
    )
    expect(progress).to_have_text("label 1 of 3 · alice")
    expect(page.locator("#instructions")).to_contain_text("faster / slower; higher / lower")
    picture_loaded(page, "#picture")
    expect(page.locator("#summary-first")).to_contain_text("hit the wall")
    expect(phrase).to_be_focused()
    page.keyboard.press("Tab")  # focus moves on and shows where it is
    expect(page.locator("#commit")).to_be_focused()
    assert page.eval_on_selector("#commit", "b => getComputedStyle(b).outlineStyle") == "solid"
    page.keyboard.press("Shift+Tab")
    expect(phrase).to_be_focused()

    # As the person types, the grammar reads the phrase; a misspelt word is marked.
    page.keyboard.type("much hihger", delay=15)
    expect(page.locator("#error-message")).to_contain_text("unknown word 'hihger'")
    expect(page.locator("#error-echo mark")).to_have_text("hihger")
    expect(page.locator("#error-column")).to_have_text("column 6")
    retype(page, "a little faster and much higher")
    expect(page.locator("#reading")).to_have_text("reads as: 1·faster + 3·higher")
    expect(page.locator("#error")).to_be_hidden()
    first_picture = page.get_attribute("#picture", "src")
    page.keyboard.press("Enter")
    expect(progress).to_have_text("label 2 of 3 · alice")
    expect(message).to_have_text("Saved 'a little faster and much higher' (1·faster + 3·higher).")
    expect(phrase).to_be_focused()
    expect(phrase).to_have_value("")

    # Undo: the same pair is shown again, and answered anew.
    page.keyboard.press("Alt+U")
    expect(progress).to_have_text("label 1 of 3 · alice")
    expect(message).to_contain_text("Took back your answer 'a little faster and much higher'")
    assert page.get_attribute("#picture", "src").split("?")[0] == first_picture.split("?")[0]
    page.keyboard.type("much higher", delay=15)
    page.keyboard.press("Enter")
    expect(progress).to_have_text("label 2 of 3 · alice")

    # A refused phrase, committed: kept in the field and in the file; its markup is text.
    hostile = "<img src=x onerror=window.hacked=1> faster"
    page.keyboard.type(hostile, delay=5)
    page.keyboard.press("Enter")
    column = error_column(hostile)
    expect(page.locator("#error-column")).to_have_text(f"column {column}")
    expect(page.locator("#error-echo mark")).to_have_text(hostile[column - 1])
    expect(page.locator("#error-echo")).to_have_text(hostile)
    expect(phrase).to_have_value(hostile)
    expect(phrase).to_be_focused()
    assert page.locator("#error img, #message img").count() == 0
    assert page.evaluate("window.hacked") is None

    page.keyboard.press("Alt+S")  # same: no difference worth a word
    expect(message).to_have_text("Saved: no difference worth a word.")
    expect(progress).to_have_text("label 2 of 3 · alice")
    expect(phrase).to_have_value("")
    for said in ("slower", "lower"):  # the second label, then the repeat it calls for
        page.keyboard.type(said, delay=15)
        page.keyboard.press("Enter")
        expect(message).to_contain_text(f"Saved '{said}'")
        expect(progress).to_have_text("label 3 of 3 · alice")
    page.keyboard.type("a little slower", delay=15)
    page.keyboard.press("Enter")
    expect(page.locator("#done-title")).to_have_text("Finished")
    expect(page.locator("#done-title")).to_be_focused()
    expect(page.locator("#done-message")).to_contain_text("All 3 labels are saved")
    code, out, err = server.wait()
    assert code == 0, err
    assert f"{labels} holds 3 labels." in out

    records = read_label_records(labels, GRAMMAR, TASK.task_space)
    plan = StudyPlan("shuffled", "alice", 2, 3, 2)
    order = [plan.pair_at_position(i) for i in range(4)]
    assert [(a.pair, a.phrase) for a in records.answers] == [
        (order[0], "much higher"),
        (order[1], None),
        (order[2], "slower"),
        (order[3], "a little slower"),
    ]
    assert [(a.pair, a.phrase) for a in records.repeats] == [(order[0], "lower")]
    assert records.withdrawn == 1 and records.study["labeller"] == "alice"
    (rejected,) = records.rejected
    assert rejected["phrase"] == hostile and rejected["pair"] == order[1]
    assert rejected["error"]["column"] == error_column(hostile)
    assert rejected["seconds"] > 0
    assert all(a.seconds > 0 and a.labeller == "alice" for a in records.answers + records.repeats)

    fit = adverbs(
        "fit",
        "ball-throw",
        "--labels",
        str(labels),
        "--regressor",
        "linear",
        "--out",
        str(tmp_path / "alice.model"),
    )
    assert fit.returncode == 0 and "on 3 labelled pairs" in fit.stdout, fit.stderr
    agreement = adverbs("agreement", "ball-throw", str(labels), "--csv")
    assert agreement.returncode == 0, agreement.stderr
    rows = agreement.stdout.splitlines()
    assert rows[1].startswith(f"{labels},alice,itself,speed,1,")


def test_two_participants_label_at_once_on_a_study_server(tmp_path, browser, served):
    folder = tmp_path / "study"
    server = served(
        "label",
        "ball-throw",
        "--pairs",
        "2",
        "--seed",
        "0",
        "--repeat-every",
        "0",
        "--hide-numbers",
        "--study",
        str(folder),
    )
    pages = {}
    for name in ("P01", "P02"):
        page = browser.new_context().new_page()  # a browser of their own, as two people have
        page.goto(server.url)
        expect(page.locator("#name")).to_be_focused()
        page.keyboard.type(name, delay=15)
        page.keyboard.press("Enter")
        expect(page.locator("#progress")).to_have_text(f"label 1 of 2 · {name}")
        picture_loaded(page, "#picture")
        expect(page.locator("#summaries")).to_be_hidden()  # --hide-numbers: the picture only
        pages[name] = page
    stranger = browser.new_context().new_page()
    stranger.goto(server.url)
    stranger.keyboard.type("../P01", delay=15)
    stranger.keyboard.press("Enter")
    expect(stranger.locator("#join-error")).to_contain_text("a name is 1 to 40 letters")

    said = {"P01": ["higher", "faster"], "P02": ["much lower", "a little slower"]}
    for turn in range(2):
        for name, page in pages.items():
            page.keyboard.type(said[name][turn], delay=15)
            page.keyboard.press("Enter")
            if turn == 0:
                expect(page.locator("#message")).to_contain_text(f"Saved '{said[name][turn]}'")
                expect(page.locator("#progress")).to_have_text(f"label 2 of 2 · {name}")
    for page in pages.values():
        expect(page.locator("#done-title")).to_have_text("Finished")
    code, out, err = server.interrupt()
    assert code == 0, err
    for name in pages:
        assert f"{folder / name}.jsonl: 2 of 2 labels ({name})" in out
        records = read_label_records(folder / f"{name}.jsonl", GRAMMAR, TASK.task_space)
        plan = StudyPlan("shuffled", name, 0, 2, 0)
        assert [(a.pair, a.phrase, a.labeller) for a in records.answers] == [
            (plan.pair_at_position(i), said[name][i], name) for i in range(2)
        ]


# teach --------------------------------------------------------------------------------------


def test_a_person_teaches_fetch_slide_in_the_browser_to_the_end(tmp_path, browser, served):
    out = tmp_path / "session"
    server = served("teach", "fetch-slide", "--seed", "1", "--out", str(out))
    page = browser.new_page()
    page.goto(server.url)
    expect(page.locator("#progress")).to_have_text("execution 0 · 0 correction(s)")
    picture_loaded(page, "#latest-picture")
    expect(page.locator("#previous")).to_be_hidden()
    expect(page.locator("#target")).to_contain_text("target:")
    expect(page.locator("#phrase")).to_be_focused()
    page.keyboard.type("a little more to the lefft", delay=15)
    expect(page.locator("#error-echo mark")).to_have_text("lefft")
    retype(page, "a little more to the left")
    expect(page.locator("#reading")).to_have_text("reads as: 1·left")
    page.keyboard.press("Enter")
    expect(page.locator("#message")).to_contain_text("1·left: δτ = [")
    done = page.locator("#done-title")
    expect(page.locator("#progress")).to_have_text("execution 1 · 1 correction(s)")
    reached = page.locator("#done").is_visible()
    if not reached:
        picture_loaded(page, "#previous-picture")
        expect(page.locator("#previous-title")).to_have_text("previous: execution 0")
        page.keyboard.press("Alt+G")
    expect(done).to_have_text("Finished")
    code, _, err = server.wait()
    assert code == 0, err
    transcript = read_transcript(out)
    assert transcript["status"] == ("reached" if reached else "good")
    assert transcript["corrections"] == 1
    assert [p["text"] for p in transcript["steps"][0]["phrases"]] == ["a little more to the left"]


def test_a_person_labels_and_teaches_fetch_place_in_the_browser(tmp_path, browser, served):
    labels = tmp_path / "place.jsonl"
    server = served("label", "fetch-place", "--pairs", "1", "--out", str(labels))
    page = browser.new_page()
    page.goto(server.url)
    expect(page.locator("#instructions")).to_contain_text("further / closer")
    picture_loaded(page, "#picture")
    expect(page.locator("#summary-first")).to_contain_text("than at its start")
    page.keyboard.type("much higher, a bit to the left and closer", delay=10)
    expect(page.locator("#reading")).to_have_text("reads as: 3·higher + 1·left + 2·closer")
    page.keyboard.press("Enter")
    expect(page.locator("#done-title")).to_have_text("Finished")
    assert server.wait()[0] == 0
    records = [json.loads(line) for line in labels.read_text().splitlines() if line.strip()]
    (saved,) = [record for record in records if "kind" not in record]
    assert saved["phrase"] == "much higher, a bit to the left and closer"
    assert saved["axes"] == ["height", "side", "reach"]

    out = tmp_path / "session"
    server = served("teach", "fetch-place", "--seed", "1", "--out", str(out))
    page = browser.new_page()
    page.goto(server.url)
    expect(page.locator("#progress")).to_have_text("execution 0 · 0 correction(s)")
    picture_loaded(page, "#latest-picture")
    page.keyboard.type("a little higher and further away", delay=10)
    expect(page.locator("#reading")).to_have_text("reads as: 1·higher + 2·further")
    page.keyboard.press("Enter")
    expect(page.locator("#progress")).to_have_text("execution 1 · 1 correction(s)")
    if not page.locator("#done").is_visible():
        page.keyboard.press("Alt+G")
    expect(page.locator("#done-title")).to_have_text("Finished")
    code, _, err = server.wait()
    assert code == 0, err
    assert read_transcript(out)["corrections"] == 1


# the server -----------------------------------------------------------------------------------


def _request(
    server: Served, method: str, path: str, body: bytes | None = None, headers: dict | None = None
) -> tuple[int, dict, bytes]:
    connection = http.client.HTTPConnection(server.host, server.port, timeout=30)
    headers = {"Host": f"127.0.0.1:{server.port}", **(headers or {})}
    connection.request(method, path, body=body, headers=headers)
    response = connection.getresponse()
    data = response.read()
    connection.close()
    return response.status, dict(response.getheaders()), data


def test_the_server_answers_its_own_pages_only(tmp_path, served):
    labels = tmp_path / "bob.jsonl"
    server = served(
        "label", "ball-throw", "--pairs", "2", "--who", "bob", "--no-pictures", "--out", str(labels)
    )
    page = server.entry
    assert server.host == "127.0.0.1" and page.startswith("/s/")
    status, headers, _ = _request(server, "GET", "/")
    assert status == 303 and headers["Location"] == page
    status, headers, body = _request(server, "GET", page + "state")
    assert status == 200 and json.loads(body)["who"] == "bob"
    assert "default-src 'none'" in headers["Content-Security-Policy"]
    assert headers["X-Content-Type-Options"] == "nosniff"
    check = json.dumps({"text": "faster"}).encode()
    json_type = {"Content-Type": "application/json"}
    status, _, body = _request(server, "POST", page + "check", check, json_type)
    assert status == 200 and json.loads(body) == {"kind": "phrase", "reading": "2·faster"}

    # A page of another site, or a name of another site resolving here, is refused.
    status, _, body = _request(server, "GET", page + "state", headers={"Host": "evil.example"})
    assert status == 403 and b"127.0.0.1 or localhost only" in body
    status, _, _ = _request(
        server, "POST", page + "answer", check, {**json_type, "Origin": "http://evil.example"}
    )
    assert status == 403
    status, _, _ = _request(
        server, "POST", page + "answer", check, {**json_type, "Sec-Fetch-Site": "cross-site"}
    )
    assert status == 403
    status, _, _ = _request(
        server,
        "POST",
        page + "answer",
        b"text=faster",
        {"Content-Type": "application/x-www-form-urlencoded"},
    )
    assert status == 415
    for path in (
        "/s/not-a-token/state",
        page + "picture/..%2F..%2Fbob.jsonl",
        "/static/..%2Fapp.py",
        "/static/page.py",
        "/static/parts/head.html",
        "/static/parts%2Fhead.html",
    ):
        assert _request(server, "GET", path)[0] == 404, path
    status, headers, body = _request(server, "GET", "/static/page.js")
    assert status == 200 and headers["Content-Type"].startswith("text/javascript")
    assert b"textContent" in body and b"innerHTML" not in body

    code, out, _ = server.interrupt()
    assert code == 130 and "stopped (interrupted)" in out
    assert not labels.exists()  # a page left without an answer leaves no file


PAGES = [("adverbs.skills.human.web", name) for name in ("join.html", "label.html", "teach.html")]
PAGES += [("adverbs.skills.study", name) for name in ("entry.html", "study.html")]


@pytest.mark.parametrize("package, name", PAGES)
def test_every_page_is_whole_with_the_parts_it_shares_put_in(package, name):
    text = page(package, name).decode()
    assert text.startswith("<!DOCTYPE html>\n") and text.rstrip().endswith("</html>")
    assert "<!-- part" not in text and "$" not in text
    ids = re.findall(r'\bid="([^"]+)"', text)
    assert len(ids) == len(set(ids)), name
    scripts = re.findall(r'<script src="([^"]+)"', text)
    assert [Path(script).name for script in scripts][0] == "phrase.js"  # the page's own after it


def test_a_page_that_names_a_missing_part_or_leaves_out_a_value_is_refused_with_where():
    with pytest.raises(PartError, match="label.html: there is no part 'nothing'"):
        compose("<main>\n  <!-- part nothing -->\n</main>", "label.html")
    with pytest.raises(PartError, match="label.html: part 'head' wants a value for 'static'"):
        compose('<!-- part head title="t" script="page.js" -->', "label.html")
    filled = compose('  <!-- part phrase-form question="Q?" button="B" -->', "teach.html")
    assert '  <form id="phrase-form"' in filled and '<label for="phrase">Q?</label>' in filled
