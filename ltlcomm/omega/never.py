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
from ltlcomm.omega.automaton import BuchiAutomaton, Edge
from ltlcomm.omega.guard import Guard

__all__ = ["read_never"]

_TOKEN = re.compile(
    r"""
    (?P<ws>[ \t\r\f\v]+)
  | (?P<nl>\n)
  | (?P<comment>/\*.*?\*/)
  | (?P<op>::|->|&&|\|\||[{}();:!])
  | (?P<ident>[A-Za-z_][A-Za-z0-9_.]*)
  | (?P<int>[0-9]+)
    """,
    re.VERBOSE | re.DOTALL,
)

_KEYWORDS = {"never", "do", "od", "if", "fi", "goto", "skip", "atomic", "assert", "break"}


def _tokenize(text: str) -> list[tuple[str, str, int]]:
    toks = []
    pos, line = 0, 1
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        if m is None:
            raise AutomatonFormatError(
                f"never claim line {line}: unexpected character {text[pos]!r}", line=line
            )
        kind = m.lastgroup
        assert kind is not None
        if kind not in ("ws", "nl", "comment"):
            toks.append((kind, m.group(), line))
        line += m.group().count("\n")
        pos = m.end()
    return toks


class _Parser:
    def __init__(self, text: str):
        self.toks = _tokenize(text)
        self.i = 0

    def peek(self, k: int = 0) -> str | None:
        j = self.i + k
        return self.toks[j][1] if j < len(self.toks) else None

    def line(self) -> int:
        if self.i < len(self.toks):
            return self.toks[self.i][2]
        return self.toks[-1][2] if self.toks else 1

    def fail(self, msg: str) -> AutomatonFormatError:
        ln = self.line()
        return AutomatonFormatError(f"never claim line {ln}: {msg}", line=ln)

    def take(self, value: str | None = None, what: str = "") -> str:
        tok = self.peek()
        if tok is None:
            raise self.fail(f"unexpected end of the claim, expected {what or value!r}")
        if value is not None and tok != value:
            raise self.fail(f"expected {what or repr(value)}, found {tok!r}")
        self.i += 1
        return tok

    def semicolon(self) -> None:
        while self.peek() == ";":
            self.i += 1

    # expressions: nested tuples
    def expr(self) -> tuple:
        x = self.conj()
        while self.peek() == "||":
            self.i += 1
            x = ("or", x, self.conj())
        return x

    def conj(self) -> tuple:
        x = self.unary()
        while self.peek() == "&&":
            self.i += 1
            x = ("and", x, self.unary())
        return x

    def unary(self) -> tuple:
        tok = self.peek()
        if tok == "!":
            self.i += 1
            return ("not", self.unary())
        if tok == "(":
            self.i += 1
            x = self.expr()
            self.take(")", "')'")
            return x
        if tok is None:
            raise self.fail("unexpected end of the claim in a guard")
        kind = self.toks[self.i][0]
        self.i += 1
        if tok in ("1", "true"):
            return ("t",)
        if tok in ("0", "false"):
            return ("f",)
        if kind == "ident" and tok not in _KEYWORDS:
            return ("atom", tok)
        raise self.fail(f"unexpected {tok!r} in a guard")

    def option(self) -> tuple[tuple, str | None]:
        """One ``:: ...`` option: (guard, target label or None for 'accept everything')."""
        if self.peek() == "atomic":
            self.i += 1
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
        kind_tok = self.peek()
        if kind_tok is None or self.toks[self.i][0] != "ident":
            raise self.fail("expected a label after goto")
        target = self.take()
        self.semicolon()
        return guard, target

    def claim(self) -> list[tuple[list[str], list[tuple[tuple, str | None, int]], bool]]:
        self.take("never", "'never' at the start of the claim")
        self.take("{", "'{' after never")
        states: list[tuple[list[str], list[tuple[tuple, str | None, int]], bool]] = []
        while True:
            tok = self.peek()
            if tok is None:
                raise self.fail("missing '}' closing the claim")
            if tok == "}":
                self.i += 1
                break
            if self.toks[self.i][0] == "ident" and self.peek(1) == ":":
                labels = []
                while (
                    self.i < len(self.toks)
                    and self.toks[self.i][0] == "ident"
                    and self.peek(1) == ":"
                ):
                    labels.append(self.take())
                    self.take(":")
                states.append((labels, [], False))
                continue
            if not states:
                raise self.fail(f"a statement before the first label: {tok!r}")
            edges = states[-1][1]
            if tok in ("do", "if"):
                close = "od" if tok == "do" else "fi"
                self.i += 1
                while self.peek() == "::":
                    self.i += 1
                    line = self.line()
                    guard, target = self.option()
                    edges.append((guard, target, line))
                self.take(close, f"'{close}' or another '::' option")
                self.semicolon()
            elif tok == "skip":
                self.i += 1
                self.semicolon()
                if self.peek() != "}":
                    raise self.fail("'skip' is only supported as the last statement")
                # falling off the end of the claim accepts every continuation
                states[-1] = (states[-1][0], edges, True)
            elif tok == "false":
                self.i += 1
                self.semicolon()
            else:
                raise self.fail(f"unexpected {tok!r}")
        if self.i < len(self.toks):
            raise self.fail(f"text after the claim: {self.peek()!r}")
        return states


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
    left, right = _guard(x[1], atoms), _guard(x[2], atoms)
    return left & right if kind == "and" else left | right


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
    found: list[str] = []
    for _, edges, _ in states:
        for guard, _, _ in edges:
            _atoms_of(guard, found)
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
            g = _guard(guard, atoms_t)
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
