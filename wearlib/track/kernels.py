"""Numba access to a Track for compiled code (the vehicle dynamics' right-hand side).

``track_arrays(track)`` gives the node arrays; ``track_at_nb`` evaluates them at one position exactly as
``Track.at`` does (curvature and cant linear in s, V^2 linear in s) and also returns the slopes the equations
of motion need. Interpolating the speed itself linearly between the nodes would be wrong on the speed ramps
of the reference track, whose nodes are hundreds of metres apart (V^2, not V, is linear there).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from wearlib.track.track import Track

__all__ = ["track_arrays", "track_at_nb"]


def track_arrays(track: Track) -> dict[str, np.ndarray]:
    """Contiguous float64 node arrays ``s``, ``curvature``, ``cant``, ``speed_sq`` (V^2) for ``track_at_nb``."""
    return {
        "s": np.ascontiguousarray(track.s, dtype=np.float64),
        "curvature": np.ascontiguousarray(track.curvature, dtype=np.float64),
        "cant": np.ascontiguousarray(track.cant, dtype=np.float64),
        "speed_sq": np.ascontiguousarray(track.speed**2, dtype=np.float64),
    }


@njit(cache=True)
def track_at_nb(x, s, curvature, cant, speed_sq):
    """(curvature, cant, speed, dcurvature/ds, dcant/ds, dV/dt) at position ``x`` (held constant off the ends).

    Slopes are those of the segment containing ``x`` (the right-hand one at a node); off the ends they are 0.
    dV/dt = 0.5 d(V^2)/ds, the longitudinal acceleration of the speed profile.
    """
    n = s.shape[0]
    if x <= s[0]:
        return curvature[0], cant[0], np.sqrt(speed_sq[0]), 0.0, 0.0, 0.0
    if x >= s[n - 1]:
        return curvature[n - 1], cant[n - 1], np.sqrt(speed_sq[n - 1]), 0.0, 0.0, 0.0
    lo = 0
    hi = n - 1
    while hi - lo > 1:  # s[lo] <= x < s[hi]
        mid = (lo + hi) // 2
        if s[mid] <= x:
            lo = mid
        else:
            hi = mid
    ds = s[hi] - s[lo]
    w = (x - s[lo]) / ds
    dk = (curvature[hi] - curvature[lo]) / ds
    dh = (cant[hi] - cant[lo]) / ds
    dv2 = (speed_sq[hi] - speed_sq[lo]) / ds
    k = curvature[lo] + w * (curvature[hi] - curvature[lo])
    h = cant[lo] + w * (cant[hi] - cant[lo])
    v = np.sqrt(speed_sq[lo] + w * (speed_sq[hi] - speed_sq[lo]))
    return k, h, v, dk, dh, 0.5 * dv2
