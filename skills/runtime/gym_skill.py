"""A Gymnasium environment and a parameterized policy, as a
:class:`~adverbs.skills.core.protocols.Skill`.

A parameterized skill (Spiegel & Konidaris 2022, §2) is a map from a task parameter τ to the
parameters θ of a policy, ``θ = Θ(τ)``, and the policy ``π_θ`` itself. Executing τ runs one
episode of the environment under ``π_θ`` and reads what the episode achieved in task-space
coordinates, so that a perfect skill gives ``result == τ``. :class:`GymnasiumSkill` is that
recipe for any Gymnasium environment: give it

- ``make_env``: a callable building the environment (called on first use, so every worker
  process builds its own);
- ``parameters``: ``Θ``, a callable ``tau -> theta`` (a regression fitted on searches, a
  closed form, a table);
- ``policy``: a callable ``(theta, observation, step) -> action``;
- ``outcome``: a callable ``(episode) -> result`` reading the achievement off the
  :class:`Episode` (its last observation, its ``info`` dicts);
- the :class:`~adverbs.skills.core.protocols.TaskSpace` of τ.

Every execution resets the environment with the same ``seed`` (and ``reset_options``), so one
τ always gives one outcome, as the searchers and the convergence tests assume. The Fetch Slide
skill (:mod:`adverbs.skills.fetch_slide.skill`) is a skill of this shape, written out by hand:
a DMP as the policy, a K-nearest-neighbours regression as Θ, the resting puck as the outcome.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from adverbs.skills.core.protocols import Outcome, TaskSpace

__all__ = ["Episode", "GymnasiumSkill"]


@dataclass
class Episode:
    """One episode: the observations (the reset's first), the actions, rewards and infos of
    each step, and how it ended."""

    observations: list[Any] = field(default_factory=list)
    actions: list[Any] = field(default_factory=list)
    rewards: list[float] = field(default_factory=list)
    infos: list[dict] = field(default_factory=list)
    terminated: bool = False
    truncated: bool = False

    @property
    def steps(self) -> int:
        return len(self.actions)


class GymnasiumSkill:
    """A Gymnasium environment under a parameterized policy, as a Skill (see the module).

    Parameters
    ----------
    make_env : callable () -> gymnasium.Env
    parameters : callable (tau) -> theta
    policy : callable (theta, observation, step) -> action
    outcome : callable (Episode) -> sequence of float
        What the episode achieved, in the coordinates of ``task_space``.
    task_space : TaskSpace
    seed : int
        The seed of every reset.
    reset_options : dict, optional
        Passed to every ``env.reset``.
    max_steps : int, optional
        End an episode after this many steps even if the environment has not.
    """

    def __init__(
        self,
        make_env: Callable[[], Any],
        parameters: Callable[[np.ndarray], Any],
        policy: Callable[[Any, Any, int], Any],
        outcome: Callable[[Episode], Any],
        task_space: TaskSpace,
        seed: int = 0,
        reset_options: dict | None = None,
        max_steps: int | None = None,
    ) -> None:
        self.make_env = make_env
        self.parameters = parameters
        self.policy = policy
        self.outcome = outcome
        self.task_space = task_space
        self.seed = int(seed)
        self.reset_options = reset_options
        self.max_steps = max_steps
        self._env = None

    @property
    def env(self):
        if self._env is None:
            self._env = self.make_env()
        return self._env

    def rollout(self, theta: Any) -> Episode:
        """One episode under ``π_θ`` from the seeded reset."""
        env = self.env
        observation, info = env.reset(seed=self.seed, options=self.reset_options)
        episode = Episode(observations=[observation], infos=[info])
        while self.max_steps is None or episode.steps < self.max_steps:
            action = self.policy(theta, observation, episode.steps)
            observation, reward, terminated, truncated, info = env.step(action)
            episode.observations.append(observation)
            episode.actions.append(action)
            episode.rewards.append(float(reward))
            episode.infos.append(info)
            if terminated or truncated:
                episode.terminated, episode.truncated = bool(terminated), bool(truncated)
                break
        return episode

    def execute(self, tau: ArrayLike) -> Outcome:
        tau = self.task_space.check(tau)
        theta = self.parameters(tau)
        episode = self.rollout(theta)
        result = np.asarray(self.outcome(episode), dtype=float)
        return Outcome(
            tau=tau,
            result=result,
            info={
                "theta": np.asarray(theta, dtype=float).tolist(),
                "steps": episode.steps,
                "return": float(sum(episode.rewards)),
            },
        )

    def close(self) -> None:
        if self._env is not None:
            self._env.close()
            self._env = None
