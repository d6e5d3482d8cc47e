"""What a model file may hold: its bounds, and every key and value of its document checked, each
fault a :class:`~adverbs.errors.ModelFileError` naming the file and the key. The format itself is
described in :mod:`adverbs.grounding.model_file`, which reads and writes the files."""

from __future__ import annotations

import hashlib
import math
import re
from pathlib import Path

import numpy as np

import adverbs.io.bounded_json as bounded_json
from adverbs.errors import ModelFileError

__all__ = ["check_document", "training_arrays", "training_sha256"]

FORMAT = "adverbs-grounding"
"""The ``format`` a model file names."""
VERSION = 2
"""The version of the model file format written and read."""
SINCE = "adverbs 0.2.0"
"""The release whose model files became JSON recipes."""

MAX_FILE_BYTES = 16 * 2**20
"""The largest model file read, in bytes."""
MAX_PAIRS = 1000
"""Labelled pairs a model file holds at most."""
MAX_COORDINATES = 16
"""Task coordinates, and axes, at most. With these bounds the slowest named regressor (the MLP)
refits a crafted file of 1000 pairs of 16 + 16 columns in about 10 s on one core;
:data:`adverbs.grounding.regressors.MAX_REFIT_TUPLES` bounds the Gaussian process further."""
MAX_TEXT = 4096
"""Characters of one text value at most (a phrase, a name)."""
MAX_PARAMS = 256
"""Regressor parameters at most."""
MAX_MAGNITUDE = 1e15
"""The largest magnitude of a number in a model file."""

REFIT = "refit it with 'adverbs fit TASK --labels LABELS --out MODEL'"
"""How to replace a model file that cannot be read, as every refusal ends."""


def training_sha256(X: np.ndarray, y: np.ndarray) -> str:
    """SHA-256 of the inputs then the targets, as little-endian float64, row by row."""
    digest = hashlib.sha256()
    digest.update(np.ascontiguousarray(X, dtype="<f8").tobytes())
    digest.update(np.ascontiguousarray(y, dtype="<f8").tobytes())
    return digest.hexdigest()


class _Checker:
    """Checks values of a document, each error naming the file and the key it is about."""

    def __init__(self, path):
        self.path = path

    def fail(self, key: str, message: str):
        raise ModelFileError(self.path, message, key=key)

    def _kind(self, value) -> str:
        if isinstance(value, bounded_json.Unreadable):
            return value.what
        if isinstance(value, bool):
            return "true" if value else "false"
        names = {
            dict: "an object",
            list: "a list",
            str: "text",
            int: "an integer",
            float: "a number",
            type(None): "null",
        }
        return names.get(type(value), type(value).__name__)

    def show(self, value) -> str:
        """A short text or number as written, anything else by its kind."""
        if (
            isinstance(value, (int, float, str))
            and not isinstance(value, bool)
            and len(repr(value)) < 40
        ):
            return repr(value)
        return self._kind(value)

    def object(
        self,
        value,
        key: str,
        required: tuple[str, ...] = (),
        optional: tuple[str, ...] = (),
        free: bool = False,
    ):
        """An object holding ``required`` keys and perhaps ``optional`` ones (any, if ``free``)."""
        if not isinstance(value, dict):
            self.fail(key, f"must be an object, got {self._kind(value)}")
        where = f"{key}." if key else ""
        for name in required:
            if name not in value:
                self.fail(f"{where}{name}", "missing")
        unknown = [name for name in value if name not in required + optional]
        if unknown and not free:
            self.fail(
                f"{where}{unknown[0]}", "unknown key; expected " + ", ".join(required + optional)
            )
        return value

    def text(self, value, key: str, nullable: bool = False):
        if value is None and nullable:
            return None
        if not isinstance(value, str):
            self.fail(key, f"must be text{' or null' if nullable else ''}, got {self._kind(value)}")
        if len(value) > MAX_TEXT:
            self.fail(key, f"text of {len(value)} characters, more than {MAX_TEXT}")
        return value

    def integer(self, value, key: str, low: int, high: int, nullable: bool = False):
        if value is None and nullable:
            return None
        if not isinstance(value, int) or isinstance(value, bool):
            self.fail(key, f"must be an integer, got {self._kind(value)}")
        if not low <= value <= high:
            self.fail(key, f"must be between {low} and {high}, got {value}")
        return value

    def number(self, value, key: str) -> float:
        if not isinstance(value, (int, float)) or isinstance(value, bool):
            self.fail(key, f"must be a number, got {self._kind(value)}")
        if not math.isfinite(value) or abs(value) > MAX_MAGNITUDE:
            self.fail(
                key,
                f"must be a finite number of magnitude at most {MAX_MAGNITUDE:g}, got {value!r}",
            )
        return float(value)

    def sequence(self, value, key: str, length: int | None = None, most: int = MAX_COORDINATES):
        if not isinstance(value, list):
            self.fail(key, f"must be a list, got {self._kind(value)}")
        if len(value) > most:
            self.fail(key, f"a list of {len(value)} entries, more than {most}")
        if length is not None and len(value) != length:
            self.fail(key, f"must have {length} entries, got {len(value)}")
        return value

    def numbers(self, value, key: str, length: int, nullable: bool = False):
        if value is None and nullable:
            return None
        items = self.sequence(value, key, length)
        return [self.number(v, f"{key}[{i}]") for i, v in enumerate(items)]

    def param(self, value, key: str):
        """A regressor parameter: a JSON scalar or a short list of scalars."""
        if isinstance(value, list):
            for i, item in enumerate(self.sequence(value, key, most=64)):
                self.param_scalar(item, f"{key}[{i}]")
            return value
        return self.param_scalar(value, key)

    def param_scalar(self, value, key: str):
        if value is None or isinstance(value, bool):
            return value
        if isinstance(value, str):
            return self.text(value, key)
        if isinstance(value, (int, float)):
            return self.number(value, key)
        self.fail(
            key,
            f"must be null, true, false, a number, text or a list of those, got "
            f"{self._kind(value)}",
        )


