"""The ``--web`` side of ``adverbs label`` and ``adverbs teach``: open the session, serve it, say
how it ended.

The address is printed once the first page is ready; the command then serves until the one
participant's session ends (the page says so, and the command ends with the terminal's exit
status), or, for a study folder, until Ctrl-C, when it says what each participant's file
holds.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import IO

from adverbs.skills.core.protocols import Task
from adverbs.skills.human.label_session import LabelSession
from adverbs.skills.human.teach import continuing, run_session
from adverbs.skills.human.teaching import TeachingSession
from adverbs.skills.human.web.app import PageApp
from adverbs.skills.human.web.label_app import LabelApp
from adverbs.skills.human.web.server import PageServer
from adverbs.skills.human.web.teach_app import TeachApp, TeachPage

__all__ = ["serve", "label_on_the_web", "teach_on_the_web", "LINGER"]

LINGER = 2.0
"""Seconds the server goes on after the session ended, so the page can fetch its last picture."""


def serve(app: PageApp, port: int, say: Callable[[str], None]) -> str:
    """Serve ``app`` until it is finished (``"finished"``) or Ctrl-C (``"interrupted"``);
    every session is closed either way."""
    try:
        server = PageServer(app, port)
    except BaseException:
        app.close()
        raise
    server.start()
    try:
        say(f"open {server.url(app.entry)} in a browser (Ctrl-C stops the server)")
        while not app.finished.wait(0.25):
            pass
        time.sleep(LINGER)
        return "finished"
    except KeyboardInterrupt:
        return "interrupted"
    finally:
        server.stop()
        app.close()


def _printer(stream: IO[str]) -> Callable[[str], None]:
    def say(text: str = "") -> None:
        print(text, file=stream, flush=True)

    return say


def label_on_the_web(
    task: Task,
    grammar,
    n: int,
    seed: int,
    out: Path | None,
    who: str,
    study: Path | None,
    port: int,
    plan: dict,
    pictures: bool = True,
    hide_numbers: bool = False,
    wait: bool = False,
    stdout: IO[str] | None = None,
    stderr: IO[str] | None = None,
) -> str:
    """Serve the labelling of ``out`` by ``who``, or of one file per name in ``study``.

    ``plan`` holds :meth:`LabelSession.open`'s ``order``, ``repeat_every`` and ``defaults``.
    Returns ``"complete"``, ``"quit"`` or ``"interrupted"`` (a study: ``"stopped"``).
    """
    say, note = _printer(stdout or sys.stdout), _printer(stderr or sys.stderr)

    def open_session(path: Path, name: str) -> LabelSession:
        session = LabelSession.open(
            path,
            grammar,
            task.task_space,
            seed,
            who=name,
            block=n,
            wait=wait and study is None,
            waiting=note,
            hint="wait for it to end, or pass --wait",
            **plan,
        )
        for warning in session.warnings:
            note(f"warning: {warning}")
        return session

    app = LabelApp(
        task,
        grammar,
        n,
        open_session,
        folder=study,
        pictures=pictures,
        hide_numbers=hide_numbers,
        stderr=stderr,
    )
    if study is None:
        assert out is not None, "one participant's page writes one file"
        page = app.open_page(out, who)
        if page.done:
            page.close()
            say(f"{out} already holds {page.session.labels} labels (asked for {n}).")
            return "complete"
        if page.session.history:
            say(f"resuming {out}: {page.session.labels} of {n} labels there.")
    else:
        say(f"study: each participant's labels go to {study}/NAME.jsonl")
    ended = serve(app, port, say)
    if study is not None:
        for name, page in sorted(app.by_name.items()):
            say(f"{page.session.path}: {page.session.labels} of {n} labels ({name})")
        return "stopped"
    status = "interrupted" if ended == "interrupted" else page.status
    labels = page.session.labels
    if status == "complete":
        say(f"{out} holds {labels} labels.")
    else:
        say(
            f"stopped ({status}): {out} holds {labels} of {n} labels; run the same command "
            f"again to go on."
        )
    return status


def teach_on_the_web(
    task: Task,
    grammar,
    grounding,
    out: Path,
    target,
    start,
    header: dict,
    port: int,
    pictures: bool = True,
    max_steps: int = 30,
    hide_numbers: bool = False,
    update: str = "posterior",
    stdout: IO[str] | None = None,
    stderr: IO[str] | None = None,
) -> str:
    """Serve one teaching session in ``out``; return how it ended (as ``teach`` does)."""
    say = _printer(stdout or sys.stdout)

    def drive(session: TeachingSession) -> str:
        return _serve_teaching(session, port, max_steps, hide_numbers, say)

    settings = {"header": header, "pictures": pictures, "update": update, "stderr": stderr}
    status, _ = run_session(drive, task, grammar, grounding, out, target, start, **settings)
    return status


def _serve_teaching(
    session: TeachingSession,
    port: int,
    max_steps: int,
    hide_numbers: bool,
    say: Callable[[str], None],
) -> str:
    app = TeachApp()
    try:
        page = app.add(TeachPage(session, max_steps, hide_numbers))
    except BaseException:
        session.finish("failed")
        raise
    if session.transcript.resumed:
        say(continuing(session))
    say(f"transcript: {session.transcript.path}")
    if page.done:
        app.close()
    else:
        ended = serve(app, port, say)
        if ended == "interrupted":
            page.status = "interrupted"
    say(f"session {page.status}; transcript saved to {session.transcript.path}")
    return page.status
