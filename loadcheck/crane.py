"""The input model: `CraneDefinition`, SI units inside, the unit in every field name.

The JSON form of a crane definition is this model's own JSON; `loadcheck schema` prints
its JSON schema. Every block forbids unknown fields, so a misspelt field is an error,
never silently ignored. Physical checks that belong to the input (positive masses, the
frequency ordering ω1 < √(g/l) < ω2 of Stölzner et al. 2020 §3, …) are validation errors
that name the offending value and the limit.
"""

from __future__ import annotations

import math
import unicodedata
from typing import Annotated, Literal

from pydantic import (
    AfterValidator,
    BaseModel,
    ConfigDict,
    Field,
    ValidationInfo,
    field_validator,
    model_validator,
)

from loadcheck import GRAVITY_M_S2

SCHEMA_VERSION = "1"

PAPER_COAST_TIMES_S: tuple[float, ...] = tuple(float(t) for t in range(0, 21, 2))
"""The 11 coast times t_B = 0, 2, …, 20 s of Stölzner et al. (2020) §4.1."""

MAX_CELL_CHARACTERS = 32_767
"""The most characters an Excel cell holds: longer text could not go back into a workbook."""
_BIDI_CONTROLS = frozenset("\u061c\u200e\u200f\u202a\u202b\u202c\u202d\u202e"
                           "\u2066\u2067\u2068\u2069")


def _plain_text(value: str, *, multiline: bool) -> str:
    """Refuse text a terminal, a report or a workbook cell would show other than typed.

    Control characters (ANSI escape sequences start with one), bidirectional overrides
    and isolates (U+202E …), lone surrogates (not encodable) and text longer than an
    Excel cell are refused; free text may hold line breaks and tabs.
    """
    allowed = "\n\r\t" if multiline else ""
    for index, char in enumerate(value):
        category = unicodedata.category(char)
        if char in _BIDI_CONTROLS:
            raise ValueError(f"holds the bidirectional control U+{ord(char):04X} at "
                             f"character {index + 1}; it would reorder the text where it "
                             "is shown: remove it")
        if category == "Cc" and char not in allowed:
            raise ValueError(f"holds the control character U+{ord(char):04X} at character "
                             f"{index + 1} (an ANSI escape or a line break?); remove it")
        if category == "Cs":
            raise ValueError(f"holds a lone surrogate U+{ord(char):04X} at character "
                             f"{index + 1}, which no file can encode; remove it")
    if len(value) > MAX_CELL_CHARACTERS:
        raise ValueError(f"has {len(value):,} characters; a workbook cell holds at most "
                         f"{MAX_CELL_CHARACTERS:,}")
    return value


Name = Annotated[str, Field(min_length=1, max_length=200),
                 AfterValidator(lambda v: _plain_text(v, multiline=False))]


MAX_TIME_S = 3600.0
"""Longest acceleration time, coast time and simulated duration accepted (one hour): a
slewing cycle is seconds to minutes; far larger values are typing errors that would make
the exact solution search millions of oscillation periods."""
MAX_FREQUENCY_RAD_S = 100.0
"""Highest natural frequency accepted (about 16 Hz): a tower crane's slewing modes lie
far below; a larger value is a unit error (Hz typed as rad/s the other way round …)."""


class _Block(BaseModel):
    # No NaN or infinity, and no true/false where a number belongs.
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False, strict=True)


class CraneInfo(_Block):
    """What the crane is. Only manufacturer, model and type are needed to run."""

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

    @field_validator("identifier", "revision", "prepared_by", "checked_by", "description")
    @classmethod
    def _plain_free_text(cls, value: str | None) -> str | None:
        return None if value is None else _plain_text(value, multiline=True)


class MassItem(_Block):
    """One structural mass item, rigidly slewing with the crane."""

    name: Name
    mass_kg: float = Field(gt=0, description="Mass of the item in kg.")
    radius_m: float = Field(
        description=(
            "Horizontal distance of the item's centre of gravity from the slewing axis in m; "
            "negative on the counter-jib side."
        )
    )


class Masses(_Block):
    """The slewing part of the crane: structural mass items and the drive's inertia."""

    items: list[MassItem] = Field(min_length=1)
    drive_inertia_kg_m2: float = Field(
        0.0,
        ge=0,
        description="Rotating drive parts reduced to the slewing axis, in kg·m².",
    )

    @field_validator("items")
    @classmethod
    def _unique_names(cls, items: list[MassItem]) -> list[MassItem]:
        _check_unique([item.name for item in items], "mass item")
        return items


DriveProfile = Literal["rectangular", "jerk_limited"]
DriveCharacter = Literal["smooth", "sudden", "backlash"]


