"""The protocols every skill, labeller and searcher implements.

The data flow is one loop::

    person or labeller --phrase--> grammar --vector--> grounding --dtau--> searcher
          ^                                                                 | tau
          +------------- outcome <------------- skill executes tau <--------+

A reward-based searcher takes the same loop with a cost in place of the phrase.

Everything here is in *task space* T: a task parameter tau names what the skill should achieve
(Ball-Throw: when and where the ball meets the wall; Fetch Slide: where the puck should stop), and
an execution reports what it did achieve in the same coordinates, so a target is a point of T and
the error of an execution is a distance in T.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike

from adverbs.skills.core.errors import SkillError


class TaskParameterError(SkillError, ValueError):
    """A task parameter lies outside the skill's task space (or has the wrong shape)."""


@dataclass(frozen=True)
class TaskSpace:
    """A box of task parameters, ``low <= tau <= high`` coordinate-wise.

    Parameters
    ----------
    names : tuple of str
        One name per coordinate, e.g. ``("t_goal", "y_goal")``.
    low, high : tuple of float
        The bounds of each coordinate.
    units : tuple of str
        The unit of each coordinate, for printing.
    """

    names: tuple[str, ...]
    low: tuple[float, ...]
    high: tuple[float, ...]
    units: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        if not (len(self.names) == len(self.low) == len(self.high)):
            raise ValueError("names, low and high must have one entry per coordinate")
        if any(lo >= hi for lo, hi in zip(self.low, self.high)):
            raise ValueError("every coordinate needs low < high")

    @property
    def dim(self) -> int:
        return len(self.names)

    @property
    def lower(self) -> np.ndarray:
        return np.asarray(self.low, dtype=float)

    @property
    def upper(self) -> np.ndarray:
        return np.asarray(self.high, dtype=float)

    @property
    def span(self) -> np.ndarray:
        return self.upper - self.lower

    def contains(self, tau: ArrayLike, atol: float = 1e-9) -> bool:
        tau = np.asarray(tau, dtype=float)
        return (
            tau.shape == (self.dim,)
            and bool(np.all(np.isfinite(tau)))
            and bool(np.all(tau >= self.lower - atol) and np.all(tau <= self.upper + atol))
        )

    def check(self, tau: ArrayLike) -> np.ndarray:
        """Return ``tau`` as a float array, or raise :class:`TaskParameterError` saying why not."""
        arr = np.asarray(tau, dtype=float)
        if arr.shape != (self.dim,):
            raise TaskParameterError(
                f"a task parameter has {self.dim} coordinates {self.names}, got shape {arr.shape}"
            )
        for name, value, lo, hi in zip(self.names, arr, self.low, self.high):
            if not np.isfinite(value) or value < lo - 1e-9 or value > hi + 1e-9:
                raise TaskParameterError(f"{name} = {value:g} lies outside [{lo:g}, {hi:g}]")
        return np.clip(arr, self.lower, self.upper)

    def clip(self, tau: ArrayLike) -> np.ndarray:
        return np.clip(np.asarray(tau, dtype=float), self.lower, self.upper)

    def sample(self, rng: np.random.Generator, n: int | None = None) -> np.ndarray:
        """Draw uniformly from the box: shape ``(dim,)`` or ``(n, dim)``."""
        size = (self.dim,) if n is None else (n, self.dim)
        return rng.uniform(self.lower, self.upper, size=size)

    def to_unit(self, tau: np.ndarray) -> np.ndarray:
        """Map T onto the unit box (each coordinate scaled by its range)."""
        return (np.asarray(tau, dtype=float) - self.lower) / self.span

    def from_unit(self, u: np.ndarray) -> np.ndarray:
        return self.lower + np.asarray(u, dtype=float) * self.span


@dataclass
class Outcome:
    """What one execution of a skill did.

    Attributes
    ----------
    tau : ndarray
        The task parameter that was executed.
    result : ndarray
        What the execution achieved, in task-space coordinates (so a perfect skill has
        ``result == tau``).
    info : dict
        Anything else worth keeping (a trajectory for plots, a flag for a puck off the table).
    """

    tau: np.ndarray
    result: np.ndarray
    info: dict[str, Any] = field(default_factory=dict)


@runtime_checkable
class Skill(Protocol):
    """A parameterized skill: executes a task parameter and reports the outcome."""

    task_space: TaskSpace

    def execute(self, tau: ArrayLike) -> Outcome: ...


@runtime_checkable
class Labeller(Protocol):
    """A (simulated or real) person who says in words how one outcome differs from another.

    ``describe(first, second)`` returns the phrase that tells how ``second`` lies relative to
    ``first`` ("a little faster and much higher"), or ``None`` when the person sees no
    difference worth a word. In a search, ``first`` is the execution just seen and ``second``
    the hidden target, so the phrase says which way to go.
    """

    def describe(self, first: np.ndarray, second: np.ndarray) -> str | None: ...


@runtime_checkable
class Searcher(Protocol):
    """An ask/tell searcher over task space (in the manner of pycma).

    ``feedback`` is ``"cost"`` for reward-based searchers (told one cost per asked tau) or
    ``"phrase"`` for adverb searchers (told one phrase per asked tau, ``None`` meaning
    nothing to say). ``mean`` is the searcher's current estimate of the best tau.
    """

    feedback: str

    def ask(self) -> np.ndarray: ...

    def tell(self, taus: np.ndarray, feedback: Sequence[Any]) -> None: ...

    @property
    def mean(self) -> np.ndarray: ...


