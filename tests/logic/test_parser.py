"""The parser: Spot's syntax and precedence, round trips, depth and length, bad input."""

from __future__ import annotations

import contextlib
import functools
import time

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ltlcomm.errors import LtlSyntaxError
from ltlcomm.logic import (
    FALSE,
    TRUE,
    And,
    Atom,
    Equiv,
    Finally,
    Globally,
    Implies,
    Not,
    Or,
    Release,
    StrongRelease,
    Until,
    WeakUntil,
    Xor,
    fold,
    parse,
    random_formula,
)
from ltlcomm.logic.parser import classify_word, split_word

a, b, c, d = Atom("a"), Atom("b"), Atom("c"), Atom("d")

PRECEDENCE = [
    # associativity
    ("a U b U c", Until(a, Until(b, c))),
    ("a R b W c", Release(a, WeakUntil(b, c))),
    ("a M b U c", StrongRelease(a, Until(b, c))),
    ("a -> b -> c", Implies(a, Implies(b, c))),
    ("a <-> b -> c", Equiv(a, Implies(b, c))),
    ("a -> b <-> c", Implies(a, Equiv(b, c))),
    ("a & b & c", And(And(a, b), c)),
    ("a | b | c", Or(Or(a, b), c)),
    ("a xor b xor c", Xor(Xor(a, b), c)),
    # levels, loosest to tightest: -> <->, |, xor, &, U R W M, ! F G
    ("a | b -> c", Implies(Or(a, b), c)),
    ("a | b xor c", Or(a, Xor(b, c))),
    ("a xor b | c", Or(Xor(a, b), c)),
    ("a xor b & c", Xor(a, And(b, c))),
    ("a & b U c", And(a, Until(b, c))),
    ("a U b & c", And(Until(a, b), c)),
    ("!a U b", Until(Not(a), b)),
    ("F a U b", Until(Finally(a), b)),
    ("a U G b", Until(a, Globally(b))),
    ("F a & b", And(Finally(a), b)),
    ("!F G !a", Not(Finally(Globally(Not(a))))),
    ("(a | b) & c", And(Or(a, b), c)),
    ("a & (b | c)", And(a, Or(b, c))),
    ("((a))", a),
    # constants and aliases
    ("true & false", And(TRUE, FALSE)),
    ("1 | 0", Or(TRUE, FALSE)),
    ("TRUE -> False", Implies(TRUE, FALSE)),
    ("a && b || c", Or(And(a, b), c)),
    ("a /\\ b \\/ c", Or(And(a, b), c)),
    ("a => b <=> c", Implies(a, Equiv(b, c))),
    ("a ^ b", Xor(a, b)),
    ("[]<>a", Globally(Finally(a))),
    ("a V b", Release(a, b)),
    ("~a", Not(a)),
    # Spot's bare words
    ("GFa", Globally(Finally(a))),
    ("FGa & GFb", And(Finally(Globally(a)), Globally(Finally(b)))),
    ("G F R1", Globally(Finally(Atom("R1")))),
    ("FG a", Finally(Globally(a))),
    ('"FG"', Atom("FG")),
    ("F1", Atom("F1")),
    ("aUb", Atom("aUb")),
    ("GFU", Atom("GFU")),
    ("p.q", Atom("p.q")),
    # quoted atoms and comments
    ('"my region" U "U"', Until(Atom("my region"), Atom("U"))),
    ('"a \\" quote"', Atom('a " quote')),
    ('"back\\\\slash"', Atom("back\\slash")),
    ("a /* comment */ & /* another\n one */ b", And(a, b)),
    ("\n  a\n  U\tb  ", Until(a, b)),
]


@pytest.mark.parametrize(("text", "expected"), PRECEDENCE)
def test_syntax_and_precedence(text, expected):
    assert parse(text) == expected


def test_split_word_follows_spot():
    assert split_word("GFp1") == ("GF", "p1")
    assert split_word("FR1") == ("F", "R1")
    assert split_word("Fab") == ("F", "ab")
    assert split_word("R1") == ("", "R1")
    assert split_word("F_a") == ("F", "_a")
    assert split_word("GF") == ("GF", "")


formulas = st.builds(
    lambda seed, size, k: random_formula(
        np.random.default_rng(seed), size, ["a", "b", "R1", "p.q", "x y", "U", "GFa"][:k]
    ),
    st.integers(0, 2**32 - 1),
    st.integers(1, 40),
    st.integers(1, 7),
)


