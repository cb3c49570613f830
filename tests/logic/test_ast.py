"""The syntax tree: construction, equality, hashing and the depth-safe operations."""

from __future__ import annotations

import dataclasses
import pickle

import pytest

from ltlcomm.logic import (
    FALSE,
    TRUE,
    And,
    Atom,
    Constant,
    Finally,
    Formula,
    Globally,
    Not,
    Or,
    Until,
    WeakUntil,
    fold,
    parse,
    subformulas,
)


def test_fields_children_size_atoms():
    f = Until(Atom("a"), Globally(Or(Atom("b"), TRUE)))
    assert f.left == Atom("a") and isinstance(f.right, Globally)
    assert f.children == (f.left, f.right)
    assert f.right.operand.children == (Atom("b"), TRUE)
    assert f.size == 6 and f.depth == 4
    assert f.atoms == frozenset({"a", "b"})
    assert TRUE.value is True and FALSE.value is False and TRUE.children == ()


def test_structural_equality_and_hashing():
    f1 = And(Finally(Atom("p")), Atom("q"))
    f2 = And(Finally(Atom("p")), Atom("q"))
    assert f1 == f2 and hash(f1) == hash(f2) and f1 is not f2
    assert f1 != And(Atom("q"), Finally(Atom("p")))
    assert f1 != Or(Finally(Atom("p")), Atom("q"))  # same shape, other operator
    assert Until(Atom("a"), Atom("b")) != WeakUntil(Atom("a"), Atom("b"))
    assert Constant(True) == TRUE and TRUE != FALSE and Atom("a") != "a"
    assert len({f1, f2, parse("F p & q")}) == 1


def test_hashes_tell_atoms_and_constants_apart():
    # formulas of one shape over other atoms must not collide: dictionaries and caches
    # of formulas (the tableau's rewriting is remembered) would compare whole trees
    shapes = {hash(parse(f"G p{i} & F(q{i} U r{i})")) for i in range(200)}
    assert len(shapes) >= 195
    assert hash(TRUE) != hash(FALSE)
    pickled = __import__("pickle").loads(__import__("pickle").dumps(parse("a U b")))
    assert hash(pickled) == hash(parse("a U b"))


def test_nodes_are_frozen_and_slotted():
    f = Atom("a")
    with pytest.raises(dataclasses.FrozenInstanceError):
        f.name = "b"  # type: ignore[misc]
    assert not hasattr(f, "__dict__")
    assert dataclasses.fields(Until)[0].name == "left"


def test_bad_construction():
    with pytest.raises(TypeError, match="expects Formula operands"):
        And(Atom("a"), "b")  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="expects Formula operands"):
        Not("a")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="non-empty string"):
        Atom("")
    with pytest.raises(ValueError, match="line breaks"):
        Atom("two\nlines")
    assert str(Atom("région 1")) == '"région 1"'
    with pytest.raises(TypeError, match="bool"):
        Constant(1)  # type: ignore[arg-type]


def test_operators_build_nodes():
    a, b = Atom("a"), Atom("b")
    assert (a & b) == And(a, b) and (a | b) == Or(a, b) and ~a == Not(a)


def test_repr_evaluates_back():
    f = parse("G (a -> F b) & !c U true")
    namespace = {cls.__name__: cls for cls in Formula.__subclasses__()}
    namespace.update(
        {c.__name__: c for base in list(namespace.values()) for c in base.__subclasses__()}
    )
    namespace.update(TRUE=TRUE, FALSE=FALSE)
    assert eval(repr(f), namespace) == f


def test_depth_safe_everything():
    depth = 20_000
    f: Formula = Atom("a")
    g: Formula = Atom("a")
    for i in range(depth):
        f = Until(Atom(f"b{i % 3}"), f) if i % 2 else Not(f)
        g = Until(Atom(f"b{i % 3}"), g) if i % 2 else Not(g)
    assert f.depth == depth + 1
    assert f == g and hash(f) == hash(g)
    assert f != Not(g)
    assert f.atoms == {"a", "b0", "b1", "b2"}
    assert len(repr(f)) > depth
    assert pickle.loads(pickle.dumps(f)) == f
    assert fold(f, lambda node, kids: 1 + sum(kids)) == f.size
    assert sum(1 for _ in subformulas(f)) == f.size


def test_fold_and_subformulas_visit_shared_nodes_once():
    shared = Finally(Atom("a"))
    f = And(shared, Or(shared, Atom("b")))
    calls: list[Formula] = []
    fold(f, lambda node, kids: calls.append(node))
    assert len(calls) == 5  # a, F a, b, F a | b, root: F a counted once
    assert [str(g) for g in subformulas(f)] == ["a", "F a", "b", "F a | b", "F a & (F a | b)"]
