"""The figures of an experiment: error curves, one trial's search, episodes against noise."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from adverbs.skills.core.protocols import Task
from adverbs.skills.experiment.config import ADVERB_METHODS, FLOOR, LABELS, REWARD_METHODS
from adverbs.skills.runtime.plotting import label_steps, new_figure, save_png
from adverbs.skills.tasks.registry import get_task

__all__ = [
    "plot_results",
    "plot_error_curves",
    "plot_search",
    "plot_noise",
    "plot_pairs",
    "representative_trial",
    "corrections",
]

DPI = 120
LEAST_CORRECTIONS = 3
"""The fewest corrections of the trial the search figure shows by default."""


def _error_curves(runs: list[dict], horizon: int) -> np.ndarray:
    """Each run's error of its current estimate at episodes 1..horizon (held after the end)."""
    grid = np.arange(1, horizon + 1)
    curves = np.empty((len(runs), horizon))
    for i, run in enumerate(runs):
        trace = np.asarray(run["trace"], dtype=float)
        positions = np.searchsorted(trace[:, 0], grid, side="right") - 1
        curves[i] = trace[np.clip(positions, 0, None), 1]
    return curves


COLOURS = {
    "asg": "tab:blue",
    "asg-halving": "tab:purple",
    "asg-projected": "tab:cyan",
    "asg-posterior": "tab:red",
    "asg-quantities": "tab:olive",
    "oracle": "black",
    "pi2cma": "tab:green",
    "cmaes": "tab:orange",
    "cem": "tab:brown",
    "bo": "tab:olive",
}


def _runs_of(results: dict, name: str) -> list[dict]:
    """Every trial's run of method ``name`` at the first noise level."""
    if name in REWARD_METHODS:
        return [t["reward"][name] for t in results["per_trial"]]
    return [t["adverb"][0][name] for t in results["per_trial"]]


def corrections(run: dict) -> int:
    """The phrases an adverb search's person said (a silent turn is no correction)."""
    if "phrases" in run:
        return sum(phrase is not None for phrase in run["phrases"])
    return int(run["paper_episodes"])


def representative_trial(results: dict, least: int = LEAST_CORRECTIONS) -> int:
    """The trial the search figure shows unless told otherwise.

    The first adverb method's search of that trial converged after at least ``least``
    corrections, as few as possible (the lowest such trial on ties), so that the figure shows
    a search with something to see in it; without one, the converged search with the most
    corrections, and trial 0 when no adverb method ran.
    """
    adverb = [m for m in results["methods"] if m in ADVERB_METHODS]
    if not adverb:
        return 0
    runs = _runs_of(results, adverb[0])
    counts = [(corrections(run), i) for i, run in enumerate(runs) if run["converged"]]
    enough = [(count, i) for count, i in counts if count >= least]
    if enough:
        return min(enough)[1]
    return max(counts, key=lambda c: (c[0], -c[1]))[1] if counts else 0


def plot_results(results: dict, out_dir: str | Path, task: Task | None = None) -> list[Path]:
    """Draw the error curves (Fig. 1c), one trial's search (Fig. 1b), when two or more noise
    levels ran, episodes by noise, and with several numbers of labelled pairs, episodes by pairs.

    The search figure shows ``results["shown_trial"]`` when set, else
    :func:`representative_trial`. A task adds its own plots through its renderer's
    ``plots(results, out_dir)`` (the :class:`~adverbs.skills.core.protocols.Renderer` protocol),
    which gets ``results`` with that key set.
    """
    task = task or get_task(results["task"])
    if results.get("shown_trial") is None:
        results = {**results, "shown_trial": representative_trial(results)}
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    methods = list(results["methods"])
    written = []
    if all("trace" in _runs_of(results, m)[0] for m in methods):
        written.append(plot_error_curves(results, task, out_dir / "error_curves.png"))
    if task.task_space.dim == 2 and any("taus" in _runs_of(results, m)[0] for m in methods):
        written.append(plot_search(results, task, out_dir / "search.png", results["shown_trial"]))
    if any(m in ADVERB_METHODS for m in methods) and len(results["by_noise"]) >= 2:
        written.append(plot_noise(results, out_dir / "episodes_vs_noise.png"))
    if len(results.get("by_pairs", {})) > 1:
        written.append(plot_pairs(results, out_dir / "labels_needed.png"))
    task_plots = getattr(task.renderer() if task.renderer else None, "plots", None)
    if callable(task_plots):
        written.extend(task_plots(results, out_dir) or [])
    return written


def _log_axis_in_plain_numbers(axis) -> None:
    """Ticks at 1, 2 and 5 times the powers of ten, written as plain numbers (0.05, not 5×10⁻²)."""
    from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter

    axis.set_major_locator(LogLocator(base=10, subs=(1.0, 2.0, 5.0)))
    axis.set_major_formatter(FuncFormatter(lambda value, _: f"{value:g}"))
    axis.set_minor_formatter(NullFormatter())


