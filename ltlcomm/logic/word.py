"""Lasso words in Spot's syntax: ``a & !b; b; cycle{a; !a}``.

The letters before ``cycle{...}`` are the prefix, the ones inside are repeated forever.
A letter is a conjunction of literals, or ``true`` (also ``1``); atoms it does not mention
are false. The grammar is ``grammar/word.lark``.

Examples
--------
>>> prefix, cycle = parse_word("a & !b; b; cycle{a; !a}")
>>> prefix
(frozenset({'a'}), frozenset({'b'}))
>>> cycle
(frozenset({'a'}), frozenset())
>>> format_word(prefix, cycle)
'a; b; cycle{a; true}'
"""

from __future__ import annotations

import functools
from collections.abc import Iterable
from typing import Any

from lark import Lark, Token, Transformer
from lark.exceptions import UnexpectedCharacters, UnexpectedInput, UnexpectedToken

from ltlcomm.errors import ParameterError, ParameterTypeError, WordSyntaxError
from ltlcomm.logic.parser import _unquote, is_bare_atom, load_grammar, syntax_error
from ltlcomm.logic.semantics import letters

__all__ = ["format_word", "parse_word"]

Word = tuple[tuple[frozenset[str], ...], tuple[frozenset[str], ...]]


class _Letter:
    """A parsed letter: its literals with their positions."""

    __slots__ = ("literals", "start")

    def __init__(self, literals: list[tuple[str, bool, Token]], start: int):
        self.literals = literals
        self.start = start


class _WordBuilder(Transformer):
    def positive(self, c: list[Token]) -> tuple[str, bool, Token]:
        return (str(c[0]), True, c[0])

    def positive_quoted(self, c: list[Token]) -> tuple[str, bool, Token]:
        return (_unquote(str(c[0])), True, c[0])

    def negative(self, c: list[Token]) -> tuple[str, bool, Token]:
        return (str(c[0]), False, c[0])

    def negative_quoted(self, c: list[Token]) -> tuple[str, bool, Token]:
        return (_unquote(str(c[0])), False, c[0])

    def conjunction(self, c: list[Any]) -> _Letter:
        return _Letter(list(c), c[0][2].start_pos or 0)

    def true(self, c: list[Any]) -> _Letter:
        return _Letter([], -1)

    def start(self, c: list[Any]) -> Any:
        return c


@functools.cache
def _word_parser() -> tuple[Lark, Lark]:
    grammar = load_grammar("word.lark")
    # one parser builds the letters; a second, tree-less one only locates the cycle
    return (
        Lark(grammar, parser="lalr", lexer="basic", transformer=_WordBuilder()),
        Lark(grammar, parser="lalr", lexer="basic"),
    )


_WORDS = {
    "IDENT": "an atom",
    "QUOTED": "an atom",
    "_NOT": "'!'",
    "_AND": "'&'",
    "_SEMI": "';'",
    "_CYCLE": "'cycle'",
    "_LBRACE": "'{'",
    "_RBRACE": "'}'",
    "_TRUE": "'true'",
    "$END": "the end of the word",
}


def _expected(expected: Iterable[str]) -> str:
    words = sorted({_WORDS.get(e, repr(e)) for e in expected})
    return words[0] if len(words) == 1 else ", ".join(words[:-1]) + " or " + words[-1]


def _error(text: str, exc: UnexpectedInput) -> WordSyntaxError:
    advice = "A lasso word looks like 'a & !b; b; cycle{a; !a}' (letters separated by ';')."
    if isinstance(exc, UnexpectedCharacters):
        pos = exc.pos_in_stream or 0
        return syntax_error(
            text, pos, f"unexpected character {text[pos]!r} in the word", advice, WordSyntaxError
        )
    assert isinstance(exc, UnexpectedToken)
    tok = exc.token
    if tok.type == "$END":
        pos = len(text.rstrip())
        if "cycle" not in text:
            return syntax_error(
                text,
                pos,
                "the word has no cycle",
                "An infinite word ends with its repeated part, e.g. 'a; cycle{b}'; "
                "to repeat the last letter forever, write 'cycle{that letter}'.",
                WordSyntaxError,
            )
        return syntax_error(
            text,
            pos,
            "unexpected end of the word",
            f"Expected {_expected(exc.expected)}. {advice}",
            WordSyntaxError,
        )
    shown = "end of the word" if tok.type == "$END" else repr(str(tok))
    return syntax_error(
        text,
        tok.start_pos or 0,
        f"unexpected {shown} in the word",
        f"Expected {_expected(exc.expected)}. {advice}",
        WordSyntaxError,
    )


