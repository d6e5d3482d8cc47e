"""Units and measured axes, as a grammar file declares them, checked with file, line and column.

::

    unit m: m, metre, metres, meter, meters        # a base unit: a kind of quantity
    unit cm = 1/100 m: cm, centimetre, centimetres # a unit worth a fraction of another
    unit in = 0.0254 m: inch, inches               # factors: integers, decimals, fractions
    measure vertical, horizontal in m up to 0.6    # the unit of each axis's amounts and the
                                                   # largest quantity the axis takes

A unit converts to the base unit at the end of its chain (``unit ft = 12 in`` works once
``in`` is declared); an axis measured in a unit takes quantities of any unit of the same base.
Refused: a unit declared twice, a unit word that names two units (or is also a lexicon entry
or filler), a factor that is not positive, a unit converting to one not declared before it,
an unknown axis or unit in a ``measure``, an axis measured twice, a range that is not
positive.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction

from adverbs.errors import GrammarFileError
from adverbs.language.meanings import AxisMeasure

__all__ = ["Unit", "UnitTable", "unit_table"]


@dataclass(frozen=True)
class Unit:
    """A unit: its ``name``, the ``base`` unit it converts to, and its ``factor`` in it."""

    name: str
    base: str
    factor: Fraction


@dataclass
class UnitTable:
    """The units of a grammar: unit words to units, and each axis's measure (or ``None``)."""

    units: dict[str, Unit] = field(default_factory=dict)
    words: dict[tuple[str, ...], str] = field(default_factory=dict)
    measures: tuple = ()

    @property
    def longest(self) -> int:
        return max((len(words) for words in self.words), default=0)

    def __bool__(self) -> bool:
        return bool(self.units)

    def describe(self) -> str:
        """The declared units, for messages: ``m, cm, mm, in``."""
        return ", ".join(self.units)


def _fault(statement, message: str, line=None, column=None) -> GrammarFileError:
    return GrammarFileError(
        message, statement.path, line or statement.line, column or statement.column
    )


def unit_table(statements, axes: dict[str, int], taken) -> UnitTable:
    """The units and measures of ``statements``.

    ``axes`` maps axis names to their index; ``taken`` holds the word tuples of lexicon
    entries and fillers, which a unit word may not be.
    """
    table = UnitTable()
    measures: list = [None] * len(axes)
    for statement in statements:
        if statement.kind == "unit":
            name, factor, other, words = statement.values
            if name in table.units:
                raise _fault(statement, f"unit {name!r} is declared twice")
            if factor is None:
                unit = Unit(name, name, Fraction(1))
            else:
                value, line, column = factor
                if value <= 0:
                    raise _fault(
                        statement, f"unit {name!r}: a factor must be positive", line, column
                    )
                other_name, line, column = other
                if other_name not in table.units:
                    known = ", ".join(table.units) or "none yet"
                    raise _fault(
                        statement,
                        f"unit {name!r} converts to {other_name!r}, which is not declared "
                        f"before it (declared: {known})",
                        line,
                        column,
                    )
                base = table.units[other_name]
                unit = Unit(name, base.base, value * base.factor)
            table.units[name] = unit
            for word, line, column in words:
                key = tuple(word.lower().replace(",", " , ").split())
                if key in table.words:
                    raise _fault(
                        statement,
                        f"the word {word!r} names two units ({table.words[key]!r} and {name!r})",
                        line,
                        column,
                    )
                if key in taken:
                    raise _fault(
                        statement,
                        f"the unit word {word!r} is also a lexicon entry or filler",
                        line,
                        column,
                    )
                table.words[key] = name
        elif statement.kind == "measure":
            names, (unit_name, unit_line, unit_column), (maximum, line, column) = statement.values
            if unit_name not in table.units:
                known = ", ".join(table.units) or "none"
                raise _fault(
                    statement,
                    f"no unit {unit_name!r} is declared before this line (declared: {known})",
                    unit_line,
                    unit_column,
                )
            if maximum <= 0:
                raise _fault(statement, "the largest quantity must be positive", line, column)
            unit = table.units[unit_name]
            for axis, axis_line, axis_column in names:
                if axis not in axes:
                    raise _fault(
                        statement,
                        f"unknown axis {axis!r} (axes: {', '.join(axes)})",
                        axis_line,
                        axis_column,
                    )
                if measures[axes[axis]] is not None:
                    raise _fault(
                        statement, f"axis {axis!r} is measured twice", axis_line, axis_column
                    )
                measures[axes[axis]] = AxisMeasure(unit.name, unit.base, unit.factor, maximum)
    table.measures = tuple(measures)
    return table
