"""Reader for the LBTT automaton format, as printed by ``lbt`` (and Spot's ``--lbtt``).

The text is whitespace-separated: a header ``<states> <sets>`` (the set count may end in
``t`` for transition-based or ``s`` for state-based acceptance; plain means state-based),
then for each state ``<id> <initial 0|1> <sets...> -1`` (state-based; transition-based
states have no set list) followed by its transitions, each ``<dst> <guard>``
(transition-based: ``<dst> <sets...> -1 <guard>``), and ``-1``. Guards are in prefix
notation: ``t``, ``f``, ``! g``, ``& g h``, ``| g h``, ``i g h`` (implies), ``e g h``
(equivalent), ``^ g h`` (xor), and atoms ``p0``, ``p1``, ... or double-quoted names. State
ids are arbitrary integers; they are renumbered in order of appearance. The acceptance is
generalized Büchi over the sets (no set at all: every run accepts).

Examples
--------
>>> text = '''2 1
... 0 1 -1
... 1 p0
... 0 ! p0
... -1
... 1 0 0 -1
... 1 t
... -1'''
>>> aut = read_lbt(text)                       # F p0
>>> aut.num_states, sorted(aut.accepting), aut.accepts([set()], [{"p0"}])
(2, [1], True)
"""

from __future__ import annotations

import re
from collections.abc import Sequence

from ltlcomm.errors import AutomatonFormatError
from ltlcomm.omega.automaton import BuchiAutomaton, Edge, GeneralizedBuchiAutomaton
from ltlcomm.omega.guard import Guard

__all__ = ["read_lbt"]

_TOKEN = re.compile(r'\s*("(?:[^"\\]|\\.)*"|[^\s"]+)')


def _tokenize(text: str) -> list[tuple[str, int]]:
    toks = []
    for lineno, line in enumerate(text.splitlines(), start=1):
        pos = 0
        while pos < len(line):
            if not line[pos:].strip():
                break
            m = _TOKEN.match(line, pos)
            if m is None:
                raise AutomatonFormatError(f"LBT line {lineno}: unterminated string", line=lineno)
            toks.append((m.group(1), lineno))
            pos = m.end()
    return toks


class _Reader:
    def __init__(self, text: str):
        self.toks = _tokenize(text)
        self.i = 0

    def line(self) -> int:
        if self.i < len(self.toks):
            return self.toks[self.i][1]
        return self.toks[-1][1] if self.toks else 1

    def fail(self, msg: str) -> AutomatonFormatError:
        ln = self.line()
        return AutomatonFormatError(f"LBT line {ln}: {msg}", line=ln)

    def peek(self) -> str | None:
        return self.toks[self.i][0] if self.i < len(self.toks) else None

    def take(self, what: str) -> str:
        tok = self.peek()
        if tok is None:
            raise self.fail(f"unexpected end of input, expected {what}")
        self.i += 1
        return tok

    def integer(self, what: str) -> int:
        tok = self.take(what)
        try:
            return int(tok)
        except ValueError:
            self.i -= 1
            raise self.fail(f"expected {what}, found {tok!r}") from None

    def guard(self) -> tuple:
        tok = self.take("a guard")
        if tok in ("!",):
            return ("not", self.guard())
        if tok in ("&", "|", "i", "e", "^"):
            return (tok, self.guard(), self.guard())
        if tok in ("t", "f"):
            return (tok,)
        if tok.startswith('"'):
            return ("atom", re.sub(r"\\(.)", r"\1", tok[1:-1]))
        if re.fullmatch(r"p[0-9]+", tok):
            return ("atom", tok)
        self.i -= 1
        raise self.fail(f"unexpected {tok!r} in a guard (expected t, f, !, &, |, i, e, ^, pN)")


def _atoms_of(x: tuple, out: list[str]) -> None:
    if x[0] == "atom":
        if x[1] not in out:
            out.append(x[1])
    else:
        for child in x[1:]:
            _atoms_of(child, out)


def _guard(x: tuple, atoms: tuple[str, ...]) -> Guard:
    kind = x[0]
    if kind == "t":
        return Guard.true(atoms)
    if kind == "f":
        return Guard.false(atoms)
    if kind == "atom":
        return Guard.literal(x[1], atoms)
    if kind == "not":
        return ~_guard(x[1], atoms)
    a, b = _guard(x[1], atoms), _guard(x[2], atoms)
    if kind == "&":
        return a & b
    if kind == "|":
        return a | b
    if kind == "i":
        return ~a | b
    if kind == "e":
        return (a & b) | (~a & ~b)
    return (a & ~b) | (~a & b)  # ^


