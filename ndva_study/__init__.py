"""ndva_study: an open replication of a nonlinear dynamic vibration absorber (NDVA) study
for helicopter fuselages, in the paper's notation.

The layout, from the bottom up:

* vocabulary — :mod:`~ndva_study.paths` (where files are), :mod:`~ndva_study.errors`,
  :mod:`~ndva_study.status` (one outcome enumeration), :mod:`~ndva_study.checks`
  (argument checks), :mod:`~ndva_study.io` (atomic files), :mod:`~ndva_study.paper`
  (Table 1 and the reported numbers);
* the model — :mod:`~ndva_study.system` (the primary and its excitation),
  :mod:`~ndva_study.model` (Eq. (1)–(11), the one :class:`Absorber`),
  :mod:`~ndva_study.settings` (the solver), :mod:`~ndva_study.scenario` (a reading: one of
  each, with provenance), :mod:`~ndva_study.frf` (exact linear truth),
  :mod:`~ndva_study.simulate` (time histories: fast and reference integrators),
  :mod:`~ndva_study.steady` (the periodic steady state, fast and reference paths),
  :mod:`~ndva_study.spectrum` (FFT, whole-record measurements, attenuation),
  :mod:`~ndva_study.tuning` (linear absorber tunings), :mod:`~ndva_study.periodic`
  (shooting, continuation, harmonic balance);
* the design — :mod:`~ndva_study.design` (Eq. (12), genes, the GA, comparisons);
* the studies — :mod:`~ndva_study.studies` (replication, verdicts, robustness, Pareto
  front, optimisers);
* the figures — :mod:`~ndva_study.plots` (every ``*_plot``, deterministic saving);
* the pipeline — :mod:`~ndva_study.pipeline` (notebooks, sweeps).

``import ndva_study as nd`` gives the names most used below.
"""

from __future__ import annotations

import importlib
import sys
import types
from typing import TYPE_CHECKING, Any

# The names below are loaded on first use (PEP 562), so that ``import ndva_study`` and the
# import of a light module (``ndva_study.io``, ``ndva_study.paths``) do not pay for scipy,
# numba, pandas and pymoo: 3 s in every sweep worker, notebook kernel and explorer start.
_HOMES = {
    "design": ("GAResult", "evaluate_table1", "fitness", "read_ga_result", "run_ga"),
    "errors": ("ScenarioError", "ScenarioWarning", "SimulationError", "SteadyStateWarning"),
    "frf": ("linear_amplitudes", "receptance"),
    "model": ("CONFIGURATIONS", "Absorber"),
    "periodic": ("PeriodicSolution", "natural_continuation", "solve_periodic"),
    "scenario": ("Scenario", "absorber_for", "load_scenario", "reference_scenario_path"),
    "settings": ("SolverSettings",),
    "simulate": ("TimeHistory", "simulate"),
    "spectrum": ("attenuation", "attenuation_ratio", "harmonic_amplitudes",
                 "record_amplitudes"),
    "status": ("Status",),
    "steady": ("SteadyState", "steady_state", "steady_state_amplitudes",
               "steady_state_batch"),
    "system": ("System",),
    "tuning": ("tuned_absorber", "tuned_scenario", "tuning_table"),
}
_HOME_OF = {name: module for module, names in _HOMES.items() for name in names}

if TYPE_CHECKING:
    from .design import GAResult, evaluate_table1, fitness, read_ga_result, run_ga
    from .errors import ScenarioError, ScenarioWarning, SimulationError, SteadyStateWarning
    from .frf import linear_amplitudes, receptance
    from .model import CONFIGURATIONS, Absorber
    from .periodic import PeriodicSolution, natural_continuation, solve_periodic
    from .scenario import Scenario, absorber_for, load_scenario, reference_scenario_path
    from .settings import SolverSettings
    from .simulate import TimeHistory, simulate
    from .spectrum import attenuation, attenuation_ratio, harmonic_amplitudes, record_amplitudes
    from .status import Status
    from .steady import SteadyState, steady_state, steady_state_amplitudes, steady_state_batch
    from .system import System
    from .tuning import tuned_absorber, tuned_scenario, tuning_table

__version__ = "0.1.0"

__all__ = [
    "CONFIGURATIONS",
    "Absorber",
    "GAResult",
    "PeriodicSolution",
    "Scenario",
    "ScenarioError",
    "ScenarioWarning",
    "SimulationError",
    "SolverSettings",
    "Status",
    "SteadyState",
    "SteadyStateWarning",
    "System",
    "TimeHistory",
    "absorber_for",
    "attenuation",
    "attenuation_ratio",
    "evaluate_table1",
    "fitness",
    "harmonic_amplitudes",
    "linear_amplitudes",
    "load_scenario",
    "natural_continuation",
    "read_ga_result",
    "receptance",
    "record_amplitudes",
    "reference_scenario_path",
    "run_ga",
    "simulate",
    "solve_periodic",
    "steady_state",
    "steady_state_amplitudes",
    "steady_state_batch",
    "tuned_absorber",
    "tuned_scenario",
    "tuning_table",
]


def __getattr__(name: str) -> Any:
    """The public name ``name``, imported from its module on first use."""
    try:
        module = _HOME_OF[name]
    except KeyError:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}") from None
    value = getattr(importlib.import_module(f".{module}", __name__), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))


class _Package(types.ModuleType):
    """The package module, which keeps a public name that is also a submodule's name.

    The import system binds each submodule to its package's attribute of that name once
    the submodule is loaded; ``simulate`` is both a module and its function, and the
    function is the public name (as it was when the package imported it eagerly).
    """

    def __setattr__(self, name: str, value: Any) -> None:
        if name in _HOME_OF and isinstance(value, types.ModuleType):
            return
        super().__setattr__(name, value)


sys.modules[__name__].__class__ = _Package
