"""Edge guards: Boolean functions over the atomic propositions, in disjunctive normal form.

A :class:`Guard` is a disjunction of cubes; a cube is a conjunction of literals stored as a
pair of bitmasks ``(pos, neg)`` over the automaton's atoms (bit ``i`` is ``atoms[i]``). A
letter, the set of atoms that are true, is likewise a bitmask, so a cube accepts a letter
``m`` when ``m & pos == pos`` and ``m & neg == 0``: evaluation costs two integer operations
per cube.

Guards are kept in a canonical-enough form (cubes sorted, duplicates and absorbed cubes
removed) so that structural equality is meaningful and a guard survives a round trip through
HOA. :meth:`Guard.minimize` additionally finds a small cover from the prime implicants.

Examples
--------
>>> g = Guard.parse("a & !b | c", ("a", "b", "c"))
>>> str(g)
'(a & !b) | c'
>>> g.evaluate({"a"}), g.evaluate({"a", "b"}), g.evaluate({"b", "c"})
(True, False, True)
>>> str(~g)
'(!a & !c) | (b & !c)'
"""

from __future__ import annotations

import functools
import re
from collections.abc import Callable, Iterable, Iterator, Sequence
from dataclasses import dataclass, field

from ltlcomm.errors import AutomatonError

__all__ = ["Cube", "Guard", "exclusive_letters", "letter_mask", "mask_letter"]

Cube = tuple[int, int]
"""A conjunction of literals: ``(pos, neg)`` bitmasks of the positive and negated atoms."""


def letter_mask(letter: Iterable[str], atoms: Sequence[str]) -> int:
    """Return the bitmask of a letter (the atoms that are true); other names are ignored.

    Examples
    --------
    >>> letter_mask({"b", "zz"}, ("a", "b"))
    2
    """
    if isinstance(letter, str):
        # a bare string is one atom name, not an iterable of one-character names
        letter = (letter,)
    names = set(letter)
    mask = 0
    for i, a in enumerate(atoms):
        if a in names:
            mask |= 1 << i
    return mask


def mask_letter(mask: int, atoms: Sequence[str]) -> frozenset[str]:
    """Return the letter (frozenset of true atoms) of a bitmask.

    Examples
    --------
    >>> sorted(mask_letter(5, ("a", "b", "c")))
    ['a', 'c']
    """
    return frozenset(a for i, a in enumerate(atoms) if mask >> i & 1)


def exclusive_letters(atoms: Sequence[str]) -> tuple[int, ...]:
    """Return the masks of the exclusive letters: the empty letter, then each singleton.

    Examples
    --------
    >>> exclusive_letters(("a", "b", "c"))
    (0, 1, 2, 4)
    """
    return (0, *(1 << i for i in range(len(atoms))))


def _absorb(cubes: Iterable[Cube]) -> tuple[Cube, ...]:
    # Drop contradictory cubes, duplicates, and cubes implied by a more general cube.
    # Only a cube with fewer literals can absorb another, so each cube is checked against
    # the kept cubes of smaller size only: by a scan, or, when its own literals are few,
    # by looking up each of their subsets (a hash probe each). A disjunction of cubes of
    # one size (Spot's DNF labels) costs one pass.
    uniq = {(p, n) for p, n in cubes if p & n == 0}
    if (0, 0) in uniq:
        return ((0, 0),)
    if len(uniq) <= 1:
        return tuple(uniq)
    by_size = sorted(uniq, key=lambda c: (c[0].bit_count() + c[1].bit_count(), c))
    kept: list[Cube] = []
    kept_set: set[Cube] = set()
    smaller = 0  # kept[:smaller] are the kept cubes with fewer literals than the current
    size = -1
    for p, n in by_size:
        k = p.bit_count() + n.bit_count()
        if k != size:
            size, smaller = k, len(kept)
        if smaller and _absorbed(p, n, k, kept, smaller, kept_set):
            continue
        kept.append((p, n))
        kept_set.add((p, n))
    return tuple(sorted(kept))


def _used(cubes: tuple[Cube, ...]) -> int:
    """The atoms (a bitmask) the cubes mention."""
    used = 0
    for p, n in cubes:
        used |= p | n
    return used


