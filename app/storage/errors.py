"""Storage outcomes the API reports as 404 and 409."""

from __future__ import annotations


class NotFoundError(LookupError):
    """No row with that id (or name)."""

    def __init__(self, kind: str, key: object) -> None:
        super().__init__(f"no {kind} {key!r}")
        self.kind = kind
        self.key = key


class ConflictError(Exception):
    """The write contradicts stored data: a name taken, a row in use, a stale version."""

    def __init__(self, message: str, *, field: str | None = None) -> None:
        super().__init__(message)
        self.field = field
