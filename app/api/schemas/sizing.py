"""POST /api/v1/sizing: requirements in, ranked configurations and nearest misses out."""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, Field

from app.api.schemas.common import Strict


class SizingRequest(Strict):
    payload_kg: float = Field(description="payload to carry, kg", examples=[15.0])
    endurance_min: float = Field(0.0, description="hover endurance needed, min", examples=[12.0])
    twr: float = Field(2.0, description="thrust-to-weight ratio", examples=[2.0])
    topologies: list[str] | None = Field(None, description="limit to these Table 6 layouts")
    setups: list[str | int] | None = Field(None, description="limit to these EPU setups")
    rotor_counts: list[int] | None = Field(None, description="limit to 4, 6 and/or 8 rotors")
    batteries: list[str | int] | None = Field(None, description="limit to these batteries")
    max_battery_count: int = Field(4, description="try 1..n batteries in parallel")
    tilt_deg: float = Field(20.0, description="tilt of PTX6/PTX8 in the search")
    rank_by: Literal["takeoff_mass", "hover_power", "endurance", "payload_margin"] = "takeoff_mass"
    limit: int = Field(10, description="feasible configurations to return")
    misses: int = Field(5, description="nearest misses to return")

    model_config = {"extra": "forbid", "json_schema_extra": {"examples": [
        {"payload_kg": 15, "endurance_min": 12, "twr": 2, "rotor_counts": [6, 8]}]}}


class SizedConfiguration(BaseModel):
    topology: str
    tilt_deg: float
    setup: str
    battery: str
    battery_count: int
    total_kg: float
    max_takeoff_kg: float
    payload_capacity_kg: float
    hover_power_w: float | None
    endurance_min: float | None
    capacity_ratio_ah_per_kw: float | None
    feasible: bool
    explanation: list[str]


class SizingResponse(BaseModel):
    searched: int
    feasible_count: int
    feasible: list[SizedConfiguration]
    nearest_misses: list[SizedConfiguration]
    skipped: list[str]
