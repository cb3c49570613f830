"""Building the transition system T over all ordered pairs of regions (Section 4.3).

For every ordered pair ``(R_i, R_j)``, ``i != j`` (all ``N_I (N_I - 1)`` of them, docs/paper.md,
erratum 5), Algorithm 1 (:func:`ltlcomm.reach.find_transition`) searches a certified
trajectory from the initial set of ``R_i`` into the initial set of ``R_j``; a found pair
becomes the edge ``(s_i, s_j)`` of T with ``w1 = M`` (communications), ``w2 = k_M`` (time
steps) and the trajectory (:meth:`Trajectory.to_dict`) as payload (30).

The pairs are independent jobs (:class:`PairJob`, plain arrays and strings, so they pickle
cheaply and carry no cdd objects) on an injected :class:`concurrent.futures.Executor`.
Each pair's seed is derived from the build's seed and the pair's names
(:func:`pair_seed`), so the result does not depend on which worker runs which pair, or in
which order. With a checkpoint directory, each finished pair is written at once (see
:mod:`ltlcomm.abstraction.checkpoints`), and a restarted build recomputes only the pairs
without a valid checkpoint.
"""

from __future__ import annotations

import contextlib
import dataclasses
import hashlib
import json
import math
import sys
import time
from collections.abc import Callable, Mapping, Sequence
from concurrent.futures import FIRST_COMPLETED, Executor, Future, wait
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from ltlcomm.abstraction.checkpoints import CheckpointStore, fingerprint, verify_pair_result
from ltlcomm.abstraction.executors import make_executor
from ltlcomm.abstraction.progress import BuildProgress, tree_events, tree_reporter
from ltlcomm.abstraction.spec import (
    TRANSITIONS,
    AbstractionSpec,
    SupportsAbstractionSpec,
    as_abstraction_spec,
)
from ltlcomm.errors import CheckpointError, LtlcommError, ProblemError

if TYPE_CHECKING:  # pragma: no cover
    from ltlcomm.abstraction.ondemand import OnDemandGoal
    from ltlcomm.dynamics import LinearSystem
    from ltlcomm.geometry import HPolytope, Workspace
    from ltlcomm.graphs import TransitionSystem
    from ltlcomm.reach import RRTProgress
    from ltlcomm.reach.rrt import ProgressCallback, TransitionResult

__all__ = [
    "BuildReport",
    "PairJob",
    "PairResult",
    "build_transition_system",
    "make_jobs",
    "pair_seed",
    "problem_fingerprint",
    "solve_pair",
]

FloatArray = NDArray[np.float64]
Halfspaces = tuple[FloatArray, FloatArray]
Solver = Callable[["PairJob"], "PairResult"]


def pair_seed(seed: int, source: str, target: str) -> int:
    """The seed of the pair ``(source, target)`` in a build with seed ``seed``.

    A hash of the three, so it is the same in every process and for every scheduling
    order, and different pairs get unrelated streams.

    Examples
    --------
    >>> pair_seed(0, "p1", "p2") == pair_seed(0, "p1", "p2")
    True
    >>> len({pair_seed(0, "p1", "p2"), pair_seed(0, "p2", "p1"), pair_seed(1, "p1", "p2")})
    3
    """
    text = json.dumps([int(seed), source, target])
    return int.from_bytes(hashlib.sha256(text.encode("utf-8")).digest()[:8], "big") >> 1


def _poly(hs: Halfspaces) -> HPolytope:
    from ltlcomm.geometry import HPolytope

    return HPolytope(hs[0], hs[1])


