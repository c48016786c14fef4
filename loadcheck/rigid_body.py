"""Rigid-body kinetics of slewing (ISO 8686-1 / -3), shared by every method.

Forces are horizontal, on each structural mass item i and on the hoist load (held fixed
at the load radius r, ISO 8686-1's load position):

- tangential inertia force  F_i = m_i·r_i·ω̇  (signed: + in the slewing sense on the jib
  side, − on the counter-jib side, where r_i < 0);
- centrifugal force         C_i = m_i·r_i·ω²  (signed along the jib axis: + towards the
  jib head, i.e. always away from the slewing axis);
- slewing torque            M = ω̇·(Σ m_i·r_i² + J_drive + m1·r²).

Each method chooses the factors: one on the structure's inertia forces, one on the hoist
load's, one on the centrifugal forces. The design torque applies the inertia factors to
their parts of the moment of inertia.
"""

from __future__ import annotations

from dataclasses import dataclass

from loadcheck.crane import Configuration, CraneDefinition, Drive
from loadcheck.results import Force, Quantity

HOIST_LOAD = "hoist load"


@dataclass(frozen=True)
class AppliedFactor:
    """A factor as applied to forces: its key in `CaseResult.factors` and its value."""

    name: str
    value: float


@dataclass(frozen=True)
class RigidBodyLoads:
    forces: list[Force]
    torque_rigid: Quantity
    torque_design: Quantity
    quantities: dict[str, Quantity]


def rigid_body_loads(
    crane: CraneDefinition,
    configuration: Configuration,
    drive: Drive,
    *,
    structure_inertia: AppliedFactor,
    load_inertia: AppliedFactor,
    centrifugal: AppliedFactor,
    source_document: str,
    inertia_clause: str | None,
    centrifugal_clause: str | None,
) -> RigidBodyLoads:
    """Inertia and centrifugal forces and the slewing torque, rigid and factored."""
    w = drive.speed_rad_s
    w_dot = drive.acceleration_rad_s2
    forces: list[Force] = []

    def add(item: str, kind: str, rigid: float, factor: AppliedFactor, clause: str | None):
        forces.append(
            Force(
                item=item,
                kind=kind,  # type: ignore[arg-type]
                rigid_body_n=rigid,
                factor_name=factor.name,
                factor=factor.value,
                design_n=factor.value * rigid,
                clause=clause,
            )
        )

    for item in crane.masses.items:
        add(item.name, "inertia", item.mass_kg * item.radius_m * w_dot,
            structure_inertia, inertia_clause)
    load_inertia_n = configuration.load_kg * configuration.radius_m * w_dot
    add(HOIST_LOAD, "inertia", load_inertia_n, load_inertia, inertia_clause)
    for item in crane.masses.items:
        add(item.name, "centrifugal", item.mass_kg * item.radius_m * w**2,
            centrifugal, centrifugal_clause)
    add(HOIST_LOAD, "centrifugal", configuration.load_kg * configuration.radius_m * w**2,
        centrifugal, centrifugal_clause)

    j_structure = crane.structure_inertia_kg_m2
    j_load = configuration.load_kg * configuration.radius_m**2
    torque_rigid = w_dot * (j_structure + j_load)
    torque_design = w_dot * (structure_inertia.value * j_structure + load_inertia.value * j_load)

    def q(value: float, unit: str, description: str, clause: str | None = inertia_clause):
        return Quantity(value=value, unit=unit, description=description,
                        source_document=source_document, clause=clause)

    quantities = {
        "structure_inertia_kg_m2": q(j_structure, "kg·m²",
                                     "Σ m_i·r_i² + J_drive of the slewing part"),
        "load_inertia_kg_m2": q(j_load, "kg·m²", "m1·r² of the hoist load at the jib head"),
        "tangential_acceleration_m_s2": q(configuration.radius_m * w_dot, "m/s²",
                                          "a_m = r·ω̇ at the load radius"),
        "acceleration_time_s": q(drive.acceleration_time_s, "s", "t_a = ω/ω̇"),
    }
    return RigidBodyLoads(
        forces=forces,
        torque_rigid=q(torque_rigid, "N·m", "ω̇·(Σ m_i·r_i² + J_drive + m1·r²)"),
        torque_design=q(
            torque_design, "N·m",
            f"ω̇·({structure_inertia.name}·(Σ m_i·r_i² + J_drive) + {load_inertia.name}·m1·r²)",
        ),
        quantities=quantities,
    )
