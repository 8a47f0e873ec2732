"""Designer limits: optional constraints beyond the paper's, each a labeled row family.

The paper's model (eqs. 12–74) imposes only T_F (eqs. 70–71) and τ_max (eq. 41). A designer
with datasheets needs more; :class:`DesignLimits` collects them, :func:`add_limit_rows` writes
them into the MILP (called at the end of :func:`multicopter.formulation.build` when
``Spec.limits`` is set), and :func:`limit_checks` evaluates the same limits on an exact
:class:`~multicopter.design.DesignPoint`, so that the MILP and exhaustive enumeration
(:func:`admissible_designs`, :func:`best_within_limits`) solve the same problem.

Which quantity each limit constrains, and the row that does it (``limit_*`` labels):

``limit_min_flight_time``
    flight time 60 C_b / I ≥ T_min at hover. Equivalent to x₂₁ ≤ 60 / T_min, but x₂₁ passes
    through the piecewise-linear n³ of eq. 60; the row is written on the hover n² instead
    (x₂₂…, exact: eqs. 19–21 are linear in the masses), using I = N_a C_p ρ D⁵ n³ / V:
    Σ_p (N_a C_p ρ D_p⁵)^(2/3) n²_p ≤ Σ_b (60 C_b V_b / T_min)^(2/3) δ_b.
``limit_max_time_constant``
    x₁₆ ≤ τ_max (x₁₆ is exact: one constant per triple, eqs. 35–40).
``limit_motor_current``
    ``hover`` (default): the armature current of each motor while hovering, i = T / K_t with
    the load torque T = C_p ρ n² D⁵ / 2π of eq. 3 (what :attr:`DesignPoint.motor_current_a`
    reports), against the motor's i_max of Table 5 read as a continuous rating:
    Σ_p (C_p ρ D_p⁵ / 2π) n²_p ≤ Σ_m K_t,m i_max,m δ_m.
    ``full-throttle``: the current of the motor at the full battery voltage (see
    :func:`full_throttle`), against i_max read as the burst rating.
``limit_motor_power``
    ``hover``: the power per propeller x₁₇ (eq. 63, taken as the motor's electric power as
    eq. 67 does) ≤ P_max of the selected motor, written exactly on n²:
    Σ_p (C_p ρ D_p⁵)^(2/3) n²_p ≤ Σ_m P_max,m^(2/3) δ_m.
    ``full-throttle``: the electric input V i at full throttle ≤ P_max.
``limit_battery_current``
    ``hover``: the total current x₁₈ = N_a x₁₇ / V (eqs. 67–69) ≤ B_max of the selected battery
    (Table 6), exactly on n²: Σ_p (N_a C_p ρ D_p⁵)^(2/3) n²_p ≤ Σ_b (B_max,b V_b)^(2/3) δ_b.
    ``full-throttle``: N_a times the full-throttle motor current ≤ B_max.
``limit_min_thrust_to_weight``
    N_a F_max / (g (x₁ + m_L)) ≥ r, with F_max the static thrust at full throttle (below).
``limit_max_price``
    x₃ ≤ price_max (eq. 18, propellers included).
``limit_max_mass``
    take-off mass x₁ + m_L ≤ m_max (x₁ of eq. 17 is the vehicle without payload).

Full throttle (:func:`full_throttle`): the motor at the battery voltage V of eq. 67 (the
datasheet B_V times the fitted voltage factor), at 100 % duty, in steady state, drives the
propeller at the speed where the motor torque K_t (V − K_e ω) / R_a (eqs. 4–6, K_e = K_t)
balances the load torque C_p ρ n² D⁵ / 2π (eq. 3); the thrust there (eq. 1) is F_max and the
current is drawn from the battery unchanged. One constant per (propeller, motor, battery), like
the time constants of eqs. 32–39; the rows reach it through the time-constant columns of
eq. 35, z_t = τ_t · δ_p δ_m δ_b (rule 4): at an integer point z_t / τ_t is 1 for the selected
triple and 0 for the others, so Σ_t (c_t / τ_t) z_t is the selected triple's constant c_t.

Every row is ≤ (or ≥) between a one-hot sum and a one-hot sum: no big-M is needed, the rows
hold exactly at integer points, and the MILP and the exact evaluator agree to rounding (the
piecewise-linear approximations do not enter). Components whose datasheet gives no limit
(an empty cell, infinity) get a coefficient at the largest value the catalog can produce, so
their term never binds.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Iterable, Sequence
from dataclasses import asdict, dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from milp import LinExpr, rules

from . import physics
from .assumptions import Assumptions
from .catalog import Battery, Catalog, Motor, Propeller
from .design import DesignPoint, best, enumerate_designs, hover_table
from .errors import UserInputError
from .validate import LIMIT_RANGES

if TYPE_CHECKING:
    from .formulation import Spec

OPERATING_POINTS = ("hover", "full-throttle")
"""Where the datasheet current and power limits are applied."""
DEFAULT_MAX_HOVER_THROTTLE = 1.0
"""The command line's flyability limit: hover within the pack voltage."""
MAX_HOVER_THROTTLE = LIMIT_RANGES["max_hover_throttle"].high
"""The largest --max-hover-throttle taken (a limit above that is a typing error)."""

