"""The constants the paper does not state, loaded from ``reference/assumptions.toml``.

Each entry of the file is a table with ``value``, ``unit`` and ``provenance``. The typed fields
of :class:`Assumptions` are the entries the package uses; every entry (also ones appended by
other parts of the project) stays available, with its provenance, in :attr:`Assumptions.entries`.
Model choices (``motor_inertia_model``, ``frame_arm_law``, ...) are checked against the one model
the code implements, so that editing the file to an unsupported model fails loudly.
"""

from __future__ import annotations

import dataclasses
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Any

from .data import reference_path
from .errors import UserInputError

#: The model choices the code implements (entry name -> the only accepted value).
IMPLEMENTED_MODELS: Mapping[str, str] = MappingProxyType(
    {
        "motor_inertia_model": "rotor-tube",
        "propeller_inertia_model": "uniform-disc",
        "frame_arm_law": "tips-touching",
        "damping": "secant",
    }
)


# --- which model turns shaft power into battery current (reference/DRIVETRAIN.md) -------------

PHYSICS_MODELS = ("paper", "drivetrain")
"""The names ``--physics`` takes."""



@dataclass(frozen=True)
class Physics:
    """Which model turns shaft power into battery current, and its constants.

    Attributes
    ----------
    name : str
        ``"paper"``: eqs. 67–74 as printed (C_p as electric power, the fitted voltage factor,
        the whole capacity). ``"drivetrain"``: the model of this module.
    usable_capacity : float
        f of the flight time 60 f C / I; 1 for the paper's model.
    esc_efficiency : float
        η of the ESC; 1 for the paper's model.
    """

    name: str = "paper"
    usable_capacity: float = 1.0
    esc_efficiency: float = 1.0

    def __post_init__(self) -> None:
        if self.name not in PHYSICS_MODELS:
            raise UserInputError(f"--physics {self.name!r}: choose "
                                 + " or ".join(PHYSICS_MODELS))
        if not (isinstance(self.usable_capacity, int | float)
                and 0.05 <= self.usable_capacity <= 1.0):
            raise UserInputError(f"--usable-capacity {self.usable_capacity!r}: give a fraction "
                                 "from 0.05 to 1 of the rated capacity")
        if not (isinstance(self.esc_efficiency, int | float)
                and 0.5 <= self.esc_efficiency <= 1.0):
            raise UserInputError(f"ESC efficiency {self.esc_efficiency!r}: give 0.5 to 1")
        if self.name == "paper" and (self.usable_capacity, self.esc_efficiency) != (1.0, 1.0):
            raise UserInputError("--usable-capacity is for --physics drivetrain (the paper's "
                                 "eqs. 72-74 fly the whole capacity)")

    @property
    def is_paper(self) -> bool:
        """Whether this is the paper's model (eqs. 67–74 as printed)."""
        return self.name == "paper"

    def describe(self) -> str:
        """One line naming the model and its constants, for text output."""
        if self.is_paper:
            return ("paper physics (eqs. 67-74: C_p as electric power, B_V x the fitted "
                    "voltage factor, the whole capacity)")
        return (f"drivetrain physics (C_p as shaft power, motor i = T/K_t + I0 and "
                f"V = K_e w + R i, ESC efficiency {self.esc_efficiency:g}, the pack's nominal "
                f"voltage less its internal resistance, {100 * self.usable_capacity:g} % of the "
                "capacity usable)")

    def to_json(self) -> dict[str, Any]:
        """The model's name and constants, for JSON output."""
        return {"name": self.name, "usable_capacity": self.usable_capacity,
                "esc_efficiency": self.esc_efficiency}


PAPER_PHYSICS = Physics()
"""The paper's model, as :mod:`multicopter.design` has always evaluated it."""



@dataclass(frozen=True)
class Entry:
    """One entry of ``assumptions.toml``: its value, unit and where it comes from."""

    value: Any
    unit: str
    provenance: str


