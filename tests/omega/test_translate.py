"""Correctness of every translator against the semantics of LTL (ltlcomm.logic.holds).

Oracles: (1) on random lasso words, ``aut.accepts(u, v) == holds(f, u, v)``; (2) without
words, ``T1(f) x T2(!f)`` is empty for pairs of translators, and every accepting lasso
found in ``T1(f)`` satisfies ``f``.
"""

from __future__ import annotations

import shutil

import numpy as np
import pytest

from ltlcomm.errors import BackendTimeout, BackendUnavailable
from ltlcomm.logic import Not, holds, parse, random_word
from ltlcomm.omega import intersection, restrict_exclusive, translate
from ltlcomm.omega.backends import spot_available

WORDS = 50

# classic formulas on which spin -f needs more than 3 s here (measured)
SPIN_TOO_SLOW = {
    "(F p1 & F p2 & F p3 & F p4) & ((G F p1 & G F p2) | (G F p1 & G F p2 & G F p3))",
    *(" & ".join(f"G F p{i}" for i in range(1, k + 1)) for k in range(4, 9)),
}
LBT_TOO_BIG = {" & ".join(f"G F p{i}" for i in range(1, k + 1)) for k in range(6, 9)}

needs_spot = pytest.mark.skipif(not spot_available(), reason="Spot's Python bindings absent")


def needs_tool(name):
    return pytest.mark.skipif(shutil.which(name) is None, reason=f"{name} not on PATH")


def budget(backend, tool_seconds):
    # the short limits are for the command-line tools, exponential on some formulas; the
    # tableau (which honours timeout= too) gets a limit that only a hang would reach
    return 120.0 if backend in ("tableau", "spot") else tool_seconds


def exclusive_word(rng, atoms, n1, n2):
    def letter():
        k = int(rng.integers(0, len(atoms) + 1))
        return frozenset() if k == len(atoms) else frozenset({atoms[k]})

    return tuple(letter() for _ in range(n1)), tuple(letter() for _ in range(n2))


def check_words(aut, f, atoms, rng, words=WORDS, exclusive=False):
    for _ in range(words):
        n1, n2 = int(rng.integers(0, 4)), int(rng.integers(1, 4))
        u, v = (exclusive_word if exclusive else random_word)(rng, atoms, n1, n2)
        assert aut.accepts(u, v) == holds(f, u, v), (
            f"{aut.metadata.get('backend')} disagrees with holds on {f} for "
            f"prefix={[sorted(x) for x in u]} cycle={[sorted(x) for x in v]}"
        )


def test_tableau_on_random_formulas(corpus):
    rng = np.random.default_rng(1)
    for f, atoms in corpus:
        check_words(translate(f, "tableau"), f, atoms, rng)


def test_tableau_exclusive_on_random_formulas(corpus):
    rng = np.random.default_rng(2)
    for f, atoms in corpus[:250]:
        aut = translate(f, "tableau", exclusive=True)
        assert aut.metadata["exclusive"] is True
        check_words(aut, f, atoms, rng, exclusive=True)


@needs_spot
def test_spot_on_random_formulas(corpus):
    rng = np.random.default_rng(3)
    for f, atoms in corpus:
        check_words(translate(f, "spot"), f, atoms, rng)


@pytest.mark.parametrize(
    "tool",
    [pytest.param("spin", marks=needs_tool("spin")), pytest.param("lbt", marks=needs_tool("lbt"))],
)
def test_command_line_tools_on_random_formulas(small_corpus, tool):
    # spin and lbt are exponential on some formulas: a formula that times out is not
    # checked, and at most 5% may time out (the count is part of the assertion).
    rng = np.random.default_rng(4)
    timeouts = []
    for f, atoms in small_corpus:
        try:
            aut = translate(f, tool, timeout=2.0)
        except BackendTimeout:
            timeouts.append(str(f))
            continue
        assert aut.metadata["backend"] == tool
        check_words(aut, f, atoms, rng)
    assert len(timeouts) <= len(small_corpus) // 20, timeouts


@pytest.mark.parametrize(
    "backend",
    [
        "tableau",
        pytest.param("spot", marks=needs_spot),
        pytest.param("spin", marks=needs_tool("spin")),
        pytest.param("lbt", marks=needs_tool("lbt")),
    ],
)
def test_classic_families(classic, backend):
    rng = np.random.default_rng(5)
    timeouts = []
    for text in classic:
        if (backend == "spin" and text in SPIN_TOO_SLOW) or (
            backend == "lbt" and text in LBT_TOO_BIG
        ):
            # spin -f explodes on long conjunctions of G F (measured: G F p1 & ... & G F p4
            # takes 5 s, with p5 more than 20 s); lbt's generalized automata for 6-8
            # conjuncts degeneralize to 1153-2561 states (measured 6-25 s): not run
            continue
        f = parse(text)
        atoms = sorted(f.atoms)
        try:
            aut = translate(f, backend, timeout=budget(backend, 5.0))
            if backend in ("tableau", "spot"):
                exc = translate(f, backend, exclusive=True)
            else:  # what translate(..., exclusive=True) does with a tool's output
                exc = restrict_exclusive(aut)
        except BackendTimeout:
            timeouts.append(text)
            continue
        check_words(aut, f, atoms, rng)
        check_words(exc, f, atoms, rng, exclusive=True)
    assert not timeouts


