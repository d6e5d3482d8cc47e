r"""The combinators of the language, each with its symbol, name, category function and meaning.

This list is the one place a rule is defined; the parse table (:mod:`adverbs.parsing.table`), the
reference chart parser (:mod:`adverbs.parsing.reference`) and the derivation printers read it::

    symbol  name                  categories                      meaning
    >       forward application   X/Y  Y  =>  X                   fn(arg)
    <       backward application  Y  X\Y  =>  X                   fn(arg)
    <Φ>     coordination          X  conj  X  =>  X[conj]         the sum (or a restatement)
    <¬>     contrast              X  contrast  Y  =>  X[m]        X, when Y is its opposite
    <F>     framing               frame  X[d]  =>  S[d]           X
    <R>     repair                X  repair  Y  =>  X[conj]       X with Y on the axes Y names
    <N>     negation              contrast  X  =>  X[n]           not X (no displacement)
    <¬Φ>    negated contrast      X[n]  conj  Y  =>  Y[m]         Y, when X is its opposite

A combinator's ``categories`` function takes the children's categories (and the grammar's
coordinable categories) and returns the result category or ``None``; its ``meaning`` function
takes the children's meanings and the result category and returns the result's meaning, or
raises :class:`~adverbs.language.semantics.MeaningError`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from adverbs.language import categories, meanings, semantics
from adverbs.language.categories import CONJ, MIXED, REPAIR
from adverbs.language.categories import CONTRAST as CONTRAST_WORD
from adverbs.language.categories import FRAME as FRAME_WORD


@dataclass(frozen=True)
class Combinator:
    """One rule of the grammar.

    Attributes
    ----------
    symbol : str
        How derivations print it (``>``, ``<``, ``<Φ>``, ``<¬>``, ``<F>``, ``<R>``, ...).
    name : str
    arity : int
        The number of children.
    categories : callable
        ``categories(children, coordinable) -> Category | None``.
    meaning : callable
        ``meaning(child_meanings, result_category) -> meaning``.
    """

    symbol: str
    name: str
    arity: int
    categories: Callable
    meaning: Callable


def _coordination_category(children, coordinable):
    left, middle, right = children
    return categories.coordinate(left, right, coordinable) if middle == CONJ else None


def _contrast_category(children, coordinable):
    left, middle, right = children
    if middle != CONTRAST_WORD:
        return None
    return categories.contrast(left, right, coordinable) or categories.contrast_degree(
        left, right, coordinable
    )


def _repair_category(children, coordinable):
    left, middle, right = children
    return categories.repair(left, right, coordinable) if middle == REPAIR else None


def _negated_contrast_category(children, coordinable):
    left, middle, right = children
    return categories.negated_contrast(left, right, coordinable) if middle == CONJ else None


FORWARD = Combinator(
    ">",
    "forward application",
    2,
    lambda children, coordinable: categories.forward(*children),
    lambda meanings_, result: semantics.forward_application(*meanings_),
)
BACKWARD = Combinator(
    "<",
    "backward application",
    2,
    lambda children, coordinable: categories.backward(*children),
    lambda meanings_, result: semantics.backward_application(*meanings_),
)
COORDINATION = Combinator(
    "<Φ>",
    "coordination",
    3,
    _coordination_category,
    lambda meanings_, result: semantics.coordination(
        meanings_[0],
        meanings_[2],
        result.feature == MIXED,
        getattr(meanings_[1], "restates", False),
    ),
)
CONTRAST = Combinator(
    "<¬>",
    "contrast",
    3,
    _contrast_category,
    lambda meanings_, result: semantics.contrast(meanings_[0], meanings_[2]),
)
FRAMING = Combinator(
    "<F>",
    "framing",
    2,
    lambda children, coordinable: (
        categories.frame(children[1]) if children[0] == FRAME_WORD else None
    ),
    lambda meanings_, result: semantics.framing(*meanings_),
)
REPAIRING = Combinator(
    "<R>", "repair", 3, _repair_category, lambda meanings_, result: meanings.repair(*meanings_)
)
NEGATION = Combinator(
    "<N>",
    "negation",
    2,
    lambda children, coordinable: (
        categories.negation(children[1], coordinable) if children[0] == CONTRAST_WORD else None
    ),
    lambda meanings_, result: meanings.negation(*meanings_),
)
NEGATED_CONTRAST = Combinator(
    "<¬Φ>",
    "negated contrast",
    3,
    _negated_contrast_category,
    lambda meanings_, result: meanings.negated_contrast(*meanings_),
)

COMBINATORS: tuple[Combinator, ...] = (
    FORWARD,
    BACKWARD,
    COORDINATION,
    CONTRAST,
    FRAMING,
    REPAIRING,
    NEGATION,
    NEGATED_CONTRAST,
)
"""Every rule of the language, in the order the parse table lists their productions."""

BY_SYMBOL = {combinator.symbol: combinator for combinator in COMBINATORS}
