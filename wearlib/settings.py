"""The campaign's settings: one home for every setting, built once from the configuration and passed down.

Every setting is declared once, in this module: its name, its unit, its default, its allowed range and what it
means. Inside wearlib every value is SI (m, N, Pa, s, rad); the configuration file carries the unit in the key
name, with one unit per kind of quantity across the whole file:

* lengths of the profile, the wheelset and the track in **mm** (``gauge_mm``, ``shift_step_mm``,
  ``grid_step_mm``, ``max_depth_per_step_mm``, ...), running distances in **km** (``distance_per_step_km``),
  stresses and moduli in **Pa** (``hardness_pa``), frequencies in **Hz**, curvatures in **1/mm**;
* dimensionless values (friction, Poisson ratio, slopes) have no suffix.

``CampaignSettings.from_config(mapping)`` validates a configuration (the parsed YAML) and builds the frozen
settings; ``.to_config()`` gives the full configuration back, defaults filled in, in the file's units (a round
trip). ``config_schema()`` generates the JSON schema of the configuration from the same declarations, so the
schema's defaults and ranges cannot drift from the code (workflow/schemas/config.schema.yaml is its
generated copy; ``wearlib config-schema`` rewrites it).

The campaign (track, vehicle, profiles, strategies, iterations) has no defaults here: config/config.yaml is
the home of the default campaign. The physics settings have their defaults here and nowhere else.

Materials and friction belong to the campaign, not to a vehicle file, so that the dynamics and the wear of one
campaign can never run with different steels: both take the same :class:`Materials` and
:class:`FastsimSettings`.
"""

from __future__ import annotations

import copy
import dataclasses
import math
import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np

if TYPE_CHECKING:
    from wearlib.wear.maps import WearMap

__all__ = [
    "SettingsError",
    "Materials",
    "FastsimSettings",
    "ContactSettings",
    "TrackSettings",
    "IrregularitySettings",
    "IRREGULARITY_SPECTRA",
    "IRREGULARITY_OFF",
    "ProfileSettings",
    "SimulationSettings",
    "WearSettings",
    "Limits",
    "StabilityThresholds",
    "UpdateSettings",
    "CampaignSettings",
    "LoadCase",
    "LOAD_CASE_OVERRIDES",
    "STRATEGIES",
    "LOCAL_FLEXIBILITY",
    "PATCH_METHODS",
    "DYNAMICS_PATCH_METHODS",
    "config_reference",
    "config_schema",
    "load_config",
    "merge_configs",
]

#: Wear strategies: the global (SIMPACK-like) one and the local ones, named after their FASTSIM slip-speed
#: strategy (three flexibilities, or one equivalent flexibility with the paper's eqs. 8, 9, 10).
STRATEGIES: tuple[str, ...] = ("global", "local-three", "local-original", "local-linear", "local-squared")
#: Local strategy -> FASTSIM slip-speed (flexibility) strategy name.
LOCAL_FLEXIBILITY: dict[str, str] = {
    "local-three": "three",
    "local-original": "original",
    "local-linear": "linear",
    "local-squared": "squared",
}
#: Normal-contact patch models (wearlib.contact.patches.PATCH_METHODS; docs/contact_patch.md).
PATCH_METHODS: tuple[str, ...] = ("hertz", "equivalent-ellipse", "kik-piotrowski")
#: Patch models the dynamics (wearlib.vehicle) computes: all of them (the region models through their load laws,
#: docs/contact_patch.md, "Load laws for the dynamics").
DYNAMICS_PATCH_METHODS: tuple[str, ...] = PATCH_METHODS
#: The settings a load case may override (dotted configuration keys): the friction of the wheel-rail pair (the
#: dynamics and the wear), the factor on the mission's speed profile, and the track irregularities' seed, level
#: and spectrum. A key is accepted when it is in this set and exists in the campaign's resolved settings.
LOAD_CASE_OVERRIDES: tuple[str, ...] = (
    "materials.friction",
    "simulation.speed_factor",
    "track.irregularities.seed",
    "track.irregularities.level",
    "track.irregularities.spectrum",
)
#: A load case's name: it names a folder (case_<name>) of the workflow's results.
LOAD_CASE_NAME = r"[A-Za-z0-9][A-Za-z0-9_-]*"
#: How far the load cases' weights may sum from 1.
LOAD_CASE_WEIGHT_TOLERANCE = 1e-9


class SettingsError(ValueError):
    """An invalid configuration: the message names the key, the value and what was expected."""


# ------------------------------------------------------------------------------------------ declarations
# unit suffix of the config key -> (to SI, from SI). Divisions and multiplications by 1000 keep round trips exact
# for the values people type (0.1 mm -> 1e-4 m -> 0.1 mm).
_UNITS: dict[str, tuple[Callable[[float], float], Callable[[float], float]]] = {
    "": (lambda v: v, lambda v: v),
    "m": (lambda v: v, lambda v: v),
    "mm": (lambda v: v / 1000.0, lambda v: v * 1000.0),
    "km": (lambda v: v * 1000.0, lambda v: v / 1000.0),
    "pa": (lambda v: v, lambda v: v),
    "hz": (lambda v: v, lambda v: v),
    "s": (lambda v: v, lambda v: v),
    "per_mm": (lambda v: v * 1000.0, lambda v: v / 1000.0),
}


@dataclass(frozen=True)
class Spec:
    """How one setting appears in the configuration (the dataclass field holds the SI value)."""

    kind: str  # "number", "integer", "bool", "choice", "text", "path", "section", "strategies", "map", "nullable",
    #            "load_cases"
    unit: str = ""
    minimum: float | None = None  # in the config's unit
    maximum: float | None = None
    exclusive_minimum: bool = False
    exclusive_maximum: bool = False
    choices: tuple[str, ...] = ()
    pattern: str | None = None
    doc: str = ""
    section: type | None = None


def _setting(default: Any, kind: str = "number", *, unit: str = "", gt: float | None = None,
             ge: float | None = None, lt: float | None = None, le: float | None = None,
             choices: tuple[str, ...] = (), pattern: str | None = None, doc: str = "") -> Any:
    """A dataclass field with its configuration spec. ``default`` is SI; bounds are in the config's unit."""
    spec = Spec(kind=kind, unit=unit, minimum=gt if gt is not None else ge, maximum=lt if lt is not None else le,
                exclusive_minimum=gt is not None, exclusive_maximum=lt is not None, choices=choices,
                pattern=pattern, doc=doc)
    if default is dataclasses.MISSING:
        return field(metadata={"spec": spec})
    return field(default=default, metadata={"spec": spec})


def _section(cls: type, doc: str) -> Any:
    return field(default_factory=cls, metadata={"spec": Spec(kind="section", section=cls, doc=doc)})


