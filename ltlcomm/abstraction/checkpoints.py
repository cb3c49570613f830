"""Checkpoints of a transition-system build: one JSON file per finished region pair.

A build with a checkpoint directory writes, after each pair, ``<dir>/pair-<src>--<dst>.json``
atomically (through :func:`ltlcomm._write.atomic_write_text`: a fresh temporary file in the
same directory, fsynced, then :func:`os.replace`), so a file is either absent or complete,
even if the process is killed.

*What a file binds.* Each file carries the format and version, the ordered pair ``(source,
target)``, the *fingerprint* of the problem (a hash of everything that determines T:
plant, sets, map, gain, Algorithm 1 parameters, seed, the pair solver and the ltlcomm
version), the pair's result, and ``sha256``: the SHA-256 of the canonical JSON (sorted
keys, no spaces) of all the other fields. A file whose hash does not match its content (an
edited digit, a truncated or swapped body), that has another format, version or
fingerprint, or names another pair is reported and ignored, and the pair is recomputed.

*What is re-checked before a pair enters T.* The hash is not a signature: anyone who can
write the directory can also recompute it. So a checkpoint is never trusted for what it
claims about the plant:

* a *found* pair is re-certified with :func:`ltlcomm.reach.certify` against the build's own
  plant, map, gain and sets (not the ones stored in the file), after checking that the
  stored trajectory is for this pair, was computed for this job (the same ``A``, ``B``,
  ``W``, ``K`` and initial set) and is in canonical form, and that the weights ``w1 = M``,
  ``w2 = k_M`` are its own (:func:`verify_pair_result`). An edge in T is therefore always
  certified, whatever was written to the directory.
* a *not found* pair cannot be certified without redoing the search. It is reused when its
  file verifies (hash, format, fingerprint, pair) and its result carries the pair's seed
  (:func:`~ltlcomm.abstraction.pair_seed`): then the answer is the one a fresh search with
  the same problem, seed and parameters gives, since the search is deterministic. A file
  edited by hand is caught by its hash; a file forged *with* a recomputed hash can still
  drop an edge. Delete the checkpoints of the pairs reported as not found (or the whole
  directory) to have them searched again.

Files are opened only if they are regular files (no FIFO, device or symlink: a FIFO in
place of a checkpoint is reported, not waited on) and only up to
:data:`MAX_CHECKPOINT_BYTES`.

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

import errno
import hashlib
import json
import os
import stat
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ltlcomm._write import atomic_write_text, check_writable_dir
from ltlcomm.errors import CheckpointError, OutputError

if TYPE_CHECKING:  # pragma: no cover
    from ltlcomm.abstraction.build import PairJob, PairResult

__all__ = [
    "CHECKPOINT_FORMAT",
    "CHECKPOINT_VERSION",
    "MAX_CHECKPOINT_BYTES",
    "CheckpointStore",
    "content_hash",
    "fingerprint",
    "verify_pair_result",
]

CHECKPOINT_FORMAT = "ltlcomm.abstraction-checkpoint"
CHECKPOINT_VERSION = 2
#: Checkpoint files larger than this are not read (a trajectory payload is a few kB to a
#: few MB); they are reported and the pair is recomputed.
MAX_CHECKPOINT_BYTES = 64 * 2**20


def _canonical(data: Any) -> str:
    return json.dumps(data, sort_keys=True, separators=(",", ":"), allow_nan=False)


def fingerprint(data: Mapping[str, Any]) -> str:
    """SHA-256 (hex) of the canonical JSON of ``data`` (sorted keys, no spaces).

    Examples
    --------
    >>> fingerprint({"b": 1, "a": [1.0, 2]}) == fingerprint({"a": [1.0, 2], "b": 1})
    True
    """
    return hashlib.sha256(_canonical(data).encode("utf-8")).hexdigest()


def content_hash(record: Mapping[str, Any]) -> str:
    """The ``sha256`` field of a checkpoint record: the SHA-256 (hex) of the canonical JSON
    of every other field.

    Examples
    --------
    >>> r = {"format": "f", "result": {"found": False}}
    >>> content_hash(r) == content_hash(r | {"sha256": "anything"})
    True
    >>> content_hash(r) == content_hash({"format": "f", "result": {"found": True}})
    False
    """
    return fingerprint({k: v for k, v in record.items() if k != "sha256"})


def _safe(name: str) -> str:
    # Region names are identifiers; keep the file name readable and safe anyway.
    return "".join(c if c.isalnum() or c in "_-" else f"~{ord(c):x}" for c in name)


def _read_regular(path: Path, limit: int) -> bytes | str:
    """The bytes of `path` if it is a regular file of at most `limit` bytes, else a reason.

    ``O_NONBLOCK`` makes opening a FIFO return at once (instead of waiting for a writer),
    ``O_NOFOLLOW`` refuses a symlink, and the type is checked on the open descriptor
    (``fstat``), so nothing can be swapped in between the check and the read.
    """
    flags = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOFOLLOW", 0)
    flags |= getattr(os, "O_NOCTTY", 0) | getattr(os, "O_BINARY", 0)
    try:
        fd = os.open(path, flags)
    except OSError as exc:
        if exc.errno == errno.ELOOP:
            return "is a symbolic link, not a regular file"
        return f"cannot be opened ({exc.strerror or exc})"
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode):
            return "is not a regular file (a FIFO, device or directory)"
        if st.st_size > limit:
            return f"is larger than {limit} bytes"
        chunks, size = [], 0
        while True:
            chunk = os.read(fd, 1 << 20)
            if not chunk:
                break
            size += len(chunk)
            if size > limit:
                return f"is larger than {limit} bytes"
            chunks.append(chunk)
        return b"".join(chunks)
    except OSError as exc:
        return f"cannot be read ({exc.strerror or exc})"
    finally:
        os.close(fd)


class CheckpointStore:
    """The checkpoint files of one build.

    Parameters
    ----------
    directory : path
        Created if missing; checked to be writable at once
        (:func:`ltlcomm._write.check_writable_dir`), before any pair is computed.
    fingerprint : str
        The fingerprint of the problem (see :func:`fingerprint`).

    Raises
    ------
    CheckpointError
        The directory cannot be created or written, or is not a directory; the message
        names it and says what to do.
    """

    def __init__(self, directory: str | os.PathLike[str], fingerprint: str) -> None:
        self.directory = Path(directory)
        self.fingerprint = fingerprint
        try:
            check_writable_dir(self.directory, "checkpoint directory")
        except OutputError as exc:
            raise CheckpointError(str(exc)) from None

    def path(self, source: str, target: str) -> Path:
        """The file of the pair ``(source, target)``."""
        return self.directory / f"pair-{_safe(source)}--{_safe(target)}.json"

    def record(self, source: str, target: str, result: Mapping[str, Any]) -> dict[str, Any]:
        """The JSON object stored for the pair, with its ``sha256`` field."""
        record: dict[str, Any] = {
            "format": CHECKPOINT_FORMAT,
            "version": CHECKPOINT_VERSION,
            "fingerprint": self.fingerprint,
            "source": source,
            "target": target,
            "result": dict(result),
        }
        record["sha256"] = content_hash(record)
        return record

    def save(self, source: str, target: str, result: Mapping[str, Any]) -> Path:
        """Write the pair's result atomically; return the file's path."""
        text = json.dumps(self.record(source, target, result), allow_nan=False)
        return atomic_write_text(self.path(source, target), text)

    def load(self, source: str, target: str) -> tuple[dict[str, Any] | None, str | None]:
        """Return ``(result, None)`` for a valid checkpoint of the pair, ``(None, None)``
        when there is none, and ``(None, warning)`` when the file is corrupt or foreign.

        "Valid" means the file is well formed and bound to this pair and this problem;
        what the result claims is checked by the caller (:func:`verify_pair_result`).
        """
        p = self.path(source, target)
        if not os.path.lexists(p):
            return None, None
        data = _read_regular(p, MAX_CHECKPOINT_BYTES)
        if isinstance(data, str):
            return None, f"checkpoint {p} {data}; ignoring it, recomputing the pair"
        try:
            record = json.loads(data.decode("utf-8"))
        except (UnicodeDecodeError, ValueError, RecursionError) as exc:
            # ValueError: bad JSON, or an integer with more digits than Python converts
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
        try:
            expected = content_hash(record)
        except (TypeError, ValueError, RecursionError):
            return "cannot be hashed (it holds non-finite numbers or is nested too deeply)"
        if record.get("sha256") != expected:
            return "fails its content hash (sha256): it was edited, truncated or swapped"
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


# --- what a reused result must prove ----------------------------------------------------


def _same(a: Any, b: Any) -> bool:
    try:
        return bool(np.array_equal(np.asarray(a, dtype=float), np.asarray(b, dtype=float)))
    except (TypeError, ValueError):
        return False


def _same_poly(d: Any, hs: Any) -> bool:
    if hs is None:
        return d is None
    return isinstance(d, dict) and _same(d.get("A"), hs[0]) and _same(d.get("b"), hs[1])


def verify_pair_result(job: PairJob, result: PairResult, *, exact: bool = False) -> str | None:
    """Check a pair result read from disk against its job; ``None`` if it may enter T.

    A not-found result needs only to be for this job (pair and seed). A found result's
    trajectory must be for this pair and this job (its stored ``A``, ``B``, ``W``,
    ``dt``, ``K`` and initial set equal the job's), in the canonical form
    :meth:`~ltlcomm.reach.Trajectory.to_dict` gives, with the weights ``M``, ``k_M`` it
    implies, and it must pass :func:`ltlcomm.reach.certify` against the job's own plant
    (with ``X`` and ``U``), map, gain, initial set and target set.

    Parameters
    ----------
    job : PairJob
        The pair as this build would compute it.
    result : PairResult
        What the checkpoint says.
    exact : bool
        Certify in exact rational arithmetic (a proof about the stored floats; seconds
        per pair instead of milliseconds).

    Returns
    -------
    str or None
        Why the result cannot be reused, or ``None``.
    """
    if (result.source, result.target, result.seed) != (job.source, job.target, job.seed):
        return (
            f"the result is for ({result.source}, {result.target}, seed {result.seed}), "
            f"not ({job.source}, {job.target}, seed {job.seed})"
        )
    if not result.found:
        return None
    from ltlcomm.geometry import HPolytope
    from ltlcomm.reach import Trajectory, certify

    d = result.trajectory
    if not isinstance(d, dict):
        return "a found pair without a trajectory"
    try:
        traj = Trajectory.from_dict(d)
        canonical = _canonical(traj.to_dict())
    except Exception as exc:  # untrusted data: any failure means "do not reuse"
        return f"its trajectory cannot be read ({type(exc).__name__}: {exc})"
    if (traj.source, traj.target) != (job.source, job.target):
        return (
            f"its trajectory goes {traj.source} -> {traj.target}, not {job.source} -> {job.target}"
        )
    if (int(traj.M), int(traj.k_M)) != (result.communications, result.steps):
        return "its weights do not match its trajectory"
    try:
        same_form = _canonical(d) == canonical
    except (TypeError, ValueError, RecursionError):
        same_form = False
    if not same_form:
        return "its trajectory is not in canonical form (extra, missing or retyped fields)"
    sd = d["system"]
    same_job = (
        _same(sd.get("A"), job.A)
        and _same(sd.get("B"), job.B)
        and sd.get("dt") == job.dt
        and _same_poly(sd.get("W"), job.W)
        and _same(d.get("K"), job.K)
        and _same_poly(d.get("initial_set"), job.initial_set)
    )
    if not same_job:
        return "its trajectory was computed for another plant, gain or initial set"

    def poly(hs: Any) -> HPolytope:
        return HPolytope(hs[0], hs[1])

    try:
        system, workspace = job.plant_and_map()
        report = certify(
            traj,
            system,
            workspace,
            job.K,
            poly(job.initial_set),
            exact=exact,
            target_set=poly(job.target_set),
        )
    except Exception as exc:  # untrusted data: any failure means "do not reuse"
        return f"its trajectory cannot be certified ({type(exc).__name__}: {exc})"
    if not report.ok:
        failed = "; ".join(f"{c.name}: {c.detail}" for c in report.failures)
        return f"its trajectory fails certification ({failed})"
    return None
