"""The create / read / update / delete steps that every catalogue resource shares."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from fastapi import Response
from pydantic import BaseModel
from sqlalchemy.orm import Session

from app.api.paging import Paging
from app.api.schemas.common import PageOut
from app.storage import repository as repo
from app.storage.usage import users_of


@dataclass(frozen=True)
class Resource:
    """One table behind a REST collection.

    columns: the row columns a client may set; read: row -> Read schema; validated:
    column values -> row values after the domain accepted them; used_by: the
    configurations column that references this table (deletes of used rows are refused).
    """

    model: type
    kind: str
    columns: tuple[str, ...]
    filters: dict[str, repo.Filter]
    sortable: tuple[str, ...]
    read: Callable[[object], BaseModel]
    validated: Callable[[dict], dict]
    used_by: object

    def page(self, session: Session, paging: Paging, values: dict) -> PageOut:
        page = repo.list_rows(session, self.model, filters=self.filters, sortable=self.sortable,
                              values=values, sort=paging.sort, page=paging.page,
                              per_page=paging.per_page)
        return PageOut(items=[self.read(r) for r in page.rows], total=page.total,
                       page=page.page, per_page=page.per_page)

    def create(self, session: Session, body: BaseModel) -> BaseModel:
        values = self.validated(body.model_dump())
        return self.read(repo.create_row(session, self.model, {**values, "origin": "user"}))

    def get(self, session: Session, row_id: int) -> BaseModel:
        return self.read(repo.get_row(session, self.model, row_id, self.kind))

    def update(self, session: Session, row_id: int, body: BaseModel) -> BaseModel:
        row = repo.get_row(session, self.model, row_id, self.kind)
        changes = body.model_dump(exclude_unset=True, exclude={"version"})
        merged = {c: getattr(row, c) for c in self.columns} | changes
        repo.update_row(session, row, self.validated(merged), body.version)
        return self.read(row)

    def delete(self, session: Session, row_id: int) -> Response:
        row = repo.get_row(session, self.model, row_id, self.kind)
        repo.delete_row(session, row, users_of(session, self.used_by, row.id, f"{self.kind} {row.name!r}"))
        return Response(status_code=204)