def _key(f: dataclasses.Field) -> str:
    unit = f.metadata["spec"].unit
    return f"{f.name}_{unit}" if unit else f.name


def _fields(cls: type) -> list[dataclasses.Field]:
    return [f for f in dataclasses.fields(cls) if "spec" in f.metadata]


class _Section:
    """Common behaviour of a settings section: built from a config mapping, turned back into one."""

    #: Path of the section in the configuration (e.g. "update.limits"), for error messages.
    where: ClassVar[str] = ""

    @classmethod
    def from_config(cls, mapping: Mapping[str, Any] | None = None, where: str | None = None):
        where = cls.where if where is None else where
        mapping = {} if mapping is None else mapping
        if not isinstance(mapping, Mapping):
            raise SettingsError(f"{where}: expected a mapping of settings, got {type(mapping).__name__} "
                                f"{mapping!r}")
        known = {_key(f): f for f in _fields(cls)}
        unknown = sorted(set(mapping) - set(known))
        if unknown:
            keys = ", ".join(f"{where}.{k}" if where else k for k in unknown)
            raise SettingsError(f"unknown configuration key {keys}; expected one of {sorted(known)}")
        values: dict[str, Any] = {}
        for key, f in known.items():
            here = f"{where}.{key}" if where else key
            if key in mapping:
                values[f.name] = _parse(f.metadata["spec"], mapping[key], here)
            elif f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING:
                raise SettingsError(f"configuration key {here} is missing: {f.metadata['spec'].doc}")
        try:
            return cls(**values)
        except SettingsError:
            raise
        except (TypeError, ValueError) as exc:  # pragma: no cover - constructors raise SettingsError
            raise SettingsError(f"{where}: {exc}") from None

    @classmethod
    def coerce(cls, value: Any):
        """``value`` if it is already this section, else the section built from a config mapping (None: the
        defaults)."""
        return value if isinstance(value, cls) else cls.from_config(value)

    def to_config(self) -> dict[str, Any]:
        """The section in the configuration's form and units (every key, defaults filled in)."""
        out: dict[str, Any] = {}
        for f in _fields(type(self)):
            out[_key(f)] = _unparse(f.metadata["spec"], getattr(self, f.name))
        return out


def _number(spec: Spec, value: Any, where: str, integer: bool) -> float | int:
    if isinstance(value, str):
        hint = " (YAML 1.1 reads 2.6e9 as text: write 2.6e+9)" if re.fullmatch(r"[-+0-9.]+e[0-9]+", value) else ""
        raise SettingsError(f"{where} = {value!r}: expected a number{hint}; {spec.doc}")
    if isinstance(value, bool) or not isinstance(value, int | float) or (integer and not isinstance(value, int)):
        expected = "an integer" if integer else "a number"
        raise SettingsError(f"{where} = {value!r}: expected {expected}; {spec.doc}")
    v = float(value)
    if not math.isfinite(v):
        raise SettingsError(f"{where} = {value!r}: expected a finite number; {spec.doc}")
    lo, hi = spec.minimum, spec.maximum
    if lo is not None and (v <= lo if spec.exclusive_minimum else v < lo):
        raise SettingsError(f"{where} = {value!r}: expected a value {'>' if spec.exclusive_minimum else '>='} "
                            f"{lo:g}; {spec.doc}")
    if hi is not None and (v >= hi if spec.exclusive_maximum else v > hi):
        raise SettingsError(f"{where} = {value!r}: expected a value {'<' if spec.exclusive_maximum else '<='} "
                            f"{hi:g}; {spec.doc}")
    return int(value) if integer else _UNITS[spec.unit][0](v)


def _parse(spec: Spec, value: Any, where: str) -> Any:
    if spec.kind == "number":
        return _number(spec, value, where, integer=False)
    if spec.kind == "integer":
        return _number(spec, value, where, integer=True)
    if spec.kind == "nullable":
        return None if value is None else _number(spec, value, where, integer=False)
    if spec.kind == "bool":
        if not isinstance(value, bool):
            raise SettingsError(f"{where} = {value!r}: expected true or false; {spec.doc}")
        return value
    if spec.kind == "choice":
        if value not in spec.choices:
            raise SettingsError(f"{where} = {value!r}: expected one of {list(spec.choices)}; {spec.doc}")
        return str(value)
    if spec.kind in ("text", "path"):
        if not isinstance(value, str) or not value.strip():
            raise SettingsError(f"{where} = {value!r}: expected a non-empty text; {spec.doc}")
        if spec.pattern is not None and not re.fullmatch(spec.pattern, value):
            raise SettingsError(f"{where} = {value!r}: expected text matching {spec.pattern}; {spec.doc}")
        return value
    if spec.kind == "strategies":
        if not isinstance(value, list | tuple) or not value:
            raise SettingsError(f"{where} = {value!r}: expected a non-empty list of strategies out of "
                                f"{list(STRATEGIES)}")
        for s in value:
            if s not in STRATEGIES:
                raise SettingsError(f"{where}: {s!r} is not a strategy; expected one of {list(STRATEGIES)}")
        dup = sorted({s for s in value if list(value).count(s) > 1})
        if dup:
            raise SettingsError(f"{where}: strategy {dup} listed more than once; each strategy may appear once")
        return tuple(value)
    if spec.kind == "map":
        from wearlib.wear.maps import WearMapError, wear_map_from_config

        try:
            return wear_map_from_config(value, where)
        except WearMapError as exc:
            raise SettingsError(str(exc)) from None
    if spec.kind == "section":
        assert spec.section is not None
        return spec.section.from_config(value, where)
    if spec.kind == "load_cases":
        return _parse_load_cases(value, where)
    raise AssertionError(f"unknown setting kind {spec.kind}")  # pragma: no cover


# ----------------------------------------------------------------------------------------------- load cases
@dataclass(frozen=True)
class LoadCase:
    """One condition of the mission (a load case): its name, its weight in the mission and the settings it
    overrides, as (dotted configuration key, value in the configuration's form) pairs out of
    ``LOAD_CASE_OVERRIDES``. The mission wear is the weighted sum of the cases' wears (docs/workflow.md)."""

    name: str
    weight: float
    overrides: tuple[tuple[str, Any], ...] = ()

    def to_config(self) -> dict[str, Any]:
        """The case as the configuration writes it: ``{name, weight, <dotted key>: value, ...}``."""
        return {"name": self.name, "weight": self.weight, **{k: copy.deepcopy(v) for k, v in self.overrides}}


_WEIGHT_SPEC = Spec(kind="number", minimum=0.0, maximum=1.0,
                    doc="a load case's weight: its share of the mission (>= 0; the weights sum to 1)")
