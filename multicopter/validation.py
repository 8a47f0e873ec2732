"""Section 4's validation: Tables 11–14 read, their arithmetic redone, and ours beside them.

- Table 11: measured 63 % rise times T_a (acceleration) and T_d (deceleration), data only.
- Table 12: simulated rise times T_i and ΔT_i = T_i − mean(T_a,i, T_d,i). Ours come from
  :mod:`multicopter.simulate` for the :data:`SIMULATED_DESIGNS`.
- Table 13: T_i = mean(T_a,i, T_d,i) and ΔT_i = T_i − the eq. 8 estimate (the time constants of
  Tables 8–10, eqs. 35/39).
- Table 14: measured vs optimised flight times, and the single spread figure the paper quotes
  (12.8 %), whose definition it does not give (:data:`SPREAD_DEFINITIONS`).

The paper's integers follow one rounding rule, half away from zero (MATLAB's ``round``):
Table 12's ΔT from the unrounded mean (128 − 137.5 = −9.5 → −10, 53 − 45.5 = 7.5 → 8), Table 13's
ΔT from the rounded mean (138 − 150 = −12, 46 − 39 = 7). :func:`paper_arithmetic` redoes all of it
and lists every cell where the printed number differs.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass

import numpy as np

from .assumptions import Assumptions, paper_assumptions
from .catalog import Catalog, paper_catalog
from .data import read_table
from .problem import TEST_CASES as PROBLEM_TEST_CASES
from .simulate import (
    RISE_FRACTION,
    DesignSimulation,
    StepProtocol,
    default_step_protocol,
    simulate_design,
)

TEST_CASES = tuple(PROBLEM_TEST_CASES)
"""The names of the test cases, ``("I", "II", "III")`` (:data:`multicopter.problem.TEST_CASES`)."""
ACTUATOR_COUNTS = (4, 6, 8)

DesignKey = tuple[str, int]
"""(test case, N_a), e.g. ``("II", 8)``."""


def round_half_away(value: float) -> int:
    """Round to the nearest integer, halves away from zero (MATLAB's ``round``).

    The paper's integers fit this rule. Its halves (137.5, 45.5, −9.5, 7.5) round the same way
    under Python's halves-to-even, but the rule is stated, not left to the platform.
    """
    return int(math.copysign(math.floor(abs(value) + 0.5), value))


def _per_design(rows: list[dict[str, str]], column: str) -> dict[DesignKey, float]:
    """A wide table (one row per test case, ``<name><N_a>_<unit>`` columns) by design."""
    out: dict[DesignKey, float] = {}
    for row in rows:
        for n in ACTUATOR_COUNTS:
            out[(row["test_case"], n)] = float(row[column.format(n=n)])
    return out


@dataclass(frozen=True)
class PaperValidation:
    """Tables 8–14 as printed, keyed by (test case, N_a).

    Attributes
    ----------
    accel_ms, decel_ms : dict
        Table 11's T_a,i and T_d,i (ms).
    simulated_ms, simulated_diff_ms : dict
        Table 12's T_i and ΔT_i (ms).
    measured_ms, measured_diff_ms : dict
        Table 13's T_i and ΔT_i (ms).
    estimated_flight_min, optimized_flight_min : dict
        Table 14's T_e,i (from measured current) and T_o,i (the optimiser's), in minutes.
    time_constant_ms : dict
        Tables 8–10's time constants (ms): the eq. 8 estimates (eqs. 35, 39).
    picks : dict
        Tables 8–10's printed (propeller, motor, battery), 1-based.
    """

    accel_ms: dict[DesignKey, float]
    decel_ms: dict[DesignKey, float]
    simulated_ms: dict[DesignKey, float]
    simulated_diff_ms: dict[DesignKey, float]
    measured_ms: dict[DesignKey, float]
    measured_diff_ms: dict[DesignKey, float]
    estimated_flight_min: dict[DesignKey, float]
    optimized_flight_min: dict[DesignKey, float]
    time_constant_ms: dict[DesignKey, float]
    picks: dict[DesignKey, tuple[int, int, int]]


_OPTIMISATION_TABLES = {"I": "table8", "II": "table9", "III": "table10"}


def load_paper_validation() -> PaperValidation:
    """Read Tables 8–14 from ``reference/paper/``.

    Returns
    -------
    PaperValidation
    """
    t11, t12, t13, t14 = (read_table(f"table{k}") for k in (11, 12, 13, 14))
    time_constant: dict[DesignKey, float] = {}
    picks: dict[DesignKey, tuple[int, int, int]] = {}
    for case, name in _OPTIMISATION_TABLES.items():
        for row in read_table(name):
            key = (case, int(row["actuators"]))
            time_constant[key] = float(row["time_constant_ms"])
            picks[key] = (int(row["propeller"]), int(row["motor"]), int(row["battery"]))
    return PaperValidation(
        accel_ms=_per_design(t11, "ta{n}_ms"),
        decel_ms=_per_design(t11, "td{n}_ms"),
        simulated_ms=_per_design(t12, "t{n}_ms"),
        simulated_diff_ms=_per_design(t12, "dt{n}_ms"),
        measured_ms=_per_design(t13, "t{n}_ms"),
        measured_diff_ms=_per_design(t13, "dt{n}_ms"),
        estimated_flight_min=_per_design(t14, "te{n}_min"),
        optimized_flight_min=_per_design(t14, "to{n}_min"),
        time_constant_ms=time_constant,
        picks=picks,
    )


def design_keys() -> list[DesignKey]:
    """The 9 designs in the paper's order: I-4, I-6, I-8, II-4, ..., III-8."""
    return [(case, n) for case in TEST_CASES for n in ACTUATOR_COUNTS]


