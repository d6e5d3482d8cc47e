"""The built wheel holds one top-level name, every package and every shipped file, and works on
its own.

The wheel is built from a copy of the checkout, then unpacked into an empty folder; a fresh
interpreter imports ``adverbs`` from there (never from the checkout) and loads every shipped
grammar through ``importlib.resources``, which is what an installed copy does.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10
    import tomli as tomllib

CHECKOUT = Path(__file__).resolve().parents[1]
NOT_SHIPPED = {"tests", "benchmarks", "examples", "build", "dist", ".git", ".ci"}


def _copy_source(destination: Path) -> Path:
    """The files a wheel is built from: the project's metadata and its package folders."""
    source = destination / "source"
    source.mkdir()
    config = tomllib.loads((CHECKOUT / "pyproject.toml").read_text())
    setuptools = config["tool"]["setuptools"]
    folders = set(setuptools.get("package-dir", {}).values())
    folders |= {
        name.split(".")[0]
        for name in setuptools.get("packages", [])
        if name.split(".")[0] not in setuptools.get("package-dir", {})
    }
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc", "*.egg-info")
    for folder in sorted(folders):
        shutil.copytree(CHECKOUT / folder, source / folder, ignore=ignore)
    for path in CHECKOUT.iterdir():
        if path.is_file() and (
            path.name == "pyproject.toml" or path.name.startswith(("README", "LICENSE", "MANIFEST"))
        ):
            shutil.copy2(path, source / path.name)
    if not (source / "README.md").exists():
        pytest.fail("README.md is missing: pyproject.toml names it as the readme")
    return source


def _build_wheel(source: Path, out: Path) -> Path:
    # pip is in every venv; run it from the copy's folder so that nothing in the checkout (a
    # stray build/ folder, say) shadows the build tools.
    command = [
        sys.executable,
        "-m",
        "pip",
        "wheel",
        "--no-deps",
        "--quiet",
        "--wheel-dir",
        str(out),
        str(source),
    ]
    result = subprocess.run(command, capture_output=True, text=True, timeout=300, cwd=source.parent)
    assert result.returncode == 0, f"wheel build failed:\n{result.stdout}\n{result.stderr}"
    wheels = sorted(out.glob("adverbs-*.whl"))
    assert len(wheels) == 1, wheels
    return wheels[0]


@pytest.fixture(scope="module")
def wheel(tmp_path_factory) -> Path:
    work = tmp_path_factory.mktemp("wheel")
    return _build_wheel(_copy_source(work), work / "dist")


def _package_dirs() -> dict[str, Path]:
    """Package name -> checkout folder for every folder with an ``__init__.py``."""
    config = tomllib.loads((CHECKOUT / "pyproject.toml").read_text())
    package_dir = config["tool"]["setuptools"].get("package-dir", {})
    roots = {CHECKOUT / folder: name for name, folder in package_dir.items()}
    found = {}
    for init in CHECKOUT.rglob("__init__.py"):
        folder = init.parent
        relative = folder.relative_to(CHECKOUT)
        if relative.parts[0] in NOT_SHIPPED or any(p.startswith(".") for p in relative.parts):
            continue
        for root in sorted(roots, key=lambda r: len(r.parts), reverse=True):
            if folder == root or root in folder.parents:
                inner = folder.relative_to(root).parts
                found[".".join([roots[root], *inner])] = folder
                break
        else:
            found[".".join(relative.parts)] = folder
    return found


def test_the_wheel_installs_one_top_level_name(wheel):
    archive = zipfile.ZipFile(wheel)
    names = archive.namelist()
    top_level = {
        name.split("/")[0] for name in names if not name.split("/")[0].endswith(".dist-info")
    }
    assert top_level == {"adverbs"}, f"the wheel installs {sorted(top_level)}"
    listed = [name for name in names if name.endswith(".dist-info/top_level.txt")]
    if listed:
        assert archive.read(listed[0]).decode().split() == ["adverbs"]


def test_every_package_of_the_checkout_is_in_the_wheel(wheel):
    names = set(zipfile.ZipFile(wheel).namelist())
    missing = [
        package
        for package in _package_dirs()
        if package.replace(".", "/") + "/__init__.py" not in names
    ]
    assert not missing, (
        f"packages missing from the wheel (add them to "
        f"[tool.setuptools] packages in pyproject.toml): {missing}"
    )