_NAME_SPEC = Spec(kind="text", pattern=LOAD_CASE_NAME,
                  doc="a load case's name (letters, digits, _ and -; it names the folder case_<name>)")


def _parse_load_cases(value: Any, where: str) -> tuple[LoadCase, ...]:
    """The ``load_cases`` list: names, weights and override keys (their values are checked against the whole
    settings by CampaignSettings, with the settings' own validation)."""
    expected = ("expected a non-empty list of load cases {name, weight, <override key>: value, ...} with "
                f"override keys out of {list(LOAD_CASE_OVERRIDES)}")
    if not isinstance(value, list | tuple) or not value:
        raise SettingsError(f"{where} = {value!r}: {expected}")
    cases: list[LoadCase] = []
    for i, item in enumerate(value):
        here = f"{where}[{i}]"
        if not isinstance(item, Mapping):
            raise SettingsError(f"{here} = {item!r}: {expected}")
        for key in ("name", "weight"):
            if key not in item:
                raise SettingsError(f"{here}.{key} is missing: {expected}")
        name = _parse(_NAME_SPEC, item["name"], f"{here}.name")
        weight = float(_parse(_WEIGHT_SPEC, item["weight"], f"{here}.weight"))
        unknown = sorted(str(k) for k in item if k not in ("name", "weight") and k not in LOAD_CASE_OVERRIDES)
        if unknown:
            raise SettingsError(f"{here} (load case {name!r}): unknown key {', '.join(unknown)}; expected name, "
                                f"weight and override keys out of {list(LOAD_CASE_OVERRIDES)} (dotted keys of "
                                "the configuration)")
        overrides = tuple((k, copy.deepcopy(item[k])) for k in LOAD_CASE_OVERRIDES if k in item)
        cases.append(LoadCase(name, weight, overrides))
    names = [c.name for c in cases]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise SettingsError(f"{where}: load case name {', '.join(map(repr, dup))} used more than once; each load "
                            "case needs its own name (it names the folder of its simulations)")
    total = math.fsum(c.weight for c in cases)
    if abs(total - 1.0) > LOAD_CASE_WEIGHT_TOLERANCE:
        shown = ", ".join(f"{c.name} = {c.weight:.12g}" for c in cases)
        raise SettingsError(f"{where}: the weights ({shown}) sum to {total:.12g}; expected a sum of 1 within "
                            f"{LOAD_CASE_WEIGHT_TOLERANCE:g} (each weight is the case's share of the mission)")
    return tuple(cases)


def _set_dotted(config: dict[str, Any], key: str, value: Any, where: str) -> None:
    """Set the dotted ``key`` of a resolved configuration mapping to ``value``; the key must exist there."""
    node: Any = config
    parts = key.split(".")
    for depth, part in enumerate(parts):
        if not isinstance(node, dict) or part not in node:
            at = ".".join(parts[:depth]) or "the top level"
            raise SettingsError(f"{where}: {key} = {value!r}: {key} is not a setting of this campaign (no key "
                                f"{part!r} in {at}); the overridable settings that exist here are "
                                f"{[k for k in LOAD_CASE_OVERRIDES if _has_dotted(config, k)]}")
        if depth == len(parts) - 1:
            node[part] = copy.deepcopy(value)
        else:
            node = node[part]


def _has_dotted(config: Mapping[str, Any], key: str) -> bool:
    node: Any = config
    for part in key.split("."):
        if not isinstance(node, Mapping) or part not in node:
            return False
        node = node[part]
    return True


def _user_number(spec: Spec, value: float) -> float:
    v = _UNITS[spec.unit][1](float(value))
    return float(f"{v:.15g}")


def _unparse(spec: Spec, value: Any) -> Any:
    if spec.kind == "number":
        return _user_number(spec, value)
    if spec.kind == "nullable":
        return None if value is None else _user_number(spec, value)
    if spec.kind == "strategies":
        return list(value)
    if spec.kind == "map":
        return value.to_config()
    if spec.kind == "section":
        return value.to_config()
    if spec.kind == "load_cases":
        return [case.to_config() for case in value]
    return value


# ----------------------------------------------------------------------------------------------- sections
@dataclass(frozen=True)
class Materials(_Section):
    """Wheel and rail steel and the friction between them (one set per campaign: dynamics and wear share it).

    Defaults: the steel of the Manchester contact benchmark (E = 210 GPa, nu = 0.28, G = 82 GPa); dry friction
    0.3; hardness of ER7 wheel steel (EN 13262), about 2.5-2.7 GPa.
    """

    where: ClassVar[str] = "materials"
    youngs_modulus: float = _setting(210.0e9, unit="pa", gt=1e9, le=1e12,
                                     doc="Young's modulus E of wheel and rail steel (Pa; Hertz normal contact)")
    poisson_ratio: float = _setting(0.28, ge=0.0, lt=0.5, doc="Poisson ratio nu of the steel (-)")
    shear_modulus: float = _setting(82.0e9, unit="pa", gt=1e9, le=1e12,
                                    doc="shear modulus G of the steel (Pa; Kalker coefficients and FASTSIM)")
    friction: float = _setting(0.3, gt=0.0, le=1.0, doc="wheel-rail friction coefficient mu (-)")
    hardness: float = _setting(2.6e9, unit="pa", gt=0.0, le=2e10,
                               doc="hardness H of the softer body for Archard's law (Pa)")

    def __post_init__(self) -> None:
        g_iso = self.youngs_modulus / (2.0 * (1.0 + self.poisson_ratio))  # isotropic elasticity G = E / (2 (1 + nu))
        if abs(self.shear_modulus / g_iso - 1.0) > 0.05:
            raise SettingsError(
                f"materials: shear_modulus_pa = {self.shear_modulus:.4g} is not consistent with youngs_modulus_pa "
                f"= {self.youngs_modulus:.4g} and poisson_ratio = {self.poisson_ratio}: isotropic steel has G = "
                f"E / (2 (1 + nu)) = {g_iso:.4g} Pa; expected G within 5 % of it")

    @property
    def estar(self) -> float:
        """Combined modulus E* = E / (2 (1 - nu^2)) of two bodies of this steel (Johnson 1985, section 3.5)."""
        return self.youngs_modulus / (2.0 * (1.0 - self.poisson_ratio**2))


@dataclass(frozen=True)
class FastsimSettings(_Section):
    """FASTSIM's grid and traction bound, for the dynamics' creep table and the local wear alike."""

    where: ClassVar[str] = "fastsim"
    nx: int = _setting(20, "integer", ge=2, le=400, doc="FASTSIM cells per strip, in the rolling direction")
    ny: int = _setting(20, "integer", ge=2, le=400, doc="FASTSIM strips across the patch")
    bound: str = _setting("parabolic", "choice", choices=("parabolic", "elliptic"),
                          doc="traction bound: parabolic (original FASTSIM, Kalker 1982) or elliptic")