def measured_mean_ms(paper: PaperValidation) -> dict[DesignKey, float]:
    """Table 13's T_i before rounding: the mean of Table 11's T_a,i and T_d,i (ms)."""
    return {k: 0.5 * (paper.accel_ms[k] + paper.decel_ms[k]) for k in design_keys()}


def rise_time_differences_ms(
    simulated_ms: Mapping[DesignKey, float], paper: PaperValidation
) -> dict[DesignKey, float]:
    """Table 12's ΔT_i = T_i − mean(T_a,i, T_d,i) (ms, unrounded) for the given T_i."""
    mean = measured_mean_ms(paper)
    return {k: simulated_ms[k] - mean[k] for k in simulated_ms}


def time_constant_differences_ms(
    estimate_ms: Mapping[DesignKey, float], paper: PaperValidation
) -> dict[DesignKey, float]:
    """Table 13's ΔT_i = mean(T_a,i, T_d,i) − the eq. 8 estimate (ms, unrounded)."""
    mean = measured_mean_ms(paper)
    return {k: mean[k] - estimate_ms[k] for k in estimate_ms}


@dataclass(frozen=True)
class Mismatch:
    """A printed number that the paper's own arithmetic does not give.

    Attributes
    ----------
    table : str
        ``"Table 12"``, ``"Table 13"``.
    cell : str
        Which cell, e.g. ``"II, ΔT_8"``.
    printed : float
        What the paper prints.
    recomputed : float
        What its own inputs give (rounded by :func:`round_half_away`).
    how : str
        The arithmetic, e.g. ``"128 − 123"``.
    """

    table: str
    cell: str
    printed: float
    recomputed: float
    how: str


def paper_arithmetic(paper: PaperValidation | None = None) -> list[Mismatch]:
    """Redo Tables 12 and 13 from Tables 8–11 and list every cell that differs.

    Table 13's T_i = round(mean(T_a,i, T_d,i)) and ΔT_i = T_i − (Tables 8–10's time constant);
    Table 12's ΔT_i = round(T_i − mean(T_a,i, T_d,i)), rounding halves away from zero.

    Parameters
    ----------
    paper : PaperValidation, optional
        The printed tables (read from ``reference/paper/`` when omitted).

    Returns
    -------
    list of Mismatch
        Empty if every printed cell follows.
    """
    paper = paper or load_paper_validation()
    mean = measured_mean_ms(paper)
    table12_diff = rise_time_differences_ms(paper.simulated_ms, paper)
    out: list[Mismatch] = []
    for key in design_keys():
        case, n = key
        t13 = round_half_away(mean[key])
        if t13 != paper.measured_ms[key]:
            out.append(
                Mismatch(
                    "Table 13",
                    f"{case}, T_{n}",
                    paper.measured_ms[key],
                    t13,
                    f"({paper.accel_ms[key]:g} + {paper.decel_ms[key]:g}) / 2",
                )
            )
        d13 = round_half_away(t13 - paper.time_constant_ms[key])
        if d13 != paper.measured_diff_ms[key]:
            out.append(
                Mismatch(
                    "Table 13",
                    f"{case}, ΔT_{n}",
                    paper.measured_diff_ms[key],
                    d13,
                    f"{t13:g} − {paper.time_constant_ms[key]:g}",
                )
            )
        d12 = round_half_away(table12_diff[key])
        if d12 != paper.simulated_diff_ms[key]:
            out.append(
                Mismatch(
                    "Table 12",
                    f"{case}, ΔT_{n}",
                    paper.simulated_diff_ms[key],
                    d12,
                    f"{paper.simulated_ms[key]:g} − {mean[key]:g}",
                )
            )
    return out


