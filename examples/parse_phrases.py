"""Parse a few corrections with the adverbs API and print what a grounding would receive.

Run from the repository root::

    python examples/parse_phrases.py
"""

from __future__ import annotations

from pathlib import Path

from adverbs import PhraseError, load_grammar

GRIPPER = Path(__file__).with_name("gripper.ccg")


def show(grammar, phrase: str) -> None:
    try:
        reading = grammar.parse(phrase)
    except PhraseError as error:
        print(f"{phrase!r:45} rejected at column {error.column}: {error.message}")
        return
    raw = ", ".join(str(value) for value in reading.raw)
    vector = ", ".join(f"{value:+.3f}" for value in reading.vector)
    print(f"{phrase!r:45} {reading.meaning:28} raw [{raw}]  vector [{vector}]")


def main() -> None:
    fetch = load_grammar("fetch-slide")
    print(f"{fetch.name}: axes {', '.join(fetch.axes)}")
    for phrase in [
        "A little higher and much more to the left",
        "hit the puck a bit to the right!",
        "much lower, to the right",
        "higer",
        "higher and lower",
    ]:
        show(fetch, phrase)

    print()
    print(fetch.parse("a little higher and much more to the left").derivation.to_text())

    # A new axis is one file: loaded over a shipped skill, its axis comes after the others,
    # so every vector of the old phrases keeps its meaning on the old axes.
    throw = load_grammar("ball-throw", extra=[GRIPPER])
    print()
    print(f"{throw.name} + {GRIPPER.name}: axes {', '.join(throw.axes)}")
    for phrase in ["throw it a little faster", "much tighter and slightly lower", "to the left"]:
        show(throw, phrase)


if __name__ == "__main__":
    main()