def _absorbed(p: int, n: int, k: int, kept: list[Cube], smaller: int, kept_set: set[Cube]) -> bool:
    if k < 20 and 1 << k < smaller:
        lits = _bits(p | n)
        for sub in range(1 << k):
            sp = sn = 0
            for j, b in enumerate(lits):
                if sub >> j & 1:
                    if p & b:
                        sp |= b
                    else:
                        sn |= b
            if (sp, sn) in kept_set and (sp, sn) != (p, n):
                return True
        return False
    for i in range(smaller):
        kp, kn = kept[i]
        if kp & p == kp and kn & n == kn:
            return True
    return False


def _bits(m: int) -> list[int]:
    out = []
    while m:
        b = m & -m
        out.append(b)
        m ^= b
    return out


def bit_indices(x: int) -> list[int]:
    """The indices of the set bits of ``x``, in increasing order.

    >>> bit_indices(0b10110)
    [1, 2, 4]
    """
    out = []
    while x:
        low = x & -x
        out.append(low.bit_length() - 1)
        x ^= low
    return out


def _complement_iter(cubes: tuple[Cube, ...], care: int) -> Iterator[Cube]:
    """Complement of a DNF by Shannon expansion on the variables in ``care``, cube by cube.

    An explicit stack of (cubes, care, fixed literals) replaces the recursion, so the
    depth of the expansion (one level per variable) is not bounded by Python's stack.
    """
    stack: list[tuple[tuple[Cube, ...], int, int, int]] = [(cubes, care, 0, 0)]
    while stack:
        cs, care_left, fp, fn = stack.pop()
        if not cs:
            yield (fp, fn)
            continue
        if any(p == 0 and n == 0 for p, n in cs):
            continue
        if len(cs) == 1:
            p, n = cs[0]
            for i in range(max(p, n).bit_length()):
                b = 1 << i
                if p & b:
                    yield (fp, fn | b)
                elif n & b:
                    yield (fp | b, fn)
            continue
        # split on the variable that occurs in most cubes
        best, best_count = 0, -1
        rest = care_left
        while rest:
            b = rest & -rest
            rest ^= b
            count = sum(1 for p, n in cs if (p | n) & b)
            if count > best_count:
                best, best_count = b, count
        pos = tuple((p & ~best, n) for p, n in cs if not n & best)
        neg = tuple((p, n & ~best) for p, n in cs if not p & best)
        # the positive branch's cubes come first, as in the recursive formulation
        stack.append((neg, care_left & ~best, fp, fn | best))
        stack.append((pos, care_left & ~best, fp | best, fn))


def _complement(cubes: tuple[Cube, ...], care: int, max_cubes: int | None = None) -> list[Cube]:
    """Complement of a DNF; more than ``max_cubes`` cubes raise :class:`AutomatonError`."""
    out: list[Cube] = []
    for c in _complement_iter(cubes, care):
        out.append(c)
        if max_cubes is not None and len(out) > max_cubes:
            raise AutomatonError(
                f"the complement of a guard of {len(cubes)} cubes has more than {max_cubes} cubes"
            )
    return out


