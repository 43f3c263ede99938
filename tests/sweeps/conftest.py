"""Sweep fixtures: a migrated, seeded database, small specs, and the stored points."""

from __future__ import annotations

import numpy as np
import pytest

from app.storage import migrate
from app.storage.catalogue_db import DatabaseCatalogue
from app.storage.database import make_engine, session_factory
from app.storage.seed import seed_safely
from app.sweeps import query, store
from app.sweeps.columns import Rows
from app.sweeps.plan import plan_sweep
from app.sweeps.runner import SweepRunner
from app.sweeps.spec import SweepSpec

# 3 topologies (one tilted at 2 tilts) x 6 setups x 3 batteries x 2 counts x 21 payloads
# x 2 TWRs = 6048 points in 13 chunks: small, but every axis and a chunk edge inside a TWR.
SMALL = {
    "topology": ["X4", "X6", "PTX6"], "tilt_deg": [10, 30],
    "battery": ["Maxamps 12Ah", "Maxamps 22Ah", "Gens Ace Tattu 16Ah"], "battery_count": [1, 2],
    "payload_kg": {"start": 0, "stop": 20, "num": 21}, "twr": [1.8, 2.2],
    "objectives": {"payload_capacity_kg": "max", "endurance_min": "max", "hover_power_w": "min"},
    "top_k": 5, "chunk_points": 500,
}


@pytest.fixture
def sessions(database_url, catalogue):
    engine = make_engine(database_url)
    migrate.upgrade(engine)
    factory = session_factory(engine)
    seed_safely(factory, catalogue)
    yield factory
    engine.dispose()


def run_sweep(sessions, spec: dict, **options) -> int:
    """Create and run a sweep to its end in this thread; returns its id."""
    runner = SweepRunner(sessions, adopt=False, **{"workers": 1, **options})
    try:
        with sessions.begin() as session:
            sweep_id = runner.create(session, spec)
        assert runner.run(sweep_id) == "done"
    finally:
        runner.shutdown()
    return sweep_id


def stored_points(sessions, sweep_id: int):
    """(plan, every stored point as Rows, summary)."""
    with sessions() as session:
        row = store.get(session, sweep_id)
        plan = plan_sweep(SweepSpec.from_mapping(row.spec), DatabaseCatalogue(session))
        parts = [rows for rows, _ in query.chunks(session, sweep_id, plan)]
        return plan, Rows.concat(parts), row.summary


def chunk_blobs(sessions, sweep_id: int) -> dict[int, tuple[bytes, dict]]:
    """chunk_index -> (data, results without the timing)."""
    with sessions() as session:
        return {i: (store.chunk_data(session, sweep_id, i),
                    {k: v for k, v in results.items() if k != "elapsed_s"})
                for i, _, _, results in store.chunk_summaries(session, sweep_id)}


def without_timing(summary: dict) -> dict:
    return {k: v for k, v in summary.items() if k not in ("backend", "elapsed_s", "rate_points_per_s", "eta_s")}


def brute_front(values: np.ndarray) -> np.ndarray:
    """Non-dominated rows by comparing every pair (values to minimise)."""
    n = values.shape[0]
    keep = np.ones(n, dtype=bool)
    for i in range(n):
        for j in range(n):
            if i != j and np.all(values[j] <= values[i]) and np.any(values[j] < values[i]):
                keep[i] = False
                break
    return keep
