"""Regenerate the recorded data in automata/ (run by hand; the tests only read the files).

* ``corpus/NN-<name>.hoa``: reference automata made by Spot (``spot.translate(f, "Buchi",
  "state-based", "small", "high")``), each with its formula in the ``name:`` header; the
  paper's formula is ``00-paper.hoa``.
* ``recorded/ltl2tgba/``: what ``ltl2tgba -B -H -f F`` prints (the same Spot call, HOA),
  for the formulas in ``recorded/formulas.txt`` after ltlcomm's renaming of atoms to
  ``p0, p1, ...``; ``index.json`` maps the exact ``-f`` argument to the file.
* ``recorded/ltl2ba/``: never claims for the same formulas, keyed by the exact ``-f``
  argument ltlcomm passes to ``ltl2ba``. LTL2BA is not installed here, so the claims are
  Spot's never-claim output (``aut.to_str("spin")``), which has LTL2BA's layout
  (``if :: ... fi;`` blocks, ``accept_all: skip``).

The stand-in executables in tests/omega/conftest.py replay these files.

Usage: ``.venv/bin/python automata/record.py``
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import spot

from ltlcomm.logic import parse, random_formula, spin_names, to_spin, to_str
from ltlcomm.omega.backends import _renamed

HERE = Path(__file__).resolve().parent
PAPER = "(F p1 & F p2 & F p3 & F p4) & ((G F p1 & G F p2) | (G F p1 & G F p2 & G F p3))"


def classic() -> list[tuple[str, str]]:
    out = [("paper", PAPER)]
    for k in (1, 2, 3, 4, 8):
        out.append((f"gf-conj-{k}", " & ".join(f"G F p{i}" for i in range(1, k + 1))))
    out.append(("until-chain-3", "p1 U (p2 U p3)"))
    out.append(("until-chain-4", "((p1 U p2) U p3) U p4"))
    out.append(("fg-gf-mix", "F G p1 | G F p2"))
    out.append(("fg-and-gf", "F G p1 & G F p2 & G F p3"))
    out.append(("response", "G(p1 -> F p2)"))
    out.append(("response-2", "G(p1 -> F p2) & G(p3 -> F p4)"))
    out.append(("weak-release", "(p1 W p2) R (p3 M p4)"))
    out.append(("false", "p1 & !p1"))
    out.append(("true", "G(p1 | !p1)"))
    return out


def spot_ba(text: str) -> spot.twa_graph:
    return spot.translate(text, "Buchi", "state-based", "small", "high")


def main() -> None:
    corpus = HERE / "corpus"
    corpus.mkdir(exist_ok=True)
    for k, (name, text) in enumerate(classic()):
        aut = spot_ba(text)
        hoa = aut.to_str("hoa")
        # the formula goes to the name: header, as ltl2tgba does; the rest is verbatim
        head, rest = hoa.split("\n", 1)
        named = f'{head}\nname: "{text}"\n{rest}'
        (corpus / f"{k:02d}-{name}.hoa").write_text(named + "\n")
    rng = np.random.default_rng(2024)
    formulas = [text for _, text in classic()]
    for i in range(40):
        atoms = ["a", "b", "c", "d", "e"][: 3 + i % 3]
        formulas.append(str(random_formula(rng, 2 + i % 12, atoms)))
    rec = HERE / "recorded"
    (rec / "ltl2tgba").mkdir(parents=True, exist_ok=True)
    (rec / "ltl2ba").mkdir(parents=True, exist_ok=True)
    (rec / "formulas.txt").write_text("\n".join(formulas) + "\n")
    index_tgba: dict[str, str] = {}
    index_ba: dict[str, str] = {}
    for i, text in enumerate(formulas):
        f = parse(text)
        names = spin_names(f)
        renamed = _renamed(f, names)
        arg_tgba = to_str(renamed)
        arg_ba = to_spin(f, names)
        aut = spot_ba(arg_tgba)
        (rec / "ltl2tgba" / f"{i:03d}.hoa").write_text(aut.to_str("hoa") + "\n")
        (rec / "ltl2ba" / f"{i:03d}.never").write_text(aut.to_str("spin") + "\n")
        index_tgba[arg_tgba] = f"{i:03d}.hoa"
        index_ba[arg_ba] = f"{i:03d}.never"
    (rec / "ltl2tgba" / "index.json").write_text(json.dumps(index_tgba, indent=1) + "\n")
    (rec / "ltl2ba" / "index.json").write_text(json.dumps(index_ba, indent=1) + "\n")


if __name__ == "__main__":
    main()
