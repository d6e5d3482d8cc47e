"""Searchers over task space, all behind pycma's ask/tell interface.

``PI2CMA`` and ``CMAES`` are told costs; ``AdverbSearch`` is told phrases.
"""

from __future__ import annotations

from adverbs.skills.searchers.pi2cma import PI2CMA

__all__ = ["PI2CMA", "CMAES", "CEM", "AdverbSearch"]


def __getattr__(name):
    if name in ("CMAES", "CEM"):
        from adverbs.skills.searchers import cmaes

        return getattr(cmaes, name)
    if name == "AdverbSearch":
        from adverbs.skills.searchers.adverb import AdverbSearch

        return AdverbSearch
    raise AttributeError(f"module 'adverbs.skills.searchers' has no attribute {name!r}")
