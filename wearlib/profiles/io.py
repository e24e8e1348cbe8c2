"""Profile files: wearlib CSV (``y_mm,z_mm``) and SIMPACK ``.prw`` (wheel) / ``.prr`` (rail).

Every read parses the whole file, applies the file's options, validates (``validate_points``) and only then
builds the ``Profile``: an error (``ProfileError``) names the file, the line and what was expected, and no
half-read profile is ever returned. Writers are atomic (``wearlib._io.atomic_output``) and deterministic.

CSV (docs/profiles.md)::

    # wearlib profile kind=wheel convention=EN13715 units=mm name=S1002
    y_mm,z_mm
    -70,9.519259302
    ...

SIMPACK: the header block (``type`` 1 = wheel, 0 = rail), the spline block with its processing options and
the point block (``y z [weight]`` per line; lines starting with ``!`` are comments, also inside the point
block). The options are applied in the order of the step numbers SIMPACK prints beside them:
1 ``point.dist.min``, 2 ``shift.y``/``shift.z``, 3 ``rotate`` (only 0 is supported), 4 ``bound.*`` (active when
min < max), 5 ``mirror.y``/``mirror.z``, 6 ``inversion`` (reverse the point order), 7 ``units.len.f``
(file value = metres x factor). After processing, SIMPACK wheel points run from the field side to the flange
back (y decreasing) and rail points with y increasing; a file that does not is refused.
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass, field
from decimal import Decimal, InvalidOperation
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from wearlib import __version__
from wearlib._io import atomic_output
from wearlib.profiles.errors import ProfileError
from wearlib.profiles.profile import KINDS, Profile, validate_points

CONVENTIONS = {"wheel": "EN13715", "rail": "head-centre-z-down"}
CSV_COLUMNS = "y_mm,z_mm"
SIMPACK_TYPE = {"rail": 0, "wheel": 1}
SIMPACK_EXT = {".prw": "wheel", ".prr": "rail"}
MM_PER_M = 1000.0
_INCL_TAG = re.compile(r"wearlib inclination=([-+0-9.eE]+)")


# ---------------------------------------------------------------------------------------------- helpers
def _mm_texts(values_m: NDArray[np.float64]) -> list[str]:
    """Millimetre texts that read back (``_to_metres``) exactly as the given metre values.

    The shortest decimal that rounds to the float (``repr``) shifted by three decimal places: decimal
    scaling by 1000 is exact, so a wearlib file round-trips bit for bit.
    """
    out = []
    for v in np.asarray(values_m, dtype=float):
        d = Decimal(repr(float(v))).scaleb(3).normalize()
        t = format(d, "f")
        out.append("0" if t in ("-0", "0") else t)
    return out


def _fmt_csv(x: float) -> str:
    """Shortest text that reads back as the same float."""
    s = repr(float(x))
    return s[:-2] if s.endswith(".0") else s


def _decimal(text: str, source: str, line: int, what: str) -> Decimal:
    try:
        return Decimal(text)
    except InvalidOperation:
        raise ProfileError(source, f"line {line}", f"{what}: {text!r} is not a number") from None


def _number(text: str, source: str, line: int, what: str) -> float:
    return float(_decimal(text, source, line, what))


def _to_metres(values: list[Decimal] | NDArray[np.object_], factor: Decimal) -> NDArray[np.float64]:
    """Decimal file values divided by the units factor, each correctly rounded to float."""
    return np.array([float(v / factor) for v in values], dtype=float)


def _detect_format(path: Path) -> str:
    ext = path.suffix.lower()
    if ext == ".csv":
        return "csv"
    if ext in SIMPACK_EXT:
        return "simpack"
    raise ProfileError(str(path), "", f"unknown profile file type {ext!r}; expected .csv, .prw (wheel) or .prr (rail)")


def _read_text(path: Path) -> str:
    if not path.is_file():
        raise ProfileError(str(path), "", "no such file")
    raw = path.read_bytes()
    nul = raw.find(b"\x00")
    if nul >= 0:
        raise ProfileError(str(path), "", f"not a text file (NUL byte at offset {nul})")
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError:
        text = raw.decode("latin-1")  # SIMPACK files from Windows tools often carry Latin-1 comments
    if not text.strip():
        raise ProfileError(str(path), "", "the file is empty; expected a profile")
    return text


def _check_kind(source: str, found: str, wanted: str | None) -> str:
    if wanted is not None and wanted not in KINDS:
        raise ProfileError(source, "", f"kind must be 'wheel' or 'rail', got {wanted!r}")
    if wanted is not None and found != wanted:
        raise ProfileError(source, "", f"the file holds a {found} profile; expected a {wanted} profile")
    return found


def _resolve_inclination(source: str, kind: str, in_file: float | None, given: float | None) -> float:
    if given is not None and in_file is not None and float(given) != in_file:
        raise ProfileError(
            source, "", f"inclination = {given!r} given, but the file states inclination = {in_file!r}"
        )
    incl = float(given if given is not None else (in_file if in_file is not None else 0.0))
    if kind == "wheel" and incl != 0.0:
        raise ProfileError(source, "", f"inclination = {incl:g} for a wheel profile; only rails are inclined")
    return incl


# ---------------------------------------------------------------------------------------------- CSV
def _read_csv(path: Path, kind: str | None, inclination: float | None, name: str | None) -> Profile:
    source = str(path)
    lines = _read_text(path).splitlines()
    meta: dict[str, str] = {}
    first = lines[0].strip()
    start = 0
    if first.startswith("#"):
        body = first.lstrip("#").strip()
        if not body.startswith("wearlib profile"):
            raise ProfileError(
                source, "line 1", f"{first!r}: expected the header '# wearlib profile kind=... convention=...'"
            )
        for item in body[len("wearlib profile"):].split():
            if "=" not in item:
                raise ProfileError(source, "line 1", f"header item {item!r}: expected key=value")
            key, value = item.split("=", 1)
            meta[key] = value
        start = 1
        if "kind" not in meta:
            raise ProfileError(source, "line 1", "the header names no kind= (wheel or rail)")
        found = meta["kind"]
        if found not in KINDS:
            raise ProfileError(source, "line 1", f"kind={found!r}; expected wheel or rail")
        conv = meta.get("convention")
        if conv != CONVENTIONS[found]:
            raise ProfileError(
                source, "line 1",
                f"convention={conv!r}; a wearlib {found} profile has convention={CONVENTIONS[found]}",
            )
        if meta.get("units", "mm") != "mm":
            raise ProfileError(source, "line 1", f"units={meta['units']!r}; expected units=mm")
        kind_found = _check_kind(source, found, kind)
    else:
        if kind is None:
            raise ProfileError(
                source, "line 1",
                "no '# wearlib profile kind=... convention=...' header; give kind='wheel' or 'rail' to read a "
                "bare y_mm,z_mm file in wearlib's convention",
            )
        kind_found = _check_kind(source, kind, kind)
    in_file = None
    if "inclination" in meta:
        in_file = _number(meta["inclination"], source, 1, "inclination")
    incl = _resolve_inclination(source, kind_found, in_file, inclination)
    # column line, skipping comment lines
    i = start
    while i < len(lines) and (not lines[i].strip() or lines[i].lstrip().startswith("#")):
        i += 1
    if i >= len(lines):
        raise ProfileError(source, "", f"header only: no '{CSV_COLUMNS}' column line and no points")
    cols = lines[i].strip().replace(" ", "")
    if cols != CSV_COLUMNS:
        raise ProfileError(source, f"line {i + 1}", f"columns {lines[i].strip()!r}; expected '{CSV_COLUMNS}'")
    ys: list[Decimal] = []
    zs: list[Decimal] = []
    nums: list[int] = []
    for j in range(i + 1, len(lines)):
        s = lines[j].strip()
        if not s or s.startswith("#"):
            continue
        parts = s.split(",")
        if len(parts) != 2:
            raise ProfileError(source, f"line {j + 1}", f"{s!r}: expected two values y_mm,z_mm")
        ys.append(_decimal(parts[0].strip(), source, j + 1, "y_mm"))
        zs.append(_decimal(parts[1].strip(), source, j + 1, "z_mm"))
        nums.append(j + 1)
    if not ys:
        raise ProfileError(source, "", "header only: the file holds no points")
    y = _to_metres(ys, Decimal(1000))
    z = _to_metres(zs, Decimal(1000))
    validate_points(y, z, kind_found, source, lines=nums, hint="CSV values are in mm")
    label = name if name is not None else meta.get("name", path.stem)
    return Profile(y, z, kind_found, label, incl)


def _write_csv(profile: Profile, path: Path) -> None:
    head = f"# wearlib profile kind={profile.kind} convention={CONVENTIONS[profile.kind]} units=mm"
    if profile.kind == "rail":
        head += f" inclination={_fmt_csv(profile.inclination)}"
    if profile.name and not any(c.isspace() for c in profile.name):
        head += f" name={profile.name}"
    rows = "\n".join(f"{a},{b}" for a, b in zip(_mm_texts(profile.y), _mm_texts(profile.z), strict=True))
    with atomic_output(path) as tmp:
        tmp.write_text(f"{head}\n{CSV_COLUMNS}\n{rows}\n", encoding="utf-8")


# ---------------------------------------------------------------------------------------------- SIMPACK
@dataclass
class SimpackFile:
    """The parsed content of a SIMPACK profile file (values as in the file, before processing)."""

    header: dict[str, str] = field(default_factory=dict)
    options: dict[str, str] = field(default_factory=dict)
    option_lines: dict[str, int] = field(default_factory=dict)
    points: NDArray[np.object_] = field(default_factory=lambda: np.zeros((0, 2), dtype=object))  # Decimal
    lines: NDArray[np.int64] = field(default_factory=lambda: np.zeros(0, dtype=np.int64))


def _strip_comment(s: str) -> str:
    """Remove a trailing '!' comment outside quotes."""
    out, quoted = [], False
    for ch in s:
        if ch == "'":
            quoted = not quoted
        if ch == "!" and not quoted:
            break
        out.append(ch)
    return "".join(out).strip()


def parse_simpack(path: Path) -> SimpackFile:
    """Parse a SIMPACK .prw/.prr file into header, options and raw points (no processing)."""
    source = str(path)
    text = _read_text(path)
    res = SimpackFile()
    state = "top"  # top -> header -> top -> spline -> points -> spline -> done
    seen_points = False
    pts: list[tuple[Decimal, Decimal]] = []
    nums: list[int] = []
    for k, raw in enumerate(text.splitlines(), start=1):
        s = raw.strip()
        if not s:
            continue
        if state == "points":
            if s.startswith("!"):
                continue  # comment, or a commented-out point such as '!7.0000000E+01 9.5E+00'
            if s == "point.end":
                state = "spline"
                continue
            parts = _strip_comment(s).split()
            if len(parts) not in (2, 3):
                raise ProfileError(source, f"line {k}", f"{s!r}: expected 'y z' or 'y z weight' in the point block")
            y = _decimal(parts[0], source, k, "y value")
            z = _decimal(parts[1], source, k, "z value")
            if len(parts) == 3:
                _number(parts[2], source, k, "weight")
            pts.append((y, z))
            nums.append(k)
            continue
        if s.startswith("!"):
            continue
        body = _strip_comment(s)
        if body == "header.begin" and state == "top":
            state = "header"
        elif body == "header.end" and state == "header":
            state = "top"
        elif body == "spline.begin" and state == "top":
            state = "spline"
        elif body == "point.begin" and state == "spline":
            if seen_points:
                raise ProfileError(source, f"line {k}", "a second point block; expected one")
            state, seen_points = "points", True
        elif body == "spline.end" and state == "spline":
            state = "done"
        elif "=" in body and state in ("header", "spline"):
            key, value = (t.strip() for t in body.split("=", 1))
            target = res.header if state == "header" else res.options
            target[key] = value
            if state == "spline":
                res.option_lines[key] = k
        else:
            raise ProfileError(
                source, f"line {k}", f"{s!r} unexpected here (in {state} section of a SIMPACK profile file)"
            )
    if state == "points":
        raise ProfileError(source, "", "truncated: the point block is not closed (no 'point.end')")
    if state in ("header", "spline") or (state == "top" and seen_points):
        raise ProfileError(source, "", f"truncated: the {state} block is not closed")
    if not seen_points:
        raise ProfileError(source, "", "header only: no point block ('point.begin' ... 'point.end')")
    if not pts:
        raise ProfileError(source, "", "header only: the point block holds no points")
    res.points = np.array(pts, dtype=object)
    res.lines = np.array(nums, dtype=np.int64)
    return res


def _option(f: SimpackFile, key: str, default: float, source: str) -> Decimal:
    if key not in f.options:
        return Decimal(default)
    text = f.options[key].strip().strip("'")
    value = _decimal(text, source, f.option_lines[key], key)
    if not value.is_finite():
        raise ProfileError(source, f"line {f.option_lines[key]}", f"{key} = {text}; expected a finite number")
    return value


def _flag(f: SimpackFile, key: str, source: str) -> bool:
    v = _option(f, key, 0.0, source)
    if v not in (0.0, 1.0):
        raise ProfileError(source, f"line {f.option_lines[key]}", f"{key} = {v:g}; expected 0 or 1")
    return v == 1.0


def _read_simpack(path: Path, kind: str | None, inclination: float | None, name: str | None) -> Profile:
    source = str(path)
    f = parse_simpack(path)
    ext_kind = SIMPACK_EXT[path.suffix.lower()]
    if "type" in f.header:
        t = f.header["type"].strip()
        if t not in ("0", "1"):
            raise ProfileError(source, "", f"header type = {t!r}; expected 0 (rail) or 1 (wheel)")
        file_kind = "wheel" if t == "1" else "rail"
        if file_kind != ext_kind:
            raise ProfileError(
                source, "",
                f"header type = {t} ({file_kind} profile) but the extension {path.suffix} is for a {ext_kind} "
                "profile; expected .prw for type 1, .prr for type 0",
            )
    kind_found = _check_kind(source, ext_kind, kind)
    pts = f.points.copy()
    nums = f.lines.copy()
    # 1: minimum point distance (file units)
    dmin = _option(f, "point.dist.min", 0.0, source)
    if dmin < 0:
        raise ProfileError(source, f"line {f.option_lines['point.dist.min']}", f"point.dist.min = {dmin:g}; expected >= 0")
    if dmin > 0 and len(pts) > 1:
        keep = [0]
        for i in range(1, len(pts)):
            if np.hypot(*(pts[i] - pts[keep[-1]]).astype(float)) >= float(dmin):
                keep.append(i)
        pts, nums = pts[keep], nums[keep]
    # 2: shift (file units)
    pts[:, 0] = pts[:, 0] + _option(f, "shift.y", 0.0, source)
    pts[:, 1] = pts[:, 1] + _option(f, "shift.z", 0.0, source)
    # 3: rotation about x: not supported (state the inclination of a canted rail instead)
    rot = _option(f, "rotate", 0.0, source)
    if rot != 0.0:
        raise ProfileError(
            source, f"line {f.option_lines['rotate']}",
            f"rotate = {rot:g} is not supported; expected 0 (for a rail stored inclined, read it with "
            "inclination=<slope>)",
        )
    # 4: boundaries, active where min < max
    for axis, col in (("y", 0), ("z", 1)):
        lo = _option(f, f"bound.{axis}.min", 1.0, source)
        hi = _option(f, f"bound.{axis}.max", 0.0, source)
        if lo < hi:
            m = (pts[:, col] >= lo) & (pts[:, col] <= hi)
            pts, nums = pts[m], nums[m]
    # 5: mirroring
    mirror_y = _flag(f, "mirror.y", source)
    mirror_z = _flag(f, "mirror.z", source)
    if mirror_y:
        pts[:, 0] = -pts[:, 0]
    if mirror_z:
        pts[:, 1] = -pts[:, 1]
    # 6: inversion of the point order
    inversion = _flag(f, "inversion", source)
    if inversion:
        pts, nums = pts[::-1], nums[::-1]
    # 7: length units: file value = metres x units.len.f
    factor = _option(f, "units.len.f", 1.0, source)
    if not factor > 0:
        where = f"line {f.option_lines['units.len.f']}" if "units.len.f" in f.option_lines else ""
        raise ProfileError(source, where, f"units.len.f = {factor}; expected a positive factor (1000 for mm)")
    y = _to_metres(pts[:, 0], factor)
    z = _to_metres(pts[:, 1], factor)
    hint = (
        f"file options: mirror.y = {int(mirror_y)}, mirror.z = {int(mirror_z)}, inversion = {int(inversion)}, "
        f"units.len.f = {float(factor):g}"
    )
    if kind_found == "wheel":
        y, z, nums = y[::-1], z[::-1], nums[::-1]  # SIMPACK lists wheels field side first; wearlib y increasing
    if len(y) >= 2 and np.all(np.diff(y) < 0):
        expect = (
            "wheel points from the field side to the flange back (y decreasing)"
            if kind_found == "wheel"
            else "rail points with y increasing"
        )
        raise ProfileError(
            source, "", f"points in reverse order after processing ({hint}); SIMPACK expects {expect}: set inversion"
        )
    validate_points(y, z, kind_found, source, lines=nums, hint=hint)
    in_file = None
    m = _INCL_TAG.search(f.options.get("comment", ""))
    if m:
        in_file = _number(m.group(1), source, f.option_lines.get("comment", 0), "wearlib inclination")
    incl = _resolve_inclination(source, kind_found, in_file, inclination)
    label = name if name is not None else path.stem
    return Profile(y, z, kind_found, label, incl)


_BANNER = "! *************************************************"


def _simpack_text(profile: Profile, filename: str) -> str:
    kind = profile.kind
    wheel = kind == "wheel"
    comment = f"{profile.name or kind} {kind} profile written by wearlib {__version__}"
    if not wheel:
        comment += f"; wearlib inclination={_fmt_csv(profile.inclination)}"
        if profile.inclination != 0.0:
            comment += " (stored points inclined)"
    comment = comment.replace("'", "")
    e = "{:+.15e}".format
    points = "\n".join(f"{a}\t{b}" for a, b in zip(_mm_texts(profile.y), _mm_texts(profile.z), strict=True))
    return f"""{_BANNER}
