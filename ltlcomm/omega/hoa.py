"""HOA v1 and v1.1 (the Hanoi Omega-Automata format): reader and writer.

The reader handles what LTL translators print and what people write by hand: state-based
and transition-based Büchi and generalized Büchi acceptance (any positive Boolean
combination of ``Inf`` conditions in conjunctive form; a disjunction inside a conjunct is
the union of its sets), ``t`` and ``f``, aliases, explicit edge labels, state labels,
implicit labels, several automata in one stream and ``--ABORT--`` (anywhere: the aborted
automaton is discarded, the next one read), and v1.1's additions (``.`` in names, negated
properties). Acceptance with ``Fin``
(co-Büchi, Rabin, Streett, parity ...) or ``Inf(!x)`` raises
:class:`~ltlcomm.errors.NotSupportedError` naming the condition, as do alternating
automata (``Start: 0&1`` or conjunctive edge targets).

The tokenizer is hand-written rather than a Lark grammar: HOA is a flat token stream
(headers in any order, unknown lowercase headers to skip, several automata and
``--ABORT--`` in one stream), and a hand-written loop reports every error with its line and
recovers the header context for the message, which is what users act on. Labels and the
acceptance condition are parsed by :mod:`ltlcomm.omega.boolexpr`, without recursion, and
every alias is evaluated once, so reading takes time linear in the text (up to the size of
the guards themselves). Declared sizes are checked against the text before anything is
allocated for them (:data:`MAX_UNLISTED_STATES`).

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
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field

from ltlcomm.errors import AutomatonError, AutomatonFormatError, NotSupportedError
from ltlcomm.omega import boolexpr as bx
from ltlcomm.omega.automaton import BuchiAutomaton, Edge, GeneralizedBuchiAutomaton
from ltlcomm.omega.guard import Guard

__all__ = ["MAX_UNLISTED_STATES", "read_hoa", "read_hoa_all", "to_hoa", "write_hoa"]

Automaton = BuchiAutomaton | GeneralizedBuchiAutomaton

MAX_UNLISTED_STATES = 4096
"""``States:`` (or the largest state number) may exceed the text's length in bytes by at
most this much: HOA lets a body leave states out, but a 100-byte text that declares 10^8
states is corrupt, and reading it would allocate them all."""

_TOKEN = re.compile(
    r"""
    (?P<ws>[ \t\r\f\v]+)
  | (?P<nl>\n)
  | (?P<comment>/\*)
  | (?P<sep>--(?:BODY|END|ABORT)--)
  | (?P<header>[A-Za-z_][A-Za-z0-9_.-]*:)
  | (?P<string>"(?:[^"\\]|\\.)*")
  | (?P<int>[0-9]+)
  | (?P<alias>@[A-Za-z0-9_.-]+)
  | (?P<ident>[A-Za-z_][A-Za-z0-9_.-]*)
  | (?P<punct>[!&|()\[\]{}])
    """,
    re.VERBOSE,
)
_COMMENT_MARK = re.compile(r"/\*|\*/|\n")
_VERSION = re.compile(r"v1(\.[0-9]+)*")
_INT_LIMIT = 1 << 31  # an HOA INT is below 2^31
_AND, _OR, _NOT = frozenset({"&"}), frozenset({"|"}), frozenset({"!"})


def _fail(message: str, line: int) -> AutomatonFormatError:
    return AutomatonFormatError(f"HOA line {line}: {message}", line=line)


def _tokenize(text: str) -> list[bx.Token]:
    toks: list[bx.Token] = []
    pos = 0
    line = 1
    n = len(text)
    match = _TOKEN.match
    while pos < n:
        m = match(text, pos)
        if m is None:
            raise _fail(f"unexpected character {text[pos]!r}", line)
        kind = m.lastgroup
        if kind == "ws":
            pos = m.end()
            continue
        if kind == "nl":
            line += 1
            pos += 1
            continue
        assert kind is not None
        value = m.group()
        if kind == "comment":
            # comments nest in HOA
            depth, i, start_line = 1, m.end(), line
            while depth:
                mark = _COMMENT_MARK.search(text, i)
                if mark is None:
                    raise _fail("unterminated comment", start_line)
                i = mark.end()
                if mark.group() == "\n":
                    line += 1
                else:
                    depth += 1 if mark.group() == "/*" else -1
            pos = i
            continue
        if kind == "string":
            toks.append(bx.Token(kind, re.sub(r"\\(.)", r"\1", value[1:-1], flags=re.S), line))
            line += value.count("\n")
        else:
            toks.append(bx.Token(kind, value, line))
        pos = m.end()
    return toks


def _automaton_tokens(toks: list[bx.Token]) -> list[list[bx.Token]]:
    """Split a stream at ``--END--`` and ``--ABORT--``; an aborted automaton is dropped.

    ``--ABORT--`` may follow any token, even in the middle of a statement or of an
    automaton this reader could not represent (alternating, Rabin, ...): what came
    before it in that automaton is discarded and the next automaton is read.
    """
    out: list[list[bx.Token]] = []
    start = 0
    for k, t in enumerate(toks):
        if t.kind != "sep" or t.value == "--BODY--":
            continue
        if t.value == "--END--":
            out.append(toks[start : k + 1])
        start = k + 1
    if start < len(toks):
        out.append(toks[start:])
    return out


Label = bx.Expr | int
"""An edge label: an expression, or (an implicit label) the index of its letter."""


@dataclass
class _Raw:
    """One automaton as read, before acceptance is interpreted."""

    first_line: int
    num_states: int | None = None
    start: list[int] = field(default_factory=list)
    ap: list[str] | None = None
    aliases: dict[str, bx.Expr] = field(default_factory=dict)
    acceptance: bx.Expr | None = None
    acceptance_line: int = 0
    acc_sets: int = 0
    acc_name: str | None = None
    name: str | None = None
    tool: str | None = None
    backend: str | None = None
    state_names: dict[int, str] = field(default_factory=dict)
    state_marks: dict[int, frozenset[int]] = field(default_factory=dict)
    edges: list[tuple[int, Label, int, frozenset[int], int]] = field(default_factory=list)
    seen_states: set[int] = field(default_factory=set)
    max_states: int = MAX_UNLISTED_STATES


class _Parser(bx.Cursor):
    def __init__(self, toks: list[bx.Token], text_size: int):
        super().__init__(toks, _fail)
        self.max_states = MAX_UNLISTED_STATES + text_size

    def integer(self, what: str) -> int:
        t = self.expect("int", what)
        if len(t.value) > 10 or int(t.value) >= _INT_LIMIT:
            raise self.fail(f"{what} {t.value[:20]} is not an HOA integer (below 2^31)", t.line)
        return int(t.value)

    # --- label expressions and the acceptance condition ---
    def label(self) -> bx.Expr:
        return self._infix(self._label_atom, _NOT, "a label expression")

    def _infix(
        self, primary: Callable[[bx.Cursor], bx.Expr], nots: frozenset[str], what: str
    ) -> bx.Expr:
        return bx.parse_infix(
            self,
            primary=primary,
            op_kind="punct",
            and_ops=_AND,
            or_ops=_OR,
            not_ops=nots,
            what=what,
        )

    def _label_atom(self, cur: bx.Cursor) -> bx.Expr:
        t = self.next("a label expression")
        if t.kind == "int":
            self.i -= 1
            return bx.Var(self.integer("an atomic proposition number"), t.line)
        if t.kind == "alias":
            return bx.Alias(t.value, t.line)
        if t.kind == "ident" and t.value in ("t", "f"):
            return bx.Const(t.value == "t")
        raise self.fail(f"unexpected {t.value!r} in a label expression", t.line)

    def acceptance(self) -> bx.Expr:
        # positive Boolean combinations only: no '!' outside Inf(!k) / Fin(!k)
        return self._infix(self._acc_atom, frozenset(), "an acceptance condition")

    def _acc_atom(self, cur: bx.Cursor) -> bx.Expr:
        t = self.next("an acceptance condition")
        if t.kind == "ident" and t.value in ("t", "f"):
            return bx.Const(t.value == "t")
        if t.kind == "ident" and t.value in ("Inf", "Fin"):
            self.expect("punct", "'('", "(")
            neg = self.at("punct", "!")
            if neg:
                self.i += 1
            k = self.integer("an acceptance set number")
            self.expect("punct", "')'", ")")
            return bx.AccSet(t.value, k, neg)
        raise self.fail(f"unexpected {t.value!r} in the acceptance condition", t.line)

    def acc_sig(self) -> frozenset[int]:
        marks: set[int] = set()
        if self.at("punct", "{"):
            self.i += 1
            while self.at("int"):
                marks.add(self.integer("a set number"))
            self.expect("punct", "'}'", "}")
        return frozenset(marks)

    def state_number(self, what: str) -> int:
        line = self.line()
        q = self.integer(what)
        if q >= self.max_states:
            raise self.fail(
                f"{what} {q} is larger than a text of this size can describe (at most "
                f"{self.max_states - 1}); the text is corrupt",
                line,
            )
        return q

    # --- one automaton ---
    def automaton(self) -> _Raw:
        t = self.expect("header", "'HOA:' at the start of an automaton", "HOA:")
        raw = _Raw(first_line=t.line, max_states=self.max_states)
        version = self.expect("ident", "the version after 'HOA:' (v1)")
        if not _VERSION.fullmatch(version.value):
            raise NotSupportedError(
                f"HOA line {version.line}: format version {version.value} is not supported "
                "(only v1 and its revisions v1.1, ...)"
            )
        while not self.at("sep"):
            if self.peek() is None:
                raise self.fail("missing --BODY--")
            self.header(raw)
        sep = self.next("--BODY--")
        if sep.value != "--BODY--":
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
            raw.num_states = self.state_number("the number of states")
        elif name == "Start":
            q = self.state_number("an initial state")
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
            raw.aliases[a.value] = self.label()
        elif name == "Acceptance":
            raw.acc_sets = self.integer("the number of acceptance sets")
            raw.acceptance = self.acceptance()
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
            # an optional header (properties:, controllable-AP:, ...; v1.1's negated
            # properties such as !complete too): skip its values
            while not (self.at("header") or self.at("sep")) and self.peek() is not None:
                self.i += 1

    def body(self, raw: _Raw) -> _Raw:
        ap_count = len(raw.ap or [])
        state: int | None = None
        state_label: bx.Expr | None = None
        implicit_index = 0
        while True:
            t = self.peek()
            if t is None:
                raise self.fail("missing --END--")
            if t.kind == "sep":
                self.i += 1
                if t.value == "--END--":
                    return raw
                raise self.fail("--BODY-- inside a body", t.line)
            if t.kind == "header":
                if t.value != "State:":
                    raise self.fail(f"expected 'State:' or an edge, found {t.value!r}", t.line)
                self.i += 1
                state_label = None
                if self.at("punct", "["):
                    self.i += 1
                    state_label = self.label()
                    self.expect("punct", "']'", "]")
                state = self.state_number("a state number")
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
            label: Label
            line = t.line
            if self.at("punct", "["):
                if state_label is not None:
                    raise self.fail(
                        f"state {state} has a state label, so its edges must not be labelled"
                    )
                self.i += 1
                label = self.label()
                self.expect("punct", "']'", "]")
            elif state_label is not None:
                label = state_label
            else:
                if implicit_index >= 1 << ap_count:
                    raise self.fail(
                        f"state {state} has more implicitly labelled edges than the "
                        f"{1 << ap_count} letters"
                    )
                label = implicit_index
                implicit_index += 1
            dst = self.state_number("a destination state")
            if self.at("punct", "&"):
                raise NotSupportedError(
                    f"HOA line {line}: conjunctive edge targets (alternating automaton) are "
                    "not supported"
                )
            raw.edges.append((state, label, dst, self.acc_sig(), line))


def _stream(text: str) -> list[_Raw]:
    toks = _tokenize(text)
    out = []
    for part in _automaton_tokens(toks):
        p = _Parser(part, len(text))
        out.append(p.automaton())
        if p.peek() is not None:  # pragma: no cover - parts end at --END--
            raise p.fail(f"unexpected {p.value()!r} after --END--")
    return out


def _acceptance_sets(raw: _Raw) -> list[frozenset[int]] | None:
    """Conjuncts of Inf sets (each a union of sets); None for the condition ``f``."""
    acc = raw.acceptance
    if acc is None:
        raise AutomatonFormatError(
            f"HOA line {raw.first_line}: the automaton has no Acceptance: header",
            line=raw.first_line,
        )
    named = f" (acc-name: {raw.acc_name})" if raw.acc_name else ""

    def unsupported(part: bx.Expr) -> NotSupportedError:
        whole = bx.show(acc)
        culprit = "" if len(whole) < 200 else f" ({bx.show(part)} cannot be represented)"
        return NotSupportedError(
            f"HOA line {raw.acceptance_line}: acceptance {whole}{named} is not "
            f"(generalized) Büchi{culprit}; only conjunctions of Inf(...) are supported. "
            "Convert the automaton to Büchi first, e.g. with 'autfilt --ba'."
        )

    def flat(x: bx.Expr, kind: type[bx.And] | type[bx.Or]) -> list[bx.Expr]:
        # the operands of nested x's of this kind, left to right, without recursion
        out, stack = [], [x]
        while stack:
            y = stack.pop()
            if isinstance(y, kind):
                stack.extend(reversed(y.args))
            else:
                out.append(y)
        return out

    def disjunct_sets(x: bx.Expr) -> frozenset[int] | None:
        sets: set[int] = set()
        always = False
        for y in flat(x, bx.Or):
            if isinstance(y, bx.AccSet) and y.kind == "Inf" and not y.negated:
                sets.add(y.index)
            elif isinstance(y, bx.Const):
                always = always or y.value  # a true disjunct: the conjunct holds always
            else:
                raise unsupported(y)
        return None if always else frozenset(sets)

    sets: list[frozenset[int]] = []
    for c in flat(acc, bx.And):
        if isinstance(c, bx.Const) and c.value:
            continue
        s = disjunct_sets(c)
        if s is None:
            continue
        for k in s:
            if k >= raw.acc_sets:
                msg = f"acceptance uses set {k} but Acceptance: declares {raw.acc_sets} sets"
                raise _fail(msg, raw.acceptance_line)
        if not s:
            return None
        sets.append(s)
    return sets


def _num_states(raw: _Raw) -> int:
    """The declared state count (or one past the highest state used); every state used
    must be below it."""
    states_seen = set(raw.seen_states) | set(raw.start)
    for src, _, dst, _, _ in raw.edges:
        states_seen |= {src, dst}
    # every state number was checked against raw.max_states when it was read
    n = raw.num_states if raw.num_states is not None else max(states_seen, default=-1) + 1
    for q in sorted(states_seen):
        if q >= n:
            line = next((ln for s, _, d, _, ln in raw.edges if q in (s, d)), raw.first_line)
            raise AutomatonFormatError(
                f"HOA line {line}: state {q} is out of range (States: {n})", line=line
            )
    return n


def _check_marks(raw: _Raw) -> None:
    for marks in [m for *_, m, _ in raw.edges] + list(raw.state_marks.values()):
        for k in marks:
            if k >= raw.acc_sets:
                msg = f"acceptance set {k} is used but Acceptance: declares {raw.acc_sets} sets"
                raise _fail(msg, raw.first_line)


def _edges(raw: _Raw, atoms: tuple[str, ...]) -> tuple[list[Edge], list[frozenset[int]]]:
    """The edges with their guards, and each edge's marks (its own and its source's)."""
    edges = []
    raw_marks = []
    alias_cache: dict[str, Guard] = {}
    full = (1 << len(atoms)) - 1
    for src, label, dst, marks, line in raw.edges:
        if isinstance(label, int):  # implicit label: the letter with bits ``label``
            guard = Guard(((label, full & ~label),), atoms)
        else:
            try:
                guard = bx.to_guard(
                    label, atoms, aliases=raw.aliases, alias_cache=alias_cache, fail=_fail
                )
            except AutomatonFormatError:
                raise
            except AutomatonError as exc:  # pragma: no cover - defensive
                raise AutomatonFormatError(f"HOA line {line}: {exc}", line=line) from exc
        edges.append(Edge(src, guard, dst))
        raw_marks.append(marks | raw.state_marks.get(src, frozenset()))
    return edges, raw_marks


def _metadata(raw: _Raw) -> dict[str, object]:
    metadata: dict[str, object] = {
        "backend": raw.backend or "hoa",
        "formula": raw.name or "",
    }
    if raw.tool:
        metadata["tool"] = raw.tool
    if raw.acc_name:
        metadata["acc-name"] = raw.acc_name
    return metadata


def _build(raw: _Raw, generalized: bool) -> Automaton:
    """The automaton of a parsed HOA body: Büchi when the acceptance allows it (and
    ``generalized`` is off), else generalized Büchi, degeneralized unless ``generalized``."""
    atoms = tuple(raw.ap or [])
    n = _num_states(raw)
    _check_marks(raw)
    sets = _acceptance_sets(raw)
    edges, raw_marks = _edges(raw, atoms)
    names = None
    if raw.state_names:
        names = tuple(raw.state_names.get(q, str(q)) for q in range(n))
    metadata = _metadata(raw)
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
    """Read every automaton of an HOA stream, as a list (aborted ones are skipped).

    Like Spot's ``automata()``, but a list rather than an iterator: the text is in memory
    already, and a list says how many automata it held.

    Parameters
    ----------
    text
        HOA text (v1, or v1.1: its additions are headers and properties) holding zero or
        more automata. An automaton followed by ``--ABORT--`` (anywhere, even in the
        middle of a statement) is discarded, as the format says.
    generalized
        Return :class:`GeneralizedBuchiAutomaton` objects (transition-based marks) instead
        of degeneralizing to :class:`BuchiAutomaton`.

    Raises
    ------
    AutomatonFormatError
        Malformed text; the message and the ``line`` attribute give the line. Also a
        declared size the text cannot back (``States:`` beyond the text's length plus
        :data:`MAX_UNLISTED_STATES`, a number of 2^31 or more) and a label whose guard
        would exceed :data:`~ltlcomm.omega.boolexpr.MAX_CUBES` cubes.
    NotSupportedError
        Acceptance that is not (generalized) Büchi, alternation, or an unknown header that
        changes the meaning of the automaton (v1.1's ``Alphabet:``, for instance).

    Examples
    --------
    >>> from ltlcomm.omega import translate
    >>> two = write_hoa([translate("F a", "tableau"), translate("G a", "tableau")])
    >>> [a.num_states for a in read_hoa_all(two)]
    [2, 1]
    """
    return [_build(raw, generalized) for raw in _stream(text)]


def read_hoa(text: str, *, generalized: bool = False) -> Automaton:
    """Read the one automaton of an HOA text (like Spot's ``automaton()``).

    See :func:`read_hoa_all` for the parameters and the other errors.

    Raises
    ------
    AutomatonFormatError
        When the text holds no automaton, or several (the message says how many and
        where the second starts; read those with :func:`read_hoa_all`).

    Examples
    --------
    >>> from ltlcomm.omega import translate
    >>> two = write_hoa([translate("F a", "tableau"), translate("G a", "tableau")])
    >>> read_hoa(two)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ltlcomm.errors.AutomatonFormatError: HOA line 18: the text holds 2 automata; use ...
    """
    raws = _stream(text)
    if not raws:
        raise AutomatonFormatError("HOA line 1: no automaton in the text", line=1)
    if len(raws) > 1:
        line = raws[1].first_line
        raise AutomatonFormatError(
            f"HOA line {line}: the text holds {len(raws)} automata; use read_hoa_all to "
            "read them all",
            line=line,
        )
    return _build(raws[0], generalized)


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
