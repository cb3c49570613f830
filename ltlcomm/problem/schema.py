"""The JSON Schema (draft 2020-12) of the problem-file format, generated from the code.

``docs/problem-schema.json`` is :func:`schema_json`; regenerate it after a change of the
format with ``python -m ltlcomm.problem --schema > docs/problem-schema.json``.
"""

from __future__ import annotations

import copy
import json
import typing
from collections.abc import Mapping, Sequence
from typing import Any

from ltlcomm.problem.sections import (
    DISTURBANCES,
    FORMAT,
    GAIN_METHODS,
    OBJECTIVES,
    RESERVED,
    TRANSITIONS,
    VERSION,
)

__all__ = ["problem_schema", "schema_json"]


def _choices(field: str) -> list[str]:
    """The values of a ``Literal`` field of :class:`~ltlcomm.reach.RRTParams`."""
    from ltlcomm.reach import RRTParams

    return [str(a) for a in typing.get_args(typing.get_type_hints(RRTParams)[field])]


def _num() -> dict[str, Any]:
    return {"type": "number"}


def _vec() -> dict[str, Any]:
    return {"type": "array", "items": _num(), "minItems": 1}


def _mat() -> dict[str, Any]:
    return {"type": "array", "items": {"$ref": "#/$defs/vector"}, "minItems": 1}


_SET_FORMS: list[dict[str, Any]] = [
    {
        "required": ["lo", "hi"],
        "not": {"anyOf": [{"required": [k]} for k in ("radius", "center", "vertices", "A", "b")]},
    },
    {
        "required": ["radius"],
        "not": {"anyOf": [{"required": [k]} for k in ("lo", "hi", "vertices", "A", "b")]},
    },
    {
        "required": ["vertices"],
        "not": {"anyOf": [{"required": [k]} for k in ("lo", "hi", "radius", "center", "A", "b")]},
    },
    {
        "required": ["A", "b"],
        "not": {"anyOf": [{"required": [k]} for k in ("lo", "hi", "radius", "center", "vertices")]},
    },
]

_SET_PROPS: dict[str, Any] = {
    "lo": {"$ref": "#/$defs/vector", "description": "lower corner of a box"},
    "hi": {"$ref": "#/$defs/vector", "description": "upper corner of a box"},
    "radius": {
        "oneOf": [
            {"type": "number", "minimum": 0},
            {"type": "array", "items": {"type": "number", "minimum": 0}, "minItems": 1},
        ],
        "description": "half-widths of the box center +- radius",
    },
    "center": {"$ref": "#/$defs/vector", "description": "center (with radius; default 0)"},
    "vertices": {"$ref": "#/$defs/matrix", "description": "points; the set is their hull"},
    "A": {"$ref": "#/$defs/matrix", "description": "the set is {x : A x <= b}"},
    "b": {"$ref": "#/$defs/vector"},
}


def _set_schema(
    description: str, extra: Mapping[str, Any] | None = None, required: Sequence[str] = ()
) -> dict[str, Any]:
    props = {**_SET_PROPS, **(extra or {})}
    s: dict[str, Any] = {
        "type": "object",
        "description": description,
        "properties": props,
        "additionalProperties": False,
        "oneOf": _SET_FORMS,
    }
    if required:
        s["required"] = list(required)
    return s


_WEIGHT: dict[str, Any] = {
    "oneOf": [
        {"type": "number", "exclusiveMinimum": 0},
        {"$ref": "#/$defs/vector"},
        {"$ref": "#/$defs/matrix"},
    ],
    "description": "a number (times the identity), a diagonal, or a matrix",
}


def _table(
    props: Mapping[str, Any], required: Sequence[str] = (), description: str = ""
) -> dict[str, Any]:
    s: dict[str, Any] = {
        "type": "object",
        "properties": dict(props),
        "additionalProperties": False,
    }
    if required:
        s["required"] = list(required)
    if description:
        s["description"] = description
    return s


_POS_INT = {"type": "integer", "minimum": 1}
_NONNEG_INT = {"type": "integer", "minimum": 0}


def _header() -> dict[str, Any]:
    """The top-level keys."""
    return {
        "format": {"const": FORMAT},
        "version": {"const": VERSION},
        "name": {"type": "string"},
        "description": {"type": "string"},
    }


def _plant() -> dict[str, Any]:
    """``[system]``, ``[disturbance]``, ``[constraints]``."""
    return {
        "system": {
            **_table(
                {
                    "time": {"enum": ["continuous", "discrete"]},
                    "A": {"$ref": "#/$defs/matrix"},
                    "B": {"$ref": "#/$defs/matrix"},
                    "dt": {"type": "number", "exclusiveMinimum": 0},
                },
                ["time", "A", "B"],
                "the plant x+ = A x + B u + w",
            ),
            "if": {"properties": {"time": {"const": "continuous"}}},
            "then": {"required": ["dt"]},
        },
        "disturbance": {"$ref": "#/$defs/set"},
        "constraints": _table(
            {"state": {"$ref": "#/$defs/set"}, "input": {"$ref": "#/$defs/set"}}, ["state"]
        ),
    }


def _map() -> dict[str, Any]:
    """``[workspace]``, ``[[regions]]``, ``[initial]``."""
    return {
        "workspace": _table(
            {
                "dims": {
                    "type": "array",
                    "items": _NONNEG_INT,
                    "minItems": 1,
                    "uniqueItems": True,
                },
                "velocity": {"$ref": "#/$defs/set"},
                "obstacles": {
                    "type": "array",
                    "items": _set_schema(
                        "an obstacle over workspace.dims", {"name": {"type": "string"}}
                    ),
                },
            }
        ),
        "regions": {
            "type": "array",
            "minItems": 2,
            "items": _set_schema(
                "a region of interest over workspace.dims",
                {
                    "name": {
                        "type": "string",
                        "pattern": "^[a-z_][A-Za-z0-9_]*$",
                        "not": {"enum": sorted(RESERVED)},
                    },
                    "velocity": {"$ref": "#/$defs/set"},
                },
                ["name"],
            ),
        },
        "initial": _table(
            {"region": {"type": "string"}, "x0": {"$ref": "#/$defs/vector"}}, ["region", "x0"]
        ),
    }