@dataclass(frozen=True)
class ContactSettings(_Section):
    """Track and wheelset geometry of the contact table, and the normal-contact patch model."""

    where: ClassVar[str] = "contact"
    gauge: float = _setting(1.435, unit="mm", ge=1000.0, le=1700.0,
                            doc="track gauge, measured 14 mm below the top of rail (mm)")
    flange_back_distance: float = _setting(1.360, unit="mm", ge=900.0, le=1600.0,
                                           doc="wheelset back-to-back distance between the flange backs (mm)")
    rail_inclination: float = _setting(0.025, ge=0.0, le=0.1, doc="rail inclination as a slope (1:40 = 0.025)")
    shift_min: float = _setting(-0.015, unit="mm", ge=-30.0, le=0.0,
                                doc="smallest wheelset lateral shift of the contact table (mm)")
    shift_max: float = _setting(0.015, unit="mm", ge=0.0, le=30.0,
                                doc="largest wheelset lateral shift of the contact table (mm)")
    shift_step: float = _setting(5.0e-5, unit="mm", gt=0.0, le=1.0,
                                 doc="spacing of the contact table's shifts (mm)")
    patch: str = _setting("equivalent-ellipse", "choice", choices=PATCH_METHODS,
                          doc="normal-contact patch model of the dynamics and the wear: the patches whose load "
                              "sharing, creep forces and a, b, p0 the contacts file carries, and on which the "
                              "local wear works (equivalent-ellipse, the paper's SIMPACK equivalent elastic "
                              "method: the virtual-penetration region as an ellipse with a Hertz-like pressure; "
                              "kik-piotrowski: the same load sharing and ellipse in the dynamics, and FASTSIM "
                              "strip by strip on the Kik-Piotrowski strips interpolated at each sample's shift "
                              "and load in a strip table built once per profile pair (wearlib.contact."
                              "patch_strips) in the local wear; hertz: Hertz ellipses from the point curvatures)")
    penetration_scale: float | None = _setting(
        None, "nullable", gt=0.0, le=1.0,
        doc="virtual-penetration scale of the equivalent-ellipse and kik-piotrowski patches: null = the elliptic "
            "correction (exact for quadratic gaps; docs/contact_patch.md), a number in (0, 1] = Kik-Piotrowski's "
            "constant scale (0.55: Piotrowski & Kik 2008)")

    def patch_options(self) -> dict[str, Any]:
        """``method`` and ``penetration_scale`` as wearlib.contact.patches takes them."""
        return {"method": self.patch,
                "penetration_scale": "elliptic" if self.penetration_scale is None else self.penetration_scale}

    def __post_init__(self) -> None:
        if self.flange_back_distance >= self.gauge:
            raise SettingsError(f"contact.flange_back_distance_mm = {self.flange_back_distance * 1e3:g} must be "
                                f"below contact.gauge_mm = {self.gauge * 1e3:g}")
        span = self.shift_max - self.shift_min
        if span < 10.0 * self.shift_step:
            raise SettingsError(
                f"contact.shift_min_mm ... shift_max_mm = {self.shift_min * 1e3:g} ... {self.shift_max * 1e3:g} "
                f"holds fewer than 10 steps of contact.shift_step_mm = {self.shift_step * 1e3:g}")
        n = span / self.shift_step
        if abs(n - round(n)) > 1e-6:
            raise SettingsError(
                f"contact.shift_step_mm = {self.shift_step * 1e3:g} does not divide the shift range "
                f"{self.shift_min * 1e3:g} ... {self.shift_max * 1e3:g} mm into whole steps")

    @property
    def shifts(self) -> np.ndarray:
        """The contact table's lateral shifts (m): shift_min ... shift_max by shift_step."""
        n = int(round((self.shift_max - self.shift_min) / self.shift_step)) + 1
        return np.linspace(self.shift_min, self.shift_max, n)

    def table_options(self) -> dict[str, Any]:
        """Keyword arguments of wearlib.contact.geometry.contact_table for these settings (SI)."""
        return dict(gauge=self.gauge, flange_back_distance=self.flange_back_distance,
                    inclination=self.rail_inclination, shifts=self.shifts)


#: Track irregularity spectra (wearlib.track.irregularities.SPECTRA has their coefficients; docs/track.md).
IRREGULARITY_SPECTRA: tuple[str, ...] = ("german_low", "german_high", "erri_b176_low", "erri_b176_high")
#: Spectra that give a gauge spectrum (the ERRI B176 coefficients as quoted have none).
IRREGULARITY_GAUGE_SPECTRA: tuple[str, ...] = ("german_low", "german_high")
#: The spectrum value that switches the irregularities off (smooth design track).
IRREGULARITY_OFF = "off"


