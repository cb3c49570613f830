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

import re
from collections.abc import Callable, Iterable, Iterator, Sequence
from dataclasses import dataclass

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
    uniq = {(p, n) for p, n in cubes if p & n == 0}
    if (0, 0) in uniq:
        return ((0, 0),)
    by_size = sorted(uniq, key=lambda c: (c[0].bit_count() + c[1].bit_count(), c))
    kept: list[Cube] = []
    for p, n in by_size:
        if not any(kp & p == kp and kn & n == kn for kp, kn in kept):
            kept.append((p, n))
    return tuple(sorted(kept))


def _complement(cubes: tuple[Cube, ...], care: int) -> list[Cube]:
    """Complement of a DNF by Shannon expansion on the variables in ``care``."""
    if not cubes:
        return [(0, 0)]
    if any(p == 0 and n == 0 for p, n in cubes):
        return []
    if len(cubes) == 1:
        p, n = cubes[0]
        out: list[Cube] = []
        for i in range(max(p, n).bit_length()):
            b = 1 << i
            if p & b:
                out.append((0, b))
            elif n & b:
                out.append((b, 0))
        return out
    # split on the variable that occurs in most cubes
    best, best_count = 0, -1
    rest = care
    while rest:
        b = rest & -rest
        rest ^= b
        count = sum(1 for p, n in cubes if (p | n) & b)
        if count > best_count:
            best, best_count = b, count
    pos = tuple((p & ~best, n) for p, n in cubes if not n & best)
    neg = tuple((p, n & ~best) for p, n in cubes if not p & best)
    res = [(p | best, n) for p, n in _complement(pos, care & ~best)]
    res += [(p, n | best) for p, n in _complement(neg, care & ~best)]
    return res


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

    def __post_init__(self) -> None:
        atoms = tuple(self.atoms)
        limit = 1 << len(atoms)
        cubes = tuple((int(p), int(n)) for p, n in self.cubes)
        for p, n in cubes:
            if p < 0 or n < 0 or p >= limit or n >= limit:
                raise AutomatonError(
                    f"guard cube ({p}, {n}) uses a bit outside the {len(atoms)} atoms {atoms}"
                )
        object.__setattr__(self, "atoms", atoms)
        object.__setattr__(self, "cubes", _absorb(cubes))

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
        atoms = tuple(atoms)
        index = {a: i for i, a in enumerate(atoms)}

        def atom(tok: str) -> Guard:
            if tok.startswith('"'):
                tok = tok[1:-1]
            if tok not in index:
                raise AutomatonError(f"unknown atom {tok!r} in guard {text!r}; atoms: {atoms}")
            return cls(((1 << index[tok], 0),), atoms)

        return parse_boolean(text, atoms, atom)

    # --- queries -------------------------------------------------------------------------

    @property
    def is_true(self) -> bool:
        """Whether every letter satisfies the guard (exact, not only syntactic)."""
        if self.cubes == ((0, 0),):
            return True
        return not _complement(self.cubes, (1 << len(self.atoms)) - 1)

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
        return Guard(
            tuple((p1 | p2, n1 | n2) for p1, n1 in self.cubes for p2, n2 in other.cubes),
            self.atoms,
        )

    def __or__(self, other: Guard) -> Guard:
        self._check_same(other)
        return Guard(self.cubes + other.cubes, self.atoms)

    def __invert__(self) -> Guard:
        return Guard(
            tuple(_complement(self.cubes, (1 << len(self.atoms)) - 1)), self.atoms
        ).minimize()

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
        for p, n in self.cubes:
            used |= p | n
        vars_ = [i for i in range(len(self.atoms)) if used >> i & 1]
        k = len(vars_)
        if k > 8:
            return self
        # minterms over the support variables (local bit j = atom vars_[j])
        local = {v: 1 << j for j, v in enumerate(vars_)}

        def loc(m: int) -> int:
            return sum(local[v] for v in vars_ if m >> v & 1)

        lc = [(loc(p), loc(n)) for p, n in self.cubes]
        full = (1 << k) - 1
        minterms = [m for m in range(1 << k) if any(m & p == p and not m & n for p, n in lc)]
        if len(minterms) == 1 << k:
            return Guard.true(self.atoms)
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

_TOKEN = re.compile(
    r"\s*(?:(?P<op>&&|\|\||[&|!()~])|(?P<atom>\"[^\"]*\"|@[A-Za-z0-9_.-]+|[A-Za-z0-9_.]+))"
)


def parse_boolean(text: str, atoms: tuple[str, ...], atom: Callable[[str], Guard]) -> Guard:
    """Parse a Boolean expression; ``atom(token)`` turns a non-operator token into a Guard.

    Grammar: ``|``/``||`` lowest, then ``&``/``&&``, then ``!``/``~``, parentheses;
    ``t``/``true``/``1`` and ``f``/``false``/``0`` are the constants (``t``/``f`` only when
    not an atom name). Raises :class:`AutomatonError` with the offending position.
    """
    tokens: list[tuple[str, str, int]] = []
    pos = 0
    while pos < len(text):
        if text[pos:].strip() == "":
            break
        m = _TOKEN.match(text, pos)
        if not m:
            raise AutomatonError(f"unexpected character {text[pos:].strip()[0]!r} in {text!r}")
        kind = "op" if m.group("op") else "atom"
        tokens.append((kind, m.group(kind), m.start(kind)))
        pos = m.end()
    i = 0

    def peek() -> str | None:
        return tokens[i][1] if i < len(tokens) else None

    def expect_end() -> None:
        if i < len(tokens):
            raise AutomatonError(f"unexpected {tokens[i][1]!r} in {text!r}")

    def disj() -> Guard:
        nonlocal i
        g = conj()
        while peek() in ("|", "||"):
            i += 1
            g = g | conj()
        return g

    def conj() -> Guard:
        nonlocal i
        g = unary()
        while peek() in ("&", "&&"):
            i += 1
            g = g & unary()
        return g

    def unary() -> Guard:
        nonlocal i
        tok = peek()
        if tok is None:
            raise AutomatonError(f"unexpected end of expression in {text!r}")
        if tok in ("!", "~"):
            i += 1
            return ~unary()
        if tok == "(":
            i += 1
            g = disj()
            if peek() != ")":
                raise AutomatonError(f"missing ')' in {text!r}")
            i += 1
            return g
        if tokens[i][0] != "atom":
            raise AutomatonError(f"unexpected {tok!r} in {text!r}")
        i += 1
        if tok in ("true", "1") or (tok == "t" and "t" not in atoms):
            return Guard.true(atoms)
        if tok in ("false", "0") or (tok == "f" and "f" not in atoms):
            return Guard.false(atoms)
        result: Guard = atom(tok)
        return result

    g = disj()
    expect_end()
    return g
