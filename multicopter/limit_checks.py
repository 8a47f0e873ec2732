"""The designer limits evaluated exactly on a design, and the designs that meet them.

:func:`limit_checks` is each limit of :class:`~multicopter.constraints.DesignLimits` at one
exact :class:`~multicopter.design.DesignPoint` (the mirror of the MILP's ``limit_*`` rows of
:mod:`multicopter.limit_rows`); :func:`admissible_designs` and :func:`best_within_limits`
enumerate the designs that meet them; :func:`hover_diagnosis` says why no design hovers.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np

from . import physics
from .assumptions import Assumptions
from .catalog import Catalog
from .constraints import LIMIT_LABELS, DesignLimits
from .design import (
    DesignArrays,
    DesignPoint,
    best,
    enumerate_designs,
    full_throttle_point,
    hover_table,
)


@dataclass(frozen=True)
class LimitCheck:
    """One limit at one design (floats), or at many designs (arrays, one entry per design):
    the value, the bound, and whether it holds."""

    label: str
    value: Any
    bound: Any
    upper: bool  # value <= bound (True) or value >= bound (False)

    @property
    def holds(self) -> Any:
        """Whether the design meets the limit (a bool, or a bool array for many designs)."""
        return self.value <= self.bound if self.upper else self.value >= self.bound


def limit_terms(design: Any, motor: Any, battery: Any,
                at_full: Callable[[], physics.FullThrottle],
                limits: DesignLimits | None, propeller: Any = None) -> list[LimitCheck]:
    """Every limit that is set, at one design or at many: the one spelling of each limit.

    Parameters
    ----------
    design : DesignPoint or DesignArrays
        The design's exact quantities (:func:`multicopter.design.evaluate`), or many designs'
        (:func:`multicopter.design.design_arrays`): the same attribute names.
    motor, battery : component records
        The selected motor and battery (a :class:`~multicopter.catalog.Motor`, or the
        :class:`~multicopter.design.Records` of many designs).
    at_full : callable
        The full-throttle point of the design(s), computed only if a limit needs it.
    limits : DesignLimits or None
    propeller : component record, optional
        The selected propeller(s); needed for ``propeller_speed``.

    A datasheet value a component does not give is no limit: an absent i_max, P_max, B_max
    or max_rpm is infinite (``None`` read as ``nan`` is taken as infinite), and a motor or
    battery without its cells passes the cell range (:func:`multicopter.ratings.unchecked_ratings`
    names what is not checked).
    """
    if not limits:
        return []
    selected = _Selected(design, motor, battery, at_full, propeller)
    return [_TERMS[name](selected, value) for name, value in limits.set_items()]


class _Selected(NamedTuple):
    """What a limit is evaluated on: the design(s), the selected components, and the
    full-throttle point (computed when first asked for)."""

    design: Any
    motor: Any
    battery: Any
    at_full: Callable[[], physics.FullThrottle]
    propeller: Any


def _min_flight_time(s: _Selected, t_min: float) -> LimitCheck:
    """The flight time at hover at least ``t_min``."""
    return LimitCheck(LIMIT_LABELS.min_flight_time_min, s.design.flight_time_min, t_min,
                      upper=False)


def _max_time_constant(s: _Selected, tau: float) -> LimitCheck:
    """The motor time constant at most ``tau``."""
    return LimitCheck(LIMIT_LABELS.max_time_constant_s, s.design.time_constant_s, tau,
                      upper=True)


def _motor_current(s: _Selected, point: str) -> LimitCheck:
    """The motor current at hover or at full throttle within the motor's i_max."""
    value = s.design.motor_current_a if point == "hover" else s.at_full().current_a
    return LimitCheck(LIMIT_LABELS.motor_current, value, s.motor.max_current_a, upper=True)


