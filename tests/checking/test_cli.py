"""ltlcomm verify, sat, equiv, implies: verdicts, witnesses ``ltlcomm check`` accepts, exit
codes, one-line errors."""

from __future__ import annotations

import io
import json

import numpy as np
import pytest

from ltlcomm.cli import main
from ltlcomm.graphs import TransitionSystem
from ltlcomm.logic import holds, parse_word
from ltlcomm.omega import translate

from .conftest import needs_spot

GRAPH = {
    "states": ["a", "b", "c"],
    "initial": "a",
    "labels": {"b": ["p"], "c": ["q", "r"]},
    "edges": [["a", "b"], ["b", "a"], ["b", "c"], ["c", "c"]],
}


@pytest.fixture
def graph_file(tmp_path):
    path = tmp_path / "g.json"
    path.write_text(json.dumps(GRAPH))
    return path


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def witness_checks(capsys, formula: str, word: str) -> bool:
    code, _, _ = run(capsys, "check", formula, word)
    assert code in (0, 1)
    return code == 0


def test_verify(capsys, graph_file):
    code, out, err = run(capsys, "verify", str(graph_file), "G (q -> G q)")
    assert (code, out) == (0, "holds\n") and "product states" in err
    code, out, _ = run(capsys, "verify", str(graph_file), "G F p")
    lines = out.splitlines()
    assert code == 1 and lines[0] == "violated"
    assert lines[2] == "  prefix: a {}, b {p}" and lines[3] == "  cycle:  c {q, r}"
    trace = lines[4].removeprefix("trace: ")
    assert trace == "true; p; cycle{true}"  # over the formula's atoms: 'ltlcomm check' reads it
    assert not witness_checks(capsys, "G F p", trace)


def test_verify_initial_and_deadlocks(capsys, tmp_path):
    g = {"states": [1, 2, 3], "initial": [1], "edges": [[1, 2], [1, 1]], "labels": {"2": ["p"]}}
    path = tmp_path / "d.json"
    path.write_text(json.dumps(g))
    code, out, _ = run(capsys, "verify", str(path), "G !p")
    assert code == 0 and out.splitlines() == ["holds", "deadlocks (their finite paths are "
                                              "ignored): 2"]  # fmt: skip
    code, out, _ = run(capsys, "verify", str(path), "G !p", "--deadlocks", "stutter")
    assert code == 1 and "cycle:  2 {p}" in out
    code, _, err = run(capsys, "verify", str(path), "G !p", "--deadlocks", "error")
    assert code == 2 and "without successors: 2" in err and "\n" not in err.strip()
    code, out, _ = run(capsys, "verify", str(path), "F p", "--initial", "2", "--deadlocks",
                       "stutter")  # fmt: skip
    assert code == 0
    code, _, err = run(capsys, "verify", str(path), "F p", "--initial", "9")
    assert code == 2 and "'9' is not a state" in err


def test_verify_transition_system(capsys, tmp_path):
    regions = ["p1", "p2", "p3"]
    ts = TransitionSystem(
        regions, "p1", {r: {r} for r in regions},
        [("p1", "p2", 1, 2), ("p2", "p3", 1, 2), ("p3", "p1", 1, 2), ("p2", "p1", 1, 1)],
    )  # fmt: skip
    ts.write(tmp_path / "ts.json")
    code, out, _ = run(capsys, "verify", str(tmp_path / "ts.json"), "G F p1 & G F p2")
    assert (code, out) == (0, "holds\n")
    code, out, _ = run(capsys, "verify", str(tmp_path / "ts.json"), "G F p3")
    assert code == 1 and "cycle:  p1 {p1}, p2 {p2}" in out


def test_verify_with_a_never_claim(capsys, graph_file, tmp_path, monkeypatch):
    bad = tmp_path / "bad.hoa"
    bad.write_text(translate("F G q", "tableau").to_hoa())  # bad: ending in c forever
    code, out, _ = run(capsys, "verify", str(graph_file), str(bad))
    assert (
        code == 1 and "cycle:  c {q, r}" in out and "trace: true; true; cycle{q}" in out
    )  # its atoms
    monkeypatch.setattr("sys.stdin", io.StringIO(translate("F G r & p", "tableau").to_hoa()))
    code, out, _ = run(capsys, "verify", str(graph_file), "-")
    assert (code, out) == (0, "holds\n")  # a is not labelled p: no bad run starts there


def test_formula_from_file_and_stdin(capsys, graph_file, tmp_path, monkeypatch):
    spec = tmp_path / "spec.ltl"
    spec.write_text("G F p\n")
    assert run(capsys, "verify", str(graph_file), str(spec))[0] == 1
    monkeypatch.setattr("sys.stdin", io.StringIO(json.dumps(GRAPH)))
    assert run(capsys, "verify", "-", "F p")[0] == 0
    monkeypatch.setattr("sys.stdin", io.StringIO("F p"))
    code, _, err = run(capsys, "verify", "-", "-")
    assert code == 2 and "only once" in err