def _data_files(package: str, folder: Path):
    """Wheel names of the non-Python files of a package (its sub-packages list their own)."""
    for path in folder.rglob("*"):
        relative = path.relative_to(folder)
        inner = [folder.joinpath(*relative.parts[:i]) for i in range(1, len(relative.parts))]
        if (
            not path.is_file()
            or path.suffix in (".py", ".pyc")
            or "__pycache__" in relative.parts
            or any((part / "__init__.py").exists() for part in inner)
        ):
            continue
        yield path, "/".join([*package.split("."), *relative.parts])


def test_every_grammar_file_and_data_file_is_in_the_wheel(wheel):
    names = set(zipfile.ZipFile(wheel).namelist())
    assert any(path.suffix == ".ccg" for path in (CHECKOUT / "grammars").iterdir()), (
        "the checkout ships no grammar files"
    )
    missing = [
        str(path)
        for package, folder in _package_dirs().items()
        for path, name in _data_files(package, folder)
        if name not in names
    ]
    assert not missing, (
        f"files missing from the wheel (add them to [tool.setuptools.package-data]): {missing}"
    )


def test_the_web_pages_and_their_scripts_and_styles_are_in_the_wheel(wheel):
    # The pages load nothing from the network: every page, script and style is served from
    # the installed package.
    names = set(zipfile.ZipFile(wheel).namelist())
    static = "adverbs/skills/human/web/static/"
    shared = ("phrase.js", "parts/head.html", "parts/phrase-form.html", "parts/pair.html")
    for name in ("join.html", "label.html", "teach.html", "page.js", "page.css", "icon.svg"):
        assert static + name in names, name
    for name in shared:  # what the study's pages share with these
        assert static + name in names, name
    for page in ("join.html", "label.html", "teach.html", *shared):
        text = zipfile.ZipFile(wheel).read(static + page).decode()
        for remote in ("http:", "https:", 'src="//', 'href="//'):
            assert remote not in text, (page, remote)


def test_every_package_data_glob_matches_a_file():
    config = tomllib.loads((CHECKOUT / "pyproject.toml").read_text())
    folders = _package_dirs()
    empty = [
        f"{package}: {pattern}"
        for package, patterns in config["tool"]["setuptools"]["package-data"].items()
        for pattern in patterns
        if not any(folders[package].glob(pattern))
    ]
    assert not empty, f"package-data globs that match no file: {empty}"


LOAD_EVERY_GRAMMAR = r"""
import json, sys
from importlib.metadata import entry_points
from pathlib import Path
import adverbs, adverbs.grammars, adverbs.skills
from adverbs.skills.fetch_slide.skill import SHIPPED_SKILL, _shipped_path
root = Path(sys.argv[1]).resolve()
for module in (adverbs, adverbs.grammars, adverbs.skills):
    assert root in Path(module.__file__).resolve().parents, module.__file__
assert root in _shipped_path(SHIPPED_SKILL).resolve().parents
commands = []
for entry in entry_points(group="adverbs.commands"):
    module = sys.modules[entry.load().__module__]
    assert root in Path(module.__file__).resolve().parents, (entry.name, module.__file__)
    commands.append(entry.name)
commands.sort()
report = {}
for name in adverbs.list_grammars():
    g = adverbs.load_grammar(name)
    for source in getattr(g, "sources", ()):
        text = str(source)
        if "/" in text or "\\" in text:
            assert str(root) in str(Path(text).resolve()), (name, text)
    report[name] = {"axes": list(g.axes),
                    "raw": [str(v) for v in g.parse(g.realise([1] * len(g.axes))).raw]}
print(json.dumps({"grammars": report, "commands": commands}))
"""


