"""What each row of an experiment costs: CPU seconds per trial, by row and by shared fit.

    python benchmarks/experiment_cost.py [--task ball-throw] [--trials 10] [--seed 0]
        [--jobs 1] [--noise 0 0.1 0.2 0.3] [--methods ...] [--profile FILE]

Runs the experiment as ``adverbs experiment TASK`` runs it (the same trials, every row and
noise level unless told otherwise) and prints, for every part of a trial, its CPU seconds per
trial and its share: each row's searches (an adverb row's at every noise level), the groundings
(drawing and fitting the labelled pairs, one per noise level, shared by every adverb row) and
the posterior row's level model (one per grounding). ``trial`` is the whole trial; what it holds
beyond the parts is the trial's draws and set-up. Then the run's wall time, its CPU time (the
trials' and this process's) and the machine's load, since a shared machine's wall time says
little: CPU seconds are what a change to a row changes.

``--profile FILE`` runs it under cProfile (with one job) and writes the statistics to FILE, to
read with ``python -m pstats FILE`` (``sort cumulative``, ``stats 40``); py-spy gives the same
picture without the profiler's overhead: ``py-spy record -o profile.svg -- python
benchmarks/experiment_cost.py --trials 10``.
"""

from __future__ import annotations

import argparse
import cProfile
import os
import time

from adverbs.skills.experiment import DEFAULT_NOISE, METHODS, ExperimentConfig, run_experiment


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--task", default="ball-throw")
    parser.add_argument("--trials", type=int, default=10)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--jobs", type=int, default=1)
    parser.add_argument("--noise", type=float, nargs="+", default=list(DEFAULT_NOISE))
    parser.add_argument("--methods", nargs="+", default=list(METHODS))
    parser.add_argument("--profile", default=None, metavar="FILE")
    args = parser.parse_args()
    config = ExperimentConfig(
        task=args.task,
        trials=args.trials,
        seed=args.seed,
        noise=tuple(args.noise),
        methods=tuple(args.methods),
        jobs=1 if args.profile else args.jobs,
    )
    started, cpu_started = time.perf_counter(), time.process_time()
    if args.profile:
        profiler = cProfile.Profile()
        results = profiler.runcall(run_experiment, config, progress=None)
        profiler.dump_stats(args.profile)
    else:
        results = run_experiment(config, progress=None)
    wall = time.perf_counter() - started
    own_cpu = time.process_time() - cpu_started
    run = results["run"]
    parts = run["cpu_time_s_by_part"]
    total = parts.get("trial", 0.0)
    print(
        f"{args.task}: {args.trials} trials, noise {args.noise}, {run['backend']}; "
        "CPU seconds per trial by part:"
    )
    width = max(len(part) for part in parts)
    for part, seconds in parts.items():
        share = f"{100 * seconds / total:5.1f} %" if total and part != "trial" else ""
        print(f"  {part:<{width}}  {seconds / args.trials:7.3f} s  {share}")
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(
        f"wall {wall:.1f} s; CPU {total:.1f} s in the trials, {own_cpu:.1f} s in this process "
        f"(the trials' too with one job); load average {load:.1f}"
    )
    for name, row in results["methods"].items():
        print(
            f"  {name:<14} paper-episodes {row['paper_episodes_mean']:6.2f}  "
            f"converged {100 * row['converged_fraction']:5.1f} %"
        )


if __name__ == "__main__":
    main()
