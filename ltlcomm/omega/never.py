"""Reader for Promela never claims, as printed by ``spin -f``, ``ltl2ba`` and Spot.

A never claim is a Büchi automaton: each label starts a state (consecutive labels name the
same state, the first state is initial), a label beginning with ``accept`` makes it
accepting, and each option ``:: guard -> goto L`` of a ``do`` or ``if`` block is an edge.
``skip`` at the end of the claim and Spin's ``atomic { g -> assert(!g) }`` (the claim
terminates, so every continuation is accepted) are edges into an accept-all state;
``false`` is a state without edges.

Examples
--------
>>> text = '''never { /* F p */
... T0_init:
...   do
...   :: (p) -> goto accept_all
...   :: (1) -> goto T0_init
...   od;
... accept_all:
...   skip
... }'''
>>> aut = read_never(text)
>>> aut.num_states, aut.names, aut.accepts([set(), set()], [{"p"}])
(2, ('T0_init', 'accept_all'), True)
"""

from __future__ import annotations

import re
from collections.abc import Sequence

from ltlcomm.errors import AutomatonFormatError
from ltlcomm.omega import boolexpr as bx
from ltlcomm.omega.automaton import BuchiAutomaton, Edge
from ltlcomm.omega.guard import Guard

__all__ = ["read_never"]

_TOKEN = re.compile(
    r"""
    (?P<comment>/\*.*?\*/)
  | (?P<op>::|->|&&|\|\||[{}();:!])
  | (?P<ident>[A-Za-z_][A-Za-z0-9_.]*)
  | (?P<int>[0-9]+)
    """,
    re.VERBOSE | re.DOTALL,
)

_KEYWORDS = {"never", "do", "od", "if", "fi", "goto", "skip", "atomic", "assert", "break"}

_State = tuple[list[str], list[tuple[bx.Expr, str | None, int]], bool]


def _fail(message: str, line: int) -> AutomatonFormatError:
    return AutomatonFormatError(f"never claim line {line}: {message}", line=line)


class _Parser:
    def __init__(self, text: str):
        self.cur = bx.Cursor(bx.tokenize(text, _TOKEN, _fail), _fail)

    def take(self, value: str | None = None, what: str = "") -> str:
        cur = self.cur
        tok = cur.value()
        if tok is None:
            raise cur.fail(f"unexpected end of the claim, expected {what or value!r}")
        if value is not None and tok != value:
            raise cur.fail(f"expected {what or repr(value)}, found {tok!r}")
        cur.i += 1
        return tok

    def semicolon(self) -> None:
        while self.cur.value() == ";":
            self.cur.i += 1

    def expr(self) -> bx.Expr:
        return bx.parse_infix(
            self.cur,
            primary=self.primary,
            and_ops=frozenset({"&&"}),
            or_ops=frozenset({"||"}),
            not_ops=frozenset({"!"}),
            what="a guard",
        )

    @staticmethod
    def primary(cur: bx.Cursor) -> bx.Expr:
        tok = cur.next("a guard")
        if tok.value in ("1", "true"):
            return bx.Const(True)
        if tok.value in ("0", "false"):
            return bx.Const(False)
        if tok.kind == "ident" and tok.value not in _KEYWORDS:
            return bx.Var(tok.value, tok.line)
        raise cur.fail(f"unexpected {tok.value!r} in a guard", tok.line)

    def option(self) -> tuple[bx.Expr, str | None]:
        """One ``:: ...`` option: (guard, target label or None for 'accept everything')."""
        cur = self.cur
        if cur.value() == "atomic":
            cur.i += 1
            self.take("{", "'{' after atomic")
            guard = self.expr()
            self.take("->", "'->'")
            self.take("assert", "assert(...) in Spin's terminating option")
            self.take("(", "'('")
            self.expr()
            self.take(")", "')'")
            self.semicolon()
            self.take("}", "'}' closing atomic")
            self.semicolon()
            return guard, None
        guard = self.expr()
        self.take("->", "'->' after the guard")
        self.take("goto", "'goto'")
        if not cur.at("ident"):
            raise cur.fail("expected a label after goto")
        target = self.take()
        self.semicolon()
        return guard, target

    def claim(self) -> list[_State]:
        cur = self.cur
        self.take("never", "'never' at the start of the claim")
        self.take("{", "'{' after never")
        states: list[_State] = []
        while True:
            tok = cur.value()
            if tok is None:
                raise cur.fail("missing '}' closing the claim")
            if tok == "}":
                cur.i += 1
                break
            if cur.at("ident") and cur.value(1) == ":":
                labels = []
                while cur.at("ident") and cur.value(1) == ":":
                    labels.append(self.take())
                    self.take(":")
                states.append((labels, [], False))
                continue
            if not states:
                raise cur.fail(f"a statement before the first label: {tok!r}")
            edges = states[-1][1]
            if tok in ("do", "if"):
                close = "od" if tok == "do" else "fi"
                cur.i += 1
                while cur.value() == "::":
                    cur.i += 1
                    line = cur.line()
                    guard, target = self.option()
                    edges.append((guard, target, line))
                self.take(close, f"'{close}' or another '::' option")
                self.semicolon()
            elif tok == "skip":
                cur.i += 1
                self.semicolon()
                if cur.value() != "}":
                    raise cur.fail("'skip' is only supported as the last statement")
                # falling off the end of the claim accepts every continuation
                states[-1] = (states[-1][0], edges, True)
            elif tok == "false":
                cur.i += 1
                self.semicolon()
            else:
                raise cur.fail(f"unexpected {tok!r}")
        if cur.peek() is not None:
            raise cur.fail(f"text after the claim: {cur.value()!r}")
        return states


