r"""The hot path: one loop over the LALR(1) table, with each reduction's meaning in small integers.

Every adverb constituent the categories allow is a scaled lexical adverb, and every coordination
(or modified skill) a sum of such terms, so the loop carries

- a *term* ``(numerator, denominator, ((axis, amount), ...))`` for an adverb,
- ``(numerator, denominator)`` for a degree word,
- a list of terms for a coordination or a modified skill,
- a :class:`Restated` pair of term lists for commands after descriptions,
- ``None`` for a bare verb, a coordinator, a contrast word or a frame,

and forms the sum once, at the root (:func:`total`). This is the arithmetic of
:mod:`adverbs.language.semantics` done with small integers; the tests compare the two on every
reading.

A comma after which a conjunct names an axis again ("lower, much lower") keeps only that
conjunct's terms on the axis. The other rules of a conversation (repairs, negation) and the
tokens whose meaning depends on more than the lexicon (quantities, references to
the last step) are not done here: the loop still checks their syntax, carrying a value of the
right shape, and answers :data:`RICH`, and the parser computes their meaning through the
derivation and :mod:`adverbs.language.semantics` (:meth:`adverbs.parsing.parser.Grammar.parse`).
The loop mirrors lark's ``ParserState.feed_token`` over the same table (see
:mod:`adverbs.parsing.table`), on integer ids instead of names and without building a tree.
"""

from __future__ import annotations

from fractions import Fraction
from math import gcd

from adverbs.language.meanings import Previous
from adverbs.language.semantics import Restatement, Scale, Shift, Word

# What a reduction does to the values of its children (chosen per production by the table).
OP_KEEP = 0  # a unit rule: the token's value is the category's value
OP_SCALE_RIGHT = 1  # degree word, adverb            =>  the adverb scaled
OP_SCALE_LEFT = 2  # adverb, post-posed degree word =>  the adverb scaled
OP_ADD_TO_SKILL = 3  # skill, adverb(s)               =>  the skill with the adverb's terms
OP_SUM = 4  # adverb(s), coordinator, adverb =>  the list of terms
OP_SCALE_SCALE = 5  # "very", degree word            =>  the degree word scaled
OP_SCALE_SCALE_LEFT = 6  # degree word, post-modifier     =>  the degree word scaled
OP_RESTATE = 7  # description(s), conj, command  =>  a restatement
OP_CONTRAST = 8  # command, "not", its opposite   =>  the command
OP_SECOND = 9  # frame, description             =>  the description
OP_RICH_FIRST = 10  # a rule of the conversation: the first child's value, and RICH at the end
OP_RICH_LAST = 11  # the same with the last child's value
OP_SELECT = 16  # OP_SELECT + k: the k-th of a token's values (one per category)

Term = tuple[int, int, tuple[tuple[int, int], ...]]
"""``(numerator, denominator, ((axis, amount), ...))``: a scaled lexical adverb."""
Terms = Term | list[Term]
"""A term, or the terms of a coordination or a modified skill."""

FAILED = -1
"""The position :func:`drive` gives for meanings that do not go together ("higher, not left")."""
RICH = -2
"""The value :func:`drive` gives for a phrase whose meaning takes the derivation (see above)."""
RESTATE = "restate"
"""The value of a coordinator after which a conjunct may say the last word on an axis."""
PLACEHOLDER = (1, 1, ())
"""The value a reference to the last step carries through the loop (its meaning comes later)."""


class Restated:
    """Descriptions and the commands after them, as term lists (see
    :class:`~adverbs.language.semantics.Restatement`).
    """

    __slots__ = ("described", "commanded")

    def __init__(self, described: Terms, commanded: list[Term]) -> None:
        self.described, self.commanded = described, commanded


def working_meaning(meaning):
    """The form a lexicon entry's meaning takes inside :func:`drive`."""
    if isinstance(meaning, Shift):
        return (
            1,
            meaning.denominator,
            tuple((i, n) for i, n in enumerate(meaning.numerators) if n),
        )
    if isinstance(meaning, Scale):
        return (meaning.numerator, meaning.denominator)
    if isinstance(meaning, Previous):
        return PLACEHOLDER
    if getattr(meaning, "is_measure", False):
        return (1, 1)
    if isinstance(meaning, Word) and meaning.restates:
        return RESTATE
    return None


def mended(left, right):
    """Term(s) ``left`` joined by a restating coordinator to term ``right``: ``None`` when
    ``right`` names no axis again in the direction ``left`` gives it (then they add); else the
    term list in which ``right`` says the last word on those axes."""
    terms = (left,) if left.__class__ is tuple else left
    named = {axis for _, _, moved in terms for axis, _ in moved}
    if not any(axis in named for axis, _ in right[2]):
        return None  # the usual case: another axis
    signs = _signs(left)
    again = {axis for axis, sign in _signs(right).items() if signs.get(axis) == sign}
    if not again:
        return None
    kept = []
    for num, den, moved in terms:
        rest = tuple((axis, amount) for axis, amount in moved if axis not in again)
        if rest:
            kept.append((num, den, rest))
    kept.append(right)
    return kept


def total(value, axis_count: int) -> Shift | None:
    """The displacement of a driver value: a term, a list of terms, or ``None``."""
    if value is None:
        return None
    if isinstance(value, Restated):
        described = _sum(value.described, axis_count)
        return Restatement(described, _sum(value.commanded, axis_count)).shift
    return _sum(value, axis_count)


