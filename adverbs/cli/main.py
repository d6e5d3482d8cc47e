"""The ``adverbs`` command line.

The language commands (``parse``, ``grammars``, ``repl``, ``coverage``) live in this package.
Commands that need bodies and searchers (``experiment``, ``build-skill``, ``teach``, ...) are
contributed by other packages through the ``adverbs.commands`` entry-point group, so the language
layer never imports them. An entry point names a function ``register(subparsers)`` that adds one
sub-command and sets ``func`` on it; ``func(args)`` returns the exit status.

Bad input is reported here, once for every command: a command raises an
:class:`~adverbs.errors.AdverbError` (every error a user can cause derives from it, those of
:mod:`adverbs.skills` through :class:`~adverbs.skills.core.errors.SkillError`) or an ``OSError``
naming the file it could not read or write, and :func:`main` prints ``adverbs COMMAND: error:``
and the message, and returns exit status 2. Any other exception is a bug and keeps its
traceback.

Everything a command prints goes through :class:`adverbs.console.lines.EscapingStream`, so a control
character from a file or from typed input reaches the terminal escaped, never obeyed.

Exit status: 0 on success, 1 when a phrase or a run was rejected, 2 on a usage or input error
(a grammar file, a label file, an option), 130 on Ctrl-C (:mod:`adverbs.cli.options` holds the
statuses and the argument types every command shares).
"""

from __future__ import annotations

import argparse
import sys
from importlib.metadata import entry_points

from adverbs.cli import commands as language_commands
from adverbs.cli import coverage
from adverbs.cli.options import EXIT_INTERRUPTED, EXIT_OK, EXIT_USAGE
from adverbs.console.lines import EscapingStream
from adverbs.errors import AdverbError
from adverbs.io.paths import describe_os_error


def _register_unloadable(subparsers, name: str, value: str, error: Exception) -> None:
    # A broken plug-in must not take the language commands down with it; the failure is
    # reported when somebody asks for that command.
    command = subparsers.add_parser(name, help=f"(unavailable: cannot import {value})")
    command.add_argument("rest", nargs=argparse.REMAINDER)

    def explain(args: argparse.Namespace) -> int:
        print(
            f"adverbs: command {name!r} is unavailable: cannot load {value}: {error}",
            file=sys.stderr,
        )
        return EXIT_USAGE

    command.set_defaults(func=explain)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="adverbs", description="Parse adverb phrases and correct skills with them."
    )
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND")
    subparsers.required = True
    language_commands.register(subparsers)
    coverage.register(subparsers)
    for entry in sorted(entry_points(group="adverbs.commands"), key=lambda e: e.name):
        if entry.name in subparsers.choices:
            continue
        try:
            register = entry.load()
        except (ImportError, AttributeError) as error:
            _register_unloadable(subparsers, entry.name, entry.value, error)
            continue
        register(subparsers)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run one command and return its exit status (argparse's usage errors included, so an
    in-process caller gets the status rather than ``SystemExit``)."""
    streams = sys.stdout, sys.stderr
    sys.stdout, sys.stderr = EscapingStream(sys.stdout), EscapingStream(sys.stderr)
    try:
        return _run(argv)
    finally:
        sys.stdout, sys.stderr = streams


def _run(argv: list[str] | None) -> int:
    parser = build_parser()
    command = "adverbs"
    try:
        args = parser.parse_args(argv)
        command = f"adverbs {args.command}"
        return int(args.func(args) or 0)
    except SystemExit as exit:
        if exit.code is None or isinstance(exit.code, int):
            return exit.code or EXIT_OK
        raise
    except AdverbError as error:
        print(f"{command}: error: {error}", file=sys.stderr)
        return EXIT_USAGE
    except BrokenPipeError:
        # A reader that closed early (``adverbs parse ... | head``) is not an error of ours.
        sys.stderr.close()
        return EXIT_OK
    except OSError as error:
        # A file that cannot be read or written is the user's to fix; any other OSError (a
        # closed socket, a failed write naming no file) is a bug of ours.
        if error.filename is None:
            raise
        print(f"{command}: error: {describe_os_error(error)}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED


if __name__ == "__main__":
    sys.exit(main())
