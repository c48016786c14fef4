"""The report's sections, one module each; each returns a list of flowables."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class SectionRef:
    """A numbered section: its bookmark key and its heading."""

    number: str
    key: str
    title: str

    @property
    def heading(self) -> str:
        return f"{self.number} {self.title}"