def _motor_power(s: _Selected, point: str) -> LimitCheck:
    """The motor power at hover or at full throttle within the motor's P_max."""
    value = s.design.power_per_propeller_w if point == "hover" else s.at_full().electric_power_w
    return LimitCheck(LIMIT_LABELS.motor_power, value, s.motor.max_power_w, upper=True)


def _battery_current(s: _Selected, point: str) -> LimitCheck:
    """The pack current at hover or at full throttle within the pack's B_max."""
    value = (s.design.current_a if point == "hover"
             else s.design.n_actuators * s.at_full().current_a)
    return LimitCheck(LIMIT_LABELS.battery_current, value, s.battery.max_current_a, upper=True)


def _min_thrust_to_weight(s: _Selected, ratio: float) -> LimitCheck:
    """The full-throttle thrust of all actuators at least ``ratio`` times the weight."""
    value = s.design.n_actuators * s.at_full().thrust_n / s.design.lift_force_n
    return LimitCheck(LIMIT_LABELS.min_thrust_to_weight, value, ratio, upper=False)


def _max_price(s: _Selected, usd: float) -> LimitCheck:
    """The price at most ``usd``."""
    return LimitCheck(LIMIT_LABELS.max_price_usd, s.design.price_usd, usd, upper=True)


def _max_mass(s: _Selected, kg: float) -> LimitCheck:
    """The take-off mass, payload included, at most ``kg``."""
    return LimitCheck(LIMIT_LABELS.max_mass_kg, s.design.total_mass_kg + s.design.payload_kg,
                      kg, upper=True)


def _max_hover_throttle(s: _Selected, share: float) -> LimitCheck:
    """The hover voltage at most ``share`` of the pack's."""
    return LimitCheck(LIMIT_LABELS.max_hover_throttle, s.design.hover_throttle, share,
                      upper=True)


def _cell_range(s: _Selected, _on: bool) -> LimitCheck:
    """The pack's cells within the motor's rated range."""
    return LimitCheck(LIMIT_LABELS.cell_range, cells_outside_range(s.motor, s.battery), 0.0,
                      upper=True)


def _propeller_speed(s: _Selected, _on: bool) -> LimitCheck:
    """The full-throttle speed within the propeller's max_rpm."""
    if s.propeller is None:
        raise ValueError("the propeller speed limit needs the propeller record")
    return LimitCheck(LIMIT_LABELS.propeller_speed, 60.0 * np.asarray(s.at_full().speed_rps),
                      _no_limit(s.propeller.max_rpm), upper=True)


_TERMS: dict[str, Callable[[_Selected, Any], LimitCheck]] = {
    "min_flight_time_min": _min_flight_time,
    "max_time_constant_s": _max_time_constant,
    "motor_current": _motor_current,
    "motor_power": _motor_power,
    "battery_current": _battery_current,
    "min_thrust_to_weight": _min_thrust_to_weight,
    "max_price_usd": _max_price,
    "max_mass_kg": _max_mass,
    "max_hover_throttle": _max_hover_throttle,
    "cell_range": _cell_range,
    "propeller_speed": _propeller_speed,
}
"""Each limit's check, given what it is evaluated on and the limit's value, by the name of
its :class:`~multicopter.constraints.DesignLimits` field and in the fields' order."""


def _no_limit(values: Any) -> Any:
    """A datasheet limit with the values a catalog does not give (None, nan) as infinite."""
    v = np.asarray(values, dtype=float)
    out = np.where(np.isnan(v), np.inf, v)
    return float(out) if out.ndim == 0 else out


def cells_outside_range(motor: Any, battery: Any) -> Any:
    """How many cells the pack lies outside the motor's rated range: max(min − cells,
    cells − max); at most 0 inside it, −inf where the motor or the pack does not say."""
    low, high, cells = (np.asarray(v, dtype=float) for v in
                        (motor.min_cells, motor.max_cells, battery.cells))
    with np.errstate(invalid="ignore"):
        outside = np.maximum(low - cells, cells - high)
    out = np.where(np.isnan(outside), -np.inf, outside)
    return float(out) if out.ndim == 0 else out


