"""The adverb-skill grounding: a scikit-learn regressor from (τ, phrase vector) to δτ."""

from __future__ import annotations

import pickle
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from sklearn.base import clone
from sklearn.exceptions import NotFittedError
from sklearn.neighbors import KNeighborsRegressor

from adverbs import load_grammar
from adverbs.grounding.estimator import REGRESSORS, AdverbGrounding, GroundingError, make_regressor
from adverbs.skills.ball_throw.task import make_task
from adverbs.skills.labels.labelled import fit_grounding, generate_pairs, training_arrays


@pytest.fixture(scope="module")
def setting():
    task = make_task()
    grammar = load_grammar("ball-throw")
    pairs = generate_pairs(task, n=30, rng=np.random.default_rng(0))
    return task, grammar, pairs


@pytest.fixture(scope="module")
def fitted(setting):
    task, grammar, pairs = setting
    return fit_grounding(pairs, grammar, task.task_space, "mlp", random_state=0)


def test_a_grounding_fitted_on_30_tuples_reduces_the_error_in_most_cases(setting, fitted):
    task, grammar, _ = setting
    rng = np.random.default_rng(1)
    labeller = task.make_labeller(0.0, rng)
    skill = task.make_skill()
    better = total = 0
    for _ in range(100):
        tau, target = task.task_space.sample(rng), task.task_space.sample(rng)
        phrase = labeller.describe(skill.execute(tau).result, target)
        if phrase is None:
            continue
        moved = tau + fitted.step(tau, grammar.parse(phrase).vector)
        total += 1
        better += task.error(skill.execute(moved).result, target) < task.error(tau, target)
    assert total > 80
    assert better / total >= 0.8


@pytest.mark.parametrize("name", sorted(REGRESSORS))
def test_every_named_regressor_fits_and_keeps_tau_in_the_task_space(setting, name):
    task, grammar, pairs = setting
    grounding = fit_grounding(pairs, grammar, task.task_space, name, random_state=0)
    rng = np.random.default_rng(2)
    space = task.task_space
    corners = np.array(
        [
            [space.low[0], space.low[1]],
            [space.high[0], space.high[1]],
            [space.low[0], space.high[1]],
            [space.high[0], space.low[1]],
        ]
    )
    taus = np.vstack([corners, space.sample(rng, 40)])
    vectors = rng.choice([-1.0, -2 / 3, -1 / 3, 0.0, 1 / 3, 2 / 3, 1.0], size=(len(taus), 2))
    deltas = grounding.predict(np.hstack([taus, vectors]))
    assert deltas.shape == taus.shape
    for tau, delta in zip(taus, deltas):
        assert space.contains(tau + delta)


def test_unknown_regressor_names_the_known_ones(setting):
    task, grammar, pairs = setting
    with pytest.raises(
        GroundingError, match="unknown regressor 'forest'.*gp, knn, linear, mlp, svr"
    ):
        make_regressor("forest")
    with pytest.raises(GroundingError, match="unknown regressor"):
        fit_grounding(pairs, grammar, task.task_space, "forest")


def test_is_a_scikit_learn_estimator(setting, fitted):
    task, grammar, pairs = setting
    grounding = AdverbGrounding("svr", low=(1.0, -15.0), high=(4.0, 15.0), axes=grammar.axes)
    assert not hasattr(grounding, "model_")  # no work in __init__
    params = grounding.get_params()
    assert params["regressor"] == "svr" and params["axes"] == grammar.axes
    twin = clone(grounding)
    assert twin.get_params() == params
    X, y = training_arrays(pairs, grammar)
    np.testing.assert_allclose(twin.fit(X, y).predict(X), clone(grounding).fit(X, y).predict(X))
    copy = pickle.loads(pickle.dumps(fitted))
    np.testing.assert_array_equal(copy.predict(X), fitted.predict(X))
    assert fitted.score(X, y) > 0.5  # RegressorMixin's R²: it learnt something


