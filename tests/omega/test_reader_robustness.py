"""Every reader rejects damaged text with AutomatonFormatError (or NotSupportedError),
never with an internal exception: random edits of valid HOA, never-claim and LBT text;
the inputs that once broke a reader (deep nesting, huge declared sizes, Spot's large
labels, HOA v1.1, --ABORT--); and fuzz tests that bound the CPU time of each input."""

from __future__ import annotations

import time

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ltlcomm.errors import AutomatonError, AutomatonFormatError, NotSupportedError
from ltlcomm.logic import holds, parse, random_word
from ltlcomm.omega import (
    Guard,
    read_hoa,
    read_hoa_all,
    read_lbt,
    read_never,
    spot_available,
    to_hoa,
    translate,
)

AUT = translate("G F a & (b U c)", "tableau")
HOA = AUT.to_hoa()
NEVER = """never { /* a U b */
T0_init:
  if
  :: (b) -> goto accept_all
  :: ((a) && (!(b))) -> goto T0_init
  fi;
accept_all:
  skip
}"""
LBT = "2 1\n0 1 -1\n1 & p0 ! p1\n0 | p1 t\n-1\n1 0 0 -1\n1 t\n-1\n"
PIECES = [
    " ",
    "\n",
    "0",
    "1",
    "-1",
    "[",
    "]",
    "{",
    "}",
    "(",
    ")",
    "&",
    "|",
    "!",
    '"',
    "t",
    "f",
    "@x",
    "State:",
    "--END--",
    "--BODY--",
    "HOA:",
    "::",
    "->",
    "goto",
    "od",
    "fi",
    "Inf(",
    "Fin(0)",
    "/*",
    "99",
    ":",
    ";",
    "p7",
    "e",
    "i",
]


def edits(text: str):
    @st.composite
    def strat(draw):
        out = text
        for _ in range(draw(st.integers(1, 4))):
            pos = draw(st.integers(0, len(out)))
            kind = draw(st.integers(0, 2))
            if kind == 0:
                out = out[:pos] + draw(st.sampled_from(PIECES)) + out[pos:]
            elif kind == 1:
                out = out[:pos] + out[pos + draw(st.integers(1, 8)) :]
            else:
                out = out[:pos]
        return out

    return strat()


@settings(max_examples=150)
@given(edits(HOA))
def test_hoa_reader_is_robust(text):
    try:
        read_hoa(text)
    except (AutomatonFormatError, NotSupportedError) as exc:
        assert "line" in str(exc)


@settings(max_examples=150)
@given(edits(NEVER))
def test_never_reader_is_robust(text):
    try:
        read_never(text)
    except AutomatonFormatError as exc:
        assert exc.line is not None and f"line {exc.line}" in str(exc)


@settings(max_examples=150)
@given(edits(LBT))
def test_lbt_reader_is_robust(text):
    try:
        read_lbt(text)
    except AutomatonFormatError as exc:
        assert exc.line is not None and f"line {exc.line}" in str(exc)


def test_unedited_texts_read():
    assert read_hoa(HOA) == AUT
    assert read_never(NEVER).accepts([{"a"}], [{"b"}])
    assert read_lbt(LBT).accepts([{"p0"}], [{"p1"}])


# --- defects of the readers (issue "trust nothing read from disk"), one test each -----

needs_spot = pytest.mark.skipif(not spot_available(), reason="Spot's Python bindings absent")


def hoa_text(label: str = "t", acceptance: str = "1 Inf(0)", headers: str = "") -> str:
    return (
        f'HOA: v1\nStates: 1\nStart: 0\nAP: 2 "a" "b"\n{headers}Acceptance: {acceptance}\n'
        f"--BODY--\nState: 0 {{0}}\n[{label}] 0\n--END--\n"
    )


def never_text(guard: str) -> str:
    return f"never {{\naccept_init:\n  if\n  :: {guard} -> goto accept_init\n  fi;\n}}\n"


def xor_formula(n: int) -> str:
    return "G F (" + " xor ".join(f"p{i}" for i in range(n)) + ")"


def check_xor_automaton(aut, n: int) -> None:
    # oracle: the LTL semantics, on words whose cycle letter has odd/even parity
    f = parse(xor_formula(n))
    atoms = [f"p{i}" for i in range(n)]
    rng = np.random.default_rng(n)
    for _ in range(12):
        u, v = random_word(rng, atoms, int(rng.integers(0, 3)), int(rng.integers(1, 3)))
        assert aut.accepts(u, v) == holds(f, u, v)


