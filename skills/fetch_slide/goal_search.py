"""The search for one goal of the Fetch Slide skill's grid: PI²-CMA from a demonstration.

For each goal of the grid (:func:`goal_grid`), :func:`search_goal` starts from the fitted
demonstration (its duration chosen by trying a few), runs PI²-CMA on the 13 DMP parameters
with the env's dense cost (the distance from where the puck rests to the goal), restarts from
the demonstration when a whole update left the puck unmoved, and keeps every rollout it ran:
each rollout's parameters and its puck's resting place make one training pair of the skill's
K-nearest-neighbours regression (:mod:`adverbs.skills.fetch_slide.assembly`).
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from adverbs.skills.fetch_slide.skill import GOAL_HIGH, GOAL_LOW, N_BASIS, StrikePolicy

__all__ = ["BuildConfig", "DEMONSTRATIONS", "goal_grid", "search_goal"]

CHECKPOINT_VERSION = 1
DEMONSTRATIONS = tuple(
    (back, through, duration)
    for back in (0.05, 0.08, 0.12)
    for through in (0.03, 0.06, 0.10)
    for duration in (0.5, 0.8, 1.2)
)
"""The demonstrations a search tries first: (run-up behind the puck, follow-through past it, both
in metres; duration in seconds). Where the puck stops is far from monotone in any of them, so
the search starts from the best of these rather than from one."""
SEARCH_STD = np.concatenate([np.full(2 * N_BASIS, 0.03), [0.03, 0.03], [0.1]])
"""PI²-CMA's initial exploration: 3 cm on every weight and on the DMP goal, 10 % on the duration."""

MIN_PUCK_MOVE = 1e-3
"""A puck that moved less than this (metres) was not touched."""

TOLERANCE = 0.005
"""A goal's search stops once a rollout rests this close to it (metres)."""


@dataclass(frozen=True)
class BuildConfig:
    """What a build does: the same config and seed give the same skill.

    Attributes
    ----------
    goals : int
        Goals in the grid (rounded to a rectangle over the goal region).
    seed : int
    budget : int
        Episodes at most per goal (the demonstration's duration trials included).
    rollouts : int
        PI²-CMA's K during the build.
    tolerance : float
        A goal's search stops once a rollout rests this close (metres).
    """

    goals: int = 144
    seed: int = 0
    budget: int = 120
    rollouts: int = 8
    tolerance: float = TOLERANCE

    def to_json(self) -> dict[str, Any]:
        return {
            "goals": self.goals,
            "seed": self.seed,
            "budget": self.budget,
            "rollouts": self.rollouts,
            "tolerance": self.tolerance,
            "version": CHECKPOINT_VERSION,
        }


def goal_grid(n_goals: int, low: ArrayLike = GOAL_LOW, high: ArrayLike = GOAL_HIGH) -> np.ndarray:
    """About ``n_goals`` goals on a rectangular grid spanning the goal region, edges included."""
    if n_goals < 4:
        raise ValueError(f"a goal grid needs at least 4 goals, got {n_goals}")
    low, high = np.asarray(low, dtype=float), np.asarray(high, dtype=float)
    aspect = (high[1] - low[1]) / (high[0] - low[0])
    nx = max(2, int(round(np.sqrt(n_goals / aspect))))
    ny = max(2, int(round(n_goals / nx)))
    xs = np.linspace(low[0], high[0], nx)
    ys = np.linspace(low[1], high[1], ny)
    return np.array([(x, y) for x in xs for y in ys])


@dataclass
class _Best:
    """The closest rollout so far that kept the puck on the table."""

    distance: float = np.inf
    theta: np.ndarray | None = None
    outcome: np.ndarray | None = None


def search_goal(
    goal: ArrayLike,
    seed: int | np.random.SeedSequence,
    budget: int = 120,
    rollouts: int = 8,
    tolerance: float = TOLERANCE,
    policy: StrikePolicy | None = None,
) -> dict[str, Any]:
    """PI²-CMA over the 13 strike parameters for one puck goal, from the demonstration.

    Returns a JSON-ready dict: the goal, the best rollout (parameters, resting place,
    distance), the episodes run, the restarts, and every rollout as ``samples`` (parameters,
    resting xy, off-table flag).
    """
    from adverbs.skills.searchers.pi2cma import PI2CMA

    policy = policy or StrikePolicy()
    goal = np.asarray(goal, dtype=float)
    rng = np.random.default_rng(seed)
    started = time.perf_counter()
    samples: list[tuple[np.ndarray, np.ndarray, bool]] = []
    best = _Best()

    def run(theta: np.ndarray) -> tuple[float, bool]:
        episode = policy.run(theta, goal)
        rest = episode.final_puck
        samples.append((theta.copy(), rest[:2].copy(), episode.off_table))
        distance = episode.distance
        if distance < best.distance and not episode.off_table:
            best.distance, best.theta, best.outcome = distance, theta.copy(), rest[:2].copy()
        moved = float(np.linalg.norm(rest[:2] - np.asarray(policy.env.puck_start)))
        return distance, moved >= MIN_PUCK_MOVE

    demonstrations = [
        policy.demonstration(goal, duration, back=back, through=through)
        for back, through, duration in DEMONSTRATIONS
    ]
    costs = [run(theta)[0] for theta in demonstrations]
    start = demonstrations[int(np.argmin(costs))]

    def fresh_search(mean: np.ndarray) -> PI2CMA:
        return PI2CMA(
            mean,
            std=SEARCH_STD,
            rollouts=rollouts,
            eliteness=10.0,
            min_std=0.1 * SEARCH_STD,
            max_std=2.0 * SEARCH_STD,
            seed=rng,
        )

    search = fresh_search(start)
    restarts = 0
    while len(samples) + rollouts <= budget and best.distance >= tolerance:
        thetas = search.ask()
        results = [run(theta) for theta in thetas]
        if not any(moved for _, moved in results):
            restarts += 1
            search = fresh_search(start)
            continue
        search.tell(thetas, [cost for cost, _ in results])
    return {
        "goal": goal.tolist(),
        "best_distance": float(best.distance),
        "best_theta": None if best.theta is None else best.theta.tolist(),
        "best_outcome": None if best.outcome is None else best.outcome.tolist(),
        "episodes": len(samples),
        "restarts": restarts,
        "seconds": time.perf_counter() - started,
        "samples": [
            {"theta": theta.tolist(), "rest": rest.tolist(), "off_table": bool(off)}
            for theta, rest, off in samples
        ],
    }
