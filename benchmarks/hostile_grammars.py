"""How long hostile grammar files take to load or be refused (each should take under a second).

The files are those of ``tests/test_hostile_grammars.py``, written to a temporary folder:
overlapping multiword entries of 16 and of 24 words, a category nested 600 parentheses deep,
300 chained slashes, an include chain 1,200 files deep, and 100 distinct categories. For each
the script prints whether it loaded or was refused (with the file:line:col of the refusal) and
the wall time, in process, after one warm-up load of a shipped grammar.

Run::

    python benchmarks/hostile_grammars.py
"""

from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

import adverbs

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from test_hostile_grammars import chained, included, many_categories, nested, overlapping


def main() -> int:
    adverbs.load_grammar("fetch-slide")
    with tempfile.TemporaryDirectory() as folder:
        cases = {
            "16 overlapping multiword entries": lambda p: overlapping(p, 16),
            "24 overlapping multiword entries": lambda p: overlapping(p, 24),
            "a category 600 parentheses deep": nested,
            "300 chained slashes": chained,
            "an include chain 1,200 files deep": included,
            "100 distinct categories": many_categories,
        }
        slowest = 0.0
        for number, (name, make) in enumerate(cases.items()):
            where = Path(folder) / str(number)
            where.mkdir()
            path = make(where)
            start = time.perf_counter()
            try:
                grammar = adverbs.load_grammar(str(path))
                outcome = f"loaded ({len(grammar.lexicon)} entries)"
            except adverbs.GrammarFileError as error:
                outcome = f"refused at {Path(error.path).name}:{error.line}:{error.column}"
            seconds = time.perf_counter() - start
            slowest = max(slowest, seconds)
            print(f"{name:36}  {seconds:7.3f} s  {outcome}")
    print(f"slowest: {slowest:.3f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
