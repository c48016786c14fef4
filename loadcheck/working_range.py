"""The working-range block of the input and its grid: the configurations radii × load
fractions × rope lengths that a load chart and a structure table give.

In the working range the load at a radius is the load chart's, linear between its
points, times the load fraction. k2 and m2 both fall roughly as 1/r², so they are
interpolated through their rotational equivalents k2·r² and m2·r², linear in r
(interpolating m2 itself would overestimate it by about 13 % midway between 30 m and
45 m). m2 and k2 do not depend on the hoist load or the rope; k1 does. ω1, ω2 of each
point are the roots of eq. 4 with k1 = m1·g/l (eq. 1).

`loadcheck.configurations` turns the points into the configurations the methods see.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Annotated, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from pydantic import Field, ValidationInfo, field_validator, model_validator

from loadcheck.dynamics.vibration_model import frequencies_of, frequency_problem
from loadcheck.input_blocks import (
    InputBlock,
    check_plausible,
    located_errors,
    plausible,
    plausible_load_radius,
)

FloatArray = NDArray[np.float64]


MAX_GENERATED_CONFIGURATIONS = 10_000
"""Most configurations a working range may generate (radii × load fractions × rope
lengths): 50 radii × 4 fractions × 10 rope lengths is 2,000; far more is a typing error."""


class LoadChartPoint(InputBlock):
    """One point of the load chart: the rated load at a radius."""

    radius_m: float = Field(gt=0, description="Load radius r, m.")
    load_kg: float = Field(gt=0, description="Rated hoist load at this radius, kg.")

    plausible_values = field_validator("load_kg")(plausible)
    plausible_radius = field_validator("radius_m")(plausible_load_radius)


MAX_STRUCTURE_MODES = 12
"""Structure modes at most per configuration: six reproduce a detailed crane's
suspension-point history to about 1e-4, twelve to about 1e-6."""
MAX_STRUCTURE_FREQUENCY_RAD_S = 1000.0
"""Highest structure mode accepted (about 160 Hz): far above what a slewing cycle excites;
a larger value is a unit error."""


class StructureMode(InputBlock):
    """One mode of the structure alone (an FE modal analysis without the hoist load, the
    slewing drive locked, the trolley at the load radius), mass-normalised: φᵀ·M·φ = 1.
    `loadcheck.dynamics.structure_modes` and docs/modal-input.md say how they are used and
    how to take them from an FE program."""

    omega_rad_s: float = Field(gt=0, le=MAX_STRUCTURE_FREQUENCY_RAD_S,
                               description="Natural angular frequency ω_i, rad/s.")
    phi_s: float = Field(description=(
        "φ_i(s): the mass-normalised mode's tangential displacement at the load suspension "
        "point (the trolley node), 1/√kg."))
    gamma: float = Field(description=(
        "Γ_i = φ_iᵀ·M·e: the mode's participation in a unit rotation of the turned parts "
        "about the slewing axis (e: their distance from the axis, zero on the tower), √kg·m."))


StructureModeList = Annotated[list[StructureMode],
                              Field(min_length=1, max_length=MAX_STRUCTURE_MODES)]


def structure_modes_problems(modes: Sequence[StructureMode]
                             ) -> list[tuple[tuple[str | int, ...], str]]:
    """Located problems of a list of structure modes: ω strictly ascending, and one mode
    at least that moves the suspension point."""
    problems: list[tuple[tuple[str | int, ...], str]] = []
    for i in range(1, len(modes)):
        if not modes[i].omega_rad_s > modes[i - 1].omega_rad_s:
            problems.append(((i, "omega_rad_s"), (
                f"{modes[i].omega_rad_s:g} rad/s is not above the mode before it, "
                f"{modes[i - 1].omega_rad_s:g} rad/s: list the modes by strictly ascending "
                "frequency (merge or drop a repeated mode)")))
    if modes and all(m.phi_s == 0 for m in modes):
        problems.append(((0, "phi_s"), (
            "no mode moves the suspension point (every phi_s is 0): the hoist load would "
            "not couple to the structure; phi_s is the tangential displacement at the "
            "trolley node")))
    return problems


class StructurePoint(InputBlock):
    """The supporting structure at one load radius: k2 and m2 (Stölzner et al. 2020 §3),
    or the structure's own modes there (`modes`, for ``stoelzner2020-nmode``)."""

    radius_m: float = Field(gt=0, description="Load radius r, m.")
    stiffness_n_per_m: float | None = Field(
        None, gt=0,
        description="k2: lateral stiffness of the structure at the load radius, N/m."
    )
    mass_kg: float | None = Field(
        None, gt=0,
        description="m2: mass of the slewing structure reduced to the load radius, kg."
    )
    modes: StructureModeList | None = Field(
        None, description=(
            "The structure's own modes with the trolley at this radius, instead of k2 and "
            "m2 (not interpolated: the working range's radii must be table radii)."))

    @model_validator(mode="after")
    def _stiffness_and_mass_or_modes(self) -> StructurePoint:
        problems: list[tuple[tuple[str | int, ...], str]] = []
        pair = (self.stiffness_n_per_m, self.mass_kg)
        if self.modes is not None:
            problems += [(("modes", *loc), m) for loc, m in structure_modes_problems(self.modes)]
            for field, value in (("stiffness_n_per_m", pair[0]), ("mass_kg", pair[1])):
                if value is not None:
                    problems.append(((field,), "give either modes or stiffness_n_per_m and "
                                               "mass_kg, not both"))
        elif None in pair:
            for field, value in (("stiffness_n_per_m", pair[0]), ("mass_kg", pair[1])):
                if value is None:
                    problems.append(((field,), "missing: give stiffness_n_per_m and mass_kg "
                                               "(k2, m2), or the structure's modes"))
        if problems:
            raise located_errors(type(self).__name__, problems)
        return self

    plausible_values = field_validator("stiffness_n_per_m")(plausible)
    plausible_radius = field_validator("radius_m")(plausible_load_radius)

    @field_validator("mass_kg")
    @classmethod
    def _plausible_mass(cls, value: float) -> float:
        result = check_plausible(value, "structure_mass_kg")
        assert result is not None
        return result


