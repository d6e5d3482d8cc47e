"""The language sub-commands of ``adverbs``: ``parse``, ``grammars`` and ``repl``.

``adverbs parse --grammar NAME|PATH [--json] [--after PREVIOUS] [PHRASE]``
    Parses one phrase, or every line of standard input when no phrase is given, and prints the
    tokens with their categories, the derivation, the meaning, the raw and normalised vectors
    and, for a quantity, each axis's amount. ``--after`` gives the correction said before: a
    phrase that refers to the last step ("once more", "half way back", "a bit less") is read
    against it, and the answer says whether it did (``"context"`` in JSON). ``--json`` prints
    one JSON object per phrase instead (see :func:`adverbs.console.printing.reading_to_json`
    for the format). A line of standard input that
    is not UTF-8 gets an error naming it (with ``--json``, ``{"phrase": ..., "error": {"type":
    "UndecodableLineError", ...}}``, the bad bytes shown as ``\\xNN``) and the next line is read.
    Exit status 0 when every phrase parsed to one meaning, 1 when any was rejected, had several
    meanings or could not be decoded, 2 on a usage or grammar-file error.
``adverbs grammars``
    Lists the shipped grammars with their axes and verbs.
``adverbs repl --grammar NAME|PATH [--model FILE]``
    An interactive prompt (see :mod:`adverbs.cli.repl`); ``--model`` loads a saved grounding for
    its ``:apply PHRASE at TAU`` command.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Iterable
from typing import TextIO

from adverbs import AdverbError, PhraseError, load_grammar
from adverbs.cli.options import EXIT_OK, EXIT_REJECTED
from adverbs.console import printing
from adverbs.console.lines import LineReader, UndecodableLineError


def register(subparsers) -> None:
    """Add the ``parse``, ``grammars`` and ``repl`` sub-commands to ``subparsers``."""
    parse = subparsers.add_parser(
        "parse",
        help="parse adverb phrases and show derivation, meaning and vectors",
        description="Parse an adverb phrase (or one phrase per line of standard input) and "
        "show its tokens, derivation, meaning and vectors. Exit status: 0 all parsed, "
        "1 some rejected, 2 usage or grammar-file error.",
    )
    _add_grammar_argument(parse)
    parse.add_argument("--json", action="store_true", help="print one JSON object per phrase")
    parse.add_argument(
        "--after",
        metavar="PREVIOUS",
        default=None,
        help="the correction said before the phrase: 'once more', 'reverse that', 'a bit less' "
        "and the like refer to it",
    )
    parse.add_argument(
        "--no-derivation",
        dest="derivation",
        action="store_false",
        help="leave the derivation out of the text output",
    )
    parse.add_argument(
        "phrase",
        nargs="*",
        metavar="PHRASE",
        help="the phrase (several words are joined with spaces); "
        "without it, phrases are read one per line from standard input",
    )
    parse.set_defaults(func=run_parse)

    grammars = subparsers.add_parser(
        "grammars",
        help="list the shipped grammars with their axes and verbs",
        description="List the shipped grammars with their axes and verbs.",
    )
    grammars.add_argument("--json", action="store_true", help="print JSON")
    grammars.set_defaults(func=run_grammars)

    repl = subparsers.add_parser(
        "repl",
        help="interactive prompt for adverb phrases",
        description="Type phrases and see their derivations; ':help' lists the commands.",
    )
    _add_grammar_argument(repl)
    repl.add_argument(
        "--model",
        metavar="FILE",
        help="a grounding saved by 'adverbs fit', for ':apply PHRASE at TAU'",
    )
    repl.set_defaults(func=run_repl)


def _add_grammar_argument(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--grammar",
        "-g",
        required=True,
        metavar="NAME|PATH",
        help="a shipped grammar's name (see 'adverbs grammars') or the path of a grammar file",
    )
    parser.add_argument(
        "--extra",
        action="append",
        default=[],
        metavar="PATH",
        help="an extra axis file loaded over the grammar (repeatable)",
    )


def load_for_command(args: argparse.Namespace):
    """The grammar named by ``--grammar`` (and ``--extra``).

    A missing, unreadable or malformed file raises (:class:`~adverbs.errors.GrammarFileError`,
    ``OSError``), which :func:`adverbs.cli.main.main` reports with exit status 2.
    """
    return printing.load_with_extras(load_grammar, args.grammar, args.extra)


def _phrases_from(stream: TextIO) -> Iterable[str | UndecodableLineError]:
    """Every line of ``stream``; a line that is not UTF-8 as its error, and reading goes on."""
    reader = LineReader(stdin=stream, interactive=False)
    while True:
        try:
            line = reader.read()
        except UndecodableLineError as error:
            yield error
            continue
        if line is None:
            return
        yield line


def _undecodable(error: UndecodableLineError, as_json: bool) -> str:
    if as_json:
        return json.dumps(
            {
                "phrase": error.text,
                "error": {
                    "type": type(error).__name__,
                    "message": error.message,
                    "line": error.line,
                    "column": error.column,
                },
            },
            ensure_ascii=False,
        )
    return f"error: {error.message}; the line is skipped (UndecodableLineError)"


class PreviousCorrectionError(AdverbError):
    """The correction given with ``--after`` does not parse."""


def run_parse(args: argparse.Namespace) -> int:
    grammar = load_for_command(args)
    previous = None
    if args.after is not None:
        try:
            previous = grammar.parse(args.after)
        except PhraseError as error:
            raise PreviousCorrectionError(
                f"--after {args.after!r}: column {error.column}: {error.message}"
            ) from None
    if not args.phrase and sys.stdin.isatty():
        print(
            "adverbs: reading phrases from standard input, one a line (end with Ctrl-D)",
            file=sys.stderr,
        )
    phrases = [" ".join(args.phrase)] if args.phrase else _phrases_from(sys.stdin)
    status = EXIT_OK
    first = True
    for phrase in phrases:
        if isinstance(phrase, UndecodableLineError):
            text, accepted = _undecodable(phrase, args.json), False
        else:
            text, accepted = printing.answer_phrase(
                grammar,
                phrase,
                as_json=args.json,
                show_derivation=args.derivation,
                previous=previous,
            )
        if not accepted:
            status = EXIT_REJECTED
        if not args.json and not first:
            print()
        print(text, flush=True)
        first = False
    return status


def run_grammars(args: argparse.Namespace) -> int:
    from adverbs import list_grammars

    grammars = [load_grammar(name) for name in list_grammars()]
    if args.json:
        print(
            json.dumps(
                [printing.grammar_to_json(g) for g in grammars], ensure_ascii=False, indent=2
            )
        )
    else:
        print(printing.format_grammar_list(grammars))
    return EXIT_OK


def run_repl(args: argparse.Namespace) -> int:
    from adverbs.cli.repl import PhraseShell

    shell = PhraseShell(load_for_command(args), grammar_spec=args.grammar, extras=list(args.extra))
    if args.model:
        shell.use_grounding(args.model)
    return shell.run()
