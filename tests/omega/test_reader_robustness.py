"""Every reader rejects damaged text with AutomatonFormatError (or NotSupportedError),
never with an internal exception: random edits of valid HOA, never-claim and LBT text."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from ltlcomm.errors import AutomatonFormatError, NotSupportedError
from ltlcomm.omega import read_hoa, read_lbt, read_never, translate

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