class WorkingRange(InputBlock):
    """The configurations of the whole working range: radii × load fractions × rope lengths.

    The load at a radius is the load chart's, linear between its points; k2 and m2 are
    interpolated through their rotational equivalents k2·r² and m2·r², linear in r. There
    is no extrapolation: every radius must lie within the load chart and the structure
    table. `generate` expands it; `loadcheck.configurations.configurations_of` makes
    the configurations of it.
    """

    load_chart: list[LoadChartPoint] = Field(
        min_length=1, description="Rated load at each radius, by increasing radius."
    )
    structure: list[StructurePoint] = Field(
        min_length=1, description="k2 and m2 at each radius, by increasing radius."
    )
    radii_m: list[Annotated[float, Field(gt=0)]] = Field(
        min_length=1, description="The load radii to check, m."
    )
    load_fractions: list[Annotated[float, Field(gt=0, le=1)]] = Field(
        default_factory=lambda: [1.0],
        min_length=1,
        description="Fractions of the rated load at each radius to check (default [1.0]).",
    )
    rope_lengths_m: list[Annotated[float, Field(gt=0)]] = Field(
        min_length=1, description="The rope (pendulum) lengths l to check, m."
    )

    @field_validator("load_chart", "structure")
    @classmethod
    def _by_increasing_radius(cls, points: list[LoadChartPoint] | list[StructurePoint],
                              info: ValidationInfo) -> list[Any]:
        problems: list[tuple[tuple[str | int, ...], str]] = []
        for i in range(1, len(points)):
            if not points[i].radius_m > points[i - 1].radius_m:
                problems.append(((i, "radius_m"), (
                    f"{points[i].radius_m:g} m is not above {info.field_name}[{i - 1}].radius_m "
                    f"= {points[i - 1].radius_m:g} m: list the table by increasing radius, "
                    "each radius once")))
        if info.field_name == "structure":
            with_modes = [getattr(p, "modes", None) is not None for p in points]
            if any(with_modes) and not all(with_modes):
                first = with_modes.index(not with_modes[0])
                problems.append(((first,), (
                    "the structure table mixes rows with modes and rows with "
                    "stiffness_n_per_m and mass_kg: give every row the same way (modes are "
                    "not interpolated, k2 and m2 are)")))
        if problems:
            raise located_errors(cls.__name__, problems)
        return points

    @field_validator("radii_m", "load_fractions", "rope_lengths_m")
    @classmethod
    def _each_once_and_radii_within_the_tables(cls, values: list[float], info: ValidationInfo
                                               ) -> list[float]:
        problems: list[tuple[tuple[str | int, ...], str]] = []
        first: dict[float, int] = {}
        for i, value in enumerate(values):
            if value in first:
                problems.append(((i,), f"{value:g} repeats {info.field_name}[{first[value]}]; "
                                       "give each value once"))
            first.setdefault(value, i)
            if info.field_name == "rope_lengths_m":
                try:
                    check_plausible(value, "rope_length_m")
                except ValueError as exc:
                    problems.append(((i,), str(exc)))
        if info.field_name == "radii_m":
            for table, what in (("load_chart", "load chart"), ("structure", "structure table")):
                points = info.data.get(table)
                if not points:
                    continue  # reported at the table
                low, high = points[0].radius_m, points[-1].radius_m
                exact = table == "structure" and points[0].modes is not None
                for i, radius in enumerate(values):
                    if exact and radius not in {p.radius_m for p in points}:
                        problems.append(((i,), (
                            f"{radius:g} m is no radius of the structure table "
                            f"({', '.join(f'{p.radius_m:g}' for p in points)} m): its rows "
                            "give modes, which are not interpolated between radii (the "
                            "mode shapes change); add the modes at this radius or drop it")))
                    elif not low <= radius <= high:
                        problems.append(((i,), (
                            f"{radius:g} m lies outside the {what} ({low:g} m to {high:g} m); "
                            f"loadcheck does not extrapolate: extend {table} or drop the "
                            "radius")))
        if problems:
            raise located_errors(cls.__name__, problems)
        return values

    @model_validator(mode="after")
    def _size_and_frequencies(self) -> WorkingRange:
        """At most `MAX_GENERATED_CONFIGURATIONS`, and every generated configuration's
        ω1, ω2 (eq. 4) either side of √(g/l) and in range."""
        count = len(self.radii_m) * len(self.load_fractions) * len(self.rope_lengths_m)
        if count > MAX_GENERATED_CONFIGURATIONS:
            raise ValueError(
                f"{len(self.radii_m)} radii × {len(self.load_fractions)} load fractions × "
                f"{len(self.rope_lengths_m)} rope lengths = {count} configurations, more than "
                f"{MAX_GENERATED_CONFIGURATIONS}; check the lists")
        problems: list[tuple[tuple[str | int, ...], str]] = []
        for point in generate(self):
            try:
                check_plausible(point.load_kg, "load_kg")
            except ValueError as exc:
                problems.append((("load_fractions", point.fraction_index), (
                    f"configuration {point.name!r}: the load fraction gives {exc}")))
                continue
            problem = point.frequency_problem()
            if problem is not None:
                problems.append((("radii_m", point.radius_index), (
                    f"configuration {point.name!r}: {problem}")))
        if problems:
            raise located_errors(type(self).__name__, problems)
        return self


