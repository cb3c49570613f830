"""The syntax tree of next-free LTL formulas.

Every node is a frozen, slotted dataclass: immutable, hashable, compared by structure.
Binary operators have the fields ``left`` and ``right``, unary ones ``operand``.

Formulas can be deep (a formula nested 10,000 parentheses deep is legal input), so
nothing here recurses on the depth of the tree: the hash, the size and the depth are
computed once, at construction, from the children's cached values; equality, ``repr`` and
the atoms are computed by explicit-stack traversals. Pickling goes through the formula's
text, which is also depth-safe.

Examples
--------
>>> from ltlcomm.logic.ast import Atom, Finally, Globally, And
>>> f = And(Globally(Finally(Atom("p1"))), Finally(Atom("p2")))
>>> f.size, sorted(f.atoms)
(6, ['p1', 'p2'])
>>> f == And(Globally(Finally(Atom("p1"))), Finally(Atom("p2")))
True
>>> f.children
(Globally(Finally(Atom('p1'))), Finally(Atom('p2')))
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import Any, ClassVar, TypeVar

from ltlcomm.errors import ParameterError, ParameterTypeError

__all__ = [
    "FALSE",
    "TRUE",
    "And",
    "Atom",
    "BinaryOperator",
    "Constant",
    "Equiv",
    "Finally",
    "Formula",
    "Globally",
    "Implies",
    "Not",
    "Or",
    "Release",
    "StrongRelease",
    "UnaryOperator",
    "Until",
    "WeakUntil",
    "Xor",
    "fold",
    "subformulas",
]

T = TypeVar("T")

_slot = object.__setattr__


class Formula:
    """Base class of every formula node.

    Attributes common to all nodes: :attr:`children`, :attr:`size` (number of nodes),
    :attr:`depth` (height of the tree, 1 for a leaf), :attr:`atoms`. ``str(f)`` is the
    formula in Spot's syntax with as few parentheses as possible, and
    ``ltlcomm.logic.parse(str(f)) == f``.

    The operators ``~f``, ``f & g`` and ``f | g`` build :class:`Not`, :class:`And` and
    :class:`Or` nodes.
    """

    __slots__ = ("_atoms", "_depth", "_hash", "_size", "_text")

    #: number of children (0, 1 or 2); set by each subclass
    arity: ClassVar[int] = 0

    _hash: int
    _size: int
    _depth: int
    _atoms: frozenset[str] | None
    _text: str | None

    @property
    def children(self) -> tuple[Formula, ...]:
        """The direct subformulas, left to right."""
        return ()

    @property
    def size(self) -> int:
        """The number of nodes of the tree (a shared subtree counts once per occurrence)."""
        return self._size

    @property
    def depth(self) -> int:
        """The height of the tree: 1 for an atom or a constant."""
        return self._depth

    @property
    def atoms(self) -> frozenset[str]:
        """The names of the atomic propositions that occur in the formula."""
        if self._atoms is None:
            found: set[str] = set()
            stack: list[Formula] = [self]
            seen: set[int] = set()
            while stack:
                node = stack.pop()
                if id(node) in seen:
                    continue
                seen.add(id(node))
                if node._atoms is not None:
                    found.update(node._atoms)
                elif isinstance(node, Atom):
                    found.add(node.name)
                else:
                    stack.extend(node.children)
            _slot(self, "_atoms", frozenset(found))
        assert self._atoms is not None
        return self._atoms

    def _finish(self, children: tuple[Formula, ...]) -> None:
        for child in children:
            if not isinstance(child, Formula):
                raise ParameterTypeError(
                    f"{type(self).__name__} expects Formula operands, got "
                    f"{type(child).__name__} {child!r}; parse text with ltlcomm.logic.parse"
                )
        _slot(self, "_size", 1 + sum(c._size for c in children))
        _slot(self, "_depth", 1 + max((c._depth for c in children), default=0))
        _slot(self, "_hash", hash((type(self).__name__, *(c._hash for c in children))))
        _slot(self, "_atoms", None if children else frozenset())
        _slot(self, "_text", None)

    def __hash__(self) -> int:
        return self._hash

    def __eq__(self, other: object) -> bool:
        if self is other:
            return True
        if not isinstance(other, Formula):
            return NotImplemented
        stack: list[tuple[Formula, Formula]] = [(self, other)]
        while stack:
            a, b = stack.pop()
            if a is b:
                continue
            if type(a) is not type(b) or a._hash != b._hash or a._size != b._size:
                return False
            if isinstance(a, Atom):
                if a.name != b.name:  # type: ignore[attr-defined]
                    return False
            elif isinstance(a, Constant):
                if a.value != b.value:  # type: ignore[attr-defined]
                    return False
            else:
                stack.extend(zip(a.children, b.children, strict=True))
        return True

    def __ne__(self, other: object) -> bool:
        result = self.__eq__(other)
        return result if result is NotImplemented else not result

    def __str__(self) -> str:
        if self._text is None:  # remembered: pipelines print a formula several times
            from ltlcomm.logic.printer import to_str

            _slot(self, "_text", to_str(self))
        assert self._text is not None
        return self._text

    def __repr__(self) -> str:
        out: list[str] = []
        stack: list[Formula | str] = [self]
        while stack:
            item = stack.pop()
            if isinstance(item, str):
                out.append(item)
            elif isinstance(item, Atom):
                out.append(f"Atom({item.name!r})")
            elif isinstance(item, Constant):
                out.append("TRUE" if item.value else "FALSE")
            else:
                pieces: list[Formula | str] = [f"{type(item).__name__}("]
                for i, child in enumerate(item.children):
                    if i:
                        pieces.append(", ")
                    pieces.append(child)
                pieces.append(")")
                stack.extend(reversed(pieces))
        return "".join(out)

    def __reduce__(self) -> tuple[Any, ...]:
        # The default pickling of a slotted tree recurses on depth; the text does not.
        from ltlcomm.logic.parser import parse

        return (parse, (str(self),))

    def __invert__(self) -> Formula:
        return Not(self)

    def __and__(self, other: Formula) -> Formula:
        if not isinstance(other, Formula):
            return NotImplemented
        return And(self, other)

    def __or__(self, other: Formula) -> Formula:
        if not isinstance(other, Formula):
            return NotImplemented
        return Or(self, other)


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class Constant(Formula):
    """``true`` or ``false``; use the singletons :data:`TRUE` and :data:`FALSE`."""

    value: bool

    def __post_init__(self) -> None:
        if not isinstance(self.value, bool):
            raise ParameterTypeError(f"Constant.value must be a bool, got {self.value!r}")
        self._finish(())
        _slot(self, "_hash", hash(("Constant", self.value)))


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class Atom(Formula):
    """An atomic proposition, e.g. a region name ``p1``."""

    name: str

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise ParameterError(f"an atom name must be a non-empty string, got {self.name!r}")
        if not self.name.isprintable():
            raise ParameterError(
                f"an atom name cannot contain line breaks or control characters: {self.name!r}"
            )
        # _finish(()) inlined (parsing builds an atom per occurrence)
        _slot(self, "_size", 1)
        _slot(self, "_depth", 1)
        _slot(self, "_text", None)
        # the name is part of the hash: otherwise every formula of one shape collides
        # (dictionaries and caches of formulas over other atoms compare whole trees)
        _slot(self, "_hash", hash(("Atom", self.name)))
        _slot(self, "_atoms", frozenset((self.name,)))


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class UnaryOperator(Formula):
    """A node with one operand (``!``, ``F``, ``G``)."""

    operand: Formula
    arity: ClassVar[int] = 1

    def __post_init__(self) -> None:
        operand = self.operand
        if not isinstance(operand, Formula):
            self._finish((operand,))  # raises the TypeError
        _slot(self, "_size", operand._size + 1)
        _slot(self, "_depth", operand._depth + 1)
        _slot(self, "_hash", hash((type(self).__name__, operand._hash)))
        _slot(self, "_atoms", None)
        _slot(self, "_text", None)

    @property
    def children(self) -> tuple[Formula, ...]:
        return (self.operand,)


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class BinaryOperator(Formula):
    """A node with two operands ``left`` and ``right``."""

    left: Formula
    right: Formula
    arity: ClassVar[int] = 2

    def __post_init__(self) -> None:
        # the hot path of parsing: _finish inlined for two children
        left, right = self.left, self.right
        if not (isinstance(left, Formula) and isinstance(right, Formula)):
            self._finish((left, right))  # raises the TypeError
        _slot(self, "_size", left._size + right._size + 1)
        _slot(self, "_depth", max(left._depth, right._depth) + 1)
        _slot(self, "_hash", hash((type(self).__name__, left._hash, right._hash)))
        _slot(self, "_atoms", None)
        _slot(self, "_text", None)

    @property
    def children(self) -> tuple[Formula, ...]:
        return (self.left, self.right)


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class Not(UnaryOperator):
    """Negation ``!f``."""


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class Finally(UnaryOperator):
    """Eventually ``F f``: ``f`` holds at some position from now on."""


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class Globally(UnaryOperator):
    """Always ``G f``: ``f`` holds at every position from now on."""


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class And(BinaryOperator):
    """Conjunction ``f & g``."""


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class Or(BinaryOperator):
    """Disjunction ``f | g``."""


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class Implies(BinaryOperator):
    """Implication ``f -> g``."""


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class Equiv(BinaryOperator):
    """Equivalence ``f <-> g``."""


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class Xor(BinaryOperator):
    """Exclusive or ``f xor g``."""


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class Until(BinaryOperator):
    """Strong until ``f U g``: ``g`` eventually holds, and ``f`` holds until then."""


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class Release(BinaryOperator):
    """Weak release ``f R g``: ``g`` holds up to and including the first ``f``, if any."""


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class WeakUntil(BinaryOperator):
    """Weak until ``f W g``: ``f U g``, or ``f`` forever."""


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class StrongRelease(BinaryOperator):
    """Strong release ``f M g``: ``f R g``, and ``f`` eventually holds."""


#: the constant true
TRUE = Constant(True)
#: the constant false
FALSE = Constant(False)


def fold(formula: Formula, combine: Callable[[Formula, tuple[T, ...]], T]) -> T:
    """Fold a formula bottom-up without recursion.

    ``combine(node, results)`` receives a node and the results of its children, left to
    right, and returns the node's result. A subtree shared by several parents (the same
    object) is combined once.

    Parameters
    ----------
    formula
        The tree to fold.
    combine
        The function applied at each node.

    Returns
    -------
    The result at the root.

    Examples
    --------
    >>> from ltlcomm.logic import parse
    >>> fold(parse("a U (b & !c)"), lambda node, rs: 1 + max(rs, default=0))
    4
    """
    results: dict[int, T] = {}
    # a node waits on the stack under its children; ``ready`` holds the ids of the nodes
    # whose children were pushed (their results are in when the node comes up again)
    ready: set[int] = set()
    stack: list[Formula] = [formula]
    pop, push = stack.pop, stack.append
    while stack:
        node = pop()
        key = id(node)
        if key in results:
            continue
        children = node.children
        if not children:
            results[key] = combine(node, ())
        elif key in ready:
            # (no comprehension: it costs a call of its own)
            if len(children) == 2:
                got: tuple[T, ...] = (results[id(children[0])], results[id(children[1])])
            elif len(children) == 1:
                got = (results[id(children[0])],)
            else:
                got = tuple([results[id(c)] for c in children])
            results[key] = combine(node, got)
        else:
            ready.add(key)
            push(node)
            for c in children:
                if id(c) not in results:
                    push(c)
    return results[id(formula)]


def subformulas(formula: Formula) -> Iterator[Formula]:
    """Yield every distinct subformula (by identity) once, children before parents.

    Examples
    --------
    >>> from ltlcomm.logic import parse
    >>> [str(g) for g in subformulas(parse("F a & b"))]
    ['a', 'F a', 'b', 'F a & b']
    """
    done: set[int] = set()
    stack: list[tuple[Formula, bool]] = [(formula, False)]
    while stack:
        node, expanded = stack.pop()
        if id(node) in done:
            continue
        if expanded:
            done.add(id(node))
            yield node
        else:
            stack.append((node, True))
            stack.extend((c, False) for c in reversed(node.children))
