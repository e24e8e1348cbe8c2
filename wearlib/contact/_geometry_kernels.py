"""Numba kernels of the rigid wheel-rail contact search (private to ``wearlib.contact.geometry``).

Everything here works in one wheel's *side frame*: ``p`` lateral, positive towards that side's field side (away
from the track centre), ``q`` up, origin on the track centreline at top-of-rail level. The left wheel's side
frame is the track frame (y = p); the right wheel's is its mirror image (y = -p). A roll ``phi`` of the wheelset
(track frame, > 0 lifts the left side) is a roll ``sigma * phi`` in the side frame (sigma = +1 left, -1 right),
and a lateral shift ``u`` is ``sigma * u``. The frames are defined in ``wearlib/contact/geometry.py``; these
kernels only implement them.

Profiles arrive sampled on uniform grids (value, first and second derivative at each node) and are evaluated by
cubic Hermite interpolation (C1), the second derivative linearly.

- Wheel: profile coordinates ``yw`` (from the taping line, + to the field side), ``F(yw)`` radius increase.
  In the wheelset frame (centre at the origin, before roll) the point is (bw + yw, -(r0 + F)).
- Rail: profile coordinates ``yr`` (+ to the field side), ``zr`` down from the crown, as drawn. Inclined by
  ``theta`` towards the track centre (its field side up), lifted so that its highest point is at q = 0 and
  placed with its profile origin at p = br.

Distances: the gap of a wheel point P along a unit direction d is the t at which P + t d meets the rail
(t > 0: separated, t < 0: interpenetrating). The vertical gap uses d = (0, -1); the normal gap uses the wheel's
outward normal at P. At a touching point both vanish together; away from it the normal gap is the true
clearance.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

BIG_GAP = 1.0  # m; returned where a line from the wheel misses the rail
GOLDEN = 0.3819660112501051  # 2 - golden ratio

# Layout of the float parameter vector ``prm`` passed to the kernels.
P_BW, P_R0, P_BR, P_COS_TH, P_SIN_TH, P_QTOP = 0, 1, 2, 3, 4, 5
P_YW0, P_HW, P_YR0, P_HR = 6, 7, 8, 9
N_PRM = 10

# Per-patch output columns of the table kernel.
(C_YW, C_ZW, C_YR, C_ZR, C_PC, C_QC, C_DELTA, C_R, C_KXW, C_KYW, C_KXR, C_KYR, C_GAP, C_FPRIME) = range(14)
N_COLS = 14


@njit(cache=True)
def hermite_nb(x0, h, v, d, x):
    """Value and slope at x of the cubic Hermite interpolant of nodes x0 + i h with values v, slopes d."""
    n = v.shape[0]
    t = (x - x0) / h
    i = int(math.floor(t))
    if i < 0:
        i = 0
    elif i > n - 2:
        i = n - 2
    s = t - i
    s2 = s * s
    s3 = s2 * s
    val = ((2.0 * s3 - 3.0 * s2 + 1.0) * v[i] + (s3 - 2.0 * s2 + s) * h * d[i]
           + (-2.0 * s3 + 3.0 * s2) * v[i + 1] + (s3 - s2) * h * d[i + 1])
    slope = ((6.0 * s2 - 6.0 * s) * (v[i] - v[i + 1]) / h
             + (3.0 * s2 - 4.0 * s + 1.0) * d[i] + (3.0 * s2 - 2.0 * s) * d[i + 1])
    return val, slope


@njit(cache=True)
def linear_nb(x0, h, v, x):
    """Linear interpolation of nodes x0 + i h with values v (used for second derivatives)."""
    n = v.shape[0]
    t = (x - x0) / h
    i = int(math.floor(t))
    if i < 0:
        i = 0
    elif i > n - 2:
        i = n - 2
    s = t - i
    return (1.0 - s) * v[i] + s * v[i + 1]


@njit(cache=True)
def wheel_point_nb(yw, pc, qc, cr, sr, prm, wv, wd):
    """Side-frame position (pp, pq) and outward unit normal (np_, nq) of wheel point yw; also F and F'."""
    F, dF = hermite_nb(prm[P_YW0], prm[P_HW], wv, wd, yw)
    p0 = prm[P_BW] + yw
    q0 = -(prm[P_R0] + F)
    pp = pc + cr * p0 - sr * q0
    pq = qc + sr * p0 + cr * q0
    # outward normal in the wheelset frame: perpendicular to the tangent (1, -F'), pointing down (to the rail)
    inv = 1.0 / math.sqrt(1.0 + dF * dF)
    n0p = -dF * inv
    n0q = -inv
    return pp, pq, cr * n0p - sr * n0q, sr * n0p + cr * n0q, F, dF


