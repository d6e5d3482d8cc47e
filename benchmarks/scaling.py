"""How the searches scale with the number of axes: synthetic skills of 2 to 8 coordinates.

    python benchmarks/scaling.py [--dims 2 3 4 6 8] [--families separable mixed coupled]
        [--trials 20] [--seed 1] [--noise 0] [--jobs 2] [--words] [--pairs N]
        [--methods asg asg-halving asg-projected asg-posterior oracle pi2cma]
        [--belief auto] [--out results/scaling] [--figure docs/pictures/scaling.png]

The tasks are those of ``benchmarks/synthetic_tasks.py`` (separable, the person's axes mixing
the coordinates, the skill's outcome coupling them), registered as a researcher's package
would register them. Every trial draws a start, a target and the labelled pairs; every method
starts from the same start towards the same target, with the experiment's own searchers
(``adverbs.skills.experiment.methods``). Prints per family and ``d``: paper-episodes to converge
(phrases for the adverb searches, reward samples ``K × updates`` for PI²-CMA), the converged
fraction, the compute per phrase (ms of CPU in the searcher: its construction, ``ask`` and
``tell``; per reward sample for PI²-CMA) and the best adverb search's phrases over the oracle's.
Writes ``scaling.json`` (every run), ``scaling.csv`` (the summary) and ``scaling.png`` to
``--out``, and the figure to ``--figure`` too. Seeds derive from ``--seed``, the family, ``d``
and the trial, so the numbers are the same for any ``--jobs``; compute is measured under
whatever else the machine runs.
"""

from __future__ import annotations

import argparse
import csv
import io
import json
import sys
import time
from pathlib import Path

import numpy as np

BENCHMARKS = Path(__file__).resolve().parent
FAMILIES = {"separable": "", "mixed": "-mixed", "coupled": "-coupled", "warped": "-warped"}
DEFAULT_FAMILIES = ("separable", "mixed", "coupled")
METHODS = ("asg", "asg-halving", "asg-projected", "asg-posterior", "oracle", "pi2cma")
ADVERB_ROWS = ("asg", "asg-halving", "asg-projected", "asg-posterior")


def _synthetic():
    if str(BENCHMARKS) not in sys.path:
        sys.path.insert(0, str(BENCHMARKS))
    import synthetic_tasks

    return synthetic_tasks


class Timed:
    """A searcher whose construction, ``ask`` and ``tell`` are timed (process CPU time)."""

    def __init__(self, make, *args, **kwargs):
        started = time.process_time()
        self.searcher = make(*args, **kwargs)
        self.seconds = time.process_time() - started
        self.feedback = self.searcher.feedback

    @property
    def mean(self):
        return self.searcher.mean

    def ask(self):
        started = time.process_time()
        try:
            return self.searcher.ask()
        finally:
            self.seconds += time.process_time() - started

    def tell(self, taus, feedback):
        started = time.process_time()
        try:
            self.searcher.tell(taus, feedback)
        finally:
            self.seconds += time.process_time() - started


def run_trial(name, family, dim, trial, seed, noise, methods, pairs, belief, words) -> list[dict]:
    """Every method of ``methods`` on one trial of task ``name``: one record per method."""
    from threadpoolctl import threadpool_limits

    from adverbs import load_grammar
    from adverbs.skills.core.search import run_search
    from adverbs.skills.experiment.config import STREAMS
    from adverbs.skills.experiment.methods import adverb_searcher, reward_searcher
    from adverbs.skills.labels.labelled import fit_grounding, generate_pairs
    from adverbs.skills.searchers import adverb, oracle, pi2cma, posterior  # noqa: F401
    from adverbs.skills.searchers.levels import fit_level_model

    task = _synthetic().make_task(name + ("-words" if words else ""), pairs)
    grammar, skill, space = load_grammar(task.grammar), task.make_skill(), task.task_space
    keys = (list(FAMILIES).index(family), dim, trial)
    root = np.random.SeedSequence(seed, spawn_key=keys)

    def stream(*more):
        return np.random.default_rng(np.random.SeedSequence(seed, spawn_key=keys + more))

    draw = np.random.default_rng(root)
    start, target = space.sample(draw), space.sample(draw)
    records = []
    with threadpool_limits(limits=1):
        label_rng = stream(2, 0)
        started = time.process_time()
        labelled = generate_pairs(task, noise=noise, rng=label_rng, skill=skill)
        grounding = fit_grounding(
            labelled,
            grammar,
            space,
            task.default_regressor,
            random_state=int(label_rng.integers(2**31 - 1)),
        )
        grounding_s = time.process_time() - started
        started = time.process_time()
        level_model = fit_level_model(grounding, space)
        level_s = time.process_time() - started
        for method in methods:
            key = STREAMS[method]
            if method == "pi2cma":
                searcher = Timed(reward_searcher, method, task, start, stream(1, key))
                result = run_search(
                    searcher,
                    skill,
                    target,
                    task.error,
                    task.converged,
                    max_episodes=task.max_episodes,
                )
            else:
                searcher = Timed(
                    adverb_searcher,
                    method,
                    task,
                    grammar,
                    start,
                    grounding,
                    skill,
                    noise,
                    stream(3, key),
                    level_model=level_model,
                    belief=belief,
                )
                result = run_search(
                    searcher,
                    skill,
                    target,
                    task.error,
                    task.converged,
                    labeller=task.make_labeller(noise, stream(2, 1 + key)),
                    max_corrections=task.max_corrections,
                )
            told = max(1, len(result.phrases) if method != "pi2cma" else len(result.taus))
            records.append(
                {
                    "task": task.name,
                    "family": family,
                    "d": dim,
                    "trial": trial,
                    "method": method,
                    "belief": getattr(searcher.searcher, "belief_kind", None),
                    "paper_episodes": result.paper_episodes,
                    "converged": bool(result.paper_converged),
                    "compute_ms_per_phrase": 1000.0 * searcher.seconds / told,
                    "grounding_fit_ms": 1000.0 * grounding_s,
                    "level_model_fit_ms": 1000.0 * level_s,
                }
            )
    return records


