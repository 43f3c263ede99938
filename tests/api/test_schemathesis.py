"""Property-based requests generated from our own OpenAPI spec: no 5xx, ever.

The schema is loaded at collection time (schemathesis parametrises from it), so the test
database is prepared here: a temporary SQLite file, migrated and seeded like a server start.
"""

import tempfile
from pathlib import Path

import schemathesis
from hypothesis import HealthCheck, settings

from app.catalogue.loader import load_catalogue
from app.config import Settings
from app.main import create_app
from app.storage import migrate
from app.storage.seed import seed_safely

_folder = Path(tempfile.mkdtemp(prefix="heavylift-schemathesis-"))
app = create_app(Settings(database_url=f"sqlite:///{_folder / 'st.db'}"))
migrate.upgrade(app.state.engine)
seed_safely(app.state.sessions, load_catalogue())
schema = schemathesis.openapi.from_asgi("/openapi.json", app)


@schema.parametrize()
@settings(max_examples=25, deadline=None, suppress_health_check=list(HealthCheck))
def test_no_server_errors(case):
    response = case.call()
    assert response.status_code < 500, f"{case.method} {case.formatted_path}: {response.text[:500]}"
