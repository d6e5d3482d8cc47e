"""The installed package's layout: imports point downward, never in a circle, no module is long,
and every library a module imports is a declared dependency.

The import graph is read from the source of every module of the installed ``adverbs`` (its
``adverbs.grammars`` and ``adverbs.skills`` included), never by importing them: every ``import``
and ``from ... import`` counts, at module level or inside a function, and so does
``import_module("...")`` with a constant name. ``from package import name`` is an import of the
submodule ``package.name`` when there is one, and of ``package`` itself otherwise; importing a
submodule is not counted as importing its parent packages (Python runs their ``__init__`` first,
whatever imports what).
"""

from __future__ import annotations

import ast
import importlib.util
import pkgutil
import re
import sys
from dataclasses import dataclass
from importlib import metadata
from pathlib import Path

import pytest

# The packages an install maps: adverbs/, and the top-level grammars/ and skills/ folders that
# install as adverbs.grammars and adverbs.skills (in an editable install they are not inside
# adverbs/, so walking adverbs/ alone would miss them).
ROOTS = ("adverbs", "adverbs.grammars", "adverbs.skills")
LONGEST_MODULE = 400  # lines: a module has one job


@dataclass(frozen=True)
class Import:
    source: str
    target: str
    line: int


def _walk(package: str, folders) -> dict[str, Path]:
    modules = {}
    for folder in folders:
        for info in pkgutil.iter_modules([folder]):
            name = f"{package}.{info.name}"
            if info.ispkg:
                modules[name] = Path(folder) / info.name / "__init__.py"
                modules.update(_walk(name, [Path(folder) / info.name]))
            else:
                modules[name] = Path(folder) / f"{info.name}.py"
    return modules


def package_modules() -> dict[str, Path]:
    """Module name -> source file for every module of the installed package."""
    modules = {}
    for root in ROOTS:
        spec = importlib.util.find_spec(root)
        assert spec is not None and spec.origin, f"{root} is not installed"
        modules[root] = Path(spec.origin)
        modules.update(_walk(root, spec.submodule_search_locations))
    return modules


def _targets(node: ast.AST, module: str, is_package: bool):
    """The modules ``node`` names, as absolute names (relative imports resolved)."""
    if isinstance(node, ast.Import):
        yield from (alias.name for alias in node.names)
    elif isinstance(node, ast.ImportFrom):
        if node.level:
            parts = module.split(".") if is_package else module.split(".")[:-1]
            parts = parts[: len(parts) - (node.level - 1)]
            base = ".".join([*parts, node.module] if node.module else parts)
        else:
            base = node.module
        yield base
        yield from (f"{base}.{alias.name}" for alias in node.names)
    elif (
        isinstance(node, ast.Call)
        and node.args
        and isinstance(node.args[0], ast.Constant)
        and isinstance(node.args[0].value, str)
        and getattr(node.func, "attr", getattr(node.func, "id", None)) == "import_module"
    ):
        yield node.args[0].value.partition(":")[0]


def import_graph(modules: dict[str, Path]) -> list[Import]:
    """Every import of one module of the package by another."""
    imports = []
    for module, path in modules.items():
        tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
        is_package = path.name == "__init__.py"
        for node in ast.walk(tree):
            names = list(_targets(node, module, is_package))
            if not names:
                continue
            if isinstance(node, ast.ImportFrom):
                base, members = names[0], names[1:]
                submodules = [name for name in members if name in modules]
                # ``from package import submodule`` imports the submodule; any other name
                # comes from the package itself.
                names = submodules + ([base] if len(submodules) < len(members) else [])
            imports += [
                Import(module, name, node.lineno)
                for name in names
                if name in modules and name != module
            ]
    return imports


