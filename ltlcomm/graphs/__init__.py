"""Graphs: weighted transition systems, products with Büchi automata, SCCs, lassos and the
exact minimum cycle ratio.

Examples
--------
>>> from ltlcomm.graphs import TransitionSystem
>>> ts = TransitionSystem(["a", "b"], "a", {"a": {"a"}, "b": {"b"}},
...                       [("a", "b", 1, 10), ("b", "a", 1, 10)])
>>> len(ts.graph.edges)
2
"""

from ltlcomm.graphs.transition_system import TransitionSystem

__all__ = ["TransitionSystem"]
