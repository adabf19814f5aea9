"""A hand-built Evidence for the tests of ndva_study.studies.verdicts.

Attenuation tables, GA seed rows and measures written out by hand, so that each test knows
the right verdict, margin and uncertainty of its evidence; the Table 1 numbers are written
out here, not taken from the package.
"""

from __future__ import annotations

from types import MappingProxyType

import numpy as np
import pandas as pd

from ndva_study.studies.verdicts import Evidence

DVA, T1 = "DVA", "Table 1 NDVA"
H = list(range(1, 12))
MU, A1, A3, A5 = 0.055, 2.21e5, -8.1e9, 2.45e14      # Table 1, written out here
MEASURES = {"dva_exact": 52.0, "zeta_for_paper": 0.0032, "record_dva_bpf": 43.7,
            "record_ndva_bpf": 15.8, "record_ndva_neighbour": -16.4, "peak_ratio": 1.06,
            "side_ratio": 2.27, "side_f": 16.2, "side_ratio_below": 2.27,
            "side_ratio_above": 0.9, "side_share": 0.004, "scan_peak": 55.9, "scan_peak_F": 112.5,
            "fig6_peak_dva": 1.0, "fig6_peak_ndva": 1.0, "fig6_bpf_share_dva": 0.06,
            "fig5_decay_dva": 1.26}


def col(values=None, default=0.0):
    """Attenuation (%) at harmonics 1..11: ``default`` except at the given orders."""
    values = values or {}
    return [float(values.get(h, default)) for h in H]


def seed(variant, k, m2=None, a1=A1, a3=A3, a5=A5, stroke=1e-3, fitness=None, bounds=()):
    """A GA seed's row; by default seed k is the k-th best (Eq. (12) = (k + 1) 1e-5 m)."""
    fitness = (k + 1) * 1e-5 if fitness is None else fitness
    return f"{variant} seed{k}", {"m2": m2, "a1": a1, "a3": a3, "a5": a5, "fitness": fitness,
                                  "status": "ok", "stroke": stroke, "variant": variant,
                                  "bounds": tuple(bounds)}


def evidence(scenario, att, seeds=(), measures=None, record=None, crossings=()):
    """An Evidence with the attenuation columns ``att`` (name -> list over H) and the GA
    seed rows ``seeds`` ((name, row) pairs; a row's ``bounds`` are its active bounds).

    ``record`` (name -> list over H) is the whole-record measurement: by default zero for
    the DVA and the Table 1 NDVA, and for any other design its steady column."""
    idx = pd.Index(H, name="harmonic")
    att = {DVA: col(), T1: col(), **att}
    rows = {DVA: {"m2": scenario.dva.m2, "a1": scenario.dva.a1, "a3": 0.0, "a5": 0.0,
                  "fitness": 3e-5,
                  "status": "ok", "stroke": 1e-3, "variant": ""},
            T1: {"m2": scenario.ndva.m2, "a1": A1, "a3": A3, "a5": A5, "fitness": 4e-5,
                 "status": "ok", "stroke": 3e-3, "variant": ""}}
    bounds = {}
    for name, row in seeds:
        rows[name] = {k: v for k, v in row.items() if k != "bounds"}
        rows[name]["m2"] = scenario.ndva.m2 if row["m2"] is None else row["m2"]
        bounds[name] = row["bounds"]
        att.setdefault(name, col())
    designs = pd.DataFrame.from_dict(rows, orient="index").rename_axis("design")
    record = {**{DVA: col(), T1: col()}, **(record or {})}
    record = {**{k: v for k, v in att.items() if k not in record}, **record}
    amps = pd.DataFrame({"none": np.full(11, 1e-5), **{k: np.full(11, 1e-6) for k in att}},
                        index=idx)
    return Evidence(scenario=scenario, attenuation=pd.DataFrame(att, index=idx),
                    record_attenuation=pd.DataFrame(record, index=idx),
                    amplitudes=amps, designs=designs,
                    measures=MappingProxyType({**MEASURES, **(measures or {})}),
                    crossings=tuple(crossings), active_bounds=MappingProxyType(bounds))
