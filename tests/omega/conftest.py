"""Shared fixtures of the omega tests: formula corpora, random automata, stand-in tools."""

from __future__ import annotations

import json
import os
import random
import stat
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import strategies as st

from ltlcomm.logic import random_formula
from ltlcomm.omega import BuchiAutomaton, Edge, GeneralizedBuchiAutomaton, Guard
from ltlcomm.omega.generate import random_automaton

ROOT = Path(__file__).resolve().parents[2]
AUTOMATA = ROOT / "automata"
PAPER = "(F p1 & F p2 & F p3 & F p4) & ((G F p1 & G F p2) | (G F p1 & G F p2 & G F p3))"

CLASSIC = [
    PAPER,
    *(" & ".join(f"G F p{i}" for i in range(1, k + 1)) for k in range(1, 9)),
    "p1 U p2",
    "p1 U (p2 U p3)",
    "p1 U (p2 U (p3 U p4))",
    "((p1 U p2) U p3) U p4",
    "F G p1",
    "F G p1 | G F p2",
    "F G p1 & G F p2",
    "G F p1 -> G F p2",
    "F G p1 & F G p2 | G F p3",
    "G(p1 -> F p2)",
    "G(p1 -> F p2) & G(p3 -> F p4)",
    "G(p1 -> (p2 U p3))",
    "G(p1 -> F p2) & G F p3",
]


def random_corpus(count: int, seed: int, max_size: int = 15) -> list[tuple[object, list[str]]]:
    rng = np.random.default_rng(seed)
    out = []
    for k in range(count):
        atoms = ["a", "b", "c", "d", "e"][: 3 + k % 3]
        out.append((random_formula(rng, 1 + k % max_size, atoms), atoms))
    return out


@pytest.fixture(scope="session")
def corpus() -> list[tuple[object, list[str]]]:
    """500 random next-free formulas, sizes 1..15 (cycling), 3-5 atoms."""
    return random_corpus(500, seed=20240)


@pytest.fixture(scope="session")
def small_corpus() -> list[tuple[object, list[str]]]:
    """120 random formulas of size up to 10, for the slower command-line backends."""
    return random_corpus(120, seed=777, max_size=10)


@pytest.fixture(scope="session")
def classic() -> list[str]:
    return list(CLASSIC)


@pytest.fixture(scope="session")
def automaton_strategy():
    """A function building a hypothesis strategy of small random Büchi automata."""

    def build(max_states: int = 4, atoms: tuple[str, ...] = ("a", "b"), generalized=False):
        n_atoms = len(atoms)

        @st.composite
        def strat(draw):
            n = draw(st.integers(1, max_states))
            cube = st.tuples(st.integers(0, (1 << n_atoms) - 1), st.integers(0, (1 << n_atoms) - 1))
            guard = st.lists(cube, min_size=1, max_size=2).map(lambda cs: Guard(tuple(cs), atoms))
            edges = draw(
                st.lists(
                    st.builds(Edge, st.integers(0, n - 1), guard, st.integers(0, n - 1)),
                    max_size=3 * n,
                )
            )
            initial = draw(st.sets(st.integers(0, n - 1), min_size=1, max_size=2))
            if generalized:
                k = draw(st.integers(0, 2))
                marks = [
                    draw(st.sets(st.integers(0, k - 1), max_size=k)) if k else set() for _ in edges
                ]
                return GeneralizedBuchiAutomaton(
                    num_states=n,
                    initial=initial,
                    edges=edges,
                    marks=marks,
                    num_sets=k,
                    atoms=atoms,
                )
            accepting = draw(st.sets(st.integers(0, n - 1), max_size=n))
            return BuchiAutomaton(
                num_states=n, initial=initial, edges=edges, accepting=accepting, atoms=atoms
            )

        return strat()

    return build


@pytest.fixture(scope="session")
def word_strategy():
    """A function building a strategy of lasso words over the given atoms."""

    def build(atoms, max_prefix: int = 3, max_cycle: int = 3):
        letter = (
            st.sets(st.sampled_from(list(atoms))).map(frozenset) if atoms else st.just(frozenset())
        )
        return st.tuples(
            st.lists(letter, max_size=max_prefix).map(tuple),
            st.lists(letter, min_size=1, max_size=max_cycle).map(tuple),
        )

    return build


_STAND_IN = """#!{python}
# Stand-in for {tool}: replays the outputs recorded in automata/recorded/{tool}/.
import json, sys, time
args = sys.argv[1:]
here = {folder!r}
if "--sleep" in open(here + "/mode").read():
    time.sleep(30)
mode = open(here + "/mode").read().strip()
if mode == "garbage":
    print("this is not an automaton")
    sys.exit(0)
formula = args[args.index("-f") + 1]
index = json.load(open({index!r}))
if formula not in index:
    print("{tool} stand-in: no recorded output for " + formula, file=sys.stderr)
    sys.exit(3)
sys.stdout.write(open({recorded!r} + "/" + index[formula]).read())
"""


