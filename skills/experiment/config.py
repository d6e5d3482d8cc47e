"""What an experiment runs: the methods it compares and its settings."""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["ADVERB_METHODS", "REWARD_METHODS", "METHODS", "DEFAULT_NOISE", "LABELS",
           "ExperimentConfig"]

# Each adverb method by name, and the AdverbSearch update it runs.
ADVERB_METHODS = {"asg": "asg", "asg-halving": "halving", "asg-projected": "projected"}
REWARD_METHODS = ("pi2cma", "cmaes", "cem")
METHODS = tuple(ADVERB_METHODS) + REWARD_METHODS
DEFAULT_NOISE = (0.0, 0.1, 0.2, 0.3)
LABELS = {
    "asg": "ASG (paper's update)",
    "asg-halving": "ASG, halving on sign flips",
    "asg-projected": "ASG, halving + projection",
    "pi2cma": "PI²-CMA",
    "cmaes": "CMA-ES",
    "cem": "CEM",
}


@dataclass(frozen=True)
class ExperimentConfig:
    """What to run. ``trials`` and ``regressor`` None mean the Task's defaults."""

    task: str
    trials: int | None = None
    seed: int = 0
    regressor: str | None = None
    noise: tuple[float, ...] = DEFAULT_NOISE
    methods: tuple[str, ...] = METHODS
    jobs: int = 1
    labels: str | None = None
    model: str | None = None
    keep_traces: bool = True