@dataclass(frozen=True)
class IrregularitySettings(_Section):
    """Random track irregularities (lateral alignment, cross level, gauge) added to the design track.

    Default off: the paper's experiment runs on the rigid design track without irregularities (its section 2:
    "to exclude the effect of stochastic parameters"). Wavelengths and the sampling step are in m (the
    spectra's own unit), unlike the mm of the profile and wheelset lengths. Checked on construction too.
    """

    where: ClassVar[str] = "track.irregularities"
    spectrum: str = _setting(IRREGULARITY_OFF, "choice", choices=(IRREGULARITY_OFF, *IRREGULARITY_SPECTRA),
                             doc="spectrum of the irregularities: off (smooth design track, the paper's), the "
                                 "German high-speed track spectra (low / high interference) or the ERRI B176 "
                                 "low / high levels (docs/track.md)")
    level: float = _setting(1.0, ge=0.0, le=100.0,
                            doc="amplitude scale factor on the spectrum's irregularities (-): 1 = the published "
                                "level, 0 = off; the PSD scales with its square")
    seed: int = _setting(0, "integer", ge=0, le=2**31 - 1,
                         doc="seed of the random phases: the same seed gives the same irregularities bit for bit")
    wavelength_min: float = _setting(3.0, unit="m", gt=0.0, le=10000.0,
                                     doc="shortest wavelength generated (m; 3 m: the lower end of the D1 band of "
                                         "EN 13848-5)")
    wavelength_max: float = _setting(150.0, unit="m", gt=0.0, le=10000.0,
                                     doc="longest wavelength generated (m; 150 m: the upper end of the D3 band of "
                                         "EN 13848-5 for the longitudinal level)")
    step: float = _setting(0.25, unit="m", gt=0.0, le=100.0,
                           doc="sampling step of the generated irregularities along the track (m), at most "
                               "wavelength_min / 2")
    gauge: bool = _setting(False, "bool",
                           doc="also generate the gauge irregularity (german_low and german_high only)")

    def __post_init__(self) -> None:
        for f in _fields(type(self)):  # direct construction is checked like the configuration
            spec = f.metadata["spec"]
            value = getattr(self, f.name)
            if spec.kind == "number" and isinstance(value, int | float) and not isinstance(value, bool):
                value = _user_number(spec, value) if math.isfinite(value) else value
            _parse(spec, value, f"{self.where}.{_key(f)}")
        if not self.wavelength_min < self.wavelength_max:
            raise SettingsError(
                f"{self.where}.wavelength_min_m = {self.wavelength_min:g} must be below "
                f"{self.where}.wavelength_max_m = {self.wavelength_max:g} (e.g. 3 ... 150 m)")
        if self.step > 0.5 * self.wavelength_min:
            raise SettingsError(
                f"{self.where}.step_m = {self.step:g} cannot resolve {self.where}.wavelength_min_m = "
                f"{self.wavelength_min:g}; expected step_m <= wavelength_min_m / 2 = {0.5 * self.wavelength_min:g}")
        if self.gauge and self.spectrum in IRREGULARITY_SPECTRA and self.spectrum not in IRREGULARITY_GAUGE_SPECTRA:
            raise SettingsError(
                f"{self.where}.gauge = true: spectrum {self.spectrum!r} gives no gauge spectrum; expected "
                f"gauge: false or a spectrum out of {list(IRREGULARITY_GAUGE_SPECTRA)}")

    @property
    def off(self) -> bool:
        """True if nothing is generated (spectrum off or level 0): the smooth design track."""
        return self.spectrum == IRREGULARITY_OFF or self.level == 0.0


@dataclass(frozen=True)
class TrackSettings(_Section):
    """The mission's track."""

    where: ClassVar[str] = "track"
    source: str = _setting(dataclasses.MISSING, "path",
                           doc='"reference" (the paper\'s 20 km track of 38 curves) or a track CSV '
                               "(s_m, curvature_1pm, cant_mm, speed_kmh)")
    irregularities: IrregularitySettings = _section(
        IrregularitySettings, "random track irregularities added to the design track (default off)")


@dataclass(frozen=True)
class ProfileSettings(_Section):
    """The initial wheel and rail profiles."""

    where: ClassVar[str] = "profiles"
    wheel: str = _setting(dataclasses.MISSING, "path",
                          doc='"S1002" (generated, EN 13715) or a wheel profile file (.csv, .prw)')
    rail: str = _setting(dataclasses.MISSING, "path",
                         doc='"UIC60" (generated, 60E1 as drawn) or a rail profile file (.csv, .prr)')
    rail_file_inclination: float | None = _setting(
        None, "nullable", ge=0.0, le=0.1,
        doc="slope at which a rail file's points are stored (null = as the file says, else as drawn)")

    def __post_init__(self) -> None:
        if self.rail_file_inclination is not None and self.rail.upper() == "UIC60":
            raise SettingsError(
                f"profiles.rail_file_inclination = {self.rail_file_inclination:g} applies to a rail profile file, "
                "but profiles.rail = UIC60 is generated as drawn; remove the key, or name the rail file it is for")


@dataclass(frozen=True)
class SimulationSettings(_Section):
    """The vehicle-track simulation (wearlib.vehicle.simulate)."""

    where: ClassVar[str] = "simulation"
    output_rate_hz: float = _setting(100.0, unit="", gt=0.0, le=10000.0,
                                     doc="sampling rate of contacts.parquet, the wear integral's resolution (Hz)")
    output_precision: str = _setting("float32", "choice", choices=("float32", "float64"),
                                     doc="floats of contacts.parquet and states.parquet (except t and s): float32 "
                                         "keeps 7 significant digits in a third of the disk; float64 keeps the "
                                         "simulation's numbers exactly")
    states_decimation: int = _setting(2, "integer", ge=1, le=1000,
                                      doc="states.parquet keeps every k-th output sample (1: all; 2: 50 Hz at the "
                                          "default 100 Hz, above the 20 Hz band of EN 14363 force evaluation; kept "
                                          "samples are exact, not filtered); contacts.parquet always keeps all")
    source: str = _setting("simulate", "path",
                           doc='where iteration 0\'s contacts come from: "simulate" (the in-house dynamics) or '
                               "the path of a contacts file (.csv with a units header, .parquet; "
                               "docs/contacts_format.md) imported from another multibody code; with a file "
                               "every cascade stops after iteration 0 (status no-dynamics)")
    speed_factor: float = _setting(1.0, gt=0.0, le=2.0,
                                   doc="factor on the mission's speed profile: the simulate step runs every node "
                                       "speed of the track times this (1 = the track's speeds; a load case's "
                                       "override, e.g. 0.8 for a slower service)")

    @property
    def imported(self) -> bool:
        """True when iteration 0's contacts are imported from a file (no in-house simulation)."""
        return self.source != "simulate"


def _default_map() -> WearMap:
    from wearlib.wear.maps import kth_map

    return kth_map()


@dataclass(frozen=True)
class WearSettings(_Section):
    """Archard wear: the wear map, the wheel/rail split, the global sliding speed and the depth grids.

    Hardness is a material property (:class:`Materials`); FASTSIM's grid is :class:`FastsimSettings`.
    """

    where: ClassVar[str] = "wear"
    wheel_share: float = _setting(0.5, ge=0.0, le=1.0,
                                  doc="share of the Archard volume on the wheel, the rest on the rail "
                                      "(the paper's eq. 1: k/2)")
    grid_step: float = _setting(1.0e-4, unit="mm", gt=0.0, le=10.0,
                                doc="spacing of the lateral grids of the accumulated wheel and rail depth (mm)")
    rail_grid_min: float = _setting(-0.060, unit="mm", ge=-1000.0, le=1000.0,
                                    doc="lower end of the rail depth grid (mm, rail profile coordinates)")
    rail_grid_max: float = _setting(0.060, unit="mm", ge=-1000.0, le=1000.0,
                                    doc="upper end of the rail depth grid (mm, rail profile coordinates)")
    global_slip: str = _setting("creepage", "choice", choices=("creepage", "creepage_and_spin", "friction_power"),
                                doc="sliding speed of the global strategy: creepage = V sqrt(xi^2 + eta^2) (SIMPACK-"
                                    "like); creepage_and_spin adds the spin's RMS slip over the ellipse; "
                                    "friction_power = |Fx xi + Fy eta + Mz phi| V / (mu N), the sliding speed of "
                                    "the patch's frictional power (with one k it gives the local volume)")
    map: WearMap = field(default_factory=lambda: _default_map(),
                         metadata={"spec": Spec(kind="map", doc="wear map {name, zones: [{name, k, v_m_s, "
                                                "p_over_h}]}; default the paper's Table 1 (KTH map)")})

    def __post_init__(self) -> None:
        if self.rail_grid_max <= self.rail_grid_min + self.grid_step:
            raise SettingsError(
                f"wear.rail_grid_max_mm = {self.rail_grid_max * 1e3:g} must exceed wear.rail_grid_min_mm = "
                f"{self.rail_grid_min * 1e3:g} by more than wear.grid_step_mm = {self.grid_step * 1e3:g}")


