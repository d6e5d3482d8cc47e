r"""CCG categories as small frozen values, and the category side of the combinators.

A category is either an :class:`Atom` (``S``, ``conj``, optionally with a feature: ``S[d]``)
or a :class:`Functor` ``result/argument`` (looks right) or ``result\\argument`` (looks left).
A functor may carry a feature of its own, written after parentheses, such as ``(S\\S)[conj]``.

Categories print and parse themselves::

    >>> cat = Category.parse(r"(S\\S)/(S\\S)")
    >>> str(cat), str(cat.result), cat.slash
    ('(S\\\\S)/(S\\\\S)', 'S\\\\S', '/')

**Features of adverb categories** (``S\\S``) say what kind of adverb phrase a constituent is;
they are part of the language, fixed here, and the grammar files use them:

==========  =========================================================================
(none)      a command: "higher", "a bit more to the left", "less high"
``p``       a positive form ("high", "fast", "left" after "too", "less", "not as"):
            only ever the argument of a functor that asks for it
``d``       a description of what went wrong whose meaning is already the fix:
            "too fast", "short"; usable wherever a command is, and after a frame
``m``       a command with a post-posed degree word ("higher a bit") or a contrast
            ("higher, not lower"): no degree word in front may take it, so
            "a bit higher a bit" has one derivation
``conj``    a coordination of commands, or a repaired command ("up, no, down")
``dconj``   a coordination of descriptions
``dmix``    descriptions followed by commands ("too fast, slow down")
``n``       a negated command ("not lower"): only the first part of a contrast
            ("not lower but higher")
``c``       a contrast that begins with the negated command ("not lower but higher"):
            a phrase of its own or the first of a coordination, never after a verb
==========  =========================================================================

Combinators on categories, plain functions returning the result category or ``None``:

``forward(left, right)``
    ``X/Y  Y  =>  X``  (``>``). A *modifier* ``X/X`` passes the feature of its argument
    through for the features in :data:`PASSED` (plain and ``d``): a degree word keeps a
    description a description ("a bit too fast"), and never takes a coordination, so a degree
    word binds tighter than "and".
``backward(left, right)``
    ``Y  X\\Y  =>  X`` (``<``), modifiers likewise. An adverb applied to a skill
    (``S  S\\S => S``) may be a command of any complete kind (:data:`TO_SKILL`).
``coordinate(left, right, coordinable)``
    ``X  conj  X  =>  X[conj]`` (``<Φ>``), left-branching; descriptions join into
    ``X[dconj]``, and commands after descriptions into ``X[dmix]``.
``contrast(left, right)``
    ``X  not  Y  =>  X[m]`` (``<¬>``): "higher, not lower".
``frame(right)``
    ``frame  X[d]  =>  S[d]`` (``<F>``): "it was too fast".
``repair(left, right)``
    ``X  repair  Y  =>  X[conj]`` (``<R>``): "up, no, down"; ``Y`` is a command, a description
    or a degree word after the direction ("much higher, no, a little").
``negation(left, right)`` and ``negated_contrast(left, right)``
    ``not  X  =>  X[n]`` (``<N>``) and ``X[n]  conj  Y  =>  Y[m]`` (``<¬>``): "not lower but
    higher", "not much higher, just a little".
"""

from __future__ import annotations

from collections.abc import Container
from dataclasses import dataclass

from adverbs.errors import CategorySyntaxError

FORWARD, BACKWARD = "/", "\\"
CONJ_FEATURE = "conj"
#: The features of an adverb category: ``(S\S)[p]`` a positive form ("high", read after "too"),
#: ``[d]`` a description whose meaning is its fix ("short"), ``[m]`` a degree word after its
#: direction ("higher a bit"), ``[n]`` a negated command ("not lower"), ``[c]`` a contrast that
#: begins with one ("not lower but higher").
POSITIVE, DESCRIPTION, MODIFIED, NEGATED, CONTRASTED = "p", "d", "m", "n", "c"
DESCRIPTION_CONJ, MIXED = "dconj", "dmix"

