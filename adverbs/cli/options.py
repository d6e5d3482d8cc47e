"""What every command of ``adverbs`` shares: exit statuses, argument types, output checks.

This module is a leaf: it imports nothing of the package, so every command (the language's own
in :mod:`adverbs.cli.commands`, those of :mod:`adverbs.skills.commands` and any other package's
plug-in) imports it without importing the command line itself.

Exit statuses: 0 on success, 1 when a phrase or a run was rejected, 2 on a usage or input error,
130 on Ctrl-C. Every command takes its numeric options through the argument types below, so
``--seed -1`` or ``--jobs 0`` is refused by argparse, naming the option, before any work
starts. Output paths are checked before the work whose results they will hold, with
:mod:`adverbs.io.paths`.
"""

from __future__ import annotations

import argparse
import math

EXIT_OK, EXIT_REJECTED, EXIT_USAGE, EXIT_INTERRUPTED = 0, 1, 2, 130
MAX_SEED = 2**32 - 1  # the largest seed scikit-learn's random_state takes


def _whole_number(text: str) -> int:
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None


def positive_int(text: str) -> int:
    """An argparse type: a whole number of at least 1 (counts, budgets, parallel jobs)."""
    value = _whole_number(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, got {value}")
    return value


def non_negative_int(text: str) -> int:
    """An argparse type: a whole number of at least 0."""
    value = _whole_number(text)
    if value < 0:
        raise argparse.ArgumentTypeError(f"must not be negative, got {value}")
    return value


def port_number(text: str) -> int:
    """An argparse type: a TCP port, 0 (any free one) to 65535."""
    value = _whole_number(text)
    if not 0 <= value <= 65535:
        raise argparse.ArgumentTypeError(f"a port is a whole number from 0 to 65535, got {value}")
    return value


def seed(text: str) -> int:
    """An argparse type: a random seed, a whole number from 0 to ``MAX_SEED``."""
    value = _whole_number(text)
    if not 0 <= value <= MAX_SEED:
        raise argparse.ArgumentTypeError(
            f"a seed is a whole number from 0 to {MAX_SEED}, got {value}"
        )
    return value


def non_negative_float(text: str) -> float:
    """An argparse type: a finite number of at least 0 (noise levels)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not math.isfinite(value) or value < 0:
        raise argparse.ArgumentTypeError(f"must be a finite number of at least 0, got {text}")
    return value
