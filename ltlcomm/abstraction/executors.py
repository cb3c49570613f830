"""Executors for the per-pair jobs of the abstraction.

Each ordered region pair is an independent job submitted to a
:class:`concurrent.futures.Executor`. :func:`make_executor` picks one from the problem's
``[executor]`` section: a :class:`SerialExecutor` for one job, a process pool otherwise, or
a Dask cluster's executor when a scheduler address is given. Any other executor (threads, a
Dask ``Client.get_executor()``, ...) can be passed to
:func:`~ltlcomm.abstraction.build_transition_system` directly.

Worker processes never outlive the build: the process pool's workers ignore SIGINT (the
parent handles Ctrl-C), exit when their parent dies, even by ``kill -9`` (Linux:
``prctl(PR_SET_PDEATHSIG, SIGTERM)``; everywhere: a watchdog thread that polls
:func:`os.getppid`), and :func:`make_executor` terminates them on every exit path of the
``with`` block that is not a normal end (an error, :class:`KeyboardInterrupt`, SIGTERM
turned into an interrupt by the CLI) instead of waiting for the running pairs.

Examples
--------
>>> with SerialExecutor() as ex:
...     ex.submit(pow, 2, 10).result()
1024
"""

from __future__ import annotations

import contextlib
import multiprocessing
import os
import signal
import sys
import threading
import time
from collections.abc import Callable, Iterator
from concurrent.futures import Executor, Future, ProcessPoolExecutor
from typing import Any

from ltlcomm.errors import BackendUnavailable

__all__ = ["SerialExecutor", "default_jobs", "make_executor", "process_pool", "terminate_pool"]


class SerialExecutor(Executor):
    """Run each submitted call at once, in the calling process and thread.

    ``submit`` returns an already finished :class:`~concurrent.futures.Future` (holding the
    result or the exception). Used for ``jobs = 1``: no worker processes, same results.
    """

    def __init__(self) -> None:
        self._shutdown = False

    def submit(self, fn: Callable[..., Any], /, *args: Any, **kwargs: Any) -> Future[Any]:
        """Call ``fn(*args, **kwargs)`` now; return a finished future with its outcome."""
        if self._shutdown:
            raise RuntimeError("cannot submit to a SerialExecutor after shutdown")
        future: Future[Any] = Future()
        future.set_running_or_notify_cancel()
        try:
            result = fn(*args, **kwargs)
        except BaseException as exc:  # handed to the caller through the future
            if isinstance(exc, KeyboardInterrupt | SystemExit):
                raise
            future.set_exception(exc)
        else:
            future.set_result(result)
        return future

    def shutdown(self, wait: bool = True, *, cancel_futures: bool = False) -> None:
        """Refuse further submissions (there is nothing to wait for)."""
        self._shutdown = True


def default_jobs() -> int:
    """The default number of worker processes: ``os.cpu_count()`` (at least 1)."""
    return max(1, os.cpu_count() or 1)


#: How often a worker's watchdog thread checks that its parent is alive (seconds).
WATCHDOG_INTERVAL = 0.5
_PR_SET_PDEATHSIG = 1  # from <linux/prctl.h>


def _set_parent_death_signal(sig: int) -> bool:
    """Ask Linux to send `sig` to this process when its parent dies; False elsewhere."""
    if not sys.platform.startswith("linux"):
        return False
    try:
        import ctypes

        libc = ctypes.CDLL(None, use_errno=True)
        return int(libc.prctl(_PR_SET_PDEATHSIG, int(sig), 0, 0, 0)) == 0
    except (OSError, AttributeError):  # pragma: no cover - no prctl in this libc
        return False


def _watch_parent(parent: int, interval: float) -> None:
    while True:
        time.sleep(interval)
        if os.getppid() != parent:  # re-parented: the parent is gone
            os._exit(1)


def _worker_init(parent_pid: int, direct_child: bool, relay: Any = None) -> None:
    """Initializer of the pool's worker processes: die with the parent.

    ``direct_child`` says whether the worker's parent is the process that made the pool
    (start methods ``fork`` and ``spawn``); with ``forkserver`` it is the fork server,
    which itself exits when the pool's process does. ``relay``: a multiprocessing queue
    the worker's growing trees report on (:func:`ltlcomm.abstraction.progress.relay_to`).
    """
    if relay is not None:
        from ltlcomm.abstraction.progress import relay_to

        relay_to(relay)
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent handles Ctrl-C
    signal.signal(signal.SIGTERM, signal.SIG_DFL)  # not the CLI's handler, inherited
    _set_parent_death_signal(signal.SIGTERM)
    parent = os.getppid()
    if direct_child and parent != parent_pid:  # the parent died before prctl took effect
        os._exit(1)
    threading.Thread(
        target=_watch_parent,
        args=(parent, WATCHDOG_INTERVAL),
        name="ltlcomm-parent-watchdog",
        daemon=True,
    ).start()


