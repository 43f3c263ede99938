"""/api/v1/batteries: LiPo batteries of the catalogue and the team's own."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Query, Response

from app.api.deps import SessionDep, Writer
from app.api.paging import PagingDep, RowId
from app.api.schemas.catalogue import BatteryCreate, BatteryRead, BatteryUpdate
from app.api.schemas.common import PROBLEMS, PageOut
from app.storage import repository as repo
from app.storage.convert import battery_from_values, battery_values
from app.storage.models import BatteryRow, ConfigurationRow
from app.storage.usage import users_of

router = APIRouter(prefix="/batteries", tags=["catalogue"], responses=PROBLEMS)

FILTERS = {
    "q": repo.Filter("name", "contains"),
    "manufacturer": repo.Filter("manufacturer", "contains"),
    "origin": repo.Filter("origin"),
    "cells": repo.Filter("cells"),
    "capacity_ah_min": repo.Filter("capacity_ah", "min"),
    "capacity_ah_max": repo.Filter("capacity_ah", "max"),
}
SORTABLE = ("name", "manufacturer", "capacity_ah", "c_rate", "mass_kg", "created_at")
COLUMNS = ("name", "manufacturer", "cells", "capacity_ah", "c_rate", "mass_kg", "sources")


def read(row: BatteryRow) -> BatteryRead:
    battery = battery_from_values({c: getattr(row, c) for c in COLUMNS})
    return BatteryRead(
        id=row.id, version=row.version, origin=row.origin,
        nominal_voltage_v=battery.nominal_voltage_v, energy_wh=battery.energy_wh,
        max_current_a=battery.max_current_a,
        specific_energy_wh_per_kg=battery.specific_energy_wh_per_kg,
        created_at=row.created_at, updated_at=row.updated_at,
        **{c: getattr(row, c) for c in COLUMNS},
    )


def validated(values: dict) -> dict:
    return battery_values(battery_from_values(values), values.get("manufacturer", ""))


@router.get("", response_model=PageOut[BatteryRead], summary="List batteries")
def list_batteries(
    session: SessionDep,
    paging: PagingDep,
    q: Annotated[str | None, Query(max_length=120, description="name contains")] = None,
    manufacturer: Annotated[str | None, Query(max_length=120)] = None,
    origin: Annotated[str | None, Query(pattern="^(seed|user)$")] = None,
    cells: Annotated[int | None, Query(ge=1, le=100)] = None,
    capacity_ah_min: float | None = None,
    capacity_ah_max: float | None = None,
):
    values = {"q": q, "manufacturer": manufacturer, "origin": origin, "cells": cells,
              "capacity_ah_min": capacity_ah_min, "capacity_ah_max": capacity_ah_max}
    page = repo.list_rows(session, BatteryRow, filters=FILTERS, sortable=SORTABLE, values=values,
                          sort=paging.sort, page=paging.page, per_page=paging.per_page)
    return PageOut(items=[read(r) for r in page.rows], total=page.total, page=page.page,
                   per_page=page.per_page)


@router.post("", status_code=201, response_model=BatteryRead, dependencies=[Writer],
             summary="Add a battery")
def create_battery(body: BatteryCreate, session: SessionDep):
    row = repo.create_row(session, BatteryRow, {**validated(body.model_dump()), "origin": "user"})
    return read(row)


@router.get("/{battery_id}", response_model=BatteryRead, summary="One battery")
def get_battery(battery_id: RowId, session: SessionDep):
    return read(repo.get_row(session, BatteryRow, battery_id, "battery"))


@router.patch("/{battery_id}", response_model=BatteryRead, dependencies=[Writer],
              summary="Change a battery (optimistic: send the version you read)")
def update_battery(battery_id: RowId, body: BatteryUpdate, session: SessionDep):
    row = repo.get_row(session, BatteryRow, battery_id, "battery")
    changes = body.model_dump(exclude_unset=True, exclude={"version"})
    merged = {c: getattr(row, c) for c in COLUMNS} | changes
    repo.update_row(session, row, validated(merged), body.version)
    return read(row)


@router.delete("/{battery_id}", status_code=204, dependencies=[Writer], summary="Remove a battery")
def delete_battery(battery_id: RowId, session: SessionDep):
    row = repo.get_row(session, BatteryRow, battery_id, "battery")
    repo.delete_row(session, row, users_of(session, ConfigurationRow.battery_id, row.id,
                                           f"battery {row.name!r}"))
    return Response(status_code=204)
