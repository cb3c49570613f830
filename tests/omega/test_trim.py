from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from ltlcomm.omega import BuchiAutomaton, Edge, GeneralizedBuchiAutomaton, Guard, trim
from ltlcomm.omega.trim import useful_states


def test_hand_checked_trim():
    t = Guard.true(("p",))
    aut = BuchiAutomaton(
        num_states=5,
        initial={0},
        accepting={1, 4},
        atoms=("p",),
        edges=[
            Edge(0, t, 1),
            Edge(1, t, 1),
            Edge(0, t, 2),
            Edge(2, t, 3),
            Edge(3, t, 2),
            Edge(4, t, 4),
        ],
    )
    # 2, 3 cycle without acceptance (dead), 4 unreachable
    assert useful_states(aut) == {0, 1}
    small = trim(aut)
    assert small.num_states == 2 and small.accepting == {1} and small.initial == {0}


@settings(max_examples=100)
@given(data=st.data())
def test_trim_keeps_the_language(data, automaton_strategy, word_strategy):
    aut = data.draw(automaton_strategy(max_states=5, atoms=("a",)))
    small = trim(aut)
    for _ in range(5):
        u, v = data.draw(word_strategy(("a",)))
        assert small.accepts(u, v) == aut.accepts(u, v)
    assert small.is_empty() == aut.is_empty() == (small.num_states == 0)


def _started_at(aut, q):
    if isinstance(aut, BuchiAutomaton):
        return aut.replace(initial={q})
    return GeneralizedBuchiAutomaton(
        num_states=aut.num_states,
        initial={q},
        edges=aut.edges,
        marks=aut.marks,
        num_sets=aut.num_sets,
        atoms=aut.atoms,
    )


def test_useful_states_by_their_definition():
    # useful: reachable from an initial state (satisfiable edges) and with a nonempty
    # language from there (emptiness.is_empty from that state); Büchi and generalized
    # random automata, false guards and several initial states included
    import numpy as np

    from ltlcomm.omega.generate import random_automaton

    rng = np.random.default_rng(12)
    kept = dropped = 0
    for k in range(400):
        acceptance = ("states", "edges")[k % 2]
        states = int(rng.integers(2, 9))
        aut = random_automaton(
            states,
            2,
            density=float(rng.uniform(0.05, 0.5)),
            acceptance=acceptance,
            sets=k % 4 if acceptance == "edges" else 1,
            marks=float(rng.uniform(0.1, 0.9)),
            initial=1 + k % 2 if k % 9 else 1,
            seed=rng,
        )
        reached, stack = set(aut.initial), list(aut.initial)
        while stack:
            q = stack.pop()
            for e in aut.edges:
                if e.src == q and e.guard.cubes and e.dst not in reached:
                    reached.add(e.dst)
                    stack.append(e.dst)
        expected = {q for q in reached if not _started_at(aut, q).is_empty()}
        assert useful_states(aut) == expected, k
        kept += len(expected)
        dropped += aut.num_states - len(expected)
    assert kept >= 300 and dropped >= 300, (kept, dropped)


def _variant(aut, *, initial=None, false=False):
    """``aut`` with other initial states, or with every guard false."""
    edges = [Edge(e.src, Guard.false(aut.atoms), e.dst) for e in aut.edges] if false else aut.edges
    fields = {
        "num_states": aut.num_states,
        "initial": aut.initial if initial is None else initial,
        "edges": edges,
        "atoms": aut.atoms,
    }
    if isinstance(aut, GeneralizedBuchiAutomaton):
        return GeneralizedBuchiAutomaton(**fields, marks=aut.marks, num_sets=aut.num_sets)
    return BuchiAutomaton(**fields, accepting=aut.accepting)


def test_the_one_state_path_changes_nothing(one_state_corpus, with_and_without):
    # one state: useful when initial, with a satisfiable loop, accepting (every mark on
    # the satisfiable loops); the very same states as through the graph, on one-state
    # automata (and their copies without initial state, and with their guards false)
    import importlib

    module = importlib.import_module("ltlcomm.omega.trim")
    corpus = []
    for aut in one_state_corpus:
        corpus += [aut, _variant(aut, initial=set()), _variant(aut, false=True)]
    useful = useless = 0
    for k, aut in enumerate(corpus):
        fast, slow, calls = with_and_without(
            module, "_one_state", lambda *args: False, lambda aut=aut: useful_states(aut)
        )
        assert calls == [True] and fast == slow, k
        useful += bool(fast)
        useless += not fast
    assert useful >= 50 and useless >= 50, (useful, useless)
