"""Tests of ltlcomm._write: atomic outputs and the up-front directory check."""

from __future__ import annotations

import errno
import hashlib
import multiprocessing
import os
import stat
import threading
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ltlcomm._write import atomic_write_bytes, atomic_write_text, check_writable_dir
from ltlcomm.errors import LtlcommError, OutputError
from ltlcomm.graphs import TransitionSystem


def _version(i: int, size: int = 300_000) -> bytes:
    """A self-checking content: a body and its SHA-256, so any partial file is detected."""
    body = (f"writer {i} ".encode() * (size // 10 + 1))[:size]
    return hashlib.sha256(body).hexdigest().encode() + b"\n" + body


def _complete(data: bytes) -> bool:
    digest, _, body = data.partition(b"\n")
    return len(digest) == 64 and hashlib.sha256(body).hexdigest().encode() == digest


def _reader(path: Path, stop: threading.Event, bad: list[str], seen: list[int]) -> None:
    while not stop.is_set():
        try:
            data = path.read_bytes()
        except FileNotFoundError:
            bad.append("missing")  # the file exists before the writers start
            continue
        if not _complete(data):
            bad.append(f"partial ({len(data)} bytes)")
        seen.append(len(data))


def test_round_trip_and_no_leftovers(tmp_path):
    p = tmp_path / "out.json"
    assert atomic_write_text(p, "é\n") == p
    assert p.read_bytes() == "é\n".encode()
    atomic_write_bytes(p, b"")
    assert p.read_bytes() == b"" and [q.name for q in tmp_path.iterdir()] == ["out.json"]


@settings(max_examples=25, deadline=None)
@given(st.binary(max_size=5000), st.binary(max_size=5000))
def test_rewrite_gives_exactly_the_new_bytes(tmp_path_factory, old, new):
    d = tmp_path_factory.mktemp("w")
    atomic_write_bytes(d / "f", old)
    atomic_write_bytes(d / "f", new)
    assert (d / "f").read_bytes() == new and [q.name for q in d.iterdir()] == ["f"]


def test_file_mode_follows_the_umask(tmp_path):
    old = os.umask(0o027)
    try:
        import ltlcomm._write as w

        w._umask_value = None  # read it again
        atomic_write_text(tmp_path / "f", "x")
        assert stat.S_IMODE(os.stat(tmp_path / "f").st_mode) == 0o640
    finally:
        os.umask(old)
        w._umask_value = None


def test_concurrent_thread_writers_never_expose_a_partial_file(tmp_path):
    p = tmp_path / "ts.json"
    atomic_write_bytes(p, _version(0))
    stop, bad, seen = threading.Event(), [], []
    reader = threading.Thread(target=_reader, args=(p, stop, bad, seen))
    reader.start()

    def writer(i: int) -> None:
        for _ in range(15):
            atomic_write_bytes(p, _version(i))

    writers = [threading.Thread(target=writer, args=(i,)) for i in range(1, 5)]
    for t in writers:
        t.start()
    for t in writers:
        t.join()
    stop.set()
    reader.join()
    assert bad == [] and seen
    assert _complete(p.read_bytes())
    assert [q.name for q in tmp_path.iterdir()] == ["ts.json"]


def _process_writer(path: str, i: int, n: int) -> None:
    for _ in range(n):
        atomic_write_bytes(path, _version(i))


def test_concurrent_process_writers_never_expose_a_partial_file(tmp_path):
    p = tmp_path / "plan.json"
    atomic_write_bytes(p, _version(0))
    stop, bad, seen = threading.Event(), [], []
    reader = threading.Thread(target=_reader, args=(p, stop, bad, seen))
    reader.start()
    ctx = multiprocessing.get_context("fork")
    procs = [ctx.Process(target=_process_writer, args=(str(p), i, 15)) for i in range(1, 4)]
    for q in procs:
        q.start()
    for q in procs:
        q.join(60)
    stop.set()
    reader.join()
    assert [q.exitcode for q in procs] == [0, 0, 0]
    assert bad == [] and seen
    assert [q.name for q in tmp_path.iterdir()] == ["plan.json"]


def test_transition_system_write_under_concurrent_writers(tmp_path):
    # the old fixed ts.json.tmp made two writers race (FileNotFoundError) and readers see
    # an empty file
    ts = TransitionSystem(["a", "b"], "a", {"a": {"a"}, "b": {"b"}}, [("a", "b", 1, 2)])
    p = tmp_path / "ts.json"
    errors: list[BaseException] = []

    def writer() -> None:
        try:
            for _ in range(30):
                ts.write(p)
                assert TransitionSystem.read(p) == ts
        except BaseException as exc:  # reported below
            errors.append(exc)

    threads = [threading.Thread(target=writer) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert errors == []
    assert [q.name for q in tmp_path.iterdir()] == ["ts.json"]


# --- symlinks ---------------------------------------------------------------------------


def test_symlink_at_the_destination_is_replaced_not_followed(tmp_path):
    victim = tmp_path / "victim"
    victim.write_text("keep")
    out = tmp_path / "out"
    out.mkdir()
    (out / "plan.json").symlink_to(victim)
    atomic_write_text(out / "plan.json", "new")
    assert victim.read_text() == "keep"
    assert not (out / "plan.json").is_symlink() and (out / "plan.json").read_text() == "new"


def test_symlink_planted_at_the_old_temporary_name_is_untouched(tmp_path):
    victim = tmp_path / "victim"
    victim.write_text("keep")
    (tmp_path / "ts.json.tmp").symlink_to(victim)
    ts = TransitionSystem(["a"], "a", {"a": {"a"}}, [])
    ts.write(tmp_path / "ts.json")
    assert victim.read_text() == "keep"
    assert TransitionSystem.read(tmp_path / "ts.json") == ts


def test_destination_that_is_a_directory(tmp_path):
    (tmp_path / "ts.json").mkdir()
    with pytest.raises(OutputError, match="is a directory"):
        atomic_write_text(tmp_path / "ts.json", "x")
    assert [q.name for q in tmp_path.iterdir()] == ["ts.json"]


# --- failures leave the old file and no temporary file ----------------------------------


def _no_space(fd, data):
    raise OSError(errno.ENOSPC, "No space left on device")


@pytest.mark.parametrize("fail", ["write", "fsync", "replace"])
def test_full_disk_leaves_old_file_and_no_temp(tmp_path, monkeypatch, fail):
    p = tmp_path / "ts.json"
    p.write_text("old complete file")
    if fail == "write":
        monkeypatch.setattr(os, "write", _no_space)
    elif fail == "fsync":
        monkeypatch.setattr(os, "fsync", lambda fd: _no_space(fd, b""))
    else:
        monkeypatch.setattr(os, "replace", lambda a, b: _no_space(0, b""))
    with pytest.raises(OSError) as info:
        atomic_write_text(p, "new " * 10_000)
    assert info.value.errno == errno.ENOSPC
    monkeypatch.undo()
    assert p.read_text() == "old complete file"
    assert [q.name for q in tmp_path.iterdir()] == ["ts.json"]


def test_disk_full_after_some_bytes(tmp_path, monkeypatch):
    real = os.write
    budget = [100]

    def write(fd, data):
        if budget[0] <= 0:
            raise OSError(errno.ENOSPC, "No space left on device")
        n = real(fd, bytes(data[: min(len(data), budget[0], 7)]))  # short writes, too
        budget[0] -= n
        return n

    monkeypatch.setattr(os, "write", write)
    with pytest.raises(OSError):
        atomic_write_text(tmp_path / "new.json", "x" * 1000)
    monkeypatch.undo()
    assert list(tmp_path.iterdir()) == []


def test_short_writes_are_completed(tmp_path, monkeypatch):
    real = os.write
    monkeypatch.setattr(os, "write", lambda fd, data: real(fd, bytes(data[:7])))
    atomic_write_text(tmp_path / "f", "0123456789" * 10)
    monkeypatch.undo()
    assert (tmp_path / "f").read_text() == "0123456789" * 10


def test_interrupt_while_writing_leaves_no_temp(tmp_path, monkeypatch):
    def interrupt(fd, data):
        raise KeyboardInterrupt

    (tmp_path / "report.md").write_text("previous run")
    monkeypatch.setattr(os, "write", interrupt)
    with pytest.raises(KeyboardInterrupt):
        atomic_write_text(tmp_path / "report.md", "new run")
    monkeypatch.undo()
    assert (tmp_path / "report.md").read_text() == "previous run"
    assert [q.name for q in tmp_path.iterdir()] == ["report.md"]


# --- check_writable_dir -----------------------------------------------------------------


def test_creates_missing_directories(tmp_path):
    d = check_writable_dir(tmp_path / "a" / "b", "output directory")
    assert d.is_dir() and list(d.iterdir()) == []


@pytest.mark.parametrize("kind", ["file", "fifo", "proc", "under-a-file"])
def test_unusable_directories_are_named(tmp_path, kind):
    if kind == "file":
        bad = tmp_path / "out"
        bad.write_text("x")
        why = "not a directory"
    elif kind == "fifo":
        bad = tmp_path / "out"
        os.mkfifo(bad)
        why = "not a directory"
    elif kind == "proc":
        bad = Path("/proc/ltlcomm-out")
        why = "cannot create"
    else:
        (tmp_path / "f").write_text("x")
        bad = tmp_path / "f" / "out"
        why = "cannot"
    with pytest.raises(OutputError, match=why) as info:
        check_writable_dir(bad, "output directory")
    msg = str(info.value)
    assert str(bad) in msg and "output directory" in msg and "choose another" in msg
    assert isinstance(info.value, LtlcommError) and isinstance(info.value, OSError)


def _check_as(uid: int, path: Path) -> str:
    """Run check_writable_dir in a forked child with another uid; return its verdict."""
    r, w = os.pipe()
    pid = os.fork()
    if pid == 0:  # pragma: no cover - the child
        try:
            os.close(r)
            os.setgid(uid)
            os.setuid(uid)
            try:
                check_writable_dir(path, "checkpoint directory")
                verdict = "ok"
            except OutputError as exc:
                verdict = f"OutputError: {exc}"
            except BaseException as exc:
                verdict = f"other: {exc!r}"
            os.write(w, verdict.encode())
        finally:
            os._exit(0)
    os.close(w)
    with os.fdopen(r, "rb") as fh:
        verdict = fh.read().decode()
    os.waitpid(pid, 0)
    return verdict


def _check_here(path: Path) -> str:
    try:
        check_writable_dir(path, "checkpoint directory")
    except OutputError as exc:
        return f"OutputError: {exc}"
    return "ok"


def test_read_only_directory():
    import tempfile

    base = Path(tempfile.mkdtemp(prefix="ltlcomm-ro-"))
    try:
        os.chmod(base, 0o755)
        ro = base / "ro"
        ro.mkdir()
        os.chmod(ro, 0o555)
        if os.geteuid() == 0:  # root writes anywhere: check as an unprivileged user
            verdict = _check_as(65534, ro)
            missing = _check_as(65534, ro / "sub")  # and cannot be created there
        else:
            verdict, missing = _check_here(ro), _check_here(ro / "sub")
        assert verdict.startswith("OutputError: cannot write to the checkpoint directory")
        assert str(ro) in verdict and "Permission denied" in verdict
        assert missing.startswith("OutputError: cannot create the checkpoint directory")
        assert list(ro.iterdir()) == []
    finally:
        os.chmod(base / "ro", 0o755)
        for q in sorted(base.rglob("*"), reverse=True):
            q.rmdir() if q.is_dir() else q.unlink()
        base.rmdir()


def test_full_disk_is_found_up_front(tmp_path, monkeypatch):
    monkeypatch.setattr(os, "write", _no_space)
    with pytest.raises(OutputError, match="No space left") as info:
        check_writable_dir(tmp_path, "output directory")
    monkeypatch.undo()
    assert str(tmp_path) in str(info.value) and list(tmp_path.iterdir()) == []


def test_check_leaves_nothing_behind(tmp_path):
    for _ in range(5):
        check_writable_dir(tmp_path, "output directory")
    assert list(tmp_path.iterdir()) == []