@njit(cache=True)
def to_rail_nb(pp, pq, prm):
    """Side-frame point -> rail profile coordinates (yr, zr), rail as drawn (zr down from the crown)."""
    a = pp - prm[P_BR]
    b = pq + prm[P_QTOP]
    ct = prm[P_COS_TH]
    st = prm[P_SIN_TH]
    return a * ct + b * st, a * st - b * ct


@njit(cache=True)
def gap_along_nb(pp, pq, dp, dq, prm, rv, rd, t0=0.0):
    """Gap t of side-frame point (pp, pq) along unit direction (dp, dq) to the rail, and the rail point yr.

    Newton iteration on g(t) = zr_rail(yr(t)) - zr(t) in rail profile coordinates, from the guess t0. Returns
    (BIG_GAP, nan) when the line leaves the rail's domain or runs tangent to it.
    """
    ct = prm[P_COS_TH]
    st = prm[P_SIN_TH]
    y0, z0 = to_rail_nb(pp, pq, prm)
    dy = dp * ct + dq * st
    dz = dp * st - dq * ct
    yr0 = prm[P_YR0]
    hr = prm[P_HR]
    ylo = yr0
    yhi = yr0 + hr * (rv.shape[0] - 1)
    t = t0
    if y0 + t * dy < ylo or y0 + t * dy > yhi:
        t = 0.0
    for _ in range(30):
        y = y0 + t * dy
        if y < ylo or y > yhi:
            return BIG_GAP, np.nan
        zr, dzr = hermite_nb(yr0, hr, rv, rd, y)
        g = zr - (z0 + t * dz)
        dg = dzr * dy - dz
        if abs(dg) < 1e-8:
            return BIG_GAP, np.nan
        step = g / dg
        t -= step
        if abs(step) < 1e-14:
            y = y0 + t * dy
            if y < ylo or y > yhi:
                return BIG_GAP, np.nan
            return t, y
    return BIG_GAP, np.nan


@njit(cache=True)
def point_gap_nb(yw, pc, qc, cr, sr, prm, wv, wd, rv, rd, normal, t0=0.0):
    """Gap of wheel point yw (normal=True: along its outward normal; False: vertically), Newton from t0."""
    pp, pq, np_, nq, F, dF = wheel_point_nb(yw, pc, qc, cr, sr, prm, wv, wd)
    if normal:
        t, yr = gap_along_nb(pp, pq, np_, nq, prm, rv, rd, t0)
    else:
        t, yr = gap_along_nb(pp, pq, 0.0, -1.0, prm, rv, rd, t0)
    return t