def find_cycles(imports: list[Import]) -> list[list[Import]]:
    """The shortest cycle through each module that lies on one (groups by Tarjan's algorithm),
    each cycle once."""
    edges: dict[str, list[Import]] = {}
    for edge in imports:
        edges.setdefault(edge.source, []).append(edge)
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    groups: list[set[str]] = []

    def connect(module: str) -> None:
        index[module] = low[module] = len(index)
        stack.append(module)
        for edge in edges.get(module, ()):
            if edge.target not in index:
                connect(edge.target)
                low[module] = min(low[module], low[edge.target])
            elif edge.target in stack:
                low[module] = min(low[module], index[edge.target])
        if low[module] == index[module]:
            group = set()
            while True:
                member = stack.pop()
                group.add(member)
                if member == module:
                    break
            if len(group) > 1:
                groups.append(group)

    for module in sorted(edges):
        if module not in index:
            connect(module)
    cycles, seen = [], set()
    for group in groups:
        for module in sorted(group):
            cycle = _cycle_in(module, group, edges)
            key = frozenset((edge.source, edge.target) for edge in cycle)
            if key not in seen:
                seen.add(key)
                cycles.append(cycle)
    return cycles


def _cycle_in(start: str, group: set[str], edges: dict[str, list[Import]]) -> list[Import]:
    # Breadth-first from start back to start inside the group: the shortest such cycle.
    paths = {start: []}
    frontier = [start]
    while frontier:
        following = []
        for module in frontier:
            for edge in edges.get(module, ()):
                if edge.target == start:
                    return paths[module] + [edge]
                if edge.target in group and edge.target not in paths:
                    paths[edge.target] = paths[module] + [edge]
                    following.append(edge.target)
        frontier = following
    raise AssertionError(f"no cycle through {start}")


def describe(cycle: list[Import], modules: dict[str, Path]) -> str:
    steps = " -> ".join([cycle[0].source, *(edge.target for edge in cycle)])
    where = "".join(
        f"\n    {modules[edge.source]}:{edge.line} imports {edge.target}" for edge in cycle
    )
    return steps + where


@pytest.fixture(scope="module")
def modules() -> dict[str, Path]:
    return package_modules()


@pytest.fixture(scope="module")
def imports(modules) -> list[Import]:
    return import_graph(modules)


def test_the_walk_finds_every_layer(modules):
    for name in (
        "adverbs.cli.main",
        "adverbs.grammars",
        "adverbs.skills.core.protocols",
        "adverbs.skills.fetch_slide.skill",
        "adverbs.skills.human.teach",
    ):
        assert name in modules


def test_the_graph_sees_function_level_and_relative_imports(tmp_path):
    package = tmp_path / "loop"
    package.mkdir()
    (package / "__init__.py").write_text("")
    (package / "a.py").write_text("def f():\n    from . import b\n")
    (package / "b.py").write_text("from loop.c import thing\n")
    (package / "c.py").write_text("import importlib\nimportlib.import_module('loop.a')\n")
    modules = {"loop": package / "__init__.py", **{f"loop.{n}": package / f"{n}.py" for n in "abc"}}
    (cycle,) = find_cycles(import_graph(modules))
    text = describe(cycle, modules)
    assert text.startswith("loop.a -> loop.b -> loop.c -> loop.a"), text
    assert f"{package / 'a.py'}:2 imports loop.b" in text


def test_no_import_cycle(modules, imports):
    cycles = find_cycles(imports)
    assert not cycles, "import cycles:\n" + "\n".join(describe(c, modules) for c in cycles)


# The contract between groups, as import-linter's "layers" contracts state it: a module may
# import its own group and the groups of the layers below its own, never a layer above, and
# groups that share a layer are independent of one another. A group is a subpackage of
# adverbs/ or skills/; a subpackage of skills/ that is not named here is a body (a skill with
# its environment, skill, labeller and renderer), and bodies are independent of one another.
LAYERS = (
    ("adverbs.__main__",),
    ("adverbs.skills.commands",),
    ("adverbs.skills.study",),
    ("adverbs.skills.experiment", "adverbs.skills.human"),
    ("BODIES",),
    ("adverbs.skills.searchers",),
    ("adverbs.skills.labels",),
    ("adverbs.skills.storage", "adverbs.skills.tasks", "adverbs.skills.runtime"),
    ("adverbs.skills.core", "adverbs.skills"),
    ("adverbs.cli",),
    ("adverbs.console",),
    ("adverbs", "adverbs.testing"),
    ("adverbs.grounding",),
    ("adverbs.parsing",),
    ("adverbs.grammar",),
    ("adverbs.language",),
    ("adverbs.io",),
    ("adverbs.errors", "adverbs.grammars"),
)
# The command line sits above the bodies in the list only so that the commands of
# adverbs.skills may use its options; nothing else of adverbs.skills may import it.
COMMAND_LINE = "adverbs.cli"
COMMAND_LINE_USERS = ("adverbs.__main__", "adverbs.cli", "adverbs.skills.commands")


