"""The ``adverbs build-skill fetch-slide`` command.

A build writes into a folder of the user's (by default ``fetch-slide-skill/`` in the working
folder), never into the installed package: the skill that ships with the package is read from
its data folder, and replacing it is a change to the checkout
(``skills/fetch_slide/data/``), not something a command does behind the user's back.
"""

from __future__ import annotations

import argparse
import shlex
import sys
from pathlib import Path

from adverbs.cli.options import EXIT_OK, EXIT_REJECTED, EXIT_USAGE, positive_int, seed
from adverbs.io.paths import check_output_file
from adverbs.skills.commands.backend import add_backend_options, backend_from
from adverbs.skills.core.errors import SkillError

BUILDABLE = ("fetch-slide",)
"""The tasks whose skill this command builds."""


class NothingToBuildError(SkillError, LookupError):
    """A task whose skill ``build-skill`` does not build."""


DEFAULT_FOLDER = Path("fetch-slide-skill")
"""Where a build goes without ``--out``, relative to the working folder."""


def _default_out() -> Path:
    from adverbs.skills.fetch_slide.skill import SHIPPED_SKILL

    return DEFAULT_FOLDER / SHIPPED_SKILL


def register_build_skill(subparsers) -> None:
    """Add ``build-skill``: build a parameterized skill from policy searches."""
    parser = subparsers.add_parser(
        "build-skill",
        help="build the Fetch Slide parameterized skill (PI²-CMA over a grid of goals)",
        description=(
            "Search DMP strike parameters with PI²-CMA for a grid of puck goals and fit the "
            "K-nearest-neighbours skill on every rollout. Progress goes to stderr; finished "
            "goals are appended to a checkpoint, so running the same command again resumes."
        ),
    )
    parser.add_argument("skill", metavar="TASK", help="the task whose skill to build: fetch-slide")
    parser.add_argument(
        "--goals", type=positive_int, default=144, help="goals in the grid, at least 4 (144)"
    )
    add_backend_options(parser, "goals")
    parser.add_argument("--seed", type=seed, default=0, help="random seed (0)")
    parser.add_argument(
        "--budget", type=positive_int, default=120, help="episodes at most per goal (120)"
    )
    parser.add_argument(
        "--out",
        type=Path,
        default=None,
        help="the skill file to write (default: fetch-slide-skill/fetch_slide_skill.npz in the "
        "working folder; its provenance goes beside it as .json)",
    )
    parser.add_argument(
        "--checkpoint",
        type=Path,
        default=None,
        help="the checkpoint (JSON Lines) to resume from and append to (default: OUT with "
        "suffix .checkpoint.jsonl)",
    )
    parser.set_defaults(func=run_build_skill)


def run_build_skill(args: argparse.Namespace) -> int:
    from adverbs.skills.fetch_slide.build import BuildConfig, build
    from adverbs.skills.fetch_slide.goal_search import DEMONSTRATIONS
    from adverbs.skills.storage.file_kinds import check_output_kind
    from adverbs.skills.tasks.registry import task_source

    if args.skill not in BUILDABLE:
        task_source(args.skill)  # an unknown task's error lists the known ones
        raise NothingToBuildError(
            f"task {args.skill!r} has no skill that build-skill builds "
            f"(it builds: {', '.join(BUILDABLE)})"
        )
    backend = backend_from(args)
    out = args.out or _default_out()
    checkpoint = args.checkpoint or out.with_suffix(".checkpoint.jsonl")
    config = BuildConfig(goals=args.goals, seed=args.seed, budget=args.budget)
    if config.goals < 4:
        print(
            f"adverbs build-skill: --goals must be at least 4 (a 2 x 2 grid), got {config.goals}",
            file=sys.stderr,
        )
        return EXIT_USAGE
    least = len(DEMONSTRATIONS) + config.rollouts
    if config.budget < least:
        print(f"adverbs build-skill: --budget must be at least {least}", file=sys.stderr)
        return EXIT_USAGE
    command = "adverbs " + " ".join(shlex.quote(a) for a in sys.argv[1:])
    check_output_file(out, "--out")
    check_output_file(checkpoint, "--checkpoint")
    # A rerun replaces the skill file and its provenance (a build resumes); anything else there
    # (a label file, a model) is kept. The checkpoint is checked when it is opened.
    check_output_kind(out, "--out", "a skill file", {"zip"})
    check_output_kind(out.with_suffix(".json"), "--out", "a skill's provenance (JSON)", {"json"})
    if args.out is None:
        print(
            f"adverbs build-skill: no --out given: building into {out} (checkpoint {checkpoint})",
            file=sys.stderr,
            flush=True,
        )
    skill = build(config, out, checkpoint, command=command, backend=backend)
    if skill is None:
        print("adverbs build-skill: no rollout moved the puck; no skill written", file=sys.stderr)
        return EXIT_REJECTED
    summary = skill.provenance["per_goal_summary"]
    print(
        f"{out}: {len(skill.outcomes)} training pairs from {skill.provenance['goals_done']} goals; "
        f"per-goal best distance median {100 * summary['median_best_distance']:.1f} cm, "
        f"90th percentile {100 * summary['p90_best_distance']:.1f} cm"
    )
    return EXIT_OK
