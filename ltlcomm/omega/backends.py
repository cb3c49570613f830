"""Translator backends: Spot's Python bindings and command-line tools.

Every backend returns a :class:`BuchiAutomaton` over the formula's atoms. Command-line
tools run as subprocesses with a timeout; their atoms are renamed to ``p0, p1, ...``
first (so that any atom name works with any tool) and back afterwards, and their output
goes through the same readers as files: HOA for ``ltl2tgba``, never claims for ``ltl2ba``
and ``spin -f``, LBTT for ``lbt``.

Examples
--------
>>> available_backends()[0]
'tableau'
"""

from __future__ import annotations

import shutil
import subprocess
from collections.abc import Sequence

from ltlcomm.errors import (
    AutomatonFormatError,
    BackendError,
    BackendTimeout,
    BackendUnavailable,
    ParameterError,
)
from ltlcomm.logic import Formula, spin_names, to_lbt, to_spin
from ltlcomm.omega.automaton import BuchiAutomaton
from ltlcomm.omega.hoa import read_hoa_all
from ltlcomm.omega.lbt import read_lbt
from ltlcomm.omega.never import read_never
from ltlcomm.omega.relabel import relabel

__all__ = [
    "INSTALL_HINTS",
    "SPOT_OPTIONS",
    "available_backends",
    "run_backend",
    "spot_available",
    "spot_translate",
]

INSTALL_HINTS = {
    "spot": "install Spot's Python bindings: pip install 'ltlcomm[spot]' (the spottl wheel)",
    "ltl2tgba": "install Spot's command-line tools (https://spot.lre.epita.fr/install.html); "
    "ltl2tgba must be on PATH",
    "ltl2ba": "build LTL2BA from its sources (http://www.lsv.fr/~gastin/ltl2ba/) and put "
    "ltl2ba on PATH",
    "spin": "install Spin: apt-get install spin (Debian/Ubuntu)",
    "lbt": "install LBT: apt-get install lbt (Debian/Ubuntu)",
}

_COMMANDS = {"ltl2tgba": "ltl2tgba", "ltl2ba": "ltl2ba", "spin": "spin", "lbt": "lbt"}


def spot_available() -> bool:
    """Whether ``import spot`` works."""
    try:
        import spot  # noqa: F401
    except ImportError:
        return False
    return True


def available_backends() -> list[str]:
    """The backends usable here: always "tableau", plus Spot and the tools on PATH."""
    out = ["tableau"]
    if spot_available():
        out.append("spot")
    out += [name for name, cmd in _COMMANDS.items() if shutil.which(cmd)]
    return out


#: Spot's translation options (``spot.translate`` arguments and ``xargs``). The "high"
#: level's simulation of the state-based automaton (``ba-simul``) loses words on Spot 2.13
#: (``!p1 & ((F p3 R F !p1) W p2)`` rejects ``cycle{!p1 & !p2 & !p3}``); the simulations
#: of the transition-based automaton before degeneralisation stay on.
SPOT_OPTIONS: tuple[tuple[str, ...], str] = (
    ("Buchi", "state-based", "small", "high"),
    "ba-simul=0",
)


def spot_translate(f: Formula | str) -> object:
    """Spot's own automaton (a ``spot.twa_graph``) for ``f``, with :data:`SPOT_OPTIONS`.

    Raises
    ------
    BackendUnavailable
        Spot's Python bindings are not installed.
    """
    try:
        import spot
    except ImportError as exc:
        raise BackendUnavailable(
            f"the Spot backend needs Spot's Python bindings: {INSTALL_HINTS['spot']}"
        ) from exc
    args, xargs = SPOT_OPTIONS
    return spot.translate(str(f), *args, xargs=xargs)


def _spot(f: Formula) -> BuchiAutomaton:
    aut = spot_translate(f)
    auts = read_hoa_all(aut.to_str("hoa"))  # type: ignore[attr-defined]
    assert isinstance(auts[0], BuchiAutomaton)
    return auts[0]


def _run(cmd: Sequence[str], stdin: str | None, timeout: float, backend: str) -> str:
    exe = shutil.which(cmd[0])
    if exe is None:
        raise BackendUnavailable(
            f"backend {backend!r}: {cmd[0]} is not on PATH; {INSTALL_HINTS[backend]}"
        )
    try:
        proc = subprocess.run(
            [exe, *cmd[1:]],
            input=stdin,
            capture_output=True,
            text=True,
            timeout=timeout,
            check=False,
        )
    except subprocess.TimeoutExpired as exc:
        raise BackendTimeout(
            f"backend {backend!r}: {cmd[0]} ran longer than {timeout} s; raise timeout= or "
            "use another backend"
        ) from exc
    if proc.returncode != 0:
        err = (proc.stderr or proc.stdout).strip().splitlines()
        raise BackendError(
            f"backend {backend!r}: {cmd[0]} exited with status {proc.returncode}: "
            f"{err[0] if err else 'no message'}"
        )
    return proc.stdout


def run_backend(backend: str, f: Formula, *, timeout: float = 30.0) -> BuchiAutomaton:
    """Translate ``f`` with ``backend`` ("spot", "ltl2tgba", "ltl2ba", "spin", "lbt").

    The result's atoms are the formula's atoms in the tool's order (call
    :func:`~ltlcomm.omega.relabel.with_atoms` to fix one).

    Raises
    ------
    BackendUnavailable, BackendTimeout, BackendError, AutomatonFormatError
    """
    if backend == "spot":
        return _spot(f)
    if backend not in _COMMANDS:
        raise ParameterError(
            f"unknown backend {backend!r}; choose one of spot, {', '.join(_COMMANDS)}"
        )
    names = spin_names(f)  # atom -> p<i>, in sorted order
    back = {v: k for k, v in names.items()}
    ordered = tuple(names[a] for a in sorted(names))
    try:
        if backend == "ltl2tgba":
            from ltlcomm.logic import to_str

            text = to_str(_renamed(f, names)) if names else str(f)
            out = _run(["ltl2tgba", "-B", "-H", "-f", text], None, timeout, backend)
            auts = read_hoa_all(out)
            if len(auts) != 1:
                raise AutomatonFormatError(
                    f"backend 'ltl2tgba' printed {len(auts)} automata, expected one", line=1
                )
            aut = auts[0]
            assert isinstance(aut, BuchiAutomaton)
        elif backend == "ltl2ba":
            out = _run(["ltl2ba", "-f", to_spin(f, names)], None, timeout, backend)
            aut = read_never(out, atoms=ordered)
        elif backend == "spin":
            out = _run(["spin", "-f", to_spin(f, names)], None, timeout, backend)
            aut = read_never(out, atoms=ordered)
        else:
            out = _run(["lbt"], to_lbt(f, names) + "\n", timeout, backend)
            auts_l = read_lbt(out, atoms=ordered)
            assert isinstance(auts_l, BuchiAutomaton)
            aut = auts_l
    except AutomatonFormatError as exc:
        raise AutomatonFormatError(
            f"backend {backend!r} printed text that cannot be read: {exc}", line=exc.line
        ) from exc
    return relabel(aut, back)


def _renamed(f: Formula, names: dict[str, str]) -> Formula:
    from ltlcomm.logic import Atom, fold

    def combine(node: Formula, kids: tuple[Formula, ...]) -> Formula:
        if isinstance(node, Atom):
            return Atom(names.get(node.name, node.name))
        if not kids:
            return node
        return type(node)(*kids)

    return fold(f, combine)
