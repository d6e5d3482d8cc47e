"""Load on ``adverbs study serve``: simulated participants over loopback.

Participants arrive at times drawn uniformly over ``--arrival`` seconds, join through Prolific's
link, agree, and answer everything they are shown, each thinking ``--think LOW HIGH`` seconds
(uniform) per answer, while their page checks the phrase being typed ``--typing`` times; after
each answer they fetch the next pair's picture, as the page does. The server runs as a
researcher runs it, in its own process, on 127.0.0.1; every request goes to it alone, and the
run stops by itself (``--time-limit``). Run::

    python benchmarks/study_load.py [--participants 100] [--arrival 60] [--pool 100]
        [--per-participant 50] [--think 4 12] [--task fetch-slide] [--keep DIR] [--json FILE]

Prints answers per second, latency percentiles (the answer's round trip, the picture's, and
Enter to the next pair: both), the server's memory per participant, the answers lost (answered
200 but not in the store) or doubled (a pair answered twice by one participant), and each pair's
share of the labels against the balanced share ``participants x per-participant / pool``.
``--keep DIR`` keeps the study folder, so a second run draws no pictures.
"""

from __future__ import annotations

import argparse
import asyncio
import json
import os
import re
import shutil
import signal
import sqlite3
import subprocess
import sys
import sysconfig
import tempfile
import time
from pathlib import Path

import httpx
import numpy as np

ADVERBS = shutil.which("adverbs", path=sysconfig.get_path("scripts")) or "adverbs"


def percentile(values: list[float], q: float) -> float:
    return float(np.percentile(values, q)) if values else float("nan")


def rss_mib(pid: int) -> float:
    text = Path(f"/proc/{pid}/status").read_text()
    return int(re.search(r"VmRSS:\s+(\d+) kB", text).group(1)) / 1024


def prepare(folder: Path, args) -> None:
    """A study for the run: made with `adverbs study init`, its keys set for the load."""
    if not (folder / "study.toml").exists():
        subprocess.run([ADVERBS, "study", "init", str(folder), "--task", args.task], check=True)
    else:
        for stale in folder.glob("study.sqlite3*"):
            stale.unlink()
    text = (folder / "study.toml").read_text()
    values = {
        "pairs": args.pool,
        "pairs_per_participant": args.per_participant,
        "max_participants": args.participants,
        "joins_per_minute": 100_000,
        "requests_per_second": 100,
        "burst": 200,
        # The simulated participants do not know which pair is a check: none is excluded.
        "max_failed": 1000,
    }
    for key, value in values.items():
        text = re.sub(rf"(?m)^{key} = .*$", f"{key} = {value}", text, count=1)
    (folder / "study.toml").write_text(text)


def start(folder: Path, limit: float) -> tuple[subprocess.Popen, str]:
    process = subprocess.Popen(
        [ADVERBS, "study", "serve", str(folder), "--port", "0"],
        stdout=subprocess.PIPE,
        stderr=sys.stderr,
        text=True,
        env={**os.environ, "OMP_NUM_THREADS": "1"},
    )
    deadline = time.monotonic() + limit
    for line in process.stdout:
        if line.startswith("serving on "):
            return process, line.split()[2]
        if time.monotonic() > deadline:
            break
    process.kill()
    raise SystemExit("the server did not start")


