"""Letter classes (omega/letters.py): the small path by partition refinement of bitsets.

Oracle: the classes by the tuple of each letter's answers to every guard (evaluate_mask,
letter by letter), each represented by its least letter. (The vectorised table and the
remembered classes are tested in test_simulation.py.)
"""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from ltlcomm.omega import Guard
from ltlcomm.omega.guard import exclusive_letters
from ltlcomm.omega.letters import _refined_classes, letter_classes


def _by_answers(guards, letters):
    first: dict[tuple[bool, ...], int] = {}
    for m in letters:
        first.setdefault(tuple(g.evaluate_mask(m) for g in guards), m)
    return tuple(sorted(first.values()))


def test_refined_classes_by_hand():
    atoms = ("a", "b", "c")
    a, ab = Guard.parse("a", atoms), Guard.parse("a & b", atoms)
    # neither (0), a without b (1: a, 5: a c), a and b (3, 7)
    assert _refined_classes([a, ab], 3, False) == (0, 1, 3)
    # exclusive letters 0, a, b, c: a splits off; a & b holds on none of them
    assert _refined_classes([a, ab], 3, True) == (0, 1)
    assert _refined_classes([Guard.parse("!a | c", atoms)], 3, True) == (0, 1)
    assert letter_classes([a, ab], atoms) == [0, 1, 3]


@settings(max_examples=300, deadline=None)
@given(st.integers(1, 6), st.data())
def test_refined_classes_against_the_answers(k, data):
    atoms = tuple(f"x{i}" for i in range(k))
    full = (1 << k) - 1
    cube = st.tuples(st.integers(0, full), st.integers(0, full))
    guards = [
        Guard(tuple(data.draw(st.lists(cube, max_size=4))), atoms)
        for _ in range(data.draw(st.integers(1, 12)))
    ]
    assert _refined_classes(guards, k, False) == _by_answers(guards, range(1 << k))
    assert _refined_classes(guards, k, True) == _by_answers(guards, exclusive_letters(atoms))
