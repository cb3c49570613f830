"""Boolean expressions as the automaton readers see them: typed nodes, parsers, ``to_guard``.

The HOA, never-claim and LBT readers and :meth:`Guard.parse
<ltlcomm.omega.guard.Guard.parse>` share this module. Each reader tokenizes its own syntax
into :class:`Token` objects and walks them with one :class:`Cursor`; :func:`parse_infix`
(``!``, ``&``, ``|`` and parentheses, the operator spellings given by the caller) and
:func:`parse_prefix` (LBT's Polish notation) build the typed nodes; :func:`to_guard` turns
a node into a :class:`~ltlcomm.omega.guard.Guard`.

Nothing here recurses: parsing is a shunting-yard loop, and every walk over a tree uses an
explicit stack, so a 2,000-term disjunction or 500 nested parentheses cost what their
length costs. Chains of ``&``/``|`` become one n-ary node, and :func:`to_guard` builds a
disjunction with a single absorption pass and evaluates every alias once, so reading is
linear in the text except where the guard itself is large; a guard that would exceed
``max_cubes`` cubes is refused with a typed error instead of exhausting the memory.

Examples
--------
>>> toks = tokenize("a & !(b | c)", ATOM_PATTERN)
>>> expr = parse_infix(Cursor(toks, _fail_plain), primary=lambda cur: Var(cur.next("x").value))
>>> expr
And(args=(Var(name='a'), Not(arg=Or(args=(Var(name='b'), Var(name='c'))))))
>>> str(to_guard(expr, ("a", "b", "c")))
'a & !b & !c'
"""

from __future__ import annotations

import re
from collections import deque
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from typing import NamedTuple, NoReturn

from ltlcomm.errors import AutomatonError
from ltlcomm.omega.guard import Guard

__all__ = [
    "MAX_CUBES",
    "AccSet",
    "Alias",
    "And",
    "Const",
    "Cursor",
    "Equiv",
    "Expr",
    "Implies",
    "Not",
    "Or",
    "Token",
    "Var",
    "Xor",
    "first_names",
    "iter_vars",
    "parse_infix",
    "parse_prefix",
    "resolve_atoms",
    "show",
    "to_guard",
    "tokenize",
]

MAX_CUBES = 1 << 14
"""The largest guard (in cubes) :func:`to_guard` builds before refusing the expression."""


# --- nodes -------------------------------------------------------------------------------


@dataclass(frozen=True, slots=True)
class Const:
    """``true`` or ``false``."""

    value: bool


@dataclass(frozen=True, slots=True)
class Var:
    """An atomic proposition: a name, or (in HOA) its number in ``AP:``."""

    name: str | int
    line: int = field(default=0, compare=False, repr=False)


@dataclass(frozen=True, slots=True)
class Alias:
    """A reference to an HOA alias ``@name``, resolved by :func:`to_guard`."""

    name: str
    line: int = field(default=0, compare=False, repr=False)


@dataclass(frozen=True, slots=True)
class AccSet:
    """An HOA acceptance atom ``Inf(k)``, ``Fin(k)``, ``Inf(!k)`` or ``Fin(!k)``."""

    kind: str
    index: int
    negated: bool = False


@dataclass(frozen=True, slots=True)
class Not:
    """Negation."""

    arg: Expr


@dataclass(frozen=True, slots=True)
class And:
    """Conjunction of two or more operands."""

    args: tuple[Expr, ...]


@dataclass(frozen=True, slots=True)
class Or:
    """Disjunction of two or more operands."""

    args: tuple[Expr, ...]


@dataclass(frozen=True, slots=True)
class Implies:
    """``left -> right`` (LBT's ``i``)."""

    left: Expr
    right: Expr


@dataclass(frozen=True, slots=True)
class Equiv:
    """``left <-> right`` (LBT's ``e``)."""

    left: Expr
    right: Expr


@dataclass(frozen=True, slots=True)
class Xor:
    """``left xor right`` (LBT's ``^``)."""

    left: Expr
    right: Expr


Expr = Const | Var | Alias | AccSet | Not | And | Or | Implies | Equiv | Xor
"""A Boolean expression node."""


