"""Parse next-free LTL formulas written in Spot's syntax.

The grammar is ``grammar/ltl.lark`` (installed as ``ltlcomm.grammar``), read by Lark's LALR
parser with the tree built during parsing (an embedded transformer), so neither a deep
formula nor a long one makes anything recurse. Words are sorted out by a lexer callback
that follows Spot's lexer: ``U R V W M F G xor true false`` are operators, ``GFp1`` is
``G F p1``, ``FG a`` is ``F G a``, ``R1`` and ``F1`` are atoms, ``"any text"`` is a quoted
atom. ``X`` (next) and its aliases are recognised and rejected, with the reason.

Examples
--------
>>> from ltlcomm.logic import parse
>>> parse("G F p1 && (p2 U p3)")
And(Globally(Finally(Atom('p1'))), Until(Atom('p2'), Atom('p3')))
>>> str(parse("[]<> p1 /\\\\ !(a V b)"))
'G F p1 & !(a R b)'
"""

from __future__ import annotations

import functools
import importlib.resources
import re
from collections.abc import Iterator
from typing import Any, TypeVar

from lark import Lark, Token, Transformer
from lark.exceptions import UnexpectedCharacters, UnexpectedInput, UnexpectedToken
from lark.lexer import BasicLexer, LexerState

from ltlcomm.errors import LtlSyntaxError, ParameterTypeError
from ltlcomm.logic.ast import (
    FALSE,
    TRUE,
    And,
    Atom,
    Equiv,
    Finally,
    Formula,
    Globally,
    Implies,
    Not,
    Or,
    Release,
    StrongRelease,
    Until,
    WeakUntil,
    Xor,
)

__all__ = ["GrammarLexer", "as_formula", "classify_word", "load_grammar", "parse", "split_word"]

# bare words that are operators (case-sensitive), and how the grammar calls them
_KEYWORDS = {
    "U": "_UNTIL",
    "R": "_RELEASE",
    "V": "_RELEASE",
    "W": "_WEAK_UNTIL",
    "M": "_STRONG_RELEASE",
    "F": "_FINALLY",
    "G": "_GLOBALLY",
    "xor": "_XOR",
}
_CONSTANTS = {"true": "_TRUE", "false": "_FALSE"}  # case-insensitive, as in Spot
# the first letters of the operator words, the constants (any case) and prefix runs: a
# word that starts otherwise is an atom
_SPECIAL_START = frozenset(
    {w[0] for w in _KEYWORDS} | {c for w in _CONSTANTS for c in (w[0], w[0].upper())} | set("FGX")
)
_PREFIX_RUN = re.compile(r"[FGX]+")
_IDENT = re.compile(r"[A-Za-z_][A-Za-z0-9_.]*")

_NEXT_ADVICE = (
    "ltlcomm specifications are next-free: traces collapse repeated letters, so X has no "
    "meaning there. Use F, G, U, R, W or M."
)


def classify_word(word: str) -> str | None:
    """Return the grammar's token type of a bare word that is an operator, else None.

    ``"X"`` gives ``"NEXT"``.

    Examples
    --------
    >>> classify_word("U"), classify_word("TRUE"), classify_word("p1"), classify_word("X")
    ('_UNTIL', '_TRUE', None, 'NEXT')
    """
    if word == "X":
        return "NEXT"
    if word in _KEYWORDS:
        return _KEYWORDS[word]
    return _CONSTANTS.get(word.lower())