@dataclass(frozen=True)
class Limits(_Section):
    """Maintenance limits that stop a cascade: the in-service flange dimension limits of EN 15313 for wheels of
    840 mm diameter and more (Sd >= 22 mm, Sh <= 36 mm, qR >= 6.5 mm); the equivalent conicity limit (EN 15302
    conicity at 3 mm) is the campaign's choice, 0.4 by default."""

    where: ClassVar[str] = "update.limits"
    Sd_min: float = _setting(0.022, unit="mm", gt=0.0, le=100.0, doc="smallest flange thickness Sd (mm)")
    Sh_max: float = _setting(0.036, unit="mm", gt=0.0, le=100.0, doc="largest flange height Sh (mm)")
    qR_min: float = _setting(0.0065, unit="mm", gt=0.0, le=100.0, doc="smallest flange slope measure qR (mm)")
    conicity_max: float = _setting(0.4, gt=0.0, le=10.0, doc="largest equivalent conicity at 3 mm (-)")


@dataclass(frozen=True)
class StabilityThresholds(_Section):
    """When an updated profile counts as unstable (a spike in its curvature, a ripple finer than the contact
    patches, an update that does not remove the area it applied) and when consecutive steps are flagged."""

    where: ClassVar[str] = "update.stability"
    max_curvature: float = _setting(250.0, unit="per_mm", gt=0.0, le=100.0,
                                    doc="largest curvature in the worn zone (1/mm): a radius below 1/value mm "
                                        "is unstable")
    curvature_jump: float = _setting(100.0, unit="per_mm", gt=0.0, le=100.0,
                                     doc="largest growth of the curvature in one step beyond the largest "
                                         "curvature within 0.5 mm before (1/mm)")
    step_distance_jump: float = _setting(3.0, gt=1.0, le=1000.0,
                                         doc="consecutive step distances differing by more than this factor are "
                                             "flagged (metrics step_jump, with the zone of the deepest point "
                                             "that sized each step): the deepest point alternating between "
                                             "tread and flange")
    ripple_index: float = _setting(1.0, gt=0.0, le=100.0,
                                   doc="largest ripple index: the lateral semi-axis of the contact patches that "
                                       "cover a point times the curvature of the new profile there (a radius of "
                                       "curvature below the patch semi-axis, index > 1, is a ripple Hertz "
                                       "theory cannot carry)")
    area_balance: float = _setting(0.05, gt=0.0, le=1.0,
                                   doc="largest relative difference between the area the update removed (between "
                                       "the profiles) and the worn area it applied (integral of the depth over "
                                       "the arc length)")


@dataclass(frozen=True)
class UpdateSettings(_Section):
    """Step control, smoothing, material removal and stop criteria of one cascade step (wearlib.update)."""

    where: ClassVar[str] = "update"
    wheel: str = _setting("ws1-mean", "text", pattern=r"ws1-mean|max|all-mean|ws[1-4]_(left|right)",
                          doc="which wheel's wear drives the update: ws1-mean (the leading wheelset's two "
                              "wheels averaged), max, all-mean or one wheel such as ws2_left")
    step_control: str = _setting("adaptive", "choice", choices=("adaptive", "max-depth", "distance"),
                                 doc="adaptive: scale the mission wear to a depth between min_depth_per_step_mm "
                                     "and max_depth_per_step_mm chosen from the previous step's error estimate "
                                     "(step_tolerance); max-depth: to max_depth_per_step_mm every step; distance: "
                                     "to distance_per_step_km of running")
    max_depth_per_step: float = _setting(1.0e-4, unit="mm", gt=0.0, le=5.0,
                                         doc="largest wear depth removed in one step (mm): the step of max-depth, "
                                             "the upper bound of adaptive")
    min_depth_per_step: float = _setting(6.25e-6, unit="mm", gt=0.0, le=5.0,
                                         doc="adaptive: the first step's depth and the smallest (mm)")
    step_tolerance: float = _setting(0.1, gt=0.0, le=1.0,
                                     doc="adaptive: the largest local error of a step relative to its depth, "
                                         "estimated from the change of the wear rate over the previous step")
    distance_per_step: float = _setting(1.0e6, unit="km", gt=0.0, le=1e7,
                                        doc="running distance of one step with step_control: distance (km)")
    max_step_growth: float | None = _setting(None, "nullable", gt=1.0, le=1000.0,
                                             doc="with step_control: max-depth or adaptive, a step's distance is at "
                                                 "most this "
                                                 "factor times the previous step's (the wear depth scaled down "
                                                 "accordingly, step_limited in the metrics); null: no limit")
    max_distance: float = _setting(1.5e8, unit="km", gt=0.0, le=1e7,
                                   doc="the cascade stops when its cumulative running distance reaches this, with "
                                       "no maintenance limit reached (km)")
    smoothing_cutoff: float = _setting(5.0e-3, unit="mm", gt=0.0, le=100.0,
                                       doc="cutoff wavelength of the Gaussian low-pass (ISO 16610-21) of the wear "
                                           "distribution along the arc length (mm)")
    smooth_profile: bool = _setting(False, "bool", doc="also smooth the profile change after the update")
    profile_smoothing_cutoff: float = _setting(2.0e-3, unit="mm", gt=0.0, le=100.0,
                                               doc="cutoff wavelength of the profile-change smoothing (mm)")
    flange_back_limit: float = _setting(-0.060, unit="mm", ge=-200.0, le=200.0,
                                        doc="nothing is removed at y below this (flange back; EN 13715 "
                                            "coordinates, mm)")
    field_side_limit: float = _setting(0.050, unit="mm", ge=-200.0, le=200.0,
                                       doc="nothing is removed at y above this (field side; mm)")
    limits: Limits = _section(Limits, "maintenance limits that stop a cascade")
    stability: StabilityThresholds = _section(StabilityThresholds, "instability thresholds")

    def __post_init__(self) -> None:
        if self.step_control == "adaptive" and self.min_depth_per_step > self.max_depth_per_step:
            raise SettingsError(
                f"update.min_depth_per_step_mm = {self.min_depth_per_step * 1e3:g} is above "
                f"update.max_depth_per_step_mm = {self.max_depth_per_step * 1e3:g}; expected min <= max")
        if self.flange_back_limit >= self.field_side_limit:
            raise SettingsError(
                f"update.flange_back_limit_mm = {self.flange_back_limit * 1e3:g} must be below "
                f"update.field_side_limit_mm = {self.field_side_limit * 1e3:g}")