def test_fit_and_predict_reject_bad_shapes(setting, fitted):
    with pytest.raises(NotFittedError, match="not fitted yet"):
        AdverbGrounding().predict(np.zeros((1, 4)))
    with pytest.raises(GroundingError, match="not fitted yet"):
        AdverbGrounding().step([2.0, 0.0], [1.0, 0.0])
    with pytest.raises(GroundingError, match="phrase columns"):
        AdverbGrounding(axes=("speed", "height")).fit(np.zeros((5, 5)), np.zeros((5, 2)))
    with pytest.raises(
        GroundingError, match="X has 3 features, but AdverbGrounding is expecting 4"
    ):
        fitted.predict(np.zeros((1, 3)))
    with pytest.raises(GroundingError, match="2 task coordinates and 2 phrase values, got 2 and 1"):
        fitted.step([2.0, 0.0], [1.0])
    with pytest.raises(GroundingError, match="finite"):
        fitted.step([2.0, np.nan], [1.0, 0.0])
    with pytest.raises(GroundingError, match="Input X contains NaN"):
        fitted.predict([[2.0, np.nan, 1.0, 0.0]])
    with pytest.raises(GroundingError, match="1 sample"):
        AdverbGrounding().fit(np.zeros((1, 4)), np.zeros((1, 2)))
    with pytest.raises(GroundingError, match="2 task coordinate\\(s\\) of y plus at least one"):
        AdverbGrounding().fit(np.zeros((5, 2)), np.zeros((5, 2)))


def test_step_is_predict_for_one_row(setting, fitted):
    task, grammar, pairs = setting
    X, _ = training_arrays(pairs, grammar)
    steps = np.array([fitted.step(row[:2], row[2:]) for row in X])
    # Equal up to rounding: BLAS may sum one row and a batch in another order.
    np.testing.assert_allclose(steps, fitted.predict(X), rtol=1e-12, atol=1e-12)


def test_a_one_dimensional_target_gives_one_dimensional_steps(setting):
    task, grammar, pairs = setting
    X, y = training_arrays(pairs, grammar)
    X1 = np.hstack([X[:, :1], X[:, 2:]])  # t_goal alone, with both phrase columns
    for name in ("svr", "mlp", "linear"):
        grounding = AdverbGrounding(name, low=(1.0,), high=(4.0,), random_state=0).fit(X1, y[:, 0])
        assert grounding.predict(X1).shape == (30,)
        assert grounding.step(X1[0, :1], X1[0, 1:]).shape == (1,)
        two_d = AdverbGrounding(name, low=(1.0,), high=(4.0,), random_state=0).fit(X1, y[:, :1])
        assert two_d.predict(X1).shape == (30, 1)
        np.testing.assert_array_equal(two_d.predict(X1)[:, 0], grounding.predict(X1))


def test_sparse_input_is_refused_with_a_clear_error(setting, fitted):
    from scipy.sparse import csr_matrix

    task, grammar, pairs = setting
    X, y = training_arrays(pairs, grammar)
    with pytest.raises(GroundingError, match="dense arrays, not sparse input.*toarray"):
        AdverbGrounding("linear").fit(csr_matrix(X), y)
    with pytest.raises(GroundingError, match="not sparse input"):
        fitted.predict(csr_matrix(X))


def test_parameters_are_kept_as_given_and_set_params_changes_the_fit(setting):
    task, grammar, pairs = setting
    X, y = training_arrays(pairs, grammar)
    grounding = AdverbGrounding("linear", axes=grammar.axes)
    assert grounding.get_params() == {
        "regressor": "linear",
        "low": None,
        "high": None,
        "axes": grammar.axes,
        "grammar": None,
        "random_state": None,
    }
    assert grounding.set_params(regressor="knn", grammar="ball-throw") is grounding
    assert grounding.get_params()["regressor"] == "knn"
    knn = grounding.fit(X, y).predict(X)
    linear = grounding.set_params(regressor="linear").fit(X, y).predict(X)
    assert not np.array_equal(knn, linear)
    with pytest.raises(ValueError, match="Invalid parameter 'alpha'"):
        grounding.set_params(alpha=1.0)