@njit(cache=True)
def refine_min_nb(a, b, pc, qc, cr, sr, prm, wv, wd, rv, rd, normal, tol=1e-10):
    """Brent's minimisation of the gap over yw in [a, b] (parabolic steps, golden fallback); (yw, gap).

    Brent (1973), Algorithms for minimization without derivatives, ch. 5; ``tol`` in yw (m). Near a minimum
    the gap is quadratic in yw, so a position tolerance of 1e-8 m already gives the gap to about 1e-16 m.
    """
    x = w = v = a + GOLDEN * (b - a)
    fx = fw = fv = point_gap_nb(x, pc, qc, cr, sr, prm, wv, wd, rv, rd, normal)
    d = 0.0
    e = 0.0
    for _ in range(100):
        xm = 0.5 * (a + b)
        tol1 = tol + 1e-9 * abs(x)
        tol2 = 2.0 * tol1
        if abs(x - xm) <= tol2 - 0.5 * (b - a):
            break
        use_golden = True
        if abs(e) > tol1:
            r = (x - w) * (fx - fv)
            q = (x - v) * (fx - fw)
            p = (x - v) * q - (x - w) * r
            q = 2.0 * (q - r)
            if q > 0.0:
                p = -p
            q = abs(q)
            etemp = e
            e = d
            if abs(p) < abs(0.5 * q * etemp) and p > q * (a - x) and p < q * (b - x):
                d = p / q
                u = x + d
                if u - a < tol2 or b - u < tol2:
                    d = tol1 if xm >= x else -tol1
                use_golden = False
        if use_golden:
            e = (a - x) if x >= xm else (b - x)
            d = GOLDEN * e
        u = x + d if abs(d) >= tol1 else (x + tol1 if d > 0 else x - tol1)
        fu = point_gap_nb(u, pc, qc, cr, sr, prm, wv, wd, rv, rd, normal)
        if fu <= fx:
            if u >= x:
                a = x
            else:
                b = x
            v, fv = w, fw
            w, fw = x, fx
            x, fx = u, fu
        else:
            if u < x:
                a = u
            else:
                b = u
            if fu <= fw or w == x:
                v, fv = w, fw
                w, fw = u, fu
            elif fu <= fv or v == x or v == w:
                v, fv = u, fu
    return x, fx


@njit(cache=True)
def gap_profile_nb(pc, qc, cr, sr, prm, wv, wd, rv, rd, normal, out, stride=1):
    """Gap at every ``stride``-th wheel node (node j * stride into out[j]); returns the number of values.

    Newton at each node starts from the previous node's gap (the gap varies slowly along the wheel).
    """
    yw0 = prm[P_YW0]
    hw = prm[P_HW]
    m = (wv.shape[0] - 1) // stride + 1
    t_prev = 0.0
    for j in range(m):
        t = point_gap_nb(yw0 + j * stride * hw, pc, qc, cr, sr, prm, wv, wd, rv, rd, normal, t_prev)
        out[j] = t
        t_prev = t if t < BIG_GAP else 0.0
    return m


@njit(cache=True)
def scan_candidates_nb(pc, qc, cr, sr, prm, wv, wd, rv, rd, work, stride, centres):
    """Full vertical-gap scan: the (up to) ``centres.size`` lowest local minima, refined; returns (min, count).

    ``centres`` receives the refined positions yw of those minima.
    """
    m = gap_profile_nb(pc, qc, cr, sr, prm, wv, wd, rv, rd, False, work, stride)
    yw0 = prm[P_YW0]
    h = prm[P_HW] * stride
    best = BIG_GAP
    nc = 0
    for _ in range(centres.shape[0]):
        k = -1
        for j in range(m):
            if work[j] < BIG_GAP and (k < 0 or work[j] < work[k]):
                if (j == 0 or work[j] <= work[j - 1]) and (j == m - 1 or work[j] <= work[j + 1]):
                    k = j
        if k < 0:
            break
        lo = max(k - 1, 0)
        hi = min(k + 1, m - 1)
        yw, g = refine_min_nb(yw0 + lo * h, yw0 + hi * h, pc, qc, cr, sr, prm, wv, wd, rv, rd, False, 1e-8)
        if work[k] < g:
            yw = yw0 + k * h
            g = work[k]
        centres[nc] = yw
        nc += 1
        if g < best:
            best = g
        # exclude this basin (the monotone slopes on either side) from the next round
        j = k - 1
        while j >= 0 and work[j] < BIG_GAP and work[j] >= work[j + 1]:
            work[j + 1] = BIG_GAP + 1.0
            j -= 1
        j = k + 1
        while j < m and work[j] < BIG_GAP and work[j] >= work[j - 1]:
            work[j - 1] = BIG_GAP + 1.0
            j += 1
        work[k] = BIG_GAP + 1.0
    return best, nc


