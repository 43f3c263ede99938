"""Store an import as a new EPU setup row: one insert in the caller's transaction."""

from __future__ import annotations

from sqlalchemy.orm import Session

from app.importers.thrust_stand import ThrustStandImport
from app.storage.models import EPUSetupRow
from app.storage.repository import create_row


def store_import(session: Session, result: ThrustStandImport) -> EPUSetupRow:
    """Insert the setup with its points, fit quality and sources (ConflictError if the
    name is taken). Nothing is written before the import has passed every check."""
    return create_row(session, EPUSetupRow, {**result.setup_values, "origin": "user"})