def check_document(document: dict, path: str | Path) -> dict:
    """Check every key and value of a model file's object; returns it unchanged."""
    check = _Checker(str(path))
    check.object(
        document,
        "",
        ("format", "version", "grammar", "axes", "task_space", "regressor", "training", "versions"),
        ("held_out",),
    )
    if document["format"] != FORMAT:
        check.fail(
            "format", f"must be {FORMAT!r}, got {check.show(document['format'])}; not a model file"
        )
    if document["version"] != VERSION or isinstance(document["version"], bool):
        check.fail(
            "version",
            f"this version of adverbs reads version {VERSION}, got "
            f"{check.show(document['version'])}",
        )
    check.text(document["grammar"], "grammar", nullable=True)
    axes = check.sequence(document["axes"], "axes")
    if not axes:
        check.fail("axes", "must name at least one axis")
    for i, axis in enumerate(axes):
        check.text(axis, f"axes[{i}]")
    if len(set(axes)) != len(axes):
        check.fail("axes", f"names an axis twice: {axes}")

    regressor = check.object(document["regressor"], "regressor", ("name", "random_state", "params"))
    check.text(regressor["name"], "regressor.name")
    check.integer(regressor["random_state"], "regressor.random_state", 0, 2**32 - 1, nullable=True)
    params = check.object(regressor["params"], "regressor.params", free=True)
    if len(params) > MAX_PARAMS:
        check.fail("regressor.params", f"{len(params)} parameters, more than {MAX_PARAMS}")
    for name, value in params.items():
        check.text(name, "regressor.params")
        check.param(value, f"regressor.params.{name}")

    training = check.object(
        document["training"], "training", ("pairs", "delta_1d", "sha256", "fitted_steps")
    )
    pairs = check.sequence(training["pairs"], "training.pairs", most=MAX_PAIRS)
    if len(pairs) < 2:
        check.fail("training.pairs", f"a grounding needs at least 2 pairs, got {len(pairs)}")
    first = check.object(pairs[0], "training.pairs[0]", ("tau", "vector", "delta"), ("phrase",))
    n_tau = len(check.sequence(first["tau"], "training.pairs[0].tau"))
    if n_tau == 0:
        check.fail("training.pairs[0].tau", "must hold at least one number")
    for i, pair in enumerate(pairs):
        key = f"training.pairs[{i}]"
        check.object(pair, key, ("tau", "vector", "delta"), ("phrase",))
        check.numbers(pair["tau"], f"{key}.tau", n_tau)
        check.numbers(pair["vector"], f"{key}.vector", len(axes))
        check.numbers(pair["delta"], f"{key}.delta", n_tau)
        check.text(pair.get("phrase"), f"{key}.phrase", nullable=True)
    if not isinstance(training["delta_1d"], bool):
        check.fail(
            "training.delta_1d", f"must be true or false, got {check._kind(training['delta_1d'])}"
        )
    if training["delta_1d"] and n_tau != 1:
        check.fail("training.delta_1d", f"true, but each delta holds {n_tau} numbers")
    digest = check.text(training["sha256"], "training.sha256")
    if not re.fullmatch("[0-9a-f]{64}", digest):
        check.fail("training.sha256", "must be 64 lower-case hexadecimal digits")
    steps = check.sequence(training["fitted_steps"], "training.fitted_steps", len(pairs), MAX_PAIRS)
    for i, step in enumerate(steps):
        check.numbers(step, f"training.fitted_steps[{i}]", n_tau)

    space = (
        check.object(document["task_space"], "task_space", ("low", "high"))
        if document["task_space"] is not None
        else {"low": None, "high": None}
    )
    low = check.numbers(space["low"], "task_space.low", n_tau, nullable=True)
    high = check.numbers(space["high"], "task_space.high", n_tau, nullable=True)
    if low is not None and high is not None and any(lo > hi for lo, hi in zip(low, high)):
        check.fail("task_space", f"a low bound above its high bound: low {low}, high {high}")

    if document.get("held_out") is not None:
        held = check.object(
            document["held_out"], "held_out", ("folds", "mean_abs_error", "no_step_mean_abs_error")
        )
        check.integer(held["folds"], "held_out.folds", 2, len(pairs))
        check.numbers(held["mean_abs_error"], "held_out.mean_abs_error", n_tau)
        check.numbers(held["no_step_mean_abs_error"], "held_out.no_step_mean_abs_error", n_tau)

    versions = check.object(document["versions"], "versions", free=True)
    if len(versions) > 32:
        check.fail("versions", f"{len(versions)} entries, more than 32")
    for name, value in versions.items():
        check.text(value, f"versions.{check.text(name, 'versions')}")
    if training_sha256(*training_arrays(document)) != digest:
        check.fail(
            "training.sha256",
            "does not match the training pairs: the file was edited "
            f"or damaged since it was written; {REFIT}",
        )
    return document


def training_arrays(document: dict) -> tuple[np.ndarray, np.ndarray]:
    """``X = [τ, l]`` and ``y = δτ`` of a checked document (``y`` 1-D when it was)."""
    pairs = document["training"]["pairs"]
    X = np.array([[float(v) for v in p["tau"]] + [float(v) for v in p["vector"]] for p in pairs])
    y = np.array([[float(v) for v in p["delta"]] for p in pairs])
    return X, (y[:, 0] if document["training"]["delta_1d"] else y)
