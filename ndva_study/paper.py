"""The paper's own numbers, once: Table 1 and the attenuation ratios it reports.

Read from ``data/paper.toml``, where each value names its place in the paper, at the
first use of a table (so that importing the package needs no data file). A leaf of the
package: it knows the model's :class:`~ndva_study.model.Absorber` and nothing above.
"""

from __future__ import annotations

import functools
from collections.abc import Iterator, Mapping
from types import MappingProxyType
from typing import Any

from .errors import DataError
from .io import read_toml
from .model import Absorber
from .paths import PAPER as _PAPER_FILE
from .scenario import Scenario

__all__ = ["REPORTED", "SOURCES", "TABLE1", "table1_absorber"]


@functools.cache
def _read() -> dict[str, MappingProxyType[str, Any]]:
    # Read on first use, not at import: `import ndva_study` works wherever the package is
    # installed, and only what needs the paper's numbers needs the repository's data/.
    if not _PAPER_FILE.is_file():
        raise DataError(f"{_PAPER_FILE}: no such file. The paper's numbers (Table 1 and its "
                        "percentages) are read from data/paper.toml of the study's "
                        "repository: use ndva_study from a clone (pip install -e .)")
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
        tables[part] = MappingProxyType(values)
    return {**tables, "sources": MappingProxyType(sources)}


class _PaperTable(Mapping[str, Any]):
    """A read-only table of ``data/paper.toml``, read at its first use (:func:`_read`)."""

    def __init__(self, part: str) -> None:
        self._part = part

    def __getitem__(self, key: str) -> Any:
        return _read()[self._part][key]

    def __iter__(self) -> Iterator[str]:
        return iter(_read()[self._part])

    def __len__(self) -> int:
        return len(_read()[self._part])

    def __repr__(self) -> str:
        return f"{self._part}: {dict(_read()[self._part])!r}"


#: Table 1: ``mu`` (m2/m1), ``freq_ratio`` (ω_DVA/ω_n), ``zeta``, and the optimised NDVA
#: spring ``a1`` (N/m), ``a3`` (N/m³), ``a5`` (N/m⁵).
TABLE1: Mapping[str, float] = _PaperTable("table1")
#: The attenuation ratios (%) of Sec. 4 and Fig. 7: ``dva_bpf``, ``ndva_bpf``,
#: ``ndva_neighbour``.
REPORTED: Mapping[str, float] = _PaperTable("reported")
#: Where each value stands in the paper, keyed ``"table1.a1"``, ``"reported.dva_bpf"``.
SOURCES: Mapping[str, str] = _PaperTable("sources")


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
    return Absorber(scenario.ndva.m2, scenario.ndva.zeta2, TABLE1["a1"], TABLE1["a3"], TABLE1["a5"])
