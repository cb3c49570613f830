"""Linear plants, feedback gains and closed-loop stability checks.

:class:`LinearSystem` is the paper's plant (3); :func:`dlqr` and :func:`held_dlqr` design
gains with the convention ``u = K x``; :func:`check_schur` and :func:`held_spectral_radii`
check the closed loop with and without held inputs.
"""

from ltlcomm.dynamics.gains import dlqr, held_dlqr
from ltlcomm.dynamics.stability import (
    check_held_schur,
    check_schur,
    held_spectral_radii,
    spectral_radius,
)
from ltlcomm.dynamics.system import (
    LinearSystem,
    controllability_matrix,
    held_matrices,
)

__all__ = [
    "LinearSystem",
    "check_held_schur",
    "check_schur",
    "controllability_matrix",
    "dlqr",
    "held_dlqr",
    "held_matrices",
    "held_spectral_radii",
    "spectral_radius",
]
