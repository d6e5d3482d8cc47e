"""Phrases per second: the adverbs parser against NLTK's CCG chart parser, on one core.

Two fixed sets of distinct phrases are drawn with a seeded generator
(``adverbs.testing.distinct_phrases``):

``classic``
    the set this benchmark has always used: commands of degree words, adverbs and coordinators
    drawn from the first, smaller lexicon (``benchmarks/classic/``, the core and Ball-Throw as
    they were before the grammar grew), so figures compare across versions. (Since a comma
    restates, "lower, much lower" being 3 lower, the few phrases of the set that now cancel
    out are left out, and the next ones drawn take their place.) The phrases are
    parsed with the shipped grammar of today, NLTK with that first lexicon.
``grown``
    the same shapes drawn from today's lexicon, with degree words after the direction ("higher
    a bit"), "less X" and "not as X", and a filler in front of some ("please", "ok,"). NLTK
    gets an equivalent lexicon without features (it has none on complex categories) and the
    phrases without their fillers.

The adverbs parser reads each phrase from its text and returns its reading and vector
(``grammar.parse(text).vector``), every phrase once, nothing cached between phrases. NLTK's
``CCGChartParser`` parses the same phrases over an equivalent lexicon: the same words
(multiword entries glued with ``_``, since NLTK has no multiword entries; the phrases are
handed over already split into those tokens), the same categories, coordinators as NLTK's
``var\\.,var/.,var``, and the root category of each phrase (S with a verb, S\\S without). It
runs with application rules only (the combinators the adverbs grammar uses), and with NLTK's
default rule set (which adds composition, substitution and type raising). NLTK builds every
derivation tree and computes no meaning; the adverbs parser also computes the meaning and
vector, so the comparison favours NLTK. The adverbs parser builds a derivation tree only when
asked for one (``reading.derivation``); a second row times that too. NLTK's coordination
category has no ``[conj]`` feature, so it also finds the readings where a degree word scopes
over a coordination, which the adverbs grammar rules out.

The parsers are timed in interleaved rounds over chunks of each phrase set, so changes in the
machine's load weigh on all of them alike; ``--clock cpu`` times them by the process's CPU time
rather than the wall clock, which a machine shared with other work disturbs less. The ratio
reported is adverbs (parse + embed) over NLTK with application rules only.

Run::

    python benchmarks/parse_speed.py                       # 3000 phrases a set, seed 0, ball-throw
    python benchmarks/parse_speed.py --grammar fetch-slide --set grown --phrases 5000 --json
"""

from __future__ import annotations

import os

os.environ.setdefault("OMP_NUM_THREADS", "1")

import argparse
import json
import platform
import re
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

from adverbs import load_grammar
from adverbs.testing import Vocabulary, distinct_phrases, entry_text, lexicon_entries, sum_raw

GOAL_RATIO = 30.0
CLOCK = [time.perf_counter]
CLASSIC = Path(__file__).resolve().parent / "classic"
FILLERS = ("please", "ok,", "so", "now")
FEATURE = re.compile(r"\[[a-z]+\]")


def nltk_category(category) -> str | None:
    """A category in NLTK's notation, features dropped; ``None`` for words NLTK needs no
    category for (those the phrases handed to it never hold)."""
    text = str(category)
    if text in ("conj", "contrast"):
        return r"var\.,var/.,var"
    if "contrast" in text or "frame" in text or "repair" in text:
        return None
    return FEATURE.sub("", text)


def nltk_lexicon_text(grammar) -> str:
    """The grammar's lexicon in NLTK's notation (multiword entries glued with ``_``)."""
    lines = [":- S"]
    seen = set()
    for entry in lexicon_entries(grammar):
        category = nltk_category(entry.category)
        line = f"{glued(entry_text(entry))} => {category}"
        if category is not None and line not in seen:
            seen.add(line)
            lines.append(line)
    return "\n".join(lines)


def glued(text: str) -> str:
    """One NLTK token for an entry's words (a dash, which NLTK's lexicon cannot hold, is "dash")."""
    return "_".join(text.replace(",", " , ").split()).replace("-", "dash")


def nltk_tokens(phrase) -> list[str]:
    """The phrase's entries as NLTK tokens (a filler in front is left out)."""
    tokens = [glued(phrase.verb)] if phrase.verb else []
    for index, conjunct in enumerate(phrase.conjuncts):
        if index:
            tokens.append(glued(phrase.coordinators[index - 1]))
        tokens.extend(glued(word) for word in conjunct.pieces)
    return tokens


