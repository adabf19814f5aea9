"""The package's top level (ndva_study/__init__.py): every public name, loaded on first use."""

from __future__ import annotations

import importlib
import pkgutil
import subprocess
import sys

import pytest

import ndva_study


def _homes(package, name: str) -> list:
    """The objects named ``name`` in the ``__all__`` of the package's modules."""
    found = []
    for info in pkgutil.walk_packages(package.__path__, package.__name__ + "."):
        if info.name.endswith(".__main__"):
            continue   # running it is the command line
        module = importlib.import_module(info.name)
        if name in getattr(module, "__all__", ()):
            found.append(getattr(module, name))
    return found


def test_every_public_name_is_the_object_of_its_home_module():
    for name in ndva_study.__all__:
        homes = _homes(ndva_study, name)
        assert homes, f"{name}: in no module's __all__"
        assert all(getattr(ndva_study, name) is h for h in homes), name
    assert set(ndva_study.__all__) <= set(dir(ndva_study))


def test_an_unknown_name_is_an_attribute_error_naming_it():
    with pytest.raises(AttributeError, match="'ndva_study' has no attribute 'steady_sate'"):
        ndva_study.steady_sate  # noqa: B018


def test_importing_the_package_or_a_light_module_loads_no_heavy_library():
    # A fresh interpreter: what `import ndva_study.io` (a sweep notebook's first line)
    # pulls in. scipy, numba, pandas and pymoo cost seconds each process.
    code = ("import sys, ndva_study, ndva_study.io, ndva_study.paths; "
            "print(sorted(m for m in ('scipy', 'numba', 'pandas', 'pymoo', 'matplotlib') "
            "if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout
    assert out.strip() == "[]"


def test_simulate_stays_the_function_after_its_module_is_imported():
    # ndva_study.simulate is a module and, as a public name, its function: importing the
    # module (as ndva_study.steady does) must not rebind the name (notebook 01 calls it).
    import ndva_study.simulate as _module  # noqa: F401
    from ndva_study.simulate import TimeHistory, simulate

    assert ndva_study.simulate is simulate and callable(ndva_study.simulate)
    assert ndva_study.TimeHistory is TimeHistory
    assert sys.modules["ndva_study.simulate"].simulate is simulate


def test_every_plot_is_the_object_of_its_module_and_loads_on_first_use():
    import ndva_study.plots as plots

    for name in plots.__all__:
        homes = _homes(plots, name)
        assert homes and all(getattr(plots, name) is h for h in homes), name
    with pytest.raises(AttributeError, match=r"'ndva_study\.plots' has no attribute 'plot'"):
        plots.plot  # noqa: B018
    # One plot module, not the studies every other one draws.
    code = ("import sys; from ndva_study.plots import use_style; "
            "print('ndva_study.studies.verdicts' in sys.modules, 'scipy' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout
    assert out.split() == ["False", "False"]
