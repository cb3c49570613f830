"""Building the transition system T over all ordered region pairs (the paper's Section 4.3).

:func:`build_transition_system` runs Algorithm 1 on every ordered pair of regions of an
:class:`AbstractionSpec` (which a :class:`~ltlcomm.problem.Problem` produces), as
independent jobs on a
:class:`concurrent.futures.Executor` (local processes by default, or a Dask cluster), with
a progress callback and one checkpoint file per finished pair.
"""

from ltlcomm.abstraction.build import (
    BuildReport,
    PairJob,
    PairResult,
    PairRunner,
    build_transition_system,
    make_jobs,
    pair_seed,
    problem_fingerprint,
    solve_pair,
)
from ltlcomm.abstraction.checkpoints import CheckpointStore, fingerprint
from ltlcomm.abstraction.executors import SerialExecutor, default_jobs, make_executor
from ltlcomm.abstraction.progress import BuildProgress, TqdmProgress
from ltlcomm.abstraction.spec import AbstractionSpec, SupportsAbstractionSpec, as_abstraction_spec

__all__ = [
    "AbstractionSpec",
    "BuildProgress",
    "BuildReport",
    "CheckpointStore",
    "PairJob",
    "PairResult",
    "PairRunner",
    "SerialExecutor",
    "SupportsAbstractionSpec",
    "TqdmProgress",
    "as_abstraction_spec",
    "build_transition_system",
    "default_jobs",
    "fingerprint",
    "make_executor",
    "make_jobs",
    "pair_seed",
    "problem_fingerprint",
    "solve_pair",
]
