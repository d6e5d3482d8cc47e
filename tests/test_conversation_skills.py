"""What the skills make of a conversation: amounts step the paper's update along the task's
coordinates, simulated people say quantities with a person's error, the search loop and the
experiment hand each phrase its context."""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest

from adverbs import Utterance, load_grammar
from adverbs.skills.ball_throw.labeller import BallThrowLabeller
from adverbs.skills.ball_throw.task import make_task
from adverbs.skills.core.measures import (
    AxisCoordinateError,
    axis_coordinates,
    measured_displacement,
)
from adverbs.skills.core.search import run_search
from adverbs.skills.fetch_slide.labeller import CrowdWorker
from adverbs.skills.labels.quantities import round_nicely
from adverbs.skills.searchers.adverb import AdverbSearch

BALL = load_grammar("ball-throw")
FETCH = load_grammar("fetch-slide")


class FixedStep:
    """A grounding that answers every phrase vector ``l`` with ``l * unit``."""

    low, high = (1.0, -15.0), (4.0, 15.0)

    def __init__(self, unit):
        self.unit = np.asarray(unit, dtype=float)

    def step(self, tau, vector):
        return np.asarray(vector, dtype=float) * self.unit

    def predict(self, X, clip=False):
        X = np.asarray(X, dtype=float)
        return np.array([self.step(row[:2], row[2:]) for row in X])


def test_the_tasks_map_their_measured_axes_onto_their_coordinates():
    task = make_task()
    assert axis_coordinates(task, BALL) == ((0, -1.0), (1, 1.0))
    assert measured_displacement((Fraction(1, 4), None), ((0, -1.0), (1, 1.0))) == {0: -0.25}
    from adverbs.skills.fetch_slide.task import make_task as make_fetch

    assert axis_coordinates(make_fetch(), FETCH) == ((0, 1.0), (1, -1.0))


def test_a_task_map_naming_what_does_not_exist_is_refused():
    from dataclasses import replace

    task = make_task()
    with pytest.raises(AxisCoordinateError, match="depth"):
        axis_coordinates(replace(task, axis_coordinates={"depth": ("t_goal", 1.0)}), BALL)
    with pytest.raises(AxisCoordinateError, match="'when'"):
        axis_coordinates(replace(task, axis_coordinates={"speed": ("when", 1.0)}), BALL)
    assert axis_coordinates(replace(task, axis_coordinates={}), BALL) == (None, None)


@pytest.mark.parametrize("update", ["asg", "halving", "projected"])
def test_an_amount_steps_by_itself_and_the_grounding_steps_the_rest(update):
    coordinates = axis_coordinates(make_task(), BALL)
    tau = np.array([2.5, 0.0])
    search = AdverbSearch(FixedStep([0.3, 3.0]), BALL, tau, update, coordinates=coordinates)
    search.tell(tau[None, :], ["a quarter of a second sooner and a bit higher"])
    assert search.mean[0] == pytest.approx(2.25)
    assert search.mean[1] == pytest.approx(0.0 + 3.0 * (1 / 3))
    alone = AdverbSearch(FixedStep([0.3, 3.0]), BALL, tau, update)
    alone.tell(tau[None, :], ["a quarter of a second sooner and a bit higher"])
    assert alone.mean[0] == pytest.approx(2.5 + 0.3 * (2 / 3))


def test_an_amount_stays_inside_the_task_space():
    coordinates = axis_coordinates(make_task(), BALL)
    tau = np.array([1.2, 0.0])
    search = AdverbSearch(FixedStep([0.3, 3.0]), BALL, tau, "asg", coordinates=coordinates)
    search.tell(tau[None, :], ["a second sooner"])
    assert search.mean[0] == pytest.approx(1.0)


