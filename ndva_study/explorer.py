"""The live explorer (``notebooks/08_explore.ipynb``, ``make explore``).

One reading of the paper (a scenario file), one absorber and a few settings give the
periodic steady state on the fast path, :func:`ndva_study.simulate.steady_state_batch`:
Fig. 7's attenuation per harmonic, Eq. (12) with the equal weights of Eq. (13), the
absorber's stroke, and whether the response is periodic at all.

* :func:`compute` is the pure part: scenario, absorber and :class:`Settings` in, a frozen
  :class:`ExplorerResult` out. The tests hold it to the exact frequency response.
* :class:`Explorer` assembles the ipywidgets controls around it; every change of a
  control recomputes and redraws (the bars come from
  :func:`ndva_study.plots.attenuation_plot`).

The absorbers are hardware: a rotor-speed factor detunes them, it does not retune them.
"""

from __future__ import annotations

import dataclasses
import html
import io
import math
import time
import warnings
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.figure import Figure
from numpy.typing import NDArray

# Everything this module takes from the rest of the package, in one place.
from .design import equal_weights, read_ga_result
from .errors import ScenarioError, ScenarioWarning
from .model import Absorber
from .paper import table1_absorber
from .paths import RESULTS, SCENARIOS
from .plots import attenuation_plot, use_style
from .scenario import Scenario, load_scenario
from .simulate import steady_state_batch
from .spectrum import attenuation_ratio
from .status import Status

__all__ = [
    "DVA",
    "RESULTS_DIR",
    "SCENARIOS_DIR",
    "TABLE1_NDVA",
    "TYPED_IN",
    "Explorer",
    "ExplorerResult",
    "Settings",
    "absorber_choices",
    "absorber_of",
    "compute",
    "configure",
    "format_result",
    "ga_designs",
    "result_figure",
    "result_html",
    "scenario_files",
]

SCENARIOS_DIR = SCENARIOS
RESULTS_DIR = RESULTS

DVA = "DVA"
TABLE1_NDVA = "Table 1 NDVA"
TYPED_IN = "typed in (m2, a1, a3, a5)"
_FIGURE_PIXELS = 700   # width of the explorer's figure in the page


# -- what can be chosen ---------------------------------------------------------------------

def scenario_files(folder: str | Path = SCENARIOS_DIR) -> dict[str, Path]:
    """The readings of the paper: every ``*.toml`` in ``folder``, by file stem, sorted.

    Parameters
    ----------
    folder : str or pathlib.Path
        Where the scenario files are (default ``data/scenarios``).

    Raises
    ------
    ValueError
        If ``folder`` holds no scenario file.
    """
    files = {p.stem: p for p in sorted(Path(folder).glob("*.toml"))}
    if not files:
        raise ValueError(f"scenarios folder: expected *.toml files in {str(folder)!r}, "
                         f"found none")
    return files


def ga_designs(folder: str | Path = RESULTS_DIR) -> dict[str, Path]:
    """The saved GA designs ``ga_*_best.json`` in ``folder``, labelled ``GA NDVA (NAME)``.

    Parameters
    ----------
    folder : str or pathlib.Path
        Where the GA result files are (default ``data/results``).
    """
    return {f"GA NDVA ({p.stem[len('ga_'):-len('_best')]})": p
            for p in sorted(Path(folder).glob("ga_*_best.json"))}


def absorber_choices(folder: str | Path = RESULTS_DIR) -> list[str]:
    """Labels of every absorber the explorer offers, in the order of its menu.

    Parameters
    ----------
    folder : str or pathlib.Path
        Where the GA result files are (default ``data/results``).
    """
    return [DVA, TABLE1_NDVA, *ga_designs(folder), TYPED_IN]