def split_word(word: str) -> tuple[str, str]:
    """Split a bare word into its leading prefix operators and an atom, as Spot does.

    Returns ``(prefix, atom)``: ``prefix`` is a run of the letters F, G, X (possibly empty)
    and ``atom`` the atom name, or ``""`` when the word is operators only (``"FG"`` is
    ``F G``, as in Spot's ``FG a``). Call it only on words for which :func:`classify_word`
    is None.

    Examples
    --------
    >>> split_word("GFp1"), split_word("R1"), split_word("FG"), split_word("F1"), split_word("GFU")
    (('GF', 'p1'), ('', 'R1'), ('FG', ''), ('', 'F1'), ('', 'GFU'))
    """
    m = _PREFIX_RUN.match(word)
    if m is None:
        return "", word
    rest = word[m.end() :]
    if not rest:
        return word, ""
    if (rest[0].isalpha() or rest[0] == "_") and classify_word(rest) is None:
        return m.group(), rest
    return "", word


def is_bare_atom(name: str) -> bool:
    """True when ``name`` reads back as that atom without quotes."""
    if _IDENT.fullmatch(name) is None or classify_word(name) is not None:
        return False
    # only a word that starts with F, G or X can be read as prefix operators
    return name[0] not in "FGX" or split_word(name)[0] == ""


class _Problem(Exception):
    """Raised by a lexer or tree callback; :func:`parse` turns it into an LtlSyntaxError."""

    def __init__(self, headline: str, token: Token, advice: str):
        super().__init__(headline)
        self.headline = headline
        self.token = token
        self.advice = advice


def _retype_word(tok: Token) -> Token:
    """Lexer callback for IDENT: keywords, Spot's prefixed words, and the ban on X."""
    word = tok.value
    if word[0] not in _SPECIAL_START:
        return tok  # an atom: no operator, no constant and no prefix run starts this way
    kind = classify_word(word)
    if kind == "NEXT":
        raise _Problem("X (next) is not allowed", tok, _NEXT_ADVICE)
    if kind is not None:
        tok.type = kind
        return tok
    prefix, atom = split_word(word)
    if prefix:
        x = prefix.find("X")
        if x >= 0:
            raise _Problem(
                f"X (next) is not allowed (read from the word '{word}')",
                _shifted(tok, x, "X"),
                _NEXT_ADVICE + f' To use "{word}" as an atomic proposition, quote it: "{word}".',
            )
        tok.type = "PREFIXED" if atom else "PREFIX_RUN"
    return tok


def _shifted(tok: Token, offset: int, value: str) -> Token:
    start = (tok.start_pos or 0) + offset
    column = (tok.column or 1) + offset
    return Token(
        "NEXT",
        value,
        start_pos=start,
        line=tok.line,
        column=column,
        end_line=tok.line,
        end_column=column + len(value),
        end_pos=start + len(value),
    )


def _wrap(prefix: str, operand: Formula) -> Formula:
    for letter in reversed(prefix):
        operand = Finally(operand) if letter == "F" else Globally(operand)
    return operand


def _unquote(token: str) -> str:
    body = token[1:-1]
    return re.sub(r"\\(.)", r"\1", body, flags=re.DOTALL)


class _Builder(Transformer):
    """Callbacks of the LALR parser: build the AST while parsing (no recursion)."""

    def atom(self, c: list[Any]) -> Formula:
        return Atom(str(c[0]))

    def quoted_atom(self, c: list[Any]) -> Formula:
        name = _unquote(str(c[0]))
        if not name:
            raise _Problem(
                "empty quoted atom", c[0], 'A quoted atom needs a name between the quotes: "a b".'
            )
        if not name.isprintable():
            raise _Problem(
                "control character in a quoted atom",
                c[0],
                "Atom names may contain spaces but no tabs or other control characters.",
            )
        return Atom(name)

    def prefixed_atom(self, c: list[Any]) -> Formula:
        prefix, atom = split_word(str(c[0]))
        return _wrap(prefix, Atom(atom))

    def prefix_run(self, c: list[Any]) -> Formula:
        return _wrap(str(c[0]), c[1])

    def true(self, c: list[Any]) -> Formula:
        return TRUE

    def false(self, c: list[Any]) -> Formula:
        return FALSE

    def not_(self, c: list[Any]) -> Formula:
        return Not(c[0])

    def finally_(self, c: list[Any]) -> Formula:
        return Finally(c[0])

    def globally(self, c: list[Any]) -> Formula:
        return Globally(c[0])

    def and_(self, c: list[Any]) -> Formula:
        return And(c[0], c[1])

    def or_(self, c: list[Any]) -> Formula:
        return Or(c[0], c[1])

    def xor(self, c: list[Any]) -> Formula:
        return Xor(c[0], c[1])

    def implies(self, c: list[Any]) -> Formula:
        return Implies(c[0], c[1])

    def equiv(self, c: list[Any]) -> Formula:
        return Equiv(c[0], c[1])

    def until(self, c: list[Any]) -> Formula:
        return Until(c[0], c[1])

    def release(self, c: list[Any]) -> Formula:
        return Release(c[0], c[1])

    def weak_until(self, c: list[Any]) -> Formula:
        return WeakUntil(c[0], c[1])

    def strong_release(self, c: list[Any]) -> Formula:
        return StrongRelease(c[0], c[1])


