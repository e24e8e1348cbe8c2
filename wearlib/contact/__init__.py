"""Wheel-rail contact: geometry (contact search, tables, conicity), Hertz, Kalker coefficients, FASTSIM.

Import the submodules directly (``from wearlib.contact.fastsim import fastsim``) so that importing one part
does not compile the others' numba kernels.
"""
