"""The live explorer's page: ipywidgets controls around the steady state, for Voilà.

:class:`Explorer` lays out a control per setting and per typed field
(:data:`ndva_study.explorer.FIELDS`), each typed field with its message beside it; it
recomputes on every change and shows the headline numbers and Fig. 7's bars (an SVG the
browser draws). Its first steady state runs in a thread, so the controls show at once and
the status line says while numba compiles.
"""

from __future__ import annotations

import html
import threading
import time
import warnings
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from numba.core import event as numba_event

from ..errors import ScenarioError, ScenarioWarning
from ..paper import table1_absorber
from ..scenario import Scenario, load_scenario
from .chart import attenuation_svg
from .choices import (
    RESULTS_DIR,
    SCENARIOS_DIR,
    TABLE1_NDVA,
    TYPED_IN,
    absorber_choices,
    absorber_of,
    scenario_files,
)
from .evaluation import ExplorerResult, Settings, compute, reading_values, twice_bpf_index
from .fields import (
    ABSORBER_KEYS,
    FIELDS,
    READING_KEYS,
    FieldCheck,
    check_field,
    format_number,
    spring_faults,
)
from .text import failure_message, result_html

__all__ = ["Explorer"]


# -- numba's compilation, as the page reports it --------------------------------------------

class _CompileCounter(numba_event.Listener):
    """Counts the functions numba finishes compiling (its ``numba:compile`` events)."""

    def __init__(self) -> None:
        self.count = 0

    def on_start(self, event: numba_event.Event) -> None:
        pass

    def on_end(self, event: numba_event.Event) -> None:
        self.count += 1


_COMPILED = _CompileCounter()
numba_event.register("numba:compile", _COMPILED)


# -- the widgets ----------------------------------------------------------------------------

_ERROR_STYLE = "color:#b00"
_AS_READ = Settings()   # the reading's own values: nothing changed


def _load(path: Path) -> Scenario:
    with warnings.catch_warnings():  # steady states here: no record, no leakage
        warnings.simplefilter("ignore", ScenarioWarning)
        return load_scenario(path)


