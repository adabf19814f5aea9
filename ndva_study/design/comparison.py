"""Designs side by side: attenuation per harmonic and Eq. (12) of named absorbers.

:func:`compare_designs` measures any named designs in one scenario;
:func:`evaluate_table1` puts the paper's Table 1 NDVA beside our GA optimum and the
BPF-tuned DVA; :func:`reference_absorbers` gives the study's absorbers from the saved GA
results; :func:`read_rejected_designs` the designs once reported and later rejected.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike

from ..errors import DataError
from ..io import read_toml
from ..model import Absorber, k_eff_minimum
from ..paper import TABLE1, table1_absorber
from ..paths import REJECTED_DESIGNS, GAFile, ga_result
from ..scenario import Scenario, absorber_for
from ..simulate import candidate_params
from ..spectrum import (
    Measurement,
    acceleration_g,
    attenuation_ratio,
    attenuation_summary,
    record_amplitudes,
)
from ..status import Status
from ..steady import steady_state_batch
from .ga import read_ga_result
from .objective import DESIGN_VARIABLES, as_design, evaluate, validate_weights

__all__ = [
    "DVA",
    "GA_FREE",
    "GA_NDVA",
    "GA_RELATIVE",
    "SCALAR_KEYS",
    "TABLE1_NDVA",
    "DesignComparison",
    "compare_designs",
    "comparison_scalars",
    "evaluate_table1",
    "read_rejected_designs",
    "reference_absorbers",
    "vibration_table",
]


#: The names of the study's designs, the same in every table, figure and notebook.
DVA = "DVA"
TABLE1_NDVA = "Table 1 NDVA"
GA_NDVA = "GA NDVA"
GA_FREE = "GA NDVA (free mass)"
GA_RELATIVE = "GA NDVA (relative weights)"
#: Short keys of those names in flat scalars (:func:`comparison_scalars`) and sweeps.
SCALAR_KEYS = {DVA: "dva", GA_NDVA: "ndva", TABLE1_NDVA: "table1", GA_FREE: "ndva_free",
               GA_RELATIVE: "ndva_relative"}


def read_rejected_designs(path: str | Path | None = None) -> dict[str, dict[str, Any]]:
    """Designs the study once reported and later rejected (``data/rejected_designs.toml``).

    Parameters
    ----------
    path : str or pathlib.Path, optional
        The file; default :data:`ndva_study.paths.REJECTED_DESIGNS`.

    Returns
    -------
    dict
        By name: ``X`` (ndarray ``(m2, a1, a3, a5)``, kg, N/m, N/m³, N/m⁵),
        ``reported_fitness`` (the Eq. (12) value once reported, m) and the entry's
        ``description``, ``provenance``, ``rejected_because`` and ``scenario``.

    Raises
    ------
    DataError
        On an unreadable file or an entry without its four design variables or texts.
    """
    path = REJECTED_DESIGNS if path is None else Path(path)
    doc = read_toml(path, DataError, "rejected-designs file")
    out = {}
    for name, rec in doc.items():
        need = (*DESIGN_VARIABLES, "reported_fitness", "description", "provenance",
                "rejected_because", "scenario")
        missing = [k for k in need if k not in rec]
        if missing:
            raise DataError(f"{path}: [{name}] needs {missing[0]!r}")
        out[name] = {"X": np.array([float(rec[k]) for k in DESIGN_VARIABLES]),
                     "reported_fitness": float(rec["reported_fitness"]),
                     **{k: str(rec[k]) for k in need[5:]}}
    return out


@dataclass(frozen=True, eq=False, kw_only=True)
class DesignComparison:
    """Several absorber designs in one scenario, per harmonic and in total.

    Attributes
    ----------
    attenuation : pandas.DataFrame
        Attenuation ratio (%) ``100 (1 - A / A_none)`` (Fig. 7), one row per harmonic
        (index ``f`` in Hz, with columns ``harmonic`` and ``F0``), one column per design.
    amplitudes : pandas.DataFrame
        x1 amplitudes (m), same layout, with the primary alone as column ``"none"``.
    summary : pandas.DataFrame
        One row per design: m2, a1, a3, a5, Eq. (12) fitness (m), status, stroke (m),
        ``k_eff_min`` (N/m).
    """

    attenuation: pd.DataFrame
    amplitudes: pd.DataFrame
    summary: pd.DataFrame


def compare_designs(scenario: Scenario, designs: Mapping[str, ArrayLike],
                    weights: ArrayLike | None = None,
                    measurement: Measurement = "steady") -> DesignComparison:
    """Attenuation per harmonic and Eq. (12) of named designs ``(m2, a1, a3, a5)``.

    Not-converged and not-periodic responses are kept here, with the last period's
    amplitudes (and flagged in ``summary.status``): a comparison shows what a design does,
    a GA must not be rewarded for it.

    Parameters
    ----------
    scenario : Scenario
        Primary, excitation and ``zeta2`` (the ζ of Eq. (7)) shared by every design.
    designs : mapping of str to array_like
        Designs ``(m2, a1, a3, a5)`` (kg, N/m, N/m³, N/m⁵) by name, in column order.
    weights : array_like, optional
        ``w_i`` of Eq. (12), one per harmonic; default Eq. (13)'s ``1/n``.
    measurement : {"steady", "record"}
        The amplitudes compared: the periodic steady state, or the paper's whole-record
        FFT (see :func:`~ndva_study.design.objective.evaluate`).

    Returns
    -------
    DesignComparison
        With ``summary.attrs["fitness_none"]``, Eq. (12) of the primary alone (m).

    Raises
    ------
    ValueError
        On bad weights, a design that is not four numbers, or an unknown measurement.
    """
    names = list(designs)
    X = np.vstack([as_design(designs[k]) for k in names])
    ev = evaluate(X, scenario, weights, measurement, not_converged="keep", not_periodic="keep")
    P0 = candidate_params(X[:1], scenario.ndva.zeta2)
    if measurement == "steady":
        A0 = steady_state_batch(scenario, P0, has_absorber=False).amplitudes[0]
    else:
        A0 = record_amplitudes(scenario, "none")
    index = pd.Index(scenario.system.f, name="f")
    cols = {"harmonic": scenario.system.harmonics, "F0": scenario.system.F0}
    att = pd.DataFrame(
        {**cols, **{k: attenuation_ratio(ev.amplitudes[i], A0) for i, k in enumerate(names)}},
        index=index)
    amps = pd.DataFrame({**cols, "none": A0,
                         **{k: ev.amplitudes[i] for i, k in enumerate(names)}}, index=index)
    summary = pd.DataFrame({
        **{v: X[:, j] for j, v in enumerate(DESIGN_VARIABLES)},
        "fitness": ev.fitness,
        "status": [Status(int(s)).label for s in ev.status],
        "stroke": ev.stroke,
        "k_eff_min": [k_eff_minimum(*row[1:]) for row in X],
    }, index=pd.Index(names, name="design"))
    none_I = float(A0 @ validate_weights(weights, scenario))
    summary.attrs["fitness_none"] = none_I
    return DesignComparison(attenuation=att, amplitudes=amps, summary=summary)


def vibration_table(comparison: DesignComparison,
                    names: Mapping[str, str] | None = None) -> pd.DataFrame:
    """The primary's vibration per harmonic in µm and in g, for designs of a comparison.

    Parameters
    ----------
    comparison : DesignComparison
        Its ``amplitudes`` (m) per harmonic, with the primary alone as ``"none"``.
    names : mapping of str to str, optional
        Table label -> design column, in table order; default every column, the primary
        alone first as ``"primary alone"``.

    Returns
    -------
    pandas.DataFrame
        Indexed by harmonic (per rev); columns a two-level index: ``("x1 (um)", label)``
        and ``("a1 (g)", label)`` (:func:`ndva_study.spectrum.acceleration_g`).
    """
    amps = comparison.amplitudes
    if names is None:
        names = {"primary alone": "none",
                 **{k: k for k in amps.columns if k not in ("harmonic", "F0", "none")}}
    f = amps.index.to_numpy()
    index = pd.Index(amps["harmonic"].to_numpy(), name="harmonic")
    x = pd.DataFrame({label: 1e6 * amps[col].to_numpy() for label, col in names.items()},
                     index=index)
    a = pd.DataFrame({label: acceleration_g(f, amps[col].to_numpy())
                      for label, col in names.items()}, index=index)
    return pd.concat({"x1 (um)": x, "a1 (g)": a}, axis=1)


def comparison_scalars(scenario: Scenario, steady: DesignComparison,
                       record: DesignComparison | None = None,
                       keys: Mapping[str, str] | None = None) -> dict[str, float]:
    """Flat scalars of a design comparison, for sweeps and tables.

    For each design (renamed by ``keys``, e.g. ``{"DVA": "dva"}``): ``att_bpf_<key>``,
    ``att_mean_<key>``, ``att_mean_other_<key>``, ``att_neighbours_<key>`` (%, steady
    state, :func:`ndva_study.spectrum.attenuation_summary`), ``fitness_<key>`` (Eq. (12),
    m), ``status_<key>`` (the steady state's status: only "ok" is T-periodic); with
    ``record`` also ``att_bpf_record_<key>`` and ``att_mean_record_<key>`` (the
    whole-record FFT); and ``fitness_none`` for the primary alone.

    Parameters
    ----------
    scenario : Scenario
        Locates the BPF among the harmonics.
    steady : DesignComparison
        The steady-state comparison (:func:`compare_designs` with ``"steady"``).
    record : DesignComparison, optional
        The whole-record comparison of the same designs (``"record"``).
    keys : mapping of str to str, optional
        Short keys for design names; default :data:`SCALAR_KEYS`; a name not in it is its
        own key.

    Returns
    -------
    dict
        The scalars by key: floats, except the ``status_<key>`` labels (str).
    """

    keys = dict(SCALAR_KEYS if keys is None else keys)
    out: dict[str, float] = {}
    for name in steady.summary.index:
        k = keys.get(name, name)
        st = attenuation_summary(scenario, steady.attenuation[name])
        out.update({f"att_bpf_{k}": st["bpf"], f"att_mean_{k}": st["mean"],
                    f"att_mean_other_{k}": st["mean_other"],
                    f"att_neighbours_{k}": st["neighbours"],
                    f"fitness_{k}": float(steady.summary.loc[name, "fitness"]),
                    f"status_{k}": str(steady.summary.loc[name, "status"])})
        if record is not None:
            rc = attenuation_summary(scenario, record.attenuation[name])
            out.update({f"att_bpf_record_{k}": rc["bpf"], f"att_mean_record_{k}": rc["mean"]})
    out["fitness_none"] = float(steady.summary.attrs["fitness_none"])
    return out


def evaluate_table1(scenario: Scenario, ga_best: ArrayLike | None = None,
                    weights: ArrayLike | None = None,
                    measurement: Measurement = "steady") -> DesignComparison:
    """The paper's Table 1 NDVA beside our GA optimum and the BPF-tuned linear DVA.

    Designs: ``"Table 1 NDVA"`` (a1, a3, a5 of :data:`TABLE1` with the scenario's m2),
    :data:`GA_NDVA` (``ga_best``, if given) and ``"DVA"`` (``(m2, k2, 0, 0)``, the
    scenario's linear absorber tuned to the BPF, Eq. (4)).

    Parameters
    ----------
    scenario : Scenario
        Supplies m2, k2, zeta2, the primary and the excitation.
    ga_best : array_like, optional
        Our GA optimum ``(m2, a1, a3, a5)`` (kg, N/m, N/m³, N/m⁵).
    weights : array_like, optional
        ``w_i`` of Eq. (12), one per harmonic; default Eq. (13)'s ``1/n``.
    measurement : {"steady", "record"}
        As for :func:`compare_designs`.

    Returns
    -------
    DesignComparison

    Raises
    ------
    ValueError
        As for :func:`compare_designs`.
    """
    designs: dict[str, ArrayLike] = {
        TABLE1_NDVA: [scenario.ndva.m2, TABLE1["a1"], TABLE1["a3"], TABLE1["a5"]]}
    if ga_best is not None:
        designs[GA_NDVA] = ga_best
    designs[DVA] = [scenario.ndva.m2, scenario.dva.a1, 0.0, 0.0]
    return compare_designs(scenario, designs, weights, measurement)



def reference_absorbers(scenario: Scenario, ga_path: str | Path | None = None,
                        relative_path: str | Path | None = None,
                        free_path: str | Path | None = None, *,
                        include_relative: bool = True,
                        include_free: bool = False) -> dict[str, Absorber]:
    """The absorbers the questions compare, by name, all with the scenario's ``zeta2``.

    :data:`DVA`: the linear absorber tuned to the BPF, ``(m2, k2)``, Eq. (4);
    :data:`GA_NDVA`: our GA optimum at the paper's absorber mass with the equal weights of
    Eq. (13) (``ga_path``, default ``data/results/ga_reference_best.json``);
    :data:`TABLE1_NDVA`: the paper's a1, a3, a5 with the scenario's m2;
    :data:`GA_RELATIVE`: the equal-mass GA optimum with
    :func:`ndva_study.design.objective.normalised_weights` (``relative_path``, default
    ``data/results/ga_reference_relative_best.json``), if ``include_relative``;
    :data:`GA_FREE`: the GA optimum with the mass free (``free_path``, default
    ``data/results/ga_reference_free_best.json``), if ``include_free``.

    Parameters
    ----------
    scenario : Scenario
        Supplies m2, k2 and zeta2.
    ga_path, relative_path, free_path : str or pathlib.Path, optional
        GA result files (:func:`~ndva_study.design.ga.write_ga_result`).
    include_relative, include_free : bool
        Whether to include :data:`GA_RELATIVE` and :data:`GA_FREE` (and read their files).

    Returns
    -------
    dict of str to Absorber
        In the order DVA, GA NDVA, Table 1 NDVA, then the relative-weight and the
        free-mass GA optima if included.

    Raises
    ------
    OSError
        If a GA result file cannot be read.
    """
    def read(path: str | Path | None, variant: str) -> Absorber:
        path = ga_result("reference", variant, GAFile.BEST) if path is None else Path(path)
        return Absorber.from_design_row(read_ga_result(path).best_X, scenario.ndva.zeta2)

    out = {DVA: absorber_for(scenario, "linear"),
           GA_NDVA: read(ga_path, "equal"),
           TABLE1_NDVA: table1_absorber(scenario)}
    if include_relative:
        out[GA_RELATIVE] = read(relative_path, "relative")
    if include_free:
        out[GA_FREE] = read(free_path, "free")
    return out