def phrase_set(
    name: str, grammar_name: str, count: int, seed: int, max_conjuncts: int, max_degrees: int
):
    """``(phrases, texts, NLTK lexicon grammar)`` of the named set (see the module docstring)."""
    rng = np.random.default_rng(seed)
    shape = dict(max_conjuncts=max_conjuncts, max_degrees=max_degrees, endings=False)
    if name == "classic":
        if grammar_name != "ball-throw":
            raise SystemExit("the classic set exists for ball-throw only")
        source = load_grammar(CLASSIC / "ball-throw.ccg")
        drawn = distinct_phrases(source, count + 100, rng, after=False, flips=False, **shape)
        # Today a comma restates ("lower, much lower" is 3 lower): each phrase's vector is the
        # one today's language gives, and the few that now cancel out are left out.
        restating = Vocabulary.from_grammar(load_grammar(grammar_name)).restating
        axes = len(source.axes)
        kept = []
        for phrase in drawn:
            raw = sum_raw(phrase.conjuncts, axes, phrase.coordinators, restating)
            if any(raw):
                kept.append(replace(phrase, raw=raw))
        kept = kept[:count]
        return kept, [p.text for p in kept], source
    source = load_grammar(grammar_name)
    drawn = distinct_phrases(source, count, rng, after=True, flips=True, **shape)
    texts = []
    for index, phrase in enumerate(drawn):
        filler = FILLERS[index % len(FILLERS)] if index % 3 == 0 else ""
        texts.append(f"{filler} {phrase.text}" if filler else phrase.text)
    return drawn, texts, source


class _RootedLexicon:
    """An NLTK lexicon whose parses are read off at a given (possibly functor) root category."""

    def __init__(self, lexicon, root):
        self._lexicon, self._root = lexicon, root

    def categories(self, word):
        return self._lexicon.categories(word)

    def start(self):
        return self._root


def nltk_parsers(grammar, rule_set):
    from nltk.ccg import chart, lexicon

    base = lexicon.fromstring(nltk_lexicon_text(grammar))
    adverb_root, _ = lexicon.augParseCategory(r"S\S", ["S"], {})
    return {
        True: chart.CCGChartParser(_RootedLexicon(base, base.start()), rule_set, max_time=None),
        False: chart.CCGChartParser(_RootedLexicon(base, adverb_root), rule_set, max_time=None),
    }


def time_adverbs(grammar, texts) -> tuple[float, int]:
    accepted = 0
    start = CLOCK[0]()
    for text in texts:
        vector = grammar.parse(text).vector
        accepted += vector.shape[0] > 0
    return CLOCK[0]() - start, accepted


def time_adverbs_with_derivation(grammar, texts) -> tuple[float, int]:
    accepted = 0
    start = CLOCK[0]()
    for text in texts:
        reading = grammar.parse(text)
        _ = reading.vector  # the vector is part of what is timed
        accepted += reading.derivation is not None
    return CLOCK[0]() - start, accepted


def time_nltk(parser_pair, token_lists, has_verb) -> tuple[float, int]:
    parsed = 0
    start = CLOCK[0]()
    for tokens, verb in zip(token_lists, has_verb):
        trees = list(parser_pair[verb].parse(tokens))
        parsed += bool(trees)
    return CLOCK[0]() - start, parsed


def measure(contenders, rounds: int, count: int) -> dict[str, tuple[float, int]]:
    """Total seconds and successes per contender, timed in interleaved chunks of the phrases.

    Each round times every contender on the same chunk in turn, so a change in the machine's
    load during the run weighs on all of them alike.
    """
    totals = {name: [0.0, 0] for name in contenders}
    bounds = np.linspace(0, count, rounds + 1).astype(int)
    for number, (low, high) in enumerate(zip(bounds[:-1], bounds[1:]), 1):
        for name, run in contenders.items():
            seconds, ok = run(low, high)
            totals[name][0] += seconds
            totals[name][1] += ok
        print(f"  round {number}/{rounds} done", file=sys.stderr)
    return {name: (seconds, ok) for name, (seconds, ok) in totals.items()}


