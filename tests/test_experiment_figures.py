"""The paper's figures as a reader needs them: a representative trial with its phrases, a
labelled convergence line, legends beside the data, the noise figure only when noise varied,
and "worth N reward samples" only where both searches converged."""

from __future__ import annotations

import json

import numpy as np
import pytest

from adverbs.cli.main import main
from adverbs.skills.experiment import (
    ExperimentConfig,
    figures,
    format_table,
    plot_results,
    run_experiment,
)
from adverbs.skills.experiment.figures import corrections, representative_trial


@pytest.fixture(scope="module")
def results():
    config = ExperimentConfig(
        task="ball-throw",
        trials=12,
        seed=0,
        noise=(0.0,),
        methods=("asg", "asg-projected", "pi2cma"),
    )
    return run_experiment(config, progress=None)


@pytest.fixture
def drawn(monkeypatch):
    """The figures plot_results draws, by file name."""
    kept = {}
    original = figures.save_png

    def keep(fig, path, dpi):
        kept[path.name] = fig
        return original(fig, path, dpi)

    monkeypatch.setattr(figures, "save_png", keep)
    return kept


def _legends_clear_of_the_data(fig):
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    FigureCanvasAgg(fig).draw()  # laid out again at the figure's own dpi
    assert fig.legends, "no legend beside the data"
    for legend in fig.legends:
        box = legend.get_window_extent()
        for ax in fig.axes:
            if ax.get_label() == "<colorbar>":
                continue
            assert not box.overlaps(ax.get_window_extent()), ax.get_title()


def test_the_search_figure_shows_a_trial_with_at_least_three_corrections(results, tmp_path, drawn):
    shown = representative_trial(results)
    run = results["per_trial"][shown]["adverb"][0]["asg"]
    assert run["converged"] and corrections(run) >= 3
    # as few corrections as possible among the converged trials with three or more
    counts = [
        corrections(t["adverb"][0]["asg"])
        for t in results["per_trial"]
        if t["adverb"][0]["asg"]["converged"]
    ]
    assert corrections(run) == min(c for c in counts if c >= 3)
    assert "search.png" in [p.name for p in plot_results(results, tmp_path)]
    fig = drawn["search.png"]
    ax = fig.axes[0]
    written = " ".join(text.get_text() for text in ax.texts)
    for i, phrase in enumerate(run["phrases"]):
        assert f"{i}→{i + 1}: “{phrase}”" in written
    assert f"trial {shown}" in ax.get_title()
    _legends_clear_of_the_data(fig)


def test_show_trial_chooses_the_trial_and_a_trial_that_does_not_exist_is_refused(tmp_path, capsys):
    out = tmp_path / "run"
    assert (
        main(
            [
                "experiment",
                "ball-throw",
                "--trials",
                "3",
                "--noise",
                "0",
                "--methods",
                "asg",
                "--show-trial",
                "2",
                "--out",
                str(out),
            ]
        )
        == 0
    )
    assert json.loads((out / "results.json").read_text())["shown_trial"] == 2
    capsys.readouterr()
    assert (
        main(
            [
                "experiment",
                "ball-throw",
                "--trials",
                "3",
                "--show-trial",
                "3",
                "--out",
                str(tmp_path / "other"),
            ]
        )
        == 2
    )
    assert (
        "--show-trial: there is no trial 3: the experiment runs 3 trials, numbered 0 to 2"
        in capsys.readouterr().err
    )
    assert not (tmp_path / "other" / "results.json").exists()


def test_the_error_curves_label_their_convergence_line_and_keep_the_legend_off_the_curves(
    results, tmp_path, drawn
):
    plot_results(results, tmp_path)
    fig = drawn["error_curves.png"]
    error_axes = fig.axes[0]
    line = next(ln for ln in error_axes.lines if ln.get_linestyle() == "--")
    level = line.get_ydata()[0]
    label = next(t for t in error_axes.texts if "converged" in t.get_text())
    assert f"{level:.3g}" in label.get_text()
    assert label.xy[1] == level  # written at the line's height, beside the axes
    _legends_clear_of_the_data(fig)
    assert label.get_window_extent().x0 >= error_axes.get_window_extent().x1
    _legends_clear_of_the_data(fig)


def test_the_noise_figure_is_drawn_only_when_noise_varied(results, tmp_path, drawn):
    assert "episodes_vs_noise.png" not in [p.name for p in plot_results(results, tmp_path)]
    assert not (tmp_path / "episodes_vs_noise.png").exists()
    two = run_experiment(
        ExperimentConfig(task="ball-throw", trials=3, noise=(0.0, 0.2), methods=("asg", "pi2cma")),
        progress=None,
    )
    assert "episodes_vs_noise.png" in [p.name for p in plot_results(two, tmp_path)]
    ax = drawn["episodes_vs_noise.png"].axes[0]
    for label in (ax.get_xlabel(), ax.get_ylabel()):
        assert "_" not in label and len(label.split()) >= 3, label
    _legends_clear_of_the_data(drawn["episodes_vs_noise.png"])


def _with(results, converged: dict) -> dict:
    from adverbs.skills.experiment.report import adverb_worth

    changed = json.loads(json.dumps(results))
    for name, fraction in converged.items():
        changed["methods"][name]["converged_fraction"] = fraction
    changed["adverb_worth"], changed["adverb_worth_withheld"] = adverb_worth(
        changed["methods"], list(changed["methods"])
    )
    return changed


def test_an_adverb_is_worth_reward_samples_only_when_both_searches_converged(results):
    every = format_table(_with(results, {"asg": 1.0, "asg-projected": 1.0, "pi2cma": 1.0}))
    assert "one adverb (ASG (paper's update)) is worth" in every
    assert "one adverb (ASG, halving + projection) is worth" in every
    some = format_table(_with(results, {"asg": 0.75, "asg-projected": 1.0, "pi2cma": 1.0}))
    assert "one adverb (ASG (paper's update)) is worth" not in some
    assert (
        "no adverb-worth figure with ASG (paper's update): it converged in 9 of 12 trials" in some
    )
    assert "one adverb (ASG, halving + projection) is worth" in some
    none = format_table(_with(results, {"asg": 0.0, "asg-projected": 1.0, "pi2cma": 1.0}))
    assert "converged in 0 of 12 trials" in none and "(ASG (paper's update)) is worth" not in none
    reward = format_table(_with(results, {"asg": 1.0, "asg-projected": 1.0, "pi2cma": 11 / 12}))
    assert "is worth" not in reward and "no adverb-worth figure with PI²-CMA" in reward


def test_every_trial_keeps_the_phrases_and_outcomes_of_its_adverb_searches(results):
    for trial in results["per_trial"]:
        run = trial["adverb"][0]["asg"]
        assert len(run["phrases"]) == len(run["taus"]) - 1 == len(run["results"]) - 1
        assert np.allclose(run["results"], run["taus"])  # Ball-Throw hits what it aims at
        assert "taus" in trial["reward"]["pi2cma"]
