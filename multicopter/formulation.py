"""The paper's MILP (eqs. 12–74) as explicit labeled rows over the Table 4 index layout.

:func:`build` assembles one model for one N_a, payload and objective: the
columns of eq. 11 in the order of :mod:`multicopter.layout`, each row labeled
with its equation (``eq20[p3].r2``) and its provenance naming the equation
and the big-M rule that wrote it. Constants that the paper does not state
come from :class:`multicopter.assumptions.Assumptions`; the time constants of
eqs. 32–39 and every other formula come from :mod:`multicopter.physics` and
:mod:`multicopter.design` (one place for each formula).

Bounds: every continuous column gets finite bounds by interval arithmetic
over the catalog (one-hot aware: a sum over a selection ranges over the
smallest and largest component, not over the sum of all), in the order the
equations define the columns. The big-M rules take their m and M from these
bounds; nothing is a default constant.

Units inside the model are given in each column's description: kg, N, m,
rev/s (n² in rev²/s²), W, A, Ah, hours (x₂₁ in 1/h), USD, and two that are
not SI: time constants in ms and inertias in kg·cm². In SI these are
~1e-2 s and ~1e-5…1e-2 kg·m², so that a solver's absolute feasibility
tolerance (1e-7 in HiGHS) would be a relative error of up to 1e-2 on them;
in ms and kg·cm² they are 10…1000. :attr:`Formulation.units` says which
columns are scaled, and :meth:`Formulation.si` converts back.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from milp import LinExpr, Model, Var, rules
from milp.model import bulk_assembly

from . import physics
from .assumptions import Assumptions
from .catalog import Catalog
from .constraints import DesignLimits, add_limit_rows
from .design import HoverTable, hover_table, time_constants_s
from .errors import UserInputError
from .layout import (
    LAYOUTS,
    SCALAR_DESCRIPTIONS,
    Layout,
    Sizes,
    compact_layout,
    consistent_layout,
    paper_layout,
)

MS_PER_S = 1e3
"""Model units of a time constant (ms) per second."""
KG_CM2_PER_KG_M2 = 1e4
"""Model units of an inertia (kg·cm²) per kg·m²."""

COMPONENT_BLOCKS = ("prop_select", "motor_select", "battery_select")
"""The booleans that choose components (δ1…δ11); a branch-and-bound branches on them first."""

BRANCHING_ORDER: dict[str, tuple[str, str, str]] = {
    # The flight time's and the power's LP bounds stay 0 until the propeller (C_T, C_P, D) and
    # the battery (capacity, voltage, the heaviest mass) are chosen; the motor enters only
    # through its mass. The inertias do not depend on the battery at all.
    "flight-time": ("prop_select", "battery_select", "motor_select"),
    "power": ("prop_select", "battery_select", "motor_select"),
    "time-constant": ("battery_select", "motor_select", "prop_select"),
    "price": ("prop_select", "motor_select", "battery_select"),
    "roll-inertia": ("prop_select", "motor_select", "battery_select"),
    "pitch-inertia": ("prop_select", "motor_select", "battery_select"),
}
"""Per objective, the order in which a branch-and-bound decides the components (branching
priorities 3, 2, 1). Measured over all six objectives, N_a = 4, 6, 8 and both layouts, against
every other order (benchmarks/README.md): e.g. flight time 9.1 s in all against 16.5 s for
propeller, motor, battery."""

OBJECTIVES: dict[str, tuple[int, str, str]] = {
    # name: (x index of Table 1, sense, what it is)
    "time-constant": (16, "minimize", "min. time-constant, g·x = x16"),
    "power": (17, "minimize", "min. power, g·x = x17"),
    "price": (3, "minimize", "min. price, g·x = x3"),
    "flight-time": (21, "minimize", "max. flight-time as min. 1/flight time, g·x = x21"),
    "roll-inertia": (13, "minimize", "min. roll inertia, g·x = x13"),
    "pitch-inertia": (14, "minimize", "min. pitch inertia, g·x = x14"),
}
"""The six objectives of Table 1."""

OBJECTIVE_UNITS: dict[str, tuple[float, str]] = {
    "time-constant": (MS_PER_S, "ms"),
    "power": (1.0, "W"),
    "price": (1.0, "USD"),
    "flight-time": (1.0, "1/h"),
    "roll-inertia": (KG_CM2_PER_KG_M2, "kg·cm²"),
    "pitch-inertia": (KG_CM2_PER_KG_M2, "kg·cm²"),
}
"""Each objective column's unit in the model, and its model units per SI unit."""

TEST_CASES: dict[str, tuple[str, float, str]] = {
    "I": ("flight-time", 0.0, "longest possible flight time, no payload"),
    "II": ("flight-time", 1.5, "longest possible flight time, 1.5 kg payload"),
    "III": ("time-constant", 0.0, "fastest possible motor response, no payload"),
}
"""The three test cases of section 4: objective, payload [kg], description."""


@dataclass(frozen=True)
class Spec:
    """What to design: N_a, payload, objective and the optional designer limits.

    Attributes
    ----------
    n_actuators : int
        N_a (even, two actuators per arm).
    payload_kg : float
        m_L of eq. 19.
    objective : str
        A key of :data:`OBJECTIVES`.
    layout : str
        ``"paper"`` (Table 4 exactly), ``"consistent"`` or ``"compact"`` (a key of
        :data:`multicopter.layout.LAYOUTS`).
    limits : DesignLimits, optional
        The designer's limits (:mod:`multicopter.constraints`), written as ``limit_*`` rows.
    """

    n_actuators: int
    payload_kg: float = 0.0
    objective: str = "flight-time"
    layout: str = "paper"
    limits: DesignLimits | None = None

    def __post_init__(self) -> None:
        if self.objective not in OBJECTIVES:
            raise UserInputError(
                f"--objective {self.objective!r}: choose one of {', '.join(OBJECTIVES)}"
            )
        if not (isinstance(self.n_actuators, int) and self.n_actuators >= 2):
            raise UserInputError(f"--actuators {self.n_actuators}: must be an integer >= 2")
        if not (math.isfinite(self.payload_kg) and self.payload_kg >= 0):
            raise UserInputError(f"--payload {self.payload_kg}: must be a number >= 0 kg")
        if self.layout not in LAYOUTS:
            raise UserInputError(f"--layout {self.layout!r}: choose one of "
                                 + ", ".join(repr(k) for k in LAYOUTS))
        if self.limits is not None and not isinstance(self.limits, DesignLimits):
            raise TypeError(f"Spec.limits must be a DesignLimits, got {type(self.limits)}")


