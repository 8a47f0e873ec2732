"""The component datasheets (Tables 5, 6, 7): propellers, motors, batteries, in SI units.

A catalog is a folder with ``propellers.csv``, ``motors.csv`` and ``batteries.csv``; the column
names carry their units (``mass_g``, ``diameter_m``, ``kv_rpm_per_v`` …, see the ``*_COLUMNS``
tables below). Rows are components, numbered 1, 2, … as in the paper (the ``number`` column).
Errors name the file, the row (the k-th data row, the header not counted) and the field.

What a user catalog must give beyond the paper's printed columns:

- ``propellers.csv`` needs a ``cp`` column (the power coefficient of eq. 2). The paper's
  Table 7 lacks the real C_p, so the paper's catalog takes it from ``reference/assumptions.toml``
  (``propeller_cp``); a user's catalog has no such fallback and must state it.
- ``motors.csv`` needs the motor inertia: either ``inertia_kg_m2`` or the rotor geometry of
  Table 5 (``rotor_diameter_m``, ``rotor_length_m``, ``rotor_wall_m``, ``rotor_density_kg_m3``,
  read as a tube; see :func:`multicopter.physics.motor_rotor_inertia_kg_m2`), not both.
- Current and power limits (``max_current_a``, ``max_power_w``) are optional; a missing limit
  is reported as "no limit" (infinity), never invented. A battery's continuous current may be
  given as ``max_current_a`` or as a ``c_rating`` (× capacity), or both if they agree.
- The columns of the ratings and of the drivetrain model are optional: a propeller's
  ``max_rpm``; a motor's ``no_load_current_a`` (I₀) and rated cell range ``min_cells`` …
  ``max_cells``; a battery's ``cells`` and ``internal_resistance_ohm``. A component without
  one is not invented a value: :meth:`Catalog.rows_without` says which components lack it, so
  that what cannot be checked is named.

Named catalogs: wherever a catalog folder is asked for, a name of :data:`NAMED_CATALOGS`
(``market``: ``reference/catalogs/market``, built by :mod:`multicopter.market`; ``example``:
``examples/user_catalog``, 25 invented components to start from) may stand for it; both are
installed with the package. :func:`resolve_catalog_dir` is the one place names are resolved;
a bare name always means the named catalog, even where a folder of that name sits in the
working directory (reach such a folder as ``./market``), so that a command means the same from
every folder.
"""

from __future__ import annotations

import codecs
import csv
import dataclasses
import io
import math
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from . import physics
from .data import examples_dir, reference_dir
from .errors import CatalogError
from .validate import MAX_CATALOG_FILE_BYTES, MAX_CATALOG_ROWS, Range

INCH_M = 0.0254

NAMED_CATALOGS: Mapping[str, tuple[str, ...]] = {
    "market": ("reference", "catalogs", "market"),
    "example": ("examples", "user_catalog"),
}
"""Catalog names and their folder: inside ``reference/`` or ``examples/`` (the installed
copies of both: :mod:`multicopter.data`)."""


def named_catalog_dir(name: str) -> Path:
    """The folder of a catalog of :data:`NAMED_CATALOGS` (its installed copy)."""
    root, *parts = NAMED_CATALOGS[name]
    return (reference_dir() if root == "reference" else examples_dir()).joinpath(*parts)


@dataclass(frozen=True)
class Propeller:
    """One propeller of Table 7 (as the project reads it), SI units.

    ``ct``, ``cp``: the dimensionless coefficients of eqs. 1 and 2 (F = C_t ρ n² D⁴, n in rev/s).
    ``pitch_m`` is ``None`` when the catalog does not give it (no formula uses it).
    ``max_rpm`` is the maker's speed limit [rpm], ``None`` when not given.
    """

    number: int
    name: str
    mass_kg: float
    diameter_m: float
    pitch_m: float | None
    ct: float
    cp: float
    price_usd: float
    max_rpm: float | None = None

    @property
    def inertia_kg_m2(self) -> float:
        """J_p = m_p D² / 8 (uniform disc; see :func:`physics.propeller_inertia_kg_m2`)."""
        return float(physics.propeller_inertia_kg_m2(self.mass_kg, self.diameter_m))