@dataclass(frozen=True, eq=False)
class PairJob:
    """Everything one worker needs for one ordered pair, as plain arrays.

    Sets are ``(A, b)`` pairs of the H-representation ``{x : A x <= b}`` in the state space.
    """

    source: str
    target: str
    seed: int
    A: FloatArray
    B: FloatArray
    dt: float | None
    W: Halfspaces
    X: Halfspaces
    U: Halfspaces | None
    obstacles: tuple[Halfspaces, ...]
    regions: tuple[tuple[str, Halfspaces], ...]
    initial_set: Halfspaces
    target_set: Halfspaces
    K: FloatArray
    rrt: Mapping[str, Any]

    def plant_and_map(self) -> tuple[LinearSystem, Workspace]:
        """The plant and the workspace of this job, rebuilt from its arrays (in the worker
        for Algorithm 1, and again when a checkpoint of the pair is re-certified)."""
        from ltlcomm.dynamics import LinearSystem
        from ltlcomm.geometry import Workspace

        system = LinearSystem(
            self.A,
            self.B,
            _poly(self.W),
            _poly(self.X),
            None if self.U is None else _poly(self.U),
            dt=self.dt,
            require_controllable=False,
        )
        workspace = Workspace(
            _poly(self.X),
            obstacles=[_poly(o) for o in self.obstacles],
            regions={name: _poly(hs) for name, hs in self.regions},
        )
        return system, workspace


