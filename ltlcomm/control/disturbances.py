"""Disturbance models for the closed-loop simulation, all seeded.

Theorem 1 promises the formula and the rate bound for *every* disturbance sequence in the
polytope ``W``; a simulation can only sample that claim. ``"uniform"`` draws ``w_k``
uniformly from ``W``, ``"vertex"`` draws a random vertex of ``W`` at each step (sequences
of extreme points, which push the uncertain sets of (14) to their boundary fastest),
``"zero"`` is the nominal case, and a user callable ``f(k, x, rng) -> w`` gives any other
sequence (each ``w`` is checked against ``W``).

Examples
--------
>>> import numpy as np
>>> from ltlcomm.control.disturbances import disturbance_model
>>> W = (np.array([[1.0], [-1.0]]), np.array([0.1, 0.1]))    # |w| <= 0.1 in 1-D
>>> model = disturbance_model("vertex", W)
>>> w = model(0, np.zeros((3, 1)), np.random.default_rng(0))
>>> np.abs(w.ravel()).tolist()
[0.1, 0.1, 0.1]
"""

from __future__ import annotations

import itertools
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Literal, Protocol

import numpy as np
from numpy.typing import NDArray

from ltlcomm.errors import SimulationError

__all__ = [
    "CallableDisturbance",
    "DisturbanceModel",
    "UniformDisturbance",
    "VertexDisturbance",
    "ZeroDisturbance",
    "disturbance_model",
]

#: Slack of the membership test of user-supplied disturbances in ``W``.
W_TOL = 1e-9

DisturbanceName = Literal["uniform", "vertex", "zero"]


class DisturbanceModel(Protocol):
    """``model(k, x, rng) -> w``: the disturbances of all runs at time step ``k``.

    ``x`` is the ``(runs, n)`` array of current states; the result has the same shape.
    """

    @property
    def name(self) -> str: ...

    def __call__(
        self, k: int, x: NDArray[np.float64], rng: np.random.Generator
    ) -> NDArray[np.float64]: ...


def _halfspaces(W: Any) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    if hasattr(W, "A") and hasattr(W, "b"):
        A, b = W.A, W.b
    else:
        A, b = W
    return np.atleast_2d(np.asarray(A, dtype=float)), np.asarray(b, dtype=float).reshape(-1)


def _vertices(W: Any) -> NDArray[np.float64]:
    if hasattr(W, "vertices"):
        return np.atleast_2d(np.asarray(W.vertices(), dtype=float))
    # A pair (A, b): enumerate vertices by brute force over n-subsets of the facets; fine
    # for the small disturbance polytopes of the examples (a box in R^4 has 8 facets).
    A, b = _halfspaces(W)
    n = A.shape[1]
    found: list[NDArray[Any]] = []
    for rows in itertools.combinations(range(A.shape[0]), n):
        sub = A[list(rows)]
        if abs(np.linalg.det(sub)) < 1e-12:
            continue
        v = np.linalg.solve(sub, b[list(rows)])
        if np.all(A @ v <= b + 1e-9) and not any(np.allclose(v, u) for u in found):
            found.append(v)
    if not found:
        raise SimulationError("the disturbance set W has no vertices (is it empty or unbounded?)")
    return np.array(found)


def _bounding_box(W: Any) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    if hasattr(W, "bounding_box"):
        lo, hi = W.bounding_box()
        return np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)
    V = _vertices(W)
    return V.min(axis=0), V.max(axis=0)


@dataclass(frozen=True, eq=False)
class ZeroDisturbance:
    """``w_k = 0``: the nominal closed loop."""

    n: int
    name: str = "zero"

    def __call__(
        self, k: int, x: NDArray[np.float64], rng: np.random.Generator
    ) -> NDArray[np.float64]:
        return np.zeros_like(x)


