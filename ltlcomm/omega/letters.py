"""Letter classes: the alphabet split into the classes of letters that guards treat alike.

The reductions and checks on automata (direct simulation, determinism, the powerset
construction, delayed simulation, complementation) reason about letters, and a guard
over ``n`` atoms reads up to ``2^n`` of them. Letters on which every guard of an
automaton agrees behave the same everywhere, so one representative per class is enough:
:func:`letter_classes` picks them (enumerating the letters up to a dozen atoms, by a
symbolic refinement above), and :func:`letter_bits` gives each guard its set of classes as
a bitset, so that "two guards share a letter" is one ``&``. Both are remembered: the
stages of one translation ask again for the same guards.

Examples
--------
>>> atoms = ("a", "b")
>>> a, ab = Guard.parse("a", atoms), Guard.parse("a & b", atoms)
>>> letter_classes([a, ab], atoms)                    # 0: neither, 1: a only, 3: a & b
[0, 1, 3]
>>> {str(g): bin(x) for g, x in letter_bits([a, ab], [0, 1, 3]).items()}
{'a': '0b110', 'a & b': '0b100'}
"""

from __future__ import annotations

import functools
from collections.abc import Sequence

import numpy as np

from ltlcomm.omega.guard import Guard, exclusive_letters

__all__ = ["letter_bits", "letter_classes", "letter_regions"]


def letter_regions(
    guards: Sequence[Guard], atoms: Sequence[str], limit: int | None = None
) -> list[Guard] | None:
    """The alphabet over ``atoms`` split by each guard in turn (a region and the guard,
    the region and its complement; empty parts dropped): regions on which every guard
    is constant, as guards. None as soon as there are more than ``limit``.

    Examples
    --------
    >>> atoms = ("a", "b")
    >>> [str(r) for r in letter_regions([Guard.parse("a", atoms)], atoms)]
    ['a', '!a']
    >>> letter_regions([Guard.parse("a", atoms), Guard.parse("b", atoms)], atoms, limit=3)
    """
    regions = [Guard.true(tuple(atoms))]
    for g in guards:
        regions = [part for r in regions for part in (r & g, r & ~g) if not part.is_false]
        if limit is not None and len(regions) > limit:
            return None
    return regions


_ENUMERATE_LIMIT = 12  # up to this many atoms, letter classes by enumerating the letters
_SMALL = 512  # up to this many letters x guards, letter classes by plain loops
_CHUNK = 1 << 21  # entries of the satisfying table computed at once


def letter_classes(
    guards: Sequence[Guard], atoms: Sequence[str], *, exclusive: bool = False
) -> list[int]:
    """One representative letter (bitmask) for each class of letters that every guard in
    ``guards`` treats alike; with ``exclusive`` only exclusive letters are considered.

    Examples
    --------
    >>> atoms = ("a", "b", "c")
    >>> letter_classes([Guard.parse("a", atoms), Guard.parse("a & b", atoms)], atoms)
    [0, 1, 3]
    """
    distinct = list(dict.fromkeys(guards))
    # the classes depend on the set of guards only (any letter of a class represents it):
    # the forward and backward simulations of one automaton share them
    key = (frozenset(distinct), tuple(atoms), exclusive)
    got = _LETTER_CLASSES.get(key)
    if got is None:
        if len(_LETTER_CLASSES) > 1_000:
            _LETTER_CLASSES.clear()
        got = _LETTER_CLASSES[key] = _letter_classes(distinct, atoms, exclusive)
    return list(got)


_LETTER_CLASSES: dict[tuple[frozenset[Guard], tuple[str, ...], bool], tuple[int, ...]] = {}


def _letter_classes(
    distinct: list[Guard], atoms: Sequence[str], exclusive: bool
) -> tuple[int, ...]:
    if exclusive or len(atoms) <= _ENUMERATE_LIMIT:
        if not distinct:
            return (0,)
        count = len(atoms) + 1 if exclusive else 1 << len(atoms)
        if count * len(distinct) <= _SMALL:
            return _refined_classes(distinct, len(atoms), exclusive)
        letters = np.array(
            exclusive_letters(atoms) if exclusive else range(1 << len(atoms)), dtype=np.int64
        )
        # a letter's class is its column of the table, packed into bytes (np.unique(table,
        # axis=0), which sorted rows of 1024 fields, took 90 ms of response(5)'s 250)
        packed = np.packbits(_satisfying_table(distinct, letters.tolist()), axis=0)
        column: dict[bytes, int] = {}
        for i, row in enumerate(np.ascontiguousarray(packed.T)):
            column.setdefault(row.tobytes(), i)
        return tuple(sorted(int(letters[i]) for i in column.values()))
    # symbolic refinement of the alphabet into regions on which every guard is constant
    regions = letter_regions(distinct, atoms)
    assert regions is not None  # no limit
    picks = [r.pick() for r in regions]
    return tuple(sorted(m for m in picks if m is not None))


def _refined_classes(distinct: Sequence[Guard], k: int, exclusive: bool) -> tuple[int, ...]:
    """:func:`_letter_classes` for few letters: the letters (all ``2^k``, or the
    exclusive ones) as the bits of one integer, each guard's letters computed cube by
    cube from each atom's letters, and the partition refined guard by guard; each
    class is represented by its first letter (the least: the letters are in increasing
    order), the representatives sorted. The same classes as comparing the letters'
    columns of truth values, and cheaper (a few integer operations per cube)."""
    letters = _letters(k, exclusive)
    holding = _holding(k, exclusive)  # holding[i]: the letters holding atom i
    everything = (1 << len(letters)) - 1
    blocks = [everything]
    for g in distinct:
        read = 0
        for p, n in g.cubes:
            cube = everything
            while p:
                b = p & -p
                p ^= b
                cube &= holding[b.bit_length() - 1]
            while n:
                b = n & -n
                n ^= b
                cube &= ~holding[b.bit_length() - 1]
            read |= cube
        if read and read != everything:
            blocks = [part for x in blocks for part in (x & read, x & ~read) if part]
    return tuple(sorted(letters[(x & -x).bit_length() - 1] for x in blocks))