def group_of(module: str) -> str:
    """The group a module belongs to: the longest group name of :data:`LAYERS` it lies in, or
    ``adverbs.skills.<body>`` for a body."""
    named = [name for layer in LAYERS for name in layer if name != "BODIES"]
    inside = [name for name in named if module == name or module.startswith(name + ".")]
    best = max(inside, key=len)
    if best == "adverbs.skills" and module != "adverbs.skills":
        return ".".join(module.split(".")[:3])
    return best


def layer_of(group: str) -> int:
    for rank, layer in enumerate(LAYERS):
        if group in layer:
            return rank
    return next(rank for rank, layer in enumerate(LAYERS) if "BODIES" in layer)


def contract_breaches(imports: list[Import]) -> list[str]:
    breaches = []
    for edge in imports:
        source, target = group_of(edge.source), group_of(edge.target)
        if source == target:
            continue
        if layer_of(target) < layer_of(source):
            breaches.append(
                f"{edge.source}:{edge.line} imports {edge.target}: {target} is a "
                f"layer above {source}"
            )
        elif layer_of(target) == layer_of(source):
            breaches.append(
                f"{edge.source}:{edge.line} imports {edge.target}: {source} and "
                f"{target} share a layer and must stay independent"
            )
        elif target == COMMAND_LINE and source not in COMMAND_LINE_USERS:
            breaches.append(
                f"{edge.source}:{edge.line} imports {edge.target}: only "
                f"{', '.join(COMMAND_LINE_USERS)} may use the command line"
            )
    return breaches


def test_every_module_lies_in_a_group(modules):
    groups = {group_of(module) for module in modules}
    named = {name for layer in LAYERS for name in layer}
    bodies = groups - named
    assert {"adverbs.skills.ball_throw", "adverbs.skills.fetch_slide"} <= bodies
    assert all(body.startswith("adverbs.skills.") and body.count(".") == 2 for body in bodies)


def test_imports_keep_to_the_layers(imports):
    breaches = contract_breaches(imports)
    assert not breaches, "\n".join(breaches)


def test_the_contract_catches_a_breach():
    def edge(source, target):
        return Import(source, target, 1)

    assert (
        contract_breaches(
            [
                edge("adverbs.parsing.parser", "adverbs.grammar.lexicon"),
                edge("adverbs.skills.human.teach", "adverbs.skills.core"),
            ]
        )
        == []
    )
    breaches = contract_breaches(
        [
            edge("adverbs.language.semantics", "adverbs.parsing.parser"),  # upward
            edge(
                "adverbs.skills.ball_throw.task", "adverbs.skills.fetch_slide.skill"
            ),  # two bodies
            edge("adverbs.skills.experiment.run", "adverbs.skills.human.teach"),  # one layer
            edge("adverbs.skills.storage.file_kinds", "adverbs.cli.options"),  # the command line
            edge("adverbs.cli.main", "adverbs.skills.commands.experiment"),  # upward
        ]
    )
    assert len(breaches) == 5, breaches


def test_the_command_line_options_are_a_leaf(modules, imports):
    # Every command imports adverbs.cli.options; it imports nothing of the package but the
    # errors and the output-path checks below it.
    allowed = {"adverbs.errors", "adverbs.io.paths"}
    assert {e.target for e in imports if e.source == "adverbs.cli.options"} <= allowed
    commands = {
        "adverbs.cli.main",
        "adverbs.cli.commands",
        "adverbs.skills.commands.experiment",
        "adverbs.skills.commands.build_skill",
        "adverbs.skills.commands.human",
    }
    assert commands <= set(modules)
    for command in commands:
        assert any(e.source == command and e.target == "adverbs.cli.options" for e in imports), (
            command
        )


def test_the_repl_imports_no_command(imports):
    targets = {e.target for e in imports if e.source == "adverbs.cli.repl"}
    assert {"adverbs.console.printing", "adverbs.console.lines"} <= targets
    assert not targets & {"adverbs.cli.main", "adverbs.cli.commands"}, targets