def _sum(value: Terms, axis_count: int) -> Shift:
    terms = [value] if isinstance(value, tuple) else value
    denominator = 1
    for _, den, _ in terms:
        if denominator % den:
            denominator = denominator * den // gcd(denominator, den)
    numerators = [0] * axis_count
    for num, den, amounts in terms:
        factor = num * (denominator // den)
        for axis, amount in amounts:
            numerators[axis] += factor * amount
    common = gcd(denominator, *numerators)
    if common > 1:
        return Shift(tuple(n // common for n in numerators), denominator // common)
    return Shift(tuple(numerators), denominator)


def _signs(value) -> dict[int, int]:
    """The sign of a term or term list on each axis it moves (exact, in integers)."""
    sums: dict[int, tuple[int, int]] = {}
    for num, den, amounts in (value,) if value.__class__ is tuple else value:
        for axis, amount in amounts:
            top = num * amount
            if axis in sums:
                above, below = sums[axis]
                sums[axis] = (above * den + top * below, below * den)
            else:
                sums[axis] = (top, den)
    return {
        axis: (1 if top > 0 else -1) * (1 if below > 0 else -1)
        for axis, (top, below) in sums.items()
        if top
    }


def _restate(left, right):
    """Commands after descriptions, or ``None`` when the command contradicts them."""
    if left.__class__ is Restated:
        described, commanded = left.described, left.commanded
    else:
        described, commanded = ([left] if left.__class__ is tuple else left), []
    signs = _signs(described)
    for axis, sign in _signs(right).items():
        if signs.get(axis, sign) != sign:
            return None
    return Restated(described, commanded + [right])


def _opposite(left, right) -> bool:
    """Whether term ``right`` points exactly the other way from term ``left``."""
    (ln, ld, la), (rn, rd, ra) = left, right
    if {axis for axis, _ in la} != {axis for axis, _ in ra}:
        return False
    ratios = {Fraction(rn * amount * ld, rd) / (ln * dict(la)[axis]) for axis, amount in ra}
    return len(ratios) == 1 and next(iter(ratios)) < 0


def drive(table, tokens):
    """Run ``table`` over token payloads ``(terminal id, value, ...)``.

    Returns ``(True, value)`` for a complete phrase, or ``(False, position)`` with the index of
    the token (``len(tokens)`` for the end) at which no action exists, or :data:`FAILED` when a
    reduction's meanings do not go together.
    """
    action_rows, goto_rows = table.action_rows, table.goto_rows
    origins, sizes, ops = table.rule_origins, table.rule_sizes, table.rule_ops
    start_origin, end = table.start_origin, table.end_terminal
    state = table.start_state
    states = [state]
    values = []
    rich = False
    count = len(tokens)
    position = 0
    terminal = tokens[0][0] if count else end
    while True:
        # Look the lookahead up in the current state's row; no action is a syntax error.
        action = action_rows[state][terminal]
        if action is None:
            return False, position
        if action >= 0:
            # Shift: push the target state and the token's value, read the next lookahead.
            states.append(action)
            state = action
            values.append(tokens[position][1])
            position += 1
            terminal = tokens[position][0] if position < count else end
            continue
        # Reduce by rule ~action: combine the values of its children in place ...
        rule = ~action
        op = ops[rule]
        if op == OP_SCALE_RIGHT:
            num, den, amounts = values.pop()
            scale = values[-1]
            values[-1] = (scale[0] * num, scale[1] * den, amounts)
        elif op == OP_SUM:
            right = values.pop()
            joiner = values.pop()
            left = values[-1]
            again = mended(left, right) if joiner is RESTATE else None
            if again is not None:
                values[-1] = again  # "lower, much lower": the last word on the axis
            elif left.__class__ is list:
                left.append(right)
            else:
                values[-1] = [left, right]
        elif op == OP_ADD_TO_SKILL:
            adverb = values.pop()
            skill = values[-1]
            if skill is None:
                values[-1] = skill = []
            if adverb.__class__ is list:
                skill.extend(adverb)
            else:
                skill.append(adverb)
        elif op == OP_KEEP:
            pass
        elif op == OP_SCALE_LEFT:
            scale = values.pop()
            num, den, amounts = values[-1]
            values[-1] = (scale[0] * num, scale[1] * den, amounts)
        elif op >= OP_SELECT:
            values[-1] = values[-1][op - OP_SELECT]
        elif op == OP_SCALE_SCALE:
            num, den = values.pop()
            scale = values[-1]
            values[-1] = (scale[0] * num, scale[1] * den)
        elif op == OP_SCALE_SCALE_LEFT:
            scale = values.pop()
            num, den = values[-1]
            values[-1] = (scale[0] * num, scale[1] * den)
        elif op == OP_SECOND:
            described = values.pop()
            values[-1] = described
        elif op == OP_RESTATE:
            right = values.pop()
            values.pop()
            restated = _restate(values[-1], right)
            if restated is None:
                return False, FAILED
            values[-1] = restated
        elif op == OP_CONTRAST:
            right = values.pop()
            values.pop()
            # "X, not D" (a degree word after the direction) is X.
            if len(right) == 3 and not _opposite(values[-1], right):
                return False, FAILED
        elif op == OP_RICH_FIRST:
            rich = True
            del values[len(values) - sizes[rule] + 1 :]
        elif op == OP_RICH_LAST:
            rich = True
            last = values.pop()
            del values[len(values) - sizes[rule] + 2 :]
            values[-1] = last
        # ... pop its children's states (the first child's slot is reused for the result) ...
        size = sizes[rule]
        if size > 1:
            del states[1 - size :]
        # ... and accept at the start rule, or go to the state the table gives for its origin.
        origin = origins[rule]
        if origin == start_origin:
            return True, RICH if rich else values[-1]
        state = goto_rows[states[-2]][origin]
        states[-1] = state