@dataclass(frozen=True)
class PairResult:
    """The outcome of Algorithm 1 on one ordered pair.

    Parameters
    ----------
    source, target : str
        The pair.
    seed : int
        The pair's seed (:func:`pair_seed`).
    found : bool
        Whether a certified trajectory was found (the edge exists in T).
    communications, steps : int or None
        ``M`` and ``k_M`` of the trajectory (the edge weights ``w1``, ``w2``).
    trajectory : dict or None
        :meth:`ltlcomm.reach.Trajectory.to_dict` of the trajectory.
    stats : dict
        Statistics of the search (nodes, iterations, rejections, as the reach layer
        reports them).
    seconds : float
        Wall time of the search in the worker.
    from_checkpoint : bool
        The result was read from a checkpoint file.
    """

    source: str
    target: str
    seed: int
    found: bool
    communications: int | None
    steps: int | None
    trajectory: dict[str, Any] | None = field(repr=False)
    stats: dict[str, Any]
    seconds: float
    from_checkpoint: bool = False

    @property
    def nodes(self) -> int:
        """Tree nodes grown (``stats["nodes"]``, 0 if not reported)."""
        v = self.stats.get("nodes", 0)
        return int(v) if isinstance(v, int | float) and not isinstance(v, bool) else 0

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (as stored in checkpoints; ``from_checkpoint`` is not stored)."""
        d = dataclasses.asdict(self)
        d.pop("from_checkpoint")
        return d

    @classmethod
    def from_dict(cls, d: Mapping[str, Any], *, from_checkpoint: bool = False) -> PairResult:
        """Inverse of :meth:`to_dict`; raises :class:`CheckpointError` on a malformed dict."""
        try:
            found = d["found"]
            res = cls(
                source=d["source"],
                target=d["target"],
                seed=d["seed"],
                found=found,
                communications=d["communications"],
                steps=d["steps"],
                trajectory=d["trajectory"],
                stats=dict(d["stats"]),
                seconds=float(d["seconds"]),
                from_checkpoint=from_checkpoint,
            )
        except (KeyError, TypeError, ValueError) as exc:
            raise CheckpointError(f"malformed pair result: {exc!r}") from None
        ok = (
            isinstance(res.source, str)
            and isinstance(res.target, str)
            and isinstance(res.seed, int)
            and isinstance(found, bool)
            and math.isfinite(res.seconds)
        )
        if ok and found:
            ok = (
                isinstance(res.communications, int)
                and isinstance(res.steps, int)
                and res.communications >= 0
                and res.steps >= 1
                and isinstance(res.trajectory, dict)
            )
        if not ok:
            raise CheckpointError(
                "malformed pair result: wrong types or a found pair without weights and trajectory"
            )
        return res


@dataclass(frozen=True)
class BuildReport:
    """What a build did: every pair's result, in the order of the pairs, and totals.

    Parameters
    ----------
    pairs : tuple of PairResult
        All ordered pairs, in region order (``(R1, R2), (R1, R3), ..., (R2, R1), ...``).
    seconds : float
        Wall time of the whole build.
    seed : int
        The build's seed.
    fingerprint : str
        The fingerprint of the problem (what the checkpoints are checked against).
    warnings : tuple of str
        Checkpoints that were ignored, and why.
    transitions : {"all", "on-demand"}
        The build's mode: every pair, or only the pairs a plan could use.
    pairs_total : int or None
        The number of ordered pairs of the problem (None: ``len(pairs)``, a full build).
    """

    pairs: tuple[PairResult, ...]
    seconds: float
    seed: int
    fingerprint: str
    warnings: tuple[str, ...] = ()
    transitions: str = "all"
    pairs_total: int | None = None

    @property
    def pairs_computed(self) -> int:
        """Pairs whose result this build has (computed now or read from checkpoints)."""
        return len(self.pairs)

    @property
    def found(self) -> tuple[PairResult, ...]:
        """The pairs that became edges of T."""
        return tuple(p for p in self.pairs if p.found)

    @property
    def computed(self) -> int:
        """Pairs computed in this run (not read from checkpoints)."""
        return sum(not p.from_checkpoint for p in self.pairs)

    @property
    def nodes(self) -> int:
        """Tree nodes grown over all pairs."""
        return sum(p.nodes for p in self.pairs)

    def table(self) -> str:
        """A plain-text table of the pairs: found, M, k_M, nodes, time.

        Examples
        --------
        >>> r = PairResult("p1", "p2", 7, True, 3, 25, {}, {"nodes": 40}, 0.5)
        >>> print(BuildReport((r,), 0.6, 0, "f").table())
        source  target  found  M  k_M  nodes  time [s]
        p1      p2      yes    3   25     40      0.50
        1 of 1 pairs found, 0 from checkpoints, 40 nodes, 0.6 s
        """
        head = ("source", "target", "found", "M", "k_M", "nodes", "time [s]")
        rows = []
        for p in self.pairs:
            rows.append(
                (
                    p.source,
                    p.target,
                    "yes" if p.found else "no",
                    "-" if p.communications is None else str(p.communications),
                    "-" if p.steps is None else str(p.steps),
                    str(p.nodes),
                    f"{p.seconds:.2f}" + (" (checkpoint)" if p.from_checkpoint else ""),
                )
            )
        widths = [
            max(len(h), *(len(r[i]) for r in rows)) if rows else len(h) for i, h in enumerate(head)
        ]
        left = (True, True, True, False, False, False, False)

        def fmt(cells: Sequence[str]) -> str:
            out = [
                c.ljust(w) if lj else c.rjust(w)
                for c, w, lj in zip(cells, widths, left, strict=True)
            ]
            return "  ".join(out).rstrip()

        lines = [fmt(head), *(fmt(r) for r in rows)]
        reused = len(self.pairs) - self.computed
        total = len(self.pairs) if self.pairs_total is None else self.pairs_total
        of = "" if total == len(self.pairs) else f" ({total} pairs in all, {self.transitions})"
        lines.append(
            f"{len(self.found)} of {len(self.pairs)} pairs found{of}, {reused} from "
            f"checkpoints, {self.nodes} nodes, {self.seconds:.1f} s"
        )
        return "\n".join(lines)

    def rejections(self, top: int = 3) -> list[str]:
        """For every pair without a transition, its most frequent rejection reasons.

        Examples
        --------
        >>> r = PairResult("p1", "p2", 7, False, None, None, None,
        ...                {"rejections": {"meets obstacle 0": 40, "outside the bounds": 9}}, 0.5)
        >>> BuildReport((r,), 0.6, 0, "f").rejections()
        ['p1 -> p2: meets obstacle 0 (40), outside the bounds (9)']
        """
        lines = []
        for p in self.pairs:
            if p.found:
                continue
            raw = p.stats.get("rejections")
            counts = dict(raw) if isinstance(raw, Mapping) else {}
            ranked = sorted(counts.items(), key=lambda kv: (-int(kv[1]), str(kv[0])))[:top]
            why = ", ".join(f"{k} ({int(c)})" for k, c in ranked) or "no rejection reported"
            lines.append(f"{p.source} -> {p.target}: {why}")
        return lines

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready summary (trajectories left out: they are the payloads of T)."""
        return {
            "seconds": self.seconds,
            "seed": self.seed,
            "fingerprint": self.fingerprint,
            "transitions": self.transitions,
            "pairs_computed": self.pairs_computed,
            "pairs_total": len(self.pairs) if self.pairs_total is None else self.pairs_total,
            "warnings": list(self.warnings),
            "pairs": [
                {k: v for k, v in p.to_dict().items() if k != "trajectory"}
                | {"from_checkpoint": p.from_checkpoint}
                for p in self.pairs
            ],
        }


