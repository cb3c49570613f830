from __future__ import annotations

import itertools

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ltlcomm.omega import (
    BuchiAutomaton,
    Edge,
    GeneralizedBuchiAutomaton,
    Guard,
    direct_simulation,
    reduce_simulation,
)
from ltlcomm.omega.guard import exclusive_letters, mask_letter
from ltlcomm.omega.letters import letter_classes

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


@settings(max_examples=100, deadline=None)
@given(data=st.data())
def test_both_refinements_equal_the_plain_iteration(data, automaton_strategy):
    # the cover refinement (letter bitsets) and the sparse one (cut into tiny blocks of
    # letters and pieces of rows) against the plain iteration over pairs and letters (an
    # independent fixpoint computation), with and without a relation to stay within
    from ltlcomm.omega import simulation

    generalized = data.draw(st.booleans())
    atoms = ("a", "b", "c")
    aut = data.draw(automaton_strategy(max_states=7, atoms=atoms, generalized=generalized))
    n = aut.num_states
    within = None
    if data.draw(st.booleans()):
        within = [data.draw(st.integers(0, (1 << n) - 1)) | 1 << q for q in range(n)]
    exclusive = data.draw(st.booleans())
    letters = letter_classes(
        list(dict.fromkeys(e.guard for e in aut.edges)), atoms, exclusive=exclusive
    )
    plain = simulation._small_simulation(aut, simulation._marked(aut), letters, within)
    chunk = data.draw(st.sampled_from([1, 7, 40, 1 << 21]))
    for method in ("cover", "sparse"):
        with pytest.MonkeyPatch.context() as mp:
            mp.setattr(simulation, "_CHUNK", chunk)
            mp.setattr(simulation, "_FORCE", method)
            assert direct_simulation(aut, exclusive=exclusive, within=within) == plain, method


@pytest.mark.parametrize("acceptance", ["states", "edges"])
def test_both_refinements_equal_the_plain_iteration_on_random_automata(acceptance):
    # denser and larger automata than the strategy draws (6-9 states, 2-3 atoms, up to
    # three acceptance sets), where rows shrink over several rounds
    from ltlcomm.omega import simulation
    from ltlcomm.omega.generate import random_automaton

    for seed in range(120):
        aut = random_automaton(
            6 + seed % 4,
            2 + seed % 2,
            density=(0.25, 0.4, 0.6)[seed % 3],
            acceptance=acceptance,
            sets=1 + seed % 3 if acceptance == "edges" else 1,
            seed=seed,
        )
        guards = list(dict.fromkeys(e.guard for e in aut.edges))
        letters = letter_classes(guards, aut.atoms)
        marks = simulation._marked(aut)
        plain = simulation._small_simulation(aut, marks, letters)
        assert simulation._cover_simulation(aut, marks, letters, None, None) == plain, seed
        assert simulation._sparse_simulation(aut, marks, letters, None, None) == plain, seed


def test_the_cost_model_picks_each_refinement():
    from ltlcomm.omega import simulation
    from ltlcomm.omega.tableau import tableau
    from ltlcomm.omega.trim import trim

    def method(f: str) -> str:
        aut = trim(tableau(f))
        guards = list(dict.fromkeys(e.guard for e in aut.edges))
        letters = letter_classes(guards, aut.atoms)
        return simulation._method(aut, simulation._marked(aut), len(letters))

    from ltlcomm.omega.degeneralize import degeneralize

    assert method("F a") == "cover"
    # many letters, few edges: the sparse products would stack 10 atoms' letters
    assert method(" & ".join(f"(G F a{i} | F G b{i})" for i in range(4))) == "cover"
    # many edges between few letters: a deterministic automaton of 33 states
    e5 = degeneralize(trim(tableau(" & ".join(f"F p{i}" for i in range(5)))))
    guards = list(dict.fromkeys(e.guard for e in e5.edges))
    nl = len(letter_classes(guards, e5.atoms))
    assert simulation._method(e5, simulation._marked(e5), nl) == "sparse"


