"""wearlib: railway wheel profile wear prediction.

Physics is SI throughout (m, N, Pa, s, rad); millimetres appear only at profile file I/O and in plots.
"""

__version__ = "0.1.0"