def test_a_phrase_searcher_is_told_each_phrase_after_the_last_one():
    task = make_task()

    class Repeating:
        said = iter(["a lot higher", "half way back", None, "once more"])

        def describe(self, first, second):
            return next(self.said)

    class Listening(AdverbSearch):
        heard: list = []

        def tell(self, taus, feedback):
            if feedback[0] is not None:
                self.heard.append(BALL.parse(feedback[0]).raw)
            super().tell(taus, feedback)

    search = Listening(FixedStep([0.0, 0.1]), BALL, [2.0, 0.0])
    result = run_search(
        search, task.make_skill(), np.array([2.0, 14.0]), task.error, task.converged,
        Repeating(), max_corrections=4,
    )  # fmt: skip
    assert result.phrases == ["a lot higher", "half way back", None, "once more"]
    assert Listening.heard == [(0, 3), (0, Fraction(-3, 2)), (0, Fraction(-3, 2))]


def test_round_numbers_are_what_people_say():
    assert [round_nicely(v) for v in (0.037, 12, 1.3, 0.27, 7.3, 0.004)] == [
        Fraction(7, 200), 10, Fraction(3, 2), Fraction(1, 4), Fraction(15, 2), Fraction(1, 250),
    ]  # fmt: skip


@pytest.mark.parametrize("seed", range(5))
def test_a_person_who_says_quantities_is_off_by_about_their_estimation_error(seed):
    rng = np.random.default_rng(seed)
    person = CrowdWorker(FETCH, quantities=True, rng=rng)
    first = np.array([1.30, 0.70])
    errors = []
    for _ in range(60):
        second = first + rng.uniform(-0.25, 0.25, size=2)
        phrase = person.describe(first, second)
        if phrase is None:
            continue
        reading = FETCH.parse(phrase)
        seen = np.array([second[0] - first[0], first[1] - second[1]])  # up, right
        for axis, amount in enumerate(reading.amounts):
            if amount is not None:
                assert np.sign(float(amount)) == np.sign(seen[axis])
                errors.append(abs(float(amount) - seen[axis]) / abs(seen[axis]))
    assert errors and 0.04 < float(np.median(errors)) < 0.25


def test_a_noiseless_thrower_says_the_rounded_truth():
    person = BallThrowLabeller(BALL, quantities=True, estimation=0.0)
    phrase = person.describe([2.0, 0.0], [2.5, -8.0])
    assert phrase == "0.5 seconds later and 8 metres lower"
    assert BALL.parse(phrase).amounts == (Fraction(-1, 2), Fraction(-8))
    assert person.describe([2.0, 0.0], [2.01, 0.1]) is None
    with pytest.raises(ValueError, match="estimation"):
        BallThrowLabeller(BALL, quantities=True, estimation=-1)


def test_the_experiment_runs_a_person_who_says_quantities_when_asked(tmp_path):
    from adverbs.skills.experiment import DEFAULT_METHODS, ExperimentConfig, run_experiment

    assert "asg-quantities" not in DEFAULT_METHODS
    config = ExperimentConfig(
        task="ball-throw", trials=2, methods=("asg", "asg-quantities"), noise=(0.0,)
    )
    results = run_experiment(config, progress=None)
    runs = results["per_trial"][0]["adverb"][0]
    said = [p for p in runs["asg-quantities"]["phrases"] if p]
    assert said and all(BALL.parse(p).amounts != (None, None) for p in said)
    assert not any(BALL.parse(p).amounts != (None, None) for p in runs["asg"]["phrases"] if p)


def test_a_task_without_a_person_who_says_quantities_refuses_the_row(monkeypatch):
    from dataclasses import replace

    from adverbs.skills.experiment import ExperimentConfig, run_experiment
    from adverbs.skills.experiment import run as run_module
    from adverbs.skills.experiment.config import ExperimentConfigError

    mute = replace(make_task(), make_measuring_labeller=None)
    monkeypatch.setattr(run_module, "adopt", lambda source: mute)
    with pytest.raises(ExperimentConfigError, match="says quantities"):
        run_experiment(
            ExperimentConfig(task="ball-throw", trials=1, methods=("asg-quantities",)),
            progress=None,
        )


def test_an_utterance_is_text_and_pickles_with_what_it_was_said_after():
    import pickle

    said = Utterance("once more", previous=Utterance("a bit higher"))
    assert said == "once more" and isinstance(said, str)
    again = pickle.loads(pickle.dumps(said))
    assert again == "once more" and again.previous == "a bit higher"
    assert BALL.parse(again).raw == (0, 1)
