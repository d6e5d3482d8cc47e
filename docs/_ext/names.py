"""What a name means inside one of the package's modules, read from the module's source.

A docstring or an annotation says ``Grammar`` or ``LabelSession.open`` the way the module's own
code does, through its imports. :func:`module_names` maps each name a module defines or imports
(at module level, inside ``if TYPE_CHECKING:`` or inside a function) to the full name of what it
is, so the documentation can link it to the page where that is defined.
"""

from __future__ import annotations

import ast
import functools
import importlib
import importlib.util
from pathlib import Path


def _source(module: str) -> tuple[ast.Module, bool] | None:
    try:
        spec = importlib.util.find_spec(module)
    except (ImportError, ValueError):
        return None
    if spec is None or not spec.origin or not spec.origin.endswith(".py"):
        return None
    tree = ast.parse(Path(spec.origin).read_text(encoding="utf-8"))
    return tree, spec.origin.endswith("__init__.py")


@functools.cache
def module_names(module: str) -> dict[str, str]:
    """Name -> full name, for every name ``module`` defines or imports."""
    found = _source(module)
    if found is None:
        return {}
    tree, is_package = found
    names: dict[str, str] = {}
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                parts = module.split(".") if is_package else module.split(".")[:-1]
                parts = parts[: len(parts) - node.level + 1]
                base = ".".join([*parts, *filter(None, [base])])
            for alias in node.names:
                names.setdefault(alias.asname or alias.name, f"{base}.{alias.name}")
        elif isinstance(node, ast.Import):
            for alias in node.names:
                if alias.asname:
                    names.setdefault(alias.asname, alias.name)
    for node in tree.body:
        if isinstance(node, (ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)):
            names[node.name] = f"{module}.{node.name}"
        elif isinstance(node, (ast.Assign, ast.AnnAssign)):
            targets = node.targets if isinstance(node, ast.Assign) else [node.target]
            for target in targets:
                if isinstance(target, ast.Name):
                    names[target.id] = f"{module}.{target.id}"
    return names


@functools.cache
def reexports(module: str) -> dict[str, str]:
    """Name -> full name of where it is defined, for each name of ``module.__all__``."""
    loaded = importlib.import_module(module)
    listed = getattr(loaded, "__all__", None) or ()
    known = module_names(module)
    answer = {}
    for name in listed:
        full = known.get(name, f"{module}.{name}")
        if full == f"{module}.{name}":
            # Imported on first use by the module's __getattr__: ask the object where it lives.
            value = getattr(loaded, name, None)
            defined_in = getattr(value, "__module__", None)
            qualname = getattr(value, "__qualname__", None)
            if isinstance(defined_in, str) and isinstance(qualname, str):
                full = f"{defined_in}.{qualname}"
        answer[name] = full
    return answer


def qualify(target: str, module: str | None) -> str | None:
    """The full name ``target`` stands for inside ``module`` (``Shift.raw`` in
    ``adverbs.language.semantics`` -> ``adverbs.language.semantics.Shift.raw``), or None."""
    if not module:
        return None
    head, dot, rest = target.partition(".")
    full = module_names(module).get(head)
    if full is None:
        return None
    return full + dot + rest


def canonical(target: str, own: str = "adverbs") -> str | None:
    """Where a name that a package re-exports is defined (``adverbs.AdverbError`` ->
    ``adverbs.errors.AdverbError``), members included, or None."""
    parts = target.split(".")
    if parts[0] != own:
        return None
    for cut in range(len(parts) - 1, 0, -1):
        package = ".".join(parts[:cut])
        try:
            names = reexports(package)
        except (ImportError, SyntaxError, OSError):
            continue
        defined = names.get(parts[cut])
        if defined and defined != f"{package}.{parts[cut]}":
            return ".".join([defined, *parts[cut + 1 :]])
    return None
