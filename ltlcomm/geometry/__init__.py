"""Polytopes, lazy reachable sets and workspaces.

Every set shares one interface (:class:`LazySet`): ``dim``, ``support``,
``support_many``, ``support_vector``, ``contains``, ``bounding_box``, ``subset_of``,
``disjoint_from``, ``to_h``, ``to_v``, ``vertices``, ``affine_map``, ``translate``,
``plot``. Float mode is the default; ``exact=True`` computes with
:class:`fractions.Fraction` (``cdd.gmp`` for conversions and LPs), so containment and
emptiness answers are certified. Only :mod:`ltlcomm.geometry._cdd` imports pycddlib.

Examples
--------
>>> from ltlcomm.geometry import box, ReachSet
>>> R = box([0, 0], [1, 1])
>>> R.subset_of(box([-1, -1], [2, 2])), R.disjoint_from(box([1, 0], [2, 1]))
(True, False)
>>> R.disjoint_from(box([1, 0], [2, 1]), interior=True)   # touching is allowed
True
"""

from ltlcomm.geometry.constructors import box, simplex, unit_ball_inf
from ltlcomm.geometry.hpolytope import HPolytope
from ltlcomm.geometry.lazyset import LazySet
from ltlcomm.geometry.lp import LPResult, solve_lp
from ltlcomm.geometry.plotting import plot_set, polygon_2d
from ltlcomm.geometry.reachset import DisturbanceSums, ReachSet, uncertain_set
from ltlcomm.geometry.vpolytope import VPolytope
from ltlcomm.geometry.workspace import Workspace
from ltlcomm.geometry.zonotope import Zonotope

__all__ = [
    "DisturbanceSums",
    "HPolytope",
    "LPResult",
    "LazySet",
    "ReachSet",
    "VPolytope",
    "Workspace",
    "Zonotope",
    "box",
    "plot_set",
    "polygon_2d",
    "simplex",
    "solve_lp",
    "uncertain_set",
    "unit_ball_inf",
]
