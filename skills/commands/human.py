"""The person-in-the-loop sub-commands: ``teach``, ``fit`` and ``agreement`` (``label`` is
:mod:`adverbs.skills.commands.label`'s).

``adverbs teach``
    ``adverbs teach TASK [--model FILE] [--target V ...|--no-target] [--start V ...] [--seed S]
    [--out DIR] [--update posterior|asg|halving|projected] [--max-steps N] [--no-pictures]
    [--hide-numbers] [--web [--port N]]``

    Teach a skill in words (see :mod:`adverbs.skills.human.teach`); a session already in DIR is
    continued when the command repeats its settings and refused otherwise. Exit status 0 when
    the person said ``good`` or the target was reached, 1 when the session ended otherwise
    (``quit``, end of input, the step limit), 2 on a usage or file error, 130 on Ctrl-C.
``adverbs label ...``
    See :mod:`adverbs.skills.commands.label`.
``adverbs fit``
    ``adverbs fit TASK --labels FILE [--regressor NAME] [--seed S] --out MODEL [--force]``

    Fit a grounding on a label file and save it (see :mod:`adverbs.skills.human.fit`). MODEL must
    be missing or empty, or a model file and ``--force`` given; any other file (a label file,
    the labels themselves) is refused before anything is fitted. It says on stderr why there is
    no held-out score when there is none, and warns about an axis whose words move the skill
    the wrong way. Exit status 0, or 2 on a bad label file or option.
``adverbs agreement``
    ``adverbs agreement TASK FILE [FILE ...] [--reference FILE] [--json | --csv]``

    Compare label files of the same pairs, pair by pair (see
    :mod:`adverbs.skills.human.agreement`). Exit status 0, or 2 on a bad label file or option.
"""

from __future__ import annotations

import argparse
import sys
from datetime import datetime, timezone

import numpy as np

from adverbs import load_grammar
from adverbs.cli.options import (
    EXIT_INTERRUPTED,
    EXIT_OK,
    EXIT_REJECTED,
    port_number,
    positive_int,
    seed,
)
from adverbs.io.paths import check_output_directory, check_output_file
from adverbs.skills.core.protocols import TaskParameterError


def make_task(name: str):
    """The registered task ``name``; an unknown or unloadable one raises
    :class:`adverbs.skills.tasks.registry.UnknownTaskError` (which lists the known ones) or
    :class:`~adverbs.skills.tasks.registry.TaskLoadError`."""
    from adverbs.skills.tasks.registry import get_task

    return get_task(name)


def add_task(parser: argparse.ArgumentParser) -> None:
    # No choices: the tasks are looked up when the command runs, so a task another package
    # installs (the adverbs.tasks entry points) or a script registers is as good as ours.
    parser.add_argument(
        "task", metavar="TASK", help="the task, by name ('adverbs tasks' lists them)"
    )


def _point(parser: argparse.ArgumentParser, values: list[str] | None, option: str, space):
    """A point of the task space from ``--target 2.5 3`` or ``--target 2.5,3``."""
    if values is None:
        return None
    text = " ".join(values).replace(",", " ").split()
    try:
        point = np.array([float(v) for v in text])
    except ValueError:
        parser.error(
            f"{option} takes {space.dim} numbers ({', '.join(space.names)}), "
            f"got {' '.join(values)!r}"
        )
    try:
        return space.check(point)
    except TaskParameterError as error:
        parser.error(f"{option}: {error}")


# teach ----------------------------------------------------------------------------------------


def register_teach(subparsers) -> None:
    teach = subparsers.add_parser(
        "teach",
        help="teach a skill by typing adverb phrases",
        description="Teach a skill in words: watch an execution beside the target, say how the "
        "next one should differ, until you type 'good' (or the target is reached). "
        "Every line typed and every execution is appended to DIR/transcript.jsonl as it "
        "happens; rerun the same command to continue a session that did not end with 'good' "
        "or the target. Exit status: 0 good or reached, 1 ended otherwise, 2 usage or file "
        "error, 130 interrupted.",
    )
    add_task(teach)
    teach.add_argument(
        "--model",
        metavar="FILE",
        help="a grounding saved by 'adverbs fit' (default: fit one on the task's "
        "simulated labels, seed 0)",
    )
    teach.add_argument(
        "--target",
        nargs="+",
        metavar="V",
        help="the target task parameter, one number per coordinate, e.g. "
        "'--target 2.5 3' for ball-throw (t_goal, y_goal) (default: drawn from "
        "--seed)",
    )
    teach.add_argument(
        "--no-target",
        action="store_true",
        help="no target known to the program: only you know it, and 'good' ends",
    )
    teach.add_argument(
        "--start",
        nargs="+",
        metavar="V",
        help="the first task parameter (default: drawn from --seed)",
    )
    teach.add_argument("--seed", type=seed, default=0, help="draws the target and start (0)")
    teach.add_argument(
        "--out",
        metavar="DIR",
        help="session folder (default: teach-TASK-<UTC time>); a session there "
        "is continued when this command repeats its settings, else refused",
    )
    teach.add_argument(
        "--update",
        default="posterior",
        choices=("posterior", "asg", "halving", "projected"),
        help="how a phrase becomes the next execution: posterior (default, the "
        "experiments' best: a belief over the target learned from the model's "
        "labelled pairs), asg (the paper's update), halving or projected",
    )
    teach.add_argument(
        "--max-steps",
        type=positive_int,
        default=30,
        metavar="N",
        help="stop after N executions (30)",
    )
    teach.add_argument(
        "--no-pictures", dest="pictures", action="store_false", help="text summaries only, no PNG"
    )
    add_showing(teach)
    teach.set_defaults(func=run_teach, parser=teach)


