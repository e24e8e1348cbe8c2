"""Writers of a simulation's outputs: contacts.parquet (through wearlib.contacts) and states.parquet (atomic)."""

from __future__ import annotations

import os

import pyarrow as pa
import pyarrow.parquet as pq

from wearlib._io import atomic_output
from wearlib.contacts import write_contacts

__all__ = ["write_simulation", "write_states"]


def write_states(states, path: str | os.PathLike[str]) -> None:
    """Write the body states DataFrame to Parquet atomically (SI columns; see wearlib.vehicle.simulate)."""
    table = pa.Table.from_pandas(states, preserve_index=False)
    with atomic_output(path) as tmp:
        pq.write_table(table, tmp)


def write_simulation(result, contacts_path: str | os.PathLike[str], states_path: str | os.PathLike[str]) -> None:
    """Write ``result.contacts`` (wearlib.contacts.write_contacts, validated) and ``result.states``."""
    write_contacts(result.contacts, contacts_path)
    write_states(result.states, states_path)
