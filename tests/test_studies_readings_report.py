"""The report across readings (ndva_study.studies.readings_report): the findings table on
hand-built verdicts, the README block rewritten in a temporary copy, and the committed
README held to the saved results."""

from __future__ import annotations

import dataclasses
import json
import tomllib

import pandas as pd
import pytest

from ndva_study.errors import DataError
from ndva_study.paths import READINGS, READINGS_RESULTS, README, RESULTS
from ndva_study.readings import load_readings, plausibility_weights
from ndva_study.studies import across_readings as A
from ndva_study.studies import consistency as C
from ndva_study.studies import readings_report as R
from ndva_study.studies.headline import headline_reading
from ndva_study.studies.prior import load_prior
from ndva_study.studies.verdicts import VERDICTS, load_claims

NAMES = list(tomllib.loads(READINGS.read_text(encoding="utf-8")))
CLAIMS = load_claims()
IDS = list(CLAIMS)


def _verdicts_of(k):
    """Verdicts of reading number k: claim i gets VERDICTS[(i (k + 1)) % 5] ("undecided"
    among them), except the first five claims, "reproduced" in every reading."""
    return {cid: str(VERDICTS[0 if i < 5 else (i * (k + 1)) % len(VERDICTS)])
            for i, cid in enumerate(IDS)}


def _result(name, verdict_of):
    v = pd.DataFrame([{"id": cid, "claim": CLAIMS[cid].statement, "paper": CLAIMS[cid].paper,
                       "ours": "o", "verdict": verdict, "reason": "r", "free_mass": "",
                       "spread": ""} for cid, verdict in verdict_of.items()])
    designs = pd.DataFrame.from_dict(
        {"DVA": {"fitness": 3e-5, "variant": ""}, "Table 1 NDVA": {"fitness": 4e-5, "variant": ""},
         "equal seed0": {"fitness": 2e-5, "variant": "equal"},
         "free seed0": {"fitness": 1e-5, "variant": "free"}}, orient="index").rename_axis(
             "design")
    acc = pd.DataFrame([{"harmonic": h, "f": 4.3 * h, "design": d, "x_um": 1.0, "a_g": 0.1 * h}
                        for d in ("primary alone", "DVA") for h in range(1, 12)])
    ga = {v: [{"seed": 0, "X": [1.0, 2.0, -3.0, 4.0], "fitness": f, "status": "ok",
               "active_bounds": [], "status_counts": {}, "n_evals": 1}]
          for v, f in (("equal", 2e-5), ("free", 1e-5))}
    return A.ReadingResult(
        name=name, statement=f"statement of {name}",
        scenario={"f_rot": 4.3, "BPF": 17.2, "f_n": 34.4, "n_blades": 4, "m1": 344.0, "m2": 18.9,
         "zeta1": 0.005, "zeta2": 0.005, "k1": 1.6e7, "k2": 2.21e5, "F0": [100.0] * 11,
         "t_end": 10.0}, designs=designs, verdicts=v, accelerations=acc,
        signature={"bare_peak_g": 1.1, "bare_peak_per_rev": 8, "plausible": False}, ga=ga,
        settings={"seeds": [0], "pop_size": 1, "n_gen": 1})


@pytest.fixture
def three():
    return {"reference": _result("reference", _verdicts_of(0)),
            "b": _result("b", _verdicts_of(1)), "c": _result("c", _verdicts_of(2))}


def _row_of(text, cid):
    (row,) = [line for line in text.splitlines() if line.startswith(f"| {cid}: ")]
    return row


