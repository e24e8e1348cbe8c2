"""The contact time series: the file format between the vehicle dynamics and the wear (DESIGN.md section 3).

One row per time sample, wheelset, side and contact patch. The columns, their SI units and their meaning are
``CONTACT_COLUMNS``; ``docs/contacts_format.md`` is the user-facing description (also for importing the
results of another multibody code, e.g. a SIMPACK export). Everything inside wearlib is SI.

Files:

* Parquet (``.parquet``, ``.pq``): the columns in SI; wearlib writes the units into the file's schema metadata
  (key ``wearlib.units``) and checks them on read. A Parquet file without that metadata is taken as SI.
* CSV (``.csv``): comment lines starting with ``#`` first, one of which is the **units header**
  ``# units: t=s, s=m, dt=s, V=m/s, ...`` naming the unit of every required column, then a row of column
  names, then the data. Units other than SI are accepted only from the explicit table ``ACCEPTED_UNITS``
  (mm, km, km/h, kN, MPa, deg, ...) and converted to SI on read; anything else is rejected.

Validation (``validate_contacts``) runs before any work and names the source, the column, the first
offending row and what was expected. Extra columns are allowed and kept (after the required ones).
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Mapping
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from wearlib._io import atomic_output

__all__ = [
    "ACCEPTED_UNITS",
    "CONTACT_COLUMNS",
    "COLUMN_DESCRIPTIONS",
    "ContactsError",
    "INT_COLUMNS",
    "SIDES",
    "read_contacts",
    "units_header",
    "validate_contacts",
    "write_contacts",
]


class ContactsError(ValueError):
    """A contact time series (file or DataFrame) does not follow the schema."""


#: Required columns in their canonical order, name -> SI unit ("-" = dimensionless).
CONTACT_COLUMNS: dict[str, str] = {
    "t": "s",
    "s": "m",
    "dt": "s",
    "V": "m/s",
    "wheelset": "-",
    "side": "-",
    "patch": "-",
    "y_wheel": "m",
    "y_rail": "m",
    "delta": "rad",
    "r": "m",
    "N": "N",
    "a": "m",
    "b": "m",
    "p0": "Pa",
    "xi": "-",
    "eta": "-",
    "phi": "1/m",
    "Fx": "N",
    "Fy": "N",
    "Mz": "N m",
}

#: One-line meaning of each column (used by the docs and by error messages).
COLUMN_DESCRIPTIONS: dict[str, str] = {
    "t": "time of the sample",
    "s": "position along the track",
    "dt": "time weight of the sample (its share of the mission time)",
    "V": "running (rolling) speed",
    "wheelset": "wheelset number, 1 = the leading one, counted from the front",
    "side": "'left' or 'right' in the running direction",
    "patch": "contact patch number on that wheel, 0, 1, ...",
    "y_wheel": "contact point on the wheel profile (profile coordinates)",
    "y_rail": "contact point on the rail profile (profile coordinates)",
    "delta": "contact angle",
    "r": "rolling radius at the contact point",
    "N": "normal force",
    "a": "contact ellipse semi-axis in the rolling direction",
    "b": "contact ellipse semi-axis across the rolling direction",
    "p0": "maximum Hertz pressure",
    "xi": "longitudinal creepage",
    "eta": "lateral creepage",
    "phi": "spin creepage",
    "Fx": "longitudinal creep force on the wheel",
    "Fy": "lateral creep force on the wheel",
    "Mz": "spin creep moment on the wheel",
}

#: Integer columns; "side" is text; every other required column is float64.
INT_COLUMNS: tuple[str, ...] = ("wheelset", "patch")
SIDES: tuple[str, ...] = ("left", "right")

_LENGTH = {"m": 1.0, "mm": 1e-3}
#: Units accepted per column and their factor to SI (value_SI = value * factor). Unit strings are compared
#: after removing blanks and multiplication signs ("N m", "N*m", "N.m" and "Nm" are the same).
ACCEPTED_UNITS: dict[str, dict[str, float]] = {
    "t": {"s": 1.0, "ms": 1e-3},
    "s": {"m": 1.0, "mm": 1e-3, "km": 1e3},
    "dt": {"s": 1.0, "ms": 1e-3},
    "V": {"m/s": 1.0, "km/h": 1.0 / 3.6},
    "wheelset": {"-": 1.0, "1": 1.0},
    "side": {"-": 1.0},
    "patch": {"-": 1.0, "1": 1.0},
    "y_wheel": dict(_LENGTH),
    "y_rail": dict(_LENGTH),
    "delta": {"rad": 1.0, "mrad": 1e-3, "deg": math.pi / 180.0},
    "r": dict(_LENGTH),
    "N": {"N": 1.0, "kN": 1e3},
    "a": dict(_LENGTH),
    "b": dict(_LENGTH),
    "p0": {"Pa": 1.0, "kPa": 1e3, "MPa": 1e6, "N/mm^2": 1e6, "N/mm2": 1e6, "GPa": 1e9},
    "xi": {"-": 1.0, "1": 1.0},
    "eta": {"-": 1.0, "1": 1.0},
    "phi": {"1/m": 1.0, "rad/m": 1.0, "1/mm": 1e3, "rad/mm": 1e3},
    "Fx": {"N": 1.0, "kN": 1e3},
    "Fy": {"N": 1.0, "kN": 1e3},
    "Mz": {"Nm": 1.0, "kNm": 1e3, "Nmm": 1e-3},
}

_UNITS_PREFIX = "# units:"
_PARQUET_UNITS_KEY = b"wearlib.units"
_PARQUET_SUFFIXES = (".parquet", ".pq")
_CSV_SUFFIXES = (".csv",)


def _compact_unit(unit: str) -> str:
    """Canonical spelling of a unit string for comparison: no blanks or multiplication signs."""
    u = unit.strip()
    for ch in (" ", "*", "\u00b7", "\u22c5"):
        u = u.replace(ch, "")
    return u.replace("N.m", "Nm").replace("N.mm", "Nmm").replace("kN.m", "kNm")


def _unit_factor(column: str, unit: str, source: str) -> float:
    """Factor to SI for ``unit`` of ``column``; ContactsError naming what is accepted otherwise."""
    accepted = ACCEPTED_UNITS[column]
    factor = accepted.get(_compact_unit(unit))
    if factor is None:
        choices = ", ".join(repr(u) for u in accepted)
        raise ContactsError(
            f"{source}: column '{column}' has unit {unit!r} in the units header; expected "
            f"{CONTACT_COLUMNS[column]!r} (SI) or one of {choices}"
        )
    return factor


def units_header(extra_units: Mapping[str, str] | None = None) -> str:
    """The CSV units line for the SI columns (plus ``extra_units``), e.g. ``# units: t=s, s=m, ...``."""
    units = dict(CONTACT_COLUMNS)
    units.update(extra_units or {})
    return _UNITS_PREFIX + " " + ", ".join(f"{k}={v}" for k, v in units.items())


