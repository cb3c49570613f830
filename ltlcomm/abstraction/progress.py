"""Progress reports of a transition-system build.

:func:`~ltlcomm.abstraction.build_transition_system` calls its ``progress`` callback with a
:class:`BuildProgress` after every finished pair (computed or taken from a checkpoint), for
every warning (a checkpoint that was ignored) and, while trees grow, with the state of the
pairs in flight (``kind == "tree"``: iterations and nodes of each growing tree, a few times
a second at most).

Tree events come from :func:`tree_reporter`, which the default solver
(:func:`~ltlcomm.abstraction.solve_pair`) hands to Algorithm 1 as its per-iteration
``progress`` callback. It is throttled where the tree grows (one event per
:data:`TREE_EVENT_INTERVAL` seconds per pair), so progress costs nothing measurable, and it
never touches the search's random streams: progress cannot change T. In a serial build the
events go straight to the build; in a local process pool each worker puts them on a queue
that the build drains while it waits for the pairs; on a Dask cluster there is no relay,
and only the per-pair events (and warnings) are reported.

:class:`TqdmProgress` shows the events as a tqdm bar (the CLI uses it when standard error is
a terminal); the CLI's plain-line log for other cases is :mod:`ltlcomm.cli._progress`.

Examples
--------
>>> event = BuildProgress(3, 12, 40, ("p1", "p2"), True, False, None)
>>> event.fraction, event.kind
(0.25, 'pair')
"""

from __future__ import annotations

import contextlib
import contextvars
import os
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import IO, TYPE_CHECKING, Any, Literal

if TYPE_CHECKING:  # pragma: no cover
    from ltlcomm.reach import RRTProgress

__all__ = [
    "TREE_EVENT_INTERVAL",
    "BuildProgress",
    "TqdmProgress",
    "tree_events",
    "tree_reporter",
]

TreeSink = Callable[["RRTProgress"], None]

#: Seconds between two tree events of one pair (the throttle in the process growing it).
TREE_EVENT_INTERVAL = 0.25


@dataclass(frozen=True)
class BuildProgress:
    """One progress event of a build.

    Parameters
    ----------
    pairs_done, pairs_total : int
        Finished ordered pairs so far (checkpointed ones included), and all of them.
    nodes : int
        Tree nodes grown by Algorithm 1 so far, summed over the finished pairs.
    pair : (str, str) or None
        The pair that just finished; ``None`` for a message or a tree event.
    found : bool or None
        Whether that pair gave a transition.
    from_checkpoint : bool
        The pair's result was read from a checkpoint, not recomputed.
    message : str or None
        A warning for the user (a corrupt or foreign checkpoint that was ignored).
    communications, steps : int or None
        ``M`` and ``k_M`` of the finished pair's transition (None when not found).
    seconds : float or None
        The finished pair's search time (in its worker).
    trees : tuple of RRTProgress
        The last reported state of each pair in flight (iteration, ``N_max``, nodes), in
        the order they started; empty when the solver reports no trees (a custom solver,
        a Dask cluster).
    """

    pairs_done: int
    pairs_total: int
    nodes: int
    pair: tuple[str, str] | None
    found: bool | None
    from_checkpoint: bool
    message: str | None
    communications: int | None = None
    steps: int | None = None
    seconds: float | None = None
    trees: tuple[RRTProgress, ...] = ()

    @property
    def fraction(self) -> float:
        """``pairs_done / pairs_total``."""
        return self.pairs_done / self.pairs_total if self.pairs_total else 1.0

    @property
    def kind(self) -> Literal["pair", "message", "tree"]:
        """``"pair"`` (a pair finished), ``"message"`` (a warning) or ``"tree"`` (the trees
        in flight grew)."""
        if self.pair is not None:
            return "pair"
        return "message" if self.message is not None else "tree"


def trees_text(trees: tuple[RRTProgress, ...], limit: int = 4) -> str:
    """The pairs in flight, one phrase each (at most `limit`, then how many more).

    Examples
    --------
    >>> from ltlcomm.reach import RRTProgress
    >>> trees_text((RRTProgress("p1", "p3", 120, 500, 81, 0),))
    'p1 -> p3 iteration 120/500, 81 nodes'
    >>> trees_text(())
    ''
    """
    parts = [
        f"{t.source} -> {t.target} iteration {t.iteration}/{t.N_max}, {t.nodes} node"
        + ("" if t.nodes == 1 else "s")
        for t in trees[:limit]
    ]
    if len(trees) > limit:
        parts.append(f"{len(trees) - limit} more")
    return "; ".join(parts)