class Drive(_Block):
    """One setting of the slewing drive (a row of Stölzner et al. 2020, Table 1)."""

    name: Name
    speed_rad_s: float = Field(gt=0, description="Slewing speed ω in rad/s.")
    acceleration_rad_s2: float = Field(
        gt=0, description="Mean angular acceleration ω̇ over the acceleration phase, rad/s²."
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

    @property
    def acceleration_time_s(self) -> float:
        """t_a = ω/ω̇, the same for deceleration."""
        return self.speed_rad_s / self.acceleration_rad_s2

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
        if self.profile == "jerk_limited":
            if self.jerk_time_s is None:
                raise ValueError("profile 'jerk_limited' needs jerk_time_s")
            t_a = self.acceleration_time_s
            if 2 * self.jerk_time_s > t_a:
                raise ValueError(
                    f"jerk_time_s = {self.jerk_time_s:g} s is too long: two ramps must fit in "
                    f"the acceleration time t_a = ω/ω̇ = {t_a:.4g} s (limit {t_a / 2:.4g} s)"
                )
        return self


class Configuration(_Block):
    """One position of the hoist load with the crane's natural frequencies there."""

    name: Name
    load_kg: float = Field(gt=0, description="Hoist load m1 in kg.")
    radius_m: float = Field(gt=0, description="Load radius r from the slewing axis in m.")
    rope_length_m: float = Field(gt=0, description="Pendulum length l in m.")
    omega1_rad_s: float = Field(
        gt=0,
        le=MAX_FREQUENCY_RAD_S,
        description=(
            "Lowest natural angular frequency ω1 (boom tip and load in phase), rad/s, "
            "from the crane's FE modal analysis."
        ),
    )
    omega2_rad_s: float = Field(
        gt=0,
        le=MAX_FREQUENCY_RAD_S,
        description=(
            "Lowest natural angular frequency ω2 with boom tip and load out of phase, rad/s."
        ),
    )

    @property
    def pendulum_frequency_rad_s(self) -> float:
        """√(g/l), the rigid-suspension pendulum frequency."""
        return math.sqrt(GRAVITY_M_S2 / self.rope_length_m)

    @field_validator("omega1_rad_s", "omega2_rad_s")
    @classmethod
    def _either_side_of_the_pendulum(cls, value: float, info: ValidationInfo) -> float:
        """ω1 < √(g/l) < ω2 (Stölzner et al. 2020 §3), checked at the frequency at fault."""
        length = info.data.get("rope_length_m")
        if length is None or not value > 0:
            return value
        limit = math.sqrt(GRAVITY_M_S2 / length)
        below = info.field_name == "omega1_rad_s"
        if (value < limit) if below else (value > limit):
            return value
        name, side = ("ω1", "below") if below else ("ω2", "above")
        raise ValueError(
            f"{name} = {value:.6g} rad/s must be {side} the pendulum frequency "
            f"√(g/l) = {limit:.6g} rad/s for rope length {length:g} m "
            "(Stölzner et al. 2020 §3: ω1 < √(g/l) < ω2)"
        )


class Analysis(_Block):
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
    coast_time_search: Literal["discrete", "continuous"] = Field(
        "discrete",
        description=(
            "'discrete': the listed coast times only; 'continuous': also the worst t_B "
            "anywhere between the smallest and the largest listed value."
        ),
    )


class Design(_Block):
    """The manufacturer's design assumptions that the verdicts check."""

    phi5_assumed: float = Field(
        ge=1, description="Φ5 the static calculation used on the slewing inertia forces."
    )
    drive_torque_limit_nm: float | None = Field(
        None, gt=0, description="Largest torque the slewing drive can deliver, N·m."
    )


class CraneDefinition(_Block):
    """A tower crane for the slewing load cases: what every method reads."""

    schema_version: Literal["1"] = Field(
        SCHEMA_VERSION, description="Version of this input format."
    )
    crane: CraneInfo
    masses: Masses
    drives: list[Drive] = Field(min_length=1)
    configurations: list[Configuration] = Field(min_length=1)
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

    @property
    def structure_inertia_kg_m2(self) -> float:
        """Σ m_i·r_i² + J_drive: the slewing part's moment of inertia about the axis."""
        return (
            sum(item.mass_kg * item.radius_m**2 for item in self.masses.items)
            + self.masses.drive_inertia_kg_m2
        )


def _check_unique(names: list[str], what: str) -> None:
    seen: set[str] = set()
    for name in names:
        if name in seen:
            raise ValueError(f"{what} name {name!r} is used twice; names must be unique")
        seen.add(name)
