"""Compare the posterior search's likelihood models and ways of choosing the next execution.

    python benchmarks/level_models.py [--task ball-throw] [--trials 50] [--seed 11]
        [--noise 0] [--pairs N] [--variants ordinal:mean multinomial:mean ...]

Each variant is ``MAGNITUDE:CHOOSE[:FLOOR[:PENALTY]]``: the level model's magnitude part
(``ordinal`` or ``multinomial``), the choice of the next execution (``mean`` or ``accept``),
the magnitude floor and the L2 penalty; an empty field keeps the model's default. ``oracle``
runs the floor and ``asg`` / ``asg-projected`` the grounding updates, for comparison. Trials use the
experiment's own draws (start, target, labelled pairs and the person's noise for a seed), so a
variant's figures are comparable with the experiment's rows for the same seed. Prints paper_episodes
(mean, median, max) and the fraction converged per variant.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from adverbs.skills.core.search import run_search
from adverbs.skills.experiment.methods import adverb_searcher
from adverbs.skills.experiment.trial import _child, _grammar, _noise_key, _skill
from adverbs.skills.labels.labelled import fit_grounding, generate_pairs
from adverbs.skills.searchers.levels import fit_level_model
from adverbs.skills.searchers.posterior import PosteriorSearch
from adverbs.skills.tasks.registry import get_task, task_source


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--task", default="ball-throw")
    parser.add_argument("--trials", type=int, default=50)
    parser.add_argument("--seed", type=int, default=11)
    parser.add_argument("--noise", type=float, default=0.0)
    parser.add_argument("--pairs", type=int, default=None)
    parser.add_argument("--variants", nargs="+", default=["ordinal:mean", "multinomial:mean"])
    args = parser.parse_args()
    source = task_source(args.task)
    task, skill, grammar = get_task(args.task), _skill(source), _grammar(source)
    key = _noise_key(args.noise)
    counts = {variant: [] for variant in args.variants}
    started = time.perf_counter()
    for index in range(args.trials):
        trial = _child(np.random.SeedSequence(args.seed), index)
        draw = np.random.default_rng(_child(trial, 0))
        start, target = task.task_space.sample(draw), task.task_space.sample(draw)
        label_rng = np.random.default_rng(_child(trial, 2, key, 0))
        pairs = generate_pairs(task, n=args.pairs, noise=args.noise, rng=label_rng, skill=skill)
        grounding = fit_grounding(
            pairs,
            grammar,
            task.task_space,
            task.default_regressor,
            random_state=int(label_rng.integers(2**31 - 1)),
        )
        for variant in args.variants:
            # Every variant hears the same person (the stream of the experiment's asg row).
            person = task.make_labeller(args.noise, np.random.default_rng(_child(trial, 2, key, 1)))
            parts = variant.split(":")
            if parts[0] in ("oracle", "asg", "asg-projected"):
                searcher = adverb_searcher(
                    parts[0],
                    task,
                    grammar,
                    start,
                    grounding,
                    skill,
                    args.noise,
                    np.random.default_rng(_child(trial, 3, key, 8)),
                )
            else:
                params = {"magnitude": parts[0]}
                if len(parts) > 2 and parts[2]:
                    params["magnitude_floor"] = float(parts[2])
                if len(parts) > 3 and parts[3]:
                    params["penalty"] = float(parts[3])
                model = fit_level_model(grounding, task.task_space, **params)
                searcher = PosteriorSearch(model, grammar, task.task_space, start, choose=parts[1])
            result = run_search(
                searcher,
                skill,
                target,
                task.error,
                task.converged,
                labeller=person,
                max_corrections=task.max_corrections,
            )
            counts[variant].append((result.paper_episodes, result.converged))
    print(
        f"{args.task}: {args.trials} trials, seed {args.seed}, noise {args.noise:g}, "
        f"{args.pairs or task.training_pairs} labelled pairs"
    )
    for variant, runs in counts.items():
        episodes = np.array([r[0] for r in runs], dtype=float)
        converged = np.mean([r[1] for r in runs])
        print(
            f"{variant:28s} paper_episodes mean {episodes.mean():.2f} median "
            f"{np.median(episodes):.1f} max {episodes.max():.0f}  converged {converged:.2f}"
        )
    print(f"wall time {time.perf_counter() - started:.1f} s")


if __name__ == "__main__":
    main()
