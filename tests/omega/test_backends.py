"""Backend plumbing: stand-in tools for ltl2tgba/ltl2ba, errors, timeouts, the CLI."""

from __future__ import annotations

import pytest

from ltlcomm.cli import main
from ltlcomm.errors import AutomatonFormatError, BackendError, BackendTimeout
from ltlcomm.omega import available_backends, read_hoa, translate


def test_stand_ins_are_found_and_replayed(stand_in_tools, recorded_index):
    assert {"ltl2tgba", "ltl2ba"} <= set(available_backends())
    a = translate("G(p1 -> F p2)", "ltl2tgba")
    b = translate("G(p1 -> F p2)", "ltl2ba")
    for aut in (a, b):
        assert aut.atoms == ("p1", "p2")
        assert aut.accepts([], [{"p1"}, {"p2"}]) and not aut.accepts([{"p1"}], [set()])


def test_stand_in_garbage_and_timeouts(stand_in_tools):
    stand_in_tools("garbage")
    with pytest.raises(AutomatonFormatError, match="backend 'ltl2tgba' printed text"):
        translate("G(p1 -> F p2)", "ltl2tgba")
    with pytest.raises(AutomatonFormatError, match="backend 'ltl2ba' printed text"):
        translate("G(p1 -> F p2)", "ltl2ba")
    stand_in_tools("--sleep")
    with pytest.raises(BackendTimeout, match=r"ran longer than 0\.5 s"):
        translate("G(p1 -> F p2)", "ltl2ba", timeout=0.5)


def test_stand_in_unknown_formula_is_a_backend_error(stand_in_tools):
    with pytest.raises(BackendError, match="exited with status 3"):
        translate("p1 U (p2 U (p3 U p1))", "ltl2tgba")


def test_exclusive_translation_of_a_tool_output(stand_in_tools):
    aut = translate("G(p1 -> F p2)", "ltl2tgba", exclusive=True)
    assert aut.metadata["exclusive"] is True
    for e in aut.edges:  # exclusive form: one negative cube, or positive single atoms
        cubes = e.guard.cubes
        assert (len(cubes) == 1 and cubes[0][0] == 0) or all(
            n == 0 and p.bit_count() == 1 for p, n in cubes
        )
    assert aut.accepts([], [{"p1"}, {"p2"}]) and not aut.accepts([{"p1"}], [set()])


def test_cli_translate(capsys):
    assert main(["translate", "G F p & F q", "--backend", "tableau"]) == 0
    out = capsys.readouterr().out
    aut = read_hoa(out)
    assert aut.accepts([{"q"}], [{"p"}])
    assert main(["translate", "G F p", "--backend", "tableau", "--format", "text"]) == 0
    assert "Büchi automaton: 2 states" in capsys.readouterr().out
    assert main(["translate", "G F p", "--backend", "tableau", "--format", "dot"]) == 0
    assert capsys.readouterr().out.startswith('digraph "automaton"')
    assert main(["translate", "G X p"]) == 2
    assert "X (next) is not allowed" in capsys.readouterr().err


def test_spot_missing_raises_backend_unavailable(monkeypatch):
    import sys

    from ltlcomm.errors import BackendUnavailable
    from ltlcomm.omega.backends import spot_available

    monkeypatch.setitem(sys.modules, "spot", None)  # makes `import spot` fail
    assert not spot_available()
    with pytest.raises(BackendUnavailable, match=r"pip install 'ltlcomm\[spot\]'"):
        translate("G F p", "spot")
    assert translate("G F p", "auto").metadata["backend"] == "tableau"