def _relative(te: np.ndarray, to: np.ndarray) -> np.ndarray:
    return (te - to) / te


SPREAD_DEFINITIONS: dict[str, Callable[[np.ndarray, np.ndarray], float]] = {
    "sample std of (T_e − T_o)/T_e": lambda te, to: float(np.std(_relative(te, to), ddof=1)),
    "population std of (T_e − T_o)/T_e": lambda te, to: float(np.std(_relative(te, to))),
    "sample std of (T_e − T_o)/T_o": lambda te, to: float(np.std((te - to) / to, ddof=1)),
    "population std of (T_e − T_o)/T_o": lambda te, to: float(np.std((te - to) / to)),
    "rms of (T_e − T_o)/T_e": lambda te, to: float(np.sqrt(np.mean(_relative(te, to) ** 2))),
    "rms of (T_e − T_o)/T_o": lambda te, to: float(np.sqrt(np.mean(((te - to) / to) ** 2))),
    "mean |T_e − T_o|/T_e": lambda te, to: float(np.mean(np.abs(_relative(te, to)))),
    "sample std of ln(T_e/T_o)": lambda te, to: float(np.std(np.log(te / to), ddof=1)),
    "sample std of (T_e − T_o) / mean T_e": lambda te, to: float(
        np.std(te - to, ddof=1) / np.mean(te)
    ),
    "sample std of (T_e − T_o) / mean T_o": lambda te, to: float(
        np.std(te - to, ddof=1) / np.mean(to)
    ),
}
"""Candidate readings of Table 14's "standard deviation between measured and estimated flight
times ... 12.8 %", each a function of the arrays (T_e, T_o) returning a fraction."""

PAPER_SPREAD_PERCENT = 12.8
"""Table 14's spread as the text of section 4 quotes it (percent)."""

RISE_LEVEL_PERCENT = 100.0 * RISE_FRACTION


def spreads_percent(
    estimated_min: list[float] | np.ndarray, optimized_min: list[float] | np.ndarray
) -> dict[str, float]:
    """Every :data:`SPREAD_DEFINITIONS` applied to flight times T_e, T_o (percent, unrounded)."""
    te, to = np.asarray(estimated_min, dtype=float), np.asarray(optimized_min, dtype=float)
    return {name: 100.0 * f(te, to) for name, f in SPREAD_DEFINITIONS.items()}


def flight_time_spreads(paper: PaperValidation | None = None) -> dict[str, float]:
    """Every :data:`SPREAD_DEFINITIONS` applied to Table 14 as printed (percent, unrounded).

    Returns
    -------
    dict
        Definition → value in percent; the ones that round to the paper's 12.8 % are those
        with ``round(value, 1) == 12.8``.
    """
    paper = paper or load_paper_validation()
    keys = design_keys()
    return spreads_percent(
        [paper.estimated_flight_min[k] for k in keys],
        [paper.optimized_flight_min[k] for k in keys],
    )


# --- the designs the paper simulated (Tables 11-13) ---------------------------------------------


@dataclass(frozen=True)
class SimulatedDesign:
    """One of the 9 designs whose actuator the paper simulated and measured.

    Attributes
    ----------
    test_case : str
        ``"I"``, ``"II"`` or ``"III"``.
    actuators : int
        N_a.
    propeller, motor, battery : int
        The components simulated (1-based).
    note : str
        Where the pick comes from, and anything doubtful about it.
    """

    test_case: str
    actuators: int
    propeller: int
    motor: int
    battery: int
    note: str = "as printed in Tables 8-10"

    @property
    def key(self) -> DesignKey:
        """(test case, N_a)."""
        return (self.test_case, self.actuators)

    @property
    def label(self) -> str:
        """E.g. ``"II-8"``."""
        return f"{self.test_case}-{self.actuators}"


