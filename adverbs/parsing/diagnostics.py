r"""Why a phrase is refused: the error, its column, what fits there, and safe suggestions.

Suggestions for an unknown word are *meaning-aware*:

- only whole entries close to what was typed (one edit for words of up to seven letters, two
  for longer ones; swapping two neighbouring letters is one edit), never a part of an entry;
- only entries with which the phrase parses, or gets further than the unknown word;
- never a word that flips the direction ("too", "less", "not as", "not"): a wrong guess there
  would reverse the meaning;
- none at all when the candidates disagree (pointing opposite ways on an axis, or degree words
  of different sizes); the message then says what kind of word fits instead.

Other refusals say what kind of word fits at the column, with a hint for the usual slips
("'a bit' goes before the direction, or after it").
"""

from __future__ import annotations

from adverbs.errors import (
    ForeignWordError,
    IncompletePhraseError,
    PhraseError,
    QuantityError,
    UnexpectedWordError,
    UnknownWordError,
    WrongSkillError,
)
from adverbs.grammar.lexicon import is_scale_category
from adverbs.language.categories import (
    BACKWARD,
    CONTRAST,
    DESCRIPTION,
    FRAME,
    POSITIVE,
    Functor,
    is_adverb,
)
from adverbs.parsing.quantities import QUANTITY
from adverbs.parsing.suggestions import agree, edit_distance, flips, kind_name
from adverbs.parsing.tagging import looks_right
from adverbs.parsing.tokens import FOREIGN, NUMBER, REFUSED, UNKNOWN

NUMBER_REASON = (
    "quantities are not part of this grammar: it declares no units; say 'a little', 'much' or "
    "nothing ('a little to the left')"
)


def _zero_quantity(token) -> int | None:
    """The column of a quantity token's number when the quantity is zero, else ``None``."""
    for entry in token.entries or ():
        if entry.kind == QUANTITY and entry.meaning.value == 0:
            return entry.meaning.columns[0] or token.column
    return None