@needs_spot
@pytest.mark.parametrize("fmt", ["hoa", "spin", "lbtt"])
def test_spot_output_for_an_11_way_xor_is_read(fmt):
    # was: RecursionError in all three readers (a 2,048-cube disjunction per label)
    import spot

    aut = spot.translate(xor_formula(11), "Buchi", "state-based", "small", "high")
    text = aut.to_str(fmt)
    atoms = tuple(f"p{i}" for i in range(11))
    if fmt == "hoa":
        got = read_hoa(text)
    elif fmt == "spin":
        got = read_never(text, atoms=atoms)
    else:
        got = read_lbt(text, atoms=atoms)
    check_xor_automaton(got, 11)


@needs_spot
def test_cli_translates_an_11_way_xor_with_spot(capsys):
    from ltlcomm.cli import main

    assert main(["translate", xor_formula(11), "--backend", "spot"]) == 0
    out = capsys.readouterr().out
    check_xor_automaton(read_hoa(out), 11)


def test_deeply_nested_labels_are_read_without_recursion():
    # was: RecursionError at about 330 nested parentheses
    deep = "(" * 500 + "0" + ")" * 500
    assert str(read_hoa(hoa_text(deep)).edges[0].guard) == "a"
    nots = "!(" * 501 + "0" + ")" * 501
    assert str(read_hoa(hoa_text(nots)).edges[0].guard) == "!a"
    alternating = "0 & (1 | " * 500 + "0" + ")" * 500
    assert str(read_hoa(hoa_text(alternating)).edges[0].guard) == "a"
    assert str(read_never(never_text("(" * 500 + "p" + ")" * 500)).edges[0].guard) == "p"
    assert str(read_never(never_text("!(" * 501 + "p" + ")" * 501)).edges[0].guard) == "!p"
    lbt = "1 1\n0 1 0 -1\n0 " + "! " * 2001 + "p0\n-1\n"
    assert str(read_lbt(lbt).edges[0].guard) == "!p0"
    assert str(Guard.parse("(" * 2000 + "a" + ")" * 2000, ("a",))) == "a"


def test_long_acceptance_conditions_are_read():
    # was: RecursionError on 2,000 Inf(0) conjuncts
    conj = "1 " + " & ".join(["Inf(0)"] * 2000)
    assert read_hoa(hoa_text(acceptance=conj)).accepts([], [set()])
    disj = "1 " + " | ".join(["Inf(0)"] * 2000)
    assert read_hoa(hoa_text(acceptance=disj)).accepts([], [set()])
    with pytest.raises(NotSupportedError, match=r"Fin\(0\)"):
        read_hoa(hoa_text(acceptance="1 " + " & ".join(["Inf(0)"] * 2000 + ["Fin(0)"])))


def test_chained_aliases_are_expanded_once():
    # was: each alias used its predecessor twice, so 20 aliases meant 2^20 evaluations
    aliases = "Alias: @a0 0 | 1\n" + "".join(
        f"Alias: @a{i} @a{i - 1} & @a{i - 1} | @a{i - 1}\n" for i in range(1, 41)
    )
    aut = read_hoa(hoa_text("@a40", headers=aliases))
    assert str(aut.edges[0].guard) == "a | b"
    with pytest.raises(AutomatonFormatError, match="defined in terms of itself") as info:
        read_hoa(hoa_text("@x", headers="Alias: @x @y\nAlias: @y !@x\n"))
    assert info.value.line == 6  # where the cycle closes


def test_large_labels_are_refused_with_a_typed_error():
    ap = "AP: 30 " + " ".join(f'"p{i}"' for i in range(30)) + "\n"
    label = " & ".join(f"({2 * i} | {2 * i + 1})" for i in range(15))  # 2^15 cubes
    text = hoa_text(label).replace('AP: 2 "a" "b"\n', ap)
    with pytest.raises(AutomatonFormatError, match="more than 16384 cubes") as info:
        read_hoa(text)
    assert info.value.line == 8


def test_an_lbt_automaton_on_one_line_is_read():
    # was: the tokenizer copied the rest of the line at every token (quadratic)
    n = 512
    states = " ".join(
        f"{i} {int(i == 0)} 0 -1 {(i + 1) % n} & p0 ! p1 {i} ! p0 -1" for i in range(n)
    )
    aut = read_lbt(f"{n} 1 {states}")
    assert aut.num_states == n and len(aut.edges) == 2 * n
    assert aut.accepts([], [{"p0"}]) and not aut.accepts([], [{"p0", "p1"}])


