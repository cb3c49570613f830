"""Independent conjuncts: the split, the product of the parts, and the pipeline that uses
them, against the semantics (holds) and against the translation without the split."""

from __future__ import annotations

import functools
import importlib
import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ltlcomm.errors import BackendTimeout
from ltlcomm.logic import (
    And,
    Atom,
    Equiv,
    Finally,
    Globally,
    Implies,
    Not,
    Or,
    Xor,
    holds,
    parse,
    random_formula,
    random_word,
)
from ltlcomm.omega import translate
from ltlcomm.omega.factoring import independent_conjuncts, product_of_parts, translation_parts
from ltlcomm.omega.generate import random_automaton
from ltlcomm.omega.inclusion import difference_word
from ltlcomm.omega.tableau import Budget, rewritten

PIPELINE = "ltlcomm.omega.translate"  # the module (the package's name is the function)
GROUPS = (("a", "b"), ("c", "d"), ("e",))


def _planted(rng: np.random.Generator) -> tuple:
    """A conjunction of random parts over the atom groups (some under one ``G``, some
    parts over two groups, which joins them), shuffled; and the planted parts."""
    parts = []
    for _ in range(int(rng.integers(2, 6))):
        k = int(rng.integers(0, len(GROUPS)))
        atoms = list(GROUPS[k])
        if rng.random() < 0.15:  # a bridge between two groups
            atoms += GROUPS[(k + 1) % len(GROUPS)]
        parts.append(random_formula(rng, int(rng.integers(2, 8)), atoms))
    rng.shuffle(parts)
    if rng.random() < 0.5 and len(parts) >= 2:
        parts = [Globally(And(parts[0], parts[1])), *parts[2:]]
    return functools.reduce(And, parts), parts


def test_hand_cases():
    def split(text):
        return [str(g) for g in independent_conjuncts(parse(text))]

    assert split("G(a -> F b) & G(c -> F d)") == ["G(a -> F b)", "G(c -> F d)"]
    # through G, and a bridge (F(a & c)) joining two groups
    assert split("G(a & c) & F(a & c) & G b") == ["G a & G c & F(a & c)", "G b"]
    assert split("G(F a & F b) & F G c") == ["G F a", "G F b", "F G c"]
    # nothing to split
    assert split("a U b") == ["a U b"]
    assert split("F a & G(a | b)") == ["F a & G(a | b)"]
    assert split("G F a | G F b") == ["G F a | G F b"]


@settings(max_examples=200, deadline=None)
@given(seed=st.integers(0, 2**32 - 1))
def test_the_parts_share_no_atom_and_their_conjunction_is_the_formula(seed):
    rng = np.random.default_rng(seed)
    f, _ = _planted(rng)
    parts = independent_conjuncts(f)
    assert parts, f
    for p, q in itertools.combinations(parts, 2):
        assert not p.atoms & q.atoms, (f, p, q)
    assert set().union(*(p.atoms for p in parts)) == set(f.atoms)
    both = functools.reduce(And, parts)
    atoms = sorted(f.atoms)
    for _ in range(20):
        u, v = random_word(rng, atoms, int(rng.integers(0, 3)), int(rng.integers(1, 4)))
        assert holds(both, u, v) == holds(f, u, v), (f, parts, u, v)


def test_parts_of_one_state_are_translated_together():
    def parts(text):
        return [str(g) for g in translation_parts(parse(text))]

    assert parts("G p1 & G p2 & G p3") == ["G p1 & G p2 & G p3"]
    assert parts("G(F p1 & F p2 & F p3)") == ["G(F p1 & F p2 & F p3)"]
    assert parts("F p1 & G p2") == ["F p1 & G p2"]  # one part with states: no split
    assert parts("F p1 & G p2 & G(p3 | p4) & F p5") == ["F p1", "F p5", "G p2 & G(p3 | p4)"]
    assert parts("G(!a | F b) & G(!c | F d)") == ["G(!a | F b)", "G(!c | F d)"]


@settings(max_examples=300)
@given(st.integers(0, 2**32 - 1), st.integers(1, 14))
def test_formulas_of_one_state_are_not_split(seed, size):
    # the shortcut for one-state formulas gives what the grouping gives: random formulas,
    # and G p, G F p and G(p) & G(q) with p, q propositional over the same and other atoms
    from ltlcomm.omega.factoring import _split

    rng = np.random.default_rng(seed)
    boolean = {"unary": (Not,), "binary": (And, Or, Implies, Equiv, Xor)}
    p = random_formula(rng, size, ("a", "b", "c"), **boolean)
    q = random_formula(rng, size, ("d", "e"), **boolean)
    other = random_formula(rng, size, ("a", "b", "d"))
    lits = [Atom(a) if rng.random() < 0.7 else Not(Atom(a)) for a in rng.choice(list("abcdef"), 4)]
    chain = functools.reduce(And, lits)  # S(k) with repeated atoms or not
    for f in (
        p,
        Globally(p),
        Globally(Finally(p)),
        Globally(And(p, q)),
        And(p, q),
        other,
        Globally(chain),
    ):
        g = rewritten(f)
        assert translation_parts(g) == _split(g), g


