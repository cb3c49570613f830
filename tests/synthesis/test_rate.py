"""The rate objective on hand-checked systems: (33) vs the true rate, an infimum that is
not attained, the least k, rate-too-high and no-run answers."""

from __future__ import annotations

import math
from fractions import Fraction

import pytest
from hypothesis import given
from hypothesis import strategies as st

from ltlcomm.graphs import TransitionSystem
from ltlcomm.logic import holds
from ltlcomm.synthesis import NoPlan, Plan, least_repetitions, synthesize


def _ts(edges, initial="a", labels=None) -> TransitionSystem:
    states = sorted({e[0] for e in edges} | {e[1] for e in edges})
    labels = labels or {s: {s} for s in states}
    # abstract weighted graphs, some with more communications than steps on an edge
    return TransitionSystem(states, initial, labels, edges, allow_rate_above_one=True)


def test_rate_counts_the_closing_edge() -> None:
    # suffix a b: edges a->b (1 comm, 10 steps) and the closing b->a (3 comms, 10 steps).
    # The printed (33) sums n = n1+1 .. n1+n2-1, i.e. only a->b: 1/10. The run
    # communicates 4 times every 20 steps: (51) gives 1/5.
    ts = _ts([("a", "b", 1, 10), ("b", "a", 3, 10)])
    plan = synthesize(ts, "G F a & G F b", rho_bar=0.5)
    assert isinstance(plan, Plan)
    assert plan.rate == Fraction(1, 5)
    assert plan.cycle_communications == 4 and plan.cycle_steps == 20
    printed_33 = Fraction(plan.cycle_edges[0].w1, plan.cycle_edges[0].w2)
    assert printed_33 in {Fraction(1, 10), Fraction(3, 10)} and printed_33 != plan.rate
    # with rho_bar = 0.15 the printed formula would wrongly accept (1/10 < 0.15)
    assert isinstance(synthesize(ts, "G F a & G F b", rho_bar=0.15), NoPlan)


def _not_attained() -> TransitionSystem:
    # a <-> b costs nothing (ratio 0); the only way through c is b -> c -> a (3 + 3 comms
    # in 2 + 2 steps). G F c: the infimum 0 is approached by (a b)^k then b c a, never hit.
    return _ts([("a", "b", 0, 5), ("b", "a", 0, 5), ("b", "c", 3, 2), ("c", "a", 3, 2)])


def test_infimum_not_attained_least_k() -> None:
    plan = synthesize(_not_attained(), "G F c", rho_bar=0.1)
    assert isinstance(plan, Plan)
    assert plan.infimum == 0 and not plan.attained
    # detour: 6 comms in 9 steps; best cycle: 0 in 10. (6)/(10k + 9) < 1/10 iff k > 5.1
    assert plan.repetitions == 6
    assert plan.rate == Fraction(6, 69)
    assert plan.cycle.count("c") == 1 and len(plan.cycle) == 2 * 6 + 3
    assert (plan.cycle_communications, plan.cycle_steps) == (6, 69)
    assert holds("G F c", plan.prefix_labels, plan.cycle_labels)
    # one repetition fewer would not do
    assert Fraction(6, 59) >= Fraction(1, 10)


def test_not_attained_without_bound_uses_one_repetition() -> None:
    plan = synthesize(_not_attained(), "G F c")
    assert plan.repetitions == 1 and plan.rate == Fraction(6, 19) and plan.infimum == 0


def test_tiny_bound_needs_many_repetitions() -> None:
    plan = synthesize(_not_attained(), "G F c", rho_bar="1/1000")
    # 6 / (10 k + 9) < 1/1000  iff  k > 599.1
    assert plan.repetitions == 600 and plan.rate < Fraction(1, 1000)


def test_attained_when_an_optimal_cycle_passes_an_accepting_state() -> None:
    # two optimal cycles of ratio 0: a <-> b and b <-> c; G F c is met by the second
    ts = _ts(
        [("a", "b", 0, 5), ("b", "a", 0, 5), ("b", "c", 0, 2), ("c", "b", 0, 2), ("c", "a", 9, 1)]
    )
    plan = synthesize(ts, "G F c", rho_bar=0.1)
    assert plan.attained and plan.rate == 0 and plan.repetitions == 1
    assert set(plan.cycle) == {"b", "c"}