@dataclass(frozen=True)
class Motor:
    """One motor of Table 5, SI units; ``kt_nm_per_a`` = K_t = K_e = 60 / (2π·KV).

    ``no_load_current_a`` (I₀ of the drivetrain model) and the rated cell range ``min_cells``
    … ``max_cells`` are ``None`` when the catalog does not give them.
    """

    number: int
    name: str
    kv_rpm_per_v: float
    kt_nm_per_a: float
    resistance_ohm: float
    mass_kg: float
    max_current_a: float
    max_power_w: float
    inertia_kg_m2: float
    price_usd: float
    no_load_current_a: float | None = None
    min_cells: int | None = None
    max_cells: int | None = None


@dataclass(frozen=True)
class Battery:
    """One battery of Table 6, SI units (capacity in A·h).

    ``max_current_a`` is the continuous rating (the catalog's ``max_current_a``, else its
    ``c_rating`` × capacity, else infinity: no limit). ``cells`` (in series),
    ``internal_resistance_ohm`` and ``c_rating`` are ``None`` when the catalog does not give
    them.
    """

    number: int
    name: str
    mass_kg: float
    capacity_ah: float
    voltage_v: float
    max_current_a: float
    price_usd: float
    cells: int | None = None
    internal_resistance_ohm: float | None = None
    c_rating: float | None = None


@dataclass(frozen=True)
class Catalog:
    """The three component lists and where they came from."""

    propellers: tuple[Propeller, ...]
    motors: tuple[Motor, ...]
    batteries: tuple[Battery, ...]
    source: str

    def propeller(self, number: int) -> Propeller:
        """The propeller with this 1-based number."""
        return _by_number(self.propellers, number, "propeller")

    def motor(self, number: int) -> Motor:
        """The motor with this 1-based number."""
        return _by_number(self.motors, number, "motor")

    def battery(self, number: int) -> Battery:
        """The battery with this 1-based number."""
        return _by_number(self.batteries, number, "battery")

    def rows_without(self, kind: str, field: str) -> list[int]:
        """The numbers of the components of ``kind`` (``propeller``, ``motor``, ``battery``)
        whose ``field`` the catalog does not give (``None``, or an infinite limit)."""
        items = {"propeller": self.propellers, "motor": self.motors,
                 "battery": self.batteries}[kind]
        out = []
        for item in items:
            value = getattr(item, field)
            if value is None or (isinstance(value, float) and math.isinf(value)):
                out.append(item.number)
        return out

    def with_propeller_cp(self, cp: Mapping[int, float]) -> Catalog:
        """A copy with some propellers' C_p replaced (by number); used by calibration."""
        unknown = set(cp) - {p.number for p in self.propellers}
        if unknown:
            raise KeyError(f"no propeller numbered {sorted(unknown)} in {self.source}")
        props = tuple(
            dataclasses.replace(p, cp=float(cp[p.number])) if p.number in cp else p
            for p in self.propellers
        )
        return dataclasses.replace(self, propellers=props)


def _by_number(items: Sequence[Any], number: int, what: str) -> Any:
    for item in items:
        if item.number == number:
            return item
    numbers = ", ".join(str(i.number) for i in items)
    raise KeyError(f"no {what} numbered {number} (the catalog has {numbers})")


# --- columns: name -> (required, plausible range) -------------------------------------------------


@dataclass(frozen=True)
class _Column:
    required: bool
    range: Range | None  # None: a text column
    integer: bool = False


