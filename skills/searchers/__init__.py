"""Searchers over task space, all behind pycma's ask/tell interface.

``PI2CMA``, ``CMAES``, ``CEM`` and ``BayesOpt`` are told costs; ``AdverbSearch`` (the paper's
update and its variants), ``PosteriorSearch`` (a belief over the target) and ``OracleSearch``
(the floor, which knows the simulated person) are told phrases.
"""

from __future__ import annotations

from adverbs.skills.searchers.pi2cma import PI2CMA

__all__ = ["PI2CMA", "CMAES", "CEM", "BayesOpt", "AdverbSearch", "PosteriorSearch", "OracleSearch"]


def __getattr__(name):
    # Each searcher's module (and the library it wraps) is imported only when it is asked for.
    if name in ("CMAES", "CEM"):
        from adverbs.skills.searchers import cmaes

        return getattr(cmaes, name)
    if name == "BayesOpt":
        from adverbs.skills.searchers import bayesopt

        return bayesopt.BayesOpt
    if name == "AdverbSearch":
        from adverbs.skills.searchers import adverb

        return adverb.AdverbSearch
    if name == "PosteriorSearch":
        from adverbs.skills.searchers import posterior

        return posterior.PosteriorSearch
    if name == "OracleSearch":
        from adverbs.skills.searchers import oracle

        return oracle.OracleSearch
    raise AttributeError(f"module 'adverbs.skills.searchers' has no attribute {name!r}")
