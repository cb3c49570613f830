"""The declarative problem file: one TOML file describes a whole ltlcomm problem.

A problem file names the plant, its disturbance and constraints, the map (obstacles and the
regions of interest, whose names are the propositions of the formula), the initial state,
the feedback gain, the parameters of Algorithm 1, the executor that runs it, the
specification (formula, rate bound, objective) and the simulation to run on the result.
:meth:`Problem.from_toml` reads it with :mod:`tomllib` and validates it once, into frozen
typed objects; every error is a :class:`~ltlcomm.errors.ProblemError` whose message starts
with the key path (``regions[2].vertices``) and says what was expected. Unknown keys are
errors, so a misspelt key never goes unnoticed. The format reference is
``docs/problem-format.md``; the JSON Schema of the format (:func:`problem_schema`) is
``docs/problem-schema.json``.

The package has one module per concern: :mod:`~ltlcomm.problem.sets` (the four set
forms), :mod:`~ltlcomm.problem.sections` (one parser per section, each returning a frozen
spec with ``to_dict()``), :mod:`~ltlcomm.problem.assemble` (the plant, gain, workspace and
initial sets), :mod:`~ltlcomm.problem.model` (:class:`Problem`),
:mod:`~ltlcomm.problem.schema` (the JSON Schema), :mod:`~ltlcomm.problem.preflight`
(the checks a build runs first) and :mod:`~ltlcomm.problem.example`.

A complete, annotated example (it is :data:`EXAMPLE`; the paper's Section 6 setting with
a held LQR gain)::

{example}

**Sets.** Wherever a set is expected (``disturbance``, ``constraints.state``,
``constraints.input``, each obstacle, each region, ``velocity``) it is a table with exactly
one of these forms: ``lo`` and ``hi`` (a box), ``radius`` with an optional ``center`` (the
box ``center +- radius``; ``radius`` is a number or one number per coordinate),
``vertices`` (the convex hull of the listed points) or ``A`` and ``b`` (the polytope
``{x : A x <= b}``). Regions, obstacles and the state set must be bounded and have an
interior. Regions and obstacles live in the coordinates ``workspace.dims``: in the state
space the region is ``{x in X : x[dims] in region}``, and ``velocity`` constrains the other
coordinates of the region's initial set.

Examples
--------
>>> problem = Problem.from_text(EXAMPLE)
>>> problem.region_names, problem.initial_region, problem.system.n
(('p1', 'p2', 'p3', 'p4'), 'p4', 4)
>>> problem.initial_set("p4").contains(problem.x0)
True
>>> Problem.from_text(EXAMPLE.replace("N_max", "Nmax"))
Traceback (most recent call last):
...
ltlcomm.errors.ProblemError: rrt.Nmax: unknown key; expected one of ...
"""

from __future__ import annotations

import textwrap

from ltlcomm.problem.example import EXAMPLE
from ltlcomm.problem.model import Problem
from ltlcomm.problem.schema import problem_schema, schema_json
from ltlcomm.problem.sections import (
    FORMAT,
    VERSION,
    GainSpec,
    ProblemSpec,
    RegionSpec,
    SimulationSpec,
)
from ltlcomm.problem.sets import SetSpec

__doc__ = (__doc__ or "").replace("{example}", textwrap.indent(EXAMPLE, "    ").rstrip())

__all__ = [
    "EXAMPLE",
    "FORMAT",
    "VERSION",
    "GainSpec",
    "Problem",
    "ProblemSpec",
    "RegionSpec",
    "SetSpec",
    "SimulationSpec",
    "problem_schema",
    "schema_json",
]