_TEXT = _Column(False, None)
_NUMBER = _Column(True, Range(1, MAX_CATALOG_ROWS), integer=True)
_PRICE = _Column(True, Range(0.0, 1e7, "USD"))
_MASS_G = _Column(True, Range(0.01, 1e6, "g"))
_LENGTH_M = _Column(False, Range(1e-4, 10.0, "m"))
_CURRENT_A = _Column(False, Range(0.01, 1e5, "A"))
_CELLS = _Column(False, Range(1, 100, "cells"), integer=True)
PROPELLER_COLUMNS: Mapping[str, _Column] = {
    "number": _NUMBER,
    "name": _TEXT,
    "mass_g": _MASS_G,
    "diameter_m": _Column(True, Range(0.01, 10.0, "m")),
    "diameter_in": _Column(False, Range(0.4, 400.0, "in")),
    "pitch_in": _Column(False, Range(0.1, 400.0, "in")),
    "ct": _Column(True, Range(1e-3, 1.0)),
    "cp": _Column(False, Range(1e-3, 1.0)),  # required unless a fallback is given
    "price_usd": _PRICE,
    "max_rpm": _Column(False, Range(100.0, 1e6, "rpm")),
}
MOTOR_COLUMNS: Mapping[str, _Column] = {
    "number": _NUMBER,
    "name": _TEXT,
    "kv_rpm_per_v": _Column(True, Range(1.0, 1e5, "rpm/V")),
    "resistance_ohm": _Column(True, Range(1e-4, 1e3, "ohm")),
    "mass_g": _MASS_G,
    "max_current_a": _CURRENT_A,
    "max_power_w": _Column(False, Range(0.01, 1e7, "W")),
    "inertia_kg_m2": _Column(False, Range(1e-12, 1e3, "kg m^2")),
    "rotor_diameter_m": _LENGTH_M,
    "rotor_length_m": _LENGTH_M,
    "rotor_wall_m": _LENGTH_M,
    "rotor_density_kg_m3": _Column(False, Range(1.0, 1e5, "kg/m^3")),
    "price_usd": _PRICE,
    "no_load_current_a": _Column(False, Range(0.0, 1e3, "A")),
    "min_cells": _CELLS,
    "max_cells": _CELLS,
}
BATTERY_COLUMNS: Mapping[str, _Column] = {
    "number": _NUMBER,
    "name": _TEXT,
    "mass_g": _MASS_G,
    "capacity_mah": _Column(True, Range(1.0, 1e7, "mAh")),
    "voltage_v": _Column(True, Range(0.1, 1e4, "V")),
    "max_current_a": _CURRENT_A,
    "price_usd": _PRICE,
    "cells": _CELLS,
    "c_rating": _Column(False, Range(0.1, 1000.0, "C")),
    "internal_resistance_ohm": _Column(False, Range(0.0, 100.0, "ohm")),
}
"""Each file's columns: required or not, and the plausible range of the value as written in
the file (a value outside it is refused naming the file, row, field and range)."""
_ROTOR = ("rotor_diameter_m", "rotor_length_m", "rotor_wall_m", "rotor_density_kg_m3")
CELL_VOLTAGE_RANGE_V = (1.0, 4.5)
"""The nominal voltage per cell a battery row may have (NiMH 1.2 V to LiHV 3.85 V, with room):
outside it, ``cells`` and ``voltage_v`` disagree."""
C_RATING_TOLERANCE = 0.01
"""``max_current_a`` and ``c_rating`` × capacity, when both are given, agree to this share."""
_OTHER_SEPARATORS = {";": "semicolons", "\t": "tabs", "|": "vertical bars"}


def _decoded_text(path: Path) -> str:
    """The file as text: UTF-8, with or without a byte-order mark, at most
    :data:`~multicopter.validate.MAX_CATALOG_FILE_BYTES`."""
    try:
        size = path.stat().st_size
        if size > MAX_CATALOG_FILE_BYTES:
            raise CatalogError(path, f"{size} bytes, more than the {MAX_CATALOG_FILE_BYTES} "
                               "bytes a catalog file may have (split the catalog)")
        data = path.read_bytes()
    except OSError as exc:
        raise CatalogError(path, f"cannot read: {exc.strerror or exc}") from None
    bom = len(codecs.BOM_UTF8) if data.startswith(codecs.BOM_UTF8) else 0
    try:
        return data[bom:].decode("utf-8")
    except UnicodeDecodeError as exc:
        offset = bom + exc.start
        line = data[:offset].count(b"\n") + 1
        raise CatalogError(
            path, f"not UTF-8 text: byte 0x{data[offset]:02x} at byte offset {offset} (line "
            f"{line}); save the file as UTF-8", row=line - 1 if line > 1 else None) from None


def _check_separator(path: Path, header_line: str) -> None:
    if "," in header_line:
        return
    for separator, name in _OTHER_SEPARATORS.items():
        if separator in header_line:
            raise CatalogError(path, f"the header's columns are separated by {name} "
                               f"({separator!r}); a catalog file separates them by commas")