# --- the jobs --------------------------------------------------------------------------


def _hs(P: HPolytope) -> Halfspaces:
    return np.array(P.A, dtype=float), np.array(P.b, dtype=float)


def make_jobs(
    spec: AbstractionSpec | SupportsAbstractionSpec, seed: int | None = None
) -> list[PairJob]:
    """The jobs of all ordered pairs of the regions, in region order.

    ``spec`` is an :class:`AbstractionSpec` or anything with ``abstraction_spec()`` (a
    :class:`~ltlcomm.problem.Problem`); ``seed`` overrides its seed.
    """
    spec = as_abstraction_spec(spec)
    s = spec.seed if seed is None else int(seed)
    sys = spec.system
    regions = tuple((name, _hs(spec.workspace.regions[name])) for name in spec.regions)
    initial = {name: _hs(spec.initial_set(name)) for name in spec.regions}
    common: dict[str, Any] = {
        "A": np.array(sys.A, dtype=float),
        "B": np.array(sys.B, dtype=float),
        "dt": sys.dt,
        "W": _hs(sys.W),
        "X": _hs(sys.X),
        "U": None if sys.U is None else _hs(sys.U),
        "obstacles": tuple(_hs(o) for o in spec.obstacles),
        "regions": regions,
        "K": np.array(spec.K, dtype=float),
        "rrt": spec.rrt.to_dict(),
    }
    return [
        PairJob(
            source=src,
            target=dst,
            seed=pair_seed(s, src, dst),
            initial_set=initial[src],
            target_set=initial[dst],
            **common,
        )
        for src, dst in spec.pairs
    ]


def _jsonable(value: Any) -> Any:
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        value = dataclasses.asdict(value)
    if isinstance(value, Mapping):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_jsonable(v) for v in value]
    if isinstance(value, np.ndarray):
        return _jsonable(value.tolist())
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.floating | float):
        f = float(value)
        return f if math.isfinite(f) else None
    if value is None or isinstance(value, bool | int | str):
        return value
    return str(value)


def grow_tree(job: PairJob, *, progress: ProgressCallback | None = None) -> TransitionResult:
    """Algorithm 1 on the job's pair, with its seed, the source's initial set and the
    target's initial set (no step bound first: that is :func:`solve_pair`'s)."""
    from ltlcomm.reach import RRTParams, find_transition

    system, workspace = job.plant_and_map()
    return find_transition(
        system,
        workspace,
        source=job.source,
        target=job.target,
        K=job.K,
        params=RRTParams(**job.rrt),
        seed=job.seed,
        initial_set=_poly(job.initial_set),
        target_set=_poly(job.target_set),
        progress=progress,
    )


def solve_pair(job: PairJob) -> PairResult:
    """Run Algorithm 1 on one pair (the default solver; runs in a worker process).

    Rebuilds the system and the workspace from the job's arrays and calls
    :func:`ltlcomm.reach.find_transition` with the pair's seed, the source's initial set
    and the target's initial set; unless the step lower bound
    (:func:`~ltlcomm.abstraction.ondemand.job_step_bound`) proves that no trajectory of
    at most ``N_max L_max`` steps can reach the target, then the pair is recorded as not
    found, with ``stats["skipped"]`` saying why, and no tree is grown. The tree's growth
    goes to :func:`tree_reporter` (the build's progress, when someone listens).
    """
    from ltlcomm.abstraction.ondemand import job_step_bound

    start = time.perf_counter()
    bound = job_step_bound(job)
    if bound.unreachable:  # no tree of N_max iterations can reach the target: skip it
        why = bound.reason()
        return PairResult(
            job.source,
            job.target,
            job.seed,
            False,
            None,
            None,
            None,
            {"skipped": why, "rejections": {"unreachable by the input bound": 1}},
            time.perf_counter() - start,
        )
    res = grow_tree(job, progress=tree_reporter())
    seconds = time.perf_counter() - start
    traj = res.trajectory if res.found else None
    return PairResult(
        source=job.source,
        target=job.target,
        seed=job.seed,
        found=traj is not None,
        communications=None if traj is None else int(traj.M),
        steps=None if traj is None else int(traj.k_M),
        trajectory=None if traj is None else _jsonable(traj.to_dict()),
        stats=_jsonable(res.stats) if res.stats is not None else {},
        seconds=seconds,
    )


