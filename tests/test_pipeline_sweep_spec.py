"""Sweep specifications (ndva_study.pipeline.sweep_spec) are checked against their notebook
before anything runs."""

from __future__ import annotations

import itertools
import json

import pytest

from ndva_study import paths
from ndva_study.errors import SweepError
from ndva_study.pipeline.sweep import main
from ndva_study.pipeline.sweep_spec import load_sweep

ROOT = paths.ROOT
SQUARE = ROOT / "tests" / "data" / "sweep_square.ipynb"

BAD_SPECS = {
    "unknown parameter": ("x = [1.0]", "colour = 'red'", "", ["fixed.colour", "'colour'",
                                                               "parameter of the notebook"]),
    "unknown varied parameter": ("y = [1.0, 2.0]", "", "", ["vary.y", "'y'", "'x'"]),
    "empty list": ("x = []", "", "", ["vary.x", "[]", "non-empty list"]),
    "string for a float": ('x = [1.0, "fast"]', "", "", ["vary.x[1]", "'fast'", "float"]),
    "non-finite value": ("x = [1.0, nan]", "", "", ["vary.x[1]", "nan", "finite"]),
    "infinite fixed value": ("x = [1.0]", "fail_at = inf", "", ["fixed.fail_at", "inf",
                                                                 "finite"]),
    "float for an int": ("n = [1, 2.5]", "", "", ["vary.n[1]", "2.5", "int"]),
    "bad list element": ('seeds = [[0, "one"]]', "", "", ["vary.seeds[0][1]", "'one'",
                                                          "int"]),
    "zipped lengths differ": ("x = [1.0, 2.0]\nn = [1, 2, 3]", "", "", ["vary", "'x': 2",
                                                                         "'n': 3", "zip"]),
    "results_path is the sweep's": ("x = [1.0]", "results_path = 'a.json'", "",
                                    ["fixed.results_path", "sweep sets it"]),
    "log range through zero": ('x = { start = 0.0, stop = 4.0, num = 3, spacing = "log" }',
                               "", "", ["vary.x", "start > 0"]),
    "range without num": ("x = { start = 1.0, stop = 4.0 }", "", "", ["vary.x", "'num'"]),
    "bad mode": ("x = [1.0]", "", 'mode = "zipped"', ["mode", "'zipped'", "grid"]),
    "unknown top-level key": ("x = [1.0]", "", 'notbook = "a.ipynb"', ["notbook"]),
}


@pytest.mark.parametrize("case", sorted(BAD_SPECS))
def test_bad_spec_is_refused_before_any_point_runs(square_spec, tmp_path, case):
    vary, fixed, extra, fragments = BAD_SPECS[case]
    spec = square_spec(tmp_path, vary, fixed, extra)
    with pytest.raises(SweepError) as info:
        load_sweep(spec)
    message = str(info.value)
    assert str(spec) in message
    for fragment in fragments:
        assert fragment in message, (fragment, message)
    out = tmp_path / "out"
    assert main([str(spec), "--out", str(out), "--no-progress"]) == 2
    assert not out.exists()


def _function_spec(write_spec, folder, function, vary, fixed="", extra=""):
    return write_spec(folder, f'function = "{function}"\n{extra}\n[fixed]\n{fixed}\n'
                              f"[vary]\n{vary}\n")


BAD_FUNCTION_SPECS = {
    "unknown parameter": ("sweep_tasks:square", "x = [1.0]", "colour = 'red'", "",
                          ["fixed.colour", "'colour'", "sweep_tasks:square", "'fail_at'"]),
    "unknown varied parameter": ("sweep_tasks:square", "y = [1.0]", "", "",
                                 ["vary.y", "'y'", "'x'"]),
    "string for a float": ("sweep_tasks:square", 'x = [1.0, "fast"]', "", "",
                           ["vary.x[1]", "'fast'", "float"]),
    "float for an int": ("sweep_tasks:square", "n = [1, 2.5]", "", "",
                         ["vary.n[1]", "2.5", "int"]),
    "non-finite value": ("sweep_tasks:square", "x = [nan]", "", "", ["vary.x[0]", "finite"]),
    "results_path is the sweep's": ("sweep_tasks:square", "x = [1.0]", "results_path = 'a'",
                                    "", ["fixed.results_path", "sweep sets it"]),
    "required parameter left out": ("sweep_tasks:needs_x", "n = [1]", "", "",
                                    ["fixed.x", "'x'", "no default", "sweep_tasks:needs_x"]),
    "unimportable module": ("no_such_module:f", "x = [1.0]", "", "",
                            ["function", "'no_such_module:f'", "ModuleNotFoundError"]),
    "unknown attribute": ("sweep_tasks:cube", "x = [1.0]", "", "",
                          ["function", "'sweep_tasks:cube'", "AttributeError"]),
    "not callable": ("sweep_tasks:NOT_CALLABLE", "x = [1.0]", "", "",
                     ["function", "names a int", "callable"]),
    "no colon": ("sweep_tasks.square", "x = [1.0]", "", "", ["'package.module:callable'"]),
    "no results_path": ("json:dumps", "obj = [1.0]", "", "", ["function", "'results_path'"]),
    "notebook and function": ("sweep_tasks:square", "x = [1.0]", "", f'notebook = "{SQUARE}"',
                              ["notebook and function", "exactly one of"]),
}