LIMIT_LABELS = (
    "limit_min_flight_time",
    "limit_max_time_constant",
    "limit_motor_current",
    "limit_motor_power",
    "limit_battery_current",
    "limit_min_thrust_to_weight",
    "limit_max_price",
    "limit_max_mass",
    "limit_max_hover_throttle",
)
"""The row label of each limit, in the order of :class:`DesignLimits`' fields."""


def _plausible(value: float | None, field: str, flag: str) -> None:
    """A limit's value: None (not set) or a number in its plausible range."""
    LIMIT_RANGES[field].check_optional(value, flag)


def _point(value: str | None, flag: str) -> None:
    if value is not None and value not in OPERATING_POINTS:
        raise UserInputError(f"{flag} {value!r}: choose {' or '.join(OPERATING_POINTS)}")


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

    @property
    def active(self) -> list[str]:
        """The row labels of the limits that are set."""
        values = list(asdict(self).values())
        return [label for label, v in zip(LIMIT_LABELS, values, strict=True) if v is not None]

    def __bool__(self) -> bool:
        return bool(self.active)

    def describe(self) -> list[str]:
        """One line per limit that is set, in the designer's words."""
        out = []
        if self.min_flight_time_min is not None:
            out.append(f"flight time ≥ {self.min_flight_time_min:g} min")
        if self.max_time_constant_s is not None:
            out.append(f"time constant ≤ {self.max_time_constant_s * 1e3:g} ms")
        if self.motor_current is not None:
            out.append(f"motor current ≤ i_max ({self.motor_current})")
        if self.motor_power is not None:
            out.append(f"motor power ≤ P_max ({self.motor_power})")
        if self.battery_current is not None:
            out.append(f"battery current ≤ B_max ({self.battery_current})")
        if self.min_thrust_to_weight is not None:
            out.append(f"thrust-to-weight at full throttle ≥ {self.min_thrust_to_weight:g}")
        if self.max_price_usd is not None:
            out.append(f"price ≤ {self.max_price_usd:g} USD")
        if self.max_mass_kg is not None:
            out.append(f"take-off mass ≤ {self.max_mass_kg:g} kg")
        if self.max_hover_throttle is not None:
            out.append(f"hover throttle ≤ {100 * self.max_hover_throttle:g} % of the pack voltage")
        return out

    def to_json(self) -> dict[str, Any]:
        """The limits that are set, by field name."""
        return {k: v for k, v in asdict(self).items() if v is not None}


# --- command-line flags (shared by optimize, sweep and pareto) ---------------------------------


