"""The Fetch Slide skill: a planar DMP strike, and the parameterized skill over puck goals.

Base policy (:class:`StrikePolicy`). A DMP (:mod:`adverbs.skills.fetch_slide.dmp`) over the
gripper's x and y with 13 parameters ``theta = (w_x[5], w_y[5], g_x, g_y, log tau)``: five basis
weights per coordinate (metres), the DMP goal and the log of its duration (the duration sets how
hard the puck is hit). The gripper's height is held at its start. Each control step the action
drives the gripper toward the DMP's next position,
``a = clip((y_dmp[t+1] - gripper) / 0.033, -1, 1)`` (the gripper moves about 0.033 m per step at
full action).

Demonstration (:func:`demonstration_theta`). A path in two halves of phase time: a
minimum-jerk move from the start to a point ``back`` metres behind the puck on the line from
the goal through the puck, then a strike from rest that accelerates uniformly through the puck
to ``through`` metres past it; fitted by the DMP's least squares.

Parameterized skill (:class:`FetchSlideSkill`). K-nearest-neighbours regression from the puck goal
``tau = (x, y)`` to ``theta`` (Spiegel & Konidaris 2022, sec. 4.2), trained on parameter vectors
that PI²-CMA tried while searching a grid of goals (:mod:`adverbs.skills.fetch_slide.build`), each
paired with where its puck came to rest. The shipped model lives in ``skills/fetch_slide/data``.
"""

from __future__ import annotations

import json
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from adverbs.io.atomic import replacing, write_text
from adverbs.skills.core.errors import SkillError
from adverbs.skills.core.protocols import Outcome, TaskSpace
from adverbs.skills.fetch_slide import dmp
from adverbs.skills.fetch_slide.env import PUCK_START, Episode, FetchSlide, process_env

N_BASIS = 5
N_PARAMETERS = 2 * N_BASIS + 3
STEP_REACH = 0.033
"""How far the gripper moves in one control step at full action, in metres."""

DURATION_RANGE = (0.15, 3.0)
"""Durations a strike may take, in seconds (``theta[-1]`` is clipped to their logs)."""

GOAL_LOW = (1.193, 0.449)
GOAL_HIGH = (1.713, 1.049)
TASK_SPACE = TaskSpace(names=("x", "y"), low=GOAL_LOW, high=GOAL_HIGH, units=("m", "m"))
"""The env's goal region (gripper start + (0.4, 0) +- 0.3) less the goals within 8 cm of the puck
in x: x from the puck's x + 0.08 to 1.713, y from 0.449 to 1.049."""

SHIPPED_SKILL = "fetch_slide_skill.npz"
SHIPPED_PROVENANCE = "fetch_slide_skill.json"


def unpack(theta: ArrayLike) -> tuple[np.ndarray, np.ndarray, float]:
    """``theta`` -> (weights of shape (2, 5), DMP goal (2,), duration in seconds)."""
    theta = np.asarray(theta, dtype=float)
    if theta.shape != (N_PARAMETERS,) or not np.all(np.isfinite(theta)):
        raise ValueError(
            f"a strike has {N_PARAMETERS} finite parameters (w_x[5], w_y[5], g_x, g_y, log tau), "
            f"got shape {theta.shape}"
        )
    weights = theta[: 2 * N_BASIS].reshape(2, N_BASIS)
    goal = theta[2 * N_BASIS : 2 * N_BASIS + 2]
    duration = float(np.exp(np.clip(theta[-1], *np.log(DURATION_RANGE))))
    return weights, goal, duration


def pack(weights: np.ndarray, goal: ArrayLike, duration: float) -> np.ndarray:
    """The inverse of :func:`unpack`."""
    return np.concatenate(
        [
            np.asarray(weights, dtype=float).reshape(-1),
            np.asarray(goal, dtype=float),
            [np.log(duration)],
        ]
    )


