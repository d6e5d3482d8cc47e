"""The ``adverbs experiment`` sub-command."""

from __future__ import annotations

import argparse
import sys
import time

from adverbs.cli.options import (
    EXIT_OK,
    EXIT_USAGE,
    non_negative_float,
    non_negative_int,
    positive_int,
    seed,
)
from adverbs.io.paths import check_output_directory, describe_os_error
from adverbs.skills.commands.backend import add_backend_options, backend_from


def register_experiment(subparsers) -> None:
    """Add ``adverbs experiment TASK [...]``."""
    parser = subparsers.add_parser(
        "experiment",
        help="episodes to converge: adverb feedback against reward-based policy search",
        description=(
            "Run the paper's experiment on a task: every trial draws a start and a hidden "
            "target, and adverb search (ASG) and reward-based searchers (PI²-CMA, CMA-ES, CEM) "
            "look for the target from the same start. Prints a table beside the paper's "
            "figures and writes results.json and PNG plots to --out."
        ),
    )
    parser.add_argument(
        "task", metavar="TASK", help="the task, by name ('adverbs tasks' lists them)"
    )
    parser.add_argument(
        "--trials",
        type=positive_int,
        default=None,
        help="number of trials (default: the task's, 100 for ball-throw)",
    )
    parser.add_argument("--seed", type=seed, default=0, help="seed of every draw (default 0)")
    parser.add_argument(
        "--regressor",
        default=None,
        help="the grounding's regressor: mlp, svr, knn, gp, linear "
        "(default: the task's, mlp for ball-throw)",
    )
    parser.add_argument(
        "--noise",
        type=non_negative_float,
        nargs="+",
        default=None,
        metavar="LEVEL",
        help="label noise levels; the table shows the first "
        "(default: 0 0.1 0.2 0.3). With --labels or --model the noise "
        "reaches only the corrections, not the grounding's labels",
    )
    parser.add_argument(
        "--methods",
        nargs="+",
        default=None,
        metavar="METHOD",
        help="methods to run (default: all of "
        "asg asg-halving asg-projected asg-posterior oracle pi2cma cmaes cem bo; "
        "asg-quantities runs only when named or with --quantities)",
    )
    parser.add_argument(
        "--quantities",
        action="store_true",
        help="also run asg-quantities: the paper's update with a simulated person who says "
        "quantities ('4 cm to the left', 'half a second sooner') with a person's estimation "
        "error, next to the one who says degree words",
    )
    add_backend_options(parser, "trials", all_cores=True)
    parser.add_argument(
        "--out",
        default=None,
        metavar="DIR",
        help="directory for results.json, plots and the trial journal "
        "trials.jsonl, from which the same command resumes (default: "
        "results/TASK)",
    )
    parser.add_argument(
        "--force",
        action="store_true",
        help="start afresh when DIR holds a run with other settings (its "
        "trials, results and plots are removed); without it such a run is "
        "refused",
    )
    parser.add_argument(
        "--labels",
        default=None,
        metavar="FILE",
        help="a JSON Lines label file: one grounding fitted on it serves every trial",
    )
    parser.add_argument(
        "--model", default=None, metavar="FILE", help="a saved grounding that serves every trial"
    )
    parser.add_argument(
        "--pairs",
        type=_pair_count,
        nargs="+",
        default=None,
        metavar="N",
        help="labelled pairs each trial draws to train the adverb methods: the "
        "first for the table, several for the labels-needed figure "
        "(default: the task's, 30 for ball-throw)",
    )
    parser.add_argument(
        "--show-trial",
        type=non_negative_int,
        default=None,
        metavar="N",
        help="the trial whose search the search figures show (default: one "
        "whose first adverb search converged after at least three "
        "corrections, as few as possible)",
    )
    parser.add_argument("--no-plots", action="store_true", help="write results.json only")
    parser.set_defaults(func=run_experiment_command)


def _methods(args: argparse.Namespace, default) -> tuple[str, ...]:
    """The methods named, or the default ones; ``--quantities`` adds ``asg-quantities``."""
    methods = tuple(args.methods) if args.methods else tuple(default)
    if args.quantities and "asg-quantities" not in methods:
        methods += ("asg-quantities",)
    return methods


def _pair_count(text: str) -> int:
    """An argparse type: a number of labelled pairs, at least the 2 a grounding needs."""
    value = positive_int(text)
    if value < 2:
        raise argparse.ArgumentTypeError(
            f"a grounding needs at least 2 labelled pairs, got {value}"
        )
    return value


def run_experiment_command(args: argparse.Namespace) -> int:
    from adverbs.skills.experiment import (
        DEFAULT_METHODS,
        DEFAULT_NOISE,
        METHODS,
        ExperimentConfig,
        format_table,
        plot_results,
        run_experiment,
        write_results,
    )
    from adverbs.skills.experiment.figures import representative_trial
    from adverbs.skills.experiment.folder import ExperimentFolder
    from adverbs.skills.experiment.report import format_cost
    from adverbs.skills.tasks.registry import get_task

    unknown = [m for m in args.methods or () if m not in METHODS]
    if unknown:
        print(
            f"adverbs experiment: --methods: unknown method(s) {', '.join(unknown)}; "
            f"known: {', '.join(METHODS)}",
            file=sys.stderr,
        )
        return EXIT_USAGE
    task = get_task(args.task)
    backend = backend_from(args)
    trials = args.trials or task.trials
    if args.show_trial is not None and args.show_trial >= trials:
        print(
            f"adverbs experiment: --show-trial: there is no trial {args.show_trial}: the "
            f"experiment runs {trials} trials, numbered 0 to {trials - 1}",
            file=sys.stderr,
        )
        return EXIT_USAGE
    # Checked before the run, so hours of trials never end on a folder nobody can write.
    out = check_output_directory(args.out or f"results/{task.name}", "--out")
    config = ExperimentConfig(
        task=args.task,
        trials=args.trials,
        seed=args.seed,
        regressor=args.regressor,
        noise=tuple(args.noise) if args.noise else DEFAULT_NOISE,
        methods=_methods(args, DEFAULT_METHODS),
        jobs=backend.jobs,
        labels=args.labels,
        model=args.model,
        backend=backend.kind,
        scheduler=backend.scheduler,
        pairs=tuple(args.pairs or ()),
    )
    started = time.perf_counter()
    results = run_experiment(config, out=out, force=args.force)
    results["shown_trial"] = (
        representative_trial(results) if args.show_trial is None else args.show_trial
    )
    print(format_table(results))
    try:
        path = write_results(out, results)
        plots = [] if args.no_plots else plot_results(results, out)
        removed = ExperimentFolder(out, {}, results["trials"]).record_outputs([path, *plots])
    except OSError as error:
        print(
            f"adverbs experiment: cannot write the results: {describe_os_error(error, out)}",
            file=sys.stderr,
        )
        return EXIT_USAGE
    print(f"wrote {path}" + "".join(f", {p}" for p in plots))
    if removed:
        print(
            "removed what an earlier run drew and this one did not: "
            + ", ".join(str(p) for p in removed)
        )
    run = results["run"]
    load = run.get("load_average")
    print(
        f"wall time {time.perf_counter() - started:.1f} s with {run['backend']}; "
        + format_cost(run)
        + (f"; load average at the end {load[0]:.1f}" if load else "")
    )
    return EXIT_OK
