"""Graphs: weighted transition systems, products with Büchi automata, SCCs, lassos and the
exact minimum cycle ratio.

Examples
--------
>>> from ltlcomm.graphs import TransitionSystem, min_cycle_ratio
>>> ts = TransitionSystem(["a", "b"], "a", {"a": {"a"}, "b": {"b"}},
...                       [("a", "b", 1, 10), ("b", "a", 2, 10)])
>>> min_cycle_ratio(ts.graph)
(Fraction(3, 20), ['a', 'b'])
"""

from ltlcomm.graphs.components import accepting_components, cyclic_components, reachable
from ltlcomm.graphs.cycle_ratio import CycleRatio, min_cycle_ratio, scc_cycle_ratios, walk_ratio
from ltlcomm.graphs.lassos import Lasso, accepting_lassos, simple_lassos
from ltlcomm.graphs.product import Product, product
from ltlcomm.graphs.transition_system import TransitionSystem

__all__ = [
    "CycleRatio",
    "Lasso",
    "Product",
    "TransitionSystem",
    "accepting_components",
    "accepting_lassos",
    "cyclic_components",
    "min_cycle_ratio",
    "product",
    "reachable",
    "scc_cycle_ratios",
    "simple_lassos",
    "walk_ratio",
]