class Participant:
    def __init__(self, number: int, arrival: float, rng: np.random.Generator, args, phrases):
        self.pid = f"bench{number:05d}"
        self.arrival, self.rng, self.args, self.phrases = arrival, rng, args, phrases
        self.answer_ms: list[float] = []
        self.picture_ms: list[float] = []
        self.acknowledged: list[int] = []  # the page versions whose answer got a 200
        self.errors: list[str] = []

    def think(self) -> float:
        low, high = self.args.think
        return float(self.rng.uniform(low, high))

    async def run(self, base: str, started: float, stop: float) -> None:
        await asyncio.sleep(max(0.0, started + self.arrival - time.monotonic()))
        limits = httpx.Limits(max_connections=2, max_keepalive_connections=2)
        async with httpx.AsyncClient(base_url=base, timeout=30, limits=limits) as client:
            query = {"PROLIFIC_PID": self.pid, "STUDY_ID": "bench", "SESSION_ID": f"s{self.pid}"}
            joined = await client.post("/join", json={"query": query})
            if joined.status_code != 200:
                self.errors.append(f"join {joined.status_code}")
                return
            page = "/" + joined.json()["url"]
            await client.get(page)
            state = (await client.get(page + "state")).json()
            state = (await client.post(page + "consent", json={"agree": True, "shown": 0})).json()
            state = state["state"]
            await client.get(page + "picture")
            while state["screen"] in ("practice", "pair") and time.monotonic() < stop:
                phrase = self.phrases[int(self.rng.integers(len(self.phrases)))]
                think = self.think()
                for typed in range(1, self.args.typing + 1):
                    await asyncio.sleep(think / (self.args.typing + 1))
                    cut = phrase[: max(1, len(phrase) * typed // self.args.typing)]
                    await client.post(page + "check", json={"text": cut})
                await asyncio.sleep(think / (self.args.typing + 1))
                sent = time.perf_counter()
                answer = await client.post(
                    page + "answer", json={"text": phrase, "shown": state["shown"]}
                )
                answered = time.perf_counter()
                if answer.status_code != 200:
                    self.errors.append(f"answer {answer.status_code}: {answer.text[:80]}")
                    return
                self.acknowledged.append(state["shown"])
                state = answer.json()["state"]
                if state.get("picture"):
                    picture = await client.get(page + state["picture"])
                    if picture.status_code != 200:
                        self.errors.append(f"picture {picture.status_code}")
                self.answer_ms.append(1000 * (answered - sent))
                self.picture_ms.append(1000 * (time.perf_counter() - answered))


def phrases_of(task_name: str) -> list[str]:
    from adverbs import load_grammar
    from adverbs.skills.tasks.registry import get_task

    grammar = load_grammar(get_task(task_name).grammar)
    levels = [(a, b) for a in range(-3, 4) for b in range(-3, 4) if a or b]
    return [grammar.realise([a, b]) for a, b in levels]


async def drive(base: str, participants: list[Participant], limit: float) -> float:
    started = time.monotonic()
    await asyncio.gather(*(p.run(base, started, started + limit) for p in participants))
    return time.monotonic() - started


def check_store(folder: Path, participants: list[Participant], args) -> dict:
    db = sqlite3.connect(folder / "study.sqlite3")
    codes = dict(db.execute("SELECT platform_id, id FROM participants"))
    lost = doubled = 0
    per_pair: dict[int, int] = {}
    for p in participants:
        if p.pid not in codes:
            continue
        events = db.execute(
            "SELECT id, kind, version, item_kind, item_number FROM events WHERE participant = ? "
            "ORDER BY id",
            (codes[p.pid],),
        ).fetchall()
        versions = {version for _, kind, version, _, _ in events if kind in ("answer", "consent")}
        lost += sum(1 for shown in p.acknowledged if shown not in versions)
        pairs = [
            number for _, kind, _, item, number in events if kind == "answer" and item == "pair"
        ]
        doubled += len(pairs) - len(set(pairs))
        for pair in set(pairs):
            per_pair[pair] = per_pair.get(pair, 0) + 1
    shares = [per_pair.get(pair, 0) for pair in range(args.pool)]
    return {"lost": lost, "doubled": doubled, "share_min": min(shares), "share_max": max(shares)}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--participants", type=int, default=100)
    parser.add_argument("--arrival", type=float, default=60.0, help="seconds they arrive over")
    parser.add_argument("--pool", type=int, default=100, help="pairs in the study")
    parser.add_argument("--per-participant", type=int, default=50)
    parser.add_argument(
        "--think", type=float, nargs=2, default=(4.0, 12.0), metavar=("LOW", "HIGH")
    )
    parser.add_argument("--typing", type=int, default=3, help="phrase checks while typing")
    parser.add_argument("--task", default="fetch-slide")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--time-limit", type=float, default=1200.0, help="seconds at most")
    parser.add_argument("--keep", metavar="DIR", help="the study folder to make or reuse")
    parser.add_argument("--json", metavar="FILE", help="write the figures as JSON too")
    args = parser.parse_args(argv)

    folder = Path(args.keep) if args.keep else Path(tempfile.mkdtemp(prefix="study-load-"))
    prepare(folder, args)
    process, base = start(folder, limit=args.time_limit)
    try:
        time.sleep(1.0)
        baseline = rss_mib(process.pid)
        rng = np.random.default_rng(args.seed)
        arrivals = np.sort(rng.uniform(0, args.arrival, args.participants))
        phrases = phrases_of(args.task)
        participants = [
            Participant(i, float(t), np.random.default_rng([args.seed, i]), args, phrases)
            for i, t in enumerate(arrivals)
        ]
        peak = [baseline]

        async def watched() -> float:
            async def watch():
                while True:
                    peak.append(rss_mib(process.pid))
                    await asyncio.sleep(1.0)

            watcher = asyncio.create_task(watch())
            try:
                return await drive(base, participants, args.time_limit)
            finally:
                watcher.cancel()

        seconds = asyncio.run(watched())
        final = rss_mib(process.pid)
    finally:
        process.send_signal(signal.SIGINT)
        process.wait(timeout=60)
    answers = [ms for p in participants for ms in p.answer_ms]
    pictures = [ms for p in participants for ms in p.picture_ms]
    enter = [a + b for p in participants for a, b in zip(p.answer_ms, p.picture_ms)]
    store = check_store(folder, participants, args)
    figures = {
        "participants": args.participants,
        "answers": len(answers),
        "seconds": round(seconds, 1),
        "answers_per_second": round(len(answers) / seconds, 2),
        "answer_ms": {q: round(percentile(answers, q), 1) for q in (50, 90, 99, 100)},
        "picture_ms": {q: round(percentile(pictures, q), 1) for q in (50, 90, 99, 100)},
        "enter_to_next_pair_ms": {q: round(percentile(enter, q), 1) for q in (50, 90, 99, 100)},
        "server_rss_mib": {
            "start": round(baseline, 1),
            "peak": round(max(peak), 1),
            "end": round(final, 1),
        },
        "mib_per_participant": round((max(peak) - baseline) / args.participants, 3),
        "balanced_share": args.participants * args.per_participant / args.pool,
        "errors": sorted({e for p in participants for e in p.errors}),
        **store,
    }
    print(
        f"{figures['participants']} participants, {figures['answers']} answers in "
        f"{figures['seconds']} s: {figures['answers_per_second']} answers/s"
    )
    for name in ("answer_ms", "picture_ms", "enter_to_next_pair_ms"):
        q = figures[name]
        print(f"{name:>22}: median {q[50]}  p90 {q[90]}  p99 {q[99]}  max {q[100]}")
    rss = figures["server_rss_mib"]
    print(
        f"server memory: {rss['start']} MiB at start, {rss['peak']} peak, {rss['end']} at the "
        f"end: {figures['mib_per_participant']} MiB per participant"
    )
    print(
        f"lost {store['lost']}, doubled {store['doubled']}; labels per pair "
        f"{store['share_min']} to {store['share_max']} (balanced share "
        f"{figures['balanced_share']:g})"
    )
    if figures["errors"]:
        print("errors:", "; ".join(figures["errors"]))
    if args.json:
        Path(args.json).write_text(json.dumps(figures, indent=2) + "\n")
    if not args.keep:
        shutil.rmtree(folder, ignore_errors=True)
    return 0 if not store["lost"] and not store["doubled"] and not figures["errors"] else 1


if __name__ == "__main__":
    sys.exit(main())
