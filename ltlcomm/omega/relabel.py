"""Relabelling atoms and changing an automaton's atom order.

Examples
--------
>>> from ltlcomm.omega import BuchiAutomaton, Edge, Guard
>>> aut = BuchiAutomaton(num_states=1, initial={0}, accepting={0}, atoms=("p0",),
...                      edges=[Edge(0, Guard.parse("p0", ("p0",)), 0)])
>>> str(relabel(aut, {"p0": "R1"}).edges[0].guard)
'"R1"'
>>> with_atoms(aut, ("a", "p0")).atoms
('a', 'p0')
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any, TypeVar, cast

from ltlcomm.errors import AutomatonError
from ltlcomm.omega.automaton import BuchiAutomaton, Edge, GeneralizedBuchiAutomaton

__all__ = ["relabel", "with_atoms"]

A = TypeVar("A", BuchiAutomaton, GeneralizedBuchiAutomaton)


def _rebuild(aut: A, atoms: tuple[str, ...], edges: list[Edge]) -> A:
    if isinstance(aut, GeneralizedBuchiAutomaton):
        return cast(
            Any,
            GeneralizedBuchiAutomaton(
                num_states=aut.num_states,
                initial=aut.initial,
                edges=edges,
                marks=aut.marks,
                num_sets=aut.num_sets,
                atoms=atoms,
                names=aut.names,
                metadata=aut.metadata,
            ),
        )
    return cast(
        Any,
        BuchiAutomaton(
            num_states=aut.num_states,
            initial=aut.initial,
            edges=edges,
            accepting=aut.accepting,
            atoms=atoms,
            names=aut.names,
            metadata=aut.metadata,
        ),
    )


def relabel(aut: A, mapping: Mapping[str, str]) -> A:
    """Rename atoms (``mapping`` old -> new; atoms not in it keep their name).

    Raises
    ------
    AutomatonError
        If two atoms would get the same name.
    """
    atoms = tuple(mapping.get(a, a) for a in aut.atoms)
    if len(set(atoms)) != len(atoms):
        raise AutomatonError(f"relabelling {dict(mapping)} merges atoms: {atoms}")
    edges = [Edge(e.src, e.guard.rename(dict(mapping)), e.dst) for e in aut.edges]
    return _rebuild(aut, atoms, edges)


def with_atoms(aut: A, atoms: Sequence[str]) -> A:
    """The same automaton over another atom order (a superset of the atoms its guards
    use; unused atoms may be dropped)."""
    atoms_t = tuple(atoms)
    if atoms_t == aut.atoms:
        return aut
    edges = [Edge(e.src, e.guard.with_atoms(atoms_t), e.dst) for e in aut.edges]
    return _rebuild(aut, atoms_t, edges)