@dataclass(frozen=True, slots=True)
class Guard:
    """A Boolean function over ``atoms``, as a disjunction of cubes.

    Parameters
    ----------
    cubes
        The cubes ``(pos, neg)``; they are normalised (contradictions, duplicates and
        absorbed cubes removed, sorted). No cube means ``false``; the cube ``(0, 0)`` is
        ``true``.
    atoms
        The atom names, in bit order.

    Examples
    --------
    >>> Guard(((1, 2),), ("a", "b"))
    Guard('a & !b')
    >>> Guard.true(("a",)).is_true, Guard.false(("a",)).is_false
    (True, True)
    """

    cubes: tuple[Cube, ...]
    atoms: tuple[str, ...]
    # the hash, computed once (guards are dictionary keys everywhere in the reductions);
    # never pickled: string hashes differ between processes
    _hash: int = field(init=False, repr=False, compare=False, default=0)

    def __hash__(self) -> int:
        return self._hash

    def __reduce__(self) -> tuple[type[Guard], tuple[tuple[Cube, ...], tuple[str, ...]]]:
        return (Guard, (self.cubes, self.atoms))

    def __post_init__(self) -> None:
        atoms = tuple(self.atoms)
        limit = 1 << len(atoms)
        checked = []  # (a loop, not a generator: guards are built everywhere)
        for p, n in self.cubes:
            if type(p) is not int or type(n) is not int:
                p, n = int(p), int(n)  # numpy integers, bools
            if p < 0 or n < 0 or p >= limit or n >= limit:
                raise AutomatonError(
                    f"guard cube ({p}, {n}) uses a bit outside the {len(atoms)} atoms {atoms}"
                )
            checked.append((p, n))
        object.__setattr__(self, "atoms", atoms)
        if len(checked) == 1:  # what _absorb gives one cube
            p, n = checked[0]
            cubes: tuple[Cube, ...] = () if p & n else ((p, n),)
        else:
            cubes = _absorb(checked)
        object.__setattr__(self, "cubes", cubes)
        object.__setattr__(self, "_hash", hash((cubes, atoms)))

    # --- construction ------------------------------------------------------------------

    @classmethod
    def true(cls, atoms: Sequence[str]) -> Guard:
        """The guard that every letter satisfies."""
        return cls(((0, 0),), tuple(atoms))

    @classmethod
    def false(cls, atoms: Sequence[str]) -> Guard:
        """The guard that no letter satisfies."""
        return cls((), tuple(atoms))

    @classmethod
    def literal(cls, atom: str, atoms: Sequence[str], positive: bool = True) -> Guard:
        """The guard ``atom`` (or ``!atom`` when ``positive`` is false)."""
        atoms = tuple(atoms)
        if atom not in atoms:
            raise AutomatonError(f"atom {atom!r} is not one of the atoms {atoms}")
        b = 1 << atoms.index(atom)
        return cls(((b, 0) if positive else (0, b),), atoms)

    @classmethod
    def from_masks(cls, masks: Iterable[int], atoms: Sequence[str]) -> Guard:
        """The guard satisfied exactly by the given letters (bitmasks), minimised.

        Examples
        --------
        >>> str(Guard.from_masks([1, 3], ("a", "b")))
        'a'
        """
        atoms = tuple(atoms)
        full = (1 << len(atoms)) - 1
        return cls(tuple((m, full & ~m) for m in set(masks)), atoms).minimize()

    @classmethod
    def parse(cls, text: str, atoms: Sequence[str]) -> Guard:
        """Parse a Boolean formula in Spot syntax (``!``, ``&``, ``|``, parentheses,
        ``true``/``false``/``1``/``0``, ``&&``/``||`` also accepted) over ``atoms``.

        Raises
        ------
        AutomatonError
            On a syntax error or an atom not in ``atoms``.

        Examples
        --------
        >>> str(Guard.parse("!(a | b)", ("a", "b")))
        '!a & !b'
        """
        from ltlcomm.omega import boolexpr as bx

        atoms = tuple(atoms)

        def fail(message: str, line: int) -> AutomatonError:
            return AutomatonError(f"{message} in {text!r}")

        def primary(cur: bx.Cursor) -> bx.Expr:
            tok = cur.next("an operand")
            if tok.kind != "atom":  # pragma: no cover - parse_infix hands over atoms only
                raise cur.fail(f"unexpected {tok.value!r}")
            name = tok.value
            if name in ("true", "1") or (name == "t" and "t" not in atoms):
                return bx.Const(True)
            if name in ("false", "0") or (name == "f" and "f" not in atoms):
                return bx.Const(False)
            return bx.Var(name[1:-1] if name.startswith('"') else name)

        cur = bx.Cursor(bx.tokenize(text, bx.ATOM_PATTERN, fail), fail)
        expr = bx.parse_infix(cur, primary=primary, what="the expression")
        if cur.peek() is not None:
            raise cur.fail(f"unexpected {cur.value()!r}")
        return bx.to_guard(expr, atoms, fail=fail)

    # --- queries -------------------------------------------------------------------------

    @property
    def is_true(self) -> bool:
        """Whether every letter satisfies the guard (exact, not only syntactic)."""
        if self.cubes == ((0, 0),):
            return True
        # one cube of the complement is enough to say no
        return next(_complement_iter(self.cubes, (1 << len(self.atoms)) - 1), None) is None

    @property
    def is_false(self) -> bool:
        """Whether no letter satisfies the guard."""
        return not self.cubes

    @property
    def support(self) -> frozenset[str]:
        """The atoms that occur in the guard."""
        used = 0
        for p, n in self.cubes:
            used |= p | n
        return mask_letter(used, self.atoms)

    def evaluate_mask(self, mask: int) -> bool:
        """Whether the letter with bitmask ``mask`` satisfies the guard."""
        return any(mask & p == p and not mask & n for p, n in self.cubes)

    def evaluate(self, letter: Iterable[str], atoms: Sequence[str] | None = None) -> bool:
        """Whether a letter (an iterable of the true atom names) satisfies the guard.

        ``atoms`` defaults to the guard's own atoms; names outside them are ignored.

        Examples
        --------
        >>> Guard.parse("a & !b", ("a", "b")).evaluate(["a", "other"])
        True
        """
        if atoms is not None and tuple(atoms) != self.atoms:
            return self.with_atoms(tuple(atoms)).evaluate(letter)
        return self.evaluate_mask(letter_mask(letter, self.atoms))

    def masks(self, alphabet: Iterable[int] | None = None) -> Iterator[int]:
        """The letters (bitmasks) that satisfy the guard, among ``alphabet`` (default: all)."""
        if alphabet is None:
            alphabet = range(1 << len(self.atoms))
        for m in alphabet:
            if self.evaluate_mask(m):
                yield m

    def implies(self, other: Guard) -> bool:
        """Whether every letter satisfying ``self`` satisfies ``other``."""
        return (self & ~other).is_false

    def intersects(self, other: Guard) -> bool:
        """Whether some letter satisfies both guards."""
        return not (self & other).is_false

    def pick(self) -> int | None:
        """A letter (bitmask) satisfying the guard with as few true atoms as possible."""
        if not self.cubes:
            return None
        return min((p for p, _ in self.cubes), key=lambda p: (p.bit_count(), p))

    # --- operations ----------------------------------------------------------------------

    def _check_same(self, other: Guard) -> None:
        if self.atoms != other.atoms:
            raise AutomatonError(
                f"guards over different atoms {self.atoms} and {other.atoms}; "
                "re-express one with with_atoms() first"
            )

    def __and__(self, other: Guard) -> Guard:
        self._check_same(other)
        cubes = tuple((p1 | p2, n1 | n2) for p1, n1 in self.cubes for p2, n2 in other.cubes)
        if _used(self.cubes) & _used(other.cubes):
            return Guard(cubes, self.atoms)
        # disjoint supports (the products of independent automata): the cross product of
        # two normal forms is one already (no contradiction, no duplicate, and a cube
        # absorbs another only if each factor's does), once sorted
        out = object.__new__(Guard)
        cubes = tuple(sorted(cubes))
        object.__setattr__(out, "atoms", self.atoms)
        object.__setattr__(out, "cubes", cubes)
        object.__setattr__(out, "_hash", hash((cubes, self.atoms)))
        return out

    def __or__(self, other: Guard) -> Guard:
        self._check_same(other)
        return Guard(self.cubes + other.cubes, self.atoms)

    def __invert__(self) -> Guard:
        return self.invert()

    def invert(self, *, max_cubes: int | None = None) -> Guard:
        """The complement ``~self``, minimised; with ``max_cubes``, refuse a large one.

        Raises
        ------
        AutomatonError
            When the complement has more than ``max_cubes`` cubes before minimisation.

        Examples
        --------
        >>> str(Guard.parse("a & b", ("a", "b")).invert(max_cubes=4))
        '!a | !b'
        """
        cubes = _complement(self.cubes, (1 << len(self.atoms)) - 1, max_cubes)
        return Guard(tuple(cubes), self.atoms).minimize()

    def with_atoms(self, atoms: Sequence[str]) -> Guard:
        """Re-express the guard over another atom order (a superset of its support).

        Examples
        --------
        >>> str(Guard.parse("a & !b", ("a", "b")).with_atoms(("b", "c", "a")))
        '!b & a'
        """
        atoms = tuple(atoms)
        if atoms == self.atoms:
            return self
        pos = {a: i for i, a in enumerate(atoms)}
        missing = self.support - set(atoms)
        if missing:
            raise AutomatonError(
                f"guard {self} uses atoms {sorted(missing)} that are not among {atoms}"
            )
        bits = [1 << pos[a] if a in pos else 0 for a in self.atoms]

        def remap(m: int) -> int:
            out = 0
            i = 0
            while m:
                if m & 1:
                    out |= bits[i]
                m >>= 1
                i += 1
            return out

        return Guard(tuple((remap(p), remap(n)) for p, n in self.cubes), atoms)

    def rename(self, mapping: dict[str, str]) -> Guard:
        """The same guard with atoms renamed (same bit order)."""
        return Guard(self.cubes, tuple(mapping.get(a, a) for a in self.atoms))

    def restrict_exclusive(self) -> Guard:
        """A guard that agrees with this one on the exclusive letters and is small there.

        Exclusive letters are the empty letter and the singletons. If the empty letter is
        accepted, the result is the single cube "none of the rejected atoms"; otherwise the
        disjunction of the accepted atoms. Outside the exclusive letters the result may
        differ from ``self``.

        Examples
        --------
        >>> atoms = ("a", "b", "c")
        >>> str(Guard.parse("a & !b | c", atoms).restrict_exclusive())
        'a | c'
        >>> str(Guard.parse("!b", atoms).restrict_exclusive())
        '!b'
        """
        return _restricted(self)

    def _restrict_exclusive(self) -> Guard:
        accepted = [m for m in exclusive_letters(self.atoms) if self.evaluate_mask(m)]
        if not accepted:
            return Guard.false(self.atoms)
        if accepted[0] == 0:
            full = (1 << len(self.atoms)) - 1
            rejected = full & ~sum(accepted)
            return Guard(((0, rejected),), self.atoms)
        return Guard(tuple((m, 0) for m in accepted), self.atoms)

    def minimize(self) -> Guard:
        """An equivalent guard covered by prime implicants (Quine-McCluskey on the support).

        The support is small in practice; above 8 atoms in the support only absorption
        is applied.
        """
        if len(self.cubes) <= 1:
            return self
        used = 0
        apart = True  # no two cubes share an atom
        for p, n in self.cubes:
            if used & (p | n):
                apart = False
            used |= p | n
        if apart:
            # cubes over disjoint atoms (``a | b | c & d``) are the only prime implicants,
            # each essential, so they are the one minimal cover: an implicant must contain
            # one of them whole, else an assignment of each cube's own atoms falsifies
            # every cube without contradicting the implicant
            return self
        vars_ = [i for i in range(len(self.atoms)) if used >> i & 1]
        k = len(vars_)
        if k > 8:
            return self
        # minterms over the support variables (local bit j = atom vars_[j])
        local = {v: 1 << j for j, v in enumerate(vars_)}

        def loc(m: int) -> int:
            return sum(local[v] for v in vars_ if m >> v & 1)

        full = (1 << k) - 1
        found: set[int] = set()
        for p0, n0 in self.cubes:
            p, n = loc(p0), loc(n0)
            free = full & ~(p | n)
            sub = 0
            while True:  # the cube's minterms: p with every subset of its free variables
                found.add(p | sub)
                if sub == free:
                    break
                sub = (sub - free) & free
        minterms = sorted(found)
        if len(minterms) == 1 << k:
            return Guard.true(self.atoms)
        cover = _prime_cover(k, tuple(minterms))
        out: list[Cube] = []
        for v, d in cover:
            care = full & ~d
            p = n = 0
            for j, var in enumerate(vars_):
                if care >> j & 1:
                    if v >> j & 1:
                        p |= 1 << var
                    else:
                        n |= 1 << var
            out.append((p, n))
        return Guard(tuple(out), self.atoms)

    # --- printing ------------------------------------------------------------------------

    def _cube_text(self, cube: Cube, lit: Callable[[int, bool], str], conj: str) -> str:
        p, n = cube
        parts = []
        for i in range(len(self.atoms)):
            if p >> i & 1:
                parts.append(lit(i, True))
            elif n >> i & 1:
                parts.append(lit(i, False))
        return conj.join(parts)

    def _text(
        self, lit: Callable[[int, bool], str], conj: str, disj: str, true: str, false: str
    ) -> str:
        if not self.cubes:
            return false
        if self.cubes == ((0, 0),):
            return true
        texts = [self._cube_text(c, lit, conj) for c in self.cubes]
        if len(texts) == 1:
            return texts[0]
        return disj.join(f"({t})" if conj in t else t for t in texts)

    def __str__(self) -> str:
        def lit(i: int, pos: bool) -> str:
            name = self.atoms[i]
            if not re.fullmatch(r"[a-z_][A-Za-z0-9_]*", name) or name in _RESERVED:
                name = '"' + name + '"'
            return name if pos else "!" + name

        return self._text(lit, " & ", " | ", "true", "false")

    def __repr__(self) -> str:
        return f"Guard({str(self)!r})"

    def to_hoa(self) -> str:
        """The guard as an HOA label expression (atom indices).

        Examples
        --------
        >>> Guard.parse("a & !b | c", ("a", "b", "c")).to_hoa()
        '(0&!1) | 2'
        """
        return self._text(lambda i, pos: str(i) if pos else f"!{i}", "&", " | ", "t", "f")

    def to_spin(self) -> str:
        """The guard as a Promela expression (as in a never claim)."""

        def lit(i: int, pos: bool) -> str:
            return self.atoms[i] if pos else f"!{self.atoms[i]}"

        return self._text(lit, " && ", " || ", "1", "0")