@pytest.mark.parametrize(
    ("text", "line", "match"),
    [
        (
            "HOA: v1\nStates: 100000000\nStart: 0\nAcceptance: 1 Inf(0)\n--BODY--\n"
            "State: 0 {0}\n[t] 0\n--END--\n",
            2,
            "the number of states 100000000 is larger than a text of this size",
        ),
        (
            "HOA: v1\nStart: 2000000000\nAcceptance: 1 Inf(0)\n--BODY--\n--END--\n",
            2,
            "an initial state 2000000000 is larger",
        ),
        ("HOA: v1\nStates: 99999999999\n", 2, "not an HOA integer"),
    ],
)
def test_declared_hoa_sizes_are_checked_against_the_text(text, line, match):
    # was: MemoryError (a list per declared state)
    with pytest.raises(AutomatonFormatError, match=match) as info:
        read_hoa(text)
    assert info.value.line == line


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("1 99999999999 0 1 -1 0 t -1", "declares 99999999999 acceptance sets"),
        ("99999999999 1 0 1 0 -1 0 t -1", "declares 99999999999 states"),
        ("1 1 " + "9" * 5000 + " 1 0 -1 0 t -1", "expected a state number"),
    ],
)
def test_declared_lbt_sizes_are_checked_against_the_text(text, match):
    # was: MemoryError in the degeneralization (a 10^11-bit mask)
    with pytest.raises(AutomatonFormatError, match=match):
        read_lbt(text)


@needs_spot
def test_hoa_version_1_1_is_read():
    # was: "unexpected character '.'" on the version
    import spot

    text = spot.translate("G F a & F G b").to_str("hoa", "1.1")
    assert text.startswith("HOA: v1.1")
    f = parse("G F a & F G b")
    aut = read_hoa(text, generalized=True)
    rng = np.random.default_rng(3)
    for _ in range(30):
        u, v = random_word(rng, ["a", "b"], int(rng.integers(0, 3)), int(rng.integers(1, 3)))
        assert aut.accepts(u, v) == holds(f, u, v)


def test_hoa_version_1_1_additions():
    text = hoa_text(
        "0", headers="properties: !deterministic !complete\nspot.highlight.edges: 1 2\n"
    )
    assert read_hoa(text.replace("HOA: v1", "HOA: v1.1")).accepts([], [{"a"}])
    # letter-based alphabets (Alphabet:) change the meaning: refused, not misread
    with pytest.raises(NotSupportedError, match="Alphabet"):
        read_hoa(hoa_text(headers='Alphabet: 2 "x" "y"\n').replace("v1", "v1.1"))
    with pytest.raises(NotSupportedError, match="version v2"):
        read_hoa(hoa_text().replace("v1", "v2"))


def test_abort_discards_the_automaton_wherever_it_stands():
    one = hoa_text("0")
    mid_label = 'HOA: v1\nStates: 1\nStart: 0\nAP: 1 "a"\nAcceptance: 1 Inf(0)\n--BODY--\n'
    mid_label += "State: 0 {0}\n[0 & --ABORT--\n"
    mid_header = "HOA: v1\nStates: 2\nStart: 0 --ABORT--\n"
    alternating = (
        'HOA: v1\nStates: 2\nStart: 0&1\nAP: 1 "a"\nAcceptance: 1 Inf(0)\n--BODY--\n'
        "State: 0\n[0] 0&1\n--ABORT--\n"
    )
    rabin = "HOA: v1\nStates: 1\nStart: 0\nAcceptance: 2 Fin(0) & Inf(1)\n--BODY--\n--ABORT--\n"
    for aborted in (mid_label, mid_header, alternating, rabin):
        auts = read_hoa_all(aborted + one)
        assert len(auts) == 1 and auts[0] == read_hoa(one)
        assert read_hoa(aborted + one) == read_hoa(one)
    assert read_hoa_all(alternating) == []


# --- fuzz: every reader gives a typed error or a correct result, quickly --------------

TIME_LIMIT = 2.0  # seconds of CPU per input under 100 kB (the bound, generous)


def bounded(read, text):
    """Run ``read(text)``: a typed error or a result, within TIME_LIMIT of CPU time."""
    assert len(text.encode()) < 100_000
    start = time.process_time()
    try:
        result = read(text)
    except (AutomatonFormatError, NotSupportedError) as exc:
        result = exc
    except AutomatonError as exc:  # Guard.parse's own type
        result = exc
    spent = time.process_time() - start
    assert spent < TIME_LIMIT, f"{spent:.2f} s of CPU for an input of {len(text)} characters"
    return result


