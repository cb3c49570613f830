"""The shared Boolean-expression layer of the readers: parsers, to_guard, limits."""

from __future__ import annotations

import sys

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ltlcomm.errors import AutomatonError
from ltlcomm.omega import boolexpr as bx
from ltlcomm.omega.guard import Guard, mask_letter

ATOMS = ("a", "b", "c")


def infix(text: str) -> bx.Expr:
    cur = bx.Cursor(bx.tokenize(text, bx.ATOM_PATTERN), lambda m, ln: AutomatonError(m))

    def primary(c: bx.Cursor) -> bx.Expr:
        tok = c.next("an operand")
        if tok.value in ("1", "0"):
            return bx.Const(tok.value == "1")
        return bx.Var(tok.value)

    expr = bx.parse_infix(cur, primary=primary)
    assert cur.peek() is None
    return expr


def prefix(text: str) -> bx.Expr:
    toks = [bx.Token("w", v, 1) for v in text.split()]
    cur = bx.Cursor(toks, lambda m, ln: AutomatonError(m))
    expr = bx.parse_prefix(cur, leaf=lambda t: bx.Var(t.value))
    assert cur.peek() is None
    return expr


def truth(expr: bx.Expr, letter: frozenset[str]) -> bool:
    # independent oracle: the textbook recursive evaluation (only on shallow trees)
    if isinstance(expr, bx.Const):
        return expr.value
    if isinstance(expr, bx.Var):
        return expr.name in letter
    if isinstance(expr, bx.Not):
        return not truth(expr.arg, letter)
    if isinstance(expr, bx.And):
        return all(truth(x, letter) for x in expr.args)
    if isinstance(expr, bx.Or):
        return any(truth(x, letter) for x in expr.args)
    a, b = truth(expr.left, letter), truth(expr.right, letter)
    if isinstance(expr, bx.Implies):
        return (not a) or b
    if isinstance(expr, bx.Equiv):
        return a == b
    return a != b


def test_hand_checked_precedence_and_flattening():
    e = infix("!a | b & c | a & !b")
    assert e == bx.Or(
        (
            bx.Not(bx.Var("a")),
            bx.And((bx.Var("b"), bx.Var("c"))),
            bx.And((bx.Var("a"), bx.Not(bx.Var("b")))),
        )
    )
    # parentheses group; chains of one operator are one n-ary node
    assert infix("(a | b) | (c | a)") == bx.Or(tuple(bx.Var(x) for x in "abca"))
    assert infix("!!(a)") == bx.Not(bx.Not(bx.Var("a")))
    assert prefix("| & a ! b c") == bx.Or((bx.And((bx.Var("a"), bx.Not(bx.Var("b")))), bx.Var("c")))
    assert prefix("i a e b ^ c a") == bx.Implies(
        bx.Var("a"), bx.Equiv(bx.Var("b"), bx.Xor(bx.Var("c"), bx.Var("a")))
    )
    assert str(bx.to_guard(infix("a & !b | c"), ATOMS)) == "(a & !b) | c"
    assert bx.first_names([infix("c | a"), infix("b & c")]) == ["c", "a", "b"]


def test_syntax_errors_are_typed():
    with pytest.raises(AutomatonError, match="missing '\\)' before the end"):
        infix("(a | b")
    with pytest.raises(AutomatonError, match="unexpected '&'"):
        infix("a | & b")
    with pytest.raises(AutomatonError, match="unexpected end of input"):
        infix("a &")
    with pytest.raises(AutomatonError, match="unexpected character '\\$'"):
        infix("a $ b")
    with pytest.raises(AutomatonError, match="end of input"):
        prefix("& a")


def test_aliases_are_evaluated_once_and_cycles_refused():
    # 40 chained aliases, each using the previous one three times: 3^40 leaves if expanded
    aliases: dict[str, bx.Expr] = {"@x0": bx.Or((bx.Var("a"), bx.Var("b")))}
    for i in range(1, 41):
        prev = bx.Alias(f"@x{i - 1}")
        aliases[f"@x{i}"] = bx.Or((bx.And((prev, prev)), prev))
    assert str(bx.to_guard(bx.Alias("@x40"), ATOMS, aliases=aliases)) == "a | b"
    cyclic = {"@p": bx.Not(bx.Alias("@q")), "@q": bx.And((bx.Var("a"), bx.Alias("@p")))}
    with pytest.raises(AutomatonError, match="@p is defined in terms of itself"):
        bx.to_guard(bx.Alias("@p"), ATOMS, aliases=cyclic)
    with pytest.raises(AutomatonError, match="alias @z is not defined"):
        bx.to_guard(bx.Alias("@z"), ATOMS, aliases={})


