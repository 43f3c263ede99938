"""The data/ catalogue seeds once; later releases add only what is new; user data stands."""

import json
import shutil

from sqlalchemy import func, select

from app.catalogue.loader import default_data_dir, load_catalogue
from app.storage import migrate
from app.storage.database import make_engine, session_factory
from app.storage.models import BatteryRow, ConfigurationRow, EPUSetupRow, ModulePartRow
from app.storage.seed import seed


def fresh(database_url):
    engine = make_engine(database_url)
    migrate.upgrade(engine)
    return engine, session_factory(engine)


def counts(sessions):
    with sessions() as s:
        return tuple(s.scalar(select(func.count()).select_from(m))
                     for m in (EPUSetupRow, BatteryRow, ModulePartRow, ConfigurationRow))


def test_seed_is_idempotent(database_url, catalogue):
    engine, sessions = fresh(database_url)
    with sessions.begin() as s:
        added = seed(s, catalogue)
    assert len(added) == 8 + 10 + 5 + 5 + 4
    assert counts(sessions) == (8, 10, 10, 4)
    with sessions.begin() as s:
        assert seed(s, catalogue) == []
    assert counts(sessions) == (8, 10, 10, 4)
    engine.dispose()


def test_user_changes_and_deletions_stand(database_url, catalogue):
    engine, sessions = fresh(database_url)
    with sessions.begin() as s:
        seed(s, catalogue)
    with sessions.begin() as s:
        battery = s.scalars(select(BatteryRow).where(BatteryRow.name == "Maxamps 8Ah")).one()
        battery.mass_kg = 1.9
        s.delete(s.scalars(select(BatteryRow).where(BatteryRow.name == "Maxamps 12Ah")).one())
    with sessions.begin() as s:
        assert seed(s, catalogue) == []
    with sessions() as s:
        names = set(s.scalars(select(BatteryRow.name)))
        assert "Maxamps 12Ah" not in names
        assert s.scalars(select(BatteryRow.mass_kg).where(BatteryRow.name == "Maxamps 8Ah")).one() == 1.9
    engine.dispose()


def test_a_later_release_adds_only_its_new_entries(database_url, catalogue, tmp_path):
    engine, sessions = fresh(database_url)
    with sessions.begin() as s:
        seed(s, catalogue)
        s.add(BatteryRow(name="Tattu 30Ah", origin="user", cells=12, capacity_ah=30, c_rate=25,
                         mass_kg=7.0, sources={}))
    release = tmp_path / "data2"
    shutil.copytree(default_data_dir(), release)
    batteries = json.loads((release / "batteries.json").read_text(encoding="utf-8"))
    template = batteries["batteries"][0]
    for name, capacity in (("Maxamps 44Ah", 44), ("Tattu 30Ah", 30)):
        entry = json.loads(json.dumps(template))
        entry["name"] = name
        entry["capacity_ah"]["value"] = capacity
        batteries["batteries"].append(entry)
    (release / "batteries.json").write_text(json.dumps(batteries), encoding="utf-8")
    with sessions.begin() as s:
        added = seed(s, load_catalogue(release))
    assert added == ["battery:Maxamps 44Ah"]  # the user's own "Tattu 30Ah" keeps its name
    with sessions() as s:
        mine = s.scalars(select(BatteryRow).where(BatteryRow.name == "Tattu 30Ah")).one()
        assert mine.origin == "user" and mine.mass_kg == 7.0
    engine.dispose()