@settings(max_examples=300)
@given(formulas)
def test_str_round_trips(f):
    text = str(f)
    assert parse(text) == f
    assert str(parse(text)) == text


@given(formulas)
def test_parentheses_are_minimal(f):
    # removing any one pair of parentheses that str() printed changes the parse (or breaks it)
    text = str(f)
    opens = [i for i, ch in enumerate(text) if ch == "("]
    for i in opens:
        depth = 0
        for j in range(i, len(text)):
            depth += {"(": 1, ")": -1}.get(text[j], 0)
            if depth == 0:
                break
        if '"' in text:  # parentheses inside quoted atoms are not syntax
            continue
        stripped = text[:i] + text[i + 1 : j] + text[j + 1 :]
        with contextlib.suppress(LtlSyntaxError):
            assert parse(stripped) != f, (text, stripped)


def _to_spot(spot, f):
    F = spot.formula

    def combine(node, kids):
        match node:
            case Atom(name=name):
                return F.ap(name)
            case _ if node is TRUE or node == TRUE:
                return F.tt()
            case _ if node == FALSE:
                return F.ff()
        cls = type(node)
        table = {
            Not: F.Not,
            Finally: F.F,
            Globally: F.G,
            Until: F.U,
            Release: F.R,
            WeakUntil: F.W,
            StrongRelease: F.M,
            Implies: F.Implies,
            Equiv: F.Equiv,
            Xor: F.Xor,
        }
        if cls is And:
            return F.And(list(kids))
        if cls is Or:
            return F.Or(list(kids))
        return table[cls](*kids)

    return fold(f, combine)


@pytest.mark.spot
@settings(max_examples=200)
@given(formulas)
def test_spot_reads_str_as_the_same_formula(spot_module, f):
    # built with Spot's own constructors, so both sides get the same normalisation
    assert spot_module.formula(str(f)) == _to_spot(spot_module, f)


@pytest.mark.spot
@pytest.mark.parametrize(
    "text",
    ["a | b xor c", "a xor b & c", "a & b U c", "a -> b <-> c", "F a U b", "GFp1 & FG R1", "FGa"],
)
def test_spot_parses_the_input_like_we_do(spot_module, text):
    assert spot_module.formula(text) == _to_spot(spot_module, parse(text))


# --- depth and length ----------------------------------------------------------------------


def test_ten_thousand_nested_parentheses():
    f = parse("(" * 10_000 + "a" + ")" * 10_000)
    assert f == a
    g = parse("(" * 10_000 + "a" + " & b)" * 10_000)
    assert g.depth == 10_001 and g.size == 20_001
    assert parse(str(g)) == g


def test_deep_trees_compare_hash_print_and_pickle():
    import copy
    import pickle

    f = parse("F (" * 10_000 + "a" + ")" * 10_000)
    g = parse("F " * 10_000 + "a")
    assert f == g and hash(f) == hash(g) and f is not g
    h = parse("F " * 9_999 + "b")
    assert f != h
    assert repr(f).startswith("Finally(Finally(") and repr(f).endswith("Atom('a')" + ")" * 10_000)
    assert pickle.loads(pickle.dumps(f)) == f
    assert copy.deepcopy(f) == f
    assert f.atoms == {"a"}


def test_unbalanced_deep_parentheses_raise_a_syntax_error():
    with pytest.raises(LtlSyntaxError, match="never closed"):
        parse("(" * 10_000 + "a" + ")" * 9_999)
    with pytest.raises(LtlSyntaxError, match="no matching"):
        parse("(" * 9_999 + "a" + ")" * 10_000)


def test_a_hundred_thousand_characters_parse_fast():
    rng = np.random.default_rng(7)
    parts = []
    while sum(map(len, parts)) < 100_000:
        parts.append(f"({random_formula(rng, 25, ['p1', 'p2', 'p3', 'p4'])})")
    text = " & ".join(parts)
    assert len(text) >= 100_000
    # CPU time of this process, not wall time: the bound catches an algorithmic blow-up and
    # must not depend on what else the machine runs (wall time failed under load 20).
    start = time.process_time()
    f = parse(text)
    elapsed = time.process_time() - start
    assert f.atoms <= {"p1", "p2", "p3", "p4"}
    assert parse(str(f)) == f
    assert elapsed < 5.0  # the benchmark target is 0.5 s; this only catches a blow-up


