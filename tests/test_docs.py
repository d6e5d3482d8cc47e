"""What the documentation states about the code agrees with the code.

The architecture page's table of layers is ``LAYERS`` of ``tests/test_layout.py``, row by row;
every relative link of the README and of the pages points to a file of the checkout; and the
site's toctrees take in the pages others add under ``guide/``, ``tasks/`` and ``benchmarks/``
without anyone editing them. (The site itself is built with warnings as errors by
``.ci/run``; its console transcripts are run by ``tests/test_transcripts.py``.)
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

CHECKOUT = Path(__file__).resolve().parents[1]
DOCS = CHECKOUT / "docs"
ARCHITECTURE = DOCS / "architecture.md"
GENERATED = ("_build", "reference/modules")
BODIES = "the bodies"


def layers() -> tuple[tuple[str, ...], ...]:
    """``LAYERS`` as tests/test_layout.py states it, read from its source."""
    tree = ast.parse((CHECKOUT / "tests" / "test_layout.py").read_text(encoding="utf-8"))
    for node in tree.body:
        if isinstance(node, ast.Assign) and any(
            isinstance(target, ast.Name) and target.id == "LAYERS" for target in node.targets
        ):
            return ast.literal_eval(node.value)
    raise AssertionError("tests/test_layout.py defines no LAYERS")


def groups_cell(layer: tuple[str, ...]) -> str:
    return ", ".join(BODIES if name == "BODIES" else f"`{name}`" for name in layer)


def table_rows(text: str) -> list[tuple[str, str]]:
    """(layer, groups) of each row of the page's table of layers."""
    section = text.split("## The layers", 1)[1].split("\n## ", 1)[0]
    rows = []
    for line in section.splitlines():
        cells = [cell.strip() for cell in line.strip().strip("|").split("|")]
        if line.startswith("|") and len(cells) >= 2 and cells[0].isdigit():
            rows.append((cells[0], cells[1]))
    return rows


def test_the_architecture_page_states_the_layers_the_layout_test_checks():
    expected = [(str(rank), groups_cell(layer)) for rank, layer in enumerate(layers(), start=1)]
    found = table_rows(ARCHITECTURE.read_text(encoding="utf-8"))
    table = "\n".join(f"| {rank} | {groups} | ... |" for rank, groups in expected)
    assert found == expected, (
        f"{ARCHITECTURE.relative_to(CHECKOUT)}: the table under '## The layers' differs from "
        f"LAYERS in tests/test_layout.py; its first two columns should read:\n{table}"
    )


def test_the_layer_table_check_sees_a_change():
    text = ARCHITECTURE.read_text(encoding="utf-8")
    assert len(table_rows(text)) == len(layers())
    renamed = text.replace("| 1 | `adverbs.__main__` |", "| 1 | `adverbs.main` |")
    assert renamed != text and table_rows(renamed) != table_rows(text)


LINK = re.compile(r"\]\((?P<target>[^)\s]+)\)")


def pages() -> list[Path]:
    found = [CHECKOUT / "README.md", *DOCS.rglob("*.md")]
    return [
        page
        for page in found
        if not any(part in page.relative_to(CHECKOUT).as_posix() for part in GENERATED)
    ]


def test_every_relative_link_points_to_a_file_of_the_checkout():
    broken = []
    for page in pages():
        text = page.read_text(encoding="utf-8")
        # Links inside code are examples, not links.
        text = re.sub(r"```.*?```", "", text, flags=re.DOTALL)
        text = re.sub(r"`[^`\n]*`", "", text)
        for match in LINK.finditer(text):
            target = match["target"]
            if re.match(r"[a-z]+:", target) or target.startswith("#"):
                continue
            path = (page.parent / target.split("#", 1)[0]).resolve()
            if not path.exists():
                line = text[: match.start()].count("\n") + 1
                broken.append(f"{page.relative_to(CHECKOUT)}: {target} (near line {line})")
    assert not broken, "links to nothing:\n" + "\n".join(broken)


def test_the_site_takes_in_the_pages_others_add():
    index = (DOCS / "index.md").read_text(encoding="utf-8")
    for glob in ("guide/*", "tasks/*", "benchmarks/*", "contribut*"):
        assert re.search(rf"^{re.escape(glob)}$", index, flags=re.MULTILINE), glob
    conf = (DOCS / "conf.py").read_text(encoding="utf-8")
    assert "toc.empty_glob" in conf  # a glob that finds no page yet is no error
