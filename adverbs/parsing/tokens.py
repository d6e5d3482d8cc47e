"""From text to typed tokens: one longest-match loop over a trie of the lexicon's words.

Text is cut into *pieces* (:mod:`adverbs.parsing.pieces`), so nothing is ever skipped; the
longest sequence of pieces that spells an entry becomes a token (``"a little bit"`` before
``"a little"``, ``"not as"`` before ``"not"``), ignoring case and spacing. Fillers, words of
other skills and refused words are in the same trie, so they become tokens of their own kinds.
:func:`~adverbs.parsing.pieces.segment` is that loop; the parser's shortcut for plain ASCII
text and the typed tokens with columns both call it, and both then drop the fillers by
:func:`significant` and choose categories by :func:`tag`.

**Fillers** ("please", "ok", "can you", "it should be") add nothing and are dropped wherever
they stand. Punctuation between leading fillers and the phrase, or between the phrase and
trailing fillers, goes with them ("ok, higher", "higher, please"), and so does a coordinator
right after leading fillers ("good, but a bit higher"). Commas left side by side are one comma,
and a comma before a coordinator or before "not" in "higher, not lower" adds nothing to it. A
verb right after a coordinator names the skill again and adds nothing ("aim higher and throw it
harder"). An ellipsis between words is a pause, and a pause is a comma ("higher... no,
lower").
"""

from __future__ import annotations

import re

from adverbs.errors import EmptyPhraseError, PhraseTooLongError, UnexpectedWordError
from adverbs.parsing.pieces import PIECES, pauses_as_commas, segment, segment_covering, whole_pause

MAX_CHARACTERS = 10_000
"""The longest phrase read, in characters."""
MAX_TOKENS = 200
"""The most pieces a phrase may have."""

# Token kinds that are not lexicon entries.
FILLER, FOREIGN, REFUSED, TRAILING, UNKNOWN = "filler", "foreign", "refused", "trailing", "unknown"
ENTRY = "entry"
RICH = "rich"
"""The payload kind of an entry whose meaning the parser computes through the derivation (a
quantity, a reference to the last step, a repair marker); its token's kind is ``ENTRY``."""
# What a token is to the filler rules.
COMMA, COORDINATOR, CONTRASTING, VERB = "comma", "coordinator", "contrasting", "verb"
OTHER = "other"
REPAIRING, NEGATING = "repairing", "negating"
"""Repair markers; a ``NEGATING`` one ("no") is also a refused word, kept at the start so that
the parse refuses it there ("no higher" is negation)."""
MARKERS = (REPAIRING, NEGATING)
_AFTER_COMMA = (COMMA, COORDINATOR, CONTRASTING, REPAIRING, NEGATING)
_AFTER_MARKER = (COMMA, REPAIRING, NEGATING)
_OPENING = (FILLER, REPAIRING)
NUMBER = re.compile(r"\d+")

# A payload: (terminal id, value, kind, info, choose, values by terminal, role). An entry whose
# terminal does not depend on the next word has its terminal and value in the first two places;
# otherwise the terminal is -1 and ``choose[next terminal]`` gives it.


class Token:
    """A typed token: its text as typed, 1-based column, kind, and (for an entry) its class."""

    __slots__ = ("text", "column", "entry", "entries", "kind", "detail", "payload")

    def __init__(self, text, column, kind, entries=(), detail=None, payload=None):
        self.text, self.column, self.kind = text, column, kind
        self.detail, self.payload = detail, payload
        self.entries = tuple(entries)
        self.entry = self.entries[0] if self.entries else None

    @property
    def category(self):
        return None if self.entry is None else self.entry.category

    @property
    def categories(self) -> tuple:
        return tuple(entry.category for entry in self.entries)

    @property
    def role(self) -> str:
        return (
            self.payload[6]
            if self.payload is not None
            else (COMMA if self.kind == TRAILING else OTHER)
        )

    def __repr__(self) -> str:
        return (
            f"Token({self.text!r}, column={self.column}, category={self.category}, "
            f"kind={self.kind!r})"
        )