# ---- interpolation -----------------------------------------------------------------------

def rated_load_kg(chart_radii_m: Sequence[float], chart_loads_kg: Sequence[float],
                  radius_m: ArrayLike) -> FloatArray:
    """The load chart's rated load at each radius, linear between its points.

    :raises ValueError: for a radius outside the chart (no extrapolation).
    """
    return _interpolate(chart_radii_m, chart_loads_kg, radius_m, "load chart")


def structure_at(table_radii_m: Sequence[float], stiffness_n_per_m: Sequence[float],
                 mass_kg: Sequence[float], radius_m: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """k2 and m2 at each radius: k2·r² and m2·r² linear in r between the table's points.

    :raises ValueError: for a radius outside the table (no extrapolation).
    """
    r = np.atleast_1d(np.asarray(radius_m, dtype=float))
    table_r = np.asarray(table_radii_m, dtype=float)
    rotational_k = np.asarray(stiffness_n_per_m, dtype=float) * table_r**2
    rotational_m = np.asarray(mass_kg, dtype=float) * table_r**2
    k2 = _interpolate(table_r, rotational_k, r, "structure table") / r**2
    m2 = _interpolate(table_r, rotational_m, r, "structure table") / r**2
    return k2, m2


def _interpolate(xs: Sequence[float] | FloatArray, ys: Sequence[float] | FloatArray,
                 x: ArrayLike, what: str) -> FloatArray:
    table_x = np.asarray(xs, dtype=float)
    table_y = np.asarray(ys, dtype=float)
    at = np.atleast_1d(np.asarray(x, dtype=float))
    if table_x.size == 0 or np.any(np.diff(table_x) <= 0):
        raise ValueError(f"the {what} needs at least one point, by increasing radius")
    outside = (at < table_x[0]) | (at > table_x[-1])
    if np.any(outside):
        raise ValueError(f"radius {at[np.argmax(outside)]:g} m lies outside the {what} "
                         f"({table_x[0]:g} m to {table_x[-1]:g} m)")
    return np.interp(at, table_x, table_y)


# ---- the product -------------------------------------------------------------------------

@dataclass(frozen=True)
class GeneratedPoint:
    """One configuration of the working range, with the list entries it came from."""

    name: str
    radius_index: int
    fraction_index: int
    rope_index: int
    radius_m: float
    load_fraction: float
    rated_load_kg: float
    load_kg: float
    rope_length_m: float
    structure_stiffness_n_per_m: float
    structure_mass_kg: float
    omega1_rad_s: float
    omega2_rad_s: float
    structure_modes: tuple[StructureMode, ...] | None = None
    """The structure table's modes at this radius (then ω1, ω2 are the paper's choice
    among the coupled frequencies, coupled modes `coupled_modes`, and k2, m2 eqs. 5–6)."""
    coupled_modes: tuple[int, int] | None = None

    @property
    def origin(self) -> str:
        return (f"working_range: radii_m[{self.radius_index}] = {self.radius_m:g} m, "
                f"load_fractions[{self.fraction_index}] = {self.load_fraction:g}, "
                f"rope_lengths_m[{self.rope_index}] = {self.rope_length_m:g} m")

    def frequency_problem(self) -> str | None:
        """What is wrong with ω1, ω2 of eq. 4 here (None: ω1 < √(g/l) < ω2, in range)."""
        return frequency_problem(self.load_kg, self.rope_length_m,
                                 self.structure_stiffness_n_per_m, self.structure_mass_kg,
                                 self.omega1_rad_s, self.omega2_rad_s)


def generate(working_range: WorkingRange) -> list[GeneratedPoint]:
    """The product radii × load fractions × rope lengths (that order), named uniquely."""
    w = working_range
    radii = np.asarray(w.radii_m, dtype=float)
    fractions = np.asarray(w.load_fractions, dtype=float)
    ropes = np.asarray(w.rope_lengths_m, dtype=float)
    rated = rated_load_kg([p.radius_m for p in w.load_chart],
                          [p.load_kg for p in w.load_chart], radii)
    i, j, k = (a.ravel() for a in np.meshgrid(np.arange(radii.size), np.arange(fractions.size),
                                               np.arange(ropes.size), indexing="ij"))
    load = rated[i] * fractions[j]
    names = configuration_names(radii[i], load, ropes[k])
    if w.structure[0].modes is not None:
        return _generate_with_modes(w, names, i, j, k, radii, fractions, rated, load, ropes)
    k2, m2 = structure_at([p.radius_m for p in w.structure],
                          [p.stiffness_n_per_m for p in w.structure],
                          [p.mass_kg for p in w.structure], radii)
    omega1, omega2 = frequencies_of(load, ropes[k], k2[i], m2[i])
    columns = zip(names, i.tolist(), j.tolist(), k.tolist(), radii[i].tolist(),
                  fractions[j].tolist(), rated[i].tolist(), load.tolist(), ropes[k].tolist(),
                  k2[i].tolist(), m2[i].tolist(), omega1.tolist(), omega2.tolist(), strict=True)
    return [GeneratedPoint(*row) for row in columns]


def _generate_with_modes(w: WorkingRange, names: list[str], i: NDArray[np.intp],
                         j: NDArray[np.intp], k: NDArray[np.intp], radii: FloatArray,
                         fractions: FloatArray, rated: FloatArray, load: FloatArray,
                         ropes: FloatArray) -> list[GeneratedPoint]:
    """The points of a structure table that gives modes: each radius takes its own row's
    modes (no interpolation), ω1, ω2, k2, m2 the paper's reduction of the coupled crane."""
    from loadcheck.dynamics.structure_modes import paper_reduction

    row_of = {p.radius_m: p for p in w.structure}
    out: list[GeneratedPoint | None] = [None] * len(names)
    for radius_index in range(radii.size):
        point = row_of[float(radii[radius_index])]
        modes = tuple(point.modes or ())
        members = np.flatnonzero(i == radius_index)
        omega = np.array([[m.omega_rad_s for m in modes]] * members.size)
        phi = np.array([[m.phi_s for m in modes]] * members.size)
        reduced = paper_reduction(load[members], ropes[k[members]], omega, phi)
        for n, member in enumerate(members.tolist()):
            out[member] = GeneratedPoint(
                names[member], radius_index, int(j[member]), int(k[member]),
                float(radii[radius_index]), float(fractions[j[member]]),
                float(rated[radius_index]), float(load[member]), float(ropes[k[member]]),
                float(reduced.structure_stiffness_n_per_m[n]),
                float(reduced.structure_mass_kg[n]), float(reduced.omega1_rad_s[n]),
                float(reduced.omega2_rad_s[n]), structure_modes=modes,
                coupled_modes=(int(reduced.omega1_mode[n]), int(reduced.omega2_mode[n])))
    return [p for p in out if p is not None]


def generated_names(working_range: WorkingRange) -> list[str]:
    """The names `generate` gives, without computing the rest."""
    w = working_range
    radii = np.asarray(w.radii_m, dtype=float)
    rated = rated_load_kg([p.radius_m for p in w.load_chart],
                          [p.load_kg for p in w.load_chart], radii)
    i, j, k = (a.ravel() for a in np.meshgrid(np.arange(radii.size),
                                               np.arange(len(w.load_fractions)),
                                               np.arange(len(w.rope_lengths_m)), indexing="ij"))
    load = rated[i] * np.asarray(w.load_fractions, dtype=float)[j]
    return configuration_names(radii[i], load, np.asarray(w.rope_lengths_m, dtype=float)[k])


def configuration_name(radius_m: float, load_kg: float, rope_length_m: float,
                       extra_digits: int = 0) -> str:
    """``R60 1.80t l3``: radius in m, load in t (two decimals), rope length in m."""
    digits = 6 + extra_digits
    return (f"R{radius_m:.{digits}g} {load_kg / 1000:.{2 + extra_digits}f}t "
            f"l{rope_length_m:.{digits}g}")


def configuration_names(radii_m: Sequence[float] | FloatArray,
                        loads_kg: Sequence[float] | FloatArray,
                        rope_lengths_m: Sequence[float] | FloatArray) -> list[str]:
    """Names of configurations, unique: names that round alike get more digits."""
    values = list(zip(np.asarray(radii_m, dtype=float).tolist(),
                      np.asarray(loads_kg, dtype=float).tolist(),
                      np.asarray(rope_lengths_m, dtype=float).tolist(), strict=True))
    extra = [0] * len(values)
    names = [configuration_name(*v) for v in values]
    for _ in range(12):  # 17 significant digits tell every two doubles apart
        seen: dict[str, list[int]] = {}
        for n, name in enumerate(names):
            seen.setdefault(name, []).append(n)
        clashes = [n for group in seen.values() if len(group) > 1 for n in group]
        if not clashes:
            break
        for n in clashes:
            extra[n] += 1
            names[n] = configuration_name(*values[n], extra_digits=extra[n])
    return names
