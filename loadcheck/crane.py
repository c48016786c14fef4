"""The input model: `CraneDefinition`, SI units inside, the unit in every field name.

The JSON form of a crane definition is this model's own JSON; `loadcheck schema` prints
its JSON schema. Every block forbids unknown fields, so a misspelt field is an error,
never silently ignored. Physical checks that belong to the input (positive masses, the
frequency ordering ω1 < √(g/l) < ω2 of Stölzner et al. 2020 §3, …) are validation errors
that name the offending value and the limit.
"""

from __future__ import annotations

import math
from typing import Annotated, Any, Literal

from pydantic import (
    Field,
    ModelWrapValidatorHandler,
    ValidationError,
    ValidationInfo,
    field_validator,
    model_validator,
)
from pydantic_core import InitErrorDetails, PydanticCustomError

from loadcheck.constants import GRAVITY_M_S2
from loadcheck.dynamics.vibration_model import (
    MAX_FREQUENCY_RAD_S,
    identify_one,
    implied_frequencies,
    pendulum_frequency_rad_s,
)
from loadcheck.input_blocks import (
    DATE_PATTERN,
    MAX_TIME_S,
    PLAUSIBLE_LIMITS,
    InputBlock,
    Name,
    check_plausible,
    located_errors,
    plain_text,
    plausible,
    plausible_load_radius,
)
from loadcheck.working_range import (
    StructureModeList,
    WorkingRange,
    generate,
    generated_names,
    structure_modes_problems,
)

SCHEMA_VERSION = "1"
MAX_MASS_ITEMS = 1000
"""Most mass items a crane definition may list: every item adds two forces to every case
of every method (200,000 items ran out of memory at 5.8 GB on 56 cases)."""
MIN_PENDULUM_GAP = 1e-9
"""Least relative distance |1 − ω²·l/g| of ω1 or ω2 from the pendulum frequency: closer,
eqs. 5–6 divide by zero to within rounding (an input error, not a result)."""

PAPER_COAST_TIMES_S: tuple[float, ...] = tuple(float(t) for t in range(0, 21, 2))
"""The 11 coast times t_B = 0, 2, …, 20 s of Stölzner et al. (2020) §4.1."""

class RevisionEntry(InputBlock):
    """One line of the load summary's revision history."""

    revision: Name
    date: str | None = Field(None, pattern=DATE_PATTERN, description="YYYY-MM-DD.")
    description: str | None = Field(None, max_length=2000, description="What changed.")

    @field_validator("description")
    @classmethod
    def _plain_free_text(cls, value: str | None) -> str | None:
        return None if value is None else plain_text(value, multiline=True)


class CraneInfo(InputBlock):
    """What the crane is. Only manufacturer, model and type are needed to run.

    The approval fields (prepared / checked / approved by, their dates, the document
    number and the revision history) are printed in the report's approval block.
    """

    manufacturer: Name
    model: Name
    type: Literal["top_slewing", "bottom_slewing"] = Field(
        description="Slewing level, as ISO 4306-3 classifies tower cranes."
    )
    identifier: str | None = Field(None, description="Serial number or project identifier.")
    revision: str | None = None
    prepared_by: str | None = None
    checked_by: str | None = None
    description: str | None = None
    approved_by: str | None = None
    prepared_date: str | None = Field(
        None, pattern=DATE_PATTERN,
        description="YYYY-MM-DD; ignored with a warning: the document is dated when "
                    "it is signed.")
    checked_date: str | None = Field(
        None, pattern=DATE_PATTERN,
        description="YYYY-MM-DD; ignored with a warning: the document is dated when "
                    "it is signed.")
    approved_date: str | None = Field(
        None, pattern=DATE_PATTERN,
        description="YYYY-MM-DD; ignored with a warning: the document is dated when "
                    "it is signed.")
    document_number: str | None = Field(None, description="Number of the load summary document.")
    revision_history: list[RevisionEntry] = Field(
        default_factory=list, description="Revisions of the load summary, oldest first.")

    @field_validator("identifier", "revision", "prepared_by", "checked_by", "description",
                     "approved_by", "document_number")
    @classmethod
    def _plain_free_text(cls, value: str | None) -> str | None:
        return None if value is None else plain_text(value, multiline=True)


