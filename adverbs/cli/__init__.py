"""The ``adverbs`` command line: the entry point, the language's own sub-commands (``parse``,
``grammars``, ``repl``, ``coverage``) and the options every command shares."""

from __future__ import annotations

__all__ = ["main"]


def main(argv=None) -> int:
    """Run the ``adverbs`` command line (see :func:`adverbs.cli.main.main`)."""
    from adverbs.cli.main import main as run

    return run(argv)
