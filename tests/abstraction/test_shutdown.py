"""Clean shutdown: pool workers never outlive the build, SIGTERM is handled like Ctrl-C.

The end-to-end tests run the real ``ltlcomm build`` with ``--jobs 2`` in its own process
group on a problem whose pairs each take minutes (``N_max = 100000``), wait until both
workers are busy, then kill or terminate the main process and watch every process of the
group.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import psutil
import pytest

from ltlcomm.abstraction import make_executor
from ltlcomm.abstraction.executors import process_pool

# the shared test problem with pairs that take minutes each (every pair runs all N_max
# iterations: stop_when_found is off)
SLOW = (
    (Path(__file__).parents[1] / "data" / "three_regions.toml")
    .read_text()
    .replace("N_max = 200", "N_max = 100000")
)


def _alive(pid: int) -> bool:
    try:
        return psutil.Process(pid).status() != psutil.STATUS_ZOMBIE
    except psutil.NoSuchProcess:
        return False


def _group(pgid: int) -> list[int]:
    """Live (non-zombie) processes of the process group."""
    out = []
    for p in psutil.process_iter(["pid"]):
        try:
            if os.getpgid(p.pid) == pgid and _alive(p.pid):
                out.append(p.pid)
        except (ProcessLookupError, psutil.NoSuchProcess):
            pass
    return out


def _wait_until(pred, timeout: float, step: float = 0.1) -> float | None:
    """Seconds until ``pred()`` held, or None after `timeout`."""
    start = time.monotonic()
    while time.monotonic() - start < timeout:
        if pred():
            return time.monotonic() - start
        time.sleep(step)
    return None


def _start_build(tmp_path: Path) -> tuple[subprocess.Popen[bytes], list[int]]:
    problem = tmp_path / "slow.toml"
    problem.write_text(SLOW)
    proc = subprocess.Popen(
        [
            *(sys.executable, "-m", "ltlcomm.cli", "build", str(problem), "--jobs", "2"),
            *("--out", str(tmp_path / "out"), "--checkpoint", str(tmp_path / "ck")),
        ],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        start_new_session=True,  # its own process group, like a shell job
    )
    main = psutil.Process(proc.pid)

    def workers() -> list[int]:
        out = []
        try:  # read here, not once after Popen: right after the start it can still be []
            cmd = main.cmdline()
            children = main.children()
        except psutil.Error:
            return []
        if not cmd:
            return []
        for c in children:
            try:  # a child that exited (a zombie) has no command line: skip it
                if c.cmdline() == cmd:
                    out.append(c.pid)
            except psutil.Error:
                pass
        return out

    # (a generous limit: on a loaded 2-core machine the start alone can take 20 s)
    started = _wait_until(lambda: len(workers()) >= 2 or proc.poll() is not None, 180)
    if started is None or proc.poll() is not None:
        for pid in _group(proc.pid):
            os.kill(pid, signal.SIGKILL)
        err = proc.communicate(timeout=10)[1].decode()
        pytest.fail(f"the build did not start two workers (exit {proc.returncode}): {err}")
    time.sleep(0.5)  # both are busy with a pair now
    assert proc.poll() is None, "the build ended before it could be interrupted"
    return proc, workers()


def _cleanup(proc: subprocess.Popen[bytes]) -> None:
    for pid in _group(proc.pid):
        os.kill(pid, signal.SIGKILL)
    proc.wait(10)
    if proc.stderr is not None:
        proc.stderr.close()


def test_kill_9_of_the_main_process_ends_the_workers(tmp_path):
    proc, workers = _start_build(tmp_path)
    try:
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait(10)
        gone = _wait_until(lambda: not any(_alive(w) for w in workers), 5)
        assert gone is not None, f"workers {workers} survived their parent by 5 s"
        assert _wait_until(lambda: _group(proc.pid) == [], 5) is not None, _group(proc.pid)
    finally:
        _cleanup(proc)


@pytest.mark.parametrize(
    ("how", "code", "word"),
    [
        ("SIGTERM to the main process", 143, "terminated"),
        ("Ctrl-C: SIGINT to the whole group", 130, "interrupted"),
    ],
)
def test_sigterm_and_ctrl_c_exit_cleanly_without_orphans(tmp_path, how, code, word):
    proc, workers = _start_build(tmp_path)
    try:
        if how.startswith("SIGTERM"):
            os.kill(proc.pid, signal.SIGTERM)
        else:
            os.killpg(proc.pid, signal.SIGINT)  # what a terminal does
        try:
            got = proc.wait(15)
        except subprocess.TimeoutExpired:
            pytest.fail(f"{how} did not end the build within 15 s")
        err = proc.stderr.read().decode() if proc.stderr else ""
        assert got == code, err
        # one line from the main process; the workers (which ignore SIGINT) print nothing
        assert err.strip() == f"ltlcomm: {word}", err
        assert not any(_alive(w) for w in workers)
        assert _wait_until(lambda: _group(proc.pid) == [], 5) is not None, _group(proc.pid)
        # nothing half-written: no output yet, and no temporary file anywhere
        assert not (tmp_path / "out" / "ts.json").exists()
        assert [p.name for p in tmp_path.rglob("*.tmp")] == []
    finally:
        _cleanup(proc)


# --- in-process checks of the executor ---------------------------------------------------


def _sleep_and_pid(seconds: float) -> int:
    time.sleep(seconds)
    return os.getpid()


def test_pool_is_terminated_when_the_block_is_left_by_an_exception():
    start = time.monotonic()
    with pytest.raises(KeyboardInterrupt), make_executor(2) as ex:
        assert isinstance(ex, ProcessPoolExecutor)
        futures = [ex.submit(_sleep_and_pid, 60) for _ in range(4)]
        _wait_until(lambda: len(ex._processes or {}) == 2, 10)  # type: ignore[attr-defined]
        pids = list(ex._processes)  # type: ignore[attr-defined]
        time.sleep(0.3)
        raise KeyboardInterrupt
    assert time.monotonic() - start < 20  # not the 60 s the running jobs would take
    assert len(pids) == 2 and not any(_alive(p) for p in pids)
    assert all(f.done() for f in futures)


def test_terminated_pool_has_closed_its_wakeup_before_returning():
    # concurrent.futures' exit hook writes to the manager thread's wake-up pipe without a
    # lock; if that thread were still closing the pipe at exit, Ctrl-C printed "Bad file
    # descriptor" after the CLI's one line (seen once in CI). terminate_pool waits for it.
    with pytest.raises(KeyboardInterrupt), make_executor(2) as ex:
        ex.submit(_sleep_and_pid, 60)
        ex.submit(_sleep_and_pid, 60)
        _wait_until(lambda: len(ex._processes or {}) == 2, 10)  # type: ignore[attr-defined]
        manager = ex._executor_manager_thread  # type: ignore[attr-defined]
        wakeup = ex._executor_manager_thread_wakeup  # type: ignore[attr-defined]
        assert manager is not None and manager.is_alive()
        raise KeyboardInterrupt
    assert not manager.is_alive()
    assert wakeup._closed


def test_normal_exit_still_waits_for_the_jobs():
    with make_executor(2) as ex:
        f = ex.submit(_sleep_and_pid, 0.2)
    assert f.done() and f.result() != os.getpid()


def test_workers_ignore_sigint_and_take_the_default_sigterm():
    with process_pool(1) as pool:
        got = pool.submit(_worker_handlers).result()
    assert got == (int(signal.SIG_IGN), int(signal.SIG_DFL))
    assert signal.getsignal(signal.SIGINT) is not signal.SIG_IGN  # the parent's unchanged


def _worker_handlers() -> tuple[int, int]:
    return int(signal.getsignal(signal.SIGINT)), int(signal.getsignal(signal.SIGTERM))


@pytest.mark.parametrize("prctl", [True, False])
def test_worker_dies_when_its_parent_dies(tmp_path, prctl):
    # prctl=False: the portable fallback alone (the watchdog thread polling getppid)
    script = textwrap.dedent(
        f"""
        import os, sys
        from ltlcomm.abstraction import executors
        if not {prctl!r}:
            executors._set_parent_death_signal = lambda sig: False
        pool = executors.process_pool(1)
        print(pool.submit(os.getpid).result(), flush=True)
        os._exit(0)  # no clean-up at all: the worker is left to notice by itself
        """
    )
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    worker = int(out.stdout.split()[0])
    gone = _wait_until(lambda: not _alive(worker), 5)
    if gone is None:
        os.kill(worker, signal.SIGKILL)
    assert gone is not None, "the worker outlived its parent by 5 s"