def significant(roles: list[str]) -> list[int]:
    """The indices of the tokens left when fillers go (see the module docstring)."""
    start, stop = 0, len(roles)
    dropped = False

    def opening(index: int) -> bool:
        # Fillers and repair markers open a phrase; a bare "no" only with a comma after it.
        role = roles[index]
        return (
            role is FILLER
            or role is REPAIRING
            or (role is NEGATING and index + 1 < stop and roles[index + 1] is COMMA)
        )

    while start < stop and opening(start):
        while start < stop and opening(start):
            start, dropped = start + 1, True
        while start < stop and roles[start] in (COMMA, TRAILING):
            start += 1
    if dropped and start < stop and roles[start] == COORDINATOR:
        start += 1
    while stop > start and roles[stop - 1] == FILLER:
        while stop > start and roles[stop - 1] == FILLER:
            stop -= 1
        while stop > start and roles[stop - 1] in (COMMA, TRAILING):
            stop -= 1
    kept: list[int] = []
    for index in range(start, stop):
        role = roles[index]
        if role == FILLER:
            continue
        if kept and roles[kept[-1]] == COMMA and role in _AFTER_COMMA:
            # Two commas, or a comma before "and", "not" or "no": the comma adds nothing.
            kept[-1] = index
            continue
        if kept and roles[kept[-1]] in MARKERS and role in _AFTER_MARKER:
            # "wait, no, down": one repair, the last marker; a comma after it adds nothing.
            if role != COMMA:
                kept[-1] = index
            continue
        if kept and role == VERB and roles[kept[-1]] in (COMMA, COORDINATOR):
            # "higher and throw it harder": the skill named again after a coordinator.
            continue
        kept.append(index)
    return kept


def tag(payloads: list, end: int) -> list:
    """``(terminal id, value)`` for each entry payload, from the last to the first."""
    tagged = list(payloads)
    following = end
    for index in range(len(payloads) - 1, -1, -1):
        payload = payloads[index]
        terminal = payload[0]
        if terminal < 0:
            terminal = payload[4][following]
            tagged[index] = (terminal, payload[5][terminal])
        following = terminal
    return tagged


