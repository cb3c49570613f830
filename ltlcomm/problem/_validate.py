"""Small validators of the problem file's values: each raises a
:class:`~ltlcomm.errors.ProblemError` whose message starts with the key path."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ltlcomm.errors import ProblemError

FloatArray = NDArray[np.float64]


def err(path: str, message: str) -> ProblemError:
    return ProblemError(f"{path}: {message}", path=path)


def join(path: str, key: str | int) -> str:
    if isinstance(key, int):
        return f"{path}[{key}]"
    return f"{path}.{key}" if path else key


def describe(value: Any) -> str:
    text = repr(value)
    if len(text) > 60:
        text = text[:57] + "..."
    return f"{type(value).__name__} {text}"


def table(
    value: Any, path: str, *, required: Sequence[str] = (), optional: Sequence[str] = ()
) -> dict[str, Any]:
    if not isinstance(value, Mapping):
        raise err(path, f"expected a table, got {describe(value)}")
    allowed = [*required, *optional]
    for key in value:
        if key not in allowed:
            raise err(join(path, key), f"unknown key; expected one of {', '.join(allowed)}")
    for key in required:
        if key not in value:
            raise err(join(path, key), "missing required key")
    return dict(value)


def is_number(v: Any) -> bool:
    return isinstance(v, int | float) and not isinstance(v, bool)


def number(value: Any, path: str, *, positive: bool = False, nonneg: bool = False) -> float:
    if not is_number(value) or not math.isfinite(value):
        raise err(path, f"expected a finite number, got {describe(value)}")
    if positive and value <= 0:
        raise err(path, f"expected a positive number, got {value!r}")
    if nonneg and value < 0:
        raise err(path, f"expected a number >= 0, got {value!r}")
    return float(value)


def integer(value: Any, path: str, *, minimum: int | None = None) -> int:
    if not isinstance(value, int) or isinstance(value, bool):
        raise err(path, f"expected an integer, got {describe(value)}")
    if minimum is not None and value < minimum:
        raise err(path, f"expected an integer >= {minimum}, got {value}")
    return int(value)


def string(value: Any, path: str, *, choices: Sequence[str] | None = None) -> str:
    if not isinstance(value, str):
        raise err(path, f"expected a string, got {describe(value)}")
    if choices is not None and value not in choices:
        options = ", ".join(f'"{c}"' for c in choices)
        raise err(path, f"expected one of {options}, got {value!r}")
    return value


def vector(value: Any, path: str, *, length: int | None = None) -> FloatArray:
    if not isinstance(value, list) or not value:
        raise err(path, f"expected a non-empty list of numbers, got {describe(value)}")
    for i, v in enumerate(value):
        number(v, join(path, i))
    if length is not None and len(value) != length:
        raise err(path, f"expected {length} numbers, got {len(value)}")
    return frozen(np.array(value, dtype=float))


def matrix(
    value: Any, path: str, *, rows: int | None = None, cols: int | None = None
) -> FloatArray:
    if not isinstance(value, list) or not value or not all(isinstance(r, list) for r in value):
        raise err(path, f"expected a matrix (a list of rows of numbers), got {describe(value)}")
    width = len(value[0])
    for i, row in enumerate(value):
        vector(row, join(path, i))
        if len(row) != width:
            raise err(join(path, i), f"expected {width} numbers like row 0, got {len(row)}")
    if rows is not None and len(value) != rows:
        raise err(path, f"expected {rows} rows, got {len(value)}")
    if cols is not None and width != cols:
        raise err(path, f"expected {cols} columns, got {width}")
    return frozen(np.array(value, dtype=float))


def frozen(a: FloatArray) -> FloatArray:
    a.setflags(write=False)
    return a


def weight(value: Any, path: str, size: int) -> FloatArray:
    """A weight matrix: a number (times I), a list (the diagonal) or a matrix."""
    if is_number(value):
        return frozen(number(value, path, positive=True) * np.eye(size))
    if isinstance(value, list) and value and not isinstance(value[0], list):
        return frozen(np.diag(vector(value, path, length=size)))
    return matrix(value, path, rows=size, cols=size)
