"""Running an experiment's trials, and the seeds every draw of a trial comes from.

Each trial draws a start ``τ₀`` and a hidden target ``τ*`` uniformly from the task space and
runs every method from the same start towards the same target (:mod:`adverbs.skills.experiment`
lists the methods), the task's ``converged`` test ending every search. Label noise changes the
simulated person who labels the training pairs and answers the adverb searches; the
reward-based searchers hear no phrase, so they run once per trial.

Every trial's randomness comes from ``SeedSequence(seed)`` through fixed spawn keys, so the
numbers are the same for any ``jobs``. The keys of a noise level's streams hold the level's
value (its float64 bit pattern), not its place in the list, so a level's numbers are the same
whatever other levels are asked for.
"""

from __future__ import annotations

import json
import math
import os
import sys
import threading
import time
from collections.abc import Sequence
from functools import cache

import numpy as np

from adverbs.skills.core.protocols import Task
from adverbs.skills.core.search import run_search
from adverbs.skills.experiment.config import (
    ADVERB_METHODS,
    FLOOR,
    METHODS,
    REWARD_METHODS,
    STREAMS,
    ExperimentConfig,
    ExperimentConfigError,
)
from adverbs.skills.experiment.folder import ExperimentFolder, fingerprint
from adverbs.skills.experiment.methods import adverb_searcher, reward_searcher
from adverbs.skills.experiment.report import summarise
from adverbs.skills.runtime.parallel import Backend, WorkerLostError, unordered
from adverbs.skills.tasks.registry import TaskSource, adopt, task_source

__all__ = ["run_experiment", "run_trial", "reward_searcher"]


def _child(seq: np.random.SeedSequence, *keys: int) -> np.random.SeedSequence:
    """The SeedSequence at ``seq``'s spawn key extended by ``keys`` (no state is consumed)."""
    return np.random.SeedSequence(seq.entropy, spawn_key=tuple(seq.spawn_key) + tuple(keys))


def _noise_key(level: float) -> int:
    """The spawn key of a noise level's streams: its float64 bit pattern (0.0 and -0.0 give 0)."""
    return int(np.float64(level + 0.0).view(np.uint64))


def _skill(source: TaskSource):
    """The task's skill of this thread (a Dask worker may run trials in threads, and a skill
    may hold a simulator that two threads must not share), built once."""
    return _thread_skill(source, threading.get_ident())


@cache
def _thread_skill(source: TaskSource, thread: int):
    return adopt(source).make_skill()


@cache
def _grammar(source: TaskSource):
    from adverbs import load_grammar

    return load_grammar(adopt(source).grammar)


def _summary(result, keep_trace: bool, keep_path: bool, phrases: bool = False) -> dict:
    out = {
        "episodes": result.episodes,
        "paper_episodes": result.paper_episodes,
        "converged": result.converged,
        "paper_converged": result.paper_converged,
        "final_error": result.trace[-1][1],
    }
    if keep_trace:
        out["trace"] = [list(p) for p in result.trace]
    if keep_path:
        out["taus"] = result.taus
        out["means"] = result.means
        if phrases:
            # what each execution of an adverb search did, and what was said about it
            out["results"] = result.results
            out["phrases"] = result.phrases
    return out


def run_trial(
    task: str | TaskSource,
    index: int,
    seed: int,
    noise: Sequence[float],
    regressor: str,
    methods: Sequence[str],
    grounding=None,
    keep_trace: bool = True,
    pairs: Sequence[int] = (),
) -> dict:
    """One trial: the same start and target for every method, every noise level.

    ``task`` is a task's name or, in a worker, the
    :class:`~adverbs.skills.tasks.registry.TaskSource` the job brought (so a task registered in the
    parent process is known here too).

    ``pairs`` are the numbers of labelled pairs the adverb methods are trained on: the first
    at every noise level (``out["adverb"]``), the others at the first noise level only
    (``out["by_pairs"]``). Empty means the task's own number. A level's pairs come from one
    stream, so fewer pairs are the first ones of more.
    """
    cpu_started = time.process_time()
    source = task if isinstance(task, TaskSource) else task_source(task)
    task = adopt(source)
    skill = _skill(source)
    trial_seq = _child(np.random.SeedSequence(seed), index)
    draw = np.random.default_rng(_child(trial_seq, 0))
    start = task.task_space.sample(draw)
    target = task.task_space.sample(draw)
    # Every trial keeps the paths the search figure draws (the adverb searches', PI²-CMA's),
    # so that it can show any trial; trial 0 keeps every method's.
    kept_paths = set(METHODS) if index == 0 else set(ADVERB_METHODS) | {"pi2cma"}
    out = {
        "index": index,
        "start": start.tolist(),
        "target": target.tolist(),
        "reward": {},
        "adverb": [],
    }
    for name in methods:
        if name in REWARD_METHODS:
            rng = np.random.default_rng(_child(trial_seq, 1, STREAMS[name]))
            searcher = reward_searcher(name, task, start, rng)
            result = run_search(
                searcher, skill, target, task.error, task.converged, max_episodes=task.max_episodes
            )
            out["reward"][name] = _summary(result, keep_trace, name in kept_paths)
    adverb = [m for m in methods if m in ADVERB_METHODS]
    counts = tuple(pairs) or (task.training_pairs,)
    for level_index, level in enumerate(noise):
        first = level_index == 0
        out["adverb"].append(
            _adverb_runs(
                source,
                task,
                skill,
                trial_seq,
                level,
                start,
                target,
                adverb,
                regressor,
                grounding,
                counts[0],
                keep_trace and first,
                kept_paths if first else set(),
            )
        )
        if first and len(counts) > 1:
            learners = [m for m in adverb if m != FLOOR]
            out["by_pairs"] = {
                str(n): _adverb_runs(
                    source,
                    task,
                    skill,
                    trial_seq,
                    level,
                    start,
                    target,
                    learners,
                    regressor,
                    grounding,
                    n,
                    False,
                    set(),
                )
                for n in counts[1:]
            }
    out["cpu_s"] = time.process_time() - cpu_started
    return out