@dataclass(frozen=True)
class Assumptions:
    """Every unstated constant, in SI units.

    Attributes
    ----------
    air_density_kg_m3 : float
        ρ of eqs. 1, 2, 20, 33, 34.
    gravity_m_s2 : float
        g of eqs. 19, 32.
    frame_mass_per_length_kg_m : float
        m_F of eq. 26 (frame mass = m_F · N_a · L_f).
    current_voltage_factor : float
        The voltage in the current equation (eqs. 67–68) is this factor times B_V.
    propeller_cp : Mapping[int, float]
        The missing power coefficients C_p of Table 7, by 1-based propeller number.
    arm_angle_offset : float
        Arm k of N_a/2 sits at angle (k + offset)·2π/N_a from the roll axis.
    required_flight_time_min : float
        T_F of eqs. 70–71 [min].
    max_time_constant_s : float
        τ_max of eq. 41 [s].
    pwl_regions_n3, pwl_regions_arm_distance : int
        Region counts of the piecewise-linear approximations (Table 4).
    entries : Mapping[str, Entry]
        Every entry of the file, by name (``propeller_cp.1`` for nested ones).
    source : str
        The file the values came from.
    physics : Physics
        The model from shaft power to battery current (:mod:`multicopter.drivetrain`): the
        paper's eqs. 67–74 unless a command asks for the drivetrain model (``--physics``).
    """

    air_density_kg_m3: float
    gravity_m_s2: float
    frame_mass_per_length_kg_m: float
    current_voltage_factor: float
    propeller_cp: Mapping[int, float]
    arm_angle_offset: float
    required_flight_time_min: float
    max_time_constant_s: float
    pwl_regions_n3: int
    pwl_regions_arm_distance: int
    entries: Mapping[str, Entry] = field(default_factory=dict, compare=False, repr=False)
    source: str = ""
    physics: Physics = PAPER_PHYSICS

    def replace(self, **changes: Any) -> Assumptions:
        """A copy with some fields changed (used by calibration and sensitivity scans)."""
        if "propeller_cp" in changes:
            changes["propeller_cp"] = MappingProxyType(dict(changes["propeller_cp"]))
        return dataclasses.replace(self, **changes)


_SCALARS = {
    # field name: (entry name, unit expected in the file, conversion to SI)
    "air_density_kg_m3": ("air_density", "kg/m^3", 1.0),
    "gravity_m_s2": ("gravity", "m/s^2", 1.0),
    "frame_mass_per_length_kg_m": ("frame_mass_per_length", "kg/m", 1.0),
    "current_voltage_factor": ("current_voltage_factor", "1", 1.0),
    "arm_angle_offset": ("arm_angle_offset", "1", 1.0),
    "required_flight_time_min": ("required_flight_time", "min", 1.0),
    "max_time_constant_s": ("max_time_constant", "s", 1.0),
}
_INTEGERS = {
    "pwl_regions_n3": "pwl_regions_n3",
    "pwl_regions_arm_distance": "pwl_regions_arm_distance",
}


def _entry(path: Path, name: str, raw: Any) -> Entry:
    if not isinstance(raw, dict) or "value" not in raw:
        raise UserInputError(f"{path}: entry {name!r} must be a table with a 'value' key")
    return Entry(raw["value"], str(raw.get("unit", "")), str(raw.get("provenance", "")))


def _flatten(path: Path, doc: Mapping[str, Any]) -> dict[str, Entry]:
    entries: dict[str, Entry] = {}
    for name, raw in doc.items():
        if name == "schema":
            continue
        if isinstance(raw, dict) and "value" not in raw:
            for sub, subraw in raw.items():
                entries[f"{name}.{sub}"] = _entry(path, f"{name}.{sub}", subraw)
        else:
            entries[name] = _entry(path, name, raw)
    return entries


