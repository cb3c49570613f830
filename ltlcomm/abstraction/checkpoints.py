"""Checkpoints of a transition-system build: one JSON file per finished region pair.

A build with a checkpoint directory writes, after each pair, ``<dir>/pair-<src>--<dst>.json``
atomically (a temporary file in the same directory, flushed and fsynced, then
:func:`os.replace`), so a file is either absent or complete, even if the process is killed.
Each file carries the format, the ordered pair and the *fingerprint* of the problem (a hash
of everything that determines T: plant, sets, map, gain, Algorithm 1 parameters, seed, the
pair solver and the ltlcomm version). A restarted build reuses the files whose fingerprint
matches and recomputes the other pairs. A file that cannot be read, has another format or
another fingerprint, or names another pair is reported and ignored, never trusted.

Examples
--------
>>> import tempfile
>>> with tempfile.TemporaryDirectory() as d:
...     store = CheckpointStore(d, fingerprint="abc")
...     path = store.save("p1", "p2", {"found": False})
...     path.name, store.load("p1", "p2")
('pair-p1--p2.json', ({'found': False}, None))
>>> with tempfile.TemporaryDirectory() as d:
...     _ = CheckpointStore(d, fingerprint="abc").save("p1", "p2", {"found": False})
...     result, warning = CheckpointStore(d, fingerprint="xyz").load("p1", "p2")
...     result is None, "another problem" in warning
(True, True)
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import tempfile
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from ltlcomm.errors import CheckpointError

__all__ = ["CHECKPOINT_FORMAT", "CHECKPOINT_VERSION", "CheckpointStore", "fingerprint"]

CHECKPOINT_FORMAT = "ltlcomm.abstraction-checkpoint"
CHECKPOINT_VERSION = 1


def fingerprint(data: Mapping[str, Any]) -> str:
    """SHA-256 (hex) of the canonical JSON of ``data`` (sorted keys, no spaces).

    Examples
    --------
    >>> fingerprint({"b": 1, "a": [1.0, 2]}) == fingerprint({"a": [1.0, 2], "b": 1})
    True
    """
    text = json.dumps(data, sort_keys=True, separators=(",", ":"), allow_nan=False)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def _safe(name: str) -> str:
    # Region names are identifiers; keep the file name readable and safe anyway.
    return "".join(c if c.isalnum() or c in "_-" else f"~{ord(c):x}" for c in name)


class CheckpointStore:
    """The checkpoint files of one build.

    Parameters
    ----------
    directory : path
        Created if missing.
    fingerprint : str
        The fingerprint of the problem (see :func:`fingerprint`).

    Raises
    ------
    CheckpointError
        The directory cannot be created or is not a directory.
    """

    def __init__(self, directory: str | os.PathLike[str], fingerprint: str) -> None:
        self.directory = Path(directory)
        self.fingerprint = fingerprint
        try:
            self.directory.mkdir(parents=True, exist_ok=True)
        except (FileExistsError, NotADirectoryError):
            raise CheckpointError(
                f"checkpoint directory {str(self.directory)!r} exists and is not a directory"
            ) from None

    def path(self, source: str, target: str) -> Path:
        """The file of the pair ``(source, target)``."""
        return self.directory / f"pair-{_safe(source)}--{_safe(target)}.json"

    def save(self, source: str, target: str, result: Mapping[str, Any]) -> Path:
        """Write the pair's result atomically; return the file's path."""
        record = {
            "format": CHECKPOINT_FORMAT,
            "version": CHECKPOINT_VERSION,
            "fingerprint": self.fingerprint,
            "source": source,
            "target": target,
            "result": result,
        }
        text = json.dumps(record, allow_nan=False)
        final = self.path(source, target)
        fd, tmp = tempfile.mkstemp(prefix=f".{final.name}.", suffix=".tmp", dir=self.directory)
        try:
            with os.fdopen(fd, "w", encoding="utf-8") as fh:
                fh.write(text)
                fh.flush()
                os.fsync(fh.fileno())
            os.replace(tmp, final)
        except BaseException:
            with contextlib.suppress(OSError):
                os.unlink(tmp)
            raise
        return final

    def load(self, source: str, target: str) -> tuple[dict[str, Any] | None, str | None]:
        """Return ``(result, None)`` for a valid checkpoint of the pair, ``(None, None)``
        when there is none, and ``(None, warning)`` when the file is corrupt or foreign."""
        p = self.path(source, target)
        if not p.exists():
            return None, None
        try:
            record = json.loads(p.read_text(encoding="utf-8"))
        except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
            return None, f"checkpoint {p} is corrupt ({exc}); ignoring it, recomputing the pair"
        why = self._problem(record, source, target)
        if why is not None:
            return None, f"checkpoint {p} {why}; ignoring it, recomputing the pair"
        return dict(record["result"]), None

    def _problem(self, record: Any, source: str, target: str) -> str | None:
        if not isinstance(record, dict):
            return "is not a JSON object"
        if record.get("format") != CHECKPOINT_FORMAT:
            return f"has format {record.get('format')!r}, not {CHECKPOINT_FORMAT!r}"
        if record.get("version") != CHECKPOINT_VERSION:
            return f"has version {record.get('version')!r}, not {CHECKPOINT_VERSION}"
        if record.get("fingerprint") != self.fingerprint:
            return "belongs to another problem (fingerprint mismatch)"
        if (record.get("source"), record.get("target")) != (source, target):
            return (
                f"is for the pair ({record.get('source')!r}, {record.get('target')!r}), "
                f"not ({source!r}, {target!r})"
            )
        if not isinstance(record.get("result"), dict):
            return "has no result object"
        return None

    def clear(self) -> None:
        """Delete this store's pair files (and stale temporary files)."""
        for p in self.directory.glob("pair-*.json"):
            p.unlink()
        for p in self.directory.glob(".pair-*.tmp"):
            p.unlink()
