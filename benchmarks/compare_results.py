"""Two runs of an experiment, row by row: did a change move a row's numbers beyond noise?

    python benchmarks/compare_results.py BEFORE/results.json AFTER/results.json

Both runs must have the same task, seed and trials (so each trial has the same start and
target in both). For every row (the adverb rows at every noise level), prints paper-episodes
before and after (mean over the trials), their paired difference with the standard error of
the per-trial differences, the converged fractions, how many trials' paper-episodes changed
and how many trials changed at all (their path of executions to the last bit). A difference
within about two standard errors of zero is what rerunning with other random draws gives; a
row with no trial changed at all is bit-identical.
"""

from __future__ import annotations

import argparse
import json

import numpy as np


def _rows(results: dict) -> dict[str, list[dict]]:
    rows: dict[str, list[dict]] = {}
    for trial in results["per_trial"]:
        for name, run in trial["reward"].items():
            rows.setdefault(name, []).append(run)
        for level, runs in zip(results["noise"], trial["adverb"]):
            for name, run in runs.items():
                rows.setdefault(f"{name} @ {level:g}", []).append(run)
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("before")
    parser.add_argument("after")
    args = parser.parse_args()
    with open(args.before) as file:
        before = json.load(file)
    with open(args.after) as file:
        after = json.load(file)
    for key in ("task", "seed", "trials"):
        if before[key] != after[key]:
            raise SystemExit(f"the runs differ in {key}: {before[key]} and {after[key]}")
    old, new = _rows(before), _rows(after)
    print(
        f"{'row':<22} {'before':>7} {'after':>7} {'after - before':>16} "
        f"{'converged':>15} {'episodes changed':>17} {'trials changed':>15}"
    )
    for name in old:
        if name not in new:
            continue
        a = np.array([run["paper_episodes"] for run in old[name]], dtype=float)
        b = np.array([run["paper_episodes"] for run in new[name]], dtype=float)
        diff = b - a
        se = diff.std(ddof=1) / np.sqrt(len(diff)) if len(diff) > 1 else 0.0
        ca = np.mean([run["converged"] for run in old[name]])
        cb = np.mean([run["converged"] for run in new[name]])
        changed = sum(x != y for x, y in zip(old[name], new[name]))
        moved = int(np.count_nonzero(diff))
        print(
            f"{name:<22} {a.mean():7.2f} {b.mean():7.2f} {diff.mean():+8.2f} ± {se:5.2f} "
            f"{100 * ca:6.1f} → {100 * cb:5.1f} % {moved:>10} of {len(diff)} "
            f"{changed:>8} of {len(diff)}"
        )


if __name__ == "__main__":
    main()