# --- fingerprints and checkpoints ------------------------------------------------------


def problem_fingerprint(
    spec: AbstractionSpec | SupportsAbstractionSpec, seed: int, solver: Solver
) -> str:
    """The fingerprint that checkpoints of this build must carry: a hash of the spec's
    ``identity`` (for a problem file, its content that determines T), the seed, the
    solver and the ltlcomm version."""
    from ltlcomm import __version__

    spec = as_abstraction_spec(spec)
    if not spec.identity:
        raise ProblemError(
            "AbstractionSpec.identity is empty: checkpoints need data that identifies the "
            "problem (Problem.abstraction_spec() fills it in)"
        )
    return fingerprint(
        {
            "problem": dict(spec.identity),
            "seed": int(seed),
            "solver": f"{solver.__module__}.{solver.__qualname__}",
            "ltlcomm": __version__,
        }
    )


def _check_result(result: PairResult, job: PairJob) -> None:
    if (result.source, result.target, result.seed) != (job.source, job.target, job.seed):
        raise CheckpointError(
            f"the result is for ({result.source}, {result.target}, seed {result.seed}), "
            f"not ({job.source}, {job.target}, seed {job.seed})"
        )
    if result.found:
        from ltlcomm.reach import Trajectory

        try:
            traj = Trajectory.from_dict(result.trajectory or {})
        except (LtlcommError, KeyError, TypeError, ValueError) as exc:
            raise CheckpointError(f"its trajectory cannot be read: {exc}") from None
        if (int(traj.M), int(traj.k_M)) != (result.communications, result.steps):
            raise CheckpointError("its weights do not match its trajectory")


def _reused(data: Mapping[str, Any], job: PairJob, solver: Solver) -> PairResult:
    """The result a checkpoint holds, if it may enter T; else :class:`CheckpointError`.

    The check is the solver's ``verify_result(job, result) -> str | None`` attribute if it
    has one, else :func:`~ltlcomm.abstraction.checkpoints.verify_pair_result` (a found
    pair's trajectory is re-certified with :func:`ltlcomm.reach.certify`).
    """
    try:
        result = PairResult.from_dict(data, from_checkpoint=True)
        _check_result(result, job)
    except CheckpointError:
        raise
    except Exception as exc:  # untrusted data: any failure means "do not reuse"
        raise CheckpointError(f"malformed pair result ({type(exc).__name__}: {exc})") from None
    verify = getattr(solver, "verify_result", verify_pair_result)
    why = verify(job, result)
    if why is not None:
        raise CheckpointError(why)
    return result


# --- the build's steps -----------------------------------------------------------------


#: How often a build with a local process pool drains its workers' tree events (seconds).
POLL_SECONDS = 0.5