class MassItem(InputBlock):
    """One structural mass item, rigidly slewing with the crane."""

    name: Name
    mass_kg: float = Field(gt=0, description="Mass of the item in kg.")
    radius_m: float | None = Field(
        None,
        description=(
            "Horizontal distance of the item's centre of gravity from the slewing axis in m; "
            "negative on the counter-jib side. Or at_load_radius instead."
        ),
    )
    at_load_radius: bool = Field(
        False,
        description=(
            "True for an item that travels with the load (the trolley): its radius is each "
            "configuration's load radius, in place of radius_m."
        ),
    )

    plausible_values = field_validator("mass_kg", "radius_m")(plausible)

    @model_validator(mode="after")
    def _radius_or_at_load_radius(self) -> MassItem:
        if self.at_load_radius and self.radius_m is not None:
            raise located_errors(type(self).__name__, [(("radius_m",), (
                "give radius_m or at_load_radius = true, not both (an item at the load "
                "radius moves with each configuration)"))])
        if not self.at_load_radius and self.radius_m is None:
            raise located_errors(type(self).__name__, [(("radius_m",), (
                "required: the item's radius in m, or at_load_radius = true for the "
                "trolley"))])
        return self

    def radius_at(self, load_radius_m: float) -> float:
        """The item's radius in a configuration with load radius r."""
        return load_radius_m if self.at_load_radius else float(self.radius_m or 0.0)


class Masses(InputBlock):
    """The slewing part of the crane: structural mass items and the drive's inertia."""

    items: list[MassItem] = Field(
        min_length=1, max_length=MAX_MASS_ITEMS,
        description=f"Structural mass items, at most {MAX_MASS_ITEMS:,} (a crane's "
        "calculation has tens; each adds a force per case and method).")
    drive_inertia_kg_m2: float = Field(
        0.0,
        ge=0,
        description="Rotating drive parts reduced to the slewing axis, in kg·m².",
    )
    hook_block_mass_kg: float = Field(
        0.0,
        ge=0,
        description=(
            "Hook block and fixed lifting attachments, kg: they hang on the rope and swing "
            "with the payload, so they are hoist load, added to every configuration's m1."
        ),
    )

    plausible_values = field_validator("drive_inertia_kg_m2", "hook_block_mass_kg")(plausible)

    @field_validator("items")
    @classmethod
    def _unique_names(cls, items: list[MassItem]) -> list[MassItem]:
        _check_unique([item.name for item in items], "mass item")
        return items


DriveProfile = Literal["rectangular", "jerk_limited"]
DriveCharacter = Literal["smooth", "sudden", "backlash"]


