"""Every public function and class documents every parameter, numpydoc style.

In the manner of python-control's ``control/tests/docstrings_test.py``: walk the package,
parse each public callable's docstring with :mod:`numpydoc.docscrape`, and fail on a
parameter the docstring does not name, on an empty description, and on a physical
quantity whose description gives no unit.
"""

from __future__ import annotations

import importlib
import inspect
import pkgutil
import re

import pytest
from numpydoc.docscrape import ClassDoc, FunctionDoc

import ndva_study

#: Parameters that are physical quantities, and the units their description must give.
UNITS = {
    "m1": "kg", "m2": "kg", "k1": "N/m", "k2": "N/m", "c1": "N s/m", "c2": "N s/m",
    "a1": "N/m", "a3": "N/m", "a5": "N/m", "zeta1": "-", "zeta2": "-", "t_end": "s",
    "t_start": "s", "dt": "s", "omega": "rad/s", "F_bpf": "N", "x_rel": "m", "v_rel": "m/s",
}


def _modules():
    for info in pkgutil.walk_packages(ndva_study.__path__, "ndva_study."):
        name = info.name
        if any(part.startswith("_") for part in name.split(".")[1:]) or name.endswith("__main__"):
            continue
        yield importlib.import_module(name)


def _public_callables():
    seen = set()
    for mod in _modules():
        # The exported names, and any other public function the module defines: a helper
        # a notebook calls is public whether or not it is exported.
        defined = [n for n, o in vars(mod).items() if not n.startswith("_")
                   and inspect.isfunction(o) and o.__module__ == mod.__name__]
        for name in dict.fromkeys([*getattr(mod, "__all__", ()), *defined]):
            obj = getattr(mod, name)
            if getattr(obj, "__module__", None) != mod.__name__ or id(obj) in seen:
                continue
            if inspect.isfunction(obj):
                seen.add(id(obj))
                yield f"{mod.__name__}.{name}", obj, False
            elif inspect.isclass(obj):
                seen.add(id(obj))
                yield f"{mod.__name__}.{name}", obj, True
                for meth_name, meth in vars(obj).items():
                    if meth_name.startswith("_") or not inspect.isfunction(meth):
                        continue
                    yield f"{mod.__name__}.{name}.{meth_name}", meth, False


CALLABLES = sorted(_public_callables(), key=lambda c: c[0])


def _documented(doc) -> dict[str, str]:
    out = {}
    for section in ("Parameters", "Other Parameters", "Attributes"):
        for p in doc[section]:
            for n in re.split(r",\s*", p.name):
                out[n.strip().lstrip("*")] = " ".join(p.desc).strip() or p.type
    return out


def _parameters(obj, is_class: bool) -> list[str]:
    if is_class and hasattr(obj, "_fields"):       # a NamedTuple: its fields
        return list(obj._fields)
    if is_class and "__init__" not in vars(obj):   # an inherited constructor (an exception)
        return []
    target = obj.__init__ if is_class else obj
    try:
        sig = inspect.signature(target)
    except (TypeError, ValueError):
        return []
    names = []
    for p in sig.parameters.values():
        if p.name in ("self", "cls"):
            continue
        names.append(p.name)
    return names


def test_the_walk_finds_the_package():
    modules = {m.__name__ for m in _modules()}
    assert {"ndva_study.scenario", "ndva_study.design.ga", "ndva_study.studies.verdicts",
            "ndva_study.plots.paper", "ndva_study.pipeline.sweep"} <= modules
    assert len(CALLABLES) > 150


@pytest.mark.parametrize("module", sorted(m.__name__ for m in _modules()))
def test_every_module_says_what_it_is(module):
    doc = importlib.import_module(module).__doc__
    assert doc and len(doc.strip()) > 20, f"{module} has no module docstring"


@pytest.mark.parametrize(("name", "obj", "is_class"), CALLABLES, ids=[c[0] for c in CALLABLES])
def test_every_parameter_is_documented(name, obj, is_class):
    assert obj.__doc__ and obj.__doc__.strip(), f"{name} has no docstring"
    doc = ClassDoc(obj, config={"show_class_members": False}) if is_class else FunctionDoc(obj)
    documented = _documented(doc)
    params = _parameters(obj, is_class)
    missing = [p for p in params if p not in documented]
    assert not missing, f"{name}: parameters {missing} are not in its docstring"
    empty = [p for p in params if not documented[p]]
    assert not empty, f"{name}: parameters {empty} have no description"
    no_unit = [p for p in params if p in UNITS and UNITS[p] not in documented[p]]
    assert not no_unit, f"{name}: {no_unit} give no unit ({[UNITS[p] for p in no_unit]})"
