"""Each method's searcher for one trial, set up from the task alone.

Reward-based searchers get the same start, initial exploration (a fraction
``task.exploration`` of each range), samples per update (``task.rollouts_per_update``) and
budget; adverb searchers get the same start, grammar and labelled pairs (through the trial's
grounding, which keeps the pairs it was fitted on); the oracle gets the task's own simulated
person instead of any pairs.
"""

from __future__ import annotations

import numpy as np

from adverbs.skills.core.protocols import Task
from adverbs.skills.experiment.config import ADVERB_METHODS, REWARD_METHODS

__all__ = ["reward_searcher", "adverb_searcher", "ORACLE_COPIES"]

ORACLE_COPIES = 64
"""Draws of a noisy person's noise per candidate target that the oracle's likelihood counts
(64 gives Ball-Throw's floor at noise 0.3 within 0.1 phrase of 256 copies, a quarter of the
cost; a noiseless person needs one)."""


def reward_searcher(name: str, task: Task, start: np.ndarray, rng: np.random.Generator):
    """A reward-based searcher by name, set up from the task (range-scaled exploration)."""
    from adverbs.skills.searchers import CEM, CMAES, PI2CMA

    space = task.task_space
    initial, smallest, largest = task.exploration
    bounds = (space.lower, space.upper)
    k = task.rollouts_per_update
    if name == "pi2cma":
        return PI2CMA(
            start,
            std=initial * space.span,
            rollouts=k,
            eliteness=10.0,
            min_std=smallest * space.span,
            max_std=largest * space.span,
            bounds=bounds,
            seed=rng,
        )
    if name == "cmaes":
        return CMAES(start, std=initial * space.span, popsize=k, bounds=bounds, seed=rng)
    if name == "cem":
        return CEM(
            start,
            std=initial * space.span,
            rollouts=k,
            min_std=smallest * space.span,
            bounds=bounds,
            seed=rng,
        )
    if name == "bo":
        from adverbs.skills.searchers.bayesopt import BayesOpt

        # One sample per ask: Bayesian optimisation's own way, so its K × updates counts
        # every reward sample it took.
        return BayesOpt(start, bounds, seed=rng)
    raise ValueError(f"unknown reward-based method {name!r}; known: {', '.join(REWARD_METHODS)}")


def adverb_searcher(
    name: str,
    task: Task,
    grammar,
    start: np.ndarray,
    grounding,
    skill,
    noise: float,
    rng: np.random.Generator,
    level_model=None,
    belief: str | None = None,
):
    """A searcher told phrases, by name.

    ``grounding`` serves the paper's update and its variants; ``level_model`` (fitted on the
    same pairs, :func:`adverbs.skills.searchers.levels.fit_level_model`) the posterior search;
    the oracle needs neither and draws copies of the person at ``noise`` from ``rng``.
    ``belief`` is the belief of the posterior search and the oracle (``"auto"``, ``"grid"``,
    ``"factored"``, ``"particles"``; :mod:`adverbs.skills.searchers.beliefs`); None takes the
    task's ``extra["belief"]``, else ``"auto"``.
    """
    from adverbs.skills.core.measures import axis_coordinates

    if belief is None:
        belief = str(task.extra.get("belief", "auto"))
    kind = ADVERB_METHODS.get(name)
    if kind is None:
        raise ValueError(f"unknown adverb method {name!r}; known: {', '.join(ADVERB_METHODS)}")
    if kind == "oracle":
        from adverbs.skills.searchers.oracle import OracleSearch

        return OracleSearch(
            lambda stream: task.make_labeller(noise, stream),
            grammar,
            task.task_space,
            start,
            outcome_of=lambda tau: skill.execute(tau).result,
            copies=1 if noise == 0 else ORACLE_COPIES,
            rng=rng,
            belief=belief,
            noiseless=lambda stream: task.make_labeller(0.0, stream),
        )
    if kind == "posterior":
        from adverbs.skills.searchers.posterior import PosteriorSearch

        if level_model is None:
            raise ValueError("the posterior search needs a level model fitted on the pairs")
        return PosteriorSearch(
            level_model,
            grammar,
            task.task_space,
            start,
            belief=belief,
            rng=rng,
            coordinates=axis_coordinates(task, grammar),
        )
    from adverbs.skills.searchers.adverb import AdverbSearch

    return AdverbSearch(
        grounding, grammar, start, update=kind, coordinates=axis_coordinates(task, grammar)
    )
