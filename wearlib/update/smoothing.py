"""Low-pass smoothing of a wear-depth distribution along the wheel profile, conserving the worn area.

The filter is the Gaussian profile filter of ISO 16610-21 (the standard filter of surface metrology): weighting
function s(x) = exp(-pi (x / (alpha lc))^2) / (alpha lc), alpha = sqrt(ln 2 / pi), i.e. a Gaussian of standard
deviation sigma = alpha lc / sqrt(2 pi) = 0.1874 lc. Its amplitude transmission for a wave of wavelength L is
exp(-pi (alpha lc / L)^2): 50 % at the cutoff wavelength lc, 99.3 % at 10 lc, 0.0 % at lc / 5.

The filter acts along the profile's arc length (a wear feature's width is measured on the surface, not on its
lateral projection; on a 70 degree flange face the two differ by a factor of three) and is written in
conservative ("scatter") form on the possibly non-uniform grid: node i spreads its worn area w_i d_i over its
neighbours with weights K_ij w_j / sum_k K_ik w_k, so the discrete worn area sum_j w_j d_j (trapezoid weights
in arc length) is conserved to rounding, also at the ends of the grid, and a non-negative distribution stays
non-negative. In the interior of a uniform grid this is exactly a Gaussian convolution.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = [
    "ISO_ALPHA",
    "gaussian_sigma",
    "gaussian_transmission",
    "trapezoid_weights",
    "worn_area",
    "smooth_distribution",
]

#: ISO 16610-21 Gaussian filter constant alpha = sqrt(ln 2 / pi).
ISO_ALPHA = math.sqrt(math.log(2.0) / math.pi)
_TRUNCATE_SIGMAS = 5.0  # the kernel is cut at 5 sigma (weight exp(-12.5) = 4e-6 of the peak)


def gaussian_sigma(cutoff: float) -> float:
    """Standard deviation (m) of the ISO 16610-21 Gaussian weighting function for cutoff wavelength ``cutoff``."""
    # ISO 16610-21:2011, weighting function s(x) = exp(-pi (x / (alpha lc))^2) / (alpha lc)
    return ISO_ALPHA * cutoff / math.sqrt(2.0 * math.pi)


def gaussian_transmission(wavelength: np.ndarray | float, cutoff: float) -> np.ndarray | float:
    """Amplitude transmission of the filter for a sinusoid of ``wavelength`` (same unit as ``cutoff``)."""
    # ISO 16610-21:2011, transmission of the mean line a1/a0 = exp(-pi (alpha lc / lambda)^2)
    return np.exp(-math.pi * (ISO_ALPHA * cutoff / np.asarray(wavelength, dtype=float)) ** 2)


def trapezoid_weights(s: np.ndarray) -> np.ndarray:
    """Node weights w_i of the trapezoid rule on the strictly increasing positions ``s`` (sum = s[-1] - s[0])."""
    s = np.asarray(s, dtype=float)
    w = np.zeros_like(s)
    if s.size < 2:
        return w
    ds = np.diff(s)
    w[:-1] += 0.5 * ds
    w[1:] += 0.5 * ds
    return w


def worn_area(s: np.ndarray, depth: np.ndarray) -> float:
    """Worn cross-section area (m^2): the trapezoid integral of ``depth`` (m) over arc length ``s`` (m)."""
    return float(np.dot(trapezoid_weights(s), np.asarray(depth, dtype=float)))


@njit(cache=True)
def _scatter_gaussian_nb(s, w, d, sigma, truncate):  # pragma: no cover - compiled
    n = s.size
    out = np.zeros(n)
    reach = truncate * sigma
    inv2s2 = 0.5 / (sigma * sigma)
    lo = 0
    hi = 0
    for i in range(n):
        mass = w[i] * d[i]
        if mass == 0.0:
            continue
        while s[lo] < s[i] - reach:
            lo += 1
        if hi < i:
            hi = i
        while hi + 1 < n and s[hi + 1] <= s[i] + reach:
            hi += 1
        norm = 0.0
        for j in range(lo, hi + 1):
            dx = s[j] - s[i]
            norm += math.exp(-dx * dx * inv2s2) * w[j]
        if norm <= 0.0:
            continue
        f = mass / norm
        for j in range(lo, hi + 1):
            dx = s[j] - s[i]
            out[j] += f * math.exp(-dx * dx * inv2s2)
    return out


def smooth_distribution(s: np.ndarray, depth: np.ndarray, cutoff: float) -> np.ndarray:
    """Smooth ``depth`` (on strictly increasing arc-length positions ``s``, m) with the ISO Gaussian filter.

    ``cutoff`` is the cutoff wavelength (m, 50 % transmission). The worn area ``worn_area(s, depth)`` is
    conserved to rounding and the result is non-negative where ``depth`` is. A cutoff of 0 returns a copy.
    """
    s = np.ascontiguousarray(s, dtype=float)
    d = np.ascontiguousarray(depth, dtype=float)
    if s.ndim != 1 or s.shape != d.shape:
        raise ValueError(f"smooth_distribution: positions {s.shape} and depth {d.shape} must be equal 1-D shapes")
    if not (np.all(np.isfinite(s)) and np.all(np.isfinite(d))):
        raise ValueError("smooth_distribution: positions and depth must be finite")
    if s.size > 1 and not np.all(np.diff(s) > 0):
        raise ValueError("smooth_distribution: positions must be strictly increasing")
    if not math.isfinite(cutoff) or cutoff < 0:
        raise ValueError(f"smooth_distribution: cutoff = {cutoff!r}: expected a finite value >= 0")
    if cutoff == 0 or s.size < 3:
        return d.copy()
    return _scatter_gaussian_nb(s, trapezoid_weights(s), d, gaussian_sigma(cutoff), _TRUNCATE_SIGMAS)
