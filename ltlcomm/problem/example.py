"""The annotated example problem file (the paper's Section 6 setting), as TOML text."""

__all__ = ["EXAMPLE"]

EXAMPLE = """\
# ltlcomm problem file. Every section and key is listed here; optional ones say so.
format = "ltlcomm.problem"      # optional; if given, exactly this string
version = 1                     # optional; the format version (1 is the only one)
name = "paper-like"             # optional, free text
description = "Section 6: double integrator, four 1x1 regions"   # optional

[system]                        # the plant x+ = A x + B u + w
time = "continuous"             # "continuous": A, B are Ac, Bc, discretised with a
                                # zero-order hold of period dt; "discrete": A, B as is
dt = 0.5                        # sampling period, required iff time = "continuous"
A = [[0, 0, 1, 0], [0, 0, 0, 1], [0, 0, 0, 0], [0, 0, 0, 0]]
B = [[0, 0], [0, 0], [1, 0], [0, 1]]

[disturbance]                   # W, a set of dimension n (see "Sets" below)
radius = 0.004                  # {w : ||w||_inf <= 0.004}

[constraints]
state = { lo = [-10, -10, -2, -2], hi = [10, 10, 2, 2] }   # X (dimension n); it is
                                # also the outer boundary of the map
input = { radius = 10 }         # U (dimension m); optional

[workspace]
dims = [0, 1]                   # the coordinates the map is drawn in (here the
                                # position); optional, default: all n coordinates
velocity = { radius = 0.2 }     # optional default for regions[*].velocity

[[workspace.obstacles]]         # zero or more obstacles, sets over workspace.dims;
name = "wall"                   # the state must never enter their interior
lo = [-1, -6]                   # (name is optional)
hi = [1, 6]

[[regions]]                     # two or more disjoint regions of interest
name = "p1"                     # the proposition of this region (lowercase identifier)
lo = [-8.5, 7.5]                # a set over workspace.dims (here a 1x1 box)
hi = [-7.5, 8.5]
velocity = { radius = 0.2 }     # optional: transitions start (and end) in this region
                                # x this set over the other coordinates; default:
                                # workspace.velocity, else the whole region

[[regions]]
name = "p2"
vertices = [[7.5, 7.5], [8.5, 7.5], [8.5, 8.5], [7.5, 8.5]]   # or by vertices

[[regions]]
name = "p3"
lo = [-8.5, -8.5]
hi = [-7.5, -7.5]

[[regions]]
name = "p4"
A = [[1, 0], [-1, 0], [0, 1], [0, -1]]     # or as {x : A x <= b}
b = [8.8, -7.8, -7.9, 8.9]

[initial]
region = "p4"                   # the region the run starts in
x0 = [8.3, -8.4, 0, 0]          # must lie in that region's initial set

[gain]                          # K of u = K (x - xhat) + uhat; A + B K must be stable
method = "held_dlqr"            # "matrix" (give K = [[...]]), "dlqr" (LQR of (A, B))
hold = 8                        # or "held_dlqr" (LQR of the hold-step lifted system)
Q = 1.0                         # number (times I), list (diagonal) or matrix
R = 1.0

[rrt]                           # Algorithm 1; every key is optional
L_max = 20                      # longest hold between two communications
N_max = 500                     # iterations of the tree
epsilon = 0.5                   # IfClose tolerance
sampling = "near"               # "uniform" over X, or "near" the nearest node
seed = 0                        # the build's seed; each pair's seed derives from it

[executor]                      # optional: where the region pairs run
jobs = 2                        # worker processes (default: os.cpu_count())
# scheduler = "tcp://127.0.0.1:8786"   # Dask scheduler (needs --trust-problem-scheduler)

[specification]
formula = "(F p1 & F p2 & F p3 & F p4) & ((G F p1 & G F p2) | (G F p1 & G F p2 & G F p3))"
rho_bar = 0.1                   # optional: bound on the average communication rate
objective = "rate"              # optional: "rate" (default) or "time"

[simulation]                    # optional; the closed-loop runs on the plan
periods = 3                     # suffix periods simulated
disturbance = "uniform"         # "uniform", "vertex" (worst case) or "zero"
runs = 10                       # number of runs
seed = 1
# (end of the example)
"""
"""The annotated example of the module docstring, as TOML text."""
