"""SIGTERM handled like Ctrl-C: an exception that every clean-up path already handles.

:func:`sigterm_as_interrupt` makes the first SIGTERM raise :class:`Terminated` (a
:class:`KeyboardInterrupt`) in the main thread, so ``finally`` blocks run, the process
pool of a build is torn down and no half-written output is left, exactly as for Ctrl-C;
the command line then exits with :data:`EXIT_TERMINATED` (143 = 128 + 15, the shell's
code for SIGTERM). A second SIGTERM during the clean-up is not caught: it ends the process
at once (the pool's workers still die with it, see :mod:`ltlcomm.abstraction.executors`).

Examples
--------
>>> import os, signal, time
>>> before = signal.getsignal(signal.SIGTERM)
>>> try:
...     with sigterm_as_interrupt():
...         os.kill(os.getpid(), signal.SIGTERM)
...         time.sleep(10)  # interrupted at once
... except Terminated:
...     print("terminated")
terminated
>>> signal.getsignal(signal.SIGTERM) is before
True
"""

from __future__ import annotations

import contextlib
import signal
import threading
from collections.abc import Iterator
from types import FrameType

__all__ = ["EXIT_TERMINATED", "Terminated", "sigterm_as_interrupt"]

EXIT_TERMINATED = 128 + signal.SIGTERM


class Terminated(KeyboardInterrupt):
    """Raised in the main thread by SIGTERM inside :func:`sigterm_as_interrupt`."""


@contextlib.contextmanager
def sigterm_as_interrupt() -> Iterator[None]:
    """Within the block, the first SIGTERM raises :class:`Terminated`; the previous
    handler is restored afterwards. Outside the main thread (where Python cannot install
    signal handlers) the block runs unchanged."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def handler(signum: int, frame: FrameType | None) -> None:
        signal.signal(signal.SIGTERM, signal.SIG_DFL)  # a second SIGTERM ends at once
        raise Terminated(f"signal {signum} (SIGTERM)")

    previous = signal.signal(signal.SIGTERM, handler)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)
