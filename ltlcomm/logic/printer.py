"""Print formulas: Spot's syntax (minimal parentheses), Spin's and LBT's input syntax.

``to_str`` is what ``str(f)`` returns; it uses Spot's precedence, so both
:func:`ltlcomm.logic.parse` and Spot read it back as the same formula. ``to_spin`` and
``to_lbt`` write the input of the external translators ``spin -f`` and ``lbt``: fully
parenthesised infix and prefix notation, because their precedences and operator sets
differ from Spot's (Spin has no W or M, LBT no W or M either and names its propositions
p0, p1, ...).

All printers work with an explicit stack and emit each piece once, so they take linear
time and never recurse, whatever the depth of the formula.

Examples
--------
>>> from ltlcomm.logic import parse
>>> f = parse("G F p1 & (p2 W p3)")
>>> to_str(f)                       # W binds tighter than &, as in Spot
'G F p1 & p2 W p3'
>>> to_spin(f)
'(([] (<> (p1))) && ((p3) V ((p2) || (p3))))'
>>> to_lbt(f)
'& G F p1 V p3 | p2 p3'
"""

from __future__ import annotations

import re
from collections.abc import Callable, Mapping, Sequence

from ltlcomm.errors import NotSupportedError
from ltlcomm.logic.ast import (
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
    Until,
    WeakUntil,
    Xor,
)
from ltlcomm.logic.parser import as_formula, is_bare_atom

__all__ = ["lbt_names", "spin_names", "to_lbt", "to_spin", "to_str"]

Piece = Formula | str

# Spot's precedence levels (higher binds tighter) and associativity
_LEVEL: dict[type[Formula], int] = {
    Implies: 1,
    Equiv: 1,
    Or: 2,
    Xor: 3,
    And: 4,
    Until: 5,
    Release: 5,
    WeakUntil: 5,
    StrongRelease: 5,
    Not: 6,
    Finally: 6,
    Globally: 6,
}
_RIGHT_ASSOCIATIVE = {1, 5}
_ATOMIC_LEVEL = 7
_SPOT_SYMBOL: dict[type[Formula], str] = {
    Implies: " -> ",
    Equiv: " <-> ",
    Or: " | ",
    Xor: " xor ",
    And: " & ",
    Until: " U ",
    Release: " R ",
    WeakUntil: " W ",
    StrongRelease: " M ",
    Not: "!",
    Finally: "F",
    Globally: "G",
}


def _emit(formula: Formula, expand: Callable[[Formula], Sequence[Piece]]) -> str:
    out: list[str] = []
    stack: list[Piece] = [formula]
    while stack:
        item = stack.pop()
        if isinstance(item, str):
            out.append(item)
        else:
            stack.extend(reversed(expand(item)))
    return "".join(out)


def _quote(name: str) -> str:
    return '"' + name.replace("\\", "\\\\").replace('"', '\\"') + '"'


def to_str(formula: Formula | str) -> str:
    """The formula in Spot's syntax with as few parentheses as Spot's precedence allows.

    ``parse(to_str(f)) == f`` for every formula ``f``, and Spot reads the text as the
    same formula.

    Parameters
    ----------
    formula
        A formula, or text to parse first.

    Returns
    -------
    str

    Examples
    --------
    >>> from ltlcomm.logic import parse
    >>> to_str(parse("(a U b) U c")), to_str(parse("a U (b U c)"))
    ('(a U b) U c', 'a U b U c')
    >>> to_str(parse('F "my region" & !(a -> b)'))
    'F "my region" & !(a -> b)'
    """
    # as _emit, with the pieces pushed straight onto the stack (every translation
    # prints its formula once, for the automaton's metadata)
    out: list[str] = []
    stack: list[Piece] = [as_formula(formula)]
    pop, push, level = stack.pop, stack.append, _LEVEL.get
    while stack:
        item = pop()
        if type(item) is str:
            out.append(item)
        elif isinstance(item, Atom):
            out.append(item.name if is_bare_atom(item.name) else _quote(item.name))
        elif isinstance(item, Constant):
            out.append("true" if item.value else "false")
        elif isinstance(item, BinaryOperator):
            cls = type(item)
            lv = _LEVEL[cls]
            right_assoc = lv in _RIGHT_ASSOCIATIVE
            left, right = item.left, item.right
            ll, rl = level(type(left), _ATOMIC_LEVEL), level(type(right), _ATOMIC_LEVEL)
            if rl < lv or (not right_assoc and rl == lv):
                stack += (")", right, "(")
            else:
                push(right)
            push(_SPOT_SYMBOL[cls])
            if ll < lv or (right_assoc and ll == lv):
                stack += (")", left, "(")
            else:
                push(left)
        else:
            assert isinstance(item, Not | Finally | Globally)
            operand = item.operand
            if level(type(operand), _ATOMIC_LEVEL) < _LEVEL[type(item)]:
                stack += (")", operand, "(")
            else:
                push(operand)
                if not isinstance(item, Not):
                    push(" ")
            push(_SPOT_SYMBOL[type(item)])
    return "".join(out)


# --- Spin ------------------------------------------------------------------------------

_SPIN_ATOM = re.compile(r"[a-z][A-Za-z0-9_]*")
_SPIN_RESERVED = {"true", "false"}
_SPIN_SYMBOL: dict[type[Formula], str] = {
    And: " && ",
    Or: " || ",
    Implies: " -> ",
    Equiv: " <-> ",
    Until: " U ",
    Release: " V ",
}


