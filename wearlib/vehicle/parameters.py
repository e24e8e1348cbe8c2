"""Vehicle parameters: the YAML file format (config/vehicles/*.yaml), its validation and the `Vehicle` type.

A vehicle file has the sections geometry, carbody, bogie, wheelset, primary, secondary, bump_stop and
contact, each a mapping of keys that carry their SI unit in the name (``mass_kg``,
``lateral_stiffness_N_per_m``...). Every key is required, unknown keys are rejected, and each value is
checked (finite, positive, or non-negative for damping) before any work; an error names the file, the key,
the value and what was expected. See config/vehicles/aln663.yaml for the documented default.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any

import numpy as np
import yaml

__all__ = ["Vehicle", "VehicleError", "load_vehicle", "SCHEMA"]


class VehicleError(ValueError):
    """A vehicle parameter file is missing, malformed or has an implausible value."""


# section -> key -> ("pos" > 0 | "nonneg" >= 0 | "list"), field name in Vehicle
SCHEMA: dict[str, dict[str, tuple[str, str]]] = {
    "geometry": {
        "wheel_radius_m": ("pos", "wheel_radius"),
        "bogie_wheelbase_m": ("pos", "bogie_wheelbase"),
        "bogie_pivot_distance_m": ("pos", "bogie_pivot_distance"),
        "primary_semi_spacing_m": ("pos", "primary_semi_spacing"),
        "secondary_semi_spacing_m": ("pos", "secondary_semi_spacing"),
        "yaw_damper_semi_spacing_m": ("pos", "yaw_damper_semi_spacing"),
        "carbody_cg_height_m": ("pos", "carbody_cg_height"),
        "bogie_cg_height_m": ("pos", "bogie_cg_height"),
        "secondary_height_m": ("pos", "secondary_height"),
    },
    "carbody": {
        "mass_kg": ("pos", "carbody_mass"),
        "roll_inertia_kgm2": ("pos", "carbody_roll_inertia"),
        "yaw_inertia_kgm2": ("pos", "carbody_yaw_inertia"),
    },
    "bogie": {
        "mass_kg": ("pos", "bogie_mass"),
        "roll_inertia_kgm2": ("pos", "bogie_roll_inertia"),
        "yaw_inertia_kgm2": ("pos", "bogie_yaw_inertia"),
    },
    "wheelset": {
        "mass_kg": ("pos", "wheelset_mass"),
        "yaw_inertia_kgm2": ("pos", "wheelset_yaw_inertia"),
        "spin_inertia_kgm2": ("pos", "wheelset_spin_inertia"),
    },
    "primary": {
        "longitudinal_stiffness_N_per_m": ("pos", "primary_kx"),
        "lateral_stiffness_N_per_m": ("pos", "primary_ky"),
        "vertical_stiffness_N_per_m": ("pos", "primary_kz"),
        "longitudinal_damping_Ns_per_m": ("nonneg", "primary_cx"),
        "lateral_damping_Ns_per_m": ("nonneg", "primary_cy"),
        "vertical_damping_Ns_per_m": ("nonneg", "primary_cz"),
    },
    "secondary": {
        "longitudinal_stiffness_N_per_m": ("pos", "secondary_kx"),
        "lateral_stiffness_N_per_m": ("pos", "secondary_ky"),
        "vertical_stiffness_N_per_m": ("pos", "secondary_kz"),
        "lateral_damping_Ns_per_m": ("nonneg", "secondary_cy"),
        "vertical_damping_Ns_per_m": ("nonneg", "secondary_cz"),
        "yaw_damping_Ns_per_m": ("nonneg", "yaw_damping"),
        "anti_roll_stiffness_Nm_per_rad": ("nonneg", "anti_roll_stiffness"),
    },
    "bump_stop": {
        "clearance_m": ("nonneg", "bump_clearance"),
        "deflection_m": ("list", "bump_deflection"),
        "force_N": ("list", "bump_force"),
    },
    "contact": {
        "friction_coefficient": ("pos", "friction"),
        "youngs_modulus_Pa": ("pos", "youngs_modulus"),
        "poisson_ratio": ("pos", "poisson_ratio"),
        "shear_modulus_Pa": ("pos", "shear_modulus"),
    },
}


@dataclass(frozen=True)
class Vehicle:
    """A two-bogie, four-wheelset vehicle (SI). Bolsters are lumped into the carbody."""

    name: str
    source: str
    wheel_radius: float
    bogie_wheelbase: float
    bogie_pivot_distance: float
    primary_semi_spacing: float
    secondary_semi_spacing: float
    yaw_damper_semi_spacing: float
    carbody_cg_height: float
    bogie_cg_height: float
    secondary_height: float
    carbody_mass: float
    carbody_roll_inertia: float
    carbody_yaw_inertia: float
    bogie_mass: float
    bogie_roll_inertia: float
    bogie_yaw_inertia: float
    wheelset_mass: float
    wheelset_yaw_inertia: float
    wheelset_spin_inertia: float
    primary_kx: float
    primary_ky: float
    primary_kz: float
    primary_cx: float
    primary_cy: float
    primary_cz: float
    secondary_kx: float
    secondary_ky: float
    secondary_kz: float
    secondary_cy: float
    secondary_cz: float
    yaw_damping: float
    anti_roll_stiffness: float
    bump_clearance: float
    bump_deflection: tuple[float, ...]
    bump_force: tuple[float, ...]
    friction: float
    youngs_modulus: float
    poisson_ratio: float
    shear_modulus: float

    @property
    def total_mass(self) -> float:
        """Mass of the whole vehicle (kg)."""
        return self.carbody_mass + 2.0 * self.bogie_mass + 4.0 * self.wheelset_mass

    @property
    def wheelset_positions(self) -> np.ndarray:
        """Longitudinal positions of wheelsets 1..4 relative to the carbody centre (m, forward positive)."""
        X, a = 0.5 * self.bogie_pivot_distance, 0.5 * self.bogie_wheelbase
        return np.array([X + a, X - a, -X + a, -X - a])

    @property
    def static_wheel_load(self) -> float:
        """Static vertical load per wheel on level track (N)."""
        return self.total_mass * 9.81 / 8.0

    def replace(self, **changes: Any) -> Vehicle:
        """A copy with some parameters changed (for parameter studies), validated again."""
        data = {f.name: getattr(self, f.name) for f in fields(self)}
        data.update(changes)
        vehicle = Vehicle(**data)
        _check_consistency(vehicle, f"{self.source} (modified)")
        return vehicle


def _number(value: Any, where: str, kind: str) -> float:
    if isinstance(value, str):  # PyYAML (YAML 1.1) reads 1e6 or 1.5e6 without a sign as text
        try:
            value = float(value)
        except ValueError:
            raise VehicleError(f"{where} = {value!r}; expected a number") from None
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise VehicleError(f"{where} = {value!r}; expected a number")
    v = float(value)
    if not math.isfinite(v):
        raise VehicleError(f"{where} = {value!r}; expected a finite number")
    if kind == "pos" and not v > 0.0:
        raise VehicleError(f"{where} = {value!r}; expected a value > 0")
    if kind == "nonneg" and not v >= 0.0:
        raise VehicleError(f"{where} = {value!r}; expected a value >= 0")
    return v


def _check_consistency(v: Vehicle, src: str) -> None:
    if not 0.0 < v.poisson_ratio < 0.5:
        raise VehicleError(f"{src}: contact.poisson_ratio = {v.poisson_ratio}; expected 0 < nu < 0.5")
    if not 0.0 < v.friction <= 1.0:
        raise VehicleError(f"{src}: contact.friction_coefficient = {v.friction}; expected 0 < mu <= 1")
    if not 0.3 <= v.wheel_radius <= 0.7:
        raise VehicleError(f"{src}: geometry.wheel_radius_m = {v.wheel_radius}; expected 0.3 ... 0.7 m")
    if v.bogie_pivot_distance <= v.bogie_wheelbase:
        raise VehicleError(f"{src}: geometry.bogie_pivot_distance_m = {v.bogie_pivot_distance} must exceed "
                           f"geometry.bogie_wheelbase_m = {v.bogie_wheelbase}")
    if not 0.3 <= v.primary_semi_spacing <= 1.5 or not 0.3 <= v.secondary_semi_spacing <= 1.5:
        raise VehicleError(f"{src}: suspension semi-spacings must lie within 0.3 ... 1.5 m "
                           f"(got {v.primary_semi_spacing}, {v.secondary_semi_spacing})")
    d, f = np.asarray(v.bump_deflection), np.asarray(v.bump_force)
    if d.size != f.size or d.size < 2:
        raise VehicleError(f"{src}: bump_stop.deflection_m and bump_stop.force_N must be lists of the same "
                           f"length >= 2 (got {d.size} and {f.size})")
    if d[0] != 0.0 or f[0] != 0.0:
        raise VehicleError(f"{src}: bump_stop.deflection_m and force_N must start at 0 (contact onset)")
    if np.any(np.diff(d) <= 0.0) or np.any(np.diff(f) < 0.0):
        raise VehicleError(f"{src}: bump_stop.deflection_m must increase strictly and force_N must not decrease")


def load_vehicle(path: str | os.PathLike[str]) -> Vehicle:
    """Read and validate a vehicle parameter file (YAML); VehicleError naming the key on any problem."""
    p = Path(path)
    if not p.is_file():
        raise VehicleError(f"vehicle file {p} not found")
    try:
        doc = yaml.safe_load(p.read_text(encoding="utf-8"))
    except yaml.YAMLError as exc:
        raise VehicleError(f"{p}: not valid YAML ({exc})") from exc
    if not isinstance(doc, dict):
        raise VehicleError(f"{p}: expected a mapping of sections {sorted(SCHEMA)}")
    unknown = sorted(set(doc) - set(SCHEMA) - {"name"})
    if unknown:
        raise VehicleError(f"{p}: unknown section(s) {unknown}; expected {sorted(SCHEMA)} and 'name'")
    values: dict[str, Any] = {"name": str(doc.get("name", p.stem)), "source": str(p)}
    for section, keys in SCHEMA.items():
        block = doc.get(section)
        if not isinstance(block, dict):
            raise VehicleError(f"{p}: section '{section}' missing or not a mapping; expected keys {sorted(keys)}")
        extra = sorted(set(block) - set(keys))
        if extra:
            raise VehicleError(f"{p}: {section}: unknown key(s) {extra}; expected {sorted(keys)}")
        for key, (kind, field) in keys.items():
            where = f"{p}: {section}.{key}"
            if key not in block:
                raise VehicleError(f"{where} is missing")
            if kind == "list":
                seq = block[key]
                if not isinstance(seq, list):
                    raise VehicleError(f"{where} = {seq!r}; expected a list of numbers")
                values[field] = tuple(_number(x, f"{where}[{i}]", "nonneg") for i, x in enumerate(seq))
            else:
                values[field] = _number(block[key], where, kind)
    vehicle = Vehicle(**values)
    _check_consistency(vehicle, str(p))
    return vehicle
