"""Fleets: several UAVs in one world, deconflicted in space and time, with proven separation (SPEC §9.9)."""

from __future__ import annotations

from .scenario import FleetScenario, Vehicle, fleet_from_dict, is_fleet_doc, load_fleet

__all__ = ["FleetScenario", "Vehicle", "fleet_from_dict", "is_fleet_doc", "load_fleet"]
