"""The claims file (ndva_study.studies.verdicts.claims): every claim of data/claims.toml read
as written, with a judge and its thresholds; a bad file is a DataError naming the claim."""

from __future__ import annotations

import tomllib

import pytest

from ndva_study.errors import DataError
from ndva_study.paths import CLAIMS
from ndva_study.studies import verdicts


@pytest.fixture(scope="module")
def claims():
    return verdicts.load_claims()


def test_every_claim_of_the_file_has_a_judge_and_its_thresholds(claims):
    raw = tomllib.loads(CLAIMS.read_text(encoding="utf-8"))
    assert list(claims) == list(raw)
    assert set(claims) == set(verdicts.JUDGES)
    texts = ("statement", "paper", "metric", "criterion", "short")
    optional = ("unit", "uncertainty", "rationale", "measurements_reason")
    for cid, c in claims.items():
        assert c.id == cid and all(getattr(c, k) == raw[cid][k] for k in texts)
        assert all(getattr(c, k) == raw[cid].get(k, "") for k in optional)
        assert dict(c.thresholds) == {k: v for k, v in raw[cid].items()
                                      if k not in (*texts, *optional, "measurements")}
        # Every claim says by which measurements it is judged alone, and why not by both.
        assert [m.value for m in c.measurements] == raw[cid]["measurements"], cid
        assert all(isinstance(m, verdicts.Measured) for m in c.measurements)
        assert bool(c.measurements_reason) == (len(c.measurements) < 2), cid
        # A claim with thresholds says in what unit its margin is, and what moves it.
        assert bool(c.thresholds) == bool(c.unit) == bool(c.uncertainty), cid
    assert claims["C1"].thresholds["lead"] == 1.0
    assert claims["T1-a3"].thresholds["effect"] == 0.05
    assert "both sides" in claims["F6"].rationale
    # The claims about a figure or a percentage, by both measurements or (Figs. 5 and 6,
    # which are the record) by the record; inputs, coefficients and advice by none.
    both = ("steady", "record")
    assert {cid: tuple(c.measurements) for cid, c in claims.items() if c.measurements} == {
        "R-dva-bpf": both, "R-ndva-bpf": both, "R-ndva-next": both, "F5": ("record",),
        "F6": ("record",), "C1": both, "C2": both, "C3": both}
    # A figure's row: a few words, each claim its own.
    shorts = [c.short for c in claims.values()]
    assert len(set(shorts)) == len(shorts) and max(map(len, shorts)) <= 32


_GOOD = 'statement = "s"\npaper = "p"\nmetric = "m"\ncriterion = "c"\nshort = "w"\n'


@pytest.mark.parametrize(("text", "match"), [
    ('[C1]\nstatement = "s"\npaper = "p"\nmetric = "m"\n', r"\[C1\] needs 'criterion'"),
    ('[C1]\nstatement = "s"\npaper = "p"\nmetric = "m"\ncriterion = "c"\n',
     r"\[C1\] needs 'short'"),
    ('[C1]\nstatement = "s"\npaper = " "\nmetric = "m"\ncriterion = "c"\n',
     r"\[C1\] needs 'paper'"),
    ("[C1]\n" + _GOOD + 'lead = "one"\n', r"\[C1\] lead = 'one'; expected a number"),
    ("[C1]\n" + _GOOD + "lead = true\n", r"\[C1\] lead = True; expected a number"),
    ("[C1]\n" + _GOOD + "unit = 3\n", r"\[C1\] unit = 3; expected a string"),
    ("[C9]\n" + _GOOD, r"\[C9\]: no judging function"),
    ("[C1]\n" + _GOOD + 'measurements = "steady"\n',
     r"\[C1\] measurements = 'steady'; expected a list of \['steady', 'record'\]"),
    ("[C1]\n" + _GOOD + 'measurements = ["steady", "fft"]\n',
     r"\[C1\] measurements has 'fft'; expected one of"),
    ("[C1]\n" + _GOOD + 'measurements = ["record", "record"]\n',
     r"\[C1\] measurements = \['record', 'record'\]; expected each measurement once"),
    ("[C1]\n" + _GOOD + 'measurements = ["record"]\n',
     r"\[C1\] measurements = \['record'\] leaves out \['steady'\]; expected a "
     "measurements_reason"),
    ("[C1\n", "not valid TOML"),
])
def test_a_bad_claims_file_is_a_data_error_naming_the_claim(tmp_path, text, match):
    path = tmp_path / "claims.toml"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(DataError, match=match):
        verdicts.load_claims(path)


def test_a_claim_that_is_not_a_table_is_a_data_error(tmp_path):
    path = tmp_path / "claims.toml"
    path.write_text('C1 = "reproduced"\n', encoding="utf-8")
    with pytest.raises(DataError, match="C1"):
        verdicts.load_claims(path)


def test_the_claims_table_is_the_file_for_the_reader(claims):
    raw = tomllib.loads(CLAIMS.read_text(encoding="utf-8"))
    table = verdicts.claims_table(claims)
    assert list(table.index) == list(raw) and table.index.name == "id"
    assert list(table.columns) == ["claim", "paper", "metric", "criterion", "uncertainty"]
    assert list(table.claim) == [raw[c]["statement"] for c in raw]
    assert list(table.uncertainty) == [raw[c].get("uncertainty", "") for c in raw]


def test_measurements_are_read_in_the_tables_order_and_default_to_none(tmp_path):
    path = tmp_path / "claims.toml"
    path.write_text("[C1]\n" + _GOOD + 'measurements = ["record", "steady"]\n'
                    "[C2]\n" + _GOOD + 'measurements = ["record"]\n'
                    'measurements_reason = "the record only"\n[C3]\n' + _GOOD,
                    encoding="utf-8")
    got = verdicts.load_claims(path)
    assert got["C1"].measurements == (verdicts.Measured.STEADY, verdicts.Measured.RECORD)
    assert got["C2"].measurements == (verdicts.Measured.RECORD,)
    assert got["C2"].measurements_reason == "the record only"
    # A file without the key (an older one): judged by no measurement alone.
    assert got["C3"].measurements == () and got["C3"].thresholds == {}
