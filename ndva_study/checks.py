"""Argument checks shared across the package: whole counts and grids of positive values.

Each raises a :class:`ValueError` that names the argument, the value given and what was
expected.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["check_count", "positive_grid"]


def positive_grid(values: ArrayLike | None, name: str, default: NDArray) -> NDArray:
    """Sorted, deduplicated finite positive values (``default`` for None).

    Parameters
    ----------
    values : array_like or None
        The grid as given.
    name : str
        The argument's name, for the error message.
    default : ndarray
        The grid when ``values`` is None.

    Raises
    ------
    ValueError
        Naming ``name`` for an empty, non-numeric, non-finite or non-positive grid.
    """
    v = default if values is None else values
    try:
        arr = np.asarray(v, dtype=float).ravel()
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected positive numbers, got {v!r}") from None
    if arr.size == 0:
        raise ValueError(f"{name}: expected at least one value, got an empty sequence")
    if not np.all(np.isfinite(arr)) or np.any(arr <= 0):
        raise ValueError(f"{name}: expected finite positive values, got {arr.tolist()!r}")
    return np.unique(arr)


def check_count(value: Any, name: str, minimum: int = 1) -> int:
    """``value`` as an int when it is a whole number of at least ``minimum``.

    Parameters
    ----------
    value : int
        The count as given (a bool is refused).
    name : str
        The argument's name, for the error message.
    minimum : int
        The smallest allowed count.

    Raises
    ------
    ValueError
        Naming ``name`` for anything else.
    """
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < minimum:
        what = {0: "a non-negative whole number", 1: "a positive whole number"}.get(
            minimum, f"a whole number >= {minimum}")
        raise ValueError(f"{name}: expected {what}, got {value!r}")
    return int(value)