def load_assumptions(path: str | Path | None = None) -> Assumptions:
    """Read ``assumptions.toml``.

    Parameters
    ----------
    path : str or Path, optional
        The file; ``None`` means the project's ``reference/assumptions.toml``.

    Returns
    -------
    Assumptions

    Raises
    ------
    UserInputError
        A missing entry, a wrong unit, a non-numeric value, or a model choice the code does not
        implement; the message names the file and the entry.
    """
    path = Path(path) if path is not None else reference_path("assumptions.toml")
    entries = _Entries(path, _flatten(path, _read_toml(path)))
    entries.check_models()
    values: dict[str, Any] = {
        fld: entries.number(name, unit) * scale for fld, (name, unit, scale) in _SCALARS.items()
    }
    for fld, name in _INTEGERS.items():
        values[fld] = entries.positive_integer(name)
    cp = entries.propeller_cps()
    _check_signs(path, values)
    return Assumptions(
        propeller_cp=MappingProxyType(cp),
        entries=MappingProxyType(entries.entries),
        source=str(path),
        **values,
    )


def _read_toml(path: Path) -> dict[str, Any]:
    """The file's TOML document."""
    try:
        return tomllib.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise UserInputError(f"{path}: file not found") from None
    except tomllib.TOMLDecodeError as exc:
        raise UserInputError(f"{path}: not valid TOML: {exc}") from None


class _Entries:
    """The entries of one file, read by name; each message names the file and the entry."""

    def __init__(self, path: Path, entries: dict[str, Entry]):
        self.path, self.entries = path, entries

    def need(self, name: str) -> Entry:
        """The entry ``name``, which must be there."""
        if name not in self.entries:
            raise UserInputError(f"{self.path}: entry {name!r} is missing")
        return self.entries[name]

    def number(self, name: str, unit: str) -> float:
        """The entry's value, a number given in ``unit``."""
        e = self.need(name)
        if isinstance(e.value, bool) or not isinstance(e.value, int | float):
            raise UserInputError(
                f"{self.path}: entry {name!r}: value must be a number, got {e.value!r}")
        if e.unit != unit:
            raise UserInputError(
                f"{self.path}: entry {name!r}: unit must be {unit!r}, got {e.unit!r}")
        return float(e.value)

    def positive_integer(self, name: str) -> int:
        """The entry's value, an integer >= 1."""
        e = self.need(name)
        if not isinstance(e.value, int) or isinstance(e.value, bool) or e.value < 1:
            raise UserInputError(f"{self.path}: entry {name!r}: value must be a positive integer")
        return e.value

    def check_models(self) -> None:
        """Each model choice is the one the code implements (:data:`IMPLEMENTED_MODELS`)."""
        for name, implemented in IMPLEMENTED_MODELS.items():
            if self.need(name).value != implemented:
                raise UserInputError(
                    f"{self.path}: entry {name!r}: only {implemented!r} is implemented, "
                    f"got {self.entries[name].value!r}"
                )

    def propeller_cps(self) -> dict[int, float]:
        """The ``propeller_cp.N`` entries by propeller number N, in the file's order."""
        cp: dict[int, float] = {}
        for name in self.entries:
            if name.startswith("propeller_cp."):
                key = name.split(".", 1)[1]
                if not key.isdigit():
                    raise UserInputError(
                        f"{self.path}: entry {name!r}: propeller number must be an integer")
                cp[int(key)] = self.number(name, "1")
        return cp


def _check_signs(path: Path, values: dict[str, Any]) -> None:
    """The physical constants positive, the frame's mass per length not negative."""
    for fld in ("air_density_kg_m3", "gravity_m_s2", "current_voltage_factor"):
        if values[fld] <= 0:
            raise UserInputError(f"{path}: entry {_SCALARS[fld][0]!r}: value must be positive")
    if values["frame_mass_per_length_kg_m"] < 0:
        raise UserInputError(f"{path}: entry 'frame_mass_per_length': value must be >= 0")


def paper_assumptions() -> Assumptions:
    """The project's assumptions for reproducing the paper (``reference/assumptions.toml``)."""
    return load_assumptions(None)