def _row_label(row: int, line_offset: int | None) -> str:
    if line_offset is None:
        return f"row {row}"
    return f"row {row} (line {row + line_offset} of the file)"


def _first(mask: np.ndarray) -> int:
    return int(np.flatnonzero(mask)[0])


def _as_float(series: pd.Series, name: str, source: str, line_offset: int | None) -> np.ndarray:
    """The column as float64; ContactsError at the first value that is not a number."""
    if pd.api.types.is_bool_dtype(series.dtype):
        raise ContactsError(f"{source}: column '{name}' is boolean; expected numbers in {CONTACT_COLUMNS[name]}")
    if pd.api.types.is_numeric_dtype(series.dtype):
        return series.to_numpy(dtype=np.float64, na_value=np.nan)
    converted = pd.to_numeric(series, errors="coerce")
    bad = converted.isna().to_numpy() & series.notna().to_numpy()
    if bad.any():
        i = _first(bad)
        raise ContactsError(
            f"{source}: column '{name}' {_row_label(i, line_offset)}: {series.iloc[i]!r} is not a number; "
            f"expected a number in {CONTACT_COLUMNS[name]} ({COLUMN_DESCRIPTIONS[name]})"
        )
    return converted.to_numpy(dtype=np.float64, na_value=np.nan)


