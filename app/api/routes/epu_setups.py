"""/api/v1/epu-setups: the EPU setups of the catalogue and the team's own."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Query, Response

from app.api.deps import SessionDep, Writer
from app.api.paging import PagingDep, RowId
from app.api.schemas.catalogue import EPUSetupCreate, EPUSetupRead, EPUSetupUpdate
from app.api.schemas.common import PROBLEMS, PageOut
from app.storage import repository as repo
from app.storage.convert import setup_from_values, setup_values
from app.storage.models import ConfigurationRow, EPUSetupRow
from app.storage.usage import users_of

router = APIRouter(prefix="/epu-setups", tags=["catalogue"], responses=PROBLEMS)

FILTERS = {
    "q": repo.Filter("name", "contains"),
    "motor": repo.Filter("motor", "contains"),
    "origin": repo.Filter("origin"),
    "characterised": repo.Filter("thrust_omega", "not_null"),
}
SORTABLE = ("name", "motor", "propeller_diameter_m", "max_thrust_n", "rotor_arm_kg", "created_at")
COLUMNS = ("name", "motor", "esc", "propeller", "propeller_diameter_m", "rotor_arm_kg",
           "thrust_omega", "torque_omega", "thrust_power", "max_thrust_n", "min_thrust_n",
           "reference_density_kg_m3", "sources")


def read(row: EPUSetupRow) -> EPUSetupRead:
    setup = setup_from_values({c: getattr(row, c) for c in COLUMNS})
    return EPUSetupRead(
        id=row.id, version=row.version, origin=row.origin,
        characterised=setup.characterised,
        omega_max_rad_s=setup.model.omega_max_rad_s if setup.model else None,
        measured_points=row.measured_points, fit_quality=row.fit_quality,
        created_at=row.created_at, updated_at=row.updated_at,
        **{c: getattr(row, c) for c in COLUMNS},
    )


def validated(values: dict) -> dict:
    """Row values after the domain accepted them (physically impossible data is refused)."""
    return setup_values(setup_from_values(values))


@router.get("", response_model=PageOut[EPUSetupRead], summary="List EPU setups")
def list_setups(
    session: SessionDep,
    paging: PagingDep,
    q: Annotated[str | None, Query(max_length=120, description="name contains")] = None,
    motor: Annotated[str | None, Query(max_length=120)] = None,
    origin: Annotated[str | None, Query(pattern="^(seed|user)$")] = None,
    characterised: bool | None = None,
):
    page = repo.list_rows(session, EPUSetupRow, filters=FILTERS, sortable=SORTABLE,
                          values={"q": q, "motor": motor, "origin": origin, "characterised": characterised},
                          sort=paging.sort, page=paging.page, per_page=paging.per_page)
    return PageOut(items=[read(r) for r in page.rows], total=page.total, page=page.page,
                   per_page=page.per_page)


@router.post("", status_code=201, response_model=EPUSetupRead, dependencies=[Writer],
             summary="Add an EPU setup")
def create_setup(body: EPUSetupCreate, session: SessionDep):
    row = repo.create_row(session, EPUSetupRow, {**validated(body.model_dump()), "origin": "user"})
    return read(row)


@router.get("/{setup_id}", response_model=EPUSetupRead, summary="One EPU setup")
def get_setup(setup_id: RowId, session: SessionDep):
    return read(repo.get_row(session, EPUSetupRow, setup_id, "EPU setup"))


@router.patch("/{setup_id}", response_model=EPUSetupRead, dependencies=[Writer],
              summary="Change an EPU setup (optimistic: send the version you read)")
def update_setup(setup_id: RowId, body: EPUSetupUpdate, session: SessionDep):
    row = repo.get_row(session, EPUSetupRow, setup_id, "EPU setup")
    changes = body.model_dump(exclude_unset=True, exclude={"version"})
    merged = {c: getattr(row, c) for c in COLUMNS} | changes
    repo.update_row(session, row, validated(merged), body.version)
    return read(row)


@router.delete("/{setup_id}", status_code=204, dependencies=[Writer], summary="Remove an EPU setup")
def delete_setup(setup_id: RowId, session: SessionDep):
    row = repo.get_row(session, EPUSetupRow, setup_id, "EPU setup")
    repo.delete_row(session, row, users_of(session, ConfigurationRow.setup_id, row.id,
                                           f"EPU setup {row.name!r}"))
    return Response(status_code=204)