def _adverb_runs(
    source,
    task,
    skill,
    trial_seq,
    level,
    start,
    target,
    names,
    regressor,
    grounding,
    n_pairs,
    keep_trace,
    kept_paths,
) -> dict:
    """Every adverb method of ``names`` at one noise level, trained on ``n_pairs`` pairs;
    those in ``kept_paths`` keep their executions and phrases."""
    from adverbs.skills.labels.labelled import fit_grounding, generate_pairs
    from adverbs.skills.searchers.levels import fit_level_model

    runs = {}
    if not names:
        return runs
    grammar = _grammar(source)
    level_key = _noise_key(level)
    label_rng = np.random.default_rng(_child(trial_seq, 2, level_key, 0))
    if grounding is None and any(m != FLOOR for m in names):
        labelled = generate_pairs(task, n=n_pairs, noise=level, rng=label_rng, skill=skill)
        grounding = fit_grounding(
            labelled,
            grammar,
            task.task_space,
            regressor,
            random_state=int(label_rng.integers(2**31 - 1)),
        )
    level_model = None
    if "asg-posterior" in names:
        level_model = fit_level_model(grounding, task.task_space)
    for name in names:
        stream = STREAMS[name]
        labeller = task.make_labeller(
            level, np.random.default_rng(_child(trial_seq, 2, level_key, 1 + stream))
        )
        own = np.random.default_rng(_child(trial_seq, 3, level_key, stream))
        searcher = adverb_searcher(
            name, task, grammar, start, grounding, skill, level, own, level_model=level_model
        )
        result = run_search(
            searcher,
            skill,
            target,
            task.error,
            task.converged,
            labeller=labeller,
            max_corrections=task.max_corrections,
        )
        runs[name] = _summary(result, keep_trace, name in kept_paths, phrases=True)
    return runs


def _fixed_grounding(
    config: ExperimentConfig, source: TaskSource, task: Task, regressor: str, methods: Sequence[str]
):
    """The one grounding every trial uses when the user gives labels or a model.

    None when no adverb method runs: only adverb searches use a grounding, so the label or
    model file is then neither read nor fitted.
    """
    if not any(m in ADVERB_METHODS and m != FLOOR for m in methods):
        return None
    if config.model:
        from adverbs.grounding.estimator import load_grounding

        return load_grounding(config.model, grammar=_grammar(source))
    if config.labels:
        from adverbs.skills.labels.labelled import fit_grounding, load_labels

        grammar = _grammar(source)
        pairs = load_labels(config.labels, grammar, task.task_space)
        rng = np.random.default_rng(_child(np.random.SeedSequence(config.seed), 2**31))
        return fit_grounding(
            pairs, grammar, task.task_space, regressor, random_state=int(rng.integers(2**31 - 1))
        )
    return None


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

    # Only adverb searches read a label or model file (see _fixed_grounding).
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
    grounding = _fixed_grounding(config, source, task, regressor, methods)
    done = folder.open() if folder is not None else {}
    try:
        per_trial, cpu, wall = _run_trials(
            config,
            source,
            task,
            trials,
            regressor,
            methods,
            noise,
            grounding,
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
        "trial_cpu_time_s": cpu,
        "jobs": config.jobs,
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
    grounding,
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
    calls = [
        (source, i, config.seed, noise, regressor, methods, grounding, config.keep_traces, pairs)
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
    cpu = sum(trial.pop("cpu_s", 0.0) for trial in per_trial)
    return per_trial, cpu, time.perf_counter() - started


def _kept(folder, finished: dict, trials: int) -> str:
    if folder is None:
        return "no trial is kept without an output folder"
    # Read back rather than counted: an interrupt held back while a trial was written lands
    # just after the write, before the trial is counted here.
    return (
        f"{len(folder.kept())} of {trials} trials are kept in {folder.journal_path}; the "
        "same command again runs only the missing ones"
    )
