"""nnf and simplify: hand-checked rewrites and equivalence on random lasso words."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ltlcomm.logic import (
    And,
    Atom,
    Finally,
    Formula,
    Globally,
    Not,
    Or,
    Until,
    fold,
    holds,
    nnf,
    parse,
    random_formula,
    random_word,
    simplify,
)
from ltlcomm.logic.normal import RULES, is_eventual, is_nnf, is_universal, temporal_simplify

ATOMS = ("a", "b", "c")


def equivalent_on_random_words(f: Formula, g: Formula, rng, count: int = 40) -> None:
    for _ in range(count):
        prefix, cycle = random_word(
            rng, ATOMS, int(rng.integers(0, 4)), int(rng.integers(1, 5)), density=0.5
        )
        assert holds(f, prefix, cycle) == holds(g, prefix, cycle), (str(f), str(g), prefix, cycle)


seeds = st.integers(0, 2**32 - 1)


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("!!a", "a"),
        ("!(a & b)", "!a | !b"),
        ("!(a | b)", "!a & !b"),
        ("a -> b", "!a | b"),
        ("!(a -> b)", "a & !b"),
        ("a <-> b", "a & b | !a & !b"),
        ("!(a <-> b)", "a & !b | !a & b"),
        ("a xor b", "a & !b | !a & b"),
        ("!(a xor b)", "a & b | !a & !b"),
        ("!F a", "G !a"),
        ("!G a", "F !a"),
        ("!(a U b)", "!a R !b"),
        ("!(a R b)", "!a U !b"),
        ("!(a W b)", "!a M !b"),
        ("!(a M b)", "!a W !b"),
        ("!true", "false"),
        ("!G(a -> F b)", "F(a & G !b)"),
        ("!(F G a | a U !b)", "G F !a & !a R b"),
    ],
)
def test_nnf_by_hand(text, expected):
    assert nnf(parse(text)) == parse(expected)


@settings(max_examples=300)
@given(seeds, st.integers(1, 20))
def test_nnf_is_equivalent_and_in_normal_form(seed, size):
    rng = np.random.default_rng(seed)
    f = random_formula(rng, size, ATOMS)
    g = nnf(f)
    assert is_nnf(g)
    assert g.atoms <= f.atoms
    equivalent_on_random_words(f, g, rng)


@given(seeds, st.integers(1, 20))
def test_nnf_is_idempotent(seed, size):
    f = nnf(random_formula(np.random.default_rng(seed), size, ATOMS))
    assert nnf(f) == f


def test_nnf_of_deep_formulas_does_not_recurse():
    f = parse("!(" * 5000 + "a" + " U b)" * 5000)
    g = nnf(f)
    assert is_nnf(g) and g.depth <= f.depth and g.size <= f.size
    h = parse("!" * 10_000 + "F a")
    assert nnf(h) == parse("F a")


def test_nnf_of_nested_equivalences_shares_subtrees():
    text = "a0"
    for i in range(1, 40):
        text = f"({text}) <-> a{i}"
    g = nnf(parse(text))
    assert g.size > 2**39  # the tree is exponential ...
    calls = []
    fold(g, lambda node, kids: calls.append(node))
    assert len(calls) < 40 * 10  # ... but a DAG of linear size, and fold visits it once
    assert holds(g, [{"a0"}], [set()]) == holds(parse(text), [{"a0"}], [set()])


# --- simplify ------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("a & true", "a"),
        ("false | a", "a"),
        ("a & false", "false"),
        ("a | a", "a"),
        ("a & !a", "false"),
        ("(a | b) | !(a | b)", "true"),
        ("a & (a | b)", "a"),
        ("F F a", "F a"),
        ("G G a", "G a"),
        ("F G F a", "G F a"),
        ("G F G a", "F G a"),
        ("F F G F F a", "G F a"),
        ("true U a", "F a"),
        ("false R a", "G a"),
        ("a W false", "G a"),
        ("a M true", "F a"),
        ("F (a U b)", "F b"),
        ("G (a R b)", "G b"),
        ("F a | F b", "F(a | b)"),
        ("G a & G b", "G(a & b)"),
        ("G F a | G F b", "G F(a | b)"),
        ("a U F b", "F b"),
        ("a -> false", "!a"),
        ("false <-> a", "!a"),
        ("true xor a", "!a"),
        ("!!!a", "!a"),
        ("G(a | false) U (b & true)", "G a U b"),
        ("G F p1 & (p2 U p3)", "G F p1 & (p2 U p3)"),
    ],
)
def test_simplify_by_hand(text, expected):
    assert simplify(parse(text)) == parse(expected)


def test_rules_are_well_formed():
    assert len({r.name for r in RULES}) == len(RULES)
    for rule in RULES:
        lhs, rhs = rule.patterns
        assert rhs.size < lhs.size, rule.name  # so rewriting terminates
        assert rhs.atoms <= lhs.atoms, rule.name


def _instantiate(pattern: Formula, binding: dict[str, Formula]) -> Formula:
    def combine(node, kids):
        if isinstance(node, Atom):
            return binding[node.name]
        return type(node)(*kids) if kids else node

    return fold(pattern, combine)


@pytest.mark.parametrize("rule", RULES, ids=[r.name for r in RULES])
def test_each_rule_is_an_equivalence(rule):
    # instantiate the metavariables with random formulas and compare on random lassos
    lhs, rhs = rule.patterns
    rng = np.random.default_rng(abs(hash(rule.name)) % 2**32)
    for _ in range(25):
        binding = {
            "a": random_formula(rng, int(rng.integers(1, 7)), ATOMS),
            "b": random_formula(rng, int(rng.integers(1, 7)), ATOMS),
        }
        if rng.random() < 0.3:  # also exercise the cases where a and b overlap
            binding["b"] = binding["a"]
        equivalent_on_random_words(_instantiate(lhs, binding), _instantiate(rhs, binding), rng, 20)


@settings(max_examples=300)
@given(seeds, st.integers(1, 25))
def test_simplify_is_equivalent_and_never_larger(seed, size):
    rng = np.random.default_rng(seed)
    f = random_formula(rng, size, ATOMS[:2], constant_probability=0.2)
    g = simplify(f)
    assert g.size <= f.size
    equivalent_on_random_words(f, g, rng)
    assert simplify(g) == g  # a fixpoint


def test_simplify_of_deep_formulas_does_not_recurse():
    f = parse("F " * 10_000 + "a")
    assert simplify(f) == parse("F a")
    g = parse("(" * 5000 + "a" + " & true)" * 5000)
    assert simplify(g) == parse("a")


def test_text_is_accepted():
    assert simplify("F F a") == parse("F a")
    assert nnf("!F a") == parse("G !a")


@pytest.mark.spot
@pytest.mark.parametrize("rule", RULES, ids=[r.name for r in RULES])
def test_each_rule_is_valid_by_spot(spot_module, rule):
    # LTL validity is closed under substitution, so with a and b as atoms this proves the
    # rule sound for all subformulas
    assert spot_module.are_equivalent(spot_module.formula(rule.lhs), spot_module.formula(rule.rhs))


@pytest.mark.spot
@settings(max_examples=100)
@given(seeds, st.integers(1, 14))
def test_nnf_and_simplify_are_equivalent_by_spot(spot_module, seed, size):
    f = random_formula(np.random.default_rng(seed), size, ATOMS[:2], constant_probability=0.2)
    original = spot_module.formula(str(f))
    assert spot_module.are_equivalent(original, spot_module.formula(str(nnf(f))))
    assert spot_module.are_equivalent(original, spot_module.formula(str(simplify(f))))


# --- temporal_simplify: rules conditioned on pure eventualities / universality ----------

# one instance of each rule (input, expected), with atoms for the arbitrary parts
TEMPORAL_CASES = [
    ("F G F a", "G F a"),  # F e -> e
    ("G F G a", "F G a"),  # G u -> u
    ("F(G F a & G F b)", "G F a & G F b"),
    ("a U F b", "F b"),  # x U e -> e
    ("a U G F b", "G F b"),
    ("a R G b", "G b"),  # x R u -> u
    ("a R F G b", "F G b"),
    ("G a W b", "G a | b"),  # u W x -> u | x
    ("F G a W (b W c)", "F G a | b W c"),
    ("F a M b", "F a & b"),  # e M x -> e & x
    ("G F a M (b & c)", "G F a & b & c"),
    ("a W G b", "a W G b"),  # the universal part on the right: kept
    ("G(a W F G b)", "G a | F G b"),  # G(x W q) -> G x | q
    ("F(a M G F b)", "F a & G F b"),  # F(x M q) -> F x & q
    ("G(a W F b)", "G(a W F b)"),  # F b is not suffix independent: kept
    ("F(a | G F b)", "F a | G F b"),  # F(x | e) -> F x | e
    ("F(a | F b | c)", "F(a | c) | F b"),
    ("G(a & F G b)", "G a & F G b"),  # G(x & u) -> G x & u
    ("G(a & G b & c)", "G(a & c) & G b"),
    ("F(a & G F b)", "F a & G F b"),  # F(x & q) -> F x & q
    ("F(a & F G b & c)", "F(a & c) & F G b"),
    ("G(a | F G b)", "G a | F G b"),  # G(x | q) -> G x | q
    ("G(a | G F b | c)", "G(a | c) | G F b"),
    ("F G a & b & F G c", "b & F G(a & c)"),  # n-ary F G merge
    ("G F a | b | G F c", "b | G F(a | c)"),  # n-ary G F merge
    ("F a | b | F c", "b | F(a | c)"),  # n-ary F merge
    ("a & b & (c | a)", "a & b"),  # n-ary absorption
    ("a | (b & c) | (c & d & b)", "a | b & c"),
    ("(a | b) & (a | c)", "a | b & c"),  # factoring
    ("(a & b) | (c & a)", "a & (b | c)"),
    ("(G F a | F G b) & (G F a | F G c)", "G F a | F G(b & c)"),
    ("G(a -> F b)", "G(a -> F b)"),  # nothing applies
    ("G(a & (b | F G c))", "G a & (G b | F G c)"),  # G over & with G(y | q) pulled
    ("G((a | F G c) & (b | G F !c))", "(G a | F G c) & (G b | G F !c)"),
    ("G !a | F(a & F b)", "!a W (a & F b)"),  # first occurrence: G x | F(!x & e)
    ("c | G a | F(!a & F b & G F d)", "c | G a | (F(!a & F b) & G F d)"),
    ("G a | F(!a & b)", "G a | F(!a & b)"),  # b is not an eventuality: kept
    ("G(a | b) | F(!a & !b & F c)", "(a | b) W (!a & !b & F c)"),
    ("G(a & b) | F(!a & !b & F c)", "G(a & b) | F(!a & !b & F c)"),  # not the first !x
    ("G a | F !a", "a W !a"),
    ("F a & G(!a | G b)", "!a U (a & G b)"),  # dual: F x & G(!x | u)
    ("F a & G(!a | G b | G c)", "!a U (a & (G b | G c))"),
    ("F a & G !a", "!a U (a & false)"),
    ("F a & G(!a | b)", "F a & G(!a | b)"),  # b is not universal: kept
    ("(a | F b) & G(!a & G !b | c)", "(a | F b) & G(!a & G !b | c)"),
    # one waiting state: F G x & q -> F(G x & q) when it merges with another F
    ("(F G a & G F b) | (F G c & G F d)", "F(G a & G F b | G c & G F d)"),
    ("F G a | F b", "F(G a | b)"),
    ("F G a | b", "F G a | b"),  # nothing to merge with: kept
    ("(F G a & b) | F c", "F G a & b | F c"),  # b is not suffix independent
    # the classes of U R W M by their right operand: x R e is eventual, x U u universal
    ("a U (b R F c)", "b R F c"),  # x U e -> e
    ("a R (b U G c)", "b U G c"),  # x R u -> u
    ("F(a R F b)", "a R F b"),  # F e -> e
    ("G(a W G b)", "a W G b"),  # G u -> u
    ("F(b M F a)", "b M F a"),
    ("G(F a W F b)", "G F(a | b)"),  # G(x W e) == G(G x | e) == G x | G e, x eventual
    ("G(a W F b)", "G(a W F b)"),  # a is not an eventuality: kept
    ("F(a | b R F c)", "F(a | b R F c)"),  # an eventual R stays inside F(x | ...)
    # syntactic implication: x U y == x W y == y when x => y, x R y == x M y == y
    # when y => x, and implied operands leave & and |
    ("c W F c", "F c"),
    ("a U (a | b)", "a | b"),
    ("(a | b) R a", "a"),
    ("(a | b) M a", "a"),
    ("G a & F a & b", "G a & b"),
    ("a | G a | b", "a | b"),
    ("a & (b | G c) & G c", "a & G c"),
    ("(e -> F b R f xor d) U F c U a R c W F c", "a R F c"),  # from a random formula
]


@pytest.mark.parametrize(("text", "expected"), TEMPORAL_CASES)
def test_temporal_simplify_by_hand(text, expected):
    assert temporal_simplify(nnf(parse(text))) == nnf(parse(expected))


@pytest.mark.spot
@pytest.mark.parametrize(("text", "expected"), TEMPORAL_CASES)
def test_temporal_rules_are_valid_by_spot(spot_module, text, expected):
    # each case is a rule with atoms for its arbitrary parts; LTL validity is closed
    # under substitution (of formulas of the same class for the class-conditioned parts)
    got = temporal_simplify(nnf(parse(text)))
    assert spot_module.are_equivalent(spot_module.formula(text), spot_module.formula(str(got)))


# templates of the rules: random formulas go in for a, b, c (F/G-wrapped where a rule
# needs a pure eventuality or a universal part)
INSTANCE_TEMPLATES = (
    "F(({a}) & G F({b}))",
    "G(({a}) | F G({b}) | ({c}))",
    "F(({a}) | F({b}))",
    "G(({a}) & G({b}))",
    "({a}) U F({b})",
    "({a}) R G({b})",
    "(({a}) | ({b})) & (({a}) | ({c}))",
    "(G F({a}) | F G({b})) & (G F({a}) | F G({c}))",
    "F G({a}) & ({b}) & F G({c})",
    "G(({a}) & (({b}) | F G({c})))",
    "G((({a}) | G F({b})) & (({c}) | F G({b})))",
    "G({a}) | F(!({a}) & F({b}))",
    "({c}) | G({a}) | F(!({a}) & G F({b}) & F({c}))",
    "F({a}) & G(!({a}) | G({b}))",
    "F({a}) & ({c}) & G(!({a}) | F G({b}) | G({c}))",
    "(F G({a}) & G F({b})) | (F G({c}) & G F({a})) | ({b})",
    "F G({a}) | F({b}) | ({c})",
    "G({a}) W ({b})",
    "F G({a}) W (({b}) | ({c}))",
    "F({a}) M ({b})",
    "G F({a}) M (({b}) & ({c}))",
    "G(({a}) W F G({b}))",
    "F(({a}) M G F(({b}) | ({c})))",
    "({a}) U (({b}) R F({c}))",
    "({a}) R (({b}) U G({c}))",
    "F(({a}) R F({b}))",
    "G(({a}) W G({b}))",
    "F(({a}) M F({b}))",
    "G(({a}) M G({b}))",
    "({a}) W F({a})",
    "G(F({a}) W (({b}) | F({c})))",
    "({a}) U (({a}) | ({b}))",
    "(({a}) | ({b})) R (({a}) & ({c}))",
    "({b}) M (({a}) & ({b}))",
    "G({a}) & F({a}) & ({b})",
    "({a}) | G({a}) | ({c})",
    "(({a}) | ({b})) & (({c}) W ({a}))",
)


def test_temporal_simplify_on_instances_with_random_subformulas():
    # the rules with random formulas for the arbitrary parts: F/G-wrapped random formulas
    # give the pure eventualities and universal parts
    rng = np.random.default_rng(151)
    for _ in range(150):
        a, b, c = (random_formula(rng, int(rng.integers(1, 6)), ATOMS) for _ in range(3))
        for text in INSTANCE_TEMPLATES:
            f = nnf(parse(text.format(a=a, b=b, c=c)))
            equivalent_on_random_words(f, temporal_simplify(f), rng, 8)


@pytest.mark.spot
def test_temporal_simplify_on_instances_by_spot(spot_module):
    # the same templates, proved equivalent by Spot (not only on sampled words)
    rng = np.random.default_rng(152)
    for _ in range(12):
        a, b, c = (random_formula(rng, int(rng.integers(1, 6)), ATOMS) for _ in range(3))
        for text in INSTANCE_TEMPLATES:
            f = nnf(parse(text.format(a=a, b=b, c=c)))
            g = temporal_simplify(f)
            assert spot_module.are_equivalent(
                spot_module.formula(str(f)), spot_module.formula(str(g))
            ), (str(f), str(g))


@settings(max_examples=200)
@given(seeds, st.integers(1, 30))
def test_temporal_simplify_is_equivalent_and_keeps_nnf(seed, size):
    rng = np.random.default_rng(seed)
    f = nnf(random_formula(rng, size, ATOMS, constant_probability=0.1))
    g = temporal_simplify(f)
    assert is_nnf(g)
    assert g.atoms <= f.atoms
    equivalent_on_random_words(f, g, rng)


@pytest.mark.spot
@settings(max_examples=80)
@given(seeds, st.integers(5, 25))
def test_temporal_simplify_is_equivalent_by_spot(spot_module, seed, size):
    f = nnf(random_formula(np.random.default_rng(seed), size, ATOMS))
    g = temporal_simplify(f)
    assert spot_module.are_equivalent(spot_module.formula(str(f)), spot_module.formula(str(g)))


@settings(max_examples=200)
@given(seeds, st.integers(1, 30))
def test_simplify_keeps_negation_normal_form(seed, size):
    # the tableau relies on it: it does not put the simplified formula in NNF again
    f = nnf(random_formula(np.random.default_rng(seed), size, ATOMS, constant_probability=0.2))
    assert is_nnf(simplify(f))
    assert is_nnf(simplify(temporal_simplify(f)))


def test_temporal_simplify_returns_its_input_when_nothing_applies():
    for text in ("G(a -> F b)", "a U (b R c)", "G F a & F b", "a W b"):
        f = nnf(parse(text))
        assert temporal_simplify(f) is f


# --- the syntactic classes: pure eventualities and purely universal formulas -------------


@pytest.mark.parametrize(
    ("text", "eventual", "universal"),
    [
        ("F a", True, False),
        ("G a", False, True),
        ("G F a", True, True),
        ("F G a | G F b", True, True),
        ("a U F b", True, False),
        ("a R G b", False, True),
        ("a R F b", True, False),
        ("a U G b", False, True),
        ("a W G b", False, True),
        ("F a W F b", False, False),  # eventual, but not recognised
        ("a W F b", False, False),
        ("a M F b", True, False),
        ("G a M G b", False, False),  # universal, but not recognised
        ("a M G b", False, False),
        ("F a & b", False, False),
        ("a", False, False),
        ("true", True, True),
    ],
)
def test_classes_by_hand(text, eventual, universal):
    assert (is_eventual(text), is_universal(text)) == (eventual, universal)


def test_classes_are_sound_on_random_words():
    # f == F f for every recognised eventuality, f == G f for every universal one
    rng = np.random.default_rng(153)
    found = [0, 0]
    for _ in range(3000):
        f = nnf(random_formula(rng, int(rng.integers(1, 12)), ATOMS))
        if is_eventual(f):
            found[0] += 1
            equivalent_on_random_words(f, Finally(f), rng, 10)
        if is_universal(f):
            found[1] += 1
            equivalent_on_random_words(f, Globally(f), rng, 10)
    assert min(found) >= 50, found


def test_chain_interior_is_the_operands_of_same_kind_chains():
    from ltlcomm.logic.normal import _chain_interior

    f = parse("((a & b) & (c | (d | e))) | ((a & b) & c)")
    inner = _chain_interior(f)
    left_and = f.left.left  # (a & b), under an & in the first disjunct
    d_or_e = f.left.right.right  # (d | e), under an |
    assert id(left_and) in inner and id(d_or_e) in inner
    assert id(f) not in inner  # the root
    assert id(f.left) not in inner and id(f.right) not in inner  # & under |
    assert id(f.left.right) not in inner  # | under &
    shared = And(Atom("a"), Atom("b"))
    g = Or(And(shared, Atom("c")), shared)  # the same object inside a chain and at a top
    assert id(shared) not in _chain_interior(g)


@settings(max_examples=200)
@given(seeds, st.integers(2, 9))
def test_temporal_simplify_of_a_chain_is_its_rewriting_as_one_chain(seed, k):
    # every shape of the same operands (left-nested, right-nested, balanced) gives one
    # result: the chain is rewritten once, whole, from its top
    rng = np.random.default_rng(seed)
    cls = And if rng.random() < 0.5 else Or
    ops = [nnf(random_formula(rng, int(rng.integers(1, 6)), ATOMS[:3])) for _ in range(k)]

    def build(lo: int, hi: int, how: str) -> Formula:
        if hi - lo == 1:
            return ops[lo]
        mid = {"left": hi - 1, "right": lo + 1, "mid": (lo + hi) // 2}[how]
        return cls(build(lo, mid, how), build(mid, hi, how))

    results = {str(temporal_simplify(build(0, k, how))) for how in ("left", "right", "mid")}
    assert len(results) == 1


def test_distinct_literals_by_hand():
    from ltlcomm.logic.normal import _distinct_literals

    a, b = Atom("a"), Atom("b")
    assert _distinct_literals([a, b, Not(a), Not(b)])
    assert not _distinct_literals([a, b, Atom("a")])  # equal, not the same object
    assert not _distinct_literals([Not(a), Not(Atom("a"))])
    assert not _distinct_literals([a, Not(Finally(b))])
    assert not _distinct_literals([a, parse("true")])
    assert not _distinct_literals([a, Finally(b)])


@settings(max_examples=300)
@given(seeds, st.integers(2, 9))
def test_chains_of_literals_rewrite_as_with_every_chain_rule(seed, k):
    # the shortcut for chains of distinct literals gives what the chain's rules give:
    # chains of literals (repeated or not, any nesting, maybe a constant or a temporal
    # operand among them), alone and under F, G and U
    import ltlcomm.logic.normal as normal

    rng = np.random.default_rng(seed)
    cls = And if rng.random() < 0.5 else Or
    pool = [Atom("a"), Atom("b"), Atom("c"), Atom("d"), Not(Atom("a")), Not(Atom("b"))]
    extra = [parse("true"), parse("F a"), parse("G !b"), parse("a | c")]
    ops = [pool[int(i)] for i in rng.integers(0, len(pool), k)]
    if rng.random() < 0.3:
        ops[int(rng.integers(0, k))] = extra[int(rng.integers(0, len(extra)))]
    shape = ops[0]
    for g in ops[1:]:
        shape = cls(shape, g) if rng.random() < 0.7 else cls(g, shape)
    for f in (shape, Finally(shape), Globally(shape), Until(Atom("e"), shape)):
        fast = temporal_simplify(f)
        with pytest.MonkeyPatch.context() as mp:
            mp.setattr(normal, "_distinct_literals", lambda parts: False)
            slow = temporal_simplify(f)
        assert fast == slow, str(f)
        if slow is f:
            assert fast is f  # unchanged: the same object


@settings(max_examples=200)
@given(seeds, st.integers(1, 25))
def test_nnf_of_a_negation_normal_form_is_the_same_object(seed, size):
    # nothing to rewrite: no node is built again (later stages compare by identity)
    f = nnf(random_formula(np.random.default_rng(seed), size, ATOMS))
    assert nnf(f) is f


@settings(max_examples=300)
@given(seeds, st.integers(1, 25))
def test_the_fast_nnf_check_agrees_with_is_nnf(seed, size):
    from ltlcomm.logic.normal import _already_nnf

    rng = np.random.default_rng(seed)
    f = random_formula(rng, size, ATOMS, constant_probability=0.1)
    assert _already_nnf(f) == is_nnf(f)
    g = nnf(f)  # shares subtrees (the two copies of each side of <->)
    assert _already_nnf(g) and nnf(g) is g