def test_findings_have_one_row_per_claim_with_the_reference_verdict(three):
    text = R.findings_markdown(three)
    lines = text.splitlines()
    assert lines[:2] == ["| claim | paper | reference reading | readings agreeing |",
                         "|---|---|---|---|"]
    ref = _verdicts_of(0)
    hinging = [cid for cid in IDS if len({_verdicts_of(k)[cid] for k in range(3)}) > 1]
    assert 0 < len(hinging) < len(IDS)
    # The table, a blank line, the heading of the list, a blank line, one bullet per
    # claim that hinges on the reading.
    assert len(lines) == 2 + len(IDS) + 3 + len(hinging)
    assert lines[2 + len(IDS):5 + len(IDS)] == [
        "", "Where the other readings differ from the reference:", ""]
    nbsp = "\u00a0"
    for cid in IDS:
        cells = [c.strip() for c in _row_of(text, cid).strip("|").split("|")]
        verdicts = [_verdicts_of(k)[cid] for k in range(3)]
        # Short entries keep their words together; the claim's words may wrap.
        assert cells[:3] == [f"{cid}: {CLAIMS[cid].statement}",
                             CLAIMS[cid].paper.replace(" ", nbsp), ref[cid].replace(" ", nbsp)]
        bullets = [line for line in lines if line.startswith(f"- **{cid}**: ")]
        if len(set(verdicts)) == 1:
            assert cells[3] == f"all{nbsp}3"
            assert bullets == []
        else:
            agree = sum(v == ref[cid] for v in verdicts)
            others = ", ".join(f"{n}: {v}" for n, v in zip(("b", "c"), verdicts[1:], strict=True)
                               if v != ref[cid])
            assert cells[3] == f"{agree}{nbsp}of{nbsp}3"
            assert bullets == [f"- **{cid}**: {others}"]


def test_robustness_text_lists_every_claim_exactly_once(three):
    rob = A.robustness(A.verdict_matrix(three))
    text = R.robustness_text(rob, three)
    head, hinge = text.split("**Hinging on the reading:**")
    robust = [cid for cid in IDS if len({_verdicts_of(k)[cid] for k in range(3)}) == 1]
    assert len(robust) >= 5 and len(robust) < len(IDS)
    for cid in IDS:
        assert text.count(f"**{cid}**") == 1, cid
        assert (f"**{cid}**" in head) == (cid in robust), cid
        assert (f"**{cid}**" in hinge) == (cid not in robust), cid
    assert f"({len(robust)} of {len(IDS)} claims)" in head
    assert "all 3 readings" in head


def _search(exists=False):
    x = [2.0, 1.2, -1.9, 26.0, 0.4987, 2.0, 2.0]
    return {"best": {"residual": 1.05, "gap": 0.018, "x": x,
                     "measures": {"dva_bpf": 67.9, "ndva_bpf": 54.0, "ndva_neighbour": 66.0}},
            "unique": False, "exists": exists, "tolerance": 2.0,
            "runs": [{"residual": 1.05, "x": x}, {"residual": 3.7, "x": [*x[:6], 0.0]}],
            "near_optimal": {"count": 0, "ranges": {}, "members": []},
            "free": {"residual": 0.5, "broken": ["C3 record", "plausible"],
                     "bare_peak_g": 3.04},
            "on_bounds": [], "settings": {"ranges": {k: list(v) for k, v in
                                                     C.UNKNOWNS.items()},
                                          "half_window_s": 0.5, "limit_g": 0.2, "near": 1.0},
            "changes": {"damping_convention": {"value": "loss_factor", "reason": "r"}}}


def test_the_consistent_reading_text_counts_every_verdict_undecided_among_them(tmp_path):
    verdict_of = dict(zip(IDS, ["reproduced"] * 2 + ["partly"] * 3 + ["undecided"] * 4
                          + ["not reproduced"] * 5 + ["not checkable"], strict=True))
    path = tmp_path / "paper_consistent.json"
    path.write_text(json.dumps(_search()), encoding="utf-8")
    text = R.consistent_reading_text(_result("paper_consistent", verdict_of), path)
    assert ("gives 2 claims reproduced, 3 partly, 4 undecided (a choice without physics "
            "flips them) and 5 not reproduced") in text
    # The search's own verdict on whether a paper-consistent reading exists leads it.
    assert text.startswith("**No paper-consistent reading exists.**")
    assert "misses the paper's three percentages by **1.05 points**" in text
    assert "its 2 seeds 1.05 to 3.70 points" in text
    assert ("it breaks Conclusion 3 (in the record) and the plausibility bound (its bare "
            "section 3.0 g)") in text
    path.write_text(json.dumps(_search(exists=True)), encoding="utf-8")
    text = R.consistent_reading_text(_result("paper_consistent", verdict_of), path)
    assert text.startswith("**A paper-consistent reading exists.**")
    assert "is within the paper's three percentages **1.05 points**" in text


