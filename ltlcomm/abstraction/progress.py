"""Progress reports of a transition-system build.

:func:`~ltlcomm.abstraction.build_transition_system` calls its ``progress`` callback with a
:class:`BuildProgress` after every finished pair (computed or taken from a checkpoint) and
for every warning (a checkpoint that was ignored). :class:`TqdmProgress` shows the events
as a tqdm bar; the CLI uses it when standard error is a terminal.

Examples
--------
>>> event = BuildProgress(3, 12, 40, ("p1", "p2"), True, False, None)
>>> event.fraction
0.25
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import IO, Any

__all__ = ["BuildProgress", "TqdmProgress"]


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
        The pair that just finished; ``None`` for a pure message.
    found : bool or None
        Whether that pair gave a transition.
    from_checkpoint : bool
        The pair's result was read from a checkpoint, not recomputed.
    message : str or None
        A warning for the user (a corrupt or foreign checkpoint that was ignored).
    """

    pairs_done: int
    pairs_total: int
    nodes: int
    pair: tuple[str, str] | None
    found: bool | None
    from_checkpoint: bool
    message: str | None

    @property
    def fraction(self) -> float:
        """``pairs_done / pairs_total``."""
        return self.pairs_done / self.pairs_total if self.pairs_total else 1.0


class TqdmProgress:
    """A progress callback drawing a tqdm bar (pairs) with the nodes grown as postfix.

    Warnings are written above the bar. Call :meth:`close` at the end (or use it as a
    context manager).
    """

    def __init__(self, total: int, *, file: IO[str] | None = None, **tqdm_kwargs: Any) -> None:
        from tqdm import tqdm

        self._bar = tqdm(total=total, unit="pair", file=file, desc="building T", **tqdm_kwargs)

    def __call__(self, event: BuildProgress) -> None:
        if event.message is not None:
            self._bar.write(f"warning: {event.message}")
        if event.pair is not None:
            self._bar.update(event.pairs_done - self._bar.n)
            self._bar.set_postfix(nodes=event.nodes, refresh=False)

    def close(self) -> None:
        """Close the bar."""
        self._bar.close()

    def __enter__(self) -> TqdmProgress:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