def demonstration_path(
    goal: ArrayLike,
    start: ArrayLike,
    puck: ArrayLike = PUCK_START,
    back: float = 0.12,
    through: float = 0.10,
    samples: int = 200,
) -> np.ndarray:
    """A strike demonstration in phase time: behind the puck, then through it toward ``goal``.

    Returns positions of shape ``(samples, 2)`` evenly spaced over phase time ``[0, 1]``.
    """
    goal, start, puck = (np.asarray(v, dtype=float)[:2] for v in (goal, start, puck))
    direction = goal - puck
    norm = np.linalg.norm(direction)
    if norm < 1e-6:
        raise ValueError("a strike needs a goal away from the puck")
    direction /= norm
    behind = puck - back * direction
    past = puck + through * direction
    s = np.linspace(0.0, 1.0, samples)
    approach = s <= 0.5
    r = np.clip(s[approach] / 0.5, 0.0, 1.0)
    minimum_jerk = 10 * r**3 - 15 * r**4 + 6 * r**5
    path = np.empty((samples, 2))
    path[approach] = start + (behind - start) * minimum_jerk[:, None]
    r = (s[~approach] - 0.5) / 0.5
    path[~approach] = behind + (past - behind) * (r**2)[:, None]
    return path


def demonstration_theta(
    goal: ArrayLike,
    duration: float,
    start: ArrayLike,
    puck: ArrayLike = PUCK_START,
    back: float = 0.12,
    through: float = 0.10,
) -> np.ndarray:
    """The DMP parameters that imitate :func:`demonstration_path` in ``duration`` seconds."""
    path = demonstration_path(goal, start, puck, back=back, through=through)
    weights, dmp_goal = dmp.fit_weights(path, N_BASIS)
    return pack(weights, dmp_goal, duration)


class StrikePolicy:
    """Executes 13-parameter DMP strikes on a :class:`~adverbs.skills.fetch_slide.env.FetchSlide`
    env.

    Parameters
    ----------
    env : FetchSlide, optional
        The env to act in; by default this process's env.
    substeps : int
        DMP Euler steps per control step.
    """

    def __init__(self, env: FetchSlide | None = None, substeps: int = 10):
        self._env = env
        self.substeps = substeps

    @property
    def env(self) -> FetchSlide:
        if self._env is None:
            self._env = process_env()
        return self._env

    @property
    def start(self) -> np.ndarray:
        return self.env.initial_gripper[:2]

    def trajectory(self, theta: ArrayLike) -> np.ndarray:
        """The DMP's planned gripper xy at every control instant: shape ``(n_steps + 1, 2)``."""
        weights, goal, duration = unpack(theta)
        env = self.env
        return dmp.rollout(
            self.start, goal, weights, duration, env.max_steps, env.dt, self.substeps
        )

    def run(self, theta: ArrayLike, goal: ArrayLike) -> Episode:
        """Strike with ``theta`` toward the env goal ``goal`` (only the env's reward uses it)."""
        plan = self.trajectory(theta)
        height = float(self.env.initial_gripper[2])
        action = np.zeros(3)

        def controller(k: int, gripper: np.ndarray) -> np.ndarray:
            action[:2] = (plan[k + 1] - gripper[:2]) / STEP_REACH
            action[2] = (height - gripper[2]) / STEP_REACH
            return action

        episode = self.env.run(np.asarray(goal, dtype=float), controller)
        episode.info["plan"] = plan
        return episode

    def demonstration(
        self, goal: ArrayLike, duration: float, back: float = 0.12, through: float = 0.10
    ) -> np.ndarray:
        """:func:`demonstration_theta` from this env's gripper start and puck."""
        return demonstration_theta(
            goal, duration, self.start, self.env.puck_start, back=back, through=through
        )


def _shipped_path(name: str) -> Path:
    return Path(str(resources.files("adverbs.skills.fetch_slide") / "data" / name))


class SkillFileError(SkillError, ValueError):
    """A parameterized-skill file is missing, malformed or of another shape."""


