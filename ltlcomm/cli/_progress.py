"""Where ``ltlcomm build``, ``run`` and ``simulate`` show their progress: standard error.

On a terminal, a build is a tqdm bar of the pairs whose postfix shows the trees in flight
(iterations and nodes), and the simulated runs are a second bar. Anywhere else (a log
file, CI), a :class:`Reporter` writes plain lines instead, each starting with
``ltlcomm [elapsed s]``:

* one line per finished pair: found or not, ``M``, ``k_M``, its search time;
* every ``interval`` seconds (default 5) a status line: pairs done of all, the nodes grown,
  the pairs in flight with their iterations (or the runs checked, in the simulation);
* ``ltlcomm run``: one line per stage as it ends (preflight, build, plan, simulate,
  figures, report) with its time, and one per figure written.

Warnings (``ltlcomm: warning: ...``) are always printed; ``--quiet`` silences the rest.
Standard output keeps the results (the build's table, the run's summary).

Examples
--------
>>> import io
>>> from ltlcomm.abstraction import BuildProgress
>>> out = io.StringIO()
>>> clock = iter([0.0, 1.5]).__next__
>>> log = Reporter(mode="log", file=out, clock=clock)
>>> log.build(BuildProgress(1, 6, 40, ("a", "b"), True, False, None, 3, 25, 0.41))
>>> print(out.getvalue(), end="")
ltlcomm [    1.5 s] pair a -> b: found, M = 3, k_M = 25, 0.41 s (1 of 6 pairs)
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Callable
from typing import IO, TYPE_CHECKING, Any, Literal

from ltlcomm.abstraction.progress import BuildProgress, trees_text

if TYPE_CHECKING:  # pragma: no cover
    from ltlcomm.pipeline import StageProgress

Mode = Literal["bar", "log", "quiet"]

#: Default seconds between two status lines off a terminal.
DEFAULT_INTERVAL = 5.0


def choose_mode(quiet: bool, stream: IO[str] | None = None) -> Mode:
    """``"quiet"`` with ``--quiet``, ``"bar"`` when `stream` (standard error) is a terminal,
    else ``"log"``."""
    if quiet:
        return "quiet"
    stream = sys.stderr if stream is None else stream
    isatty = getattr(stream, "isatty", None)
    return "bar" if callable(isatty) and isatty() else "log"


class Reporter:
    """The progress callbacks of one command: :meth:`build` for a build's
    :class:`~ltlcomm.abstraction.BuildProgress`, :meth:`runs` for the simulated runs,
    :meth:`stage` for the stages of ``ltlcomm run``. Call :meth:`close` at the end (or use
    it as a context manager).

    Parameters
    ----------
    mode : {"bar", "log", "quiet"}
        tqdm bars (a terminal), plain lines (a log), or warnings only.
    file : text stream, optional
        Where to write (default: standard error at the time of the call).
    interval : float
        Seconds between two status lines in ``"log"`` mode.
    clock : callable
        ``() -> seconds``, monotonic (tests pass a fake one).
    """

    def __init__(
        self,
        *,
        mode: Mode,
        file: IO[str] | None = None,
        interval: float = DEFAULT_INTERVAL,
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        self.mode = mode
        self._file = file
        self._interval = interval
        self._clock = clock
        self._t0 = clock()
        self._next_status = self._t0 + interval
        self._bar: Any = None  # the open tqdm bar (pairs or runs)
        self._bar_kind = ""

    @property
    def file(self) -> IO[str]:
        return sys.stderr if self._file is None else self._file

    # --- output ------------------------------------------------------------------------

    def _line(self, text: str, *, now: float | None = None) -> None:
        now = self._clock() if now is None else now
        line = f"ltlcomm [{now - self._t0:7.1f} s] {text}"
        if self._bar is not None:
            self._bar.write(line, file=self.file)
        else:
            print(line, file=self.file, flush=True)

    def _warn(self, message: str) -> None:
        line = f"ltlcomm: warning: {message}"
        if self._bar is not None:
            self._bar.write(line, file=self.file)
        else:
            print(line, file=self.file, flush=True)

    def _status_due(self) -> float | None:
        """The time now when a status line is due (and schedule the next), else None."""
        now = self._clock()
        if now < self._next_status:
            return None
        self._next_status = now + self._interval
        return now

    def _open_bar(self, kind: str, total: int, **kw: Any) -> Any:
        if self._bar_kind != kind:
            self.close()
            if kind == "pairs":
                from ltlcomm.abstraction import TqdmProgress

                self._bar = TqdmProgress(total, file=self.file)
            else:
                from tqdm import tqdm

                self._bar = tqdm(total=total, file=self.file, **kw)
            self._bar_kind = kind
        return self._bar

    def close(self) -> None:
        """Close an open bar."""
        if self._bar is not None:
            self._bar.close()
        self._bar, self._bar_kind = None, ""

    def __enter__(self) -> Reporter:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    @classmethod
    def for_command(cls, args: argparse.Namespace) -> Reporter:
        """The reporter of a command with ``--quiet`` and ``--progress-interval``."""
        return cls(mode=choose_mode(args.quiet), interval=args.progress_interval)

    # --- a build -----------------------------------------------------------------------

    def build(self, event: BuildProgress) -> None:
        """The progress callback of a build."""
        if event.message is not None and self.mode != "bar":
            self._warn(event.message)
            return
        if self.mode == "quiet":
            return
        if self.mode == "bar":
            self._open_bar("pairs", event.pairs_total)(event)
            return
        if event.pair is not None:
            self._line(_pair_line(event))
            return
        now = self._status_due()  # a tree grew: a status line if one is due
        if now is not None:
            self._line(_status_line(event), now=now)

    # --- simulated runs ----------------------------------------------------------------

    def runs(self, done: int, total: int) -> None:
        """The progress callback of a batch of simulated runs (``done`` of ``total``)."""
        if self.mode == "bar":
            bar = self._open_bar("runs", total, desc="simulating", unit="run")
            bar.update(done - bar.n)
        elif self.mode == "log":
            now = self._status_due()
            if now is not None and done < total:
                self._line(f"simulate: {done} of {total} runs checked", now=now)

    # --- the stages of `ltlcomm run` ---------------------------------------------------

    def stage(self, event: StageProgress) -> None:
        """The stage callback of :func:`ltlcomm.pipeline.run`."""
        if self.mode == "quiet":
            return
        if event.phase == "start":
            self.close()
            self._next_status = self._clock() + self._interval
            return
        if event.phase == "step":
            if event.stage == "simulate":
                self.runs(event.done or 0, event.total or 0)
            elif event.stage == "figures":
                self._line(f"figures: wrote {event.detail} ({event.done} of {event.total})")
            return
        self.close()
        detail = f": {event.detail}" if event.detail else ""
        self._line(f"{event.stage} done in {event.seconds or 0.0:.1f} s{detail}")


def _pair_line(event: BuildProgress) -> str:
    """``pair a -> b: found, M = 3, k_M = 25, 0.41 s (1 of 6 pairs)``."""
    assert event.pair is not None
    src, dst = event.pair
    what = (
        f"found, M = {event.communications}, k_M = {event.steps}"
        if event.found
        else "no transition"
    )
    when = "from a checkpoint" if event.from_checkpoint else f"{event.seconds or 0.0:.2f} s"
    return f"pair {src} -> {dst}: {what}, {when} ({event.pairs_done} of {event.pairs_total} pairs)"


def _status_line(event: BuildProgress) -> str:
    """``build: 2 of 6 pairs done, 310 nodes; in flight: a -> c iteration 40/200, 31 nodes``."""
    nodes = event.nodes + sum(t.nodes for t in event.trees)
    text = f"build: {event.pairs_done} of {event.pairs_total} pairs done, {nodes} nodes"
    if event.trees:
        text += f"; in flight: {trees_text(event.trees)}"
    return text