def _value(path: Path, k: int, name: str, col: _Column, plausible: Range, text: str) -> float:
    try:
        value: float = int(text) if col.integer else float(text)
    except ValueError:
        kind = "an integer" if col.integer else "a number"
        raise CatalogError(path, f"{text!r} is not {kind}", row=k, field=name) from None
    problem = plausible.problem(value)
    if problem:
        raise CatalogError(path, f"{text!r} {problem}; give {plausible.describe()}",
                           row=k, field=name)
    return value


def _read_rows(path: Path, columns: Mapping[str, _Column]) -> list[dict[str, Any]]:
    """Parse and check one CSV file; every value converted, blanks of optional columns None."""
    _check_present(path)
    text = _decoded_text(path)
    _check_separator(path, text.split("\n", 1)[0])
    header, raw_rows = _csv_rows(path, text)
    _check_header(path, header, columns)
    if not raw_rows:
        raise CatalogError(path, "empty file (a header but no rows)")
    if len(raw_rows) > MAX_CATALOG_ROWS:
        raise CatalogError(path, f"{len(raw_rows)} rows, more than the {MAX_CATALOG_ROWS} a "
                           "catalog file may have (split the catalog)")
    rows: list[dict[str, Any]] = []
    seen: dict[int, int] = {}
    for k, raw in enumerate(raw_rows, start=1):
        row = _parsed_row(path, k, raw, columns)
        number = row["number"]
        if number in seen:
            raise CatalogError(
                path, f"duplicate number {number} (also row {seen[number]})", row=k, field="number"
            )
        seen[number] = k
        row["_row"] = k
        rows.append(row)
    return rows


def _check_present(path: Path) -> None:
    """The file exists and can be reached."""
    try:
        present = path.is_file()
    except OSError as exc:  # a folder without read (search) permission
        raise CatalogError(path, f"cannot read: {exc.strerror or exc}") from None
    if not present:
        raise CatalogError(path, "file not found")


def _csv_rows(path: Path, text: str) -> tuple[list[str], list[dict[Any, Any]]]:
    """The header's column names (stripped) and the rows as csv reads them."""
    reader = csv.DictReader(io.StringIO(text, newline=""), skipinitialspace=True)
    try:
        header = [h.strip() for h in (reader.fieldnames or [])]
        if not header:
            raise CatalogError(path, "empty file (no header row)")
        raw_rows = list(reader)
    except csv.Error as exc:
        data_row = reader.line_num - 1  # the header is line 1
        raise CatalogError(path, f"not a CSV file: {exc}", row=data_row if data_row > 0 else None
                           ) from None
    return header, raw_rows


def _check_header(path: Path, header: list[str], columns: Mapping[str, _Column]) -> None:
    """Every column known, none twice, every required one there."""
    for name in header:
        if name not in columns:
            known = ", ".join(columns)
            raise CatalogError(path, f"unknown column (known columns: {known})", field=name)
    if len(set(header)) != len(header):
        dup = next(h for h in header if header.count(h) > 1)
        raise CatalogError(path, "column given twice", field=dup)
    for name, col in columns.items():
        if col.required and name not in header:
            raise CatalogError(path, "required column is missing", field=name)


def _parsed_row(path: Path, k: int, raw: dict[Any, Any], columns: Mapping[str, _Column]
                ) -> dict[str, Any]:
    """Data row ``k`` with each cell converted: a number, a text, or None for a blank."""
    if None in raw:  # csv puts surplus cells under the key None
        raise CatalogError(path, "more cells than columns in the header", row=k)
    row: dict[str, Any] = {}
    for original, cell in raw.items():
        name = original.strip()
        col = columns[name]
        cell = (cell or "").strip()
        if not cell:
            if col.required:
                raise CatalogError(path, "empty value in a required column", row=k, field=name)
            row[name] = None
        elif col.range is None:
            row[name] = cell
        else:
            row[name] = _value(path, k, name, col, col.range, cell)
    return row


def _opt(row: Mapping[str, Any], name: str, default: float = math.inf) -> float:
    value = row.get(name)
    return default if value is None else float(value)


