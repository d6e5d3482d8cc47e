"""The report of an experiment: its figures gathered, the table it prints, ``results.json``."""

from __future__ import annotations

import inspect
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from adverbs.io.atomic import write_json
from adverbs.skills.core.protocols import Task
from adverbs.skills.experiment.config import (
    ADVERB_METHODS,
    FLOOR,
    LABELS,
    REWARD_METHODS,
    ExperimentConfig,
)

__all__ = ["summarise", "adverb_worth", "format_table", "format_cost", "write_results"]


def _stats(runs: list[dict]) -> dict:
    episodes = np.array([r["episodes"] for r in runs], dtype=float)
    paper = np.array([r["paper_episodes"] for r in runs], dtype=float)
    converged = np.array([r["converged"] for r in runs], dtype=bool)
    paper_converged = np.array([r["paper_converged"] for r in runs], dtype=bool)

    def sd(a):
        return float(a.std(ddof=1)) if a.size > 1 else 0.0

    return {
        "episodes_mean": float(episodes.mean()),
        "episodes_median": float(np.median(episodes)),
        "episodes_std": sd(episodes),
        "paper_episodes_mean": float(paper.mean()),
        "paper_episodes_median": float(np.median(paper)),
        "paper_episodes_std": sd(paper),
        "paper_episodes_mean_when_converged": (
            float(paper[paper_converged].mean()) if paper_converged.any() else None
        ),
        "converged_fraction": float(converged.mean()),
        "paper_converged_fraction": float(paper_converged.mean()),
        "final_error_median": float(np.median([r["final_error"] for r in runs])),
    }


def adverb_worth(stats: dict, methods: Sequence[str]) -> tuple[dict, dict]:
    """How many reward samples one adverb phrase is worth: for each adverb method and
    reward-based method, the ratio of their mean paper episodes (phrases, reward samples).

    Only methods that converged in every trial have a count to compare (a search that never
    converges counts its budget), so a pair in which either did not is left out of the first
    dictionary and named in the second, ``{"pi2cma/asg": ["asg"]}``, with the methods that did
    not converge.
    """
    worth, withheld = {}, {}
    for adverb in (m for m in methods if m in ADVERB_METHODS and m != FLOOR):
        for reward in (m for m in methods if m in REWARD_METHODS):
            key = f"{reward}/{adverb}"
            unconverged = [m for m in (adverb, reward) if stats[m]["converged_fraction"] < 1.0]
            denominator = stats[adverb]["paper_episodes_mean"]
            if unconverged or not denominator:
                withheld[key] = unconverged
            else:
                worth[key] = stats[reward]["paper_episodes_mean"] / denominator
    return worth, withheld


def summarise(
    task: Task,
    config: ExperimentConfig,
    trials: int,
    regressor: str,
    methods: Sequence[str],
    noise: Sequence[float],
    per_trial: list[dict],
    pairs: Sequence[int] = (),
) -> dict:
    """The results of an experiment (``results.json`` but for its ``run`` timings): every
    method's figures at every noise level, what one adverb is worth in reward samples, the
    task's settings and each trial's counts."""
    by_noise = {}
    for level_index, level in enumerate(noise):
        level_stats = {}
        for name in methods:
            if name in REWARD_METHODS:
                runs = [t["reward"][name] for t in per_trial]
            else:
                runs = [t["adverb"][level_index][name] for t in per_trial]
            level_stats[name] = _stats(runs)
        by_noise[f"{level:g}"] = level_stats
    methods_stats = by_noise[f"{noise[0]:g}"]
    worth, withheld = adverb_worth(methods_stats, methods)
    ratio = {}
    if FLOOR in methods:
        for noise_name, stats in by_noise.items():
            floor = stats[FLOOR]["paper_episodes_mean"]
            ratio[noise_name] = {
                m: (stats[m]["paper_episodes_mean"] / floor if floor else None)
                for m in methods
                if m in ADVERB_METHODS and m != FLOOR
            }
    by_pairs = {}
    if len(pairs) > 1:
        learners = [m for m in methods if m in ADVERB_METHODS and m != FLOOR]
        by_pairs[str(pairs[0])] = {m: methods_stats[m] for m in learners}
        for n in pairs[1:]:
            by_pairs[str(n)] = {
                m: _stats([t["by_pairs"][str(n)][m] for t in per_trial]) for m in learners
            }
    return {
        "task": task.name,
        "seed": config.seed,
        "trials": trials,
        "regressor": "model file" if config.model else regressor,
        "labels": config.labels,
        "model": config.model,
        "noise": list(noise),
        "pairs": list(pairs),
        "methods": methods_stats,
        "by_noise": by_noise,
        "floor": {level: stats[FLOOR] for level, stats in by_noise.items()}
        if FLOOR in methods
        else {},
        "ratio_to_floor": ratio,
        "by_pairs": by_pairs,
        "adverb_worth": worth,
        "adverb_worth_withheld": withheld,
        "paper": dict(task.paper),
        "convergence": inspect.getdoc(task.converged) or "",
        "error": inspect.getdoc(task.error) or "",
        "convergence_error": task.convergence_error,
        "rollouts_per_update": task.rollouts_per_update,
        "budget": {"max_episodes": task.max_episodes, "max_corrections": task.max_corrections},
        "per_trial": per_trial,
    }