def _children(x: Expr) -> tuple[Expr, ...]:
    if isinstance(x, And | Or):
        return x.args
    if isinstance(x, Not):
        return (x.arg,)
    if isinstance(x, Implies | Equiv | Xor):
        return (x.left, x.right)
    return ()


def iter_vars(expr: Expr) -> Iterator[Var]:
    """The :class:`Var` leaves of ``expr``, left to right (iteratively).

    Examples
    --------
    >>> [v.name for v in iter_vars(And((Var("b"), Not(Var("a")), Var("b"))))]
    ['b', 'a', 'b']
    """
    stack = [expr]
    while stack:
        x = stack.pop()
        if isinstance(x, Var):
            yield x
        else:
            stack.extend(reversed(_children(x)))


def first_names(exprs: Iterable[Expr]) -> list[str]:
    """The names of the :class:`Var` leaves of ``exprs``, in order of first appearance.

    Examples
    --------
    >>> first_names([Or((Var("b"), Var("a"))), Var("b"), Var("c")])
    ['b', 'a', 'c']
    """
    seen: dict[str, None] = {}
    for e in exprs:
        for v in iter_vars(e):
            seen.setdefault(str(v.name))
    return list(seen)


def show(expr: Expr, limit: int = 200) -> str:
    """``expr`` as text (``&``, ``|``, ``!``, ``t``, ``f``, ``Inf(k)``), cut at ``limit``.

    Examples
    --------
    >>> show(And((AccSet("Fin", 0), Or((AccSet("Inf", 1, True), Const(True))))))
    '(Fin(0) & (Inf(!1) | t))'
    """
    out: list[str] = []
    # items: a node to print, or a literal piece of text
    stack: list[Expr | str] = [expr]
    size = 0
    while stack and size <= limit:
        x = stack.pop()
        if isinstance(x, str):
            piece = x
        elif isinstance(x, Const):
            piece = "t" if x.value else "f"
        elif isinstance(x, Var | Alias):
            piece = str(x.name)
        elif isinstance(x, AccSet):
            piece = f"{x.kind}({'!' if x.negated else ''}{x.index})"
        elif isinstance(x, Not):
            stack.append(x.arg)
            piece = "!"
        else:
            sep = {And: " & ", Or: " | ", Implies: " -> ", Equiv: " <-> ", Xor: " xor "}
            kids = _children(x)
            stack.append(")")
            for k, c in enumerate(reversed(kids)):
                stack.append(c)
                if k < len(kids) - 1:
                    stack.append(sep[type(x)])
            piece = "("
        out.append(piece)
        size += len(piece)
    text = "".join(out)
    return text if not stack else text[:limit] + " ..."


def resolve_atoms(
    exprs: Iterable[Expr], atoms: Sequence[str] | None, fail: Callable[[str, int], Exception]
) -> tuple[str, ...]:
    """The atom order of a reader's result: ``atoms`` if given (it must hold every name of
    ``exprs``; else ``fail(message, 1)`` is raised), the names in order of first
    appearance otherwise.

    Examples
    --------
    >>> resolve_atoms([Var("b"), Var("a")], None, _fail_plain)
    ('b', 'a')
    >>> resolve_atoms([Var("b")], ("a",), _fail_plain)
    Traceback (most recent call last):
    ...
    ltlcomm.errors.AutomatonError: atoms ['b'] are not among ('a',)
    """
    found = first_names(exprs)
    if atoms is None:
        return tuple(found)
    atoms_t = tuple(atoms)
    unknown = [a for a in found if a not in atoms_t]
    if unknown:
        raise fail(f"atoms {unknown} are not among {atoms_t}", 1)
    return atoms_t


# --- tokens and the cursor ---------------------------------------------------------------


class Token(NamedTuple):
    """One token: its kind (reader-specific: ``"op"``, ``"int"``, ...), text and line."""

    kind: str
    value: str
    line: int


Fail = Callable[[str, int], Exception]
"""Builds the reader's error from a message and a line number."""