# Physical range checks: column -> (predicate on float array giving the *valid* mask, expectation text).
_RANGES: dict[str, tuple] = {
    "dt": (lambda x: x >= 0.0, "dt >= 0"),
    "V": (lambda x: x >= 0.0, "V >= 0"),
    "r": (lambda x: x > 0.0, "r > 0"),
    "N": (lambda x: x >= 0.0, "N >= 0"),
    "a": (lambda x: x > 0.0, "a > 0"),
    "b": (lambda x: x > 0.0, "b > 0"),
    "p0": (lambda x: x >= 0.0, "p0 >= 0"),
    "delta": (lambda x: np.abs(x) <= 0.5 * math.pi, "|delta| <= pi/2 rad (a contact angle in radians)"),
}


def _validate(df: pd.DataFrame, source: str, line_offset: int | None = None) -> pd.DataFrame:
    if not isinstance(df, pd.DataFrame):
        raise ContactsError(f"{source}: expected a pandas DataFrame of contacts, got {type(df).__name__}")
    missing = [c for c in CONTACT_COLUMNS if c not in df.columns]
    if missing:
        raise ContactsError(
            f"{source}: missing column(s) {', '.join(repr(c) for c in missing)}; "
            f"a contact time series needs the columns {', '.join(CONTACT_COLUMNS)}"
        )
    duplicated = df.columns[df.columns.duplicated()].tolist()
    if duplicated:
        raise ContactsError(f"{source}: duplicated column(s) {duplicated}; each column must appear once")
    if len(df) == 0:
        raise ContactsError(f"{source}: no data rows; expected at least one contact sample")

    out: dict[str, object] = {}
    for name in CONTACT_COLUMNS:
        col = df[name].reset_index(drop=True)
        if name == "side":
            values = col.astype("object")
            if pd.api.types.infer_dtype(values, skipna=False) != "string":  # numbers, NaN: not a side
                is_text = values.map(lambda v: isinstance(v, str)).to_numpy(dtype=bool)
                values = values.where(is_text, "")
            text = values.astype("str").str.strip().str.lower()
            ok = text.isin(SIDES).to_numpy()
            if not ok.all():
                i = _first(~ok)
                raise ContactsError(
                    f"{source}: column 'side' {_row_label(i, line_offset)}: {col.iloc[i]!r}; "
                    f"expected 'left' or 'right' (in the running direction)"
                )
            out[name] = text.astype("str")
            continue
        x = _as_float(col, name, source, line_offset)
        finite = np.isfinite(x)
        if not finite.all():
            i = _first(~finite)
            raise ContactsError(
                f"{source}: column '{name}' {_row_label(i, line_offset)}: {float(x[i])!r} is not finite; "
                f"expected a finite number in {CONTACT_COLUMNS[name]} ({COLUMN_DESCRIPTIONS[name]})"
            )
        if name in INT_COLUMNS:
            whole = x == np.round(x)
            if not whole.all():
                i = _first(~whole)
                raise ContactsError(
                    f"{source}: column '{name}' {_row_label(i, line_offset)}: {float(x[i])!r} is not a whole number; "
                    f"expected an integer ({COLUMN_DESCRIPTIONS[name]})"
                )
            lowest = 1 if name == "wheelset" else 0
            ok = x >= lowest
            if not ok.all():
                i = _first(~ok)
                raise ContactsError(
                    f"{source}: column '{name}' {_row_label(i, line_offset)}: {int(x[i])}; "
                    f"expected {name} >= {lowest} ({COLUMN_DESCRIPTIONS[name]})"
                )
            out[name] = x.astype(np.int64)
            continue
        if name in _RANGES:
            valid, expected = _RANGES[name]
            ok = valid(x)
            if not ok.all():
                i = _first(~ok)
                raise ContactsError(
                    f"{source}: column '{name}' {_row_label(i, line_offset)}: {float(x[i])!r} {CONTACT_COLUMNS[name]}; "
                    f"expected {expected} ({COLUMN_DESCRIPTIONS[name]})"
                )
        out[name] = x
    result = pd.DataFrame(out)
    for name in df.columns:
        if name not in CONTACT_COLUMNS:
            result[name] = df[name].reset_index(drop=True)
    return result


