"""Matplotlib figures (millimetres on the axes; SI everywhere else). Import the submodule you need."""
