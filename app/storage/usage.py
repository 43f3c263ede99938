"""Which configurations use a row, said as the reason a delete is refused."""

from __future__ import annotations

from sqlalchemy import select
from sqlalchemy.orm import Session

from app.storage.models import ConfigurationRow


def users_of(session: Session, column, row_id: int, label: str, shown: int = 3) -> str | None:
    """None if unused, else '<label> is used by N configurations: a, b, c'."""
    names = list(session.scalars(select(ConfigurationRow.name).where(column == row_id).limit(shown + 1)))
    if not names:
        return None
    total = len(names) if len(names) <= shown else f"{shown}+"
    listed = ", ".join(repr(n) for n in names[:shown])
    return f"{label} is used by {total} configuration(s): {listed}; delete or change them first"