PASSED = frozenset({None, DESCRIPTION})
"""Features a modifier (``X/X`` or ``X\\X``) passes from its argument to its result."""
COMMANDS = frozenset({None, MODIFIED})
"""Single commands: what coordination and contrast join."""
TO_SKILL = frozenset({None, MODIFIED, CONJ_FEATURE})
"""Adverb features an adverb applied to a skill may have."""
DESCRIBED = frozenset({DESCRIPTION, DESCRIPTION_CONJ, MIXED})
"""What a frame ("it was") may introduce: phrases that begin with a description."""
ROOT = frozenset({None, MODIFIED, DESCRIPTION, CONJ_FEATURE, DESCRIPTION_CONJ, MIXED, CONTRASTED})
"""Adverb features a complete phrase may have."""
REPAIRED = ROOT
"""What a repair marker may follow: any complete adverb phrase."""
REPAIRING = frozenset({None, MODIFIED, DESCRIPTION})
"""What may follow a repair marker: a single command or description."""

MAX_DEPTH = 12
"""Categories nest at most this deep and hold at most this many slashes."""


class Category:
    """Base of :class:`Atom` and :class:`Functor`."""

    __slots__ = ()
    # Declared here, stored by each subclass's slots: every category has a feature of its own.
    feature: str | None

    @staticmethod
    def parse(text: str) -> Category:
        """Read a category such as ``(S\\S)/(S\\S)``; slashes associate to the left."""
        return _read(text)

    def __repr__(self) -> str:
        return f"Category({str(self)!r})"

    def __truediv__(self, argument: Category) -> Functor:
        return Functor(self, FORWARD, argument)

    def __or__(self, argument: Category) -> Functor:
        return Functor(self, BACKWARD, argument)

    def with_feature(self, feature: str | None) -> Category:
        raise NotImplementedError

    @property
    def plain(self) -> Category:
        """The category without its own outermost feature."""
        return self.with_feature(None)


@dataclass(frozen=True, slots=True, repr=False)
class Atom(Category):
    name: str
    feature: str | None = None

    def __str__(self) -> str:
        return self.name if self.feature is None else f"{self.name}[{self.feature}]"

    def with_feature(self, feature: str | None) -> Atom:
        return Atom(self.name, feature)

    @property
    def is_functor(self) -> bool:
        return False


@dataclass(frozen=True, slots=True, repr=False)
class Functor(Category):
    result: Category
    slash: str
    argument: Category
    feature: str | None = None

    def __str__(self) -> str:
        text = f"{_operand(self.result)}{self.slash}{_operand(self.argument)}"
        return text if self.feature is None else f"({text})[{self.feature}]"

    def with_feature(self, feature: str | None) -> Functor:
        return Functor(self.result, self.slash, self.argument, feature)

    @property
    def is_functor(self) -> bool:
        return True


def _operand(category: Category) -> str:
    if isinstance(category, Functor) and category.feature is None:
        return f"({category})"
    return str(category)


S = Atom("S")
CONJ = Atom("conj")
CONTRAST = Atom("contrast")
FRAME = Atom("frame")
REPAIR = Atom("repair")
ADVERB = Functor(S, BACKWARD, S)
DESCRIBED_SKILL = Atom("S", DESCRIPTION)
POST_DEGREE = Functor(ADVERB.with_feature(MODIFIED), BACKWARD, ADVERB)
r"""``(S\S)[m]\(S\S)``: a degree word after the direction ("higher a bit")."""


def is_adverb(category: Category) -> bool:
    r"""Whether ``category`` is ``S\S`` with any feature of its own."""
    return isinstance(category, Functor) and category.plain == ADVERB


