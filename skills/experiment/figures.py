"""The figures of an experiment: error curves, one trial's search, episodes against noise."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from adverbs.skills.core import Task
from adverbs.skills.experiment.config import ADVERB_METHODS, FLOOR, LABELS, REWARD_METHODS
from adverbs.skills.plotting import new_figure, save_png
from adverbs.skills.tasks import get_task

__all__ = ["plot_results", "plot_error_curves", "plot_search", "plot_noise", "plot_pairs"]

DPI = 120


def _error_curves(runs: list[dict], horizon: int) -> np.ndarray:
    """Each run's error of its current estimate at episodes 1..horizon (held after the end)."""
    grid = np.arange(1, horizon + 1)
    curves = np.empty((len(runs), horizon))
    for i, run in enumerate(runs):
        trace = np.asarray(run["trace"], dtype=float)
        positions = np.searchsorted(trace[:, 0], grid, side="right") - 1
        curves[i] = trace[np.clip(positions, 0, None), 1]
    return curves


COLOURS = {"asg": "tab:blue", "asg-halving": "tab:purple", "asg-projected": "tab:cyan",
           "asg-posterior": "tab:red", "oracle": "black",
           "pi2cma": "tab:green", "cmaes": "tab:orange", "cem": "tab:brown", "bo": "tab:olive"}


def _runs_of(results: dict, name: str) -> list[dict]:
    """Every trial's run of method ``name`` at the first noise level."""
    if name in REWARD_METHODS:
        return [t["reward"][name] for t in results["per_trial"]]
    return [t["adverb"][0][name] for t in results["per_trial"]]


def plot_results(results: dict, out_dir: str | Path, task: Task | None = None) -> list[Path]:
    """Draw the error curves (Fig. 1c), one trial's search (Fig. 1b), episodes by noise and,
    with several numbers of labelled pairs, episodes by pairs.

    A task may add its own plots as ``task.extra["plots"]``, a callable
    ``(results, out_dir) -> list of paths``.
    """
    task = task or get_task(results["task"])
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    methods = list(results["methods"])
    written = []
    if all("trace" in _runs_of(results, m)[0] for m in methods):
        written.append(plot_error_curves(results, task, out_dir / "error_curves.png"))
    if task.task_space.dim == 2 and any("taus" in _runs_of(results, m)[0] for m in methods):
        written.append(plot_search(results, task, out_dir / "search_trial0.png"))
    if any(m in ADVERB_METHODS for m in methods):
        written.append(plot_noise(results, out_dir / "episodes_vs_noise.png"))
    if len(results.get("by_pairs", {})) > 1:
        written.append(plot_pairs(results, out_dir / "labels_needed.png"))
    task_plots = task.extra.get("plots")
    if callable(task_plots):
        written.extend(task_plots(results, out_dir) or [])
    return written


def plot_error_curves(results: dict, task: Task, path: Path) -> Path:
    """Each method's error against episodes (median and quartiles), and the fraction of trials
    converged (the paper's Fig. 1c)."""
    methods = list(results["methods"])
    horizon = int(max(max(r["episodes"] for r in _runs_of(results, m)) for m in methods)) + 1
    horizon = max(horizon, 5)
    fig = new_figure((11.0, 4.2))
    ax, bx = fig.subplots(1, 2)
    x = np.arange(1, horizon + 1)
    for name in methods:
        runs = _runs_of(results, name)
        curves = _error_curves(runs, horizon)
        low, mid, high = np.percentile(curves, [25, 50, 75], axis=0)
        ax.plot(x, mid, color=COLOURS.get(name), label=LABELS.get(name, name))
        ax.fill_between(x, low, high, color=COLOURS.get(name), alpha=0.2, linewidth=0)
        done = np.array([r["episodes"] if r["converged"] else np.inf for r in runs])
        bx.step(x, (done[None, :] <= x[:, None]).mean(axis=1), where="post",
                color=COLOURS.get(name), label=LABELS.get(name, name))
    ax.axhline(task.convergence_error, color="red", linestyle="--", linewidth=1,
               label="converged whenever below")
    for axis in (ax, bx):
        axis.set_xscale("log")
        axis.set_xlabel("episodes (every execution)")
    ax.set_yscale("log")
    ax.set_ylabel(f"{task.error_label} of the current estimate")
    ax.set_title("error: median and quartiles")
    bx.set_ylabel("fraction of trials converged")
    bx.set_ylim(0, 1.02)
    bx.set_title("converged by the task's test")
    ax.legend(fontsize=7)
    fig.suptitle(f"{results['task']}: {results['trials']} trials, noise {results['noise'][0]:g}")
    fig.tight_layout()
    return save_png(fig, path, DPI)


