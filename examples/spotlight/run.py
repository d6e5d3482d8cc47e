"""Run the experiment's adverb methods on the spotlight, a task from outside the project.

    python examples/spotlight/run.py [--trials 100] [--seed 0] [--methods ...]

The task is registered with ``register_task``, as a script or notebook registers its own (an
installed package would use the ``adverbs.tasks`` entry point instead); the table is the
experiment's.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))

from adverbs.skills.experiment import ExperimentConfig, format_table, run_experiment
from adverbs.skills.tasks import register_task


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=100)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument(
        "--methods", nargs="+", default=["asg", "asg-projected", "asg-posterior", "oracle"]
    )
    args = parser.parse_args()
    from spotlight_task import make_task

    register_task("spotlight", make_task)
    config = ExperimentConfig(
        task="spotlight",
        trials=args.trials,
        seed=args.seed,
        noise=(0.0,),
        methods=tuple(args.methods),
    )
    print(format_table(run_experiment(config)))


if __name__ == "__main__":
    main()