! ***        SIMPACK Rail-Wheel Profile         ***
{_BANNER}
! File Name      : {filename}
! Created by     : wearlib {__version__}

{_BANNER}
! ***               Header Data                 ***
{_BANNER}
  header.begin
    version       =  1                       ! Version flag
    type          =  {SIMPACK_TYPE[kind]}                       ! 0=rail profile, 1=wheel profile
  header.end

{_BANNER}
! ***    Processing Data and Profile Points     ***
{_BANNER}
  spline.begin
    approx.smooth  = {e(0.0)}   ! Approximation smoothing value
    file           = '{filename}'                      ! Original data file
    file.mtime     =  0                       ! Time of last modification in seconds since (00:00:00 1970-01-01 UTC)
    comment        = '{comment}'                      ! Comment
    type           =  0                       ! Original data file type
    point.dist.min = {e(0.0)}   ! 1: Minimum point distance... (in lengths unit)
    shift.y        = {e(0.0)}   ! 2: y shift of data ......... (in lengths unit)
    shift.z        = {e(0.0)}   ! 2: z shift of data ......... (in lengths unit)
    rotate         = {e(0.0)}   ! 3: Rotation angle about x .. (in angles unit)
    bound.y.min    = {e(1.0)}   ! 4: y boundary min .......... (in lengths unit)
    bound.y.max    = {e(0.0)}   ! 4: y boundary max .......... (in lengths unit)
    bound.z.min    = {e(1.0)}   ! 4: z boundary min .......... (in lengths unit)
    bound.z.max    = {e(0.0)}   ! 4: z boundary max .......... (in lengths unit)
    mirror.y       =  0                       ! 5: y mirror mode (0=no mirroring; 1=mirrored)
    mirror.z       =  0                       ! 5: z mirror mode (0=no mirroring; 1=mirrored)
    inversion      =  {int(wheel)}                       ! 6: Inversion of data order (0=no inversion; 1=inversion)