def spin_names(formula: Formula | str) -> dict[str, str]:
    """A renaming of the formula's atoms into names Spin accepts (``p0``, ``p1``, ...).

    Atoms are numbered in sorted order. Pass the result as ``rename`` to :func:`to_spin`
    when an atom is not a Spin name (Spin's atoms start with a lowercase letter).

    Examples
    --------
    >>> spin_names("G F R1 & F \\"R 2\\"")
    {'R 2': 'p0', 'R1': 'p1'}
    """
    return {name: f"p{i}" for i, name in enumerate(sorted(as_formula(formula).atoms))}


def lbt_names(formula: Formula | str) -> dict[str, str]:
    """A renaming of the formula's atoms into LBT's proposition names ``p0``, ``p1``, ...

    Examples
    --------
    >>> lbt_names("a U b")
    {'a': 'p0', 'b': 'p1'}
    """
    return spin_names(formula)


def _renamer(rename: Mapping[str, str] | None, check: Callable[[str], bool], tool: str, rule: str):
    def name_of(atom: str) -> str:
        name = rename.get(atom, atom) if rename is not None else atom
        if not check(name):
            raise NotSupportedError(
                f"atom {atom!r} cannot be written in {tool}'s syntax ({rule}); pass "
                f"rename={'spin_names' if tool == 'Spin' else 'lbt_names'}(formula) to map "
                "the atoms to p0, p1, ..."
            )
        return name

    return name_of


def to_spin(formula: Formula | str, rename: Mapping[str, str] | None = None) -> str:
    """The formula in the input syntax of ``spin -f``, fully parenthesised.

    Spin has no W, M, xor or F/G letters: ``a W b`` is written ``b V (a || b)``,
    ``a M b`` is ``b U (a && b)``, ``a xor b`` is ``!(a <-> b)``, F and G are ``<>`` and
    ``[]``. Every subformula, atoms included, is parenthesised, so Spin's precedence
    does not matter.

    Parameters
    ----------
    formula
        A formula, or text to parse first.
    rename
        Optional map from atom names to the names to print (see :func:`spin_names`).

    Returns
    -------
    str

    Raises
    ------
    NotSupportedError
        When an atom (after renaming) is not a Spin name: a lowercase letter followed by
        letters, digits or underscores, other than ``true`` and ``false``.

    Examples
    --------
    >>> to_spin("a M !b")
    '((!(b)) U ((a) && (!(b))))'
    >>> to_spin("F R1", rename=spin_names("F R1"))
    '(<> (p0))'
    """
    name_of = _renamer(
        rename,
        lambda n: _SPIN_ATOM.fullmatch(n) is not None and n not in _SPIN_RESERVED,
        "Spin",
        "a lowercase letter, then letters, digits or '_'",
    )

    def expand(node: Formula) -> Sequence[Piece]:
        if isinstance(node, Atom):
            return ("(", name_of(node.name), ")")
        if isinstance(node, Constant):
            return ("true" if node.value else "false",)
        if isinstance(node, Not):
            return ("(!", node.operand, ")")
        if isinstance(node, Finally):
            return ("(<> ", node.operand, ")")
        if isinstance(node, Globally):
            return ("([] ", node.operand, ")")
        assert isinstance(node, BinaryOperator)
        a, b = node.left, node.right
        if isinstance(node, WeakUntil):  # a W b == b V (a || b)
            return ("(", b, " V (", a, " || ", b, "))")
        if isinstance(node, StrongRelease):  # a M b == b U (a && b)
            return ("(", b, " U (", a, " && ", b, "))")
        if isinstance(node, Xor):
            return ("(!(", a, " <-> ", b, "))")
        return ("(", a, _SPIN_SYMBOL[type(node)], b, ")")

    return _emit(as_formula(formula), expand)


# --- LBT -------------------------------------------------------------------------------

_LBT_ATOM = re.compile(r"p[0-9]+")
_LBT_SYMBOL: dict[type[Formula], str] = {
    Not: "! ",
    Finally: "F ",
    Globally: "G ",
    And: "& ",
    Or: "| ",
    Implies: "i ",
    Equiv: "e ",
    Xor: "^ ",
    Until: "U ",
    Release: "V ",
}


def to_lbt(formula: Formula | str, rename: Mapping[str, str] | None = None) -> str:
    """The formula in LBT's prefix notation (the input of Debian's ``lbt``).

    Operators: ``! & | i e ^ F G U V``, constants ``t`` and ``f``; ``a W b`` is written
    ``V b | a b`` and ``a M b`` is ``U b & a b``. Prefix notation needs no parentheses.

    Parameters
    ----------
    formula
        A formula, or text to parse first.
    rename
        Optional map from atom names to LBT names (see :func:`lbt_names`).

    Returns
    -------
    str

    Raises
    ------
    NotSupportedError
        When an atom (after renaming) is not of the form ``p0``, ``p1``, ...

    Examples
    --------
    >>> to_lbt("p1 U (p2 -> p0)")
    'U p1 i p2 p0'
    >>> to_lbt("a M b", rename=lbt_names("a M b"))
    'U p1 & p0 p1'
    """
    name_of = _renamer(
        rename, lambda n: _LBT_ATOM.fullmatch(n) is not None, "LBT", "p followed by digits"
    )

    def expand(node: Formula) -> Sequence[Piece]:
        if isinstance(node, Atom):
            return (name_of(node.name),)
        if isinstance(node, Constant):
            return ("t" if node.value else "f",)
        if isinstance(node, WeakUntil):
            return ("V ", node.right, " | ", node.left, " ", node.right)
        if isinstance(node, StrongRelease):
            return ("U ", node.right, " & ", node.left, " ", node.right)
        symbol = _LBT_SYMBOL[type(node)]
        if isinstance(node, BinaryOperator):
            return (symbol, node.left, " ", node.right)
        return (symbol, node.children[0])

    return _emit(as_formula(formula), expand)
