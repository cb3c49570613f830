"""A real Dask cluster: `dask scheduler` and two `dask worker` processes on 127.0.0.1 (the
distributed package's own command line, separate processes, always stopped at the end);
`ltlcomm build --scheduler tcp://127.0.0.1:PORT` must write a ts.json byte-identical to the
serial build's."""

from __future__ import annotations

import contextlib
import os
import signal
import socket
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

from ltlcomm.cli import main

DASK = Path(sys.executable).parent / "dask"


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def _stop(proc: subprocess.Popen[bytes]) -> None:
    """Stop a process we started and everything it started (its own session)."""
    if proc.poll() is None:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGTERM)
        try:
            proc.wait(timeout=15)
        except subprocess.TimeoutExpired:
            with contextlib.suppress(ProcessLookupError):
                os.killpg(proc.pid, signal.SIGKILL)
            proc.wait(timeout=15)


@contextlib.contextmanager
def dask_cluster(
    tmp: Path, workers: int = 2
) -> Iterator[tuple[str, list[subprocess.Popen[bytes]]]]:
    port = _free_port()
    address = f"tcp://127.0.0.1:{port}"
    log = (tmp / "dask.log").open("wb")
    common = {"stdout": log, "stderr": subprocess.STDOUT, "start_new_session": True}
    procs: list[subprocess.Popen[bytes]] = []
    try:
        procs.append(
            subprocess.Popen(
                [
                    str(DASK),
                    "scheduler",
                    "--host",
                    "127.0.0.1",
                    "--port",
                    str(port),
                    "--no-dashboard",
                    # its HTTP server (health routes) would take 8787 even without the
                    # dashboard, and an in-process LocalCluster of another test would then
                    # warn about the port: a free port instead
                    "--dashboard-address",
                    "127.0.0.1:0",
                ],
                **common,  # type: ignore[arg-type]
            )
        )
        for i in range(workers):
            procs.append(
                subprocess.Popen(
                    [
                        str(DASK),
                        "worker",
                        address,
                        "--nthreads",
                        "1",
                        "--no-dashboard",
                        "--host",
                        "127.0.0.1",
                        "--local-directory",
                        str(tmp / f"w{i}"),
                    ],
                    **common,  # type: ignore[arg-type]
                )
            )
        import distributed

        deadline = time.monotonic() + 120
        while True:
            try:
                with distributed.Client(address, timeout=10) as client:
                    client.wait_for_workers(workers, timeout=60)
                break
            except (OSError, TimeoutError):
                if time.monotonic() > deadline or any(p.poll() is not None for p in procs):
                    raise
                time.sleep(1)
        yield address, procs
    finally:
        for p in reversed(procs):
            _stop(p)
        log.close()


PROBLEM = (Path(__file__).parents[1] / "data" / "three_regions.toml").read_text()


def test_build_on_a_dask_cluster_equals_the_serial_build(tmp_path, capsys):
    assert DASK.exists(), "the dask command line comes with the dev install (distributed)"
    problem = tmp_path / "problem.toml"
    problem.write_text(PROBLEM)
    serial, cluster = tmp_path / "serial", tmp_path / "cluster"
    assert main(["build", str(problem), "--out", str(serial), "--jobs", "1"]) == 0
    with dask_cluster(tmp_path) as (address, _):
        assert main(["build", str(problem), "--out", str(cluster), "--scheduler", address]) == 0
    assert (cluster / "ts.json").read_bytes() == (serial / "ts.json").read_bytes()
    capsys.readouterr()


def test_the_scheduler_comes_from_the_environment(tmp_path, monkeypatch):
    # the address is trusted code: the command line or the environment name it
    from ltlcomm.cli import build_parser

    monkeypatch.setenv("LTLCOMM_SCHEDULER", "tcp://127.0.0.1:1")
    args = build_parser().parse_args(["build", "p.toml", "--out", str(tmp_path)])
    assert args.scheduler == "tcp://127.0.0.1:1"
    monkeypatch.delenv("LTLCOMM_SCHEDULER")
    args = build_parser().parse_args(["build", "p.toml", "--out", str(tmp_path)])
    assert args.scheduler is None


def test_a_worker_killed_mid_build_loses_and_duplicates_no_pair(tmp_path):
    import json

    from ltlcomm.abstraction import BuildProgress, build_transition_system
    from ltlcomm.problem import Problem

    problem = Problem.from_text(PROBLEM.replace("N_max = 200", "N_max = 400"))
    serial, _ = build_transition_system(problem, jobs=1)
    ck = tmp_path / "ck"
    with dask_cluster(tmp_path) as (address, procs):
        killed: list[int] = []

        def progress(event: BuildProgress) -> None:
            if event.pair is not None and not killed:  # after the first finished pair
                os.killpg(procs[1].pid, signal.SIGKILL)  # a worker and its nanny
                killed.append(procs[1].pid)

        ts, report = build_transition_system(
            problem, scheduler=address, progress=progress, checkpoint_dir=ck
        )
    assert killed
    assert ts.to_json() == serial.to_json()
    pairs = [(p.source, p.target) for p in report.pairs]
    assert len(pairs) == len(set(pairs)) == 6
    # every checkpoint is there and valid: a rerun takes all six from them
    assert len(list(ck.glob("pair-*.json"))) == 6
    _, again = build_transition_system(problem, jobs=1, checkpoint_dir=ck)
    assert again.computed == 0 and not again.warnings
    json.loads(next(ck.glob("pair-*.json")).read_text())