def _propellers(path: Path, cp_fallback: Mapping[int, float] | None) -> tuple[Propeller, ...]:
    out = []
    for row in _read_rows(path, PROPELLER_COLUMNS):
        k, number = row["_row"], row["number"]
        diameter_in = row.get("diameter_in")
        if diameter_in is not None and not math.isclose(
            diameter_in * INCH_M, row["diameter_m"], rel_tol=1e-3
        ):
            raise CatalogError(
                path,
                f"diameter_in {diameter_in} ({diameter_in * INCH_M:.4f} m) disagrees with "
                f"diameter_m {row['diameter_m']}",
                row=k,
                field="diameter_in",
            )
        cp = row.get("cp")
        if cp is None:
            if cp_fallback is None or number not in cp_fallback:
                raise CatalogError(
                    path,
                    "power coefficient C_p missing (a user catalog must give a 'cp' column)",
                    row=k,
                    field="cp",
                )
            cp = cp_fallback[number]
        pitch_in = row.get("pitch_in")
        out.append(
            Propeller(
                number=number,
                name=row.get("name") or f"propeller {number}",
                mass_kg=row["mass_g"] / 1000.0,
                diameter_m=row["diameter_m"],
                pitch_m=None if pitch_in is None else pitch_in * INCH_M,
                ct=row["ct"],
                cp=float(cp),
                price_usd=row["price_usd"],
                max_rpm=row.get("max_rpm"),
            )
        )
    return tuple(out)


def _motors(path: Path) -> tuple[Motor, ...]:
    out = []
    for row in _read_rows(path, MOTOR_COLUMNS):
        k, number = row["_row"], row["number"]
        given = [c for c in _ROTOR if row.get(c) is not None]
        if row.get("inertia_kg_m2") is not None:
            if given:
                raise CatalogError(
                    path,
                    "give either inertia_kg_m2 or the rotor geometry, not both",
                    row=k,
                    field="inertia_kg_m2",
                )
            inertia = row["inertia_kg_m2"]
        else:
            missing = [c for c in _ROTOR if row.get(c) is None]
            if missing:
                raise CatalogError(
                    path,
                    "motor inertia missing: give inertia_kg_m2 or all of " + ", ".join(_ROTOR),
                    row=k,
                    field=missing[0],
                )
            if 2 * row["rotor_wall_m"] > row["rotor_diameter_m"]:
                raise CatalogError(
                    path, "rotor wall thicker than the rotor radius", row=k, field="rotor_wall_m"
                )
            inertia = float(physics.motor_rotor_inertia_kg_m2(*(row[c] for c in _ROTOR)))
        low, high = row.get("min_cells"), row.get("max_cells")
        if (low is None) != (high is None):
            raise CatalogError(path, "give both min_cells and max_cells (the motor's rated "
                               "cell range), or neither", row=k,
                               field="max_cells" if high is None else "min_cells")
        if low is not None and low > high:
            raise CatalogError(path, f"min_cells {low} is above max_cells {high}", row=k,
                               field="min_cells")
        out.append(
            Motor(
                number=number,
                name=row.get("name") or f"motor {number}",
                kv_rpm_per_v=row["kv_rpm_per_v"],
                kt_nm_per_a=float(physics.kt_from_kv(row["kv_rpm_per_v"])),
                resistance_ohm=row["resistance_ohm"],
                mass_kg=row["mass_g"] / 1000.0,
                max_current_a=_opt(row, "max_current_a"),
                max_power_w=_opt(row, "max_power_w"),
                inertia_kg_m2=inertia,
                price_usd=row["price_usd"],
                no_load_current_a=row.get("no_load_current_a"),
                min_cells=low,
                max_cells=high,
            )
        )
    return tuple(out)


def _batteries(path: Path) -> tuple[Battery, ...]:
    out = []
    for row in _read_rows(path, BATTERY_COLUMNS):
        k = row["_row"]
        capacity_ah = row["capacity_mah"] / 1000.0
        cells, c_rating = row.get("cells"), row.get("c_rating")
        if cells is not None:
            per_cell = row["voltage_v"] / cells
            low, high = CELL_VOLTAGE_RANGE_V
            if not low <= per_cell <= high:
                raise CatalogError(path, f"voltage_v {row['voltage_v']:g} over {cells} cells is "
                                   f"{per_cell:.2f} V per cell, outside {low:g}-{high:g} V: "
                                   "cells and voltage_v disagree", row=k, field="cells")
        max_current = _opt(row, "max_current_a")
        if c_rating is not None:
            from_c = c_rating * capacity_ah
            if math.isinf(max_current):
                max_current = from_c
            elif abs(max_current - from_c) > C_RATING_TOLERANCE * max(max_current, from_c):
                raise CatalogError(path, f"max_current_a {max_current:g} A disagrees with "
                                   f"c_rating {c_rating:g} x {capacity_ah:g} Ah = {from_c:g} A "
                                   "(give one, or both alike)", row=k, field="c_rating")
        out.append(Battery(
            number=row["number"],
            name=row.get("name") or f"battery {row['number']}",
            mass_kg=row["mass_g"] / 1000.0,
            capacity_ah=capacity_ah,
            voltage_v=row["voltage_v"],
            max_current_a=max_current,
            price_usd=row["price_usd"],
            cells=cells,
            internal_resistance_ohm=row.get("internal_resistance_ohm"),
            c_rating=c_rating,
        ))
    return tuple(out)