def _gain() -> dict[str, Any]:
    """``[gain]``: the four ways to give K."""
    return {
        "gain": {
            **_table(
                {
                    "method": {"enum": list(GAIN_METHODS)},
                    "K": {"$ref": "#/$defs/matrix"},
                    "Q": _WEIGHT,
                    "R": _WEIGHT,
                    "hold": _POS_INT,
                }
            ),
            "oneOf": [
                {
                    "required": ["K"],
                    "properties": {"method": {"const": "matrix"}},
                    "not": {"anyOf": [{"required": [k]} for k in ("Q", "R", "hold")]},
                },
                {
                    "required": ["method", "Q", "R"],
                    "properties": {"method": {"const": "dlqr"}},
                    "not": {"anyOf": [{"required": [k]} for k in ("K", "hold")]},
                },
                {
                    "required": ["Q", "R"],
                    "not": {"anyOf": [{"required": [k]} for k in ("K", "hold", "method")]},
                },
                {
                    "required": ["method", "Q", "R", "hold"],
                    "properties": {"method": {"const": "held_dlqr"}},
                    "not": {"required": ["K"]},
                },
            ],
        },
    }


def _field_schema(hint: Any) -> dict[str, Any]:
    """The schema of an RRTParams field read from its type hint (for fields without a
    hand-written entry: a new parameter of Algorithm 1 is a problem key at once)."""
    if typing.get_origin(hint) is typing.Literal:
        return {"enum": [str(a) for a in typing.get_args(hint)]}
    if hint is bool:
        return {"type": "boolean"}
    if hint is int:
        return {"type": "integer"}
    if hint is float:
        return {"type": "number"}
    if hint is str:
        return {"type": "string"}
    return {}


def _rrt() -> dict[str, Any]:
    """``[rrt]``: the fields of RRTParams and the seed."""
    import dataclasses

    from ltlcomm.reach import RRTParams

    hints = typing.get_type_hints(RRTParams)
    derived = {
        f.name: _field_schema(hints[f.name]) for f in dataclasses.fields(RRTParams) if f.init
    }
    return {
        "rrt": _table(
            derived
            | {
                "L_max": _POS_INT,
                "N_max": _POS_INT,
                "epsilon": {"type": "number", "exclusiveMinimum": 0},
                "sampling": {"enum": _choices("sampling")},
                "sample_radius": {
                    "oneOf": [
                        {"type": "number", "exclusiveMinimum": 0},
                        {
                            "type": "array",
                            "items": {"type": "number", "exclusiveMinimum": 0},
                            "minItems": 1,
                        },
                    ]
                },
                "sets": {"enum": _choices("sets")},
                "goal_bias": {"type": "number", "minimum": 0, "exclusiveMaximum": 1},
                "max_sample_tries": _POS_INT,
                "stop_when_found": {"type": "boolean"},
                "lp_tol": {"type": "number", "minimum": 0, "exclusiveMaximum": 1},
                "seed": _NONNEG_INT,
            }
        ),
    }


def _run() -> dict[str, Any]:
    """``[abstraction]``, ``[executor]``, ``[specification]``, ``[simulation]``."""
    return {
        "abstraction": _table({"transitions": {"enum": list(TRANSITIONS)}}),
        "executor": _table({"jobs": _POS_INT, "scheduler": {"type": "string"}}),
        "specification": _table(
            {
                "formula": {"type": "string"},
                "rho_bar": {"type": "number", "exclusiveMinimum": 0, "maximum": 1},
                "objective": {"enum": list(OBJECTIVES)},
            }
        ),
        "simulation": _table(
            {
                "periods": _POS_INT,
                "disturbance": {"enum": list(DISTURBANCES)},
                "runs": _POS_INT,
                "seed": _NONNEG_INT,
            }
        ),
    }


def problem_schema() -> dict[str, Any]:
    """Return the JSON Schema (draft 2020-12) of the problem-file format.

    The schema checks the structure (sections, keys, types, enumerations); the checks
    that relate sections to each other (dimensions, region names, stability of the gain)
    are done by :meth:`Problem.from_dict`. ``docs/problem-schema.json`` is this schema,
    written by :func:`schema_json`.

    Examples
    --------
    >>> s = problem_schema()
    >>> s["required"]
    ['system', 'disturbance', 'constraints', 'regions', 'initial', 'gain']
    """
    properties = {**_header(), **_plant(), **_map(), **_gain(), **_rrt(), **_run()}
    schema = {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "$id": "https://ltlcomm.invalid/problem-schema.json",
        "title": "ltlcomm problem file",
        "description": "Generated by ltlcomm.problem.schema_json(); do not edit by hand.",
        "type": "object",
        "additionalProperties": False,
        "required": ["system", "disturbance", "constraints", "regions", "initial", "gain"],
        "properties": properties,
        "$defs": {
            "vector": _vec(),
            "matrix": _mat(),
            "set": _set_schema("a set: lo/hi, radius (center), vertices, or A/b"),
        },
    }
    return copy.deepcopy(schema)  # the module's building blocks stay untouched


def schema_json() -> str:
    """The schema as the text of ``docs/problem-schema.json`` (stable formatting)."""
    return json.dumps(problem_schema(), indent=2) + "\n"
