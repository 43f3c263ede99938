"""The one domain error type of heavylift.

Every bad input anywhere in the physics core raises :class:`DomainError` with a sentence
a user understands and, where it applies, the name of the offending field. The API turns
it into RFC 9457 problem+json in one handler; the CLI prints it on one line.
"""

from __future__ import annotations


class DomainError(ValueError):
    """Input that is malformed, physically impossible or outside the model's range."""

    def __init__(self, message: str, *, field: str | None = None) -> None:
        super().__init__(message)
        self.field = field
        self.reason = message

    def __str__(self) -> str:
        message = super().__str__()
        return f"{self.field}: {message}" if self.field else message


class UnknownNameError(DomainError):
    """A catalogue name (setup, battery, topology, module) that does not exist."""


class UncharacterisedError(DomainError):
    """An EPU setup without fitted coefficients (e.g. setups 7 and 8 of Table 1)."""
