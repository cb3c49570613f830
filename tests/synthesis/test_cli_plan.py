"""`ltlcomm plan TS.json FORMULA --rho-bar R [--objective time]`."""

from __future__ import annotations

import json

import pytest

from ltlcomm.cli import main
from ltlcomm.graphs import TransitionSystem


def _write(tmp_path):
    ts = TransitionSystem(
        ["a", "b", "c"],
        "a",
        {"a": {"a"}, "b": {"b"}, "c": {"c"}},
        [("a", "b", 2, 4), ("b", "a", 2, 4), ("b", "c", 1, 10), ("c", "b", 0, 10)],
    )
    path = tmp_path / "ts.json"
    ts.write(path)
    return str(path)


def test_plan_rate_and_time(tmp_path, capsys) -> None:
    path = _write(tmp_path)
    assert main(["plan", path, "G F b", "--rho-bar", "0.6"]) == 0
    out = capsys.readouterr().out
    assert "b -> c -> b" in out and "1/20" in out
    out_json = tmp_path / "plan.json"
    assert (
        main(
            [
                "plan",
                path,
                "G F b",
                "--rho-bar",
                "0.6",
                "--objective",
                "time",
                "--json",
                str(out_json),
            ]
        )
        == 0
    )
    out = capsys.readouterr().out
    assert "a -> b -> a" in out and "1/2" in out
    data = json.loads(out_json.read_text())
    assert data["objective"] == "time" and data["rate"] == "1/2" and data["rho_bar"] == "3/5"


def test_no_plan_exit_1_with_reason(tmp_path, capsys) -> None:
    path = _write(tmp_path)
    assert main(["plan", path, "G F b", "--rho-bar", "1/20"]) == 1
    out = capsys.readouterr().out
    assert "rate-too-high" in out and "1/20" in out
    assert main(["plan", path, "F G a", "--rho-bar", "0.5"]) == 1
    assert "staying in one region forever" in capsys.readouterr().out


def test_bad_input_exit_2(tmp_path, capsys) -> None:
    path = _write(tmp_path)
    assert main(["plan", path, "G F b", "--objective", "time"]) == 2
    assert "--rho-bar" in capsys.readouterr().err
    assert main(["plan", path, "G F (b", "--rho-bar", "0.5"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("ltlcomm: error:") and len(err.strip().splitlines()) == 1
    assert main(["plan", str(tmp_path / "missing.json"), "G F b"]) == 2
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "nope"}')
    assert main(["plan", str(bad), "G F b"]) == 2
    assert "bad.json" in capsys.readouterr().err
    with pytest.raises(SystemExit) as info:
        main(["plan", path, "G F b", "--rho-bar", "-1"])
    assert info.value.code == 2
    assert "rho_bar must be positive" in capsys.readouterr().err


def test_unknown_atom_is_bad_input(tmp_path, capsys) -> None:
    path = _write(tmp_path)
    for formula, atom in (("G F p9", "p9"), ("G F a & F R1", "R1")):
        assert main(["plan", path, formula, "--rho-bar", "0.6"]) == 2
        err = capsys.readouterr().err.strip()
        assert err.count("\n") == 0 and f"atom {atom}" in err and "its labels: a, b, c" in err


def test_conjunction_of_exclusive_labels_is_not_called_unsatisfiable(tmp_path, capsys) -> None:
    path = _write(tmp_path)
    assert main(["plan", path, "F (a & b)", "--rho-bar", "0.6"]) == 1
    out = capsys.readouterr().out
    assert "is satisfiable" in out and "exclusive" in out and "unsatisfiable" not in out
    # a formula no word satisfies is still called so
    assert main(["plan", path, "F (a & !a)", "--rho-bar", "0.6"]) == 1
    assert "unsatisfiable" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("args", "words"),
    [
        (["--backend", "bogus"], "invalid choice: 'bogus'"),
        (["--rho-bar", "1.5"], "rho_bar must be in (0, 1]"),
        (["--rho-bar", "0.5", "--max-cycle-steps", "0"], "expected a positive integer"),
        (["--rho-bar", "0.5", "--rate-tolerance", "-1"], "expected a positive number"),
    ],
)
def test_bad_options_exit_2_one_line(tmp_path, capsys, args, words) -> None:
    path = _write(tmp_path)
    with pytest.raises(SystemExit) as info:
        main(["plan", path, "G F b", *args])
    assert info.value.code == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and words in err