def run_set(args, set_name: str, chart) -> dict:
    phrases, texts, source = phrase_set(
        set_name, args.grammar, args.phrases + 200, args.seed, args.max_conjuncts, args.max_degrees
    )
    phrases = phrases[: args.phrases]
    texts, warmup_texts = texts[: args.phrases], texts[args.phrases :]
    token_lists = [nltk_tokens(phrase) for phrase in phrases]
    has_verb = [phrase.verb is not None for phrase in phrases]
    tokens = sum(len(t) for t in token_lists)
    print(
        f"{set_name}: {len(texts)} distinct phrases of {args.grammar!r} (seed {args.seed}), "
        f"{tokens / len(texts):.1f} tokens each on average; e.g. {texts[0]!r}",
        file=sys.stderr,
    )

    ours = load_grammar(args.grammar)
    for text in warmup_texts:
        _ = ours.parse(text).vector
    application = nltk_parsers(source, chart.ApplicationRuleSet)
    contenders = {
        "adverbs: parse + embed (LALR)": lambda low, high: time_adverbs(ours, texts[low:high]),
        "adverbs: parse + embed + derivation tree": lambda low, high: time_adverbs_with_derivation(
            ours, texts[low:high]
        ),
        "NLTK CCGChartParser: application + coordination": lambda low, high: time_nltk(
            application, token_lists[low:high], has_verb[low:high]
        ),
    }
    if not args.skip_default:
        default = nltk_parsers(source, chart.DefaultRuleSet)
        contenders["NLTK CCGChartParser: default rule set"] = lambda low, high: time_nltk(
            default, token_lists[low:high], has_verb[low:high]
        )
    print(
        f"timing {len(contenders)} parsers in {args.rounds} interleaved rounds ...", file=sys.stderr
    )
    totals = measure(contenders, args.rounds, len(texts))
    rows = [(name, seconds, ok) for name, (seconds, ok) in totals.items()]
    rates = {name: len(texts) / seconds for name, seconds, _ in rows}
    failures = [(name, len(texts) - ok) for name, _, ok in rows if ok != len(texts)]
    wrong = sum(ours.parse(text).raw != phrase.raw for text, phrase in zip(texts, phrases))
    if wrong:
        failures.append(("adverbs (raw vector differs from the lexicon's)", wrong))
    return {
        "set": set_name,
        "phrases": len(texts),
        "example": texts[0],
        "rows": rows,
        "rates": rates,
        "ratio": rates[rows[0][0]] / rates[rows[2][0]],
        "failures": failures,
    }


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--grammar", default="ball-throw")
    parser.add_argument(
        "--set",
        choices=["classic", "grown", "both"],
        default="both",
        help="which phrase set (both by default for ball-throw, grown otherwise)",
    )
    parser.add_argument("--phrases", type=int, default=3000)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--max-conjuncts", type=int, default=3)
    parser.add_argument("--max-degrees", type=int, default=2)
    parser.add_argument(
        "--rounds",
        type=int,
        default=10,
        help="interleaved timing rounds (each parser gets every chunk once)",
    )
    parser.add_argument(
        "--skip-default", action="store_true", help="skip NLTK's (slow) default rule set"
    )
    parser.add_argument("--json", action="store_true", help="print the figures as JSON")
    parser.add_argument(
        "--clock",
        choices=["wall", "cpu"],
        default="wall",
        help="time by the wall clock (default) or the process's CPU time",
    )
    args = parser.parse_args(argv)
    CLOCK[0] = time.process_time if args.clock == "cpu" else time.perf_counter

    from nltk.ccg import chart

    names = {"both": ["classic", "grown"] if args.grammar == "ball-throw" else ["grown"]}.get(
        args.set, [args.set]
    )
    results = [run_set(args, name, chart) for name in names]
    if args.json:
        print(
            json.dumps(
                {
                    "grammar": args.grammar,
                    "seed": args.seed,
                    "python": platform.python_version(),
                    "clock": args.clock,
                    "goal_ratio": GOAL_RATIO,
                    "sets": [
                        {
                            "set": r["set"],
                            "phrases": r["phrases"],
                            "example": r["example"],
                            "rows": [
                                {
                                    "parser": name,
                                    "seconds": seconds,
                                    "phrases_per_second": r["rates"][name],
                                    "parsed": ok,
                                }
                                for name, seconds, ok in r["rows"]
                            ],
                            "ratio_to_nltk_application": r["ratio"],
                        }
                        for r in results
                    ],
                },
                indent=2,
            )
        )
    for result in results:
        if not args.json:
            rows, rates = result["rows"], result["rates"]
            application_rate = rates[rows[2][0]]
            width = max(len(name) for name, _, _ in rows)
            print(f"{result['set']} set ({result['phrases']} phrases, e.g. {result['example']!r})")
            print(
                f"{'parser'.ljust(width)}  {'phrases':>7}  {'parsed':>7}  {'seconds':>8}  "
                f"{'phrases/s':>10}  {'vs NLTK app':>11}"
            )
            for name, seconds, ok in rows:
                print(
                    f"{name.ljust(width)}  {result['phrases']:>7}  {ok:>7}  {seconds:>8.3f}  "
                    f"{rates[name]:>10.0f}  {rates[name] / application_rate:>10.2f}x"
                )
            verdict = "meets" if result["ratio"] >= GOAL_RATIO else "misses"
            print(
                f"adverbs / NLTK application-only = {result['ratio']:.1f}x ({verdict} the goal of "
                f"{GOAL_RATIO:.0f}x)\n"
            )
        for name, missing in result["failures"]:
            print(
                f"warning: {result['set']}: {name} did not parse {missing} phrases", file=sys.stderr
            )
    return 1 if any(result["failures"] for result in results) else 0


if __name__ == "__main__":
    sys.exit(main())