def cross_check(f, t1, t2):
    a = translate(f, t1, timeout=budget(t1, 2.0))
    b = translate(Not(f), t2, timeout=budget(t2, 2.0))
    both = intersection(a, b)
    assert both.is_empty(), f"{t1}({f}) and {t2}(!({f})) share the word {both.accepting_lasso()}"
    lasso = a.accepting_lasso()
    if lasso is not None:
        assert holds(f, *lasso), f"{t1}({f}) accepts {lasso}, which violates the formula"
    else:
        assert translate(f, "tableau").is_empty()


@pytest.mark.parametrize(
    ("t1", "t2"),
    [
        ("tableau", "tableau"),
        pytest.param("tableau", "spot", marks=needs_spot),
        pytest.param("spot", "tableau", marks=needs_spot),
    ],
)
def test_cross_check_without_words(corpus, t1, t2):
    for f, _ in corpus[:200]:
        cross_check(f, t1, t2)


@pytest.mark.parametrize(
    ("t1", "t2"),
    [
        pytest.param("tableau", "spin", marks=needs_tool("spin")),
        pytest.param("spin", "tableau", marks=needs_tool("spin")),
        pytest.param("tableau", "lbt", marks=needs_tool("lbt")),
        pytest.param("lbt", "tableau", marks=needs_tool("lbt")),
    ],
)
def test_cross_check_with_command_line_tools(small_corpus, t1, t2):
    checked = 0
    for f, _ in small_corpus[:60]:
        try:
            cross_check(f, t1, t2)
            checked += 1
        except BackendTimeout:
            continue
    assert checked >= 55


def test_stand_in_ltl2tgba_and_ltl2ba(stand_in_tools, recorded_formulas):
    rng = np.random.default_rng(6)
    for text in recorded_formulas:
        f = parse(text)
        atoms = sorted(f.atoms)
        for tool in ("ltl2tgba", "ltl2ba"):
            aut = translate(f, tool)
            assert aut.metadata["backend"] == tool
            assert aut.atoms == tuple(atoms)
            check_words(aut, f, atoms, rng, words=20)


def test_unknown_and_missing_backends(monkeypatch):
    with pytest.raises(ValueError, match="unknown backend 'nope'"):
        translate("p", "nope")
    monkeypatch.setenv("PATH", "/nonexistent")
    with pytest.raises(BackendUnavailable, match="apt-get install spin"):
        translate("p", "spin")
    with pytest.raises(BackendUnavailable, match="ltl2ba"):
        translate("p", "ltl2ba")


def test_auto_uses_spot_when_importable():
    expected = "spot" if spot_available() else "tableau"
    assert translate("G F p", "auto").metadata["backend"] == expected


def test_paper_formula_hand_checked():
    # (F p1 & ... & F p4) & (G F p1 & G F p2 | G F p1 & G F p2 & G F p3): exclusive letters
    # must visit p3 and p4 once, and p1, p2 forever.
    aut = translate(
        "(F p1 & F p2 & F p3 & F p4) & ((G F p1 & G F p2) | (G F p1 & G F p2 & G F p3))",
        "tableau",
        exclusive=True,
    )
    p = {k: frozenset({k}) for k in ("p1", "p2", "p3", "p4")}
    assert aut.accepts([p["p3"], p["p4"]], [p["p1"], p["p2"]])
    assert not aut.accepts([p["p3"]], [p["p1"], p["p2"]])  # p4 never visited
    assert not aut.accepts([p["p3"], p["p4"], p["p2"]], [p["p1"]])  # p2 not forever
    assert aut.num_states <= 6
    prefix, cycle = aut.accepting_lasso()
    assert all(len(x) <= 1 for x in prefix + cycle)
    assert holds(aut.metadata["formula"], prefix, cycle)