def _work_clock(monkeypatch):
    """A clock counting the dense entries of the refinement steps done so far (work, not
    seconds: the test does not depend on the machine), and the log of the steps."""
    from ltlcomm.omega import simulation

    now = [0.0]
    steps: list[tuple[int, int]] = []  # (the round: id of its relation matrix, work)
    original = simulation._violations

    def counted(pm, dm, rel_t, piece, width, n):
        work = width * n * piece.size
        steps.append((id(rel_t.base), work))
        now[0] += work
        return original(pm, dm, rel_t, piece, width, n)

    monkeypatch.setattr(simulation, "_violations", counted)
    return now, steps, lambda: now[0]


def _first_round(steps: list[tuple[int, int]]) -> int:
    """The work of the first refinement round (the leading steps of one round)."""
    return sum(w for _, w in itertools.takewhile(lambda s: s[0] == steps[0][0], steps))


def test_a_budget_spent_inside_one_round_stops_it(monkeypatch):
    # The budget is checked between the steps of a round, not only between rounds: spent
    # in the middle of the first (big) round, the refinement stops within a small fraction
    # of the budget. The clock counts work, so the bound does not depend on the machine.
    from ltlcomm.errors import BackendTimeout
    from ltlcomm.omega import simulation
    from ltlcomm.omega.cosimulation import backward_simulation
    from ltlcomm.omega.tableau import Budget, tableau
    from ltlcomm.omega.trim import trim

    monkeypatch.setattr(simulation, "_FORCE", "sparse")
    gba = trim(tableau(" & ".join(f"(G F p{i} | F G p{i + 1})" for i in range(1, 5))))
    for relation in (direct_simulation, backward_simulation):
        now, steps, clock = _work_clock(monkeypatch)
        free = relation(gba, budget=Budget(None, clock=clock))
        first = _first_round(steps)
        assert len(steps) >= 4 and first >= 4 * max(w for _, w in steps)
        timeout = first / 2  # runs out in the middle of the first round
        now[0] = 0.0
        steps.clear()
        budget = Budget(timeout, clock=clock)
        with pytest.raises(BackendTimeout, match="direct simulation"):
            relation(gba, budget=budget)
        overrun = now[0] - budget.deadline
        assert 0 < overrun <= timeout / 4, (relation.__name__, overrun, timeout)
        assert len({r for r, _ in steps}) == 1  # stopped inside the first round
        assert free  # the unbounded run finished