class Cursor:
    """A position in a token list, with the look-ahead and error helpers every reader needs.

    Parameters
    ----------
    tokens
        The tokens.
    fail
        ``fail(message, line)`` returns the exception to raise (the reader's own type and
        message prefix, e.g. ``"HOA line 3: ..."``).
    """

    __slots__ = ("_fail", "i", "toks")

    def __init__(self, tokens: Sequence[Token], fail: Fail):
        self.toks = tokens
        self.i = 0
        self._fail = fail

    def peek(self, k: int = 0) -> Token | None:
        """The token ``k`` places ahead, or None at the end."""
        j = self.i + k
        return self.toks[j] if j < len(self.toks) else None

    def value(self, k: int = 0) -> str | None:
        """The text of the token ``k`` places ahead, or None at the end."""
        t = self.peek(k)
        return None if t is None else t.value

    def at(self, kind: str | None = None, value: str | None = None) -> bool:
        """Whether the next token has this kind (and text)."""
        t = self.peek()
        return (
            t is not None
            and (kind is None or t.kind == kind)
            and (value is None or t.value == value)
        )

    def line(self) -> int:
        """The line of the next token (of the last one at the end)."""
        t = self.peek()
        if t is not None:
            return t.line
        return self.toks[-1].line if self.toks else 1

    def fail(self, message: str, line: int | None = None) -> Exception:
        """The reader's error for ``message`` at ``line`` (default: the next token's)."""
        return self._fail(message, self.line() if line is None else line)

    def next(self, what: str) -> Token:
        """Consume and return the next token; ``what`` names it in the end-of-input error."""
        t = self.peek()
        if t is None:
            raise self.fail(f"unexpected end of input, expected {what}")
        self.i += 1
        return t

    def expect(self, kind: str | None, what: str, value: str | None = None) -> Token:
        """Consume the next token, which must have this kind (and text)."""
        t = self.next(what)
        if (kind is not None and t.kind != kind) or (value is not None and t.value != value):
            raise self.fail(f"expected {what}, found {t.value!r}", t.line)
        return t


def tokenize(text: str, pattern: re.Pattern[str], fail: Fail | None = None) -> list[Token]:
    """Split ``text`` with ``pattern`` (named groups give the kinds) in one linear pass.

    White space and newlines are skipped (newlines counted); the group ``comment`` is
    dropped. A character no group matches raises ``fail(message, line)`` (default
    :class:`AutomatonError`) naming the character.

    Examples
    --------
    >>> [(t.kind, t.value) for t in tokenize("a&&!b", ATOM_PATTERN)]
    [('atom', 'a'), ('op', '&&'), ('op', '!'), ('atom', 'b')]
    """
    full = _with_space(pattern)
    toks: list[Token] = []
    pos, line, n = 0, 1, len(text)
    match = full.match
    while pos < n:
        m = match(text, pos)
        if m is None or m.end() == pos:
            raise (fail or _fail_plain)(f"unexpected character {text[pos]!r}", line)
        kind = m.lastgroup
        if kind == "_nl":
            line += 1
        elif kind != "_ws":
            value = m.group()
            if kind != "comment":
                toks.append(Token(kind or "", value, line))
            line += value.count("\n")
        pos = m.end()
    return toks


_SPACED: dict[re.Pattern[str], re.Pattern[str]] = {}


def _with_space(pattern: re.Pattern[str]) -> re.Pattern[str]:
    # the caller's pattern behind white space and newline alternatives: one match a token
    full = _SPACED.get(pattern)
    if full is None:
        full = _SPACED[pattern] = re.compile(
            r"(?P<_ws>[^\S\n]+)|(?P<_nl>\n)|(?:" + pattern.pattern + ")", pattern.flags
        )
    return full


ATOM_PATTERN = re.compile(
    r"(?P<op>&&|\|\||[&|!()~])|(?P<atom>\"[^\"]*\"|@[A-Za-z0-9_.-]+|[A-Za-z0-9_.]+)"
)
"""The tokens of :meth:`Guard.parse <ltlcomm.omega.guard.Guard.parse>`'s syntax."""


def _fail_plain(message: str, line: int) -> Exception:
    return AutomatonError(message)


# --- parsers -----------------------------------------------------------------------------


class _Flat:
    """An n-ary And/Or under construction (operands in a deque: merging is cheap)."""

    __slots__ = ("items", "kind")

    def __init__(self, kind: type[And] | type[Or], items: deque[Expr]):
        self.kind = kind
        self.items = items


def _seal(x: Expr | _Flat) -> Expr:
    if isinstance(x, _Flat):
        return x.kind(tuple(x.items))
    return x


