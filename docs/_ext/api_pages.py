"""One API reference page per module of the installed package, written before Sphinx reads.

The modules are found the way ``tests/test_layout.py`` finds them, from the three roots the
install maps (``adverbs``, and the ``grammars/`` and ``skills/`` folders installed as
``adverbs.grammars`` and ``adverbs.skills``), so an editable install and a wheel give the same
pages and a new module gets its page without anyone writing it. Each page is an ``automodule``
of its module; a package's page lists its submodules. Pages are rewritten only when their text
changes, so an incremental build rereads what changed alone, and the page of a module that is
gone is removed.
"""

from __future__ import annotations

import importlib
import importlib.util
import inspect
import pkgutil
from pathlib import Path

from names import reexports

ROOTS = ("adverbs", "adverbs.grammars", "adverbs.skills")
# Running it is running the command line; its one line is documented by the command reference.
SKIPPED = {"adverbs.__main__"}
FOLDER = "reference/modules"


def _walk(package: str, folders) -> dict[str, bool]:
    modules = {}
    for info in pkgutil.iter_modules([str(folder) for folder in folders]):
        name = f"{package}.{info.name}"
        if name in SKIPPED:
            continue
        modules[name] = info.ispkg
        if info.ispkg:
            modules.update(_walk(name, [Path(info.module_finder.path) / info.name]))
    return modules


def package_modules() -> dict[str, bool]:
    """Module name -> whether it is a package, for every module of the installed package."""
    modules: dict[str, bool] = {}
    for root in ROOTS:
        spec = importlib.util.find_spec(root)
        if spec is None or not spec.submodule_search_locations:
            raise RuntimeError(f"{root} is not installed: pip install -e '.[docs]' first")
        modules[root] = True
        modules.update(_walk(root, spec.submodule_search_locations))
    return dict(sorted(modules.items()))


def _summary(target: str) -> str:
    module, _, name = target.rpartition(".")
    try:
        found = getattr(importlib.import_module(module), name)
    except (ImportError, AttributeError):
        return ""
    doc = inspect.getdoc(found) if inspect.isclass(found) or callable(found) else None
    first = (doc or "").strip().split("\n\n")[0].replace("\n", " ")
    return f": {first}" if first else ""


def page_text(module: str, is_package: bool, modules: dict[str, bool]) -> str:
    # Names a module's __all__ takes from elsewhere are documented where they are defined and
    # listed on this page; a package lists every name of its __all__.
    listed = reexports(module)
    borrowed = {n: t for n, t in listed.items() if t != f"{module}.{n}"}
    names = listed if is_package and borrowed else borrowed
    lines = [
        f"# `{module}`",
        "",
        "```{eval-rst}",
        f".. automodule:: {module}",
        "   :members:",
        "   :show-inheritance:",
        # Everything the module defines, documented or named in __all__ or not: the docstrings
        # refer to constants and helpers that no __all__ lists.
        "   :ignore-module-all:",
        "```",
        "",
    ]
    if names:
        # The summaries are the docstrings' first paragraphs, reStructuredText like the rest.
        lines += ["## Names", "", "```{eval-rst}"]
        lines += [
            f"- :py:obj:`{name} <{target}>`{_summary(target)}" for name, target in names.items()
        ]
        lines += ["```", ""]
    children = [
        name
        for name in modules
        if name.rpartition(".")[0] == module and (is_package and name != module)
    ]
    if children:
        lines += ["```{toctree}", ":caption: Submodules", ":maxdepth: 1", "", *children, "```", ""]
    return "\n".join(lines)


def write_pages(app) -> None:
    folder = Path(app.srcdir) / FOLDER
    folder.mkdir(parents=True, exist_ok=True)
    modules = package_modules()
    # Only the root hangs from the reference's own toctree; every other module from its package.
    wanted = {
        f"{name}.md": page_text(name, is_package, modules) for name, is_package in modules.items()
    }
    for path in folder.glob("*.md"):
        if path.name not in wanted:
            path.unlink()
    for name, text in wanted.items():
        path = folder / name
        if not path.exists() or path.read_text(encoding="utf-8") != text:
            path.write_text(text, encoding="utf-8")


def setup(app):
    app.connect("builder-inited", write_pages)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
