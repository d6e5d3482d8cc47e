"""Label files as pandas DataFrames: :func:`read_labels` (also ``adverbs.read_labels``).

A label file is JSON Lines (:mod:`adverbs.skills.labels.label_file`), so
``pandas.read_json(path, lines=True)`` loads every record of it; but which answers stand (an
answer taken back by a later ``withdrawn`` record does not, a repeat is a consistency check, not
a label) is what the file's reader decides, and :func:`read_labels` gives its decision, one row
per pair, for files of either format. pandas comes with the ``pandas`` extra
(``pip install 'adverbs[pandas]'``).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from adverbs.skills.core.protocols import TaskSpace
from adverbs.skills.labels.convert import label_records
from adverbs.skills.labels.label_file import read_label_records
from adverbs.skills.labels.records import LABEL, LabelFileError

try:
    import pandas

    HAVE_PANDAS = True
except ImportError:  # the pandas extra is not installed; read_labels says so
    HAVE_PANDAS = False

__all__ = ["read_labels", "ANSWER_COLUMNS"]

ANSWER_COLUMNS = (
    "line",
    "phrase",
    "same",
    "tau",
    "tau_prime",
    "delta",
    "pair",
    "seed",
    "labeller",
    "grammar",
    "seconds",
)
"""The columns of :func:`read_labels`'s standing answers, in order."""


def read_labels(
    path: str | Path,
    grammar: Any = None,
    task_space: TaskSpace | None = None,
    *,
    all_records: bool = False,
) -> pandas.DataFrame:
    """The standing answers of a label file, one row per pair, as a DataFrame.

    Parameters
    ----------
    path : str or Path
        A label file written by ``adverbs label`` (either format) or by hand.
    grammar : Grammar or str, optional
        The grammar the phrases are checked against (a :class:`~adverbs.Grammar`, or a shipped
        grammar's name or a grammar file's path); by default the one the file records.
    task_space : TaskSpace, optional
        When given, τ and τ' are checked to lie in it and to be the pairs their seed draws.
    all_records : bool
        Instead of the standing answers, every record of the file in order, each with its
        ``line`` and ``kind`` (``"label"`` for a labelled pair; ``"same"``, ``"repeat"``,
        ``"withdrawn"``, ``"rejected"``, ``"study"``, ...), unchecked beyond its being JSON.

    Returns
    -------
    pandas.DataFrame
        Columns :data:`ANSWER_COLUMNS`: ``phrase`` is ``None`` and ``same`` true for a pair
        called "same"; ``tau``, ``tau_prime`` and ``delta`` hold tuples of floats.

    Raises
    ------
    ImportError
        pandas is not installed.
    LabelFileError
        The file cannot be read or, checked as ``adverbs fit`` checks it, holds a malformed
        line (the message names it), or records no grammar and none was given.
    """
    if not HAVE_PANDAS:
        raise ImportError(
            "adverbs.read_labels needs pandas, which the 'pandas' extra brings: "
            "pip install 'adverbs[pandas]'"
        )
    if all_records:
        records = [{"kind": LABEL, **record} for record in label_records(path)]
        frame = pandas.DataFrame.from_records(records)
        leading = [name for name in ("line", "kind") if name in frame.columns]
        return frame[leading + [name for name in frame.columns if name not in leading]]
    records_read = read_label_records(path, _grammar(path, grammar), task_space)
    rows = [
        (
            answer.line,
            answer.phrase,
            answer.phrase is None,
            answer.tau,
            answer.tau_prime,
            None
            if answer.tau is None or answer.tau_prime is None
            else tuple(b - a for a, b in zip(answer.tau, answer.tau_prime)),
            answer.pair,
            answer.seed,
            answer.labeller,
            answer.grammar,
            answer.seconds,
        )
        for answer in records_read.answers
    ]
    return pandas.DataFrame.from_records(rows, columns=list(ANSWER_COLUMNS))


def _grammar(path: str | Path, grammar: Any):
    """``grammar`` loaded, or the grammar the file's records name."""
    from adverbs import load_grammar

    if grammar is not None:
        return load_grammar(grammar) if isinstance(grammar, (str, Path)) else grammar
    named = {
        record["grammar"]
        for record in label_records(path)
        if isinstance(record.get("grammar"), str)
    }
    if len(named) != 1:
        found = "records no grammar" if not named else f"names grammars {sorted(named)}"
        raise LabelFileError(
            path, None, f"the label file {found}: name one, read_labels(path, grammar=...)"
        )
    return load_grammar(named.pop())
