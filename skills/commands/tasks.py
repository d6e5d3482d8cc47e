"""The ``adverbs tasks`` sub-command: every task this installation knows, and where it comes
from.

``adverbs tasks [--json]``
    One row per task: its name, the package that provides it, its grammar (by name; the file
    of a grammar that does not ship with adverbs is listed below the table), the axes of its
    phrases, its task space and whether it draws pictures. A task that cannot be built is
    listed with the reason.
    Exit status 0, or 1 when some task cannot be built.
"""

from __future__ import annotations

import argparse
import json

from adverbs.cli.options import EXIT_OK, EXIT_REJECTED
from adverbs.errors import AdverbError


def register_tasks(subparsers) -> None:
    """Add ``adverbs tasks``."""
    parser = subparsers.add_parser(
        "tasks",
        help="list the tasks (shipped, installed by other packages, registered)",
        description="List every task: the shipped ones and those other packages add through "
        "the 'adverbs.tasks' entry-point group, with their package, grammar, axes and task "
        "space. Exit status: 0, or 1 when some task cannot be built.",
    )
    parser.add_argument("--json", action="store_true", help="print one JSON object per task")
    parser.set_defaults(func=run_tasks)


def _space(space) -> list[dict]:
    units = tuple(space.units) + ("",) * (space.dim - len(space.units))
    return [
        {"name": n, "low": lo, "high": hi, "unit": u}
        for n, lo, hi, u in zip(space.names, space.low, space.high, units)
    ]


def describe_tasks() -> list[dict]:
    """One dictionary per known task (``name``, ``package``, ``source``, and ``grammar``,
    ``grammar_file``, ``axes``, ``task_space``, ``pictures``, or ``error``)."""
    from adverbs import list_grammars, load_grammar
    from adverbs.grammar.lexicon import resolve
    from adverbs.skills.tasks.registry import get_task, shadowed, task_sources

    rows = []
    for name, source in task_sources().items():
        row: dict[str, object] = {
            "name": name,
            "package": source.origin,
            "source": source.describe(),
        }
        try:
            task = get_task(name)
            grammar = load_grammar(task.grammar)
        except AdverbError as error:
            row["error"] = str(error)
            rows.append(row)
            continue
        shipped = str(task.grammar) in list_grammars()
        row.update(
            grammar=grammar.name,
            grammar_file=None if shipped else str(resolve(task.grammar)),
            axes=list(grammar.axes),
            task_space=_space(task.task_space),
            pictures=task.renderer is not None,
        )
        rows.append(row)
    for name, notes in shadowed().items():
        for row in rows:
            if row["name"] == name:
                row["notes"] = notes
    return rows


def format_tasks(rows: list[dict]) -> str:
    """The table ``adverbs tasks`` prints."""

    def space(row):
        return ", ".join(
            f"{c['name']} [{c['low']:g}, {c['high']:g}]" + (f" {c['unit']}" if c["unit"] else "")
            for c in row["task_space"]
        )

    table = [("task", "package", "grammar", "axes", "task space", "pictures")]
    problems, files = [], []
    for row in rows:
        if "error" in row:
            table.append((row["name"], row["package"], "-", "-", "-", "-"))
            problems.append(f"{row['name']}: {row['error']}")
            continue
        table.append(
            (
                row["name"],
                row["package"],
                row["grammar"],
                ", ".join(row["axes"]),
                space(row),
                "yes" if row["pictures"] else "text only",
            )
        )
        if row["grammar_file"]:
            files.append(f"  {row['name']}: {row['grammar_file']}")
        problems += [f"{row['name']}: {note}" for note in row.get("notes", ())]
    widths = [max(len(line[i]) for line in table) for i in range(len(table[0]) - 1)]
    lines = [
        "  ".join(cell.ljust(width) for cell, width in zip(line, widths)) + "  " + line[-1]
        for line in table
    ]
    if files:
        lines += ["grammar files:", *files]
    return "\n".join(lines + problems) + "\n"


def run_tasks(args: argparse.Namespace) -> int:
    rows = describe_tasks()
    if args.json:
        for row in rows:
            print(json.dumps(row))
    else:
        print(format_tasks(rows), end="")
    return EXIT_REJECTED if any("error" in row for row in rows) else EXIT_OK
