"""The prior over the paper's unknowns (ndva_study.studies.prior): the committed file loads,
the sampler gives the same bits for a seed and stays in the prior's ranges, the rejected
draws are counted against accelerations worked out here from the primary's own equation,
the force shapes are the formulas of the module written out by hand, values equal to the
reference's give the reference scenario, and bad prior files are refused naming the field."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pandas as pd
import pytest

from ndva_study.errors import DataError
from ndva_study.readings import reading_scenario as named_reading
from ndva_study.studies import prior as P

PRIOR_TEXT = P.PRIOR.read_text(encoding="utf-8")


@pytest.fixture(scope="module")
def prior():
    return P.load_prior()


@pytest.fixture(scope="module")
def wide(prior):
    """The prior with no plausibility bound to speak of: every draw is accepted."""
    return dataclasses.replace(prior, limit_g=1e9)


def test_the_committed_prior_gives_every_unknown_a_reason(prior):
    assert list(prior.unknowns) == list(P.UNKNOWNS)
    for u in prior.unknowns.values():
        assert u.reason.strip() and u.unit == P.UNKNOWNS[u.name]
    assert sorted(prior.unknowns["force_shape"].values) == sorted(prior.shapes)
    assert prior.unknowns["n_blades"].values == (3, 4, 5, 6, 7)
    assert (prior.unknowns["frequency_ratio"].low, prior.unknowns["frequency_ratio"].high) \
        == (0.45, 0.55)
    assert 0.1 <= prior.limit_g <= 0.2


def test_the_same_seed_gives_the_same_bits_and_another_seed_other_readings(prior):
    a, b = P.sample_readings(prior, 4, seed=7), P.sample_readings(prior, 4, seed=7)
    pd.testing.assert_frame_equal(a.draws, b.draws, check_exact=True)
    assert [s.name for s in a.scenarios] == [s.name for s in b.scenarios]
    assert all(x == y for x, y in zip(a.scenarios, b.scenarios, strict=True))
    c = P.sample_readings(prior, 4, seed=8)
    assert not np.array_equal(a.draws["bpf"], c.draws["bpf"])


def test_the_draws_stay_in_the_prior_and_their_scenarios_follow_the_chain(wide):
    sample = P.sample_readings(wide, 60, seed=1)
    d = sample.draws
    assert len(d) == 60 and d["accepted"].all() and sample.n_rejected == 0
    assert set(d["n_blades"]) <= {3, 4, 5, 6, 7}
    assert set(d["force_shape"]) <= {"rotor", "reference", "geometric", "flat"}
    assert set(d["damping_convention"]) <= {"ratio", "primary", "loss_factor"}
    assert d["bpf"].between(15, 25).all() and d["force_bpf"].between(50, 2000).all()
    assert d["frequency_ratio"].between(0.45, 0.55).all()
    assert d["zeta1"].between(0.005, 0.04).all()
    assert d["record_periods"].between(20, 90).all()
    assert (d["record_periods"] == d["record_periods"].round()).all()
    for row, s in zip(d.to_dict("records"), sample.scenarios, strict=True):
        assert s.name == row["name"]
        assert s.system.n_blades == row["n_blades"]
        bpf = s.system.BPF   # (a name in capitals reads as a constant to ruff)
        assert bpf == pytest.approx(row["bpf"], rel=1e-12)
        assert s.dva.omega / s.system.omega_n == pytest.approx(row["frequency_ratio"], rel=1e-9)
        assert s.settings.t_end * s.system.f_rot == pytest.approx(row["record_periods"], rel=1e-12)
        assert s.system.F0[s.system.bpf_index] == pytest.approx(row["force_bpf"], rel=1e-12)
        assert s.system.zeta1 == pytest.approx(row["zeta1"], rel=1e-12)
        zeta2 = {"ratio": 0.005, "primary": 0.005 / row["frequency_ratio"],
                 "loss_factor": 0.0025}[row["damping_convention"]]
        assert s.ndva.zeta2 == pytest.approx(zeta2, rel=1e-12)
        # Table 1's mass ratio and the NDVA's small-amplitude frequency on the BPF
        assert s.ndva.m2 / s.system.m1 == pytest.approx(0.055, rel=1e-12)
        assert math.sqrt(2.21e5 / s.ndva.m2) == pytest.approx(2 * math.pi * s.system.BPF, rel=1e-12)
    # only the chosen shape's parameters are drawn
    rotor = d["force_shape"].isin(["rotor", "reference"])
    assert d.loc[rotor, "force_decay"].isna().all() and d.loc[~rotor, "force_second"].isna().all()


def _bare_peak_by_hand(s):
    """max over harmonics of w^2 |X| / g0, X from m1 x'' + c1 x' + k1 x = F cos(w t)."""
    w = 2 * np.pi * s.system.f
    c1 = 2 * s.system.zeta1 * np.sqrt(s.system.k1 * s.system.m1)
    X = s.system.F0 / np.sqrt((s.system.k1 - s.system.m1 * w**2) ** 2 + (c1 * w) ** 2)
    return float(np.max(w**2 * X) / 9.80665)


