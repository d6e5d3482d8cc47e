"""Bayesian optimisation's row against the cost of seeking its acquisition's maximum.

    python benchmarks/bo_acquisition.py [--task ball-throw] [--trials 100] [--seed 0]
        [--jobs 2] [--variants 10000:10 10000:2 ...]

Each variant is ``RANDOM:STARTS[:RESTARTS]``: expected improvement evaluated at RANDOM uniform
points, then L-BFGS-B from the STARTS best, and the Gaussian process's hyperparameters fitted
with RESTARTS random restarts (the ``bayesian-optimization`` package's defaults are
10000:10:5). Every variant runs the experiment's own ``bo`` trials (the same start, target and
seed for a seed and trial as ``adverbs experiment``), so the first variant's figures are the
experiment's row. Prints per variant: paper-episodes (mean ± standard error), the converged
fraction, CPU seconds per trial, and against the first variant the paired difference of
paper-episodes (mean ± standard error of the per-trial differences) and the trials whose
episodes changed at all.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from joblib import Parallel, delayed

from adverbs.skills.core.search import run_search
from adverbs.skills.experiment.config import STREAMS
from adverbs.skills.experiment.trial import _child, _skill
from adverbs.skills.searchers.bayesopt import BayesOpt
from adverbs.skills.tasks.registry import get_task, task_source


def _trial(task_name: str, seed: int, index: int, random_points: int, starts: int, restarts: int):
    from threadpoolctl import threadpool_limits

    source = task_source(task_name)
    task, skill = get_task(task_name), _skill(source)
    trial = _child(np.random.SeedSequence(seed), index)
    draw = np.random.default_rng(_child(trial, 0))
    start, target = task.task_space.sample(draw), task.task_space.sample(draw)
    rng = np.random.default_rng(_child(trial, 1, STREAMS["bo"]))
    space = task.task_space
    started = time.process_time()
    with threadpool_limits(limits=1):
        searcher = BayesOpt(
            start,
            (space.lower, space.upper),
            seed=rng,
            random_points=random_points,
            starts=starts,
            fit_restarts=restarts,
        )
        result = run_search(
            searcher, skill, target, task.error, task.converged, max_episodes=task.max_episodes
        )
    return result.paper_episodes, result.converged, time.process_time() - started


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--task", default="ball-throw")
    parser.add_argument("--trials", type=int, default=100)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--variants", nargs="+", default=["10000:10:5", "10000:3:5", "10000:3:1"])
    args = parser.parse_args()
    first = None
    for variant in args.variants:
        random_points, starts, restarts = (int(part) for part in f"{variant}:5".split(":")[:3])
        rows = Parallel(n_jobs=args.jobs)(
            delayed(_trial)(args.task, args.seed, i, random_points, starts, restarts)
            for i in range(args.trials)
        )
        episodes = np.array([row[0] for row in rows], dtype=float)
        converged = np.array([row[1] for row in rows], dtype=float)
        cpu = np.array([row[2] for row in rows])
        se = episodes.std(ddof=1) / np.sqrt(len(episodes))
        line = (
            f"{variant:>10}: paper-episodes {episodes.mean():6.2f} ± {se:4.2f}, converged "
            f"{100 * converged.mean():5.1f} %, CPU {cpu.mean():.3f} s per trial"
        )
        if first is None:
            first = episodes
        else:
            diff = episodes - first
            diff_se = diff.std(ddof=1) / np.sqrt(len(diff))
            line += (
                f"; against {args.variants[0]}: {diff.mean():+.2f} ± {diff_se:.2f}, "
                f"{int(np.count_nonzero(diff))} of {len(diff)} trials changed"
            )
        print(line, flush=True)


if __name__ == "__main__":
    main()
