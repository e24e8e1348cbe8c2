"""Tests of the mission figure (wearlib/report/track.py)."""

from __future__ import annotations

import numpy as np
import pytest

from wearlib.report.track import plot_track
from wearlib.track import constant_curve, reference_track


def test_plot_reference_track_units_and_file(tmp_path):
    track = reference_track()
    path = tmp_path / "fig" / "track.png"
    fig = plot_track(track, path)
    assert path.is_file() and path.stat().st_size > 10_000
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert not list(path.parent.glob(".*.tmp"))
    ax_k, ax_h, ax_v = fig.axes
    assert "1/km" in ax_k.get_ylabel() and "mm" in ax_h.get_ylabel() and "km/h" in ax_v.get_ylabel()
    assert "km" in ax_v.get_xlabel()
    x, k = ax_k.lines[0].get_data()
    _, h = ax_h.lines[0].get_data()
    _, v = ax_v.lines[0].get_data()
    assert x[0] == 0.0 and x[-1] == pytest.approx(20.0)  # km
    assert np.max(k) == pytest.approx(5.0) and np.min(k) == pytest.approx(-5.0)  # R = 200 m, both hands
    assert np.max(h) == pytest.approx(160.0)  # mm
    assert np.max(v) == pytest.approx(120.0) and np.min(v) == pytest.approx(65.33, abs=0.01)  # km/h


def test_plot_without_path_and_pdf(tmp_path):
    track = constant_curve(500.0, 200.0, direction="right", run_out=50.0)
    fig = plot_track(track)
    assert len(fig.axes) == 3
    _, k = fig.axes[0].lines[0].get_data()
    assert np.min(k) == pytest.approx(-2.0)  # right-hand curve is negative
    out = tmp_path / "curve.pdf"
    plot_track(track, out)
    assert out.read_bytes()[:4] == b"%PDF"