@dataclass
class Formulation:
    """An assembled model with the maps needed to read its solutions."""

    model: Model
    layout: Layout
    spec: Spec
    catalog: Catalog
    assumptions: Assumptions
    prop_select: list[Var]
    motor_select: list[Var]
    battery_select: list[Var]
    pwl: dict[str, Any] = field(default_factory=dict)
    objective_column: str = ""
    units: dict[str, float] = field(default_factory=dict)
    """Column name → model units per SI unit, for the columns not in SI (see module doc)."""
    hover: HoverTable | None = None
    """Every design's hover point (n², throttle), as the build used it."""

    @property
    def exact_at_designs(self) -> bool:
        """Whether the approximations of eqs. 42–45 and 60 equal the exact physics at every
        design (the consistent and compact layouts; not the paper's equally spaced regions)."""
        return self.spec.layout != "paper"

    def refine(self, x: np.ndarray) -> bool:
        """Add a tangent where the compact layout's envelopes lack one at a solution's design.

        A capped tangent set (:data:`TANGENT_POINTS_MAX`) may miss the picked design's n²;
        the envelope then lies below n³ there. Returns whether a row was added (then solve
        again: the pick is exact once no row is added).
        """
        env = self.pwl.get("n3")
        if not isinstance(env, rules.TangentEnvelope) or self.hover is None:
            return False
        p, m, b = self.design_of(x)
        n2 = min(float(self.hover.n2_rps2[p - 1, m - 1, b - 1]), self.model.bounds(env.x)[1])
        if env.is_exact_at(n2):
            return False
        env.add_point(self.model, n2)
        return True

    def objective_overestimate(self) -> float:
        """A proven bound on how far the MILP's objective lies above the exact one at any
        design, in the objective's model units.

        0 where the approximations are exact at every design. In the paper layout the secants
        of eqs. 42–45 and 60 lie above the convex n³ and d² (:meth:`milp.rules.PiecewiseLinear.
        max_secant_error`); at an integer point the objective is a constant times x6 (power,
        1/flight time) or a sum over arms of constants times each d²_k (the inertias), so the
        largest constant times the largest secant error bounds the excess.
        """
        if self.exact_at_designs:
            return 0.0
        obj = self.spec.objective
        if obj in ("time-constant", "price"):
            return 0.0
        if obj in ("flight-time", "power"):
            return self._n3_excess() * max(self._n3_coefficients(per_capacity=obj == "flight-time"))
        axis = "roll" if obj == "roll-inertia" else "pitch"
        errors = [pwl.max_secant_error(lambda s: s / 2.0, self.model.bounds(pwl.x))
                  for key, pwl in self.pwl.items() if key.startswith(axis)]
        mf = self.assumptions.frame_mass_per_length_kg_m
        lf = [float(physics.frame_arm_length_m(p.diameter_m, self.spec.n_actuators))
              for p in self.catalog.propellers]
        heaviest = max(p.mass_kg + m.mass_kg + L * mf / 3.0
                       for p, L in zip(self.catalog.propellers, lf, strict=True)
                       for m in self.catalog.motors)
        return 2.0 * KG_CM2_PER_KG_M2 * heaviest * sum(errors)

    def _n3_excess(self) -> float:
        """The largest excess of eq. 60's secants over n³ where x5 can be [rev³/s³]."""
        pwl = self.pwl["n3"]
        return pwl.max_secant_error(lambda s: (s / 1.5) ** 2, self.model.bounds(pwl.x))

    def _n3_coefficients(self, per_capacity: bool) -> list[float]:
        """x17 / x6 per propeller (C_p ρ D⁵, eq. 61), or x21 / x6 per (propeller, battery)
        (N_a C_p ρ D⁵ / (V_b C_b), eqs. 61–74)."""
        rho = self.assumptions.air_density_kg_m3
        k = [p.cp * rho * p.diameter_m**5 for p in self.catalog.propellers]
        if not per_capacity:
            return k
        na, f = self.spec.n_actuators, self.assumptions.current_voltage_factor
        return [na * kp / (f * b.voltage_v * b.capacity_ah) for kp in k
                for b in self.catalog.batteries]

    def approximations_may_exclude(self) -> bool:
        """Whether an approximated row could exclude a design that meets it exactly.

        Only eq. 71 (x20 ≥ x19 = T_F/60 · x18) runs through the approximated n³: in the paper
        layout the secant's excess could push a design's required capacity over its battery's.
        Checked on the exact currents of the catalog's designs widened by the excess; False
        where the approximations are exact at every design.
        """
        if self.exact_at_designs or self.hover is None:
            return False
        e6 = self._n3_excess()
        rho = self.assumptions.air_density_kg_m3
        na, f = self.spec.n_actuators, self.assumptions.current_voltage_factor
        kp = np.array([p.cp * rho * p.diameter_m**5 for p in self.catalog.propellers])
        volts = np.array([f * b.voltage_v for b in self.catalog.batteries])
        ah = np.array([b.capacity_ah for b in self.catalog.batteries])
        n3 = self.hover.n2_rps2**1.5
        hours = self.assumptions.required_flight_time_min / 60.0
        per_n3 = hours * na * kp[:, None, None] / volts[None, None, :]
        capacity = ah[None, None, :]
        meets_exactly = per_n3 * n3 <= capacity
        may_fail_in_milp = per_n3 * (n3 + e6) > capacity * (1.0 - 1e-12)
        return bool(np.any(meets_exactly & may_fail_in_milp))

    def si(self, name: str, value: float) -> float:
        """A column's value in SI units (s, kg·m² for the scaled columns)."""
        return float(value) / self.units.get(name, 1.0)

    def design_of(self, x: np.ndarray) -> tuple[int, int, int]:
        """The (propeller, motor, battery) numbers (1-based) a solution selects."""
        x = np.asarray(x)

        def pick(vars_: list[Var], what: str) -> int:
            vals = np.array([x[v.index] for v in vars_])
            k = int(np.argmax(vals))
            if not math.isclose(vals[k], 1.0, abs_tol=1e-6):
                raise ValueError(f"solution selects no single {what}: {vals}")
            return k + 1

        return (
            pick(self.prop_select, "propeller"),
            pick(self.motor_select, "motor"),
            pick(self.battery_select, "battery"),
        )

    def value(self, x: np.ndarray, name: str) -> float:
        """The value of a paper column (``"x16"``) in a solution."""
        return float(np.asarray(x)[self.layout.column_index(name)])

    def exclude(self, design: tuple[int, int, int], label: str) -> None:
        """Add a no-good cut δ_p + δ_m + δ_b ≤ 2 that forbids one (p, m, b) triple."""
        p, m, b = design
        expr = self.prop_select[p - 1] + self.motor_select[m - 1] + self.battery_select[b - 1]
        self.model.add_row(
            expr, "<=", 2, label=label, provenance=f"no-good cut excluding design {design}"
        )