def test_predict_turns_a_regressor_failure_into_a_grounding_error(setting):
    """A regressor that stops predicting after fit (here: a nearest-neighbour model asked for
    more neighbours than it holds tuples) fails with a GroundingError, not deep inside
    scikit-learn."""
    task, grammar, pairs = setting
    X, y = training_arrays(pairs, grammar)
    grounding = AdverbGrounding("knn", axes=grammar.axes).fit(X[:5], y[:5])
    grounding.model_.regressor_[-1].n_neighbors = 6
    with pytest.raises(
        GroundingError, match="knn regressor fitted on 5 tuples cannot predict .*n_neighbors"
    ):
        grounding.step([2.0, 0.0], grammar.embed("higher"))


def test_the_language_package_does_not_import_skills(tmp_path):
    code = (
        "import sys, adverbs.grounding.estimator; "
        "sys.exit(any(m == 'adverbs.skills' or m.startswith('adverbs.skills.') "
        "for m in sys.modules))"
    )
    # Run outside the checkout, so the installed package is the one imported.
    assert subprocess.run([sys.executable, "-c", code], cwd=tmp_path).returncode == 0


def test_the_grounding_is_exported_by_the_package_but_imported_only_when_used():
    code = (
        "import sys, adverbs; assert 'sklearn' not in sys.modules; "
        "from adverbs import AdverbGrounding; "
        "from adverbs.grounding.estimator import AdverbGrounding as A; "
        "assert AdverbGrounding is A and 'AdverbGrounding' in adverbs.__all__; "
        "assert 'sklearn' in sys.modules"
    )
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    import adverbs

    with pytest.raises(AttributeError, match="no attribute 'Grounding'"):
        adverbs.Grounding  # noqa: B018


def test_the_version_is_the_installed_distribution_s():
    from importlib.metadata import version

    import adverbs

    assert adverbs.__version__ == version("adverbs")
    pyproject = Path(__file__).resolve().parents[1] / "pyproject.toml"
    assert f'version = "{adverbs.__version__}"' in pyproject.read_text()


def test_fit_refuses_fewer_tuples_than_the_nearest_neighbour_regressor_averages(setting):
    task, grammar, pairs = setting
    X, y = training_arrays(pairs, grammar)
    grounding = AdverbGrounding("knn", axes=grammar.axes)
    with pytest.raises(GroundingError, match="knn regressor .* needs at least 3 tuples; got 2"):
        grounding.fit(X[:2], y[:2])
    assert not hasattr(grounding, "model_")
    assert grounding.fit(X[:3], y[:3]).predict(X).shape == y.shape


class _FitsButCannotPredict(KNeighborsRegressor):
    """A regressor whose fit accepts data its predict then refuses."""

    def predict(self, X):
        raise ValueError("no prediction from this data")


class _CannotFit(KNeighborsRegressor):
    def fit(self, X, y):
        raise ValueError("cannot fit this data")


def test_fit_turns_a_regressor_failure_into_a_grounding_error(setting):
    task, grammar, pairs = setting
    X, y = training_arrays(pairs, grammar)
    grounding = AdverbGrounding(_FitsButCannotPredict(n_neighbors=1), axes=grammar.axes)
    with pytest.raises(
        GroundingError,
        match="_FitsButCannotPredict regressor cannot predict after fitting on 30 "
        "tuples .*no prediction from this data",
    ):
        grounding.fit(X, y)
    assert not hasattr(grounding, "model_")
    with pytest.raises(GroundingError, match="_CannotFit regressor cannot be fitted on 30 tuples"):
        AdverbGrounding(_CannotFit(n_neighbors=1)).fit(X, y)