@njit(cache=True)
def window_min_nb(pc, qc, cr, sr, prm, wv, wd, rv, rd, centres, nc, half):
    """Smallest vertical gap near the tracked minima: Brent within +-half of each centre (re-centred when
    the minimum sits on a window edge); the centres follow the minima."""
    ylo = prm[P_YW0]
    yhi = ylo + prm[P_HW] * (wv.shape[0] - 1)
    best = BIG_GAP
    for c in range(nc):
        yc = centres[c]
        g = BIG_GAP
        for _ in range(4):
            a = max(yc - half, ylo)
            b = min(yc + half, yhi)
            yc, g = refine_min_nb(a, b, pc, qc, cr, sr, prm, wv, wd, rv, rd, False, 1e-8)
            edge = 1e-3 * half
            if (yc - a > edge or a <= ylo) and (b - yc > edge or b >= yhi):
                break
        centres[c] = yc
        if g < best:
            best = g
    return best


@njit(cache=True)
def _residual_windowed(u, phi, pl, wvl, wdl, rvl, rdl, pr, wvr, wdr, rvr, rdr, cl, nl, cr_, nr, half):
    c = math.cos(phi)
    s = math.sin(phi)
    gl = window_min_nb(u, pl[P_R0], c, s, pl, wvl, wdl, rvl, rdl, cl, nl, half)
    gr = window_min_nb(-u, pr[P_R0], c, -s, pr, wvr, wdr, rvr, rdr, cr_, nr, half)
    return gl - gr, gl, gr


@njit(cache=True)
def solve_roll_nb(u, pl, wvl, wdl, rvl, rdl, pr, wvr, wdr, rvr, rdr, work_l, work_r, lever, stride, phi0, cl,
                  cr_, ncand):
    """Roll angle at which both wheels touch their rails after the same drop; returns (phi, drop, ok).

    f(phi) = G_left(phi) - G_right(phi), G the smallest vertical gap with the wheelset centre at the nominal
    height (the vertical gap is exactly the drop that brings a wheel into contact). f rises with phi at about
    ``lever`` (m/rad, the distance between the contact points): a fixed-slope step from phi0 brackets the
    root, then the Illinois variant of regula falsi converges to |f| < 1e-12 m. The two lowest minima of a
    full scan are followed in windows during the iteration; a full scan at the converged roll checks that no
    other part of either wheel comes closer (else the solve restarts from there with the new minima).
    ``cl``/``cr_`` (size 2) hold the tracked minima; ``ncand[0:2]`` their counts (> 0: start from them, as
    the previous shift left them; 0: start with a full scan). Both are updated.
    """
    half = 2.0 * stride * pl[P_HW]
    start = phi0
    for _round in range(4):
        c0 = math.cos(start)
        s0 = math.sin(start)
        nl = ncand[0]
        nr = ncand[1]
        if _round > 0 or nl == 0 or nr == 0:
            gl, nl = scan_candidates_nb(u, pl[P_R0], c0, s0, pl, wvl, wdl, rvl, rdl, work_l, stride, cl)
            gr, nr = scan_candidates_nb(-u, pr[P_R0], c0, -s0, pr, wvr, wdr, rvr, rdr, work_r, stride, cr_)
            ncand[0] = nl
            ncand[1] = nr
        else:
            f0, gl, gr = _residual_windowed(u, start, pl, wvl, wdl, rvl, rdl, pr, wvr, wdr, rvr, rdr, cl, nl,
                                            cr_, nr, half)
        if nl == 0 or nr == 0 or gl >= BIG_GAP or gr >= BIG_GAP:
            ncand[0] = 0
            ncand[1] = 0
            return np.nan, np.nan, False
        a = start
        fa = gl - gr
        phi = a
        drop = 0.5 * (gl + gr)
        if fa != 0.0:
            b = a - fa / lever
            fb, gl, gr = _residual_windowed(u, b, pl, wvl, wdl, rvl, rdl, pr, wvr, wdr, rvr, rdr, cl, nl, cr_,
                                            nr, half)
            grow = 1.0
            it = 0
            while fa * fb > 0.0:
                it += 1
                if it > 60 or abs(b - start) > 0.2 or gl >= BIG_GAP or gr >= BIG_GAP:
                    ncand[0] = 0
                    ncand[1] = 0
                    return np.nan, np.nan, False
                grow *= 1.6
                a = b
                fa = fb
                b = a - grow * fa / lever
                fb, gl, gr = _residual_windowed(u, b, pl, wvl, wdl, rvl, rdl, pr, wvr, wdr, rvr, rdr, cl, nl,
                                                cr_, nr, half)
            phi = b
            drop = 0.5 * (gl + gr)
            side = 0
            if fb != 0.0:
                for _ in range(200):
                    c = (a * fb - b * fa) / (fb - fa)
                    fc, gl, gr = _residual_windowed(u, c, pl, wvl, wdl, rvl, rdl, pr, wvr, wdr, rvr, rdr, cl,
                                                    nl, cr_, nr, half)
                    phi = c
                    drop = 0.5 * (gl + gr)
                    if abs(fc) < 1e-12 or abs(b - a) < 1e-15:
                        break
                    if fc * fb > 0.0:
                        b = c
                        fb = fc
                        if side == -1:
                            fa *= 0.5
                        side = -1
                    else:
                        a = c
                        fa = fc
                        if side == 1:
                            fb *= 0.5
                        side = 1
        # check: no other part of either wheel is closer than the tracked minima at the converged roll
        c1 = math.cos(phi)
        s1 = math.sin(phi)
        fl, nl2 = scan_candidates_nb(u, pl[P_R0], c1, s1, pl, wvl, wdl, rvl, rdl, work_l, stride, cl)
        fr, nr2 = scan_candidates_nb(-u, pr[P_R0], c1, -s1, pr, wvr, wdr, rvr, rdr, work_r, stride, cr_)
        ncand[0] = nl2
        ncand[1] = nr2
        # tolerance 1e-11 m, relaxed in later rounds (to 1e-5 m) where noisy profiles leave micro-minima that
        # the windowed and the full-scan refinements resolve differently
        tol = 1e-11 * 100.0 ** _round
        if fl >= drop - tol and fr >= drop - tol:
            return phi, drop, True
        start = phi
    ncand[0] = 0
    ncand[1] = 0
    return np.nan, np.nan, False


