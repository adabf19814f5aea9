"""The paper's own numbers, once: Table 1 and the attenuation ratios it reports.

Read from ``data/paper.toml``, where each value names its place in the paper. A leaf of
the package: it knows the model's :class:`~ndva_study.model.Absorber` and nothing above.
"""

from __future__ import annotations

from types import MappingProxyType

from .errors import DataError
from .io import read_toml
from .model import Absorber
from .paths import PAPER as _PAPER_FILE
from .scenario import Scenario

__all__ = ["REPORTED", "SOURCES", "TABLE1", "table1_absorber"]


def _read() -> tuple[dict[str, float], dict[str, float], dict[str, str]]:
    doc = read_toml(_PAPER_FILE, DataError, "paper file")
    tables = {}
    sources = {}
    for part in ("table1", "reported"):
        entries = doc.get(part)
        if not isinstance(entries, dict) or not entries:
            raise DataError(f"{_PAPER_FILE}: missing table [{part}]")
        values = {}
        for key, rec in entries.items():
            if not isinstance(rec, dict) or "value" not in rec or not rec.get("source"):
                raise DataError(f"{_PAPER_FILE}: [{part}.{key}] needs 'value' and 'source'")
            values[key] = float(rec["value"])
            sources[f"{part}.{key}"] = str(rec["source"])
        tables[part] = values
    return tables["table1"], tables["reported"], sources


_table1, _reported, _sources = _read()

#: Table 1: ``mu`` (m2/m1), ``freq_ratio`` (ω_DVA/ω_n), ``zeta``, and the optimised NDVA
#: spring ``a1`` (N/m), ``a3`` (N/m³), ``a5`` (N/m⁵).
TABLE1 = MappingProxyType(_table1)
#: The attenuation ratios (%) of Sec. 4 and Fig. 7: ``dva_bpf``, ``ndva_bpf``,
#: ``ndva_neighbour``.
REPORTED = MappingProxyType(_reported)
#: Where each value stands in the paper, keyed ``"table1.a1"``, ``"reported.dva_bpf"``.
SOURCES = MappingProxyType(_sources)


def table1_absorber(scenario: Scenario) -> Absorber:
    """The paper's optimised NDVA: Table 1's a1, a3, a5 with the scenario's m2 and zeta2.

    Parameters
    ----------
    scenario : Scenario
        Supplies the absorber mass ``m2`` (kg) and damping ratio ``zeta2`` (-), which
        Table 1 gives only as ratios.

    Returns
    -------
    Absorber
        ``Absorber(m2, zeta2, a1, a3, a5)`` with a1 (N/m), a3 (N/m³), a5 (N/m⁵) of Table 1.
    """
    return Absorber(scenario.m2, scenario.zeta2, TABLE1["a1"], TABLE1["a3"], TABLE1["a5"])
