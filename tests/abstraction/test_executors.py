"""Tests of the executors: serial, process pool, Dask."""

from __future__ import annotations

from concurrent.futures import ProcessPoolExecutor

import pytest

from ltlcomm.abstraction import SerialExecutor, default_jobs, make_executor


def test_serial_executor_runs_at_submit():
    calls = []
    with SerialExecutor() as ex:
        f = ex.submit(calls.append, 1)
        assert f.done() and calls == [1]
        g = ex.submit(divmod, 1, 0)
        assert g.done() and isinstance(g.exception(), ZeroDivisionError)
        assert list(ex.map(abs, [-1, -2])) == [1, 2]
    with pytest.raises(RuntimeError, match="after shutdown"):
        ex.submit(abs, 1)


def test_serial_executor_lets_interrupts_through():
    def interrupt():
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        SerialExecutor().submit(interrupt)


def test_make_executor_kinds():
    assert default_jobs() >= 1
    with make_executor(1) as ex:
        assert isinstance(ex, SerialExecutor)
    with make_executor(2) as ex:
        assert isinstance(ex, ProcessPoolExecutor)
        assert ex.submit(pow, 3, 4).result() == 81


def test_make_executor_with_a_dask_scheduler():
    import distributed  # the dask extra is part of the dev install: CI must exercise it

    with (
        distributed.LocalCluster(
            processes=False, n_workers=1, threads_per_worker=1, dashboard_address="127.0.0.1:0"
        ) as cluster,
        make_executor(scheduler=cluster.scheduler_address) as ex,
    ):
        assert ex.submit(pow, 2, 5).result() == 32
