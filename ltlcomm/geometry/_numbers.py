"""Array validation and the two number modes (float64 and exact ``Fraction``).

Every public constructor and method of the geometry layer funnels its array arguments
through :func:`as_matrix` / :func:`as_vector`, so a bad argument fails early, with the
argument's name and shape in the message. Exact arrays are numpy ``object`` arrays whose
entries are :class:`fractions.Fraction`; a float converts to the Fraction of its exact
binary value, so no information is lost.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from fractions import Fraction
from numbers import Rational
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ltlcomm.errors import DimensionError, GeometryError, NonFiniteError

#: Numbers as the geometry layer takes them: a scalar, a vector or a matrix of ints, floats
#: or :class:`~fractions.Fraction` (nested sequences or numpy arrays; object arrays hold
#: Fractions in exact mode). Every public function converts them once, at the boundary.
NumberArray = ArrayLike | Fraction | Sequence[Fraction] | Sequence[Sequence[Fraction]] | np.ndarray

__all__ = [
    "as_matrix",
    "as_vector",
    "exact_det",
    "exact_solve",
    "fraction_array",
    "to_float",
]


def _to_fraction(value: Any, name: str) -> Fraction:
    if isinstance(value, Fraction):
        return value
    if isinstance(value, bool | np.bool_):
        return Fraction(int(value))
    if isinstance(value, int | np.integer | Rational):
        return Fraction(int(value)) if isinstance(value, np.integer) else Fraction(value)
    if isinstance(value, str):
        try:
            return Fraction(value)
        except ValueError:
            raise GeometryError(f"{name}: cannot read {value!r} as a number") from None
    try:
        f = float(value)
    except (TypeError, ValueError):
        raise GeometryError(f"{name}: cannot read {value!r} as a number") from None
    if not math.isfinite(f):
        raise NonFiniteError(f"{name} contains {f}; only finite numbers are allowed")
    return Fraction(f)


def fraction_array(values: Any, name: str = "array") -> np.ndarray:
    """Return ``values`` as an object array of :class:`~fractions.Fraction` (exact copy).

    Examples
    --------
    >>> fraction_array([0.5, "1/3", 2]).tolist()
    [Fraction(1, 2), Fraction(1, 3), Fraction(2, 1)]
    """
    if isinstance(values, np.ndarray) and values.dtype != object:
        if values.dtype.kind == "f" and not np.all(np.isfinite(values)):
            raise NonFiniteError(f"{name} contains NaN or infinity; only finite numbers allowed")
        arr = values
    else:
        arr = np.asarray(values, dtype=object)
    out = np.empty(arr.shape, dtype=object)
    flat_in = arr.reshape(-1)
    flat_out = out.reshape(-1)
    for i in range(flat_in.size):
        flat_out[i] = _to_fraction(flat_in[i], name)
    return out


def to_float(values: np.ndarray) -> np.ndarray:
    """Float64 copy of a float or Fraction array."""
    return np.asarray(values, dtype=float)


def _convert(values: Any, name: str, exact: bool) -> np.ndarray:
    if exact:
        return fraction_array(values, name)
    try:
        if isinstance(values, np.ndarray) and values.dtype == object:
            arr = np.array([float(v) for v in values.reshape(-1)], dtype=float).reshape(
                values.shape
            )
        else:
            arr = np.array(values, dtype=float)
    except (TypeError, ValueError) as exc:
        try:  # rationals written as strings, "21/10"
            arr = to_float(fraction_array(values, name))
        except (GeometryError, TypeError, ValueError):
            raise GeometryError(f"{name}: cannot read as an array of numbers ({exc})") from None
    if not np.all(np.isfinite(arr)):
        raise NonFiniteError(f"{name} contains NaN or infinity; only finite numbers are allowed")
    return arr


def as_matrix(
    values: Any,
    name: str,
    *,
    exact: bool = False,
    cols: int | None = None,
    rows: int | None = None,
) -> np.ndarray:
    """Validate a 2-D array (optionally with a given number of rows/columns).

    An empty list with ``cols`` given becomes a ``(0, cols)`` array.

    Raises
    ------
    DimensionError
        If the array is not 2-D or has the wrong number of rows or columns.
    NonFiniteError
        If it contains NaN or infinity.
    """
    if cols is not None and _is_empty_sequence(values):
        return np.zeros((0, cols), dtype=object if exact else float)
    arr = _convert(values, name, exact)
    if arr.ndim != 2:
        raise DimensionError(f"{name} must be a 2-D array, got shape {arr.shape}")
    if cols is not None and arr.shape[1] != cols:
        raise DimensionError(f"{name} must have {cols} columns, got shape {arr.shape}")
    if rows is not None and arr.shape[0] != rows:
        raise DimensionError(f"{name} must have {rows} rows, got shape {arr.shape}")
    return arr


def as_vector(
    values: Any, name: str, *, exact: bool = False, size: int | None = None
) -> np.ndarray:
    """Validate a 1-D array (optionally of a given length).

    Raises
    ------
    DimensionError
        If the array is not 1-D or has the wrong length.
    NonFiniteError
        If it contains NaN or infinity.
    """
    if size == 0 and _is_empty_sequence(values):
        return np.zeros(0, dtype=object if exact else float)
    arr = _convert(values, name, exact)
    if arr.ndim != 1:
        raise DimensionError(f"{name} must be a 1-D array, got shape {arr.shape}")
    if size is not None and arr.shape[0] != size:
        raise DimensionError(f"{name} must have length {size}, got shape {arr.shape}")
    return arr


def _is_empty_sequence(values: Any) -> bool:
    try:
        return len(values) == 0
    except TypeError:
        return False


def exact_solve(M: np.ndarray, B: np.ndarray) -> np.ndarray | None:
    """Solve ``M X = B`` exactly (Fractions) by Gaussian elimination; None if M is singular.

    Examples
    --------
    >>> M = fraction_array([[2, 0], [0, 4]])
    >>> exact_solve(M, fraction_array([[1], [1]])).ravel().tolist()
    [Fraction(1, 2), Fraction(1, 4)]
    """
    n = M.shape[0]
    if M.shape != (n, n):
        raise DimensionError(f"exact_solve needs a square matrix, got shape {M.shape}")
    vector = B.ndim == 1
    aug = np.concatenate([fraction_array(M), fraction_array(B).reshape(n, -1)], axis=1)
    for col in range(n):
        pivot = next((r for r in range(col, n) if aug[r, col] != 0), None)
        if pivot is None:
            return None
        if pivot != col:
            aug[[col, pivot]] = aug[[pivot, col]]
        aug[col] = aug[col] / aug[col, col]
        for r in range(n):
            if r != col and aug[r, col] != 0:
                aug[r] = aug[r] - aug[r, col] * aug[col]
    out = aug[:, n:]
    return out.reshape(-1) if vector else out


def exact_det(M: np.ndarray) -> Fraction:
    """Exact determinant of a square Fraction matrix (Gaussian elimination).

    Examples
    --------
    >>> exact_det(fraction_array([[1, 2], [3, 4]]))
    Fraction(-2, 1)
    """
    a = fraction_array(M)
    n = a.shape[0]
    det = Fraction(1)
    for col in range(n):
        pivot = next((r for r in range(col, n) if a[r, col] != 0), None)
        if pivot is None:
            return Fraction(0)
        if pivot != col:
            a[[col, pivot]] = a[[pivot, col]]
            det = -det
        det *= a[col, col]
        for r in range(col + 1, n):
            if a[r, col] != 0:
                a[r] = a[r] - (a[r, col] / a[col, col]) * a[col]
    return det
