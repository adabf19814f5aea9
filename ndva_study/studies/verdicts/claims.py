"""The paper's claims and how each is judged, as ``data/claims.toml`` holds them.

A :class:`~ndva_study.studies.verdicts.outcome.Claim` is one statement of the paper: what
the study measures for it, when it counts as reproduced, the thresholds that criterion
names, and the measurements it is also judged by alone (``measurements``, with a
``measurements_reason`` for one left out; data, not code). :func:`load_claims` reads the
file and checks that every claim has a judging function in
:data:`~ndva_study.studies.verdicts.judges.JUDGES`;
:func:`claims_table` puts the claims in a table for the reader.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from types import MappingProxyType

import pandas as pd

from ...errors import DataError
from ...io import read_toml
from ...paths import CLAIMS
from .judges import JUDGES
from .outcome import MEASURED, Claim, Measured

__all__ = ["claims_table", "load_claims"]


_TEXTS = ("statement", "paper", "metric", "criterion", "short")
_OPTIONAL_TEXTS = ("unit", "uncertainty", "rationale", "measurements_reason")
#: The key of the measurements a claim is judged by alone (a list of Measured's strings).
_MEASUREMENTS = "measurements"


def _measurements(path: str | Path, cid: str, rec: Mapping[str, object]
                  ) -> tuple[Measured, ...]:
    """A claim's ``measurements``: known, each once, and the reason for any left out.

    A claim without the key (a file older than it) is judged by no measurement alone."""
    if _MEASUREMENTS not in rec:
        return ()
    raw = rec[_MEASUREMENTS]
    known = [m.value for m in MEASURED]
    if not isinstance(raw, list) or not all(isinstance(m, str) for m in raw):
        raise DataError(f"{path}: [{cid}] {_MEASUREMENTS} = {raw!r}; expected a list of "
                        f"{known}")
    bad = [m for m in raw if m not in known]
    if bad:
        raise DataError(f"{path}: [{cid}] {_MEASUREMENTS} has {bad[0]!r}; expected one of "
                        f"{known}")
    if len(set(raw)) != len(raw):
        raise DataError(f"{path}: [{cid}] {_MEASUREMENTS} = {raw!r}; expected each "
                        "measurement once")
    if len(raw) < len(known) and not str(rec.get("measurements_reason", "")).strip():
        raise DataError(f"{path}: [{cid}] {_MEASUREMENTS} = {raw!r} leaves out "
                        f"{[m for m in known if m not in raw]}; expected a "
                        "measurements_reason saying why")
    # In the order of MEASURED, as the tables' columns are.
    return tuple(m for m in MEASURED if m.value in raw)


def load_claims(path: str | Path = CLAIMS) -> dict[str, Claim]:
    """The claims of ``data/claims.toml``, in file order.

    Parameters
    ----------
    path : str or pathlib.Path
        The claims file.

    Raises
    ------
    DataError
        Naming the claim for a missing text field, a non-numeric threshold, a
        ``measurements`` entry that is not a :class:`~.outcome.Measured` (or a measurement
        left out without a ``measurements_reason``), or a claim without a judging function
        in :data:`JUDGES`.
    """
    doc = read_toml(path, DataError, "claims file")
    out = {}
    for cid, rec in doc.items():
        if not isinstance(rec, dict):
            raise DataError(f"{path}: [{cid}] = {rec!r}; expected a table with "
                            f"{', '.join(_TEXTS)} and its thresholds")
        missing = [k for k in _TEXTS if not str(rec.get(k, "")).strip()]
        if missing:
            raise DataError(f"{path}: [{cid}] needs {missing[0]!r}")
        th = {k: v for k, v in rec.items()
              if k not in (*_TEXTS, *_OPTIONAL_TEXTS, _MEASUREMENTS)}
        bad = [k for k, v in th.items() if isinstance(v, bool) or not isinstance(v, (int, float))]
        if bad:
            raise DataError(f"{path}: [{cid}] {bad[0]} = {th[bad[0]]!r}; expected a number")
        notext = [k for k in _OPTIONAL_TEXTS if k in rec and not isinstance(rec[k], str)]
        if notext:
            raise DataError(f"{path}: [{cid}] {notext[0]} = {rec[notext[0]]!r}; expected "
                            "a string")
        measured = _measurements(path, cid, rec)
        if cid not in JUDGES:
            raise DataError(f"{path}: [{cid}]: no judging function; expected one of "
                            f"{sorted(JUDGES)}")
        out[cid] = Claim(cid, *(str(rec[k]) for k in _TEXTS),
                         thresholds=MappingProxyType({k: float(v) for k, v in th.items()}),
                         measurements=measured,
                         **{k: str(rec.get(k, "")) for k in _OPTIONAL_TEXTS})
    return out


def claims_table(claims: Mapping[str, Claim] | None = None) -> pd.DataFrame:
    """What each claim measures and when it counts as reproduced, for the reader.

    Parameters
    ----------
    claims : mapping of str to Claim, optional
        Default :func:`load_claims`.
    """
    claims = load_claims() if claims is None else claims
    return pd.DataFrame([{"id": c.id, "claim": c.statement, "paper": c.paper,
                          "metric": c.metric, "criterion": c.criterion,
                          "uncertainty": c.uncertainty}
                         for c in claims.values()]).set_index("id")
