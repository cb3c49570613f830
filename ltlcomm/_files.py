"""Reading input files without trusting them: regular files only, a size cap, typed errors.

Every reader of a file that a user or an earlier run handed over (a transition system, a
problem, a plan, a checkpoint) goes through these helpers, so that the usual ways a file
can be wrong end in the reader's own :class:`~ltlcomm.errors.LtlcommError` naming the file
and the position, never in a traceback or a hang:

- a FIFO, a device or a directory in place of the file: refused before anything is read
  (``stat`` first, then ``open`` with ``O_NONBLOCK`` and ``fstat`` again, so a FIFO
  swapped in between cannot block the reader);
- a file larger than ``max_bytes`` (default :data:`MAX_BYTES`): refused unread;
- bytes that are not UTF-8: the error gives the byte offset, line and column;
- JSON that is malformed, nested deeper than ``max_depth`` (default :data:`MAX_DEPTH`)
  or holds an integer too long for Python to convert: the error says which.

A missing or unreadable file stays the :class:`OSError` that ``open`` raises (it already
names the file, and the command line maps it to exit status 2).

Examples
--------
>>> from ltlcomm.errors import ProblemError
>>> load_json(b'{"a": [1, 2]}', error=ProblemError, source="t.json")
{'a': [1, 2]}
>>> load_json(b'{"a": "' + bytes([0xFF]) + b'"}', error=ProblemError, source="bad.json")
Traceback (most recent call last):
...
ltlcomm.errors.ProblemError: bad.json: byte 7 (line 1, column 8) is not UTF-8 ...
"""

from __future__ import annotations

import json
import os
import stat
from pathlib import Path

from ltlcomm.errors import LtlcommError

__all__ = [
    "MAX_BYTES",
    "MAX_DEPTH",
    "check_depth",
    "decode_utf8",
    "load_json",
    "read_bytes",
    "read_text",
]

MAX_BYTES = 256 << 20
"""The default size cap of an input file (256 MiB)."""

MAX_DEPTH = 64
"""The default nesting limit of a JSON document (ltlcomm's own files nest 6 deep)."""


def _kind(mode: int) -> str:
    if stat.S_ISDIR(mode):
        return "a directory"
    if stat.S_ISFIFO(mode):
        return "a FIFO (named pipe)"
    if stat.S_ISSOCK(mode):
        return "a socket"
    if stat.S_ISCHR(mode) or stat.S_ISBLK(mode):
        return "a device"
    return "not a regular file"


def read_bytes(
    path: str | os.PathLike[str],
    *,
    error: type[LtlcommError],
    max_bytes: int = MAX_BYTES,
) -> bytes:
    """The content of the regular file ``path``, at most ``max_bytes`` long.

    Raises
    ------
    error
        (the caller's class) When ``path`` is not a regular file or is too large.
    OSError
        When the file is missing or cannot be opened.
    """
    p = Path(path)
    st = os.stat(p)
    if not stat.S_ISREG(st.st_mode):
        raise error(f"{p}: {_kind(st.st_mode)}, not a regular file; give the path of a file")
    flags = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_CLOEXEC", 0)
    fd = os.open(p, flags)
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode):  # replaced between stat and open
            raise error(f"{p}: {_kind(st.st_mode)}, not a regular file; give the path of a file")
        if st.st_size > max_bytes:
            raise error(f"{p}: {st.st_size} bytes, more than the {max_bytes} this reader accepts")
        chunks = []
        size = 0
        while size <= max_bytes:
            chunk = os.read(fd, min(1 << 20, max_bytes + 1 - size))
            if not chunk:
                break
            chunks.append(chunk)
            size += len(chunk)
        if size > max_bytes:  # the file grew while it was read
            raise error(f"{p}: more than the {max_bytes} bytes this reader accepts")
        return b"".join(chunks)
    finally:
        os.close(fd)


def decode_utf8(data: bytes, *, error: type[LtlcommError], source: str) -> str:
    """``data`` decoded as UTF-8; a bad byte raises ``error`` with its offset and line.

    Examples
    --------
    >>> from ltlcomm.errors import ProblemError
    >>> decode_utf8(b"ok\\n\\xe9", error=ProblemError, source="p.toml")
    Traceback (most recent call last):
    ...
    ltlcomm.errors.ProblemError: p.toml: byte 3 (line 2, column 1) is not UTF-8 ...
    """
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        column = exc.start - (data.rfind(b"\n", 0, exc.start) + 1) + 1
        raise error(
            f"{source}: byte {exc.start} (line {line}, column {column}) is not UTF-8 "
            f"({exc.reason}); save the file as UTF-8"
        ) from None


def read_text(
    path: str | os.PathLike[str],
    *,
    error: type[LtlcommError],
    max_bytes: int = MAX_BYTES,
) -> str:
    """The regular file ``path`` decoded as UTF-8 (see :func:`read_bytes`, :func:`decode_utf8`)."""
    return decode_utf8(
        read_bytes(path, error=error, max_bytes=max_bytes), error=error, source=str(path)
    )


def check_depth(
    value: object, *, error: type[LtlcommError], source: str, max_depth: int = MAX_DEPTH
) -> None:
    """Raise ``error`` when lists and dicts in ``value`` nest deeper than ``max_depth``.

    Iterative, so it is safe on any document ``json.loads`` returned.

    Examples
    --------
    >>> from ltlcomm.errors import ProblemError
    >>> check_depth([[[1]]], error=ProblemError, source="x", max_depth=2)
    Traceback (most recent call last):
    ...
    ltlcomm.errors.ProblemError: x: lists and objects nest more than 2 deep
    """
    stack: list[tuple[object, int]] = [(value, 0)]
    while stack:
        v, d = stack.pop()
        if isinstance(v, dict):
            children: list[object] | tuple[object, ...] = list(v.values())
        elif isinstance(v, list | tuple):
            children = v
        else:
            continue
        if d + 1 > max_depth:
            raise error(f"{source}: lists and objects nest more than {max_depth} deep")
        stack.extend((c, d + 1) for c in children)


def load_json(
    text: str | bytes, *, error: type[LtlcommError], source: str, max_depth: int = MAX_DEPTH
) -> object:
    """Parse JSON text; every way it can fail raises ``error`` naming ``source``.

    Malformed text gives the line and column; nesting deeper than ``max_depth`` (also the
    depth where Python's parser would hit its recursion limit) and numbers Python refuses
    to convert (an integer of more than 4,300 digits) are reported as such.

    Examples
    --------
    >>> from ltlcomm.errors import ProblemError
    >>> load_json("[" * 5000, error=ProblemError, source="deep.json")
    Traceback (most recent call last):
    ...
    ltlcomm.errors.ProblemError: deep.json: lists and objects nest more than 64 deep
    """
    if isinstance(text, bytes):
        text = decode_utf8(text, error=error, source=source)
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise error(
            f"{source}: not valid JSON at line {exc.lineno}, column {exc.colno}: {exc.msg}"
        ) from None
    except RecursionError:
        raise error(f"{source}: lists and objects nest more than {max_depth} deep") from None
    except ValueError as exc:  # e.g. "Exceeds the limit (4300 digits) ..."
        raise error(f"{source}: a value cannot be read: {exc}") from None
    check_depth(data, error=error, source=source, max_depth=max_depth)
    return data
