"""Wear: Archard's law with a wear map (default the seed paper's Table 1), global and local strategies.

Entry point: ``compute_wear(contacts, strategy, wheel_profile, config=None) -> WearResult``; outputs with
``write_wear`` / ``read_wear``; the paper's experiment in ``wearlib.wear.compare``. See docs/wear.md.
"""

from wearlib.wear.archard import LOCAL_FLEXIBILITY, STRATEGIES, WearError, WearResult, compute_wear, wheel_name
from wearlib.wear.config import DEFAULT_WEAR_CONFIG, WearConfig, WearConfigError, wear_config
from wearlib.wear.io import read_wear, write_wear
from wearlib.wear.maps import WearMap, WearMapError, kth_map, wear_map_from_config

__all__ = [
    "DEFAULT_WEAR_CONFIG",
    "LOCAL_FLEXIBILITY",
    "STRATEGIES",
    "WearConfig",
    "WearConfigError",
    "WearError",
    "WearMap",
    "WearMapError",
    "WearResult",
    "compute_wear",
    "kth_map",
    "read_wear",
    "wear_config",
    "wear_map_from_config",
    "wheel_name",
    "write_wear",
]