def test_costly_gba_simulation_is_skipped(monkeypatch, small_corpus):
    # Above GBA_SIMULATION_LIMIT the generalized automaton goes to degeneralization
    # without its simulation round; the language is the same (holds on words), with and
    # without exclusive letters.
    import importlib

    from ltlcomm.omega.simulation import simulation_cost
    from ltlcomm.omega.tableau import tableau
    from ltlcomm.omega.trim import trim

    translate_module = importlib.import_module("ltlcomm.omega.translate")
    calls = []
    original = translate_module._reduce_trimmed  # the round of reduce, on trimmed input

    def recorded(aut, **kwargs):
        calls.append(type(aut).__name__)
        return original(aut, **kwargs)

    monkeypatch.setattr(translate_module, "_reduce_trimmed", recorded)
    r6 = " & ".join(f"(G F p{i} | F G p{i + 1})" for i in range(1, 7))
    assert simulation_cost(trim(tableau(r6))) > translate_module.GBA_SIMULATION_LIMIT
    translate_module.translate_tableau("G F p1 | F G p2")
    assert calls == ["GeneralizedBuchiAutomaton"]  # small: simulated
    monkeypatch.setattr(translate_module, "GBA_SIMULATION_LIMIT", -1)  # even empty ones
    calls.clear()
    rng = np.random.default_rng(5)
    for f, atoms in small_corpus:
        check_words(translate(f, "tableau"), f, atoms, rng)
        check_words(translate(f, "tableau", exclusive=True), f, atoms, rng, exclusive=True)
    assert calls == []  # every one skipped


def test_issue_random_formulas_reach_spots_counts():
    # two random formulas of bench/translate.py that were 2.5x and 1.4x Spot's states
    # (40 vs 16, 7 vs 5): syntactic implication (c W F c == F c) and the eventual class
    # of x R e make the first a R F c | G(...), implied operands leave the second
    cases = {
        "(e -> F b R f xor d) U F c U a R c W F c | G(G(c M b) xor G c xor (d M b <-> true))": 16,
        "F F G(G((d -> c M F c) & F((c & b) M d) M F(G(d | d) <-> a)) -> !c)": 5,
    }
    rng = np.random.default_rng(15)
    for f, states in cases.items():
        aut = translate(f, "tableau")
        assert aut.num_states <= states, (f, aut.num_states)
        check_words(aut, parse(f), sorted(parse(f).atoms), rng, words=200)
        if spot_available():
            other = translate(f"!({f})", "spot")
            assert intersection(aut, other).is_empty()
            assert intersection(translate(f, "spot"), translate(f"!({f})", "tableau")).is_empty()


def test_clear_caches_empties_every_cache_of_the_pipeline():
    # every functools cache of the omega modules (a new one must be added to
    # clear_caches), and the module-level tables of the simulation
    import importlib
    import pkgutil

    import ltlcomm.omega
    from ltlcomm.omega import clear_caches, letters

    translate("G(a -> F b) & (F G c | G F d)", "tableau", exclusive=True)
    translate("(a U b) & G(c -> F d) & F G e", "tableau")
    wrappers = []
    for info in pkgutil.iter_modules(ltlcomm.omega.__path__):
        mod = importlib.import_module(f"ltlcomm.omega.{info.name}")
        for name, obj in vars(mod).items():
            if hasattr(obj, "cache_info") and getattr(obj, "__module__", None) == mod.__name__:
                wrappers.append((f"{info.name}.{name}", obj))
    assert len(wrappers) >= 5
    assert any(obj.cache_info().currsize for _, obj in wrappers)
    clear_caches()
    assert [name for name, obj in wrappers if obj.cache_info().currsize] == []
    assert not letters._LETTER_CLASSES and not letters._LETTER_BITS


@pytest.mark.parametrize("exclusive", [False, True])
def test_one_round_of_reduce_is_all_its_rounds(exclusive, shortcut_corpus):
    # _reduce_trimmed runs one simulation round: the same automaton as rounds until one
    # changes nothing (the loop it replaces), on the automata of the shortcuts' corpus
    import importlib

    from ltlcomm.omega.hoa import to_hoa
    from ltlcomm.omega.simulation import reduce_simulation
    from ltlcomm.omega.trim import trim

    translate_module = importlib.import_module("ltlcomm.omega.translate")

    def rounds(aut, max_rounds):
        for _ in range(max_rounds):
            before = (aut.num_states, len(aut.edges))
            smaller = reduce_simulation(aut, exclusive=exclusive)
            if smaller is aut:
                break
            aut = trim(smaller)
            if (aut.num_states, len(aut.edges)) == before:
                break
        return aut

    changed = 0
    for k, aut in enumerate(shortcut_corpus):
        x = restrict_exclusive(aut) if exclusive else trim(aut)
        for max_rounds in (1, 4):
            got = translate_module._reduce_trimmed(
                x, exclusive=exclusive, max_rounds=max_rounds, budget=None
            )
            assert to_hoa(got) == to_hoa(rounds(x, max_rounds)), (k, max_rounds)
        changed += got is not x
    assert changed >= 60, changed  # 100 and 101 of 326
