"""Negation normal form and a simplifier with sound rewrite rules.

:func:`nnf` pushes negations down to the atoms with the dualities of LTL and expands
``->``, ``<->`` and ``xor``. :func:`simplify` rewrites bottom-up with the rules of
:data:`RULES`, each an equivalence written in the formula syntax itself, with the atoms
``a`` and ``b`` standing for any subformulas (``"F F a" -> "F a"``). Every rule makes the
formula strictly smaller, so rewriting stops; tests check each rule for equivalence with
the semantics on random lasso words.

Neither function recurses on the depth of the formula.

Examples
--------
>>> from ltlcomm.logic import parse
>>> str(nnf(parse("!(a U (b -> G c))")))
'!a R (b & F !c)'
>>> str(simplify(parse("F G F p & (true U q) & (q | q)")))
'G F p & F q & q'
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from ltlcomm.logic.ast import (
    FALSE,
    TRUE,
    And,
    Atom,
    BinaryOperator,
    Constant,
    Equiv,
    Finally,
    Formula,
    Globally,
    Implies,
    Not,
    Or,
    Release,
    StrongRelease,
    UnaryOperator,
    Until,
    WeakUntil,
    Xor,
    fold,
)
from ltlcomm.logic.implication import Implication
from ltlcomm.logic.parser import as_formula, parse

__all__ = [
    "RULES",
    "Rule",
    "is_eventual",
    "is_nnf",
    "is_syntactic_obligation",
    "is_universal",
    "nnf",
    "simplify",
    "temporal_simplify",
]

# the negation of each operator in negation normal form
_DUAL: dict[type[BinaryOperator], type[BinaryOperator]] = {
    And: Or,
    Or: And,
    Until: Release,
    Release: Until,
    WeakUntil: StrongRelease,
    StrongRelease: WeakUntil,
}

_NNF_CLASSES = (
    Constant,
    Atom,
    And,
    Or,
    Until,
    Release,
    WeakUntil,
    StrongRelease,
    Finally,
    Globally,
)


def is_nnf(formula: Formula) -> bool:
    """True when negations apply only to atoms and no ``->``, ``<->``, ``xor`` occurs.

    Examples
    --------
    >>> from ltlcomm.logic import parse
    >>> is_nnf(parse("!a U G b")), is_nnf(parse("!F a")), is_nnf(parse("a -> b"))
    (True, False, False)
    """

    def ok(node: Formula, kids: tuple[bool, ...]) -> bool:
        if isinstance(node, Not):
            return isinstance(node.operand, Atom)
        return isinstance(node, _NNF_CLASSES) and all(kids)

    return fold(formula, ok)


def _already_nnf(formula: Formula) -> bool:
    """:func:`is_nnf`, without a fold (each shared subtree visited once)."""
    stack = [formula]
    seen: set[int] = set()
    while stack:
        node = stack.pop()
        if id(node) in seen:
            continue
        seen.add(id(node))
        if isinstance(node, Not):
            if not isinstance(node.operand, Atom):
                return False
        elif not isinstance(node, _NNF_CLASSES):
            return False
        elif isinstance(node, BinaryOperator):
            stack.append(node.left)
            stack.append(node.right)
        elif isinstance(node, UnaryOperator):
            stack.append(node.operand)
    return True


def nnf(formula: Formula | str) -> Formula:
    """The negation normal form of a formula.

    The result uses only constants, atoms, negated atoms, ``& | U R W M F G``; it is
    equivalent to the input. ``a -> b`` becomes ``!a | b``, ``a <-> b`` becomes
    ``(a & b) | (!a & !b)`` and ``a xor b`` becomes ``(a & !b) | (!a & b)``; the two copies
    of ``a`` and ``b`` are the same objects, so memory stays linear in the input, although
    :attr:`Formula.size` and the printed text can grow exponentially with nested ``<->``.

    Parameters
    ----------
    formula
        A formula, or its text.

    Returns
    -------
    Formula

    Examples
    --------
    >>> from ltlcomm.logic import parse
    >>> str(nnf(parse("!G(a -> F b)")))
    'F(a & G !b)'
    >>> str(nnf(parse("!(a W b)")))
    '!a M !b'
    """
    root = as_formula(formula)
    if _already_nnf(root):
        return root  # the common case after simplify: nothing to rewrite
    # (node, negated) -> result; iterative depth-first evaluation with an explicit stack
    done: dict[tuple[int, bool], Formula] = {}
    stack: list[tuple[Formula, bool]] = [(root, False)]

    def needs(node: Formula, neg: bool) -> list[tuple[Formula, bool]]:
        if isinstance(node, Not):
            return [(node.operand, not neg)]
        if isinstance(node, (Finally, Globally)):
            return [(node.operand, neg)]
        if isinstance(node, Implies):
            return [(node.left, not neg), (node.right, neg)]
        if isinstance(node, (Equiv, Xor)):
            return [(node.left, False), (node.right, False), (node.left, True), (node.right, True)]
        if isinstance(node, BinaryOperator):
            return [(node.left, neg), (node.right, neg)]
        return []

    ready: set[tuple[int, bool]] = set()  # the entries whose operands were pushed
    while stack:
        node, neg = stack.pop()
        key = (id(node), neg)
        if key in done:
            continue
        deps = needs(node, neg)
        if deps and key not in ready:
            ready.add(key)
            stack.append((node, neg))
            stack.extend(d for d in deps if (id(d[0]), d[1]) not in done)
            continue
        r = [done[(id(d[0]), d[1])] for d in deps]
        result: Formula
        if isinstance(node, Atom):
            result = Not(node) if neg else node
        elif isinstance(node, Constant):
            result = (FALSE if node.value else TRUE) if neg else node
        elif isinstance(node, Not):
            result = node if not neg and isinstance(node.operand, Atom) else r[0]
        elif isinstance(node, Finally | Globally):
            if not neg and r[0] is node.operand:
                result = node  # unchanged below: the same object
            else:
                dual = Globally if isinstance(node, Finally) else Finally
                result = dual(r[0]) if neg else type(node)(r[0])
        elif isinstance(node, Implies):  # a -> b == !a | b;  !(a -> b) == a & !b
            result = And(r[0], r[1]) if neg else Or(r[0], r[1])
        elif isinstance(node, (Equiv, Xor)):
            pa, pb, na, nb = r
            equal = Or(And(pa, pb), And(na, nb))
            differ = Or(And(pa, nb), And(na, pb))
            positive = isinstance(node, Equiv)
            result = equal if positive != neg else differ
        else:
            assert isinstance(node, BinaryOperator)
            if not neg and r[0] is node.left and r[1] is node.right:
                result = node
            else:
                cls = _DUAL[type(node)] if neg else type(node)
                result = cls(r[0], r[1])
        done[key] = result
    return done[(id(root), False)]


# --- simplification ----------------------------------------------------------------------


@dataclass(frozen=True)
class Rule:
    """A rewrite rule ``lhs -> rhs``; the atoms ``a`` and ``b`` match any subformula.

    The same letter twice in ``lhs`` matches equal subformulas only.
    """

    name: str
    lhs: str
    rhs: str

    @property
    def patterns(self) -> tuple[Formula, Formula]:
        """The parsed left- and right-hand sides."""
        return parse(self.lhs), parse(self.rhs)


def _rules(*triples: tuple[str, str, str]) -> tuple[Rule, ...]:
    return tuple(Rule(name, lhs, rhs) for name, lhs, rhs in triples)


#: The simplifier's rewrite rules. Each one is an equivalence of LTL and makes the formula
#: strictly smaller (the metavariables ``a``, ``b`` occur at most as often on the right).
RULES: tuple[Rule, ...] = _rules(
    # negation
    ("not-true", "!true", "false"),
    ("not-false", "!false", "true"),
    ("double-negation", "!!a", "a"),
    # conjunction and disjunction
    ("and-true", "a & true", "a"),
    ("true-and", "true & a", "a"),
    ("and-false", "a & false", "false"),
    ("false-and", "false & a", "false"),
    ("or-true", "a | true", "true"),
    ("true-or", "true | a", "true"),
    ("or-false", "a | false", "a"),
    ("false-or", "false | a", "a"),
    ("and-idempotent", "a & a", "a"),
    ("or-idempotent", "a | a", "a"),
    ("and-contradiction", "a & !a", "false"),
    ("contradiction-and", "!a & a", "false"),
    ("or-excluded-middle", "a | !a", "true"),
    ("excluded-middle-or", "!a | a", "true"),
    ("and-absorb-or", "a & (a | b)", "a"),
    ("or-absorb-and", "a | (a & b)", "a"),
    # implication, equivalence, exclusive or
    ("false-implies", "false -> a", "true"),
    ("true-implies", "true -> a", "a"),
    ("implies-true", "a -> true", "true"),
    ("implies-false", "a -> false", "!a"),
    ("implies-self", "a -> a", "true"),
    ("true-equiv", "true <-> a", "a"),
    ("equiv-true", "a <-> true", "a"),
    ("false-equiv", "false <-> a", "!a"),
    ("equiv-false", "a <-> false", "!a"),
    ("equiv-self", "a <-> a", "true"),
    ("false-xor", "false xor a", "a"),
    ("xor-false", "a xor false", "a"),
    ("true-xor", "true xor a", "!a"),
    ("xor-true", "a xor true", "!a"),
    ("xor-self", "a xor a", "false"),
    # F and G
    ("F-true", "F true", "true"),
    ("F-false", "F false", "false"),
    ("G-true", "G true", "true"),
    ("G-false", "G false", "false"),
    ("FF", "F F a", "F a"),
    ("GG", "G G a", "G a"),
    ("FGF", "F G F a", "G F a"),
    ("GFG", "G F G a", "F G a"),
    ("F-until", "F (a U b)", "F b"),
    ("G-release", "G (a R b)", "G b"),
    ("F-or", "F a | F b", "F (a | b)"),
    ("G-and", "G a & G b", "G (a & b)"),
    ("GF-or", "G F a | G F b", "G F (a | b)"),
    ("FG-and", "F G a & F G b", "F G (a & b)"),
    # U, R, W, M
    ("until-true", "a U true", "true"),
    ("until-false", "a U false", "false"),
    ("false-until", "false U a", "a"),
    ("true-until", "true U a", "F a"),
    ("until-self", "a U a", "a"),
    ("until-F", "a U F b", "F b"),
    ("release-false", "a R false", "false"),
    ("release-true", "a R true", "true"),
    ("true-release", "true R a", "a"),
    ("false-release", "false R a", "G a"),
    ("release-self", "a R a", "a"),
    ("release-G", "a R G b", "G b"),
    ("weak-until-true", "a W true", "true"),
    ("false-weak-until", "false W a", "a"),
    ("true-weak-until", "true W a", "true"),
    ("weak-until-false", "a W false", "G a"),
    ("weak-until-self", "a W a", "a"),
    ("strong-release-false", "a M false", "false"),
    ("true-strong-release", "true M a", "a"),
    ("false-strong-release", "false M a", "false"),
    ("strong-release-true", "a M true", "F a"),
    ("strong-release-self", "a M a", "a"),
)

_METAVARIABLES = frozenset({"a", "b"})


Binding = dict[str, Formula]
Matcher = Callable[[Formula, Binding], bool]
Builder = Callable[[Binding, Callable[[Formula], Formula]], Formula]


def _matcher(pattern: Formula) -> Matcher:
    """A function ``m(node, binding)`` that tells whether ``node`` has the shape of
    ``pattern``, binding its metavariables in ``binding`` (the same metavariable twice
    matches equal subformulas only); made once per rule, it tests the node's classes
    directly instead of walking the pattern again at every node."""
    if isinstance(pattern, Atom) and pattern.name in _METAVARIABLES:
        name = pattern.name

        def variable(node: Formula, binding: Binding) -> bool:
            bound = binding.get(name)
            if bound is None:
                binding[name] = node
                return True
            return bound is node or bound == node

        return variable
    if isinstance(pattern, Atom | Constant):
        leaf = pattern

        def constant(node: Formula, binding: Binding) -> bool:
            return node == leaf

        return constant
    cls = type(pattern)
    if isinstance(pattern, UnaryOperator):
        inside = _matcher(pattern.operand)

        def unary(node: Formula, binding: Binding) -> bool:
            return type(node) is cls and inside(node.operand, binding)  # type: ignore[attr-defined]

        return unary
    assert isinstance(pattern, BinaryOperator)
    left, right = _matcher(pattern.left), _matcher(pattern.right)

    def binary(node: Formula, binding: Binding) -> bool:
        return (
            type(node) is cls
            and left(node.left, binding)  # type: ignore[attr-defined]
            and right(node.right, binding)  # type: ignore[attr-defined]
        )

    return binary


def _builder(pattern: Formula) -> Builder:
    """A function ``b(binding, normalize)`` that builds ``pattern`` with its metavariables
    replaced by their bindings, ``normalize`` applied to every node it builds."""
    if isinstance(pattern, Atom) and pattern.name in _METAVARIABLES:
        name = pattern.name
        return lambda binding, normalize: binding[name]
    if isinstance(pattern, Atom | Constant):
        leaf = pattern
        return lambda binding, normalize: leaf
    cls = type(pattern)
    parts = [_builder(p) for p in pattern.children]
    if len(parts) == 1:
        inside = parts[0]
        return lambda binding, normalize: normalize(cls(inside(binding, normalize)))  # type: ignore[call-arg]
    left, right = parts
    return lambda binding, normalize: normalize(
        cls(left(binding, normalize), right(binding, normalize))  # type: ignore[call-arg]
    )


_Shape = tuple[type[Formula] | None, ...]
_Compiled = tuple[Matcher, Builder]


class _Simplifier:
    def __init__(self, rules: tuple[Rule, ...]):
        # per root class: (matcher, builder, the classes its children must have, None for
        # "any")
        self.by_class: dict[type[Formula], list[tuple[Matcher, Builder, _Shape]]] = {}
        for rule in rules:
            lhs, rhs = rule.patterns
            shape = tuple(
                None if isinstance(c, Atom) and c.name in _METAVARIABLES else type(c)
                for c in lhs.children
            )
            entry = (_matcher(lhs), _builder(rhs), shape)
            self.by_class.setdefault(type(lhs), []).append(entry)
        # per (root class, children's classes): the rules whose shape fits, in order
        self.fitting: dict[_Shape, list[_Compiled]] = {}
        # whether some rule is rooted at an atom or a constant (none of RULES is: leaves
        # are then returned as they are)
        self.at_leaves = any(not rule.patterns[0].children for rule in rules)

    def _fitting(self, key: _Shape) -> list[_Compiled]:
        cls, kinds = key[0], key[1:]
        assert cls is not None
        got = self.fitting[key] = [
            (match, build)
            for match, build, shape in self.by_class.get(cls, ())
            if all(t is None or t is k for t, k in zip(shape, kinds, strict=True))
        ]
        return got

    def node(self, node: Formula) -> Formula:
        """Rewrite at the root of ``node``, whose children are already simplified."""
        fitting = self.fitting
        while True:
            if isinstance(node, BinaryOperator):
                key: _Shape = (type(node), type(node.left), type(node.right))
            elif isinstance(node, UnaryOperator):
                key = (type(node), type(node.operand))
            else:
                key = (type(node),)
            rules = fitting.get(key)
            if rules is None:
                rules = self._fitting(key)
            for match, build in rules:
                binding: Binding = {}
                if match(node, binding):
                    node = build(binding, self.node)
                    break
            else:
                return node


_SIMPLIFIER: _Simplifier | None = None


def simplify(formula: Formula | str) -> Formula:
    """Simplify a formula with the sound rewrite rules of :data:`RULES`.

    Rules apply bottom-up until none matches: constants are folded (``a & true`` is
    ``a``), repeated operands merge (``a | a``), and temporal operators collapse
    (``F F a`` is ``F a``, ``F G F a`` is ``G F a``, ``true U a`` is ``F a``, ``F a | F b``
    is ``F(a | b)``, ...). The result is equivalent to the input and never larger.

    Parameters
    ----------
    formula
        A formula, or its text.

    Returns
    -------
    Formula

    Examples
    --------
    >>> from ltlcomm.logic import parse
    >>> str(simplify(parse("G G (a | false) R (b U true)")))
    'true'
    >>> str(simplify(parse("F F a | F b")))
    'F(a | b)'
    """
    global _SIMPLIFIER
    if _SIMPLIFIER is None:
        _SIMPLIFIER = _Simplifier(RULES)
    simplifier = _SIMPLIFIER
    at_leaves = simplifier.at_leaves

    def combine(node: Formula, kids: tuple[Formula, ...]) -> Formula:
        if not kids:
            return simplifier.node(node) if at_leaves else node
        return simplifier.node(_rebuilt(node, kids))

    return fold(as_formula(formula), combine)


# --- rules conditioned on the class of a subformula ------------------------------------


def _flatten(node: Formula, cls: type[BinaryOperator]) -> list[Formula]:
    out: list[Formula] = []
    stack = [node]
    while stack:
        g = stack.pop()
        if isinstance(g, cls):
            stack += [g.right, g.left]
        else:
            out.append(g)
    return out


def _rebuilt(node: Formula, kids: tuple[Formula, ...]) -> Formula:
    """``node`` with the children ``kids`` (1 or 2 of them): ``node`` itself when they are
    its children already."""
    if len(kids) == 1:
        if kids[0] is node.operand:  # type: ignore[attr-defined]
            return node
    elif kids[0] is node.left and kids[1] is node.right:  # type: ignore[attr-defined]
        return node
    return type(node)(*kids)


def _distinct_literals(parts: list[Formula]) -> bool:
    """True when every one of ``parts`` is an atom or a negated atom, no two equal."""
    names: set[tuple[str, bool]] = set()
    for p in parts:
        if type(p) is Atom:
            names.add((p.name, True))
        elif type(p) is Not and type(p.operand) is Atom:
            names.add((p.operand.name, False))
        else:
            return False
    return len(names) == len(parts)


def _left_nested(node: Formula, cls: type[BinaryOperator]) -> bool:
    """True when ``node`` is the chain :func:`_chain` builds of its operands."""
    while isinstance(node, cls):
        if isinstance(node.right, cls):
            return False
        node = node.left
    return True


def _chain(cls: type[BinaryOperator], parts: list[Formula]) -> Formula:
    result = parts[0]
    for g in parts[1:]:
        result = cls(result, g)
    return result


class _Classes:
    """Pure eventualities (``f == F f``) and purely universal formulas (``f == G f``),
    recognised syntactically and remembered; both at once is *suffix independent*."""

    def __init__(self) -> None:
        # keyed by the objects' ids (a formula's hash is a Python-level call); ``kept``
        # keeps the objects alive, so that an id is not reused while its entry exists
        self.memo: dict[int, tuple[bool, bool]] = {}
        self.kept: list[Formula] = []

    def of(self, f: Formula) -> tuple[bool, bool]:
        got = self.memo.get(id(f))
        if got is not None:
            return got
        ev = un = False
        if isinstance(f, Atom | Not):
            pass  # a literal (in negation normal form) is neither
        elif isinstance(f, Constant):
            ev = un = True
        elif isinstance(f, Finally):
            ev, un = True, self.of(f.operand)[1]
        elif isinstance(f, Globally):
            ev, un = self.of(f.operand)[0], True
        elif isinstance(f, And | Or):
            (e1, u1), (e2, u2) = self.of(f.left), self.of(f.right)
            ev, un = e1 and e2, u1 and u2
        elif isinstance(f, Until | Release):
            # x U e == e and x R u == u. Also x U u is universal (once u holds it holds
            # at every later position, and before that x U u holds as before), and x R e
            # is eventual (e at a position holds at every earlier one, so x R e holding
            # at a position holds at every earlier one too)
            ev, un = self.of(f.right)
        elif isinstance(f, WeakUntil):  # x W u == G x | x U u: both parts universal
            un = self.of(f.right)[1]
        elif isinstance(f, StrongRelease):  # x M e == e U (x & e): eventual as x R e
            ev = self.of(f.right)[0]
        # e1 W e2 is eventual and u1 M u2 universal too, but not recognised: then e M x
        # -> e & x fired on them and cost states (one random formula 49 -> 58)
        self.memo[id(f)] = (ev, un)
        self.kept.append(f)
        return ev, un

    def eventual(self, f: Formula) -> bool:
        return self.of(f)[0]

    def universal(self, f: Formula) -> bool:
        return self.of(f)[1]

    def independent(self, f: Formula) -> bool:
        ev, un = self.of(f)
        return ev and un


def is_eventual(formula: Formula | str) -> bool:
    """True when the formula is recognised as a pure eventuality (``f == F f``).

    The test is syntactic, on the formula as written (best in negation normal form):
    constants, ``F x``, ``G e``, ``x U e``, ``x R e`` and ``x M e`` with ``e`` a pure
    eventuality, and ``&``/``|`` of pure eventualities. False means "not recognised",
    not "not an eventuality".

    Examples
    --------
    >>> is_eventual("G F a & (F G b | F c)"), is_eventual("a U F b"), is_eventual("F a | b")
    (True, True, False)
    >>> is_eventual("a R F b"), is_eventual("a W F b")
    (True, False)
    """
    return _Classes().eventual(as_formula(formula))


def is_universal(formula: Formula | str) -> bool:
    """True when the formula is recognised as purely universal (``f == G f``).

    Syntactic, like :func:`is_eventual`: constants, ``G x``, ``F u``, ``x R u``, ``x U
    u`` and ``x W u`` with ``u`` purely universal, and ``&``/``|`` of purely universal
    formulas.

    Examples
    --------
    >>> is_universal("G a | F G b"), is_universal("G a & b"), is_universal("a U G b")
    (True, False, True)
    """
    return _Classes().universal(as_formula(formula))


def _absorb(parts: list[Formula], inner: type[BinaryOperator]) -> list[Formula]:
    """Drop each operand of an n-ary ``&`` (``|``) whose ``|`` (``&``) operands include
    all those of another operand: ``x & (x | y) == x``."""
    sets = [frozenset(_flatten(p, inner)) for p in parts]
    keep: list[Formula] = []
    for i, p in enumerate(parts):
        if any(
            j != i and sets[j] <= sets[i] and (sets[j] != sets[i] or j < i)
            for j in range(len(parts))
        ):
            continue
        keep.append(p)
    return keep


def _is_fg(f: Formula) -> bool:
    return isinstance(f, Finally) and isinstance(f.operand, Globally)


def _is_gf(f: Formula) -> bool:
    return isinstance(f, Globally) and isinstance(f.operand, Finally)


def _merge_nested(
    parts: list[Formula],
    nested: Callable[[Formula], bool],
    rebuild: Callable[[list[Formula]], Formula],
) -> list[Formula]:
    """Replace the ``nested`` parts (``F G x`` or ``G F x``) by one ``rebuild`` of their
    innermost operands, placed last; unchanged when fewer than two are nested."""
    inner = [p.operand.operand for p in parts if nested(p)]  # type: ignore[attr-defined]
    if len(inner) < 2:
        return parts
    return [p for p in parts if not nested(p)] + [rebuild(inner)]


def temporal_simplify(formula: Formula | str) -> Formula:
    """Rewrite a formula in negation normal form with Spot-style rules that depend on
    the class of a subformula. With ``e`` a pure eventuality (``e == F e``: ``F x``, ``G F
    x``, ...), ``u`` purely universal (``u == G u``: ``G x``, ``F G x``, ...) and ``q``
    both (suffix independent: ``G F x``, ``F G x``):

    * ``F e -> e``, ``G u -> u``, ``x U e -> e``, ``x R u -> u``, ``u W x -> u | x``
      (when ``u`` holds it holds forever), ``e M x -> e & x`` (when ``e`` holds later it
      holds now);
    * ``F(x | e) -> F x | e``, ``G(x & u) -> G x & u``, ``F(x & q) -> F x & q``,
      ``G(x | q) -> G x | q`` (over n-ary chains: every such operand is pulled out),
      ``G(x W q) -> G x | q``, ``F(x M q) -> F x & q``, and
      ``G(x & (y | q)) -> G x & (G y | q)`` (``G`` distributes over ``&``);
    * first occurrences: ``G x | F(!x & e) -> x W (!x & e)`` and ``F x & G(!x | u) -> !x U
      (x & u)`` (in n-ary chains);
    * in an n-ary ``|``, ``F G x & q -> F(G x & q)`` when it then merges with another ``F``
      operand (one waiting state for all);
    * in an n-ary ``&``: the ``F G`` operands merge (``F G x & F G y -> F G(x & y)``); in an
      n-ary ``|``: the ``G F`` and the ``F`` operands merge (``G F(x | y)``, ``F(x | y)``);
    * absorption over n-ary chains (``x & (y | x) -> x``, ``x | (y & x) -> x``) and
      factoring of a common operand (``(x | a) & (x | b) -> x | (a & b)``, dually);
    * syntactic implication (:class:`~ltlcomm.logic.implication.Implication`): ``x U y
      -> y`` and ``x W y -> y`` when ``x => y``, ``x R y -> y`` and ``x M y -> y`` when
      ``y => x`` (``c W F c -> F c``), and in an n-ary ``&`` (``|``) an operand implied
      by (implying) another one is dropped (``G a & F a -> G a``, ``a | G a -> a``).

    Every rule is an equivalence of LTL (tests prove each by Spot on its instances and on
    random lasso words); the result is in negation normal form when the input is.

    Examples
    --------
    >>> from ltlcomm.logic import parse
    >>> str(temporal_simplify(parse("F(a & G F b)")))
    'F a & G F b'
    >>> str(temporal_simplify(parse("G(a | F G b) & c U F d")))
    '(G a | F G b) & F d'
    >>> str(temporal_simplify(parse("(G F a | F G b) & (G F a | F G c)")))
    'G F a | F G(b & c)'
    >>> str(temporal_simplify(parse("G(d & (a | F G b) & (c | F G !b))")))
    'G d & (G a | F G b) & (G c | F G !b)'
    >>> str(temporal_simplify(parse("G !a | F(a & F b)")))
    '!a W (a & F b)'
    >>> str(temporal_simplify(parse("a U (F b U (c R (b W F b)))")))
    'c R F b'
    """
    classes = _Classes()
    implies = Implication(classes.eventual, classes.universal)

    def pulled(p: Formula) -> bool:
        # the eventualities F(x | e) -> F x | e takes out of F: not an eventual U R W M
        # (its own obligations stay, and outside F it no longer shares F's waiting
        # state with x: F((!b M G F !d) | G b) is one state smaller than F G b | (!b M
        # G F !d) on a bench formula)
        if isinstance(p, Until | Release | WeakUntil | StrongRelease):
            return classes.independent(p)
        return classes.eventual(p)

    def pull(node: Formula) -> Formula:
        op = node.children[0]
        if isinstance(node, Finally):
            if isinstance(op, StrongRelease) and classes.independent(op.right):
                # x M q == (x R q) & F x == q & F x, and F(q & F x) == q & F x (before
                # the next rule, as its dual above)
                return chain(And(pull(Finally(op.left)), op.right))
            if classes.eventual(op):
                return op
            if isinstance(op, Or):
                parts = _flatten(op, Or)
                out = [p for p in parts if pulled(p)]
                rest = [p for p in parts if not pulled(p)]
                if out:
                    return _chain(Or, [Finally(_chain(Or, rest)), *out])
            if isinstance(op, And):
                parts = _flatten(op, And)
                out = [p for p in parts if classes.independent(p)]
                rest = [p for p in parts if not classes.independent(p)]
                if out:
                    return _chain(And, [Finally(_chain(And, rest)), *out])
            return node
        if isinstance(op, WeakUntil) and classes.independent(op.right):
            # x W q == (x U q) | G x == q | G x, and G(q | G x) == q | G x (before the
            # next rule: x W q is universal, and G x | q costs fewer states under G)
            return chain(Or(pull(Globally(op.left)), op.right))
        if isinstance(op, WeakUntil) and classes.eventual(op.left) and classes.eventual(op.right):
            # x W e == (x U e) | G x == e | G x, and G x is suffix independent for an
            # eventual x: G(G x | e) == G x | G e (before the next rule, as above)
            return chain(Or(pull(Globally(op.left)), pull(Globally(op.right))))
        if classes.universal(op):
            return op
        if isinstance(op, And):
            return spread(node, _flatten(op, And))
        if isinstance(op, Or):
            parts = _flatten(op, Or)
            out = [p for p in parts if classes.independent(p)]
            rest = [p for p in parts if not classes.independent(p)]
            if out:
                return _chain(Or, [Globally(_chain(Or, rest)), *out])
        return node

    def spread(node: Formula, parts: list[Formula]) -> Formula:
        """``G`` over the conjuncts ``parts``: the universal ones leave it (``G(x & u) ->
        G x & u``), and so does every conjunct ``y | q`` with a suffix-independent ``q``,
        with its own ``G``: ``G(x & (y | q)) -> G x & (G y | q)`` (``G`` distributes over
        ``&``). The dual split of ``F`` over ``|`` is not made: it costs states."""
        out = [p for p in parts if classes.universal(p)]
        split = [
            p
            for p in parts
            if not classes.universal(p)
            and isinstance(p, Or)
            and any(classes.independent(q) for q in _flatten(p, Or))
        ]
        if not out and not split:
            return node
        rest = [p for p in parts if not classes.universal(p) and p not in split]
        head = [Globally(_chain(And, rest))] if rest else []
        return _chain(And, [*head, *(pull(Globally(p)) for p in split), *out])

    def factor(parts: list[Formula], outer: type[BinaryOperator]) -> list[Formula]:
        inner: type[BinaryOperator] = Or if outer is And else And
        while len(parts) > 1:
            split = [_flatten(p, inner) for p in parts]
            count: dict[Formula, int] = {}
            for ops in split:
                for x in dict.fromkeys(ops):
                    count[x] = count.get(x, 0) + 1
            common = [x for x, c in count.items() if c >= 2]
            if not common:
                return parts
            x = max(common, key=lambda y: (count[y], -y.size))
            with_x = [ops for ops in split if x in ops]
            others = [p for p, ops in zip(parts, split, strict=True) if x not in ops]
            rests = [[y for y in ops if y != x] for ops in with_x]
            if any(not r for r in rests):  # x alone is one operand: absorption
                merged = x
            else:
                rest = _chain(outer, [_chain(inner, r) for r in rests])
                merged = inner(x, chain(rest) if isinstance(rest, outer) else rest)
            parts = [*others, merged]
        return parts

    def first(parts: list[Formula], outer: type[BinaryOperator]) -> list[Formula]:
        """``G x | F(!x & e) -> x W (!x & e)`` (``e`` a pure eventuality: it holds at the
        first ``!x`` when it holds at a later one) and, dually, ``F x & G(!x | u) -> !x U
        (x & u)`` (``u`` purely universal: at the first ``x`` it holds from then on), over
        n-ary chains; each operand is used once."""
        big, small = (Globally, Finally) if outer is Or else (Finally, Globally)
        if not any(isinstance(p, big) for p in parts) or not any(
            isinstance(p, small) for p in parts
        ):
            return parts
        inner: type[BinaryOperator] = And if outer is Or else Or
        cond = classes.eventual if outer is Or else classes.universal
        used: set[int] = set()
        out: list[Formula] = []
        for i, g in enumerate(parts):
            if i in used or not isinstance(g, big):
                continue
            x = g.children[0]
            nx = nnf(Not(x))
            nxs = _flatten(nx, inner)
            for j, h in enumerate(parts):
                if j in used or j == i or not isinstance(h, small):
                    continue
                ops = _flatten(h.children[0], inner)
                if any(y not in ops for y in nxs):
                    continue
                rest = [y for y in ops if y not in nxs]
                if rest and not cond(_chain(inner, rest)):
                    continue
                used |= {i, j}
                if outer is Or:
                    out.append(WeakUntil(x, h.children[0]))
                else:  # with no u: F x & G !x == !x U false == false
                    u = _chain(Or, rest) if rest else FALSE
                    out.append(Until(nx, And(x, u)))
                break
        if not used:
            return parts
        return [p for k, p in enumerate(parts) if k not in used] + out

    def wait(parts: list[Formula]) -> list[Formula]:
        """In an n-ary ``|``: ``F G x & q -> F(G x & q)`` (``q`` suffix independent) for
        the operands that will then merge with another ``F`` operand, so that the
        disjuncts share one waiting state: ``(F G a & G F b) | (F G c & G F d) -> F((G a
        & G F b) | (G c & G F d))``."""
        pushed: dict[int, Formula] = {}
        for k, p in enumerate(parts):
            ops = _flatten(p, And) if isinstance(p, And) else [p]
            fg = [x for x in ops if _is_fg(x)]
            if len(fg) == 1 and all(x is fg[0] or classes.independent(x) for x in ops):
                rest = [x for x in ops if x is not fg[0]]
                pushed[k] = Finally(_chain(And, [fg[0].children[0], *rest]))
        others = sum(1 for k, p in enumerate(parts) if k not in pushed and isinstance(p, Finally))
        if not pushed or len(pushed) + others < 2:
            return parts
        return [pushed.get(k, p) for k, p in enumerate(parts)]

    def implied(parts: list[Formula], outer: type[BinaryOperator]) -> list[Formula]:
        """Drop from an n-ary ``&`` every operand another operand implies (``x & y ==
        x`` when ``x => y``) and from an n-ary ``|`` every operand that implies another
        (``x | y == y`` when ``x => y``); of operands that imply each other the first
        stays."""
        if len(parts) < 2:
            return parts

        atoms = [p.atoms for p in parts]

        def covers(j: int, i: int) -> bool:  # parts[j] makes parts[i] redundant
            if atoms[i] and atoms[j] and atoms[i].isdisjoint(atoms[j]):
                return False  # what Implication answers at once (no proof without a common atom)
            p, q = parts[i], parts[j]
            return implies(q, p) if outer is And else implies(p, q)

        dropped: set[int] = set()
        for i in range(len(parts)):
            for j in range(len(parts)):
                if j != i and j not in dropped and covers(j, i) and (j < i or not covers(i, j)):
                    dropped.add(i)
                    break
        return [p for k, p in enumerate(parts) if k not in dropped]

    def chain(node: Formula) -> Formula:
        outer: type[BinaryOperator] = type(node)  # type: ignore[assignment]
        operands = _flatten(node, outer)
        if _distinct_literals(operands):
            # no rule below changes a chain of distinct literals (first occurrences and
            # the merges need F or G operands; absorption, implication and factoring
            # need an operand that is, implies or shares an operand of another, and a
            # literal implies no other literal): only its shape is normalised
            return node if _left_nested(node, outer) else _chain(outer, operands)
        parts = first(list(dict.fromkeys(operands)), outer)
        if len(parts) == 1:
            return parts[0]
        merged: Formula
        if outer is And:  # F G a & F G b = F G (a & b)
            parts = _merge_nested(parts, _is_fg, lambda f: Finally(Globally(_chain(And, f))))
        else:  # G F a | G F b = G F (a | b)
            parts = _merge_nested(parts, _is_gf, lambda f: Globally(Finally(_chain(Or, f))))
            parts = wait(parts)
            fs = [p.operand for p in parts if isinstance(p, Finally)]
            if len(fs) > 1:
                merged = Finally(_chain(Or, fs))
                parts = [p for p in parts if not isinstance(p, Finally)] + [merged]
        inner: type[BinaryOperator] = Or if outer is And else And
        parts = _absorb(parts, inner)
        parts = implied(parts, outer)
        parts = factor(parts, outer)
        if (
            len(parts) == len(operands)
            and all(p is q for p, q in zip(parts, operands, strict=True))
            and _left_nested(node, outer)
        ):
            return node  # nothing changed (checked before building the chain again)
        result = _chain(outer, parts)
        return node if result == node else result  # unchanged: keep the object

    root = as_formula(formula)
    inner = _chain_interior(root)

    def combine(node: Formula, kids: tuple[Formula, ...]) -> Formula:
        if not kids:
            return node  # atoms and constants: no rule has them at its root
        within = id(node) in inner
        node = _rebuilt(node, kids)
        if within or type(node) is Not:
            # an operand of an operand of the same kind: its chain is rewritten once,
            # whole, at the top (rewriting each prefix of a k-operand chain again made
            # the rewriting quadratic in k); no rule has a negation at its root
            return node
        if isinstance(node, Finally | Globally):
            return pull(node)
        if isinstance(node, Until) and classes.eventual(node.right):
            return node.right
        if isinstance(node, Release) and classes.universal(node.right):
            return node.right
        if isinstance(node, WeakUntil) and classes.universal(node.left):
            return chain(Or(node.left, node.right))
        if isinstance(node, StrongRelease) and classes.eventual(node.left):
            return chain(And(node.left, node.right))
        if isinstance(node, And | Or):
            return chain(node)
        if isinstance(node, Until | WeakUntil) and implies(node.left, node.right):
            # x => y: x U y == x W y == y (y holds at the first position where x
            # does, if any; before it nothing is asked)
            return node.right
        if isinstance(node, Release | StrongRelease) and implies(node.right, node.left):
            # y => x: x R y == x M y == y (where y first holds, x does: released)
            return node.right
        return node

    return fold(root, combine)


def _chain_interior(formula: Formula) -> set[int]:
    """The ids of the ``&`` (``|``) nodes of ``formula`` whose every parent is a ``&``
    (``|``) node: the interior of the n-ary chains, which :func:`temporal_simplify`
    rewrites as one chain, from the top."""
    below: set[int] = set()
    top: set[int] = {id(formula)}
    seen: set[int] = set()
    stack = [formula]
    while stack:
        node = stack.pop()
        if id(node) in seen:
            continue
        seen.add(id(node))
        kind = type(node)
        for child in node.children:
            if type(child) is And or type(child) is Or:
                (below if type(child) is kind else top).add(id(child))
            stack.append(child)
    return below - top


def is_syntactic_obligation(formula: Formula | str) -> bool:
    """True when the negation normal form of the formula is a syntactic obligation.

    On negation normal form, *syntactic safety* formulas are built from literals and
    constants with ``& | G R W``, *syntactic guarantee* formulas with ``& | F U M``, and
    *syntactic obligations* are safety or guarantee formulas and ``&``/``|`` of
    obligations (Černá and Pelánek's classes, restricted to this grammar). Their
    languages are obligations (Boolean combinations of safety and guarantee properties),
    which weak deterministic automata recognise (:mod:`ltlcomm.omega.wdba`).

    Examples
    --------
    >>> is_syntactic_obligation("F a -> (b U a)"), is_syntactic_obligation("G(a -> F b)")
    (True, False)
    >>> is_syntactic_obligation("G a | F(b & G c)")
    False
    """

    def step(node: Formula, kids: tuple[tuple[bool, bool, bool], ...]) -> tuple[bool, bool, bool]:
        if isinstance(node, Not):
            lit = isinstance(node.operand, Atom)
            return lit, lit, lit
        if isinstance(node, Constant | Atom):
            return True, True, True
        safe = all(k[0] for k in kids)
        guarantee = all(k[1] for k in kids)
        if isinstance(node, Globally | Release | WeakUntil):
            guarantee = False
        elif isinstance(node, Finally | Until | StrongRelease):
            safe = False
        elif not isinstance(node, And | Or):
            return False, False, False
        obligation = safe or guarantee or (isinstance(node, And | Or) and all(k[2] for k in kids))
        return safe, guarantee, obligation

    return fold(nnf(formula), step)[2]
