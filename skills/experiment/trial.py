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
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from functools import cache
from importlib import import_module

import numpy as np
from threadpoolctl import threadpool_limits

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

__all__ = ["run_trial", "fixed_grounding", "fixed_level_model", "CpuClock"]


class CpuClock:
    """CPU seconds spent on each part of a trial (a row's search, the shared fits), summed.

    Process time, so that what a library's helper threads spend counts too; the trial runs
    its numerical libraries on one thread (see :func:`run_trial`), so it is that thread's.
    """

    def __init__(self) -> None:
        self.parts: dict[str, float] = {}

    @contextmanager
    def part(self, name: str) -> Iterator[None]:
        started = time.process_time()
        try:
            yield
        finally:
            spent = time.process_time() - started
            self.parts[name] = self.parts.get(name, 0.0) + spent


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
def _numerical_libraries() -> None:
    """Load the BLAS and OpenMP runtimes the searches and fits use (scipy's, scikit-learn's),
    so that a trial's thread limit reaches them: threadpoolctl limits only the libraries loaded
    when it is called, and a worker's first trial would otherwise load them inside it."""
    import_module("scipy.linalg")
    import_module("sklearn.base")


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
    level_model=None,
) -> dict:
    """One trial: the same start and target for every method, every noise level.

    ``task`` is a task's name or, in a worker, the
    :class:`~adverbs.skills.tasks.registry.TaskSource` the job brought (so a task registered in the
    parent process is known here too).

    ``pairs`` are the numbers of labelled pairs the adverb methods are trained on: the first
    at every noise level (``out["adverb"]``), the others at the first noise level only
    (``out["by_pairs"]``). Empty means the task's own number. A level's pairs come from one
    stream, so fewer pairs are the first ones of more.

    ``grounding`` and ``level_model``, when given, serve every noise level (a grounding the
    user's labels or model file gave, and the level model fitted on its pairs); otherwise each
    level fits its own on the pairs it draws, once, for every adverb method of the level.

    ``out["cpu_s"]`` holds the CPU seconds of each part (:class:`CpuClock`): every method's
    searches, ``"grounding"`` (drawing and fitting the pairs), ``"level model"``, ``"set-up"``
    (the rest: the trial's draws, and in a worker's first trial the imports and the skill) and
    ``"trial"``, the whole. The numerical libraries run on one thread: the trials are what
    runs in parallel, and a BLAS pool of spinning threads per trial only costs CPU (an MLP
    grounding's fit takes several times as long with two) and can change a sum's last bits.
    """
    clock = CpuClock()
    with clock.part("trial"):
        _numerical_libraries()
    with clock.part("trial"), threadpool_limits(limits=1):
        out = _trial(
            task,
            index,
            seed,
            noise,
            regressor,
            methods,
            grounding,
            keep_trace,
            pairs,
            level_model,
            clock,
        )
    parts = clock.parts
    parts["set-up"] = max(0.0, parts["trial"] - sum(v for k, v in parts.items() if k != "trial"))
    out["cpu_s"] = parts
    return out


def _trial(
    task, index, seed, noise, regressor, methods, grounding, keep_trace, pairs, level_model, clock
) -> dict:
    source = task if isinstance(task, TaskSource) else task_source(task)
    adopted = adopt(source)
    skill = _skill(source)
    trial_seq = _child(np.random.SeedSequence(seed), index)
    draw = np.random.default_rng(_child(trial_seq, 0))
    start = adopted.task_space.sample(draw)
    target = adopted.task_space.sample(draw)
    # Every trial keeps the paths the search figure draws (the adverb searches', PI²-CMA's),
    # so that it can show any trial; trial 0 keeps every method's.
    kept_paths = set(METHODS) if index == 0 else set(ADVERB_METHODS) | {"pi2cma"}
    out: dict = {
        "index": index,
        "start": start.tolist(),
        "target": target.tolist(),
        "reward": {},
        "adverb": [],
    }
    for name in methods:
        if name in REWARD_METHODS:
            with clock.part(name):
                rng = np.random.default_rng(_child(trial_seq, 1, STREAMS[name]))
                searcher = reward_searcher(name, adopted, start, rng)
                result = run_search(
                    searcher,
                    skill,
                    target,
                    adopted.error,
                    adopted.converged,
                    max_episodes=adopted.max_episodes,
                )
                out["reward"][name] = _summary(result, keep_trace, name in kept_paths)
    adverb = [m for m in methods if m in ADVERB_METHODS]
    counts = tuple(pairs) or (adopted.training_pairs,)
    shared = _Shared(source, adopted, skill, trial_seq, start, target, regressor, clock)
    for level_index, level in enumerate(noise):
        first = level_index == 0
        out["adverb"].append(
            shared.runs(
                level,
                adverb,
                grounding,
                level_model,
                counts[0],
                keep_trace and first,
                kept_paths if first else set(),
            )
        )
        if first and len(counts) > 1:
            learners = [m for m in adverb if m != FLOOR]
            out["by_pairs"] = {
                str(n): shared.runs(level, learners, grounding, level_model, n, False, set())
                for n in counts[1:]
            }
    return out


