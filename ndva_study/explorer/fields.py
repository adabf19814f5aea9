"""The numbers a reader types into the explorer, and what each may be.

One table, :data:`FIELDS`, gives every typed field: its name, symbol, unit, the interval
of its values, its label on the page and whether it changes the reading or is the typed-in
absorber. :func:`check_field` reads a typed text against it and :func:`spring_faults`
checks a typed spring against Eq. (8), each saying in words what is wrong; nothing is
clamped. :func:`format_number` shows a value as the fields do, to 4 significant figures.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

from ..checks import check_choice
from ..model import k_eff_minimum

__all__ = [
    "ABSORBER_KEYS",
    "FIELDS",
    "READING_KEYS",
    "Field",
    "FieldCheck",
    "FieldPart",
    "check_field",
    "format_number",
    "spring_faults",
]

#: What a typed field sets: a value of the reading (:class:`ndva_study.explorer.Settings`),
#: or a coefficient of the typed-in absorber.
FieldPart = Literal["reading", "absorber"]


def format_number(value: float) -> str:
    """``value`` to 4 significant figures, as the fields show it: ``-3.91e10``, ``0.005``.

    Parameters
    ----------
    value : float
    """
    text = f"{value:.4g}"
    mantissa, e, exponent = text.partition("e")
    if not e:
        return text
    return f"{mantissa}e{int(exponent)}"


@dataclass(frozen=True)
class Field:
    """A number the reader types in, and the values it may take.

    Parameters
    ----------
    key : str
        The control's name (``"zeta1"``, ``"m2"``, ...).
    symbol : str
        How messages name it (``"ζ1"``).
    unit : str
        Its unit ("" for a ratio).
    label : str
        Its label on the page; ``{twice_bpf}`` stands for the harmonic order of twice the
        BPF (see :meth:`description`).
    part : {"reading", "absorber"}
        What it sets (:data:`FieldPart`).
    low, high : float
        The interval of allowed values.
    low_open, high_open : bool
        Whether ``low`` (``high``) itself is excluded.
    """

    key: str
    symbol: str
    unit: str
    label: str
    part: FieldPart
    low: float = -math.inf
    high: float = math.inf
    low_open: bool = False
    high_open: bool = False

    def __post_init__(self) -> None:
        check_choice(self.part, f"{self.key}.part", FieldPart)

    @property
    def interval(self) -> str:
        """The allowed values in words: ``"0 ≤ ζ1 < 1"``, ``"m2 > 0 kg"``."""
        unit = f" {self.unit}" if self.unit else ""
        lo = "" if self.low == -math.inf else \
            f"{format_number(self.low)} {'<' if self.low_open else '≤'} "
        hi = "" if self.high == math.inf else \
            f" {'<' if self.high_open else '≤'} {format_number(self.high)}"
        if lo and not hi:  # "m2 > 0 kg" reads better than "0 < m2 kg"
            return f"{self.symbol} {'>' if self.low_open else '≥'} {format_number(self.low)}{unit}"
        return f"{lo}{self.symbol}{hi}{unit}" if (lo or hi) else f"any finite {self.symbol}"

    def allows(self, value: float) -> bool:
        """Whether ``value`` lies in the interval.

        Parameters
        ----------
        value : float
            A finite number, in the field's unit.
        """
        above = value > self.low if self.low_open else value >= self.low
        below = value < self.high if self.high_open else value <= self.high
        return above and below

    def description(self, n_blades: int) -> str:
        """The field's label on the page of a reading with ``n_blades`` blades.

        Parameters
        ----------
        n_blades : int
            Blade count of the reading: twice the BPF is the ``2 n_blades``/rev harmonic.
        """
        return self.label.format(twice_bpf=2 * n_blades)


#: Every typed field of the explorer, in the page's order. The forces stop at 10 MN: far
#: beyond any rotor, and where the fast path's fixed step stops resolving the stiffest
#: absorbers anyway. The absorber's fields are its design row (m2, a1, a3, a5).
FIELDS: dict[str, Field] = {f.key: f for f in (
    #     key       symbol unit     label                        part        low  high
    Field("F_bpf",  "F0",  "N",    "F0 at BPF (N)",             "reading",  0.0, 1e7),
    Field("F_8rev", "F0",  "N",    "F0 at {twice_bpf}/rev (N)", "reading",  0.0, 1e7),
    Field("zeta1",  "ζ1",  "",     "ζ1 (primary)",              "reading",  0.0, 1.0,
          high_open=True),
    Field("m2",     "m2",  "kg",   "m2 (kg)",                   "absorber", 0.0, low_open=True),
    Field("a1",     "a1",  "N/m",  "a1 (N/m)",                  "absorber", 0.0, low_open=True),
    Field("a3",     "a3",  "N/m³", "a3 (N/m³)",                 "absorber"),
    Field("a5",     "a5",  "N/m⁵", "a5 (N/m⁵)",                 "absorber"),
)}

#: The fields that change the reading: the names of :class:`ndva_study.explorer.Settings`.
READING_KEYS: tuple[str, ...] = tuple(k for k, f in FIELDS.items() if f.part == "reading")
#: The typed-in absorber's fields, in the order of its design row (m2, a1, a3, a5).
ABSORBER_KEYS: tuple[str, ...] = tuple(k for k, f in FIELDS.items() if f.part == "absorber")


@dataclass(frozen=True)
class FieldCheck:
    """What :func:`check_field` found: the value, or why there is none.

    Attributes
    ----------
    value : float or None
        The number typed, None when it is not an allowed one.
    message : str
        Why not ("" when the value is allowed).
    """

    value: float | None
    message: str = ""

    @property
    def ok(self) -> bool:
        """Whether the text gave an allowed value."""
        return self.value is not None


def check_field(field: Field, text: str) -> FieldCheck:
    """The value typed in ``text`` for ``field``, or the reason it is refused.

    Nothing is clamped: a value outside the field's interval is refused with the interval,
    and so is text that is no finite number (``abc``, ``nan``, ``inf``). A Unicode minus
    (``−``) reads as ``-``.

    Parameters
    ----------
    field : Field
        One of :data:`FIELDS`.
    text : str
        What the reader typed.
    """
    shown = str(text).strip()
    try:
        value = float(shown.replace("−", "-").replace(" ", ""))
    except ValueError:
        return FieldCheck(None, f"{shown!r} is not a number; expected {field.interval}"
                          if shown else f"empty; expected {field.interval}")
    if not math.isfinite(value):
        return FieldCheck(None, f"{shown!r} is not a finite number; expected "
                                f"{field.interval}")
    if not field.allows(value):
        return FieldCheck(None, f"{format_number(value)} is out of range; expected "
                                f"{field.interval}")
    return FieldCheck(value)


def spring_faults(a1: float, a3: float, a5: float) -> dict[str, str]:
    """Why the spring ``a1, a3, a5`` breaks Eq. (8), by the coefficient at fault.

    ``k_eff = a1 + 3 a3 x² + 5 a5 x⁴`` must stay positive at every stroke. A negative
    ``a5`` makes it negative at large strokes whatever ``a1`` and ``a3`` are: ``a5`` is at
    fault. Otherwise a softening ``a3 < 0`` needs ``9 a3² < 20 a1 a5``: ``a3`` is at fault,
    and the message gives the softest ``a3`` that ``a1`` and ``a5`` allow.

    Parameters
    ----------
    a1, a3, a5 : float
        Spring coefficients of Eq. (5) (N/m, N/m³, N/m⁵); ``a1 > 0``.

    Returns
    -------
    dict of str to str
        Empty for a spring that keeps ``k_eff > 0``; else ``{"a3": ...}`` or ``{"a5": ...}``.
    """
    if a5 < 0.0:
        return {"a5": f"a5 = {format_number(a5)} < 0 makes k_eff = a1 + 3 a3 x² + 5 a5 x⁴ "
                      f"(Eq. (8)) negative at large strokes; expected a5 ≥ 0"}
    if k_eff_minimum(a1, a3, a5) > 0.0:
        return {}
    bound = -math.sqrt(20.0 * a1 * a5 / 9.0)
    need = (f"a3 > {format_number(bound)} N/m³ with these a1 and a5" if a5 > 0.0
            else "a3 ≥ 0 with a5 = 0, or a5 > 0 to stop the softening")
    return {"a3": f"a3 = {format_number(a3)} softens the spring until k_eff (Eq. (8)) "
                  f"reaches zero: 9 a3² ≥ 20 a1 a5; expected {need}"}
