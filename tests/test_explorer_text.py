"""The explorer's result in words: the text table, the headline, and why there is none."""

from __future__ import annotations

import dataclasses

from ndva_study import explorer as ex
from ndva_study.model import Absorber
from ndva_study.status import Status


def test_format_result_lists_every_harmonic_and_marks_the_bpf(reference):
    r = ex.compute(reference, ex.absorber_of(ex.DVA, reference))
    text = ex.format_result(r)
    rows = [line for line in text.splitlines() if "/rev" in line and "Hz" not in line]
    assert len(rows) == reference.system.f.size
    assert rows[reference.system.bpf_index].endswith("<- BPF")
    assert f"{r.bpf_attenuation:14.1f}" in rows[reference.system.bpf_index]
    assert "periodic" in text.splitlines()[-1]


def test_a_result_without_a_steady_state_says_why_in_words(reference):
    ab = ex.absorber_of(ex.TABLE1_NDVA, reference)
    for absorber, status, words in (
            (Absorber(1e30, reference.ndva.zeta2, 2e5), Status.DIVERGED, "grew without bound"),
            (Absorber(20.0, reference.ndva.zeta2, 2e5, 0.0, 1e30), Status.UNDER_RESOLVED,
             "cannot follow"),
            (ab, Status.NOT_CONVERGED, "had not settled")):
        settings = ex.Settings(force_scale=6.0) if absorber is ab else ex.Settings()
        r = ex.compute(reference, absorber, settings)
        assert r.status is status
        message = ex.failure_message(r)
        assert words in message and f"(status: {status.label})" in message
        shown = ex.result_html(r)
        assert message.replace("'", "&#x27;") in shown and "nan" not in shown.lower()
    assert ex.failure_message(ex.compute(reference, ab)) == ""



def test_every_outcome_but_a_steady_state_has_its_reason_in_words(reference):
    r = ex.compute(reference, ex.absorber_of(ex.DVA, reference))
    assert r.status is Status.OK and ex.failure_message(r) == ""
    assert r.verdict == "periodic" and "ndva-periodic" in ex.result_html(r)
    reasons = set()
    for status in Status:
        if status is Status.OK:
            continue
        other = dataclasses.replace(r, status=status)
        message = ex.failure_message(other)
        assert message.startswith("No result: ") and message.endswith(
            f"(status: {status.label}).")
        reasons.add(message.partition(" (status")[0])
        assert other.verdict == f"NOT periodic ({status.label})"
        assert ex.format_result(other).endswith(f"; NOT periodic ({status.label})")
        shown = ex.result_html(other)
        assert "ndva-no-result" in shown and "ndva-bpf-attenuation" not in shown
    assert len(reasons) == len(Status) - 1            # each outcome its own words