def absorber_of(choice: str, scenario: Scenario, typed: Mapping[str, float] | None = None,
                results_dir: str | Path = RESULTS_DIR) -> Absorber:
    """The absorber named ``choice`` in ``scenario``, with the scenario's ζ2.

    Parameters
    ----------
    choice : str
        :data:`DVA` (``a1 = k2``, Eq. (4)), :data:`TABLE1_NDVA`, a label of
        :func:`ga_designs`, or :data:`TYPED_IN`.
    scenario : Scenario
        Gives m2 and k2 of the DVA and the Table 1 NDVA, and ζ2 of every absorber.
    typed : mapping, optional
        ``m2, a1, a3, a5`` (kg, N/m, N/m³, N/m⁵) for :data:`TYPED_IN`.
    results_dir : str or Path
        Where the GA designs are.

    Raises
    ------
    ValueError
        For an unknown choice, or :data:`TYPED_IN` without all four values.
    ScenarioError
        For values that are no physical absorber (the message names the field).
    """
    if choice == DVA:
        return Absorber(scenario.m2, scenario.zeta2, scenario.k2)
    if choice == TABLE1_NDVA:
        return table1_absorber(scenario)
    if choice == TYPED_IN:
        missing = [k for k in ("m2", "a1", "a3", "a5") if typed is None or k not in typed]
        if missing:
            raise ValueError(f"absorber: {TYPED_IN} needs m2, a1, a3 and a5; missing "
                             f"{missing}")
        assert typed is not None
        return Absorber(typed["m2"], scenario.zeta2, typed["a1"], typed["a3"], typed["a5"])
    designs = ga_designs(results_dir)
    if choice in designs:
        m2, a1, a3, a5 = (float(v) for v in read_ga_result(designs[choice]).best_X)
        return Absorber(m2, scenario.zeta2, a1, a3, a5)
    raise ValueError(f"absorber: unknown choice {choice!r}; expected one of "
                     f"{absorber_choices(results_dir)}")


# -- settings and the computation -----------------------------------------------------------

def _positive(name: str, value: Any) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        v = math.nan
    if isinstance(value, bool) or not (math.isfinite(v) and v > 0):
        raise ValueError(f"{name}: expected a positive finite number, got {value!r}")
    return v


def _optional(name: str, value: Any, low: float, high: float) -> float | None:
    if value is None:
        return None
    try:
        v = float(value)
    except (TypeError, ValueError):
        v = math.nan
    if isinstance(value, bool) or not (math.isfinite(v) and low <= v < high):
        raise ValueError(f"{name}: expected a number in [{low:g}, {high:g}) or None (the "
                         f"reading's own value), got {value!r}")
    return v


@dataclass(frozen=True)
class Settings:
    """What the explorer changes in a reading.

    Parameters
    ----------
    rotor_speed_factor : float
        Scales every excitation frequency (the absorbers are kept).
    force_scale : float
        Scales every force amplitude, after ``F_bpf`` and ``F_8rev`` are set.
    F_bpf, F_8rev : float or None
        Force amplitude (N) at the BPF and at twice the BPF (8/rev for 4 blades); None
        keeps the reading's.
    zeta1 : float or None
        Damping ratio of the primary (-); None keeps the reading's.
    """

    rotor_speed_factor: float = 1.0
    force_scale: float = 1.0
    F_bpf: float | None = None
    F_8rev: float | None = None
    zeta1: float | None = None

    def __post_init__(self) -> None:
        for name in ("rotor_speed_factor", "force_scale"):
            object.__setattr__(self, name, _positive(name, getattr(self, name)))
        for name in ("F_bpf", "F_8rev"):
            object.__setattr__(self, name, _optional(name, getattr(self, name), 0.0, math.inf))
        object.__setattr__(self, "zeta1", _optional("zeta1", self.zeta1, 0.0, 1.0))


def _index_of_harmonic(scenario: Scenario, harmonic: int) -> int | None:
    idx = np.flatnonzero(scenario.harmonics == harmonic)
    return int(idx[0]) if idx.size else None