def _join(kind: type[And] | type[Or], left: Expr | _Flat, right: Expr | _Flat) -> _Flat:
    # a & b & c is one And of three operands; the longer run absorbs the shorter one
    lf = left if isinstance(left, _Flat) and left.kind is kind else None
    rf = right if isinstance(right, _Flat) and right.kind is kind else None
    if lf is not None and rf is not None:
        if len(lf.items) >= len(rf.items):
            lf.items.extend(rf.items)
            return lf
        rf.items.extendleft(reversed(lf.items))
        return rf
    if lf is not None:
        lf.items.append(_seal(right))
        return lf
    if rf is not None:
        rf.items.appendleft(_seal(left))
        return rf
    return _Flat(kind, deque((_seal(left), _seal(right))))


_NOT, _AND, _OR, _OPEN = "not", "and", "or", "("
_PRECEDENCE = {_NOT: 3, _AND: 2, _OR: 1}


def parse_infix(
    cur: Cursor,
    *,
    primary: Callable[[Cursor], Expr],
    op_kind: str = "op",
    and_ops: frozenset[str] = frozenset({"&", "&&"}),
    or_ops: frozenset[str] = frozenset({"|", "||"}),
    not_ops: frozenset[str] = frozenset({"!", "~"}),
    what: str = "an expression",
) -> Expr:
    """Parse ``!``/``&``/``|`` with parentheses from ``cur`` (shunting-yard, no recursion).

    ``!`` binds tightest, then ``&``, then ``|``. Operators and parentheses are the tokens
    of kind ``op_kind`` with the given texts; any other token where an operand is expected
    is handed to ``primary(cur)``, which consumes it (and whatever else forms the operand)
    and returns the node. Parsing stops before the first token that cannot continue the
    expression (a ``]``, ``->``, ...), which the caller then expects.

    Examples
    --------
    >>> toks = tokenize("!a | b & c | d", ATOM_PATTERN)
    >>> e = parse_infix(Cursor(toks, _fail_plain), primary=lambda c: Var(c.next("x").value))
    >>> isinstance(e, Or) and len(e.args), e.args[1]
    (3, And(args=(Var(name='b'), Var(name='c'))))
    """
    operands: list[Expr | _Flat] = []
    ops: list[tuple[str, Token | None]] = []

    def reduce_top() -> None:
        op, _ = ops.pop()
        right = operands.pop()
        if op == _NOT:
            operands.append(Not(_seal(right)))
        else:
            left = operands.pop()
            operands.append(_join(And if op == _AND else Or, left, right))

    want_operand = True
    depth = 0  # open parentheses on ops
    while True:
        tok = cur.peek()
        is_op = tok is not None and tok.kind == op_kind
        if want_operand:
            if tok is None:
                raise cur.fail(f"unexpected end of input, expected {what}")
            if is_op and tok.value in not_ops:
                cur.i += 1
                ops.append((_NOT, tok))
            elif is_op and tok.value == "(":
                cur.i += 1
                ops.append((_OPEN, tok))
                depth += 1
            elif is_op:
                raise cur.fail(f"unexpected {tok.value!r} in {what}", tok.line)
            else:
                operands.append(primary(cur))
                want_operand = False
            continue
        if is_op and tok is not None and (tok.value in and_ops or tok.value in or_ops):
            op = _AND if tok.value in and_ops else _OR
            while ops and ops[-1][0] != _OPEN and _PRECEDENCE[ops[-1][0]] >= _PRECEDENCE[op]:
                reduce_top()
            cur.i += 1
            ops.append((op, tok))
            want_operand = True
        elif is_op and tok is not None and tok.value == ")" and depth:
            cur.i += 1
            while ops[-1][0] != _OPEN:
                reduce_top()
            ops.pop()
            depth -= 1
        else:
            break
    while ops:
        if ops[-1][0] == _OPEN:
            found = "the end" if tok is None else repr(tok.value)
            raise cur.fail(f"missing ')' before {found}")
        reduce_top()
    return _seal(operands[0])


_PREFIX_NARY: dict[str, type[And] | type[Or]] = {"&": And, "|": Or}
_PREFIX_BINARY: dict[str, type[Implies] | type[Equiv] | type[Xor]] = {
    "i": Implies,
    "e": Equiv,
    "^": Xor,
}