class Drive(InputBlock):
    """One setting of the slewing drive (a row of Stölzner et al. 2020, Table 1)."""

    name: Name
    speed_rad_s: float = Field(gt=0, description="Slewing speed ω in rad/s.")
    acceleration_rad_s2: float = Field(
        gt=0, description="Mean angular acceleration ω̇ over the acceleration phase, rad/s²."
    )
    deceleration_rad_s2: float | None = Field(
        None, gt=0,
        description="Mean angular deceleration over the braking phase, rad/s² (the braking "
                    "time is t_d = ω/deceleration); absent: the acceleration, braking "
                    "mirrors accelerating (the paper's cycle).",
    )
    profile: DriveProfile = Field(
        "rectangular",
        description=(
            "Time course of the angular acceleration: 'rectangular' (constant, the paper's "
            "linear velocity ramp) or 'jerk_limited' (ramps over jerk_time_s at each end)."
        ),
    )
    jerk_time_s: float | None = Field(
        None,
        gt=0,
        description="Ramp time of the acceleration at each end, for profile 'jerk_limited'.",
    )
    character: DriveCharacter | None = Field(
        None,
        description=(
            "How the drive changes speed: 'smooth' (without backlash), 'sudden', or "
            "'backlash' (considerable backlash). Used by methods that choose Φ5 from bands."
        ),
    )

    plausible_values = field_validator("speed_rad_s", "acceleration_rad_s2")(plausible)

    @field_validator("deceleration_rad_s2")
    @classmethod
    def _plausible_deceleration(cls, value: float | None) -> float | None:
        """The bounds of an acceleration (a deceleration is one, braking)."""
        return check_plausible(value, "acceleration_rad_s2")

    @property
    def acceleration_time_s(self) -> float:
        """t_a = ω/ω̇."""
        return self.speed_rad_s / self.acceleration_rad_s2

    @property
    def braking_rad_s2(self) -> float:
        """The mean deceleration ω̇_d: ``deceleration_rad_s2``, else the acceleration."""
        return self.deceleration_rad_s2 or self.acceleration_rad_s2

    @property
    def deceleration_time_s(self) -> float:
        """t_d = ω/ω̇_d (t_a when braking mirrors accelerating)."""
        return self.speed_rad_s / self.braking_rad_s2

    @property
    def largest_acceleration_rad_s2(self) -> float:
        """a_max, the largest angular acceleration (in magnitude) of the profile over the
        cycle: ω̇ for 'rectangular', the plateau ω/(t_a − t_j) for 'jerk_limited', the
        larger of the accelerating and braking phases' — the largest value of the
        profile's phases in `dynamics.profiles` (tested equal), written out here so that
        a rigid-body run does not load the solver."""
        return max(self._plateau(self.acceleration_time_s, self.acceleration_rad_s2),
                   self._plateau(self.deceleration_time_s, self.braking_rad_s2))

    def _plateau(self, phase_time_s: float, mean_rad_s2: float) -> float:
        if self.profile == "jerk_limited" and self.jerk_time_s is not None:
            return self.speed_rad_s / (phase_time_s - self.jerk_time_s)
        return mean_rad_s2

    @model_validator(mode="after")
    def _jerk_time_fits(self) -> Drive:
        t_a = self.acceleration_time_s
        if t_a > MAX_TIME_S:
            raise ValueError(
                f"the acceleration time t_a = ω/ω̇ = {t_a:.4g} s exceeds {MAX_TIME_S:g} s; "
                "check the units of speed_rad_s and acceleration_rad_s2"
            )
        if self.profile != "jerk_limited" and self.jerk_time_s is not None:
            raise ValueError(
                f"jerk_time_s is only used with profile 'jerk_limited' (profile is "
                f"{self.profile!r}); remove it or change the profile"
            )
        if self.deceleration_time_s > MAX_TIME_S:
            raise ValueError(
                f"the braking time t_d = ω/deceleration = {self.deceleration_time_s:.4g} s "
                f"exceeds {MAX_TIME_S:g} s; check the units of speed_rad_s and "
                "deceleration_rad_s2"
            )
        if self.profile == "jerk_limited":
            if self.jerk_time_s is None:
                raise ValueError("profile 'jerk_limited' needs jerk_time_s")
            t_a = self.acceleration_time_s
            if 2 * self.jerk_time_s > t_a:
                raise ValueError(
                    f"jerk_time_s = {self.jerk_time_s:g} s is too long: two ramps must fit in "
                    f"the acceleration time t_a = ω/ω̇ = {t_a:.4g} s (limit {t_a / 2:.4g} s)"
                )
            t_d = self.deceleration_time_s
            if 2 * self.jerk_time_s > t_d:
                raise ValueError(
                    f"jerk_time_s = {self.jerk_time_s:g} s is too long: two ramps must fit in "
                    f"the braking time t_d = ω/deceleration = {t_d:.4g} s (limit "
                    f"{t_d / 2:.4g} s)"
                )
        return self


FREQUENCY_AGREEMENT = 1e-6
"""Relative tolerance within which ω1, ω2 given beside k2, m2 must agree with eq. 4."""