@pytest.mark.parametrize(
    ("doc", "message"),
    [
        ("[1, 2]", "JSON object"),
        ('{"states": ["a"], "initial": "a"}', "no 'edges' entry"),
        ('{"states": ["a"], "initial": "b", "edges": []}', "initial = 'b' is not one of"),
        ('{"states": ["a", "a"], "initial": "a", "edges": []}', "listed twice"),
        ('{"states": ["a"], "initial": "a", "edges": [["a"]]}', "edges[0]"),
        ('{"states": ["a"], "initial": "a", "edges": [["a", "z"]]}', "edges[0][1] = 'z'"),
        ('{"states": ["a"], "initial": "a", "edges": [], "labels": {"a": "p"}}', "labels['a']"),
        ('{"states": ["a"], "initial": "a", "edges": [], "labels": {"z": []}}', "'z'"),
        ('{"states": ["a"], "initial": "a", "edges": [], "colour": 1}', "unknown entry"),
        ('{"states": [], "initial": "a", "edges": []}', "non-empty list"),
        ('{"states": [["a"]], "initial": "a", "edges": []}', "string or int"),
        ('{"states": ["a"], "initial": [], "edges": []}', "empty list"),
        ('{"format": "ltlcomm.transition-system", "version": 9}', "version"),
        ("{oops", "not valid JSON at line 1"),
    ],
)
def test_bad_systems(capsys, tmp_path, doc, message):
    path = tmp_path / "s.json"
    path.write_text(doc)
    code, out, err = run(capsys, "verify", str(path), "F p")
    assert code == 2 and out == ""
    assert err.startswith("ltlcomm: error: ") and message in err and str(path) in err
    assert len(err.strip().splitlines()) == 1


def test_missing_system_file(capsys, tmp_path):
    code, _, err = run(capsys, "verify", str(tmp_path / "none.json"), "F p")
    assert code == 2 and err.startswith("ltlcomm: error:")


def test_sat(capsys, tmp_path):
    code, out, _ = run(capsys, "sat", "a U b & G F !b")
    assert code == 0 and out.startswith("satisfiable\nwitness: ")
    assert witness_checks(capsys, "a U b & G F !b", out.splitlines()[1].removeprefix("witness: "))
    assert run(capsys, "sat", "F a & G !a")[:2] == (1, "unsatisfiable\n")
    hoa = tmp_path / "a.hoa"
    hoa.write_text(translate("G F a", "tableau").to_hoa())
    code, out, _ = run(capsys, "sat", str(hoa))
    assert code == 0 and witness_checks(capsys, "G F a", out.splitlines()[1][9:])
    with pytest.raises(SystemExit) as exit_info:
        main(["sat", "a", "--backend", "nope"])
    assert exit_info.value.code == 2 and "invalid choice" in capsys.readouterr().err


def test_equiv_and_implies(capsys, tmp_path):
    assert run(capsys, "equiv", "G F a", "G F F a")[:2] == (0, "equivalent\n")
    code, out, _ = run(capsys, "equiv", "a W b", "a U b")
    assert code == 1 and out.splitlines()[0] == "not equivalent"
    word = out.splitlines()[1].removeprefix("witness (F and not G): ")
    assert witness_checks(capsys, "a W b", word) and not witness_checks(capsys, "a U b", word)
    code, out, _ = run(capsys, "equiv", "a U b", "a W b")
    assert code == 1 and "(G and not F)" in out
    assert run(capsys, "implies", "G a", "F a")[:2] == (0, "implies\n")
    code, out, _ = run(capsys, "implies", "F a", "G a")
    assert code == 1 and out.splitlines()[0] == "does not imply"
    word = out.splitlines()[1].removeprefix("witness (F and not G): ")
    assert witness_checks(capsys, "F a", word) and not witness_checks(capsys, "G a", word)
    code, _, err = run(capsys, "equiv", "a U", "a")
    assert code == 2 and "\n" not in err.strip()


PAIRS = [
    ("a W b", "a U b"),
    ("a U b", "a W b"),
    ("G F a", "G F F a"),
    ("F G a", "G F a"),
    ("G a", "F a"),
    ("F a", "G a"),
    ("G (a -> F b)", "G F b | F G !a"),
    ("G F a", "G F (a & b)"),
    ("b", "a | b"),
    ("F (a & !a)", "G a"),
]


