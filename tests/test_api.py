"""The top-level API: every lazily exported name resolves to the object its module defines."""

from __future__ import annotations

import importlib

import pytest

import ltlcomm as lc


@pytest.mark.parametrize("name", sorted(lc._EXPORTS))
def test_export_resolves_to_its_module(name):
    module = importlib.import_module(lc._EXPORTS[name])
    assert getattr(lc, name) is getattr(module, name)
    assert name in dir(lc) and name in lc.__all__


def test_design_names_exist():
    # The stable public names of the API that the tutorials and users rely on.
    for name in (
        "parse",
        "holds",
        "translate",
        "TransitionSystem",
        "synthesize",
        "HPolytope",
        "VPolytope",
        "box",
        "LinearSystem",
        "Problem",
        "run",
    ):
        assert callable(getattr(lc, name)), name
    assert callable(lc.graphs.min_cycle_ratio)
    assert callable(lc.omega.read_hoa)


def test_unknown_name_is_an_attribute_error():
    with pytest.raises(AttributeError, match="no attribute 'no_such_name'"):
        lc.no_such_name  # noqa: B018


def test_errors_derive_from_builtins():
    assert issubclass(lc.LtlSyntaxError, ValueError)
    assert issubclass(lc.BackendUnavailable, RuntimeError)
    assert issubclass(lc.BackendTimeout, TimeoutError)
    assert issubclass(lc.GeometryError, ValueError)
    assert all(
        issubclass(getattr(lc, n), lc.LtlcommError)
        for n, m in lc._EXPORTS.items()
        if m == "ltlcomm.errors"
    )
