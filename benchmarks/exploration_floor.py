"""PI²-CMA's exploration floor on a task: the reward-based baseline's best setting, measured.

A task's ``exploration`` is (initial, smallest, largest) standard deviation of the reward-based
searchers, each a fraction of every coordinate's range. PI²-CMA's weights collapse its
covariance within a few updates, so the smallest (the floor) decides how fast its mean still
moves; the shipped tasks use the floor that gave PI²-CMA its fewest reward samples. This runs
the task's experiment with PI²-CMA and CMA-ES alone (noise 0) for each floor and prints their
mean paper episodes and converged fractions::

    python benchmarks/exploration_floor.py fetch-place [--floors 0.01 0.05 0.1 0.15 0.2 0.25 0.3]
        [--trials 18] [--seed 0] [--jobs 2]

CMA-ES takes no floor: its figure is the same on every line.
"""

from __future__ import annotations

import argparse
import dataclasses


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("task", help="the task, by name")
    parser.add_argument(
        "--floors", type=float, nargs="+", default=[0.01, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3]
    )
    parser.add_argument("--trials", type=int, default=None, help="(default: the task's)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--jobs", type=int, default=1)
    args = parser.parse_args(argv)

    from adverbs.skills import experiment
    from adverbs.skills.tasks.registry import get_task, register_task

    task = get_task(args.task)
    initial, _, largest = task.exploration
    print(
        f"{args.task}: PI²-CMA, {task.rollouts_per_update} rollouts per update, initial "
        f"{initial:g}, largest {largest:g} of each range; noise 0, seed {args.seed}"
    )
    print(f"{'floor':>6} {'PI²-CMA':>16} {'CMA-ES':>16}")
    for floor in args.floors:
        name = f"{args.task}-floor-{floor:g}"
        variant = dataclasses.replace(task, name=name, exploration=(initial, floor, largest))
        register_task(name, lambda variant=variant: variant)
        config = experiment.ExperimentConfig(
            task=name,
            trials=args.trials,
            seed=args.seed,
            noise=(0.0,),
            methods=("pi2cma", "cmaes"),
            jobs=args.jobs,
        )
        stats = experiment.run_experiment(config, progress=None)["methods"]
        cells = [
            f"{stats[m]['paper_episodes_mean']:7.1f} ({stats[m]['converged_fraction']:.2f})"
            for m in ("pi2cma", "cmaes")
        ]
        print(f"{floor:6g} {cells[0]:>16} {cells[1]:>16}", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