def test_long_flat_chains():
    text = " U ".join(f"p{i}" for i in range(20_000))
    f = parse(text)
    assert f.depth == 20_000 and len(f.atoms) == 20_000
    assert parse(str(f)) == f


# --- bad input -----------------------------------------------------------------------------

# (input, fragment the message must contain)
BAD = [
    ("", "the formula is empty"),
    ("   ", "the formula is empty"),
    ("/* only a comment */", "the formula is empty"),
    ("X a", "X (next) is not allowed"),
    ("G (X p1)", "next-free"),
    ("a U X b", "X (next) is not allowed"),
    ("XXa", "X (next) is not allowed"),
    ("GXa", "read from the word 'GXa'"),
    ("Xylophone", 'quote it: "Xylophone"'),
    ("()a", "alias of X"),
    ("F () a", "alias of X"),
    ("X[!] a", "X (next) is not allowed"),
    ("(a & b", "never closed"),
    ("((a)", "never closed"),
    ("(a U (b", "expected ')'"),
    ("a & b)", "no matching '('"),
    (")", "no matching '('"),
    ("( )", "empty parentheses"),
    ("a &", "unexpected end of the formula"),
    ("a U", "no right operand"),
    ("!", "expected an operand"),
    ("F", "expected an operand"),
    ("a ->", "unexpected end of the formula"),
    ("& a", "missing its left operand"),
    ("U b", 'quote it: "U"'),
    ("a & U", "'U' is an operator"),
    ("xor", "'xor' is an operator"),
    ("a | M", "'M' is an operator"),
    ("a b", "after a complete formula"),
    ("a U b c", "after a complete formula"),
    ("(a) (b)", "after a complete formula"),
    ("a true", "after a complete formula"),
    ("F a G b", "after a complete formula"),
    ("a $ b", "unexpected character '$'"),
    ("a # b", "unexpected character '#'"),
    ("a @", "unexpected character '@'"),
    ("a - b", "Did you mean '->'?"),
    ("a = b", "'<=>'"),
    ("a < b", "'<->'"),
    ("{a}", "SERE braces"),
    ("F[1..3] a", "bounded operators"),
    ('"unterminated', "never closed"),
    ('""', "empty quoted atom"),
    ('"tab\there"', "control character in a quoted atom"),
    ("/* no end", "unterminated comment"),
    ("a & & b", "unexpected operator '&'"),
    ("a U U b", "'U' is an operator"),
    ("a !b", "after a complete formula"),
    ("1a", "after a complete formula"),
    ("a\n&\n", "line 2, column 2"),
    ("FG", "unexpected end of the formula"),
    ("a &\n  (b |\n   )", "line 3, column 4"),
    ("p1 & \u00e9", "unexpected character 'é'"),
    ("a\u00a0& b", "U+00A0"),
]


def test_the_bad_corpus_is_large():
    assert len(BAD) >= 40


@pytest.mark.parametrize(("text", "fragment"), BAD)
def test_bad_input_raises_located_error(text, fragment):
    with pytest.raises(LtlSyntaxError) as info:
        parse(text)
    message = str(info.value)
    assert fragment in message
    err = info.value
    assert isinstance(err, ValueError)
    assert err.line is not None and err.column is not None
    assert f"line {err.line}, column {err.column}" in message
    assert "^" in message  # the caret context
    # the caret sits under the reported column of the quoted line
    lines = message.splitlines()
    caret = next(i for i, ln in enumerate(lines) if ln.strip() == "^")
    quoted = lines[caret - 1]
    assert quoted.startswith("    ") and not quoted.startswith("    ...")  # short inputs
    source_line = text.split("\n")[err.line - 1].replace("\t", " ").replace("\r", " ")
    assert quoted[4:] == source_line
    assert lines[caret].index("^") - 4 == err.column - 1


def test_caret_points_at_the_offending_token():
    with pytest.raises(LtlSyntaxError) as info:
        parse("G F p1 & (p2 U p3) & X p4")
    err = info.value
    assert (err.line, err.column) == (1, 22)
    lines = str(err).splitlines()
    assert lines[1] == "    G F p1 & (p2 U p3) & X p4"
    assert lines[2] == "    " + " " * 21 + "^"


