"""Connects the 3-D scene to the stored catalogue (the scene never sees the database)."""

from __future__ import annotations

from dataclasses import replace

from sqlalchemy import select

from app.catalogue.spec import ConfigurationSpec, build_configuration
from app.scene.viewer import SceneCatalogue, SceneHub
from app.storage.catalogue_db import DatabaseCatalogue, configuration_row_values, spec_from_row
from app.storage.models import BatteryRow, ConfigurationRow, EPUSetupRow
from app.storage import repository as repo


def start_scene(sessions) -> SceneHub:
    """A SceneHub whose panel reads and writes through ``sessions`` (a sessionmaker)."""
    with sessions() as session:
        setups = [r.name for r in session.scalars(
            select(EPUSetupRow).where(EPUSetupRow.thrust_omega.is_not(None)).order_by(EPUSetupRow.id))]
        batteries = [r.name for r in session.scalars(select(BatteryRow).order_by(BatteryRow.id))]

    def build(spec: ConfigurationSpec):
        with sessions() as session:
            return build_configuration(spec, DatabaseCatalogue(session))

    def load(configuration_id: int):
        with sessions() as session:
            row = session.get(ConfigurationRow, configuration_id)
            if row is None:
                return None
            return replace(spec_from_row(row), setup=row.setup.name, battery=row.battery.name), row.name

    def save(spec: ConfigurationSpec) -> int:
        values = {name: getattr(spec, name) for name in ConfigurationSpec.field_names()}
        with sessions.begin() as session:
            row_values = configuration_row_values(values, DatabaseCatalogue(session))
            return repo.create_row(session, ConfigurationRow, {**row_values, "origin": "user"}).id

    def stored() -> list[tuple[int, str]]:
        with sessions() as session:
            return [(r.id, r.name) for r in session.scalars(
                select(ConfigurationRow).order_by(ConfigurationRow.id).limit(200))]

    return SceneHub(SceneCatalogue(setups=setups, batteries=batteries, build=build, load=load,
                                   save=save, stored=stored))
