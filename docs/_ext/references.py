"""Cross-references as this project's docstrings write them, resolved without a network.

* A name is read as the module it appears in reads it (:mod:`names`): ``LabelSession.open`` in
  a module that imports ``LabelSession`` links to ``LabelSession.open`` where it is defined, and
  an annotation's ``Entry`` to the ``Entry`` the module imported, not to any class of that name.
* A name a package re-exports (``adverbs.AdverbError``, ``adverbs.skills.core.Task``) links to
  the page of the module that defines it.
* A name of another library (``numpy.random.Generator``, ``argparse.ArgumentParser``, the
  ``np.ndarray`` of an annotation) is shown as code without a link: the build fetches no other
  project's inventory. So are the types of signatures and of numpydoc's fields that name
  nothing documented: they are prose as often as names ("ndarray, shape (n, d)").

Every other role written in a docstring or a page (``:class:`...```) must resolve: with
``nitpicky`` on, one that points nowhere in this package fails the build.
"""

from __future__ import annotations

import builtins
import importlib.util

from names import canonical, qualify
from sphinx.addnodes import pending_xref

OWN = "adverbs"
# Annotations name numpy by its usual alias.
ALIASES = {"np": "numpy", "npt": "numpy.typing"}


def _target(node) -> str:
    return node.get("reftarget", "").lstrip("~.").strip()


def _is_foreign(target: str, reftype: str) -> bool:
    """Whether ``target`` names something of another library or of Python itself: a builtin,
    anything under an importable module, or a module outside this package that is not installed
    (``dask.distributed`` of an optional extra; module names are lower case, so a relative
    ``LabelSession.open`` is never taken for one)."""
    root = target.split(".")[0]
    root = ALIASES.get(root, root)
    if root == OWN or not root.isidentifier():
        return False
    if hasattr(builtins, root) or (root.islower() and ("." in target or reftype == "mod")):
        return True
    try:
        return importlib.util.find_spec(root) is not None
    except (ImportError, ValueError):
        return False


def _written_as_a_role(node) -> bool:
    # XRefRole sets refwarn; the xrefs of signatures and of typed fields do not.
    return "refwarn" in node


def qualify_through_imports(app, doctree) -> None:
    """Give each unqualified py reference the full name its module's imports give it, before
    Sphinx's fuzzy search picks one of several classes that share a name."""
    for node in doctree.findall(pending_xref):
        if node.get("refdomain") != "py":
            continue
        # The role has already made the text shown, so only the target changes.
        target = node.get("reftarget", "")
        if target.startswith((OWN + ".", ".")):
            continue
        # As the module reads the name, or else as the package's public names read it.
        full = qualify(target, node.get("py:module")) or qualify(target, OWN)
        if full is None or not full.startswith(OWN + "."):
            continue
        if node.get("py:class") and _is_member(node.get("py:module"), node["py:class"], target):
            continue
        node["reftarget"] = full


def _is_member(module: str, cls: str, target: str) -> bool:
    head = target.split(".")[0]
    try:
        found = importlib.import_module(module)
        for part in cls.split("."):
            found = getattr(found, part)
    except (ImportError, AttributeError):
        return False
    return hasattr(found, head)


def resolve_reexport(app, env, node, contnode):
    if node.get("refdomain") != "py":
        return None
    target = _target(node)
    module = node.get("py:module")
    candidates = [target] + ([f"{module}.{target}"] if module else [])
    domain = env.get_domain("py")
    for candidate in candidates:
        defined = canonical(candidate, OWN)
        if defined is None:
            continue
        found = domain.resolve_xref(
            env,
            node.get("refdoc", env.docname),
            app.builder,
            node["reftype"],
            defined,
            node,
            contnode,
        )
        if found is not None:
            return found
    return None


def quiet_foreign(app, domain, node) -> bool | None:
    """Keep the warning for a role that points nowhere in this package; drop it for other
    libraries' names and for the types of signatures and fields."""
    if domain is None or domain.name != "py":
        return None
    if not _written_as_a_role(node) or _is_foreign(_target(node), node.get("reftype", "")):
        return True
    return None


def setup(app):
    app.connect("doctree-read", qualify_through_imports)
    app.connect("missing-reference", resolve_reexport)
    app.connect("warn-missing-reference", quiet_foreign)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