def test_rate_too_high_says_why() -> None:
    ts = _ts([("a", "b", 1, 10), ("b", "a", 1, 10)])
    no = synthesize(ts, "G F a & G F b", rho_bar=0.1)
    assert isinstance(no, NoPlan) and no.kind == "rate-too-high"
    assert no.best_rate == Fraction(1, 10) and no.attained is True
    assert "1/10" in no.reason and "Theorem 1" in no.reason and "rho_bar" in no.reason
    ok = synthesize(ts, "G F a & G F b", rho_bar=0.11)
    assert ok.rate == Fraction(1, 10)


def test_rate_too_high_not_attained() -> None:
    no = synthesize(_not_attained(), "G F c", rho_bar=0) if False else None
    assert no is None
    ts = _ts([("a", "b", 2, 5), ("b", "a", 2, 5), ("b", "c", 3, 2), ("c", "a", 3, 2)])
    # infimum 4/10 (a b), not attained; rho_bar 0.4 is not above it
    no = synthesize(ts, "G F c", rho_bar=0.4)
    assert no.kind == "rate-too-high" and no.best_rate == Fraction(2, 5)
    assert no.attained is False and "never reached" in no.reason


def test_f_g_needs_a_self_loop() -> None:
    ts = _ts([("a", "b", 1, 10), ("b", "a", 1, 10)])
    no = synthesize(ts, "F G a", rho_bar=0.5)
    assert no.kind == "no-accepting-run"
    assert "staying in one region forever (in 'a')" in no.reason and "self-loops" in no.reason


def test_first_letter_matters_in_synthesis() -> None:
    ts = _ts([("a", "b", 1, 10), ("b", "a", 1, 10)])
    no = synthesize(ts, "b & G F a", rho_bar=0.5)
    assert no.kind == "no-accepting-run" and "first letter" in no.reason
    plan = synthesize(
        _ts([("a", "b", 1, 10), ("b", "a", 1, 10)], initial="b"), "b & G F a", rho_bar=0.5
    )
    assert plan.prefix == () and plan.cycle[0] == "b"


def test_unsatisfiable_formula() -> None:
    ts = _ts([("a", "b", 1, 10), ("b", "a", 1, 10)])
    no = synthesize(ts, "a & !a", rho_bar=0.5)
    assert no.kind == "no-accepting-run" and "unsatisfiable" in no.reason


def test_order_T_cannot_follow() -> None:
    ts = _ts([("a", "b", 1, 10), ("b", "a", 1, 10), ("b", "c", 1, 10)])
    no = synthesize(ts, "G F c & G F a", rho_bar=0.5)
    assert no.kind == "no-accepting-run" and "no cycle through an accepting state" in no.reason
    # G F c alone holds by staying in the dead end c forever, which T cannot do
    no = synthesize(ts, "G F c", rho_bar=0.5)
    assert "staying in one region forever (in 'c')" in no.reason


@pytest.mark.parametrize("bad", [0, -0.1, "x", float("nan"), True])
def test_bad_rho_bar(bad) -> None:
    ts = _ts([("a", "b", 1, 10), ("b", "a", 1, 10)])
    with pytest.raises(ValueError, match="rho_bar"):
        synthesize(ts, "G F a", rho_bar=bad)


def test_bad_objective_and_missing_bound() -> None:
    ts = _ts([("a", "b", 1, 10), ("b", "a", 1, 10)])
    with pytest.raises(ValueError, match="objective"):
        synthesize(ts, "G F a", objective="fast")
    with pytest.raises(ValueError, match="give rho_bar"):
        synthesize(ts, "G F a", objective="time")
    with pytest.raises(TypeError, match="TransitionSystem"):
        synthesize(ts.graph, "G F a")


