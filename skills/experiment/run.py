"""Running an experiment: its trials in parallel, kept as they finish, gathered into results.

Each trial draws a start ``τ₀`` and a hidden target ``τ*`` uniformly from the task space and
runs every method from the same start towards the same target (:mod:`adverbs.skills.experiment`
lists the methods), the task's ``converged`` test ending every search. Label noise changes the
simulated person who labels the training pairs and answers the adverb searches; the
reward-based searchers hear no phrase, so they run once per trial.

A trial (:mod:`adverbs.skills.experiment.trial`) draws everything from its own seeds, so the
numbers are the same for any ``jobs`` and any backend.
"""

from __future__ import annotations

import json
import math
import os
import sys
import time
from collections.abc import Sequence

from adverbs.skills.experiment.config import (
    ADVERB_METHODS,
    METHODS,
    QUANTITY_METHODS,
    ExperimentConfig,
    ExperimentConfigError,
)
from adverbs.skills.experiment.folder import ExperimentFolder, fingerprint
from adverbs.skills.experiment.methods import reward_searcher
from adverbs.skills.experiment.report import summarise
from adverbs.skills.experiment.trial import fixed_grounding, fixed_level_model, run_trial
from adverbs.skills.runtime.parallel import Backend, WorkerLostError, unordered
from adverbs.skills.tasks.registry import TaskSource, adopt, task_source

__all__ = ["run_experiment", "run_trial", "reward_searcher"]


