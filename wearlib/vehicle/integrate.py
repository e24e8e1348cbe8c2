"""Fixed-step RK4 integration of the vehicle model over the whole run in one numba function.

The loop advances the state with the classical fourth-order Runge-Kutta scheme at a fixed step ``dt`` and, every
``n_sub`` steps, records the contact results of the step's first stage (the state at the sample time) into
preallocated buffers. The lagged creep-force ratios used by the normal-load sharing (model.py) are refreshed
at the first stage of every step. Checks at every step: a non-finite state, a wheel without load, a wheelset
beyond the contact table (flange climb), the contact point past the flange's steepest point (flange climb),
and a Nadal ratio Y/Q above the limit sustained over the configured distance (EN 14363 uses a 2 m window).
"""

from __future__ import annotations

from wearlib.vehicle.model import rhs_once_nb, run_nb

__all__ = ["run_nb", "rhs_once_nb"]