def layout_for(spec: Spec, catalog: Catalog, assumptions: Assumptions) -> Layout:
    """The layout a spec asks for (the paper layout needs the paper's 4 × 3 × 4 catalog)."""
    sizes = (len(catalog.propellers), len(catalog.motors), len(catalog.batteries))
    if spec.layout == "paper":
        if sizes != (4, 3, 4):
            raise UserInputError(
                f"--layout paper: Table 4 is laid out for 4 propellers, 3 motors and 4 batteries; "
                f"this catalog has {sizes[0]}, {sizes[1]}, {sizes[2]}: use --layout consistent"
            )
        return paper_layout(spec.n_actuators)
    if spec.layout == "compact":  # no region booleans: tangent rows (see _Builder.n_cubed)
        return compact_layout(Sizes(*sizes, spec.n_actuators, assumptions.pwl_regions_n3,
                                    assumptions.pwl_regions_arm_distance))
    # Exact at every design: each design's n² and each propeller's arm distance is a
    # breakpoint, so the regions are at least as many as the distinct values need.
    n2 = hover_table(catalog, assumptions, spec.n_actuators, spec.payload_kg).n2_rps2
    return consistent_layout(
        Sizes(
            *sizes,
            spec.n_actuators,
            max(assumptions.pwl_regions_n3, len(rules.tangent_points(n2))),
            max(assumptions.pwl_regions_arm_distance, sizes[0] + 1),
        )
    )


def build(catalog: Catalog, assumptions: Assumptions, spec: Spec) -> Formulation:
    """Assemble the MILP of eqs. 12–74 for one spec.

    Parameters
    ----------
    catalog : Catalog
        Propellers, motors, batteries (Tables 5–7 or a user's).
    assumptions : Assumptions
        The constants the paper leaves unstated.
    spec : Spec
        N_a, payload, objective, layout.

    Returns
    -------
    Formulation
    """
    with bulk_assembly():
        return _Builder(catalog, assumptions, spec).build()


TANGENT_POINTS_MAX = 16384
"""At most this many tangent rows per approximation in the compact layout; a catalog with more
distinct values gets a spread subset, and :meth:`Formulation.refine` adds the pick's own."""


def capped_tangent_points(values: Any, limit: int = TANGENT_POINTS_MAX) -> np.ndarray:
    """The distinct values (:func:`milp.rules.tangent_points`), or ``limit`` of them spread
    evenly over their sorted order when there are more."""
    keep = rules.tangent_points(values)
    if len(keep) > limit:
        keep = keep[np.unique(np.linspace(0, len(keep) - 1, limit).round().astype(int))]
    return keep


def _cube_of_root(v: Any) -> Any:
    return v**1.5


def _cube_of_root_slope(v: Any) -> Any:
    return 1.5 * v**0.5


def _square_of_cube_root(y: Any) -> Any:
    return y ** (2.0 / 3.0)


def _square(v: Any) -> Any:
    return v * v


def _square_slope(v: Any) -> Any:
    return 2.0 * v


def _interval(values: Any) -> tuple[float, float]:
    arr = np.asarray(values, dtype=float)
    return float(arr.min()), float(arr.max())


