"""The mission figure (the paper's Figure 1c): curvature, cant and speed against the distance along the track.

Axes in display units: distance in km, curvature in 1/km (= 1000 / R in m, left-hand curves > 0), cant in
mm (outer rail above inner rail), speed in km/h.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from wearlib._io import atomic_output
from wearlib.track import Track

__all__ = ["plot_track"]


def _dense_positions(track: Track, step: float) -> np.ndarray:
    """The track nodes plus a regular grid (speed ramps are curved between nodes: V^2 is linear in s)."""
    n = max(2, int(np.ceil(track.length / step)) + 1)
    return np.union1d(track.s, np.linspace(track.start, track.end, n))


def plot_track(track: Track, path: str | os.PathLike[str] | None = None, *, step: float = 5.0) -> Figure:
    """Figure of curvature, cant and speed over s (three stacked axes); saved atomically to ``path`` if given.

    The file format follows the suffix of ``path`` (e.g. .png, .pdf, .svg).
    """
    s = _dense_positions(track, step)
    curvature, cant, speed = track.at(s)
    km = s / 1000.0
    fig = Figure(figsize=(10.0, 7.0), layout="constrained")
    ax_k, ax_h, ax_v = fig.subplots(3, 1, sharex=True)
    ax_k.plot(km, curvature * 1000.0, color="tab:blue", lw=1.0)
    ax_k.axhline(0.0, color="0.6", lw=0.6)
    ax_k.set_ylabel("curvature [1/km]\n(left > 0)")
    ax_h.plot(km, cant * 1000.0, color="tab:orange", lw=1.0)
    ax_h.set_ylabel("cant [mm]")
    ax_v.plot(km, speed * 3.6, color="tab:green", lw=1.0)
    ax_v.set_ylabel("speed [km/h]")
    ax_v.set_xlabel("distance along the track [km]")
    ax_v.set_ylim(bottom=0.0)
    for ax in (ax_k, ax_h, ax_v):
        ax.grid(True, lw=0.4, alpha=0.6)
    ax_v.set_xlim(km[0], km[-1])
    title = track.name or "track"
    fig.suptitle(
        f"{title}: {track.length / 1000.0:.3g} km, {len(track.curves())} curves, "
        f"running time {track.duration / 60.0:.1f} min"
    )
    if path is not None:
        target = Path(path)
        fmt = target.suffix.lstrip(".").lower() or "png"
        with atomic_output(target) as tmp:
            fig.savefig(tmp, format=fmt, dpi=150)
    return fig
