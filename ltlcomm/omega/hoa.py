"""HOA v1 (the Hanoi Omega-Automata format): reader and writer.

The reader handles what LTL translators print and what people write by hand: state-based
and transition-based Büchi and generalized Büchi acceptance (any positive Boolean
combination of ``Inf`` conditions in conjunctive form; a disjunction inside a conjunct is
the union of its sets), ``t`` and ``f``, aliases, explicit edge labels, state labels,
implicit labels, several automata in one stream and ``--ABORT--``. Acceptance with ``Fin``
(co-Büchi, Rabin, Streett, parity ...) or ``Inf(!x)`` raises
:class:`~ltlcomm.errors.NotSupportedError` naming the condition, as do alternating
automata (``Start: 0&1`` or conjunctive edge targets).

The tokenizer is hand-written rather than a Lark grammar: HOA is a flat token stream
(headers in any order, unknown lowercase headers to skip, several automata and
``--ABORT--`` in one stream), and a hand-written loop reports every error with its line and
recovers the header context for the message, which is what users act on.

Examples
--------
>>> text = '''HOA: v1
... States: 2
... Start: 0
... AP: 1 "p"
... Acceptance: 1 Inf(0)
... --BODY--
... State: 0
... [!0] 0
... [0] 1
... State: 1 {0}
... [t] 1
... --END--'''
>>> aut = read_hoa(text)
>>> aut.num_states, sorted(aut.accepting), aut.accepts([set()], [{"p"}])
(2, [1], True)
>>> read_hoa(to_hoa(aut)) == aut
True
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from dataclasses import dataclass, field

from ltlcomm.errors import AutomatonError, AutomatonFormatError, NotSupportedError
from ltlcomm.omega.automaton import BuchiAutomaton, Edge, GeneralizedBuchiAutomaton
from ltlcomm.omega.guard import Guard

__all__ = ["read_hoa", "read_hoa_all", "to_hoa", "write_hoa"]

Automaton = BuchiAutomaton | GeneralizedBuchiAutomaton

_TOKEN = re.compile(
    r"""
    (?P<ws>[ \t\r\f\v]+)
  | (?P<nl>\n)
  | (?P<comment>/\*)
  | (?P<sep>--(?:BODY|END|ABORT)--)
  | (?P<header>[A-Za-z_][A-Za-z0-9_-]*:)
  | (?P<string>"(?:[^"\\]|\\.)*")
  | (?P<int>[0-9]+)
  | (?P<alias>@[A-Za-z0-9_-]+)
  | (?P<ident>[A-Za-z_][A-Za-z0-9_-]*)
  | (?P<punct>[!&|()\[\]{}])
    """,
    re.VERBOSE,
)


@dataclass(frozen=True, slots=True)
class _Tok:
    kind: str
    value: str
    line: int


def _tokenize(text: str) -> list[_Tok]:
    toks: list[_Tok] = []
    pos = 0
    line = 1
    n = len(text)
    while pos < n:
        m = _TOKEN.match(text, pos)
        if m is None:
            raise AutomatonFormatError(
                f"HOA line {line}: unexpected character {text[pos]!r}", line=line
            )
        kind = m.lastgroup
        assert kind is not None
        value = m.group()
        if kind == "nl":
            line += 1
        elif kind == "comment":
            # comments nest in HOA
            depth, i = 1, m.end()
            while depth and i < n:
                if text.startswith("/*", i):
                    depth, i = depth + 1, i + 2
                elif text.startswith("*/", i):
                    depth, i = depth - 1, i + 2
                else:
                    if text[i] == "\n":
                        line += 1
                    i += 1
            if depth:
                raise AutomatonFormatError(f"HOA line {line}: unterminated comment", line=line)
            pos = i
            continue
        elif kind == "string":
            toks.append(_Tok(kind, re.sub(r"\\(.)", r"\1", value[1:-1]), line))
            line += value.count("\n")
        elif kind != "ws":
            toks.append(_Tok(kind, value, line))
        pos = m.end()
    return toks


@dataclass
class _Raw:
    """One automaton as read, before acceptance is interpreted."""

    first_line: int
    num_states: int | None = None
    start: list[int] = field(default_factory=list)
    ap: list[str] | None = None
    aliases: dict[str, tuple] = field(default_factory=dict)
    acceptance: tuple | None = None
    acceptance_line: int = 0
    acc_sets: int = 0
    acc_name: str | None = None
    name: str | None = None
    tool: str | None = None
    backend: str | None = None
    state_names: dict[int, str] = field(default_factory=dict)
    state_marks: dict[int, frozenset[int]] = field(default_factory=dict)
    edges: list[tuple[int, tuple, int, frozenset[int], int]] = field(default_factory=list)
    seen_states: set[int] = field(default_factory=set)


class _Parser:
    def __init__(self, text: str):
        self.toks = _tokenize(text)
        self.i = 0

    # --- helpers ---
    def peek(self) -> _Tok | None:
        return self.toks[self.i] if self.i < len(self.toks) else None

    def line(self) -> int:
        t = self.peek()
        return t.line if t else (self.toks[-1].line if self.toks else 1)

    def fail(self, msg: str, line: int | None = None) -> AutomatonFormatError:
        ln = self.line() if line is None else line
        return AutomatonFormatError(f"HOA line {ln}: {msg}", line=ln)

    def next(self, what: str) -> _Tok:
        t = self.peek()
        if t is None:
            raise self.fail(f"unexpected end of input, expected {what}")
        self.i += 1
        return t

    def expect(self, kind: str, what: str, value: str | None = None) -> _Tok:
        t = self.next(what)
        if t.kind != kind or (value is not None and t.value != value):
            raise self.fail(f"expected {what}, found {t.value!r}", t.line)
        return t

    def integer(self, what: str) -> int:
        return int(self.expect("int", what).value)

    def at(self, kind: str, value: str | None = None) -> bool:
        t = self.peek()
        return t is not None and t.kind == kind and (value is None or t.value == value)

    # --- label expressions: nested tuples ("t",), ("f",), ("ap", i), ("alias", name),
    #     ("not", x), ("and", x, y), ("or", x, y) ---
    def label_or(self) -> tuple:
        x = self.label_and()
        while self.at("punct", "|"):
            self.i += 1
            x = ("or", x, self.label_and())
        return x

    def label_and(self) -> tuple:
        x = self.label_not()
        while self.at("punct", "&"):
            self.i += 1
            x = ("and", x, self.label_not())
        return x

    def label_not(self) -> tuple:
        t = self.next("a label expression")
        if t.kind == "punct" and t.value == "!":
            return ("not", self.label_not())
        if t.kind == "punct" and t.value == "(":
            x = self.label_or()
            self.expect("punct", "')'", ")")
            return x
        if t.kind == "int":
            return ("ap", int(t.value), t.line)
        if t.kind == "alias":
            return ("alias", t.value, t.line)
        if t.kind == "ident" and t.value in ("t", "f"):
            return (t.value,)
        raise self.fail(f"unexpected {t.value!r} in a label expression", t.line)

    # --- acceptance condition ---
    def acc_or(self) -> tuple:
        x = self.acc_and()
        while self.at("punct", "|"):
            self.i += 1
            x = ("or", x, self.acc_and())
        return x

    def acc_and(self) -> tuple:
        x = self.acc_atom()
        while self.at("punct", "&"):
            self.i += 1
            x = ("and", x, self.acc_atom())
        return x

    def acc_atom(self) -> tuple:
        t = self.next("an acceptance condition")
        if t.kind == "punct" and t.value == "(":
            x = self.acc_or()
            self.expect("punct", "')'", ")")
            return x
        if t.kind == "ident" and t.value in ("t", "f"):
            return (t.value,)
        if t.kind == "ident" and t.value in ("Inf", "Fin"):
            self.expect("punct", "'('", "(")
            neg = False
            if self.at("punct", "!"):
                self.i += 1
                neg = True
            k = self.integer("an acceptance set number")
            self.expect("punct", "')'", ")")
            return (t.value, k, neg)
        raise self.fail(f"unexpected {t.value!r} in the acceptance condition", t.line)

    def acc_sig(self) -> frozenset[int]:
        marks: set[int] = set()
        if self.at("punct", "{"):
            self.i += 1
            while self.at("int"):
                marks.add(int(self.next("a set number").value))
            self.expect("punct", "'}'", "}")
        return frozenset(marks)

    # --- one automaton ---
    def automaton(self) -> _Raw | None:
        t = self.expect("header", "'HOA:' at the start of an automaton", "HOA:")
        raw = _Raw(first_line=t.line)
        version = self.expect("ident", "the version after 'HOA:' (v1)")
        if not version.value.startswith("v1"):
            raise NotSupportedError(
                f"HOA line {version.line}: format version {version.value} is not supported "
                "(only v1)"
            )
        while not self.at("sep"):
            if self.peek() is None:
                raise self.fail("missing --BODY--")
            self.header(raw)
        sep = self.next("--BODY--")
        if sep.value != "--BODY--":
            if sep.value == "--ABORT--":
                return None
            raise self.fail(f"expected --BODY--, found {sep.value}", sep.line)
        return self.body(raw)

    def header(self, raw: _Raw) -> None:
        t = self.next("a header")
        if t.kind != "header":
            raise self.fail(f"expected a header such as 'States:', found {t.value!r}", t.line)
        name = t.value[:-1]
        if name == "HOA":
            raise self.fail("'HOA:' inside the header of another automaton", t.line)
        if name == "States":
            raw.num_states = self.integer("the number of states")
        elif name == "Start":
            q = self.integer("an initial state")
            if self.at("punct", "&"):
                raise NotSupportedError(
                    f"HOA line {t.line}: conjunctive Start (alternating automaton) is not supported"
                )
            raw.start.append(q)
        elif name == "AP":
            k = self.integer("the number of atomic propositions")
            names = []
            while self.at("string"):
                names.append(self.next("an atomic proposition").value)
            if len(names) != k:
                raise self.fail(f"AP: announces {k} propositions but lists {len(names)}", t.line)
            if len(set(names)) != k:
                raise self.fail(f"AP: lists a proposition twice: {names}", t.line)
            raw.ap = names
        elif name == "Alias":
            a = self.expect("alias", "an alias name (@name)")
            raw.aliases[a.value] = self.label_or()
        elif name == "Acceptance":
            raw.acc_sets = self.integer("the number of acceptance sets")
            raw.acceptance = self.acc_or()
            raw.acceptance_line = t.line
        elif name == "acc-name":
            words = []
            while self.at("ident") or self.at("int"):
                words.append(self.next("acc-name").value)
            raw.acc_name = " ".join(words)
        elif name in ("name", "tool", "ltlcomm-backend"):
            values = []
            while self.at("string"):
                values.append(self.next("a string").value)
            if name == "name" and values:
                raw.name = values[0]
            elif name == "tool" and values:
                raw.tool = " ".join(values)
            elif values:
                raw.backend = values[0]
        elif name[0].isupper():
            raise NotSupportedError(
                f"HOA line {t.line}: header {name}: is not supported (headers starting with an "
                "uppercase letter change the meaning of the automaton)"
            )
        else:
            # an optional header (properties:, controllable-AP:, ...): skip its values
            while not (self.at("header") or self.at("sep")) and self.peek() is not None:
                self.i += 1

    def body(self, raw: _Raw) -> _Raw | None:
        ap_count = len(raw.ap or [])
        state: int | None = None
        state_label: tuple | None = None
        implicit_index = 0
        while True:
            t = self.peek()
            if t is None:
                raise self.fail("missing --END--")
            if t.kind == "sep":
                self.i += 1
                if t.value == "--END--":
                    return raw
                if t.value == "--ABORT--":
                    return None
                raise self.fail("--BODY-- inside a body", t.line)
            if t.kind == "header":
                if t.value != "State:":
                    raise self.fail(f"expected 'State:' or an edge, found {t.value!r}", t.line)
                self.i += 1
                state_label = None
                if self.at("punct", "["):
                    self.i += 1
                    state_label = self.label_or()
                    self.expect("punct", "']'", "]")
                state = self.integer("a state number")
                if state in raw.seen_states:
                    raise self.fail(f"state {state} is defined twice", t.line)
                raw.seen_states.add(state)
                if self.at("string"):
                    raw.state_names[state] = self.next("a state name").value
                raw.state_marks[state] = self.acc_sig()
                implicit_index = 0
                continue
            if state is None:
                raise self.fail(f"an edge before the first 'State:', found {t.value!r}", t.line)
            label: tuple | None = None
            line = t.line
            if self.at("punct", "["):
                if state_label is not None:
                    raise self.fail(
                        f"state {state} has a state label, so its edges must not be labelled"
                    )
                self.i += 1
                label = self.label_or()
                self.expect("punct", "']'", "]")
            elif state_label is not None:
                label = state_label
            else:
                if implicit_index >= 1 << ap_count:
                    raise self.fail(
                        f"state {state} has more implicitly labelled edges than the "
                        f"{1 << ap_count} letters"
                    )
                label = ("minterm", implicit_index)
                implicit_index += 1
            dst = self.integer("a destination state")
            if self.at("punct", "&"):
                raise NotSupportedError(
                    f"HOA line {line}: conjunctive edge targets (alternating automaton) are "
                    "not supported"
                )
            raw.edges.append((state, label, dst, self.acc_sig(), line))

    def stream(self) -> list[_Raw]:
        out = []
        while self.peek() is not None:
            raw = self.automaton()
            if raw is not None:
                out.append(raw)
        return out


def _guard(label: tuple, raw: _Raw, atoms: tuple[str, ...], line: int, depth: int = 0) -> Guard:
    kind = label[0]
    if kind == "t":
        return Guard.true(atoms)
    if kind == "f":
        return Guard.false(atoms)
    if kind == "ap":
        if not 0 <= label[1] < len(atoms):
            raise AutomatonFormatError(
                f"HOA line {label[2]}: atomic proposition {label[1]} is not declared "
                f"(AP: lists {len(atoms)})",
                line=label[2],
            )
        return Guard(((1 << label[1], 0),), atoms)
    if kind == "alias":
        if label[1] not in raw.aliases:
            raise AutomatonFormatError(
                f"HOA line {label[2]}: alias {label[1]} is not defined", line=label[2]
            )
        if depth > 50:
            raise AutomatonFormatError(
                f"HOA line {label[2]}: alias {label[1]} is defined in terms of itself",
                line=label[2],
            )
        return _guard(raw.aliases[label[1]], raw, atoms, line, depth + 1)
    if kind == "not":
        return ~_guard(label[1], raw, atoms, line, depth)
    if kind == "and":
        return _guard(label[1], raw, atoms, line, depth) & _guard(label[2], raw, atoms, line, depth)
    if kind == "or":
        return _guard(label[1], raw, atoms, line, depth) | _guard(label[2], raw, atoms, line, depth)
    if kind == "minterm":
        full = (1 << len(atoms)) - 1
        return Guard(((label[1], full & ~label[1]),), atoms)
    raise AssertionError(label)  # pragma: no cover


def _show_acc(x: tuple) -> str:
    if x[0] in ("t", "f"):
        return x[0]
    if x[0] in ("Inf", "Fin"):
        return f"{x[0]}({'!' if x[2] else ''}{x[1]})"
    op = " & " if x[0] == "and" else " | "
    return "(" + _show_acc(x[1]) + op + _show_acc(x[2]) + ")"


def _acceptance_sets(raw: _Raw) -> list[frozenset[int]] | None:
    """Conjuncts of Inf sets (each a union of sets); None for the condition ``f``."""
    acc = raw.acceptance
    if acc is None:
        raise AutomatonFormatError(
            f"HOA line {raw.first_line}: the automaton has no Acceptance: header",
            line=raw.first_line,
        )
    named = f" (acc-name: {raw.acc_name})" if raw.acc_name else ""
    unsupported = NotSupportedError(
        f"HOA line {raw.acceptance_line}: acceptance {_show_acc(acc)}{named} is not "
        "(generalized) Büchi; only conjunctions of Inf(...) are supported. Convert the "
        "automaton to Büchi first, e.g. with 'autfilt --ba'."
    )

    def conjuncts(x: tuple) -> list[tuple]:
        return conjuncts(x[1]) + conjuncts(x[2]) if x[0] == "and" else [x]

    def disjunct_sets(x: tuple) -> frozenset[int] | None:
        if x[0] == "or":
            a, b = disjunct_sets(x[1]), disjunct_sets(x[2])
            if a is None or b is None:
                return None
            return a | b
        if x[0] == "Inf" and not x[2]:
            return frozenset({x[1]})
        if x[0] == "f":
            return frozenset()
        if x[0] == "t":
            return None  # a true disjunct: the conjunct holds always
        raise unsupported

    sets: list[frozenset[int]] = []
    for c in conjuncts(acc):
        if c[0] == "t":
            continue
        s = disjunct_sets(c)
        if s is None:
            continue
        for k in s:
            if k >= raw.acc_sets:
                raise AutomatonFormatError(
                    f"HOA line {raw.acceptance_line}: acceptance uses set {k} but "
                    f"Acceptance: declares {raw.acc_sets} sets",
                    line=raw.acceptance_line,
                )
        if not s:
            return None
        sets.append(s)
    return sets


def _build(raw: _Raw, generalized: bool) -> Automaton:
    atoms = tuple(raw.ap or [])
    states_seen = set(raw.seen_states) | set(raw.start)
    for src, _, dst, _, _ in raw.edges:
        states_seen |= {src, dst}
    n = raw.num_states if raw.num_states is not None else max(states_seen, default=-1) + 1
    for q in sorted(states_seen):
        if q >= n:
            line = next((ln for s, _, d, _, ln in raw.edges if q in (s, d)), raw.first_line)
            raise AutomatonFormatError(
                f"HOA line {line}: state {q} is out of range (States: {n})", line=line
            )
    for marks in [m for *_, m, _ in raw.edges] + list(raw.state_marks.values()):
        for k in marks:
            if k >= raw.acc_sets:
                raise AutomatonFormatError(
                    f"HOA line {raw.first_line}: acceptance set {k} is used but Acceptance: "
                    f"declares {raw.acc_sets} sets",
                    line=raw.first_line,
                )
    sets = _acceptance_sets(raw)
    edges = []
    raw_marks = []
    for src, label, dst, marks, line in raw.edges:
        try:
            guard = _guard(label, raw, atoms, line)
        except AutomatonFormatError:
            raise
        except AutomatonError as exc:  # pragma: no cover - defensive
            raise AutomatonFormatError(f"HOA line {line}: {exc}", line=line) from exc
        edges.append(Edge(src, guard, dst))
        raw_marks.append(marks | raw.state_marks.get(src, frozenset()))
    names = None
    if raw.state_names:
        names = tuple(raw.state_names.get(q, str(q)) for q in range(n))
    metadata: dict[str, object] = {
        "backend": raw.backend or "hoa",
        "formula": raw.name or "",
    }
    if raw.tool:
        metadata["tool"] = raw.tool
    if raw.acc_name:
        metadata["acc-name"] = raw.acc_name
    # edge-local marks make the acceptance transition-based
    edge_based = any(m for *_, m, _ in raw.edges)
    if sets is None:  # acceptance "f": no run accepts
        aut: Automaton = BuchiAutomaton(
            num_states=n,
            initial=raw.start,
            edges=edges,
            accepting=(),
            atoms=atoms,
            names=names,
            metadata=metadata,
        )
        assert isinstance(aut, BuchiAutomaton)
        return aut.to_generalized() if generalized else aut
    if not generalized and len(sets) <= 1 and not edge_based:
        if sets:
            accepting = {q for q, m in raw.state_marks.items() if m & sets[0]}
        else:
            accepting = set(range(n))
        return BuchiAutomaton(
            num_states=n,
            initial=raw.start,
            edges=edges,
            accepting=accepting,
            atoms=atoms,
            names=names,
            metadata=metadata,
        )
    gba = GeneralizedBuchiAutomaton(
        num_states=n,
        initial=raw.start,
        edges=edges,
        marks=[frozenset(i for i, s in enumerate(sets) if m & s) for m in raw_marks],
        num_sets=len(sets),
        atoms=atoms,
        names=names,
        metadata=metadata,
    )
    if generalized:
        return gba
    from ltlcomm.omega.degeneralize import degeneralize

    return degeneralize(gba)


def read_hoa_all(text: str, *, generalized: bool = False) -> list[Automaton]:
    """Read every automaton of an HOA stream (aborted ones are skipped).

    Parameters
    ----------
    text
        HOA v1 text holding one or more automata.
    generalized
        Return :class:`GeneralizedBuchiAutomaton` objects (transition-based marks) instead
        of degeneralizing to :class:`BuchiAutomaton`.

    Raises
    ------
    AutomatonFormatError
        Malformed text; the message and the ``line`` attribute give the line.
    NotSupportedError
        Acceptance that is not (generalized) Büchi, alternation, or an unknown header that
        changes the meaning of the automaton.
    """
    return [_build(raw, generalized) for raw in _Parser(text).stream()]


def read_hoa(text: str, *, generalized: bool = False) -> Automaton | list[Automaton]:
    """Read HOA text: the automaton, or the list of automata when the stream has several.

    See :func:`read_hoa_all` for the parameters and errors.
    """
    auts = read_hoa_all(text, generalized=generalized)
    if not auts:
        raise AutomatonFormatError("HOA line 1: no automaton in the text", line=1)
    return auts[0] if len(auts) == 1 else auts


def _quote(s: str) -> str:
    return '"' + s.replace("\\", "\\\\").replace('"', '\\"') + '"'


def to_hoa(aut: Automaton) -> str:
    """Write ``aut`` in HOA v1 (state-based acceptance for :class:`BuchiAutomaton`,
    transition-based for :class:`GeneralizedBuchiAutomaton`).

    The formula (metadata ``formula``) goes to ``name:`` and the backend to the optional
    header ``ltlcomm-backend:``, so reading the text back restores both.
    """
    lines = ["HOA: v1"]
    formula = aut.metadata.get("formula")
    if formula:
        lines.append(f"name: {_quote(str(formula))}")
    lines.append(f"States: {aut.num_states}")
    for q in sorted(aut.initial):
        lines.append(f"Start: {q}")
    lines.append(" ".join([f"AP: {len(aut.atoms)}", *(_quote(a) for a in aut.atoms)]))
    if isinstance(aut, GeneralizedBuchiAutomaton):
        k = aut.num_sets
        if k == 0:
            lines += ["acc-name: all", "Acceptance: 0 t"]
        elif k == 1:
            lines += ["acc-name: Buchi", "Acceptance: 1 Inf(0)"]
        else:
            conds = "&".join(f"Inf({i})" for i in range(k))
            lines += [f"acc-name: generalized-Buchi {k}", f"Acceptance: {k} {conds}"]
        lines.append("properties: trans-labels explicit-labels trans-acc")
    else:
        lines += ["acc-name: Buchi", "Acceptance: 1 Inf(0)"]
        lines.append("properties: trans-labels explicit-labels state-acc")
    lines.append('tool: "ltlcomm"')
    backend = aut.metadata.get("backend")
    if backend:
        lines.append(f"ltlcomm-backend: {_quote(str(backend))}")
    lines.append("--BODY--")
    by_src: list[list[int]] = [[] for _ in range(aut.num_states)]
    for k, e in enumerate(aut.edges):
        by_src[e.src].append(k)
    for q in range(aut.num_states):
        head = f"State: {q}"
        if aut.names is not None:
            head += " " + _quote(aut.names[q])
        if isinstance(aut, BuchiAutomaton) and q in aut.accepting:
            head += " {0}"
        lines.append(head)
        for k in by_src[q]:
            e = aut.edges[k]
            line = f"[{e.guard.to_hoa()}] {e.dst}"
            if isinstance(aut, GeneralizedBuchiAutomaton) and aut.marks[k]:
                line += " {" + " ".join(str(m) for m in sorted(aut.marks[k])) + "}"
            lines.append(line)
    lines.append("--END--")
    return "\n".join(lines) + "\n"


def write_hoa(automata: Iterable[Automaton]) -> str:
    """Several automata as one HOA stream (read it back with :func:`read_hoa_all`)."""
    return "".join(to_hoa(a) for a in automata)