def configure(scenario: Scenario, settings: Settings) -> Scenario:
    """``scenario`` with ``settings`` applied: ζ1, forces at BPF and 2 BPF, scale, speed.

    Parameters
    ----------
    scenario : Scenario
        The reading.
    settings : Settings
        What to change in it.

    Raises
    ------
    ValueError
        If ``F_8rev`` is set but the reading has no excitation at twice the BPF.
    """
    changes: dict[str, Any] = {}
    if settings.zeta1 is not None:
        changes["zeta1"] = settings.zeta1
    if settings.F_bpf is not None or settings.F_8rev is not None:
        F0 = scenario.F0.copy()
        if settings.F_bpf is not None:
            F0[scenario.bpf_index] = settings.F_bpf
        if settings.F_8rev is not None:
            i = _index_of_harmonic(scenario, 2 * scenario.n_blades)
            if i is None:
                raise ValueError(f"F_8rev: the reading {scenario.name!r} has no excitation "
                                 f"at {2 * scenario.n_blades}/rev; expected None")
            F0[i] = settings.F_8rev
        changes["F0"] = F0
    s = dataclasses.replace(scenario, **changes) if changes else scenario
    return s.with_force_scale(settings.force_scale).with_rotor_speed(
        settings.rotor_speed_factor)


@dataclass(frozen=True, eq=False)
class ExplorerResult:
    """The periodic steady state of one absorber in one configured reading.

    Attributes
    ----------
    scenario : Scenario
        The reading with the settings applied.
    label : str
        The absorber's name in the menu.
    absorber : Absorber
    attenuation : ndarray, shape (n_harmonics,)
        Fig. 7's ``100 (1 - A / A_alone)`` (%) per harmonic; NaN without a measurement.
    amplitudes, amplitudes_alone : ndarray, shape (n_harmonics,)
        x1 amplitude (m) with the absorber and of the primary alone.
    fitness : float
        Eq. (12) with Eq. (13)'s equal weights (m); NaN without a measurement.
    stroke : float
        Largest absorber stroke ``|x2 - x1|`` (m) in the last steady-state window.
    status : str
        The fast path's status (:class:`ndva_study.status.Status` label): "ok" is periodic.
    seconds : float
        Wall time of the computation (s).
    """

    scenario: Scenario
    label: str
    absorber: Absorber
    attenuation: NDArray
    amplitudes: NDArray
    amplitudes_alone: NDArray
    fitness: float
    stroke: float
    status: str
    seconds: float

    @property
    def periodic(self) -> bool:
        """Whether the response settled to a periodic steady state."""
        return self.status == Status.OK.label

    @property
    def bpf_attenuation(self) -> float:
        """Attenuation (%) at the blade-passing frequency."""
        return float(self.attenuation[self.scenario.bpf_index])


def compute(scenario: Scenario, absorber: Absorber, settings: Settings = Settings(),
            label: str = "absorber") -> ExplorerResult:
    """Steady state of ``absorber`` in ``scenario`` under ``settings``, on the fast path.

    The primary alone is run the same way, so the attenuation compares like with like.
    A response that is not a steady state keeps its last period's amplitudes and says so
    in its status ("not periodic", "sensitive", "not converged"); a diverged or unresolved
    one has none (NaN).

    Parameters
    ----------
    scenario : Scenario
        The reading.
    absorber : Absorber
        The absorber (:func:`absorber_of`).
    settings : Settings
        What to change in the reading (:func:`configure`).
    label : str
        The absorber's name in the result and its figure.
    """
    t0 = time.perf_counter()
    s = configure(scenario, settings)
    row = np.array([[absorber.m2, absorber.zeta2, absorber.a1, absorber.a3, absorber.a5]])
    with_absorber = steady_state_batch(s, row)
    alone = steady_state_batch(s, row, has_absorber=False)
    A, A0 = with_absorber.amplitudes[0], alone.amplitudes[0]
    att = attenuation_ratio(A, A0)
    fit = float(np.sum(A * equal_weights(s))) if np.all(np.isfinite(A)) else math.nan
    return ExplorerResult(
        scenario=s, label=label, absorber=absorber, attenuation=att, amplitudes=A,
        amplitudes_alone=A0, fitness=fit, stroke=float(with_absorber.stroke[0]),
        status=Status(int(with_absorber.status[0])).label, seconds=time.perf_counter() - t0)


# -- presentation ---------------------------------------------------------------------------