def _fmt(mean: float, sd: float) -> str:
    return f"{mean:6.2f} ± {sd:5.2f}"


def format_table(results: dict) -> str:
    """The results table: one row per method at the first noise level, the paper beside, each
    adverb method's mean as a ratio to the oracle's (the floor the phrases allow)."""
    paper = results.get("paper", {})
    first = f"{results['noise'][0]:g}"
    ratio = results.get("ratio_to_floor", {}).get(first, {})
    lines = [
        f"{results['task']}: {results['trials']} trials, seed {results['seed']}, "
        f"regressor {results['regressor']}, noise {results['noise'][0]:g}"
        + (f", {results['pairs'][0]} labelled pairs" if results.get("pairs") else ""),
        f"{'method':<28} {'episodes (mean ± sd)':>20} {'median':>6}  "
        f"{'paper_episodes':>16} {'median':>6}  {'converged':>9}  {'paper':>5}  {'÷ oracle':>8}",
    ]
    for name, s in results["methods"].items():
        figure = paper.get(name)
        times = ratio.get(name)
        lines.append(
            f"{LABELS.get(name, name):<28} {_fmt(s['episodes_mean'], s['episodes_std']):>20} "
            f"{s['episodes_median']:6.1f}  "
            f"{_fmt(s['paper_episodes_mean'], s['paper_episodes_std']):>16} "
            f"{s['paper_episodes_median']:6.1f}  {s['converged_fraction']:9.2f}  "
            f"{'' if figure is None else f'{figure:5.1f}':>5}  "
            f"{'' if times is None else f'{times:8.2f}':>8}"
        )
    for key, value in results.get("adverb_worth", {}).items():
        reward, adverb = key.split("/")
        if value is None or reward == "cem":
            continue
        line = (
            f"one adverb ({LABELS.get(adverb, adverb)}) is worth {value:.1f} "
            f"{LABELS.get(reward, reward)} reward samples"
        )
        if reward == "pi2cma" and adverb == "asg" and "adverb_worth" in paper:
            line += f" (paper: {paper['adverb_worth']:.1f})"
        lines.append(line)
    unconverged = dict.fromkeys(
        m for names in results.get("adverb_worth_withheld", {}).values() for m in names
    )
    for name in unconverged:
        converged = round(results["methods"][name]["converged_fraction"] * results["trials"])
        line = (
            f"no adverb-worth figure with {LABELS.get(name, name)}: it converged in "
            f"{converged} of {results['trials']} trials, and a search that does not "
            f"converge has no count to compare"
        )
        if name == "asg" and "adverb_worth" in paper:
            line += f" (paper: {paper['adverb_worth']:.1f} PI²-CMA reward samples)"
        lines.append(line)
    adverb = [m for m in results["methods"] if m in ADVERB_METHODS]
    if len(results["noise"]) > 1 and adverb:
        lines.append("paper_episodes (converged fraction) by label noise:")
        lines.append(_grid_table("noise", adverb, results["by_noise"]))
    if len(results.get("by_pairs", {})) > 1:
        lines.append(f"paper_episodes (converged fraction) by labelled pairs, noise {first}:")
        lines.append(
            _grid_table(
                "pairs", list(next(iter(results["by_pairs"].values()))), results["by_pairs"]
            )
        )
    return "\n".join(lines)


def _grid_table(key: str, methods: list[str], rows: dict) -> str:
    lines = [f"{key:>7} " + " ".join(f"{LABELS.get(m, m):>28}" for m in methods)]
    for value, stats in rows.items():
        lines.append(
            f"{value:>7} "
            + " ".join(
                f"{stats[m]['paper_episodes_mean']:20.2f} ({stats[m]['converged_fraction']:.2f})"
                for m in methods
            )
        )
    return "\n".join(lines)


def format_cost(run: dict, largest: int = 4) -> str:
    """Where a run's CPU went: the trials' CPU seconds, then the ``largest`` parts of it (a
    row's searches, the shared groundings and level models) with their seconds."""
    parts = {k: v for k, v in run.get("cpu_time_s_by_part", {}).items() if k != "trial"}
    line = f"the trials took {run['trial_cpu_time_s']:.1f} s of CPU"
    if parts:
        shown = list(parts.items())[:largest]
        line += " (" + ", ".join(f"{LABELS.get(k, k)} {v:.1f} s" for k, v in shown)
        line += ", ...)" if len(parts) > largest else ")"
    return line


def write_results(out_dir: str | Path, results: dict) -> Path:
    """Write ``out_dir/results.json`` atomically."""
    path = Path(out_dir) / "results.json"
    write_json(path, results)
    return path
