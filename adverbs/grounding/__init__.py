"""Adverb-skill groundings: the estimator, the regressors it wraps and the model files it is
saved to. ``AdverbGrounding`` and ``load_grounding`` are imported on first use, since the
estimator brings scikit-learn."""

from __future__ import annotations

__all__ = ["AdverbGrounding", "load_grounding"]


def __getattr__(name: str):
    if name in __all__:
        from adverbs.grounding import estimator

        return getattr(estimator, name)
    raise AttributeError(f"module 'adverbs.grounding' has no attribute {name!r}")
