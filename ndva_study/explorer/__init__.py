"""The live explorer (``notebooks/08_explore.ipynb``, ``make explore``).

One reading of the paper (a scenario file), one absorber and a few settings give the
periodic steady state on the fast path, :func:`ndva_study.steady.steady_state_batch`:
Fig. 7's attenuation per harmonic, Eq. (12) with the equal weights of Eq. (13), the
absorber's stroke, and whether the response is periodic at all.

* :mod:`~ndva_study.explorer.choices` — what can be chosen: the readings
  (:func:`scenario_files`) and the absorbers (:func:`absorber_choices`,
  :func:`absorber_of`);
* :mod:`~ndva_study.explorer.fields` — the typed-in fields, from one table
  (:data:`FIELDS`): :func:`check_field` and :func:`spring_faults` say, in words, what is
  wrong with a typed value or an absorber (Eq. (8)); nothing is clamped;
* :mod:`~ndva_study.explorer.evaluation` — the pure part: scenario, absorber and
  :class:`Settings` in, a frozen :class:`ExplorerResult` out (:func:`compute`). The tests
  hold it to the exact frequency response;
* :mod:`~ndva_study.explorer.text` — the result in words: :func:`format_result`,
  :func:`result_html` and :func:`failure_message`;
* :mod:`~ndva_study.explorer.chart` — Fig. 7's bars: :func:`result_figure` (matplotlib)
  and :func:`attenuation_svg` (what the live page draws);
* :mod:`~ndva_study.explorer.app` — :class:`Explorer`, the ipywidgets controls around
  them. Its first steady state runs in a thread, so the controls show at once and say
  while numba compiles; every later change recomputes and redraws Fig. 7's bars.

The absorbers are hardware: a rotor-speed factor detunes them, it does not retune them.
"""

from __future__ import annotations

from .app import Explorer
from .chart import attenuation_svg, result_figure
from .choices import (
    DVA,
    RESULTS_DIR,
    SCENARIOS_DIR,
    TABLE1_NDVA,
    TYPED_IN,
    absorber_choices,
    absorber_of,
    ga_designs,
    scenario_files,
)
from .evaluation import (
    ExplorerResult,
    Settings,
    compute,
    configure,
    reading_values,
    twice_bpf_index,
)
from .fields import (
    ABSORBER_KEYS,
    FIELDS,
    READING_KEYS,
    Field,
    FieldCheck,
    FieldPart,
    check_field,
    format_number,
    spring_faults,
)
from .text import failure_message, format_result, result_html

__all__ = [
    "ABSORBER_KEYS",
    "DVA",
    "FIELDS",
    "READING_KEYS",
    "RESULTS_DIR",
    "SCENARIOS_DIR",
    "TABLE1_NDVA",
    "TYPED_IN",
    "Explorer",
    "ExplorerResult",
    "Field",
    "FieldCheck",
    "FieldPart",
    "Settings",
    "absorber_choices",
    "absorber_of",
    "attenuation_svg",
    "check_field",
    "compute",
    "configure",
    "failure_message",
    "format_number",
    "format_result",
    "ga_designs",
    "reading_values",
    "result_figure",
    "result_html",
    "scenario_files",
    "spring_faults",
    "twice_bpf_index",
]
