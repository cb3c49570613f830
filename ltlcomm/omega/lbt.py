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
from ltlcomm.omega import boolexpr as bx
from ltlcomm.omega.automaton import BuchiAutomaton, Edge, GeneralizedBuchiAutomaton

__all__ = ["read_lbt"]

_TOKEN = re.compile(r'(?P<string>"(?:[^"\\\n]|\\.)*")|(?P<word>[^\s"]+)')
_INT = re.compile(r"-?[0-9]{1,18}")


def _fail(message: str, line: int) -> AutomatonFormatError:
    return AutomatonFormatError(f"LBT line {line}: {message}", line=line)


class _Reader(bx.Cursor):
    """The tokens of an LBTT text, read front to back; what the body declares is
    collected in ``ids`` (state id -> number), ``initial``, ``state_marks`` and
    ``raw_edges`` (src, dst, guard, marks, line)."""

    def __init__(self, text: str):
        super().__init__(bx.tokenize(text, _TOKEN, _fail), _fail)
        self.ids: dict[int, int] = {}
        self.initial: set[int] = set()
        self.state_marks: dict[int, frozenset[int]] = {}
        self.raw_edges: list[tuple[int, int, bx.Expr, frozenset[int], int]] = []

    def integer(self, what: str) -> int:
        tok = self.next(what)
        if not _INT.fullmatch(tok.value):
            self.i -= 1
            raise self.fail(f"expected {what}, found {tok.value[:40]!r}")
        return int(tok.value)

    def guard(self) -> bx.Expr:
        return bx.parse_prefix(self, leaf=self.leaf)

    def leaf(self, tok: bx.Token) -> bx.Expr:
        if tok.value in ("t", "f"):
            return bx.Const(tok.value == "t")
        if tok.kind == "string":
            return bx.Var(re.sub(r"\\(.)", r"\1", tok.value[1:-1]), tok.line)
        if re.fullmatch(r"p[0-9]+", tok.value):
            return bx.Var(tok.value, tok.line)
        self.i -= 1
        raise self.fail(
            f"unexpected {tok.value[:40]!r} in a guard (expected t, f, !, &, |, i, e, ^, pN)"
        )

    def header(self) -> tuple[int, int, bool]:
        """``<states> <sets>[s|t]``: the state count, the set count, transition-based."""
        n = self.integer("the number of states")
        sets_tok = self.next("the number of acceptance sets").value
        m = re.fullmatch(r"([0-9]{1,18})([st]?)", sets_tok)
        if m is None:
            self.i -= 1
            raise self.fail(f"expected the number of acceptance sets, found {sets_tok[:40]!r}")
        num_sets = int(m.group(1))
        # Declared sizes are checked against the text before anything is sized by them:
        # each state takes at least three tokens, and a set that no token names is empty
        # (it could only make the language empty), so more sets than tokens is a corrupt
        # header.
        if n < 0 or 3 * n > len(self.toks):
            raise _fail(
                f"the header declares {n} states, but the text has only {len(self.toks)} "
                "tokens (each state needs at least three)",
                self.toks[0].line,
            )
        if num_sets > max(64, len(self.toks)):
            raise _fail(
                f"the header declares {num_sets} acceptance sets, more than the text's "
                f"{len(self.toks)} tokens could use",
                self.toks[1].line,
            )
        return n, num_sets, m.group(2) == "t"

    def index(self, sid: int) -> int:
        """The number of a state id, in order of first appearance."""
        if sid not in self.ids:
            self.ids[sid] = len(self.ids)
        return self.ids[sid]

    def marks(self, num_sets: int) -> frozenset[int]:
        """A list of acceptance sets ended by -1."""
        out: set[int] = set()
        while True:
            k = self.integer("an acceptance set or -1")
            if k == -1:
                return frozenset(out)
            if not 0 <= k < num_sets:
                self.i -= 1
                raise self.fail(f"acceptance set {k} outside 0..{num_sets - 1}")
            out.add(k)

    def body(self, n: int, num_sets: int, transition_based: bool) -> None:
        """The ``n`` states, each with its transitions, and nothing after them."""
        defined: set[int] = set()
        for _ in range(n):
            sid = self.integer("a state number")
            if sid in defined:
                self.i -= 1
                raise self.fail(f"state {sid} is defined twice")
            defined.add(sid)
            self.state(self.index(sid), num_sets, transition_based)
        if self.peek() is not None:
            raise self.fail(f"text after the {n} states: {(self.value() or '')[:40]!r}")
        undefined = set(self.ids) - defined
        if undefined:
            raise AutomatonFormatError(
                f"LBT line {self.line()}: transitions to undefined states {sorted(undefined)}",
                line=self.line(),
            )

    def state(self, q: int, num_sets: int, transition_based: bool) -> None:
        """One state after its id: the initial flag, its sets, its transitions, -1."""
        flag = self.integer("the initial flag (0 or 1)")
        if flag not in (0, 1):
            self.i -= 1
            raise self.fail(f"the initial flag must be 0 or 1, found {flag}")
        if flag:
            self.initial.add(q)
        self.state_marks[q] = frozenset() if transition_based else self.marks(num_sets)
        while True:
            line = self.line()
            dst = self.integer("a destination state or -1")
            if dst == -1:
                break
            edge_marks = self.marks(num_sets) if transition_based else frozenset()
            self.raw_edges.append((q, self.index(dst), self.guard(), edge_marks, line))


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
    n, num_sets, transition_based = r.header()
    r.body(n, num_sets, transition_based)
    raw_edges, state_marks = r.raw_edges, r.state_marks
    atoms_t = bx.resolve_atoms((g for _, _, g, _, _ in raw_edges), atoms, _fail)
    names = [str(sid) for sid in r.ids]
    edges = [Edge(q, bx.to_guard(g, atoms_t, fail=_fail), d) for q, d, g, _, _ in raw_edges]
    metadata = {"backend": "lbt", "formula": ""}
    if num_sets == 1 and not transition_based and not generalized:
        return BuchiAutomaton(
            num_states=len(r.ids),
            initial=r.initial,
            edges=edges,
            atoms=atoms_t,
            names=names,
            accepting={q for q, mk in state_marks.items() if mk},
            metadata=metadata,
        )
    gba = GeneralizedBuchiAutomaton(
        num_states=len(r.ids),
        initial=r.initial,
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
