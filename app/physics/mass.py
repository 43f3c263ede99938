"""Module mass budget (eq. 19, 24-26) and thrust-to-weight sizing (eq. 20).

    m    = m_PL + m_EM + m_PM + m_AV (+ equipment)                  (eq. 19)
    m_PM = m_PMC + N m_PMR                                         (eq. 24)
    m_EM = m_EMC af + m_PDC + sum(m_bat + m_bat af)                (eq. 26)
    m_max = f_max / (TWR g)                                        (eq. 20, f_max in N)

The paper's payload m_PL excludes the landing gear, which belongs to the equipment module
together with tanks and dispersal mechanisms (paper-notes, section 4.2 check).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from collections.abc import Mapping

import numpy as np

from app.physics import validation as check

GRAVITY_M_S2 = 9.81
"""Table 7 back-solves with g = 9.81 m/s^2 (paper-notes)."""


@dataclass(frozen=True)
class ModuleMasses:
    """Masses of the non-propulsive parts of the platform, kg.

    propulsion_central_kg: m_PMC; energy_central_kg: m_EMC af + m_PDC (central airframe,
    Power-Cube, hub, sensors); battery_case_kg: m_bat af per battery; avionics_kg: m_AV;
    landing_gear_kg: the equipment module's landing gear.
    """

    propulsion_central_kg: float
    energy_central_kg: float
    battery_case_kg: float
    avionics_kg: float
    landing_gear_kg: float
    sources: Mapping[str, str] = field(default_factory=dict, compare=False, hash=False)

    def __post_init__(self) -> None:
        for name in ("propulsion_central_kg", "energy_central_kg", "battery_case_kg",
                     "avionics_kg", "landing_gear_kg"):
            check.non_negative(getattr(self, name), name)


def propulsion_module_kg(central_kg, rotor_arm_kg, rotor_count):
    """m_PM = m_PMC + N m_PMR (eq. 24), kg."""
    return np.asarray(central_kg, dtype=float) + np.asarray(rotor_count) * rotor_arm_kg


def energy_module_kg(central_kg, batteries_kg, case_kg, battery_count):
    """m_EM = m_EMC af + m_PDC + sum(m_bat) + n m_bat af (eq. 26), kg.

    batteries_kg: mass of all the batteries together; case_kg: one battery case.
    """
    return (
        np.asarray(central_kg, dtype=float)
        + np.asarray(batteries_kg, dtype=float)
        + np.asarray(battery_count) * np.asarray(case_kg, dtype=float)
    )


def max_takeoff_kg(max_vertical_force_n, twr):
    """Largest take-off mass that keeps the thrust-to-weight ratio (eq. 20), kg."""
    return np.asarray(max_vertical_force_n, dtype=float) / (np.asarray(twr, dtype=float) * GRAVITY_M_S2)