def process_pool(jobs: int, relay: Any = None) -> ProcessPoolExecutor:
    """A process pool of `jobs` workers that die with this process (see the module
    docstring). Use it as a context manager or through :func:`make_executor`, which
    also kills the workers when the block is left by an exception. ``relay``: a
    multiprocessing queue for the workers' tree events (see :func:`_worker_init`).

    Examples
    --------
    >>> with process_pool(1) as pool:
    ...     pool.submit(pow, 2, 8).result()
    256
    """
    ctx = multiprocessing.get_context()
    return ProcessPoolExecutor(
        max_workers=jobs,
        mp_context=ctx,
        initializer=_worker_init,
        initargs=(os.getpid(), ctx.get_start_method() != "forkserver", relay),
    )


def terminate_pool(pool: ProcessPoolExecutor, timeout: float = 5.0) -> None:
    """Cancel the pool's pending jobs and end its workers now, without waiting for the
    running ones: SIGTERM, then SIGKILL for a worker still alive after `timeout` s."""
    # ProcessPoolExecutor has no public handle on its processes; _processes is stable
    # from Python 3.8 to 3.13 (and shutdown() drops it, so read it first).
    procs = list((getattr(pool, "_processes", None) or {}).values())
    manager = getattr(pool, "_executor_manager_thread", None)
    pool.shutdown(wait=False, cancel_futures=True)
    for p in procs:
        with contextlib.suppress(OSError, ValueError, AttributeError):
            p.terminate()
    deadline = time.monotonic() + timeout
    for p in procs:
        with contextlib.suppress(OSError, ValueError, AttributeError, AssertionError):
            p.join(max(0.0, deadline - time.monotonic()))
            if p.is_alive():
                p.kill()
                p.join(1.0)
    # Wait for the pool's manager thread too: it closes its wake-up pipe as it ends. If it
    # were still closing that pipe when the interpreter exits, concurrent.futures' exit
    # hook (which writes to the pipe without a lock, CPython 3.11) could race it and print
    # "OSError: [Errno 9] Bad file descriptor" after our one-line message.
    if isinstance(manager, threading.Thread) and manager is not threading.current_thread():
        manager.join(max(1.0, deadline - time.monotonic()))


@contextlib.contextmanager
def make_executor(
    jobs: int | None = None, scheduler: str | None = None, *, relay: Any = None
) -> Iterator[Executor]:
    """Create the executor the problem file asks for, and shut it down afterwards.

    Parameters
    ----------
    jobs : int, optional
        Number of worker processes; ``None`` means :func:`default_jobs`. ``1`` runs the
        jobs in this process (:class:`SerialExecutor`); more gives a :func:`process_pool`,
        shut down normally at the end of the block and terminated
        (:func:`terminate_pool`) when the block is left by an exception.
    scheduler : str, optional
        Address of a Dask distributed scheduler (``"tcp://host:8786"``); when given, the
        jobs run on that cluster through ``Client.get_executor()`` and `jobs` is ignored.
    relay : multiprocessing queue, optional
        Where a process pool's workers report their growing trees (progress only; a
        serial executor and a Dask cluster ignore it).

    Raises
    ------
    BackendUnavailable
        A scheduler is given but ``dask.distributed`` is not installed.
    """
    if scheduler is not None:
        try:
            from distributed import Client
        except ImportError:  # pragma: no cover - the dev environment has it
            raise BackendUnavailable(
                "executor.scheduler needs dask.distributed: pip install 'ltlcomm[dask]'"
            ) from None
        client = Client(scheduler)
        try:
            yield client.get_executor()
        finally:
            client.close()
        return
    n = default_jobs() if jobs is None else int(jobs)
    if n <= 1:
        yield SerialExecutor()
        return
    pool = process_pool(n, relay)
    try:
        yield pool
    except BaseException:
        # an error, Ctrl-C or SIGTERM: do not wait for the running pairs
        terminate_pool(pool)
        raise
    pool.shutdown(wait=True, cancel_futures=True)