SIMULATED_DESIGNS: tuple[SimulatedDesign, ...] = (
    SimulatedDesign("I", 4, 4, 3, 3),
    SimulatedDesign(
        "I",
        6,
        3,
        3,
        3,
        "propeller 3 as printed in Table 8 and as Table 12's 92 ms implies; Table 8's 165 ms and "
        "60.0 min belong to propeller 4 ('multicopter errata C3 V4'). C_p of propeller 3 is "
        "not pinned by any reported number (propeller_cp.3 of the installed assumptions.toml).",
    ),
    SimulatedDesign("I", 8, 4, 2, 3),
    SimulatedDesign("II", 4, 4, 3, 3),
    SimulatedDesign("II", 6, 4, 3, 3),
    SimulatedDesign("II", 8, 4, 1, 3),
    SimulatedDesign("III", 4, 1, 1, 1),
    SimulatedDesign("III", 6, 1, 1, 1),
    SimulatedDesign(
        "III",
        8,
        1,
        1,
        1,
        "as printed; Table 12's 53 ms for it does not fit a simulation that gives 41 ms for the "
        "same components at N_a = 4 and 6 ('multicopter errata V3')",
    ),
)
"""The components simulated for Tables 11–13: the paper's printed picks of Tables 8–10 (a test
checks they agree)."""

FIT_EXCLUDED: dict[DesignKey, str] = {
    ("I", 6): "its propeller 3 has an assumed C_p that no reported number pins",
    ("III", 8): "Table 12's 53 ms is inconsistent with III-4 and III-6 ('multicopter errata V3')",
}
"""Designs left out of the step-fraction fit, and why."""


def payload_kg(test_case: str) -> float:
    """m_L of a test case (section 4: 1.5 kg for II, none for I and III)."""
    return float(PROBLEM_TEST_CASES[test_case].payload_kg)


def simulate_designs(
    protocol: StepProtocol | None = None,
    *,
    designs: tuple[SimulatedDesign, ...] = SIMULATED_DESIGNS,
    catalog: Catalog | None = None,
    assumptions: Assumptions | None = None,
    thrust_basis: str = "eq32",
    duration_s: float | None = None,
    samples: int = 401,
) -> dict[DesignKey, DesignSimulation]:
    """Simulate each design's actuator about hover (:func:`multicopter.simulate.simulate_design`).

    Parameters
    ----------
    protocol : StepProtocol, optional
        Default: the fitted step of ``reference/assumptions.toml``.
    designs : tuple of SimulatedDesign
        Default :data:`SIMULATED_DESIGNS`.
    catalog, assumptions : optional
        Default: the paper's datasheets and the project's assumptions.
    thrust_basis : str
        ``eq32`` or ``eq19`` (:data:`multicopter.simulate.THRUST_BASES`).
    duration_s, samples : optional
        Length and samples of each response (for figures; the rise time depends on neither);
        see :func:`multicopter.simulate.simulate_step`.

    Returns
    -------
    dict
        (test case, N_a) → DesignSimulation.
    """
    assumptions = assumptions or paper_assumptions()
    catalog = catalog or paper_catalog()
    protocol = protocol or default_step_protocol(assumptions)
    return {
        d.key: simulate_design(
            catalog,
            assumptions,
            d.propeller,
            d.motor,
            d.battery,
            d.actuators,
            payload_kg(d.test_case),
            protocol=protocol,
            thrust_basis=thrust_basis,
            duration_s=duration_s,
            samples=samples,
        )
        for d in designs
    }


@dataclass(frozen=True)
class StepFractionFit:
    """The step fraction that best reproduces Table 12.

    Attributes
    ----------
    fraction : float
        V_i steps from ``fraction`` × V_hover to V_hover.
    rms_ms : float
        Root-mean-square of (ours − printed) over the fitted designs (ms).
    residuals_ms : dict
        (ours − printed) for every design of :data:`SIMULATED_DESIGNS`, fitted or not (ms).
    fitted : tuple of DesignKey
        The designs the fit used (all but :data:`FIT_EXCLUDED`).
    thrust_basis : str
        The hover thrust used.
    """

    fraction: float
    rms_ms: float
    residuals_ms: dict[DesignKey, float]
    fitted: tuple[DesignKey, ...]
    thrust_basis: str


