"""Rotor-speed and force-level robustness (ndva_study.studies.robustness) against exact linear
truths, and band and interval bookkeeping on constructed data."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from ndva_study import design as O
from ndva_study.frf import linear_amplitudes
from ndva_study.studies import robustness
from ndva_study.studies.replication import dva_bpf_attenuation_exact


def test_rotor_sweep_at_factor_one_equals_compare_designs(ref, absorbers, rotor):
    designs = {k: a.design_row for k, a in absorbers.items()}
    comp = O.compare_designs(ref, designs)
    nominal = rotor[rotor["factor"] == 1.0].set_index("absorber")
    for name in absorbers:
        att = nominal.loc[name, [f"att_{h}" for h in ref.system.harmonics]].to_numpy(dtype=float)
        np.testing.assert_allclose(att, comp.attenuation[name].to_numpy(), rtol=1e-12,
                                   atol=1e-12)
        assert nominal.loc[name, "fitness"] == pytest.approx(comp.summary.loc[name, "fitness"],
                                                             rel=1e-12)
        assert nominal.loc[name, "fitness_none"] == pytest.approx(
            comp.summary.attrs["fitness_none"], rel=1e-12)


def test_dva_bpf_attenuation_follows_the_exact_frf_at_every_rotor_speed(ref, rotor):
    dva = rotor[rotor["absorber"] == "DVA"]
    for factor, att in zip(dva["factor"], dva["att_bpf"], strict=True):
        exact = dva_bpf_attenuation_exact(ref.with_rotor_speed(factor))
        assert att == pytest.approx(exact, rel=5e-3), factor
    nominal = float(dva.loc[dva["factor"] == 1.0, "att_bpf"].iloc[0])
    assert nominal == pytest.approx(dva_bpf_attenuation_exact(ref), rel=5e-3)
    # Detuned either way, the notch leaves the BPF.
    assert dva.loc[dva["factor"] != 1.0, "att_bpf"].max() < nominal - 5.0


def test_rotor_sweep_columns_are_consistent(ref, rotor):
    b = ref.system.bpf_index
    for _, row in rotor.iterrows():
        att = np.array([row[f"att_{h}"] for h in ref.system.harmonics])
        A = np.array([row[f"A_{h}"] for h in ref.system.harmonics])
        assert row["att_bpf"] == att[b]
        assert row["att_mean"] == pytest.approx(att.mean(), rel=1e-12)
        assert row["att_mean_other"] == pytest.approx(np.delete(att, b).mean(), rel=1e-12)
        if row["status"] in ("ok", "not converged"):
            assert row["fitness"] == pytest.approx(A.mean(), rel=1e-12)
        assert row["f_rot"] == pytest.approx(ref.system.f_rot * row["factor"], rel=1e-12)
        assert row["periodic"] == (row["status"] == "ok")


def test_primary_alone_reference_is_the_exact_steady_state(ref, rotor):
    """fitness_none: Eq. (12) of the primary alone, against the exact 1-DOF FRF."""
    for factor, I0 in rotor.groupby("factor")["fitness_none"].first().items():
        A0 = linear_amplitudes(ref.with_rotor_speed(factor), None)
        assert pytest.approx(A0.mean(), rel=1e-4) == I0


def test_periodic_rotor_sweep_of_the_dva_matches_the_exact_frf(ref):
    df = robustness.periodic_rotor_sweep(ref, "linear", [0.97, 1.0, 1.03], direction="up")
    for factor, att in zip(df["factor"], df["att_bpf"], strict=True):
        assert att == pytest.approx(dva_bpf_attenuation_exact(ref.with_rotor_speed(factor)),
                                    rel=5e-3)


def _synthetic(by, x, curves, fitness_none=1.0, periodic=None):
    rows = []
    for name, (att, fit) in curves.items():
        for i, v in enumerate(x):
            rows.append({by: v, "absorber": name, "att_bpf": att[i], "att_mean": att[i],
                         "fitness": fit[i], "fitness_none": fitness_none,
                         "fitness_ratio": fit[i] / fitness_none,
                         "periodic": True if periodic is None else periodic[name][i]})
    return pd.DataFrame(rows)


def test_robustness_bands_on_constructed_curves():
    x = np.round(np.linspace(0.9, 1.1, 21), 10)
    att = 60.0 - 4000.0 * (x - 1.0) ** 2  # >= 25 % for |x - 1| <= 0.0935
    fit = 0.5 + 100.0 * (x - 1.02) ** 2   # < 1 for |x - 1.02| < 0.0707
    per = {"A": np.ones(x.size, dtype=bool)}
    per["A"][x == 1.04] = False
    df = _synthetic("factor", x, {"A": (att, fit)}, periodic=per)
    bands = robustness.robustness_bands(df, 25.0).loc["A"]
    assert (bands["bpf_lo"], bands["bpf_hi"]) == pytest.approx((0.91, 1.03))  # stops at 1.04
    assert (bands["fitness_lo"], bands["fitness_hi"]) == pytest.approx((0.95, 1.03))
    assert bands["n_not_periodic"] == 1
    assert bands["bpf_ranges"] == [pytest.approx((0.91, 1.03)), pytest.approx((1.05, 1.09))]
    loose = robustness.robustness_bands(df, 25.0, require_periodic=False).loc["A"]
    assert (loose["bpf_lo"], loose["bpf_hi"]) == pytest.approx((0.91, 1.09))
    assert loose["bpf_share"] == pytest.approx(19 / 21)


def test_robustness_band_is_nan_when_the_nominal_point_fails():
    x = np.array([0.9, 1.0, 1.1])
    df = _synthetic("factor", x, {"A": (np.array([30.0, 10.0, 30.0]), np.full(3, 2.0))})
    bands = robustness.robustness_bands(df, 25.0).loc["A"]
    assert math.isnan(bands["bpf_lo"]) and math.isnan(bands["fitness_width"])
    assert bands["bpf_share"] == pytest.approx(2 / 3)
    assert bands["bpf_ranges"] == [(0.9, 0.9), (1.1, 1.1)]


def test_linear_dva_attenuation_does_not_depend_on_the_force_scale(ref, force):
    dva = force[force["absorber"] == "DVA"]
    exact = dva_bpf_attenuation_exact(ref)
    for h in ref.system.harmonics:
        assert np.ptp(dva[f"att_{h}"]) < 1e-6
    assert np.ptp(dva["fitness_ratio"]) < 1e-9
    np.testing.assert_allclose(dva["att_bpf"], exact, rtol=5e-3)
    # Eq. (12) itself scales with the force (linearity).
    I = dva.set_index("scale")["fitness"]
    assert I[3.0] / I[1.0] == pytest.approx(3.0, rel=1e-9)


def test_ndva_attenuation_changes_with_the_force_scale_and_tends_to_the_dva(ref, force):
    t1 = force[force["absorber"] == "Table 1 NDVA"].set_index("scale")
    assert np.ptp(t1["att_bpf"]) > 10.0
    # At vanishing force the Table 1 spring is linear with a1 = k2: the BPF-tuned DVA.
    assert t1.loc[1e-3, "att_bpf"] == pytest.approx(dva_bpf_attenuation_exact(ref), rel=5e-3)


def test_advantage_intervals_find_constructed_crossings():
    x = np.geomspace(0.1, 10.0, 9)
    u = np.log(x)
    ref_att = np.full(x.size, 50.0)
    # NDVA: better than the reference below scale 0.5 (log-linear), worse above.
    nd_att = 50.0 - 10.0 * (u - np.log(0.5))
    fit_ref = np.full(x.size, 1.0)
    nd_fit = np.where(x < 2.0, 1.2, 0.8)
    df = _synthetic("scale", x, {"DVA": (ref_att, fit_ref), "NDVA": (nd_att, nd_fit)})
    out = robustness.advantage_intervals(df, "DVA", metrics=("att_bpf", "fitness"))
    att = out[out["metric"] == "att_bpf"]
    assert list(att["outcome"]) == ["better", "worse"]
    assert att["hi"].iloc[0] == pytest.approx(0.5, rel=1e-9)
    assert att["lo"].iloc[1] == pytest.approx(0.5, rel=1e-9)
    assert att["lo"].iloc[0] == pytest.approx(0.1) and att["hi"].iloc[1] == pytest.approx(10.0)
    fit = out[out["metric"] == "fitness"]
    assert list(fit["outcome"]) == ["worse", "better"]  # lower Eq. (12) is better
    i = np.searchsorted(x, 2.0)
    assert x[i - 1] < fit["hi"].iloc[0] < x[i]


def test_advantage_intervals_report_missing_values_and_non_periodic_points():
    x = np.array([0.5, 1.0, 2.0, 4.0])
    per = {"DVA": np.ones(4, dtype=bool), "NDVA": np.array([True, True, False, True])}
    df = _synthetic("scale", x, {"DVA": (np.full(4, 50.0), np.ones(4)),
                                 "NDVA": (np.array([60.0, 60.0, np.nan, 40.0]),
                                          np.ones(4))}, periodic=per)
    out = robustness.advantage_intervals(df, "DVA", metrics=("att_bpf",))
    assert list(out["outcome"]) == ["better", "no value", "worse"]
    assert out["not_periodic"].iloc[1] == [2.0]
    assert (out["lo"].iloc[0], out["hi"].iloc[0]) == (0.5, 1.0)


def test_advantage_intervals_reject_unknown_reference_and_metric(force):
    with pytest.raises(ValueError, match="reference"):
        robustness.advantage_intervals(force, "nobody")
    with pytest.raises(ValueError, match="metrics"):
        robustness.advantage_intervals(force, "DVA", metrics=("stroke",))


@pytest.mark.parametrize("factors", [[], [0.0, 1.0], [-1.0], [math.nan], "abc"])
def test_bad_factors_are_rejected(ref, absorbers, factors):
    with pytest.raises(ValueError, match="factors"):
        robustness.rotor_speed_robustness(ref, absorbers, factors)


@pytest.mark.parametrize("scales", [[], [0.0], [1.0, -2.0], [math.inf]])
def test_bad_scales_are_rejected(ref, absorbers, scales):
    with pytest.raises(ValueError, match="scales"):
        robustness.force_level_sweep(ref, absorbers, scales)


def test_bad_absorbers_are_rejected(ref):
    with pytest.raises(ValueError, match="absorbers"):
        robustness.rotor_speed_robustness(ref, {}, [1.0])
    with pytest.raises(ValueError, match="absorbers"):
        robustness.rotor_speed_robustness(ref, {"x": [1.0, 2.0]}, [1.0])
    with pytest.raises(ValueError, match="absorbers"):
        robustness.rotor_speed_robustness(ref, {"x": "none"}, [1.0])


def test_bad_threshold_is_rejected(rotor):
    with pytest.raises(ValueError, match="threshold"):
        robustness.robustness_bands(rotor, math.nan)


def test_periodic_regime_stops_below_the_first_non_periodic_scale():
    df = pd.DataFrame({"scale": [0.5, 0.5, 1.0, 1.0, 2.0, 2.0, 4.0, 4.0],
                       "absorber": ["A", "B"] * 4,
                       "periodic": [True, True, True, True, True, False, True, True]})
    got = robustness.periodic_regime(df)
    assert sorted(set(got.scale)) == [0.5, 1.0]
    # Periodic again at 4x does not count: the comparison stops at the first failure.
    assert 4.0 not in set(got.scale)
    everywhere = df.assign(periodic=True)
    assert robustness.periodic_regime(everywhere).equals(everywhere)


def test_speed_deviation_and_band_text_by_hand():
    assert robustness.speed_deviation(0.935) == "-6.50 %"
    assert robustness.speed_deviation(1.0275) == "+2.75 %"
    assert robustness.speed_deviation(1.0) == "+0.00 %"
    bands = pd.DataFrame({"bpf_lo": [0.9975, math.nan], "bpf_hi": [1.0275, math.nan],
                          "fitness_lo": [0.9425, 1.0], "fitness_hi": [1.0025, 1.0]},
                         index=pd.Index(["DVA", "GA"], name="absorber"))
    assert robustness.rotor_band_text(bands, "DVA") == (
        "between -0.25 % and +2.75 % of nominal speed")
    assert robustness.rotor_band_text(bands, "GA") == "at no speed next to nominal"
    assert robustness.rotor_band_text(bands, "GA", "fitness") == (
        "between +0.00 % and +0.00 % of nominal speed")
    with pytest.raises(ValueError, match="absorber: expected one of \\['DVA', 'GA'\\], got 'X'"):
        robustness.rotor_band_text(bands, "X")
    with pytest.raises(ValueError, match="criterion: expected one of 'bpf', 'fitness', 'both'"):
        robustness.rotor_band_text(bands, "DVA", "att")


def test_band_text_of_constructed_curves_names_the_grid_points_of_the_band():
    x = np.round(np.linspace(0.9, 1.1, 21), 10)
    att = 60.0 - 4000.0 * (x - 1.0) ** 2  # >= 25 % for |x - 1| <= 0.0935: 0.91 .. 1.09
    df = _synthetic("factor", x, {"A": (att, np.full(x.size, 0.5))})
    bands = robustness.robustness_bands(df, 25.0)
    assert robustness.rotor_band_text(bands, "A") == (
        "between -9.00 % and +9.00 % of nominal speed")


def test_extreme_point_finds_the_best_and_worst_by_hand():
    x = np.array([0.9, 1.0, 1.1])
    df = _synthetic("factor", x, {"A": (np.array([10.0, 40.0, -5.0]), np.array([3.0, 1.0, 2.0])),
                                  "B": (np.array([50.0, 50.0, 0.0]), np.array([1.0, 1.0, 1.0]))})
    assert robustness.extreme_point(df, "A") == (40.0, 1.0)
    assert robustness.extreme_point(df, "A", "att_bpf", "worst") == (-5.0, 1.1)
    # Eq. (12): lower is better.
    assert robustness.extreme_point(df, "A", "fitness", "best") == (1.0, 1.0)
    assert robustness.extreme_point(df, "A", "fitness", "worst") == (3.0, 0.9)
    # Of equal values, the first in the table's order.
    assert robustness.extreme_point(df, "B") == (50.0, 0.9)
    force = _synthetic("scale", x, {"A": (np.array([1.0, math.nan, 2.0]), np.ones(3))})
    assert robustness.extreme_point(force, "A") == (2.0, 1.1)  # NaN skipped


def test_extreme_point_names_bad_input():
    x = np.array([0.9, 1.0])
    df = _synthetic("factor", x, {"A": (np.array([math.nan, math.nan]), np.ones(2))})
    with pytest.raises(ValueError, match="absorber: expected one of \\['A'\\], got 'B'"):
        robustness.extreme_point(df, "B")
    with pytest.raises(ValueError, match=r"metric: expected one of .* got 'stroke'"):
        robustness.extreme_point(df, "A", "stroke")
    with pytest.raises(ValueError, match="which: expected one of 'best', 'worst', got 'max'"):
        robustness.extreme_point(df, "A", "att_bpf", "max")
    with pytest.raises(ValueError, match="att_bpf: no value for absorber 'A'"):
        robustness.extreme_point(df, "A")