def test_shipped_grammars_load_from_the_unpacked_wheel(wheel, tmp_path):
    site = tmp_path / "site"
    with zipfile.ZipFile(wheel) as archive:
        archive.extractall(site)
    elsewhere = tmp_path / "cwd"
    elsewhere.mkdir()
    environment = {
        key: value for key, value in os.environ.items() if key not in ("PYTHONPATH", "PYTHONHOME")
    }
    environment["PYTHONPATH"] = str(site)
    result = subprocess.run(
        [sys.executable, "-c", LOAD_EVERY_GRAMMAR, str(site)],
        cwd=elsewhere,
        env=environment,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert result.returncode == 0, result.stderr
    answer = json.loads(result.stdout)
    assert answer["commands"] == [
        "agreement",
        "build-skill",
        "experiment",
        "fit",
        "label",
        "study",
        "tasks",
        "teach",
    ]
    report = answer["grammars"]
    assert {"ball-throw", "fetch-slide"} <= set(report)
    assert report["ball-throw"]["axes"] == ["speed", "height"]
    assert report["fetch-slide"]["axes"] == ["vertical", "horizontal"]
    for name, loaded in report.items():
        assert loaded["raw"] == ["1"] * len(loaded["axes"]), name


README = CHECKOUT / "README.md"


def test_ci_runs_the_readme_test_command():
    readme_commands = [
        line.strip()
        for line in README.read_text().splitlines()
        if line.startswith("python3 -m venv .venv")
    ]
    ci = (CHECKOUT / ".ci" / "run").read_text().splitlines()
    assert len(readme_commands) == 2, readme_commands
    assert ci[-1].strip() == readme_commands[1]


def test_python_m_pytest_from_the_checkout_stops_with_a_message(wheel, tmp_path):
    # An ordinary install (the unpacked wheel) and a session started with ``python -m pytest``
    # in the repository: the working folder comes first on sys.path, so ``import adverbs``
    # finds the checkout's adverbs/ folder, and conftest.py must stop the session at once.
    site = tmp_path / "site"
    with zipfile.ZipFile(wheel) as archive:
        archive.extractall(site)
    environment = {
        key: value for key, value in os.environ.items() if key not in ("PYTHONPATH", "PYTHONHOME")
    }
    environment["PYTHONPATH"] = str(site)
    command = [
        sys.executable,
        "-m",
        "pytest",
        "-q",
        "-p",
        "no:cacheprovider",
        "--collect-only",
        str(CHECKOUT / "tests" / "test_fetch_slide_dmp.py"),
    ]
    shadowed = subprocess.run(
        command, cwd=CHECKOUT, env=environment, capture_output=True, text=True, timeout=120
    )
    assert shadowed.returncode == 4, shadowed.stdout + shadowed.stderr
    assert "these tests test the installed package" in shadowed.stdout + shadowed.stderr
    assert "run '.venv/bin/pytest -q' instead" in shadowed.stdout + shadowed.stderr
    # The same session started elsewhere imports the installed copy and collects.
    elsewhere = tmp_path / "cwd"
    elsewhere.mkdir()
    installed = subprocess.run(
        command, cwd=elsewhere, env=environment, capture_output=True, text=True, timeout=120
    )
    assert installed.returncode == 0, installed.stdout + installed.stderr


def test_the_wheel_ships_the_type_marker(wheel):
    # PEP 561: without py.typed a type checker ignores the installed package's annotations
    # (adverbs.skills and adverbs.grammars lie under it and are covered by the one marker).
    assert "adverbs/py.typed" in set(zipfile.ZipFile(wheel).namelist())


def _lint_pins() -> dict[str, str]:
    config = tomllib.loads((CHECKOUT / "pyproject.toml").read_text())
    pins = {}
    for requirement in config["project"]["optional-dependencies"]["lint"]:
        name, _, version = requirement.partition("==")
        assert version, f"the lint extra pins every tool exactly: {requirement!r}"
        pins[name.strip()] = version.strip()
    return pins


def test_pre_commit_runs_the_lint_extra_s_versions():
    yaml = pytest.importorskip("yaml")
    pins = _lint_pins()
    config = yaml.safe_load((CHECKOUT / ".pre-commit-config.yaml").read_text())
    by_hook = {hook["id"]: (repo, hook) for repo in config["repos"] for hook in repo["hooks"]}
    ruff_repo, _ = by_hook["ruff-check"]
    assert ruff_repo["rev"] == "v" + pins["ruff"]
    assert "ruff-format" in by_hook
    # mypy runs as CI runs it, on the installed package, with the lint extra's mypy.
    mypy_repo, mypy_hook = by_hook["mypy"]
    assert mypy_repo["repo"] == "local" and mypy_hook["entry"] == "bash .ci/typecheck"
    assert pins["mypy"] in mypy_hook["name"]


def test_ci_lints_and_type_checks_before_the_tests():
    ci = [line.strip() for line in (CHECKOUT / ".ci" / "run").read_text().splitlines()]
    steps = ci[:-1]
    for step in (
        '.venv/bin/pip install ".[test,lint]"',
        ".venv/bin/ruff check .",
        ".venv/bin/ruff format --check .",
        "bash .ci/typecheck",
    ):
        assert step in steps, step
    # Each on a line of its own, so that set -e stops the run at a finding.
    assert steps.index('.venv/bin/pip install ".[test,lint]"') < steps.index("bash .ci/typecheck")