@pytest.fixture
def stand_in_tools(tmp_path, monkeypatch):
    """Put stand-in ``ltl2tgba`` and ``ltl2ba`` executables first on PATH.

    Returns a function ``set_mode(text)``: "replay" (default), "garbage" (print junk),
    "--sleep" (hang, for timeouts).
    """
    bindir = tmp_path / "bin"
    bindir.mkdir()
    for tool in ("ltl2tgba", "ltl2ba"):
        rec = AUTOMATA / "recorded" / tool
        folder = bindir / f"{tool}.d"
        folder.mkdir()
        (folder / "mode").write_text("replay")
        script = bindir / tool
        script.write_text(
            _STAND_IN.format(
                python=sys.executable,
                tool=tool,
                folder=str(folder),
                index=str(rec / "index.json"),
                recorded=str(rec),
            )
        )
        script.chmod(script.stat().st_mode | stat.S_IXUSR)
    monkeypatch.setenv("PATH", f"{bindir}{os.pathsep}{os.environ.get('PATH', '')}")

    def set_mode(mode: str) -> None:
        for tool in ("ltl2tgba", "ltl2ba"):
            (bindir / f"{tool}.d" / "mode").write_text(mode)

    return set_mode


@pytest.fixture(scope="session")
def recorded_formulas() -> list[str]:
    return (AUTOMATA / "recorded" / "formulas.txt").read_text().split("\n")[:-1]


@pytest.fixture(scope="session")
def recorded_index() -> dict[str, dict[str, str]]:
    return {
        tool: json.loads((AUTOMATA / "recorded" / tool / "index.json").read_text())
        for tool in ("ltl2tgba", "ltl2ba")
    }


def random_hoa_text(rng: random.Random, n: int, k: int, *, trans: bool = False, sets: int = 1):
    """HOA text of :func:`ltlcomm.omega.generate.random_automaton` with ``n`` states, ``k``
    atoms (``a``, ``b``), 1 start state (2 in a quarter of the cases), 2 edges per state
    on average, Büchi (``sets=1``) or generalized Büchi marks on states or (with ``trans``)
    on edges; ``rng`` seeds it."""
    return random_automaton(
        n,
        k,
        density=2.0 / n,
        acceptance="edges" if trans else "states",
        sets=sets,
        initial=min(n, rng.choice([1, 1, 1, 2])),
        seed=rng.getrandbits(64),
    ).to_hoa()


@pytest.fixture(scope="session")
def random_hoa():
    """``random_hoa(rng, n, k, trans=False, sets=1)``: random HOA text (see
    :func:`random_hoa_text`), for tests against Spot."""
    return random_hoa_text


def _with_and_without(module, name, off, run):
    """``run()`` twice: with ``module.name`` spied on, then replaced by ``off``; the two
    results and the answers the spied function gave (first call first)."""
    answers: list[object] = []
    original = getattr(module, name)

    def spy(*args):
        answers.append(original(*args))
        return answers[-1]

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(module, name, spy)
        fast = run()
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(module, name, off)
        slow = run()
    return fast, slow, answers


@pytest.fixture(scope="session")
def with_and_without():
    """``with_and_without(module, name, off, run)``: a shortcut's result and the result
    without it (see :func:`_with_and_without`), for tests that it changes nothing."""
    return _with_and_without


@pytest.fixture(scope="session")
def shortcut_corpus() -> list[BuchiAutomaton | GeneralizedBuchiAutomaton]:
    """326 automata on which the reductions' shortcuts can fire and fail: the tableau's
    generalized automata of 120 random formulas and of Q(1..3), their degeneralizations,
    and 80 random automata (two initial states, parallel edges, false guards)."""
    from ltlcomm.omega.degeneralize import degeneralize
    from ltlcomm.omega.tableau import tableau
    from ltlcomm.omega.trim import trim

    rng = np.random.default_rng(8)
    formulas = [random_formula(rng, 1 + k % 14, ("a", "b", "c")) for k in range(120)]
    formulas += [" & ".join(f"(F p{i} | G p{i + 1})" for i in range(1, k + 1)) for k in (1, 2, 3)]
    out: list[BuchiAutomaton | GeneralizedBuchiAutomaton] = []
    for f in formulas:
        gba = trim(tableau(f))
        out += [gba, degeneralize(gba)]
    for seed in range(80):
        acceptance = ("states", "edges")[seed % 2]
        out.append(
            random_automaton(
                2 + seed % 6,
                1 + seed % 3,
                density=(0.1, 0.25, 0.5)[seed % 3],
                acceptance=acceptance,
                sets=1 + seed % 2 if acceptance == "edges" else 1,
                initial=1 + seed % 2,
                seed=seed,
            )
        )
    return out


@pytest.fixture(scope="session")
def one_state_corpus() -> list[BuchiAutomaton | GeneralizedBuchiAutomaton]:
    """One-state automata on which the one-state paths of the reductions can fire:
    the tableau's generalized automata of formulas and their degeneralizations, when of
    one state, and random one-state automata (generalized ones with up to three
    sets, parallel edges, overlapping guards, false guards)."""
    from ltlcomm.omega.degeneralize import degeneralize
    from ltlcomm.omega.generate import random_automaton
    from ltlcomm.omega.tableau import tableau

    out: list[BuchiAutomaton | GeneralizedBuchiAutomaton] = []
    for f in (
        "G a",
        "G(a & b)",
        "G F a",
        "G F a & G F b",
        "G F(a | b) & G F c",
        "G(a | F b)",
        "G F a | G F b",
        "G(a -> F b) & G F c",
        "true",
    ):
        gba = tableau(f)
        out += [a for a in (gba, degeneralize(gba)) if a.num_states == 1]
    rng = np.random.default_rng(12)
    for k in range(150):
        acceptance = ("states", "edges")[k % 3 != 0]
        out.append(
            random_automaton(
                1,
                1 + k % 3,
                density=float(rng.uniform(1.0, 6.0)),
                acceptance=acceptance,
                sets=1 + k % 3 if acceptance == "edges" else 1,
                marks=0.6,
                seed=rng,
            )
        )
    return out