def limit_checks(point: DesignPoint, catalog: Catalog, assumptions: Assumptions,
                 limits: DesignLimits | None) -> list[LimitCheck]:
    """Every limit that is set, evaluated exactly at one design (the MILP rows' mirror)."""
    if not limits:
        return []
    p = catalog.propeller(point.propeller)
    m = catalog.motor(point.motor)
    b = catalog.battery(point.battery)
    return limit_terms(point, m, b, once(lambda: full_throttle_point(
        p, m, b, assumptions, point.n_actuators)), limits, p)


def within_limits(point: DesignPoint, catalog: Catalog, assumptions: Assumptions,
                  limits: DesignLimits | None) -> bool:
    """Whether a design meets every limit that is set (the paper's own constraints aside)."""
    return all(c.holds for c in limit_checks(point, catalog, assumptions, limits))


def limit_mask(designs: DesignArrays, assumptions: Assumptions,
               limits: DesignLimits | None) -> np.ndarray:
    """Which of many designs meet every limit that is set: :func:`limit_terms` on arrays
    (a boolean array of the designs' full shape)."""
    keep = np.ones(designs.shape, dtype=bool)
    p, m, b = designs.components
    for check in limit_terms(designs, m, b, once(lambda: full_throttle_point(
            p, m, b, assumptions, designs.n_actuators)), limits, p):
        keep &= check.holds
    return keep


def once(make: Callable[[], Any]) -> Callable[[], Any]:
    """``make``, called at most once (the full-throttle point is only computed when needed)."""
    cache: list[Any] = []

    def get() -> Any:
        if not cache:
            cache.append(make())
        return cache[0]

    return get


def admissible_designs(catalog: Catalog, assumptions: Assumptions, n_actuators: int,
                       payload_kg: float, limits: DesignLimits | None) -> list[DesignPoint]:
    """Every design that meets the paper's constraints (eqs. 41, 70–71) and the limits.

    Enumeration order as :func:`multicopter.design.enumerate_designs`.
    """
    return [
        d for d in enumerate_designs(catalog, assumptions, n_actuators, payload_kg)
        if d.feasible and within_limits(d, catalog, assumptions, limits)
    ]


def best_within_limits(catalog: Catalog, assumptions: Assumptions, spec: Any
                       ) -> tuple[DesignPoint | None, list[DesignPoint]]:
    """The exact optimum of a spec under its limits, and its ties (``(None, [])`` if none)."""
    designs = admissible_designs(catalog, assumptions, spec.n_actuators, spec.payload_kg,
                                 spec.limits)
    if not designs:
        return None, []
    return best(designs, spec.objective)


def hover_diagnosis(catalog: Catalog, assumptions: Assumptions, spec: Any) -> str | None:
    """One line when no design of the catalog can hover within the spec's throttle limit."""
    limit = spec.limits.max_hover_throttle if spec.limits else None
    if limit is None:
        return None
    throttle = hover_table(catalog, assumptions, spec.n_actuators, spec.payload_kg).throttle
    # nan: under the drivetrain model, a pack that cannot deliver the hover power at all
    throttle = np.where(np.isnan(throttle), np.inf, throttle)
    least = float(throttle.min())
    if least <= limit:
        return None
    if not np.isfinite(least):
        return (f"no design can hover at {spec.payload_kg:g} kg with N_a = {spec.n_actuators}: "
                "no pack can deliver the hover power (its internal resistance)")
    p, m, b = (int(v) + 1 for v in np.unravel_index(int(np.argmin(throttle)), throttle.shape))
    return (f"no design can hover at {spec.payload_kg:g} kg with N_a = {spec.n_actuators}: the "
            f"best, ({p}, {m}, {b}), needs {100 * least:.0f} % throttle (limit "
            f"{100 * limit:g} %)")
