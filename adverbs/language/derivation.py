r"""Derivations: the tree of combinator steps that builds a phrase, and its printers.

A :class:`Leaf` is a lexical token (its words, column, category, meaning); a :class:`Step` is one
application of a combinator, with the rule symbol (``>`` forward application, ``<`` backward
application, ``<Φ>`` coordination), the resulting category and meaning and its children.
Printers return strings (``to_text``) or JSON-able dicts (``to_json``)::

    (S\S)[conj]  <Φ>  1·higher + 3·left
    ├── S\S  >  1·higher
    │   ├── (S\S)/(S\S)  "a little"
    │   └── S\S  "higher"
    ├── conj  "and"
    └── S\S  >  3·left
        ...
"""

from __future__ import annotations

from dataclasses import dataclass

from adverbs.language.categories import Category
from adverbs.language.combinators import COMBINATORS
from adverbs.language.meanings import LastStep, Measure, Negated, Previous
from adverbs.language.semantics import Repaired, Restatement, Scale, Shift, Skill

RULE_NAMES = {combinator.symbol: combinator.name for combinator in COMBINATORS}


def _amount(value, measure) -> str:
    number = f"{float(abs(value)):.6g}"
    return f"{number} {measure.unit}" if measure is not None else number


def describe_meaning(meaning, axes, poles, measures=None) -> str:
    """A meaning in words: ``1·higher + 3·left`` for a displacement (``2·right (0.04 m)`` with
    an amount), ``×1/2`` for a degree, ``4 cm`` for a quantity, ``not 2·lower`` for a negated
    command."""
    measures = measures or (None,) * len(axes)
    if isinstance(meaning, Skill):
        shift = (
            "" if meaning.shift is None else describe_meaning(meaning.shift, axes, poles, measures)
        )
        if not meaning.verb:
            return shift
        return f"{meaning.verb}({shift})" if shift else meaning.verb
    if isinstance(meaning, Shift):
        parts = []
        for index, (axis, value) in enumerate(zip(axes, meaning.raw)):
            if value:
                positive, negative = poles[axis]
                part = f"{abs(value)}·{positive if value > 0 else negative}"
                amount = meaning.amount(index)
                if amount is not None:
                    part += f" ({_amount(amount, measures[index])})"
                parts.append(part)
        return " + ".join(parts) if parts else "0"
    if isinstance(meaning, LastStep):
        return describe_meaning(meaning.shift, axes, poles, measures) + " (after the last step)"
    if isinstance(meaning, Scale):
        return f"×{meaning.value}"
    if isinstance(meaning, Measure):
        return meaning.text
    if isinstance(meaning, Negated):
        return "not " + describe_meaning(meaning.shift, axes, poles, measures)
    if isinstance(meaning, Previous):
        return "the last step"
    if isinstance(meaning, (Restatement, Repaired)):
        return describe_meaning(meaning.shift, axes, poles, measures)
    return "and" if getattr(meaning, "word", "and") == "and" else "—"


@dataclass(frozen=True)
class Leaf:
    text: str
    column: int
    category: Category
    meaning: object

    @property
    def children(self) -> tuple:
        return ()


@dataclass(frozen=True)
class Step:
    rule: str
    category: Category
    meaning: object
    children: tuple


class Derivation:
    """The derivation of one reading; ``axes`` and ``poles`` name the meanings it prints."""

    def __init__(self, root, axes, poles, measures=None):
        self.root = root
        self.axes = tuple(axes)
        self.poles = dict(poles)
        self.measures = tuple(measures) if measures is not None else (None,) * len(self.axes)

    def leaves(self) -> list[Leaf]:
        found, stack = [], [self.root]
        while stack:
            node = stack.pop()
            if isinstance(node, Leaf):
                found.append(node)
            else:
                stack.extend(reversed(node.children))
        return found

    def steps(self) -> list[Step]:
        """The combinator steps, bottom-up, left to right."""
        found, stack = [], [(self.root, False)]
        while stack:
            node, expanded = stack.pop()
            if isinstance(node, Leaf):
                continue
            if expanded:
                found.append(node)
            else:
                stack.append((node, True))
                stack.extend((child, False) for child in reversed(node.children))
        return found

    @property
    def rules(self) -> list[str]:
        return [step.rule for step in self.steps()]

    def _label(self, node) -> str:
        if isinstance(node, Leaf):
            return f'{node.category}  "{node.text}"'
        meaning = describe_meaning(node.meaning, self.axes, self.poles, self.measures)
        return f"{node.category}  {node.rule}  {meaning}"

    def to_text(self) -> str:
        """The tree, one constituent a line, with category, rule symbol and meaning."""
        lines = []
        stack = [(self.root, "", "", True)]
        while stack:
            node, prefix, branch, last = stack.pop()
            lines.append(prefix + branch + self._label(node))
            children = node.children
            extension = prefix + ("" if not branch else ("    " if last else "│   "))
            for index in range(len(children) - 1, -1, -1):
                is_last = index == len(children) - 1
                stack.append((children[index], extension, "└── " if is_last else "├── ", is_last))
        return "\n".join(lines)

    @property
    def _names(self):
        return self.axes, self.poles, self.measures

    def to_json(self) -> dict:
        """The tree as nested dicts: ``category``, ``rule`` and ``children``, or ``word`` at a
        leaf.
        """

        def convert(node):
            if isinstance(node, Leaf):
                return {
                    "category": str(node.category),
                    "word": node.text,
                    "column": node.column,
                    "meaning": describe_meaning(node.meaning, *self._names),
                }
            return {
                "category": str(node.category),
                "rule": node.rule,
                "meaning": describe_meaning(node.meaning, *self._names),
                "children": [convert(child) for child in node.children],
            }

        return convert(self.root)

    def __str__(self) -> str:
        return self.to_text()