class _Shared:
    """What every adverb method of a trial shares: its start and target, the task's skill and
    grammar, and, per noise level and number of pairs, one grounding and one level model."""

    def __init__(self, source, task, skill, trial_seq, start, target, regressor, clock) -> None:
        self.source, self.task, self.skill = source, task, skill
        self.trial_seq, self.start, self.target = trial_seq, start, target
        self.regressor, self.clock = regressor, clock

    def grounding(self, level: float, n_pairs: int):
        """The grounding fitted on ``n_pairs`` pairs a person at ``level`` labelled."""
        from adverbs.skills.labels.labelled import fit_grounding, generate_pairs

        task = self.task
        label_rng = np.random.default_rng(_child(self.trial_seq, 2, _noise_key(level), 0))
        with self.clock.part("grounding"):
            labelled = generate_pairs(task, n=n_pairs, noise=level, rng=label_rng, skill=self.skill)
            return fit_grounding(
                labelled,
                _grammar(self.source),
                task.task_space,
                self.regressor,
                random_state=int(label_rng.integers(2**31 - 1)),
            )

    def runs(self, level, names, grounding, level_model, n_pairs, keep_trace, kept_paths) -> dict:
        """Every adverb method of ``names`` at one noise level, trained on ``n_pairs`` pairs
        (or on ``grounding`` when given); those in ``kept_paths`` keep their executions and
        phrases."""
        from adverbs.skills.searchers.levels import fit_level_model

        runs: dict = {}
        if not names:
            return runs
        task, trial_seq = self.task, self.trial_seq
        grammar = _grammar(self.source)
        level_key = _noise_key(level)
        if grounding is None and any(m != FLOOR for m in names):
            grounding = self.grounding(level, n_pairs)
            level_model = None
        if "asg-posterior" in names and level_model is None:
            with self.clock.part("level model"):
                level_model = fit_level_model(grounding, task.task_space)
        for name in names:
            with self.clock.part(name):
                stream = STREAMS[name]
                person = (
                    task.make_measuring_labeller if name in QUANTITY_METHODS else task.make_labeller
                )
                labeller = person(
                    level, np.random.default_rng(_child(trial_seq, 2, level_key, 1 + stream))
                )
                own = np.random.default_rng(_child(trial_seq, 3, level_key, stream))
                searcher = adverb_searcher(
                    name,
                    task,
                    grammar,
                    self.start,
                    grounding,
                    self.skill,
                    level,
                    own,
                    level_model=level_model,
                )
                result = run_search(
                    searcher,
                    self.skill,
                    self.target,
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


def fixed_level_model(grounding, task: Task, methods: Sequence[str]):
    """The level model of the posterior search fitted once on the pairs of the one grounding
    every trial uses (None without such a grounding or without the posterior row): it is
    the same model at every trial and noise level, so it is fitted once for the run."""
    if grounding is None or "asg-posterior" not in methods:
        return None
    from adverbs.skills.searchers.levels import fit_level_model

    with threadpool_limits(limits=1):
        return fit_level_model(grounding, task.task_space)
