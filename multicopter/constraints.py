"""Designer limits as data: optional constraints beyond the paper's, and their flags.

The paper's model (eqs. 12–74) imposes only T_F (eqs. 70–71) and τ_max (eq. 41). A designer
with datasheets needs more; :class:`DesignLimits` collects them (each value checked when it is
made); their command-line flags are :func:`multicopter.commands._args.add_limit_arguments`
and :func:`~multicopter.commands._args.limits_from_args`.
Three modules give each limit its meaning, all from this data, so that the MILP and the
exhaustive enumeration solve the same problem:

- :mod:`multicopter.limit_checks`: each limit evaluated exactly on a design
  (:func:`~multicopter.limit_checks.limit_checks`), and the designs that meet them all;
- :mod:`multicopter.limit_rows`: each limit as a MILP row (``limit_*`` labels, with the
  derivation of every row), written at the end of :func:`multicopter.formulation.build` when
  ``Spec.limits`` is set;
- :func:`multicopter.physics.full_throttle`: the full-throttle operating point that the
  ``full-throttle`` limits and the thrust-to-weight ratio use.

The limits and the quantity each constrains:

``limit_min_flight_time``
    the flight time 60 C_b / I at hover ≥ T_min.
``limit_max_time_constant``
    x₁₆ ≤ τ_max (x₁₆ is exact: one constant per triple, eqs. 35–40).
``limit_motor_current``
    ``hover`` (default): the armature current of each motor while hovering, i = T / K_t with
    the load torque T = C_p ρ n² D⁵ / 2π of eq. 3 (what :attr:`DesignPoint.motor_current_a`
    reports), against the motor's i_max of Table 5 read as a continuous rating.
    ``full-throttle``: the current of the motor at the full battery voltage, against i_max
    read as the burst rating.
``limit_motor_power``
    ``hover``: the power per propeller x₁₇ (eq. 63, taken as the motor's electric power as
    eq. 67 does) ≤ P_max of the selected motor. ``full-throttle``: the electric input V i at
    full throttle ≤ P_max.
``limit_battery_current``
    ``hover``: the total current x₁₈ = N_a x₁₇ / V (eqs. 67–69) ≤ B_max of the selected
    battery (Table 6). ``full-throttle``: N_a times the full-throttle motor current ≤ B_max.
``limit_min_thrust_to_weight``
    N_a F_max / (g (x₁ + m_L)) ≥ r, with F_max the static thrust at full throttle.
``limit_max_price``
    x₃ ≤ price_max (eq. 18, propellers included).
``limit_max_mass``
    take-off mass x₁ + m_L ≤ m_max (x₁ of eq. 17 is the vehicle without payload).
``limit_max_hover_throttle``
    the hover voltage (eqs. 4–6 with the full weight, frame included) at most F times the
    pack voltage of eq. 67: a design the pack cannot hold in hover is not a design.
``limit_cell_range``
    the pack's cell count within the motor's rated range (``min_cells`` … ``max_cells`` of
    ``motors.csv``, ``cells`` of ``batteries.csv``): a pair is forbidden or not.
``limit_propeller_speed``
    the full-throttle speed at most the propeller's ``max_rpm`` (the maker's structural limit).

The **ratings** (:mod:`multicopter.ratings`) are six of these at full throttle, checked by
default on a user catalog: motor current and power, pack current, cell range, thrust-to-weight
and propeller speed.
"""
from __future__ import annotations

from collections.abc import Callable
from dataclasses import asdict, dataclass, fields
from typing import Any, NamedTuple

from .errors import UserInputError
from .validate import LIMIT_RANGES

OPERATING_POINTS = ("hover", "full-throttle")
"""Where the datasheet current and power limits are applied."""
DEFAULT_MAX_HOVER_THROTTLE = 1.0
"""The command line's flyability limit: hover within the pack voltage."""
MAX_HOVER_THROTTLE = LIMIT_RANGES["max_hover_throttle"].high
"""The largest --max-hover-throttle taken (a limit above that is a typing error)."""


class LimitLabels(NamedTuple):
    """The row label of each limit, by the name of its :class:`DesignLimits` field (and in
    the fields' order: ``LIMIT_LABELS.max_price_usd`` is ``"limit_max_price"``)."""

    min_flight_time_min: str = "limit_min_flight_time"
    max_time_constant_s: str = "limit_max_time_constant"
    motor_current: str = "limit_motor_current"
    motor_power: str = "limit_motor_power"
    battery_current: str = "limit_battery_current"
    min_thrust_to_weight: str = "limit_min_thrust_to_weight"
    max_price_usd: str = "limit_max_price"
    max_mass_kg: str = "limit_max_mass"
    max_hover_throttle: str = "limit_max_hover_throttle"
    cell_range: str = "limit_cell_range"
    propeller_speed: str = "limit_propeller_speed"


LIMIT_LABELS = LimitLabels()
"""The row label of each limit: ``LIMIT_LABELS.<DesignLimits field>``."""

LIMIT_FLAGS = {
    "limit_min_flight_time": "--min-flight-time",
    "limit_max_time_constant": "--max-time-constant",
    "limit_motor_current": "--motor-current-limit",
    "limit_motor_power": "--motor-power-limit",
    "limit_battery_current": "--battery-current-limit",
    "limit_min_thrust_to_weight": "--min-thrust-to-weight",
    "limit_max_price": "--max-price",
    "limit_max_mass": "--max-mass",
    "limit_max_hover_throttle": "--max-hover-throttle",
    "limit_cell_range": "--cell-range-limit",
    "limit_propeller_speed": "--propeller-speed-limit",
}
"""The command-line flag of each limit (the one place a message finds it)."""


