"""Bringing the team's own measurements in: thrust-stand CSV exports -> EPU setups."""

from app.importers.maps import epu_maps
from app.importers.thrust_stand import SetupDescription, ThrustStandImport, import_thrust_stand

__all__ = ["SetupDescription", "ThrustStandImport", "epu_maps", "import_thrust_stand"]
