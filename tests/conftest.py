"""Shared test settings, and the check that the tests test the installed package.

The tests run against the installed ``adverbs`` (``.venv/bin/pytest -q`` from the repository,
see the README). The checkout's ``adverbs/`` folder is not the package: ``adverbs.skills`` and
``adverbs.grammars`` live in the top-level ``skills/`` and ``grammars/`` folders and are mapped
into it by the install. ``python -m pytest`` puts the working folder first on ``sys.path``, so
from the repository it would import the checkout's ``adverbs/`` instead of the installed copy;
the session then stops at once with a message saying so. An editable install
(``pip install -e .``) maps the checkout itself, so there the checkout is the installed copy.

Hypothesis runs derandomised under CI (``CI=true``), so a run on a clean clone is repeatable;
locally it explores new examples on every run.
"""

from __future__ import annotations

import io
import json
import os
import sys
from importlib import metadata
from pathlib import Path
from typing import NamedTuple
from urllib.parse import unquote, urlparse

import pytest
from hypothesis import HealthCheck, settings

CHECKOUT = Path(__file__).resolve().parents[1]

settings.register_profile(
    "ci", derandomize=True, deadline=None, suppress_health_check=[HealthCheck.too_slow]
)
settings.register_profile("dev", deadline=None)
settings.load_profile("ci" if os.environ.get("CI") else "dev")


def _editable_source(distribution: metadata.Distribution) -> Path | None:
    """The folder an editable install maps, or ``None`` for an ordinary install."""
    text = distribution.read_text("direct_url.json")
    if not text:
        return None
    direct_url = json.loads(text)
    if not direct_url.get("dir_info", {}).get("editable"):
        return None
    return Path(unquote(urlparse(direct_url["url"]).path)).resolve()


def _installed_distribution() -> metadata.Distribution | None:
    """The installed ``adverbs`` distribution, first on ``sys.path``, outside the checkout.

    Building a wheel leaves ``adverbs.egg-info`` in the checkout; that is no installed copy.
    """
    for distribution in metadata.distributions(name="adverbs"):
        if Path(distribution.locate_file("")).resolve() != CHECKOUT:
            return distribution
    return None


def not_the_installed_copy() -> str | None:
    """Why the imported ``adverbs`` is not the installed distribution, or ``None`` when it is."""
    distribution = _installed_distribution()
    if distribution is None:
        return (
            "adverbs is not installed: install it first, e.g. "
            "'python3 -m venv .venv && .venv/bin/pip install \".[test]\"'"
        )
    import adverbs

    imported = Path(adverbs.__file__).resolve().parent
    editable = _editable_source(distribution)
    if editable is not None:
        if imported != editable / "adverbs":
            return f"adverbs is installed editable from {editable}, but imported from {imported}"
        return None
    installed = Path(distribution.locate_file("adverbs")).resolve()
    if imported != installed:
        how = (
            " (python -m pytest puts the working folder first on sys.path; run "
            "'.venv/bin/pytest -q' instead)"
            if CHECKOUT in imported.parents
            else ""
        )
        return (
            f"adverbs is imported from {imported}, not from its installed copy in {installed}{how}"
        )
    return None


def pytest_configure(config):
    problem = not_the_installed_copy()
    if problem:
        pytest.exit(
            f"these tests test the installed package: {problem}",
            returncode=pytest.ExitCode.USAGE_ERROR,
        )


class Run(NamedTuple):
    """What one command did: the names of :class:`subprocess.CompletedProcess`, and a tuple
    ``(code, out, err)``."""

    returncode: int
    stdout: str
    stderr: str


@pytest.fixture
def cli(capsys, monkeypatch):
    """Run ``adverbs ARGS`` through ``main()`` in this process (faster than a fresh one), with
    ``input`` as a piped stdin and no history file."""
    from adverbs.cli.main import main

    monkeypatch.setenv("ADVERBS_HISTORY", "")

    def run(*args: str, input: str = "") -> Run:
        monkeypatch.setattr(sys, "stdin", io.StringIO(input))
        try:
            code = main(list(args))
        except SystemExit as exit:  # argparse's usage errors
            code = exit.code
        out, err = capsys.readouterr()
        return Run(code, out, err)

    return run
