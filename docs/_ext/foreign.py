"""Keep other libraries' text out of the API reference.

A class of ours that derives from a library's class (a Gymnasium ``Env``, a scikit-learn
estimator) gets members and docstrings from it: scikit-learn attaches ``set_*_request`` methods,
and a method we override without a docstring inherits the library's. That text points into the
library's own documentation, which this build does not have, and says nothing about our class;
such members are left out, and the library's reference is where to read about them.
"""

from __future__ import annotations

import importlib
import inspect

OWN = "adverbs"


def _own(module: object) -> bool:
    return isinstance(module, str) and (module == OWN or module.startswith(OWN + "."))


def _docstring_source(obj) -> type | None:
    """The class whose docstring an undocumented method of ours inherits, or None."""
    qualname = getattr(obj, "__qualname__", "")
    owner_name, _, name = qualname.rpartition(".")
    if not owner_name or "<" in owner_name:
        return None
    try:
        owner = importlib.import_module(obj.__module__)
        for part in owner_name.split("."):
            owner = getattr(owner, part)
    except (ImportError, AttributeError):
        return None
    for base in inspect.getmro(owner)[1:]:
        inherited = base.__dict__.get(name)
        if inherited is not None and getattr(inherited, "__doc__", None):
            return base
    return None


def skip_foreign_members(app, what, name, obj, skip, options):
    if not callable(obj):
        return None
    defined_in = getattr(obj, "__module__", None)
    if isinstance(defined_in, str) and not _own(defined_in):
        return True
    if _own(defined_in) and not getattr(obj, "__doc__", None):
        source = _docstring_source(obj)
        if source is not None and not _own(source.__module__):
            return True
    return None


def setup(app):
    app.connect("autodoc-skip-member", skip_foreign_members)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