def summarise(records: list[dict]) -> list[dict]:
    """One row per family, ``d`` and method: means over the trials."""
    groups: dict[tuple, list[dict]] = {}
    for r in records:
        groups.setdefault((r["family"], r["d"], r["method"]), []).append(r)
    rows = []

    def order(item):
        family, dim, method = item[0]
        return list(FAMILIES).index(family), dim, METHODS.index(method)

    for (family, dim, method), runs in sorted(groups.items(), key=order):
        rows.append(
            {
                "family": family,
                "d": dim,
                "method": method,
                "belief": runs[0]["belief"] or "",
                "trials": len(runs),
                "paper_episodes_mean": float(np.mean([r["paper_episodes"] for r in runs])),
                "converged_fraction": float(np.mean([r["converged"] for r in runs])),
                "compute_ms_per_phrase": float(np.mean([r["compute_ms_per_phrase"] for r in runs])),
                "level_model_fit_ms": float(np.mean([r["level_model_fit_ms"] for r in runs])),
            }
        )
    return rows


def best_over_oracle(rows: list[dict], family: str, dim: int) -> tuple[str, float] | None:
    """The adverb search (not the oracle) with the fewest phrases among those converging in at
    least 95 % of trials, and its phrases over the oracle's."""
    here = {r["method"]: r for r in rows if r["family"] == family and r["d"] == dim}
    if "oracle" not in here:
        return None
    good = [here[m] for m in ADVERB_ROWS if m in here and here[m]["converged_fraction"] >= 0.95]
    if not good:
        return None
    best = min(good, key=lambda r: r["paper_episodes_mean"])
    return best["method"], best["paper_episodes_mean"] / here["oracle"]["paper_episodes_mean"]


def format_tables(rows: list[dict], header: str) -> str:
    """The printed tables: per family, phrases (converged %) and compute per phrase by ``d``."""
    out = [header]
    for family in FAMILIES:
        mine = [r for r in rows if r["family"] == family]
        if not mine:
            continue
        methods = [m for m in METHODS if any(r["method"] == m for r in mine)]
        dims = sorted({r["d"] for r in mine})
        cell = {(r["d"], r["method"]): r for r in mine}
        out.append(f"\n{family}: paper-episodes to converge (converged %), best adverb ÷ oracle")
        out.append(" d  " + "".join(f"{m:>16}" for m in methods) + "   best ÷ oracle")
        for dim in dims:
            line = f"{dim:>2}  "
            for m in methods:
                r = cell.get((dim, m))
                line += (
                    f"{r['paper_episodes_mean']:>9.2f} ({100 * r['converged_fraction']:3.0f} %)"
                    if r
                    else " " * 16
                )
            best = best_over_oracle(rows, family, dim)
            line += f"   {best[1]:.2f} {best[0]}" if best else "   -"
            out.append(line)
        out.append(f"{family}: compute per phrase (ms; PI²-CMA per reward sample), belief")
        out.append(" d  " + "".join(f"{m:>16}" for m in methods))
        for dim in dims:
            line = f"{dim:>2}  "
            for m in methods:
                r = cell.get((dim, m))
                tag = f" {r['belief'][:4]}" if r and r["belief"] else ""
                line += f"{r['compute_ms_per_phrase']:>11.2f}{tag:5}" if r else " " * 16
            out.append(line)
    return "\n".join(out)


def write_csv(rows: list[dict]) -> str:
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=list(rows[0]))
    writer.writeheader()
    writer.writerows(rows)
    return buffer.getvalue()


