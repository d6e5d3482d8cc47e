"""A participant in a real browser: from Prolific's link through the consent, the practice pair,
the pairs and a known-answer check to the completion code; a second participant whose link
shows only their own. ``adverbs study serve`` runs as a researcher runs it; headless Chromium
(Debian's ``chromium``) is driven through Playwright, with the keyboard. The test skips only
when chromium is missing."""

from __future__ import annotations

import shutil

import httpx
import pytest

from adverbs import load_grammar
from adverbs.skills.labels.label_file import read_label_records
from adverbs.skills.study.config import load_study
from adverbs.skills.tasks.registry import get_task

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


@pytest.fixture(scope="module")
def browser():
    if CHROMIUM is None:
        pytest.skip("Debian's chromium is not installed ('apt-get install -y chromium')")
    from playwright.sync_api import sync_playwright

    with sync_playwright() as playwright:
        launched = playwright.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        yield launched
        launched.close()


def expect(locator):
    from playwright.sync_api import expect as playwright_expect

    return playwright_expect(locator)


def say(page, text: str) -> None:
    page.keyboard.type(text, delay=10)
    page.keyboard.press("Enter")


def test_a_participant_walks_from_the_prolific_link_to_the_completion_code(
    new_study, served, browser, cli, tmp_path
):
    folder = new_study()
    config = load_study(folder)
    check, practice = config.checks[0].expect, config.practice[0].expect
    server = served(folder)
    context = browser.new_context()
    page = context.new_page()
    page.goto(f"{server.url}?PROLIFIC_PID=5f00aa11&STUDY_ID=st1&SESSION_ID=se1")
    page.wait_for_url("**/p/*/")
    mine = page.url
    expect(page.locator("#consent-title")).to_be_focused()
    expect(page.locator("#consent-text")).to_contain_text("invited to a study")
    expect(page.locator("#work")).to_be_hidden()
    page.keyboard.press("Tab")
    expect(page.locator("#agree")).to_be_focused()
    page.keyboard.press("Enter")

    progress, message, phrase = (
        page.locator("#progress"),
        page.locator("#message"),
        page.locator("#phrase"),
    )
    expect(progress).to_have_text("practice")
    expect(page.locator("#practice-note")).to_contain_text("Practice 1 of 1")
    page.wait_for_function("() => document.querySelector('#picture').naturalWidth > 0")
    shown = page.get_attribute("#picture", "src")
    expect(phrase).to_be_focused()
    page.keyboard.type("much fastr", delay=10)
    expect(page.locator("#error-echo mark")).to_have_text("fastr")
    page.keyboard.press("Control+A")
    page.keyboard.press("Backspace")
    say(page, practice)
    expect(message).to_contain_text("Practice: you said")
    expect(progress).to_have_text("pair 1 of 3")

    page.keyboard.press("Alt+S")
    expect(message).to_have_text("Saved: no difference worth a word.")
    expect(progress).to_have_text("pair 2 of 3")
    page.keyboard.press("Alt+U")
    expect(progress).to_have_text("pair 1 of 3")
    hostile = "<img src=x onerror=window.hacked=1> faster"
    say(page, hostile)
    expect(page.locator("#error-echo")).to_have_text(hostile)
    assert page.locator("#error img").count() == 0 and page.evaluate("window.hacked") is None
    page.keyboard.press("Control+A")
    page.keyboard.press("Backspace")
    # Every answer from here on fits the check, whichever pair is the check.
    for _ in range(10):
        if page.locator("#done").is_visible():
            break
        with page.expect_response(lambda response: response.url.endswith("/answer")):
            say(page, check)
        page.wait_for_function("() => !document.body.hasAttribute('aria-busy')")
    expect(page.locator("#done-title")).to_be_focused()
    expect(page.locator("#done-code")).to_have_text("DONE1234")
    link = page.get_attribute("#done-link", "href")
    assert link == "https://app.prolific.com/submissions/complete?cc=DONE1234"
    expect(page.locator("#done-countdown")).to_contain_text("you are taken there in")

    # A second participant: their own page, nothing of the first's.
    other = browser.new_context().new_page()
    other.goto(f"{server.url}?PROLIFIC_PID=6e00bb22&STUDY_ID=st1&SESSION_ID=se2")
    other.wait_for_url("**/p/*/")
    assert other.url != mine
    expect(other.locator("#consent")).to_be_visible()
    state = other.evaluate("fetch('state').then(r => r.json())")
    assert state["screen"] == "consent" and state["progress"]["answered"] == 0
    assert mine.split("/p/")[1].strip("/") not in str(state)
    # The first's picture address is signed for the first's link: under the second's, nothing.
    assert other.evaluate("a => fetch(a).then(r => r.status)", shown) == 404
    # The first participant's platform id from the second's browser, in another session.
    other.goto(f"{server.url}?PROLIFIC_PID=5f00aa11&STUDY_ID=st1&SESSION_ID=se2")
    expect(other.locator("#entry-error")).to_contain_text("another session")
    # Coming back through their own link, the first participant is where they were.
    page.goto(f"{server.url}?PROLIFIC_PID=5f00aa11&STUDY_ID=st1&SESSION_ID=se1")
    page.wait_for_url(mine)
    expect(page.locator("#done-code")).to_have_text("DONE1234")

    status = httpx.get(server.researcher + "status.json")
    first = status.json()["participants"][0]
    assert first["completed_at"] and first["checks_passed"] == 1 and not first["excluded"]
    code, _, err = cli("study", "export", str(folder), "--out", str(tmp_path / "out"))
    assert code == 0, err
    records = read_label_records(tmp_path / "out" / "P0001.jsonl", GRAMMAR, TASK.task_space)
    assert len(records.answers) == 3 and records.withdrawn == 1 and len(records.repeats) == 1
    assert [r["phrase"] for r in records.rejected] == [hostile]