def fit_step_fraction(
    *,
    catalog: Catalog | None = None,
    assumptions: Assumptions | None = None,
    thrust_basis: str = "eq32",
    bounds: tuple[float, float] = (0.5, 0.95),
    xatol: float = 1e-4,
) -> StepFractionFit:
    """Fit the step fraction to Table 12 by least squares over the designs it pins.

    Every design of :data:`SIMULATED_DESIGNS` except :data:`FIT_EXCLUDED` contributes
    (ours − printed)² in ms² (printed values are integers, so a perfect fit leaves residuals up
    to ±0.5 ms). ``scipy.optimize.minimize_scalar`` on ``bounds``, to ``xatol``.

    Returns
    -------
    StepFractionFit
    """
    from scipy.optimize import minimize_scalar

    assumptions = assumptions or paper_assumptions()
    catalog = catalog or paper_catalog()
    paper = load_paper_validation()
    fitted = tuple(d.key for d in SIMULATED_DESIGNS if d.key not in FIT_EXCLUDED)

    def residuals(fraction: float, designs: tuple[SimulatedDesign, ...]) -> dict[DesignKey, float]:
        sims = simulate_designs(
            StepProtocol(fraction),
            designs=designs,
            catalog=catalog,
            assumptions=assumptions,
            thrust_basis=thrust_basis,
        )
        return {k: 1000.0 * s.rise_time_s - paper.simulated_ms[k] for k, s in sims.items()}

    fit_designs = tuple(d for d in SIMULATED_DESIGNS if d.key in fitted)
    result = minimize_scalar(
        lambda f: sum(r * r for r in residuals(f, fit_designs).values()),
        bounds=bounds,
        method="bounded",
        options={"xatol": xatol},
    )
    fraction = float(result.x)
    every = residuals(fraction, SIMULATED_DESIGNS)
    rms = math.sqrt(sum(every[k] ** 2 for k in fitted) / len(fitted))
    return StepFractionFit(fraction, rms, every, fitted, thrust_basis)


# --- Tables 11-14, ours beside the paper's -----------------------------------------------------


@dataclass(frozen=True)
class DesignValidation:
    """One design's row of Tables 11–14, the paper's numbers beside ours (ms, min).

    Attributes
    ----------
    design : SimulatedDesign
    accel_ms, decel_ms, measured_mean_ms : float
        Table 11's T_a, T_d and their mean (Table 13's T before rounding).
    paper_simulated_ms, simulated_ms : float
        Table 12's T_i and our simulated 63 % rise time.
    paper_simulated_diff_ms, simulated_diff_ms : float
        Table 12's ΔT_i and ours (our T_i − measured mean).
    paper_estimate_ms, estimate_ms, estimate_tangent_ms : float
        The eq. 8 time constant: Tables 8–10's, ours (secant D_ω, the paper's) and ours with the
        tangent D_ω = 2T/ω.
    paper_measured_ms, paper_measured_diff_ms, measured_diff_ms : float
        Table 13's T_i and ΔT_i, and our ΔT_i (measured mean − our eq. 8 estimate).
    paper_flight_estimated_min, paper_flight_optimized_min, flight_optimized_min : float
        Table 14's T_e,i and T_o,i, and our flight time at the simulated pick.
    hover_throttle : float
        Our hover voltage over the pack voltage.
    """

    design: SimulatedDesign
    accel_ms: float
    decel_ms: float
    measured_mean_ms: float
    paper_simulated_ms: float
    simulated_ms: float
    paper_simulated_diff_ms: float
    simulated_diff_ms: float
    paper_estimate_ms: float
    estimate_ms: float
    estimate_tangent_ms: float
    paper_measured_ms: float
    paper_measured_diff_ms: float
    measured_diff_ms: float
    paper_flight_estimated_min: float
    paper_flight_optimized_min: float
    flight_optimized_min: float
    hover_throttle: float


