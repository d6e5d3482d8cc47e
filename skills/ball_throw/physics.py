"""The ball's flight: a point mass launched from the origin under gravity towards a wall.

The ball leaves the origin at time 0 with velocity ``(v_x, v_y)``; gravity ``g`` pulls it down
and nothing else acts on it, so ``x(t) = v_x t`` and ``y(t) = v_y t - g t² / 2``. The wall is
the vertical line ``x = wall``; the ball meets it at ``t_hit = wall / v_x`` and height
``y(t_hit)``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from adverbs.skills.core.errors import SkillError

GRAVITY = 10.0
WALL_DISTANCE = 1.0


class NoImpactError(SkillError, ValueError):
    """The ball never reaches the wall (it is not thrown towards it)."""


@dataclass(frozen=True)
class Impact:
    """Where and when the ball meets the wall."""

    time: float
    height: float


def position(velocity: ArrayLike, t: ArrayLike, gravity: float = GRAVITY) -> np.ndarray:
    """The ball's position at times ``t``: shape ``t.shape + (2,)``."""
    vx, vy = np.asarray(velocity, dtype=float)
    t = np.asarray(t, dtype=float)
    return np.stack([vx * t, vy * t - 0.5 * gravity * t**2], axis=-1)


def impact(velocity: np.ndarray, gravity: float = GRAVITY, wall: float = WALL_DISTANCE) -> Impact:
    """Fly the ball launched with ``velocity = (v_x, v_y)`` until it meets the wall.

    The horizontal motion is uniform, so the flight lasts ``wall / v_x``; the height at that
    moment comes from the position along the flight, not from any task parameter.
    """
    vx, vy = (float(v) for v in np.asarray(velocity, dtype=float))
    if not (np.isfinite(vx) and np.isfinite(vy)):
        raise NoImpactError(f"launch velocity must be finite, got ({vx}, {vy})")
    if vx <= 0.0:
        raise NoImpactError(f"the ball must move towards the wall (v_x > 0), got v_x = {vx:g}")
    t_hit = wall / vx
    x, y = position((vx, vy), t_hit, gravity)
    return Impact(time=t_hit, height=float(y))


def trajectory(
    velocity: np.ndarray, samples: int = 50, gravity: float = GRAVITY, wall: float = WALL_DISTANCE
) -> np.ndarray:
    """``samples`` points of the flight from the launch to the wall, shape ``(samples, 2)``."""
    hit = impact(velocity, gravity, wall)
    return position(velocity, np.linspace(0.0, hit.time, samples), gravity)