def _progress(done: int, total: int, started: float, stream) -> None:
    if stream is None:
        return
    step = max(1, total // 20)
    if done % step and done != total:
        return
    elapsed = time.perf_counter() - started
    end = "\n" if done == total or not stream.isatty() else "\r"
    stream.write(f"  trials {done}/{total}  {elapsed:5.1f} s{end}")
    stream.flush()


def _settings(
    config: ExperimentConfig,
    source: TaskSource,
    trials: int,
    regressor: str,
    methods: Sequence[str],
    noise: Sequence[float],
    pairs: Sequence[int],
) -> dict:
    """What makes a run's numbers: a folder's journal holds these, and a rerun must agree."""
    from adverbs import __version__

    # Only adverb searches read a label or model file (see trial.fixed_grounding).
    reads = any(m in ADVERB_METHODS for m in methods)
    return {
        "task": source.name,
        "seed": config.seed,
        "trials": trials,
        "methods": list(methods),
        "regressor": regressor,
        "noise": list(noise),
        "labels": fingerprint(config.labels) if reads else None,
        "model": fingerprint(config.model) if reads else None,
        "keep_traces": bool(config.keep_traces),
        "pairs": list(pairs),
        "versions": {"adverbs": __version__, "task": source.origin},
    }


def run_experiment(
    config: ExperimentConfig, progress="stderr", out=None, force: bool = False
) -> dict:
    """Run every trial (through :mod:`adverbs.skills.runtime.parallel`) and gather the results.

    Progress goes to ``progress`` (a text stream; the default is the current ``sys.stderr``;
    None is silent). With ``out``, each finished trial is kept in ``out/trials.jsonl`` as it
    arrives and a rerun into ``out`` runs only the missing trials
    (:mod:`adverbs.skills.experiment.folder`; ``force`` starts afresh when ``out`` holds
    another run).
    """
    if progress == "stderr":
        progress = sys.stderr
    source = task_source(config.task)
    task = adopt(source)
    trials = task.trials if config.trials is None else int(config.trials)
    if trials < 1:
        raise ValueError(f"--trials must be positive, got {trials}")
    regressor = config.regressor or task.default_regressor
    unknown = [m for m in config.methods if m not in METHODS]
    if unknown:
        raise ValueError(f"unknown method(s) {unknown}; known: {', '.join(METHODS)}")
    methods = tuple(m for m in METHODS if m in config.methods)
    measuring = [m for m in methods if m in QUANTITY_METHODS]
    if measuring and task.make_measuring_labeller is None:
        raise ExperimentConfigError(
            f"{', '.join(measuring)}: task {task.name!r} has no simulated person who says "
            "quantities (its Task has no make_measuring_labeller)"
        )
    noise = tuple(dict.fromkeys(float(n) + 0.0 for n in config.noise)) or (0.0,)
    if any(not math.isfinite(n) or n < 0 for n in noise):
        raise ValueError(f"noise levels must be non-negative numbers, got {list(noise)}")
    if (
        any(m in ADVERB_METHODS for m in methods)
        and config.regressor is not None
        and not config.model
    ):
        from adverbs.grounding.estimator import make_regressor

        make_regressor(regressor)
    pairs = tuple(dict.fromkeys(int(n) for n in config.pairs))
    if any(n < 2 for n in pairs):
        raise ExperimentConfigError(
            f"--pairs: a grounding needs at least 2 labelled pairs, got {list(pairs)}"
        )
    if pairs and (config.labels or config.model):
        raise ExperimentConfigError(
            "--pairs sets how many pairs each trial draws; --labels and "
            "--model give every trial the same ones"
        )
    backend = Backend(config.backend, config.jobs, config.scheduler)
    backend.check()
    folder = None
    if out is not None:
        say = (lambda message: print(message, file=progress)) if progress else None
        folder = ExperimentFolder(
            out,
            _settings(config, source, trials, regressor, methods, noise, pairs),
            trials,
            force=force,
            say=say,
        )
        folder.check()
    grounding = fixed_grounding(config, source, task, regressor, methods)
    level_model = fixed_level_model(grounding, task, methods)
    done = folder.open() if folder is not None else {}
    backend = backend.at_most(trials - len(done))
    try:
        per_trial, cpus, wall = _run_trials(
            config,
            source,
            task,
            trials,
            regressor,
            methods,
            noise,
            (grounding, level_model),
            backend,
            folder,
            done,
            progress,
            pairs,
        )
    finally:
        if folder is not None:
            folder.release()
    results = summarise(
        task, config, trials, regressor, methods, noise, per_trial, pairs or (task.training_pairs,)
    )
    # Timings differ from run to run; everything else is the same for the same seed.
    results["run"] = {
        "wall_time_s": wall,
        "trial_cpu_time_s": sum(cpu.get("trial", 0.0) for cpu in cpus),
        "cpu_time_s_by_part": cpu_by_part(cpus),
        "jobs": backend.jobs,
        "backend": backend.describe(),
        "resumed_trials": len(done),
        "load_average": list(os.getloadavg()) if hasattr(os, "getloadavg") else None,
    }
    return results


def _settled(trial: dict) -> dict:
    """A trial as its journal line reads back, so a resumed run and an uninterrupted one
    summarise the very same values."""
    return json.loads(json.dumps(trial))


def _run_trials(
    config,
    source,
    task,
    trials,
    regressor,
    methods,
    noise,
    shared,
    backend,
    folder,
    done,
    progress,
    pairs,
):
    started = time.perf_counter()
    finished = {index: _settled(trial) for index, trial in done.items()}
    if progress is not None:
        resumed = f"; {len(done)} done before, kept in {folder.journal_path}" if done else ""
        progress.write(
            f"{task.name}: {trials} trials x {len(methods)} methods, "
            f"noise {list(noise)}, with {backend.describe()}{resumed}\n"
        )
    grounding, level_model = shared
    calls = [
        (
            source,
            i,
            config.seed,
            noise,
            regressor,
            methods,
            grounding,
            config.keep_traces,
            pairs,
            level_model,
        )
        for i in range(trials)
        if i not in finished
    ]
    try:
        with unordered(run_trial, calls, backend) as results:
            for trial in results:
                trial = _settled(trial)
                if folder is not None:
                    folder.keep(trial)
                finished[trial["index"]] = trial
                _progress(len(finished), trials, started, progress)
    except WorkerLostError as error:
        raise WorkerLostError(f"{error}; {_kept(folder, finished, trials)}") from None
    except KeyboardInterrupt:
        if folder is not None:
            print(f"interrupted: {_kept(folder, finished, trials)}", file=sys.stderr)
        raise
    per_trial = [finished[i] for i in range(trials)]
    cpus = [_cpu_parts(trial.pop("cpu_s", None)) for trial in per_trial]
    return per_trial, cpus, time.perf_counter() - started


def _cpu_parts(cpu) -> dict[str, float]:
    """A trial's CPU seconds by part; a journal line of an older run holds only the total."""
    if isinstance(cpu, dict):
        return {str(part): float(seconds) for part, seconds in cpu.items()}
    return {"trial": float(cpu)} if isinstance(cpu, (int, float)) else {}


def cpu_by_part(cpus: Sequence[dict[str, float]]) -> dict[str, float]:
    """The trials' CPU seconds summed by part (a method's searches, ``grounding``,
    ``level model``, ``set-up``, ``trial`` the whole), largest first."""
    total: dict[str, float] = {}
    for cpu in cpus:
        for part, seconds in cpu.items():
            total[part] = total.get(part, 0.0) + seconds
    return dict(sorted(total.items(), key=lambda item: -item[1]))


def _kept(folder, finished: dict, trials: int) -> str:
    if folder is None:
        return "no trial is kept without an output folder"
    # Read back rather than counted: an interrupt held back while a trial was written lands
    # just after the write, before the trial is counted here.
    return (
        f"{len(folder.kept())} of {trials} trials are kept in {folder.journal_path}; the "
        "same command again runs only the missing ones"
    )