class Configuration(InputBlock):
    """One position of the hoist load, with the crane's dynamics there.

    The structure is given either by the two natural frequencies ω1, ω2 of the FE modal
    analysis or by k2 and m2 (lateral stiffness and mass of the supporting structure at
    the load radius); the other pair follows from eqs. 4–6 of Stölzner et al. (2020)
    (`loadcheck.working_range.configurations_of` resolves it). Both pairs at once must
    agree within `FREQUENCY_AGREEMENT`. This model holds what the user gave; fields not
    given are None.
    """

    name: Name
    load_kg: float = Field(gt=0, description="Hoist load m1 in kg.")
    radius_m: float = Field(gt=0, description="Load radius r from the slewing axis in m.")
    rope_length_m: float = Field(gt=0, description="Pendulum length l in m.")
    omega1_rad_s: float | None = Field(
        None,
        gt=0,
        le=MAX_FREQUENCY_RAD_S,
        description=(
            "Lowest natural angular frequency ω1 (boom tip and load in phase), rad/s, "
            "from the crane's FE modal analysis; or give k2 and m2 instead."
        ),
    )
    omega2_rad_s: float | None = Field(
        None,
        gt=0,
        le=MAX_FREQUENCY_RAD_S,
        description=(
            "Lowest natural angular frequency ω2 with boom tip and load out of phase, rad/s."
        ),
    )
    structure_stiffness_n_per_m: float | None = Field(
        None,
        gt=0,
        description=(
            "k2: lateral stiffness of the supporting structure at the load radius, N/m "
            "(e.g. a unit lateral force at the trolley in a static FE run); with "
            "structure_mass_kg instead of ω1, ω2."
        ),
    )
    structure_mass_kg: float | None = Field(
        None,
        gt=0,
        description="m2: mass of the slewing structure reduced to the load radius, kg.",
    )
    structure_modes: StructureModeList | None = Field(
        None,
        description=(
            "The structure's own mass-normalised modes (FE modal analysis without the hoist "
            "load, slewing drive locked, trolley at the load radius), by ascending ω: "
            "instead of ω1, ω2 or k2, m2. stoelzner2020-nmode uses them all; "
            "stoelzner2020 takes ω1, ω2 from the coupled crane by the paper's rule."
        ),
    )

    plausible_values = field_validator("load_kg", "rope_length_m", "structure_stiffness_n_per_m",
                                       "structure_mass_kg")(plausible)
    plausible_radius = field_validator("radius_m")(plausible_load_radius)

    @property
    def pendulum_frequency_rad_s(self) -> float:
        """√(g/l), the rigid-suspension pendulum frequency."""
        return pendulum_frequency_rad_s(self.rope_length_m)

    @field_validator("omega1_rad_s", "omega2_rad_s")
    @classmethod
    def _either_side_of_the_pendulum(cls, value: float | None, info: ValidationInfo
                                     ) -> float | None:
        """ω1 < √(g/l) < ω2 (Stölzner et al. 2020 §3), checked at the frequency at fault."""
        length = info.data.get("rope_length_m")
        if value is None or length is None or not value > 0:
            return value
        limit = pendulum_frequency_rad_s(length)
        below = info.field_name == "omega1_rad_s"
        if (value < limit) if below else (value > limit):
            return value
        name, side = ("ω1", "below") if below else ("ω2", "above")
        raise ValueError(
            f"{name} = {value:.6g} rad/s must be {side} the pendulum frequency "
            f"√(g/l) = {limit:.6g} rad/s for rope length {length:g} m "
            "(Stölzner et al. 2020 §3: ω1 < √(g/l) < ω2)"
        )

    def _structure_from_frequencies_problem(self) -> tuple[str, str] | None:
        """(field, what is wrong) with the k2, m2 that ω1, ω2 imply (eqs. 5–6), or None.

        Eqs. 5–6 divide by (k1 − m1·ω1²)(k1 − m1·ω2²): an ω within `MIN_PENDULUM_GAP`
        (relative, in ω²) of √(g/l) makes that zero to within rounding, and the k2, m2
        implied must be finite and positive and lie below the upper bounds a given k2, m2
        has (a small m1 may imply an m2 below the floor of a given one: that is physics).
        """
        w1, w2 = self.omega1_rad_s, self.omega2_rad_s
        assert w1 is not None and w2 is not None
        pendulum_sq = GRAVITY_M_S2 / self.rope_length_m
        for field, name, w in (("omega1_rad_s", "ω1", w1), ("omega2_rad_s", "ω2", w2)):
            gap = abs(1.0 - w * w / pendulum_sq)
            if gap < MIN_PENDULUM_GAP:
                return field, (f"{name} = {w:.12g} rad/s equals the pendulum frequency √(g/l) = "
                        f"{math.sqrt(pendulum_sq):.12g} rad/s to {gap:.2g} (relative, in ω²): "
                        "eqs. 5–6 then divide by k1 − m1·ω² ≈ 0 and give no k2, m2; check "
                        "the frequencies of the modal analysis")
        k2, m2 = identify_one(self.load_kg, self.rope_length_m, w1, w2)
        for field, what, value in (("structure_stiffness_n_per_m", "k2", k2),
                                   ("structure_mass_kg", "m2", m2)):
            try:
                if not (math.isfinite(value) and value > 0):
                    raise ValueError(f"{value:.6g}, not a positive number")
                if value > PLAUSIBLE_LIMITS[field][0]:
                    check_plausible(value, field)  # raises, saying the probable unit
            except ValueError as exc:
                return "omega1_rad_s", (f"ω1 = {w1:g} rad/s and ω2 = {w2:g} rad/s with m1 = "
                        f"{self.load_kg:g} kg and l = {self.rope_length_m:g} m give {what} = "
                        f"{value:.6g} (eqs. 5–6): {exc}; check ω1 and ω2")
        return None

    @model_validator(mode="after")
    def _frequencies_or_structure(self) -> Configuration:
        """One complete pair (ω1, ω2 or k2, m2), or both pairs in agreement (eq. 4), or
        the structure's modes alone."""
        problems: list[tuple[tuple[str | int, ...], str]] = []
        frequencies = (self.omega1_rad_s, self.omega2_rad_s)
        structure = (self.structure_stiffness_n_per_m, self.structure_mass_kg)
        if self.structure_modes is not None:
            problems += [(("structure_modes", *loc), message)
                         for loc, message in structure_modes_problems(self.structure_modes)]
            for field in ("omega1_rad_s", "omega2_rad_s", "structure_stiffness_n_per_m",
                          "structure_mass_kg"):
                if getattr(self, field) is not None:
                    problems.append(((field,), (
                        "give structure_modes instead of ω1, ω2 and k2, m2, not beside them "
                        "(stoelzner2020 takes ω1, ω2 from the modes by the paper's rule)")))
            if problems:
                raise located_errors(type(self).__name__, problems)
            return self
        for pair, fields, what in (
            (frequencies, ("omega1_rad_s", "omega2_rad_s"), "ω1 and ω2"),
            (structure, ("structure_stiffness_n_per_m", "structure_mass_kg"), "k2 and m2"),
        ):
            for value, field, other in ((pair[0], fields[0], fields[1]),
                                        (pair[1], fields[1], fields[0])):
                if value is None and getattr(self, other) is not None:
                    problems.append(((field,), f"missing: {other} is given, and {what} "
                                               "go together"))
        if problems:
            raise located_errors(type(self).__name__, problems)
        if None in frequencies and None in structure:
            raise ValueError(
                "give the structure's dynamics: omega1_rad_s and omega2_rad_s (the natural "
                "frequencies of the FE modal analysis), or structure_stiffness_n_per_m and "
                "structure_mass_kg (k2 and m2 at the load radius), or structure_modes (the "
                "structure's own modes)"
            )
        if None in structure:
            problem = self._structure_from_frequencies_problem()
            if problem is not None:
                raise located_errors(type(self).__name__, [((problem[0],), problem[1])])
            return self
        k2, m2 = structure
        assert k2 is not None and m2 is not None
        implied = implied_frequencies(self.load_kg, self.rope_length_m, k2, m2)
        if isinstance(implied, str):
            raise located_errors(type(self).__name__, [(("structure_stiffness_n_per_m",),
                                                       implied)])
        if None in frequencies:
            return self
        for field, name, given, derived in (("omega1_rad_s", "ω1", frequencies[0], implied[0]),
                                            ("omega2_rad_s", "ω2", frequencies[1], implied[1])):
            assert given is not None
            difference = abs(given - derived) / derived
            if difference > FREQUENCY_AGREEMENT:
                problems.append(((field,), (
                    f"{name} = {given:.9g} rad/s is given, but k2 = {k2:.9g} N/m and "
                    f"m2 = {m2:.9g} kg imply {name} = {derived:.9g} rad/s (eq. 4): relative "
                    f"difference {difference:.2g}, more than {FREQUENCY_AGREEMENT:g}; give "
                    "one pair only, or make them agree")))
        if problems:
            raise located_errors(type(self).__name__, problems)
        return self


