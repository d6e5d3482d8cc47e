"""The one search loop: any ask/tell searcher against any skill and hidden target.

A cost searcher (``feedback == "cost"``) is told the task's error of each execution; a phrase
searcher (``"phrase"``) is told what the labeller says about each execution against the target.
The task's ``converged`` test ends every search, whatever its feedback, so methods compare
fairly.

Episodes are counted two ways:

``episodes``
    every execution up to and including the first one judged converged: the first execution
    (the start, or the initial mean), each rollout, and each evaluation of a reward-based
    searcher's mean after an update.
``paper_episodes``
    the paper's convention: for an adverb search the turns of feedback (a noisy person may
    say nothing about an execution that is not converged; the search then stays put, the
    same τ runs again and the silent turn counts); for a reward-based search ``K × updates``
    until its *mean* is judged converged.

Each phrase a phrase searcher is told is an :class:`~adverbs.parsing.reading.Utterance` that carries
the last correction said before it, so "once more" or "half way back" reads against it in whatever
searcher parses it.

A search that exhausts its budget is not converged; its counts are then the budget it used
(a lower bound on what it would have needed). A reward-based search never runs more than
``max_episodes`` executions: it stops before a round of ``K`` rollouts and the mean's
evaluation (``K + 1`` executions) that would take it past the budget.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from adverbs import Utterance

__all__ = ["SearchResult", "run_search"]


@dataclass
class SearchResult:
    """What one search did.

    Attributes
    ----------
    converged : bool
        Some execution was judged converged (``episodes`` counts up to the first one).
    paper_converged : bool
        The paper's sense: the adverb search's execution, or the reward-based searcher's
        mean, was judged converged (``paper_episodes`` counts up to it).
    episodes, paper_episodes : int
        The two counts (see the module docstring); the budget used when not converged.
    errors : list of float
        The error of every execution, in order.
    trace : list of (int, float)
        ``(executions so far, error of the searcher's current estimate)``: the start, then
        after each execution of an adverb search or each mean evaluation of a reward-based one.
    taus : list of list of float
        Every executed task parameter, in order.
    means : list of list of float
        The searcher's estimate before each round (the start, then after each update).
    results : list of list of float
        What every execution achieved (its outcome's ``result``), in order.
    phrases : list of str or None
        An adverb search's feedback: what the labeller said about each execution but the
        last, ``None`` for a turn in which it said nothing.
    """

    converged: bool
    episodes: int
    paper_episodes: int
    errors: list[float] = field(default_factory=list)
    trace: list[tuple[int, float]] = field(default_factory=list)
    taus: list[list[float]] = field(default_factory=list)
    means: list[list[float]] = field(default_factory=list)
    paper_converged: bool = False
    results: list[list[float]] = field(default_factory=list)
    phrases: list[str | None] = field(default_factory=list)

    def to_dict(self) -> dict:
        return {
            "converged": self.converged,
            "paper_converged": self.paper_converged,
            "episodes": self.episodes,
            "paper_episodes": self.paper_episodes,
            "errors": self.errors,
            "trace": [list(p) for p in self.trace],
            "taus": self.taus,
            "means": self.means,
            "results": self.results,
            "phrases": self.phrases,
        }


def run_search(
    searcher,
    skill,
    target: np.ndarray,
    error: Callable,
    converged: Callable,
    labeller=None,
    max_episodes: int = 500,
    max_corrections: int = 20,
) -> SearchResult:
    """Run ``searcher`` until the task's convergence test holds or the budget is spent.

    Parameters
    ----------
    searcher : Searcher
        Asked for task parameters, told costs (``feedback == "cost"``) or phrases.
    skill : Skill
        Executes each asked task parameter.
    target : ndarray
        The hidden target ``τ*``.
    error, converged : callable (result, target)
        The task's error (the cost a reward-based searcher is told) and convergence test.
    labeller : Labeller, optional
        Required for phrase searchers: ``describe(result, target)`` gives the phrase.
    max_episodes : int
        Budget of executions for a reward-based search, never exceeded: the first execution
        always runs, and a round of ``K`` rollouts plus the mean's evaluation runs only if all
        ``K + 1`` executions fit in what is left.
    max_corrections : int
        Budget of phrases for an adverb search.
    """
    target = np.asarray(target, dtype=float)
    if searcher.feedback == "phrase":
        if labeller is None:
            raise ValueError("a phrase searcher needs a labeller")
        return _phrase_search(searcher, skill, target, error, converged, labeller, max_corrections)
    if searcher.feedback == "cost":
        if int(max_episodes) != max_episodes or max_episodes < 1:
            raise ValueError(f"max_episodes must be a positive integer, got {max_episodes!r}")
        return _cost_search(searcher, skill, target, error, converged, max_episodes)
    raise ValueError(f"unknown feedback {searcher.feedback!r}: expected 'cost' or 'phrase'")


def _phrase_search(searcher, skill, target, error, converged, labeller, max_corrections):
    result = SearchResult(converged=False, episodes=0, paper_episodes=0)
    last = None
    for turn in range(max_corrections + 1):
        taus = searcher.ask()
        result.means.append(list(map(float, searcher.mean)))
        outcome = skill.execute(taus[0])
        e = float(error(outcome.result, target))
        result.taus.append(list(map(float, outcome.tau)))
        result.results.append(list(map(float, outcome.result)))
        result.errors.append(e)
        result.episodes += 1
        result.trace.append((result.episodes, e))
        if converged(outcome.result, target):
            result.converged = result.paper_converged = True
            result.paper_episodes = turn
            return result
        if turn == max_corrections:
            break
        phrase = labeller.describe(outcome.result, target)
        result.phrases.append(phrase)
        if phrase is not None:
            phrase = last = Utterance(phrase, previous=last)
        searcher.tell(taus, [phrase])
    result.paper_episodes = max_corrections
    return result


def _cost_search(searcher, skill, target, error, converged, max_episodes):
    result = SearchResult(converged=False, episodes=0, paper_episodes=0)
    executions = 0
    first_converged_at = None
    rollouts = 0

    def run(tau):
        nonlocal executions, first_converged_at
        outcome = skill.execute(tau)
        executions += 1
        e = float(error(outcome.result, target))
        result.taus.append(list(map(float, outcome.tau)))
        result.results.append(list(map(float, outcome.result)))
        result.errors.append(e)
        hit = bool(converged(outcome.result, target))
        if hit and first_converged_at is None:
            first_converged_at = executions
        return e, hit

    mean = np.asarray(searcher.mean, dtype=float)
    result.means.append(list(map(float, mean)))
    e, mean_converged = run(mean)
    result.trace.append((executions, e))
    while not mean_converged:
        thetas = searcher.ask()
        # The round is K rollouts and one evaluation of the updated mean; asking first gives K
        # for any searcher, and an unanswered ask is harmless because the search ends here.
        if executions + len(thetas) + 1 > max_episodes:
            break
        costs = [run(theta)[0] for theta in thetas]
        rollouts += len(thetas)
        searcher.tell(thetas, costs)
        mean = np.asarray(searcher.mean, dtype=float)
        result.means.append(list(map(float, mean)))
        e, mean_converged = run(mean)
        result.trace.append((executions, e))
    result.paper_converged = mean_converged
    result.converged = first_converged_at is not None
    result.episodes = first_converged_at if first_converged_at is not None else executions
    result.paper_episodes = rollouts
    return result