def test_update_readme_without_markers_is_a_data_error(tmp_path):
    readme = tmp_path / "README.md"
    readme.write_text(f"# x\n\n{R.FINDINGS_START}\nno end marker\n", encoding="utf-8")
    with pytest.raises(DataError, match="no generated block"):
        R.update_readme(readme, tmp_path, check=True)
    readme.write_text("# x\n", encoding="utf-8")
    with pytest.raises(DataError, match="no generated block"):
        R.update_readme(readme, tmp_path)
    assert readme.read_text(encoding="utf-8") == "# x\n"


def test_update_readme_rewrites_only_its_block(tmp_path):
    results = {n: _result(n, _verdicts_of(k % 3)) for k, n in enumerate(NAMES)}
    # One quiet reading with a rotor's spectrum: the headline.
    quiet = results[NAMES[-1]]
    results[NAMES[-1]] = dataclasses.replace(
        quiet, signature={**quiet.signature, "bare_peak_g": 0.1},
        scenario={**quiet.scenario, "F0": [100.0] * 3 + [1000.0] + [100.0] * 3 + [250.0]
                  + [100.0] * 3})
    folder = tmp_path / "results" / "readings"
    for n, r in results.items():
        A.write_reading_result(r, folder / f"{n}.json")
    search = _search()
    (tmp_path / "results" / "paper_consistent.json").write_text(json.dumps(search),
                                                                  encoding="utf-8")
    linear = pd.DataFrame({"reading": NAMES, "r": 2.0, "k2": 1e6, "eq12_um": 1.0})
    linear.to_csv(tmp_path / "results" / "linear_baseline.csv", index=False)
    sampled = pd.DataFrame({"claim": ["C3"], "measurement": ["both"], "n_drawn": [3],
                            "n_accepted": [2], "p_reproduced": [1.0],
                            "p_reproduced_low": [1.0], "p_reproduced_high": [1.0]})
    sampled.to_csv(tmp_path / "results" / "verdict_probability.csv", index=False)
    readme = tmp_path / "README.md"
    before = f"# Study\n\nIntro.\n\n{R.FINDINGS_START}\nstale table\n{R.FINDINGS_END}\n\nTail.\n"
    readme.write_text(before, encoding="utf-8")
    assert R.update_readme(readme, folder, check=True) is False
    assert readme.read_text(encoding="utf-8") == before          # check writes nothing
    assert R.update_readme(readme, folder) is False
    loaded = A.read_reading_results(folder, NAMES)
    table = R.findings_markdown(loaded, search, linear, plausibility_weights(load_readings()),
                                sampled, load_prior().limit_g)
    assert "A linear absorber beats" in table and "Weighted by plausibility" in table
    assert table.startswith(f"- **The headline reading is {NAMES[-1]}.**")
    assert "Over 2 plausible readings" in table
    assert readme.read_text(encoding="utf-8") == (
        f"# Study\n\nIntro.\n\n{R.FINDINGS_START}\n{table}\n{R.FINDINGS_END}\n\nTail.\n")
    assert R.update_readme(readme, folder, check=True) is True
    # One table row per claim after the key numbers.
    rows = [line for line in table.splitlines() if line.startswith("| ") and ": " in line]
    assert [line.split(":")[0][2:] for line in rows] == IDS