def validate_contacts(df: pd.DataFrame, source: str = "contacts") -> pd.DataFrame:
    """Check a contact time series against the schema and return it in canonical form.

    Canonical form: the required columns first in ``CONTACT_COLUMNS`` order (float64; ``wheelset`` and
    ``patch`` int64; ``side`` text "left"/"right"), then any extra columns unchanged, on a fresh RangeIndex.
    Raises ``ContactsError`` naming ``source``, the column, the first offending row and the expected value
    for: a missing column, no rows, text in a number column, a non-finite value, N < 0, a <= 0, b <= 0,
    r <= 0, dt < 0, V < 0, p0 < 0, |delta| > pi/2, a side other than left/right, wheelset < 1, patch < 0 or
    a non-integer wheelset/patch. The input is not modified.
    """
    return _validate(df, source)


def _suffix_kind(path: Path) -> str:
    suffix = path.suffix.lower()
    if suffix in _PARQUET_SUFFIXES:
        return "parquet"
    if suffix in _CSV_SUFFIXES:
        return "csv"
    raise ContactsError(
        f"{path}: unknown contact file type {path.suffix!r}; expected .parquet (or .pq) or .csv"
    )


def _parse_units_line(line: str, source: str) -> dict[str, str]:
    body = line[len(_UNITS_PREFIX):].strip()
    units: dict[str, str] = {}
    for item in body.split(","):
        item = item.strip()
        if not item:
            continue
        if "=" not in item:
            raise ContactsError(
                f"{source}: units header entry {item!r} is not of the form column=unit; "
                f"expected e.g. {units_header()!r}"
            )
        key, unit = (part.strip() for part in item.split("=", 1))
        if key in units:
            raise ContactsError(f"{source}: units header names column {key!r} twice")
        units[key] = unit
    return units


def _unit_factors(units: Mapping[str, str], source: str) -> dict[str, float]:
    """Factor to SI of every required column; ContactsError if a unit is missing or not accepted."""
    lacking = [c for c in CONTACT_COLUMNS if c not in units]
    if lacking:
        raise ContactsError(
            f"{source}: the units header gives no unit for column(s) {', '.join(repr(c) for c in lacking)}; "
            f"expected a unit for every required column, e.g. {units_header()!r}"
        )
    return {c: _unit_factor(c, units[c], source) for c in CONTACT_COLUMNS}


def _apply_units(df: pd.DataFrame, units: Mapping[str, str], source: str) -> pd.DataFrame:
    """Convert the required columns from ``units`` to SI (explicit factors only)."""
    factors = _unit_factors(units, source)
    converted = {c: f for c, f in factors.items() if f != 1.0}
    if not converted:
        return df
    df = df.copy()
    for column, factor in converted.items():
        df[column] = df[column] * factor
    return df


def _read_csv(path: Path) -> pd.DataFrame:
    source = str(path)
    comments: list[str] = []
    with path.open("r", encoding="utf-8-sig") as handle:
        for line in handle:
            if line.startswith("#"):
                comments.append(line.rstrip("\r\n"))
                continue
            break
    if path.stat().st_size == 0:
        raise ContactsError(f"{source}: the file is empty; expected a units header, a column header and data")
    unit_lines = [c for c in comments if c.lower().startswith(_UNITS_PREFIX)]
    if not unit_lines:
        raise ContactsError(
            f"{source}: no units header; expected a comment line before the column names such as "
            f"{units_header()!r}"
        )
    if len(unit_lines) > 1:
        raise ContactsError(f"{source}: {len(unit_lines)} units header lines; expected exactly one")
    units = _parse_units_line(unit_lines[0], source)
    try:
        raw = pd.read_csv(path, skiprows=len(comments), skipinitialspace=True, encoding="utf-8-sig")
    except pd.errors.EmptyDataError:
        raise ContactsError(
            f"{source}: no column header after the comment lines; expected {', '.join(CONTACT_COLUMNS)}"
        ) from None
    except (pd.errors.ParserError, UnicodeDecodeError) as exc:
        raise ContactsError(f"{source}: not a readable CSV table ({exc})") from None
    raw.columns = [str(c).strip() for c in raw.columns]
    unknown = [k for k in units if k not in raw.columns]
    if unknown:
        raise ContactsError(
            f"{source}: the units header names column(s) {', '.join(repr(k) for k in unknown)} "
            f"that the table does not have"
        )
    # Data row i sits on file line i + (comment lines) + 2 (1-based, after the column-name line).
    line_offset = len(comments) + 2
    missing = [c for c in CONTACT_COLUMNS if c not in raw.columns]
    if missing:
        _validate(raw, source, line_offset)  # raises the missing-column error
    # Types and finiteness first (so that text is reported as text), then units, then ranges in SI.
    typed = raw.copy()
    for name in CONTACT_COLUMNS:
        if name != "side":
            typed[name] = _as_float(raw[name], name, source, line_offset)
    typed = _apply_units(typed, units, source)
    return _validate(typed, source, line_offset)