def add_limit_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the designer-limit flags to a sub-command's parser."""
    g = parser.add_argument_group("designer limits (each optional; see multicopter.constraints)")
    g.add_argument("--min-flight-time", type=float, metavar="MIN",
                   help="flight time at hover at least MIN minutes")
    g.add_argument("--max-time-constant", type=float, metavar="MS",
                   help="motor time constant (eqs. 32-40) at most MS milliseconds")
    for flag, what in (("--motor-current-limit", "the motor's i_max (Table 5)"),
                       ("--motor-power-limit", "the motor's P_max (Table 5)"),
                       ("--battery-current-limit", "the battery's B_max (Table 6)")):
        g.add_argument(flag, nargs="?", const="hover", choices=OPERATING_POINTS,
                       metavar="{hover,full-throttle}",
                       help=f"respect {what}, at hover (default) or at full throttle")
    g.add_argument("--min-thrust-to-weight", type=float, metavar="R",
                   help="full-throttle thrust of all actuators at least R times the weight")
    g.add_argument("--max-price", type=float, metavar="USD", help="price x3 at most USD")
    g.add_argument("--max-mass", type=float, metavar="KG",
                   help="take-off mass (x1 + payload) at most KG")
    g.add_argument("--max-hover-throttle", type=float, metavar="F", default=None,
                   help="hover voltage at most F times the pack voltage (default "
                   f"{DEFAULT_MAX_HOVER_THROTTLE:g}: every design must be able to hover; "
                   f"at most {MAX_HOVER_THROTTLE:g})")
    g.add_argument("--allow-unflyable", action="store_true",
                   help="drop the hover limit: the paper's model as printed, which admits "
                   "designs the pack cannot hold in hover")


def limits_from_args(args: argparse.Namespace) -> DesignLimits | None:
    """The :class:`DesignLimits` of parsed flags, or ``None`` when no limit is given.

    Raises
    ------
    UserInputError
        A value that is not a positive finite number, naming the flag.
    """
    tau_ms = getattr(args, "max_time_constant", None)
    throttle = getattr(args, "max_hover_throttle", None)
    if getattr(args, "allow_unflyable", False):
        if throttle is not None:
            raise UserInputError("--allow-unflyable drops the hover limit that "
                                 "--max-hover-throttle sets: give one of them")
    elif hasattr(args, "max_hover_throttle"):
        throttle = DEFAULT_MAX_HOVER_THROTTLE if throttle is None else throttle
    limits = DesignLimits(
        min_flight_time_min=getattr(args, "min_flight_time", None),
        max_time_constant_s=None if tau_ms is None else _ms_to_s(tau_ms),
        motor_current=getattr(args, "motor_current_limit", None),
        motor_power=getattr(args, "motor_power_limit", None),
        battery_current=getattr(args, "battery_current_limit", None),
        min_thrust_to_weight=getattr(args, "min_thrust_to_weight", None),
        max_price_usd=getattr(args, "max_price", None),
        max_mass_kg=getattr(args, "max_mass", None),
        max_hover_throttle=throttle,
    )
    return limits if limits else None


def _ms_to_s(ms: float) -> float:
    LIMIT_RANGES["max_time_constant_s"].scaled(1000.0, "ms").check(ms, "--max-time-constant")
    return ms / 1000.0


def check_actuators(n_actuators: Any, layout: str = "consistent", flag: str = "--actuators"
                    ) -> int:
    """Validate an N_a: an even integer >= 4 (4, 6, 8 only for the paper layout).

    Odd N_a would need another arm geometry (one actuator per arm, not through the centre);
    the formulation's eqs. 46–57 count two actuators per arm, so odd N_a are rejected. N_a = 2
    is rejected too (a fixed-pitch bicopter cannot control yaw; the evaluator refuses it).
    """
    if isinstance(n_actuators, bool) or not isinstance(n_actuators, int):
        raise UserInputError(f"{flag} {n_actuators!r}: must be an integer")
    if n_actuators < 4 or n_actuators % 2:
        raise UserInputError(
            f"{flag} {n_actuators}: must be an even number >= 4 (two actuators on each arm "
            "through the centre, eqs. 46-57; odd N_a would need another frame geometry)"
        )
    if layout == "paper" and n_actuators not in (4, 6, 8):
        raise UserInputError(
            f"{flag} {n_actuators}: the paper layout exists only for N_a = 4, 6, 8 (Table 4); "
            "use --layout consistent"
        )
    return n_actuators


# --- full throttle -----------------------------------------------------------------------------