@dataclass(frozen=True)
class CampaignSettings(_Section):
    """A whole campaign: what runs (track, vehicle, profiles, strategies, iterations) and every setting."""

    where: ClassVar[str] = ""
    campaign: str = _setting(dataclasses.MISSING, "text", pattern=r"[A-Za-z0-9][A-Za-z0-9_.-]*",
                             doc="name of the campaign; results go to results/<campaign>/")
    track: TrackSettings = field(metadata={"spec": Spec(kind="section", section=TrackSettings,
                                                        doc="the mission's track")})
    vehicle: str = _setting(dataclasses.MISSING, "path",
                            doc="vehicle parameter file (YAML) read by wearlib.vehicle.load_vehicle")
    profiles: ProfileSettings = field(metadata={"spec": Spec(kind="section", section=ProfileSettings,
                                                             doc="the initial profiles")})
    strategies: tuple[str, ...] = _setting(dataclasses.MISSING, "strategies",
                                           doc="one wear cascade per strategy")
    max_iterations: int = _setting(dataclasses.MISSING, "integer", ge=1, le=999,
                                   doc="iterations per cascade (the DAG is static up to this count)")
    materials: Materials = _section(Materials, "steel and friction")
    fastsim: FastsimSettings = _section(FastsimSettings, "FASTSIM grid and bound")
    contact: ContactSettings = _section(ContactSettings, "contact geometry and patch model")
    simulation: SimulationSettings = _section(SimulationSettings, "vehicle-track simulation")
    wear: WearSettings = _section(WearSettings, "Archard wear")
    update: UpdateSettings = _section(UpdateSettings, "profile update and stop criteria")
    load_cases: tuple[LoadCase, ...] = field(
        default=(LoadCase("nominal", 1.0),),
        metadata={"spec": Spec(kind="load_cases",
                               doc="the mission's load cases: each is simulated on its own and the mission "
                                   "wear is the weighted sum of the cases' wears (docs/workflow.md, Load cases); "
                                   "weights >= 0 summing to 1 within 1e-9; an override is a setting's dotted key "
                                   "with the case's value, checked as that setting's")})

    def __post_init__(self) -> None:
        # every case's overrides applied to the campaign must give valid settings (the settings' own checks)
        for case in self.load_cases:
            self.case_settings(case)
        if self.simulation.imported:
            if len(self.load_cases) > 1:
                raise SettingsError(
                    f"load_cases: {len(self.load_cases)} load cases, but simulation.source = "
                    f"{self.simulation.source!r} imports one contacts file: expected a single load case (each "
                    "case needs its own simulation)")
            moved = [k for k, _ in self.load_cases[0].overrides if not k.startswith("materials.")]
            if moved:
                raise SettingsError(
                    f"load_cases[0] (load case {self.load_cases[0].name!r}) overrides {', '.join(moved)}, but "
                    f"simulation.source = {self.simulation.source!r} imports the contacts, which cannot follow "
                    "a simulation or track override; expected no override of simulation.* or track.* keys")

    @classmethod
    def from_config(cls, mapping: Mapping[str, Any] | None = None, where: str | None = None) -> CampaignSettings:
        """Validate a whole configuration (e.g. the parsed config/config.yaml) and build the settings."""
        return super().from_config(mapping, "" if where is None else where)

    @property
    def multi_case(self) -> bool:
        """True when the mission has more than one load case (one simulation per case)."""
        return len(self.load_cases) > 1

    def load_case(self, name: str) -> LoadCase:
        """The load case called ``name``."""
        for case in self.load_cases:
            if case.name == name:
                return case
        raise SettingsError(f"load_cases: no load case {name!r}; expected one of "
                            f"{[c.name for c in self.load_cases]}")

    def case_settings(self, case: LoadCase | str) -> CampaignSettings:
        """The campaign's settings under one load case: its overrides applied, validated as any configuration
        (a value out of a setting's range is refused naming the case, the key and the value); the result's
        ``load_cases`` is that case alone with weight 1. A case without overrides gives these settings."""
        case = self.load_case(case) if isinstance(case, str) else case
        if not case.overrides:
            return self if len(self.load_cases) == 1 else dataclasses.replace(
                self, load_cases=(LoadCase(case.name, 1.0),))
        index = [c.name for c in self.load_cases].index(case.name) if case in self.load_cases else 0
        where = f"load_cases[{index}] (load case {case.name!r})"
        config = self.to_config()
        config["load_cases"] = [{"name": case.name, "weight": 1.0}]
        for key, value in case.overrides:
            _set_dotted(config, key, value, where)
        try:
            return CampaignSettings.from_config(config)
        except SettingsError as exc:
            raise SettingsError(f"{where}: {exc}") from None

    def replace(self, **changes: Any) -> CampaignSettings:
        """A copy with some top-level settings or sections replaced (validated again)."""
        return dataclasses.replace(self, **changes)


# ----------------------------------------------------------------------------------------------- schema
def _schema_of(spec: Spec, default: Any) -> dict[str, Any]:
    out: dict[str, Any] = {}
    if spec.kind in ("number", "nullable"):
        out["type"] = "number" if spec.kind == "number" else ["number", "null"]
    elif spec.kind == "integer":
        out["type"] = "integer"
    elif spec.kind == "bool":
        out["type"] = "boolean"
    elif spec.kind == "choice":
        out["enum"] = list(spec.choices)
    elif spec.kind in ("text", "path"):
        out["type"] = "string"
        out["minLength"] = 1
        if spec.pattern:
            out["pattern"] = f"^(?:{spec.pattern})$"
    elif spec.kind == "strategies":
        out.update(type="array", minItems=1, uniqueItems=True, items={"enum": list(STRATEGIES)})
    elif spec.kind == "map":
        out.update(type="object", required=["zones"], additionalProperties=False, properties={
            "name": {"type": "string"},
            "zones": {"type": "array", "minItems": 1, "items": {
                "type": "object", "additionalProperties": False, "required": ["name", "k", "v_m_s", "p_over_h"],
                "properties": {"name": {"type": "string"}, "k": {"type": "number", "minimum": 0},
                               "v_m_s": {"type": "string"}, "p_over_h": {"type": "string"}}}}})
    elif spec.kind == "section":
        assert spec.section is not None
        out.update(_section_schema(spec.section))
    elif spec.kind == "load_cases":
        props: dict[str, Any] = {
            "name": {"type": "string", "pattern": f"^(?:{LOAD_CASE_NAME})$", "description": _NAME_SPEC.doc},
            "weight": {"type": "number", "minimum": 0.0, "maximum": 1.0, "description": _WEIGHT_SPEC.doc}}
        for key in LOAD_CASE_OVERRIDES:
            props[key] = {"description": f"this case's value of {key} (checked as that setting)"}
        out.update(type="array", minItems=1, items={"type": "object", "additionalProperties": False,
                                                    "required": ["name", "weight"], "properties": props})
    if spec.minimum is not None:
        out["exclusiveMinimum" if spec.exclusive_minimum else "minimum"] = spec.minimum
    if spec.maximum is not None:
        out["exclusiveMaximum" if spec.exclusive_maximum else "maximum"] = spec.maximum
    if default is not dataclasses.MISSING:
        out["default"] = _unparse(spec, default)
    if spec.doc:
        out["description"] = spec.doc
    return out


