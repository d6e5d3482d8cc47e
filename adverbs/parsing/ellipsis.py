"""A degree word with nothing to modify takes the last step: "a bit more", "less", "again".

After a step, people say how the next one should compare with it and leave out the direction:
"a bit more", "much less", "a little", "again", "4 cm more". Such a phrase has no reading of its
own (a degree word needs an adverb); it is read with the *elided step*, a token standing for
the previous correction, put where the direction is missing:

- after a degree word, comparative or flip that ends the phrase or comes before a coordinator,
  a contrast word or a repair marker ("a bit more", "less, and a bit higher");
- before a degree word that follows no direction ("again", "once more, but higher").

The meaning of the elided step compares with the last one
(:class:`~adverbs.language.meanings.LastStep`). The rule is tried only when the phrase does not
parse as it is, so it never changes a phrase that has a reading; without a last step the phrase is
refused (:class:`~adverbs.errors.MissingContextError`) at the degree word that needed one.
"""

from __future__ import annotations

from adverbs.grammar.lexicon import Entry, is_scale_category
from adverbs.language.categories import BACKWARD, FORWARD, Functor, is_adverb
from adverbs.language.meanings import ELIDED
from adverbs.parsing.tokens import COMMA, CONTRASTING, COORDINATOR, ENTRY, MARKERS, VERB, Token

__all__ = ["ELIDED_TEXT", "StepTokens"]

ELIDED_TEXT = "(the last step)"
JOINERS = (COMMA, COORDINATOR, CONTRASTING, *MARKERS)


def _looks(category, slash: str) -> bool:
    return (
        isinstance(category, Functor)
        and category.slash == slash
        and is_scale_category(category)
        and is_adverb(category.argument)
    )


def wants_after(token: Token) -> bool:
    """Whether the token is a degree word (or flip) that looks for an adverb after it (a frame,
    which may also read as "too", is none)."""
    categories = token.categories
    return all(isinstance(c, Functor) for c in categories) and any(
        _looks(c, FORWARD) for c in categories
    )


def wants_before(token: Token) -> bool:
    """Whether the token only takes an adverb before it ("again", "by a lot")."""
    categories = token.categories
    return bool(categories) and all(_looks(c, BACKWARD) for c in categories)


class StepTokens:
    """Makes the tokens of the elided step for a grammar.

    ``categories`` are the categories the step may take (an adverb and, when the grammar has
    the class, a positive form, so that "less" can flip it); ``payload_of`` gives its payload.
    """

    def __init__(self, categories, payload_of) -> None:
        self.entries = tuple(
            Entry((ELIDED_TEXT,), category, ELIDED, ("<elided>", 0), "context", 0)
            for category in categories
        )
        self.payload = payload_of(self.entries)

    def token(self, column: int) -> Token:
        return Token(ELIDED_TEXT, column, ENTRY, self.entries, payload=self.payload)

    def inserted(self, tokens, text: str) -> tuple[list[Token], tuple[int, str, int]] | None:
        """``tokens`` with the elided step put in wherever a direction is missing (see the
        module docstring), and the column, words and token index of the first degree words
        that needed it; ``None`` when none does."""
        out: list[Token] = []
        needing = None
        count = len(tokens)
        for index, token in enumerate(tokens):
            before = out[-1].role if out else None
            if wants_before(token) and (before is None or before in JOINERS or before == VERB):
                out.append(self.token(token.column))
                needing = needing or (token.column, token.text, index)
            out.append(token)
            following = tokens[index + 1].role if index + 1 < count else None
            if wants_after(token) and (following is None or following in JOINERS):
                end = min(token.column + len(token.text), max(len(text), 1))
                out.append(self.token(end))
                first = index
                while first > 0 and wants_after(tokens[first - 1]):
                    first -= 1
                start = tokens[first].column
                words = text[start - 1 : token.column - 1 + len(token.text)]
                needing = needing or (start, words, index)
        return (out, needing) if needing is not None else None