def test_the_readme_findings_are_generated_from_the_saved_results():
    text = README.read_text(encoding="utf-8")
    assert R.FINDINGS_START in text and R.FINDINGS_END in text, (
        f"{README} has no findings block: run `make figures`")
    block = text.split(R.FINDINGS_START, 1)[1].split(R.FINDINGS_END, 1)[0]
    results = A.read_reading_results(READINGS_RESULTS, load_readings())
    search = json.loads((RESULTS / "paper_consistent.json").read_text(encoding="utf-8"))
    linear = pd.read_csv(RESULTS / "linear_baseline.csv")
    weights = plausibility_weights(load_readings())
    sampled = pd.read_csv(RESULTS / "verdict_probability.csv")
    assert block == "\n" + R.findings_markdown(results, search, linear, weights,
                                                sampled, load_prior().limit_g) + "\n"
    assert R.update_readme(check=True) is True
    # Its lines on the probabilities are the committed tables'.
    table = pd.read_csv(RESULTS / "claim_probability.csv").set_index("claim")
    assert R.probability_bullet(table) in block
    assert R.sampled_bullet(sampled) in block


def test_the_saved_robustness_text_lists_every_claim_exactly_once():
    results = A.read_reading_results(READINGS_RESULTS, load_readings())
    text = R.robustness_text(A.robustness(A.verdict_matrix(results)), results)
    for cid in IDS:
        assert text.count(f"**{cid}**") == 1, cid


def test_linear_against_ga_compares_each_reading_with_its_best_seed():
    results = A.read_reading_results(READINGS_RESULTS, load_readings())
    linear = pd.read_csv(RESULTS / "linear_baseline.csv")
    cmp = R.linear_against_ga(results, linear)
    assert list(cmp.index) == list(results)
    for name, res in results.items():
        best = min(g["fitness"] for g in res.ga["equal"])
        assert cmp.loc[name, "ga_um"] == pytest.approx(1e6 * best)
        lu = linear.set_index("reading").loc[name, "eq12_um"]
        assert cmp.loc[name, "linear_wins"] == (lu < 0.995 * 1e6 * best)


def _probability_table():
    """A hand-made table of claim probabilities (the columns of ensemble.COLUMNS)."""
    zero = {"p_reproduced": 0.0, "p_partly": 0.0, "p_undecided": 0.0, "p_not_reproduced": 0.0,
            "p_not_checkable": 0.0, "p_reproduced_low": 0.0, "p_reproduced_high": 0.0,
            "driver": "", "driver_shift": 0.0, "n_readings": 3, "n_effective": 2.4}
    rows = {
        "F5": {**zero, "p_reproduced": 1.0, "p_reproduced_low": 1.0, "p_reproduced_high": 1.0},
        "F6": {**zero, "p_reproduced": 0.25, "p_not_reproduced": 0.75, "p_reproduced_low": 0.1,
               "p_reproduced_high": 0.5, "driver": "b", "driver_shift": -0.25},
        "C1": {**zero, "p_reproduced": 0.5, "p_partly": 0.5, "p_reproduced_low": 0.2,
               "p_reproduced_high": 0.998, "driver": "c", "driver_shift": 0.1},
        "C2": {**zero, "p_partly": 0.6, "p_not_reproduced": 0.4},
        "C3": {**zero, "p_undecided": 0.004, "p_not_reproduced": 0.996},
        "C4": {**zero, "p_not_checkable": 1.0},
    }
    return pd.DataFrame.from_dict(rows, orient="index").rename_axis("claim")


def test_probability_text_puts_each_claim_in_its_group():
    text = R.probability_text(_probability_table())
    names = {c: CLAIMS[c].statement for c in CLAIMS}
    assert text.splitlines() == [
        "* **The 3 readings count as 2.4** once weighted by their plausibility (Kish's "
        "effective number).",
        f"* **Reproduced in every reading:** F5 ({names['F5']}).",
        f"* **F6** ({names['F6']}): reproduced with P = 25 % (10–50 % with every weight off "
        "by a factor of 2 either way); it rests on b alone (leaving it out gives 0 %).",
        f"* **C1** ({names['C1']}): reproduced with P = 50 % (20 % to >99 % with every weight off "
        "by a factor of 2 either way); leaving out c moves it by +10 points.",
        "* **Reproduced in no reading**, with the likeliest verdict: C2 (partly, 60 %), "
        "C3 (not reproduced, >99 %).",
        "* **Not checkable in any reading:** C4.",
    ]