def test_rejected_draws_are_counted_and_kept_with_their_accelerations(wide):
    everything = P.sample_readings(wide, 40, seed=3)
    peaks = [_bare_peak_by_hand(s) for s in everything.scenarios]
    assert everything.draws["bare_peak_g"].to_numpy() == pytest.approx(peaks, rel=1e-12)
    limit = float(np.median(peaks))
    strict = dataclasses.replace(wide, limit_g=limit)
    sample = P.sample_readings(strict, 10, seed=3)
    d = sample.draws
    # the same stream of draws, cut where the tenth plausible one is reached
    pd.testing.assert_frame_equal(d.drop(columns=["bare_peak_g", "accepted", "name"]),
                                  everything.draws.iloc[:len(d)].drop(
                                      columns=["bare_peak_g", "accepted", "name"]))
    assert d["accepted"].tolist() == [p <= limit for p in peaks[:len(d)]]
    assert len(sample.scenarios) == 10 == int(d["accepted"].sum())
    assert sample.n_rejected == len(d) - 10 > 0 and bool(d["accepted"].iloc[-1])
    assert sample.acceptance_rate == pytest.approx(10 / len(d))
    assert (d["name"] != "").tolist() == d["accepted"].tolist()
    assert [s.name for s in sample.scenarios] == d.loc[d["accepted"], "name"].tolist()
    assert all(s.name == f"sample{i:05d}" for i, s in zip(d.index[d["accepted"]],
                                                           sample.scenarios, strict=True))


def test_a_bound_nothing_meets_is_an_error_not_an_endless_loop(prior):
    with pytest.raises(DataError, match="fewer than n = 2"):
        P.sample_readings(dataclasses.replace(prior, limit_g=1e-9), 2, seed=0, max_draws=20)
    with pytest.raises(DataError, match="n = 0"):
        P.sample_readings(prior, 0, seed=0)


def test_the_force_shapes_are_the_formulas_written_out(prior):
    h = list(range(1, 12))
    ref = P.force_amplitudes(prior.shapes["reference"], h, 4, 1000.0,
                             {"second": 0.25, "other": 0.1})
    assert ref == [100.0, 100.0, 100.0, 1000.0, 100.0, 100.0, 100.0, 250.0, 100.0, 100.0, 100.0]
    rotor = P.force_amplitudes(prior.shapes["rotor"], h, 3, 200.0,
                               {"second": 0.5, "other": 0.02})
    want = [4.0, 4.0, 200.0, 4.0, 4.0, 100.0, 4.0, 4.0, 50.0, 4.0, 4.0]   # 3, 6, 9/rev
    assert rotor == pytest.approx(want, rel=1e-15)
    geo = P.force_amplitudes(prior.shapes["geometric"], h, 5, 100.0, {"decay": 0.5})
    assert geo == pytest.approx([100 * 0.5 ** abs(i - 5) for i in h], rel=1e-15)
    assert P.force_amplitudes(prior.shapes["flat"], h, 6, 7.0, {}) == [7.0] * 11


def test_the_reference_values_give_the_reference_scenario(prior):
    values = {"n_blades": 4, "bpf": 17.2, "force_bpf": 1000.0, "force_shape": "reference",
              "frequency_ratio": 0.5, "damping_convention": "ratio", "zeta1": 0.005,
              "record_periods": 43, "force_second": 0.25, "force_other": 0.1}
    s = P.reading_scenario(prior, values, "reference")
    assert s == named_reading("reference")
    g, order = P.bare_peak_g(s)
    assert (round(g, 1), order) == (7.4, 8)   # the README's 7.4 g at 8/rev


@pytest.mark.parametrize(("old", "new", "match"), [
    ("values = [3, 4, 5, 6, 7]", "values = [3, 4, 5, 6, 12]",
     r"unknowns\.n_blades.*12.*from 1 to 11"),
    ("low = 0.45\nhigh = 0.55", "low = 0.55\nhigh = 0.45",
     r"unknowns\.frequency_ratio\] low = 0\.55, high = 0\.45; expected low < high"),
    ('kind = "log_uniform"\nlow = 50.0', 'kind = "lognormal"\nlow = 50.0',
     r"unknowns\.force_bpf\] kind = 'lognormal'; expected one of"),
    ('values = ["ratio", "primary", "loss_factor"]', 'values = ["ratio", "primary", "viscous"]',
     r"unknowns\.damping_convention\] values: 'viscous'; expected one of"),
    ("weights = [0.5, 0.25, 0.25]", "weights = [0.5, -0.25, 0.25]",
     r"unknowns\.damping_convention\] weights = \[0\.5, -0\.25, 0\.25\]; expected numbers >= 0"),
    ('values = ["rotor", "reference", "geometric", "flat"]\nweights = [0.5, 0.2, 0.25, 0.05]',
     'values = ["rotor", "reference", "geometric"]\nweights = [0.5, 0.2, 0.25]',
     r"force_shape\] values = .*expected exactly the shapes of \[force_shapes\]"),
    ("limit_g = 0.2", "limit_g = -0.2", r"\[plausibility\] limit_g = -0\.2; expected a positive"),
    ('low = 15.0\nhigh = 25.0\nunit = "Hz"', 'low = 15.0\nhigh = 25.0\nunit = "rpm"',
     r"unknowns\.bpf\] unit = 'rpm'; expected 'Hz'"),
    ('profile = "geometric"', 'profile = "exponential"',
     r"force_shapes\.geometric\] profile = 'exponential'; expected one of"),
    ("[unknowns.zeta1]", "[unknowns.zeta_1]", r"missing \[unknowns\.zeta1\]"),
])
def test_a_bad_prior_is_refused_naming_the_field_and_value(tmp_path, old, new, match):
    assert old in PRIOR_TEXT
    path = tmp_path / "prior.toml"
    path.write_text(PRIOR_TEXT.replace(old, new, 1), encoding="utf-8")
    with pytest.raises(DataError, match=match):
        P.load_prior(path)


def test_an_unknown_without_its_reason_is_refused(tmp_path):
    text = PRIOR_TEXT.replace('reason = "Table 1 prints omega_DVA/omega_n', 'note = "x', 1)
    path = tmp_path / "prior.toml"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(DataError, match=r"frequency_ratio\] has an unknown key 'note'"):
        P.load_prior(path)