def plot_search(results: dict, task: Task, path: Path) -> Path:
    """Trial 0's searches over the contours of the error towards its target (Fig. 1b)."""
    first = results["per_trial"][0]
    space = task.task_space
    target = np.asarray(first["target"])
    gx = np.linspace(space.low[0], space.high[0], 90)
    gy = np.linspace(space.low[1], space.high[1], 90)
    error_grid = np.array([[task.error(np.array([a, b]), target) for a in gx] for b in gy])
    inside = np.array([[float(task.converged(np.array([a, b]), target)) for a in gx]
                       for b in gy])
    fig = new_figure((6.4, 5.0))
    ax = fig.subplots()
    contours = ax.contourf(gx, gy, error_grid, levels=15, cmap="Greys")
    fig.colorbar(contours, ax=ax, label="error")
    if inside.any():
        ax.contour(gx, gy, inside, levels=[0.5], colors="red", linewidths=1)
    for name in results["methods"]:
        run = _runs_of(results, name)[0]
        if "taus" not in run:
            continue
        taus = np.asarray(run["taus"])
        if name in REWARD_METHODS:
            if name == "pi2cma":
                ax.scatter(taus[:, 0], taus[:, 1], s=8, color=COLOURS[name], alpha=0.6,
                           label=f"{LABELS[name]} samples ({run['episodes']} to converge)")
                means = np.asarray(run["means"])
                ax.plot(means[:, 0], means[:, 1], color=COLOURS[name], linewidth=1)
        else:
            ax.plot(taus[:, 0], taus[:, 1], marker="o", color=COLOURS[name],
                    label=f"{LABELS[name]} ({run['paper_episodes']} phrases)")
    ax.plot(*first["start"], marker="s", color="black", linestyle="none", label="start τ₀")
    ax.plot(*target, marker="*", markersize=14, color="red", linestyle="none", label="target τ*")
    ax.set_xlabel(f"{space.names[0]} ({space.units[0]})" if space.units else space.names[0])
    ax.set_ylabel(f"{space.names[1]} ({space.units[1]})" if space.units else space.names[1])
    ax.set_title("one trial's search over the error contours (red: converged zone)")
    ax.legend(fontsize=7, loc="best")
    fig.tight_layout()
    return save_png(fig, path, DPI)


def plot_noise(results: dict, path: Path) -> Path:
    """The adverb searches' episodes to converge against label noise, beside the reward-based
    searchers' (which hear no phrase, so noise leaves them alone)."""
    methods = list(results["methods"])
    levels = list(results["by_noise"])
    xs = [float(level) for level in levels]
    fig = new_figure((6.4, 4.2))
    ax = fig.subplots()
    for name in (m for m in methods if m in ADVERB_METHODS):
        means = [results["by_noise"][lv][name]["paper_episodes_mean"] for lv in levels]
        sds = [results["by_noise"][lv][name]["paper_episodes_std"] for lv in levels]
        errors = np.asarray(sds) / math.sqrt(results["trials"])
        ax.errorbar(xs, means, yerr=errors, marker="o", capsize=3, color=COLOURS.get(name),
                    label=LABELS.get(name, name))
    for name in (m for m in methods if m in REWARD_METHODS):
        ax.axhline(results["methods"][name]["paper_episodes_mean"], color=COLOURS.get(name),
                   linestyle=":", label=f"{LABELS.get(name, name)} (hears no phrase)")
    ax.set_yscale("log")
    ax.set_xlabel("label noise level")
    ax.set_ylabel("paper_episodes to converge (mean ± s.e.)")
    ax.set_title(f"{results['task']}: episodes against label noise")
    ax.legend(fontsize=8)
    fig.tight_layout()
    return save_png(fig, path, DPI)


def plot_pairs(results: dict, path: Path) -> Path:
    """How few labels a person must give: each adverb method's episodes to converge against
    the number of labelled pairs it was trained on, the oracle (which needs none) as a line."""
    by_pairs = results["by_pairs"]
    counts = sorted(by_pairs, key=int)
    xs = [int(n) for n in counts]
    fig = new_figure((6.4, 4.2))
    ax = fig.subplots()
    for name in by_pairs[counts[0]]:
        means = [by_pairs[n][name]["paper_episodes_mean"] for n in counts]
        sds = [by_pairs[n][name]["paper_episodes_std"] for n in counts]
        ax.errorbar(xs, means, yerr=np.asarray(sds) / math.sqrt(results["trials"]), marker="o",
                    capsize=3, color=COLOURS.get(name), label=LABELS.get(name, name))
    if results.get("floor"):
        floor = results["floor"][f"{results['noise'][0]:g}"]["paper_episodes_mean"]
        ax.axhline(floor, color=COLOURS[FLOOR], linestyle="--", label=LABELS[FLOOR])
    ax.set_xticks(xs)
    ax.set_xlabel("labelled pairs the method was trained on")
    ax.set_ylabel("paper_episodes to converge (mean ± s.e.)")
    ax.set_title(f"{results['task']}: labels needed, noise {results['noise'][0]:g}")
    ax.legend(fontsize=8)
    fig.tight_layout()
    return save_png(fig, path, DPI)
