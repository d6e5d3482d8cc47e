"""What an experiment runs: the methods it compares and its settings."""

from __future__ import annotations

from dataclasses import dataclass

from adverbs.skills.core.errors import SkillError

__all__ = [
    "ADVERB_METHODS",
    "REWARD_METHODS",
    "METHODS",
    "FLOOR",
    "QUANTITY_METHODS",
    "DEFAULT_METHODS",
    "STREAMS",
    "DEFAULT_NOISE",
    "LABELS",
    "ExperimentConfig",
    "ExperimentConfigError",
]


class ExperimentConfigError(SkillError, ValueError):
    """Settings that cannot be run together (the message says which)."""


#: Each method told phrases, by name, and the search it runs: an AdverbSearch update, the
#: posterior search, or the oracle (the floor, which knows the simulated person).
ADVERB_METHODS = {
    "asg": "asg",
    "asg-halving": "halving",
    "asg-projected": "projected",
    "asg-posterior": "posterior",
    "oracle": "oracle",
    "asg-quantities": "asg",
}
FLOOR = "oracle"
QUANTITY_METHODS = frozenset({"asg-quantities"})
"""Methods whose simulated person says quantities ("4 cm to the right") instead of degree
words (the task's ``make_measuring_labeller``); the search steps by each amount."""
REWARD_METHODS = ("pi2cma", "cmaes", "cem", "bo")
"""The methods told costs, not phrases."""
METHODS = tuple(ADVERB_METHODS) + REWARD_METHODS
"""Every method, by name, in the order of the table."""
DEFAULT_METHODS = tuple(m for m in METHODS if m not in QUANTITY_METHODS)
"""What an experiment runs when no methods are named (``--quantities`` adds the rest)."""
# The spawn key of each method's random streams, fixed so that adding a method changes no
# other method's numbers.
STREAMS = {
    "asg": 0,
    "asg-halving": 1,
    "asg-projected": 2,
    "pi2cma": 3,
    "cmaes": 4,
    "cem": 5,
    "asg-posterior": 6,
    "bo": 7,
    "oracle": 8,
    "asg-quantities": 9,
}
DEFAULT_NOISE = (0.0, 0.1, 0.2, 0.3)
"""The label noise levels an experiment runs unless told otherwise."""
LABELS = {
    "asg": "ASG (paper's update)",
    "asg-halving": "ASG, halving on sign flips",
    "asg-projected": "ASG, halving + projection",
    "asg-posterior": "ASG, posterior over τ*",
    "oracle": "oracle (knows the person)",
    "asg-quantities": "ASG with quantities",
    "pi2cma": "PI²-CMA",
    "cmaes": "CMA-ES",
    "cem": "CEM",
    "bo": "Bayesian optimisation",
}
"""Each method's name in the table and the plots."""


@dataclass(frozen=True)
class ExperimentConfig:
    """What to run. ``trials`` and ``regressor`` None mean the Task's defaults; ``pairs`` the
    numbers of labelled pairs each trial's adverb methods are trained on (the first for the
    table, every one for the labels-needed figure; empty means the Task's own number).
    ``jobs``, ``backend`` (``"local"`` or ``"dask"``) and ``scheduler`` say where the trials
    run (:mod:`adverbs.skills.runtime.parallel`), which never changes the numbers."""

    task: str
    trials: int | None = None
    seed: int = 0
    regressor: str | None = None
    noise: tuple[float, ...] = DEFAULT_NOISE
    methods: tuple[str, ...] = DEFAULT_METHODS
    jobs: int = 1
    labels: str | None = None
    model: str | None = None
    keep_traces: bool = True
    backend: str = "local"
    scheduler: str | None = None
    pairs: tuple[int, ...] = ()