@njit(cache=True)
def side_patches_nb(pc, qc, cr, sr, prm, wv, wd, w2, rv, rd, r2, normal, threshold, prominence, work, cand,
                    out, stride):
    """Every contact patch of one wheel in a fixed wheelset pose; returns the number of patches.

    A patch is an interior local minimum of the gap function along the wheel (normal or vertical gap) lying
    within ``threshold`` of the smallest gap; neighbouring minima separated by a hump lower than
    ``prominence`` (above the higher of the two) are one patch, kept at the lower. Patches are written to
    ``out`` (rows, columns C_*) ordered field side first (decreasing yw); their ``gap`` is relative to the
    touching patch (0 there).
    """
    yw0 = prm[P_YW0]
    hw = prm[P_HW]
    h = hw * stride
    n = gap_profile_nb(pc, qc, cr, sr, prm, wv, wd, rv, rd, normal, work, stride)
    gmin = work[0]
    for i in range(1, n):
        if work[i] < gmin:
            gmin = work[i]
    if gmin >= BIG_GAP:
        return 0
    # interior local minima within the threshold
    nc = 0
    for i in range(1, n - 1):
        if work[i] <= work[i - 1] and work[i] <= work[i + 1] and work[i] - gmin <= threshold:
            cand[nc] = i
            nc += 1
    if nc == 0:
        return 0
    # merge minima not separated by a prominent hump (two passes)
    for _ in range(2):
        m = 0
        for j in range(nc):
            if m == 0:
                cand[0] = cand[j]
                m = 1
                continue
            k = cand[m - 1]
            i = cand[j]
            hump = work[k]
            for q in range(k, i + 1):
                if work[q] > hump:
                    hump = work[q]
            if hump - max(work[k], work[i]) < prominence:
                if work[i] < work[k]:
                    cand[m - 1] = i
            else:
                cand[m] = i
                m += 1
        nc = m
    # refine and evaluate each patch (field side first: decreasing index)
    npatch = min(nc, out.shape[0])
    gref = BIG_GAP
    for j in range(npatch):
        i = cand[nc - 1 - j]
        yw, t = refine_min_nb(yw0 + (i - 1) * h, yw0 + (i + 1) * h, pc, qc, cr, sr, prm, wv, wd, rv, rd,
                              normal)
        pp, pq, np_, nq, F, dF = wheel_point_nb(yw, pc, qc, cr, sr, prm, wv, wd)
        if normal:
            dp = np_
            dq = nq
        else:
            dp = 0.0
            dq = -1.0
        t, yr = gap_along_nb(pp, pq, dp, dq, prm, rv, rd)
        zr, dzr = hermite_nb(prm[P_YR0], prm[P_HR], rv, rd, yr)
        d2F = linear_nb(yw0, hw, w2, yw)
        d2zr = linear_nb(prm[P_YR0], prm[P_HR], r2, yr)
        r = prm[P_R0] + F
        row = out[j]
        row[C_YW] = yw
        row[C_ZW] = F
        row[C_YR] = yr
        row[C_ZR] = zr
        row[C_PC] = pp + 0.5 * t * dp
        row[C_QC] = pq + 0.5 * t * dq
        # contact angle: direction of the rail's push on the wheel (-n), > 0 towards the track centre (-p)
        row[C_DELTA] = math.atan2(np_, -nq)
        row[C_R] = r
        g1 = 1.0 + dF * dF
        row[C_KXW] = 1.0 / (r * math.sqrt(g1))  # normal-section curvature cos(delta_w) / r (Meusnier)
        row[C_KYW] = -d2F / (g1 * math.sqrt(g1))  # profile curvature, convex towards the rail > 0
        row[C_KXR] = 0.0  # straight rail
        g2 = 1.0 + dzr * dzr
        row[C_KYR] = d2zr / (g2 * math.sqrt(g2))
        row[C_GAP] = t
        row[C_FPRIME] = dF
        if t < gref:
            gref = t
    for j in range(npatch):
        out[j, C_GAP] = out[j, C_GAP] - gref
    return npatch