def test_probability_bullet_counts_the_groups_and_names_the_ranges():
    line = R.probability_bullet(_probability_table(), factor=3)
    assert line == (
        "- **Weighted by plausibility, 1 of the 5 checkable claims holds in every reading and "
        "2 more in some.** With the weights of data/readings.toml (each with its reason; the 3 "
        "readings count as 2.4), F5 is reproduced in every reading, F6 with P = 25 % (10–50 % "
        "with every weight off by a factor of 3 either way) and C1 with P = 50 % (20 % to >99 %), "
        "and the other 2 in none (data/results/claim_probability.csv).")


def test_findings_carry_the_probability_line_only_with_weights(three):
    plain = R.findings_markdown(three)
    weighted = R.findings_markdown(three, weights={"reference": 1.0, "b": 1.0, "c": 2.0})
    assert "Weighted by plausibility" not in plain
    first, rest = weighted.split("\n", 1)
    assert first.startswith("- **Weighted by plausibility") and rest == "\n" + plain


def test_the_sampled_bullet_judges_each_claim_by_both_measurements_where_it_has_both():
    table = pd.DataFrame({
        "claim": ["R-dva-bpf", "R-dva-bpf", "F6", "C3"],
        "measurement": ["both", "steady", "record", "both"],
        "n_drawn": [30] * 4, "n_accepted": [20] * 4,
        "p_reproduced": [0.25, 0.5, 0.0, 1.0],
        "p_reproduced_low": [0.1, 0.3, 0.0, 1.0], "p_reproduced_high": [0.45, 0.7, 0.0, 1.0]})
    text = R.sampled_bullet(table)
    assert text.startswith("- **Over 20 plausible readings drawn from data/prior.toml** "
                           "(30 drawn,")
    # R-dva-bpf by both (25 %, not the steady state's 50 %), F6 by its one measurement;
    # an interval only where it has width.
    assert text.endswith("R-dva-bpf in 25 % (10–45 %), F6 in 0 % and C3 in 100 % "
                         "(data/results/verdict_probability.csv, with the unknown that "
                         "moves each).")


def test_the_ga_rows_go_to_the_ga_bullet_not_the_sampled_one():
    shares = {"p_partly": 0.0, "p_undecided": 0.0, "p_not_checkable": 0.0}
    table = pd.DataFrame({
        "claim": ["F6", "C3", "T1-a1", "C3", "C3"],
        "measurement": ["record", "both", "both", "both", "record"],
        "n_drawn": [30, 30, 12, 12, 12], "n_accepted": [20, 20, 10, 10, 10],
        "p_reproduced": [0.0, 1.0, 0.1, 0.6, 0.2],
        "p_not_reproduced": [1.0, 0.0, 0.9, 0.0, 0.8],
        "p_reproduced_low": [0.0, 1.0, 0.0, 0.3, 0.0],
        "p_reproduced_high": [0.0, 1.0, 0.3, 0.9, 0.5], **{k: [0.0] * 5 for k in shares}})
    table.loc[3, "p_partly"] = 0.4
    assert R.sampled_bullet(table).endswith(
        "F6 in 0 % and C3 in 100 % (data/results/verdict_probability.csv, with the unknown "
        "that moves each).")
    text = R.ga_bullet(table)
    assert text.startswith("- **Over the first 10 of those readings, with the equal-mass GA**")
    # By both measurements (C3's record row left out): P(reproduced), its interval, and
    # the most frequent other verdict with its share.
    assert text.endswith("reproduced: T1-a1 in 10 % (0–30 %; else mostly not reproduced, "
                         "90 %) and C3 in 60 % (30–90 %; else mostly partly, 40 %) "
                         "(data/results/verdict_probability.csv).")
    with pytest.raises(DataError, match="no GA claims' rows"):
        R.ga_bullet(table.iloc[:2])


def _with_measurements(result, steady, record):
    """``result`` with each measurement's verdicts: by claim id, "" where it judges none."""
    v = result.verdicts.assign(
        verdict_steady=[steady.get(c, "") for c in result.verdicts.id],
        verdict_record=[record.get(c, "") for c in result.verdicts.id])
    return dataclasses.replace(result, verdicts=v)


