"""Physics core: pure functions and frozen dataclasses, numpy/scipy only.

Units are SI and named in identifiers (``mass_kg``, ``omega_rad_s``). Frames follow the
paper: body X forward, Y left, Z up; earth frame ENU. Nothing here imports another app
layer (tests/test_architecture.py keeps it so).
"""