@njit(cache=True)
def table_nb(shifts, pl, wvl, wdl, w2l, rvl, rdl, r2l, pr, wvr, wdr, w2r, rvr, rdr, r2r, normal, threshold,
             prominence, lever, stride, roll_stride, out, counts, roll, dz):
    """Contact table over all shifts: roll, centre drop and patches of both wheels (one compiled call)."""
    work_l = np.empty(wvl.shape[0])
    work_r = np.empty(wvr.shape[0])
    cand_l = np.empty(wvl.shape[0], dtype=np.int64)
    cand_r = np.empty(wvr.shape[0], dtype=np.int64)
    phi0 = 0.0
    cl = np.empty(2)
    cr_ = np.empty(2)
    ncand = np.zeros(2, dtype=np.int64)
    for k in range(shifts.shape[0]):
        u = shifts[k]
        phi, drop, ok = solve_roll_nb(u, pl, wvl, wdl, rvl, rdl, pr, wvr, wdr, rvr, rdr, work_l, work_r, lever,
                                      roll_stride, phi0, cl, cr_, ncand)
        if not ok and phi0 != 0.0:
            phi, drop, ok = solve_roll_nb(u, pl, wvl, wdl, rvl, rdl, pr, wvr, wdr, rvr, rdr, work_l, work_r,
                                          lever, roll_stride, 0.0, cl, cr_, ncand)
        if not ok:
            counts[k, 0] = 0
            counts[k, 1] = 0
            roll[k] = np.nan
            dz[k] = np.nan
            continue
        phi0 = phi
        c = math.cos(phi)
        s = math.sin(phi)
        roll[k] = phi
        dz[k] = -drop
        counts[k, 0] = side_patches_nb(u, pl[P_R0] - drop, c, s, pl, wvl, wdl, w2l, rvl, rdl, r2l, normal,
                                       threshold, prominence, work_l, cand_l, out[k, 0], stride)
        counts[k, 1] = side_patches_nb(-u, pr[P_R0] - drop, c, -s, pr, wvr, wdr, w2r, rvr, rdr, r2r, normal,
                                       threshold, prominence, work_r, cand_r, out[k, 1], stride)
