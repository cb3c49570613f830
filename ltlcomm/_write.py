"""Atomic output files and up-front checks of output directories.

Every file ltlcomm writes for later reading (``ts.json``, checkpoints, the run's JSON,
report and figures) should go through :func:`atomic_write_bytes` or
:func:`atomic_write_text`. A reader then sees either the previous complete file or the new
complete file, never a truncated, empty or interleaved one, even when several processes
write the same path at once or the writer is killed (``kill -9``, a full disk, Ctrl-C).

How a write works
-----------------
1. A fresh temporary file is created in the destination's directory with
   :func:`tempfile.mkstemp` (``O_CREAT | O_EXCL``, a random name such as
   ``.ts.json.k3j9x2.tmp``, so two writers never share one and a symlink planted at a
   predictable name is never opened).
2. The data is written with :func:`os.write` (looping over partial writes), the file is
   given the usual mode (``0o666`` minus the umask), and :func:`os.fsync` puts it on disk.
3. :func:`os.replace` renames it over the destination (atomic on POSIX and Windows within
   one file system), then the directory itself is fsynced so the rename survives a crash.
4. On *any* failure, including :class:`KeyboardInterrupt`, the temporary file is removed
   and the exception propagates; the old destination file (if any) is untouched.

Symlinks: a symlink *at the destination* is **replaced**, not followed: after the write
the destination is a regular file with the new data, and the file the link pointed to is
untouched (that is what renaming over a directory entry does). Symlinks in the directory
part of the path are followed as usual (the caller chose that directory).

:func:`check_writable_dir` is the up-front check: call it on an output or checkpoint
directory before any expensive work, so that a read-only directory, a file where the
directory should be, or a path under ``/proc`` fails at once with an
:class:`~ltlcomm.errors.OutputError` that names the path and says what to do.

Examples
--------
>>> import tempfile
>>> from pathlib import Path
>>> with tempfile.TemporaryDirectory() as d:
...     p = atomic_write_text(Path(d) / "out.json", '{"a": 1}\\n')
...     p.read_text(), sorted(q.name for q in Path(d).iterdir())
('{"a": 1}\\n', ['out.json'])
"""

from __future__ import annotations

import contextlib
import errno
import os
import stat
import tempfile
import threading
from pathlib import Path

from ltlcomm.errors import OutputError

__all__ = ["atomic_write_bytes", "atomic_write_text", "check_writable_dir"]

_umask_lock = threading.Lock()
_umask_value: int | None = None


def _umask() -> int:
    """The process's umask, read once (from /proc on Linux, else by setting it back)."""
    global _umask_value
    with _umask_lock:
        if _umask_value is None:
            value = None
            with (
                contextlib.suppress(OSError, ValueError),
                open("/proc/self/status", encoding="ascii") as fh,
            ):
                for line in fh:
                    if line.startswith("Umask:"):
                        value = int(line.split()[1], 8)
                        break
            if value is None:  # pragma: no cover - not Linux
                value = os.umask(0o022)
                os.umask(value)
            _umask_value = value
        return _umask_value


def _fsync_dir(directory: Path) -> None:
    flags = os.O_RDONLY | getattr(os, "O_DIRECTORY", 0)
    try:
        fd = os.open(directory, flags)
    except OSError:  # pragma: no cover - e.g. Windows cannot open directories
        return
    try:
        os.fsync(fd)
    except OSError as exc:  # pragma: no cover - file systems without directory fsync
        if exc.errno not in (errno.EINVAL, errno.ENOTSUP, errno.EBADF):
            raise
    finally:
        os.close(fd)