def test_deep_trees_need_no_recursion():
    depth = 4 * sys.getrecursionlimit()
    assert bx.to_guard(infix("(" * depth + "a" + ")" * depth), ATOMS) == Guard.literal("a", ATOMS)
    # alternating operators nest for real: And(a, Or(b, And(a, Or(...))))
    text = "a & (b | " * depth + "c" + ")" * depth
    g = bx.to_guard(infix(text), ATOMS)
    assert g == Guard.parse("a & b | a & c", ATOMS)
    nots = bx.to_guard(infix("!" * (depth + 1) + "a"), ATOMS)
    assert nots == Guard.literal("a", ATOMS, positive=False)
    assert bx.to_guard(prefix("! " * depth + "b"), ATOMS) == Guard.literal("b", ATOMS)
    assert bx.to_guard(prefix("| " * depth + "a " * (depth + 1)), ATOMS) == Guard.literal(
        "a", ATOMS
    )
    assert len(bx.show(infix(text), limit=50)) < 60


def test_large_guards_are_refused_with_a_typed_error():
    atoms = tuple(f"{c}{i}" for i in range(20) for c in "xy")
    product = " & ".join(f"(x{i} | y{i})" for i in range(20))  # 2^20 cubes
    with pytest.raises(AutomatonError, match="more than 16384 cubes"):
        Guard.parse(product, atoms)
    negated = "!(" + " | ".join(f"(x{i} & y{i})" for i in range(20)) + ")"
    with pytest.raises(AutomatonError, match="more than 16384 cubes"):
        Guard.parse(negated, atoms)
    # below the limit the same shapes are read exactly
    small = Guard.parse(" & ".join(f"(x{i} | y{i})" for i in range(4)), atoms)
    assert len(small.cubes) == 16


def exprs(depth: int) -> st.SearchStrategy[bx.Expr]:
    leaves = st.one_of(st.sampled_from(ATOMS).map(bx.Var), st.booleans().map(bx.Const))

    def extend(inner: st.SearchStrategy[bx.Expr]) -> st.SearchStrategy[bx.Expr]:
        two = st.tuples(inner, inner)
        return st.one_of(
            inner.map(bx.Not),
            st.lists(inner, min_size=2, max_size=3).map(lambda xs: bx.And(tuple(xs))),
            st.lists(inner, min_size=2, max_size=3).map(lambda xs: bx.Or(tuple(xs))),
            two.map(lambda p: bx.Implies(*p)),
            two.map(lambda p: bx.Equiv(*p)),
            two.map(lambda p: bx.Xor(*p)),
        )

    return st.recursive(leaves, extend, max_leaves=depth)


@settings(max_examples=150)
@given(exprs(12))
def test_to_guard_matches_the_truth_table(expr):
    g = bx.to_guard(expr, ATOMS)
    for m in range(8):
        letter = mask_letter(m, ATOMS)
        assert g.evaluate_mask(m) == truth(expr, letter)


def to_text(expr: bx.Expr) -> str:
    # the printer under test is bx.show; this one writes the parser's syntax
    if isinstance(expr, bx.Const):
        return "1" if expr.value else "0"
    if isinstance(expr, bx.Var):
        return str(expr.name)
    if isinstance(expr, bx.Not):
        return "!(" + to_text(expr.arg) + ")"
    if isinstance(expr, bx.And | bx.Or):
        op = " & " if isinstance(expr, bx.And) else " | "
        return "(" + op.join(to_text(x) for x in expr.args) + ")"
    raise AssertionError(expr)


@settings(max_examples=100)
@given(
    exprs(10).filter(
        lambda e: not any(isinstance(x, bx.Implies | bx.Equiv | bx.Xor) for x in _nodes(e))
    )
)
def test_infix_parse_agrees_with_the_tree(expr):
    parsed = infix(to_text(expr))
    for m in range(8):
        letter = mask_letter(m, ATOMS)
        assert truth(parsed, letter) == truth(expr, letter)


def _nodes(e: bx.Expr) -> list[bx.Expr]:
    out, stack = [], [e]
    while stack:
        x = stack.pop()
        out.append(x)
        if isinstance(x, bx.And | bx.Or):
            stack.extend(x.args)
        elif isinstance(x, bx.Not):
            stack.append(x.arg)
        elif isinstance(x, bx.Implies | bx.Equiv | bx.Xor):
            stack.extend((x.left, x.right))
    return out
