"""Writers of a simulation's outputs: contacts.parquet (through wearlib.contacts) and states.parquet (atomic)."""

from __future__ import annotations

import os

import pyarrow as pa

from wearlib._io import atomic_output
from wearlib.contacts import write_contacts, write_parquet_table

__all__ = ["decimate_states", "write_simulation", "write_states"]


def decimate_states(result, every: int):
    """``result`` with its states thinned to every ``every``-th sample (the first one kept; 1: unchanged).

    The kept rows are the simulation's exact samples, not filtered: the states are a record of the run, and at
    the default 100 Hz output every 2nd sample (50 Hz) still resolves the 20 Hz force band of EN 14363. The
    contacts, the wear's input, are never thinned.
    """
    every = int(every)
    if every < 1:
        raise ValueError(f"states decimation = {every!r}: expected an integer >= 1")
    if every == 1:
        return result
    states = result.states.iloc[::every].reset_index(drop=True)
    info = dict(result.info, states_decimation=every)
    return type(result)(contacts=result.contacts, states=states, info=info)


def write_states(states, path: str | os.PathLike[str], precision: str = "float64") -> None:
    """Write the body states DataFrame to Parquet atomically (SI columns; see wearlib.vehicle.simulate);
    ``precision`` as in wearlib.contacts.write_contacts (``t`` and ``s`` always in double precision)."""
    table = pa.Table.from_pandas(states, preserve_index=False)
    with atomic_output(path) as tmp:
        write_parquet_table(table, tmp, precision, keep=("t", "s"))


def write_simulation(result, contacts_path: str | os.PathLike[str], states_path: str | os.PathLike[str], *,
                     precision: str = "float64") -> None:
    """Write ``result.contacts`` (wearlib.contacts.write_contacts, validated) and ``result.states``, floats
    stored with ``precision`` ("float64" or "float32", the campaign's simulation.output_precision)."""
    write_contacts(result.contacts, contacts_path, precision=precision)
    write_states(result.states, states_path, precision)
