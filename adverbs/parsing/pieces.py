"""From text to pieces, and the longest match of pieces against the lexicon's trie.

Text is cut into *pieces*, runs of word characters or single other signs (:data:`PIECES`), so
nothing is ever skipped. An ellipsis between words is a pause, and a pause is a comma
(:func:`pauses_as_commas`: "higher... no, lower"). :func:`segment` is the longest-match loop
(``"a little bit"`` before ``"a little"``); :func:`segment_covering` the cut that leaves the
fewest pieces outside any entry. :mod:`adverbs.parsing.tokens` types what they find.
"""

from __future__ import annotations

import re

__all__ = [
    "PIECES",
    "DOTS",
    "pause_spans",
    "pauses_as_commas",
    "whole_pause",
    "segment",
    "segment_covering",
]

PIECES = re.compile(r"\d+|[^\W\d_]+|_+|[^\w\s]")
"""Runs of letters, runs of digits ("10cm" is "10" and "cm") and single other signs."""
DOTS = re.compile(r"[.…]+")
"""Runs of full stops and ellipsis signs: a pause when it is two or more marks (or "…") between
words ("higher... no, lower"); at the end of a phrase it is trailing punctuation like any
other. Found by one linear scan, never by backtracking (a phrase may be hostile)."""
WORD = re.compile(r"[^\W_]")


def whole_pause(text: str, piece: tuple[str, int, int]) -> tuple[str, int, int]:
    """A pause's comma piece spanning the whole ellipsis as typed."""
    word, start, end = piece
    if word != "," or text[start] == ",":
        return piece
    while end < len(text) and text[end] in ".…":
        end += 1
    return word, start, end


def pause_spans(text: str) -> list[tuple[int, int]]:
    """The ``(start, end)`` of every pause in ``text`` (see :data:`DOTS`)."""
    if "." not in text and "…" not in text:
        return []
    words = [m.start() for m in WORD.finditer(text)]
    if not words:
        return []
    first, last = words[0], words[-1]
    spans = []
    for run in DOTS.finditer(text):
        start, end = run.span()
        if (end - start >= 2 or "…" in run.group()) and first < start and end <= last:
            spans.append((start, end))
    return spans


def pauses_as_commas(text: str) -> str:
    """``text`` with every pause a comma padded to the same length (columns kept)."""
    spans = pause_spans(text)
    if not spans:
        return text
    out, position = [], 0
    for start, end in spans:
        out.append(text[position:start])
        out.append("," + " " * (end - start - 1))
        position = end
    out.append(text[position:])
    return "".join(out)


def segment(trie: dict, pieces: list[str], ends: list | None = None) -> list:
    """Longest match of lower-case ``pieces`` against ``trie``.

    Returns the payload of each token (``None`` for a piece that starts no entry); with a list
    ``ends``, appends to it the index of the piece just after each token.
    """
    payloads = []
    position, count = 0, len(pieces)
    while position < count:
        node = trie.get(pieces[position])
        found, found_end = None, position + 1
        if node is not None:
            found, children, end = node[0], node[1], position + 1
            # Walk on while the pieces still spell the start of an entry; remember the longest
            # one that is complete.
            while end < count and children:
                node = children.get(pieces[end])
                if node is None:
                    break
                end += 1
                if node[0] is not None:
                    found, found_end = node[0], end
                children = node[1]
        payloads.append(found)
        if ends is not None:
            ends.append(found_end)
        position = found_end
    return payloads


def segment_covering(trie: dict, pieces: list[str]) -> tuple[list, list[int]]:
    """Like :func:`segment`, but when the longest match leaves pieces that start no entry, the
    cut that leaves the fewest such pieces ("but" + "not as high" rather than "but not" + "as"
    + "high"); among equally good cuts, the longest entry first. Where the longest match covers
    everything, this is the longest match."""
    count = len(pieces)
    # From each piece: (pieces left uncovered, end of its token, its entry).
    best: list[tuple[int, int, object]] = [(0, count, None)] * (count + 1)
    for start in range(count - 1, -1, -1):
        choice = (best[start + 1][0] + 1, -(start + 1), None)
        node, children, end = None, trie, start
        while end < count and children:
            node = children.get(pieces[end])
            if node is None:
                break
            end += 1
            if node[0] is not None:
                choice = min(choice, (best[end][0], -end, node[0]))
            children = node[1]
        best[start] = (choice[0], -choice[1], choice[2])
    payloads, ends, position = [], [], 0
    while position < count:
        _, end, payload = best[position]
        payloads.append(payload)
        ends.append(end)
        position = end
    return payloads, ends