@runtime_checkable
class Renderer(Protocol):
    """The pictures of one task: what ``adverbs teach`` and ``adverbs label`` show a person,
    and the task's own plots of an experiment. A :class:`Task` points to one through its
    ``renderer`` field (a callable returning it, so the plotting library is imported only where
    pictures are drawn).

    Every method writes one PNG at ``path`` and returns its path; ``title`` (optional) goes
    above the picture. ``outcome.result`` is in task-space coordinates and ``outcome.info``
    holds whatever the skill kept (a trajectory). Besides the two methods below, a renderer
    may offer:

    ``describe(outcome) -> str``
        One line in words about what an execution achieved (the text beside the picture, and
        all a person sees with ``--no-pictures``); without it the task-space numbers stand in.
    ``describe_target(target) -> str``
        One line about what a target asks for.
    ``describe_step(delta) -> str``
        A step of the task parameter in the same words (what ``teach`` says a phrase did).
    ``plots(results, out_dir) -> list of paths``
        The task's own figures of an experiment (such as Fetch Slide's search seen from above,
        the paper's Fig. 2b), drawn beside the experiment's generic ones; ``results`` is the
        dictionary written to ``results.json``.

    A failure inside a renderer costs the person the picture, never the session
    (:mod:`adverbs.skills.human.pictures`).
    """

    def execution(
        self, outcome: Outcome, target: np.ndarray | None, path: Any, title: str | None = None
    ) -> Any:
        """One execution beside the target (``None`` when only the person knows it). An
        ``execution`` that also takes ``previous=`` is given the execution before (an
        Outcome, or None), to draw faded."""

    def pair(self, first: Outcome, second: Outcome, path: Any, title: str | None = None) -> Any:
        """Two executions side by side, the second to be described relative to the first."""


@dataclass(frozen=True)
class Task:
    """Everything an experiment needs to know about one skill, behind plain callables.

    Skills are built through ``make_skill`` inside each worker process (Fetch Slide keeps one
    MuJoCo env per process), so a Task must be cheap to pickle.

    Attributes
    ----------
    name : str
        The task's name on the command line ("ball-throw").
    grammar : str
        The grammar (name or path) that the task's phrases go through.
    make_skill : callable () -> Skill
    make_labeller : callable (noise: float, rng: Generator) -> Labeller
        The simulated person; ``noise`` 0 is the noiseless one.
    error : callable (result, target) -> float
        The distance that reward-based searchers minimise and the plots show (both tasks scale
        it so that a single number means the same for every method).
    converged : callable (result, target) -> bool
        The one test that ends every method's search, so the comparison is fair.
    convergence_error : float
        The error below which ``converged`` holds, drawn as the line on the error plots.
    default_regressor : str
        The grounding's regressor when the user names none.
    training_pairs : int
        How many labelled pairs train the grounding (30 for Ball-Throw, 50 for Fetch Slide).
    rollouts_per_update : int
        PI²-CMA's K (10 for Ball-Throw, 5 for Fetch Slide).
    paper : dict
        The paper's figures, ``{"pi2cma": 34.1, "asg": 2.1}``, printed beside ours.
    extra : dict
        Anything else a task's own code wants to keep with it.
    trials : int
        How many trials the experiment runs when the user names no number.
    max_corrections : int
        An adverb search gives up after this many turns of feedback (a turn in which a noisy
        person says nothing counts too).
    max_episodes : int
        A reward-based search gives up after this many executions.
    exploration : tuple of float
        Reward-based searchers' initial, smallest and largest standard deviation, each as a
        fraction of every coordinate's range.
    error_label : str
        What ``error`` measures, for the plots' axes ("distance to the target (m)").
    renderer : callable () -> Renderer, or None
        Makes the task's :class:`Renderer` (its pictures and plots). ``None``: the person
        sees text only and the experiment draws its generic plots only.
    axis_coordinates : dict
        For each measured axis of the grammar (one whose unit the grammar declares), the task
        coordinate it moves and the change of that coordinate per unit of the axis's positive
        direction: ``{"speed": ("t_goal", -1.0)}`` (:mod:`adverbs.skills.core.measures`).
        The paper's update steps by a phrase's amount along it. Empty: amounts are not used.
    make_measuring_labeller : callable (noise, rng) -> Labeller, or None
        The simulated person who says quantities ("4 cm to the right") with a person's
        estimation error, for the experiment's ``asg-quantities`` row; ``None``: the task has
        none.
    """

    name: str
    grammar: str
    make_skill: Callable[[], Skill]
    make_labeller: Callable[[float, np.random.Generator], Labeller]
    error: Callable[[np.ndarray, np.ndarray], float]
    converged: Callable[[np.ndarray, np.ndarray], bool]
    convergence_error: float
    task_space: TaskSpace
    default_regressor: str
    training_pairs: int
    rollouts_per_update: int
    paper: dict[str, float] = field(default_factory=dict)
    extra: dict[str, Any] = field(default_factory=dict)
    trials: int = 20
    max_corrections: int = 20
    max_episodes: int = 500
    exploration: tuple[float, float, float] = (0.25, 0.01, 0.5)
    error_label: str = "error"
    renderer: Callable[[], Renderer] | None = None
    axis_coordinates: dict[str, tuple[str, float]] = field(default_factory=dict)
    make_measuring_labeller: Callable[[float, np.random.Generator], Labeller] | None = None
