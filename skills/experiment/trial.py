"""One trial of an experiment: the same start and hidden target for every method and every noise
level, with every draw from the trial's own seeds.

Every trial's randomness comes from ``SeedSequence(seed)`` through fixed spawn keys, so the
numbers are the same for any ``jobs``. The keys of a noise level's streams hold the level's
value (its float64 bit pattern), not its place in the list, so a level's numbers are the same
whatever other levels are asked for.
"""

from __future__ import annotations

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
    QUANTITY_METHODS,
    REWARD_METHODS,
    STREAMS,
    ExperimentConfig,
)
from adverbs.skills.experiment.methods import adverb_searcher, reward_searcher
from adverbs.skills.tasks.registry import TaskSource, adopt, task_source

__all__ = ["run_trial", "fixed_grounding"]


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
        person = task.make_measuring_labeller if name in QUANTITY_METHODS else task.make_labeller
        labeller = person(level, np.random.default_rng(_child(trial_seq, 2, level_key, 1 + stream)))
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


def fixed_grounding(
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
