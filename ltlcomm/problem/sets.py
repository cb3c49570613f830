"""The sets of the problem file: four forms of one table, kept as data (:class:`SetSpec`).

Wherever a set is expected it is a table with exactly one of these forms: ``lo`` and ``hi``
(a box), ``radius`` with an optional ``center`` (the box ``center +- radius``), ``vertices``
(the convex hull of the listed points) or ``A`` and ``b`` (``{x : A x <= b}``).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np

from ltlcomm.errors import LtlcommError
from ltlcomm.problem import _validate as v
from ltlcomm.problem._validate import FloatArray

__all__ = ["SET_KEYS", "SetSpec", "parse_set"]

SET_KEYS = ("lo", "hi", "radius", "center", "vertices", "A", "b")


@dataclass(frozen=True, eq=False)
class SetSpec:
    """A set of the problem file, validated and kept as data (arrays, no cdd objects).

    ``kind`` is ``"box"`` (``lo``, ``hi``; also the ``radius``/``center`` form),
    ``"vertices"`` (``points``, rows) or ``"halfspaces"`` (``A``, ``b``).
    """

    kind: Literal["box", "vertices", "halfspaces"]
    dim: int
    lo: FloatArray | None = None
    hi: FloatArray | None = None
    points: FloatArray | None = None
    A: FloatArray | None = None
    b: FloatArray | None = None

    def halfspaces(self) -> tuple[FloatArray, FloatArray]:
        """Return ``(A, b)`` with the set equal to ``{x : A x <= b}`` (float arrays)."""
        if self.kind == "box":
            assert self.lo is not None and self.hi is not None
            eye = np.eye(self.dim)
            return np.vstack([eye, -eye]), np.concatenate([self.hi, -self.lo])
        if self.kind == "halfspaces":
            assert self.A is not None and self.b is not None
            return np.array(self.A), np.array(self.b)
        from ltlcomm.geometry import VPolytope

        assert self.points is not None
        H = VPolytope(self.points).to_h()
        return np.array(H.A, dtype=float), np.array(H.b, dtype=float)

    def to_dict(self) -> dict[str, Any]:
        """The set as a problem-file table (JSON-ready)."""
        if self.kind == "box":
            assert self.lo is not None and self.hi is not None
            return {"lo": self.lo.tolist(), "hi": self.hi.tolist()}
        if self.kind == "vertices":
            assert self.points is not None
            return {"vertices": self.points.tolist()}
        assert self.A is not None and self.b is not None
        return {"A": self.A.tolist(), "b": self.b.tolist()}


def parse_set(
    value: Any, path: str, dim: int, *, extra: Sequence[str] = (), full: bool = True
) -> SetSpec:
    """Validate a set table of dimension ``dim``; ``full``: it must have an interior."""
    t = v.table(value, path, optional=[*SET_KEYS, *extra])
    groups = {
        "lo": ("lo", "hi"),
        "radius": ("radius", "center"),
        "vertices": ("vertices",),
        "A": ("A", "b"),
    }
    forms = [f for f, keys in groups.items() if any(k in t for k in keys)]
    if len(forms) != 1:
        got = ", ".join(k for k in SET_KEYS if k in t) or "none"
        raise v.err(
            path,
            "expected exactly one set form: lo and hi, radius (and center), "
            f"vertices, or A and b; got keys: {got}",
        )
    form = forms[0]
    for k in groups[form]:
        if k not in t and k != "center":
            raise v.err(
                v.join(path, k), f"missing: this set form needs {' and '.join(groups[form])}"
            )
    if form == "lo":
        lo = v.vector(t["lo"], v.join(path, "lo"), length=dim)
        hi = v.vector(t["hi"], v.join(path, "hi"), length=dim)
        box_order(lo, hi, path, full)
        return SetSpec("box", dim, lo=lo, hi=hi)
    if form == "radius":
        r = t["radius"]
        if v.is_number(r):
            rad = np.full(dim, v.number(r, v.join(path, "radius"), nonneg=True))
        else:
            rad = v.vector(r, v.join(path, "radius"), length=dim)
            for i, x in enumerate(rad):
                v.number(x, v.join(v.join(path, "radius"), i), nonneg=True)
        center = (
            v.vector(t["center"], v.join(path, "center"), length=dim)
            if "center" in t
            else np.zeros(dim)
        )
        lo, hi = v.frozen(center - rad), v.frozen(center + rad)
        box_order(lo, hi, path, full, key="radius")
        return SetSpec("box", dim, lo=lo, hi=hi)
    if form == "vertices":
        pts = v.matrix(t["vertices"], v.join(path, "vertices"), cols=dim)
        if full:
            rank = np.linalg.matrix_rank(pts[1:] - pts[0]) if len(pts) > 1 else 0
            if rank < dim:
                raise v.err(
                    v.join(path, "vertices"),
                    f"expected points spanning a {dim}-dimensional polytope (at least "
                    f"{dim + 1} affinely independent points), got rank {rank}",
                )
        return SetSpec("vertices", dim, points=pts)
    A = v.matrix(t["A"], v.join(path, "A"), cols=dim)
    b = v.vector(t["b"], v.join(path, "b"), length=A.shape[0])
    return SetSpec("halfspaces", dim, A=A, b=b)


def box_order(lo: FloatArray, hi: FloatArray, path: str, full: bool, key: str = "hi") -> None:
    bad = np.flatnonzero(hi < lo) if not full else np.flatnonzero(hi <= lo)
    if bad.size:
        i = int(bad[0])
        need = "lo < hi" if full else "lo <= hi"
        raise v.err(
            v.join(path, key),
            f"expected {need} in every coordinate, got lo[{i}] = {lo[i]:g}, hi[{i}] = {hi[i]:g}",
        )


def halfspaces_of(spec: SetSpec, path: str) -> tuple[FloatArray, FloatArray]:
    """``spec.halfspaces()`` with a conversion error reported at ``path``."""
    try:
        return spec.halfspaces()
    except LtlcommError as exc:
        raise v.err(path, str(exc)) from None
