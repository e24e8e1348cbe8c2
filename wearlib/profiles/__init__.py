"""Wheel and rail profiles: the ``Profile`` type, the S1002 and UIC60 generators, file I/O, flange metrics."""

from wearlib.profiles.errors import ProfileError
from wearlib.profiles.profile import Profile, validate_points
from wearlib.profiles.s1002 import s1002, s1002_z
from wearlib.profiles.uic60 import uic60, uic60_z

__all__ = ["Profile", "ProfileError", "s1002", "s1002_z", "uic60", "uic60_z", "validate_points"]
