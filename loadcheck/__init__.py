"""loadcheck: dynamic slewing loads on tower cranes, by several methods side by side."""

__version__ = "0.1.0"

GRAVITY_M_S2 = 9.81
"""Acceleration due to gravity used throughout, as in the paper (Stölzner et al. 2020, eq. 1)."""

from loadcheck.hookspecs import hookimpl  # noqa: E402

__all__ = ["GRAVITY_M_S2", "__version__", "hookimpl"]
