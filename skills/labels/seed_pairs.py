"""The pairs of a seed: which two task parameters pair ``i`` of a labelling seed is.

Every person labelling with the same seed sees the same pairs (``adverbs label``), and every
reader of a label file checks a numbered pair against them
(:mod:`adverbs.skills.labels.label_file`).
"""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np

from adverbs.skills.core.protocols import TaskSpace

__all__ = ["pair_sequence", "pair_at"]


def pair_sequence(space: TaskSpace, seed: int) -> Iterator[tuple[int, np.ndarray, np.ndarray]]:
    """``(i, τ, τ')`` for i = 0, 1, ...: the pairs of ``seed``, the same on every call.

    Pair ``i`` is the ``i``-th draw of two task parameters uniformly from the task space with
    ``numpy.random.default_rng(seed)``.
    """
    rng = np.random.default_rng(seed)
    index = 0
    while True:
        tau = space.sample(rng)
        tau_prime = space.sample(rng)
        yield index, tau, tau_prime
        index += 1


def pair_at(space: TaskSpace, seed: int, index: int) -> tuple[np.ndarray, np.ndarray]:
    """Pair ``index`` of :func:`pair_sequence`, found without drawing the pairs before it.

    Each coordinate of a uniform draw takes one 64-bit output of the generator (PCG64, numpy's
    default), so pair ``index`` starts ``2 · dim · index`` outputs in, and the generator jumps
    there (``advance``, logarithmic in the distance).
    """
    bits = np.random.PCG64(seed)  # what default_rng(seed) builds
    bits.advance(2 * space.dim * index)
    rng = np.random.Generator(bits)
    return space.sample(rng), space.sample(rng)
