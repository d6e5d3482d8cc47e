"""How long a grounding takes to fit, and to load from its model file, per regressor.

A model file is a recipe: loading it fits the grounding again (see
``adverbs.grounding.model_file``), so the load time is the fit time plus reading and checking the
JSON. The pairs are the Ball-Throw task's noiseless simulated labels (seed 0); the paper fits its
groundings on 30 (Ball-Throw) and 50 (Fetch Slide) pairs, and a fit's cost depends only on the
number of pairs and columns (both tasks have two task coordinates and two axes). Run on an otherwise
idle core::

    OMP_NUM_THREADS=1 python benchmarks/grounding_fit.py [--pairs 30 50] [--repeats 7]

Prints, per regressor and number of pairs, the median and the fastest of the timed fits and
loads, in milliseconds.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np


def _times(action, repeats: int) -> list[float]:
    times = []
    for _ in range(repeats):
        started = time.perf_counter()
        action()
        times.append(time.perf_counter() - started)
    return times


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument(
        "--pairs", type=int, nargs="+", default=[30, 50], help="numbers of labelled pairs (30 50)"
    )
    parser.add_argument("--repeats", type=int, default=7, help="timed fits per setting (7)")
    args = parser.parse_args(argv)

    from adverbs import load_grammar
    from adverbs.grounding.estimator import REGRESSORS, load_grounding
    from adverbs.skills.labels.labelled import fit_grounding, generate_pairs
    from adverbs.skills.tasks.registry import get_task

    task = get_task("ball-throw")
    grammar = load_grammar(task.grammar)
    folder = Path(tempfile.mkdtemp(prefix="grounding-fit-"))
    print(
        f"{'regressor':10} {'pairs':>5}  {'fit median':>10} {'fit min':>8}  "
        f"{'load median':>11} {'load min':>8}  (ms, {args.repeats} repeats)"
    )
    for n in args.pairs:
        pairs = generate_pairs(task, n=n, rng=np.random.default_rng(0))
        for name in sorted(REGRESSORS):

            def fit(pairs=pairs, name=name):
                return fit_grounding(pairs, grammar, task.task_space, name, random_state=0)

            path = fit().save(folder / f"{name}-{n}.model")  # also warms the imports
            fits = _times(fit, args.repeats)
            loads = _times(lambda path=path: load_grounding(path, grammar=grammar), args.repeats)
            print(
                f"{name:10} {n:5d}  {1e3 * np.median(fits):10.1f} {1e3 * min(fits):8.1f}  "
                f"{1e3 * np.median(loads):11.1f} {1e3 * min(loads):8.1f}"
            )
    for path in folder.iterdir():
        path.unlink()
    folder.rmdir()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