def noise(text: str):
    """Edits of a valid text: pieces inserted, spans deleted or repeated, bytes flipped."""

    @st.composite
    def strat(draw):
        out = text
        for _ in range(draw(st.integers(1, 6))):
            pos = draw(st.integers(0, len(out)))
            kind = draw(st.integers(0, 4))
            if kind == 0:
                out = out[:pos] + draw(st.sampled_from(PIECES)) + out[pos:]
            elif kind == 1:
                out = out[:pos] + out[pos + draw(st.integers(1, 8)) :]
            elif kind == 2:
                span = out[pos : pos + draw(st.integers(1, 12))]
                out = out[:pos] + span * draw(st.integers(2, 200)) + out[pos:]
            elif kind == 3:
                out = (
                    out[:pos]
                    + draw(st.sampled_from(["(", "!", "& ", "| ", "!("])) * 400
                    + out[pos:]
                )
            else:
                out = out[:pos] + chr(draw(st.integers(0, 0x2FF))) + out[pos + 1 :]
        return out[:90_000]

    return strat()


def checked_hoa(text):
    result = bounded(read_hoa_all, text)
    if isinstance(result, list):
        for aut in result:  # a correct result: it survives a round trip unchanged
            assert read_hoa(to_hoa(aut)) == aut
    return result


@settings(max_examples=120)
@given(noise(HOA) | noise(hoa_text("@a & !(0 | 1)", headers="Alias: @a 0 | !1\n")))
def test_fuzz_hoa(text):
    checked_hoa(text)


@settings(max_examples=120)
@given(noise(NEVER))
def test_fuzz_never(text):
    result = bounded(read_never, text)
    if not isinstance(result, Exception):
        assert result.names[0] and all(e.guard.atoms == result.atoms for e in result.edges)


@settings(max_examples=120)
@given(noise(LBT))
def test_fuzz_lbt(text):
    result = bounded(read_lbt, text)
    if not isinstance(result, Exception):
        assert all(e.guard.atoms == result.atoms for e in result.edges)


@settings(max_examples=120)
@given(noise("(a & !b) | (c & (a | !c)) | !(b & c)"))
def test_fuzz_guard_parse(text):
    result = bounded(lambda t: Guard.parse(t, ("a", "b", "c")), text)
    if isinstance(result, Guard):  # correct: parsing its own printout gives it back
        assert Guard.parse(str(result), ("a", "b", "c")) == result


LBT_GUARD = "| | | & & p0 ! p1 p2 & & ! p0 p1 ! p2 & p3 ! p4 & ! p3 p4"
LBT_ONE_LINE = "512 1 " + " ".join(
    f"{i} {int(i == 0)} 0 -1 {(i + 1) % 512} {LBT_GUARD} {i} ! {LBT_GUARD} -1" for i in range(512)
)


def seeds():
    """Fixed fuzz inputs: the defects above, each under 100 kB, through the same bound."""
    out = [
        ("hoa", hoa_text("(" * 20_000 + "0" + ")" * 20_000)),
        ("hoa", hoa_text(acceptance="1 " + "&".join(["Inf(0)"] * 10_000))),
        (
            "hoa",
            hoa_text(
                "@a20",
                headers="Alias: @a0 0 | 1\n"
                + "".join(
                    f"Alias: @a{i} @a{i - 1} & @a{i - 1} | @a{i - 1}\n" for i in range(1, 21)
                ),
            ),
        ),
        ("hoa", "HOA: v1\nStates: 100000000\nStart: 0\nAcceptance: 1 Inf(0)\n--BODY--\n--END--\n"),
        ("lbt", LBT_ONE_LINE),  # 71 kB on one line: was 10 s and more (quadratic)
        ("lbt", "1 99999999999 0 1 -1 0 t -1"),
        ("never", never_text("!(" * 10_000 + "p" + ")" * 10_000)),
    ]
    if spot_available():
        import spot

        aut = spot.translate(xor_formula(10), "Buchi", "state-based", "small", "high")
        out.append(("hoa", aut.to_str("hoa")))  # 55 kB, 1,024 cubes a label
        out.append(("hoa", spot.translate(xor_formula(8)).to_str("hoa", "1.1")))
        out.append(("lbt", spot.translate(xor_formula(8), "Buchi", "state-based").to_str("lbtt")))
        out.append(("never", spot.translate(xor_formula(8), "Buchi", "state-based").to_str("spin")))
    return out


@pytest.mark.parametrize(("fmt", "text"), seeds(), ids=lambda x: x if len(x) < 8 else None)
def test_fuzz_seeds(fmt, text):
    read = {"hoa": checked_hoa, "never": read_never, "lbt": read_lbt}[fmt]
    if fmt == "hoa":
        read(text)
    else:
        bounded(read, text)