def add_showing(parser: argparse.ArgumentParser) -> None:
    """``--hide-numbers``, ``--web`` and ``--port``, which ``teach`` and ``label`` share."""
    parser.add_argument(
        "--hide-numbers", action="store_true", help="show the pictures only, no summary in numbers"
    )
    parser.add_argument(
        "--web",
        action="store_true",
        help="serve the session as a web page on 127.0.0.1 (the address is "
        "printed) instead of asking in the terminal",
    )
    parser.add_argument(
        "--port",
        type=port_number,
        default=0,
        metavar="N",
        help="the web page's port (default: a free one)",
    )


def check_showing(args) -> None:
    if args.hide_numbers and not args.pictures:
        args.parser.error("--hide-numbers and --no-pictures leave nothing to judge by")
    if args.port and not args.web:
        args.parser.error("--port applies to --web only")


def load_model(args, task, grammar, command: str):
    """The grounding of ``--model``, or one fitted on simulated labels (said on stderr)."""
    from adverbs.grounding.estimator import load_grounding
    from adverbs.skills.human.fit import DEFAULT_LABEL_SEED, simulated_grounding

    if args.model:
        grounding = load_grounding(args.model, grammar=grammar)
        regressor = grounding.regressor if isinstance(grounding.regressor, str) else None
        return grounding, {"source": "file", "path": str(args.model), "regressor": regressor}
    print(
        f"adverbs {command}: no --model given: fitting a {task.default_regressor} grounding on "
        f"{task.training_pairs} simulated labels (seed {DEFAULT_LABEL_SEED}); fit your own with "
        f"'adverbs label' and 'adverbs fit'.",
        file=sys.stderr,
        flush=True,
    )
    grounding = simulated_grounding(task, grammar)
    return grounding, {
        "source": "simulated labels",
        "seed": DEFAULT_LABEL_SEED,
        "pairs": task.training_pairs,
        "regressor": task.default_regressor,
    }


def run_teach(args) -> int:
    from adverbs.console.lines import LineReader
    from adverbs.skills.human.answers import vocabulary
    from adverbs.skills.human.teach import ENDED_WELL, teach

    if args.no_target and args.target:
        args.parser.error("--target and --no-target exclude each other")
    check_showing(args)
    task = make_task(args.task)
    grammar = load_grammar(task.grammar)
    space = task.task_space
    target = _point(args.parser, args.target, "--target", space)
    start = _point(args.parser, args.start, "--start", space)
    rng = np.random.default_rng(args.seed)
    drawn_target = space.sample(rng)
    drawn_start = space.sample(rng)
    target_source = "given" if target is not None else "drawn"
    if args.no_target:
        target, target_source = None, "unknown"
    elif target is None:
        target = drawn_target
    start = drawn_start if start is None else start
    stamp = datetime.now(timezone.utc).strftime("%Y%m%d-%H%M%S")
    out = check_output_directory(args.out or f"teach-{task.name}-{stamp}", "--out")
    grounding, model = load_model(args, task, grammar, "teach")
    header = {"seed": args.seed, "target_source": target_source, "grounding": model}
    if args.web:
        from adverbs.skills.human.web.run import teach_on_the_web

        status = teach_on_the_web(
            task,
            grammar,
            grounding,
            out,
            target,
            start,
            header,
            args.port,
            pictures=args.pictures,
            max_steps=args.max_steps,
            hide_numbers=args.hide_numbers,
            update=args.update,
        )
    else:
        reader = LineReader(words=vocabulary(grammar))
        status, _ = teach(
            task,
            grammar,
            grounding,
            out,
            target,
            start,
            reader,
            header=header,
            pictures=args.pictures,
            max_steps=args.max_steps,
            hide_numbers=args.hide_numbers,
            update=args.update,
        )
    if status == "interrupted":
        return EXIT_INTERRUPTED
    return EXIT_OK if status in ENDED_WELL else EXIT_REJECTED


