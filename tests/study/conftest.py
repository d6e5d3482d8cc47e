"""What the study server's tests share: a small study (its pictures drawn once per session),
copies of it, and the study served in this process (Starlette's test client, through the same
guard and application as the server) or as ``adverbs study serve`` in a process of its own."""

from __future__ import annotations

import os
import queue
import re
import shutil
import signal
import subprocess
import sysconfig
import threading
import warnings
from pathlib import Path
from urllib.parse import urlsplit

import pytest

from adverbs import load_grammar
from adverbs.skills.study.app import make_app
from adverbs.skills.study.config import load_study
from adverbs.skills.study.guard import Guard
from adverbs.skills.study.init import draw_known_answers, study_file_text
from adverbs.skills.study.participants import Study
from adverbs.skills.study.pictures import draw_pictures
from adverbs.skills.study.store import StudyStore
from adverbs.skills.tasks.registry import get_task

ADVERBS = shutil.which("adverbs", path=sysconfig.get_path("scripts"))
ENV = {**os.environ, "OMP_NUM_THREADS": "1", "PYTHONUNBUFFERED": "1"}
TASK = get_task("ball-throw")
GRAMMAR = load_grammar(TASK.grammar)
PROLIFIC = {"STUDY_ID": "study1"}

# A study small enough to walk through in a test: 4 pairs, 3 for each participant, one
# practice pair, one known-answer check, a repeat after every 2nd label.
SMALL = {
    "pairs": 4,
    "pairs_per_participant": 3,
    "repeat_every": 2,
    "header_timeout_seconds": 1,
    "body_timeout_seconds": 1,
    "redirect_after_seconds": 3600,
    "completion_code": '"DONE1234"',
    "excluded_code": '"FAILED99"',
}


def edit(path: Path, **values) -> None:
    """Set top-level or table keys of a study file by name (the first line of each)."""
    text = path.read_text(encoding="utf-8")
    for key, value in values.items():
        value = value if isinstance(value, str) else str(value).lower()
        text, count = re.subn(rf"(?m)^#? ?{key} = .*$", f"{key} = {value}", text, count=1)
        assert count == 1, key
    path.write_text(text, encoding="utf-8")


def make_template(folder: Path) -> Path:
    """A small study with its pictures drawn."""
    practice, checks = draw_known_answers(TASK, GRAMMAR, 0, practice=1, checks=1)
    folder.mkdir(parents=True)
    (folder / "study.toml").write_text(
        study_file_text(TASK, "prolific", practice, checks), encoding="utf-8"
    )
    edit(folder / "study.toml", **SMALL)
    draw_pictures(load_study(folder), TASK)
    return folder


def copy_study(template: Path, folder: Path, **values) -> Path:
    shutil.copytree(template, folder)
    if values:
        edit(folder / "study.toml", **values)
    return folder


def prolific(pid: str, session: str | None = None) -> dict[str, str]:
    return {"PROLIFIC_PID": pid, "SESSION_ID": session or f"session-{pid}", **PROLIFIC}


class Served:
    """``adverbs study serve DIR --port 0`` in its own process."""

    def __init__(self, folder: Path, *args: str, startup: float = 120) -> None:
        self.folder = folder
        self.process = subprocess.Popen(
            [ADVERBS, "study", "serve", str(folder), "--port", "0", *args],
            stdin=subprocess.DEVNULL,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
            env=ENV,
        )
        self.lines: queue.Queue = queue.Queue()
        self.said: list[str] = []
        self.errors: list[str] = []
        threading.Thread(
            target=self._read, args=(self.process.stdout, self.said), daemon=True
        ).start()
        threading.Thread(
            target=self._read, args=(self.process.stderr, self.errors), daemon=True
        ).start()
        self.url = self.researcher = None
        try:
            while self.url is None:
                line = self.lines.get(timeout=startup)
                assert line is not None, f"the server ended first: {''.join(self.errors)}"
                if line.startswith("researcher's view: "):
                    self.researcher = line.split(": ", 1)[1].strip()
                if line.startswith("serving on "):
                    self.url = line.split()[2]
        except BaseException:
            self.process.kill()
            raise
        self.port = urlsplit(self.url).port

    def _read(self, stream, into: list[str]) -> None:
        for line in stream:
            into.append(line)
            if into is self.said:
                self.lines.put(line)
        if into is self.said:
            self.lines.put(None)

    def kill(self) -> None:
        """``kill -9``: nothing of the server gets to run."""
        self.process.send_signal(signal.SIGKILL)
        self.process.wait(timeout=30)

    def stop(self) -> tuple[int, str, str]:
        self.process.send_signal(signal.SIGINT)
        code = self.process.wait(timeout=30)
        return code, "".join(self.said), "".join(self.errors)

    def close(self) -> None:
        if self.process.poll() is None:
            self.process.kill()
            self.process.wait()


@pytest.fixture(scope="session")
def study_template(tmp_path_factory) -> Path:
    return make_template(tmp_path_factory.mktemp("template") / "study")


@pytest.fixture
def new_study(study_template, tmp_path):
    """``new_study(name="study", **keys)``: a copy of the small study with keys changed."""

    def make(folder: str = "study", /, **values) -> Path:
        return copy_study(study_template, tmp_path / folder, **values)

    return make


@pytest.fixture
def edit_study():
    return edit


@pytest.fixture
def served():
    running: list[Served] = []

    def serve(folder: Path, *args: str) -> Served:
        running.append(Served(folder, *args))
        return running[-1]

    yield serve
    for server in running:
        server.close()


class InProcess:
    """A study served in this process: ``client`` speaks to the guarded application."""

    def __init__(self, folder: Path) -> None:
        with warnings.catch_warnings():
            # Starlette's test client names the HTTP client it would rather have; httpx serves.
            warnings.simplefilter("ignore")
            from starlette.testclient import TestClient

        self.config = load_study(folder)
        self.store = StudyStore(folder)
        self.store.keep_plan(self.config)
        shelf = draw_pictures(self.config, TASK)
        self.study = Study(self.config, GRAMMAR, self.store, shelf)
        self.secret = self.store.researcher_secret()
        self.logged: list[str] = []
        app = Guard(
            make_app(self.study, self.secret),
            {"testserver"},
            {"http://testserver"},
            framed_by_mturk=self.config.platform.name == "mturk",
            log=folder / "errors.log",
            say=self.logged.append,
        )
        self.client = TestClient(app, raise_server_exceptions=False)

    def join(self, query: dict[str, str]) -> str:
        """The participant's page address."""
        answer = self.client.post("/join", json={"query": query})
        assert answer.status_code == 200, answer.text
        return "/" + answer.json()["url"]

    def call(self, page: str, name: str, **body):
        return self.client.post(page + name, json=body)

    def state(self, page: str) -> dict:
        answer = self.client.get(page + "state")
        assert answer.status_code == 200, answer.text
        return answer.json()


@pytest.fixture
def in_process(new_study):
    """``in_process(**keys)``: a copy of the small study served in this process."""
    made: list[InProcess] = []

    def make(folder: str = "study", /, **values) -> InProcess:
        made.append(InProcess(new_study(folder, **values)))
        return made[-1]

    yield make
    for study in made:
        study.client.close()
        study.store.close()
