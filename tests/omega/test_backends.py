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


# --- Spot as a dependency: its answers are checked, not trusted ---------------------------

needs_spot = pytest.mark.skipif(
    not __import__("ltlcomm.omega.backends").omega.backends.spot_available(),
    reason="Spot's Python bindings absent",
)

SPOT_BA_SIMUL_REGRESSION = "!p1 & ((F p3 R F !p1) W p2)"


@needs_spot
def test_spot_backend_keeps_the_words_spot_213_high_ba_simul_loses():
    # Spot 2.13's state-based "high" translation (with its ba-simul step) rejects
    # cycle{!p1 & !p2 & !p3}; the word satisfies the formula (p2 never holds, so the
    # W's left side must hold forever: F p3 R F !p1 holds as F !p1 holds at every step).
    from ltlcomm.logic import holds, parse_word

    prefix, cycle = parse_word("cycle{!p1 & !p2 & !p3}", atoms=("p1", "p2", "p3"))
    assert holds(SPOT_BA_SIMUL_REGRESSION, prefix, cycle)
    for backend in ("spot", "auto", "tableau"):
        aut = translate(SPOT_BA_SIMUL_REGRESSION, backend)
        assert aut.accepts(prefix, cycle), backend
        assert not aut.accepts([], [{"p1"}])  # !p1 at the start is required
    exc = translate(SPOT_BA_SIMUL_REGRESSION, "spot", exclusive=True)
    assert exc.accepts([], [set()])


def lassos_through_accepting_states(aut):
    """One lasso word per reachable accepting state on a cycle: the shortest path to it,
    then the shortest cycle back to it (letters picked from the guards)."""
    from collections import deque

    from ltlcomm.omega import mask_letter

    def bfs(sources):
        parent = {q: None for q in sources}
        queue = deque(sources)
        while queue:
            q = queue.popleft()
            for e in aut.out_edges(q):
                if e.dst not in parent and e.guard.cubes:
                    parent[e.dst] = (q, e.guard.pick())
                    queue.append(e.dst)
        return parent

    def path(parent, q):
        out = []
        while parent[q] is not None:
            q, m = parent[q]
            out.append(mask_letter(m, aut.atoms))
        return out[::-1]

    to = bfs(sorted(aut.initial))
    for q in sorted(aut.accepting):
        if q not in to:
            continue
        starts = [(e.dst, e.guard.pick()) for e in aut.out_edges(q) if e.guard.cubes]
        for first, m in starts:
            back = bfs([first])
            if q in back:
                yield path(to, q), [mask_letter(m, aut.atoms), *path(back, q)]
                break


def _spot_and_tableau_agree(f) -> bool:
    """Cross-check Spot's and the tableau's automata of ``f`` (see the comments); True
    when the exact inclusion check ran (the complement of Spot's automaton was within
    the complement's limits)."""
    from ltlcomm.errors import NotSupportedError
    from ltlcomm.logic import Not, holds
    from ltlcomm.omega import intersection
    from ltlcomm.omega.inclusion import difference_word

    spot_aut, tab = translate(f, "spot"), translate(f, "tableau", timeout=20.0)
    autos = {("spot", f): spot_aut, ("tableau", f): tab}
    autos[("spot", Not(f))] = translate(Not(f), "spot")
    autos[("tableau", Not(f))] = translate(Not(f), "tableau", timeout=20.0)
    for t1, t2 in (("spot", "tableau"), ("tableau", "spot")):
        both = intersection(autos[(t1, f)], autos[(t2, Not(f))])
        assert both.is_empty(), (
            f"{t1}({f}) and {t2}(!({f})) share the word {both.accepting_lasso()}"
        )
    # products with the negation cannot see words that Spot(f) *misses* when Spot(!f)
    # is right; the accepting lassos of each automaton must satisfy f and be accepted by
    # the other
    for a, b in ((tab, spot_aut), (spot_aut, tab)):
        for u, v in lassos_through_accepting_states(a):
            assert holds(f, u, v) and b.accepts(u, v), (f, u, v)
    # and exactly: no word of the tableau's automaton is missing from Spot's
    try:
        lost = difference_word(tab, spot_aut)
    except NotSupportedError:  # the complement of a large automaton
        return False
    assert lost is None, f"spot({f}) misses the word {lost}"
    return True


@needs_spot
def test_cross_check_catches_the_213_bug():
    # the same check on Spot 2.13's default high-level state-based automaton fails on
    # the regression formula: the tableau's automaton has a word that it misses
    import spot

    from ltlcomm.logic import holds
    from ltlcomm.omega.hoa import read_hoa
    from ltlcomm.omega.inclusion import difference_word

    f = SPOT_BA_SIMUL_REGRESSION
    default = read_hoa(spot.translate(f, "Buchi", "state-based", "small", "high").to_str("hoa"))
    if spot.version() != "2.13":  # the bug is Spot 2.13's; later versions may fix it
        return
    lost = difference_word(translate(f, "tableau"), default)
    assert lost is not None
    assert holds(f, *lost) and not default.accepts(*lost)


@needs_spot
def test_spot_cross_checked_against_the_tableau_on_random_formulas():
    # larger formulas than the corpus (size 10-30, 4-6 atoms): both products
    # Spot(f) x tableau(!f) and tableau(f) x Spot(!f) are empty, each automaton's
    # accepting lassos are accepted by the other and satisfy f, the tableau's language is
    # included in Spot's (where the complement is within its limits), and Spot agrees
    # with holds on random words. The tableau's DNF expansion is exponential on some random
    # formulas with nested xor/<-> (Spot is not): a formula on which it runs past 20 s is
    # not cross-checked, at most 2 of the 24 (they are named on failure).
    import numpy as np

    from ltlcomm.errors import BackendTimeout
    from ltlcomm.logic import holds, random_formula, random_word

    rng = np.random.default_rng(1513)
    skipped = []
    exact = 0
    for k in range(24):
        atoms = ["a", "b", "c", "d", "e", "f"][: 4 + k % 3]
        f = random_formula(rng, 10 + (7 * k) % 21, atoms)
        try:
            exact += _spot_and_tableau_agree(f)
        except BackendTimeout:
            skipped.append(str(f))
        spot_aut = translate(f, "spot")
        for _ in range(10):
            u, v = random_word(rng, atoms, int(rng.integers(0, 4)), int(rng.integers(1, 4)))
            assert spot_aut.accepts(u, v) == holds(f, u, v), (f, u, v)
    assert len(skipped) <= 2, skipped
    assert exact >= 18, exact  # the exact inclusion check ran on most of them
