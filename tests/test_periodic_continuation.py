"""Natural-parameter and arclength continuation (ndva_study.periodic.continuation): the
hysteresis of the Table 1 NDVA, the fold located, bad input named."""

from __future__ import annotations

import numpy as np
import pytest

from ndva_study.periodic import (
    arclength_branch,
    natural_continuation,
)


def test_rotor_speed_sweep_shows_hysteresis(ref):
    df = natural_continuation(ref, "nonlinear", [0.93, 0.935, 0.94, 0.945, 0.95], "both")
    assert list(df["direction"]) == ["up"] * 5 + ["down"] * 5
    assert df["converged"].all()
    up = df[df.direction == "up"].set_index("factor")
    down = df[df.direction == "down"].set_index("factor")
    # the run-up stays on the small-stroke branch until its fold, then jumps
    assert up.loc[0.945, "jump"]
    assert up.loc[0.945, "stroke"] > 1.5 * up.loc[0.94, "stroke"]
    # the run-down stays on the large-stroke branch: two stable states at one speed
    for f in (0.93, 0.935, 0.94):
        assert up.loc[f, "stable"] and down.loc[f, "stable"]
        assert down.loc[f, "stroke"] > 1.5 * up.loc[f, "stroke"]
    assert (df["max_floquet"][df["stable"]] < 1.0).all()
    assert {"amp_bpf", "fitness", "A_4", "A_11"} <= set(df.columns)


def test_arclength_branch_turns_at_the_fold_where_the_sweep_jumps(ref):
    b = arclength_branch(ref, "nonlinear", (0.93, 0.95), direction="up")
    df = b.points
    assert b.message.startswith("left factor_range")
    assert len(b.folds) == 1
    # the natural sweep of test_rotor_speed_sweep_shows_hysteresis jumps between 0.94 and 0.945
    assert 0.94 < b.folds[0] < 0.945
    i = int(np.flatnonzero(df["fold"])[0])
    # saddle-node: stable before the turning point, one real multiplier > 1 after it
    assert df["stable"].iloc[:i - 1].all()
    after = df.iloc[i + 1:]
    assert (~after["stable"]).all() and (after["instability"] == "fold").all()
    # the saddle segment returns to 0.93 as a third solution, between the two stable ones
    sweep = natural_continuation(ref, "nonlinear", [0.93, 0.95], "both")
    lo = sweep[(sweep.factor == 0.93) & (sweep.direction == "up")]["stroke"].item()
    hi = sweep[(sweep.factor == 0.93) & (sweep.direction == "down")]["stroke"].item()
    saddle = df["stroke"].iloc[-1]
    assert df["factor"].iloc[-1] < 0.93
    assert lo < saddle < hi
    assert df["residual"].max() < 1e-9


def test_branch_rejects_bad_input(ref):
    with pytest.raises(ValueError, match="factor_range"):
        arclength_branch(ref, "nonlinear", (1.1, 0.9))
    with pytest.raises(ValueError, match="direction"):
        arclength_branch(ref, "nonlinear", (0.9, 1.1), direction="left")
    with pytest.raises(ValueError, match="start_factor"):
        arclength_branch(ref, "nonlinear", (0.9, 1.1), start_factor=1.5)


def test_bad_sweep_input_names_the_field(ref):
    with pytest.raises(ValueError, match="direction"):
        natural_continuation(ref, "nonlinear", [0.9, 1.0], "sideways")
    with pytest.raises(ValueError, match="factors"):
        natural_continuation(ref, "nonlinear", [-1.0, 1.0], "up")


def test_hysteresis_finds_where_run_up_and_run_down_disagree():
    import pandas as pd

    from ndva_study.periodic import hysteresis

    factors = np.round(np.arange(0.90, 1.001, 0.01), 2)
    up = np.ones(factors.size)
    down = np.where((factors >= 0.93) & (factors <= 0.95), 2.0, 1.0)
    cont = pd.DataFrame({"factor": np.r_[factors, factors[::-1]],
                         "direction": ["up"] * factors.size + ["down"] * factors.size,
                         "amp_bpf": np.r_[up, down[::-1]]})
    h = hysteresis(cont, rtol=0.05)
    assert (h.lo, h.hi, h.max_ratio) == (0.93, 0.95, 2.0)
    assert h.factors == (0.93, 0.94, 0.95)
    same = hysteresis(cont.assign(amp_bpf=1.0))
    assert np.isnan(same.lo) and same.max_ratio == 1.0
    with pytest.raises(ValueError, match="direction='both'"):
        hysteresis(cont[cont.direction == "up"])