@dataclass(frozen=True)
class ValidationTables:
    """Tables 11–14 reproduced.

    Attributes
    ----------
    designs : tuple of DesignValidation
        The 9 designs in the paper's order.
    protocol : StepProtocol
        The simulated step.
    thrust_basis : str
        The hover thrust (``eq32`` or ``eq19``).
    mismatches : list of Mismatch
        Cells of Tables 12–13 that the paper's own arithmetic does not give.
    spreads_paper_percent, spreads_ours_percent : dict
        Table 14's spread under every :data:`SPREAD_DEFINITIONS`, with the paper's T_o and with
        ours.
    """

    designs: tuple[DesignValidation, ...]
    protocol: StepProtocol
    thrust_basis: str
    mismatches: list[Mismatch]
    spreads_paper_percent: dict[str, float]
    spreads_ours_percent: dict[str, float]

    def as_dict(self) -> dict[str, object]:
        """A JSON-ready form (lists and plain numbers)."""
        rows = []
        for d in self.designs:
            row = {k: v for k, v in d.__dict__.items() if k != "design"}
            row |= {
                "test_case": d.design.test_case,
                "actuators": d.design.actuators,
                "propeller": d.design.propeller,
                "motor": d.design.motor,
                "battery": d.design.battery,
                "note": d.design.note,
            }
            rows.append(row)
        return {
            "step_from_fraction": self.protocol.from_fraction,
            "step_to_fraction": self.protocol.to_fraction,
            "thrust_basis": self.thrust_basis,
            "designs": rows,
            "paper_arithmetic_mismatches": [m.__dict__ for m in self.mismatches],
            "table14_spread_percent": {
                "paper": self.spreads_paper_percent,
                "ours": self.spreads_ours_percent,
            },
        }


def validation_tables(
    protocol: StepProtocol | None = None,
    *,
    catalog: Catalog | None = None,
    assumptions: Assumptions | None = None,
    thrust_basis: str = "eq32",
) -> ValidationTables:
    """Tables 11–14 with our simulation and evaluation beside the paper's numbers.

    Parameters
    ----------
    protocol : StepProtocol, optional
        Default: the fitted step (``rise_time_step_from`` in ``reference/assumptions.toml``).
    catalog, assumptions : optional
        Default: the paper's datasheets and the project's assumptions.
    thrust_basis : str
        ``eq32`` (default) or ``eq19``.

    Returns
    -------
    ValidationTables
    """
    paper = load_paper_validation()
    assumptions = assumptions or paper_assumptions()
    protocol = protocol or default_step_protocol(assumptions)
    sims = simulate_designs(
        protocol, catalog=catalog, assumptions=assumptions, thrust_basis=thrust_basis
    )
    mean = measured_mean_ms(paper)
    ours_ms = {k: 1000.0 * s.rise_time_s for k, s in sims.items()}
    estimate_ms = {k: 1000.0 * s.design.time_constant_s for k, s in sims.items()}
    rise_diff = rise_time_differences_ms(ours_ms, paper)
    tau_diff = time_constant_differences_ms(estimate_ms, paper)
    rows = []
    for d in SIMULATED_DESIGNS:
        k, s = d.key, sims[d.key]
        rows.append(
            DesignValidation(
                design=d,
                accel_ms=paper.accel_ms[k],
                decel_ms=paper.decel_ms[k],
                measured_mean_ms=mean[k],
                paper_simulated_ms=paper.simulated_ms[k],
                simulated_ms=ours_ms[k],
                paper_simulated_diff_ms=paper.simulated_diff_ms[k],
                simulated_diff_ms=rise_diff[k],
                paper_estimate_ms=paper.time_constant_ms[k],
                estimate_ms=estimate_ms[k],
                estimate_tangent_ms=1000.0 * s.time_constant_tangent_s,
                paper_measured_ms=paper.measured_ms[k],
                paper_measured_diff_ms=paper.measured_diff_ms[k],
                measured_diff_ms=tau_diff[k],
                paper_flight_estimated_min=paper.estimated_flight_min[k],
                paper_flight_optimized_min=paper.optimized_flight_min[k],
                flight_optimized_min=s.design.flight_time_min,
                hover_throttle=s.hover.throttle,
            )
        )
    te = [r.paper_flight_estimated_min for r in rows]
    return ValidationTables(
        designs=tuple(rows),
        protocol=protocol,
        thrust_basis=thrust_basis,
        mismatches=paper_arithmetic(paper),
        spreads_paper_percent=spreads_percent(te, [r.paper_flight_optimized_min for r in rows]),
        spreads_ours_percent=spreads_percent(te, [r.flight_optimized_min for r in rows]),
    )


