from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from ltlcomm.omega import BuchiAutomaton, Edge, Guard, direct_simulation, reduce_simulation
from ltlcomm.omega.guard import exclusive_letters, mask_letter
from ltlcomm.omega.simulation import letter_classes

A = ("a",)


def test_hand_checked():
    t, a = Guard.true(A), Guard.parse("a", A)
    # 1 and 2 both accept everything: they simulate each other and merge
    aut = BuchiAutomaton(
        num_states=3,
        initial={0},
        accepting={1, 2},
        atoms=A,
        edges=[Edge(0, a, 1), Edge(0, a, 2), Edge(1, t, 1), Edge(2, t, 2)],
    )
    sim = direct_simulation(aut)
    assert sim[1] >> 2 & 1 and sim[2] >> 1 & 1 and not sim[1] & 1
    small = reduce_simulation(aut)
    assert small.num_states == 2 and len(small.edges) == 2
    # little brother: 0 -a-> 1 (rejecting sink loop) is dominated by 0 -a-> 2 (accepting)
    aut2 = BuchiAutomaton(
        num_states=3,
        initial={0},
        accepting={2},
        atoms=A,
        edges=[Edge(0, a, 1), Edge(0, a, 2), Edge(1, a, 1), Edge(2, a, 2)],
    )
    pruned = reduce_simulation(aut2)
    assert [(e.src, e.dst) for e in pruned.edges] == [(0, 2), (1, 1), (2, 2)]
    assert letter_classes([a], ("a", "b")) == [0, 1]


@settings(max_examples=150)
@given(data=st.data())
def test_reduction_keeps_the_language(data, automaton_strategy, word_strategy):
    atoms = ("a", "b")
    aut = data.draw(automaton_strategy(max_states=4, atoms=atoms))
    small = reduce_simulation(aut)
    assert small.num_states <= aut.num_states
    for _ in range(6):
        u, v = data.draw(word_strategy(atoms))
        assert small.accepts(u, v) == aut.accepts(u, v)
    exc = reduce_simulation(aut, exclusive=True)
    letters = [mask_letter(m, atoms) for m in exclusive_letters(atoms)]
    for _ in range(6):
        u = data.draw(st.lists(st.sampled_from(letters), max_size=3))
        v = data.draw(st.lists(st.sampled_from(letters), min_size=1, max_size=3))
        assert exc.accepts(u, v) == aut.accepts(u, v)


def test_many_atoms_use_symbolic_letter_classes():
    # 13 atoms: above the enumeration limit, the alphabet is split symbolically
    atoms = [f"q{i:02d}" for i in range(13)]
    from ltlcomm.logic import holds

    f = f"({atoms[0]} U ({' & '.join(atoms[1:7])})) & G F ({' | '.join(atoms[7:])})"
    aut = __import__("ltlcomm").translate(f, backend="tableau")
    reps = letter_classes([e.guard for e in aut.edges], aut.atoms)
    assert 2 <= len(reps) < 2**13
    full = set(atoms[1:7])
    for u, v in [
        ([{atoms[0]}, full], [{atoms[8]}, set()]),
        ([], [full]),
        ([{atoms[0]}], [{atoms[0]}]),
        ([full], [{atoms[12]}]),
    ]:
        assert aut.accepts(u, v) == holds(f, u, v)