def verdict(capsys, command: str, f: str, g: str) -> tuple[int, str, str | None]:
    """Exit code, verdict line and witness line of ``ltlcomm command f g``."""
    code, out, err = run(capsys, command, f, g)
    assert code in (0, 1), err
    lines = out.splitlines()
    return code, lines[0], lines[1] if len(lines) > 1 else None


@pytest.mark.parametrize(("f", "g"), PAIRS)
@pytest.mark.parametrize("sides", ["hoa-formula", "formula-hoa", "hoa-hoa"])
def test_equiv_and_implies_take_automata_with_the_formulas_verdict(capsys, tmp_path, f, g, sides):
    # oracles: the formula path's verdict, and the semantics of both formulas on the witness
    files = {}
    for name, text in (("F", f), ("G", g)):
        files[name] = tmp_path / f"{name}.hoa"
        files[name].write_text(translate(text, "tableau").to_hoa())
    left = str(files["F"]) if sides.startswith("hoa") else f
    right = str(files["G"]) if sides.endswith("hoa") else g
    for command in ("equiv", "implies"):
        expected = verdict(capsys, command, f, g)
        code, line, witness = verdict(capsys, command, left, right)
        assert (code, line) == expected[:2], (command, left, right)
        assert (witness is None) == (code == 0)
        if witness is None:
            continue
        label, word = witness.split(": ", 1)
        prefix, cycle = parse_word(word)
        in_f, in_g = holds(f, prefix, cycle), holds(g, prefix, cycle)
        assert (in_f, in_g) == ((True, False) if "(F and not G)" in label else (False, True))


def test_one_side_may_come_from_standard_input(capsys, monkeypatch, tmp_path):
    monkeypatch.setattr("sys.stdin", io.StringIO(translate("G F a", "tableau").to_hoa()))
    assert run(capsys, "implies", "G F (a & b)", "-")[:2] == (0, "implies\n")
    monkeypatch.setattr("sys.stdin", io.StringIO(translate("F G a", "tableau").to_hoa()))
    code, out, _ = run(capsys, "equiv", "-", "G F a")
    assert code == 1 and out.startswith("not equivalent\n")
    code, out, err = run(capsys, "equiv", "-", "-")
    assert code == 2 and out == "" and "F and G cannot both be '-'" in err
    assert len(err.strip().splitlines()) == 1


def test_a_malformed_automaton_is_one_line_naming_the_file(capsys, tmp_path):
    bad = tmp_path / "bad.hoa"
    bad.write_text("HOA: v1\nStates: 2\nStart: 5\n--BODY--\n--END--\n")
    for command in ("equiv", "implies"):
        code, out, err = run(capsys, command, "G a", str(bad))
        assert code == 2 and out == ""
        assert err.startswith("ltlcomm: error: ") and str(bad) in err
        assert len(err.strip().splitlines()) == 1


@needs_spot
def test_automata_verdicts_agree_with_spot(capsys, tmp_path):
    import spot

    from ltlcomm.omega import random_automaton

    rng = np.random.default_rng(17)
    counts = {"equivalent": 0, "implies": 0, "neither": 0}
    for j in range(40):
        a = random_automaton(3, 2, density=0.7, acceptance="edges" if j % 2 else "states", seed=rng)
        b = random_automaton(2, 2, density=0.9, seed=rng) if j % 3 else a
        fa, fb = tmp_path / "a.hoa", tmp_path / "b.hoa"
        fa.write_text(a.to_hoa())
        fb.write_text(b.to_hoa())
        sa, sb = spot.automaton(a.to_hoa()), spot.automaton(b.to_hoa())
        sa.purge_unreachable_states()  # Spot 2.13's contains needs trimmed input
        sb.purge_unreachable_states()
        equivalent = spot.are_equivalent(sa, sb)
        implies = spot.contains(sb, sa)  # L(a) within L(b)
        assert run(capsys, "equiv", str(fa), str(fb))[0] == (0 if equivalent else 1), j
        assert run(capsys, "implies", str(fa), str(fb))[0] == (0 if implies else 1), j
        counts["equivalent" if equivalent else "implies" if implies else "neither"] += 1
    assert min(counts.values()) >= 3, counts


@needs_spot
def test_spot_backend(capsys, graph_file):
    code, out, _ = run(capsys, "implies", "F a", "G a", "--backend", "spot")
    assert code == 1 and out.splitlines()[0] == "does not imply"
    word = out.splitlines()[1].removeprefix("witness (F and not G): ")
    assert witness_checks(capsys, "F a", word) and not witness_checks(capsys, "G a", word)
    assert run(capsys, "verify", str(graph_file), "G F p", "--backend", "spot")[0] == 1
    assert run(capsys, "sat", "G F a & F G !a", "--backend", "spot")[:2] == (1, "unsatisfiable\n")
