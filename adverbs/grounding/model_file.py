"""Model files: a grounding saved as its recipe, in JSON, so that reading one runs no code.

A model file holds what a grounding was fitted on and how, never the fitted objects; loading
fits the recipe again (:func:`adverbs.grounding.estimator.load_grounding`), which gives the same
model. Version 2 of the format (adverbs 0.2.0; version 1 files were pickles and are refused
unread)::

    {
     "format": "adverbs-grounding",
     "version": 2,
     "grammar": "ball-throw",
     "axes": ["speed", "height"],
     "task_space": {"low": [1.0, -15.0], "high": [4.0, 15.0]},
     "regressor": {"name": "mlp", "random_state": 0, "params": {"alpha": 1.0, ...}},
     "training": {
      "pairs": [{"tau": [2.1, -3.0], "vector": [-0.333, 1.0], "delta": [-0.4, 12.5],
                 "phrase": "a little faster and much higher"}, ...],
      "delta_1d": false,
      "sha256": "9f2c...",
      "fitted_steps": [[-0.39, 12.1], ...]
     },
     "held_out": {"folds": 5, "mean_abs_error": [0.282, 2.41],
                  "no_step_mean_abs_error": [1.12, 11.6]},
     "versions": {"adverbs": "0.2.0", "scikit-learn": "1.9.1", "numpy": "2.4.6", "python": "3.11.7"}
    }

``grammar`` (text or null) and ``axes`` (the grammar's axes, the order of every ``vector``)
say what the grounding was fitted for; a grammar of another name or other axes is refused when
the file is loaded. ``task_space`` (or null; either bound may be null) is the box every
predicted ``τ + δτ`` is clipped into. ``regressor`` names one of
:data:`adverbs.grounding.estimator.REGRESSORS` and the seed of its randomness; ``params`` records
that regressor's parameters (nested estimators and kernels as their ``repr``), and a file whose
parameters differ from those this version builds is refused, since refitting it would give another
model. Each pair is one training tuple: the task parameter ``tau``, the phrase's normalised
``vector``, the step ``delta`` (δτ) and, when known, the ``phrase`` itself. ``delta_1d`` says the
grounding was fitted on a 1-D target. ``sha256`` is the SHA-256 of the training inputs ``[τ, l]``
followed by the targets ``δτ``, as little-endian float64, row by row; a file whose pairs do not
match it is refused. ``fitted_steps`` are the saved model's unclipped steps at the training inputs;
with the same libraries the refitted model gives the same, bit for bit, and where it does not
(another numerical library may round otherwise) loading warns with a ``RefitWarning`` saying by how
much. The optional ``held_out`` is the cross-validated error ``adverbs fit`` measured, beside that
of predicting no step; ``versions`` records the libraries that wrote the file. Numbers are JSON
numbers (floats written exactly, as Python's ``repr``); NaN and infinities are refused, and so is
any key not listed here.

Reading is bounded: at most :data:`MAX_FILE_BYTES` bytes, JSON nested at most
:data:`adverbs.io.bounded_json.MAX_DEPTH` deep, integers of at most
:data:`adverbs.io.bounded_json.MAX_INT_DIGITS` digits, :data:`MAX_PAIRS` pairs, numbers within
±:data:`MAX_MAGNITUDE`. Every fault is a :class:`~adverbs.errors.ModelFileError` naming the
file and the key (or line and column) it is about.
"""

from __future__ import annotations

import json
import pickletools
from pathlib import Path
from typing import Any

import adverbs.io.bounded_json as bounded_json
from adverbs.errors import ModelFileError
from adverbs.grounding.model_schema import (
    FORMAT,
    MAX_COORDINATES,
    MAX_FILE_BYTES,
    MAX_MAGNITUDE,
    MAX_PAIRS,
    MAX_PARAMS,
    MAX_TEXT,
    REFIT,
    SINCE,
    VERSION,
    check_document,
    training_arrays,
    training_sha256,
)
from adverbs.io.atomic import write_text

__all__ = [
    "FORMAT",
    "VERSION",
    "SINCE",
    "REFIT",
    "MAX_FILE_BYTES",
    "MAX_PAIRS",
    "MAX_COORDINATES",
    "MAX_TEXT",
    "MAX_PARAMS",
    "MAX_MAGNITUDE",
    "read_document",
    "write_document",
    "check_document",
    "training_arrays",
    "training_sha256",
]