def _plausible(value: float | None, field: str, flag: str) -> None:
    """A limit's value: None (not set) or a number in its plausible range."""
    LIMIT_RANGES[field].check_optional(value, flag)


def _point(value: str | None, flag: str) -> None:
    if value is not None and value not in OPERATING_POINTS:
        raise UserInputError(f"{flag} {value!r}: choose {' or '.join(OPERATING_POINTS)}")


_WORDS: dict[str, Callable[[Any], str]] = {
    "min_flight_time_min": lambda t: f"flight time ≥ {t:g} min",
    "max_time_constant_s": lambda tau: f"time constant ≤ {tau * 1e3:g} ms",
    "motor_current": lambda point: f"motor current ≤ i_max ({point})",
    "motor_power": lambda point: f"motor power ≤ P_max ({point})",
    "battery_current": lambda point: f"battery current ≤ B_max ({point})",
    "min_thrust_to_weight": lambda r: f"thrust-to-weight at full throttle ≥ {r:g}",
    "max_price_usd": lambda usd: f"price ≤ {usd:g} USD",
    "max_mass_kg": lambda kg: f"take-off mass ≤ {kg:g} kg",
    "max_hover_throttle": lambda f: f"hover throttle ≤ {100 * f:g} % of the pack voltage",
    "cell_range": lambda _: "pack cells within the motor's rated range",
    "propeller_speed": lambda _: "full-throttle speed ≤ the propeller's max_rpm",
}
"""Each limit in the designer's words, given its value (:meth:`DesignLimits.describe`), by the
name of its field and in the fields' order."""


@dataclass(frozen=True)
class DesignLimits:
    """The designer's optional limits; ``None`` leaves a limit out.

    Attributes
    ----------
    min_flight_time_min : float, optional
        T_min [min] (``--min-flight-time``).
    max_time_constant_s : float, optional
        τ_max [s] (``--max-time-constant`` takes milliseconds).
    motor_current, motor_power, battery_current : str, optional
        ``"hover"`` or ``"full-throttle"``: apply the datasheet i_max, P_max (Table 5),
        B_max (Table 6) at that operating point.
    min_thrust_to_weight : float, optional
        r: full-throttle thrust of all actuators over the take-off weight.
    max_price_usd : float, optional
        Upper bound on x₃.
    max_mass_kg : float, optional
        Upper bound on the take-off mass x₁ + m_L.
    max_hover_throttle : float, optional
        F: the hover voltage (eqs. 4–6 with the full weight, frame included) at most F times
        the pack voltage of eq. 67 (``--max-hover-throttle``, 1.0 on the command line unless
        ``--allow-unflyable``): a design the pack cannot hold in hover is not a design.
    cell_range : bool, optional
        True: the pack's cells within the motor's rated range (``--cell-range-limit``).
    propeller_speed : bool, optional
        True: the full-throttle speed within the propeller's ``max_rpm``
        (``--propeller-speed-limit``).
    """

    min_flight_time_min: float | None = None
    max_time_constant_s: float | None = None
    motor_current: str | None = None
    motor_power: str | None = None
    battery_current: str | None = None
    min_thrust_to_weight: float | None = None
    max_price_usd: float | None = None
    max_mass_kg: float | None = None
    max_hover_throttle: float | None = None
    cell_range: bool | None = None
    propeller_speed: bool | None = None

    def __post_init__(self) -> None:
        _plausible(self.min_flight_time_min, "min_flight_time_min", "--min-flight-time")
        _plausible(self.max_time_constant_s, "max_time_constant_s", "--max-time-constant")
        _point(self.motor_current, "--motor-current-limit")
        _point(self.motor_power, "--motor-power-limit")
        _point(self.battery_current, "--battery-current-limit")
        _plausible(self.min_thrust_to_weight, "min_thrust_to_weight", "--min-thrust-to-weight")
        _plausible(self.max_price_usd, "max_price_usd", "--max-price")
        _plausible(self.max_mass_kg, "max_mass_kg", "--max-mass")
        _plausible(self.max_hover_throttle, "max_hover_throttle", "--max-hover-throttle")
        for value, flag in ((self.cell_range, "--cell-range-limit"),
                            (self.propeller_speed, "--propeller-speed-limit")):
            if value not in (None, True):
                raise UserInputError(f"{flag}: set (True) or not (None), got {value!r}")

    def set_items(self) -> list[tuple[str, Any]]:
        """``(field name, value)`` of each limit that is set, in field order: the one walk
        over the limits that the labels, the words, the checks
        (:func:`multicopter.limit_checks.limit_terms`) and the rows
        (:mod:`multicopter.limit_rows`) share."""
        # getattr, not asdict (which deep-copies: slow)
        return [(f.name, v) for f in fields(self) if (v := getattr(self, f.name)) is not None]

    @property
    def active(self) -> list[str]:
        """The row labels of the limits that are set."""
        return [getattr(LIMIT_LABELS, name) for name, _ in self.set_items()]

    def __bool__(self) -> bool:
        return bool(self.set_items())

    def describe(self) -> list[str]:
        """One line per limit that is set, in the designer's words."""
        return [_WORDS[name](value) for name, value in self.set_items()]

    def to_json(self) -> dict[str, Any]:
        """The limits that are set, by field name."""
        return {k: v for k, v in asdict(self).items() if v is not None}