class _Builder:
    """Writes the columns and rows; one method per group of equations."""

    def __init__(self, catalog: Catalog, assumptions: Assumptions, spec: Spec):
        self.cat = catalog
        self.a = assumptions
        self.spec = spec
        self.layout = layout_for(spec, catalog, assumptions)
        self.model = Model(
            f"multicopter_Na{spec.n_actuators}_{spec.objective}_{spec.layout}"
        )
        self.Na = spec.n_actuators
        self.props = list(catalog.propellers)
        self.motors = list(catalog.motors)
        self.batteries = list(catalog.batteries)
        self.pwl: dict[str, Any] = {}
        self.n_delta = self.layout.n_delta  # x_k is column n_delta + k − 1
        self._taus_ms: list[list[list[float]]] | None = None
        self.hover: HoverTable = hover_table(catalog, assumptions, spec.n_actuators,
                                             spec.payload_kg)
        self._blocks: dict[str, list[Var]] = {}
        self._handles: list[Var] = []  # filled by _add_columns

    # -- columns ------------------------------------------------------------------

    def d(self, k: int) -> Var:
        """δ_k (1-based)."""
        return self._handles[k - 1]

    def x(self, k: int) -> Var:
        """x_k (1-based)."""
        return self._handles[self.n_delta + k - 1]

    def block(self, key: str) -> list[Var]:
        """The used columns of a block, in order (a fresh list of shared handles)."""
        if key not in self._blocks:
            b = self.layout.blocks[key]
            make = self.d if b.kind == "delta" else self.x
            self._blocks[key] = [make(k) for k in range(b.first, b.first + b.used)]
        return list(self._blocks[key])

    def _add_columns(self) -> None:
        descriptions = self._descriptions()
        handles: list[Var] = []
        for b in self.layout.blocks.values():
            names = b.names()
            descs = [descriptions.get(name, b.description) for name in names[:b.used]]
            descs += [f"unused ({b.description}; {b.fit})"] * (len(names) - b.used)
            group = f"{b.symbol}: {b.description}"
            zeros = [0.0] * len(names)
            if b.kind == "delta":
                # Branch on the components first: once they are chosen, every other
                # boolean (the approximations' regions) follows from them.
                order = BRANCHING_ORDER[self.spec.objective]
                priority = len(order) - order.index(b.key) if b.key in order else 0
                upper = [1.0] * b.used + [0.0] * (len(names) - b.used)
                handles += self.model.add_columns(names, zeros, upper, "binary", descs, group,
                                                  priority)
            else:
                handles += self.model.add_columns(names, zeros, zeros, descriptions=descs,
                                                  group=group)
        # Every column's handle by index, for d(k) and x(k): the model was empty, and
        # add_columns numbers the columns in the order they come.
        self._handles = handles
        if len(handles) != self.model.num_columns:
            raise AssertionError("internal: the layout's blocks do not cover the columns")

    def _descriptions(self) -> dict[str, str]:
        L = self.layout.blocks
        out: dict[str, str] = {}
        for k, (desc, eq) in SCALAR_DESCRIPTIONS.items():
            out[f"x{k}"] = f"{desc} ({eq})"

        def name(b: str, pos: int) -> str:
            blk = L[b]
            return f"{'delta' if blk.kind == 'delta' else 'x'}{blk.first + pos}"

        for i, p in enumerate(self.props):
            out[name("prop_select", i)] = f"propeller {p.number} selected ({p.name})"
            out[name("n2_per_prop", i)] = f"n² if propeller {p.number} is selected [rev²/s²]"
            out[name("prop_inertia", i)] = f"J_p of propeller {p.number} if selected [kg·cm²]"
            out[name("power", i)] = f"power of propeller {p.number} if selected [W]"
        for i, m in enumerate(self.motors):
            out[name("motor_select", i)] = f"motor {m.number} selected ({m.name})"
            out[name("motor_inertia", i)] = f"J_m of motor {m.number} if selected [kg·cm²]"
        for i, b in enumerate(self.batteries):
            out[name("battery_select", i)] = f"battery {b.number} selected ({b.name})"
            out[name("battery_ah", i)] = f"capacity of battery {b.number} if selected [Ah]"
            out[name("current", i)] = f"current if battery {b.number} is selected [A]"
            out[name("inv_flight_time", i)] = f"1/flight time if battery {b.number} [1/h]"
        if "time_constant" in L:
            for pos, (p, m, b) in enumerate(self._triples()):
                out[name("time_constant", pos)] = (
                    f"time constant of propeller {p.number}, motor {m.number}, battery "
                    f"{b.number} if all three are selected [ms]"
                )
        else:  # compact layout
            for pos, (p, m) in enumerate(self._pairs()):
                out[name("time_constant_pm", pos)] = (
                    f"time constant of propeller {p.number}, motor {m.number} with the "
                    "selected battery, if both are selected [ms]"
                )
            for axis in ("roll", "pitch"):
                for key, comps, what in (("prop_dist2", self.props, "propeller"),
                                         ("motor_dist2", self.motors, "motor")):
                    for pos, (k, c) in enumerate((k, c) for k in range(self.layout.sizes.n_arms)
                                                 for c in comps):
                        out[name(f"{axis}_{key}", pos)] = (
                            f"{axis} distance² of arm {k + 1} if {what} {c.number} is "
                            "selected [m²]"
                        )
        return out

    def _triples(self) -> list[tuple[Any, Any, Any]]:
        # x49 is (p1, m1, b1) (eq. 35) and x96 is (p4, m3, b4) (eq. 39); the order in
        # between is not printed: propeller outermost, battery innermost (an assumption).
        return [(p, m, b) for p in self.props for m in self.motors for b in self.batteries]

    def _pairs(self) -> list[tuple[Any, Any]]:
        # The compact layout's time constants and the consistent layout's actuator inertias:
        # propeller outermost, as in _triples.
        return [(p, m) for p in self.props for m in self.motors]

    def bound(self, var: Var, lo: float, hi: float) -> None:
        self.model.set_bounds(var, lo, hi)

    # -- rows -----------------------------------------------------------------

    def eq(self, lhs: Any, rhs: Any, label: str, provenance: str) -> None:
        self.model.add_row(LinExpr.of(lhs) - LinExpr.of(rhs), "==", 0, label=label,
                           provenance=provenance)

    def build(self) -> Formulation:
        self._add_columns()
        self.selection()  # eqs. 12–15 (component part)
        self.weight_price()  # eqs. 16–18
        self.frame()  # eqs. 23–26
        self.mass_and_thrust()  # eqs. 17, 19–22
        self.inertias()  # eqs. 27–31
        self.time_constants()  # eqs. 32–41
        self.n_cubed()  # eq. 60 (and the n³ part of eq. 14)
        self.power_current_flight_time()  # eqs. 61–74
        self.roll_pitch()  # eqs. 42–59 (and eq. 15)
        if self.spec.limits:  # the designer's limits: rows written by multicopter.constraints
            add_limit_rows(self, self.spec.limits)
        col, sense, _ = OBJECTIVES[self.spec.objective]
        self.model.set_objective(self.x(col), sense)
        return Formulation(
            self.model,
            self.layout,
            self.spec,
            self.cat,
            self.a,
            self.block("prop_select"),
            self.block("motor_select"),
            self.block("battery_select"),
            self.pwl,
            objective_column=f"x{col}",
            units=self._units(),
            hover=self.hover,
        )

    def _units(self) -> dict[str, float]:
        out = {f"x{k}": KG_CM2_PER_KG_M2 for k in range(9, 16)}
        out["x16"] = MS_PER_S
        blocks = self.layout.blocks
        for key in ("motor_inertia", "prop_inertia", "act_roll_inertia", "act_pitch_inertia",
                    "frame_roll_inertia", "frame_pitch_inertia"):
            if key in blocks:  # the compact layout's inertia blocks are distances² in m²
                out.update({n: KG_CM2_PER_KG_M2 for n in blocks[key].names()})
        for key in ("time_constant", "time_constant_pm"):
            if key in blocks:
                out.update({n: MS_PER_S for n in blocks[key].names()})
        return out

    def selection(self) -> None:
        for key, eqn, word in (
            ("prop_select", "13", "one propeller"),
            ("motor_select", "13", "one motor"),
            ("battery_select", "14", "one battery"),
        ):
            self.model.add_row(
                LinExpr.sum(self.block(key)), "==", 1, label=f"eq{eqn}_{key}",
                provenance=f"eq. {eqn}: exactly {word}",
            )

    def weight_price(self) -> None:
        P, M = self.block("prop_select"), self.block("motor_select")
        B = self.block("battery_select")
        Na = self.Na
        mp = [p.mass_kg for p in self.props]
        mm = [m.mass_kg for m in self.motors]
        x2 = self.x(2)
        self.eq(x2, Na * (LinExpr.sum(a * d for a, d in zip(mp, P, strict=True))
                          + LinExpr.sum(a * d for a, d in zip(mm, M, strict=True))),
                "eq16", "eq. 16: actuator weight")
        lo_p, hi_p = _interval(mp)
        lo_m, hi_m = _interval(mm)
        self.bound(x2, Na * (lo_p + lo_m), Na * (hi_p + hi_m))
        price = (
            Na * LinExpr.sum(p.price_usd * d for p, d in zip(self.props, P, strict=True))
            + Na * LinExpr.sum(m.price_usd * d for m, d in zip(self.motors, M, strict=True))
            + LinExpr.sum(b.price_usd * d for b, d in zip(self.batteries, B, strict=True))
        )
        self.eq(self.x(3), price, "eq18", "eq. 18: total price (propellers included, as written)")
        pp, pm, pb = ([c.price_usd for c in cs] for cs in (self.props, self.motors, self.batteries))
        self.bound(
            self.x(3),
            Na * (min(pp) + min(pm)) + min(pb),
            Na * (max(pp) + max(pm)) + max(pb),
        )

    def frame(self) -> None:
        P = self.block("prop_select")
        lf = [float(physics.frame_arm_length_m(p.diameter_m, self.Na)) for p in self.props]
        x7 = self.x(7)
        lengths = self.block("frame_length")
        if lengths:  # consistent layout: eqs. 23–25 as written
            for i, (v, d, L) in enumerate(zip(lengths, P, lf, strict=True)):
                self.bound(v, 0, L)
                self.eq(v, L * d, f"eq23[p{i + 1}]", f"eq. 23–24: frame length if propeller "
                        f"{i + 1} (L_f(D_{i + 1}, N_a) = {L:.6g} m)")
            self.eq(x7, LinExpr.sum(lengths), "eq25", "eq. 25: frame length")
        else:  # paper layout: eqs. 23–24 substituted into eq. 25 (block too small)
            self.eq(x7, LinExpr.sum(L * d for L, d in zip(lf, P, strict=True)), "eq25",
                    "eq. 25 with eqs. 23–24 substituted: x7 = Σ L_f(D_p, N_a) δ_p "
                    "(Table 4's frame-length block is too small for eqs. 23–24)")
        self.bound(x7, *_interval(lf))
        mF = self.a.frame_mass_per_length_kg_m
        self.eq(self.x(8), mF * self.Na * x7, "eq26", "eq. 26: frame weight x8 = m_F N_a x7")
        self.bound(self.x(8), mF * self.Na * min(lf), mF * self.Na * max(lf))
        self.arm_lengths = lf

    def mass_and_thrust(self) -> None:
        B = self.block("battery_select")
        mb = [b.mass_kg for b in self.batteries]
        x1, x2, x4, x8 = self.x(1), self.x(2), self.x(4), self.x(8)
        self.eq(x1, x2 + x8 + LinExpr.sum(a * d for a, d in zip(mb, B, strict=True)), "eq17",
                "eq. 17: total weight")
        # One-hot aware: the lightest and heaviest complete design.
        lo2, hi2 = self.model.bounds(x2)
        lo8, hi8 = self.model.bounds(x8)
        self.bound(x1, lo2 + lo8 + min(mb), hi2 + hi8 + max(mb))
        g, mL = self.a.gravity_m_s2, self.spec.payload_kg
        self.eq(x4, g * x1 + g * mL, "eq19", f"eq. 19: force to lift (m_L = {mL:g} kg)")
        lo1, hi1 = self.model.bounds(x1)
        self.bound(x4, (lo1 + mL) * g, (hi1 + mL) * g)
        rho = self.a.air_density_kg_m3
        zs = self.block("n2_per_prop")
        P = self.block("prop_select")
        his = []
        for i, (z, d, p) in enumerate(zip(zs, P, self.props, strict=True)):
            k = 1.0 / (self.Na * rho * p.ct * p.diameter_m**4)
            self.bound(z, 0, k * (hi1 + mL) * g)
            his.append((k * (lo1 + mL) * g, k * (hi1 + mL) * g))
            rules.product(self.model, z, d, k * x4, label=f"eq20[p{i + 1}]",
                          provenance=f"eq. 20–21: n² if propeller {i + 1}")
        self.eq(self.x(5), LinExpr.sum(zs), "eq22", "eq. 22: n²")
        self.bound(self.x(5), min(h[0] for h in his), max(h[1] for h in his))

    def inertias(self) -> None:
        J = []
        for key, sel, comps in (
            ("motor_inertia", "motor_select", self.motors),
            ("prop_inertia", "prop_select", self.props),
        ):
            first = "27" if key == "motor_inertia" else "29"
            for i, (v, d, c) in enumerate(zip(self.block(key), self.block(sel), comps,
                                              strict=True)):
                inertia = c.inertia_kg_m2 * KG_CM2_PER_KG_M2
                self.bound(v, 0, inertia)
                self.eq(v, inertia * d, f"eq{first}[{key[0]}{i + 1}]",
                        f"eq. {first}–{int(first) + 1}: J of {key.split('_')[0]} {i + 1}")
                J.append(v)
        self.eq(self.x(15), LinExpr.sum(J), "eq31", "eq. 31: J_m + J_p")
        jm = [m.inertia_kg_m2 * KG_CM2_PER_KG_M2 for m in self.motors]
        jp = [p.inertia_kg_m2 * KG_CM2_PER_KG_M2 for p in self.props]
        self.bound(self.x(15), min(jm) + min(jp), max(jm) + max(jp))

    def _tau_ms(self, p: Any, m: Any, b: Any) -> float:
        """The time constant of eqs. 32–39 of one triple [ms] (:func:`design.evaluate`'s)."""
        if self._taus_ms is None:
            self._taus_ms = (time_constants_s(self.cat, self.a, self.Na, self.spec.payload_kg)
                             * MS_PER_S).tolist()
        return self._taus_ms[p.number - 1][m.number - 1][b.number - 1]

    def time_constants(self) -> None:
        P, M = self.block("prop_select"), self.block("motor_select")
        B = self.block("battery_select")
        if "time_constant_pm" in self.layout.blocks:
            zs, taus = self._time_constants_per_pair(P, M, B)
        else:
            zs = self.block("time_constant")
            triples = self._triples()
            taus = [self._tau_ms(p, m, b) for p, m, b in triples]
            for z, tau in zip(zs, taus, strict=True):
                self.bound(z, 0, tau)
            rules.product_alls(
                self.model,
                [(z, [P[p.number - 1], M[m.number - 1], B[b.number - 1]], LinExpr.of(tau))
                 for z, (p, m, b), tau in zip(zs, triples, taus, strict=True)],
                labels=[f"eq35[p{p.number}m{m.number}b{b.number}]" for p, m, b in triples],
                provenances=[f"eqs. 32–39: time constant of (p{p.number}, m{m.number}, "
                             f"b{b.number}) = {tau:.4g} ms"
                             for (p, m, b), tau in zip(triples, taus, strict=True)])
        self.eq(self.x(16), LinExpr.sum(zs), "eq40", "eq. 40: time constant")
        self.bound(self.x(16), min(taus), max(taus))
        tau_max = self.a.max_time_constant_s
        if math.isfinite(tau_max):
            self.model.add_row(self.x(16), "<=", tau_max * MS_PER_S, label="eq41",
                               provenance=f"eq. 41: τ ≤ τ_max = {tau_max:g} s")

    def _time_constants_per_pair(
        self, P: list[Var], M: list[Var], B: list[Var]
    ) -> tuple[list[Var], list[float]]:
        """The compact layout's eqs. 32–39: z_pm = (δ_p ∧ δ_m)·f_pm, f_pm = Σ_b τ_pmb δ_b.

        Rule 4 with the caller's bounds (m, M) = (min_b τ_pmb, max_b τ_pmb): valid because
        the battery row Σ_b δ_b = 1 (eq. 14) holds at every feasible point, where f_pm is
        then the τ of the selected battery, and in the LP relaxation, where δ_b ≥ 0 and the
        same row make f_pm a convex combination of the τ_pmb. Interval arithmetic alone
        would give [0, Σ_b τ_pmb]. At every boolean point z_pm is the triple's τ if p and
        m are selected and 0 otherwise, so x16 = Σ_pm z_pm is eq. 40's value.

        Returns the columns and every triple's τ [ms] (for x16's bounds).
        """
        zs = self.block("time_constant_pm")
        taus = []
        for z, (p, m) in zip(zs, self._pairs(), strict=True):
            tau_b = [self._tau_ms(p, m, b) for b in self.batteries]
            taus += tau_b
            lo, hi = _interval(tau_b)
            self.bound(z, 0, hi)
            f = LinExpr.sum(t * d for t, d in zip(tau_b, B, strict=True))
            rules.product_all(self.model, z, [P[p.number - 1], M[m.number - 1]], f,
                              bounds=(lo, hi), label=f"eq35[p{p.number}m{m.number}]",
                              provenance=f"eqs. 32–39 (compact layout): time constant of "
                              f"(p{p.number}, m{m.number}) = Σ_b τ_b δ_b, τ_b in "
                              f"[{lo:.4g}, {hi:.4g}] ms (bounds valid by the one-hot "
                              "battery row of eq. 14)")
        return zs, taus

    def n_cubed(self) -> None:
        """Eq. 60, n³ = (n²)^1.5, written per layout.

        ``paper``: the paper's approximation, regions equally spaced in n³ (Fig. 3).
        ``consistent``: the same rules, with the tangents of (n²)^1.5 at the designs' n² in
        place of the secants (:func:`milp.rules.tangent_breakpoints`): exact at every design,
        each design inside one region, below n³ elsewhere (a relaxation).
        ``compact``: no region booleans: x6 is bounded below by the tangents of (n²)^1.5 at the
        designs' n² (:func:`milp.rules.tangent_envelope`), exact at every tangent point and a
        relaxation elsewhere; :meth:`Formulation.refine` adds a tangent at a pick that lacks one.
        """
        x5, x6 = self.x(5), self.x(6)
        n2_max = self.model.bounds(x5)[1]
        self.bound(x6, 0, n2_max**1.5)
        design_n2 = np.minimum(self.hover.n2_rps2, n2_max)  # an ulp over x5's bound at most
        if self.spec.layout == "compact":
            self.pwl["n3"] = rules.tangent_envelope(
                self.model, x5, x6, _cube_of_root, _cube_of_root_slope,
                capped_tangent_points(design_n2), name="eq60",
                provenance="eq. 60 (compact layout): n³ at least the tangents of (n²)^1.5 at "
                "the catalog's designs' n² (exact there; no design excluded)",
            )
            return
        n = self.layout.region_counts["n3"]
        xs = ys = None
        if self.spec.layout == "consistent":
            xs, ys = rules.tangent_breakpoints(rules.tangent_points(design_n2), n2_max, n,
                                               _cube_of_root, _cube_of_root_slope)
        self.pwl["n3"] = rules.piecewise_linear(
            self.model, x5, x6, _cube_of_root, n2_max, n, name="eq60",
            provenance="eq. 60: n³ = (n²)^1.5"
            + (" (regions: the tangents at the catalog's designs' n², exact at each)"
               if xs is not None else ""),
            deltas=self.block("n3_regions"), zs=self.block("n3_z"),
            g_inverse=_square_of_cube_root, breakpoints=xs, breakpoint_values=ys,
            # The power (eq. 61) and through it the current and the flight time are linear in
            # n³: their LP bounds need x6 on the curve, not below it.
            secant_cuts=self.spec.objective in ("flight-time", "power"),
        )

    def power_current_flight_time(self) -> None:
        P, B = self.block("prop_select"), self.block("battery_select")
        rho = self.a.air_density_kg_m3
        x6, x17, x18 = self.x(6), self.x(17), self.x(18)
        _, n3_max = self.model.bounds(x6)
        ws = self.block("power")
        wmax = []
        for i, (w, d, p) in enumerate(zip(ws, P, self.props, strict=True)):
            k = p.cp * rho * p.diameter_m**5
            wmax.append(k * n3_max)
            self.bound(w, 0, k * n3_max)
            rules.product(self.model, w, d, k * x6, label=f"eq61[p{i + 1}]",
                          provenance=f"eqs. 61–62: power if propeller {i + 1} "
                          f"(C_p,{i + 1} ρ D⁵ = {k:.6g})")
        self.eq(x17, LinExpr.sum(ws), "eq63", "eq. 63: propeller power")
        self.bound(x17, 0, max(wmax))
        # eqs. 64–66: battery capacity
        ahs = self.block("battery_ah")
        for i, (v, d, b) in enumerate(zip(ahs, B, self.batteries, strict=True)):
            self.bound(v, 0, b.capacity_ah)
            self.eq(v, b.capacity_ah * d, f"eq64[b{i + 1}]", f"eqs. 64–65: Ah of battery {i + 1}")
        self.eq(self.x(20), LinExpr.sum(ahs), "eq66", "eq. 66: battery Ah")
        self.bound(self.x(20), *_interval([b.capacity_ah for b in self.batteries]))
        # eqs. 67–69: current
        cur = self.block("current")
        imax = []
        for i, (v, d, b) in enumerate(zip(cur, B, self.batteries, strict=True)):
            volt = b.voltage_v * self.a.current_voltage_factor
            k = self.Na / volt
            imax.append(k * max(wmax))
            self.bound(v, 0, k * max(wmax))
            rules.product(self.model, v, d, k * x17, label=f"eq67[b{i + 1}]",
                          provenance=f"eqs. 67–68: current if battery {i + 1} "
                          f"(V = {volt:.4g} V)")
        self.eq(x18, LinExpr.sum(cur), "eq69", "eq. 69: current")
        self.bound(x18, 0, max(imax))
        # eqs. 70–71: required Ah; eq. 71 as the inequality it must be (erratum)
        tf = self.a.required_flight_time_min
        self.eq(self.x(19), (tf / 60.0) * x18, "eq70", f"eq. 70: required Ah for T_F = {tf:g} min")
        self.bound(self.x(19), 0, tf / 60.0 * max(imax))
        self.model.add_row(self.x(20) - self.x(19), ">=", 0, label="eq71",
                           provenance="eq. 71 as an inequality x20 ≥ x19 (printed as an "
                           "equality, which would force the flight time to T_F: erratum)")
        # eqs. 72–74: inverse flight time
        inv = self.block("inv_flight_time")
        fmax = []
        for i, (v, d, b) in enumerate(zip(inv, B, self.batteries, strict=True)):
            fmax.append(max(imax) / b.capacity_ah)
            self.bound(v, 0, fmax[-1])
            rules.product(self.model, v, d, x18 / b.capacity_ah, label=f"eq72[b{i + 1}]",
                          provenance=f"eqs. 72–73: 1/flight time if battery {i + 1}")
        self.eq(self.x(21), LinExpr.sum(inv), "eq74", "eq. 74: 1/flight time")
        self.bound(self.x(21), 0, max(fmax))

    def roll_pitch(self) -> None:
        """Eqs. 42–59: arm distances, their squares, actuator and frame inertias."""
        P, M = self.block("prop_select"), self.block("motor_select")
        x7 = self.x(7)
        lf_max = max(self.arm_lengths)
        theta = physics.arm_angles_rad(self.Na, self.a.arm_angle_offset)
        coef = {"roll": np.abs(np.sin(theta)), "pitch": np.abs(np.cos(theta))}
        for c in coef.values():  # cos(π/2) = 6e-17 is an arm on the axis: make it exactly 0
            c[c < 1e-12] = 0.0
        frame_sum = {}
        act_sum = {}
        mF = self.a.frame_mass_per_length_kg_m
        unit = KG_CM2_PER_KG_M2
        paper = self.spec.layout == "paper"
        compact = self.spec.layout == "compact"
        for axis, eqs in (("roll", (42, 46, 48, 52, 54)), ("pitch", (44, 49, 51, 55, 57))):
            dist = self.block(f"{axis}_dist")
            dist2 = self.block(f"{axis}_dist2")
            deltas = self.block(f"{axis}_regions") if not compact else []
            zs = self.block(f"{axis}_z") if not compact else []
            n = self.layout.region_counts[axis]
            if compact:
                u_all = self.block(f"{axis}_prop_dist2")
                v_all = self.block(f"{axis}_motor_dist2")
            else:
                act = self.block(f"act_{axis}_inertia")
                frm = self.block(f"frame_{axis}_inertia")
            act_terms, frame_terms = [], []  # columns, or (compact) one expression per arm
            for k, (dk, d2k) in enumerate(zip(dist, dist2, strict=True)):
                c = float(coef[axis][k])
                dmax = c * lf_max
                self.bound(dk, c * min(self.arm_lengths), dmax)
                self.eq(dk, c * x7, f"eq{eqs[0]}_dist[{axis}{k + 1}]",
                        f"eqs. {eqs[0]}–{eqs[0] + 1} (their input): distance of arm {k + 1} "
                        f"from the {axis} axis, x = {c:.6g}·x7 (|sin θ| roll, |cos θ| pitch; "
                        "the paper writes no row for it: geometry assumption)")
                self.bound(d2k, 0, dmax**2)
                if dmax <= 1e-12:
                    # An arm along this axis: its distance is 0 and so is its square; the
                    # approximation's rule 19a ([z1 <= 0] -> δ1 = 0) would make x = 0 infeasible.
                    self.eq(d2k, 0.0, f"eq{eqs[0]}[{axis}{k + 1}]",
                            f"eqs. {eqs[0]}–{eqs[0] + 1}: arm {k + 1} lies on the {axis} "
                            "axis: distance² = 0 (no approximation needed)")
                    for v in deltas[k * n:(k + 1) * n] + zs[k * n:(k + 1) * n]:
                        self.model.set_bounds(v, 0, 0)
                else:
                    self.pwl[f"{axis}{k + 1}"] = self._arm_distance_squared(
                        axis, k, eqs[0], dk, d2k, dmax, c, deltas, zs, n)
                # actuator inertia of arm k, eqs. 46–47 / 49–50
                lo_d2, hi_d2 = self.model.bounds(d2k)
                if paper:
                    v = act[k]
                    masses = [unit * (p.mass_kg + m.mass_kg) for p in self.props
                              for m in self.motors]
                    self.bound(v, 0, max(masses) * hi_d2)
                    pairs = [(p, m) for p in self.props for m in self.motors]
                    rules.conditional_equalities(
                        self.model,
                        [(v, unit * (p.mass_kg + m.mass_kg) * d2k,
                          [P[p.number - 1], M[m.number - 1]]) for p, m in pairs],
                        labels=[f"eq{eqs[1]}[{axis}{k + 1}p{p.number}m{m.number}]"
                                for p, m in pairs],
                        provenances=[f"eqs. {eqs[1]}–{eqs[1] + 1}: actuator {axis} inertia of "
                                     f"arm {k + 1} if propeller {p.number} and motor "
                                     f"{m.number} (one column per arm: conditional equality)"
                                     for p, m in pairs],
                    )
                    act_terms.append(v)
                    v = frm[k]
                    fmax = max(unit * L * mF / 3.0 for L in self.arm_lengths) * hi_d2
                    self.bound(v, 0, fmax)
                    props = list(zip(self.props, self.arm_lengths, strict=True))
                    rules.conditional_equalities(
                        self.model,
                        [(v, (unit * L * mF / 3.0) * d2k, [P[p.number - 1]]) for p, L in props],
                        labels=[f"eq{eqs[3]}[{axis}{k + 1}p{p.number}]" for p, _ in props],
                        provenances=[f"eqs. {eqs[3]}–{eqs[3] + 1}: frame {axis} inertia of arm "
                                     f"{k + 1} if propeller {p.number} (conditional equality)"
                                     for p, _ in props],
                    )
                    frame_terms.append(v)
                elif compact:
                    act_k, frame_k = self._arm_inertia_shares(
                        axis, k, d2k, hi_d2, eqs, u_all, v_all)
                    act_terms.append(act_k)
                    frame_terms.append(frame_k)
                else:
                    pairs = self._pairs()
                    for v, (p, m) in zip(act[k * len(pairs):(k + 1) * len(pairs)], pairs,
                                         strict=True):
                        mass = unit * (p.mass_kg + m.mass_kg)
                        self.bound(v, 0, mass * hi_d2)
                        rules.product_all(
                            self.model, v, [P[p.number - 1], M[m.number - 1]], mass * d2k,
                            label=f"eq{eqs[1]}[{axis}{k + 1}p{p.number}m{m.number}]",
                            provenance=f"eqs. {eqs[1]}–{eqs[1] + 1}: actuator {axis} inertia "
                            f"of arm {k + 1}, propeller {p.number}, motor {m.number}",
                        )
                        act_terms.append(v)
                    nP = len(self.props)
                    for v, p, L in zip(frm[k * nP:(k + 1) * nP], self.props, self.arm_lengths,
                                       strict=True):
                        self.bound(v, 0, unit * L * mF / 3.0 * hi_d2)
                        rules.product(
                            self.model, v, P[p.number - 1], (unit * L * mF / 3.0) * d2k,
                            label=f"eq{eqs[3]}[{axis}{k + 1}p{p.number}]",
                            provenance=f"eqs. {eqs[3]}–{eqs[3] + 1}: frame {axis} inertia of "
                            f"arm {k + 1}, propeller {p.number}",
                        )
                        frame_terms.append(v)
            xa = self.x(9 if axis == "roll" else 10)
            xf = self.x(11 if axis == "roll" else 12)
            note = (f" of eqs. {eqs[1]}–{eqs[1] + 1} resp. {eqs[3]}–{eqs[3] + 1} written on "
                    "the per-component distances² (compact layout)") if compact else ""
            self.eq(xa, 2 * LinExpr.sum(act_terms), f"eq{eqs[2]}",
                    f"eq. {eqs[2]}: actuator {axis} inertia (2 actuators per arm)"
                    + (f", the arms' inertias{note}" if note else ""))
            self.eq(xf, 2 * LinExpr.sum(frame_terms), f"eq{eqs[4]}",
                    f"eq. {eqs[4]}: frame {axis} inertia (2 half-arms per arm)"
                    + (f", the arms' inertias{note}" if note else ""))
            self.bound(xa, 0, 2 * sum(self.model.bounds_of(t)[1] for t in act_terms))
            self.bound(xf, 0, 2 * sum(self.model.bounds_of(t)[1] for t in frame_terms))
            act_sum[axis], frame_sum[axis] = xa, xf
        for axis, k, eqn in (("roll", 13, 58), ("pitch", 14, 59)):
            self.eq(self.x(k), act_sum[axis] + frame_sum[axis], f"eq{eqn}",
                    f"eq. {eqn}: total {axis} inertia")
            self.bound(self.x(k), 0, self.model.bounds(act_sum[axis])[1]
                       + self.model.bounds(frame_sum[axis])[1])

    def _arm_distance_squared(self, axis: str, k: int, eq: int, dk: Var, d2k: Var, dmax: float,
                              c: float, deltas: list[Var], zs: list[Var], n: int) -> Any:
        """Eqs. 42–45 for arm k: its distance² from its distance, per layout (as :meth:`n_cubed`:
        the paper's regions, breakpoints at every propeller's distance, or tangents there)."""
        name = f"eq{eq}[{axis}{k + 1}]"
        provenance = f"eqs. {eq}–{eq + 1}: distance² of arm {k + 1} ({axis})"
        design_d = np.minimum(c * np.asarray(self.arm_lengths), dmax)
        if self.spec.layout == "compact":
            return rules.tangent_envelope(
                self.model, dk, d2k, _square, _square_slope, capped_tangent_points(design_d),
                name=name, provenance=provenance + " (compact layout): at least the tangents "
                "of d² at each propeller's distance (exact there)")
        xs = ys = None
        if self.spec.layout == "consistent":
            xs, ys = rules.tangent_breakpoints(rules.tangent_points(design_d), dmax, n, _square,
                                               _square_slope)
            provenance += " (regions: the tangents at each propeller's distance, exact at each)"
        return rules.piecewise_linear(
            self.model, dk, d2k, _square, dmax, n, name=name, provenance=provenance,
            deltas=deltas[k * n:(k + 1) * n], zs=zs[k * n:(k + 1) * n], g_inverse=np.sqrt,
            breakpoints=xs, breakpoint_values=ys,
        )

    def _arm_inertia_shares(
        self, axis: str, k: int, d2k: Var, hi_d2: float, eqs: tuple[int, ...],
        u_all: list[Var], v_all: list[Var],
    ) -> tuple[LinExpr, LinExpr]:
        """The compact layout's eqs. 46–47 / 49–50 and 52–53 / 55–56 for arm k.

        The actuator mass of a pair is additive, m_p + m_m, so with u_pk = δ_p·d²_k and
        v_mk = δ_m·d²_k (rule 1 each) the actuator inertia of the arm is
        Σ_p m_p u_pk + Σ_m m_m v_mk and its frame inertia Σ_p (L_f(D_p) m_F / 3) u_pk:
        at every boolean point with one propeller and one motor selected these are the
        consistent layout's Σ_pm (m_p + m_m)·(δ_p ∧ δ_m)·d²_k and Σ_p L_f m_F/3·δ_p·d²_k.

        Returns the arm's actuator and frame inertia as expressions [kg·cm²].
        """
        P, M = self.block("prop_select"), self.block("motor_select")
        unit, mF = KG_CM2_PER_KG_M2, self.a.frame_mass_per_length_kg_m
        nP, nM = len(self.props), len(self.motors)
        us, vs = u_all[k * nP:(k + 1) * nP], v_all[k * nM:(k + 1) * nM]
        for cols, sel, comps, tag, what in ((us, P, self.props, "p", "propeller"),
                                            (vs, M, self.motors, "m", "motor")):
            for col, c in zip(cols, comps, strict=True):
                self.bound(col, 0, hi_d2)
                rules.product(
                    self.model, col, sel[c.number - 1], d2k,
                    label=f"eq{eqs[1]}[{axis}{k + 1}{tag}{c.number}]",
                    provenance=f"eqs. {eqs[1]}–{eqs[1] + 1}"
                    + (f", {eqs[3]}–{eqs[3] + 1}" if tag == "p" else "")
                    + f" (compact layout): {axis} distance² of arm {k + 1} if {what} "
                    f"{c.number} is selected",
                )
        act = unit * (LinExpr.sum(p.mass_kg * u for p, u in zip(self.props, us, strict=True))
                      + LinExpr.sum(m.mass_kg * v for m, v in zip(self.motors, vs, strict=True)))
        frame = unit * LinExpr.sum(L * mF / 3.0 * u
                                   for L, u in zip(self.arm_lengths, us, strict=True))
        return act, frame