class Analysis(InputBlock):
    """How the dynamic methods sweep and simulate."""

    coast_times_s: list[Annotated[float, Field(ge=0, le=MAX_TIME_S)]] = Field(
        default_factory=lambda: list(PAPER_COAST_TIMES_S),
        min_length=1,
        description="Coast times t_B at constant speed, s (default 0, 2, …, 20 as in the paper).",
    )
    duration_s: float = Field(
        60.0, gt=0, le=MAX_TIME_S, description="Simulated time from the start, s."
    )
    damping_ratio: float = Field(
        0.0,
        ge=0,
        le=0.5,
        description=(
            "Modal damping ratio ζ of every elastic mode (paper: 0). Steel crane structures "
            "have a few per cent; values above 0.5 are refused as not structural damping."
        ),
    )
    frequency_uncertainty: float = Field(
        0.02,
        ge=0,
        le=0.2,
        description=(
            "Relative uncertainty of the natural frequencies ω1, ω2 of the modal analysis "
            "(default 0.02): for configurations given by ω1, ω2 the results are recomputed "
            "with each moved by ± this much, and a spread of the governing utilisation "
            "above 10 % is warned."
        ),
    )
    coast_time_search: Literal["discrete", "continuous"] = Field(
        "continuous",
        description=(
            "'continuous' (default): the listed coast times and the worst t_B anywhere "
            "between the smallest and the largest listed value; 'discrete': the listed "
            "coast times only (reproduces the paper's 11 values)."
        ),
    )


