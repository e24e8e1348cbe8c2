"""Vehicle dynamics: parameters, equations of motion, integration and contact time series.

``load_vehicle(path)`` reads a vehicle file (config/vehicles/*.yaml: the vehicle only; materials and friction
are campaign settings, wearlib.settings.Materials); ``simulate(vehicle, track, wheel, rail, materials=...,
fastsim=..., contact=..., settings=...)`` runs the time-domain model and returns a ``SimulationResult`` with
``contacts`` (the contacts.parquet columns, wearlib.contacts) and ``states``; ``write_simulation`` writes both.
``read_contacts`` is wearlib.contacts.read_contacts, re-exported. See docs/vehicle_model.md (its code map
lists the modules).
"""

from wearlib.contacts import read_contacts
from wearlib.vehicle.output import decimate_states, write_simulation, write_states
from wearlib.vehicle.parameters import Vehicle, VehicleError, load_vehicle
from wearlib.vehicle.simulate import SimulationError, SimulationResult, simulate

__all__ = [
    "SimulationError",
    "SimulationResult",
    "Vehicle",
    "VehicleError",
    "decimate_states",
    "load_vehicle",
    "read_contacts",
    "simulate",
    "write_simulation",
    "write_states",
]
