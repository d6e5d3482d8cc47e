"""scikit-learn's own estimator checks on the adverb-skill grounding.

Every named regressor but the MLP runs by default (about 15 s together). The named MLP fits up
to 3000 L-BFGS iterations in each of some fifty checks (over a minute), so it runs with
``ADVERBS_SLOW_CHECKS=1``; by default a small MLP given as an estimator stands in for it, which
exercises the same single- and multi-output paths of the wrapper.
"""

import os

from sklearn.neural_network import MLPRegressor
from sklearn.utils.estimator_checks import parametrize_with_checks

from adverbs.grounding.estimator import AdverbGrounding

SLOW = os.environ.get("ADVERBS_SLOW_CHECKS") == "1"

ESTIMATORS = [AdverbGrounding(name, random_state=0) for name in ("linear", "knn", "svr", "gp")]
ESTIMATORS.append(
    AdverbGrounding(
        MLPRegressor(hidden_layer_sizes=(10,), solver="lbfgs", max_iter=200, random_state=0),
        random_state=0,
    )
)
if SLOW:
    ESTIMATORS.append(AdverbGrounding("mlp", random_state=0))


@parametrize_with_checks(ESTIMATORS)
def test_scikit_learn_estimator_checks(estimator, check):
    check(estimator)
