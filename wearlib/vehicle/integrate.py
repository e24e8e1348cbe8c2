"""Time integration of the vehicle model: classical RK4 over the whole run in one numba function.

The loop itself (``run_nb``) lives in wearlib/vehicle/model.py beside the right-hand side it inlines, because
numba's on-disk cache is keyed on the source file of the cached function only (a loop cached here would keep
running an old right-hand side after model.py changes). This module is its documented entry point:

* every sampling interval 1 / output_rate_hz is cut into equal RK4 steps: a fixed number (``dt`` given to
  ``simulate``), or speed-adapted, the fewest steps (each at most ``max_dt``) with |lambda(V)| dt <= 1.3, where
  lambda(V) = lambda(V_min) V_min / V is the stiffest eigenvalue of the linearised model (creep damping of the
  wheelset spin, proportional to 1 / V; RK4's real-axis stability limit is 2.78);
* at every step's first stage the lagged creep-force ratios of the normal-load sharing are refreshed and the
  run is checked: non-finite state, a wheel without load, a wheelset beyond the contact table or a loaded
  contact beyond the flange's steepest point (flange climb), Y/Q above Nadal's limit over 2 m of running;
* sample k records the state and the contact results at t = k / output_rate_hz.
"""

from __future__ import annotations

from wearlib.vehicle.model import rhs_once_nb, run_nb

__all__ = ["run_nb", "rhs_once_nb"]