def atomic_write_bytes(path: str | os.PathLike[str], data: bytes) -> Path:
    """Replace the file at `path` by `data`, atomically; return the path.

    Parameters
    ----------
    path : path
        The destination. Its directory must exist (see :func:`check_writable_dir`). A
        symlink at `path` is replaced by the new file; its target is not written.
    data : bytes
        The complete new content.

    Returns
    -------
    pathlib.Path
        `path`.

    Raises
    ------
    OutputError
        `path` is an existing directory.
    OSError
        Writing failed (no space, no permission, ...). The temporary file is gone and the
        previous file at `path`, if any, is unchanged.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> with tempfile.TemporaryDirectory() as d:
    ...     p = atomic_write_bytes(Path(d) / "x.bin", b"\\x00\\x01")
    ...     p.read_bytes()
    b'\\x00\\x01'
    """
    dest = Path(path)
    directory = dest.parent
    if dest.is_dir() and not dest.is_symlink():
        raise OutputError(
            f"cannot write {str(dest)!r}: it is a directory; remove it or choose another "
            "output path"
        )
    view = memoryview(bytes(data))
    tmp: str | None = None
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{dest.name}.", suffix=".tmp", dir=directory)
        try:
            if hasattr(os, "fchmod"):  # mkstemp makes 0o600; give the usual mode
                os.fchmod(fd, 0o666 & ~_umask())
            written = 0
            while written < len(view):
                written += os.write(fd, view[written:])
            os.fsync(fd)
        finally:
            os.close(fd)
        os.replace(tmp, dest)
        tmp = None
        _fsync_dir(directory)
    finally:
        if tmp is not None:
            with contextlib.suppress(OSError):
                os.unlink(tmp)
    return dest


def atomic_write_text(path: str | os.PathLike[str], text: str, encoding: str = "utf-8") -> Path:
    """Replace the file at `path` by `text` (encoded with `encoding`), atomically.

    The same guarantees as :func:`atomic_write_bytes`: a reader sees the old or the new
    complete file, a symlink at `path` is replaced rather than followed, and no temporary
    file is left behind on failure. The text is written as given (no newline
    translation).

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> with tempfile.TemporaryDirectory() as d:
    ...     _ = atomic_write_text(Path(d) / "r.md", "old")
    ...     _ = atomic_write_text(Path(d) / "r.md", "new")
    ...     (Path(d) / "r.md").read_text()
    'new'
    """
    return atomic_write_bytes(path, text.encode(encoding))


def check_writable_dir(path: str | os.PathLike[str], what: str) -> Path:
    """Make sure `path` is (or can be created as) a directory this process can write to.

    Creates the directory (and its parents) if missing, then writes, fsyncs and removes a
    probe file in it, so every reason a later write would fail for (read-only directory or
    file system, no permission, a file or FIFO where the directory should be, a pseudo file
    system such as ``/proc``, a disk that is already full) is found now, before any
    expensive work. (A disk that fills up *during* the work is reported by the write
    itself, which leaves no temporary file.)

    Parameters
    ----------
    path : path
        The directory.
    what : str
        What it is for, used in the message (``"output directory"``,
        ``"checkpoint directory"``).

    Returns
    -------
    pathlib.Path
        `path`.

    Raises
    ------
    OutputError
        The directory cannot be created or written; the message names the path, the
        reason and what to do.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> with tempfile.TemporaryDirectory() as d:
    ...     check_writable_dir(Path(d) / "new" / "out", "output directory").is_dir()
    True
    >>> try:
    ...     check_writable_dir("/proc/ltlcomm-out", "output directory")
    ... except OutputError as exc:
    ...     print("cannot" in str(exc))
    True
    """
    p = Path(path)
    hint = f"choose another {what} or fix its permissions"
    try:
        st = os.stat(p)
    except FileNotFoundError:
        st = None
    except OSError as exc:
        raise OutputError(
            f"cannot use {str(p)!r} as the {what}: {exc.strerror or exc}; {hint}"
        ) from None
    if st is not None and not stat.S_ISDIR(st.st_mode):
        raise OutputError(
            f"cannot use {str(p)!r} as the {what}: it exists and is not a directory; "
            f"remove it or choose another {what}"
        )
    if st is None:
        try:
            p.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise OutputError(
                f"cannot create the {what} {str(p)!r}: {exc.strerror or exc}; {hint}"
            ) from None
    tmp: str | None = None
    try:
        fd, tmp = tempfile.mkstemp(prefix=".ltlcomm-probe.", suffix=".tmp", dir=p)
        try:
            os.write(fd, b"ltlcomm")
            os.fsync(fd)  # a full disk may only tell at fsync
        finally:
            os.close(fd)
    except OSError as exc:
        raise OutputError(
            f"cannot write to the {what} {str(p)!r}: {exc.strerror or exc}; {hint}"
        ) from None
    finally:
        if tmp is not None:
            with contextlib.suppress(OSError):
                os.unlink(tmp)
    return p