def is_modifier(category: Category) -> bool:
    """Whether ``category`` is ``X/X`` or ``X\\X`` (result and argument the same, no feature)."""
    return (
        isinstance(category, Functor)
        and category.feature is None
        and category.result == category.argument
    )


def _takes(functor: Functor, argument: Category) -> Category | None:
    """The result of ``functor`` applied to ``argument`` (slashes already checked)."""
    if functor.feature is not None:
        return None
    if functor.argument == argument:
        return functor.result
    if (
        functor.result == argument
        and argument.feature == MODIFIED
        and functor.argument == argument.plain
    ):
        # A degree word after the direction also takes a command that has one already.
        return argument
    if (
        is_modifier(functor)
        and isinstance(functor.argument, Functor)
        and argument.feature in PASSED
        and argument.plain == functor.argument
    ):
        return argument
    if functor == POST_DEGREE and argument == ADVERB.with_feature(DESCRIPTION):
        # "too fast by a lot", "it overshot by 10 cm": still a description, and one that no
        # degree word in front may take (as "[m]" for a command).
        return ADVERB.with_feature(DESCRIPTION_CONJ)
    if functor == POST_DEGREE and argument == ADVERB.with_feature(NEGATED):
        # "not much higher, a little": the degree contrasted.
        return ADVERB.with_feature(CONTRASTED)
    return None


def forward(left: Category, right: Category) -> Category | None:
    """Forward application ``X/Y  Y  =>  X``."""
    if isinstance(left, Functor) and left.slash == FORWARD:
        return _takes(left, right)
    return None


def backward(left: Category, right: Category) -> Category | None:
    """Backward application ``Y  X\\Y  =>  X``; an adverb applied to a skill may be any command."""
    if not (isinstance(right, Functor) and right.slash == BACKWARD):
        return None
    if is_adverb(right) and left == S:
        return S if right.feature in TO_SKILL else None
    return _takes(right, left)


def coordinate(
    left: Category, right: Category, coordinable: Container[Category]
) -> Category | None:
    """Coordination ``X conj X => X[conj]``; ``left`` may already be a coordination.

    Commands join commands into ``X[conj]``, descriptions join descriptions into ``X[dconj]``,
    and commands after descriptions make ``X[dmix]``; a description after a command does not
    join (say what went wrong first).
    """
    plain = right.plain
    if plain not in coordinable or left.plain != plain:
        return None
    if right.feature in COMMANDS:
        if left.feature == CONTRASTED:
            # A phrase that begins "not X but Y" stays one (a verb never takes it).
            return left
        if left.feature in COMMANDS or left.feature == CONJ_FEATURE:
            return plain.with_feature(CONJ_FEATURE)
        if left.feature in DESCRIBED:
            return plain.with_feature(MIXED)
    elif right.feature == DESCRIPTION and left.feature in (DESCRIPTION, DESCRIPTION_CONJ):
        return plain.with_feature(DESCRIPTION_CONJ)
    return None


def contrast(left: Category, right: Category, coordinable: Container[Category]) -> Category | None:
    """Contrast ``X  not  Y  =>  X[m]`` for a single command ``X`` and a plain adverb ``Y``."""
    plain = left.plain
    if plain in coordinable and right == plain and left.feature in COMMANDS:
        return plain.with_feature(MODIFIED)
    return None


def contrast_degree(left: Category, right: Category, coordinable) -> Category | None:
    """Contrast with a degree word after the direction: ``X  not  D  =>  X[m]`` ("a bit
    higher, not a lot")."""
    plain = left.plain
    if plain in coordinable and right == POST_DEGREE and left.feature in COMMANDS:
        return plain.with_feature(MODIFIED)
    return None


