"""The ``wear`` section of the configuration: defaults, documentation of every key, validation.

``DEFAULT_WEAR_CONFIG`` is the ``wear`` section of config/config.yaml (the workflow copies it and a test
checks that they agree). ``wear_config(user)`` merges a user's values over the defaults and validates them,
raising ``WearConfigError`` that names the key, the value and what was expected. Units are in the key names.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Mapping
from typing import Any

from wearlib.wear.maps import KTH_MAP_CONFIG, WearMap, WearMapError, wear_map_from_config

__all__ = ["DEFAULT_WEAR_CONFIG", "WEAR_CONFIG_DOC", "WearConfig", "WearConfigError", "wear_config"]


class WearConfigError(ValueError):
    """An invalid value in the ``wear`` configuration section."""


#: Defaults of the ``wear`` config section (SI; units in the key names).
DEFAULT_WEAR_CONFIG: dict[str, Any] = {
    # Hardness of the softer body for Archard's law; typical ER7 wheel steel 2.5-2.7 GPa
    # (reference/geometry.md, "Materials").
    "hardness_pa": 2.6e9,
    # Share of the Archard volume given to the wheel; the rest goes to the rail (seed paper eq. (1): k/2).
    "wheel_share": 0.5,
    # Friction coefficient for FASTSIM (reference/geometry.md: 0.3 unless configured).
    "mu": 0.3,
    # Shear modulus and Poisson ratio of steel (reference/geometry.md, Manchester benchmark values).
    "G_pa": 82.0e9,
    "nu": 0.28,
    # FASTSIM grid of the local strategies: cells per strip (rolling direction) and strips (lateral).
    "nx": 20,
    "ny": 20,
    # FASTSIM traction bound: "parabolic" (original FASTSIM) or "elliptic".
    "bound": "parabolic",
    # Spacing of the lateral grids on which the wheel and rail depths are accumulated (0.1 mm).
    "grid_step_m": 1.0e-4,
    # Lateral range of the rail grid (rail profile coordinates; UIC60 head is 72 mm wide).
    # the rail head is +-37 mm wide as drawn; a gauge-corner patch of a worn pair reaches a few mm beyond
    "rail_grid_min_m": -0.060,
    "rail_grid_max_m": 0.060,
    # Sliding speed of the global strategy: "creepage" = V sqrt(xi^2 + eta^2) (the patch-mean rigid slip,
    # no spin); "creepage_and_spin" = V sqrt(xi^2 + eta^2 + phi^2 (a^2 + b^2) / 4), the RMS rigid slip
    # over the ellipse including spin.
    "global_slip": "creepage",
    # Wear map: zones as rectangles in (sliding speed, pressure / hardness); default seed paper Table 1.
    "map": copy.deepcopy(KTH_MAP_CONFIG),
}

#: One line per key, for docs and error messages.
WEAR_CONFIG_DOC: dict[str, str] = {
    "hardness_pa": "hardness H of the softer material (Pa), > 0",
    "wheel_share": "share of the Archard volume on the wheel (-), in [0, 1]; the rail gets 1 - wheel_share",
    "mu": "friction coefficient for FASTSIM (-), > 0",
    "G_pa": "shear modulus for FASTSIM (Pa), > 0",
    "nu": "Poisson ratio for the Kalker coefficients (-), in [0, 0.5)",
    "nx": "FASTSIM cells per strip in the rolling direction (integer >= 2)",
    "ny": "FASTSIM strips across the patch (integer >= 2)",
    "bound": "FASTSIM traction bound: 'parabolic' or 'elliptic'",
    "grid_step_m": "spacing of the wheel and rail lateral grids (m), in (0, 0.01]",
    "rail_grid_min_m": "lower end of the rail lateral grid (m, rail profile coordinates)",
    "rail_grid_max_m": "upper end of the rail lateral grid (m), > rail_grid_min_m",
    "global_slip": "sliding speed of the global strategy: 'creepage' or 'creepage_and_spin'",
    "map": "wear map {name, zones: [{name, k, v_m_s, p_over_h}]} with intervals like '[0.2, 0.7)'",
}

_GLOBAL_SLIP = ("creepage", "creepage_and_spin")
_BOUNDS = ("parabolic", "elliptic")


class WearConfig:
    """A validated wear configuration: the merged dict (``as_dict``) plus the built ``wear_map``."""

    def __init__(self, values: dict[str, Any], wear_map: WearMap) -> None:
        self._values = values
        self.wear_map = wear_map

    def __getitem__(self, key: str) -> Any:
        return self._values[key]

    def as_dict(self) -> dict[str, Any]:
        return copy.deepcopy(self._values)

    def __repr__(self) -> str:
        return f"WearConfig({self._values!r})"


def _number(values: Mapping[str, Any], key: str, lo: float, hi: float, lo_open: bool, hi_open: bool) -> float:
    x = values[key]
    if isinstance(x, bool) or not isinstance(x, int | float) or not math.isfinite(float(x)):
        hint = ""
        if isinstance(x, str):
            hint = " (YAML 1.1 reads 2.6e9 as text: write 2.6e+9 or 2.6e+09)"
        raise WearConfigError(f"wear.{key}: {x!r}; expected a finite number{hint}: {WEAR_CONFIG_DOC[key]}")
    x = float(x)
    bad_lo = x <= lo if lo_open else x < lo
    bad_hi = x >= hi if hi_open else x > hi
    if bad_lo or bad_hi:
        raise WearConfigError(f"wear.{key}: {x!r} is out of range; expected {WEAR_CONFIG_DOC[key]}")
    return x


def _integer(values: Mapping[str, Any], key: str, lo: int, hi: int) -> int:
    x = values[key]
    if isinstance(x, bool) or not isinstance(x, int) or not lo <= x <= hi:
        raise WearConfigError(f"wear.{key}: {x!r}; expected an integer in [{lo}, {hi}]: {WEAR_CONFIG_DOC[key]}")
    return int(x)


def _choice(values: Mapping[str, Any], key: str, choices: tuple[str, ...]) -> str:
    x = values[key]
    if x not in choices:
        raise WearConfigError(f"wear.{key}: {x!r}; expected one of {list(choices)}")
    return str(x)


def wear_config(user: Mapping[str, Any] | WearConfig | None = None) -> WearConfig:
    """Merge ``user`` (the ``wear`` section, or None) over ``DEFAULT_WEAR_CONFIG`` and validate it.

    A user ``map`` replaces the default map as a whole. Unknown keys are rejected (typos must not pass
    silently). Raises ``WearConfigError`` naming the key, the value and the expectation.
    """
    if isinstance(user, WearConfig):
        return user
    if user is None:
        user = {}
    if not isinstance(user, Mapping):
        raise WearConfigError(f"wear: expected a mapping of settings, got {type(user).__name__}")
    unknown = sorted(set(user) - set(DEFAULT_WEAR_CONFIG))
    if unknown:
        raise WearConfigError(f"wear: unknown key(s) {unknown}; known keys are {sorted(DEFAULT_WEAR_CONFIG)}")
    values = copy.deepcopy(DEFAULT_WEAR_CONFIG)
    values.update(copy.deepcopy(dict(user)))
    out: dict[str, Any] = {
        "hardness_pa": _number(values, "hardness_pa", 0.0, math.inf, True, True),
        "wheel_share": _number(values, "wheel_share", 0.0, 1.0, False, False),
        "mu": _number(values, "mu", 0.0, 10.0, True, False),
        "G_pa": _number(values, "G_pa", 0.0, math.inf, True, True),
        "nu": _number(values, "nu", 0.0, 0.5, False, True),
        "nx": _integer(values, "nx", 2, 400),
        "ny": _integer(values, "ny", 2, 400),
        "bound": _choice(values, "bound", _BOUNDS),
        "grid_step_m": _number(values, "grid_step_m", 0.0, 0.01, True, False),
        "rail_grid_min_m": _number(values, "rail_grid_min_m", -1.0, 1.0, False, False),
        "rail_grid_max_m": _number(values, "rail_grid_max_m", -1.0, 1.0, False, False),
        "global_slip": _choice(values, "global_slip", _GLOBAL_SLIP),
        "map": values["map"],
    }
    if out["rail_grid_max_m"] <= out["rail_grid_min_m"] + out["grid_step_m"]:
        raise WearConfigError(
            f"wear.rail_grid_max_m: {out['rail_grid_max_m']!r} must exceed wear.rail_grid_min_m "
            f"({out['rail_grid_min_m']!r}) by more than one grid step"
        )
    try:
        wear_map = wear_map_from_config(out["map"], "wear.map")
    except WearMapError as exc:
        raise WearConfigError(str(exc)) from None
    out["map"] = wear_map.to_config()
    return WearConfig(out, wear_map)