class Tokenizer:
    """The lexicon's words in a trie, and the typed tokens of a text.

    Parameters
    ----------
    lexicon : Lexicon
    payload_of : callable
        ``payload_of(entries)`` -> the payload of a class (its entries for one word list).
    end : int
        The terminal id of the end of the phrase.
    """

    def __init__(self, lexicon, classes: dict, payload_of, end: int, quantities=None):
        self.name, self.axes, self.verbs = lexicon.name, lexicon.axes, lexicon.verbs
        self.quantities = quantities
        self.end = end
        self.trie: dict = {}
        self.refused = dict(lexicon.refused)
        for words, entries in classes.items():
            self._insert(words, payload_of(entries))
        for words in lexicon.fillers:
            self._insert(words, (-1, None, FILLER, words, None, None, FILLER))
        for words, info in lexicon.foreign.items():
            self._insert(words, (-1, None, FOREIGN, info, None, None, OTHER))
        for words, reason in lexicon.refused.items():
            self._insert(words, (-1, None, REFUSED, reason, None, None, OTHER))
        self.trailing_marks = {mark for mark in lexicon.trailing if len(mark) == 1}
        self.strip = "".join(sorted(self.trailing_marks)) + " \t\n\r\x0b\x0c"
        self.entry_words = {word for words in classes for word in words}
        self.classes = classes

    def _insert(self, words, payload) -> None:
        # Each word goes in as its pieces (what the typed tokens see) and, when it is one piece
        # for the shortcut's split at spaces ("that's"), whole as well.
        for split in (True, False):
            pieces = [
                piece.lower()
                for word in words
                for piece in (PIECES.findall(word) if split else [word])
            ]
            node = self.trie
            for piece in pieces[:-1]:
                node = node.setdefault(piece, [None, {}])[1]
            last = node.setdefault(pieces[-1], [None, {}])
            if last[0] is None:
                last[0] = payload

    def fast_tokens(self, text: str):
        """Tagged ``(terminal, value)`` tokens of plain ASCII text without trailing punctuation,
        or ``None`` when anything needs the typed tokens (which then say why)."""
        pieces = text.lower().replace(",", " , ").split()
        payloads = segment(self.trie, pieces)
        # One pass from the last token to the first: check every token is an entry, tag it by
        # the terminal after it, and notice what the filler rules would change.
        following, following_role = self.end, None
        for index in range(len(payloads) - 1, -1, -1):
            payload = payloads[index]
            if payload is None or payload[2] is not ENTRY:
                if payload is None or payload[2] is not FILLER:
                    return None
                return self._with_fillers(pieces)
            role = payload[6]
            if following_role is not None and (
                (
                    role is COMMA
                    and (
                        following_role is COMMA
                        or following_role is COORDINATOR
                        or following_role is CONTRASTING
                    )
                )
                or (following_role is VERB and (role is COORDINATOR or role is COMMA))
            ):
                return self._with_fillers(pieces)
            terminal = payload[0]
            if terminal < 0:
                terminal = payload[4][following]
                payloads[index] = (terminal, payload[5][terminal])
            following, following_role = terminal, role
        return payloads

    def _with_fillers(self, pieces):
        payloads = segment(self.trie, pieces)
        if any(p is None or (p[2] is not ENTRY and p[2] is not FILLER) for p in payloads):
            return None
        payloads = [payloads[i] for i in significant([p[6] for p in payloads])]
        return tag(payloads, self.end) if payloads else None

    def _longest(self, lowered, index: int) -> int:
        """The end of the longest entry, filler or other known word at piece ``index``."""
        ends: list[int] = []
        found = segment(self.trie, lowered[index : index + 16], ends)
        return index + ends[0] if found and found[0] is not None else index

    def tokenize(self, text: str) -> list[Token]:
        """Typed tokens by longest match, with 1-based columns (fillers included); a quantity
        ("4 cm") is one token (:mod:`adverbs.parsing.quantities`)."""
        # Pieces of the text with its pauses as commas (same columns); tokens show what was typed.
        spoken = pauses_as_commas(text)
        pieces = [(m.group(), m.start(), m.end()) for m in PIECES.finditer(spoken)]
        if spoken is not text:
            pieces = [whole_pause(text, piece) for piece in pieces]
        lowered = [piece.lower() for piece, _, _ in pieces]
        spans = (
            self.quantities.spans(lowered, lambda i: self._longest(lowered, i))
            if self.quantities and any(p in self.quantities.unit_words for p in lowered)
            else []
        )
        tokens: list[Token] = []
        position = 0
        for quantity in [*spans, None]:
            stop = quantity.start if quantity is not None else len(pieces)
            tokens.extend(self._tokens(text, pieces[position:stop], lowered[position:stop]))
            if quantity is not None:
                payload = self.quantities.payload(quantity, text, pieces)
                start, end = pieces[quantity.start][1], pieces[quantity.end - 1][2]
                if payload is None:
                    tokens.append(Token(text[start:end], start + 1, UNKNOWN))
                else:
                    tokens.append(
                        Token(text[start:end], start + 1, ENTRY, payload[3], payload=payload)
                    )
                position = quantity.end
        return tokens

    def _tokens(self, text: str, pieces, lowered) -> list[Token]:
        if not pieces:
            return []
        ends: list[int] = []
        payloads = segment(self.trie, lowered, ends)
        if None in payloads:
            payloads, ends = segment_covering(self.trie, lowered)
        tokens, position = [], 0
        for found, end in zip(payloads, ends):
            start_offset, stop_offset = pieces[position][1], pieces[end - 1][2]
            piece_text = text[start_offset:stop_offset]
            if found is None:
                kind = TRAILING if pieces[position][0].lower() in self.trailing_marks else UNKNOWN
                tokens.append(Token(piece_text, start_offset + 1, kind))
            elif found[2] == ENTRY or found[2] == RICH:
                tokens.append(Token(piece_text, start_offset + 1, ENTRY, found[3], payload=found))
            else:
                tokens.append(
                    Token(piece_text, start_offset + 1, found[2], detail=found[3], payload=found)
                )
            position = end
        return tokens

    def significant_tokens(self, text: str) -> list[Token]:
        """The tokens to parse: trailing punctuation and fillers dropped (other faults are left
        for the caller to explain)."""
        if len(text) > MAX_CHARACTERS:
            raise PhraseTooLongError(
                f"the phrase is longer than {MAX_CHARACTERS} characters", text, MAX_CHARACTERS + 1
            )
        tokens = self.tokenize(text)
        end = len(tokens)
        while end and (
            tokens[end - 1].kind == TRAILING or tokens[end - 1].text in self.trailing_marks
        ):
            end -= 1
        roles = [token.role if token.kind != TRAILING else TRAILING for token in tokens[:end]]
        kept = [tokens[i] for i in significant(roles)]
        if not kept:
            fillers = [
                t.text for t in tokens[:end] if t.kind == FILLER or t.role in (REPAIRING, NEGATING)
            ]
            if fillers:
                raise EmptyPhraseError(
                    "the phrase holds only words that add nothing "
                    f"({', '.join(map(repr, fillers))}); "
                    "say which way to go, e.g. 'a little higher'",
                    text,
                    tokens[0].column,
                )
            raise EmptyPhraseError("the phrase is empty", text, 1)
        for token in kept:
            if token.kind == TRAILING:
                raise UnexpectedWordError(
                    f"{token.text!r} may only end the phrase",
                    text,
                    token.column,
                    ("an adverb or a coordinator",),
                )
        if len(kept) > MAX_TOKENS:
            raise PhraseTooLongError(
                f"the phrase has more than {MAX_TOKENS} words", text, kept[MAX_TOKENS].column
            )
        return kept
