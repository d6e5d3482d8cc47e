"""Sphinx configuration of the adverbs documentation.

Build it with ``pip install -e ".[docs]"`` and
``sphinx-build -W --keep-going -b html docs docs/_build/html``. The build reaches no network:
no other project's inventory is fetched, and references to other libraries are shown as code
(``_ext/references.py``).
"""

from __future__ import annotations

import logging
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent / "_ext"))

# The installed package, not the checkout (docs/_ext holds only the build's extensions).
from adverbs import __version__

project = "adverbs"
author = "The adverbs developers"
copyright = "The adverbs developers"
release = __version__
version = ".".join(__version__.split(".")[:2])

extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "sphinx.ext.napoleon",
    "sphinx.ext.viewcode",
    "sphinxarg.ext",
    "api_pages",
    "references",
    "foreign",
]

source_suffix = {".md": "markdown"}
root_doc = "index"
exclude_patterns = ["_build", "Thumbs.db", ".DS_Store"]
# Pages that others add under guide/, tasks/ and benchmarks/ are found by the toctrees' globs;
# a glob that finds nothing yet is no error (see _OptionalGlobs below).
suppress_warnings = ["toc.empty_glob"]

# Every reference must resolve: a role in a docstring that points nowhere fails the build.
nitpicky = True

myst_heading_anchors = 3
myst_enable_extensions: list[str] = []

autodoc_member_order = "bysource"
autodoc_typehints = "signature"
autodoc_preserve_defaults = True
napoleon_google_docstring = False
napoleon_numpy_docstring = True
napoleon_use_rtype = False
napoleon_use_param = False
napoleon_use_ivar = False

html_theme = "furo"
html_title = f"adverbs {release}"
html_static_path: list[str] = []
pygments_style = "sphinx"
smartquotes = False  # option names keep their two hyphens


class _OptionalGlobs(logging.Filter):
    """The toctrees' globs take in pages that other pages may add later (``guide/*``,
    ``tasks/*``, ``contribut*``); one that finds nothing new is no fault. Sphinx warns without
    a warning type there, so ``suppress_warnings`` cannot name it."""

    def filter(self, record: logging.LogRecord) -> bool:
        return not str(record.msg).startswith("toctree glob pattern")


def setup(app):
    logging.getLogger("sphinx.sphinx.directives.other").addFilter(_OptionalGlobs())