def parse_prefix(cur: Cursor, *, leaf: Callable[[Token], Expr]) -> Expr:
    """Parse one expression in LBT's prefix notation (``& | i e ^`` binary, ``!`` unary).

    ``leaf(token)`` turns any other token into a node (and raises on a bad one). No
    recursion: an explicit stack of pending operators.

    Examples
    --------
    >>> toks = [Token("w", v, 1) for v in "| & a ! b c".split()]
    >>> parse_prefix(Cursor(toks, _fail_plain), leaf=lambda t: Var(t.value))
    Or(args=(And(args=(Var(name='a'), Not(arg=Var(name='b')))), Var(name='c')))
    """
    # each frame: [operator, operands so far]
    stack: list[tuple[str, list[Expr | _Flat]]] = []
    while True:
        tok = cur.next("a guard")
        value: Expr | _Flat
        if tok.value == "!" or tok.value in _PREFIX_NARY or tok.value in _PREFIX_BINARY:
            stack.append((tok.value, []))
            continue
        value = leaf(tok)
        while stack:
            op, args = stack[-1]
            args.append(value)
            if op != "!" and len(args) < 2:
                break
            stack.pop()
            if op == "!":
                value = Not(_seal(args[0]))
            elif op in _PREFIX_NARY:
                value = _join(_PREFIX_NARY[op], args[0], args[1])
            else:
                value = _PREFIX_BINARY[op](_seal(args[0]), _seal(args[1]))
        else:
            return _seal(value)


# --- to Guard ----------------------------------------------------------------------------