@dataclass(frozen=True)
class FullThrottle:
    """The steady state of one actuator at 100 % duty on the battery voltage.

    Attributes
    ----------
    voltage_v : float
        V of eq. 67 (B_V times the assumed voltage factor).
    speed_rps : float
        n where K_t (V − K_e ω) / R_a = C_p ρ n² D⁵ / 2π.
    current_a : float
        Motor current (V − K_e ω) / R_a, also the battery current per motor.
    thrust_n : float
        F_max = C_t ρ n² D⁴ (eq. 1), per actuator.
    electric_power_w : float
        V · current, per motor.
    """

    voltage_v: float
    speed_rps: float
    current_a: float
    thrust_n: float
    electric_power_w: float


def full_throttle(propeller: Propeller, motor: Motor, battery: Battery,
                  assumptions: Assumptions) -> FullThrottle:
    """The full-throttle operating point of a (propeller, motor, battery), eqs. 1–6."""
    rho = assumptions.air_density_kg_m3
    volts = assumptions.current_voltage_factor * battery.voltage_v
    k, r = motor.kt_nm_per_a, motor.resistance_ohm
    # Load torque c ω² (eq. 3 with n = ω / 2π); k (V − k ω) / R = c ω² is the quadratic
    # c R ω² + k² ω − k V = 0, whose positive root is written without cancellation.
    c = float(physics.torque_nm(propeller.cp, rho, 1.0, propeller.diameter_m)) / physics.TWO_PI**2
    omega = 2.0 * k * volts / (k * k + math.sqrt(k**4 + 4.0 * c * r * k * volts))
    n = omega / physics.TWO_PI
    current = float(physics.motor_current_a(volts, k, omega, r))
    thrust = float(physics.thrust_n(propeller.ct, rho, n, propeller.diameter_m))
    return FullThrottle(volts, n, current, thrust, volts * current)


# --- exact evaluation of the limits ------------------------------------------------------------


@dataclass(frozen=True)
class LimitCheck:
    """One limit at one design: the value, the bound, and whether it holds."""

    label: str
    value: float
    bound: float
    upper: bool  # value <= bound (True) or value >= bound (False)

    @property
    def holds(self) -> bool:
        """Whether the design meets the limit."""
        return self.value <= self.bound if self.upper else self.value >= self.bound


def limit_checks(point: DesignPoint, catalog: Catalog, assumptions: Assumptions,
                 limits: DesignLimits | None) -> list[LimitCheck]:
    """Every limit that is set, evaluated exactly at one design (the MILP rows' mirror)."""
    if not limits:
        return []
    p = catalog.propeller(point.propeller)
    m = catalog.motor(point.motor)
    b = catalog.battery(point.battery)
    na = point.n_actuators
    ft: FullThrottle | None = None

    def at_full() -> FullThrottle:
        nonlocal ft
        if ft is None:
            ft = full_throttle(p, m, b, assumptions)
        return ft

    out = []
    if limits.min_flight_time_min is not None:
        out.append(LimitCheck(LIMIT_LABELS[0], point.flight_time_min,
                              limits.min_flight_time_min, upper=False))
    if limits.max_time_constant_s is not None:
        out.append(LimitCheck(LIMIT_LABELS[1], point.time_constant_s,
                              limits.max_time_constant_s, upper=True))
    if limits.motor_current is not None:
        value = point.motor_current_a if limits.motor_current == "hover" else at_full().current_a
        out.append(LimitCheck(LIMIT_LABELS[2], value, m.max_current_a, upper=True))
    if limits.motor_power is not None:
        value = (point.power_per_propeller_w if limits.motor_power == "hover"
                 else at_full().electric_power_w)
        out.append(LimitCheck(LIMIT_LABELS[3], value, m.max_power_w, upper=True))
    if limits.battery_current is not None:
        value = point.current_a if limits.battery_current == "hover" else na * at_full().current_a
        out.append(LimitCheck(LIMIT_LABELS[4], value, b.max_current_a, upper=True))
    if limits.min_thrust_to_weight is not None:
        ratio = na * at_full().thrust_n / point.lift_force_n
        out.append(LimitCheck(LIMIT_LABELS[5], ratio, limits.min_thrust_to_weight, upper=False))
    if limits.max_price_usd is not None:
        out.append(LimitCheck(LIMIT_LABELS[6], point.price_usd, limits.max_price_usd, upper=True))
    if limits.max_mass_kg is not None:
        out.append(LimitCheck(LIMIT_LABELS[7], point.total_mass_kg + point.payload_kg,
                              limits.max_mass_kg, upper=True))
    if limits.max_hover_throttle is not None:
        out.append(LimitCheck(LIMIT_LABELS[8], point.hover_throttle, limits.max_hover_throttle,
                              upper=True))
    return out


