r"""Choosing among a word's categories by the word after it, before the parse.

The entries of one word list form a class; most classes hold one category. For a class with
several, the rule (a decision of the language, like "degree binds tighter than and") is:

    a category that looks right (``X/Y``) is kept when the next word can begin a ``Y``,
    and then it is the only one; otherwise every category that looks right is dropped.

Tokens are tagged from the last to the first, each by the categories already chosen for the
word after it (or the end of the phrase). So "a bit higher" keeps the degree word in front,
"higher a bit" the post-posed one; on Fetch Slide "further left" is a degree word and "further"
alone an adverb; "too far to the right" flips "to the right", "too far" alone is the overshoot;
and in "slower, just a little" the comma introduces the post-posed degree word rather than
joining. Whatever categories remain (say "left": an adverb, and a positive form after "too")
are the token's terminal; the LALR(1) table decides among them from the left context.

"The next word can begin a ``Y``" uses FIRST sets of the category grammar. A class in which two
right-looking categories could both take the same next word is refused at load time with its
entries named, so the tagger is a function and every phrase keeps one reading.
"""

from __future__ import annotations

from adverbs.errors import GrammarFileError
from adverbs.language.categories import FORWARD, Category, Functor
from adverbs.language.combinators import FORWARD as FORWARD_APPLICATION


def _key(category: Category) -> str:
    return str(category)


def looks_right(category: Category) -> bool:
    return isinstance(category, Functor) and category.slash == FORWARD and category.feature is None


class Tagger:
    """The classes of a lexicon and, for each, the terminal chosen after each possible next one.

    Attributes
    ----------
    classes : dict
        Words -> the class's entries, sorted by category.
    terminal_sets : list of tuple of Category
        Every terminal: the categories a token may still have after tagging.
    choose : dict
        Category set -> list, indexed by the next token's terminal id (the last index is the
        end of the phrase), of the terminal id this token takes.
    """

    def __init__(self, lexicon, combined):
        groups: dict[tuple[str, ...], list] = {}
        for entry in lexicon.entries:
            groups.setdefault(entry.words, []).append(entry)
        self.classes: dict[tuple[str, ...], tuple] = {
            words: tuple(sorted(group, key=lambda e: _key(e.category)))
            for words, group in groups.items()
        }
        category_sets = sorted(
            {tuple(e.category for e in group) for group in self.classes.values()},
            key=lambda cs: [_key(c) for c in cs],
        )
        self.argument_first = self._argument_first(lexicon, combined)
        outputs = set()
        for categories in category_sets:
            outputs |= set(self._candidates(categories))
        self.terminal_sets = sorted(outputs, key=lambda ts: (len(ts), [_key(c) for c in ts]))
        self.terminal_id = {ts: index for index, ts in enumerate(self.terminal_sets)}
        self.end = len(self.terminal_sets)
        self.choose: dict[tuple, list[int]] = {}
        for categories in category_sets:
            self.choose[categories] = [
                self.terminal_id[self._tag(categories, nxt)] for nxt in range(self.end + 1)
            ]

    def _argument_first(self, lexicon, combined) -> dict[Category, set]:
        """For each right-looking lexical category, the lexical categories that can begin its
        argument."""
        lexical = {entry.category for entry in lexicon.entries}
        first: dict[Category, set] = {category: {category} for category in lexical}
        changed = True
        while changed:
            changed = False
            for _, children, result in combined:
                found = first.get(children[0])
                if found and not found <= first.setdefault(result, set()):
                    first[result] |= found
                    changed = True
        argument_first: dict[Category, set] = {}
        for combinator, children, _ in combined:
            if combinator is FORWARD_APPLICATION and children[0] in lexical:
                argument_first.setdefault(children[0], set()).update(first.get(children[1], ()))
        return argument_first

    @staticmethod
    def _candidates(categories) -> list[tuple]:
        right = [c for c in categories if looks_right(c)]
        rest = tuple(c for c in categories if not looks_right(c))
        return [(c,) for c in right] + [rest or tuple(right)]

    def _fitting(self, categories, nxt: int) -> list[Category]:
        if nxt == self.end:
            return []
        following = self.terminal_sets[nxt]
        return [
            c
            for c in categories
            if looks_right(c) and any(f in self.argument_first.get(c, ()) for f in following)
        ]

    def _tag(self, categories, nxt: int) -> tuple:
        fitting = self._fitting(categories, nxt)
        if len(fitting) == 1:
            return (fitting[0],)
        if len(fitting) > 1:
            entries = next(
                group
                for group in self.classes.values()
                if tuple(e.category for e in group) == categories
            )
            named = "; ".join(e.describe() for e in entries if e.category in fitting)
            first = entries[0]
            raise GrammarFileError(
                f"two categories of {first.text!r} could both take the word after it "
                f"({', '.join(map(str, self.terminal_sets[nxt]))}): {named}; "
                "the lexicon is ambiguous",
                first.source[0],
                first.source[1],
                first.column,
            )
        rest = tuple(c for c in categories if not looks_right(c))
        return rest or tuple(c for c in categories if looks_right(c))