# --- tree events, from where the tree grows ----------------------------------------------

# (the process that set it, the sink): a process forked inside tree_events() (a pool's
# worker) inherits the context, but the sink is its parent's, not its own to call
_sink: contextvars.ContextVar[tuple[int, TreeSink] | None] = contextvars.ContextVar(
    "ltlcomm_tree_sink", default=None
)
_process_sink: TreeSink | None = None  # a pool worker's relay (set by its initializer)


class _Throttled:
    """Pass an event on at most once per ``interval`` seconds (the first one at once)."""

    __slots__ = ("_clock", "_interval", "_next", "_sink")

    def __init__(self, sink: TreeSink, interval: float, clock: Callable[[], float]) -> None:
        self._sink, self._interval, self._clock = sink, interval, clock
        self._next = -float("inf")

    def __call__(self, event: RRTProgress) -> None:
        now = self._clock()
        if now >= self._next:
            self._next = now + self._interval
            self._sink(event)


def tree_reporter(
    interval: float = TREE_EVENT_INTERVAL, clock: Callable[[], float] = time.monotonic
) -> TreeSink | None:
    """The per-iteration ``progress`` callback for one tree, or None when nobody listens.

    Called by a solver in the process that grows the tree. Events go to the sink of
    :func:`tree_events` (this thread, a serial build) or to this worker process's relay
    (a local process pool), at most one per `interval` seconds.
    """
    sink = _process_sink
    if sink is None:
        here = _sink.get()
        sink = here[1] if here is not None and here[0] == os.getpid() else None
    return None if sink is None else _Throttled(sink, interval, clock)


@contextlib.contextmanager
def tree_events(sink: TreeSink | None) -> Iterator[None]:
    """Within the block, :func:`tree_reporter` in this thread reports to `sink`."""
    token = _sink.set(None if sink is None else (os.getpid(), sink))
    try:
        yield
    finally:
        _sink.reset(token)


class QueueRelay:
    """A pool worker's tree sink: puts each event on a multiprocessing queue that the
    build's process drains. Never blocks the worker (the queue's feeder thread writes)."""

    def __init__(self, queue: Any) -> None:
        self._queue = queue
        # progress may be dropped when the worker exits, but the exit never waits for it
        queue.cancel_join_thread()

    def __call__(self, event: RRTProgress) -> None:
        with contextlib.suppress(Exception):  # a closed queue: progress is optional
            self._queue.put_nowait(event)


def relay_to(queue: Any) -> None:
    """Make this (worker) process report its trees to `queue` (see :class:`QueueRelay`)."""
    global _process_sink
    _process_sink = None if queue is None else QueueRelay(queue)


# --- a bar on a terminal -----------------------------------------------------------------


class TqdmProgress:
    """A progress callback drawing a tqdm bar (pairs) with a live postfix: the nodes grown
    so far and the trees in flight (iteration / N_max and nodes of each).

    Warnings are written above the bar. Call :meth:`close` at the end (or use it as a
    context manager).
    """

    def __init__(self, total: int, *, file: IO[str] | None = None, **tqdm_kwargs: Any) -> None:
        from tqdm import tqdm

        tqdm_kwargs.setdefault("desc", "building T")
        self._file = file
        self._bar = tqdm(total=total, unit="pair", file=file, **tqdm_kwargs)

    def __call__(self, event: BuildProgress) -> None:
        if event.message is not None:
            self.write(f"warning: {event.message}")
            return
        nodes = event.nodes + sum(t.nodes for t in event.trees)
        text = f"{nodes} nodes"
        if event.trees:
            text += f" | {trees_text(event.trees, limit=2)}"
        # the postfix first: update() redraws the bar
        self._bar.set_postfix_str(text, refresh=event.kind == "tree")
        if event.pair is not None:
            self._bar.update(event.pairs_done - self._bar.n)

    def write(self, text: str, file: IO[str] | None = None) -> None:
        """Write a line above the bar (into the bar's file: standard error by default)."""
        import sys

        self._bar.write(text, file=file or self._file or sys.stderr)

    def close(self) -> None:
        """Close the bar."""
        self._bar.close()

    def __enter__(self) -> TqdmProgress:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
