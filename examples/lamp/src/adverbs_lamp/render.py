"""The lamp's pictures: the glow a person sees, and the light in the task-space plane.

:class:`LampRenderer` follows the renderer protocol of :class:`adverbs.skills.core.Renderer`:
``execution`` and ``pair`` draw what ``adverbs teach`` and ``adverbs label`` show, ``describe``
and ``describe_target`` put a light into words, and ``plots`` adds the lamp's own figure to an
experiment's (the shown trial's adverb search, each execution drawn in the colour of its light).
Figures are written through :func:`adverbs.skills.runtime.plotting.save_png`, whole or not at all.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from adverbs.skills.runtime.plotting import new_figure, save_png
from adverbs_lamp.skill import TASK_SPACE

DPI = 80


def kelvin_to_rgb(kelvin: float) -> tuple[float, float, float]:
    """The colour of black-body light at ``kelvin`` as RGB in [0, 1] (a curve fitted to the
    Planckian locus, good to a few per cent between 1000 K and 40000 K)."""
    t = kelvin / 100.0
    red = 255.0 if t <= 66 else 329.698727446 * (t - 60) ** -0.1332047592
    green = (
        99.4708025861 * math.log(t) - 161.1195681661
        if t <= 66
        else 288.1221695283 * (t - 60) ** -0.0755148492
    )
    blue = (
        255.0
        if t >= 66
        else (0.0 if t <= 19 else 138.5177312231 * math.log(t - 10) - 305.0447927307)
    )
    return tuple(min(max(c / 255.0, 0.0), 1.0) for c in (red, green, blue))


def _words(light: Sequence[float]) -> str:
    lux, kelvin = (float(v) for v in light[:2])
    tone = "warm" if kelvin < 3500 else "neutral" if kelvin < 5000 else "cool"
    return f"{lux:.0f} lux at {kelvin:.0f} K ({tone} white)"


def _glow(ax, light: Sequence[float], title: str) -> None:
    lux, kelvin = (float(v) for v in light[:2])
    ax.set_facecolor("black")
    strength = min(max(lux / TASK_SPACE.high[0], 0.05), 1.0)
    for radius, alpha in ((1.0, 0.15), (0.7, 0.35), (0.45, 0.9)):
        ax.add_patch(
            _circle(radius * (0.4 + 0.6 * strength), kelvin_to_rgb(kelvin), alpha * strength)
        )
    ax.set_xlim(-1.1, 1.1)
    ax.set_ylim(-1.1, 1.1)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    ax.set_title(f"{title}\n{_words(light)}", fontsize=9)


def _circle(radius, colour, alpha):
    from matplotlib.patches import Circle

    return Circle((0, 0), radius, color=colour, alpha=alpha, linewidth=0)


def _plane(ax, lights, colours, labels, target=None) -> None:
    for light, colour, label in zip(lights, colours, labels):
        ax.plot(
            [light[1]],
            [light[0]],
            marker="o",
            markersize=11,
            color=colour,
            markeredgecolor="black",
            linestyle="none",
            label=label,
        )
    if target is not None:
        ax.plot(
            [target[1]],
            [target[0]],
            marker="*",
            markersize=16,
            color="red",
            linestyle="none",
            label="target",
        )
    ax.set_xlim(TASK_SPACE.high[1] + 200, TASK_SPACE.low[1] - 200)  # warmer to the right
    ax.set_ylim(0, TASK_SPACE.high[0] * 1.15)
    ax.set_xlabel("colour temperature (K)   ← cooler · warmer →")
    ax.set_ylabel("brightness (lux)   ↑ brighter")
    ax.legend(fontsize=7, loc="lower left")


class LampRenderer:
    """The lamp's pictures and words (the :class:`adverbs.skills.core.Renderer` protocol)."""

    def execution(self, outcome, target, path, title=None) -> Path:
        fig = new_figure((7.5, 3.4))
        glow, plane = fig.subplots(1, 2)
        _glow(glow, outcome.result, title or "this light")
        _plane(plane, [outcome.result], [kelvin_to_rgb(outcome.result[1])], ["this light"], target)
        fig.tight_layout()
        return save_png(fig, path, DPI)

    def pair(self, first, second, path, title=None) -> Path:
        fig = new_figure((7.5, 3.4))
        left, right = fig.subplots(1, 2)
        _glow(left, first.result, "first")
        _glow(right, second.result, "second")
        fig.suptitle(title or "How does the SECOND light differ from the FIRST?", fontsize=10)
        fig.tight_layout()
        return save_png(fig, path, DPI)

    def describe(self, outcome) -> str:
        return _words(outcome.result)

    def describe_target(self, target) -> str:
        return _words(target)

    def plots(self, results: dict, out_dir) -> list[Path]:
        """The shown trial's first adverb search, one dot per execution in its light's colour."""
        from adverbs_lamp.skill import LampSkill

        shown = int(results.get("shown_trial") or 0)
        trial = results["per_trial"][shown]
        runs = (trial.get("adverb") or [{}])[0]
        name = next((m for m, run in runs.items() if "taus" in run), None)
        if name is None:
            return []
        run = runs[name]
        # the lights the search saw, kept in the results (or replayed: the skill is exact)
        lights = run.get("results") or [LampSkill().execute(tau).result for tau in run["taus"]]
        fig = new_figure((5.5, 4.2))
        ax = fig.subplots()
        path_k = [light[1] for light in lights]
        path_l = [light[0] for light in lights]
        ax.plot(path_k, path_l, color="grey", linewidth=1, zorder=1)
        _plane(
            ax,
            lights,
            [kelvin_to_rgb(k) for k in path_k],
            ["executions, in order"] + [None] * (len(lights) - 1),
            np.asarray(trial["target"]),
        )
        for index, (kelvin, lux) in enumerate(zip(path_k, path_l)):
            ax.annotate(
                str(index), (kelvin, lux), textcoords="offset points", xytext=(7, 5), fontsize=8
            )
        ax.set_title(
            f"trial {shown}, {name}: {len(lights) - 1} execution(s) after the first", fontsize=10
        )
        fig.tight_layout()
        return [save_png(fig, Path(out_dir) / "lamp_search.png", DPI)]
