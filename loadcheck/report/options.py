"""What the user can choose about the PDF report."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

DEFAULT_REFERENCE_METHODS: tuple[str, ...] = ("stoelzner2020",)
"""Methods the comparison divides by when the user names none: the first of these that
the run used. This is configuration (which method the paper proposes as the reference
the standards are compared with), not knowledge of any method's internals; the report
renders every method, this one included, from the generic result fields only."""


@dataclass(frozen=True)
class ReportOptions:
    """Choices for one PDF report.

    :param reference_method: method id whose governing factor the comparison divides
        every other method's by; None: the first of `DEFAULT_REFERENCE_METHODS` the run
        used, and no ratios when it used none of them.
    :param case_tables: 'worst': a method's tables (e.g. its coast-time sweep) are printed
        and plotted for its governing case only; 'all': also for every case, in the
        appendix's configuration details (implies `appendix`).
    :param appendix: print the appendix: the index of configurations and every
        configuration's values and design forces for every drive setting — of the binding
        method (True or 'binding'; of every method when none binds), or of every method
        ('all').
    :param design_case_limit: up to this many governing cases (with a binding method) or
        configurations (without), the design load cases list every mass item's forces per
        case or configuration; above it, one line per configuration (the item forces are
        then in the appendix and the JSON).
    """

    reference_method: str | None = None
    case_tables: Literal["worst", "all"] = "worst"
    appendix: bool | Literal["binding", "all"] = False
    design_case_limit: int = 12

    @property
    def with_appendix(self) -> bool:
        return bool(self.appendix) or self.case_tables == "all"

    @property
    def appendix_of_every_method(self) -> bool:
        """Whether the appendix's details cover every method, not only the binding one."""
        return self.appendix == "all" or self.case_tables == "all"

    def reference_for(self, method_ids: list[str]) -> str | None:
        """The reference method among `method_ids`, or None."""
        if self.reference_method is not None:
            return self.reference_method if self.reference_method in method_ids else None
        return next((m for m in DEFAULT_REFERENCE_METHODS if m in method_ids), None)