def resolve_catalog_dir(directory: str | Path | None) -> Path:
    """The folder a ``--catalog`` value means.

    Parameters
    ----------
    directory : str, Path or None
        ``None``: the paper's catalog (``reference/``). A string equal to a key of
        :data:`NAMED_CATALOGS` (no path separator): that catalog, whatever the working
        directory holds; ``./market`` names a folder. Anything else: a folder path.

    Returns
    -------
    Path
    """
    if directory is None:
        return reference_dir()
    if isinstance(directory, str) and directory in NAMED_CATALOGS:
        return named_catalog_dir(directory)
    return Path(directory)


def load_catalog(
    directory: str | Path | None = None, *, cp_fallback: Mapping[int, float] | None = None
) -> Catalog:
    """Load and validate a catalog folder.

    Parameters
    ----------
    directory : str or Path, optional
        Folder with ``propellers.csv``, ``motors.csv``, ``batteries.csv``, or a catalog name of
        :data:`NAMED_CATALOGS` (see :func:`resolve_catalog_dir`). ``None`` (or the project's
        ``reference/`` folder itself) means the paper's datasheets, whose missing C_p come
        from ``reference/assumptions.toml``.
    cp_fallback : Mapping[int, float], optional
        C_p by propeller number for rows without a ``cp`` value. Defaults to the assumptions'
        ``propeller_cp`` for the paper's catalog, and to nothing for any other folder.

    Returns
    -------
    Catalog

    Raises
    ------
    CatalogError
        A missing or empty file, a file larger than
        :data:`~multicopter.validate.MAX_CATALOG_FILE_BYTES` or not UTF-8 (the byte offset is
        named), columns separated by something else than commas, a missing or unknown column, a
        value that is not a number or outside its column's plausible range (``*_COLUMNS``), a
        duplicate component number; the message names the file, row and field.
    """
    folder = resolve_catalog_dir(directory)
    if os.path.isdir(folder) and not os.access(folder, os.R_OK | os.X_OK):
        raise CatalogError(folder, "cannot read: permission denied (the folder's files cannot "
                           "be listed or opened)")
    if folder.exists() and not folder.is_dir():
        raise CatalogError(folder, "a file, not a catalog folder (give the folder that holds "
                           "propellers.csv, motors.csv and batteries.csv)")
    if not folder.is_dir():
        raise CatalogError(folder, "catalog folder not found")
    if cp_fallback is None and folder.resolve() == reference_dir().resolve():
        from .assumptions import paper_assumptions

        cp_fallback = paper_assumptions().propeller_cp
    catalog = Catalog(
        propellers=_propellers(folder / "propellers.csv", cp_fallback),
        motors=_motors(folder / "motors.csv"),
        batteries=_batteries(folder / "batteries.csv"),
        source=str(folder),
    )
    _check_numbering(catalog, folder)
    return catalog


def _check_numbering(catalog: Catalog, folder: Path) -> None:
    """Components must be numbered 1, 2, … in file order: the MILP's δ follow the rows."""
    for filename, items in (("propellers.csv", catalog.propellers),
                            ("motors.csv", catalog.motors), ("batteries.csv", catalog.batteries)):
        for k, item in enumerate(items, start=1):
            if item.number != k:
                raise CatalogError(folder / filename,
                                   f"number {item.number} out of sequence: components must be "
                                   f"numbered 1, 2, 3, ... in file order (expected {k})",
                                   row=k, field="number")


def paper_catalog() -> Catalog:
    """The paper's datasheets (Tables 5–7 as the project reads them; C_p from assumptions)."""
    return load_catalog(None)
