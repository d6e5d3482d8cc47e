"""How far the Fetch Place skill puts the block from where it was asked to, and what an episode
costs.

Places are drawn uniformly from the task space (seeded) and the eight corners of the task
space are added; each is executed once (``FetchPlaceSkill.execute``), and the distance between
where the block is at the episode's end and the place asked for is its error. Run with
``OMP_NUM_THREADS=1`` on an otherwise idle core::

    OMP_NUM_THREADS=1 python benchmarks/fetch_place_accuracy.py [--places 500] [--seed 0]

Prints the error's median, 90th percentile, mean and largest over the drawn places, the error
at each corner, the fraction within the env's 5 cm success radius, and the median time of an
execution (carried on from the shared grasp) and of the same episode run whole from a reset.
"""

from __future__ import annotations

import argparse
import itertools
import os
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--places", type=int, default=500, help="places drawn (500)")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)

    from adverbs.skills.fetch_place.env import SUCCESS_RADIUS
    from adverbs.skills.fetch_place.skill import FetchPlaceSkill, PlaceController

    skill = FetchPlaceSkill()
    space = skill.task_space
    places = space.sample(np.random.default_rng(args.seed), args.places)
    corners = np.array(list(itertools.product(*zip(space.low, space.high))))
    skill.grasp()  # made once per env; not part of any execution's time

    errors, seconds = [], []
    for tau in places:
        started = time.perf_counter()
        outcome = skill.execute(tau)
        seconds.append(time.perf_counter() - started)
        errors.append(outcome.info["distance"])
    whole = []
    for tau in places[: min(50, len(places))]:
        started = time.perf_counter()
        skill.env.run(tau, PlaceController(tau))
        whole.append(time.perf_counter() - started)
    mm = 1000 * np.asarray(errors)
    print(f"placement error over {len(places)} places drawn uniformly (seed {args.seed}):")
    print(
        f"  median {np.median(mm):.2f} mm, 90th percentile {np.percentile(mm, 90):.2f} mm, "
        f"mean {mm.mean():.2f} mm, largest {mm.max():.2f} mm"
    )
    within = np.mean(mm < 1000 * SUCCESS_RADIUS)
    print(f"  within the env's {100 * SUCCESS_RADIUS:.0f} cm: {within:.3f}")
    print("at the corners of the task space:")
    for corner in corners:
        error = 1000 * skill.execute(corner).info["distance"]
        where = ", ".join(f"{name} {value:.3f}" for name, value in zip(space.names, corner))
        print(f"  {where}: {error:.2f} mm")
    print(
        f"one execution (from the shared grasp): {1000 * np.median(seconds):.1f} ms; "
        f"the whole 50-step episode from a reset: {1000 * np.median(whole):.1f} ms (median)"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