def load_grammar(name: str) -> str:
    """Return the text of a grammar shipped in ``ltlcomm.grammar`` (e.g. ``"ltl.lark"``).

    Examples
    --------
    >>> "?start: formula" in load_grammar("ltl.lark")
    True
    """
    return importlib.resources.files("ltlcomm.grammar").joinpath(name).read_text("utf-8")


class GrammarLexer(BasicLexer):
    """Lark's basic lexer with one compiled alternation of the grammar's terminals.

    It reads the terminals, their order (Lark's: priority, then length), the ignored ones
    and the callbacks from the grammar, exactly like ``lexer="basic"``, and produces the
    same tokens; it only does less work per token (one regex match, no line counter
    object), which makes parsing long formulas about a fifth faster. Grammars whose string
    terminals collide with a regex terminal (Lark's "unless" keywords) are not supported;
    ltl.lark and word.lark have none.
    """

    __future_interface__ = 2
    _master: re.Pattern[str] | None = None

    def lex(self, lexer_state: LexerState, parser_state: Any) -> Iterator[Token]:
        if self._master is None:
            self._master = re.compile(
                "|".join(f"(?P<{t.name}>{t.pattern.to_regexp()})" for t in self.terminals),
                self.g_regex_flags,
            )
        text, pos, end = lexer_state.text.text, lexer_state.text.start, lexer_state.text.end
        match = self._master.match
        ignore = self.ignore_types
        callbacks = self.user_callbacks
        line = text.count("\n", 0, pos) + 1
        line_start = text.rfind("\n", 0, pos) + 1
        while pos < end:
            m = match(text, pos)
            if m is None:
                raise UnexpectedCharacters(
                    text,
                    pos,
                    line,
                    pos - line_start + 1,
                    allowed={t.name for t in self.terminals} - ignore,
                    state=parser_state,
                    terminals_by_name=self.terminals_by_name,
                )
            kind = str(m.lastgroup)
            stop = m.end()
            if kind in ignore:
                newlines = text.count("\n", pos, stop)
                if newlines:
                    line += newlines
                    line_start = text.rfind("\n", pos, stop) + 1
                pos = stop
                continue
            column = pos - line_start + 1
            tok = Token(kind, m.group(), pos, line, column, line, column + stop - pos, stop)
            callback = callbacks.get(kind)
            if callback is not None:
                tok = callback(tok)
            yield tok
            pos = stop


@functools.cache
def _parser() -> Lark:
    return Lark(
        load_grammar("ltl.lark"),
        parser="lalr",
        lexer=GrammarLexer,
        lexer_callbacks={"IDENT": _retype_word},
        transformer=_Builder(),
        maybe_placeholders=False,
    )


# --- error messages ------------------------------------------------------------------------