@pytest.mark.parametrize("case", sorted(BAD_FUNCTION_SPECS))
def test_bad_function_spec_is_refused_before_any_point_runs(write_spec, tmp_path, case):
    function, vary, fixed, extra, fragments = BAD_FUNCTION_SPECS[case]
    spec = _function_spec(write_spec, tmp_path, function, vary, fixed, extra)
    with pytest.raises(SweepError) as info:
        load_sweep(spec)
    message = str(info.value)
    assert str(spec) in message
    for fragment in fragments:
        assert fragment in message, (fragment, message)
    out = tmp_path / "out"
    assert main([str(spec), "--out", str(out), "--no-progress"]) == 2
    assert not out.exists()


def test_a_spec_without_notebook_or_function_is_refused(write_spec, tmp_path):
    spec = write_spec(tmp_path, "[vary]\nx = [1.0]\n")
    with pytest.raises(SweepError, match=r"exactly one of notebook .* and function"):
        load_sweep(spec)


def test_a_function_spec_is_typed_by_the_signature(write_spec, tmp_path):
    spec = load_sweep(_function_spec(write_spec, tmp_path, "sweep_tasks:square",
                                     "x = [1, 2]\nn = [3, 4]", 'label = "{point_dir}"'))
    assert spec.notebook is None
    assert spec.function == "sweep_tasks:square"
    assert spec.vary == {"x": (1.0, 2.0), "n": (3, 4)}   # ints where the default is a float
    assert isinstance(spec.vary["x"][0], float)
    params = spec.parameters(1, tmp_path / "out")
    assert params["label"] == str((tmp_path / "out" / "point_001").resolve())
    assert params["results_path"] == str((tmp_path / "out" / "point_001.json").resolve())


def test_unknown_notebook_is_named(write_spec, tmp_path):
    spec = write_spec(tmp_path, 'notebook = "notebooks/no_such.ipynb"\n[vary]\nx = [1.0]\n')
    with pytest.raises(SweepError, match=r"notebook = 'notebooks/no_such.ipynb'.*existing"):
        load_sweep(spec)


def test_notebook_without_results_path_is_refused(write_spec, tmp_path):
    nb = json.loads(SQUARE.read_text())
    params = next(c for c in nb["cells"] if "parameters" in c["metadata"].get("tags", []))
    params["source"] = [line for line in params["source"] if "results_path" not in line]
    (tmp_path / "no_results.ipynb").write_text(json.dumps(nb))
    spec = write_spec(tmp_path, f'notebook = "{tmp_path / "no_results.ipynb"}"\n'
                                "[vary]\nx = [1.0]\n")
    with pytest.raises(SweepError, match="results_path"):
        load_sweep(spec)


def test_ranges_grid_and_placeholders(square_spec, tmp_path):
    spec = load_sweep(square_spec(
        tmp_path, 'x = { start = 0.25, stop = 4.0, num = 5, spacing = "log" }\nn = [1, 2]',
        fixed='label = "{point_dir}/a"', extra='mode = "grid"'))
    assert spec.vary["x"] == (0.25, 0.5, 1.0, 2.0, 4.0)
    assert spec.n_points == 10
    # The first key varies slowest.
    assert [(p["x"], p["n"]) for p in spec.points[:3]] == [(0.25, 1), (0.25, 2), (0.5, 1)]
    assert spec.logx
    params = spec.parameters(3, tmp_path / "out")
    assert params["label"] == str((tmp_path / "out" / "point_003").resolve()) + "/a"
    assert params["results_path"] == str((tmp_path / "out" / "point_003.json").resolve())

    linear = load_sweep(square_spec(tmp_path, "x = { start = 0.9, stop = 1.1, num = 21 }"))
    assert linear.vary["x"][:3] == (0.9, 0.91, 0.92)
    assert linear.vary["x"][10] == 1.0
    assert linear.vary["x"][-1] == 1.1
    # An int given where the notebook's default is a float becomes a float.
    assert load_sweep(square_spec(tmp_path, "x = [1, 2]")).vary["x"] == (1.0, 2.0)