def plot_error_curves(results: dict, task: Task, path: Path) -> Path:
    """Each method's error against episodes (median and quartiles), and the fraction of trials
    converged (the paper's Fig. 1c); the convergence line is labelled on the plot and the
    legend sits below both panels."""
    methods = list(results["methods"])
    horizon = int(max(max(r["episodes"] for r in _runs_of(results, m)) for m in methods)) + 1
    horizon = max(horizon, 5)
    fig = new_figure((11.0, 5.0))
    fig.set_layout_engine("constrained")
    ax, bx = fig.subplots(1, 2)
    x = np.arange(1, horizon + 1)
    for name in methods:
        runs = _runs_of(results, name)
        curves = _error_curves(runs, horizon)
        low, mid, high = np.percentile(curves, [25, 50, 75], axis=0)
        ax.plot(x, mid, color=COLOURS.get(name), label=LABELS.get(name, name))
        ax.fill_between(x, low, high, color=COLOURS.get(name), alpha=0.2, linewidth=0)
        done = np.array([r["episodes"] if r["converged"] else np.inf for r in runs])
        bx.step(
            x, (done[None, :] <= x[:, None]).mean(axis=1), where="post", color=COLOURS.get(name)
        )
    line = task.convergence_error
    ax.axhline(line, color="red", linestyle="--", linewidth=1.2)
    # Labelled beside the axes, at the line's height, where no curve can run under the words.
    ax.annotate(
        f"◂ converged\n   below {line:.3g}\n   (the task's test)",
        xy=(1.0, line),
        xycoords=("axes fraction", "data"),
        xytext=(3, 0),
        textcoords="offset points",
        color="red",
        fontsize=8,
        va="center",
        ha="left",
    )
    for axis in (ax, bx):
        axis.set_xscale("log")
        axis.set_xlabel("episodes (every execution)")
        _log_axis_in_plain_numbers(axis.xaxis)
    ax.set_yscale("log")
    _log_axis_in_plain_numbers(ax.yaxis)
    ax.set_ylim(bottom=min(line / 1.6, ax.get_ylim()[0]))
    ax.set_ylabel(f"{task.error_label} of the current estimate")
    ax.set_title("error: median and quartiles of the trials")
    bx.set_ylabel("fraction of trials converged")
    bx.set_ylim(0, 1.02)
    bx.set_title("converged by the task's test")
    fig.legend(
        *ax.get_legend_handles_labels(),
        loc="outside lower center",
        ncol=min(len(methods), 6),
        fontsize=9,
        frameon=False,
    )
    fig.suptitle(f"{results['task']}: {results['trials']} trials, noise {results['noise'][0]:g}")
    return save_png(fig, path, DPI)


def _axis_label(space, i: int) -> str:
    unit = space.units[i] if i < len(space.units) else ""
    return f"{space.names[i]} ({unit})" if unit else space.names[i]


