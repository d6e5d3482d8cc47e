"""The pictures of a study, drawn once into ``DIR/pictures`` and served from memory.

Each item with a picture of its own (the practice pairs, the pool, the checks:
:func:`adverbs.skills.study.plan.every_item`) is executed and drawn by the task's renderer
(:class:`adverbs.skills.human.pictures.Pictures`) the first time the study is served, under a
name made from the task, τ and τ' (``pictures/<digest>.png``, with the two executions' summaries
beside it as ``<digest>.json``), so a restart draws nothing and a changed study file draws only
what changed. Participants are never waited on for a drawing: the server reads every picture
into memory before it listens.
"""

from __future__ import annotations

import hashlib
import json
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import IO

from adverbs.io.atomic import write_bytes, write_text
from adverbs.skills.core.protocols import Task
from adverbs.skills.human.label import QUESTION
from adverbs.skills.human.pictures import Pictures
from adverbs.skills.study.config import StudyConfig, StudyError
from adverbs.skills.study.plan import every_item, pictured

__all__ = ["Shelf", "draw_pictures", "PICTURES"]

PICTURES = "pictures"


@dataclass(frozen=True)
class Shelf:
    """The drawn pictures: each item picture name's
    (:attr:`adverbs.skills.study.plan.Item.picture`) digest, the PNG bytes by digest, and the
    two executions' summaries by name."""

    digests: dict[str, str]
    images: dict[str, bytes]
    summaries: dict[str, list[str]]

    def image(self, name: str) -> bytes | None:
        """The picture of an item picture name."""
        return self.images.get(self.digests.get(name, ""))

    def drawn(self, name: str) -> str | None:
        """The digest of an item's picture, or ``None`` when it has none."""
        digest = self.digests.get(name)
        return digest if digest in self.images else None


def _digest(task: Task, tau, tau_prime) -> str:
    text = json.dumps([task.name, [float(v) for v in tau], [float(v) for v in tau_prime]])
    return hashlib.sha256(text.encode("utf-8")).hexdigest()[:24]


def draw_pictures(
    config: StudyConfig,
    task: Task,
    progress: Callable[[int, int], None] | None = None,
    stderr: IO[str] | None = None,
) -> Shelf:
    """Draw every picture the study lacks and read them all.

    Raises
    ------
    StudyError
        The task draws no pictures and the study shows no numbers: nothing to judge by.
    """
    folder = config.folder / PICTURES
    work = folder / ".drawing"
    items = every_item(config)
    wanted = {}
    for item in items:
        tau, tau_prime = pictured(config, item, task.task_space)
        wanted[item.picture] = (_digest(task, tau, tau_prime), tau, tau_prime)
    missing = [name for name, (digest, _, _) in wanted.items() if not _have(folder, digest)]
    if missing:
        work.mkdir(parents=True, exist_ok=True)
        drawer = Pictures(task, work, stderr=stderr if stderr is not None else sys.stderr)
        skill = task.make_skill()
        for done, name in enumerate(missing, start=1):
            digest, tau, tau_prime = wanted[name]
            first, second = skill.execute(tau.tolist()), skill.execute(tau_prime.tolist())
            drawn = drawer.pair(first, second, digest, title=QUESTION)
            said = [drawer.describe(first), drawer.describe(second)]
            if drawn is not None:
                write_bytes(folder / f"{digest}.png", drawn.read_bytes())
                drawn.unlink()
            write_text(folder / f"{digest}.json", json.dumps(said) + "\n")
            if progress is not None:
                progress(done, len(missing))
        for leftover in work.iterdir():
            leftover.unlink()
        work.rmdir()
    images: dict[str, bytes] = {}
    summaries: dict[str, list[str]] = {}
    for name, (digest, _, _) in wanted.items():
        png = folder / f"{digest}.png"
        if png.exists():
            images[digest] = png.read_bytes()
        summaries[name] = json.loads((folder / f"{digest}.json").read_text(encoding="utf-8"))
    digests = {name: digest for name, (digest, _, _) in wanted.items()}
    undrawn = sum(1 for digest in digests.values() if digest not in images)
    if undrawn and not config.show_numbers:
        raise StudyError(
            f"{config.path}: {task.name} drew no picture for {undrawn} of the "
            f"study's pairs (see above), and show_numbers = false leaves nothing to judge by; "
            f"set show_numbers = true to show the executions in numbers"
        )
    return Shelf(digests, images, summaries)


def _have(folder: Path, digest: str) -> bool:
    """Whether a drawing is there (its summaries are written last, so a drawing interrupted
    half way is drawn again)."""
    return (folder / f"{digest}.json").exists()