SHIPPED = {
    "rotor_speed": ("04_figures", "rotor_speed_factor", 21, 0.9, 1.1),
    "force_scale": ("04_figures", "force_scale", None, 0.25, 4.0),
    "mass_ratio": ("03_ga_optimisation", "mass_ratio", None, 0.02, 0.10),
    "seed": ("03_ga_optimisation", "seeds", 10, [0], [9]),
}


def test_the_shipped_ga_sweep_is_every_reading_variant_and_seed_of_the_readings_sweep():
    spec = load_sweep(ROOT / "data" / "sweeps" / "readings_ga.toml")
    chain = load_sweep(ROOT / "data" / "sweeps" / "readings.toml")
    assert spec.function == "ndva_study.studies.across_readings:ga_task"
    assert spec.mode == "grid"
    assert spec.vary == {"reading": chain.vary["reading"], "variant": ("equal", "free"),
                         "seed": (0, 1, 2, 3, 4)}
    assert spec.n_points == len(chain.vary["reading"]) * 2 * 5
    assert (spec.fixed["pop_size"], spec.fixed["n_gen"]) == (50, 50)
    # The readings sweep reads the runs where the GA sweep writes them.
    assert spec.parameters(0, spec.default_out_dir())["ga_dir"] == chain.parameters(
        0, chain.default_out_dir())["ga_dir"]


def test_the_shipped_convergence_sweep_is_every_reading_variant_and_extra_seed_seeds_slowest():
    spec = load_sweep(ROOT / "data" / "sweeps" / "seed_convergence.toml")
    ga = load_sweep(ROOT / "data" / "sweeps" / "readings_ga.toml")
    assert spec.function == "ndva_study.studies.seed_convergence:convergence_task"
    assert spec.mode == "grid"
    # seeds 5-39 after the readings' own 0-4, first key: it varies slowest
    assert spec.vary == {"seed": tuple(range(5, 40)), "reading": ga.vary["reading"],
                         "variant": ("equal", "free")}
    assert spec.n_points == 35 * 15 * 2 == 1050
    seeds = [p["seed"] for p in spec.points]
    assert seeds == sorted(seeds) and spec.points[30] == {
        "seed": 6, "reading": "reference", "variant": "equal"}
    f = spec.fixed
    assert (f["pop_size"], f["n_gen"], f["cap"], f["tolerance"]) == (50, 50, 40, 0.005)
    # The extra runs go where the join (seed_convergence's converge) looks for them.
    params = spec.parameters(0, spec.default_out_dir())
    assert params["runs_dir"] == str(ROOT / "build" / "seed_convergence")
    assert params["results_dir"] == str(ROOT / "data" / "results" / "readings")


@pytest.mark.parametrize("name", sorted(SHIPPED))
def test_shipped_spec_fits_its_notebook(name):
    notebook, key, num, first, last = SHIPPED[name]
    spec = load_sweep(ROOT / "data" / "sweeps" / f"{name}.toml")
    assert spec.notebook.name == f"{notebook}.ipynb"
    values = spec.vary[key]
    assert values[0] == first
    assert values[-1] == last
    if num is not None:
        assert len(values) == num
    if name == "force_scale":
        ratios = [b / a for a, b in itertools.pairwise(values)]
        assert max(ratios) == pytest.approx(min(ratios), rel=1e-9)   # log-spaced
    if name == "rotor_speed":
        assert 1.0 in values


def test_annotated_parameters_are_known_and_typed(write_spec, tmp_path):
    nb = json.loads(SQUARE.read_text())
    params = next(c for c in nb["cells"] if "parameters" in c["metadata"].get("tags", []))
    # papermill's inspection does not parse a "float | None" annotation; the name is
    # still a parameter.
    params["source"] = ["mass_ratio: float | None = None\n", "pop_size: int = 40\n",
                        "seeds: list[int] = []\n", 'results_path: str = ""\n']
    notebook = tmp_path / "annotated.ipynb"
    notebook.write_text(json.dumps(nb))
    head = f'notebook = "{notebook}"\n[vary]\n'
    spec = load_sweep(write_spec(tmp_path, head + "mass_ratio = [0.02, 0.1]\n"
                                                  "seeds = [[0], [1]]\n"))
    assert spec.vary["mass_ratio"] == (0.02, 0.1)
    with pytest.raises(SweepError, match=r"vary\.pop_size\[0\] = 40\.5: expected int"):
        load_sweep(write_spec(tmp_path, head + "pop_size = [40.5]\n"))
    with pytest.raises(SweepError, match=r"vary\.seeds\[0\]\[0\] = 0\.5: expected int"):
        load_sweep(write_spec(tmp_path, head + "seeds = [[0.5]]\n"))
