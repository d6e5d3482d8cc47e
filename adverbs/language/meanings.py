r"""The meanings of a conversation: quantities, references to the last step, repairs, negation.

**Quantities.** A :class:`Measure` ("4 cm", "half a second") has the category of a degree word,
before or after the direction. Applied to an adverb it leaves the displacement on the paper's
scale as it is (a quantity names a direction at the degree its degree words give, bare by
default) and sets the axis's *amount*: the measured change along the axis's positive direction,
in the unit the grammar declares for the axis (:class:`AxisMeasure`). "4 cm to the left" on an
axis measured in metres is raw ``-2`` with amount ``-1/25``. A quantity needs a direction along
one axis, a unit of that axis's kind, and at most the axis's range.

**The last step.** A phrase may refer to the previous correction, the context ``P`` (a
:class:`~adverbs.language.semantics.Shift`, amounts included). A lexicon entry's meaning
:class:`Previous` is resolved against it when the phrase is parsed:

- ``{previous Q}``: ``Q·P``: "reverse that" (-1), "half way back" (-1/2), "too far" after a
  step (-1/2); degree words multiply as usual ("back a bit" = -1/2·P); ``{previous 1}`` ("once
  more", "that way") is the step itself, a :class:`LastStep` a comparative compares with
  ("further that way" = 3/2·P);
- ``{previous more}``, ``{previous less}``: a :class:`LastStep` compared ("more of that" =
  3/2·P);
- the elided step: a degree word with nothing to modify takes the last step ("a bit more",
  "less", "again"; :mod:`adverbs.parsing.ellipsis`).

A step compares with the last one: ``LastStep(P, sign, size)`` is ``P·(1 + sign·size/2)``. A
comparative sets the sign (+1 "more", -1 "less" and the other flips) and degree words the
size: "more" = 3/2·P, "a bit more" = 5/4·P, "much more" = 7/4·P, "less" = 1/2·P, "a bit
less" = 3/4·P, "much less" = 1/4·P; a degree word alone is a comparative ("a little" = "a
little more"), and a word of scale 1 alone ("again") repeats the step.

**Repairs and negation.** :func:`repair` replaces what came before on the axes the repair
names ("up, no, down" = down; "much higher, no, a little" = a little higher; axes the repair
does not name are kept). :func:`negation` marks a negated command, which names no displacement
of its own; :func:`negated_contrast` resolves it: "not lower but higher" is "higher", "not much
higher, just a little" is "a little higher".
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

from adverbs.language.semantics import (
    BARE,
    CONTEXT,
    CONTRADICTION,
    FUNCTOR,
    QUANTITY,
    MeaningError,
    Repaired,
    Scale,
    Shift,
    Skill,
    as_shift,
)

__all__ = [
    "AxisMeasure",
    "Measure",
    "Previous",
    "LastStep",
    "Negated",
    "repair",
    "negation",
    "negated_contrast",
    "resolve",
]


@dataclass(frozen=True)
class AxisMeasure:
    """How one axis is measured: its ``unit`` (a unit name the grammar declares), the unit's
    ``base`` (the kind: ``m``, ``s``), ``factor`` (the unit in base units) and the largest
    quantity the axis takes, ``maximum`` in the axis's unit (the task's range)."""

    unit: str
    base: str
    factor: Fraction
    maximum: Fraction


@dataclass(frozen=True)
class Measure:
    """A quantity: ``value`` in ``base`` units, said as ``text`` ("4 cm"); ``measures`` holds
    one :class:`AxisMeasure` (or ``None``) per axis of the grammar; ``columns`` are where the
    number and the unit stand (1-based, 0 when unknown)."""

    value: Fraction
    base: str
    text: str
    measures: tuple
    columns: tuple[int, int] = (0, 0)

    is_measure = True

    def amount_on(self, axis: int, sign: int) -> Fraction:
        """The signed amount on ``axis`` in that axis's unit, or :class:`MeaningError`."""
        measure = self.measures[axis] if axis < len(self.measures) else None
        number_column, unit_column = self.columns
        if measure is None:
            raise MeaningError(
                f"{self.text!r}: this axis takes no quantity (the grammar declares no unit for "
                "it); say 'a little', 'much' or nothing",
                FUNCTOR,
                QUANTITY,
                unit_column or None,
            )
        if measure.base != self.base:
            unit = (
                measure.unit
                if measure.unit == measure.base
                else (f"{measure.unit} ({measure.base})")
            )
            raise MeaningError(
                f"{self.text!r} is a quantity in {self.base}, and this axis is measured in {unit}",
                FUNCTOR,
                QUANTITY,
                unit_column or None,
            )
        amount = self.value / measure.factor
        if amount > measure.maximum:
            raise MeaningError(
                f"{self.text!r} is more than this axis's whole range "
                f"({_number(measure.maximum)} {measure.unit})",
                FUNCTOR,
                QUANTITY,
                number_column or None,
            )
        return amount if sign > 0 else -amount

    def apply(self, meaning):
        """The adverb (or description) with this quantity as its amount."""
        if isinstance(meaning, Skill):
            raise MeaningError("a quantity goes with a direction", FUNCTOR, CONTRADICTION)
        shift = as_shift(meaning)
        named = shift.named
        if len(named) != 1:
            raise MeaningError(
                f"{self.text!r} needs a direction along one axis; give each axis its own "
                "quantity ('3 cm up and 5 cm left')",
                FUNCTOR,
                QUANTITY,
            )
        axis = named[0]
        if shift.amount(axis) is not None:
            raise MeaningError(
                f"{self.text!r}: this direction has a quantity already; give it one",
                FUNCTOR,
                QUANTITY,
            )
        amounts = list(shift.amounts or (None,) * len(shift.numerators))
        amounts[axis] = self.amount_on(axis, 1 if shift.numerators[axis] > 0 else -1)
        return shift.with_amounts(amounts)

    def scale_by(self, scale: Scale):
        if scale.value == 1:  # a comma before it: "a bit higher, about 1 m"
            return self
        raise MeaningError("a quantity says how far by itself", FUNCTOR, CONTRADICTION)


