"""Wheel and rail profiles: the ``Profile`` type, the S1002 and UIC60 generators, file I/O, flange metrics.

Conventions and file formats: docs/profiles.md.
"""

from wearlib.profiles.errors import ProfileError
from wearlib.profiles.io import read_profile, write_profile
from wearlib.profiles.metrics import FlangeMetrics, flange_angle, flange_metrics, limit_violations
from wearlib.profiles.profile import Profile, validate_points
from wearlib.profiles.s1002 import s1002, s1002_z
from wearlib.profiles.uic60 import uic60, uic60_z

__all__ = [
    "FlangeMetrics",
    "Profile",
    "ProfileError",
    "flange_angle",
    "flange_metrics",
    "limit_violations",
    "read_profile",
    "s1002",
    "s1002_z",
    "uic60",
    "uic60_z",
    "validate_points",
    "write_profile",
]