class PairRunner:
    """Computes pairs on demand and keeps their results: each pair from its checkpoint
    when there is a valid one, else on the executor (opened at the first pair that needs
    it, closed by :meth:`close`), saving the checkpoint as soon as the pair finishes.

    Used by :func:`build_transition_system` for a full build (all pairs at once) and by the
    on-demand build (a few pairs per round).
    """

    def __init__(
        self,
        spec: AbstractionSpec,
        *,
        seed: int,
        solver: Solver,
        executor: Executor | None = None,
        jobs: int | None = None,
        scheduler: str | None = None,
        checkpoint_dir: str | Path | None = None,
        progress: Callable[[BuildProgress], None] | None = None,
    ) -> None:
        self.spec = spec
        self.seed = seed
        self.solver = solver
        self.jobs = {(j.source, j.target): j for j in make_jobs(spec, seed)}
        self.fingerprint = problem_fingerprint(spec, seed, solver)
        self.store = (
            CheckpointStore(checkpoint_dir, self.fingerprint)
            if checkpoint_dir is not None
            else None
        )
        self.results: dict[tuple[str, str], PairResult] = {}
        self.warnings: list[str] = []
        self._progress = progress
        self._nodes = 0
        self._trees: dict[tuple[str, str], RRTProgress] = {}  # pairs in flight
        self._relay: Any = None  # the queue pool workers report their trees on
        self._executor = executor
        self._made_executor = False
        self._n_jobs = jobs
        self._scheduler = scheduler  # the caller's (build_transition_system decides)
        self._stack = contextlib.ExitStack()
        self._start = time.perf_counter()

    # progress events
    def _event(self, result: PairResult | None, message: str | None) -> None:
        if self._progress is None:
            return
        self._progress(
            BuildProgress(
                pairs_done=len(self.results),
                pairs_total=len(self.jobs),
                nodes=self._nodes,
                pair=None if result is None else (result.source, result.target),
                found=None if result is None else result.found,
                from_checkpoint=False if result is None else result.from_checkpoint,
                message=message,
                communications=None if result is None else result.communications,
                steps=None if result is None else result.steps,
                seconds=None if result is None else result.seconds,
                trees=tuple(self._trees.values()),
            )
        )

    def _on_tree(self, tree: RRTProgress) -> None:
        """A growing tree's state (from this thread or a worker's relay): a tree event."""
        pair = (tree.source, tree.target)
        if pair in self.results or pair not in self.jobs:
            return  # a late event of a finished pair
        self._trees[pair] = tree
        self._event(None, None)

    def _drain_relay(self) -> None:
        """Pass on the tree events the pool's workers queued (the newest per pair)."""
        if self._relay is None:
            return
        import queue

        latest: dict[tuple[str, str], RRTProgress] = {}
        with contextlib.suppress(queue.Empty, OSError, EOFError, ValueError):
            while True:
                tree = self._relay.get_nowait()
                latest[(tree.source, tree.target)] = tree
        for tree in latest.values():
            self._on_tree(tree)

    def _finish(self, result: PairResult) -> None:
        self.results[(result.source, result.target)] = result
        self._nodes += result.nodes
        self._trees.pop((result.source, result.target), None)
        self._event(result, None)

    def _from_checkpoint(self, job: PairJob) -> bool:
        """Take the pair from its checkpoint if it verifies (for a found pair: its
        trajectory is re-certified, see :func:`verify_pair_result`); report an unusable
        one, naming the file."""
        if self.store is None:
            return False
        data, warning = self.store.load(job.source, job.target)
        if data is not None:
            try:
                cached = _reused(data, job, self.solver)
            except CheckpointError as exc:
                warning = (
                    f"checkpoint {self.store.path(job.source, job.target)} is not "
                    f"usable ({exc}); ignoring it, recomputing the pair"
                )
            else:
                self._finish(cached)
                return True
        if warning is not None:
            self.warnings.append(warning)
            self._event(None, warning)
        return False

    def _collect(self, future: Future[PairResult], job: PairJob) -> None:
        result = future.result()
        if (result.source, result.target) != (job.source, job.target):
            raise LtlcommError(  # a solver bug, not a user error
                f"the solver returned the pair ({result.source}, {result.target}) for "
                f"({job.source}, {job.target})"
            )
        if self.store is not None:
            self.store.save(job.source, job.target, result.to_dict())
        self._finish(result)

    def _pool(self) -> Executor:
        if self._executor is None:
            n = self.spec.jobs if self._n_jobs is None else self._n_jobs
            if self._progress is not None and self._scheduler is None and n != 1:
                # local workers report their trees on a queue (drained in _submit_all)
                import multiprocessing

                self._relay = multiprocessing.get_context().Queue()
                self._stack.callback(self._relay.close)
            relay = self._relay
            self._executor = self._stack.enter_context(
                make_executor(n, self._scheduler, relay=relay)
            )
            self._made_executor = True
        return self._executor

    def _submit_all(self, todo: Sequence[PairJob]) -> None:
        ex = self._pool()
        pending: dict[Future[PairResult], PairJob] = {}
        # In this thread (a serial executor), the trees report straight to the build.
        sink = None if self._progress is None else self._on_tree
        poll = None if self._relay is None else POLL_SECONDS
        try:
            for job in todo:
                with tree_events(sink):
                    pending[ex.submit(self.solver, job)] = job
                # A serial executor has finished already: save its checkpoint now.
                for f in [f for f in pending if f.done()]:
                    self._collect(f, pending.pop(f))
            while pending:
                done, _ = wait(pending, timeout=poll, return_when=FIRST_COMPLETED)
                self._drain_relay()
                for f in done:
                    self._collect(f, pending.pop(f))
        except BaseException:
            # An error, Ctrl-C or SIGTERM: tear down the executor this runner made now
            # (make_executor then terminates its workers instead of waiting for them).
            if self._made_executor:
                self._made_executor, self._executor = False, None
                self._stack.__exit__(*sys.exc_info())
            raise
        finally:
            for f in pending:
                f.cancel()

    def compute(self, pairs: Sequence[tuple[str, str]]) -> None:
        """Make sure every pair in ``pairs`` has a result (in the order given)."""
        todo = []
        for pair in pairs:
            if pair in self.results:
                continue
            job = self.jobs[pair]
            if not self._from_checkpoint(job):
                todo.append(job)
        if todo:
            self._submit_all(todo)

    def close(self) -> None:
        """Shut down the executor if this runner made it."""
        self._stack.close()

    def transition_system(self) -> TransitionSystem:
        """T over all regions, with an edge for every found pair computed so far."""
        from ltlcomm.graphs import TransitionSystem

        names = self.spec.regions
        return TransitionSystem(
            states=list(names),
            initial=self.spec.initial_region,
            labels={name: frozenset({name}) for name in names},
            edges=[
                (r.source, r.target, r.communications, r.steps, r.trajectory)
                for r in self.ordered()
                if r.found
            ],
        )

    def ordered(self) -> tuple[PairResult, ...]:
        """The results so far, in the order of the pairs."""
        return tuple(self.results[p] for p in self.jobs if p in self.results)

    def report(self, transitions: str = "all") -> BuildReport:
        return BuildReport(
            pairs=self.ordered(),
            seconds=time.perf_counter() - self._start,
            seed=self.seed,
            fingerprint=self.fingerprint,
            warnings=tuple(self.warnings),
            transitions=transitions,
            pairs_total=len(self.jobs),
        )


