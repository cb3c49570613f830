"""Executors for the per-pair jobs of the abstraction.

Each ordered region pair is an independent job submitted to a
:class:`concurrent.futures.Executor`. :func:`make_executor` picks one from the problem's
``[executor]`` section: a :class:`SerialExecutor` for one job, a process pool otherwise, or
a Dask cluster's executor when a scheduler address is given. Any other executor (threads, a
Dask ``Client.get_executor()``, ...) can be passed to
:func:`~ltlcomm.abstraction.build_transition_system` directly.

Examples
--------
>>> with SerialExecutor() as ex:
...     ex.submit(pow, 2, 10).result()
1024
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Callable, Iterator
from concurrent.futures import Executor, Future, ProcessPoolExecutor
from typing import Any

from ltlcomm.errors import BackendUnavailable

__all__ = ["SerialExecutor", "default_jobs", "make_executor"]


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


@contextlib.contextmanager
def make_executor(jobs: int | None = None, scheduler: str | None = None) -> Iterator[Executor]:
    """Create the executor the problem file asks for, and shut it down afterwards.

    Parameters
    ----------
    jobs : int, optional
        Number of worker processes; ``None`` means :func:`default_jobs`. ``1`` runs the
        jobs in this process (:class:`SerialExecutor`).
    scheduler : str, optional
        Address of a Dask distributed scheduler (``"tcp://host:8786"``); when given, the
        jobs run on that cluster through ``Client.get_executor()`` and `jobs` is ignored.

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
    pool = ProcessPoolExecutor(max_workers=n)
    try:
        yield pool
    finally:
        pool.shutdown(wait=True, cancel_futures=True)