def _letters(k: int, exclusive: bool) -> Sequence[int]:
    # the letters over k atoms, or the exclusive ones (as exclusive_letters orders them)
    return (0, *(1 << i for i in range(k))) if exclusive else range(1 << k)


@functools.lru_cache(maxsize=64)
def _holding(k: int, exclusive: bool) -> tuple[int, ...]:
    """Per atom ``i < k``: the letters that hold it, as bits over the indices of the
    letters (all ``2^k``, or the exclusive ones)."""
    letters = _letters(k, exclusive)
    return tuple(sum(1 << j for j, m in enumerate(letters) if m >> i & 1) for i in range(k))


def _satisfying_table(guards: Sequence[Guard], letters: Sequence[int]) -> np.ndarray:
    """The boolean matrix ``t[j, i]``: ``letters[i]`` (a bitmask) satisfies ``guards[j]``.

    All cubes of all guards at once, in the narrowest unsigned integers that hold the
    masks; each guard's cubes, consecutive rows, are OR-ed as packed bits.

    Examples
    --------
    >>> atoms = ("a", "b")
    >>> gs = [Guard.parse("a", atoms), Guard.parse("a & b | !a & !b", atoms), Guard.false(atoms)]
    >>> _satisfying_table(gs, range(4)).astype(int).tolist()
    [[0, 1, 0, 1], [1, 0, 0, 1], [0, 0, 0, 0]]
    """
    pos, neg, owner = [], [], []
    for j, g in enumerate(guards):
        for p, n in g.cubes:
            pos.append(p)
            neg.append(n)
            owner.append(j)
    nl = len(letters)
    table = np.zeros((len(guards), nl), dtype=bool)
    if not owner or not nl:
        return table
    width = max(max(letters), max(pos), max(neg)).bit_length()
    dtype = next(
        (t for t in (np.uint16, np.uint32, np.uint64) if width <= 8 * t().itemsize), object
    )
    letters_arr = np.array(list(letters), dtype=dtype)[None, :]
    own = np.array(owner)
    starts = np.flatnonzero(np.r_[True, own[1:] != own[:-1]])
    step = max(1, _CHUNK // nl)  # cubes per chunk: at most _CHUNK entries at once
    packed = []
    for lo in range(0, len(owner), step):
        p_arr = np.array(pos[lo : lo + step], dtype=dtype)[:, None]
        n_arr = np.array(neg[lo : lo + step], dtype=dtype)[:, None]
        hit = ((letters_arr & p_arr) == p_arr) & ((letters_arr & n_arr) == 0)
        packed.append(np.packbits(hit, axis=1))
    rows = np.bitwise_or.reduceat(np.concatenate(packed), starts, axis=0)
    table[own[starts]] = np.unpackbits(rows, axis=1, count=nl).astype(bool)
    return table


def letter_bits(guards: Sequence[Guard], letters: Sequence[int]) -> dict[Guard, int]:
    """For each guard, the set of letter classes it reads, as a bitset over the indices
    of ``letters``: a cube's set is the intersection of its literals' sets.

    Examples
    --------
    >>> atoms = ("a", "b")
    >>> a, b = Guard.parse("a", atoms), Guard.parse("b", atoms)
    >>> letters = letter_classes([a, b], atoms)        # the four letters 0, a, b, ab
    >>> {str(g): bin(x) for g, x in letter_bits([a, b], letters).items()}
    {'a': '0b1010', 'b': '0b1100'}
    """
    key = tuple(letters)
    known = _LETTER_BITS.get(key)
    if known is None:
        if len(_LETTER_BITS) >= 64:
            _LETTER_BITS.clear()
        known = _LETTER_BITS[key] = {}
    elif len(known) > 100_000:
        known.clear()
    out: dict[Guard, int] = {}
    missing = []
    for g in guards:
        got = known.get(g)
        if got is None:
            missing.append(g)
        else:
            out[g] = got
    if missing:
        for g, b in _letter_bits(missing, letters).items():
            known[g] = out[g] = b
    return out


# per tuple of letter classes, the letter sets of the guards met so far: the stages of a
# translation (determinism, simulation, pruning) ask again for the same guards
_LETTER_BITS: dict[tuple[int, ...], dict[Guard, int]] = {}


def _letter_bits(guards: Sequence[Guard], letters: Sequence[int]) -> dict[Guard, int]:
    everything = (1 << len(letters)) - 1
    per_atom: dict[int, int] = {}  # atom bit -> the letters holding it

    def holding(bit: int) -> int:
        got = per_atom.get(bit)
        if got is None:
            got = per_atom[bit] = sum(1 << i for i, m in enumerate(letters) if m & bit)
        return got

    out: dict[Guard, int] = {}
    for g in guards:
        if g in out:
            continue
        total = 0
        for p, n in g.cubes:
            cube = everything
            while p and cube:
                b = p & -p
                p ^= b
                cube &= holding(b)
            while n and cube:
                b = n & -n
                n ^= b
                cube &= ~holding(b)
            total |= cube
        out[g] = total
    return out
