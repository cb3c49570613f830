"""The automaton types: state-based Büchi and transition-based generalized Büchi.

Both are immutable and validated at construction (keyword-only arguments). States are the
integers ``0 .. num_states-1``; an :class:`Edge` ``(src, guard, dst)`` lets the automaton
move from ``src`` to ``dst`` on every letter that satisfies ``guard``. A run starts in an
initial state and reads the first letter on its first edge.

* :class:`BuchiAutomaton`: a run is accepting when it visits ``accepting`` states
  infinitely often. This is the type every translator returns and the graph layer consumes.
* :class:`GeneralizedBuchiAutomaton`: each edge carries a set of acceptance marks
  ``0 .. num_sets-1``; a run is accepting when it takes, for every mark, edges carrying it
  infinitely often (with ``num_sets == 0`` every infinite run is accepting). The tableau
  builds these; :func:`ltlcomm.omega.degeneralize.degeneralize` turns them into Büchi.

Examples
--------
>>> from ltlcomm.omega import BuchiAutomaton, Edge, Guard
>>> atoms = ("p",)
>>> gf_p = BuchiAutomaton(                       # G F p: see p infinitely often
...     num_states=2, initial={0}, accepting={1}, atoms=atoms,
...     edges=[Edge(0, Guard.parse("!p", atoms), 0), Edge(0, Guard.parse("p", atoms), 1),
...            Edge(1, Guard.parse("!p", atoms), 0), Edge(1, Guard.parse("p", atoms), 1)])
>>> sorted(gf_p.successors(0, {"p"}))
[1]
>>> gf_p.accepts([], [{"p"}, set()]), gf_p.accepts([{"p"}], [set()])
(True, False)
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any, TypeVar

from ltlcomm.errors import AutomatonError
from ltlcomm.omega.guard import Guard, letter_mask

__all__ = ["BuchiAutomaton", "Edge", "GeneralizedBuchiAutomaton", "Lasso", "Letter"]

Letter = frozenset[str]
Lasso = tuple[tuple[Letter, ...], tuple[Letter, ...]]


@dataclass(frozen=True, slots=True)
class Edge:
    """A transition ``src --guard--> dst``.

    Examples
    --------
    >>> e = Edge(0, Guard.true(("p",)), 1)
    >>> e.src, str(e.guard), e.dst
    (0, 'true', 1)
    """

    src: int
    guard: Guard
    dst: int


def _as_states(values: Iterable[int], n: int, what: str) -> frozenset[int]:
    out = set()
    for v in values:
        if isinstance(v, bool) or not isinstance(v, int):
            raise AutomatonError(f"{what} must be state indices (int), got {v!r}")
        if not 0 <= v < n:
            raise AutomatonError(f"{what} state {v} is outside 0..{n - 1}")
        out.add(v)
    return frozenset(out)


def _check_common(
    num_states: int,
    atoms: Sequence[str],
    names: Sequence[str] | None,
) -> tuple[tuple[str, ...], tuple[str, ...] | None]:
    if isinstance(num_states, bool) or not isinstance(num_states, int) or num_states < 0:
        raise AutomatonError(f"num_states must be a non-negative int, got {num_states!r}")
    if isinstance(atoms, str):
        raise AutomatonError(f"atoms must be a sequence of names, got the string {atoms!r}")
    atoms_t = tuple(atoms)
    if len(set(atoms_t)) != len(atoms_t):
        raise AutomatonError(f"atoms {atoms_t} contain a duplicate")
    for a in atoms_t:
        if not isinstance(a, str) or not a:
            raise AutomatonError(f"atom names must be non-empty strings, got {a!r}")
    names_t = None
    if names is not None:
        names_t = tuple(str(x) for x in names)
        if len(names_t) != num_states:
            raise AutomatonError(f"names has {len(names_t)} entries for {num_states} states")
    return atoms_t, names_t


def _check_edges(edges: Iterable[Edge], n: int, atoms: tuple[str, ...]) -> tuple[Edge, ...]:
    out = []
    for k, e in enumerate(edges):
        # fast path: an Edge of two in-range ints and a Guard over these atoms
        if (
            type(e) is Edge
            and type(e.src) is int
            and type(e.dst) is int
            and 0 <= e.src < n
            and 0 <= e.dst < n
            and type(e.guard) is Guard
            and e.guard.atoms == atoms
        ):
            out.append(e)
            continue
        if not isinstance(e, Edge):
            if isinstance(e, tuple) and len(e) == 3:
                e = Edge(*e)
            else:
                raise AutomatonError(f"edge {k} must be an Edge(src, guard, dst), got {e!r}")
        for end in (e.src, e.dst):
            if isinstance(end, bool) or not isinstance(end, int) or not 0 <= end < n:
                raise AutomatonError(f"edge {k} {e.src}->{e.dst}: state outside 0..{n - 1}")
        if not isinstance(e.guard, Guard):
            raise AutomatonError(f"edge {k} guard must be a Guard, got {e.guard!r}")
        if e.guard.atoms != atoms:
            e = Edge(e.src, e.guard.with_atoms(atoms), e.dst)
        out.append(e)
    return tuple(out)


A_ = TypeVar("A_", bound="_Common")


def _unvalidated(cls: type[A_], *, metadata: Mapping[str, object], **fields: object) -> A_:
    """An automaton of class ``cls`` with these fields, not validated (the callers'
    ``_trusted`` constructions guarantee what the constructor checks); the metadata
    frozen and the out-edge index unset, as the constructor leaves them."""
    aut = object.__new__(cls)
    for key, value in fields.items():
        object.__setattr__(aut, key, value)
    object.__setattr__(aut, "metadata", _freeze_metadata(metadata))
    object.__setattr__(aut, "_out", None)
    return aut


def _freeze_metadata(metadata: Mapping[str, object] | None) -> Mapping[str, object]:
    return MappingProxyType(dict(metadata or {}))


class _Common:
    """Methods shared by both automaton types (they only read the common fields)."""

    num_states: int
    initial: frozenset[int]
    edges: tuple[Edge, ...]
    atoms: tuple[str, ...]
    names: tuple[str, ...] | None
    metadata: Mapping[str, object]
    _out: tuple[tuple[tuple[tuple[tuple[int, int], ...], int], ...], ...] | None

    def _build_out(self) -> tuple[tuple[tuple[tuple[tuple[int, int], ...], int], ...], ...]:
        out: list[list[tuple[tuple[tuple[int, int], ...], int]]] = [
            [] for _ in range(self.num_states)
        ]
        for e in self.edges:
            if e.guard.cubes:
                out[e.src].append((e.guard.cubes, e.dst))
        built = tuple(tuple(x) for x in out)
        object.__setattr__(self, "_out", built)
        return built

    @property
    def num_edges(self) -> int:
        """The number of edges."""
        return len(self.edges)

    @property
    def states(self) -> range:
        """The states, ``range(num_states)``."""
        return range(self.num_states)

    def letter_mask(self, letter: Iterable[str]) -> int:
        """The bitmask of a letter over :attr:`atoms` (other names are ignored)."""
        return letter_mask(letter, self.atoms)

    def successors_mask(self, q: int, mask: int) -> frozenset[int]:
        """The successors of ``q`` on the letter with bitmask ``mask``."""
        out = self._out if self._out is not None else self._build_out()  # on first use
        return frozenset(
            dst for cubes, dst in out[q] if any(mask & p == p and not mask & n for p, n in cubes)
        )

    def successors(self, q: int, letter: Iterable[str]) -> frozenset[int]:
        """The states reachable from ``q`` by reading ``letter`` (atoms outside
        :attr:`atoms` are ignored)."""
        if not 0 <= q < self.num_states:
            raise AutomatonError(f"state {q} is outside 0..{self.num_states - 1}")
        return self.successors_mask(q, self.letter_mask(letter))

    def out_edges(self, q: int) -> tuple[Edge, ...]:
        """The edges leaving ``q``."""
        return tuple(e for e in self.edges if e.src == q)

    def state_name(self, q: int) -> str:
        """The name of state ``q`` (its index when the automaton has no names)."""
        return self.names[q] if self.names is not None else str(q)


@dataclass(frozen=True, slots=True, init=False, eq=True)
class BuchiAutomaton(_Common):
    """A nondeterministic Büchi automaton with state-based acceptance.

    Parameters
    ----------
    num_states
        The states are ``0 .. num_states-1``.
    initial
        The initial states.
    edges
        The transitions, :class:`Edge` objects (or ``(src, guard, dst)`` tuples). Guards
        over another atom order are re-expressed over ``atoms``.
    accepting
        The accepting states.
    atoms
        The atomic propositions, in guard bit order.
    names
        Optional state names (``names[q]`` for state ``q``).
    metadata
        Free-form information; translators record at least ``backend`` and ``formula``.
        Not part of equality.

    Raises
    ------
    AutomatonError
        On a state index out of range, a malformed edge, duplicate atoms, or a names list
        of the wrong length.
    """

    num_states: int
    initial: frozenset[int]
    edges: tuple[Edge, ...]
    accepting: frozenset[int]
    atoms: tuple[str, ...]
    names: tuple[str, ...] | None = None
    metadata: Mapping[str, object] = field(default_factory=dict, compare=False)
    _out: Any = field(init=False, repr=False, compare=False, default=None)

    def __init__(
        self,
        *,
        num_states: int,
        initial: Iterable[int],
        edges: Iterable[Edge],
        accepting: Iterable[int],
        atoms: Sequence[str],
        names: Sequence[str] | None = None,
        metadata: Mapping[str, object] | None = None,
    ) -> None:
        for key, value in (
            ("num_states", num_states),
            ("initial", initial),
            ("edges", edges),
            ("accepting", accepting),
            ("atoms", atoms),
            ("names", names),
            ("metadata", metadata),
        ):
            object.__setattr__(self, key, value)
        self.__post_init__()

    def __post_init__(self) -> None:
        atoms, names = _check_common(self.num_states, self.atoms, self.names)
        object.__setattr__(self, "atoms", atoms)
        object.__setattr__(self, "names", names)
        object.__setattr__(self, "initial", _as_states(self.initial, self.num_states, "initial"))
        object.__setattr__(
            self, "accepting", _as_states(self.accepting, self.num_states, "accepting")
        )
        edges = _check_edges(self.edges, self.num_states, atoms)
        # edges grouped by source (stable), the order every writer and reader uses
        object.__setattr__(self, "edges", tuple(sorted(edges, key=lambda e: e.src)))
        object.__setattr__(self, "metadata", _freeze_metadata(self.metadata))
        object.__setattr__(self, "_out", None)

    def __repr__(self) -> str:
        backend = self.metadata.get("backend")
        extra = f", backend={backend!r}" if backend else ""
        return (
            f"BuchiAutomaton(num_states={self.num_states}, edges={len(self.edges)}, "
            f"accepting={len(self.accepting)}, atoms={self.atoms}{extra})"
        )

    def replace(self, **changes: Any) -> BuchiAutomaton:
        """A copy with some fields changed (validated again)."""
        fields: dict[str, Any] = {
            "num_states": self.num_states,
            "initial": self.initial,
            "edges": self.edges,
            "accepting": self.accepting,
            "atoms": self.atoms,
            "names": self.names,
            "metadata": dict(self.metadata),
        }
        fields.update(changes)
        return BuchiAutomaton(**fields)

    @classmethod
    def _trusted(
        cls,
        num_states: int,
        initial: frozenset[int],
        edges: tuple[Edge, ...],
        accepting: frozenset[int],
        atoms: tuple[str, ...],
        names: tuple[str, ...] | None,
        metadata: Mapping[str, object],
    ) -> BuchiAutomaton:
        """The automaton of fields valid by construction, not validated again (for the
        pipeline's own constructions: 6 µs of a two-state automaton). The caller
        guarantees what the constructor would check and do: states ints in
        ``0 .. num_states-1``; edges :class:`Edge` objects with such ends and guards
        over ``atoms``, grouped by source in increasing order (the constructor's stable
        sort would keep them); ``atoms`` a tuple of distinct names; ``names`` None or
        ``num_states`` strings."""
        return _unvalidated(
            cls,
            num_states=num_states,
            initial=initial,
            edges=edges,
            accepting=accepting,
            atoms=atoms,
            names=names,
            metadata=metadata,
        )

    def _with_metadata(self, metadata: Mapping[str, object]) -> BuchiAutomaton:
        """``replace(metadata=metadata, names=None)`` without validating again (6 µs of
        a translation of ``G p1 & ... & G p4``): the other fields are this automaton's,
        valid already, and no names are valid names."""
        return _unvalidated(
            BuchiAutomaton,
            num_states=self.num_states,
            initial=self.initial,
            edges=self.edges,
            accepting=self.accepting,
            atoms=self.atoms,
            names=None,
            metadata=metadata,
        )

    def to_generalized(self) -> GeneralizedBuchiAutomaton:
        """The same language as a transition-based generalized Büchi automaton with one
        acceptance set: the edges leaving accepting states carry mark 0."""
        return GeneralizedBuchiAutomaton(
            num_states=self.num_states,
            initial=self.initial,
            edges=self.edges,
            marks=tuple(
                frozenset({0}) if e.src in self.accepting else frozenset() for e in self.edges
            ),
            num_sets=1,
            atoms=self.atoms,
            names=self.names,
            metadata=self.metadata,
        )

    # --- operations (each lives in its own module) ---------------------------------------

    def accepts(self, prefix: Iterable[Iterable[str]], cycle: Iterable[Iterable[str]]) -> bool:
        """Whether the lasso word ``prefix . cycle^omega`` is accepted (see
        :func:`ltlcomm.omega.emptiness.accepts`)."""
        from ltlcomm.omega.emptiness import accepts

        return accepts(self, prefix, cycle)

    def is_empty(self) -> bool:
        """Whether the language is empty."""
        from ltlcomm.omega.emptiness import is_empty

        return is_empty(self)

    def accepting_lasso(self) -> Lasso | None:
        """A shortest accepted lasso word ``(prefix, cycle)`` of letters, or None."""
        from ltlcomm.omega.emptiness import accepting_lasso

        return accepting_lasso(self)

    def to_hoa(self) -> str:
        """The automaton in HOA v1 format."""
        from ltlcomm.omega.hoa import to_hoa

        return to_hoa(self)

    def to_dot(self) -> str:
        """The automaton in Graphviz DOT format."""
        from ltlcomm.omega.dot import to_dot

        return to_dot(self)

    def to_text(self) -> str:
        """A plain-text listing of the states and edges."""
        from ltlcomm.omega.dot import to_text

        return to_text(self)


@dataclass(frozen=True, slots=True, init=False, eq=True)
class GeneralizedBuchiAutomaton(_Common):
    """A transition-based generalized Büchi automaton.

    Parameters
    ----------
    num_states, initial, edges, atoms, names, metadata
        As for :class:`BuchiAutomaton`.
    marks
        ``marks[k]`` is the set of acceptance marks carried by ``edges[k]``.
    num_sets
        The number of acceptance sets; marks are ``0 .. num_sets-1``.

    Examples
    --------
    >>> atoms = ("a", "b")
    >>> t = Guard.true(atoms)
    >>> gfa_gfb = GeneralizedBuchiAutomaton(     # G F a & G F b with one state
    ...     num_states=1, initial={0}, atoms=atoms, num_sets=2,
    ...     edges=[Edge(0, Guard.parse(g, atoms), 0)
    ...            for g in ("a & b", "a & !b", "!a & b", "!a & !b")],
    ...     marks=[{0, 1}, {0}, {1}, set()])
    >>> gfa_gfb.accepts([], [{"a"}, {"b"}]), gfa_gfb.accepts([], [{"a"}])
    (True, False)
    """

    num_states: int
    initial: frozenset[int]
    edges: tuple[Edge, ...]
    marks: tuple[frozenset[int], ...]
    num_sets: int
    atoms: tuple[str, ...]
    names: tuple[str, ...] | None = None
    metadata: Mapping[str, object] = field(default_factory=dict, compare=False)
    _out: Any = field(init=False, repr=False, compare=False, default=None)

    def __init__(
        self,
        *,
        num_states: int,
        initial: Iterable[int],
        edges: Iterable[Edge],
        marks: Iterable[Iterable[int]],
        num_sets: int,
        atoms: Sequence[str],
        names: Sequence[str] | None = None,
        metadata: Mapping[str, object] | None = None,
    ) -> None:
        for key, value in (
            ("num_states", num_states),
            ("initial", initial),
            ("edges", edges),
            ("marks", marks),
            ("num_sets", num_sets),
            ("atoms", atoms),
            ("names", names),
            ("metadata", metadata),
        ):
            object.__setattr__(self, key, value)
        self.__post_init__()

    def __post_init__(self) -> None:
        atoms, names = _check_common(self.num_states, self.atoms, self.names)
        object.__setattr__(self, "atoms", atoms)
        object.__setattr__(self, "names", names)
        object.__setattr__(self, "initial", _as_states(self.initial, self.num_states, "initial"))
        edges = _check_edges(self.edges, self.num_states, atoms)
        object.__setattr__(self, "edges", edges)
        if isinstance(self.num_sets, bool) or not isinstance(self.num_sets, int):
            raise AutomatonError(f"num_sets must be an int, got {self.num_sets!r}")
        if self.num_sets < 0:
            raise AutomatonError(f"num_sets must be >= 0, got {self.num_sets}")
        marks = tuple(m if type(m) is frozenset else frozenset(m) for m in self.marks)
        if len(marks) != len(edges):
            raise AutomatonError(f"marks has {len(marks)} entries for {len(edges)} edges")
        used = frozenset().union(*marks)
        if not all(type(x) is int and 0 <= x < self.num_sets for x in used):
            for k, m in enumerate(marks):
                for x in m:
                    if isinstance(x, bool) or not isinstance(x, int) or not 0 <= x < self.num_sets:
                        raise AutomatonError(
                            f"edge {k} carries mark {x!r}, outside 0..{self.num_sets - 1}"
                        )
        order = sorted(range(len(edges)), key=lambda k: edges[k].src)
        object.__setattr__(self, "edges", tuple(edges[k] for k in order))
        object.__setattr__(self, "marks", tuple(marks[k] for k in order))
        object.__setattr__(self, "metadata", _freeze_metadata(self.metadata))
        object.__setattr__(self, "_out", None)

    @classmethod
    def _trusted(
        cls,
        num_states: int,
        initial: frozenset[int],
        edges: tuple[Edge, ...],
        marks: tuple[frozenset[int], ...],
        num_sets: int,
        atoms: tuple[str, ...],
        names: tuple[str, ...] | None,
        metadata: Mapping[str, object],
    ) -> GeneralizedBuchiAutomaton:
        """The automaton of fields valid by construction, not validated again (for the
        tableau's automata: 15 µs of a one-state automaton), as
        :meth:`BuchiAutomaton._trusted`; also ``marks`` frozensets of ints in ``0 ..
        num_sets-1``, one per edge."""
        return _unvalidated(
            cls,
            num_states=num_states,
            initial=initial,
            edges=edges,
            marks=marks,
            num_sets=num_sets,
            atoms=atoms,
            names=names,
            metadata=metadata,
        )

    def __repr__(self) -> str:
        return (
            f"GeneralizedBuchiAutomaton(num_states={self.num_states}, "
            f"edges={len(self.edges)}, num_sets={self.num_sets}, atoms={self.atoms})"
        )

    def accepts(self, prefix: Iterable[Iterable[str]], cycle: Iterable[Iterable[str]]) -> bool:
        """Whether the lasso word ``prefix . cycle^omega`` is accepted."""
        from ltlcomm.omega.emptiness import accepts

        return accepts(self, prefix, cycle)

    def is_empty(self) -> bool:
        """Whether the language is empty."""
        from ltlcomm.omega.emptiness import is_empty

        return is_empty(self)

    def to_hoa(self) -> str:
        """The automaton in HOA v1 format (transition-based acceptance)."""
        from ltlcomm.omega.hoa import to_hoa

        return to_hoa(self)

    def degeneralize(self) -> BuchiAutomaton:
        """An equivalent state-based Büchi automaton."""
        from ltlcomm.omega.degeneralize import degeneralize

        return degeneralize(self)
