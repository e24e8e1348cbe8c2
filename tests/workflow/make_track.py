"""Regenerate tests/workflow/track.csv: the tiny test track of two curves (run from the repo root).

Tangent 50 m, left curve R = 300 m (clothoids 80 m, arc 150 m), tangent 60 m, right curve R = 500 m (same
layout), tangent 50 m; 70 km/h throughout; cant for an unbalanced lateral acceleration of 0.6 m/s^2
(a_nc = V^2/R - g h / s0, s0 = 1.5 m; DESIGN.md 4.5), positive = outer rail raised, ramped with the clothoids.
"""
import numpy as np
V = 70 / 3.6
g, s0 = 9.81, 1.5
# (kind, length, radius sign) : tangent / transition / curve
segs = [("t", 50), ("c", 80, 300.0, +1), ("t", 60), ("c", 80, 500.0, -1), ("t", 50)]
# curve item: transition length 80? use: trans 60, arc 150, trans 60
pts = []  # (s, k, h)
s = 0.0
pts.append((0.0, 0.0, 0.0))
def cant(R):
    return float(np.clip((V**2 / R - 0.6) * s0 / g, 0, 0.16))
for seg in segs:
    if seg[0] == "t":
        s += seg[1]; pts.append((s, 0.0, 0.0))
    else:
        _, lt, R, sgn = seg
        k, h = sgn / R, round(cant(R), 3)
        s += lt; pts.append((s, k, h))
        s += 150; pts.append((s, k, h))
        s += lt; pts.append((s, 0.0, 0.0))
pts = np.array(pts)
grid = np.arange(0.0, pts[-1, 0] + 1e-9, 5.0)
k = np.interp(grid, pts[:, 0], pts[:, 1]); h = np.interp(grid, pts[:, 0], pts[:, 2])
with open("tests/workflow/track.csv", "w") as f:
    f.write("s_m,curvature_1pm,cant_mm,speed_kmh\n")
    for a, b, c in zip(grid, k, h):
        f.write(f"{a:.1f},{b:.9g},{c*1000:.3f},70.0\n")