def test_expected_tokens_are_in_words():
    with pytest.raises(LtlSyntaxError) as info:
        parse("(a b")
    assert "Expected a binary operator (& | xor -> <-> U R W M) or ')';" in str(info.value)
    with pytest.raises(LtlSyntaxError) as info:
        parse("a &")
    assert "an atomic proposition, true, false, '(', or one of ! F G" in str(info.value)
    with pytest.raises(LtlSyntaxError) as info:
        parse("a b")
    message = str(info.value)
    assert "or the end of the formula" in message and "')'" not in message


def test_error_in_a_long_line_shows_a_window():
    text = "a & " * 30_000 + "$"
    with pytest.raises(LtlSyntaxError) as info:
        parse(text)
    lines = str(info.value).splitlines()
    assert len(lines[1]) < 100 and lines[1].rstrip().endswith("$")
    assert info.value.column == len(text)


def test_non_string_input_is_a_type_error():
    with pytest.raises(TypeError, match="as a str"):
        parse(Atom("a"))  # type: ignore[arg-type]


@functools.cache
def _lark_basic_lexer_parser():
    from lark import Lark

    from ltlcomm.logic import parser as module

    return Lark(
        module.load_grammar("ltl.lark"),
        parser="lalr",
        lexer="basic",
        lexer_callbacks={"IDENT": module._retype_word},
        transformer=module._Builder(),
        maybe_placeholders=False,
    )


@given(formulas, st.integers(0, 3))
def test_grammar_lexer_matches_larks_basic_lexer(f, spacing):
    # the faster lexer must give the same trees as Lark's own, and the same error places
    reference = _lark_basic_lexer_parser()
    text = str(f)
    if '"' not in text:  # (spaces inside quoted atoms are not layout)
        text = text.replace(" ", [" ", "\n", " /* c */ ", "\t\n "][spacing])
    assert parse(text) == reference.parse(text) == f
    bad = text + "\n  $"
    with pytest.raises(LtlSyntaxError) as ours:
        parse(bad)
    from lark.exceptions import UnexpectedCharacters

    with pytest.raises(UnexpectedCharacters) as theirs:
        reference.parse(bad)
    assert (ours.value.line, ours.value.column) == (theirs.value.line, theirs.value.column)


@settings(max_examples=500)
@given(
    st.lists(
        st.sampled_from(
            [
                "a",
                "b",
                "R1",
                "GFa",
                "X",
                "F",
                "G",
                "U",
                "R",
                "W",
                "M",
                "V",
                "xor",
                "true",
                "0",
                "!",
                "~",
                "&",
                "&&",
                "|",
                "->",
                "<->",
                "=>",
                "<>",
                "[]",
                "(",
                ")",
                "()",
                " ",
                "\n",
                '"',
                '"q"',
                "/*",
                "*/",
                "$",
                "-",
                "é",
                "\t",
                "^",
                "1",
                "{",
                "}",
                "[",
                "]",
                ";",
            ]
        ),
        max_size=25,
    )
)
def test_any_input_parses_or_raises_a_located_syntax_error(pieces):
    text = "".join(pieces)
    try:
        f = parse(text)
    except LtlSyntaxError as err:
        assert err.line is not None and 1 <= err.line <= text.count("\n") + 1
        assert err.column is not None and err.column >= 1
        assert "^" in str(err)
    else:
        assert parse(str(f)) == f


@given(st.text(alphabet="FGXURWMVxortuefalsp1_. ", min_size=1, max_size=6))
def test_bare_atoms_are_the_words_read_back_as_one_atom(name):
    # the definition: an identifier that is no operator and no run of prefix operators
    # followed by an atom
    from ltlcomm.logic.parser import _IDENT, is_bare_atom

    expected = (
        _IDENT.fullmatch(name) is not None
        and classify_word(name) is None
        and split_word(name)[0] == ""
    )
    assert is_bare_atom(name) == expected
    if expected:
        assert parse(name) == Atom(name)


@given(st.from_regex(r"[A-Za-z_][A-Za-z0-9_.]{0,5}", fullmatch=True))
def test_words_the_lexer_passes_as_atoms_are_atoms(word):
    # the lexer callback returns a word at once when its first letter starts no
    # operator, constant or prefix run: such a word is an atom, by the slow definition
    from ltlcomm.logic.parser import _SPECIAL_START

    if word[0] not in _SPECIAL_START:
        assert classify_word(word) is None
        assert split_word(word) == ("", word)
        assert parse(word) == Atom(word)
