from __future__ import annotations

import itertools

from hypothesis import given, settings
from hypothesis import strategies as st

from ltlcomm.omega import BuchiAutomaton, Edge, Guard, accepting_lasso, accepts, is_empty
from ltlcomm.omega.guard import mask_letter

ATOMS = ("a",)


def brute_lasso_length(aut):
    """Oracle: the shortest state lasso q0..q_{L-1} (q_L = q_j, an accepting state among
    q_j..q_{L-1}), by enumeration of state sequences; None if there is none."""
    n = aut.num_states
    step = {(e.src, e.dst) for e in aut.edges if not e.guard.is_false}
    for length in range(1, 2 * n + 1):
        for seq in itertools.product(range(n), repeat=length):
            if seq[0] not in aut.initial:
                continue
            if any((seq[i], seq[i + 1]) not in step for i in range(length - 1)):
                continue
            for j in range(length):
                if (seq[-1], seq[j]) in step and any(q in aut.accepting for q in seq[j:]):
                    return length
    return None


def brute_accepts(aut, u, v):
    """Oracle: unroll the lasso |Q| times and look for a run that is periodic on an
    accepting cycle, via explicit run sets per position."""
    word = list(u) + list(v) * (aut.num_states + 1)
    # the run is accepting iff some reachable (state, cycle position) lies on a cycle of
    # (state, position) pairs that visits an accepting state: brute force over pairs
    k = len(v)
    base = len(u)
    pairs = [(q, i) for q in range(aut.num_states) for i in range(k)]

    def nxt(q, i):
        m = aut.letter_mask(v[i])
        return {(d, (i + 1) % k) for d in aut.successors_mask(q, m)}

    reach = set(aut.initial)
    for letter in u:
        reach = {d for q in reach for d in aut.successors(q, letter)}
    start = {(q, 0) for q in reach}
    seen, stack = set(start), list(start)
    while stack:
        x = stack.pop()
        for y in nxt(*x):
            if y not in seen:
                seen.add(y)
                stack.append(y)
    for x in seen:
        if x[0] not in aut.accepting:
            continue
        # can x reach itself?
        todo, vis = list(nxt(*x)), set()
        while todo:
            y = todo.pop()
            if y == x:
                return True
            if y not in vis:
                vis.add(y)
                todo.extend(nxt(*y))
    del word, base, pairs
    return False


def test_hand_checked():
    t, a, na = Guard.true(ATOMS), Guard.parse("a", ATOMS), Guard.parse("!a", ATOMS)
    # F G a
    fga = BuchiAutomaton(
        num_states=2,
        initial={0},
        accepting={1},
        atoms=ATOMS,
        edges=[Edge(0, t, 0), Edge(0, a, 1), Edge(1, a, 1)],
    )
    assert accepts(fga, [set(), set()], [{"a"}])
    assert not accepts(fga, [], [{"a"}, set()])
    assert not is_empty(fga)
    # the accepting state 1 is entered on a first letter a, then loops on a
    assert accepting_lasso(fga) == ((frozenset({"a"}),), (frozenset({"a"}),))
    dead = BuchiAutomaton(
        num_states=2, initial={0}, accepting={1}, atoms=ATOMS, edges=[Edge(0, na, 0), Edge(0, a, 1)]
    )
    assert is_empty(dead) and accepting_lasso(dead) is None


@settings(max_examples=150)
@given(data=st.data())
def test_against_brute_force(data, automaton_strategy, word_strategy):
    aut = data.draw(automaton_strategy(max_states=3, atoms=ATOMS))
    u, v = data.draw(word_strategy(ATOMS))
    assert accepts(aut, u, v) == brute_accepts(aut, u, v)
    lasso = accepting_lasso(aut)
    assert (lasso is None) == is_empty(aut)
    oracle = brute_lasso_length(aut)
    if lasso is None:
        assert oracle is None
    else:
        assert accepts(aut, *lasso)
        assert len(lasso[0]) + len(lasso[1]) == oracle
        assert all(x == mask_letter(aut.letter_mask(x), ATOMS) for x in lasso[0] + lasso[1])
