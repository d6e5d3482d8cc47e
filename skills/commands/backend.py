"""The options that choose where a command's jobs run: ``--jobs``, ``--backend`` and
``--scheduler`` (see :mod:`adverbs.skills.runtime.parallel`)."""

from __future__ import annotations

import argparse

from adverbs.cli.options import positive_int
from adverbs.skills.runtime.parallel import BACKENDS, DASK_INSTALL, Backend, available_cores

__all__ = ["add_backend_options", "backend_from"]


def add_backend_options(
    parser: argparse.ArgumentParser, what: str, all_cores: bool = False
) -> None:
    """``--jobs``, ``--backend`` and ``--scheduler`` for a command whose jobs are ``what``;
    ``--jobs`` defaults to 1, or with ``all_cores`` to the cores this process may use."""
    default = "the cores this process may use" if all_cores else "1"
    parser.add_argument(
        "--jobs",
        type=positive_int,
        # None stands for the cores, counted when the command runs (backend_from)
        default=None if all_cores else 1,
        help=f"{what} run in parallel: joblib processes, or the workers of the "
        f"local Dask cluster with --backend dask (default: {default})",
    )
    parser.add_argument(
        "--backend",
        choices=BACKENDS,
        default="local",
        help=f"where {what} run: 'local' (joblib, default) or 'dask' (needs {DASK_INSTALL})",
    )
    parser.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        default=None,
        help="a Dask scheduler's address, e.g. tcp://10.0.0.5:8786 (with "
        "--backend dask; default: start a local cluster of --jobs workers)",
    )


def backend_from(args: argparse.Namespace) -> Backend:
    """The :class:`Backend` the options of :func:`add_backend_options` name, checked."""
    jobs = available_cores() if args.jobs is None else args.jobs
    backend = Backend(args.backend, jobs, args.scheduler)
    backend.check()
    return backend
