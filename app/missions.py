"""Mission jobs: simulate a stored configuration in the background and store the result.

The simulation itself is pure (app.physics.mission); this module only loads the
configuration, reports progress to the missions table and stores the summary and a
downsampled time series. One worker thread per server process: missions queue.
"""

from __future__ import annotations

import logging
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import replace

from app.catalogue.spec import build_configuration
from app.physics.errors import DomainError
from app.physics.mission import mission_from_mapping, mission_preset, options_from_mapping, simulate
from app.storage.catalogue_db import DatabaseCatalogue, spec_from_row
from app.storage.models import ConfigurationRow, MissionRow

log = logging.getLogger(__name__)
STORED_POINTS = 2000
PROGRESS_EVERY_S = 0.25


def mission_and_options(spec: dict, configuration_name: str):
    """Mission and SimulationOptions from a request: a preset, explicit parts, or both
    (explicit parts replace the preset's). A preset's inertia is the paper aircraft's:
    kept only for the preset's own configuration, else it comes from the module layout."""
    if spec.get("preset"):
        preset = mission_preset(spec["preset"])
        mission, options = preset.mission, preset.options
        if configuration_name != preset.configuration:
            options = replace(options, inertia_kg_m2=None)
    elif spec.get("mission"):
        mission, options = None, options_from_mapping({})
    else:
        raise DomainError("give a mission preset or a mission", field="mission")
    if spec.get("mission"):
        mission = mission_from_mapping(spec["mission"])
    if spec.get("options"):
        options = options_from_mapping(spec["options"])
    return mission, options


class MissionRunner:
    """Runs queued missions on one background thread, reporting into ``sessions``."""

    def __init__(self, sessions) -> None:
        self.sessions = sessions
        self.pool = ThreadPoolExecutor(max_workers=1, thread_name_prefix="mission")

    def submit(self, mission_id: int) -> None:
        self.pool.submit(self._run, mission_id)

    def shutdown(self) -> None:
        self.pool.shutdown(wait=False, cancel_futures=True)

    def _set(self, mission_id: int, **values) -> None:
        with self.sessions.begin() as session:
            row = session.get(MissionRow, mission_id)
            if row is not None:
                for name, value in values.items():
                    setattr(row, name, value)

    def _run(self, mission_id: int) -> None:
        try:
            with self.sessions() as session:
                row = session.get(MissionRow, mission_id)
                configuration_row = session.get(ConfigurationRow, row.configuration_id)
                configuration = build_configuration(spec_from_row(configuration_row),
                                                    DatabaseCatalogue(session))
                mission, options = mission_and_options(row.spec, configuration_row.name)
            self._set(mission_id, status="running", progress=0.0)
            last = [0.0]

            def progress(fraction: float) -> None:
                now = time.monotonic()
                if now - last[0] >= PROGRESS_EVERY_S:
                    last[0] = now
                    self._set(mission_id, progress=round(fraction, 4))

            result = simulate(configuration, mission, options, progress=progress)
            self._set(mission_id, status="done", progress=1.0, summary=_jsonable(result.summary),
                      result=_jsonable(result.downsample(STORED_POINTS).series()))
        except DomainError as error:
            self._set(mission_id, status="failed", error=str(error))
        except Exception as error:  # a bug must not leave the job "running" forever
            log.exception("mission %s failed", mission_id)
            self._set(mission_id, status="failed", error=f"internal error: {error}")


def _jsonable(value):
    """Plain JSON: numpy to lists and scalars, NaN and infinities to None."""
    import math

    import numpy as np

    if isinstance(value, dict):
        return {k: _jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    if isinstance(value, np.ndarray):
        return _jsonable(value.tolist())
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value
