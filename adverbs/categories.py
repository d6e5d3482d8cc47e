"""CCG categories as small frozen values, and the category side of the combinators.

A category is either an :class:`Atom` (``S``, ``conj``, optionally with a feature: ``S[dcl]``)
or a :class:`Functor` ``result/argument`` (looks right) or ``result\\argument`` (looks left).
A functor may carry a feature of its own, written after parentheses, such as ``(S\\S)[conj]``:
this grammar marks a coordinated constituent that way, so that a degree word, whose argument is a
plain ``S\\S``, cannot take scope over a coordination ("much higher and lower" is
"(much higher) and lower").

Categories print and parse themselves::

    >>> cat = Category.parse(r"(S\\S)/(S\\S)")
    >>> str(cat), str(cat.result), cat.slash
    ('(S\\\\S)/(S\\\\S)', 'S\\\\S', '/')

Combinators on categories, plain functions returning the result category or ``None``:

``forward(left, right)``
    ``X/Y  Y  =>  X``  (rule symbol ``>``).
``backward(left, right)``
    ``Y  X\\Y  =>  X`` (rule symbol ``<``). The functor's own feature is a mark of its
    history, not of its type, so ``S  (S\\S)[conj]  =>  S``.
``coordinate(left, right, coordinable)``
    ``X  conj  X  =>  X[conj]`` and ``X[conj]  conj  X  =>  X[conj]`` (rule symbol ``<Φ>``),
    for ``X`` in ``coordinable``.
"""

from __future__ import annotations

from dataclasses import dataclass

from adverbs.errors import CategorySyntaxError

FORWARD, BACKWARD = "/", "\\"
CONJ_FEATURE = "conj"


class Category:
    """Base of :class:`Atom` and :class:`Functor`."""

    __slots__ = ()

    @staticmethod
    def parse(text: str) -> "Category":
        """Read a category such as ``(S\\S)/(S\\S)``; slashes associate to the left."""
        return _CategoryReader(text).read()

    def __repr__(self) -> str:
        return f"Category({str(self)!r})"

    def __truediv__(self, argument: "Category") -> "Functor":
        return Functor(self, FORWARD, argument)

    def __or__(self, argument: "Category") -> "Functor":
        return Functor(self, BACKWARD, argument)

    def with_feature(self, feature: str | None) -> "Category":
        raise NotImplementedError

    @property
    def plain(self) -> "Category":
        """The category without its own outermost feature."""
        return self.with_feature(None)


@dataclass(frozen=True, slots=True, repr=False)
class Atom(Category):
    name: str
    feature: str | None = None

    def __str__(self) -> str:
        return self.name if self.feature is None else f"{self.name}[{self.feature}]"

    def with_feature(self, feature: str | None) -> "Atom":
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

    def with_feature(self, feature: str | None) -> "Functor":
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


def forward(left: Category, right: Category) -> Category | None:
    """Forward application ``X/Y  Y  =>  X``."""
    if isinstance(left, Functor) and left.slash == FORWARD and left.argument == right:
        return left.result
    return None


def backward(left: Category, right: Category) -> Category | None:
    """Backward application ``Y  X\\Y  =>  X``."""
    if isinstance(right, Functor) and right.slash == BACKWARD and right.argument == left:
        return right.result
    return None


def coordinate(left: Category, right: Category, coordinable) -> Category | None:
    """Coordination ``X conj X => X[conj]``; ``left`` may already be ``X[conj]``."""
    if right in coordinable and (left == right or left == right.with_feature(CONJ_FEATURE)):
        return right.with_feature(CONJ_FEATURE)
    return None


class _CategoryReader:
    """Recursive descent over ``cat := operand (slash operand)*``, ``operand := atom | (cat)``."""

    def __init__(self, text: str):
        self.text = text
        self.position = 0

    def fail(self, expected: str) -> CategorySyntaxError:
        found = self.text[self.position] if self.position < len(self.text) else "end of category"
        return CategorySyntaxError(
            f"in category {self.text!r}: expected {expected}, found {found!r}",
            offset=self.position,
            expected=expected,
        )

    def read(self) -> Category:
        category = self.category()
        if self.position != len(self.text):
            raise self.fail("a slash or the end of the category")
        return category

    def category(self) -> Category:
        category = self.operand()
        while self.position < len(self.text) and self.text[self.position] in "/\\":
            slash = self.text[self.position]
            self.position += 1
            category = Functor(category, slash, self.operand())
        return category

    def operand(self) -> Category:
        text = self.text
        if self.position < len(text) and text[self.position] == "(":
            self.position += 1
            inner = self.category()
            if self.position >= len(text) or text[self.position] != ")":
                raise self.fail("')'")
            self.position += 1
            return inner.with_feature(self.feature()) if self._at("[") else inner
        start = self.position
        while self.position < len(text) and (text[self.position].isalnum() or text[self.position] == "_"):
            self.position += 1
        if start == self.position:
            raise self.fail("an atomic category such as S, or '('")
        return Atom(text[start:self.position], self.feature() if self._at("[") else None)

    def _at(self, char: str) -> bool:
        return self.position < len(self.text) and self.text[self.position] == char

    def feature(self) -> str:
        self.position += 1
        start = self.position
        while self.position < len(self.text) and self.text[self.position].isalnum():
            self.position += 1
        if start == self.position:
            raise self.fail("a feature name")
        if not self._at("]"):
            raise self.fail("']'")
        self.position += 1
        return self.text[start:self.position - 1]
