from __future__ import annotations

import itertools

import pytest
from hypothesis import given, settings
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


def naive_absorb(cubes):
    # the definition: drop contradictions, then every cube some other cube implies
    uniq = {(p, n) for p, n in cubes if p & n == 0}
    if (0, 0) in uniq:
        return ((0, 0),)
    kept = [
        (p, n)
        for p, n in uniq
        if not any((q, m) != (p, n) and q & p == q and m & n == m for q, m in uniq)
    ]
    return tuple(sorted(kept))


ATOMS8 = tuple("abcdefgh")
cube8 = st.tuples(st.integers(0, 255), st.integers(0, 255)).map(lambda c: (c[0], c[1] & ~c[0]))


@given(st.lists(cube8, max_size=60))
def test_absorption_matches_its_definition(cubes):
    # many small cubes make the subset look-up path run, few the scan path
    assert Guard(tuple(cubes), ATOMS8).cubes == naive_absorb(cubes)


@given(st.lists(st.tuples(st.integers(0, 255), st.integers(0, 255)), max_size=3))
def test_absorption_drops_contradictions(cubes):
    # contradictory cubes too (a & !a), one cube alone among them
    assert Guard(tuple(cubes), ATOMS8).cubes == naive_absorb(cubes)


def test_absorption_of_a_large_disjunction_is_one_pass():
    # was: cubic (the whole guard re-absorbed at every '|'); the 12-way xor: 2,048 cubes
    atoms = tuple(f"p{i}" for i in range(13))
    full = (1 << 12) - 1
    odd = [(m, full & ~m) for m in range(1 << 12) if m.bit_count() % 2]
    g = Guard(tuple(odd), atoms)
    assert len(g.cubes) == 2048 and not g.is_true and g.evaluate_mask(1) and not g.evaluate_mask(3)
    with_p12 = g | Guard.literal("p12", atoms)
    assert len(with_p12.cubes) == 2049 and with_p12.evaluate_mask(1 << 12)


@given(st.lists(cube8, max_size=6))
def test_invert_with_a_limit_is_exact_or_refuses(cubes):
    g = Guard(tuple(cubes), ATOMS8)
    try:
        h = g.invert(max_cubes=8)
    except AutomatonError:
        return
    assert h == ~g
    for m in range(256):
        assert h.evaluate_mask(m) != g.evaluate_mask(m)


def test_a_guard_read_in_another_process_hashes_as_there(tmp_path):
    # the hash is computed once per guard, from its atoms' names: a pickled guard must
    # not carry it into a process whose string hashes differ
    import os
    import pickle
    import subprocess
    import sys

    g = Guard.parse("a & !b | c", ("a", "b", "c"))
    (tmp_path / "g.pickle").write_bytes(pickle.dumps([g, {g: 1}]))
    code = (
        "import pickle, sys; from ltlcomm.omega.guard import Guard; "
        f"g, d = pickle.loads(open({str(tmp_path / 'g.pickle')!r}, 'rb').read()); "
        "h = Guard.parse('a & !b | c', ('a', 'b', 'c')); "
        "print(g == h, hash(g) == hash(h), d[h], h in {g})"
    )
    env = {**os.environ, "PYTHONHASHSEED": "12345"}
    out = subprocess.run(
        [sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True
    )
    assert out.stdout.split() == ["True", "True", "1", "True"]
    assert hash(pickle.loads(pickle.dumps(g))) == hash(g)


@settings(max_examples=300)
@given(data=st.data())
def test_conjunction_is_the_normal_form_of_the_cross_product(data):
    # the shortcut for disjoint supports builds the normal form without normalising:
    # it must equal (cubes, hash, equality) what the normalising constructor gives
    atoms = tuple(f"x{i}" for i in range(6))
    split = data.draw(st.integers(0, 6))
    disjoint = data.draw(st.booleans())
    masks_g = (1 << split) - 1 if disjoint else 63
    masks_h = 63 & ~masks_g if disjoint else 63

    def guard(mask):
        cube = st.tuples(st.integers(0, 63), st.integers(0, 63)).map(
            lambda c: (c[0] & mask, c[1] & mask)
        )
        return Guard(tuple(data.draw(st.lists(cube, max_size=5))), atoms)

    g, h = guard(masks_g), guard(masks_h)
    both = g & h
    want = Guard(tuple((p1 | p2, n1 | n2) for p1, n1 in g.cubes for p2, n2 in h.cubes), atoms)
    assert both.cubes == want.cubes and both == want and hash(both) == hash(want)
    for m in range(64):
        assert both.evaluate_mask(m) == (g.evaluate_mask(m) and h.evaluate_mask(m))


ATOMS4 = ("a", "b", "c", "d")


def _minterms(cubes, k: int) -> frozenset[int]:
    return frozenset(m for m in range(1 << k) if any(m & p == p and not m & n for p, n in cubes))


def _primes_and_least_cover(cubes, k: int) -> tuple[set[tuple[int, int]], int]:
    # every cube over k atoms; the implicants; the prime ones (no implicant strictly
    # more general); the least number of primes whose union is the function
    f = _minterms(cubes, k)
    all_cubes = [(p, n) for p in range(1 << k) for n in range(1 << k) if not p & n]
    implicants = [c for c in all_cubes if _minterms([c], k) <= f]
    primes = {
        (p, n)
        for p, n in implicants
        if not any((q, m) != (p, n) and q & p == q and m & n == m for q, m in implicants)
    }
    order = sorted(primes)
    for size in range(len(order) + 1):
        for choice in itertools.combinations(order, size):
            if _minterms(choice, k) == f:
                return primes, size
    raise AssertionError("the primes cover the function")  # pragma: no cover


disjoint_cubes = st.lists(st.integers(0, 3), min_size=1, max_size=4).flatmap(
    # a random partition of some atoms into cubes, each literal's sign drawn
    lambda owners: st.lists(st.booleans(), min_size=len(owners), max_size=len(owners)).map(
        lambda signs: [
            (
                sum(1 << i for i, o in enumerate(owners) if o == c and signs[i]),
                sum(1 << i for i, o in enumerate(owners) if o == c and not signs[i]),
            )
            for c in set(owners)
        ]
    )
)


@settings(max_examples=300)
@given(
    st.one_of(
        disjoint_cubes, st.lists(st.tuples(st.integers(0, 15), st.integers(0, 15)), max_size=5)
    )
)
def test_minimize_gives_a_least_cover_by_prime_implicants(cubes):
    # against brute force over the 4 atoms: the same function, prime cubes only, as few
    # as a least cover has (guards whose cubes share no atom are returned as they are:
    # they are that cover)
    g = Guard(tuple(cubes), ATOMS4)
    m = g.minimize()
    assert _minterms(m.cubes, 4) == _minterms(g.cubes, 4)
    primes, least = _primes_and_least_cover(g.cubes, 4)
    assert set(m.cubes) <= primes
    assert len(m.cubes) == least