_OPERAND_START = {
    "IDENT",
    "QUOTED",
    "PREFIXED",
    "PREFIX_RUN",
    "_TRUE",
    "_FALSE",
    "_LPAR",
    "_NOT",
    "_FINALLY",
    "_GLOBALLY",
}
_BINARY = {
    "_AND": "&",
    "_OR": "|",
    "_XOR": "xor",
    "_IMPLIES": "->",
    "_EQUIV": "<->",
    "_UNTIL": "U",
    "_RELEASE": "R",
    "_WEAK_UNTIL": "W",
    "_STRONG_RELEASE": "M",
}
_OPERAND_WORDS = "an operand (an atomic proposition, true, false, '(', or one of ! F G)"
_BINARY_WORDS = "a binary operator (& | xor -> <-> U R W M)"
_UNKNOWN_ADVICE = (
    'Formulas are built from atomic propositions (p1, "any text"), true, false, '
    "parentheses and the operators ! & | xor -> <-> F G U R W M "
    "(aliases: ~ && /\\ || \\/ ^ => <=> <> [] V)."
)
_CHARACTER_HINTS = {
    "{": "SERE braces { } are not supported: ltlcomm reads LTL only.",
    "}": "SERE braces { } are not supported: ltlcomm reads LTL only.",
    "[": "'[' starts only '[]' (G); bounded operators such as F[1..3] are not supported.",
    "]": "']' appears only in '[]' (G).",
    '"': 'This quoted atom is never closed: add the closing ".',
    "-": "Did you mean '->'?",
    "=": "Did you mean '=>' (implies) or '<=>' (equivalent)?",
    "<": "Did you mean '<->', '<=>' or '<>' (F)?",
    ">": "Did you mean '->'?",
    "/": "Did you mean '/\\' (and) or a comment '/* ... */'?",
    "\\": "Did you mean '\\/' (or)?",
}


def _describe(tok: Token) -> str:
    kind = tok.type
    if kind == "$END":
        return "end of the formula"
    if kind in ("IDENT", "QUOTED", "PREFIXED"):
        return f"atomic proposition {tok}"
    if kind == "PREFIX_RUN":
        return f"operators '{tok}'"
    if kind in ("_TRUE", "_FALSE"):
        return f"constant '{tok}'"
    if kind == "_LPAR":
        return "'('"
    if kind == "_RPAR":
        return "')'"
    return f"operator '{tok}'"


def _expected_words(expected: set[str]) -> str:
    parts: list[str] = []
    rest = set(expected)
    if rest >= _OPERAND_START:
        parts.append(_OPERAND_WORDS)
        rest -= _OPERAND_START
    if set(_BINARY) <= rest:
        parts.append(_BINARY_WORDS)
        rest -= set(_BINARY)
    if "_RPAR" in rest:
        parts.append("')'")
        rest.discard("_RPAR")
    if "$END" in rest:
        parts.append("the end of the formula")
        rest.discard("$END")
    for name in sorted(rest):
        parts.append(f"'{_BINARY.get(name, name)}'")
    if not parts:
        return "nothing more"
    if len(parts) == 1:
        return parts[0]
    return ", ".join(parts[:-1]) + " or " + parts[-1]


def _line_column(text: str, pos: int) -> tuple[int, int]:
    line = text.count("\n", 0, pos) + 1
    start = text.rfind("\n", 0, pos) + 1
    return line, pos - start + 1