def _status_text(r: ExplorerResult) -> str:
    return "periodic" if r.periodic else f"NOT periodic ({r.status})"


def format_result(r: ExplorerResult) -> str:
    """A plain-text table of the result: per harmonic, then Eq. (12), stroke and status.

    Parameters
    ----------
    r : ExplorerResult
        From :func:`compute`.
    """
    s, ab = r.scenario, r.absorber
    lines = [f"{r.label}: m2 = {ab.m2:.3f} kg, a1 = {ab.a1:.4g} N/m, a3 = {ab.a3:.4g} N/m^3, "
             f"a5 = {ab.a5:.4g} N/m^5, zeta2 = {ab.zeta2:g}",
             f"reading {s.name!r}: f_rot = {s.f_rot:.3f} Hz, BPF = {s.BPF:.3f} Hz, "
             f"zeta1 = {s.zeta1:g}",
             "harmonic     f (Hz)     F0 (N)   alone (um)    with (um)   attenuation (%)"]
    for k in range(s.f.size):
        mark = "  <- BPF" if k == s.bpf_index else ""
        lines.append(f"{s.harmonics[k]:>5}/rev {s.f[k]:10.2f} {s.F0[k]:10.1f} "
                     f"{r.amplitudes_alone[k] * 1e6:12.4f} {r.amplitudes[k] * 1e6:12.4f} "
                     f"{r.attenuation[k]:14.1f}{mark}")
    lines.append(f"Eq. (12), equal weights: {r.fitness * 1e6:.3f} um; stroke "
                 f"{r.stroke * 1e3:.3f} mm; {_status_text(r)}")
    return "\n".join(lines)


def result_html(r: ExplorerResult) -> str:
    """The headline numbers as HTML (classes ``ndva-*`` for the browser tests).

    Parameters
    ----------
    r : ExplorerResult
        From :func:`compute`.
    """
    ok = "ndva-periodic" if r.periodic else "ndva-not-periodic"
    return (
        f"<div class='ndva-result'>"
        f"<b>{html.escape(r.label)}</b> at {r.scenario.f_rot:.3f} Hz rotor, BPF "
        f"{r.scenario.BPF:.2f} Hz: attenuation at the BPF "
        f"<span class='ndva-bpf-attenuation'>{r.bpf_attenuation:.1f}</span> %, "
        f"Eq. (12) <span class='ndva-fitness'>{r.fitness * 1e6:.3f}</span> µm, stroke "
        f"<span class='ndva-stroke'>{r.stroke * 1e3:.3f}</span> mm, "
        f"<span class='{ok}'>{html.escape(_status_text(r))}</span> "
        f"<span class='ndva-seconds'>(computed in {r.seconds:.2f} s)</span></div>")


def result_figure(r: ExplorerResult) -> Figure:
    """Fig. 7's attenuation bars of the result (a matplotlib Figure; close it after use).

    Parameters
    ----------
    r : ExplorerResult
        From :func:`compute`.
    """
    use_style()
    return attenuation_plot(r.scenario, {f"{r.label}: {_status_text(r)}": r.attenuation})


def _png(fig: Figure) -> bytes:
    import matplotlib.pyplot as plt

    buf = io.BytesIO()
    try:
        fig.savefig(buf, format="png", dpi=_FIGURE_PIXELS / fig.get_figwidth(),
                    metadata={"Software": None})
    finally:
        plt.close(fig)
    return buf.getvalue()


# -- the widgets ----------------------------------------------------------------------------