StaticAccelerationBasis = Literal["stated_mean", "profile_max", "drive_torque_limit"]


class Design(InputBlock):
    """The manufacturer's design assumptions that the verdicts check."""

    phi5_assumed: float = Field(
        ge=1, description="Φ5 the static calculation used on the slewing inertia forces."
    )
    drive_torque_limit_nm: float | None = Field(
        None, gt=0, description="Largest torque the slewing drive can deliver, N·m."
    )
    proof_method: str | None = Field(
        None,
        min_length=1,
        description=(
            "Id of the method the proof of strength rests on (binding); the others are "
            "informative. None: no method is binding, the document is a comparison."
        ),
    )
    proof_method_accepted_by: str | None = Field(
        None,
        min_length=1,
        max_length=200,
        description=(
            "Who accepted a binding method that is no standard's for this crane, e.g. "
            "'TÜV Süd, letter 2026-11-30, ref. 4711' (ISO 8686-3's recognised theoretical "
            "analysis); printed on page 1. None: not yet accepted."
        ),
    )
    static_acceleration_basis: StaticAccelerationBasis | None = Field(
        None,
        description=(
            "How the static calculation took its rigid-body slewing loads: 'stated_mean' "
            "(each drive's ω̇ as entered), 'profile_max' (the profile's largest acceleration "
            "a_max) or 'drive_torque_limit' (a = drive_torque_limit_nm / the total slewing "
            "inertia). Required with proof_method: the verdict compares the factored loads "
            "with Φ5 assumed × the rigid-body loads on this basis."
        ),
    )

    plausible_values = field_validator("drive_torque_limit_nm")(plausible)

    @model_validator(mode="after")
    def _basis_stated(self) -> Design:
        problems: list[tuple[tuple[str | int, ...], str]] = []
        if self.proof_method is not None and self.static_acceleration_basis is None:
            problems.append((("static_acceleration_basis",), (
                "design.static_acceleration_basis is required with design.proof_method: "
                "state how the static calculation took its rigid-body loads ('stated_mean', "
                "'profile_max' or 'drive_torque_limit')")))
        if (self.static_acceleration_basis == "drive_torque_limit"
                and self.drive_torque_limit_nm is None):
            problems.append((("drive_torque_limit_nm",), (
                "design.static_acceleration_basis = 'drive_torque_limit' needs "
                "design.drive_torque_limit_nm")))
        if problems:
            raise located_errors(type(self).__name__, problems)
        return self