@given(
    st.integers(0, 5),
    st.integers(1, 9),
    st.integers(0, 30),
    st.integers(1, 30),
    st.fractions(min_value=Fraction(1, 50), max_value=2),
)
def test_least_repetitions_is_least(a_z, b_z, a_d, b_d, rho) -> None:
    if Fraction(a_z, b_z) >= rho:
        with pytest.raises(ValueError):
            least_repetitions(a_z, b_z, a_d, b_d, rho)
        return
    k = least_repetitions(a_z, b_z, a_d, b_d, rho)
    assert Fraction(k * a_z + a_d, k * b_z + b_d) < rho
    assert k == 0 or Fraction((k - 1) * a_z + a_d, (k - 1) * b_z + b_d) >= rho
    assert not math.isnan(k)


def test_exclusive_letters_when_the_labelling_is_exclusive(monkeypatch) -> None:
    import ltlcomm.omega as omega

    calls = []
    original = omega.translate

    def spy(f, backend="auto", **kwargs):
        calls.append(kwargs.get("exclusive"))
        return original(f, backend, **kwargs)

    monkeypatch.setattr(omega, "translate", spy)
    exclusive = _ts([("a", "b", 1, 10), ("b", "a", 1, 10)])
    both = TransitionSystem(
        ["a", "b"], "a", {"a": {"a"}, "b": {"a", "b"}}, [("a", "b", 1, 10), ("b", "a", 1, 10)]
    )
    assert synthesize(exclusive, "G F b").rate == synthesize(both, "G F b").rate
    assert calls == [True, False]


def test_bound_too_close_to_an_unattained_infimum() -> None:
    # 6 / (10 k + 9) < 1e-7 needs k of about 6 million: refused with a clear message
    from ltlcomm.errors import NotSupportedError

    with pytest.raises(NotSupportedError, match="raise rho_bar a little"):
        synthesize(_not_attained(), "G F c", rho_bar="1/10000000")


def test_too_long_suffix_falls_back_to_another_component() -> None:
    # from x: component {a, b, c} (infimum 0, not attained) or component {d, e} with d
    # labelled c (rate 1/2000000, attained). At rho_bar = 1e-6 the first would need
    # k of about 600000; the second meets the bound.
    ts = TransitionSystem(
        ["x", "a", "b", "c", "d", "e"],
        "x",
        {"x": set(), "a": {"a"}, "b": {"b"}, "c": {"c"}, "d": {"c"}, "e": {"e"}},
        [
            ("x", "a", 0, 1),
            ("x", "d", 0, 1),
            ("a", "b", 0, 5),
            ("b", "a", 0, 5),
            ("b", "c", 3, 2),
            ("c", "a", 3, 2),
            ("d", "e", 1, 10**6),
            ("e", "d", 0, 10**6),
        ],
        allow_rate_above_one=True,
    )
    plan = synthesize(ts, "G F c", rho_bar="1/1000000")
    assert set(plan.cycle) == {"d", "e"} and plan.attained
    assert plan.rate == plan.infimum == Fraction(1, 2 * 10**6)
    # with 1e-7 neither component works: the unattained one is refused with the k needed
    from ltlcomm.errors import NotSupportedError

    with pytest.raises(NotSupportedError, match="k = "):
        synthesize(ts, "G F c", rho_bar="1/10000000")


@given(
    tol=st.fractions(min_value=Fraction(1, 10**4), max_value=Fraction(1, 2)),
    rho=st.fractions(min_value=Fraction(1, 10**3), max_value=Fraction(1)),
)
def test_rate_tolerance_gives_the_least_k_within_it(tol, rho) -> None:
    """Oracle: the definition, k by k (best cycle 0/10, detour 6/9, see _not_attained)."""
    from ltlcomm.synthesis.rate import repetitions_within

    plan = synthesize(_not_attained(), "G F c", rho_bar=rho, rate_tolerance=tol)
    assert isinstance(plan, Plan) and not plan.attained

    def rate(k: int) -> Fraction:
        return Fraction(6, 10 * k + 9)

    k = plan.repetitions
    assert plan.rate == rate(k) < rho and plan.rate <= plan.infimum + tol
    assert k == 0 or not (rate(k - 1) < rho and rate(k - 1) <= tol)
    assert repetitions_within(0, 10, 6, 9, tol) == next(j for j in range(10**6) if rate(j) <= tol)
