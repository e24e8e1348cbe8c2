"""Track layout (DESIGN.md 4.5): the ``Track`` type, curve design rules and the paper's reference mission.

``Track(s, curvature, cant, speed, name)`` holds curvature (1/m, left-hand > 0), cant (m, outer rail raised
> 0) and speed (m/s) at nodes over s (m); ``reference_track()`` builds the paper's 20 km line of 38 curves;
``constant_curve`` and ``straight`` build simple tracks for tests of the dynamics. See docs/track.md.
"""

from wearlib.track.design import (
    DesignRules,
    TrackError,
    curve_cant,
    curve_speed,
    transition_length,
    unbalanced_acceleration,
)
from wearlib.track.reference import REFERENCE_RADII, ReferenceLayout, reference_layout, reference_track
from wearlib.track.track import CSV_COLUMNS, Track, constant_curve, straight

__all__ = [
    "CSV_COLUMNS",
    "DesignRules",
    "REFERENCE_RADII",
    "ReferenceLayout",
    "Track",
    "TrackError",
    "constant_curve",
    "curve_cant",
    "curve_speed",
    "reference_layout",
    "reference_track",
    "straight",
    "transition_length",
    "unbalanced_acceleration",
]