_RESERVED = frozenset({"true", "false", "F", "G", "U", "R", "W", "M", "X", "V", "xor"})


@functools.lru_cache(maxsize=100_000)
def _restricted(g: Guard) -> Guard:
    """:meth:`Guard.restrict_exclusive`, remembered (the reductions restrict the same
    guards in every round)."""
    return g._restrict_exclusive()


@functools.lru_cache(maxsize=100_000)
def _prime_cover(k: int, minterms: tuple[int, ...]) -> tuple[tuple[int, int], ...]:
    """A cover of ``minterms`` (over ``k`` variables) by prime implicants ``(value,
    dashmask)``: the essential ones first, then greedily. Remembered: guards of the same
    shape over other atoms share one computation."""
    # prime implicants: (value, dashmask) pairs
    current = {(m, 0) for m in minterms}
    primes: set[tuple[int, int]] = set()
    while current:
        merged: set[tuple[int, int]] = set()
        used_terms: set[tuple[int, int]] = set()
        groups: dict[int, list[tuple[int, int]]] = {}
        for t in current:
            groups.setdefault(t[1], []).append(t)
        for _dash, terms in groups.items():
            tset = set(terms)
            for v, d in terms:
                for j in range(k):
                    b = 1 << j
                    if d & b or v & b:
                        continue
                    other = (v | b, d)
                    if other in tset:
                        merged.add((v, d | b))
                        used_terms.add((v, d))
                        used_terms.add(other)
        primes |= current - used_terms
        current = merged
    # greedy cover, essential primes first
    uncovered = set(minterms)
    cover: list[tuple[int, int]] = []

    def covers(pr: tuple[int, int], m: int) -> bool:
        return m & ~pr[1] == pr[0]

    plist = sorted(primes, key=lambda pr: (-pr[1].bit_count(), pr))
    for m in minterms:
        cands = [pr for pr in plist if covers(pr, m)]
        if len(cands) == 1 and cands[0] not in cover:
            cover.append(cands[0])
    for pr in cover:
        uncovered -= {m for m in uncovered if covers(pr, m)}
    while uncovered:
        best = max(plist, key=lambda pr: sum(1 for m in uncovered if covers(pr, m)))
        cover.append(best)
        uncovered -= {m for m in uncovered if covers(best, m)}
    return tuple(cover)