def read_never(text: str, atoms: Sequence[str] | None = None) -> BuchiAutomaton:
    """Read a never claim into a :class:`BuchiAutomaton`.

    Parameters
    ----------
    text
        The claim, ``never { ... }``.
    atoms
        The atom order of the result; by default the atoms in order of first appearance.
        Every atom of the claim must be among them.

    Raises
    ------
    AutomatonFormatError
        Malformed text or a ``goto`` to an undefined label; the message gives the line.
    """
    states = _Parser(text).claim()
    if not states:
        raise AutomatonFormatError("never claim line 1: the claim has no state", line=1)
    found = bx.first_names(guard for _, edges, _ in states for guard, _, _ in edges)
    if atoms is None:
        atoms_t = tuple(found)
    else:
        atoms_t = tuple(atoms)
        unknown = [a for a in found if a not in atoms_t]
        if unknown:
            raise AutomatonFormatError(
                f"never claim line 1: atoms {unknown} are not among {atoms_t}", line=1
            )
    index: dict[str, int] = {}
    for q, (labels, _, _) in enumerate(states):
        for label in labels:
            index[label] = q
    names = [labels[0] for labels, _, _ in states]
    accepting = {
        q
        for q, (labels, _, ends) in enumerate(states)
        if ends or any(lab.startswith("accept") for lab in labels)
    }
    edges_out: list[Edge] = []
    sink: int | None = None
    for q, (_, edges, ends) in enumerate(states):
        if ends:
            edges_out.append(Edge(q, Guard.true(atoms_t), q))
        for guard, target, line in edges:
            g = bx.to_guard(guard, atoms_t, fail=_fail)
            if target is None:
                # Spin's assert option ends the claim: every continuation is accepted
                if sink is None:
                    sink = len(names)
                    names.append("accept_end")
                    accepting.add(sink)
                    edges_out.append(Edge(sink, Guard.true(atoms_t), sink))
                edges_out.append(Edge(q, g, sink))
                continue
            if target not in index:
                raise AutomatonFormatError(
                    f"never claim line {line}: goto {target}, but no state has that label",
                    line=line,
                )
            edges_out.append(Edge(q, g, index[target]))
    return BuchiAutomaton(
        num_states=len(names),
        initial={0},
        edges=edges_out,
        accepting=accepting,
        atoms=atoms_t,
        names=names,
        metadata={"backend": "never", "formula": ""},
    )