def excerpt(text: str, pos: int, width: int = 72) -> str:
    """The line of ``text`` around offset ``pos``, indented, with a caret under ``pos``.

    Long lines are cut to a window of about ``width`` characters around the caret.

    Examples
    --------
    >>> print(excerpt("G (X p1)", 3))
        G (X p1)
           ^
    """
    start = text.rfind("\n", 0, pos) + 1
    end = text.find("\n", pos)
    if end < 0:
        end = len(text)
    line = text[start:end].replace("\t", " ").replace("\r", " ")
    col = pos - start
    lead = ""
    if len(line) > width:
        lo = max(0, col - width // 2)
        hi = min(len(line), lo + width)
        lo = max(0, hi - width)
        if lo > 0:
            lead = "..."
        trail = "..." if hi < len(line) else ""
        line = lead + line[lo:hi] + trail
        col = col - lo + len(lead)
    return f"    {line}\n    {' ' * col}^"


E = TypeVar("E", bound=LtlSyntaxError)


def syntax_error(text: str, pos: int, headline: str, advice: str, cls: type[E]) -> E:
    """Build an error whose message has the place, a caret excerpt and the advice."""
    line, column = _line_column(text, pos)
    message = f"{headline} at line {line}, column {column}:\n{excerpt(text, pos)}\n{advice}"
    return cls(message, line=line, column=column)


def _ltl_error(text: str, pos: int, headline: str, advice: str) -> LtlSyntaxError:
    return syntax_error(text, pos, headline, advice, LtlSyntaxError)


def _open_parentheses(text: str) -> list[int]:
    opens: list[int] = []
    for tok in _parser().lex(text):
        if tok.type == "_LPAR":
            opens.append(tok.start_pos or 0)
        elif tok.type == "_RPAR" and opens:
            opens.pop()
    return opens


def _from_lark(text: str, exc: UnexpectedInput) -> LtlSyntaxError:
    """The error to show for Lark's: a bad character, an early end, a misplaced
    parenthesis, or another unexpected token."""
    if isinstance(exc, UnexpectedCharacters):
        return _bad_character(text, exc.pos_in_stream or 0)
    assert isinstance(exc, UnexpectedToken)
    tok = exc.token
    expected = set(exc.expected)
    if tok.type == "$END":
        return _early_end(text, expected)
    pos = tok.start_pos or 0
    if tok.type == "_RPAR":
        bad = _bad_closing(text, pos)
        if bad is not None:
            return bad
    # LALR merges states, so its lists can offer ')' with no '(' open, or the end inside one
    if _open_parentheses(text[:pos]):
        expected.discard("$END")
    else:
        expected.discard("_RPAR")
    return _unexpected_token(text, pos, tok, expected)


def _bad_character(text: str, pos: int) -> LtlSyntaxError:
    char = text[pos]
    if text.startswith("/*", pos):
        return _ltl_error(
            text, pos, "unterminated comment", "A comment '/*' needs its closing '*/'."
        )
    hint = _CHARACTER_HINTS.get(char, _UNKNOWN_ADVICE)
    shown = repr(char) if char.isprintable() else f"U+{ord(char):04X}"
    return _ltl_error(text, pos, f"unexpected character {shown}", hint)


def _early_end(text: str, expected: set[str]) -> LtlSyntaxError:
    """The text ended before the formula: empty, an open '(' or a missing operand."""
    pos = len(text.rstrip())
    stripped = _strip_comments(text).strip()
    if not stripped:
        return _ltl_error(
            text,
            pos,
            "the formula is empty",
            "Write an LTL formula, e.g. 'G F p1 & F p2'.",
        )
    opens = _open_parentheses(text)
    if opens and "_RPAR" in expected:
        line, column = _line_column(text, opens[-1])
        return _ltl_error(
            text,
            pos,
            "unbalanced parentheses: unexpected end of the formula",
            f"The '(' at line {line}, column {column} is never closed: "
            f"expected {_expected_words(expected)}.",
        )
    return _ltl_error(
        text,
        pos,
        "unexpected end of the formula",
        f"An operator at the end has no right operand: expected {_expected_words(expected)}.",
    )


def _bad_closing(text: str, pos: int) -> LtlSyntaxError | None:
    """The error of the ')' at ``pos`` when it closes nothing or empty parentheses."""
    before = text[:pos].rstrip()
    if before.endswith("("):
        if text[pos - 1] == "(":
            return _ltl_error(
                text, pos - 1, "'()' (next, Spot's alias of X) is not allowed", _NEXT_ADVICE
            )
        return _ltl_error(
            text, len(before) - 1, "empty parentheses", "Write a formula between '(' and ')'."
        )
    if not _open_parentheses(text[:pos]):
        return _ltl_error(
            text,
            pos,
            "unbalanced parentheses: this ')' has no matching '('",
            "Remove it, or add the '(' it closes.",
        )
    return None


def _unexpected_token(text: str, pos: int, tok: Token, expected: set[str]) -> LtlSyntaxError:
    """An operator without its left operand, two formulas side by side, or any other
    token Lark did not expect."""
    if expected >= _OPERAND_START and tok.type in _BINARY:
        shown = str(tok)
        if shown.isalpha():
            advice = (
                f"'{shown}' is an operator, so it cannot be an atomic proposition: to use it as "
                f'a name, quote it: "{shown}". Otherwise, write the operand that '
                f"'{shown}' is missing on its left."
            )
        else:
            advice = f"The operator '{shown}' is missing its left operand."
        return _ltl_error(
            text,
            pos,
            f"unexpected {_describe(tok)} where {_OPERAND_WORDS} was expected",
            advice,
        )
    if expected >= set(_BINARY) and tok.type in _OPERAND_START:
        return _ltl_error(
            text,
            pos,
            f"unexpected {_describe(tok)} after a complete formula",
            f"Expected {_expected_words(expected)}; "
            "join the two parts with an operator such as & or U.",
        )
    return _ltl_error(
        text,
        pos,
        f"unexpected {_describe(tok)}",
        f"Expected {_expected_words(expected)}.",
    )


def _strip_comments(text: str) -> str:
    return re.sub(r"/\*.*?\*/", " ", text, flags=re.DOTALL)


def parse(text: str) -> Formula:
    """Parse a next-free LTL formula written in Spot's syntax.

    Parameters
    ----------
    text
        The formula, e.g. ``"G F p1 & (p2 U p3)"``. Operators, from the loosest to the
        tightest: ``->`` ``<->`` (right associative), ``|``, ``xor``, ``&``, ``U R W M``
        (right associative), then the prefix operators ``! F G``. Aliases: ``&& /\\``,
        ``|| \\/``, ``=>``, ``<=>``, ``^``, ``<>`` (F), ``[]`` (G), ``V`` (R), ``~``,
        ``1``/``0``. Atoms are words such as ``p1`` or ``R1``, or any text in double
        quotes; comments are ``/* ... */``.

    Returns
    -------
    Formula
        The syntax tree.

    Raises
    ------
    LtlSyntaxError
        On any bad input, with the line, the column, an excerpt with a caret and what was
        expected instead. ``X`` (next) is rejected: ltlcomm's specifications are next-free.
    TypeError
        When ``text`` is not a string.

    Examples
    --------
    >>> parse("a U b U c") == parse("a U (b U c)")
    True
    >>> parse("F a & b")
    And(Finally(Atom('a')), Atom('b'))
    >>> parse("G (X p1)")
    Traceback (most recent call last):
    ...
    ltlcomm.errors.LtlSyntaxError: X (next) is not allowed at line 1, column 4:
        G (X p1)
           ^
    ltlcomm specifications are next-free: ...
    """
    if not isinstance(text, str):
        raise ParameterTypeError(f"parse expects the formula as a str, got {type(text).__name__}")
    try:
        result = _parser().parse(text)
    except _Problem as problem:
        raise syntax_error(
            text,
            problem.token.start_pos or 0,
            problem.headline,
            problem.advice,
            LtlSyntaxError,
        ) from None
    except UnexpectedInput as exc:
        raise _from_lark(text, exc) from None
    assert isinstance(result, Formula)
    return result


def as_formula(formula: Formula | str) -> Formula:
    """Return ``formula`` itself if it is a :class:`Formula`, else parse it.

    Examples
    --------
    >>> as_formula("F a") == as_formula(as_formula("F a"))
    True
    """
    if isinstance(formula, Formula):
        return formula
    return parse(formula)
