"""The tableau's term algebra (integer-coded literals, bitsets of obligations and
promises): the pruned product and the pruning against their definitions, brute force."""

from __future__ import annotations

import sys

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

import ltlcomm.omega.tableau  # noqa: F401  (the module, not the function of that name)
from ltlcomm.logic import holds, random_word

T = sys.modules["ltlcomm.omega.tableau"]


def _dominates(u, t):
    return all(a & b == a for a, b in zip(u, t, strict=True))


def minimal(terms):
    """The definition: the distinct terms that no other distinct term dominates."""
    uniq = set(terms)
    return {t for t in uniq if not any(u != t and _dominates(u, t) for u in uniq)}


def cross(xs, ys):
    return [
        (p1 | p2, n1 | n2, o1 | o2, r1 | r2)
        for p1, n1, o1, r1 in xs
        for p2, n2, o2, r2 in ys
        if not (p1 | p2) & (n1 | n2)
    ]


def test_hand_checked_product():
    # (a, {G}) with (b | postpone F b): F b's postponement adds nothing to a term that
    # already postpones it, so that term absorbs the other combination
    g, fb = 1 << 3, 1 << 1
    xs = [(0b01, 0, g | fb, fb), (0b10, 0, g, 0)]
    ys = [(0, 0, fb, fb), (0b10, 0, 0, 0)]
    got = T._product(xs, ys)
    assert set(got) == {(0b01, 0, g | fb, fb), (0b10, 0, g, 0)}
    # disjoint atoms and obligations: the plain cross product
    assert len(T._product([(1, 0, 2, 0), (0, 1, 4, 4)], [(8, 0, 16, 0), (0, 8, 32, 0)])) == 4
    # a contradiction disappears
    assert T._product([(1, 0, 0, 0)], [(0, 1, 0, 0)]) == []


terms = st.lists(
    st.tuples(st.integers(0, 7), st.integers(0, 7), st.integers(0, 15), st.integers(0, 15)).map(
        lambda t: (t[0] & ~t[1], t[1], t[2], t[2] & t[3])
    ),  # consistent; promises ⊆ obligations
    min_size=1,
    max_size=12,
)


@settings(max_examples=400)
@given(terms, terms)
def test_product_is_the_minimal_cross_product(xs, ys):
    xs, ys = sorted(minimal(xs)), sorted(minimal(ys))  # the tableau multiplies antichains
    got = T._product(xs, ys)
    assert len(got) == len(set(got))
    assert set(got) == minimal(cross(xs, ys))


@settings(max_examples=300)
@given(terms)
def test_prune_is_the_minimal_set(ts):
    got = T._prune(ts)
    assert len(got) == len(set(got))
    assert set(got) == minimal(ts)


def test_families_against_holds():
    # the pattern families whose shapes take the fast paths (independent conjuncts,
    # shared eventualities), read by the unreduced automaton, against the semantics
    rng = np.random.default_rng(5)
    fams = []
    for k in (2, 3):
        fams.append(" & ".join(f"G(a{i} -> F b{i})" for i in range(1, k + 1)))
        fams.append(" & ".join(f"(G F a{i} | F G b{i})" for i in range(1, k + 1)))
        fams.append(" & ".join(f"(F a{i} | G a{i + 1})" for i in range(1, k + 1)))
        fams.append(" | ".join(f"(F G a{i} & G F b{i})" for i in range(1, k + 1)))
    for f in fams:
        gba = T.tableau(f)
        atoms = list(gba.atoms)
        for _ in range(60):
            u, v = random_word(rng, atoms, int(rng.integers(0, 4)), int(rng.integers(1, 5)))
            assert gba.accepts(u, v) == holds(f, u, v), f


def _enabled(terms, letter):
    return [t for t in terms if t[0] & letter == t[0] and not t[1] & letter]


@settings(max_examples=400)
@given(terms)
def test_sharpen_keeps_a_better_term_on_every_letter(ts):
    # on every letter (3 atoms): each term whose guard holds leaves a term after the
    # sharpening whose guard holds, with a subset of its obligations and promises, and
    # the sharpening only strengthens guards
    ts = sorted(minimal(ts))
    got = T._sharpen(ts)
    assert len(got) == len(set(got))
    for p, n, o, r in got:
        assert not p & n
        assert any(u[2:] == (o, r) and u[0] & p == u[0] and u[1] & n == u[1] for u in ts), (
            "a term not derived from the input"
        )
    for letter in range(8):
        for t in _enabled(ts, letter):
            assert any(
                u[2] & t[2] == u[2] and u[3] & t[3] == u[3] for u in _enabled(got, letter)
            ), (letter, t)


def test_sharpen_hand_checked():
    # F b with b true: fulfilling (guard b, nothing left) beats postponing (guard true,
    # F b promised), which keeps only the letters without b
    b, fb = 0b1, 0b10
    assert sorted(T._sharpen([(b, 0, 0, 0), (0, 0, fb, fb)])) == [(0, b, fb, fb), (b, 0, 0, 0)]
    # both polarities of an atom give better terms: the worse term goes
    a = 0b10
    got = T._sharpen([(a, 0, 0, 0), (0, a, 0, 0), (0, 0, fb, fb)])
    assert sorted(got) == [(0, a, 0, 0), (a, 0, 0, 0)]
    # incomparable obligations: nothing changes
    assert T._sharpen([(b, 0, 4, 0), (0, 0, fb, fb)]) == [(b, 0, 4, 0), (0, 0, fb, fb)]
