"""The logic layer: next-free LTL formulas, their syntax and their semantics on lassos.

=========================  =============================================================
:mod:`~.ast`               the syntax tree (frozen dataclasses ``And``, ``Until``, ...)
:mod:`~.parser`            :func:`parse` (Spot's syntax, LALR grammar ``ltl.lark``)
:mod:`~.printer`           ``str(f)`` (Spot), :func:`to_spin`, :func:`to_lbt`
:mod:`~.normal`            :func:`nnf`, :func:`simplify` and its rewrite rules
:mod:`~.implication`       syntactic implication ``f => g`` (sound, incomplete)
:mod:`~.semantics`         :func:`holds` on lasso words ``prefix . cycle^omega``
:mod:`~.word`              :func:`parse_word`, :func:`format_word` (Spot's word syntax)
:mod:`~.generate`          :func:`random_formula`, :func:`random_word` (seeded)
=========================  =============================================================

Examples
--------
>>> from ltlcomm.logic import parse, holds
>>> f = parse("G F p1 & (p2 U p3)")
>>> holds(f, prefix=[{"p2"}, {"p3"}], cycle=[{"p1"}, set()])
True
"""

from __future__ import annotations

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
    subformulas,
)
from ltlcomm.logic.generate import random_formula, random_word
from ltlcomm.logic.normal import nnf, simplify
from ltlcomm.logic.parser import as_formula, parse
from ltlcomm.logic.printer import lbt_names, spin_names, to_lbt, to_spin, to_str
from ltlcomm.logic.semantics import holds
from ltlcomm.logic.word import format_word, parse_word

__all__ = [
    "FALSE",
    "TRUE",
    "And",
    "Atom",
    "BinaryOperator",
    "Constant",
    "Equiv",
    "Finally",
    "Formula",
    "Globally",
    "Implies",
    "Not",
    "Or",
    "Release",
    "StrongRelease",
    "UnaryOperator",
    "Until",
    "WeakUntil",
    "Xor",
    "as_formula",
    "fold",
    "format_word",
    "holds",
    "lbt_names",
    "nnf",
    "parse",
    "parse_word",
    "random_formula",
    "random_word",
    "simplify",
    "spin_names",
    "subformulas",
    "to_lbt",
    "to_spin",
    "to_str",
]
