"""Building the parameterized Fetch Slide skill from PI²-CMA searches over a grid of goals.

:func:`build` runs the goals of the grid (:mod:`~adverbs.skills.fetch_slide.goal_search`)
through joblib, appends each finished goal to a JSON Lines checkpoint
(:mod:`~adverbs.skills.fetch_slide.checkpoint`, so an interrupted build resumes where it
stopped) and rewrites the skill file as goals finish
(:mod:`~adverbs.skills.fetch_slide.assembly`), so a build cut short still leaves a usable skill.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from adverbs.skills.fetch_slide.assembly import write_skill
from adverbs.skills.fetch_slide.checkpoint import CheckpointError, open_checkpoint
from adverbs.skills.fetch_slide.goal_search import (
    DEMONSTRATIONS,
    BuildConfig,
    goal_grid,
    search_goal,
)
from adverbs.skills.fetch_slide.skill import FetchSlideSkill
from adverbs.skills.runtime.parallel import Backend, unordered

__all__ = ["build", "BuildConfig", "CheckpointError", "DEMONSTRATIONS"]


def _search_task(index: int, goal: list[float], config: BuildConfig) -> dict[str, Any]:
    from adverbs.skills.runtime.fetch_robot import pin_threads

    pin_threads()
    seed = np.random.SeedSequence([config.seed, index])
    record = search_goal(goal, seed, config.budget, config.rollouts, config.tolerance)
    record["index"] = index
    return record


def build(
    config: BuildConfig,
    out: Path,
    checkpoint: Path,
    jobs: int = 1,
    command: str = "",
    progress: Callable[[str], None] | None = None,
    save_every: int = 5,
    backend: Backend | None = None,
) -> FetchSlideSkill | None:
    """Search every goal of the grid not in ``checkpoint`` yet, then write the skill to ``out``.

    The goals run on ``backend`` (:mod:`adverbs.skills.runtime.parallel`; default ``jobs`` local
    processes); each goal's search draws from the seed and its index alone, so any backend
    builds the same skill.
    """
    backend = backend or Backend("local", jobs)
    say = progress or (lambda message: print(message, file=sys.stderr, flush=True))
    grid = goal_grid(config.goals)
    journal, records = open_checkpoint(checkpoint, config, say)
    with journal:
        return _run(config, out, journal, records, grid, backend, command, say, save_every)


def _run(config, out, journal, records, grid, backend, command, say, save_every):
    todo = [i for i in range(len(grid)) if i not in records]
    say(
        f"fetch-slide build: {len(grid)} goals, {len(records)} done, {len(todo)} to search "
        f"with {backend.describe()}"
    )
    started = time.perf_counter()
    calls = [(i, grid[i].tolist(), config) for i in todo]
    finished = 0
    with unordered(_search_task, calls, backend) as searched:
        for record in searched:
            journal.append(record)
            records[record["index"]] = record
            finished += 1
            elapsed = time.perf_counter() - started
            remaining = elapsed / finished * (len(todo) - finished)
            say(
                f"goal {record['index']:4d} ({record['goal'][0]:.3f}, {record['goal'][1]:.3f}): "
                f"best {100 * record['best_distance']:.1f} cm in {record['episodes']} episodes  "
                f"[{len(records)}/{len(grid)}, {elapsed:.0f} s, ~{remaining:.0f} s left]"
            )
            if finished % save_every == 0:
                write_skill(out, config, records, grid, command)
    skill = write_skill(out, config, records, grid, command)
    say(f"wrote {out} ({'no pairs' if skill is None else len(skill.outcomes)} training pairs)")
    return skill
