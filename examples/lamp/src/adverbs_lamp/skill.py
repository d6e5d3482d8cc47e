"""The lamp, and the parameterized skill that drives it.

The lamp mixes a warm LED channel (2700 K, 600 lux at full power) and a cool one (6500 K,
700 lux). Its parameters are the two channels' PWM duty cycles θ = (d_warm, d_cool) in [0, 1];
a channel gives ``max_lux · d^2.2`` lux (LED drivers are not linear in their duty), and the mixed
light's colour temperature is the lux-weighted mean of the channels' in mired (10⁶ / K).

The skill maps a task parameter τ = (brightness, colour temperature) to duties the way many
parameterized skills do: it was calibrated exactly on a 5 × 5 grid of τ and interpolates the
duties in between. The lamp's response is not linear in the duties, so between the grid points
the light comes out off (by up to 5 % of the brightness range and 3 % of the colour
temperature's); a person's corrections make up the difference.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from adverbs.skills.core import Outcome, TaskSpace

WARM_KELVIN, COOL_KELVIN = 2700.0, 6500.0
WARM_LUX, COOL_LUX = 600.0, 700.0
GAMMA = 2.2

TASK_SPACE = TaskSpace(
    names=("brightness", "colour_temperature"),
    low=(50.0, 2900.0),
    high=(550.0, 6100.0),
    units=("lux", "K"),
)


def light(duties: Sequence[float]) -> np.ndarray:
    """What the lamp gives at duty cycles ``(d_warm, d_cool)``: ``[lux, kelvin]``."""
    warm_duty, cool_duty = np.clip(np.asarray(duties, dtype=float), 0.0, 1.0)
    warm = WARM_LUX * warm_duty**GAMMA
    cool = COOL_LUX * cool_duty**GAMMA
    lux = warm + cool
    if lux <= 0.0:
        return np.array([0.0, np.sqrt(WARM_KELVIN * COOL_KELVIN)])
    mired = (warm * 1e6 / WARM_KELVIN + cool * 1e6 / COOL_KELVIN) / lux
    return np.array([lux, 1e6 / mired])


def exact_duties(tau: Sequence[float]) -> np.ndarray:
    """The duties that give exactly ``tau`` (the calibration's measurement at one point)."""
    lux, kelvin = (float(v) for v in tau)
    warm_share = (1e6 / kelvin - 1e6 / COOL_KELVIN) / (1e6 / WARM_KELVIN - 1e6 / COOL_KELVIN)
    warm_share = min(max(warm_share, 0.0), 1.0)
    return np.array(
        [
            (warm_share * lux / WARM_LUX) ** (1 / GAMMA),
            ((1 - warm_share) * lux / COOL_LUX) ** (1 / GAMMA),
        ]
    )


class LampSkill:
    """The parameterized skill: τ → duties by bilinear interpolation over a calibrated grid."""

    task_space = TASK_SPACE

    def __init__(self, grid: int = 5) -> None:
        self._lux = np.linspace(TASK_SPACE.low[0], TASK_SPACE.high[0], grid)
        self._kelvin = np.linspace(TASK_SPACE.low[1], TASK_SPACE.high[1], grid)
        self._table = np.array(
            [[exact_duties((lux, kelvin)) for kelvin in self._kelvin] for lux in self._lux]
        )

    def parameters(self, tau: Sequence[float]) -> np.ndarray:
        """The duties the skill uses for ``tau`` (interpolated from the calibration grid)."""
        lux, kelvin = TASK_SPACE.check(tau)
        i = int(np.clip(np.searchsorted(self._lux, lux) - 1, 0, len(self._lux) - 2))
        j = int(np.clip(np.searchsorted(self._kelvin, kelvin) - 1, 0, len(self._kelvin) - 2))
        u = (lux - self._lux[i]) / (self._lux[i + 1] - self._lux[i])
        v = (kelvin - self._kelvin[j]) / (self._kelvin[j + 1] - self._kelvin[j])
        t = self._table
        return (
            (1 - u) * (1 - v) * t[i, j]
            + u * (1 - v) * t[i + 1, j]
            + (1 - u) * v * t[i, j + 1]
            + u * v * t[i + 1, j + 1]
        )

    def execute(self, tau: Sequence[float]) -> Outcome:
        tau = TASK_SPACE.check(tau)
        duties = self.parameters(tau)
        return Outcome(tau=tau, result=light(duties), info={"duties": duties.tolist()})
