"""The JSON Schemas of the output files: current in docs/schemas/, and every file a run
writes validates (the run's own files are checked in tests/test_pipeline.py)."""

from __future__ import annotations

from fractions import Fraction
from pathlib import Path

import jsonschema
import pytest

from ltlcomm.schemas import output_schemas, schema_text
from ltlcomm.synthesis import NoPlan

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.parametrize("name", sorted(output_schemas()))
def test_schema_is_valid_and_file_is_current(name):
    jsonschema.Draft202012Validator.check_schema(output_schemas()[name])
    path = ROOT / "docs" / "schemas" / f"{name}.schema.json"
    assert path.read_text() == schema_text(name), (
        f"{path.relative_to(ROOT)} is stale: run `.venv/bin/python -m ltlcomm.schemas docs/schemas`"
    )


def test_no_plan_documents_validate_and_bad_ones_do_not():
    schema = output_schemas()["plan"]
    for no in (
        NoPlan("no-accepting-run", "no cycle through an accepting state"),
        NoPlan("rate-too-high", "above", best_rate=Fraction(1, 3), attained=False),
        NoPlan("suffix-too-long", "too long", rho_bar=Fraction(1, 10), formula="G F a"),
    ):
        jsonschema.validate(no.to_dict(), schema)
    bad = NoPlan("no-accepting-run", "x").to_dict() | {"found": True}
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(bad, schema)
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate({"format": "ltlcomm.plan", "version": 2}, schema)