class Explorer:
    """The live explorer: ipywidgets controls, the result's numbers and Fig. 7's bars.

    The first steady state runs in a thread of its own: the controls show at once, and
    the status line counts the seconds (and the functions numba compiles) until it is
    there. A change made meanwhile is computed as soon as the first one is done.

    Parameters
    ----------
    reading : str
        Stem of a file in ``scenarios_dir`` (default ``"reference"``).
    absorber : str
        One of :func:`ndva_study.explorer.absorber_choices`.
    settings : Settings
        Initial settings; None values start from the reading's own.
    typed : mapping, optional
        Initial m2, a1, a3, a5 for :data:`ndva_study.explorer.TYPED_IN` (default: the
        Table 1 NDVA's).
    scenarios_dir, results_dir : str or Path
        Where the readings and the GA designs are.

    Attributes
    ----------
    controls : dict of ipywidgets widgets
        ``reading``, ``rotor_speed_factor``, ``force_scale``, ``F_bpf``, ``F_8rev``,
        ``zeta1``, ``absorber``, ``m2``, ``a1``, ``a3``, ``a5``; the typed ones are text
        fields (:data:`ndva_study.explorer.FIELDS`), each with its message beside it.
    result : ExplorerResult or None
        The latest result (None while the first one runs, and when the fields hold no
        computable absorber or settings); one without a steady state is kept.
    error : str
        Why there is no result ("" if there is one): the fields' messages, or
        :func:`ndva_study.explorer.failure_message`.
    field_messages : dict of str to str
        What each typed field says beside it now ("" for an allowed value).
    widget : ipywidgets.VBox
        Everything, ready to display.
    """

    def __init__(self, reading: str = "reference", absorber: str = TABLE1_NDVA,
                 settings: Settings = _AS_READ, typed: Mapping[str, float] | None = None,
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
        self._scenario = s = _load(self._files[reading])
        self._busy = False
        self._ready = threading.Event()
        self._flags = threading.Lock()
        self._pending = False
        self.result: ExplorerResult | None = None
        self.error = ""
        self.field_messages: dict[str, str] = {}
        style = {"description_width": "150px"}
        wide = W.Layout(width="420px")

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
            "absorber": W.Dropdown(options=choices, value=absorber, description="absorber",
                                   style=style, layout=wide),
        }
        self._messages: dict[str, Any] = {}
        for key, field in FIELDS.items():
            # Text, not FloatText: a number widget puts the old value back on "abc" and
            # clamps a bounded one, silently; here every text is checked and answered.
            c[key] = W.Text(description=field.description(s.system.n_blades), style=style,
                            layout=wide, continuous_update=False)
            self._messages[key] = W.HTML(layout=W.Layout(width="340px"))
            self._messages[key].add_class(f"ndva-message-{key.replace('_', '-')}")
        for key, widget in c.items():
            widget.add_class(f"ndva-{key.replace('_', '-')}")
        self.controls = c
        own = reading_values(s)
        for key in READING_KEYS:
            value = getattr(settings, key)
            self._set_field(key, own[key] if value is None else value)
        start = dict(typed) if typed is not None else dict(
            zip(ABSORBER_KEYS, table1_absorber(s).design_row, strict=True))
        for key in ABSORBER_KEYS:
            self._set_field(key, start[key])
        self._status = W.HTML()
        self._status.add_class("ndva-status")
        self._figure = W.HTML(layout=W.Layout(display="none"))
        self._figure.add_class("ndva-figure")

        def row(key: str) -> Any:
            return W.HBox([c[key], self._messages[key]]) if key in self._messages else c[key]

        left = W.VBox([row(k) for k in ("reading", "rotor_speed_factor", "force_scale",
                                        *READING_KEYS)])
        right = W.VBox([row(k) for k in ("absorber", *ABSORBER_KEYS)])
        self.widget = W.VBox([left, right, self._status, self._figure])
        self.widget.add_class("ndva-explorer")
        c["reading"].observe(self._on_reading, names="value")
        c["absorber"].observe(self._on_absorber, names="value")
        for key in ("rotor_speed_factor", "force_scale", *FIELDS):
            c[key].observe(self._on_change, names="value")
        self._show_design()
        self._status.value = "<div class='ndva-compiling'>Computing the first steady state…</div>"
        threading.Thread(target=self._first, name="ndva-explorer-first", daemon=True).start()

    # What a reader sees of the object in a notebook's text output: the widget's own
    # repr would list every trait of every child, images included.
    def _repr_mimebundle_(self, **kwargs: Any) -> dict[str, Any]:
        bundle = self.widget._repr_mimebundle_(**kwargs)
        bundle["text/plain"] = "NDVA explorer (live in JupyterLab or with make explore)"
        return bundle

    def wait(self, timeout: float | None = None) -> ExplorerResult | None:
        """Wait for the first steady state (and any change made meanwhile); the result.

        Parameters
        ----------
        timeout : float, optional
            Seconds to wait at most (default: as long as it takes).

        Raises
        ------
        TimeoutError
            If the first steady state is not there within ``timeout``.
        """
        if not self._ready.wait(timeout):
            raise TimeoutError(f"explorer: the first steady state took more than {timeout} s")
        return self.result

    def checks(self) -> dict[str, FieldCheck]:
        """Each typed field's :class:`~ndva_study.explorer.FieldCheck` as it reads now.

        Eq. (8) included: with an absorber typed in, a spring that breaks it marks the
        coefficient at fault (:func:`~ndva_study.explorer.spring_faults`).
        """
        c = self.controls
        out = {k: check_field(f, c[k].value) for k, f in FIELDS.items()}
        for k in READING_KEYS:
            if c[k].disabled:  # the reading has no excitation there: nothing to check
                out[k] = FieldCheck(None)
        if c["absorber"].value == TYPED_IN and all(out[k].ok for k in ("a1", "a3", "a5")):
            for k, msg in spring_faults(out["a1"].value, out["a3"].value,
                                        out["a5"].value).items():
                out[k] = FieldCheck(None, msg)
        return out

    def settings(self) -> Settings:
        """The settings the controls show now.

        Raises
        ------
        ValueError
            If a field of the settings holds no allowed value (the message says which).
        """
        c, checks = self.controls, self.checks()
        active = self._active(typed=False)
        for key in active:
            if not checks[key].ok:
                raise ValueError(f"{key}: {checks[key].message}")
        return Settings(rotor_speed_factor=c["rotor_speed_factor"].value,
                        force_scale=c["force_scale"].value,
                        **{k: checks[k].value if k in active else None
                           for k in READING_KEYS})

    def update(self) -> ExplorerResult | None:
        """Recompute from the controls and redraw; what is wrong is shown, not raised.

        While the first steady state runs, the change is noted and computed after it.
        """
        with self._flags:
            if not self._ready.is_set():
                self._pending = True
                return None
        return self._refresh()

    def _active(self, typed: bool = True) -> list[str]:
        """The typed fields the computation reads now, in the page's order.

        The settings' fields the reading has (no ``F_8rev`` without excitation at twice the
        BPF), and, with ``typed`` and an absorber typed in, the absorber's.
        """
        c = self.controls
        keys = [k for k in READING_KEYS if not c[k].disabled]
        if typed and c["absorber"].value == TYPED_IN:
            keys += ABSORBER_KEYS
        return keys

    def _first(self) -> None:
        """The first steady state (numba may compile: 10–35 s), off the kernel's thread."""
        t0, done = time.perf_counter(), threading.Event()
        compiled = _COMPILED.count

        def tick() -> None:
            while not done.wait(0.5):
                n = _COMPILED.count - compiled
                if n:
                    self._status.value = (
                        f"<div class='ndva-compiling'>Compiling the fast path (numba, "
                        f"first use in this process): {time.perf_counter() - t0:.0f} s, "
                        f"{n} functions compiled so far. Without numba's cache (a fresh "
                        f"clone) this takes 10–35 s, once.</div>")

        threading.Thread(target=tick, name="ndva-explorer-tick", daemon=True).start()
        try:
            while True:
                self._refresh()
                with self._flags:
                    if not self._pending:
                        self._ready.set()
                        return
                    self._pending = False
        finally:
            done.set()
            self._ready.set()

    def _refresh(self) -> ExplorerResult | None:
        c, checks = self.controls, self.checks()
        bad = [k for k in self._active() if not checks[k].ok]
        if bad:  # the bars go first: they would show a result these values do not have
            self._no_result("; ".join(f"{k}: {checks[k].message}" for k in bad),
                            "Nothing computed: correct the fields marked in red ("
                            + ", ".join(bad) + ").")
        self.field_messages = {k: check.message for k, check in checks.items()}
        for key, check in checks.items():
            self._messages[key].value = (
                f"<span class='ndva-field-error' style='{_ERROR_STYLE}'>"
                f"{html.escape(check.message)}</span>" if check.message else "")
        if bad:
            return None
        try:
            typed = {k: checks[k].value for k in ABSORBER_KEYS}
            ab = absorber_of(c["absorber"].value, self._scenario, typed, self._results_dir)
            r = compute(self._scenario, ab, self.settings(), c["absorber"].value)
        except (ScenarioError, ValueError) as exc:
            return self._no_result(str(exc), f"Cannot compute: {exc}")
        if not r.periodic:
            self._no_result(failure_message(r), "")
            self.result = r
            self._status.value = result_html(r)
            return r
        self.result, self.error = r, ""
        self._figure.value = attenuation_svg(r)
        self._figure.layout.display = ""
        self._status.value = result_html(r)
        return r

    def _no_result(self, error: str, shown: str) -> None:
        """No figure: the old one would show a result these values do not have."""
        self.result, self.error = None, error
        self._figure.layout.display = "none"
        if shown:
            self._status.value = (f"<div class='ndva-error' style='{_ERROR_STYLE}'>"
                                  f"{html.escape(shown)}</div>")
        return None

    def _set_field(self, key: str, value: float) -> None:
        """Show ``value`` in a field to 4 significant figures, without recomputing."""
        busy, self._busy = self._busy, True
        try:
            self.controls[key].value = format_number(value)
        finally:
            self._busy = busy

    def _show_design(self) -> None:
        """Fill m2..a5 with the chosen absorber's values; editable only when typed in."""
        c = self.controls
        typed = c["absorber"].value == TYPED_IN
        if not typed:
            ab = absorber_of(c["absorber"].value, self._scenario, None, self._results_dir)
            for key, v in zip(ABSORBER_KEYS, ab.design_row, strict=True):
                self._set_field(key, v)
        for key in ABSORBER_KEYS:
            c[key].disabled = not typed
        c["F_8rev"].disabled = twice_bpf_index(self._scenario) is None

    def _on_change(self, change: Mapping[str, Any]) -> None:
        if not self._busy:
            self.update()

    def _on_absorber(self, change: Mapping[str, Any]) -> None:
        self._show_design()
        self.update()

    def _on_reading(self, change: Mapping[str, Any]) -> None:
        """A new reading brings its own forces and ζ1; speed and scale are kept."""
        self._scenario = s = _load(self._files[change["new"]])
        for key, value in reading_values(s).items():
            self._set_field(key, value)
        for key, field in FIELDS.items():
            self.controls[key].description = field.description(s.system.n_blades)
        self._show_design()
        self.update()
