"""The designer limits as MILP rows (``limit_*`` labels), written at the end of the build.

:func:`add_limit_rows` writes the row of every limit of a
:class:`~multicopter.constraints.DesignLimits` that is set, on the columns a
:class:`LimitColumns` names (the formulation makes one after eqs. 12–74 are written). Each row
mirrors :func:`multicopter.limit_checks.limit_checks`, so the MILP and the enumeration solve
the same problem:

``limit_min_flight_time``
    flight time 60 C_b / I ≥ T_min at hover. Equivalent to x₂₁ ≤ 60 / T_min, but x₂₁ passes
    through the piecewise-linear n³ of eq. 60; the row is written on the hover n² instead
    (x₂₂…, exact: eqs. 19–21 are linear in the masses), using I = N_a C_p ρ D⁵ n³ / V:
    Σ_p (N_a C_p ρ D_p⁵)^(2/3) n²_p ≤ Σ_b (60 C_b V_b / T_min)^(2/3) δ_b.
``limit_max_time_constant``
    x₁₆ ≤ τ_max.
``limit_motor_current``
    ``hover``: Σ_p (C_p ρ D_p⁵ / 2π) n²_p ≤ Σ_m K_t,m i_max,m δ_m (the load torque of eq. 3
    over K_t). ``full-throttle``: Σ_t (i_t / τ_t) z_t ≤ Σ_m i_max,m δ_m (below).
``limit_motor_power``
    ``hover``: Σ_p (C_p ρ D_p⁵)^(2/3) n²_p ≤ Σ_m P_max,m^(2/3) δ_m (x₁₇ of eq. 63, exactly on
    n²). ``full-throttle``: the electric input V i at full throttle ≤ P_max.
``limit_battery_current``
    ``hover``: Σ_p (N_a C_p ρ D_p⁵)^(2/3) n²_p ≤ Σ_b (B_max,b V_b)^(2/3) δ_b (x₁₈ of
    eqs. 67–69, exactly on n²). ``full-throttle``: N_a times the full-throttle current ≤ B_max.
``limit_min_thrust_to_weight``
    N_a F_max ≥ r x₄ (eq. 19), F_max at full throttle.
``limit_max_price``, ``limit_max_mass``
    x₃ ≤ price_max; x₁ ≤ m_max − m_L.
``limit_max_hover_throttle[pNmM]``
    one :func:`milp.rules.forbid_combination` row per (propeller, motor) pair.

Full throttle (:func:`multicopter.physics.full_throttle`) is one constant c_t per (propeller,
motor, battery), like the time constants of eqs. 32–39; the rows reach it through the
time-constant columns of eq. 35, z_t = τ_t · δ_p δ_m δ_b (rule 4): at an integer point z_t / τ_t
is 1 for the selected triple and 0 for the others, so Σ_t (c_t / τ_t) z_t is the selected
triple's constant c_t.

Every row is ≤ (or ≥) between a one-hot sum and a one-hot sum: no big-M is needed, the rows
hold exactly at integer points, and the MILP and the exact evaluator agree to rounding (the
piecewise-linear approximations do not enter). Components whose datasheet gives no limit (an
empty cell, infinity) get a coefficient at the largest value the catalog can produce, so their
term never binds.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from milp import LinExpr, Model, Var, rules

from . import physics
from .assumptions import Assumptions
from .catalog import Battery, Catalog, Motor, Propeller
from .constraints import LIMIT_LABELS, DesignLimits
from .design import design_block, full_throttle_point
from .errors import UserInputError
from .limit_checks import cells_outside_range, limit_mask


@dataclass
class TripleColumn:
    """One per-triple time-constant column z_t of eq. 35 and the τ_t its rule 4 was written
    with (in the column's units), so that z_t / τ_t is 0 or 1 at an integer point."""

    column: Var
    propeller: Propeller
    motor: Motor
    battery: Battery
    tau: float


@dataclass
class LimitColumns:
    """What the limit rows are written on: a formulation's columns and constants.

    Attributes
    ----------
    model : Model
        The model under construction (eqs. 12–74 written).
    catalog, assumptions : Catalog, Assumptions
        As the formulation's.
    n_actuators : int
        N_a.
    payload_kg : float
        m_L.
    take_off_mass, price, lift_force, time_constant : Var
        x₁ (eq. 17), x₃ (eq. 18), x₄ (eq. 19), x₁₆ (eq. 40).
    time_constant_per_s : float
        The model's units of x₁₆ per second.
    n2_per_prop : list of Var
        x₂₂… (eqs. 20–21): n² if propeller p is selected.
    prop_select, motor_select, battery_select : list of Var
        δ_p, δ_m, δ_b.
    hover_throttle : numpy.ndarray
        (P, M, B): every design's hover throttle.
    triples : list of TripleColumn or None
        The per-triple time-constant columns, in eq. 35's order; None in a layout without
        them (the compact one), where the full-throttle limits cannot be written.
    layout : str
        The layout's name, for the message when ``triples`` is None.
    """

    model: Model
    catalog: Catalog
    assumptions: Assumptions
    n_actuators: int
    payload_kg: float
    take_off_mass: Var
    price: Var
    lift_force: Var
    time_constant: Var
    time_constant_per_s: float
    n2_per_prop: list[Var]
    prop_select: list[Var]
    motor_select: list[Var]
    battery_select: list[Var]
    hover_throttle: np.ndarray
    triples: list[TripleColumn] | None
    layout: str


def _one_hot_bound(values: Sequence[float], cap: float) -> list[float]:
    """A limit per component, an absent (infinite) one replaced by a bound that never binds."""
    return [v if math.isfinite(v) else cap for v in values]


def _require_some(values: Iterable[float], flag: str, column: str, catalog: Catalog) -> None:
    if not any(math.isfinite(v) for v in values):
        raise UserInputError(
            f"{flag}: no component of {catalog.source} gives {column} (the limit is empty)"
        )


def add_limit_rows(limits: DesignLimits, columns: LimitColumns) -> list[str]:
    """Write the rows of every limit that is set into a model under construction.

    Parameters
    ----------
    limits : DesignLimits
    columns : LimitColumns
        The columns and constants of the formulation.

    Returns
    -------
    list of str
        The labels of the rows written.

    Raises
    ------
    UserInputError
        A datasheet limit is asked for and no component of the catalog states it.
    """
    return _LimitRows(limits, columns).write()


class _LimitRows:
    def __init__(self, limits: DesignLimits, columns: LimitColumns):
        self.cols = columns
        self.model = columns.model
        self.limits = limits
        self.catalog = columns.catalog
        self.assumptions = columns.assumptions
        self.na = columns.n_actuators
        self.payload = columns.payload_kg
        self.props = list(self.catalog.propellers)
        self.motors = list(self.catalog.motors)
        self.batteries = list(self.catalog.batteries)
        self.n2 = columns.n2_per_prop
        self.prop_select = columns.prop_select
        self.motor_select = columns.motor_select
        self.battery_select = columns.battery_select
        self.rho = self.assumptions.air_density_kg_m3
        self.volts = [self.assumptions.current_voltage_factor * b.voltage_v for b in self.batteries]
        self._full_throttle: list[tuple[Var, physics.FullThrottle, float]] | None = None
        self.labels: list[str] = []

    def write(self) -> list[str]:
        """The rows of each limit that is set, in the order of the limits' fields."""
        writers: dict[str, Callable[[Any], None]] = {
            "min_flight_time_min": self.min_flight_time,
            "max_time_constant_s": self.max_time_constant,
            "motor_current": self.motor_current,
            "motor_power": self.motor_power,
            "battery_current": self.battery_current,
            "min_thrust_to_weight": self.thrust_to_weight,
            "max_price_usd": self.max_price,
            "max_mass_kg": self.max_mass,
            "max_hover_throttle": self.hover_throttle,
            "cell_range": lambda _on: self.cell_range(),
            "propeller_speed": lambda _on: self.propeller_speed(),
        }
        for name, value in self.limits.set_items():
            writers[name](value)
        return self.labels

    # -- helpers --

    def row(self, lhs: Any, sense: str, rhs: Any, label: str, words: str, details: str,
            meta: dict[str, Any] | None = None) -> None:
        """A limit's row: ``words`` are the limit as the designer says it (kept in
        ``meta["limit"]``), ``details`` how the row writes it."""
        self.model.add_row(lhs, sense, rhs, label=label,
                           provenance=f"designer limit: {words}{details}",
                           meta={"family": "designer limit", "limit": words, **(meta or {})})
        self.labels.append(label)

    def hover_n2(self, coefficients: Sequence[float]) -> LinExpr:
        """Σ_p c_p n²_p over the per-propeller hover speeds squared (x22… of eqs. 20–21)."""
        return LinExpr.sum(c * z for c, z in zip(coefficients, self.n2, strict=True))

    def max_of(self, expr: LinExpr) -> float:
        """The largest value of a one-hot sum Σ c_p n²_p (one n²_p is nonzero)."""
        return max(c * self.model.bounds(j)[1] for j, c in expr.terms.items())

    def triples(self) -> list[tuple[Var, physics.FullThrottle, float]]:
        """(time-constant column z_t, full-throttle point, τ_t) per triple, eq. 35's order."""
        if self._full_throttle is None:
            if self.cols.triples is None:
                raise ValueError("no per-triple columns: use forbid_triples")
            self._full_throttle = [
                (t.column, full_throttle_point(t.propeller, t.motor, t.battery,
                                               self.assumptions, self.na), t.tau)
                for t in self.cols.triples]
        return self._full_throttle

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
                          for b, v, d in zip(self.batteries, self.volts, self.battery_select,
                                             strict=True))
        self.row(lhs - rhs, "<=", 0.0, LIMIT_LABELS.min_flight_time_min,
                 f"flight time ≥ {t_min:g} min", ", i.e. x21 ≤ 60/T_min = "
                 f"{60.0 / t_min:.6g} 1/h (eqs. 72–74), written exactly on the hover n² "
                 "(x22…, eqs. 20–21) as (N_a C_p ρ D⁵)^(2/3) n² ≤ (60 C_b V_b / T_min)^(2/3) "
                 "δ_b, so the n³ approximation of eq. 60 does not enter")

    def max_time_constant(self, tau: float) -> None:
        """x16 ≤ τ_max: the time constant's column is exact (one constant per triple)."""
        self.row(self.cols.time_constant, "<=", tau * self.cols.time_constant_per_s,
                 LIMIT_LABELS.max_time_constant_s, f"time constant ≤ {tau * 1e3:g} ms",
                 " (x16 of eq. 40 ≤ τ_max)")

    def max_price(self, usd: float) -> None:
        """x3 ≤ the price limit."""
        self.row(self.cols.price, "<=", usd, LIMIT_LABELS.max_price_usd,
                 f"price ≤ {usd:g} USD", " (x3 of eq. 18)")

    def max_mass(self, mass: float) -> None:
        """x1 ≤ the take-off mass limit less the payload."""
        self.row(self.cols.take_off_mass, "<=", mass - self.payload, LIMIT_LABELS.max_mass_kg,
                 f"take-off mass x1 + m_L ≤ {mass:g} kg", " (x1 of eq. 17, "
                 f"m_L = {self.payload:g} kg)")

    def motor_current(self, point: str) -> None:
        _require_some((motor.max_current_a for motor in self.motors), "--motor-current-limit",
                      "max_current_a", self.catalog)
        if point == "hover":
            # the load torque of eq. 3 is linear in n²: T = (C_p ρ D⁵ / 2π) n²
            lhs = self.hover_n2([float(physics.torque_nm(p.cp, self.rho, 1.0, p.diameter_m))
                                 for p in self.props])
            cap = self.max_of(lhs)
            limits = _one_hot_bound([motor.max_current_a for motor in self.motors],
                                    max(cap / motor.kt_nm_per_a for motor in self.motors))
            rhs = LinExpr.sum(motor.kt_nm_per_a * i * d for motor, i, d in
                              zip(self.motors, limits, self.motor_select, strict=True))
            what = ("hover armature current T/K_t ≤ i_max of the selected motor",
                    " (Table 5): "
                    "torque C_p ρ D⁵ n²/2π (eq. 3) over x22… ≤ Σ K_t,m i_max,m δ_m (eq. 6)")
        elif self.cols.triples is None:
            return self.forbid_triples(LIMIT_LABELS.motor_current,
                                       "full-throttle motor current ≤ i_max "
                                       "of the selected motor (Table 5)",
                                       DesignLimits(motor_current=point))
        else:
            values = [ft.current_a for _, ft, _ in self.triples()]
            lhs = self.selected_constant(values)
            limits = _one_hot_bound([motor.max_current_a for motor in self.motors], max(values))
            rhs = LinExpr.sum(i * d for i, d in zip(limits, self.motor_select, strict=True))
            what = ("full-throttle motor current", " (eqs. 3–6 at the battery voltage of eq. 67) "
                    "≤ i_max of the selected motor (Table 5), one constant per triple reached "
                    "through the time-constant columns of eq. 35 (Σ_t i_t/τ_t z_t)")
        self.row(lhs - rhs, "<=", 0.0, LIMIT_LABELS.motor_current, *what,
                 {"operating_point": point})

    def motor_power(self, point: str) -> None:
        _require_some((motor.max_power_w for motor in self.motors), "--motor-power-limit",
                      "max_power_w", self.catalog)
        if point == "hover":
            lhs = self.hover_n2([(p.cp * self.rho * p.diameter_m**5) ** (2 / 3)
                                 for p in self.props])
            cap = self.max_of(lhs)
            limits = _one_hot_bound([motor.max_power_w for motor in self.motors], cap**1.5)
            rhs = LinExpr.sum(w ** (2 / 3) * d
                              for w, d in zip(limits, self.motor_select, strict=True))
            what = ("hover power per propeller x17 = C_p ρ D⁵ n³",
                    " (eqs. 61–63) ≤ P_max of the "
                    "selected motor (Table 5), written exactly on the hover n² (x22…) as "
                    "(C_p ρ D⁵)^(2/3) n² ≤ Σ P_max,m^(2/3) δ_m")
        elif self.cols.triples is None:
            return self.forbid_triples(LIMIT_LABELS.motor_power,
                                       "full-throttle electric power V·i per "
                                       "motor ≤ P_max of the selected motor (Table 5)",
                                       DesignLimits(motor_power=point))
        else:
            values = [ft.electric_power_w for _, ft, _ in self.triples()]
            lhs = self.selected_constant(values)
            limits = _one_hot_bound([motor.max_power_w for motor in self.motors], max(values))
            rhs = LinExpr.sum(w * d for w, d in zip(limits, self.motor_select, strict=True))
            what = ("full-throttle electric power V·i per motor", " (eqs. 3–6) ≤ P_max of the "
                    "selected motor (Table 5), through the time-constant columns of eq. 35")
        self.row(lhs - rhs, "<=", 0.0, LIMIT_LABELS.motor_power, *what,
                 {"operating_point": point})

    def battery_current(self, point: str) -> None:
        _require_some((b.max_current_a for b in self.batteries), "--battery-current-limit",
                      "max_current_a", self.catalog)
        if point == "hover":
            lhs = self.hover_n2([(self.na * p.cp * self.rho * p.diameter_m**5) ** (2 / 3)
                                 for p in self.props])
            cap = self.max_of(lhs)
            rhs = LinExpr.sum(
                (b.max_current_a * v) ** (2 / 3) * d if math.isfinite(b.max_current_a)
                else cap * d
                for b, v, d in zip(self.batteries, self.volts, self.battery_select, strict=True)
            )
            what = ("hover current x18 = N_a x17 / V", " (eqs. 67–69) ≤ B_max of the selected "
                    "battery (Table 6), written exactly on the hover n² (x22…) as "
                    "(N_a C_p ρ D⁵)^(2/3) n² ≤ Σ (B_max,b V_b)^(2/3) δ_b")
        elif self.cols.triples is None:
            return self.forbid_triples(LIMIT_LABELS.battery_current,
                                       "full-throttle battery current N_a·i ≤ "
                                       "B_max of the selected battery (Table 6)",
                                       DesignLimits(battery_current=point))
        else:
            values = [self.na * ft.current_a for _, ft, _ in self.triples()]
            lhs = self.selected_constant(values)
            limits = _one_hot_bound([b.max_current_a for b in self.batteries], max(values))
            rhs = LinExpr.sum(i * d for i, d in zip(limits, self.battery_select, strict=True))
            what = ("full-throttle battery current N_a·i", " (eqs. 3–6) ≤ B_max of the selected "
                    "battery (Table 6), through the time-constant columns of eq. 35")
        self.row(lhs - rhs, "<=", 0.0, LIMIT_LABELS.battery_current, *what,
                 {"operating_point": point})

    def thrust_to_weight(self, ratio: float) -> None:
        if self.cols.triples is None:
            return self.forbid_triples(LIMIT_LABELS.min_thrust_to_weight,
                                       f"thrust-to-weight at full throttle ≥ "
                                       f"{ratio:g}", DesignLimits(min_thrust_to_weight=ratio))
        lhs = self.selected_constant([self.na * ft.thrust_n for _, ft, _ in self.triples()])
        self.row(lhs - ratio * self.cols.lift_force, ">=", 0.0, LIMIT_LABELS.min_thrust_to_weight,
                 f"thrust-to-weight at full throttle ≥ {ratio:g}: N_a F_max", " "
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
        throttle = self.cols.hover_throttle
        for i, p in enumerate(self.props):
            for j, motor in enumerate(self.motors):
                weak = [self.battery_select[k] for k in np.flatnonzero(throttle[i, j] > limit)]
                label = f"{LIMIT_LABELS.max_hover_throttle}[p{p.number}m{motor.number}]"
                words = f"hover throttle ≤ {limit:g}"
                row = rules.forbid_combination(
                    self.model, [self.prop_select[i], self.motor_select[j]], weak, label=label,
                    meta={"family": "designer limit", "limit": words},
                    provenance=f"designer limit: {words} (the hover voltage "
                    "of eqs. 4–6 over the pack voltage of eq. 67): propeller "
                    f"{p.number} with motor {motor.number} cannot hover on batteries "
                    + ", ".join(str(int(k) + 1) for k in np.flatnonzero(throttle[i, j] > limit)))
                if row >= 0:
                    self.labels.append(label)

    def cell_range(self) -> None:
        """One row per motor with a rated cell range forbidding the packs outside it:
        δ_m + Σ_{b outside} δ_b ≤ 1 (batteries are one-hot, eq. 14)."""
        for j, motor in enumerate(self.motors):
            outside = [k for k, b in enumerate(self.batteries)
                       if cells_outside_range(motor, b) > 0]
            label = f"{LIMIT_LABELS.cell_range}[m{motor.number}]"
            words = "pack cells within the motor's rated range"
            row = rules.forbid_combination(
                self.model, [self.motor_select[j]], [self.battery_select[k] for k in outside],
                label=label, meta={"family": "designer limit", "limit": words},
                provenance=f"designer limit: {words}: motor {motor.number} is rated "
                f"{motor.min_cells}-{motor.max_cells} cells, batteries "
                + ", ".join(str(k + 1) for k in outside) + " are not")
            if row >= 0:
                self.labels.append(label)

    def propeller_speed(self) -> None:
        _require_some((p.max_rpm if p.max_rpm is not None else math.inf for p in self.props),
                      "--propeller-speed-limit", "max_rpm", self.catalog)
        if self.cols.triples is None:
            return self.forbid_triples(LIMIT_LABELS.propeller_speed, "full-throttle speed ≤ the "
                                       "propeller's max_rpm", DesignLimits(propeller_speed=True))
        values = [60.0 * ft.speed_rps for _, ft, _ in self.triples()]
        lhs = self.selected_constant(values)
        limits = _one_hot_bound([p.max_rpm if p.max_rpm is not None else math.inf
                                 for p in self.props], max(values))
        rhs = LinExpr.sum(r * d for r, d in zip(limits, self.prop_select, strict=True))
        self.row(lhs - rhs, "<=", 0.0, LIMIT_LABELS.propeller_speed,
                 "full-throttle speed ≤ max_rpm of the selected propeller",
                 " (eqs. 3–6 at full throttle, one constant per triple "
                 "reached through the time-constant columns of eq. 35: Σ_t rpm_t/τ_t z_t ≤ "
                 "Σ_p max_rpm_p δ_p)")

    def forbid_triples(self, label: str, words: str, limit: DesignLimits) -> None:
        """A full-throttle limit in a layout without per-triple columns (the compact one): the
        triples that break it (:func:`multicopter.limit_checks.limit_terms` on every design's
        arrays, the same spelling as the exact check) forbidden, one row per (propeller,
        motor) pair, δ_p + δ_m + Σ_{b breaking} δ_b ≤ 2: no big-M, exact at every boolean
        point, at most P·M rows."""
        arrays = design_block(self.catalog, self.assumptions, self.na, self.payload,
                              *(np.arange(len(c)) for c in (self.props, self.motors,
                                                            self.batteries)))
        breaks = ~limit_mask(arrays, self.assumptions, limit)
        for i, p in enumerate(self.props):
            for j, motor in enumerate(self.motors):
                bad = np.flatnonzero(breaks[i, j])
                row_label = f"{label}[p{p.number}m{motor.number}]"
                row = rules.forbid_combination(
                    self.model, [self.prop_select[i], self.motor_select[j]],
                    [self.battery_select[k] for k in bad], label=row_label,
                    meta={"family": "designer limit", "limit": words},
                    provenance=f"designer limit: {words}: propeller {p.number} with motor "
                    f"{motor.number} breaks it on batteries "
                    + ", ".join(str(int(k) + 1) for k in bad) + " (the exact full-throttle "
                    "check, one row per pair: this layout has no per-triple columns)")
                if row >= 0:
                    self.labels.append(row_label)