# fit ------------------------------------------------------------------------------------------


def register_fit(subparsers) -> None:
    fit = subparsers.add_parser(
        "fit",
        help="fit a grounding on a label file (simulated or human)",
        description="Train an adverb-skill grounding on a label file and save it for "
        "'adverbs teach --model' and 'adverbs experiment --model'.",
    )
    add_task(fit)
    fit.add_argument("--labels", required=True, metavar="FILE", help="a label file (JSON Lines)")
    fit.add_argument(
        "--regressor", metavar="NAME", help="mlp, svr, knn, gp or linear (default: the task's)"
    )
    fit.add_argument("--seed", type=seed, default=0, help="seeds the regressor (0)")
    fit.add_argument("--out", required=True, metavar="MODEL", help="where to save the grounding")
    fit.add_argument(
        "--force",
        action="store_true",
        help="replace MODEL when it is a model file already (any other file is never replaced)",
    )
    fit.set_defaults(func=run_fit, parser=fit)


def run_fit(args) -> int:
    from adverbs.skills.human.fit import (
        fit_label_file,
        holdout_errors,
        holdout_report,
        holdout_skipped,
        sign_warnings,
    )
    from adverbs.skills.storage.file_kinds import check_output_kind

    check_output_file(args.out, "--out")
    check_output_kind(
        args.out, "--out", "a model file", {"model"}, replaces="model", force=args.force
    )
    task = make_task(args.task)
    grammar = load_grammar(task.grammar)
    grounding, pairs = fit_label_file(
        task, grammar, args.labels, args.regressor, random_state=args.seed
    )
    held_out = holdout_errors(task, grammar, pairs, args.regressor, random_state=args.seed)
    path = grounding.save(args.out, phrases=[pair.phrase for pair in pairs], held_out=held_out)
    regressor = args.regressor or task.default_regressor
    print(
        f"fitted a {regressor} grounding on {len(pairs)} labelled pairs from {args.labels}; "
        f"saved to {path}"
    )
    if held_out:
        print(holdout_report(task, held_out))
    else:
        print(
            f"note: no held-out score: {holdout_skipped(pairs)}; label more pairs to see "
            f"how well the grounding predicts labels it was not fitted on",
            file=sys.stderr,
        )
    if len(pairs) < task.training_pairs:
        print(
            f"note: {len(pairs)} pairs; the experiments train on {task.training_pairs}",
            file=sys.stderr,
        )
    for warning in sign_warnings(task, grammar, grounding):
        print(f"warning: {warning}", file=sys.stderr)
    return EXIT_OK


# agreement ------------------------------------------------------------------------------------


def register_agreement(subparsers) -> None:
    agreement = subparsers.add_parser(
        "agreement",
        help="how far label files of the same pairs agree, pair by pair",
        description="Join label files written by 'adverbs label' with the same seed on their "
        "pair numbers and compare each with a reference (default: the first FILE): the pairs "
        "in common, those one side called 'same', and per axis the agreement in sign, in level "
        "(exactly, within one) and Cohen's kappa of the signed levels; a file holding pairs "
        "shown twice (the consistency checks of 'adverbs label') is also compared with itself. "
        "Exit status: 0, or 2 on a usage or file error.",
    )
    add_task(agreement)
    agreement.add_argument("files", nargs="+", metavar="FILE", help="label files (JSON Lines)")
    agreement.add_argument(
        "--reference",
        metavar="FILE",
        help="the file every FILE is compared with (default: the first FILE)",
    )
    shape = agreement.add_mutually_exclusive_group()
    shape.add_argument("--json", action="store_true", help="print one JSON object")
    shape.add_argument(
        "--csv", action="store_true", help="print CSV, one row per file, comparison and axis"
    )
    agreement.set_defaults(func=run_agreement, parser=agreement)


def run_agreement(args) -> int:
    import json

    from adverbs.skills.human.agreement import agreement_csv, agreement_report, format_agreement

    task = make_task(args.task)
    grammar = load_grammar(task.grammar)
    report = agreement_report(task, grammar, args.files, args.reference)
    if not report["files"] and not report["reference"]["self"]:
        args.parser.error(
            "nothing to compare: give a second file or --reference FILE (a "
            "single file is compared with itself only when it holds repeated "
            "pairs)"
        )
    if args.json:
        print(json.dumps(report, indent=2))
    elif args.csv:
        print(agreement_csv(report), end="")
    else:
        print(format_agreement(report), end="")
    return EXIT_OK
