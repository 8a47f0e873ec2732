"""Why a design problem has no solution, in the paper's terms.

:func:`diagnose` finds an irreducible infeasible subset of the MILP's rows and bounds
(:func:`milp.iis.find_iis`, a deletion filter over LP/MILP solves), groups it by equation,
names the designer limits in it (the paper's eq. 41 τ ≤ τ_max and eqs. 70–71 T_F, and the
``limit_*`` rows of :mod:`multicopter.limit_rows`), and states, from the exact enumeration
of every design (:mod:`multicopter.design`), the closest value any design reaches::

    eq. 41 (τ ≤ τ_max = 0.03 s) conflicts with eqs. 13–14, 32–40: the fastest design has
    τ = 38.3 ms (propeller 4, motor 1, battery 3)

How the rows are grouped (``detail``):

``"equations"`` (default)
    one group per equation family (the ``eqN`` prefix of the labels: all rows of eq. 35
    together, each ``limit_*`` row alone), and the column bounds, dropped first as one
    group and, if they are needed, split by column. The set is irreducible by groups:
    dropping any one group makes the problem feasible.
``"rules"``
    then by rule application inside the equations (``eq35[p1m1b1]``).
``"rows"``
    then single rows: an IIS in the strict sense (more solves).

The closest value comes from the exact physics; the MILP approximates n³ (eq. 60)
piecewise-linearly, so a limit on flight time can differ from it by the approximation
error (reported when the exact evaluation says a design would meet the limit).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from milp.iis import IIS, Element, IISError, find_iis

from .audit import equation_key, row_equations, rule_stem
from .constraints import LIMIT_LABELS
from .design import DesignPoint, enumerate_designs
from .formulation import Formulation
from .layout import SCALAR_EQUATIONS, equation_ranges
from .limit_checks import limit_checks

DETAILS = ("equations", "rules", "rows")

# label → (quantity words, unit, scale from the evaluator's unit, sentence for the best value)
_LIMIT_WORDS: dict[str, tuple[str, str, float, str]] = {
    "eq41": ("time constant", "ms", 1e3, "the fastest design has τ = {v} ms"),
    "eq71": ("flight time", "min", 1.0, "the longest flight time of any design is {v} min"),
    "limit_min_flight_time": ("flight time", "min", 1.0,
                              "the longest flight time of any design is {v} min"),
    "limit_max_time_constant": ("time constant", "ms", 1e3, "the fastest design has τ = {v} ms"),
    "limit_motor_current": ("motor current", "A", 1.0,
                            "the design closest to its motor's i_max draws {v} A against {b} A"),
    "limit_motor_power": ("motor power", "W", 1.0,
                          "the design closest to its motor's P_max needs {v} W against {b} W"),
    "limit_battery_current": ("battery current", "A", 1.0,
                              "the design closest to its battery's B_max draws {v} A against "
                              "{b} A"),
    "limit_min_thrust_to_weight": ("thrust-to-weight ratio", "", 1.0,
                                   "the highest thrust-to-weight ratio of any design is {v}"),
    "limit_max_price": ("price", "USD", 1.0, "the cheapest design costs {v} USD"),
    "limit_max_mass": ("take-off mass", "kg", 1.0, "the lightest design weighs {v} kg"),
}


@dataclass
class LimitFinding:
    """One designer limit in the conflict, and the closest any design comes to it.

    Attributes
    ----------
    label : str
        The row (``eq41``, ``eq71``, ``limit_max_price`` …).
    text : str
        The limit in words (``τ ≤ τ_max = 0.03 s``).
    quantity, unit : str
        What it bounds, and the unit of ``closest`` and ``bound``.
    closest, bound : float or None
        The best value of a design that meets the other limits of the conflict, and the
        limit it misses (per component for the datasheet limits); None if no design meets
        the other limits.
    design : tuple of int or None
        That design's (propeller, motor, battery).
    met_by_exact_physics : bool
        True if that design meets the limit when evaluated exactly: the MILP's
        approximations, not the physics, exclude it.
    sentence : str
        The finding in one clause.
    """

    label: str
    text: str
    quantity: str
    unit: str
    closest: float | None
    bound: float | None
    design: tuple[int, int, int] | None
    met_by_exact_physics: bool
    sentence: str

    def to_json(self) -> dict[str, Any]:
        """A JSON-ready dict."""
        return {
            "label": self.label, "text": self.text, "quantity": self.quantity,
            "unit": self.unit, "closest": self.closest, "bound": self.bound,
            "design": list(self.design) if self.design else None,
            "met_by_exact_physics": self.met_by_exact_physics, "sentence": self.sentence,
        }


@dataclass
class Conflict:
    """One group of the IIS in the paper's terms.

    Attributes
    ----------
    key : str
        ``eq35``, ``limit_max_price``, ``bounds`` …
    equations : list of int
        The equation numbers its rows cite.
    provenance : str
        The provenance of its first row (or the bound columns' description).
    rows, bounds : list of str
        Its row labels, and the columns whose bounds it holds.
    is_limit : bool
        Whether it is a designer limit.
    """

    key: str
    equations: list[int]
    provenance: str
    rows: list[str]
    bounds: list[str]
    is_limit: bool

    def to_json(self) -> dict[str, Any]:
        """A JSON-ready dict."""
        return {"key": self.key, "equations": self.equations, "provenance": self.provenance,
                "rows": self.rows, "bounds": self.bounds, "is_limit": self.is_limit}


@dataclass
class Diagnosis:
    """The result of :func:`diagnose`.

    Attributes
    ----------
    infeasible : bool
        False when the problem has a solution (then there is nothing else).
    message : str
        One paragraph for a person.
    limits : list of LimitFinding
    conflicts : list of Conflict
        Every group of the IIS, limits included, in model order.
    iis : IIS or None
        The subset itself (rows, bounds, solve counts).
    detail : str
        The grouping used (see the module docstring).
    """

    infeasible: bool
    message: str
    limits: list[LimitFinding] = field(default_factory=list)
    conflicts: list[Conflict] = field(default_factory=list)
    iis: IIS | None = None
    detail: str = "equations"

    @property
    def equations(self) -> list[int]:
        """Equation numbers of the conflict's groups other than the limits."""
        out: set[int] = set()
        for c in self.conflicts:
            if not c.is_limit:
                out.update(c.equations)
        return sorted(out)

    def to_json(self) -> dict[str, Any]:
        """A JSON-ready dict (``message``, ``limits``, ``conflicts``, ``equations``, ``iis``)."""
        return {
            "infeasible": self.infeasible,
            "message": self.message,
            "detail": self.detail,
            "limits": [f.to_json() for f in self.limits],
            "equations": self.equations,
            "conflicts": [c.to_json() for c in self.conflicts],
            "iis": self.iis.to_json() if self.iis else None,
        }


LIMIT_ROWS = {"eq41", "eq71", *LIMIT_LABELS}
"""The rows of the designer limits: the paper's τ ≤ τ_max and T_F, and the ``limit_*`` rows."""


def _group_keys(detail: str) -> tuple[list[Callable[[Element], str]], bool]:
    def equation(e: Element) -> str:
        return "bounds" if e.kind == "bounds" else equation_key(e.name)

    def bounds_by_column(e: Element) -> str:
        return f"bounds of {e.name}" if e.kind == "bounds" else equation_key(e.name)

    def rule_application(e: Element) -> str:
        return f"bounds of {e.name}" if e.kind == "bounds" else rule_stem(e.name)

    if detail == "equations":
        return [equation, bounds_by_column], False
    if detail == "rules":
        return [equation, bounds_by_column, rule_application], False
    if detail == "rows":
        return [equation, bounds_by_column, rule_application], True
    raise ValueError(f"detail must be one of {', '.join(DETAILS)}, not {detail!r}")


def diagnose(
    formulation: Formulation, *, detail: str = "equations", time_limit: float | None = None
) -> Diagnosis:
    """Explain why a formulation has no feasible design.

    Parameters
    ----------
    formulation : Formulation
        From :func:`multicopter.formulation.build`.
    detail : {"equations", "rules", "rows"}
        How far the IIS is refined (see the module docstring).
    time_limit : float, optional
        Seconds per MILP feasibility test.

    Returns
    -------
    Diagnosis
        ``infeasible=False`` (and a message saying so) when the problem is feasible.
    """
    keys, refine = _group_keys(detail)
    try:
        iis = find_iis(formulation.model, group_by=keys, refine=refine, time_limit=time_limit)
    except IISError:
        return Diagnosis(False, "the problem is feasible: there is no conflict to diagnose",
                         detail=detail)
    conflicts = _conflicts(formulation, iis)
    limits = _limit_findings(formulation, [c for c in conflicts if c.is_limit])
    return Diagnosis(True, _message(conflicts, limits), limits, conflicts, iis, detail)


def _conflicts(form: Formulation, iis: IIS) -> list[Conflict]:
    model = form.model
    groups: dict[str, list[Element]] = {}
    for e in iis.elements:
        key = "bounds" if e.kind == "bounds" else equation_key(e.name)
        groups.setdefault(key, []).append(e)
    out = []
    for key, members in groups.items():
        rows = [e.name for e in members if e.kind == "row"]
        bounds = [e.name for e in members if e.kind == "bounds"]
        if rows:
            prov = model.row(rows[0]).provenance
            nums: list[int] = []
            for label in rows:
                for k in row_equations(model.row(label)):
                    if k not in nums:
                        nums.append(k)
            text = prov.split(";")[0]
        else:
            nums = []
            for name in bounds:
                for k in _defining_equations(form, name):
                    if k not in nums:
                        nums.append(k)
            text = "column bounds (interval arithmetic over the catalog)"
        out.append(Conflict(key, nums, text, rows, bounds, key in LIMIT_ROWS))
    return out


def _defining_equations(form: Formulation, name: str) -> tuple[int, ...]:
    """The equations a column's bounds come from: its own (x₁ … x₂₁), else its block's."""
    block = form.layout.block_of(name)
    if block.key == "scalars":
        return (SCALAR_EQUATIONS[int(name[1:])],)
    return block.equation_numbers


def _limit_text(form: Formulation, label: str) -> str:
    a = form.assumptions
    if label == "eq41":
        return f"τ ≤ τ_max = {a.max_time_constant_s:g} s"
    if label == "eq71":
        return f"flight time ≥ T_F = {a.required_flight_time_min:g} min, i.e. x20 ≥ x19"
    return str(form.model.row(label).meta.get("limit", label))


def _checks(form: Formulation, point: DesignPoint, labels: list[str]
            ) -> dict[str, tuple[float, float, bool]]:
    """(value, bound, upper) of each limit at one design, in the evaluator's units."""
    a = form.assumptions
    out: dict[str, tuple[float, float, bool]] = {}
    if "eq41" in labels:
        out["eq41"] = (point.time_constant_s, a.max_time_constant_s, True)
    if "eq71" in labels:
        out["eq71"] = (point.flight_time_min, a.required_flight_time_min, False)
    others = [lab for lab in labels if lab not in ("eq41", "eq71")]
    if others:
        for c in limit_checks(point, form.catalog, a, form.spec.limits):
            if c.label in others:
                out[c.label] = (c.value, c.bound, c.upper)
    return out


def _miss(value: float, bound: float, upper: bool) -> float:
    """How far a value is from meeting its limit, as a ratio (≤ 1: met)."""
    if math.isinf(bound):
        return 0.0 if upper else math.inf
    if upper:
        return value / bound if bound > 0 else math.inf
    return bound / value if value > 0 else math.inf


def _limit_findings(form: Formulation, limits: list[Conflict]) -> list[LimitFinding]:
    if not limits:
        return []
    labels = [c.key for c in limits]
    spec = form.spec
    designs = enumerate_designs(form.catalog, form.assumptions, spec.n_actuators,
                                spec.payload_kg)
    checks = [(d, _checks(form, d, labels)) for d in designs]
    findings = []
    for label in labels:
        quantity, unit, scale, sentence = _LIMIT_WORDS.get(
            label, (label, "", 1.0, "the closest design reaches {v} against {b}"))
        others = [lab for lab in labels if lab != label]
        pool = [(d, c) for d, c in checks
                if all(c[o][0] <= c[o][1] if c[o][2] else c[o][0] >= c[o][1] for o in others)]
        text = _limit_text(form, label)
        if not pool:
            findings.append(LimitFinding(label, text, quantity, unit, None, None, None, False,
                                         "no design meets the other limits either"))
            continue
        best_d, best_c = min(pool, key=lambda dc: _miss(*dc[1][label]))
        value, bound, upper = best_c[label]
        met = _miss(value, bound, upper) <= 1.0
        v, b = value * scale, bound * scale
        clause = sentence.format(v=f"{v:.3g}" if abs(v) < 100 else f"{v:.1f}",
                                 b=f"{b:.3g}" if abs(b) < 100 else f"{b:.1f}")
        clause += (f" (propeller {best_d.propeller}, motor {best_d.motor}, battery "
                   f"{best_d.battery})")
        if others:
            clause += " among the designs that meet " + ", ".join(
                _limit_text(form, o) for o in others)
        if met:
            clause += (": by the exact physics that design meets the limit; the MILP's "
                       "piecewise-linear approximations exclude it")
        findings.append(LimitFinding(label, text, quantity, unit, v, b, best_d.components, met,
                                     clause))
    return findings


def _name_of(c: Conflict) -> str:
    if c.key.startswith("eq"):
        return f"eq. {c.key[2:]}"
    return c.key


def _message(conflicts: list[Conflict], limits: list[LimitFinding]) -> str:
    rest = [c for c in conflicts if not c.is_limit]
    nums: set[int] = set()
    bound_cols: list[str] = []
    named: list[str] = []
    for c in rest:
        if c.key == "bounds":
            bound_cols += c.bounds
        elif c.key.startswith("eq"):
            nums.update(c.equations or [int(c.key[2:])])
        else:
            named.append(c.key)
    parts = []
    if nums:
        parts.append(f"eq{'s' if len(nums) > 1 else ''}. {equation_ranges(nums)}")
    parts += named
    if bound_cols:
        parts.append("the bounds of " + ", ".join(bound_cols))
    against = " and ".join([", ".join(parts[:-1]), parts[-1]] if len(parts) > 1 else parts)
    if not limits:
        return f"no design satisfies {against} together (no designer limit is involved)"
    lim = " and ".join(f"{_name_of(c)} ({f.text})" for c, f in
                       zip([c for c in conflicts if c.is_limit], limits, strict=True))
    verb = "conflicts" if len(limits) == 1 else "conflict"
    with_what = f" with {against}" if against else ""
    return f"{lim} {verb}{with_what}: " + "; ".join(f.sentence for f in limits)