def test_the_split_is_as_fine_as_the_atoms_allow():
    # G(x1 & ... & xk) and x1 & ... & xk over k disjoint atoms: k parts
    for k in range(2, 6):
        xs = [f"F a{i}" for i in range(k)]
        assert len(independent_conjuncts(parse(" & ".join(xs)))) == k
        assert len(independent_conjuncts(parse(f"G({' & '.join(xs)})"))) == k


@pytest.fixture
def whole(monkeypatch):
    """The translation without the split (every formula one part)."""

    def translate_whole(f):
        with monkeypatch.context() as m:
            m.setattr(importlib.import_module(PIPELINE), "translation_parts", lambda g: [g])
            return translate(f, "tableau")

    return translate_whole


def test_split_translation_has_the_language_of_the_whole_one(whole):
    rng = np.random.default_rng(2026)
    split = 0
    for _ in range(80):
        f, _ = _planted(rng)
        aut = translate(f, "tableau")
        ref = whole(f)
        split += len(translation_parts(rewritten(f))) > 1
        assert difference_word(aut, ref) is None, f
        assert difference_word(ref, aut) is None, f
        assert aut.num_states <= ref.num_states + 1, (f, aut.num_states, ref.num_states)
        atoms = sorted(f.atoms)
        for _ in range(15):
            u, v = random_word(rng, atoms, int(rng.integers(0, 3)), int(rng.integers(1, 4)))
            assert aut.accepts(u, v) == holds(f, u, v), (f, u, v)
    assert split >= 30  # many of the planted conjunctions do split


def test_families_keep_their_sizes(whole):
    # the families the split is for: the same automata sizes as without it
    for k in range(1, 5):
        for f in (
            " & ".join(f"G(a{i} -> F b{i})" for i in range(k)),
            " & ".join(f"F p{i}" for i in range(k)),
            " & ".join(f"(G F a{i} | F G b{i})" for i in range(k)),
            " & ".join(f"G F p{i}" for i in range(k)),
        ):
            aut, ref = translate(f, "tableau"), whole(f)
            assert (aut.num_states, len(aut.edges)) == (ref.num_states, len(ref.edges)), f


def test_product_of_parts_accepts_the_pairs_of_runs():
    # three random generalized automata over disjoint atoms: the product accepts a word
    # iff each part accepts its projection
    rng = np.random.default_rng(7)
    names = (("a", "b"), ("c",), ("d", "e"))
    for seed in range(20):
        parts = []
        for j, atoms in enumerate(names):
            sets = 1 + (seed + j) % 2
            parts.append(
                random_automaton(
                    3, atoms, density=0.5, acceptance="edges", sets=sets, seed=100 * seed + j
                )
            )
        prod = product_of_parts(parts)
        assert prod.num_sets == sum(p.num_sets for p in parts)
        everything = sorted(a for atoms in names for a in atoms)
        for _ in range(30):
            u, v = random_word(rng, everything, int(rng.integers(0, 3)), int(rng.integers(1, 4)))
            want = all(
                p.accepts([x & set(p.atoms) for x in u], [x & set(p.atoms) for x in v])
                for p in parts
            )
            assert prod.accepts(u, v) == want, seed


def test_product_of_parts_keeps_the_acceptance_sets_apart():
    from ltlcomm.omega.tableau import tableau

    atoms = ("a", "c")
    prod = product_of_parts([tableau("G F a", atoms=atoms), tableau("G F c", atoms=atoms)])
    assert prod.num_sets == 2
    assert prod.accepts([], [{"a"}, {"c"}])
    assert not prod.accepts([], [{"a"}])  # one part's set met is not enough
    assert not prod.accepts([{"a", "c"}], [{"c"}])


def test_the_product_honours_the_budget():
    big = [
        random_automaton(9, [f"x{s}"], density=0.6, acceptance="edges", seed=s) for s in range(3)
    ]
    spent = Budget(1e-9)
    with pytest.raises(BackendTimeout, match="product"):
        product_of_parts(big, spent)
    with pytest.raises(BackendTimeout):
        translate(" & ".join(f"(G F a{i} | F G b{i})" for i in range(7)), "tableau", timeout=0.05)


def _pairwise(parts):
    from functools import reduce

    from ltlcomm.omega.product import product

    return reduce(lambda a, b: product(a, b, names=False), parts)


