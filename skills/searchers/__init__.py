"""Searchers over task space, all behind pycma's ask/tell interface.

``PI2CMA`` and ``CMAES`` are told costs; ``AdverbSearch`` is told phrases.
"""

from __future__ import annotations

from skills.searchers.pi2cma import PI2CMA

__all__ = ["PI2CMA", "CMAES", "CEM", "AdverbSearch"]


def __getattr__(name):
    if name in ("CMAES", "CEM"):
        from skills.searchers import cmaes

        return getattr(cmaes, name)
    if name == "AdverbSearch":
        from skills.searchers.adverb import AdverbSearch

        return AdverbSearch
    raise AttributeError(f"module 'skills.searchers' has no attribute {name!r}")