def read_lbt(
    text: str, atoms: Sequence[str] | None = None, *, generalized: bool = False
) -> BuchiAutomaton | GeneralizedBuchiAutomaton:
    """Read an automaton in LBTT format.

    Parameters
    ----------
    text
        The automaton text.
    atoms
        The atom order of the result; by default the atoms in order of first appearance.
    generalized
        Return the :class:`GeneralizedBuchiAutomaton` instead of degeneralizing it.

    Raises
    ------
    AutomatonFormatError
        Malformed text; the message gives the line.
    """
    r = _Reader(text)
    n = r.integer("the number of states")
    sets_tok = r.take("the number of acceptance sets")
    m = re.fullmatch(r"([0-9]+)([st]?)", sets_tok)
    if m is None:
        r.i -= 1
        raise r.fail(f"expected the number of acceptance sets, found {sets_tok!r}")
    num_sets = int(m.group(1))
    transition_based = m.group(2) == "t"
    ids: dict[int, int] = {}
    initial: set[int] = set()
    state_marks: dict[int, frozenset[int]] = {}
    raw_edges: list[tuple[int, int, tuple, frozenset[int], int]] = []

    def index(sid: int) -> int:
        if sid not in ids:
            ids[sid] = len(ids)
        return ids[sid]

    def marks() -> frozenset[int]:
        out: set[int] = set()
        while True:
            k = r.integer("an acceptance set or -1")
            if k == -1:
                return frozenset(out)
            if not 0 <= k < num_sets:
                r.i -= 1
                raise r.fail(f"acceptance set {k} outside 0..{num_sets - 1}")
            out.add(k)

    defined: set[int] = set()
    for _ in range(n):
        sid = r.integer("a state number")
        if sid in defined:
            r.i -= 1
            raise r.fail(f"state {sid} is defined twice")
        defined.add(sid)
        q = index(sid)
        flag = r.integer("the initial flag (0 or 1)")
        if flag not in (0, 1):
            r.i -= 1
            raise r.fail(f"the initial flag must be 0 or 1, found {flag}")
        if flag:
            initial.add(q)
        state_marks[q] = frozenset() if transition_based else marks()
        while True:
            line = r.line()
            dst = r.integer("a destination state or -1")
            if dst == -1:
                break
            edge_marks = marks() if transition_based else frozenset()
            raw_edges.append((q, index(dst), r.guard(), edge_marks, line))
    if r.peek() is not None:
        raise r.fail(f"text after the {n} states: {r.peek()!r}")
    undefined = set(ids) - defined
    if undefined:
        raise AutomatonFormatError(
            f"LBT line {r.line()}: transitions to undefined states {sorted(undefined)}",
            line=r.line(),
        )
    found: list[str] = []
    for *_, g, _, _ in raw_edges:
        _atoms_of(g, found)
    if atoms is None:
        atoms_t = tuple(found)
    else:
        atoms_t = tuple(atoms)
        unknown = [a for a in found if a not in atoms_t]
        if unknown:
            raise AutomatonFormatError(
                f"LBT line 1: atoms {unknown} are not among {atoms_t}", line=1
            )
    names = [str(sid) for sid in ids]
    edges = [Edge(q, _guard(g, atoms_t), d) for q, d, g, _, _ in raw_edges]
    metadata = {"backend": "lbt", "formula": ""}
    if num_sets == 1 and not transition_based and not generalized:
        return BuchiAutomaton(
            num_states=len(ids),
            initial=initial,
            edges=edges,
            atoms=atoms_t,
            names=names,
            accepting={q for q, mk in state_marks.items() if mk},
            metadata=metadata,
        )
    gba = GeneralizedBuchiAutomaton(
        num_states=len(ids),
        initial=initial,
        edges=edges,
        marks=[em | state_marks[q] for q, _, _, em, _ in raw_edges],
        num_sets=num_sets,
        atoms=atoms_t,
        names=names,
        metadata=metadata,
    )
    if generalized:
        return gba
    from ltlcomm.omega.degeneralize import degeneralize

    return degeneralize(gba)