def _number(value: Fraction) -> str:
    return str(value.numerator) if value.denominator == 1 else f"{float(value):g}"


@dataclass(frozen=True)
class LastStep:
    """The last step compared with: ``previous · (1 + sign · size / 2)`` (see the module
    docstring); ``sign`` 0 is the step itself, not yet compared."""

    previous: Shift
    sign: int = 0
    size: Fraction = Fraction(0)

    @property
    def shift(self) -> Shift:
        factor = 1 + self.sign * self.size / 2
        return self.previous.scaled(factor.numerator, factor.denominator)

    def scale_by(self, scale: Scale) -> LastStep:
        value = scale.value
        if self.sign == 0:
            if value < 0:
                return LastStep(self.previous, -1, -value)
            if scale.comparative or value != 1:
                return LastStep(self.previous, 1, value)
            return self
        if value < 0:
            return LastStep(self.previous, -self.sign, self.size * -value)
        return LastStep(self.previous, self.sign, self.size * value)

    def apply(self, skill: Skill) -> Skill:
        return self.shift.apply(skill)


@dataclass(frozen=True)
class Previous:
    """A reference to the last step, unresolved: ``factor`` times it, or a comparative
    (``comparative`` +1 "more", -1 "less"); ``fallback`` is what the entry means when there is
    no last step (``None``: the phrase then needs one)."""

    factor: Fraction | None = Fraction(1)
    comparative: int = 0
    fallback: Shift | None = None

    def resolve(self, previous: Shift | None):
        if previous is None:
            return self.fallback
        if self.comparative:
            return LastStep(previous, self.comparative, Fraction(1))
        factor = Fraction(self.factor if self.factor is not None else 1)
        if factor == 1:
            # The last step itself, which a comparative compares with ("further that way").
            return LastStep(previous)
        return previous.scaled(factor.numerator, factor.denominator)

    def scale_by(self, scale: Scale):
        raise MeaningError("this refers to the last step", FUNCTOR, CONTEXT)


ELIDED = Previous(None)
"""The meaning of the step a degree word with nothing to modify takes ("a bit more")."""


def resolve(meaning, previous: Shift | None):
    """A lexicon meaning with any reference to the last step resolved against ``previous``;
    ``None`` when it needs a last step and there is none."""
    if meaning is ELIDED:
        return None if previous is None else LastStep(previous)
    if isinstance(meaning, Previous):
        return meaning.resolve(previous)
    return meaning


@dataclass(frozen=True)
class Negated:
    """A negated command ("not lower"): it names no displacement of its own."""

    shift: Shift

    def apply(self, skill):
        raise MeaningError("negation names no displacement", FUNCTOR, CONTRADICTION)

    def scale_by(self, scale: Scale) -> Shift:
        """A degree word after a negated command: its direction at that degree."""
        return _redegreed(self.shift, scale)


def negation(word, command) -> Negated:
    """``<N>``: "not X" (only ever the first part of a contrast)."""
    return Negated(as_shift(command))


def _degree_of(meaning):
    return isinstance(meaning, Scale) or getattr(meaning, "is_measure", False)


def _redegreed(shift: Shift, degree) -> Shift:
    """``shift``'s direction on each axis it names, at the degree (or quantity) ``degree``."""
    size = degree.value if isinstance(degree, Scale) else Fraction(1)
    values = [Fraction(BARE) * size * (1 if n > 0 else -1) if n else 0 for n in shift.numerators]
    redone = Shift.from_fractions(values)
    if isinstance(degree, Scale):
        return redone
    return degree.apply(redone)


def negated_contrast(negated: Negated, word, right):
    """``X[n] conj Y``: Y, when X is Y's opposite or names its direction at another degree;
    a degree word for Y gives X's direction at that degree."""
    denied = negated.shift
    if _degree_of(right):
        return _redegreed(denied, right)
    asserted = as_shift(right)
    same_direction = set(denied.named) == set(asserted.named) and all(
        (a > 0) == (b > 0) for a, b in zip(denied.numerators, asserted.numerators) if a or b
    )
    if denied.is_opposite_of(asserted) or (same_direction and denied.raw != asserted.raw):
        return asserted
    raise MeaningError(
        "'not X but Y' needs X to be the opposite of Y, or Y's direction at another degree "
        "('not lower but higher', 'not much higher, just a little')",
        2,
    )


def repair(left, marker, right):
    """``<R>``: what follows the marker replaces what came before on the axes it names; a
    degree word (or quantity) after the marker gives what came before its degree."""
    skill = left if isinstance(left, Skill) else None
    before = skill.shift if skill is not None else as_shift(left)
    if before is None:
        raise MeaningError("there is nothing before the repair to replace", 1)
    if _degree_of(right):
        if before.is_zero:
            raise MeaningError("there is no direction before the repair to give a degree", 2)
        after = _redegreed(before, right)
    else:
        after = as_shift(right)
    repaired = Repaired(before, after)
    return Skill(skill.verb, repaired.shift) if skill is not None else repaired
