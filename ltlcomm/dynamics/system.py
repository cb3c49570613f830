"""The plant ``x+ = A x + B u + w`` with ``w`` in a polytope ``W`` (the paper's (3)).

Shapes are validated once, at construction, with messages that name the argument; the
matrices are stored as read-only float arrays, so a :class:`LinearSystem` can be shared
between the search, the certifier and the simulator without copies going astray.

Examples
--------
>>> import numpy as np
>>> from ltlcomm.dynamics import LinearSystem
>>> sys = LinearSystem.from_continuous([[0, 1], [0, 0]], [[0], [1]], dt=0.5, W=None)
>>> sys.A
array([[1. , 0.5],
       [0. , 1. ]])
>>> sys.B
array([[0.125],
       [0.5  ]])
>>> Ah, Gh = sys.held(2)          # two steps with the input held
>>> Gh.ravel().tolist()
[0.5, 1.0]
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ltlcomm.errors import LinearSystemError

__all__ = ["LinearSystem", "as_matrix", "controllability_matrix", "held_matrices"]

FloatArray = NDArray[np.float64]


def as_matrix(
    value: ArrayLike,
    name: str,
    *,
    rows: int | None = None,
    cols: int | None = None,
    context: str = "",
) -> FloatArray:
    """Return ``value`` as a finite 2-D float array, or raise naming ``name``.

    Parameters
    ----------
    value
        Anything numpy can turn into a 2-D array (a 1-D input is *not* promoted).
    name
        The argument's name, used in the error message.
    rows, cols
        Required numbers of rows and columns (``None``: any).
    context
        Why that shape is required, e.g. ``"to match A (4x4)"``.

    Raises
    ------
    LinearSystemError
        If the array is not 2-D, has the wrong shape, or holds NaN or infinity.

    Examples
    --------
    >>> as_matrix([[1, 2]], "K", rows=1, cols=2).dtype
    dtype('float64')
    >>> as_matrix([[1, 2, 3]], "B", rows=2, context="to match A (2x2)")
    Traceback (most recent call last):
    ...
    ltlcomm.errors.LinearSystemError: B must have 2 rows to match A (2x2), got 1
    """
    try:
        arr = np.array(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise LinearSystemError(f"{name} must be a matrix of numbers: {exc}") from None
    if arr.ndim != 2:
        raise LinearSystemError(
            f"{name} must be a 2-D matrix, got an array of shape {arr.shape}"
            + (" (write a row vector as [[...]])" if arr.ndim == 1 else "")
        )
    suffix = f" {context}" if context else ""
    if rows is not None and arr.shape[0] != rows:
        raise LinearSystemError(f"{name} must have {rows} rows{suffix}, got {arr.shape[0]}")
    if cols is not None and arr.shape[1] != cols:
        raise LinearSystemError(f"{name} must have {cols} columns{suffix}, got {arr.shape[1]}")
    if not np.all(np.isfinite(arr)):
        raise LinearSystemError(f"{name} holds NaN or infinite entries")
    arr.setflags(write=False)
    return arr


def controllability_matrix(A: ArrayLike, B: ArrayLike) -> FloatArray:
    """Return ``[B, AB, ..., A^(n-1) B]`` (n x n m).

    Examples
    --------
    >>> controllability_matrix([[1, 1], [0, 1]], [[0], [1]]).tolist()
    [[0.0, 1.0], [1.0, 1.0]]
    """
    A_ = as_matrix(A, "A")
    n = A_.shape[0]
    B_ = as_matrix(B, "B", rows=n, context=f"to match A ({n}x{n})")
    blocks = [B_]
    for _ in range(n - 1):
        blocks.append(A_ @ blocks[-1])
    return np.hstack(blocks)


def held_matrices(A: ArrayLike, B: ArrayLike, L: int) -> tuple[FloatArray, FloatArray]:
    """Return ``(A^L, Gamma_L)`` with ``Gamma_L = sum_{l=1..L} A^(l-1) B``.

    ``x_{k+L} = A^L x_k + Gamma_L u`` when ``u`` is held for ``L`` steps (no disturbance).

    Examples
    --------
    >>> AL, GL = held_matrices([[1, 1], [0, 1]], [[0], [1]], 3)
    >>> AL.tolist(), GL.ravel().tolist()
    ([[1.0, 3.0], [0.0, 1.0]], [3.0, 3.0])
    """
    A_ = np.asarray(A, dtype=float)
    B_ = np.asarray(B, dtype=float)
    if isinstance(L, bool) or int(L) != L or L < 1:
        raise LinearSystemError(f"the hold length L must be an integer >= 1, got {L!r}")
    n = A_.shape[0]
    power = np.eye(n)
    gamma = np.zeros_like(B_)
    for _ in range(int(L)):
        gamma = gamma + power @ B_
        power = power @ A_
    return power, gamma


class LinearSystem:
    """A discrete-time linear plant ``x+ = A x + B u + w`` with ``w`` in ``W``.

    Parameters
    ----------
    A : array_like
        Shape (n, n); state matrix.
    B : array_like
        Shape (n, m); input matrix.
    W : set or None
        The disturbance set, a polytope of dimension ``n`` (an
        :class:`~ltlcomm.geometry.HPolytope`, or any set with ``dim``); ``None`` means no
        disturbance.
    X : set, optional
        State constraint (a polytope of dimension ``n``), checked by the reachability
        analysis in addition to the workspace.
    U : set, optional
        Input constraint (a polytope of dimension ``m``): every input the feedback law can
        produce must lie in it.
    dt : float, optional
        The sampling time, when the system was discretised.
    require_controllable : bool
        Raise when ``(A, B)`` is not controllable (the paper assumes it is).

    Raises
    ------
    LinearSystemError
        Bad shapes (the message names the argument), NaN entries, a set of the wrong
        dimension, or an uncontrollable pair.

    Examples
    --------
    >>> sys = LinearSystem([[1, 1], [0, 1]], [[0], [1]], W=None)
    >>> sys.n, sys.m, sys.is_controllable()
    (2, 1, True)
    >>> LinearSystem([[1, 1], [0, 1]], [[0], [1], [2]], W=None)
    Traceback (most recent call last):
    ...
    ltlcomm.errors.LinearSystemError: B must have 2 rows to match A (2x2), got 3
    """

    __slots__ = ("A", "B", "U", "W", "X", "dt")

    A: FloatArray
    B: FloatArray
    W: Any
    X: Any
    U: Any
    dt: float | None

    def __init__(
        self,
        A: ArrayLike,
        B: ArrayLike,
        W: Any = None,
        X: Any = None,
        U: Any = None,
        *,
        dt: float | None = None,
        require_controllable: bool = True,
    ) -> None:
        A_ = as_matrix(A, "A")
        n = A_.shape[0]
        if A_.shape[1] != n:
            raise LinearSystemError(f"A must be square, got shape {A_.shape[0]}x{A_.shape[1]}")
        B_ = as_matrix(B, "B", rows=n, context=f"to match A ({n}x{n})")
        m = B_.shape[1]
        if m == 0:
            raise LinearSystemError("B must have at least one column (one input)")
        for name, s, dim in (("W", W, n), ("X", X, n), ("U", U, m)):
            if s is not None and getattr(s, "dim", dim) != dim:
                raise LinearSystemError(
                    f"{name} must be a set of dimension {dim}, got dimension {s.dim}"
                )
        if dt is not None and not (np.isfinite(dt) and dt > 0):
            raise LinearSystemError(f"dt must be a positive number, got {dt!r}")
        object.__setattr__(self, "A", A_)
        object.__setattr__(self, "B", B_)
        object.__setattr__(self, "W", W)
        object.__setattr__(self, "X", X)
        object.__setattr__(self, "U", U)
        object.__setattr__(self, "dt", None if dt is None else float(dt))
        if require_controllable and not self.is_controllable():
            rank = int(np.linalg.matrix_rank(controllability_matrix(A_, B_)))
            raise LinearSystemError(
                f"(A, B) is not controllable: the controllability matrix has rank {rank} < "
                f"n = {n}; the reachability analysis assumes a controllable pair (pass "
                "require_controllable=False to accept it anyway)"
            )

    def __setattr__(self, name: str, value: object) -> None:
        raise AttributeError(f"LinearSystem is immutable; cannot set {name!r}")

    def __reduce__(self) -> tuple[Any, ...]:
        # Pickling goes through the constructor (worker processes receive systems).
        return (_rebuild, (self.A, self.B, self.W, self.X, self.U, self.dt))

    @classmethod
    def from_continuous(
        cls,
        Ac: ArrayLike,
        Bc: ArrayLike,
        dt: float,
        W: Any = None,
        X: Any = None,
        U: Any = None,
        *,
        require_controllable: bool = True,
    ) -> LinearSystem:
        """Discretise ``dx/dt = Ac x + Bc u`` with a zero-order hold of period ``dt``.

        Uses :func:`scipy.signal.cont2discrete` (``method="zoh"``). ``W``, ``X`` and ``U``
        are the sets of the *discrete* system.

        Examples
        --------
        >>> s = LinearSystem.from_continuous([[0.0]], [[1.0]], dt=2.0)
        >>> float(s.A[0, 0]), float(s.B[0, 0]), s.dt
        (1.0, 2.0, 2.0)
        """
        from scipy.signal import cont2discrete

        Ac_ = as_matrix(Ac, "Ac")
        n = Ac_.shape[0]
        if Ac_.shape[1] != n:
            raise LinearSystemError(f"Ac must be square, got shape {Ac_.shape}")
        Bc_ = as_matrix(Bc, "Bc", rows=n, context=f"to match Ac ({n}x{n})")
        if not (np.isfinite(dt) and dt > 0):
            raise LinearSystemError(f"dt must be a positive number, got {dt!r}")
        C = np.zeros((1, n))
        D = np.zeros((1, Bc_.shape[1]))
        Ad, Bd, *_ = cont2discrete((Ac_, Bc_, C, D), float(dt), method="zoh")
        return cls(Ad, Bd, W, X, U, dt=float(dt), require_controllable=require_controllable)

    @property
    def n(self) -> int:
        """The state dimension."""
        return int(self.A.shape[0])

    @property
    def m(self) -> int:
        """The input dimension."""
        return int(self.B.shape[1])

    def controllability_matrix(self) -> FloatArray:
        """``[B, AB, ..., A^(n-1) B]``."""
        return controllability_matrix(self.A, self.B)

    def is_controllable(self, tol: float | None = None) -> bool:
        """Whether the controllability matrix has full rank ``n``."""
        return bool(np.linalg.matrix_rank(self.controllability_matrix(), tol=tol) == self.n)

    def held(self, L: int) -> tuple[FloatArray, FloatArray]:
        """``(A^L, Gamma_L)``: the map of ``L`` steps with the input held (see
        :func:`held_matrices`)."""
        return held_matrices(self.A, self.B, L)

    def step(self, x: ArrayLike, u: ArrayLike, w: ArrayLike | None = None) -> FloatArray:
        """One step ``A x + B u + w`` (``w = 0`` when omitted)."""
        nxt = self.A @ np.asarray(x, dtype=float) + self.B @ np.asarray(u, dtype=float)
        if w is not None:
            nxt = nxt + np.asarray(w, dtype=float)
        return np.asarray(nxt, dtype=float)

    def __repr__(self) -> str:
        dt = f", dt={self.dt}" if self.dt is not None else ""
        return f"LinearSystem(n={self.n}, m={self.m}{dt})"


def _rebuild(A: Any, B: Any, W: Any, X: Any, U: Any, dt: float | None) -> LinearSystem:
    return LinearSystem(A, B, W, X, U, dt=dt, require_controllable=False)