def draw_figure(rows: list[dict], title: str):
    """Phrases, converged fraction and compute per phrase (rows) against ``d`` for each
    family (columns), one line per method."""
    from matplotlib.ticker import NullFormatter, ScalarFormatter

    from adverbs.skills.runtime.plotting import new_figure

    families = [f for f in FAMILIES if any(r["family"] == f for r in rows)]
    fig = new_figure((4.2 * len(families), 9.0))
    grid = np.array(fig.subplots(3, len(families), squeeze=False, sharex=True))
    metrics = (
        ("paper_episodes_mean", "paper-episodes to converge", "log"),
        ("converged_fraction", "converged fraction", "linear"),
        ("compute_ms_per_phrase", "compute per phrase (ms)", "log"),
    )
    for column, family in enumerate(families):
        for method_index, method in enumerate(METHODS):
            mine = sorted(
                (r for r in rows if r["family"] == family and r["method"] == method),
                key=lambda r: r["d"],
            )
            if not mine:
                continue
            style = "--" if method in ("oracle", "pi2cma") else "-"
            for row, (key, _, _) in enumerate(metrics):
                grid[row, column].plot(
                    [r["d"] for r in mine],
                    [r[key] for r in mine],
                    style,
                    marker="o",
                    color=f"C{method_index}",
                    label=method if row == 0 and column == 0 else None,
                )
        grid[0, column].set_title(family)
        for row, (_, label, scale) in enumerate(metrics):
            ax = grid[row, column]
            ax.set_yscale(scale)
            if scale == "log":
                ax.yaxis.set_major_formatter(ScalarFormatter())
                ax.yaxis.set_minor_formatter(NullFormatter())
            if column == 0:
                ax.set_ylabel(label)
        grid[1, column].set_ylim(-0.02, 1.02)
        grid[2, column].axhline(20.0, color="grey", linewidth=0.8)
        grid[2, column].set_xlabel("axes d")
        grid[2, column].set_xticks(sorted({r["d"] for r in rows}))
    fig.legend(*grid[0, 0].get_legend_handles_labels(), loc="lower center", ncol=6, fontsize=9)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout(rect=(0, 0.04, 1, 0.97))
    return fig


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--dims", type=int, nargs="+", default=[2, 3, 4, 6, 8])
    parser.add_argument(
        "--families", nargs="+", choices=list(FAMILIES), default=list(DEFAULT_FAMILIES)
    )
    parser.add_argument("--trials", type=int, default=20)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--noise", type=float, default=0.0)
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--methods", nargs="+", choices=METHODS, default=list(METHODS))
    parser.add_argument("--pairs", type=int, default=None, help="labelled pairs (default 15 d)")
    parser.add_argument("--belief", default="auto", help="auto, grid, factored or particles")
    parser.add_argument("--words", action="store_true", help="people who only speak")
    parser.add_argument("--out", type=Path, default=Path("results/scaling"))
    parser.add_argument("--figure", type=Path, default=None, help="also write the figure here")
    args = parser.parse_args(argv)
    if args.trials < 1 or any(not 2 <= d <= 8 for d in args.dims):
        parser.error("--trials must be positive and every --dims between 2 and 8")
    from adverbs.io.atomic import write_text
    from adverbs.skills.runtime.parallel import Backend, unordered
    from adverbs.skills.runtime.plotting import save_png

    methods = tuple(m for m in METHODS if m in args.methods)
    calls = [
        (f"synth{d}{FAMILIES[f]}", f, d, t, args.seed, args.noise, methods, args.pairs,
         args.belief, args.words)
        for f in args.families
        for d in sorted(set(args.dims))
        for t in range(args.trials)
    ]  # fmt: skip
    started, records = time.perf_counter(), []
    print(f"{len(calls)} trials x {len(methods)} methods with {args.jobs} job(s)", file=sys.stderr)
    with unordered(run_trial, calls, Backend("local", args.jobs)) as results:
        for done, trial in enumerate(results, start=1):
            records.extend(trial)
            if done % max(1, len(calls) // 20) == 0 or done == len(calls):
                elapsed = time.perf_counter() - started
                print(f"  trials {done}/{len(calls)}  {elapsed:6.1f} s", file=sys.stderr)
    records.sort(key=lambda r: (r["family"], r["d"], r["trial"], METHODS.index(r["method"])))
    rows = summarise(records)
    words = ", people who only speak" if args.words else ""
    header = (
        f"scaling: {args.trials} trials per task, seed {args.seed}, noise {args.noise:g}, "
        f"belief {args.belief}{words}, pairs {args.pairs or '15 d'}"
    )
    print(format_tables(rows, header))
    args.out.mkdir(parents=True, exist_ok=True)
    settings = {k: (str(v) if isinstance(v, Path) else v) for k, v in vars(args).items()}
    payload = {"settings": settings, "summary": rows, "runs": records}
    write_text(args.out / "scaling.json", json.dumps(payload, indent=1) + "\n")
    write_text(args.out / "scaling.csv", write_csv(rows))
    figure = draw_figure(rows, header.split(": ", 1)[1])
    for path in [args.out / "scaling.png"] + ([args.figure] if args.figure else []):
        save_png(figure, path, 90)
    wall = time.perf_counter() - started
    print(f"wrote {args.out}/scaling.json, .csv, .png; wall time {wall:.0f} s", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