def test_no_module_is_longer_than_400_lines(modules):
    long = {
        name: length
        for name, path in modules.items()
        if (length := len(path.read_text(encoding="utf-8").splitlines())) > LONGEST_MODULE
    }
    assert not long, f"modules over {LONGEST_MODULE} lines: {long}"


# Import names whose distribution is named otherwise, for libraries not installed here (those
# that are installed are looked up in their own metadata).
DISTRIBUTIONS = {
    "sklearn": "scikit-learn",
    "yaml": "PyYAML",
    "PIL": "Pillow",
    "gymnasium_robotics": "gymnasium-robotics",
    "tomli": "tomli",  # the study file's reader on Python 3.10 (3.11 has tomllib)
}


def _normalised(name: str) -> str:
    return re.sub(r"[-_.]+", "-", name).lower()


def _guarded(tree: ast.AST) -> set[ast.AST]:
    """The import statements inside a ``try`` that catches ``ImportError``: optional ones."""
    guarded = set()
    for node in ast.walk(tree):
        if not isinstance(node, ast.Try):
            continue
        caught = {ast.unparse(handler.type) for handler in node.handlers if handler.type}
        if caught & {"ImportError", "ModuleNotFoundError"}:
            for statement in node.body:
                guarded |= {
                    n for n in ast.walk(statement) if isinstance(n, (ast.Import, ast.ImportFrom))
                }
    return guarded


def third_party_imports(modules: dict[str, Path]) -> dict[str, dict[str, list[str]]]:
    """Import name -> {"required" | "optional": [file:line, ...]} for every library imported
    by the package that is neither the standard library nor the package itself."""
    found: dict[str, dict[str, list[str]]] = {}
    for path in modules.values():
        tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
        optional = _guarded(tree)
        for node in ast.walk(tree):
            if isinstance(node, ast.Import):
                names = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0:
                names = [node.module]
            else:
                continue
            for name in names:
                top = name.split(".")[0]
                if top in sys.stdlib_module_names or top == "adverbs":
                    continue
                kind = "optional" if node in optional else "required"
                found.setdefault(top, {}).setdefault(kind, []).append(f"{path}:{node.lineno}")
    return found


def declared_dependencies() -> tuple[set[str], set[str]]:
    """The installed distribution's requirements: (always, only with an extra), normalised."""
    always, extras = set(), set()
    for requirement in metadata.requires("adverbs") or ():
        name = _normalised(re.match(r"[A-Za-z0-9][A-Za-z0-9._-]*", requirement).group(0))
        (extras if re.search(r"\bextra\s*==", requirement) else always).add(name)
    return always, extras


def distribution_of(import_name: str) -> str | None:
    installed = metadata.packages_distributions().get(import_name)
    if installed:
        return _normalised(installed[0])
    known = DISTRIBUTIONS.get(import_name)
    return _normalised(known) if known else None


def test_every_imported_library_is_a_declared_dependency(modules):
    always, extras = declared_dependencies()
    problems = []
    for name, places in sorted(third_party_imports(modules).items()):
        distribution = distribution_of(name)
        if distribution is None:
            problems.append(
                f"{name}: no installed distribution provides it and DISTRIBUTIONS "
                f"does not name one ({places})"
            )
        elif "required" in places and distribution not in always:
            problems.append(
                f"{name} (distribution {distribution}) is imported by "
                f"{places['required']} but not in [project] dependencies"
            )
        elif distribution not in always | extras:
            problems.append(
                f"{name} (distribution {distribution}), imported where its absence "
                f"is handled ({places['optional']}), is in no dependency or extra"
            )
    assert not problems, "\n".join(problems)


def test_the_dependency_check_sees_guarded_and_function_level_imports(tmp_path):
    module = tmp_path / "probe.py"
    module.write_text(
        "import os\n"
        "def f():\n    from scipy.signal import lfilter\n"
        "try:\n    import hypothesis\nexcept ImportError:\n    pass\n"
    )
    found = third_party_imports({"probe": module})
    assert set(found) == {"scipy", "hypothesis"}
    assert list(found["scipy"]) == ["required"] and found["scipy"]["required"] == [f"{module}:3"]
    assert list(found["hypothesis"]) == ["optional"]
    assert distribution_of("sklearn") == "scikit-learn"
