"""The HTML pages of the web front ends, put together from the parts they share.

A page is a file of a package's ``static`` folder (``label.html``, the study's ``study.html``,
...) in which a line holding only ``<!-- part NAME key="value" ... -->`` stands for
``static/parts/NAME.html`` of this package, indented as the line is, with every ``$key`` of the
part replaced by its value (:class:`string.Template`). A part may hold parts in turn. The
pages of ``adverbs label --web`` and ``adverbs teach --web`` and those of ``adverbs study
serve`` are served through :func:`static_bytes`, so the head, the phrase field and the pair
they share are written once.
"""

from __future__ import annotations

import re
import textwrap
from importlib import resources
from string import Template

__all__ = ["page", "static_bytes", "compose", "PartError"]

PARTS = "adverbs.skills.human.web"
PART = re.compile(r'^([ \t]*)<!-- part ([a-z][a-z-]*)((?: [a-z]+="[^"<>]*")*) -->[ \t]*$', re.M)
ARGUMENT = re.compile(r'([a-z]+)="([^"<>]*)"')
DEEPEST = 4  # parts within parts: more is a loop


class PartError(ValueError):
    """A page names a part that is not there, or leaves a part's ``$key`` without a value."""


def page(package: str, name: str) -> bytes:
    """The page ``static/NAME`` of ``package`` with its parts put in, as UTF-8.

    Raises :class:`FileNotFoundError` when there is no such page, and :class:`PartError` when
    a part it names is missing or wants a value it is not given.
    """
    text = resources.files(package).joinpath("static").joinpath(name).read_text("utf-8")
    return compose(text, f"{package}: static/{name}").encode("utf-8")


def static_bytes(package: str, name: str) -> bytes:
    """The file ``static/NAME`` of ``package``, a page (``.html``) with its parts put in.

    ``name`` is one the server checked (no folder in it); a missing file raises
    :class:`FileNotFoundError` (or :class:`IsADirectoryError`).
    """
    if name.endswith(".html"):
        return page(package, name)
    return resources.files(package).joinpath("static").joinpath(name).read_bytes()


def compose(text: str, where: str, depth: int = 0) -> str:
    """``text`` with its parts put in; ``where`` names it in a :class:`PartError`."""

    def part(match: re.Match[str]) -> str:
        indent, name, arguments = match.groups()
        if depth == DEEPEST:
            raise PartError(f"{where}: part {name!r} lies {DEEPEST} parts deep: a loop?")
        folder = resources.files(PARTS).joinpath("static").joinpath("parts")
        try:
            source = folder.joinpath(f"{name}.html").read_text("utf-8")
        except FileNotFoundError:
            raise PartError(f"{where}: there is no part {name!r}") from None
        try:
            filled = Template(source).substitute(dict(ARGUMENT.findall(arguments)))
        except (KeyError, ValueError) as error:
            raise PartError(f"{where}: part {name!r} wants a value for {error}") from None
        inner = compose(filled, f"{where}, part {name!r}", depth + 1)
        return textwrap.indent(inner.rstrip("\n"), indent)

    return PART.sub(part, text)