def parse_word(text: str, atoms: Iterable[str] | None = None) -> Word:
    """Parse a lasso word written in Spot's syntax.

    Parameters
    ----------
    text
        The word, e.g. ``"a & !b; b; cycle{a; !a}"``: letters separated by ``;``, the
        repeated ones inside ``cycle{...}``. A letter is a conjunction of literals
        (``a``, ``!a``, ``"quoted atom"``) or ``true``/``1``.
    atoms
        If given, the atoms the word may mention (for instance the formula's atoms);
        any other name is an error, which catches misspelt atoms.

    Returns
    -------
    (prefix, cycle)
        Tuples of frozensets: each letter is the set of its true atoms (unmentioned atoms
        are false), the convention of :func:`ltlcomm.logic.holds`.

    Raises
    ------
    WordSyntaxError
        On bad syntax, a letter with both ``a`` and ``!a``, an empty cycle, or an atom
        outside ``atoms``; the message has the line, the column and a caret.

    Examples
    --------
    >>> parse_word("cycle{p1; p2 & !p1}")
    ((), (frozenset({'p1'}), frozenset({'p2'})))
    >>> parse_word("a; cycle{b}", atoms={"a"})
    Traceback (most recent call last):
    ...
    ltlcomm.errors.WordSyntaxError: unknown atom 'b' at line 1, column 10:
        a; cycle{b}
                 ^
    The word may mention only the atoms a.
    """
    if not isinstance(text, str):
        raise ParameterTypeError(f"parse_word expects the word as a str, got {type(text).__name__}")
    builder, locator = _word_parser()
    try:
        parsed: list[_Letter] = builder.parse(text)  # type: ignore[assignment]
    except UnexpectedInput as exc:
        raise _error(text, exc) from None
    # the number of prefix letters: the tokens before the keyword 'cycle'
    prefix_length = 0
    for tok in locator.lex(text):
        if tok.type == "_CYCLE":
            break
        if tok.type == "_SEMI":
            prefix_length += 1
    allowed = None if atoms is None else frozenset(atoms)
    result: list[frozenset[str]] = []
    for letter in parsed:
        true: set[str] = set()
        false: set[str] = set()
        for name, positive, tok in letter.literals:
            if allowed is not None and name not in allowed:
                names = ", ".join(sorted(allowed)) if allowed else "(none)"
                raise syntax_error(
                    text,
                    tok.start_pos or 0,
                    f"unknown atom {name!r}",
                    f"The word may mention only the atoms {names}.",
                    WordSyntaxError,
                )
            if (name in false) if positive else (name in true):
                raise syntax_error(
                    text,
                    tok.start_pos or 0,
                    f"the letter says both {name} and !{name}",
                    "A letter is a conjunction of literals; drop one of the two.",
                    WordSyntaxError,
                )
            (true if positive else false).add(name)
        result.append(frozenset(true))
    return tuple(result[:prefix_length]), tuple(result[prefix_length:])


def format_word(prefix: Iterable[Iterable[str]], cycle: Iterable[Iterable[str]]) -> str:
    """Write a lasso word in Spot's syntax (only the true atoms of each letter).

    ``parse_word(format_word(p, c)) == (p, c)`` for letters given as frozensets.

    Examples
    --------
    >>> format_word([{"a", "b"}], [set(), {"R 1"}])
    'a & b; cycle{true; "R 1"}'
    """

    def letter(atoms: frozenset[str]) -> str:
        if not atoms:
            return "true"
        return " & ".join(
            n if is_bare_atom(n) and n != "cycle" else _quote(n) for n in sorted(atoms)
        )

    head = [letter(x) for x in letters(prefix, "prefix")]
    tail = [letter(x) for x in letters(cycle, "cycle")]
    if not tail:
        raise ParameterError("the cycle of a lasso word must have at least one letter")
    return "".join(h + "; " for h in head) + "cycle{" + "; ".join(tail) + "}"


def _quote(name: str) -> str:
    return '"' + name.replace("\\", "\\\\").replace('"', '\\"') + '"'
