"""The built wheel holds every package and every shipped grammar, and works on its own.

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
    folders |= {name.split(".")[0] for name in setuptools.get("packages", [])
                if name.split(".")[0] not in setuptools.get("package-dir", {})}
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc", "*.egg-info")
    for folder in sorted(folders):
        shutil.copytree(CHECKOUT / folder, source / folder, ignore=ignore)
    for path in CHECKOUT.iterdir():
        if path.is_file() and (path.name == "pyproject.toml" or path.name.startswith(
                ("README", "LICENSE", "MANIFEST"))):
            shutil.copy2(path, source / path.name)
    if not (source / "README.md").exists():
        pytest.fail("README.md is missing: pyproject.toml names it as the readme")
    return source


def _build_wheel(source: Path, out: Path) -> Path:
    # pip is in every venv; run it from the copy's folder so that nothing in the checkout (a
    # stray build/ folder, say) shadows the build tools.
    command = [sys.executable, "-m", "pip", "wheel", "--no-deps", "--quiet",
               "--wheel-dir", str(out), str(source)]
    result = subprocess.run(command, capture_output=True, text=True, timeout=300,
                            cwd=source.parent)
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


def test_every_package_of_the_checkout_is_in_the_wheel(wheel):
    names = set(zipfile.ZipFile(wheel).namelist())
    missing = [package for package in _package_dirs()
               if package.replace(".", "/") + "/__init__.py" not in names]
    assert not missing, (f"packages missing from the wheel (add them to "
                         f"[tool.setuptools] packages in pyproject.toml): {missing}")


def _data_files(package: str, folder: Path):
    """Wheel names of the non-Python files of a package (its sub-packages list their own)."""
    for path in folder.rglob("*"):
        relative = path.relative_to(folder)
        inner = [folder.joinpath(*relative.parts[:i]) for i in range(1, len(relative.parts))]
        if (not path.is_file() or path.suffix in (".py", ".pyc") or "__pycache__" in relative.parts
                or any((part / "__init__.py").exists() for part in inner)):
            continue
        yield path, "/".join([*package.split("."), *relative.parts])


def test_every_grammar_file_and_data_file_is_in_the_wheel(wheel):
    names = set(zipfile.ZipFile(wheel).namelist())
    assert any(path.suffix == ".ccg" for path in (CHECKOUT / "grammars").iterdir()), \
        "the checkout ships no grammar files"
    missing = [str(path) for package, folder in _package_dirs().items()
               for path, name in _data_files(package, folder) if name not in names]
    assert not missing, ("files missing from the wheel (add them to "
                         f"[tool.setuptools.package-data]): {missing}")


LOAD_EVERY_GRAMMAR = r"""
import json, sys
from pathlib import Path
import adverbs, adverbs.grammars
root = Path(sys.argv[1]).resolve()
for module in (adverbs, adverbs.grammars):
    assert root in Path(module.__file__).resolve().parents, module.__file__
report = {}
for name in adverbs.list_grammars():
    g = adverbs.load_grammar(name)
    for source in getattr(g, "sources", ()):
        text = str(source)
        if "/" in text or "\\" in text:
            assert str(root) in str(Path(text).resolve()), (name, text)
    report[name] = {"axes": list(g.axes),
                    "raw": [str(v) for v in g.parse(g.realise([1] * len(g.axes))).raw]}
print(json.dumps(report))
"""


def test_shipped_grammars_load_from_the_unpacked_wheel(wheel, tmp_path):
    site = tmp_path / "site"
    with zipfile.ZipFile(wheel) as archive:
        archive.extractall(site)
    elsewhere = tmp_path / "cwd"
    elsewhere.mkdir()
    environment = {key: value for key, value in os.environ.items()
                   if key not in ("PYTHONPATH", "PYTHONHOME")}
    environment["PYTHONPATH"] = str(site)
    result = subprocess.run([sys.executable, "-c", LOAD_EVERY_GRAMMAR, str(site)],
                            cwd=elsewhere, env=environment, capture_output=True, text=True,
                            timeout=120)
    assert result.returncode == 0, result.stderr
    report = json.loads(result.stdout)
    assert {"ball-throw", "fetch-slide"} <= set(report)
    assert report["ball-throw"]["axes"] == ["speed", "height"]
    assert report["fetch-slide"]["axes"] == ["vertical", "horizontal"]
    for name, loaded in report.items():
        assert loaded["raw"] == ["1"] * len(loaded["axes"]), name