def within_limits(point: DesignPoint, catalog: Catalog, assumptions: Assumptions,
                  limits: DesignLimits | None) -> bool:
    """Whether a design meets every limit that is set (the paper's own constraints aside)."""
    return all(c.holds for c in limit_checks(point, catalog, assumptions, limits))


def admissible_designs(catalog: Catalog, assumptions: Assumptions, n_actuators: int,
                       payload_kg: float, limits: DesignLimits | None) -> list[DesignPoint]:
    """Every design that meets the paper's constraints (eqs. 41, 70–71) and the limits.

    Enumeration order as :func:`multicopter.design.enumerate_designs`.
    """
    return [
        d for d in enumerate_designs(catalog, assumptions, n_actuators, payload_kg)
        if d.feasible and within_limits(d, catalog, assumptions, limits)
    ]


def best_within_limits(catalog: Catalog, assumptions: Assumptions, spec: Spec
                       ) -> tuple[DesignPoint | None, list[DesignPoint]]:
    """The exact optimum of a spec under its limits, and its ties (``(None, [])`` if none)."""
    designs = admissible_designs(catalog, assumptions, spec.n_actuators, spec.payload_kg,
                                 spec.limits)
    if not designs:
        return None, []
    return best(designs, spec.objective)


# --- the rows -----------------------------------------------------------------------------------


def _one_hot_bound(values: Sequence[float], cap: float) -> list[float]:
    """A limit per component, an absent (infinite) one replaced by a bound that never binds."""
    return [v if math.isfinite(v) else cap for v in values]


def _require_some(values: Iterable[float], flag: str, column: str, catalog: Catalog) -> None:
    if not any(math.isfinite(v) for v in values):
        raise UserInputError(
            f"{flag}: no component of {catalog.source} gives {column} (the limit is empty)"
        )


def add_limit_rows(builder: Any, limits: DesignLimits) -> list[str]:
    """Write the rows of every limit that is set into a model under construction.

    Parameters
    ----------
    builder : multicopter.formulation._Builder
        The formulation's builder after eqs. 12–74 are written: its ``model``, ``layout``,
        ``x(k)``, ``block(key)``, ``_triples()``, catalog ``cat``, assumptions ``a`` and
        ``spec``.
    limits : DesignLimits

    Returns
    -------
    list of str
        The labels of the rows written.

    Raises
    ------
    UserInputError
        A datasheet limit is asked for and no component of the catalog states it.
    """
    return _LimitRows(builder, limits).write()