def _letters(atoms):
    return [{a for i, a in enumerate(atoms) if bits >> i & 1} for bits in range(1 << len(atoms))]


@pytest.mark.parametrize("same_atoms", [True, False])
def test_product_of_parts_is_the_products_two_at_a_time(same_atoms):
    # one pass over tuples of states builds the automaton the pairwise products build:
    # same states in the same order, same edges (same guards when all parts have the
    # same atoms, as in the pipeline; the same letters otherwise), same marks
    rng = np.random.default_rng(11)
    for seed in range(40):
        k = int(rng.integers(2, 5))
        parts = []
        for j in range(k):
            atoms = ("a", "b", "c") if same_atoms else (("a", "b"), ("c",), ("b", "d"), ("e",))[j]
            parts.append(
                random_automaton(
                    int(rng.integers(1, 5)),
                    atoms,
                    density=float(rng.uniform(0.2, 0.8)),
                    acceptance="edges",
                    sets=int(rng.integers(0, 3)),
                    seed=1000 * seed + j,
                )
            )
        got, want = product_of_parts(parts), _pairwise(parts)
        assert (got.num_states, got.initial, got.num_sets, got.atoms) == (
            want.num_states,
            want.initial,
            want.num_sets,
            want.atoms,
        )
        assert got.marks == want.marks
        assert [(e.src, e.dst) for e in got.edges] == [(e.src, e.dst) for e in want.edges]
        if same_atoms:
            assert [e.guard for e in got.edges] == [e.guard for e in want.edges]
        for e, f in zip(got.edges, want.edges, strict=True):
            assert [e.guard.evaluate(x) for x in _letters(got.atoms)] == [
                f.guard.evaluate(x) for x in _letters(got.atoms)
            ]


def test_shape_is_the_formula_up_to_its_atom_names():
    from ltlcomm.omega.factoring import shape

    k1, o1 = shape(parse("G(a -> F b) & (b U c)"))
    k2, o2 = shape(parse("G(x -> F y) & (y U z)"))
    assert k1 == k2 and o1 == ("a", "b", "c") and o2 == ("x", "y", "z")
    assert shape(parse("G(a -> F b)"))[0] != shape(parse("G(a -> F a)"))[0]
    assert shape(parse("a U b"))[0] != shape(parse("a R b"))[0]
    assert shape(parse("a & true"))[0] != shape(parse("a & b"))[0]
    assert shape(parse("G a"))[0] != shape(parse("G !a"))[0]


def _copies(rng: np.random.Generator) -> tuple:
    """A conjunction of renamed copies of one random part (each copy over its own atoms,
    matched in a random order), with perhaps an unrelated part; the number of copies."""
    base = random_formula(rng, int(rng.integers(2, 7)), ("a", "b", "c"))
    names = sorted(base.atoms)
    copies = int(rng.integers(2, 4))
    parts = []
    for i in range(copies):
        target = [f"{x}{i}" for x in rng.permutation(["x", "y", "z"])[: len(names)]]
        text = str(base)
        for a, t in zip(names, target, strict=True):
            text = text.replace(a, "#" + t)  # atoms are single letters a, b, c
        parts.append(parse(text.replace("#", "")))
    if rng.random() < 0.5:
        parts.append(random_formula(rng, int(rng.integers(2, 4)), ("u", "v")))
    rng.shuffle(parts)
    return functools.reduce(And, parts), copies


def test_parts_of_one_shape_are_translated_once_and_renamed(whole, monkeypatch):
    # the renamed automaton of the first copy stands for the other copies: the language
    # is the translation without the split's, and that of the formula (holds)
    from ltlcomm.omega.factoring import shape

    rng = np.random.default_rng(31)
    shared = 0
    module = importlib.import_module(PIPELINE)
    renamed = module._renamed
    calls = []

    def counting(*args):
        calls.append(1)
        return renamed(*args)

    monkeypatch.setattr(module, "_renamed", counting)
    for _ in range(40):
        f, _ = _copies(rng)
        parts = translation_parts(rewritten(f))
        keys = [shape(p)[0] for p in parts]
        before = len(calls)
        aut = translate(f, "tableau")
        assert len(calls) - before == len(keys) - len(set(keys))
        shared += len(calls) > before
        ref = whole(f)
        assert difference_word(aut, ref) is None, f
        assert difference_word(ref, aut) is None, f
        assert (aut.num_states, len(aut.edges)) == (ref.num_states, len(ref.edges)) or (
            aut.num_states <= ref.num_states + 1
        ), f
        atoms = sorted(f.atoms)
        for _ in range(10):
            u, v = random_word(rng, atoms, int(rng.integers(0, 3)), int(rng.integers(1, 4)))
            assert aut.accepts(u, v) == holds(f, u, v), (f, u, v)
    assert shared >= 15  # most of these conjunctions have parts of one shape