def format_validation_tables(tables: ValidationTables | None = None) -> str:
    """Tables 11–14 as text (tabulate), ours beside the paper's, one row per design.

    Parameters
    ----------
    tables : ValidationTables, optional
        Default :func:`validation_tables` with its defaults.

    Returns
    -------
    str
    """
    t = tables or validation_tables()
    parts = [_table11(t), _table12(t), _table13(t), _table14(t), _table14_spread(t)]
    if t.mismatches:
        lines = [
            f"  {m.table}, {m.cell}: printed {m.printed:g}, its inputs give {m.recomputed:g} "
            f"({m.how})"
            for m in t.mismatches
        ]
        parts.append("The paper's own arithmetic ('multicopter errata V1'):\n" + "\n".join(lines))
    return "\n\n".join(parts)


def _block(title: str, headers: list[str], rows: list[list[object]]) -> str:
    """One table under its title, numbers to one decimal."""
    from tabulate import tabulate

    return f"{title}\n{tabulate(rows, headers=headers, floatfmt='.1f')}"


def _table11(t: ValidationTables) -> str:
    """Table 11: the paper's measured rise times."""
    return _block(
        "Table 11: measured rise times (ms), as printed",
        ["design", "T_a", "T_d", "mean"],
        [[d.design.label, d.accel_ms, d.decel_ms, d.measured_mean_ms] for d in t.designs],
    )


def _table12(t: ValidationTables) -> str:
    """Table 12: the simulated rise times, the paper's and ours, with the step simulated."""
    step = (
        f"V_i stepped from {t.protocol.from_fraction:g} to {t.protocol.to_fraction:g} x V_hover "
        f"(hover thrust {t.thrust_basis}); rise time read at {RISE_LEVEL_PERCENT:g} % of the "
        "thrust change"
    )
    return _block(
        f"Table 12: simulated rise times (ms). {step}",
        ["design", "pick", "T paper", "T ours", "ours-paper", "dT paper", "dT ours"],
        [
            [
                d.design.label,
                f"{d.design.propeller}/{d.design.motor}/{d.design.battery}",
                d.paper_simulated_ms,
                d.simulated_ms,
                d.simulated_ms - d.paper_simulated_ms,
                d.paper_simulated_diff_ms,
                d.simulated_diff_ms,
            ]
            for d in t.designs
        ],
    )


def _table13(t: ValidationTables) -> str:
    """Table 13: the measured time constants against the eq. 8 estimates."""
    return _block(
        "Table 13: measured time constants minus the eq. 8 estimate (ms)",
        ["design", "T paper", "mean T11", "eq.8 T8-10", "eq.8 ours", "eq.8 tangent", "dT paper",
         "dT ours"],
        [
            [
                d.design.label,
                d.paper_measured_ms,
                d.measured_mean_ms,
                d.paper_estimate_ms,
                d.estimate_ms,
                d.estimate_tangent_ms,
                d.paper_measured_diff_ms,
                d.measured_diff_ms,
            ]
            for d in t.designs
        ],
    )


def _table14(t: ValidationTables) -> str:
    """Table 14: the flight times estimated from the measured current and optimised."""
    return _block(
        "Table 14: flight times (min), T_e from measured current, T_o from the optimisation",
        ["design", "T_e paper", "T_o paper", "T_o ours", "(T_e-T_o)/T_e paper %"],
        [
            [
                d.design.label,
                d.paper_flight_estimated_min,
                d.paper_flight_optimized_min,
                d.flight_optimized_min,
                100.0
                * (d.paper_flight_estimated_min - d.paper_flight_optimized_min)
                / d.paper_flight_estimated_min,
            ]
            for d in t.designs
        ],
    )


def _table14_spread(t: ValidationTables) -> str:
    """Table 14's spread under each definition, the paper's and ours."""
    return _block(
        f"Table 14's spread (the paper quotes {PAPER_SPREAD_PERCENT:g} % without a definition)",
        ["definition", "paper T_o %", "our T_o %"],
        [
            [name, value, t.spreads_ours_percent[name]]
            for name, value in t.spreads_paper_percent.items()
        ],
    )
