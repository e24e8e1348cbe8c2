"""Shared plot style and atomic figure writing for wearlib's report figures.

Figures are built with the object-oriented API (``matplotlib.figure.Figure``), never pyplot, so that no GUI
backend is needed and no global figure state leaks between calls. PNG and SVG files carry no date or
software stamp and SVG ids are salted with a constant, so the same figure gives the same bytes. Axes are in millimetres (and km for
distances); everything passed in is SI.
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Sequence
from pathlib import Path

from matplotlib.figure import Figure

from wearlib._io import atomic_output

__all__ = ["STRATEGY_COLORS", "LIMIT_STYLE", "new_figure", "style_context", "strategy_color", "save_figure",
           "MM", "KM"]

MM = 1e3  # m -> mm on the axes
KM = 1e-3  # m -> km on the axes

#: One colour per strategy, the same in every figure (tab10 order).
STRATEGY_COLORS = {
    "global": "#1f77b4",
    "local-three": "#d62728",
    "local-original": "#2ca02c",
    "local-linear": "#ff7f0e",
    "local-squared": "#9467bd",
}
_FALLBACK = ("#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf")
#: How maintenance limits are drawn.
LIMIT_STYLE = {"color": "0.25", "linestyle": "--", "linewidth": 1.0}

_RC = {
    "font.size": 8.5,
    "axes.titlesize": 9.0,
    "axes.labelsize": 8.5,
    "legend.fontsize": 7.5,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "svg.hashsalt": "wearlib",  # deterministic SVG ids
}


def style_context():
    """Context manager applying the house style; build a whole figure inside it."""
    import matplotlib

    return matplotlib.rc_context(_RC)


def new_figure(width: float = 10.0, height: float = 6.0) -> Figure:
    """A new figure (inches); call inside :func:`style_context`.

    Fixed margins (set by each figure function with ``subplots_adjust``) rather than constrained layout:
    the layout solver tripled the time to write a report figure.
    """
    return Figure(figsize=(width, height))


def strategy_color(name: str, order: Sequence[str] = ()) -> str:
    """The colour of a strategy; unknown names get a stable colour from their position in ``order``."""
    if name in STRATEGY_COLORS:
        return STRATEGY_COLORS[name]
    k = list(order).index(name) if name in order else sum(map(ord, name))
    return _FALLBACK[k % len(_FALLBACK)]


def save_figure(fig: Figure, paths: str | os.PathLike[str] | Iterable[str | os.PathLike[str]],
                dpi: int = 130) -> list[Path]:
    """Write ``fig`` to each path (format from the suffix: .png, .svg, .pdf), each atomically.

    A single path without suffix writes ``<path>.png`` and ``<path>.svg``. Returns the written paths.
    """
    import matplotlib

    if isinstance(paths, (str, os.PathLike)):
        p = Path(paths)
        targets = [p] if p.suffix else [p.with_suffix(".png"), p.with_suffix(".svg")]
    else:
        targets = [Path(x) for x in paths]
    written = []
    for target in targets:
        fmt = target.suffix.lstrip(".").lower()
        if fmt not in ("png", "svg", "pdf"):
            raise ValueError(f"{target}: figure format {fmt!r} not supported (expected .png, .svg or .pdf)")
        meta = {"Software": None} if fmt == "png" else {"Date": None} if fmt in ("svg", "pdf") else None
        with matplotlib.rc_context(_RC), atomic_output(target) as tmp:
            fig.savefig(tmp, format=fmt, dpi=dpi, metadata=meta)
        written.append(target)
    return written