class FetchSlideSkill:
    """The parameterized Fetch Slide skill: tau (puck goal) -> KNN -> DMP strike -> outcome.

    Parameters
    ----------
    outcomes : ndarray, shape (n, 2)
        Where the puck came to rest for each training parameter vector (the regression's inputs).
    thetas : ndarray, shape (n, 13)
        The DMP parameters (the regression's targets).
    n_neighbors : int
        K of the regression. With K = 1 an execution replays a parameter vector whose outcome is
        known, which on this rugged outcome map beats averaging neighbours' parameters.
    provenance : dict, optional
        How the training data were made (command, seed, versions, per-goal accuracy).
    policy : StrikePolicy, optional
    """

    task_space: TaskSpace = TASK_SPACE

    def __init__(
        self,
        outcomes: np.ndarray,
        thetas: np.ndarray,
        n_neighbors: int = 1,
        provenance: dict[str, Any] | None = None,
        policy: StrikePolicy | None = None,
    ):
        from sklearn.neighbors import KNeighborsRegressor

        outcomes = np.asarray(outcomes, dtype=float)
        thetas = np.asarray(thetas, dtype=float)
        if (
            outcomes.ndim != 2
            or outcomes.shape[1] != 2
            or thetas.shape != (len(outcomes), N_PARAMETERS)
        ):
            raise SkillFileError(
                f"a skill needs outcomes of shape (n, 2) and thetas of shape (n, {N_PARAMETERS}), "
                f"got {outcomes.shape} and {thetas.shape}"
            )
        if len(outcomes) < n_neighbors:
            raise SkillFileError(
                f"{len(outcomes)} training pairs are too few for K = {n_neighbors}"
            )
        self.outcomes = outcomes
        self.thetas = thetas
        self.n_neighbors = int(n_neighbors)
        self.provenance = dict(provenance or {})
        self.policy = policy or StrikePolicy()
        self.regressor = KNeighborsRegressor(
            n_neighbors=self.n_neighbors, weights="uniform" if n_neighbors == 1 else "distance"
        ).fit(outcomes, thetas)

    # ------------------------------------------------------------------ files
    def save(self, path: str | Path, provenance_path: str | Path | None = None) -> None:
        """Write the training pairs (``.npz``) and the provenance (``.json``) atomically."""
        path = Path(path)
        provenance_path = Path(provenance_path) if provenance_path else path.with_suffix(".json")
        with replacing(path) as handle:
            np.savez_compressed(
                handle,
                outcomes=self.outcomes,
                thetas=self.thetas,
                n_neighbors=np.array(self.n_neighbors),
            )
        write_text(provenance_path, json.dumps(self.provenance, indent=1, sort_keys=True) + "\n")

    @classmethod
    def load(
        cls,
        path: str | Path | None = None,
        n_neighbors: int | None = None,
        policy: StrikePolicy | None = None,
    ) -> FetchSlideSkill:
        """Load a skill file (by default the shipped one) and its provenance beside it."""
        path = Path(path) if path is not None else _shipped_path(SHIPPED_SKILL)
        if not path.exists():
            raise SkillFileError(
                f"{path}: no such skill file (build one with `adverbs build-skill fetch-slide`)"
            )
        try:
            with np.load(path, allow_pickle=False) as data:
                outcomes, thetas = data["outcomes"], data["thetas"]
                k = int(data["n_neighbors"]) if "n_neighbors" in data else 1
        except (OSError, ValueError, KeyError) as error:
            raise SkillFileError(f"{path}: not a Fetch Slide skill file ({error})") from None
        provenance_file = path.with_suffix(".json")
        provenance: dict[str, Any] = {}
        if provenance_file.exists():
            try:
                provenance = json.loads(provenance_file.read_text())
            except json.JSONDecodeError as error:
                raise SkillFileError(
                    f"{provenance_file}:{error.lineno}:{error.colno}: malformed provenance "
                    f"({error.msg})"
                ) from None
        if not np.all(np.isfinite(outcomes)) or not np.all(np.isfinite(thetas)):
            raise SkillFileError(f"{path}: the training pairs hold non-finite numbers")
        return cls(outcomes, thetas, n_neighbors or k, provenance, policy)

    # ------------------------------------------------------------- the skill
    def parameters(self, tau: ArrayLike) -> np.ndarray:
        """Theta(tau): the DMP parameters the regression gives for the puck goal ``tau``."""
        tau = self.task_space.check(tau)
        return self.regressor.predict(tau[None])[0]

    def execute(self, tau: ArrayLike) -> Outcome:
        """Strike for the puck goal ``tau``; the result is where the puck came to rest (x, y)."""
        tau = self.task_space.check(tau)
        theta = self.parameters(tau)
        episode = self.policy.run(theta, tau)
        return Outcome(
            tau=tau,
            result=episode.final_puck[:2].copy(),
            info={
                "off_table": episode.off_table,
                "distance": float(np.linalg.norm(episode.final_puck[:2] - tau)),
                "theta": theta,
                "trajectory": {"puck": episode.puck, "gripper": episode.gripper},
            },
        )

    def __repr__(self) -> str:
        return f"FetchSlideSkill(pairs={len(self.outcomes)}, n_neighbors={self.n_neighbors})"
