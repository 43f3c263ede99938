"""/api/v1/configurations/{id}/sheet.{pdf,html,json,csv} and /px4.params: what leaves
heavylift for the design review and the flight controller (derived on every request)."""

from __future__ import annotations

import re
from typing import Literal

from fastapi import APIRouter, Response

from app.api.deps import CatalogueDep, SessionDep
from app.api.paging import RowId
from app.api.responses import DataJSONResponse
from app.api.schemas.common import PROBLEMS
from app.catalogue.spec import build_configuration
from app.exports.csv_safe import sheet_csv
from app.exports.px4 import params_file
from app.exports.sheet import build_sheet
from app.exports.sheet_html import sheet_html
from app.exports.sheet_pdf import sheet_pdf
from app.physics.configuration import Configuration
from app.storage import repository as repo
from app.storage.catalogue_db import spec_from_row
from app.storage.models import ConfigurationRow

router = APIRouter(prefix="/configurations", tags=["exports"], responses=PROBLEMS)

SheetFormat = Literal["pdf", "html", "json", "csv"]
MEDIA = {"pdf": "application/pdf", "html": "text/html; charset=utf-8",
         "json": "application/json", "csv": "text/csv; charset=utf-8"}


def _stored(configuration_id: int, session, catalogue) -> tuple[ConfigurationRow, Configuration]:
    row = repo.get_row(session, ConfigurationRow, configuration_id, "configuration")
    return row, build_configuration(spec_from_row(row), catalogue)


def _filename(row: ConfigurationRow, suffix: str) -> str:
    slug = re.sub(r"[^A-Za-z0-9._-]+", "-", row.name).strip("-.")[:80]
    return f"{slug or f'configuration-{row.id}'}{suffix}"


@router.get("/{configuration_id}/sheet.{fmt}", summary="Configuration sheet (PDF, HTML, JSON, CSV)",
            responses={200: {"content": {m.split(";")[0]: {} for m in MEDIA.values()},
                             "description": "the sheet in the asked format"}})
def configuration_sheet(configuration_id: RowId, fmt: SheetFormat, session: SessionDep,
                        catalogue: CatalogueDep):
    row, configuration = _stored(configuration_id, session, catalogue)
    sheet = build_sheet(configuration, measured_points=row.setup.measured_points)
    if fmt == "json":
        return DataJSONResponse(sheet.to_dict())
    body = {"pdf": sheet_pdf, "html": sheet_html, "csv": sheet_csv}[fmt](sheet)
    disposition = "inline" if fmt == "html" else "attachment"
    filename = _filename(row, f"-sheet.{fmt}")
    headers = {"Content-Disposition": f'{disposition}; filename="{filename}"'}
    return Response(body, media_type=MEDIA[fmt], headers=headers)


@router.get("/{configuration_id}/px4.params", summary="PX4 control-allocation parameters",
            responses={200: {"content": {"text/plain": {}},
                             "description": "QGroundControl parameter file (FRD frame)"}})
def configuration_px4(configuration_id: RowId, session: SessionDep, catalogue: CatalogueDep):
    row, configuration = _stored(configuration_id, session, catalogue)
    headers = {"Content-Disposition": f'attachment; filename="{_filename(row, ".params")}"'}
    return Response(params_file(configuration), media_type="text/plain; charset=utf-8",
                    headers=headers)