!   units.len      = 'mm'                      ! 7: Unit name for lengths
!   units.ang      = 'rad'                    ! 7: Unit name for angles
    units.len.f    = {e(MM_PER_M)}   ! 7: Unit factor for lengths (l[User] / l[m])
    units.ang.f    = {e(1.0)}   ! 7: Unit factor for angles (a[User] / a[rad])
    point.begin
    ! 
    ! y value (lengths unit)  z value (lengths unit)    weight (default=1.0)
    ! ----------------------  ----------------------  ----------------------
{points}
    point.end
  spline.end

{_BANNER}
! ***                 E n d                     ***
{_BANNER}
"""


def _write_simpack(profile: Profile, path: Path) -> None:
    ext_kind = SIMPACK_EXT[path.suffix.lower()]
    if profile.kind != ext_kind:
        raise ProfileError(
            str(path), "", f"cannot write a {profile.kind} profile to {path.suffix} (a {ext_kind} profile file); "
            f"use {'.prw' if profile.is_wheel else '.prr'}"
        )
    text = _simpack_text(profile, path.name)
    with atomic_output(path) as tmp:
        tmp.write_text(text, encoding="utf-8")


# ---------------------------------------------------------------------------------------------- public API
def read_profile(
    path: str | os.PathLike[str],
    kind: str | None = None,
    *,
    inclination: float | None = None,
    name: str | None = None,
) -> Profile:
    """Read a profile file (.csv, .prw, .prr) into a validated ``Profile`` in wearlib's convention.

    ``kind`` (optional) must match the file. ``inclination`` states the slope at which a rail file's points
    are stored (e.g. 1/40 for the Manchester rail); the result's ``deinclined()`` is then the rail as drawn.
    wearlib CSV and SIMPACK files written by wearlib carry their inclination; a conflicting value is an error.
    """
    p = Path(path)
    fmt = _detect_format(p)
    if fmt == "csv":
        return _read_csv(p, kind, inclination, name)
    return _read_simpack(p, kind, inclination, name)


def write_profile(profile: Profile, path: str | os.PathLike[str]) -> Path:
    """Write ``profile`` atomically as wearlib CSV (.csv) or SIMPACK (.prw wheel, .prr rail); return the path."""
    p = Path(path)
    fmt = _detect_format(p)
    if fmt == "csv":
        _write_csv(profile, p)
    else:
        _write_simpack(profile, p)
    return p
