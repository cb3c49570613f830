"""JSON Schemas (draft 2020-12) of the files a run writes: ``ts.json``, ``build.json``,
``plan.json``, ``simulation.json`` and ``manifest.json``.

``docs/schemas/<name>.schema.json`` are these schemas, written by
``python -m ltlcomm.schemas docs/schemas``; a test checks that they are current and that
every file a run writes validates. ``docs/outputs.md`` explains each file with an example.

Examples
--------
>>> sorted(output_schemas())
['build', 'manifest', 'plan', 'simulation', 'ts']
>>> output_schemas()["ts"]["properties"]["format"]
{'const': 'ltlcomm.transition-system'}
>>> [alt["properties"]["found"] for alt in output_schemas()["plan"]["oneOf"]]
[{'const': True}, {'const': False}]
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

__all__ = ["output_schemas", "schema_text", "write_schemas"]

_ID = "https://ltlcomm.invalid/schemas/"

Schema = dict[str, Any]

RATE: Schema = {
    "type": "string",
    "pattern": r"^-?[0-9]+/[0-9]+$",
    "description": 'an exact fraction "p/q"',
}
OPT_RATE: Schema = {"anyOf": [RATE, {"type": "null"}]}
STATE: Schema = {"type": ["string", "integer"], "description": "a state of T (a region name)"}
NAT: Schema = {"type": "integer", "minimum": 0}
POS: Schema = {"type": "integer", "minimum": 1}
NUMBER: Schema = {"type": "number"}
MATRIX: Schema = {"type": "array", "items": {"type": "array", "items": NUMBER}}


def _obj(props: dict[str, Schema], required: list[str] | None = None, **extra: Any) -> Schema:
    return {
        "type": "object",
        "properties": props,
        "required": list(props) if required is None else required,
        **extra,
    }


def _doc(name: str, title: str, description: str, body: Schema) -> Schema:
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "$id": f"{_ID}{name}.schema.json",
        "title": title,
        "description": description,
        **body,
    }


def _ts() -> Schema:
    edge = _obj(
        {
            "src": STATE,
            "dst": STATE,
            "w1": {**NAT, "description": "communications M of the transition (w1 <= w2)"},
            "w2": {**POS, "description": "time steps k_M of the transition"},
            "payload": {
                "type": ["object", "null"],
                "description": "the certified trajectory behind the edge (reach layer's "
                "Trajectory.to_dict: comm_times, nominal states and inputs, gain, sets)",
            },
        },
        ["src", "dst", "w1", "w2"],
        additionalProperties=False,
    )
    return _doc(
        "ts",
        "ltlcomm transition system T (ts.json)",
        "The weighted transition system T of Section 4: states are regions, an edge is a "
        "certified transition with w1 communications over w2 time steps.",
        _obj(
            {
                "format": {"const": "ltlcomm.transition-system"},
                "version": {"const": 1},
                "initial": STATE,
                "allow_self_loops": {"type": "boolean"},
                "states": {
                    "type": "array",
                    "minItems": 1,
                    "items": _obj(
                        {"name": STATE, "label": {"type": "array", "items": {"type": "string"}}},
                        additionalProperties=False,
                    ),
                },
                "edges": {"type": "array", "items": edge},
            },
            ["format", "version", "initial", "states", "edges"],
        ),
    )


def _build() -> Schema:
    pair = _obj(
        {
            "source": {"type": "string"},
            "target": {"type": "string"},
            "seed": NAT,
            "found": {"type": "boolean"},
            "communications": {"type": ["integer", "null"], "minimum": 0},
            "steps": {"type": ["integer", "null"], "minimum": 1},
            "stats": {
                "type": "object",
                "description": "the RRT's counters: iterations, nodes, rejections by reason, "
                "candidates, LPs, seconds",
            },
            "seconds": {"type": "number", "minimum": 0},
            "from_checkpoint": {"type": "boolean"},
        },
        ["source", "target", "seed", "found", "communications", "steps", "seconds"],
    )
    return _doc(
        "build",
        "ltlcomm build report (build.json)",
        "How T was built: Algorithm 1 on every ordered pair of regions, with seeds, "
        "weights, tree sizes and times; the fingerprint that checkpoints (and `ltlcomm "
        "simulate`) check against the problem.",
        _obj(
            {
                "seconds": {"type": "number", "minimum": 0},
                "seed": NAT,
                "fingerprint": {"type": "string"},
                "warnings": {"type": "array", "items": {"type": "string"}},
                "pairs": {"type": "array", "items": pair},
            }
        ),
    )


def _plan() -> Schema:
    edge = _obj({"src": STATE, "dst": STATE, "w1": NAT, "w2": POS}, additionalProperties=False)
    pstate = {"type": "array", "prefixItems": [STATE, NAT], "minItems": 2, "maxItems": 2}
    labels = {"type": "array", "items": {"type": "array", "items": {"type": "string"}}}
    head: dict[str, Schema] = {
        "format": {"const": "ltlcomm.plan"},
        "version": {"const": 1},
        "formula": {"type": ["string", "null"]},
        "rho_bar": OPT_RATE,
    }
    found = _obj(
        {
            **head,
            "found": {"const": True},
            "objective": {"enum": ["rate", "time"]},
            "prefix": {"type": "array", "items": STATE},
            "cycle": {"type": "array", "items": STATE, "minItems": 1},
            "prefix_edges": {"type": "array", "items": edge},
            "cycle_edges": {"type": "array", "items": edge, "minItems": 1},
            "rate": RATE,
            "infimum": RATE,
            "attained": {"type": "boolean"},
            "repetitions": NAT,
            "prefix_steps": NAT,
            "prefix_communications": NAT,
            "cycle_steps": POS,
            "cycle_communications": NAT,
            "product_prefix": {"type": "array", "items": pstate},
            "product_cycle": {"type": "array", "items": pstate},
            "prefix_labels": labels,
            "cycle_labels": labels,
        },
        [
            "format",
            "version",
            "found",
            "objective",
            "prefix",
            "cycle",
            "prefix_edges",
            "cycle_edges",
            "rate",
            "infimum",
            "attained",
            "repetitions",
        ],
        additionalProperties=False,
    )
    missing = _obj(
        {
            **head,
            "found": {"const": False},
            "kind": {"enum": ["no-accepting-run", "rate-too-high", "suffix-too-long"]},
            "reason": {"type": "string"},
            "best_rate": OPT_RATE,
            "attained": {"type": ["boolean", "null"]},
        },
        ["format", "version", "found", "kind", "reason"],
        additionalProperties=False,
    )
    return _doc(
        "plan",
        "ltlcomm plan (plan.json)",
        "A plan prefix . cycle^omega of T with its exact rate (all cycle edges, the closing "
        "one included), or why there is none. Written by `ltlcomm plan --json` and "
        "`ltlcomm run`, read by `ltlcomm simulate`.",
        {"oneOf": [found, missing]},
    )


def _simulation() -> Schema:
    violation = _obj({"k": NAT, "kind": {"type": "string"}, "detail": {"type": "string"}})
    run = _obj(
        {
            "trace": {"type": "array", "items": {"type": "string"}},
            "lasso": {
                "anyOf": [
                    _obj(
                        {
                            "prefix": {"type": "array", "items": {"type": "string"}},
                            "cycle": {"type": "array", "items": {"type": "string"}},
                        }
                    ),
                    {"type": "null"},
                ]
            },
            "satisfied": {"type": ["boolean", "null"]},
            "follows_plan": {"type": "boolean"},
            "measured_rate": OPT_RATE,
            "plan_rate": OPT_RATE,
            "steps": NAT,
            "periods": NAT,
            "communications": NAT,
            "violations": {"type": "array", "items": violation},
            "mean_compute_time_s": {"type": ["number", "null"]},
            "median_compute_time_s": {"type": ["number", "null"]},
            "disturbance": {"type": "string"},
            "seed": {"type": ["integer", "null"]},
            "states": {**MATRIX, "description": "--save-states: x_0 .. x_steps"},
            "inputs": {**MATRIX, "description": "--save-states: u_0 .. u_{steps-1}"},
            "comm_times": {
                "type": "array",
                "items": NAT,
                "description": "--save-states: the steps at which the plant communicated",
            },
        },
        [
            "trace",
            "satisfied",
            "follows_plan",
            "measured_rate",
            "plan_rate",
            "steps",
            "periods",
            "communications",
            "violations",
        ],
    )
    return _doc(
        "simulation",
        "ltlcomm closed-loop simulation (simulation.json)",
        "Runs of Algorithm 2 from x0: per run the trace of regions, whether it satisfies the "
        "formula, the rate measured over whole suffix periods, violations of (C.1)-(C.3), "
        "free space and initial sets (Theorem 1 says none), and optionally the states.",
        _obj(
            {
                "format": {"const": "ltlcomm.simulation"},
                "version": {"const": 1},
                "x0": {"type": "array", "items": NUMBER},
                "rho_bar": {"type": ["number", "null"]},
                "runs": {"type": "array", "items": run},
                "violations": NAT,
                "satisfied": NAT,
                "mean_compute_time_s": {"type": ["number", "null"]},
                "median_compute_time_s": {"type": ["number", "null"]},
            }
        ),
    )


def _manifest() -> Schema:
    entry = _obj(
        {
            "name": {"type": "string"},
            "bytes": NAT,
            "sha256": {"type": "string", "pattern": "^[0-9a-f]{64}$"},
        },
        additionalProperties=False,
    )
    return _doc(
        "manifest",
        "ltlcomm run manifest (manifest.json)",
        "Written last by `ltlcomm run`: every file of the run with its size and sha256.",
        _obj(
            {
                "format": {"const": "ltlcomm.run-manifest"},
                "version": {"const": 1},
                "ltlcomm": {"type": "string"},
                "problem": {"type": ["string", "null"]},
                "files": {"type": "array", "items": entry},
            }
        ),
    )


def output_schemas() -> dict[str, Schema]:
    """The schema of each output file, by short name (``ts``, ``plan`` ...)."""
    return {
        "ts": _ts(),
        "build": _build(),
        "plan": _plan(),
        "simulation": _simulation(),
        "manifest": _manifest(),
    }


def schema_text(name: str) -> str:
    """The text of ``docs/schemas/<name>.schema.json`` (stable formatting)."""
    return json.dumps(output_schemas()[name], indent=2) + "\n"


def write_schemas(directory: str | Path) -> list[Path]:
    """Write every schema as ``<name>.schema.json`` into ``directory``."""
    out = Path(directory)
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for name in output_schemas():
        path = out / f"{name}.schema.json"
        path.write_text(schema_text(name))
        paths.append(path)
    return paths


if __name__ == "__main__":  # pragma: no cover
    for p in write_schemas(sys.argv[1] if len(sys.argv) > 1 else "docs/schemas"):
        print(p)