def _section_schema(cls: type) -> dict[str, Any]:
    props: dict[str, Any] = {}
    required = []
    for f in _fields(cls):
        if f.default is not dataclasses.MISSING:
            default = f.default
        elif f.default_factory is not dataclasses.MISSING:
            default = f.default_factory()
        else:
            default = dataclasses.MISSING
            required.append(_key(f))
        props[_key(f)] = _schema_of(f.metadata["spec"], default)
    out: dict[str, Any] = {"type": "object", "additionalProperties": False, "properties": props}
    if required:
        out["required"] = required
    return out


def config_schema() -> dict[str, Any]:
    """The JSON schema (draft 2020-12) of the campaign configuration, generated from the settings above."""
    schema = {"$schema": "https://json-schema.org/draft/2020-12/schema",
              "description": "wearlib campaign configuration (generated by wearlib.settings.config_schema; "
                             "do not edit: run `wearlib config-schema`)"}
    schema.update(_section_schema(CampaignSettings))
    return copy.deepcopy(schema)


# ---------------------------------------------------------------------------------------------- helpers
def merge_configs(*configs: Mapping[str, Any]) -> dict[str, Any]:
    """Merge configuration mappings in order, later ones winning, nested sections merged key by key (the way
    Snakemake merges ``--configfile`` files over the workflow's ``configfile``)."""
    out: dict[str, Any] = {}
    for cfg in configs:
        _merge_into(out, cfg)
    return out


def _merge_into(target: dict[str, Any], source: Mapping[str, Any]) -> None:
    for key, value in source.items():
        if isinstance(value, Mapping) and isinstance(target.get(key), dict):
            _merge_into(target[key], value)
        else:
            target[key] = copy.deepcopy(value)


def load_config(*paths: str | Any) -> CampaignSettings:
    """The campaign settings of one or more YAML files merged in order (e.g. config/config.yaml, my.yaml); a
    SettingsError names the key, a missing or malformed file is named too."""
    import yaml

    docs = []
    for path in paths:
        try:
            with open(path, encoding="utf-8") as handle:
                doc = yaml.safe_load(handle)
        except OSError as exc:
            raise SettingsError(f"configuration file {path}: {exc.strerror or exc}") from None
        except yaml.YAMLError as exc:
            raise SettingsError(f"configuration file {path} is not valid YAML: {exc}") from None
        if doc is None:
            doc = {}
        if not isinstance(doc, Mapping):
            raise SettingsError(f"configuration file {path}: expected a mapping of settings, got "
                                f"{type(doc).__name__}")
        docs.append(doc)
    return CampaignSettings.from_config(merge_configs(*docs))


def config_reference() -> str:
    """The configuration reference (Markdown): every key of every section with its default, range and meaning,
    generated from the declarations above (docs/configuration.md; ``wearlib config-reference``)."""
    lines = ["# Configuration reference", "",
             "Generated from `wearlib.settings` by `wearlib config-reference -o docs/configuration.md`; do not edit.",
             "Every key carries its unit in its name (mm for lengths of the profile, the wheelset and the track, km",
             "for running distances, Pa for stresses, Hz for rates; no suffix for dimensionless values). Keys",
             "marked *required* have no default: the campaign's file (config/config.yaml) gives them.", ""]
    _reference_section(CampaignSettings, "", lines)
    return "\n".join(lines) + "\n"


def _shown(value: Any) -> str:
    if value is None:
        return "null"
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, float):
        return f"{value:g}"
    return str(value)


def _range_text(spec: Spec) -> str:
    parts = []
    if spec.minimum is not None:
        parts.append(f"{'>' if spec.exclusive_minimum else '>='} {spec.minimum:g}")
    if spec.maximum is not None:
        parts.append(f"{'<' if spec.exclusive_maximum else '<='} {spec.maximum:g}")
    if spec.choices:
        parts.append(" / ".join(f"`{c}`" for c in spec.choices))
    if spec.kind == "strategies":
        parts.append("list of " + " / ".join(f"`{c}`" for c in STRATEGIES))
    if spec.kind == "load_cases":
        parts.append("list of `{name, weight, <key>: value}`; override keys " + " / ".join(
            f"`{k}`" for k in LOAD_CASE_OVERRIDES))
    return ", ".join(parts)


def _reference_section(cls: type, path: str, lines: list[str]) -> None:
    title = f"`{path}`" if path else "top level"
    doc = (cls.__doc__ or "").strip().split("\n\n")[0].replace("\n", " ")
    lines += [f"## {title}", "", doc, "", "| key | default | allowed | meaning |", "|---|---|---|---|"]
    nested = []
    for f in _fields(cls):
        spec = f.metadata["spec"]
        if spec.kind == "section":
            nested.append((spec.section, f"{path}.{_key(f)}" if path else _key(f)))
            continue
        if spec.kind == "load_cases":
            default = "`[" + ", ".join(
                "{" + ", ".join(f"{k}: {_shown(v)}" for k, v in c.to_config().items()) + "}"
                for c in f.default) + "]`"
        elif f.default is not dataclasses.MISSING:
            default = f"`{_shown(_unparse(spec, f.default))}`"
        elif spec.kind == "map":
            default = "the paper's Table 1 (KTH map)"
        else:
            default = "*required*"
        lines.append(f"| `{_key(f)}` | {default} | {_range_text(spec)} | {spec.doc} |")
    lines.append("")
    for sub, sub_path in nested:
        _reference_section(sub, sub_path, lines)
