"""``adverbs coverage``: shares, mismatches, rejections, unknown words, JSON and exit statuses."""

from __future__ import annotations

import contextlib
import io
import json

from adverbs.cli.main import main

LINES = [
    "a little higher\t1,0",
    "too far left\t0, 2",
    "higer",
    "much more to the left\t0,-2",
    "closer\tERR",
    "# a comment, and a blank line",
    "",
    "blorp blorp higher",
    "a bit more to the right",
]


def run(*argv) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        status = main(["coverage", *argv])
    return status, out.getvalue(), err.getvalue()


def phrases(tmp_path, lines) -> str:
    path = tmp_path / "phrases.txt"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return str(path)


def test_the_report_gives_shares_mismatches_rejections_and_unknown_words(tmp_path):
    status, out, _ = run("-g", "fetch-slide", phrases(tmp_path, LINES))
    assert status == 1
    assert "7 phrases" in out
    assert "parsed:   4/7 (57.1%)" in out
    assert "matches:  3/4 (75.0%)" in out
    assert "line 4: 'much more to the left'  expected 0,-2  got 0,-3 (3·left)" in out
    assert "UnknownWordError" in out and "e.g. line 3 'higer' (column 1)" in out
    assert "unknown words by frequency:\n  blorp 2, higer 1" in out


def test_json_holds_the_same_figures(tmp_path):
    status, out, _ = run("-g", "fetch-slide", phrases(tmp_path, LINES), "--json")
    report = json.loads(out)
    assert status == 1
    assert (report["phrases"], report["parsed"], report["expected"], report["matched"]) == (
        7,
        4,
        4,
        3,
    )
    assert [m["line"] for m in report["mismatches"]] == [4]
    assert report["mismatches"][0]["expected"] == [0, -2] and report["mismatches"][0]["raw"] == [
        0,
        -3,
    ]
    assert report["rejections"] == {"UnknownWordError": 3}
    assert report["unknown_words"] == [["blorp", 2], ["higer", 1]]
    assert all(1 <= r["error"]["column"] <= len(r["phrase"]) for r in report["rejected"])


def test_every_expectation_met_exits_0(tmp_path):
    status, out, _ = run(
        "-g", "ball-throw", phrases(tmp_path, ["too fast\t-2,0", "higer\tERR", "faster"])
    )
    assert status == 0 and "matches:  2/2 (100.0%)" in out


def test_a_malformed_expectation_names_its_line_and_exits_2(tmp_path):
    status, out, err = run("-g", "ball-throw", phrases(tmp_path, ["faster\t2,0", "higher\t1"]))
    assert status == 2 and out == "" and "phrases.txt:2" in err and "2 axes" in err
    status, _, err = run("-g", "ball-throw", phrases(tmp_path, ["faster\tfast"]))
    assert status == 2 and "phrases.txt:1" in err and "ERR" in err


def test_a_missing_file_or_grammar_exits_2(tmp_path):
    status, _, err = run("-g", "ball-throw", str(tmp_path / "missing.txt"))
    assert status == 2 and "missing.txt" in err
    status, _, err = run("-g", "no-such-grammar", phrases(tmp_path, ["faster"]))
    assert status == 2 and "no-such-grammar" in err
