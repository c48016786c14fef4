"""The quasi-static boom-tip deflection a method's structure factor implies.

Every configuration states the crane's natural frequencies ω1 and ω2, so the structure's
lateral stiffness k2 at the load suspension point is known for every method, not only
for the vibration model: m2 and k2 follow from eqs. 4–6 of Stölzner et al. (2020), and
the quasi-static deflection under the mean acceleration a_m = r·ω̇ is
x2,m = −(m1 + m2)·a_m/k2 (eq. 8). A method whose factor on the structure's inertia
forces is Φ gives the deflection Φ·x2,m — the quantity the paper's Figures 6 and 9
compare across methods.
"""

from __future__ import annotations

from loadcheck.crane import Configuration, Drive
from loadcheck.dynamics.vibration_model import identify
from loadcheck.results import Quantity
from loadcheck.rigid_body import AppliedFactor

DEFLECTION_SOURCE = "Stölzner et al. (2020)"
DEFLECTION_CLAUSE = "§3, eqs. 4–6 (m2, k2 from ω1, ω2) and eq. 8 (x2,m)"


def static_boom_tip_deflection_m(configuration: Configuration, drive: Drive) -> float:
    """x2,m = −(m1 + m2)·r·ω̇/k2, with m2, k2 identified from ω1 and ω2 (eqs. 4–6, 8)."""
    parameters = identify(configuration.load_kg, configuration.rope_length_m,
                          configuration.omega1_rad_s, configuration.omega2_rad_s)
    _, x2_static = parameters.quasi_static(configuration.radius_m * drive.acceleration_rad_s2)
    return float(x2_static[0])


def boom_tip_deflection(
    configuration: Configuration, drive: Drive, structure_factor: AppliedFactor
) -> dict[str, Quantity]:
    """`x2_static_m` and `boom_tip_deflection_m` = factor·x2,m as result quantities."""
    x2_static = static_boom_tip_deflection_m(configuration, drive)
    return {
        "x2_static_m": Quantity(
            value=x2_static, unit="m",
            description="x2,m = −(m1 + m2)·a_m/k2, quasi-static boom-tip deflection "
                        "(negative for a positive slewing acceleration)",
            source_document=DEFLECTION_SOURCE, clause=DEFLECTION_CLAUSE),
        "boom_tip_deflection_m": Quantity(
            value=structure_factor.value * x2_static, unit="m",
            description=f"{structure_factor.name}·x2,m, quasi-static boom-tip deflection "
                        "with this method's factor on the structure (signed as x2,m)",
            source_document=DEFLECTION_SOURCE, clause=DEFLECTION_CLAUSE),
    }
