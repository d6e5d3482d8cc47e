"""The agreement report of :mod:`adverbs.skills.human.agreement` as text and as CSV.

The CSV has one row per file, comparison and axis, so a spreadsheet or a data-frame library
reads it as it is::

    file,labeller,compared_with,axis,pairs,sign,sign_fraction,same_level,same_level_fraction,within_one,within_one_fraction,kappa
    study/P01.jsonl,P01,study/simulated.jsonl,speed,30,28,0.933,...

``compared_with`` is the reference's path, or ``itself`` for the file's pairs shown again
(its answers the second time against the first); ``pairs`` counts the pairs with a phrase on
both sides, and an empty cell is a figure that is undefined (a kappa with one level
throughout, a fraction of no pairs). A text cell that a spreadsheet would take for a formula
(beginning with ``=``, ``+``, ``-``, ``@``, a tab or a carriage return) is written with a
``'`` before it.
"""

from __future__ import annotations

import csv
import io

__all__ = ["format_agreement", "agreement_csv", "CSV_COLUMNS"]

CSV_COLUMNS = (
    "file",
    "labeller",
    "compared_with",
    "axis",
    "pairs",
    "sign",
    "sign_fraction",
    "same_level",
    "same_level_fraction",
    "within_one",
    "within_one_fraction",
    "kappa",
)
ITSELF = "itself"


def _who(path: str, labeller: str | None) -> str:
    return path if not labeller else f"{path} ({labeller})"


def _cell(share: dict, total: int) -> str:
    if not total:
        return "-"
    return f"{share['agree']}/{total} ({100 * share['fraction']:.0f}%)"


def format_agreement(report: dict) -> str:
    """The report of :func:`~adverbs.skills.human.agreement.agreement_report` as text, one
    block per file."""
    ref = report["reference"]
    lines = [
        f"{report['task']} (grammar {report['grammar']}), seed {report['seed']}; reference "
        f"{_who(ref['path'], ref['labeller'])}: {ref['labels']} labels, {ref['same']} "
        f"called same"
    ]
    lines += _self_lines(ref.get("self"))
    for f in report["files"]:
        lines.append("")
        lines.append(
            f"{_who(f['path'], f['labeller'])}: {f['labels']} labels, {f['same']} called same"
        )
        lines.append(
            f"  pairs in common: {f['common']}, {f['compared']} with a phrase on both "
            f"sides; called same by this file only {f['same_here_only']}, by the "
            f"reference only {f['same_reference_only']}, by both {f['same_both']}"
        )
        if f["only_here"] or f["only_reference"]:
            lines.append(
                f"  pairs answered in this file only {f['only_here']}, in the reference "
                f"only {f['only_reference']}"
            )
        lines += _table(f["axes"], f["compared"])
        lines += _self_lines(f.get("self"))
    if not report["files"] and not ref.get("self"):
        lines.append("no file to compare with the reference")
    return "\n".join(lines) + "\n"


def _table(axes: dict, total: int, indent: str = "  ") -> list[str]:
    width = max(len("axis"), *(len(a) for a in axes))
    rows = [("axis", "sign", "same level", "within one", "kappa")]
    for axis, figures in axes.items():
        kappa = figures["kappa"]
        rows.append(
            (
                axis,
                _cell(figures["sign"], total),
                _cell(figures["exact"], total),
                _cell(figures["within_one"], total),
                "undefined" if kappa is None else f"{kappa:.2f}",
            )
        )
    widths = [width] + [max(len(r[c]) for r in rows) for c in range(1, 5)]
    return [
        indent + "  ".join(cell.ljust(w) for cell, w in zip(row, widths)).rstrip() for row in rows
    ]


def _self_lines(figures: dict | None) -> list[str]:
    """The block of a file's agreement with itself (its repeated pairs), if it has any."""
    if not figures:
        return []
    lines = [
        f"  with itself, on {figures['repeated']} pair(s) shown again: "
        f"{figures['compared']} with a phrase both times; called same both times "
        f"{figures['same_both']}, the first time only {figures['same_first_only']}, "
        f"the second time only {figures['same_repeat_only']}"
    ]
    if figures["compared"]:
        lines += _table(figures["axes"], figures["compared"], indent="    ")
    return lines


def _text_cell(value: str | None) -> str:
    text = "" if value is None else str(value)
    return "'" + text if text[:1] in ("=", "+", "-", "@", "\t", "\r") else text


def _figure(value) -> str:
    return "" if value is None else (f"{value:.6g}" if isinstance(value, float) else str(value))


def _rows(path: str, labeller: str | None, compared_with: str, axes: dict, total: int):
    for axis, figures in axes.items():
        yield [
            _text_cell(path),
            _text_cell(labeller),
            _text_cell(compared_with),
            _text_cell(axis),
            str(total),
            *(
                _figure(figures[key][part])
                for key in ("sign", "exact", "within_one")
                for part in ("agree", "fraction")
            ),
            _figure(figures["kappa"]),
        ]


def agreement_csv(report: dict) -> str:
    """The report of :func:`~adverbs.skills.human.agreement.agreement_report` as CSV (see the
    module docstring): each file against the reference, then each file (the reference first)
    against itself."""
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(CSV_COLUMNS)
    ref = report["reference"]
    for f in report["files"]:
        writer.writerows(_rows(f["path"], f["labeller"], ref["path"], f["axes"], f["compared"]))
    for f in [ref, *report["files"]]:
        figures = f.get("self")
        if figures:
            writer.writerows(
                _rows(f["path"], f["labeller"], ITSELF, figures["axes"], figures["compared"])
            )
    return out.getvalue()