class _GuardBuilder:
    """One evaluation of :func:`to_guard`: the atoms' literals, the aliases evaluated so
    far, and the line of the node at hand (for error messages)."""

    __slots__ = (
        "alias_done",
        "aliases",
        "atoms",
        "done",
        "error",
        "false",
        "in_progress",
        "index",
        "line",
        "literals",
        "max_cubes",
        "true",
    )

    def __init__(
        self,
        atoms: tuple[str, ...],
        error: Fail,
        aliases: Mapping[str, Expr],
        alias_cache: dict[str, Guard],
        max_cubes: int,
    ) -> None:
        self.atoms = atoms
        self.error = error
        self.index = {a: i for i, a in enumerate(atoms)}
        self.aliases = aliases
        self.alias_done = alias_cache
        self.max_cubes = max_cubes
        self.true, self.false = Guard.true(atoms), Guard.false(atoms)
        self.done: dict[int, Guard] = {}
        self.in_progress: set[str] = set()
        self.literals: dict[tuple[str | int, bool], Guard] = {}
        self.line = 0

    def literal(self, v: Var, positive: bool = True) -> Guard:
        g = self.literals.get((v.name, positive))
        if g is not None:
            return g
        atoms = self.atoms
        if isinstance(v.name, int):
            if not 0 <= v.name < len(atoms):
                raise self.error(
                    f"atomic proposition {v.name} is not declared (AP: lists {len(atoms)})",
                    v.line,
                )
            bit = 1 << v.name
        elif v.name in self.index:
            bit = 1 << self.index[v.name]
        else:
            raise self.error(f"unknown atom {v.name!r}; atoms: {atoms}", v.line)
        # ~literal is the single negative cube: no complement to compute
        g = self.literals[v.name, positive] = Guard(((bit, 0) if positive else (0, bit),), atoms)
        return g

    def too_big(self, n: int) -> NoReturn:
        raise self.error(
            f"the expression expands to more than {self.max_cubes} cubes ({n}); "
            "simplify it or split the edge",
            self.line,
        )

    def conj(self, gs: Sequence[Guard]) -> Guard:
        if all(len(g.cubes) == 1 for g in gs):
            # a conjunction of cubes (Spot's labels are sums of these) is one cube
            p = n = 0
            for g in gs:
                p |= g.cubes[0][0]
                n |= g.cubes[0][1]
            return Guard(((p, n),), self.atoms)
        out = gs[0]
        for g in gs[1:]:
            if len(out.cubes) * len(g.cubes) > self.max_cubes:
                self.too_big(len(out.cubes) * len(g.cubes))
            out = out & g
        return out

    def neg(self, g: Guard) -> Guard:
        try:
            return g.invert(max_cubes=self.max_cubes)
        except AutomatonError:
            self.too_big(self.max_cubes + 1)

    def constant(self, node: Const | AccSet) -> Guard:
        """The guard of a constant; an acceptance atom is an error in a label."""
        if isinstance(node, AccSet):
            raise self.error(f"acceptance atom {node.kind}({node.index}) in a label", self.line)
        return self.true if node.value else self.false

    def alias(self, node: Alias, expanded: bool, stack: list[tuple[Expr, bool]]) -> None:
        """An alias: its cached guard, or its definition evaluated first (once)."""
        self.line = node.line
        name, key = node.name, id(node)
        if name in self.alias_done:
            self.done[key] = self.alias_done[name]
        elif expanded:
            self.in_progress.discard(name)
            self.alias_done[name] = self.done[key] = self.done[id(self.aliases[name])]
        else:
            if name not in self.aliases:
                raise self.error(f"alias {name} is not defined", node.line)
            if name in self.in_progress:
                raise self.error(f"alias {name} is defined in terms of itself", node.line)
            self.in_progress.add(name)
            stack.append((node, True))
            stack.append((self.aliases[name], False))

    def combine(self, node: Expr, kids: list[Guard]) -> Guard:
        """The guard of an operator node from its operands' guards."""
        if isinstance(node, Not):
            return self.neg(kids[0])
        if isinstance(node, And):
            return self.conj(kids)
        if isinstance(node, Or):
            total = sum(len(g.cubes) for g in kids)
            if total > self.max_cubes:
                self.too_big(total)
            # one absorption pass over all the operands' cubes, not one per '|'
            return Guard(tuple(c for g in kids for c in g.cubes), self.atoms)
        a, b = kids
        na, nb = self.neg(a), self.neg(b)
        if isinstance(node, Implies):
            return na | b
        if isinstance(node, Equiv):
            return self.conj((a, b)) | self.conj((na, nb))
        return self.conj((a, nb)) | self.conj((na, b))

    def run(self, expr: Expr) -> Guard:
        """Post-order over the expression with an explicit stack (no recursion); literals,
        the bulk of large labels, are handled in the loop itself."""
        done, literal = self.done, self.literal
        stack: list[tuple[Expr, bool]] = [(expr, False)]
        while stack:
            node, expanded = stack.pop()
            key = id(node)
            if key in done:
                continue
            if isinstance(node, Var):
                self.line = node.line
                done[key] = literal(node)
            elif isinstance(node, Not) and isinstance(node.arg, Var):
                self.line = node.arg.line
                done[key] = literal(node.arg, positive=False)
            elif isinstance(node, Const | AccSet):
                done[key] = self.constant(node)
            elif isinstance(node, Alias):
                self.alias(node, expanded, stack)
            elif not expanded:
                stack.append((node, True))
                stack.extend((c, False) for c in reversed(_children(node)))
            else:
                done[key] = self.combine(node, [done[id(c)] for c in _children(node)])
        return done[id(expr)]


def to_guard(
    expr: Expr,
    atoms: Sequence[str],
    *,
    aliases: Mapping[str, Expr] | None = None,
    alias_cache: dict[str, Guard] | None = None,
    fail: Fail | None = None,
    max_cubes: int = MAX_CUBES,
) -> Guard:
    """The :class:`~ltlcomm.omega.guard.Guard` of ``expr`` over ``atoms`` (iteratively).

    A :class:`Var` with a str name is looked up in ``atoms``, one with an int name is the
    atom of that index; an :class:`Alias` is looked up in ``aliases`` and evaluated once
    however often it is used (and across calls, when the same ``alias_cache`` dict is
    passed each time with the same ``atoms``). ``fail(message, line)`` builds the error for
    an unknown atom
    or alias, a cyclic alias, or a guard of more than ``max_cubes`` cubes (default
    :class:`AutomatonError` without a line).

    Examples
    --------
    >>> e = Or((And((Var("a"), Not(Var("b")))), Alias("@c")))
    >>> str(to_guard(e, ("a", "b", "c"), aliases={"@c": Var("c")}))
    '(a & !b) | c'
    """
    builder = _GuardBuilder(
        tuple(atoms),
        fail or _fail_plain,
        aliases or {},
        {} if alias_cache is None else alias_cache,
        max_cubes,
    )
    return builder.run(expr)
