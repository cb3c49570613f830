from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from ltlcomm.errors import AutomatonError
from ltlcomm.omega.guard import Guard, exclusive_letters, letter_mask, mask_letter

ATOMS = ("a", "b", "c")
cube = st.tuples(st.integers(0, 7), st.integers(0, 7))
guards = st.lists(cube, max_size=4).map(lambda cs: Guard(tuple(cs), ATOMS))


def table(g: Guard) -> list[bool]:
    # brute-force oracle: evaluate each cube literally on each letter
    out = []
    for m in range(8):
        letter = mask_letter(m, ATOMS)
        out.append(
            any(
                all((ATOMS[i] in letter) for i in range(3) if p >> i & 1)
                and all((ATOMS[i] not in letter) for i in range(3) if n >> i & 1)
                for p, n in g.cubes
            )
        )
    return out


def test_hand_checked_guard():
    g = Guard.parse("a & !b | c", ATOMS)
    assert g.cubes == ((1, 2), (4, 0))
    assert str(g) == "(a & !b) | c"
    assert g.to_hoa() == "(0&!1) | 2"
    assert g.to_spin() == "(a && !b) || c"
    assert [g.evaluate(x) for x in ({"a"}, {"a", "b"}, {"c", "b"}, set())] == [
        True,
        False,
        True,
        False,
    ]
    assert str(~Guard.parse("a | b", ATOMS)) == "!a & !b"
    assert Guard.parse("a | !a", ATOMS).is_true
    assert Guard.parse("a & !a", ATOMS).is_false
    assert str(Guard.parse("(a & b) | (a & !b)", ATOMS).minimize()) == "a"
    assert Guard.parse("true", ATOMS).is_true and Guard.parse("0", ATOMS).is_false
    assert letter_mask({"c", "zz"}, ATOMS) == 4
    assert exclusive_letters(ATOMS) == (0, 1, 2, 4)


def test_bad_guards():
    with pytest.raises(AutomatonError, match="unknown atom 'x'"):
        Guard.parse("x & a", ATOMS)
    with pytest.raises(AutomatonError, match="missing '\\)'"):
        Guard.parse("(a | b", ATOMS)
    with pytest.raises(AutomatonError, match="outside the 3 atoms"):
        Guard(((8, 0),), ATOMS)
    with pytest.raises(AutomatonError, match="different atoms"):
        Guard.true(ATOMS) & Guard.true(("a",))


@given(guards, guards)
def test_boolean_operations_match_truth_tables(g, h):
    tg, th = table(g), table(h)
    assert table(g & h) == [x and y for x, y in zip(tg, th, strict=True)]
    assert table(g | h) == [x or y for x, y in zip(tg, th, strict=True)]
    assert table(~g) == [not x for x in tg]
    assert table(g.minimize()) == tg
    assert g.is_true == all(tg) and g.is_false == (not any(tg))
    assert g.implies(h) == all(y for x, y in zip(tg, th, strict=True) if x)
    assert [g.evaluate_mask(m) for m in range(8)] == tg
    assert Guard.parse(str(g), ATOMS) == g
    pick = g.pick()
    assert (pick is None) == g.is_false and (pick is None or tg[pick])


@given(guards)
def test_exclusive_restriction_agrees_on_exclusive_letters(g):
    r = g.restrict_exclusive()
    for m in exclusive_letters(ATOMS):
        assert r.evaluate_mask(m) == g.evaluate_mask(m)
    assert len(r.cubes) <= 3


@given(guards, st.permutations(["a", "b", "c", "d"]))
def test_with_atoms_keeps_the_function(g, order):
    h = g.with_atoms(order)
    for m in range(16):
        letter = mask_letter(m, order)
        assert h.evaluate(letter) == g.evaluate(letter)