class CraneDefinition(InputBlock):
    """A tower crane for the slewing load cases: what every method reads."""

    schema_version: Literal["1"] = Field(
        SCHEMA_VERSION, description="Version of this input format."
    )
    crane: CraneInfo
    masses: Masses
    drives: list[Drive] = Field(min_length=1)
    configurations: list[Configuration] = Field(
        description=(
            "Configurations written out one by one; at least one, unless a working_range "
            "generates them (then it may be empty or left out)."
        ),
    )
    working_range: WorkingRange | None = Field(
        None, description="Generates the configurations of the whole working range."
    )
    analysis: Analysis = Field(default_factory=Analysis)
    design: Design
    method_options: dict[str, dict[str, float | int | str | bool]] = Field(
        default_factory=dict,
        description=(
            "Options for single methods, keyed by method id, e.g. "
            "{'iso8686-1:2012': {'phi5': 1.6}}."
        ),
    )

    @field_validator("drives")
    @classmethod
    def _unique_drive_names(cls, drives: list[Drive]) -> list[Drive]:
        _check_unique([d.name for d in drives], "drive")
        return drives

    @field_validator("configurations")
    @classmethod
    def _unique_configuration_names(cls, configurations: list[Configuration]
                                    ) -> list[Configuration]:
        _check_unique([c.name for c in configurations], "configuration")
        return configurations

    @model_validator(mode="wrap")
    @classmethod
    def _configurations_or_working_range(
        cls, data: Any, handler: ModelWrapValidatorHandler[CraneDefinition]
    ) -> CraneDefinition:
        """Explicit configurations, a working range or both: reported with every other
        problem of the definition in one pass."""
        absent: InitErrorDetails | None = None
        if isinstance(data, dict) and data.get("working_range") is not None:
            data = {"configurations": [], **data}  # may be left out beside a working range
        elif isinstance(data, dict) and data.get("configurations") == []:
            absent = InitErrorDetails(
                type="too_short", loc=("configurations",), input=[],
                ctx={"field_type": "List", "min_length": 1, "actual_length": 0})
        try:
            crane = handler(data)
        except ValidationError as exc:
            if absent is None:
                raise
            order = list(cls.model_fields)
            errors: list[InitErrorDetails] = [
                InitErrorDetails(type=PydanticCustomError(e["type"], "{msg}", {"msg": e["msg"]}),
                                 loc=e["loc"], input=e["input"])
                for e in exc.errors()
            ]
            rank = order.index("configurations")
            before = [e for e in errors
                      if e["loc"] and e["loc"][0] in order and order.index(e["loc"][0]) < rank]
            raise ValidationError.from_exception_data(
                cls.__name__, [*before, absent, *(e for e in errors if e not in before)]
            ) from None
        if absent is not None:
            raise ValidationError.from_exception_data(cls.__name__, [absent])
        return crane

    @model_validator(mode="after")
    def _names_of_the_range(self) -> CraneDefinition:
        """No explicit configuration has the name of a generated one."""
        if self.working_range is None:
            if not self.configurations:
                raise ValueError("no configurations: list at least one, or give a working_range")
            return self
        if not {c.name for c in self.configurations} & set(generated_names(self.working_range)):
            return self
        generated = {point.name: point for point in generate(self.working_range)}
        problems: list[tuple[tuple[str | int, ...], str]] = []
        for i, configuration in enumerate(self.configurations):
            point = generated.get(configuration.name)
            if point is not None:
                problems.append((("configurations", i, "name"), (
                    f"{configuration.name!r} is also the name of a configuration the "
                    f"working range generates ({point.origin}); rename this one")))
        if problems:
            raise located_errors(type(self).__name__, problems)
        return self

    def structure_inertia_at(self, load_radius_m: float) -> float:
        """Σ m_i·r_i² + J_drive at load radius r (items at the load radius at r)."""
        return (
            sum(item.mass_kg * item.radius_at(load_radius_m)**2 for item in self.masses.items)
            + self.masses.drive_inertia_kg_m2
        )

    @property
    def structure_inertia_kg_m2(self) -> float:
        """Σ m_i·r_i² + J_drive, for a crane without items at the load radius (else it
        depends on the configuration: `structure_inertia_at`)."""
        if any(item.at_load_radius for item in self.masses.items):
            raise ValueError("an item at the load radius: the slewing inertia depends on the "
                             "configuration (structure_inertia_at)")
        return self.structure_inertia_at(0.0)


def _check_unique(names: list[str], what: str) -> None:
    seen: set[str] = set()
    for name in names:
        if name in seen:
            raise ValueError(f"{what} name {name!r} is used twice; names must be unique")
        seen.add(name)