class _LimitRows:
    def __init__(self, builder: Any, limits: DesignLimits):
        self.b = builder
        self.model = builder.model
        self.limits = limits
        self.cat: Catalog = builder.cat
        self.a: Assumptions = builder.a
        self.na: int = builder.spec.n_actuators
        self.payload: float = builder.spec.payload_kg
        self.props = list(self.cat.propellers)
        self.motors = list(self.cat.motors)
        self.batteries = list(self.cat.batteries)
        self.n2 = builder.block("n2_per_prop")
        self.P = builder.block("prop_select")
        self.M = builder.block("motor_select")
        self.B = builder.block("battery_select")
        self.rho = self.a.air_density_kg_m3
        self.volts = [self.a.current_voltage_factor * b.voltage_v for b in self.batteries]
        from .formulation import MS_PER_S  # imported here: formulation imports this module

        self.ms_per_s = MS_PER_S  # the time-constant columns x16, x49… are in ms
        self._triple_cache: list[tuple[Any, FullThrottle, float]] | None = None
        self.labels: list[str] = []

    def write(self) -> list[str]:
        L = self.limits
        if L.min_flight_time_min is not None:
            self.min_flight_time(L.min_flight_time_min)
        if L.max_time_constant_s is not None:
            tau = L.max_time_constant_s
            self.row(self.b.x(16), "<=", tau * self.ms_per_s, LIMIT_LABELS[1],
                     f"designer limit: time constant ≤ {tau * 1e3:g} ms (x16 of eq. 40 ≤ τ_max)")
        if L.motor_current is not None:
            self.motor_current(L.motor_current)
        if L.motor_power is not None:
            self.motor_power(L.motor_power)
        if L.battery_current is not None:
            self.battery_current(L.battery_current)
        if L.min_thrust_to_weight is not None:
            self.thrust_to_weight(L.min_thrust_to_weight)
        if L.max_price_usd is not None:
            self.row(self.b.x(3), "<=", L.max_price_usd, LIMIT_LABELS[6],
                     f"designer limit: price ≤ {L.max_price_usd:g} USD (x3 of eq. 18)")
        if L.max_mass_kg is not None:
            m = L.max_mass_kg
            self.row(self.b.x(1), "<=", m - self.payload, LIMIT_LABELS[7],
                     f"designer limit: take-off mass x1 + m_L ≤ {m:g} kg (x1 of eq. 17, "
                     f"m_L = {self.payload:g} kg)")
        if L.max_hover_throttle is not None:
            self.hover_throttle(L.max_hover_throttle)
        return self.labels

    # -- helpers --

    def row(self, lhs: Any, sense: str, rhs: Any, label: str, provenance: str,
            meta: dict[str, Any] | None = None) -> None:
        self.model.add_row(lhs, sense, rhs, label=label, provenance=provenance,
                           meta={"family": "designer limit", **(meta or {})})
        self.labels.append(label)

    def hover_n2(self, coefficients: Sequence[float]) -> LinExpr:
        """Σ_p c_p n²_p over the per-propeller hover speeds squared (x22… of eqs. 20–21)."""
        return LinExpr.sum(c * z for c, z in zip(coefficients, self.n2, strict=True))

    def max_of(self, expr: LinExpr) -> float:
        """The largest value of a one-hot sum Σ c_p n²_p (one n²_p is nonzero)."""
        return max(c * self.model.bounds(j)[1] for j, c in expr.terms.items())

    def triples(self) -> list[tuple[Any, FullThrottle, float]]:
        """(time-constant column z_t, full-throttle point, τ_t) per triple, eq. 35's order."""
        if self._triple_cache is None:
            if "time_constant" not in self.b.layout.blocks:
                # The compact layout's time constants are per (propeller, motor) pair: no
                # column is τ_t for exactly one triple t, so Σ_t (c_t / τ_t) z_t has no
                # counterpart there (forbidding the violating triples would be exact).
                raise UserInputError(
                    f"the full-throttle limits and --min-thrust-to-weight are written through "
                    f"the per-triple time-constant columns of eq. 35, which the "
                    f"{self.b.layout.name} layout does not have: use --layout consistent"
                )
            zs = self.b.block("time_constant")
            out = []
            for z, (p, m, b) in zip(zs, self.b._triples(), strict=True):
                # The same value that wrote z_t's rule-4 rows, so z_t / τ_t is 0 or 1.
                tau = self.b._tau_ms(p, m, b)  # z_t in ms
                out.append((z, full_throttle(p, m, b, self.a), tau))
            self._triple_cache = out
        return self._triple_cache

    def selected_constant(self, values: Sequence[float]) -> LinExpr:
        """Σ_t (c_t / τ_t) z_t: the selected triple's constant c_t at an integer point."""
        return LinExpr.sum((c / tau) * z for (z, _, tau), c in
                           zip(self.triples(), values, strict=True))

    # -- the limits --

    def min_flight_time(self, t_min: float) -> None:
        # I ≤ 60 C / T  ⇔  N_a C_p ρ D⁵ n³ ≤ 60 C V / T  ⇔  (N_a C_p ρ D⁵)^(2/3) n² ≤ (…)^(2/3)
        lhs = self.hover_n2([(self.na * p.cp * self.rho * p.diameter_m**5) ** (2 / 3)
                             for p in self.props])
        rhs = LinExpr.sum((60.0 * b.capacity_ah * v / t_min) ** (2 / 3) * d
                          for b, v, d in zip(self.batteries, self.volts, self.B, strict=True))
        self.row(lhs - rhs, "<=", 0.0, LIMIT_LABELS[0],
                 f"designer limit: flight time ≥ {t_min:g} min, i.e. x21 ≤ 60/T_min = "
                 f"{60.0 / t_min:.6g} 1/h (eqs. 72–74), written exactly on the hover n² "
                 "(x22…, eqs. 20–21) as (N_a C_p ρ D⁵)^(2/3) n² ≤ (60 C_b V_b / T_min)^(2/3) "
                 "δ_b, so the n³ approximation of eq. 60 does not enter")

    def motor_current(self, point: str) -> None:
        _require_some((m.max_current_a for m in self.motors), "--motor-current-limit",
                      "max_current_a", self.cat)
        if point == "hover":
            # the load torque of eq. 3 is linear in n²: T = (C_p ρ D⁵ / 2π) n²
            lhs = self.hover_n2([float(physics.torque_nm(p.cp, self.rho, 1.0, p.diameter_m))
                                 for p in self.props])
            cap = self.max_of(lhs)
            limits = _one_hot_bound([m.max_current_a for m in self.motors],
                                    max(cap / m.kt_nm_per_a for m in self.motors))
            rhs = LinExpr.sum(m.kt_nm_per_a * i * d
                              for m, i, d in zip(self.motors, limits, self.M, strict=True))
            what = ("hover armature current T/K_t ≤ i_max of the selected motor (Table 5): "
                    "torque C_p ρ D⁵ n²/2π (eq. 3) over x22… ≤ Σ K_t,m i_max,m δ_m (eq. 6)")
        else:
            values = [ft.current_a for _, ft, _ in self.triples()]
            lhs = self.selected_constant(values)
            limits = _one_hot_bound([m.max_current_a for m in self.motors], max(values))
            rhs = LinExpr.sum(i * d for i, d in zip(limits, self.M, strict=True))
            what = ("full-throttle motor current (eqs. 3–6 at the battery voltage of eq. 67) "
                    "≤ i_max of the selected motor (Table 5), one constant per triple reached "
                    "through the time-constant columns of eq. 35 (Σ_t i_t/τ_t z_t)")
        self.row(lhs - rhs, "<=", 0.0, LIMIT_LABELS[2], f"designer limit: {what}",
                 {"operating_point": point})

    def motor_power(self, point: str) -> None:
        _require_some((m.max_power_w for m in self.motors), "--motor-power-limit",
                      "max_power_w", self.cat)
        if point == "hover":
            lhs = self.hover_n2([(p.cp * self.rho * p.diameter_m**5) ** (2 / 3)
                                 for p in self.props])
            cap = self.max_of(lhs)
            limits = _one_hot_bound([m.max_power_w for m in self.motors], cap**1.5)
            rhs = LinExpr.sum(w ** (2 / 3) * d for w, d in zip(limits, self.M, strict=True))
            what = ("hover power per propeller x17 = C_p ρ D⁵ n³ (eqs. 61–63) ≤ P_max of the "
                    "selected motor (Table 5), written exactly on the hover n² (x22…) as "
                    "(C_p ρ D⁵)^(2/3) n² ≤ Σ P_max,m^(2/3) δ_m")
        else:
            values = [ft.electric_power_w for _, ft, _ in self.triples()]
            lhs = self.selected_constant(values)
            limits = _one_hot_bound([m.max_power_w for m in self.motors], max(values))
            rhs = LinExpr.sum(w * d for w, d in zip(limits, self.M, strict=True))
            what = ("full-throttle electric power V·i per motor (eqs. 3–6) ≤ P_max of the "
                    "selected motor (Table 5), through the time-constant columns of eq. 35")
        self.row(lhs - rhs, "<=", 0.0, LIMIT_LABELS[3], f"designer limit: {what}",
                 {"operating_point": point})

    def battery_current(self, point: str) -> None:
        _require_some((b.max_current_a for b in self.batteries), "--battery-current-limit",
                      "max_current_a", self.cat)
        if point == "hover":
            lhs = self.hover_n2([(self.na * p.cp * self.rho * p.diameter_m**5) ** (2 / 3)
                                 for p in self.props])
            cap = self.max_of(lhs)
            rhs = LinExpr.sum(
                (b.max_current_a * v) ** (2 / 3) * d if math.isfinite(b.max_current_a)
                else cap * d
                for b, v, d in zip(self.batteries, self.volts, self.B, strict=True)
            )
            what = ("hover current x18 = N_a x17 / V (eqs. 67–69) ≤ B_max of the selected "
                    "battery (Table 6), written exactly on the hover n² (x22…) as "
                    "(N_a C_p ρ D⁵)^(2/3) n² ≤ Σ (B_max,b V_b)^(2/3) δ_b")
        else:
            values = [self.na * ft.current_a for _, ft, _ in self.triples()]
            lhs = self.selected_constant(values)
            limits = _one_hot_bound([b.max_current_a for b in self.batteries], max(values))
            rhs = LinExpr.sum(i * d for i, d in zip(limits, self.B, strict=True))
            what = ("full-throttle battery current N_a·i (eqs. 3–6) ≤ B_max of the selected "
                    "battery (Table 6), through the time-constant columns of eq. 35")
        self.row(lhs - rhs, "<=", 0.0, LIMIT_LABELS[4], f"designer limit: {what}",
                 {"operating_point": point})

    def thrust_to_weight(self, ratio: float) -> None:
        lhs = self.selected_constant([self.na * ft.thrust_n for _, ft, _ in self.triples()])
        self.row(lhs - ratio * self.b.x(4), ">=", 0.0, LIMIT_LABELS[5],
                 f"designer limit: thrust-to-weight at full throttle ≥ {ratio:g}: N_a F_max "
                 "(eq. 1 at the full-throttle speed of eqs. 3–6, one constant per triple, "
                 f"through the time-constant columns of eq. 35) ≥ {ratio:g}·x4 (eq. 19)")

    def hover_throttle(self, limit: float) -> None:
        """One row per (propeller, motor) forbidding the batteries it cannot hover on.

        The hover throttle is one constant per triple (the hover thrust depends on the whole
        design's mass), so the exact rule is a list of forbidden triples. Batteries are one-hot
        (eq. 14), so the triples of one (p, m) pair go in one row,
        δ_p + δ_m + Σ_{b too weak} δ_b ≤ 2 (:func:`milp.rules.forbid_combination`): no big-M,
        exact at every boolean point, at most P·M rows in every layout.
        """
        throttle = self.b.hover.throttle
        for i, p in enumerate(self.props):
            for j, m in enumerate(self.motors):
                weak = [self.B[k] for k in np.flatnonzero(throttle[i, j] > limit)]
                label = f"{LIMIT_LABELS[8]}[p{p.number}m{m.number}]"
                row = rules.forbid_combination(
                    self.model, [self.P[i], self.M[j]], weak, label=label,
                    meta={"family": "designer limit"},
                    provenance=f"designer limit: hover throttle ≤ {limit:g} (the hover voltage "
                    "of eqs. 4–6 over the pack voltage of eq. 67): propeller "
                    f"{p.number} with motor {m.number} cannot hover on batteries "
                    + ", ".join(str(int(k) + 1) for k in np.flatnonzero(throttle[i, j] > limit)))
                if row >= 0:
                    self.labels.append(label)


def hover_diagnosis(catalog: Catalog, assumptions: Assumptions, spec: Spec) -> str | None:
    """One line when no design of the catalog can hover within the spec's throttle limit."""
    limit = spec.limits.max_hover_throttle if spec.limits else None
    if limit is None:
        return None
    throttle = hover_table(catalog, assumptions, spec.n_actuators, spec.payload_kg).throttle
    least = float(throttle.min())
    if least <= limit:
        return None
    p, m, b = (int(v) + 1 for v in np.unravel_index(int(np.argmin(throttle)), throttle.shape))
    return (f"no design can hover at {spec.payload_kg:g} kg with N_a = {spec.n_actuators}: the "
            f"best, ({p}, {m}, {b}), needs {100 * least:.0f} % throttle (limit "
            f"{100 * limit:g} %)")
