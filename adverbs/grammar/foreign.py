"""The adverbs and verbs of other skills' grammar files, recognised to be refused by name.

"to the left" on Ball-Throw is a word of Fetch Slide: it is refused as such
(:class:`~adverbs.errors.ForeignWordError`), rather than as an unknown word.
"""

from __future__ import annotations

from pathlib import Path

from adverbs.errors import GrammarFileError
from adverbs.grammar.includes import CORE_NAME, read_statements

__all__ = ["foreign_words"]

NOT_FOREIGN = {"scale", "comparative", "previous", "conj", "restate", "contrast", "frame", "repair"}


def foreign_words(paths, own) -> dict[tuple[str, ...], tuple[str, str]]:
    """Adverbs and verbs of other skills: words -> (kind, skill names): "fetch-slide", or
    "fetch-place and fetch-slide" for words of two."""
    found: dict[tuple[str, ...], tuple[str, list[str]]] = {}
    for path in paths:
        try:
            statements, _ = read_statements([path])
        except GrammarFileError:
            continue
        skill = next(
            (s.values[0] for s in statements if s.kind == "grammar" and s.values[0] != CORE_NAME),
            Path(path).stem,
        )
        for statement in statements:
            if statement.kind != "entry" or statement.path != str(path):
                continue
            heads = {t[0] for t in statement.values[2][0]}
            if heads & NOT_FOREIGN:
                continue
            kind = "verb" if heads == {"verb"} else "adverb"
            for phrase in statement.values[0]:
                words = _words_of(phrase)
                if words and not _covered(words, own):
                    skills = found.setdefault(words, (kind, []))[1]
                    if skill not in skills:
                        skills.append(skill)
    return {words: (kind, _joined(skills)) for words, (kind, skills) in found.items()}


def _joined(names: list[str]) -> str:
    return names[0] if len(names) == 1 else f"{', '.join(names[:-1])} and {names[-1]}"


def _covered(words, own) -> bool:
    """Whether ``words`` can be cut into word lists of this grammar's own (then they are read
    as those, never refused as another skill's)."""
    reachable = {0}
    for start in range(len(words)):
        if start in reachable:
            reachable.update(
                stop for stop in range(start + 1, len(words) + 1) if words[start:stop] in own
            )
    return len(words) in reachable


def _words_of(phrase: str) -> tuple[str, ...]:
    return tuple(phrase.lower().replace(",", " , ").split())