def _pickle_protocol(data: bytes) -> int | None:
    """The pickle protocol ``data`` is written in, or None; nothing is unpickled."""
    if len(data) >= 2 and data[0] == 0x80 and data[1] <= 5:
        return data[1]  # the PROTO opcode that opens every pickle of protocol 2 and later
    # Protocols 0 and 1 have no header: recognise a stream of pickle opcodes ending in STOP.
    # pickletools only disassembles; it never imports or calls what the stream names.
    if not data.rstrip().endswith(b"."):
        return None
    last = None
    try:
        for opcode, _argument, _offset in pickletools.genops(data):
            last = opcode.name
    except ValueError:
        return None
    return 0 if last == "STOP" else None  # protocol 0 or 1: the opcodes do not say which


def _label_file(path) -> ModelFileError:
    return ModelFileError(
        path,
        "this is a label file (JSON Lines), not a model file; fit a "
        "model on it with 'adverbs fit TASK --labels FILE --out MODEL'",
    )


def _is_label_file(text: str) -> bool:
    """Whether the first record of ``text`` is a labelled pair, as ``adverbs label`` writes."""
    for line in text.split("\n"):
        if line.strip() and not line.lstrip().startswith("#"):
            try:
                record = bounded_json.loads(line)
            except bounded_json.BoundedJSONError:
                return False
            return isinstance(record, dict) and {"phrase", "tau", "tau_prime"} <= set(record)
    return False


def read_document(path: str | Path) -> dict:
    """The JSON object of a model file, read within the bounds above (types not yet checked)."""
    path = Path(path)
    # 1. Read at most MAX_FILE_BYTES + 1 bytes, so a huge file or a device costs nothing.
    try:
        with open(path, "rb") as handle:
            data = handle.read(MAX_FILE_BYTES + 1)
    except OSError as exc:
        raise ModelFileError(path, f"cannot read the model file ({exc.strerror})") from None
    if len(data) > MAX_FILE_BYTES:
        raise ModelFileError(
            path, f"larger than {MAX_FILE_BYTES // 2**20} MiB, more than any model file holds"
        )
    # 2. Refuse a pickle before anything could unpickle it, and say why.
    protocol = _pickle_protocol(data)
    if protocol is not None:
        raise ModelFileError(
            path,
            f"this looks like a pickle (protocol {protocol or '0 or 1'}); "
            f"model files are JSON recipes since {SINCE}, and a pickle is never loaded "
            "because unpickling can run code; "
            f"{REFIT}",
        )
    # 3. Text: UTF-8, and a JSON object.
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        column = exc.start - (data.rfind(b"\n", 0, exc.start) + 1) + 1
        raise ModelFileError(
            path,
            "not UTF-8 text, so not a model file (a model file is the "
            "JSON written by 'adverbs fit')",
            line=line,
            column=column,
        ) from None
    if not text.lstrip().startswith("{"):
        raise ModelFileError(
            path, "not a model file: a model file is a JSON object written by 'adverbs fit'"
        )
    # 4. Parse with bounded depth and number sizes (oversized numbers become markers).
    try:
        document = bounded_json.loads(text)
    except bounded_json.BoundedJSONError as exc:
        if _is_label_file(text):
            raise _label_file(path) from None
        raise ModelFileError(path, exc.message, line=exc.line, column=exc.column) from None
    if not isinstance(document, dict):
        raise ModelFileError(path, "not a model file: a model file is a JSON object")
    if "format" not in document and _is_label_file(text):  # a label file of one line
        raise _label_file(path)
    return document


def _dumps(value: Any, indent: int = 0) -> str:
    """JSON text with each short value on one line (a pair per line), longer ones indented."""
    compact = json.dumps(value, ensure_ascii=False, allow_nan=False)
    if len(compact) + indent <= 100 or not isinstance(value, (dict, list)) or not value:
        return compact
    pad = " " * (indent + 1)
    if isinstance(value, dict):
        items = [
            f"{pad}{json.dumps(k, ensure_ascii=False)}: {_dumps(v, indent + 1)}"
            for k, v in value.items()
        ]
        return "{\n" + ",\n".join(items) + "\n" + " " * indent + "}"
    items = [pad + _dumps(v, indent + 1) for v in value]
    return "[\n" + ",\n".join(items) + "\n" + " " * indent + "]"


def write_document(path: str | Path, document: dict) -> Path:
    """Check ``document`` as a reader would, then write it atomically."""
    path = Path(path)
    check_document(document, path)
    write_text(path, _dumps(document) + "\n")
    return path