class Diagnosis:
    """Builds the error for a refused phrase of ``grammar`` (a
    :class:`~adverbs.parsing.parser.Grammar`).
    """

    def __init__(self, grammar):
        self.grammar = grammar
        tokenizer = grammar._tokens
        self.classes = tokenizer.classes
        self.entry_words = tokenizer.entry_words
        self.refused = tokenizer.refused
        quantities = tokenizer.quantities
        self.unit_words = quantities.unit_words if quantities else frozenset()
        table = grammar._table
        self.examples: dict[int, list[str]] = {}
        poles = {word for pair in grammar.poles.values() for word in pair}
        ordered = sorted(self.classes.items(), key=lambda item: item[1][0].text not in poles)
        for words, entries in ordered:
            payload = grammar._payloads[words]
            outputs = {payload[0]} if payload[0] >= 0 else set(payload[4])
            for terminal in outputs:
                self.examples.setdefault(terminal, []).append(entries[0].text)
        self.table = table

    # ------------------------------------------------------------------ lexical faults
    def lexical(self, text: str, tokens) -> PhraseError | None:
        """The error for the first token that is no entry, or ``None``.

        Words that only occur inside multiword entries ("a" in "a foot higher") are passed
        over to the word after them; a number is blamed on its unit when one follows ("3 cm
        left": "cm").
        """
        for index, token in enumerate(tokens):
            zero = _zero_quantity(token)
            if zero is not None:
                return QuantityError(
                    f"{token.text!r}: a quantity of zero asks for no change", text, zero
                )
            if token.kind == UNKNOWN and token.text.lower() in self.unit_words:
                return UnknownWordError(
                    f"{token.text!r} is a unit: say how many before it ('4 {token.text} "
                    f"...'), or 'a little', 'much'",
                    text,
                    token.column,
                )
            if token.kind == UNKNOWN and token.text.lower() in self.entry_words:
                run = index
                while (
                    run < len(tokens)
                    and tokens[run].kind == UNKNOWN
                    and tokens[run].text.lower() in self.entry_words
                ):
                    run += 1
                if run < len(tokens) and tokens[run].kind in (REFUSED, FOREIGN):
                    return self._fault(text, tokens, run)
                return self.unknown(text, tokens, index)
            if token.kind == UNKNOWN and not NUMBER.fullmatch(token.text):
                # "with more force" on a slide: the word of another skill says more than the
                # unknown function word before it, unless that word looks like a typo.
                later = next(
                    (k for k in range(index + 1, len(tokens)) if tokens[k].kind == FOREIGN), None
                )
                if later is not None and not self.suggestions(tokens, index, index):
                    return self._fault(text, tokens, later)
            if token.kind in (UNKNOWN, REFUSED, FOREIGN):
                return self._fault(text, tokens, index)
        return None

    def _fault(self, text: str, tokens, index: int) -> PhraseError:
        grammar, token = self.grammar, tokens[index]
        if token.kind == UNKNOWN:
            if NUMBER.fullmatch(token.text):
                after = tokens[index + 1] if index + 1 < len(tokens) else None
                if after is not None and after.kind != "entry":
                    token = after
                return UnknownWordError(
                    f"{token.text!r}: {self._number_reason(token is not tokens[index])}",
                    text,
                    token.column,
                )
            return self.unknown(text, tokens, index)
        if token.kind == REFUSED:
            units = self.grammar.units
            after_number = index > 0 and NUMBER.fullmatch(tokens[index - 1].text)
            suffix = f" (units here: {units.describe()})" if units and after_number else ""
            return UnknownWordError(
                f"{token.text!r} is not part of this language: {token.detail}{suffix}",
                text,
                token.column,
            )
        kind, skill = token.detail
        if kind == "verb":
            return WrongSkillError(
                f"{token.text!r} is a verb of the skill {skill}, not of {grammar.name}"
                f" (verbs here: {', '.join(grammar.verbs) or 'none'})",
                text,
                token.column,
            )
        directions = ", ".join(f"{p}/{n}" for p, n in (grammar.poles[a] for a in grammar.axes))
        return ForeignWordError(
            f"{token.text!r} belongs to no axis of {grammar.name} (it is a "
            f"word of {skill}); say a direction of {grammar.name}: "
            f"{directions}",
            text,
            token.column,
        )

    def _number_reason(self, unit_named: bool) -> str:
        units = self.grammar.units
        if not units:
            return NUMBER_REASON
        if unit_named:
            return f"this is no unit of {self.grammar.name} (units here: {units.describe()})"
        return (
            f"a number needs a unit after it (units here: {units.describe()}): say "
            f"'4 {next(iter(units.units))} ...', or 'a little', 'much'"
        )

    def unknown(self, text: str, tokens, index: int) -> UnknownWordError:
        """The error for the unknown token at ``index``.

        A run of unknown tokens made of words that do occur inside multiword entries ("to the
        lfet") is blamed on its first word that occurs in none ("lfet"); a run made only of such
        words ("to the") is an incomplete entry.
        """
        run = index
        while (
            run < len(tokens)
            and tokens[run].kind == UNKNOWN
            and tokens[run].text.lower() in self.entry_words
        ):
            run += 1
        if run < len(tokens) and tokens[run].kind == UNKNOWN:
            token = tokens[run]
            suggestions = self.suggestions(tokens, index, run)
            message = f"unknown word {token.text!r}"
            if suggestions:
                message += "; did you mean " + " or ".join(repr(s) for s in suggestions) + "?"
            else:
                fits = self._fitting(tokens[:index])
                if fits:
                    message += "; here fits " + " or ".join(fits)
            return UnknownWordError(message, text, token.column, suggestions)
        token = tokens[index]
        word = token.text.lower()
        suggestions = [entries[0].text for words, entries in self.classes.items() if word in words][
            :3
        ]
        message = f"{token.text!r} is only part of an entry"
        if suggestions:
            message += "; did you mean " + " or ".join(repr(s) for s in suggestions) + "?"
        return UnknownWordError(message, text, token.column, suggestions)

    def suggestions(self, tokens, start: int, blamed: int) -> list[str]:
        """Entries to suggest for the unknown word at ``blamed`` (its run starts at ``start``)."""
        stop = blamed
        while (
            stop + 1 < len(tokens)
            and tokens[stop + 1].kind == UNKNOWN
            and tokens[stop + 1].text.lower() in self.entry_words
        ):
            stop += 1
        typed = {
            (first, last): " ".join(t.text.lower() for t in tokens[first : last + 1])
            for first in (blamed, start)
            for last in (blamed, stop)
        }
        found: dict[str, tuple] = {}
        for (first, last), spelled in typed.items():
            limit = 1 if len(spelled) <= 7 else 2
            for words, entries in self.classes.items():
                candidate = entries[0].text
                if (
                    candidate in found
                    or flips(entries)
                    or abs(len(candidate) - len(spelled)) > limit
                ):
                    continue
                if edit_distance(spelled, candidate) > limit:
                    continue
                if self._parses_further(tokens, first, last, words):
                    found[candidate] = entries
        if not found or not agree(found.values()):
            return []
        return sorted(found, key=lambda c: (min(edit_distance(t, c) for t in typed.values()), c))[
            :3
        ]

    def _parses_further(self, tokens, first: int, last: int, words) -> bool:
        """Whether the phrase with ``words`` in place of ``tokens[first..last]`` parses, or gets
        past them (up to the next word that is no entry)."""
        payloads = [t.payload if t.kind == "entry" else None for t in tokens]
        payloads[first : last + 1] = [self.grammar._payloads[words]]
        cut = next((i for i, p in enumerate(payloads) if p is None), len(payloads))
        if cut <= first:
            return False
        ok, position = self.grammar._outcome(payloads[:cut])
        return ok or position > first or position < 0

    # ------------------------------------------------------------------ syntax
    def describe(self, terminals) -> list[str]:
        """Terminal ids in words, the most useful kinds first: "an adverb such as 'higher',
        'lower', 'right'", "a coordinator such as 'and'", "the end of the phrase"."""
        kinds: dict[str, list[str]] = {}
        end = False
        for terminal in terminals:
            if terminal == self.table.end_terminal:
                end = True
                continue
            kind = kind_name(self.table.terminal_sets[terminal][0])
            words = kinds.setdefault(kind, [])
            words.extend(w for w in self.examples.get(terminal, []) if w not in words)
        order = [
            "an adverb",
            "a degree word",
            "a description",
            "'too', 'less' or 'not as'",
            "a coordinator",
            "a degree word after the direction",
            "'not' before the opposite direction",
            "a verb",
        ]
        ranked = sorted(
            (k for k in kinds if not k.startswith("a word such as")),
            key=lambda k: order.index(k) if k in order else len(order),
        )
        described = [
            f"{kind} such as " + ", ".join(repr(w) for w in kinds[kind][:3])
            if kinds[kind]
            else kind
            for kind in ranked[:3]
        ]
        if end:
            described.append("the end of the phrase")
        return described

    def _fitting(self, prefix) -> list[str]:
        terminals = self.grammar._terminals(prefix, prefer_right=True)
        position, accepted = self.table.expected(terminals)
        return self.describe(accepted) if position == len(terminals) else []

    def syntax(self, text: str, tokens) -> PhraseError:
        """The error for tokens that do not parse."""
        best: tuple[int, list[int]] | None = None
        prefer: tuple[bool | str, ...] = (False, True, "degrees")
        for prefer_right in prefer:
            terminals = self.grammar._terminals(tokens, prefer_right=prefer_right)
            position, accepted = self.table.expected(terminals)
            if best is None or position > best[0]:
                best = (position, accepted)
        assert best is not None
        position, accepted = best
        expected = self.describe(accepted)
        first = tokens[0]
        negation = self.refused.get(first.entries[0].words) if first.entries else None
        if position >= len(tokens) and negation and CONTRAST in first.categories:
            # "not higher": a negated command with nothing it contrasts with.
            return UnknownWordError(
                f"{first.text!r} is not part of this language: {negation}", text, first.column
            )
        if position >= len(tokens):
            last = tokens[-1]
            column = min(last.column + len(last.text), max(len(text), 1))
            message = f"the phrase stops after {last.text!r}; expected " + " or ".join(expected)
            return IncompletePhraseError(
                message + self.hint(tokens, len(tokens) - 1), text, column, expected
            )
        token = tokens[position]
        reason = (
            self.refused.get(tuple(e for e in token.entries[0].words)) if token.entries else None
        )
        if reason:
            return UnknownWordError(
                f"{token.text!r} cannot come here: {reason}", text, token.column
            )
        message = f"{token.text!r} cannot come here"
        if expected:
            message += "; expected " + " or ".join(expected)
        return UnexpectedWordError(
            message + self.hint(tokens, position), text, token.column, expected
        )

    def hint(self, tokens, position: int) -> str:
        """A word on the usual slip behind an error at ``tokens[position]``."""
        token = tokens[position]
        categories = token.categories
        text = token.text
        if position == 1 and FRAME in tokens[0].categories:
            frame = tokens[0].text
            return (
                f" ({frame!r} describes what happened: follow it with 'too ...' or 'short', "
                f"e.g. '{frame} too high')"
            )
        if any(c == FRAME for c in categories):
            return (
                f" ({text!r} describes what happened: follow it with 'too ...' or 'short', "
                f"e.g. '{text} too high')"
            )
        if any(is_adverb(c) and c.feature == POSITIVE for c in categories) and len(categories) == 1:
            return (
                f" ({text!r} is said after 'too', 'less' or 'not as': "
                f"'too {text}', 'not as {text}')"
            )
        pre = any(
            looks_right(c)
            and is_scale_category(c)
            and is_adverb(c.argument)
            and c.argument.feature is None
            for c in categories
        )
        post = any(
            isinstance(c, Functor) and c.slash == BACKWARD and is_scale_category(c)
            for c in categories
        )
        pole = self.grammar.poles[self.grammar.axes[0]][0] if self.grammar.axes else "higher"
        if pre and post:
            return (
                f" ({text!r} goes before the direction, or after it: "
                f"'{text} {pole}', '{pole} {text}')"
            )
        if pre:
            return f" ({text!r} goes before the direction: '{text} {pole}')"
        if post:
            return f" ({text!r} goes after the direction: '{pole} {text}')"
        describes = any(
            (is_adverb(c) and c.feature == DESCRIPTION)
            or (is_scale_category(c) and is_adverb(c.result) and c.result.feature == DESCRIPTION)
            for c in categories
        )
        if describes and position > 0:
            return (
                " (say what went wrong first, then how to change it: 'too fast, and a bit higher')"
            )
        return ""