def test_the_cover_refinement_looks_at_the_budget_throughout(monkeypatch):
    # A clock that ticks at every look: an unbounded run looks many times; a budget of
    # half as many looks stops the refinement, one look after it is spent.
    from ltlcomm.errors import BackendTimeout
    from ltlcomm.omega import simulation
    from ltlcomm.omega.cosimulation import backward_simulation
    from ltlcomm.omega.tableau import Budget, tableau
    from ltlcomm.omega.trim import trim

    monkeypatch.setattr(simulation, "_FORCE", "cover")
    monkeypatch.setattr(simulation, "_COVER_CHECK", 16)
    gba = trim(tableau(" & ".join(f"(G F p{i} | F G p{i + 1})" for i in range(1, 5))))
    ticks = [0]

    def clock() -> float:
        ticks[0] += 1
        return float(ticks[0])

    for relation in (direct_simulation, backward_simulation):
        free = relation(gba)
        ticks[0] = 0
        assert relation(gba, budget=Budget(1e9, clock=clock)) == free
        looks = ticks[0] - 1  # the budget's own reading at creation
        assert looks >= 20
        ticks[0] = 0
        budget = Budget(looks // 2, clock=clock)
        with pytest.raises(BackendTimeout, match="direct simulation"):
            relation(gba, budget=budget)
        assert ticks[0] == looks // 2 + 2  # created, looked until the first late look


def _random_deterministic(rng, n: int, atoms: tuple[str, ...], sets: int):
    """A deterministic automaton: each of ``n`` states sends each letter of a random
    subset of the alphabet to one of a few targets (unions of letters as minimised
    guards), plus up to three copies of random states whose edges lead to the same
    targets or to copies of them (so that some states are bisimilar). Büchi
    (``sets == 0``) or generalized Büchi with random marks per edge."""
    from ltlcomm.omega import GeneralizedBuchiAutomaton

    copies = [rng.randrange(n) for _ in range(rng.randint(0, 3))]
    total = n + len(copies)
    group = {q: [q] for q in range(n)}
    for k, q in enumerate(copies):
        group[q].append(n + k)
    plan: dict[int, list[tuple[int, int, list[int]]]] = {}
    for q in range(n):
        targets = [rng.randrange(total) for _ in range(rng.randint(1, 3))]
        groups: dict[tuple[int, int], list[int]] = {}
        for m in range(1 << len(atoms)):
            if rng.random() < 0.85:
                key = (rng.choice(targets), rng.randrange(2) if sets else 0)
                groups.setdefault(key, []).append(m)
        plan[q] = [(d, mk, ms) for (d, mk), ms in groups.items()]
    origin = list(range(n)) + copies
    edges, marks = [], []
    for q in range(total):
        for d, mk, ms in plan[origin[q]]:
            d = rng.choice(group[origin[d]])  # the target or a copy of it
            edges.append(Edge(q, Guard.from_masks(ms, atoms), d))
            marks.append(frozenset(range(sets)) if mk else frozenset())
    if sets:
        return GeneralizedBuchiAutomaton(
            num_states=total, initial={0}, edges=edges, marks=marks, num_sets=sets, atoms=atoms
        )
    good = {q for q in range(n) if rng.random() < 0.5}
    accepting = {q for q in range(total) if origin[q] in good}
    return BuchiAutomaton(
        num_states=total, initial={0}, edges=edges, accepting=accepting, atoms=atoms
    )


@pytest.mark.parametrize("exclusive", [False, True])
def test_deterministic_classes_are_those_of_mutual_simulation(exclusive):
    # the shortcut of reduce_simulation for deterministic automata (Moore's refinement)
    # against the classes of the plain iteration's relation, and the reduction with the
    # shortcut against the one without, on random deterministic automata
    import random

    from ltlcomm.omega import simulation
    from ltlcomm.omega.hoa import to_hoa

    rng = random.Random(11)
    merged = 0
    for k in range(250):
        atoms = ("a", "b") if k % 2 else ("a", "b", "c")
        aut = _random_deterministic(rng, rng.randint(1, 7), atoms, sets=k % 3)
        guards = list(dict.fromkeys(e.guard for e in aut.edges))
        letters = letter_classes(guards, atoms, exclusive=exclusive)
        marks = simulation._marked(aut)
        plain = simulation._small_simulation(aut, marks, letters, None)
        got = simulation._deterministic_classes(aut, marks, exclusive, None)
        assert got == simulation.mutual_classes(plain), k
        merged += len(got[1]) < aut.num_states
        fast = reduce_simulation(aut, exclusive=exclusive)
        with pytest.MonkeyPatch.context() as mp:
            mp.setattr(simulation, "_deterministic_classes", lambda *args: None)
            slow = reduce_simulation(aut, exclusive=exclusive)
        assert to_hoa(fast) == to_hoa(slow), k
    assert merged >= 40
    # not deterministic: two initial states, or two edges of a state sharing a letter
    t = Guard.true(A)
    for aut in (
        BuchiAutomaton(
            num_states=2,
            initial={0, 1},
            accepting={0},
            atoms=A,
            edges=[Edge(0, t, 0), Edge(1, t, 1)],
        ),
        BuchiAutomaton(
            num_states=2,
            initial={0},
            accepting={0},
            atoms=A,
            edges=[Edge(0, t, 0), Edge(0, Guard.parse("a", A), 1)],
        ),
    ):
        assert simulation._deterministic_classes(aut, simulation._marked(aut), False, None) is None


@st.composite
def _guards(draw, n_atoms: int):  # type: ignore[no-untyped-def]
    atoms = tuple(f"x{i}" for i in range(n_atoms))
    full = (1 << n_atoms) - 1
    cube = st.tuples(st.integers(0, full), st.integers(0, full))
    return atoms, [
        Guard(tuple(draw(st.lists(cube, max_size=4))), atoms)
        for _ in range(draw(st.integers(0, 40)))
    ]


@settings(max_examples=150, deadline=None)
@given(data=st.data())
def test_letter_classes_and_the_satisfying_table_against_evaluation(data):
    # the vectorised table (all cubes at once, chunked, packed ORs) and the classes built
    # on it, against evaluate_mask letter by letter and classes by the tuple of answers
    from ltlcomm.omega import letters as lettermod

    n_atoms = data.draw(st.integers(1, 9))
    atoms, guards = data.draw(_guards(n_atoms))
    letters = list(range(1 << n_atoms))
    chunk = data.draw(st.sampled_from([1, 5, 64, 1 << 21]))
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(lettermod, "_CHUNK", chunk)
        table = lettermod._satisfying_table(guards, letters)
    assert table.shape == (len(guards), len(letters))
    for j, g in enumerate(guards):
        assert table[j].tolist() == [g.evaluate_mask(m) for m in letters]
    first: dict[tuple[bool, ...], int] = {}
    for m in letters:
        first.setdefault(tuple(g.evaluate_mask(m) for g in guards), m)
    assert letter_classes(guards, atoms) == sorted(first.values())
    exclusive = exclusive_letters(atoms)
    first_x: dict[tuple[bool, ...], int] = {}
    for m in exclusive:
        first_x.setdefault(tuple(g.evaluate_mask(m) for g in guards), m)
    assert letter_classes(guards, atoms, exclusive=True) == sorted(first_x.values())


def _brute_readable(aut, marks, letters, sim):
    """The definition of the first refinement step: r keeps simulating q only if, for
    every edge of q, r reads each of its letters with at least its marks."""
    n = aut.num_states
    reads_any = [[set() for _ in letters] for _ in range(n)]  # per state and letter: marks
    for k, e in enumerate(aut.edges):
        for i, m in enumerate(letters):
            if e.guard.evaluate_mask(m):
                reads_any[e.src][i].add(marks[k])
    out = []
    for q in range(n):
        row = sim[q]
        for r in range(n):
            if r == q or not row >> r & 1:
                continue
            for i in range(len(letters)):
                if any(not any(m & ~m2 == 0 for m2 in reads_any[r][i]) for m in reads_any[q][i]):
                    row &= ~(1 << r)
                    break
        out.append(row)
    return out


@pytest.mark.parametrize("acceptance", ["states", "edges"])
def test_the_first_refinement_step_is_its_definition(acceptance):
    # _readable_first (shared covers per mark value and letter set) against a brute-force
    # reading of its definition, letter by letter, on random automata with up to three
    # acceptance sets: it must remove exactly the pairs the definition removes (removing
    # fewer would go unnoticed by the fixpoint tests)
    from ltlcomm.omega import simulation
    from ltlcomm.omega.generate import random_automaton

    removed = 0
    for seed in range(150):
        aut = random_automaton(
            3 + seed % 6,
            1 + seed % 3,
            density=(0.2, 0.4, 0.7)[seed % 3],
            acceptance=acceptance,
            sets=1 + seed % 3 if acceptance == "edges" else 1,
            seed=seed,
        )
        marks = simulation._marked(aut)
        letters = letter_classes(list(dict.fromkeys(e.guard for e in aut.edges)), aut.atoms)
        out, _, _ = simulation._edge_groups(aut, marks, letters)
        start = simulation._initial_relation(aut, None)
        expected = _brute_readable(aut, marks, letters, start)
        assert simulation._readable_first(out, list(start)) == expected, seed
        removed += sum((a ^ b).bit_count() for a, b in zip(start, expected, strict=True))
    assert removed > 100  # the step has work to do on these automata


def test_the_stacked_entries_are_their_definition():
    # the (stacked letter, source, target) entries built from the letter sets, against
    # the definition edge by edge and letter by letter (in that order, then sorted
    # stably by stacked letter), in blocks of every size
    import numpy as np

    from ltlcomm.omega import simulation
    from ltlcomm.omega.generate import random_automaton

    for seed in range(90):
        acceptance = ("states", "edges")[seed % 2]
        aut = random_automaton(
            2 + seed % 7,
            1 + seed % 3,
            density=(0.2, 0.5)[seed % 2],
            acceptance=acceptance,
            sets=1 + seed % 3 if acceptance == "edges" else 1,
            seed=seed,
        )
        exclusive = seed % 5 == 0
        marks = simulation._marked(aut)
        guards = list(dict.fromkeys(e.guard for e in aut.edges))
        letters = letter_classes(guards, aut.atoms, exclusive=exclusive)
        used = sorted(set(marks))
        nl = len(letters)
        p, d = [], []
        for k, e in enumerate(aut.edges):
            for j, m in enumerate(used):
                for i, x in enumerate(letters):
                    if e.guard.evaluate_mask(x):
                        if m == marks[k]:
                            d.append((j * nl + i, e.src, e.dst))
                        if m & ~marks[k] == 0:
                            p.append((j * nl + i, e.src, e.dst))
        p.sort(key=lambda t: t[0])
        d.sort(key=lambda t: t[0])
        with pytest.MonkeyPatch.context() as mp:
            mp.setattr(simulation, "_CHUNK", (1, 5, 1 << 21)[seed % 3])
            total, pe, de = simulation._stacked_entries(aut, marks, letters, None)
        assert total == len(used) * nl
        for got, want in ((pe, p), (de, d)):
            assert [tuple(int(x) for x in t) for t in zip(*got, strict=True)] == want, seed
            assert all(isinstance(a, np.ndarray) for a in got)


@settings(max_examples=200)
@given(st.integers(1, 9), st.data())
def test_mutual_classes_by_definition(n, data):
    # the classes of a random reflexive relation (not transitive: the first state of a
    # class takes every later state related both ways to it, as documented)
    from ltlcomm.omega import simulation

    rel = [data.draw(st.integers(0, (1 << n) - 1)) | 1 << q for q in range(n)]
    cls = [-1] * n
    reps: list[int] = []
    for q in range(n):
        if cls[q] < 0:
            cls[q] = len(reps)
            for r in range(q + 1, n):
                if cls[r] < 0 and rel[q] >> r & 1 and rel[r] >> q & 1:
                    cls[r] = len(reps)
            reps.append(q)
    assert simulation.mutual_classes(rel) == (cls, reps)


@pytest.mark.parametrize("exclusive", [False, True])
def test_the_shortcut_of_reduce_simulation_changes_nothing(
    exclusive, shortcut_corpus, with_and_without
):
    # with and without the shortcut (nothing to reduce, shown by the first refinement
    # step), the very same result on every automaton; it fires on many of them, and
    # exactly when the reduction returns the automaton itself
    from ltlcomm.omega import simulation
    from ltlcomm.omega.hoa import to_hoa

    fired = 0
    for k, aut in enumerate(shortcut_corpus):
        fast, slow, calls = with_and_without(
            simulation,
            "_nothing_to_reduce",
            lambda *args: False,
            lambda aut=aut: reduce_simulation(aut, exclusive=exclusive),
        )
        assert (fast is aut) == (slow is aut), k
        assert to_hoa(fast) == to_hoa(slow), k
        if calls and calls[0]:
            fired += 1
            assert slow is aut, k  # it fires only where the reduction finds nothing
    assert fired >= (4 if exclusive else 20), fired  # of 326 (6 and 28 now)


@pytest.mark.parametrize("exclusive", [False, True])
def test_reduce_simulation_is_idempotent_after_trimming(exclusive, shortcut_corpus):
    # the callers (reduce_iterated, the GBA round) do not ask again after a reduction
    # that changed something: trimmed, its result is returned itself by the reduction
    # (Büchi and generalized automata, random ones and the tableau's; more random
    # automata here, with two initial states and denser edges)
    import numpy as np

    from ltlcomm.omega.exclusive import restrict_exclusive
    from ltlcomm.omega.generate import random_automaton
    from ltlcomm.omega.trim import trim

    corpus = list(shortcut_corpus)
    rng = np.random.default_rng(41)
    for k in range(300):
        acceptance = ("states", "edges")[k % 2]
        corpus.append(
            random_automaton(
                int(rng.integers(2, 9)),
                1 + k % 3,
                density=float(rng.uniform(0.1, 0.6)),
                acceptance=acceptance,
                sets=1 + k % 3 if acceptance == "edges" else 1,
                initial=1 + k % 2,
                seed=rng,
            )
        )
    changed = 0
    for k, aut in enumerate(corpus):
        x = restrict_exclusive(aut) if exclusive else trim(aut)
        once = reduce_simulation(x, exclusive=exclusive)
        if once is x:
            continue
        changed += 1
        y = trim(once)
        assert reduce_simulation(y, exclusive=exclusive) is y, k
    assert changed >= (60 if exclusive else 150), changed


@pytest.mark.parametrize("exclusive", [False, True])
def test_the_deterministic_exit_of_reduce_simulation_changes_nothing(
    exclusive, shortcut_corpus, with_and_without
):
    # a deterministic automaton with no two states merged and edges the quotient keeps
    # (_edges_kept) is returned at once: the very same result as through the quotient's
    # loops, on the shortcuts' corpus and on deterministic automata with parallel edges,
    # false guards and unrestricted guards; the exit fires on many of them
    from ltlcomm.omega import simulation
    from ltlcomm.omega.hoa import to_hoa

    atoms = ("a", "b")
    a, b, t = Guard.parse("a", atoms), Guard.parse("b", atoms), Guard.true(atoms)
    parallel = BuchiAutomaton(
        num_states=2,
        initial={0},
        accepting={1},
        atoms=atoms,
        edges=[Edge(0, a, 1), Edge(0, ~a & b, 1), Edge(1, t, 1), Edge(0, ~a & ~b, 0)],
    )
    dead = parallel.replace(
        edges=[Edge(0, a, 1), Edge(0, ~a, 0), Edge(1, t, 1), Edge(1, Guard.false(atoms), 0)]
    )
    unrestricted = parallel.replace(edges=[Edge(0, a & b, 1), Edge(0, ~a, 0), Edge(1, t, 1)])
    fired = 0
    for k, aut in enumerate([parallel, dead, unrestricted, *shortcut_corpus]):
        fast, slow, calls = with_and_without(
            simulation,
            "_edges_kept",
            lambda *args: False,
            lambda aut=aut: reduce_simulation(aut, exclusive=exclusive),
        )
        assert (fast is aut) == (slow is aut), k
        assert to_hoa(fast) == to_hoa(slow), k
        if calls and calls[0]:
            fired += 1
    assert fired >= 40, fired


@pytest.mark.parametrize("exclusive", [False, True])
@pytest.mark.parametrize("force", [None, "sparse"])
def test_simulation_cost_at_most_agrees_with_the_cost(exclusive, force, monkeypatch):
    # the cheap bound (_SPARSE_SPEED x edges x states, no letter classes) decides as the
    # cost itself decides, for limits around the cost and around the bound, on small
    # automata (the cover refinement's cost) and larger ones (the sparse refinement's);
    # also when the tests force a refinement (then the bound does not hold)
    import numpy as np

    from ltlcomm.omega import simulation
    from ltlcomm.omega.generate import random_automaton
    from ltlcomm.omega.simulation import simulation_cost, simulation_cost_at_most

    monkeypatch.setattr(simulation, "_FORCE", force)
    rng = np.random.default_rng(23)
    methods = set()
    above = 0  # forced: costs above the bound
    for k in range(120):
        n = int(rng.integers(1, 8)) if k % 2 else int(rng.integers(20, 90))
        acceptance = ("states", "edges")[k % 3 == 0]
        aut = random_automaton(
            n,
            1 + k % 4,
            density=float(rng.uniform(0.5, 4.0)) / n,
            acceptance=acceptance,
            sets=1 + k % 3 if acceptance == "edges" else 1,
            seed=rng,
        )
        cost = simulation_cost(aut, exclusive=exclusive)
        bound = simulation._SPARSE_SPEED * len(aut.edges) * aut.num_states
        assert cost <= bound or force is not None, k
        above += cost > bound
        guards = list(dict.fromkeys(e.guard for e in aut.edges))
        letters = letter_classes(guards, aut.atoms, exclusive=exclusive)
        methods.add(simulation._method(aut, simulation._marked(aut), len(letters)))
        for limit in (cost - 1, cost, cost + 1, bound - 1, bound, 0, -1):
            assert simulation_cost_at_most(aut, limit, exclusive=exclusive) == (cost <= limit)
    if force is None:
        assert methods == {"cover", "sparse"}  # both refinements' costs were bounded
    else:
        assert above >= 1, above  # (1 now: the forced refinement costs more)


@pytest.mark.parametrize("exclusive", [False, True])
def test_the_one_state_path_of_reduce_simulation_changes_nothing(
    exclusive, one_state_corpus, with_and_without
):
    # on one state the relation is the identity: the very same result as through the
    # determinism check or the refinement, on automata where the loops merge and prune
    # edges (the result then differs from the input) and where they keep everything
    from ltlcomm.omega import simulation
    from ltlcomm.omega.hoa import to_hoa

    fired = changed = 0
    for k, aut in enumerate(one_state_corpus):
        fast, slow, calls = with_and_without(
            simulation,
            "_one_state",
            lambda *args: False,
            lambda aut=aut: reduce_simulation(aut, exclusive=exclusive),
        )
        assert (fast is aut) == (slow is aut), k
        assert to_hoa(fast) == to_hoa(slow), k
        fired += bool(calls and calls[0])
        changed += fast is not aut
    if exclusive:
        assert fired == 0
    else:
        assert fired >= 150 and changed >= 30, (fired, changed)


def test_the_marks_exit_of_reduce_simulation_changes_nothing(shortcut_corpus, with_and_without):
    # deterministic, states apart by the mark values they read, edges kept: returned at
    # once, the very same result as through the letter classes and the refinement; on
    # the shortcuts' corpus and small random automata (generalized ones with two or
    # three sets, deterministic or not, parallel edges, false guards), where it fires
    # and where one of its conditions fails while the others hold
    import numpy as np

    from ltlcomm.omega import simulation
    from ltlcomm.omega.determinism import is_deterministic
    from ltlcomm.omega.generate import random_automaton
    from ltlcomm.omega.hoa import to_hoa

    # 1 and 2 read the same marks (in another order) and merge
    atoms = ("a",)
    a, na, t = Guard.parse("a", atoms), Guard.parse("!a", atoms), Guard.true(atoms)
    twins = GeneralizedBuchiAutomaton(
        num_states=4,
        initial={0},
        edges=[
            *(Edge(0, a, 1), Edge(0, na, 2), Edge(1, a, 3), Edge(1, na, 1)),
            *(Edge(2, na, 2), Edge(2, a, 3), Edge(3, t, 3)),
        ],
        marks=[set(), set(), {0}, set(), set(), {0}, {0}],
        num_sets=1,
        atoms=atoms,
    )
    assert reduce_simulation(twins).num_states == 3
    rng = np.random.default_rng(17)
    corpus = [twins, *shortcut_corpus]
    for k in range(300):
        acceptance = ("states", "edges")[k % 3 != 0]
        corpus.append(
            random_automaton(
                2 + k % 3,
                1 + k % 2,
                density=float(rng.uniform(0.2, 0.7)),
                acceptance=acceptance,
                sets=2 + k % 2 if acceptance == "edges" else 1,
                seed=rng,
            )
        )
    fired = apart_only = 0
    for k, aut in enumerate(corpus):
        fast, slow, calls = with_and_without(
            simulation,
            "_apart_by_marks",
            lambda *args: False,
            lambda aut=aut: reduce_simulation(aut),
        )
        assert (fast is aut) == (slow is aut), k
        assert to_hoa(fast) == to_hoa(slow), k
        if calls and calls[0]:
            if is_deterministic(aut) and fast is aut:
                fired += 1
            else:
                apart_only += 1
    assert fired >= 30 and apart_only >= 30, (fired, apart_only)


def test_the_one_state_exit_of_reduce_simulation_changes_nothing(
    one_state_corpus, with_and_without
):
    # one state, nothing to unite, drop or prune: returned before the loops, exactly
    # when they would return it; on one-state automata where each condition fails
    from ltlcomm.omega import simulation
    from ltlcomm.omega.hoa import to_hoa

    answers = {True: 0, False: 0}
    for k, aut in enumerate(one_state_corpus):
        fast, slow, calls = with_and_without(
            simulation,
            "_one_state_kept",
            lambda *args: False,
            lambda aut=aut: reduce_simulation(aut),
        )
        assert (fast is aut) == (slow is aut), k
        assert to_hoa(fast) == to_hoa(slow), k
        assert calls == [slow is aut], k  # it says yes exactly when the loops keep aut
        answers[calls[0]] += 1
    assert min(answers.values()) >= 30, answers
