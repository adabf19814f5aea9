"""The GA's genes and box (ndva_study.design.genes): the bounds file, the round trip to
designs, bad files named, a pinned mass ratio."""

from __future__ import annotations

import json

import numpy as np
import pytest

from ndva_study import design as O
from ndva_study import paths
from ndva_study.errors import BoundsError

TABLE1_A = (2.21e5, -8.1e9, 2.45e14)




def test_bounds_file_loads_with_reasons_and_contains_table1(ref):
    b = O.load_bounds()
    assert set(b.reasons) == {*O.GENES, "a3_sign", "k_eff_margin"}
    assert all(len(r) > 40 for r in b.reasons.values())
    g = O.design_to_genes([ref.ndva.m2, *TABLE1_A], ref)
    assert b.contains(g)[0]
    assert O.k_eff_constraint([[ref.ndva.m2, *TABLE1_A]])[0] < 0
    np.testing.assert_allclose(g[0, :2], [0.055, 1.0], rtol=1e-4)


def test_genes_round_trip_to_design(ref):
    rng = np.random.default_rng(3)
    b = O.load_bounds()
    g = b.xl + rng.random((20, 4)) * (b.xu - b.xl)
    X = O.genes_to_design(g, ref)
    assert np.all(X[:, 2] < 0) and np.all(X[:, 3] > 0)
    np.testing.assert_allclose(O.design_to_genes(X, ref), g, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(O.genes_to_design(g, ref, "positive")[:, 2], -X[:, 2])


@pytest.mark.parametrize("edit, match", [
    (lambda d: d["mu"].update(lower=0.2), "mu"),
    (lambda d: d["r"].pop("reason"), "reason"),
    (lambda d: d.pop("log_x5"), "log_x5"),
    (lambda d: d["a3_sign"].update(value="both"), "a3_sign"),
    (lambda d: d["k_eff_margin"].update(value=1.5), "k_eff_margin"),
])
def test_bad_bounds_files_raise(tmp_path, edit, match):
    import tomllib
    doc = tomllib.loads(paths.BOUNDS.read_text(encoding="utf-8"))
    edit(doc)
    lines = []
    for table, rec in doc.items():
        lines.append(f"[{table}]")
        lines += [f"{k} = {json.dumps(v)}" for k, v in rec.items()]
    path = tmp_path / "bounds.toml"
    path.write_text("\n".join(lines), encoding="utf-8")
    with pytest.raises(BoundsError, match=match):
        O.load_bounds(path)


def test_fixed_mass_ratio_pins_mu_and_rejects_nonsense():
    from ndva_study.design import load_bounds, with_fixed_mass_ratio

    b = with_fixed_mass_ratio(load_bounds(), 0.04)
    # No design heavier than the absorber it is compared with, and at most 1e-6 lighter.
    assert b.mu[1] == 0.04 and 0.04 * (1 - 1.5e-6) < b.mu[0] < 0.04
    assert b.r == load_bounds().r
    with pytest.raises(BoundsError, match="mu"):
        with_fixed_mass_ratio(load_bounds(), -1.0)
    with pytest.raises(BoundsError, match="rel_width"):
        with_fixed_mass_ratio(load_bounds(), 0.04, rel_width=0.0)