def _read_parquet(path: Path) -> pd.DataFrame:
    source = str(path)
    if path.stat().st_size == 0:
        raise ContactsError(f"{source}: the file is empty; expected a Parquet table of contacts")
    try:
        table = pq.read_table(path)
    except (pa.ArrowException, OSError) as exc:
        raise ContactsError(f"{source}: not a readable Parquet file ({exc})") from None
    df = table.to_pandas()
    metadata = table.schema.metadata or {}
    if _PARQUET_UNITS_KEY in metadata:
        try:
            units = json.loads(metadata[_PARQUET_UNITS_KEY].decode("utf-8"))
        except (UnicodeDecodeError, json.JSONDecodeError):
            raise ContactsError(f"{source}: unreadable '{_PARQUET_UNITS_KEY.decode()}' metadata") from None
        if not isinstance(units, dict):
            raise ContactsError(f"{source}: '{_PARQUET_UNITS_KEY.decode()}' metadata is not a column -> unit map")
        missing = [c for c in CONTACT_COLUMNS if c not in df.columns]
        if missing:
            _validate(df, source)
        if all(f == 1.0 for f in _unit_factors(units, source).values()):
            return _validate(df, source)
        typed = df.copy()
        for name in CONTACT_COLUMNS:
            if name != "side":
                typed[name] = _as_float(df[name], name, source, None)
        df = _apply_units(typed, units, source)
    return _validate(df, source)


def read_contacts(path: str | os.PathLike[str]) -> pd.DataFrame:
    """Read and validate a contact time series (Parquet, or CSV with a units header); SI DataFrame out."""
    path = Path(path)
    kind = _suffix_kind(path)
    if not path.is_file():
        raise ContactsError(f"{path}: contact file not found")
    return _read_csv(path) if kind == "csv" else _read_parquet(path)


def write_contacts(
    df: pd.DataFrame, path: str | os.PathLike[str], *, extra_units: Mapping[str, str] | None = None
) -> Path:
    """Validate ``df`` and write it atomically to ``path`` (Parquet or CSV by suffix), SI units.

    ``extra_units`` optionally names the units of extra columns (recorded in the header/metadata only).
    Reading the file back with ``read_contacts`` returns exactly the validated frame (bit-identical floats).
    """
    path = Path(path)
    kind = _suffix_kind(path)
    clean = _validate(df, f"write_contacts({path})")
    extras = dict(extra_units or {})
    unknown = [k for k in extras if k not in clean.columns or k in CONTACT_COLUMNS]
    if unknown:
        raise ContactsError(f"write_contacts({path}): extra_units names {unknown}, which are not extra columns")
    units = dict(CONTACT_COLUMNS)
    units.update(extras)
    with atomic_output(path) as tmp:
        if kind == "parquet":
            table = pa.Table.from_pandas(clean, preserve_index=False)
            metadata = dict(table.schema.metadata or {})
            metadata[_PARQUET_UNITS_KEY] = json.dumps(units).encode("utf-8")
            pq.write_table(table.replace_schema_metadata(metadata), tmp)
        else:
            with tmp.open("w", encoding="utf-8", newline="") as handle:
                handle.write("# wearlib contact time series (docs/contacts_format.md)\n")
                handle.write(units_header(extras) + "\n")
                clean.to_csv(handle, index=False, lineterminator="\n")
    return path
