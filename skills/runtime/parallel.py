"""Where independent jobs run (experiment trials, the goals of a skill build).

``local``
    joblib's worker processes on this machine (``--jobs N``; 1 runs in this process).
``dask``
    tasks on a Dask cluster through :mod:`dask.distributed`: the scheduler at ``--scheduler
    ADDRESS``, or a local cluster of ``--jobs`` single-threaded worker processes started for
    the run and closed after it. Dask is the optional extra ``adverbs[dask]``.

:func:`unordered` yields each job's result as it finishes, so the caller keeps every finished
result (in a journal) whatever happens to the rest. Jobs carry everything they need as
arguments (pickled with cloudpickle by both backends), and every job draws its randomness from
its own arguments, so the results are the same on any backend and any number of workers.
"""

from __future__ import annotations

import logging
import os
import warnings
from collections.abc import Callable, Generator, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, replace
from typing import Any

from adverbs.skills.core.errors import SkillError

__all__ = [
    "Backend",
    "BackendError",
    "WorkerLostError",
    "BACKENDS",
    "DASK_INSTALL",
    "available_cores",
    "unordered",
]

BACKENDS = ("local", "dask")
DASK_INSTALL = 'pip install "adverbs[dask]"'


class BackendError(SkillError, RuntimeError):
    """A backend cannot be used: Dask missing, a scheduler out of reach."""


class WorkerLostError(BackendError):
    """A worker died (killed, out of memory, its machine gone) before its jobs were done."""


def available_cores() -> int:
    """The cores this process may run on: its CPU affinity where the system has one (a
    container's or a ``taskset``'s limit), else the machine's count; at least 1."""
    if hasattr(os, "sched_getaffinity"):
        return max(1, len(os.sched_getaffinity(0)))
    return max(1, os.cpu_count() or 1)


@dataclass(frozen=True)
class Backend:
    """Where jobs run: ``kind`` ``"local"`` or ``"dask"``, ``jobs`` workers (of the local
    cluster, for Dask without a scheduler), and a Dask ``scheduler`` address."""

    kind: str = "local"
    jobs: int = 1
    scheduler: str | None = None

    def __post_init__(self) -> None:
        if self.kind not in BACKENDS:
            raise BackendError(f"unknown backend {self.kind!r}; known: {', '.join(BACKENDS)}")
        if self.scheduler is not None and self.kind != "dask":
            raise BackendError("--scheduler needs --backend dask")

    def at_most(self, jobs: int) -> Backend:
        """This backend with no more workers than ``jobs`` (and at least one): a worker
        beyond the number of jobs would only start, import and wait."""
        return replace(self, jobs=max(1, min(self.jobs, int(jobs))))

    def describe(self) -> str:
        if self.kind == "local":
            return f"{self.jobs} job(s)"
        if self.scheduler:
            return f"the Dask scheduler at {self.scheduler}"
        return f"a local Dask cluster of {self.jobs} worker(s)"

    def check(self) -> None:
        """Raise :class:`BackendError` now if this backend cannot run (Dask not installed)."""
        if self.kind == "dask":
            _distributed()


def _distributed():
    try:
        import distributed
    except ImportError:
        raise BackendError(
            f"--backend dask needs Dask, which is not installed: {DASK_INSTALL}"
        ) from None
    return distributed


@contextmanager
def unordered(
    function: Callable[..., Any], calls: Sequence[tuple], backend: Backend
) -> Iterator[Iterator[Any]]:
    """``function(*call)`` for every call, yielded as each finishes (in any order).

    A context manager, so that the workers (and a local Dask cluster) are stopped when the
    caller stops, Ctrl-C included. A worker that dies raises :class:`WorkerLostError`
    (under Dask only once the scheduler gives up on a job, after retrying it elsewhere).
    """
    if not calls:
        yield iter(())
    elif backend.kind == "local":
        results = _joblib(function, calls, backend.jobs)
        try:
            yield results
        finally:
            with warnings.catch_warnings():
                # joblib says which jobs it dropped; the caller says what was kept.
                warnings.filterwarnings("ignore", category=UserWarning, module=r"joblib\.parallel")
                results.close()  # stops the workers' remaining jobs now, not when collected
    else:
        with _dask_client(backend) as client:
            results = _dask(function, calls, client)
            try:
                yield results
            finally:
                results.close()  # cancels the jobs left while the client is still open


def _joblib(function, calls, jobs) -> Generator[Any, None, None]:
    from joblib import Parallel, delayed
    from joblib.externals.loky.process_executor import TerminatedWorkerError

    try:
        yield from Parallel(n_jobs=jobs, return_as="generator_unordered")(
            delayed(function)(*call) for call in calls
        )
    except TerminatedWorkerError as error:
        raise WorkerLostError(f"a worker process was lost ({_first_line(error)})") from None


@contextmanager
def _dask_client(backend: Backend):
    distributed = _distributed()
    cluster = None
    try:
        if backend.scheduler:
            client = distributed.Client(backend.scheduler, timeout="20s")
        else:
            # On this machine only; its dashboard on a free port (it shows the trials'
            # progress to whoever opens client.dashboard_link). The workers' own logs are
            # silenced up to their errors: a trial's exception reaches us through its future,
            # and on Ctrl-C a worker that outlives the scheduler by a heartbeat would print a
            # traceback of the lost connection.
            cluster = distributed.LocalCluster(
                n_workers=backend.jobs,
                threads_per_worker=1,
                processes=True,
                host="127.0.0.1",
                dashboard_address="127.0.0.1:0",
                silence_logs=logging.CRITICAL,
            )
            client = distributed.Client(cluster)
    except (OSError, TimeoutError) as error:
        if cluster is not None:
            cluster.close()
        where = backend.scheduler or "a local cluster"
        raise BackendError(
            f"cannot reach the Dask scheduler at {where}: {_first_line(error)}"
        ) from None
    try:
        yield client
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def _dask(function, calls, client) -> Generator[Any, None, None]:
    distributed = _distributed()
    futures = [client.submit(function, *call, pure=False) for call in calls]
    try:
        for future in distributed.as_completed(futures):
            try:
                yield future.result()
            except distributed.KilledWorker as error:
                raise WorkerLostError(
                    f"Dask workers died running a job ({_first_line(error)})"
                ) from None
    finally:
        client.cancel([f for f in futures if not f.done()])


def _first_line(error: BaseException) -> str:
    text = str(error).strip().splitlines()
    return text[0] if text else type(error).__name__