def build_transition_system(
    spec: AbstractionSpec | SupportsAbstractionSpec,
    *,
    executor: Executor | None = None,
    progress: Callable[[BuildProgress], None] | None = None,
    checkpoint_dir: str | Path | None = None,
    seed: int | None = None,
    jobs: int | None = None,
    solver: Solver | None = None,
    transitions: str | None = None,
    stop: str | None = None,
    scheduler: str | None = None,
    trust_problem_scheduler: bool = False,
) -> tuple[TransitionSystem, BuildReport]:
    """Build T: run Algorithm 1 on every ordered pair of regions (or, on demand, only on
    the pairs a plan can use), in parallel.

    Parameters
    ----------
    spec : AbstractionSpec
        What to build (or an object with ``abstraction_spec()``, such as a
        :class:`~ltlcomm.problem.Problem`).
    executor : concurrent.futures.Executor, optional
        Where the pairs run (a process pool, a Dask ``Client.get_executor()``, ...); it is
        not shut down. By default one is made from the spec's ``jobs`` and ``scheduler``
        (or `jobs`): a local process pool with ``os.cpu_count()`` workers, or the Dask
        scheduler it names.
    progress : callable, optional
        Called with a :class:`BuildProgress` after every finished pair and for every
        warning.
    checkpoint_dir : path, optional
        Write one checkpoint file per finished pair there, and reuse valid ones.
    seed : int, optional
        Overrides the spec's seed.
    jobs : int, optional
        Overrides the spec's ``jobs`` (when no `executor` is given).
    solver : callable, optional
        ``PairJob -> PairResult``; defaults to :func:`solve_pair` (Algorithm 1). Must be
        picklable (a module-level function) for process pools. Part of the fingerprint.
        A result read from a checkpoint enters T only if the solver's
        ``verify_result(job, result)`` attribute returns ``None``; without that
        attribute, :func:`~ltlcomm.abstraction.checkpoints.verify_pair_result` decides
        (a found pair's trajectory must pass :func:`ltlcomm.reach.certify`).
    transitions : {"all", "on-demand"}, optional
        Overrides the spec's mode. "on-demand" needs the spec's ``formula`` and computes
        only the pairs that a plan can use (:mod:`ltlcomm.abstraction.ondemand`); T then
        has the edges of the computed pairs only.
    stop : {"optimal", "feasible"}, optional
        Overrides the spec's ``stop`` (on-demand only).
    scheduler : str, optional
        Address of a Dask scheduler (``"tcp://host:port"``) to run the pairs on (when no
        `executor` is given). A scheduler address is trusted code (Dask unpickles what the
        scheduler sends), so it comes from the caller, not from the problem file.
    trust_problem_scheduler : bool
        Use the spec's ``scheduler`` (the problem file's ``[executor] scheduler``) when
        `scheduler` is None. Without it, a spec that names a scheduler is refused with a
        :class:`~ltlcomm.errors.ProblemError` before any pair runs.

    Returns
    -------
    (TransitionSystem, BuildReport)
        T (states = region names, each labelled with its own name; edges with ``w1 = M``,
        ``w2 = k_M`` and the trajectory as payload) and the per-pair report.

    Raises
    ------
    CheckpointError
        The checkpoint directory is not usable.
    LtlcommError
        A pair's job failed (the error is re-raised here).
    """
    spec = as_abstraction_spec(spec)
    if scheduler is None and spec.scheduler is not None and executor is None:
        if not trust_problem_scheduler:
            raise ProblemError(
                f"executor.scheduler: the problem file names the Dask scheduler "
                f"{spec.scheduler!r}; a scheduler runs code on this machine, so ltlcomm "
                "takes it only from you: pass --scheduler ADDRESS (or set LTLCOMM_SCHEDULER), "
                "or --trust-problem-scheduler if you trust the file",
                path="executor.scheduler",
            )
        scheduler = spec.scheduler
    mode = spec.transitions if transitions is None else transitions
    if mode not in TRANSITIONS:
        raise ProblemError(f"transitions must be 'all' or 'on-demand', got {mode!r}")
    goal = _on_demand_goal(spec, stop) if mode == "on-demand" else None
    runner = PairRunner(
        spec,
        seed=spec.seed if seed is None else int(seed),
        solver=solve_pair if solver is None else solver,
        executor=executor,
        jobs=jobs,
        scheduler=scheduler,
        checkpoint_dir=checkpoint_dir,
        progress=progress,
    )
    try:
        if goal is None:
            runner.compute(list(runner.jobs))
        else:
            from ltlcomm.abstraction.ondemand import run_on_demand

            run_on_demand(runner, goal)
    finally:
        runner.close()
    return runner.transition_system(), runner.report(mode)


def _on_demand_goal(spec: AbstractionSpec, stop: str | None) -> OnDemandGoal:
    from ltlcomm.abstraction.ondemand import OnDemandGoal

    if spec.formula is None:
        raise ProblemError(
            "specification.formula: missing; an on-demand build computes only the pairs "
            'a plan for the formula can use (or use transitions = "all")',
            path="specification.formula",
        )
    return OnDemandGoal(
        spec.formula,
        spec.rho_bar,
        spec.stop if stop is None else stop,  # type: ignore[arg-type]
        spec.objective,
    )