def test_the_measurements_table_shows_the_reference_and_where_the_two_differ(three):
    both = [c for c, k in CLAIMS.items() if len(k.measurements) == 2]
    one = [c for c, k in CLAIMS.items() if len(k.measurements) == 1]
    none = [c for c, k in CLAIMS.items() if not k.measurements]
    assert both and one and none
    ref = {"steady": dict.fromkeys(both, "reproduced"),
           "record": {**dict.fromkeys(both, "partly"), **dict.fromkeys(one, "reproduced")}}
    agreeing = {"steady": dict.fromkeys(both, "partly"), "record": dict.fromkeys(both, "partly")}
    results = {"reference": _with_measurements(three["reference"], **ref),
               "b": _with_measurements(three["b"], **agreeing),
               "c": _with_measurements(three["c"], **ref)}
    text = R.measurements_markdown(results)
    nbsp = "\u00a0"
    rows = {line.split(":")[0][2:]: [c.strip() for c in line.strip("|").split("|")][1:]
            for line in text.splitlines() if line.startswith("| ") and ": " in line}
    assert list(rows) == [c for c in IDS if c in both + one]        # in the file's order
    for cid in both:       # reproduced / partly in the reference and c, partly twice in b
        assert rows[cid] == ["reproduced", "partly"], cid
    for cid in one:        # the record alone
        assert rows[cid] == ["–", "reproduced"], cid
    # How many readings the two differ in: the reference and c, 2 of the 3.
    last = text.splitlines()[-1]
    assert last.startswith("The two measurements give different verdicts, of the 3 readings, ")
    assert all(f"{c} in 2" in last for c in both) and not any(f"{c} in" in last for c in one)
    assert nbsp not in text.split("\n")[0]
    assert R.measurements_markdown(three) == ""      # results saved before the columns
    # In the findings after everything else, only with those columns.
    assert R.findings_markdown(results).endswith("\n\n" + text)
    assert "by the steady state" not in R.findings_markdown(three)


def test_the_consistent_reading_text_counts_each_measurement_alone(tmp_path):
    path = tmp_path / "paper_consistent.json"
    path.write_text(json.dumps(_search()), encoding="utf-8")
    r = _with_measurements(_result("paper_consistent", _verdicts_of(0)),
                           {"C1": "reproduced", "C2": "partly"},
                           {"C1": "not reproduced", "C2": "reproduced", "F5": "reproduced"})
    text = R.consistent_reading_text(r, path)
    assert text.endswith(" Reproduced by the steady state alone, 1 of the 2 claims it judges; "
                         "by the paper's record alone, 2 of the 3 claims it judges.")


def test_the_findings_table_leads_with_the_headline_and_keeps_the_literal_beside():
    defined = load_readings()
    results = A.read_reading_results(READINGS_RESULTS, defined)
    weights = plausibility_weights(defined)
    limit = load_prior().limit_g
    head = headline_reading(results, weights, limit)
    table = R.findings_markdown(results, weights=weights, limit_g=limit)
    header = next(line for line in table.splitlines() if line.startswith("| claim"))
    assert header.split(" | ")[2] == f"headline reading ({head.name})"
    m = A.verdict_matrix(results)
    first = table.split("\n\n")[1]  # the bullets, then the claims' table
    assert first.startswith("| claim | paper | headline")
    for line in first.splitlines():
        cid = line[2:].split(":")[0]
        if line.startswith("| ") and cid in m.index:
            cells = [c.strip().replace("\u00a0", " ") for c in line.strip("|").split(" | ")]
            assert cells[2] == m.loc[cid, head.name], cid
    assert "differ from the headline reading (the literal reading, reference" in table
    # The literal reading is named where it differs from the headline.
    for cid in m.index[m["reference"] != m[head.name]]:
        assert f"reference: {m.loc[cid, 'reference']}" in table.split(f"**{cid}**: ")[1]
    # Without a bound there is no headline: the literal reading's table, as before.
    assert "| reference reading |" in R.findings_markdown(results)