class Explorer:
    """The live explorer: ipywidgets controls, the result's numbers and Fig. 7's bars.

    Parameters
    ----------
    reading : str
        Stem of a file in ``scenarios_dir`` (default ``"reference"``).
    absorber : str
        One of :func:`absorber_choices`.
    settings : Settings
        Initial settings; None values start from the reading's own.
    typed : mapping, optional
        Initial m2, a1, a3, a5 for :data:`TYPED_IN` (default: the Table 1 NDVA's).
    scenarios_dir, results_dir : str or Path
        Where the readings and the GA designs are.

    Attributes
    ----------
    controls : dict of ipywidgets widgets
        ``reading``, ``rotor_speed_factor``, ``force_scale``, ``F_bpf``, ``F_8rev``,
        ``zeta1``, ``absorber``, ``m2``, ``a1``, ``a3``, ``a5``.
    result : ExplorerResult or None
        The latest result (None after an error).
    error : str
        The latest error message ("" if none).
    widget : ipywidgets.VBox
        Everything, ready to display.
    """

    def __init__(self, reading: str = "reference", absorber: str = TABLE1_NDVA,
                 settings: Settings = Settings(), typed: Mapping[str, float] | None = None,
                 scenarios_dir: str | Path = SCENARIOS_DIR,
                 results_dir: str | Path = RESULTS_DIR) -> None:
        import ipywidgets as W

        self._files = scenario_files(scenarios_dir)
        if reading not in self._files:
            raise ValueError(f"reading: unknown scenario {reading!r}; expected one of "
                             f"{list(self._files)}")
        self._results_dir = results_dir
        choices = absorber_choices(results_dir)
        if absorber not in choices:
            raise ValueError(f"absorber: unknown choice {absorber!r}; expected one of "
                             f"{choices}")
        with warnings.catch_warnings():  # steady states here: no record, no leakage
            warnings.simplefilter("ignore", ScenarioWarning)
            self._scenario = load_scenario(self._files[reading])
        self._busy = False
        self.result: ExplorerResult | None = None
        self.error = ""
        style = {"description_width": "150px"}
        wide = W.Layout(width="420px")

        def number(label: str, value: float, **kw: Any) -> Any:
            return W.BoundedFloatText(value=value, description=label, style=style,
                                      layout=wide, **kw)

        s = self._scenario
        i8 = _index_of_harmonic(s, 2 * s.n_blades)
        c = {
            "reading": W.Dropdown(options=list(self._files), value=reading,
                                  description="reading", style=style, layout=wide),
            "rotor_speed_factor": W.FloatSlider(
                value=settings.rotor_speed_factor, min=0.8, max=1.2, step=0.0025,
                readout_format=".4f", continuous_update=False,
                description="rotor-speed factor", style=style, layout=wide),
            "force_scale": W.FloatLogSlider(
                value=settings.force_scale, base=10, min=-1, max=1, step=0.02,
                readout_format=".3g", continuous_update=False, description="force scale",
                style=style, layout=wide),
            "F_bpf": number("F0 at BPF (N)", settings.F_bpf if settings.F_bpf is not None
                            else float(s.F0[s.bpf_index]), min=0.0, max=1e7, step=10.0),
            "F_8rev": number(f"F0 at {2 * s.n_blades}/rev (N)", settings.F_8rev
                             if settings.F_8rev is not None
                             else float(s.F0[i8]) if i8 is not None else 0.0,
                             min=0.0, max=1e7, step=10.0),
            "zeta1": number("ζ1 (primary)", settings.zeta1 if settings.zeta1 is not None
                            else s.zeta1, min=0.0, max=0.99, step=0.001),
            "absorber": W.Dropdown(options=choices, value=absorber, description="absorber",
                                   style=style, layout=wide),
        }
        start = dict(typed) if typed is not None else dict(
            zip(("m2", "a1", "a3", "a5"), _design(table1_absorber(s)), strict=True))
        for key, unit in (("m2", "kg"), ("a1", "N/m"), ("a3", "N/m³"), ("a5", "N/m⁵")):
            c[key] = W.FloatText(value=start[key], description=f"{key} ({unit})",
                                 style=style, layout=wide)
        for key, widget in c.items():
            widget.add_class(f"ndva-{key.replace('_', '-')}")
        self.controls = c
        self._status = W.HTML()
        self._status.add_class("ndva-status")
        # The figure at its own size: stretched to the page it would blur.
        self._image = W.Image(format="png", layout=W.Layout(
            width=f"{_FIGURE_PIXELS}px", max_width="100%", height="auto"))
        self._image.add_class("ndva-figure")
        left = W.VBox([c[k] for k in ("reading", "rotor_speed_factor", "force_scale",
                                      "F_bpf", "F_8rev", "zeta1")])
        right = W.VBox([c[k] for k in ("absorber", "m2", "a1", "a3", "a5")])
        self.widget = W.VBox([W.HBox([left, right]), self._status, self._image])
        self.widget.add_class("ndva-explorer")
        c["reading"].observe(self._on_reading, names="value")
        c["absorber"].observe(self._on_absorber, names="value")
        for key in ("rotor_speed_factor", "force_scale", "F_bpf", "F_8rev", "zeta1",
                    "m2", "a1", "a3", "a5"):
            c[key].observe(self._on_change, names="value")
        self._show_design()
        self.update()

    # What a reader sees of the object in a notebook's text output: the widget's own
    # repr would list every trait of every child, images included.
    def _repr_mimebundle_(self, **kwargs: Any) -> dict[str, Any]:
        bundle = self.widget._repr_mimebundle_(**kwargs)
        bundle["text/plain"] = "NDVA explorer (live in JupyterLab or with make explore)"
        return bundle

    def settings(self) -> Settings:
        """The settings the controls show now."""
        c = self.controls
        return Settings(rotor_speed_factor=c["rotor_speed_factor"].value,
                        force_scale=c["force_scale"].value, F_bpf=c["F_bpf"].value,
                        F_8rev=c["F_8rev"].value if not c["F_8rev"].disabled else None,
                        zeta1=c["zeta1"].value)

    def update(self) -> ExplorerResult | None:
        """Recompute from the controls and redraw; an error is shown, not raised."""
        c = self.controls
        try:
            typed = {k: c[k].value for k in ("m2", "a1", "a3", "a5")}
            ab = absorber_of(c["absorber"].value, self._scenario, typed, self._results_dir)
            r = compute(self._scenario, ab, self.settings(), c["absorber"].value)
        except (ScenarioError, ValueError) as exc:
            self.result, self.error = None, str(exc)
            self._status.value = (f"<div class='ndva-error' style='color:#b00'>Cannot compute: "
                                  f"{html.escape(str(exc))}</div>")
            return None
        self.result, self.error = r, ""
        self._image.value = _png(result_figure(r))
        self._status.value = result_html(r)
        return r

    def _show_design(self) -> None:
        """Fill m2..a5 with the chosen absorber's values; editable only when typed in."""
        c = self.controls
        typed = c["absorber"].value == TYPED_IN
        if not typed:
            ab = absorber_of(c["absorber"].value, self._scenario, None, self._results_dir)
            self._busy = True
            try:
                for key, v in zip(("m2", "a1", "a3", "a5"), _design(ab), strict=True):
                    c[key].value = v
            finally:
                self._busy = False
        for key in ("m2", "a1", "a3", "a5"):
            c[key].disabled = not typed
        c["F_8rev"].disabled = _index_of_harmonic(
            self._scenario, 2 * self._scenario.n_blades) is None

    def _on_change(self, change: Mapping[str, Any]) -> None:
        if not self._busy:
            self.update()

    def _on_absorber(self, change: Mapping[str, Any]) -> None:
        self._show_design()
        self.update()

    def _on_reading(self, change: Mapping[str, Any]) -> None:
        """A new reading brings its own forces and ζ1; speed and scale are kept."""
        c = self.controls
        with warnings.catch_warnings():  # steady states here: no record, no leakage
            warnings.simplefilter("ignore", ScenarioWarning)
            self._scenario = s = load_scenario(self._files[change["new"]])
        i8 = _index_of_harmonic(s, 2 * s.n_blades)
        self._busy = True
        try:
            c["F_bpf"].value = float(s.F0[s.bpf_index])
            c["F_8rev"].value = float(s.F0[i8]) if i8 is not None else 0.0
            c["F_8rev"].description = f"F0 at {2 * s.n_blades}/rev (N)"
            c["zeta1"].value = s.zeta1
        finally:
            self._busy = False
        self._show_design()
        self.update()


def _design(ab: Absorber) -> tuple[float, float, float, float]:
    return (ab.m2, ab.a1, ab.a3, ab.a5)
