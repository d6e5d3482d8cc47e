"""The skill assembled from finished goal searches: training pairs, provenance, the skill file.

Every on-table rollout of every finished goal is a training pair of the skill's
K-nearest-neighbours regression (:class:`~adverbs.skills.fetch_slide.skill.FetchSlideSkill`),
keyed by where its puck came to rest; the provenance records how the skill was built (the
command, the config, per-goal accuracy, the versions of the simulator and libraries).
"""

from __future__ import annotations

import platform
from collections.abc import Iterable
from pathlib import Path
from typing import Any

import numpy as np

from adverbs.skills.fetch_slide.env import PUCK_START, SUCCESS_RADIUS
from adverbs.skills.fetch_slide.goal_search import MIN_PUCK_MOVE, BuildConfig
from adverbs.skills.fetch_slide.skill import GOAL_HIGH, GOAL_LOW, N_PARAMETERS, FetchSlideSkill
from adverbs.skills.runtime.fetch_robot import import_gymnasium_robotics

__all__ = ["training_pairs", "provenance", "check_pair", "write_skill"]

MAX_KEPT_OUTCOME_STEP = 0.01
"""Training pairs are thinned to one per square of this side (metres) in outcome space."""

KEPT_MARGIN = 0.03
"""Training pairs resting farther than this (metres) outside the goal region are dropped: no
goal of the region has them as its nearest neighbour."""


def training_pairs(records: Iterable[dict[str, Any]], cell: float = MAX_KEPT_OUTCOME_STEP):
    """Every on-table rollout of the records as (resting xy, theta), thinned to one per cell.

    Within each ``cell``-sided square of outcome space the rollout resting nearest the
    square's centre is kept: the nearest-neighbour skill loses nothing it could resolve.
    """
    rests, thetas = [], []
    for record in sorted(records, key=lambda r: r["index"]):
        for sample in record["samples"]:
            if sample["off_table"]:
                continue
            rests.append(sample["rest"])
            thetas.append(sample["theta"])
    rests_arr = np.asarray(rests, dtype=float).reshape(-1, 2)
    thetas_arr = np.asarray(thetas, dtype=float).reshape(-1, N_PARAMETERS)
    moved = np.linalg.norm(rests_arr - np.asarray(PUCK_START), axis=1) >= MIN_PUCK_MOVE
    near = np.all(
        (rests_arr >= np.asarray(GOAL_LOW) - KEPT_MARGIN)
        & (rests_arr <= np.asarray(GOAL_HIGH) + KEPT_MARGIN),
        axis=1,
    )
    keep = moved & near
    rests_arr, thetas_arr = rests_arr[keep], thetas_arr[keep]
    if len(rests_arr) == 0:
        return rests_arr, thetas_arr
    cells = np.floor(rests_arr / cell).astype(np.int64)
    offset = np.linalg.norm(rests_arr - (cells + 0.5) * cell, axis=1)
    order = np.lexsort((offset, cells[:, 1], cells[:, 0]))
    sorted_cells = cells[order]
    first = np.ones(len(order), dtype=bool)
    first[1:] = np.any(sorted_cells[1:] != sorted_cells[:-1], axis=1)
    keep = np.sort(order[first])
    return rests_arr[keep], thetas_arr[keep]


def versions() -> dict[str, str]:
    import gymnasium
    import mujoco
    import sklearn

    try:
        robotics = import_gymnasium_robotics().__version__
    except Exception:  # the version is provenance only
        robotics = "unknown"
    return {
        "python": platform.python_version(),
        "numpy": np.__version__,
        "mujoco": mujoco.__version__,
        "gymnasium": gymnasium.__version__,
        "gymnasium_robotics": robotics,
        "scikit-learn": sklearn.__version__,
        "platform": platform.platform(),
    }


def provenance(
    config: BuildConfig,
    records: dict[int, dict[str, Any]],
    grid: np.ndarray,
    command: str,
    n_pairs: int,
) -> dict[str, Any]:
    per_goal = [
        {
            "index": i,
            "goal": records[i]["goal"],
            "best_distance": records[i]["best_distance"],
            "best_outcome": records[i]["best_outcome"],
            "episodes": records[i]["episodes"],
            "restarts": records[i]["restarts"],
        }
        for i in sorted(records)
    ]
    distances = np.array([g["best_distance"] for g in per_goal], dtype=float)
    finite = distances[np.isfinite(distances)]
    return {
        "command": command,
        "config": config.to_json(),
        "goals_total": int(len(grid)),
        "goals_done": len(records),
        "complete": len(records) == len(grid),
        "training_pairs": n_pairs,
        "episodes": int(sum(g["episodes"] for g in per_goal)),
        "search_core_seconds": float(sum(records[i].get("seconds", 0.0) for i in records)),
        "thinning": {"cell": MAX_KEPT_OUTCOME_STEP, "margin": KEPT_MARGIN},
        "per_goal": per_goal,
        "per_goal_summary": {
            "median_best_distance": float(np.median(finite)) if finite.size else None,
            "p90_best_distance": float(np.percentile(finite, 90)) if finite.size else None,
            "within_success_radius": float(np.mean(finite < SUCCESS_RADIUS))
            if finite.size
            else None,
        },
        "versions": versions(),
    }


def write_skill(
    out: Path,
    config: BuildConfig,
    records: dict[int, dict[str, Any]],
    grid: np.ndarray,
    command: str,
) -> FetchSlideSkill | None:
    rests, thetas = training_pairs(records.values())
    if len(rests) == 0:
        return None
    record = provenance(config, records, grid, command, len(rests))
    record["check"] = check_pair(rests)
    skill = FetchSlideSkill(rests, thetas, n_neighbors=1, provenance=record)
    skill.save(out)
    return skill


def check_pair(rests: np.ndarray) -> dict[str, list[float]] | None:
    """A goal to replay after loading a skill, with where its puck must come to rest.

    The training pair resting nearest the goal region's centre: executing its resting place
    replays its parameters, so the puck must rest there again on any faithful installation.
    """
    low, high = np.asarray(GOAL_LOW), np.asarray(GOAL_HIGH)
    inside = np.all((rests >= low) & (rests <= high), axis=1)
    if not inside.any():
        return None
    candidates = rests[inside]
    pick = candidates[np.argmin(np.linalg.norm(candidates - (low + high) / 2, axis=1))]
    return {"tau": pick.tolist(), "rest": pick.tolist()}
