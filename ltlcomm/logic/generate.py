"""Random next-free formulas and random lasso words, for tests and benchmarks.

Both take a :class:`numpy.random.Generator`, so a seed reproduces them. The formula
generator builds the tree with an explicit stack: any size works, 100,000 nodes included.

Examples
--------
>>> import numpy as np
>>> rng = np.random.default_rng(0)
>>> f = random_formula(rng, 12, ["p1", "p2"])
>>> f.size
12
>>> prefix, cycle = random_word(rng, ["p1", "p2"], prefix_length=2, cycle_length=3)
>>> len(prefix), len(cycle)
(2, 3)
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ltlcomm.errors import ParameterError
from ltlcomm.logic.ast import (
    FALSE,
    TRUE,
    And,
    Atom,
    BinaryOperator,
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
)

__all__ = ["BINARY_OPERATORS", "UNARY_OPERATORS", "random_formula", "random_word"]

#: the unary operators random formulas use (no X: formulas are next-free)
UNARY_OPERATORS: tuple[type[UnaryOperator], ...] = (Not, Finally, Globally)
#: the binary operators random formulas use
BINARY_OPERATORS: tuple[type[BinaryOperator], ...] = (
    And,
    Or,
    Implies,
    Equiv,
    Xor,
    Until,
    Release,
    WeakUntil,
    StrongRelease,
)


def random_formula(
    rng: np.random.Generator,
    size: int,
    atoms: Sequence[str],
    *,
    unary: Sequence[type[UnaryOperator]] = UNARY_OPERATORS,
    binary: Sequence[type[BinaryOperator]] = BINARY_OPERATORS,
    constant_probability: float = 0.05,
) -> Formula:
    """A random next-free formula with exactly ``size`` nodes.

    At each node with ``k`` nodes left to place, a unary operator is chosen with
    probability 1/3 (always when ``k == 2``), else a binary one whose left operand gets a
    uniformly random share of the ``k - 1`` remaining nodes. Leaves are atoms drawn
    uniformly from ``atoms``, or a constant with probability ``constant_probability``.

    Parameters
    ----------
    rng
        The source of randomness.
    size
        The number of nodes, at least 1.
    atoms
        The atom names to draw from (non-empty unless ``constant_probability == 1``).
    unary, binary
        The operator classes to draw from (keyword-only).
    constant_probability
        The probability that a leaf is ``true`` or ``false`` rather than an atom.

    Returns
    -------
    Formula

    Raises
    ------
    ValueError
        When ``size < 1`` or there is nothing to draw leaves from.

    Examples
    --------
    >>> import numpy as np
    >>> f = random_formula(np.random.default_rng(1), 7, ["a", "b"])
    >>> f.size, f.atoms <= {"a", "b"}
    (7, True)
    """
    if int(size) != size or size < 1:
        raise ParameterError(f"size must be a positive integer, got {size!r}")
    names = list(atoms)
    if not names and constant_probability < 1:
        raise ParameterError("atoms must name at least one atom (or set constant_probability=1)")
    if not unary and size > 1 and not binary:
        raise ParameterError("no operators to draw from: unary and binary are both empty")
    leaves = [Atom(name) for name in names]
    # Top-down: decide the shape in preorder; bottom-up: build from the reversed preorder.
    plan: list[type[UnaryOperator] | type[BinaryOperator] | Formula] = []
    todo = [int(size)]
    while todo:
        k = todo.pop()
        if k == 1:
            if not leaves or rng.random() < constant_probability:
                leaf: Formula = TRUE if rng.random() < 0.5 else FALSE
            else:
                leaf = leaves[int(rng.integers(len(leaves)))]
            plan.append(leaf)
        elif k == 2 or not binary or (unary and rng.random() < 1 / 3):
            if not unary:
                raise ParameterError(
                    f"a node with {k} nodes needs a unary operator; unary is empty"
                )
            plan.append(unary[int(rng.integers(len(unary)))])
            todo.append(k - 1)
        else:
            left = int(rng.integers(1, k - 1))
            plan.append(binary[int(rng.integers(len(binary)))])
            todo.append(k - 1 - left)  # popped second
            todo.append(left)  # popped first: preorder is left subtree, then right
    values: list[Formula] = []
    for item in reversed(plan):
        if isinstance(item, Formula):
            values.append(item)
        elif issubclass(item, UnaryOperator):
            values.append(item(values.pop()))
        else:
            left_value = values.pop()
            right_value = values.pop()
            values.append(item(left_value, right_value))
    (result,) = values
    return result


def random_word(
    rng: np.random.Generator,
    atoms: Sequence[str],
    prefix_length: int,
    cycle_length: int,
    *,
    density: float = 0.5,
) -> tuple[tuple[frozenset[str], ...], tuple[frozenset[str], ...]]:
    """A random lasso word: each atom is true in each letter with probability ``density``.

    Parameters
    ----------
    rng
        The source of randomness.
    atoms
        The atom names.
    prefix_length, cycle_length
        The lengths; ``cycle_length >= 1``.
    density
        The probability that an atom is true in a letter.

    Returns
    -------
    (prefix, cycle)
        Tuples of frozensets of atom names, the convention of :func:`ltlcomm.logic.holds`.

    Examples
    --------
    >>> import numpy as np
    >>> random_word(np.random.default_rng(0), ["a"], 0, 2, density=1.0)
    ((), (frozenset({'a'}), frozenset({'a'})))
    """
    if cycle_length < 1:
        raise ParameterError(f"cycle_length must be at least 1, got {cycle_length}")
    if prefix_length < 0:
        raise ParameterError(f"prefix_length must be non-negative, got {prefix_length}")
    names = list(atoms)
    draws = rng.random((prefix_length + cycle_length, len(names))) < density
    word = tuple(frozenset(n for n, on in zip(names, row, strict=True) if on) for row in draws)
    return word[:prefix_length], word[prefix_length:]
