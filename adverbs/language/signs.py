"""Combinators on signs ``(category, meaning)``: a category rule and its semantic function
together, as a CCG text states them.

The parsers combine categories and meanings through :mod:`adverbs.language.combinators`; these
serve whoever composes signs by hand, as the tests of the algebra do: ``forward((little_category,
Scale(1, 2)), (adverb, higher))`` is the sign of "a little higher", and ``None`` says that the
categories do not combine.
"""

from __future__ import annotations

from adverbs.language import categories
from adverbs.language.semantics import backward_application, coordination, forward_application

__all__ = ["forward", "backward", "coordinate"]


def forward(left, right):
    """Forward application on signs ``(category, meaning)``."""
    category = categories.forward(left[0], right[0])
    return None if category is None else (category, forward_application(left[1], right[1]))


def backward(left, right):
    """Backward application on signs ``(category, meaning)``."""
    category = categories.backward(left[0], right[0])
    return None if category is None else (category, backward_application(left[1], right[1]))


def coordinate(left, conj, right, coordinable):
    """Coordination on signs: ``left`` and ``right`` joined by the coordinator sign ``conj``."""
    if conj[0] != categories.CONJ:
        return None
    category = categories.coordinate(left[0], right[0], coordinable)
    if category is None:
        return None
    restating = getattr(conj[1], "restates", False)
    return category, coordination(
        left[1], right[1], category.feature == categories.MIXED, restating
    )