def repair(left: Category, right: Category, coordinable) -> Category | None:
    """``X  repair  Y``: an adverb phrase repaired by a command, a description or a degree word
    after the direction; descriptions repaired by a description stay descriptions, anything
    else becomes a coordination of commands (so after a verb, "throw it harder, no, softer",
    the verb takes the repaired phrase)."""
    plain = left.plain
    if plain not in coordinable or left.feature not in REPAIRED:
        return None
    degree = right == POST_DEGREE
    if not degree and not (right.plain == plain and right.feature in REPAIRING):
        return None
    if left.feature == CONTRASTED:
        return left
    if left.feature not in DESCRIBED:
        return plain.with_feature(CONJ_FEATURE)
    if degree or right.feature == DESCRIPTION:
        return plain.with_feature(DESCRIPTION_CONJ)
    return plain.with_feature(MIXED)


def negation(right: Category, coordinable) -> Category | None:
    """``not  X  =>  X[n]`` for a single command ``X`` (without a degree word after it, which
    would contrast with the negated command instead: "not much higher, a little")."""
    plain = right.plain
    if plain in coordinable and right.feature is None:
        return plain.with_feature(NEGATED)
    return None


def negated_contrast(left: Category, right: Category, coordinable) -> Category | None:
    """``X[n]  conj  Y  =>  Y[c]``: "not lower but higher", "not much higher, just a little"."""
    plain = left.plain
    if plain not in coordinable or left.feature != NEGATED:
        return None
    if right == POST_DEGREE or (right.plain == plain and right.feature in COMMANDS):
        return plain.with_feature(CONTRASTED)
    return None


def frame(right: Category) -> Category | None:
    """A frame before a phrase that begins with a description: ``frame  X[d]  =>  S[d]``."""
    if is_adverb(right) and right.feature in DESCRIBED:
        return DESCRIBED_SKILL
    return None


def _read(text: str) -> Category:
    """Read a category without recursion: a stack of open parentheses, each holding the
    category read so far inside it and the slash waiting for its right operand."""
    stack: list[list] = [[None, None]]
    position, slashes = 0, 0

    def fail(expected: str) -> CategorySyntaxError:
        found = text[position] if position < len(text) else "end of category"
        shown = text if len(text) <= 40 else text[:37] + "..."
        return CategorySyntaxError(
            f"in category {shown!r}: expected {expected}, found {found!r}",
            offset=position,
            expected=expected,
        )

    def feature() -> str | None:
        nonlocal position
        if position >= len(text) or text[position] != "[":
            return None
        position += 1
        start = position
        while position < len(text) and text[position].isalnum():
            position += 1
        if start == position:
            raise fail("a feature name")
        if position >= len(text) or text[position] != "]":
            raise fail("']'")
        position += 1
        return text[start : position - 1]

    def add(operand: Category) -> None:
        frame_ = stack[-1]
        if frame_[0] is None:
            frame_[0] = operand
        else:
            frame_[0], frame_[1] = Functor(frame_[0], frame_[1], operand), None

    while True:
        top = stack[-1]
        if top[0] is None or top[1] is not None:
            # An operand is due: an atom or an opening parenthesis.
            if position < len(text) and text[position] == "(":
                if len(stack) > MAX_DEPTH:
                    raise fail(f"at most {MAX_DEPTH} nested parentheses")
                position += 1
                stack.append([None, None])
                continue
            start = position
            while position < len(text) and (text[position].isalnum() or text[position] == "_"):
                position += 1
            if start == position:
                raise fail("an atomic category such as S, or '('")
            add(Atom(text[start:position], feature()))
            continue
        # A complete operand: a slash, a closing parenthesis or the end is due.
        if position < len(text) and text[position] in "/\\":
            slashes += 1
            if slashes > MAX_DEPTH:
                raise fail(f"at most {MAX_DEPTH} slashes")
            top[1] = text[position]
            position += 1
            continue
        if len(stack) > 1:
            if position >= len(text) or text[position] != ")":
                raise fail("')'")
            position += 1
            inner = stack.pop()[0]
            found = feature()
            add(inner if found is None else inner.with_feature(found))
            continue
        if position != len(text):
            raise fail("a slash or the end of the category")
        return top[0]
