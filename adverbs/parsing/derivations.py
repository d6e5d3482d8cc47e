"""Derivations from lark's trees: a leaf per token, a step per combinator, exact meanings.

The leaves' meanings are the lexicon's, with every reference to the last step resolved against
the context (:func:`adverbs.language.meanings.resolve`); each step applies its combinator's
meaning to its children's. A meaning that does not hold raises
:class:`~adverbs.language.semantics.MeaningError` with the column of the child it blames.
"""

from __future__ import annotations

from lark import Transformer

from adverbs.language.derivation import Leaf, Step
from adverbs.language.meanings import Previous, resolve
from adverbs.language.semantics import CONTEXT, MeaningError

__all__ = ["DerivationBuilder"]


class DerivationBuilder(Transformer):
    """Builds a derivation from lark's tree: a leaf per token, a step per combinator."""

    def __init__(self, productions, tokens, context=None):
        super().__init__(visit_tokens=True)
        self.productions, self.tokens, self.context = productions, tokens, context
        self.used = False

    def __default_token__(self, token):
        return token.start_pos

    def __default__(self, data, children, meta):
        if data == "start":
            return children[0]
        production = self.productions[int(data[1:])]
        combinator = production.combinator
        if combinator is None:
            token = self.tokens[children[0]]
            entry = next(e for e in token.entries if e.category == production.category)
            meaning = entry.meaning
            if isinstance(meaning, Previous):
                meaning = resolve(meaning, self.context)
                if meaning is None:
                    error = MeaningError(
                        f"{token.text!r} refers to the last correction, and none was given; "
                        "parse it after the last correction, or say which way to go",
                        0,
                        CONTEXT,
                    )
                    error.column = token.column
                    raise error
                self.used = self.used or self.context is not None
            return Leaf(token.text, token.column, entry.category, meaning)
        try:
            meaning = combinator.meaning(
                tuple(child.meaning for child in children), production.category
            )
        except MeaningError as error:
            if error.column is None:
                error.column = _first_column(children[max(error.child, 0)])
            raise
        return Step(combinator.symbol, production.category, meaning, tuple(children))


def _first_column(node) -> int:
    while not isinstance(node, Leaf):
        node = node.children[0]
    return node.column
