"""Graphviz DOT output and a plain-text listing of an automaton.

Examples
--------
>>> from ltlcomm.omega import BuchiAutomaton, Edge, Guard
>>> aut = BuchiAutomaton(num_states=1, initial={0}, accepting={0}, atoms=("p",),
...                      edges=[Edge(0, Guard.parse("p", ("p",)), 0)])
>>> print(to_dot(aut))
digraph "automaton" {
  rankdir=LR;
  node [shape=circle];
  init0 [shape=point, label=""];
  init0 -> 0;
  0 [label="0", shape=doublecircle];
  0 -> 0 [label="p"];
}
>>> print(to_text(aut))
Büchi automaton: 1 state, 1 edge, atoms p
State 0 (initial, accepting)
  [p] -> 0
"""

from __future__ import annotations

from ltlcomm.omega.automaton import BuchiAutomaton, GeneralizedBuchiAutomaton

__all__ = ["to_dot", "to_text"]

Automaton = BuchiAutomaton | GeneralizedBuchiAutomaton


def _esc(s: str) -> str:
    return s.replace("\\", "\\\\").replace('"', '\\"')


def to_dot(aut: Automaton, *, name: str = "automaton") -> str:
    """The automaton as a DOT digraph: accepting states are double circles, initial states
    have an arrow from a point, edges are labelled with their guard (and marks
    ``{0,1}`` for a generalized automaton)."""
    lines = [f'digraph "{_esc(name)}" {{', "  rankdir=LR;", "  node [shape=circle];"]
    for q in sorted(aut.initial):
        lines.append(f'  init{q} [shape=point, label=""];')
        lines.append(f"  init{q} -> {q};")
    for q in range(aut.num_states):
        shape = ""
        if isinstance(aut, BuchiAutomaton) and q in aut.accepting:
            shape = ", shape=doublecircle"
        lines.append(f'  {q} [label="{_esc(aut.state_name(q))}"{shape}];')
    for k, e in enumerate(aut.edges):
        label = str(e.guard)
        if isinstance(aut, GeneralizedBuchiAutomaton) and aut.marks[k]:
            label += " {" + ",".join(str(m) for m in sorted(aut.marks[k])) + "}"
        lines.append(f'  {e.src} -> {e.dst} [label="{_esc(label)}"];')
    lines.append("}")
    return "\n".join(lines)


def to_text(aut: Automaton) -> str:
    """A readable listing: a summary line, then each state and its edges."""
    kind = (
        "Büchi automaton"
        if isinstance(aut, BuchiAutomaton)
        else (f"generalized Büchi automaton ({aut.num_sets} sets)")
    )
    ns, ne = aut.num_states, len(aut.edges)
    head = (
        f"{kind}: {ns} state{'s' * (ns != 1)}, {ne} edge{'s' * (ne != 1)}, "
        f"atoms {' '.join(aut.atoms) if aut.atoms else '(none)'}"
    )
    lines = []
    formula = aut.metadata.get("formula")
    backend = aut.metadata.get("backend")
    if formula:
        lines.append(f"formula: {formula}")
    if backend:
        lines.append(f"backend: {backend}")
    lines.append(head)
    for q in range(aut.num_states):
        tags = []
        if q in aut.initial:
            tags.append("initial")
        if isinstance(aut, BuchiAutomaton) and q in aut.accepting:
            tags.append("accepting")
        name = aut.state_name(q)
        title = f"State {q}" + (f' "{name}"' if name != str(q) else "")
        lines.append(title + (f" ({', '.join(tags)})" if tags else ""))
        for k, e in enumerate(aut.edges):
            if e.src != q:
                continue
            extra = ""
            if isinstance(aut, GeneralizedBuchiAutomaton) and aut.marks[k]:
                extra = " {" + ",".join(str(m) for m in sorted(aut.marks[k])) + "}"
            lines.append(f"  [{e.guard}] -> {e.dst}{extra}")
    return "\n".join(lines)