@dataclass(frozen=True, eq=False)
class UniformDisturbance:
    """``w_k`` uniform in ``W``: rejection sampling from ``W``'s bounding box.

    For a box ``W`` (the examples) every draw is accepted.
    """

    A: NDArray[np.float64]
    b: NDArray[np.float64]
    lo: NDArray[np.float64]
    hi: NDArray[np.float64]
    name: str = "uniform"

    def __call__(
        self, k: int, x: NDArray[np.float64], rng: np.random.Generator
    ) -> NDArray[np.float64]:
        runs = x.shape[0]
        out = np.empty((runs, self.lo.shape[0]))
        todo = np.arange(runs)
        for _ in range(10_000):
            draw = rng.uniform(self.lo, self.hi, size=(todo.size, self.lo.shape[0]))
            ok = np.all(draw @ self.A.T <= self.b + W_TOL, axis=1)
            out[todo[ok]] = draw[ok]
            todo = todo[~ok]
            if todo.size == 0:
                return out
        raise SimulationError(  # pragma: no cover - needs a degenerate, sliver-thin W
            "uniform sampling of W accepted almost no draws from its bounding box; W is too "
            "thin for rejection sampling: pass a callable disturbance instead"
        )


@dataclass(frozen=True, eq=False)
class VertexDisturbance:
    """``w_k`` a vertex of ``W`` drawn uniformly at random at each step (worst cases)."""

    vertices: NDArray[np.float64]
    name: str = "vertex"

    def __call__(
        self, k: int, x: NDArray[np.float64], rng: np.random.Generator
    ) -> NDArray[np.float64]:
        return self.vertices[rng.integers(0, self.vertices.shape[0], size=x.shape[0])]


@dataclass(frozen=True, eq=False)
class CallableDisturbance:
    """A user function ``f(k, x, rng) -> w``; each value is checked to lie in ``W``.

    ``f`` receives the ``(runs, n)`` state array and may return ``(runs, n)`` or ``(n,)``
    (the same disturbance for every run).
    """

    function: Callable[[int, NDArray[np.float64], np.random.Generator], Any]
    A: NDArray[np.float64]
    b: NDArray[np.float64]
    name: str = "callable"

    def __call__(
        self, k: int, x: NDArray[np.float64], rng: np.random.Generator
    ) -> NDArray[np.float64]:
        w = np.asarray(self.function(k, x, rng), dtype=float)
        if w.shape == (x.shape[1],):
            w = np.broadcast_to(w, x.shape).copy()
        if w.shape != x.shape:
            raise SimulationError(
                f"the disturbance callable returned shape {w.shape} at step {k}; expected "
                f"{x.shape} (runs, n) or ({x.shape[1]},)"
            )
        excess = (w @ self.A.T - self.b).max()
        if not np.all(np.isfinite(w)) or excess > W_TOL:
            raise SimulationError(
                f"the disturbance callable returned w outside W at step {k} (a facet "
                f"inequality is violated by {excess:.3g}); Theorem 1 covers only w in W"
            )
        return w


def disturbance_model(
    model: DisturbanceName | str | Callable[..., Any] | DisturbanceModel, W: Any
) -> DisturbanceModel:
    """Return the disturbance model ``model`` over the polytope ``W``.

    Parameters
    ----------
    model
        ``"uniform"``, ``"vertex"``, ``"zero"``, or a callable ``f(k, x, rng) -> w``.
    W
        The disturbance polytope: an :class:`~ltlcomm.geometry.HPolytope` or ``(A, b)``.

    Raises
    ------
    SimulationError
        An unknown model name.
    """
    A, b = _halfspaces(W)
    if isinstance(model, str):
        if model == "zero":
            return ZeroDisturbance(A.shape[1])
        if model == "uniform":
            lo, hi = _bounding_box(W)
            return UniformDisturbance(A, b, lo, hi)
        if model == "vertex":
            return VertexDisturbance(_vertices(W))
        raise SimulationError(
            f"unknown disturbance model {model!r}: use 'uniform', 'vertex', 'zero' or a "
            "callable f(k, x, rng) -> w"
        )
    if isinstance(model, (ZeroDisturbance, UniformDisturbance, VertexDisturbance)):
        return model
    if callable(model):
        return CallableDisturbance(model, A, b)
    raise SimulationError(
        f"disturbance must be 'uniform', 'vertex', 'zero' or a callable, got {type(model).__name__}"
    )