def _not_attained(tmp_path):
    # a <-> b is free (rate 0); c only through b -> c -> a (2 + 2 communications, 4 + 4
    # steps). G F c: the infimum 0 is approached by (a b)^k b c a, never reached.
    ts = TransitionSystem(
        ["a", "b", "c"],
        "a",
        {"a": {"a"}, "b": {"b"}, "c": {"c"}},
        [("a", "b", 0, 5), ("b", "a", 0, 5), ("b", "c", 2, 4), ("c", "a", 2, 4)],
    )
    path = tmp_path / "na.json"
    ts.write(path)
    return str(path)


def test_least_k_is_said_and_tolerance_and_cap_refine_it(tmp_path, capsys) -> None:
    from fractions import Fraction

    path = _not_attained(tmp_path)
    out = tmp_path / "p.json"
    # default: the least k with 4 / (10 k + 13) < 1/5: k = 1 (4/23)
    assert main(["plan", path, "G F c", "--rho-bar", "0.2", "--json", str(out)]) == 0
    text = capsys.readouterr().out
    assert "not attained" in text and "least repetitions" in text and "shortest" in text
    d = json.loads(out.read_text())
    assert (d["rate"], d["repetitions"]) == ("4/23", 1)
    # within 1/100 of the infimum 0: 4 / (10 k + 13) <= 1/100 iff k >= 38.7: k = 39
    assert (
        main(
            [
                "plan",
                path,
                "G F c",
                "--rho-bar",
                "0.2",
                "--rate-tolerance",
                "0.01",
                "--json",
                str(out),
            ]
        )
        == 0
    )
    d = json.loads(out.read_text())
    assert d["repetitions"] == 39 and Fraction(d["rate"]) == Fraction(4, 403) <= Fraction(1, 100)
    assert Fraction(4, 10 * 38 + 13) > Fraction(1, 100)  # one fewer would not do
    # capped at 100 steps per period: k = 39 takes 403, refused; exit 1 with the reason
    capsys.readouterr()
    argv = [
        "plan",
        path,
        "G F c",
        "--rho-bar",
        "0.2",
        "--rate-tolerance",
        "0.01",
        "--max-cycle-steps",
        "100",
    ]
    assert main(argv) == 1
    out_text = capsys.readouterr().out
    assert "suffix-too-long" in out_text and "max_cycle_steps = 100" in out_text
    # the default suffix (23 steps) fits a cap of 23, not one of 22
    assert main(["plan", path, "G F c", "--rho-bar", "0.2", "--max-cycle-steps", "23"]) == 0
    assert main(["plan", path, "G F c", "--rho-bar", "0.2", "--max-cycle-steps", "22"]) == 1


def test_plan_takes_an_automaton_of_the_specification(tmp_path, capsys, monkeypatch) -> None:
    # the same plan from the formula and from a HOA file (or stdin) of its automaton
    import io

    from ltlcomm.omega import translate

    path = _write(tmp_path)
    assert main(["plan", path, "G F b", "--rho-bar", "0.6"]) == 0
    expected = capsys.readouterr().out
    hoa = tmp_path / "spec.hoa"
    hoa.write_text(translate("G F b", backend="tableau").to_hoa())
    assert main(["plan", path, str(hoa), "--rho-bar", "0.6"]) == 0
    assert capsys.readouterr().out == expected
    monkeypatch.setattr("sys.stdin", io.StringIO(hoa.read_text()))
    assert main(["plan", path, "-", "--rho-bar", "0.6"]) == 0
    assert capsys.readouterr().out == expected
    # an automaton over an atom no state carries is bad input, as a formula's would be
    hoa.write_text(translate("G F zz", backend="tableau").to_hoa())
    assert main(["plan", path, str(hoa)]) == 2
    assert "zz" in capsys.readouterr().err