def plot_search(results: dict, task: Task, path: Path, trial: int = 0) -> Path:
    """One trial's searches over the contours of the error towards its target (Fig. 1b):
    the first adverb method's executions numbered, each phrase written beside the step it
    asked for, the other adverb methods' paths and PI²-CMA's samples beside them."""
    record = results["per_trial"][trial]
    space = task.task_space
    target = np.asarray(record["target"])
    gx = np.linspace(space.low[0], space.high[0], 90)
    gy = np.linspace(space.low[1], space.high[1], 90)
    error_grid = np.array([[task.error(np.array([a, b]), target) for a in gx] for b in gy])
    inside = np.array([[float(task.converged(np.array([a, b]), target)) for a in gx] for b in gy])
    fig = new_figure((9.0, 7.4))
    fig.set_layout_engine("constrained")
    ax = fig.subplots()
    contours = ax.contourf(gx, gy, error_grid, levels=15, cmap="Greys")
    fig.colorbar(contours, ax=ax, label=f"{task.error_label} to the target")
    if inside.any():
        ax.contour(gx, gy, inside, levels=[0.5], colors="red", linewidths=1)
        ax.plot([], [], color="red", linewidth=1, label="converged zone (the task's test)")
    pad = 0.03 * (space.upper - space.lower)
    ax.set_xlim(space.low[0] - pad[0], space.high[0] + pad[0])
    ax.set_ylim(space.low[1] - pad[1], space.high[1] + pad[1])
    adverb = [m for m in results["methods"] if m in ADVERB_METHODS]
    title = f"trial {trial}"
    drawn: dict[str, list] = {}
    for name in adverb:
        run = _runs_of(results, name)[trial]
        if "taus" not in run:
            continue
        main = name == adverb[0]
        said = corrections(run)
        label = f"{LABELS.get(name, name)}: {said} phrase{'' if said == 1 else 's'}" + (
            "" if run["converged"] else ", not converged"
        )
        same = [other for other, taus in drawn.items() if taus == run["taus"]]
        drawn[name] = run["taus"]
        if same:  # drawn already: say so rather than hide one line under another
            ax.plot(
                [],
                [],
                color=COLOURS.get(name),
                linestyle="--",
                marker="o",
                markersize=4,
                label=f"{label} (the same path as {LABELS.get(same[0], same[0])})",
            )
            continue
        taus = np.asarray(run["taus"])
        ax.plot(
            taus[:, 0],
            taus[:, 1],
            marker="o",
            color=COLOURS.get(name),
            zorder=4 if main else 3,
            linewidth=2.2 if main else 1.2,
            markersize=7 if main else 4,
            linestyle="-" if main else "--",
            alpha=1.0 if main else 0.8,
            label=label,
        )
        if main:
            for i, tau in enumerate(taus):
                ax.annotate(
                    str(i),
                    tau,
                    textcoords="offset points",
                    xytext=(5, 5),
                    fontsize=8,
                    color=COLOURS.get(name),
                    weight="bold",
                    zorder=6,
                )
            label_steps(ax, taus, run.get("phrases", []))
            title += f": {LABELS.get(name, name)} took {said} phrase{'' if said == 1 else 's'}"
    if "pi2cma" in results["methods"]:
        run = _runs_of(results, "pi2cma")[trial]
        if "taus" in run:
            taus = np.asarray(run["taus"])
            ax.scatter(
                taus[:, 0],
                taus[:, 1],
                s=9,
                color=COLOURS["pi2cma"],
                alpha=0.7,
                zorder=2,
                label=f"{LABELS['pi2cma']} samples ({run['paper_episodes']} to converge)",
            )
            means = np.asarray(run["means"])
            ax.plot(means[:, 0], means[:, 1], color=COLOURS["pi2cma"], linewidth=1, zorder=2)
            title += f", {LABELS['pi2cma']} {run['paper_episodes']} reward samples"
    ax.plot(
        *record["start"],
        marker="s",
        markersize=9,
        color="black",
        linestyle="none",
        label="start τ₀",
        zorder=3.5,
    )
    ax.plot(
        *target,
        marker="*",
        markersize=16,
        color="red",
        markeredgecolor="black",
        linestyle="none",
        label="target τ*",
        zorder=5,
    )
    ax.set_xlabel(_axis_label(space, 0))
    ax.set_ylabel(_axis_label(space, 1))
    ax.set_title(title, fontsize=10)
    # Two columns: with every adverb row, three of their labels are wider than the figure.
    fig.legend(
        *ax.get_legend_handles_labels(),
        loc="outside lower center",
        ncol=2,
        fontsize=8,
        frameon=False,
    )
    return save_png(fig, path, DPI)


def plot_noise(results: dict, path: Path) -> Path:
    """The adverb searches' episodes to converge against label noise, beside the reward-based
    searchers' (which hear no phrase, so noise leaves them alone)."""
    methods = list(results["methods"])
    levels = list(results["by_noise"])
    xs = [float(level) for level in levels]
    fig = new_figure((8.0, 5.4))
    fig.set_layout_engine("constrained")
    ax = fig.subplots()
    for name in (m for m in methods if m in ADVERB_METHODS):
        means = [results["by_noise"][lv][name]["paper_episodes_mean"] for lv in levels]
        sds = [results["by_noise"][lv][name]["paper_episodes_std"] for lv in levels]
        errors = np.asarray(sds) / math.sqrt(results["trials"])
        ax.errorbar(
            xs,
            means,
            yerr=errors,
            marker="o",
            capsize=3,
            color=COLOURS.get(name),
            label=f"{LABELS.get(name, name)} (phrases)",
        )
    for name in (m for m in methods if m in REWARD_METHODS):
        ax.axhline(
            results["methods"][name]["paper_episodes_mean"],
            color=COLOURS.get(name),
            linestyle=":",
            label=f"{LABELS.get(name, name)} (reward samples; hears no phrase)",
        )
    ax.set_yscale("log")
    _log_axis_in_plain_numbers(ax.yaxis)
    ax.set_xticks(xs)
    ax.set_xlabel("label noise of the simulated person (0: noiseless)")
    ax.set_ylabel("phrases or reward samples to converge (mean ± s.e.)")
    ax.set_title(f"{results['task']}: episodes to converge against label noise")
    fig.legend(
        *ax.get_legend_handles_labels(), loc="outside right center", fontsize=8, frameon=False
    )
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
        ax.errorbar(
            xs,
            means,
            yerr=np.asarray(sds) / math.sqrt(results["trials"]),
            marker="o",
            capsize=3,
            color=COLOURS.get(name),
            label=LABELS.get(name, name),
        )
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
