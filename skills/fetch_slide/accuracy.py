"""How accurate the parameterized skill is on goals it was not built on.

Draws held-out goals uniformly from the task space (its own seed, independent of the build's
grid), executes the skill for each and measures the distance from where the puck rests to the
goal. Writes ``accuracy.json`` (median, 90th percentile, fraction within the 5 cm success
radius, per goal) and ``accuracy_map.png`` (each goal coloured by its error over the table)::

    python -m adverbs.skills.fetch_slide.accuracy [--goals 300] [--seed 1] [--out DIR] \
        [--skill PATH]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

from adverbs.io.atomic import write_json


def held_out_accuracy(skill, goals: int, seed: int) -> dict:
    """Execute ``goals`` uniform goals; return the distances and their summary."""
    from adverbs.skills.fetch_slide.env import SUCCESS_RADIUS

    rng = np.random.default_rng(seed)
    taus = skill.task_space.sample(rng, goals)
    distances, off = [], []
    for tau in taus:
        outcome = skill.execute(tau)
        distances.append(float(np.linalg.norm(outcome.result - tau)))
        off.append(bool(outcome.info["off_table"]))
    d = np.asarray(distances)
    return {
        "goals": goals,
        "seed": seed,
        "median": float(np.median(d)),
        "p90": float(np.percentile(d, 90)),
        "mean": float(d.mean()),
        "max": float(d.max()),
        "within_success_radius": float(np.mean(d < SUCCESS_RADIUS)),
        "off_table": int(sum(off)),
        "taus": taus.tolist(),
        "distances": d.tolist(),
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description="held-out accuracy of the Fetch Slide skill")
    parser.add_argument("--goals", type=int, default=300)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--out", type=Path, default=Path("fetch-slide-accuracy"))
    parser.add_argument("--skill", type=Path, default=None, help="skill file (default: shipped)")
    parser.add_argument("--neighbors", type=int, default=None, help="K of the regression")
    args = parser.parse_args(argv)

    from adverbs.skills.fetch_slide.render import accuracy_map
    from adverbs.skills.fetch_slide.skill import FetchSlideSkill
    from adverbs.skills.runtime.fetch_robot import pin_threads

    pin_threads()
    skill = FetchSlideSkill.load(args.skill, n_neighbors=args.neighbors)
    started = time.perf_counter()
    report = held_out_accuracy(skill, args.goals, args.seed)
    report["seconds"] = time.perf_counter() - started
    report["skill"] = {
        "training_pairs": len(skill.outcomes),
        "n_neighbors": skill.n_neighbors,
        "goals_done": skill.provenance.get("goals_done"),
        "command": skill.provenance.get("command"),
    }
    write_json(args.out / "accuracy.json", report)
    accuracy_map(
        args.out / "accuracy_map.png",
        np.asarray(report["taus"]),
        np.asarray(report["distances"]),
        training=skill.outcomes,
        title=f"held-out error (K={skill.n_neighbors})\nmedian "
        f"{100 * report['median']:.1f} cm, 90th pct {100 * report['p90']:.1f} cm",
    )
    print(
        f"held-out goals {args.goals}: median {100 * report['median']:.2f} cm, "
        f"90th percentile {100 * report['p90']:.2f} cm, within 5 cm "
        f"{100 * report['within_success_radius']:.0f} %, off table {report['off_table']} "
        f"({report['seconds']:.0f} s) -> {args.out}"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
