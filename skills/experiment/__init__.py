"""Episodes to converge: adverb feedback against reward-based policy search on any Task.

Each trial draws a start ``τ₀`` and a hidden target ``τ*`` uniformly from the task space and
runs every method from the same start towards the same target:

``asg``
    the paper's update ``τ ← τ + Λ(l, τ)`` (Spiegel & Konidaris 2022, §3), with a grounding
    fitted on the trial's own ``task.training_pairs`` labelled pairs;
``asg-halving``
    the same grounding and phrases, halving an axis's share of the step each time the
    phrases flip sign on it (:mod:`adverbs.skills.searchers.adverb`);
``asg-projected``
    halving, and each step projected onto the directions of the axes the phrase names, so
    an axis the person leaves out stays put;
``asg-posterior``
    the same pairs and phrases read as evidence about the target: a belief over ``τ*`` on a
    grid, each phrase's likelihood learned from the pairs, the next execution its mean
    (:mod:`adverbs.skills.searchers.posterior`);
``asg-quantities`` (only when asked for: ``--quantities``)
    the paper's update and grounding with a person who says quantities instead of degree
    words ("10 cm higher", "0.25 seconds sooner"), each off by a person's estimation error;
    the search steps by each amount along the coordinate its axis moves
    (:attr:`~adverbs.skills.core.protocols.Task.axis_coordinates`);
``oracle``
    the floor, not a method: a search that knows the simulated person and executes the centre
    of the targets consistent with every phrase so far (:mod:`adverbs.skills.searchers.oracle`);
    every adverb row is read as a ratio to it;
``pi2cma``, ``cmaes``, ``cem``, ``bo``
    reward-based searchers told the task's error of each execution, ``K =
    task.rollouts_per_update`` samples per update (one for Bayesian optimisation, ``bo``), the
    same initial exploration (a fraction ``task.exploration`` of each range) and the same
    budget (``task.max_episodes``).

The task's ``converged`` test ends every search. Label noise changes the simulated person who
labels the training pairs and answers the adverb searches; the reward-based searchers hear no
phrase, so they run once per trial.

Every trial's randomness comes from ``SeedSequence(seed)`` through fixed spawn keys, so the
numbers are the same for any ``jobs``. The keys of a noise level's streams hold the level's
value (its float64 bit pattern), not its place in the list, so a level's numbers are the same
whatever other levels are asked for.

The parts: :mod:`~adverbs.skills.experiment.config` (the methods and an experiment's settings),
:mod:`~adverbs.skills.experiment.methods` (each method's searcher for a trial),
:mod:`~adverbs.skills.experiment.trial` (one trial and its seeds),
:mod:`~adverbs.skills.experiment.run` (the trials on the backends of
:mod:`adverbs.skills.runtime.parallel`), :mod:`~adverbs.skills.experiment.folder` (the output
folder: the trial journal a rerun resumes from, and the files a run owns),
:mod:`~adverbs.skills.experiment.report` (the table and ``results.json``) and
:mod:`~adverbs.skills.experiment.figures` (the plots).
"""

from adverbs.skills.experiment.config import (
    ADVERB_METHODS,
    DEFAULT_METHODS,
    DEFAULT_NOISE,
    LABELS,
    METHODS,
    REWARD_METHODS,
    ExperimentConfig,
)
from adverbs.skills.experiment.figures import plot_results
from adverbs.skills.experiment.report import format_table, summarise, write_results
from adverbs.skills.experiment.run import reward_searcher, run_experiment, run_trial

__all__ = [
    "ExperimentConfig",
    "METHODS",
    "ADVERB_METHODS",
    "DEFAULT_METHODS",
    "REWARD_METHODS",
    "DEFAULT_NOISE",
    "LABELS",
    "run_experiment",
    "run_trial",
    "reward_searcher",
    "summarise",
    "format_table",
    "write_results",
    "plot_results",
]
