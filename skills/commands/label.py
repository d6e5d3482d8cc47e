"""The ``label`` sub-command: labelled pairs from a person, in the terminal or on a web page.

``adverbs label``
    ``adverbs label TASK --pairs N (--out FILE | --web --study DIR) [--seed S] [--who NAME]
    [--simulated [--noise X]] [--order shuffled|seed] [--repeat-every K] [--no-pictures]
    [--hide-numbers] [--web [--port N]] [--wait]``

    Collect labelled pairs (see :mod:`adverbs.skills.human.label`), in the terminal or on a web
    page (:mod:`adverbs.skills.human.web`). FILE must be missing, empty or a label file; while
    another process writes it, the command is refused naming that process, or with ``--wait``
    waits for it. Exit status 0 when FILE holds N labels (a study server: when stopped), 1 when
    the person stopped before (a rerun goes on), 2 on a usage or file error, 130 on Ctrl-C.
"""

from __future__ import annotations

import numpy as np

from adverbs import load_grammar
from adverbs.cli.options import (
    EXIT_INTERRUPTED,
    EXIT_OK,
    EXIT_REJECTED,
    non_negative_float,
    non_negative_int,
    positive_int,
    seed,
)
from adverbs.io.paths import check_output_directory, check_output_file
from adverbs.skills.commands import human as shared
from adverbs.skills.commands.human import add_showing, add_task, check_showing
from adverbs.skills.human.study import ORDERS, REPEAT_EVERY


def register_label(subparsers) -> None:
    label = subparsers.add_parser(
        "label",
        help="label pairs of executions with adverb phrases (training data)",
        description="Show pairs of executions and record how the second differs from the first, "
        "one JSON line per label, each written the moment it is given; a rerun with the same "
        "FILE resumes. An empty line or 'same' means no difference worth a word: the pair gets "
        "no label and the next pair takes its place. Exit status: 0 FILE holds N labels, "
        "1 stopped before, 2 usage or file error, 130 interrupted.",
    )
    add_task(label)
    label.add_argument(
        "--pairs",
        type=positive_int,
        required=True,
        metavar="N",
        help="how many labels FILE should hold",
    )
    label.add_argument("--out", metavar="FILE", help="the label file (JSON Lines)")
    label.add_argument(
        "--seed",
        type=seed,
        default=0,
        help="draws the pairs; the same seed shows everyone the same pairs (0)",
    )
    label.add_argument(
        "--who",
        default="person",
        metavar="NAME",
        help="recorded in each label's 'labeller' field (person)",
    )
    label.add_argument(
        "--simulated",
        action="store_true",
        help="let the task's simulated person label the same pairs",
    )
    label.add_argument(
        "--noise",
        type=non_negative_float,
        default=0.0,
        help="the simulated person's noise level (0)",
    )
    label.add_argument(
        "--no-pictures", dest="pictures", action="store_false", help="text summaries only, no PNG"
    )
    label.add_argument(
        "--wait",
        action="store_true",
        help="when another process is writing FILE, wait for it to end and then "
        "go on (default: refuse at once)",
    )
    label.add_argument(
        "--order",
        choices=ORDERS,
        help="the order of the pairs in a new file: 'shuffled', an order drawn "
        "from the seed and --who, or 'seed', the seed's (default: shuffled for a "
        "person, seed for --simulated); a file begun keeps its own",
    )
    label.add_argument(
        "--repeat-every",
        type=non_negative_int,
        metavar="K",
        help=f"after every K-th label show a pair labelled before again, a "
        f"consistency check (default: {REPEAT_EVERY} for a person, 0 (none) for "
        f"--simulated); a file begun keeps its own",
    )
    label.add_argument(
        "--study",
        metavar="DIR",
        help="with --web: a page for several people at this machine, which asks each "
        "participant's name and writes DIR/NAME.jsonl; it runs until Ctrl-C (for a study "
        "that participants join from their own computers, see 'adverbs study')",
    )
    add_showing(label)
    label.set_defaults(func=run_label, parser=label)


def _check_label_options(args) -> None:
    if args.noise and not args.simulated:
        args.parser.error("--noise applies to --simulated only")
    check_showing(args)
    if args.study and not args.web:
        args.parser.error("--study serves a web page: add --web")
    if args.study and (args.out or args.who != "person"):
        args.parser.error(
            "with --study the page asks each participant's name and writes "
            "DIR/NAME.jsonl: give neither --out nor --who"
        )
    if not args.study and not args.out:
        args.parser.error("give the label file: --out FILE (or --web --study DIR)")
    if args.web and args.simulated:
        args.parser.error("--simulated labels without a page: leave out --web")


def run_label(args) -> int:
    from adverbs.console.lines import LineReader
    from adverbs.skills.human.answers import vocabulary
    from adverbs.skills.human.label import label

    _check_label_options(args)
    if args.out:
        check_output_file(args.out, "--out")
    study = check_output_directory(args.study, "--study") if args.study else None
    task = shared.make_task(args.task)
    grammar = load_grammar(task.grammar)
    labeller = reader = None
    who = args.who
    plan = {
        "order": args.order,
        "repeat_every": args.repeat_every,
        "defaults": ("shuffled", REPEAT_EVERY),
    }
    if args.simulated:
        labeller = task.make_labeller(args.noise, np.random.default_rng([args.seed, 1]))
        who = args.who if args.who != "person" else f"simulated (noise {args.noise:g})"
        plan["defaults"] = ("seed", 0)
    elif args.web:
        from pathlib import Path

        from adverbs.skills.human.web.run import label_on_the_web

        status = label_on_the_web(
            task,
            grammar,
            args.pairs,
            args.seed,
            Path(args.out) if args.out else None,
            who,
            study,
            args.port,
            plan,
            pictures=args.pictures,
            hide_numbers=args.hide_numbers,
            wait=args.wait,
        )
        return _label_exit(status)
    else:
        reader = LineReader(words=vocabulary(grammar))
    status, _ = label(
        task,
        grammar,
        args.pairs,
        args.out,
        args.seed,
        reader,
        labeller=labeller,
        who=who,
        pictures=args.pictures,
        wait=args.wait,
        hide_numbers=args.hide_numbers,
        **plan,
    )
    return _label_exit(status)


def _label_exit(status: str) -> int:
    if status == "interrupted":
        return EXIT_INTERRUPTED
    return EXIT_OK if status in ("complete", "stopped") else EXIT_REJECTED
