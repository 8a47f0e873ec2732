"""Solve one design problem with a chosen solver, and list every tie.

Three solvers:

``bnb``
    the project's own branch-and-bound (:mod:`milp.bnb`) on the assembled MILP;
``oracle``
    ``scipy.optimize.milp`` (HiGHS) on the same matrices, ``mip_rel_gap = 0``;
``enumerate``
    every (propeller, motor, battery) evaluated with the nonlinear physics
    (:mod:`multicopter.design`), no piecewise-linear approximation.

The MILP solvers' points are polished (:mod:`milp.polish`: integers fixed at their
rounded values, LP re-solved), so that the objective is that of the integer
assignment, free of the integrality tolerance's slack through the big-M rows.

Certificates: every answer carries a :class:`Certificate`: the pick's objective under the exact
physics, a proven lower bound on the exact optimum over every design, and their relative gap.
In the consistent and compact layouts the approximations are exact at every design (tangents at
the catalog's values, as regions or as rows), so the MILP's own bound bounds the exact problem; in
the paper layout the secants' proven excess (:meth:`Formulation.objective_overestimate`) is
taken off it. Enumeration is exhaustive: its gap is 0.

Which design is reported among ties: the smallest (propeller, motor, battery), whatever the
solver or its LP backend found first (:func:`reported_among_ties`); the others are listed.

Ties: our branch-and-bound keeps a solution pool (:data:`POOL_REL_TOL`) and
every other triple in it whose polished objective is within
:data:`MILP_TIE_TOLERANCE` (relative) of the optimum ties: one tree. The oracle
adds a no-good cut δ_p + δ_m + δ_b ≤ 2 for each optimal triple and re-solves,
until the optimum gets worse by more than :data:`MILP_TIE_TOLERANCE`; every
triple found on the way ties. The tolerance is looser than the enumerator's exact
1e-9 because a MILP solver's optimum is exact only to its feasibility
tolerance (1e-7 absolute on rows whose values are ~1e-2, e.g. inertias).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from milp import SolveResult
from milp.bnb import solve as bnb_solve
from milp.oracle import solve as oracle_solve
from milp.polish import polish

from .assumptions import Assumptions
from .catalog import Catalog
from .design import (
    TIE_RELATIVE_TOLERANCE,
    DesignPoint,
    evaluate,
)
from .designs_layout import build_designs_model
from .errors import UserInputError
from .exhaustive import ExhaustiveAnswer, solve_exhaustive
from .formulation import Formulation, build
from .limit_checks import hover_diagnosis
from .problem import OBJECTIVES, Spec, objective

SOLVERS = ("bnb", "oracle", "enumerate")
CERTIFIED_GAP = 1e-6
"""A certificate whose relative gap is at most this says "certified optimal"."""
BOUND_SAFETY = 1e-9
"""Relative margin taken off a MILP's bound for its solver's tolerances (a bound reached
through rows that hold to 1e-9 is exact only to about that)."""


def safe_bound(bound: float) -> float:
    """A MILP's bound less :data:`BOUND_SAFETY` (relative); an infinite bound as it is."""
    return bound - BOUND_SAFETY * max(1.0, abs(bound)) if math.isfinite(bound) else bound


@dataclass(frozen=True)
class Certificate:
    """How close a reported design is, provably, to the exact optimum.

    Attributes
    ----------
    exact_objective : float
        The pick's objective under the exact physics (:func:`multicopter.design.evaluate`),
        in the units of ``--solver enumerate``'s ``objective`` (1/h, ms, W, USD, kg·cm²).
    bound : float
        A proven lower bound on the exact optimum over every design that meets the
        constraints exactly (every objective is minimised), same units. For every answer of
        :func:`solve_design` it is the exact optimum itself, from the exhaustive evaluation of
        every design (:mod:`multicopter.exhaustive`): a proof that holds whatever the MILP
        layout or its numerics did.
    gap : float
        (exact_objective − bound) / |exact_objective|.
    certified : bool
        gap <= :data:`CERTIFIED_GAP`.
    how : str
        Where the bound comes from, in words.
    milp_bound : float or None
        What the MILP alone proves about the exact optimum (its bound, less the solver's
        tolerance margin and, in the paper layout, the secants' proven excess; −inf where the
        layout's approximation may exclude designs), same units; None without a MILP.
    milp_bound_valid : bool or None
        Whether ``milp_bound`` is at most the exact optimum (to the tie tolerance): False is a
        MILP layout that is not exact on this catalog, and is said in the answer's message.
    """

    exact_objective: float
    bound: float
    gap: float
    certified: bool
    how: str
    milp_bound: float | None = None
    milp_bound_valid: bool | None = None

    @classmethod
    def of(cls, exact_objective: float, bound: float, how: str, *,
           milp_bound: float | None = None,
           milp_bound_valid: bool | None = None) -> Certificate:
        """The certificate of a pick's exact objective and a proven bound."""
        gap = _gap(exact_objective, bound)
        return cls(float(exact_objective), float(bound), float(gap), gap <= CERTIFIED_GAP, how,
                   None if milp_bound is None else float(milp_bound), milp_bound_valid)

    @property
    def milp_gap(self) -> float | None:
        """The gap the MILP's own bound leaves (None without a MILP)."""
        return None if self.milp_bound is None else _gap(self.exact_objective, self.milp_bound)

    def to_json(self) -> dict[str, Any]:
        """``{"exact_objective", "bound", "gap", "certified", "how", "milp_bound", "milp_gap",
        "milp_bound_valid"}`` (null for infinities and where there is no MILP)."""
        def num(v: float | None) -> float | None:
            return float(v) if v is not None and math.isfinite(v) else None

        return {"exact_objective": num(self.exact_objective), "bound": num(self.bound),
                "gap": num(self.gap), "certified": bool(self.certified), "how": self.how,
                "milp_bound": num(self.milp_bound), "milp_gap": num(self.milp_gap),
                "milp_bound_valid": self.milp_bound_valid}

    def describe(self) -> str:
        """One line for a person."""
        if self.certified:
            return f"certified optimal under the exact physics ({self.how})"
        if not math.isfinite(self.gap):
            return f"no proven bound on the exact optimum ({self.how})"
        return f"the exact optimum may be up to {100.0 * self.gap:.3g} % better ({self.how})"


def _gap(exact_objective: float, bound: float) -> float:
    scale = abs(exact_objective) if exact_objective != 0 else 1.0
    gap = (exact_objective - bound) / scale if math.isfinite(bound) else math.inf
    return max(gap, 0.0)


def reported_among_ties(designs: list[tuple[int, int, int]]) -> tuple[int, int, int]:
    """The design reported among exact ties: the smallest (propeller, motor, battery)."""
    return min(designs)
MILP_TIE_TOLERANCE = 1e-6
"""Relative difference below which two MILP optima tie (see the module docstring)."""
POOL_REL_TOL = 1e-4
"""The B&B's solution pool keeps points this close (relative) to its incumbent: wider than
:data:`MILP_TIE_TOLERANCE` because unpolished objectives sit up to ~1e-5 below the
polished ones (integrality tolerance through big-M rows), so no node holding a tie is pruned."""


@dataclass
class DesignResult:
    """The optimum of one design problem.

    Attributes
    ----------
    spec : Spec
    solver : str
    status : str
        The solver's status of the first solve (``optimal``, ``infeasible``, ...).
    design : tuple of int or None
        (propeller, motor, battery), 1-based.
    objective : float
        The MILP's objective value (as in the exported model); for
        ``enumerate`` the exact value of the same column (e.g. 1/flight time in 1/h).
    point : DesignPoint or None
        The exact nonlinear evaluation of the design.
    ties : list of tuple
        Other optimal (propeller, motor, battery) triples.
    nodes, seconds : int, float
        Summed over the solves (the first and the tie searches).
    milp_values : dict
        x₁…x₂₁ at the MILP's solution, in SI units (empty for ``enumerate``).
    objective_unit : str
        The unit of ``objective`` (the MILP's: ms for the time constant, kg·cm² for the
        inertias; for ``enumerate`` the same, so that the solvers compare).
    tree : milp.bnb.record.TreeRecord or None
        With the option ``record_tree=True`` (``bnb`` only): the search tree of the solve
        that gave the answer (the last, after any refinements; not the tie searches'
        re-solves of the oracle path nor the certificate's compact-layout solve).
    """

    spec: Spec
    solver: str
    status: str
    design: tuple[int, int, int] | None
    objective: float
    point: DesignPoint | None
    ties: list[tuple[int, int, int]] = field(default_factory=list)
    nodes: int = 0
    seconds: float = 0.0
    milp_values: dict[str, float] = field(default_factory=dict)
    results: list[SolveResult] = field(default_factory=list, repr=False)
    certificate: Certificate | None = None
    refinements: int = 0
    message: str = ""
    tree: Any = field(default=None, repr=False)
    infeasible_proven: bool = False
    """No design meets the constraints, by exhaustive evaluation (not only by the MILP)."""

    @property
    def proven(self) -> bool:
        """Whether the answer is settled: a certified pick, or no design by exhaustive
        evaluation."""
        if self.design is None:
            return self.infeasible_proven
        return self.certificate is not None and self.certificate.certified

    @property
    def total_power_w(self) -> float | None:
        """N_a × x17: the power of all propellers at hover [W] (what power means across N_a)."""
        if self.point is None:
            return None
        return self.spec.n_actuators * self.point.power_per_propeller_w

    @property
    def comparison_value(self) -> float:
        """What compares designs across N_a: the objective, except total power for power."""
        if self.spec.objective == "power" and self.point is not None:
            return float(self.total_power_w)
        if self.certificate is not None:
            return self.certificate.exact_objective
        return self.objective

    def to_json(self) -> dict[str, Any]:
        """The keys of ``multicopter optimize --json`` for one design."""
        p = self.point

        def num(v: float | None) -> float | None:
            return None if v is None or not math.isfinite(v) else float(v)

        return {
            "actuators": self.spec.n_actuators,
            "payload_kg": self.spec.payload_kg,
            "objective_name": self.spec.objective,
            "layout": None if self.solver == "enumerate" else self.spec.layout,
            "solver": self.solver,
            "status": self.status,
            "propeller": self.design[0] if self.design else None,
            "motor": self.design[1] if self.design else None,
            "battery": self.design[2] if self.design else None,
            "flight_time_min": num(p.flight_time_min) if p else None,
            "time_constant_ms": num(p.time_constant_ms) if p else None,
            "price_usd": num(p.price_usd) if p else None,
            "price_paper_usd": num(p.price_paper_usd) if p else None,
            "objective": num(self.objective),
            "objective_unit": OBJECTIVES[self.spec.objective].unit,
            "nodes": int(self.nodes),
            "seconds": float(self.seconds),
            "ties": [list(t) for t in self.ties],
            "milp": {k: num(v) for k, v in self.milp_values.items()},
            "certificate": self.certificate.to_json() if self.certificate else None,
            "total_power_w": num(self.total_power_w) if p else None,
            "hover_throttle": num(p.hover_throttle) if p else None,
            "hover_current_a": num(p.motor_current_a) if p else None,
            "flyable": bool(p.flyable) if p else None,
            "refinements": int(self.refinements),
            "proven": self.proven,
            "message": self.message,
        }


def _solve_model(form: Formulation, solver: str, options: dict[str, Any]) -> SolveResult:
    # Both solvers are imported with this module: an import on first use would fall inside
    # the first design's `seconds` (milp.bnb's modules, about 0.1-0.3 s), and only for bnb.
    if solver == "bnb":
        res = bnb_solve(form.model, **options)
    else:
        res = oracle_solve(form.model, **{k: v for k, v in options.items() if k == "time_limit"})
    if res.status == "optimal" and res.x is not None:
        # The objective of the integer assignment found, without the integrality
        # tolerance's slack through the big-M rows (milp.polish), so that ties compare.
        polished = polish(form.model, res.x)
        if polished is not None:
            res.x, res.objective = polished
            form.model.check(res.x)
    return res


def solve_design(
    catalog: Catalog,
    assumptions: Assumptions,
    spec: Spec,
    solver: str = "bnb",
    *,
    find_ties: bool = True,
    **options: Any,
) -> DesignResult:
    """Solve one design problem and list its ties.

    Parameters
    ----------
    catalog, assumptions, spec
        What to solve (see :func:`multicopter.formulation.build`).
    solver : str
        ``"bnb"``, ``"oracle"`` or ``"enumerate"``.
    find_ties : bool
        Search for every other optimal triple.
    **options
        Passed to the branch-and-bound (``time_limit``, ``node_limit``, ...).
    """
    if solver not in SOLVERS:
        raise UserInputError(f"--solver {solver!r}: choose one of {', '.join(SOLVERS)}")
    start = time.perf_counter()
    exact = solve_exhaustive(catalog, assumptions, spec)  # the proof behind every certificate
    if solver == "enumerate":
        return _enumerate(catalog, assumptions, spec, exact)
    if spec.layout == "designs":  # the physics outside the matrix: multicopter.designs_layout
        res = _solve_designs(catalog, assumptions, spec, solver, find_ties=find_ties,
                             **options)
    else:
        res = _solve_matrix(catalog, assumptions, spec, solver, find_ties=find_ties,
                            **options)
    checked = checked_against(res, exact, catalog, assumptions)
    checked.seconds = time.perf_counter() - start
    return checked


def _solve_matrix(catalog: Catalog, assumptions: Assumptions, spec: Spec, solver: str,
                  *, find_ties: bool, **options: Any) -> DesignResult:
    """:func:`solve_design` in a matrix layout (eqs. 12–74 as rows): the MILP's own answer,
    its certificate's bound being what the MILP alone proves (:func:`checked_against` puts
    the exhaustive proof beside it)."""
    start = time.perf_counter()
    form = build(catalog, assumptions, spec)
    check_resolvable(form)
    if solver == "bnb" and find_ties:
        # Ties in the same tree: a solution pool keeps every integer point near the optimum.
        options = {"pool_rel_tol": POOL_REL_TOL, **options}
    res, results, refinements = _solve_refined(form, solver, options, catalog, assumptions,
                                               spec)
    if res.x is None:
        return DesignResult(spec, solver, res.status, None, res.objective, None,
                            nodes=sum(r.nodes for r in results),
                            seconds=time.perf_counter() - start, results=results,
                            refinements=refinements, tree=res.tree,
                            message=infeasible_reason(catalog, assumptions, spec, res.status))
    # A time or node limit with an incumbent: the incumbent is reported with its certificate
    # (the tree's bound says how far from the exact optimum it can be); no tie search.
    found = form.design_of(res.x)
    values = {f"x{k}": form.si(f"x{k}", form.value(res.x, f"x{k}")) for k in range(1, 22)}
    ties, tie_results = _milp_ties(form, res, found, solver, options, find_ties)
    results += tie_results
    design, tied, point, value = _exact_among(
        [found, *ties], catalog, assumptions, spec)
    certificate = _certificate(form, res, value, spec)
    return DesignResult(
        spec, solver, res.status, design, res.objective, point,
        sorted(d for d in tied if d != design),
        nodes=sum(r.nodes for r in results), seconds=time.perf_counter() - start,
        milp_values=values, results=results, certificate=certificate,
        refinements=refinements, tree=res.tree, message=_stopped(res),
    )


def _solve_refined(form: Formulation, solver: str, options: dict[str, Any], catalog: Catalog,
                   assumptions: Assumptions, spec: Spec
                   ) -> tuple[SolveResult, list[SolveResult], int]:
    """The MILP solved, and solved again with the pick's tangent while the pick's exact
    objective or feasibility differs from the MILP's (a capped tangent set missed its n²).

    Returns
    -------
    res : SolveResult
        The last solve with a point (or the first without one), its bound the best any solve
        of the loop proved.
    results : list of SolveResult
        Every solve, in order.
    refinements : int
        How many times the model was refined.
    """
    res = _solve_model(form, solver, options)
    results = [res]
    refinements = 0
    bound = _proven_bound(res)
    while (res.x is not None and not _pick_is_exact(form, res, catalog, assumptions, spec)
           and form.refine(res.x)):
        # Every model of the loop is a relaxation, so each bound holds, and a solve stopped
        # without a point keeps the pick.
        again = _solve_model(form, solver, options)
        results.append(again)
        refinements += 1
        bound = max(bound, _proven_bound(again))
        if again.x is None:
            res.status = again.status if again.status != "optimal" else res.status
            break
        res = again
    res.bound = bound
    return res, results, refinements


def _milp_ties(form: Formulation, res: SolveResult, found: tuple[int, int, int], solver: str,
               options: dict[str, Any], find_ties: bool
               ) -> tuple[list[tuple[int, int, int]], list[SolveResult]]:
    """The other triples at the MILP's optimum, and the solves that found them: from the
    branch-and-bound's pool, or by a no-good cut per triple found and a solve again until the
    optimum changes. None unless ties are asked for and the solve proved its optimum."""
    if res.status != "optimal" or not find_ties:
        return [], []
    if "pool" in res.stats:
        return _ties_from_pool(form, res, found), []
    ties: list[tuple[int, int, int]] = []
    results: list[SolveResult] = []
    tied = found
    while True:
        form.exclude(tied, label=f"nogood{len(ties) + 1}")
        again = _solve_model(form, solver, options)
        results.append(again)
        if again.status != "optimal" or not _same(again.objective, res.objective):
            return ties, results
        tied = form.design_of(again.x)
        ties.append(tied)


def _exact_among(candidates: list[tuple[int, int, int]], catalog: Catalog,
                 assumptions: Assumptions, spec: Spec
                 ) -> tuple[tuple[int, int, int], list[tuple[int, int, int]], DesignPoint, float]:
    """Among the MILP's tied optima, the exact physics decides; exact ties are reported once.

    Returns
    -------
    design, tied, point, value
        The design reported, every candidate that ties with it exactly (itself included), its
        exact point and objective (in the model's units).
    """
    points = {d: _point_of(spec, catalog, assumptions, d) for d in candidates}
    unit = OBJECTIVES[spec.objective].model_units
    exact = {d: objective(spec.objective).value(pt) * unit for d, pt in points.items()}
    best_value = min(exact.values())
    tied = [d for d, v in exact.items() if _exact_tie(v, best_value)]
    design = reported_among_ties(tied)
    return design, tied, points[design], exact[design]


def _point_of(spec: Spec, catalog: Catalog, assumptions: Assumptions,
              design: tuple[int, int, int]) -> DesignPoint:
    """A design of the spec's problem under the exact physics."""
    return evaluate(catalog, assumptions, *design, spec.n_actuators, spec.payload_kg)


MAX_RESOLVABLE_COEFFICIENT = 1e12
"""The largest |coefficient| of a matrix layout's rows that its MILP is solved with. Beyond
it a row's terms span more than double precision resolves against the engine's 1e-6
tolerances: on the property suite's catalogs 5 of the 6 consistent models above 6e12 gave no
point or an error where designs exist, none of the 33 below 1e10 did (``reference/ERRATA.md``
F14, ``benchmarks/README.md``)."""


class UnresolvableModel(UserInputError):
    """A matrix layout's MILP whose coefficients cannot be resolved in double precision:
    refused before solving, with the row that shows it and the way out."""


def check_resolvable(form: Formulation) -> None:
    """Refuse to solve ``form`` when a coefficient exceeds :data:`MAX_RESOLVABLE_COEFFICIENT`.

    Raises
    ------
    UnresolvableModel
        Naming the largest coefficient's row (its label and equation) and the solver that
        answers any catalog (``--solver enumerate``).
    """
    A = form.model.matrix().A.tocoo()
    if A.nnz == 0:
        return
    k = int(np.argmax(np.abs(A.data)))
    largest = float(abs(A.data[k]))
    if largest <= MAX_RESOLVABLE_COEFFICIENT:
        return
    row = form.model.row(int(A.row[k]))
    label = f"{row.label}: {row.provenance}"
    raise UnresolvableModel(
        f"the {form.spec.layout} layout's MILP for this catalog has a coefficient of "
        f"{largest:.3g} (row {label}), beyond the {MAX_RESOLVABLE_COEFFICIENT:.0e} that the "
        "engine's 1e-6 tolerances resolve in double precision (the catalog's values span too "
        "many decades; reference/ERRATA.md F14): drop --layout and --solver for the exact "
        "answer by exhaustive evaluation (--solver enumerate), or narrow the catalog")


def _solve_designs(catalog: Catalog, assumptions: Assumptions, spec: Spec, solver: str,
                   *, find_ties: bool, **options: Any) -> DesignResult:
    """:func:`solve_design` for the designs layout (:mod:`multicopter.designs_layout`): the
    model's coefficients are the designs' exact objectives, so its bound certifies the pick
    and its ties are read off the coefficients."""
    start = time.perf_counter()
    built = build_designs_model(catalog, assumptions, spec)
    if len(built.designs) == 0:
        res = SolveResult("infeasible", message="no design meets the constraints")
        return DesignResult(spec, solver, "infeasible", None, math.nan, None,
                            seconds=time.perf_counter() - start, results=[res],
                            message=infeasible_reason(catalog, assumptions, spec, "infeasible"))
    if solver == "bnb":
        from milp.bnb import solve

        res = solve(built.model, **options)
    else:
        from milp.oracle import solve as oracle_solve

        res = oracle_solve(built.model, time_limit=options.get("time_limit"))
    if res.x is None:
        return DesignResult(spec, solver, res.status, None, res.objective, None,
                            nodes=res.nodes, seconds=time.perf_counter() - start, results=[res],
                            tree=res.tree)
    column = built.column_of(res.x)
    tied = (built.ties_of(column) if find_ties and res.status == "optimal"
            else [built.design_of(res.x)])
    design = reported_among_ties(tied)
    point = _point_of(spec, catalog, assumptions, design)
    exact = objective(spec.objective).value(point) * OBJECTIVES[spec.objective].model_units
    bound = safe_bound(res.bound) if math.isfinite(res.bound) else -math.inf
    certificate = Certificate.of(exact, bound, "the MILP's bound; the designs layout holds "
                                 "every design's exact objective")
    return DesignResult(spec, solver, res.status, design, res.objective, point,
                        sorted(d for d in tied if d != design), nodes=res.nodes,
                        seconds=time.perf_counter() - start, results=[res],
                        certificate=certificate, tree=res.tree, message=_stopped(res))


def _stopped(res: SolveResult) -> str:
    """Why a MILP solve that kept a point did not prove it optimal ("" when it did)."""
    if res.status == "optimal":
        return ""
    return f"the MILP stopped: {res.status}" + (f" ({res.message})" if res.message else "")


def infeasible_reason(catalog: Catalog, assumptions: Assumptions, spec: Spec,
                      status: str) -> str:
    """One line when no design can hover (the commonest reason a design problem has none)."""
    if status != "infeasible":
        return ""
    return hover_diagnosis(catalog, assumptions, spec) or ""


def _exact_tie(value: float, best_value: float) -> bool:
    return math.isclose(value, best_value, rel_tol=TIE_RELATIVE_TOLERANCE, abs_tol=0.0)


def _proven_bound(res: SolveResult) -> float:
    """What a solve proves about the model's optimum: its bound, or −inf without one."""
    if res.status == "optimal" and res.x is not None:
        return min(res.bound, res.objective) if math.isfinite(res.bound) else res.objective
    if res.status == "infeasible":
        return math.inf
    return res.bound if math.isfinite(res.bound) else -math.inf


def _pick_is_exact(form: Formulation, res: SolveResult, catalog: Catalog,
                   assumptions: Assumptions, spec: Spec) -> bool:
    """Whether the MILP's pick meets every constraint exactly and its exact objective is the
    MILP's: then no refinement can change the answer."""
    from .limit_checks import within_limits

    pick = form.design_of(res.x)
    point = _point_of(spec, catalog, assumptions, pick)
    exact = objective(spec.objective).value(point) * OBJECTIVES[spec.objective].model_units
    return (point.feasible and within_limits(point, catalog, assumptions, spec.limits)
            and exact <= res.objective + 1e-9 * max(1.0, abs(res.objective)))


def _certificate(form: Formulation, res: SolveResult, exact_objective: float,
                 spec: Spec) -> Certificate:
    """What the MILP alone proves about the exact optimum (see the module docstring); the
    exhaustive proof is put beside it by :func:`checked_against`."""
    milp_bound = safe_bound(res.bound)
    if form.exact_at_designs:
        return Certificate.of(exact_objective, milp_bound,
                              f"the MILP's bound; the {spec.layout} layout is exact at every "
                              "design")
    if not form.approximations_may_exclude():
        excess = form.objective_overestimate()
        return Certificate.of(exact_objective, milp_bound - excess,
                              f"the MILP's bound less the approximations' proven excess "
                              f"{excess:.3g}")
    # Eq. 71 could exclude a design that meets it exactly: the paper's model cannot bound the
    # exact problem.
    return Certificate.of(exact_objective, -math.inf,
                          "none: eq. 71 may exclude designs in the paper's approximation")


def checked_against(res: DesignResult, exact: ExhaustiveAnswer, catalog: Catalog,
                    assumptions: Assumptions) -> DesignResult:
    """A MILP's answer with the exhaustive proof put beside it: the certificate's bound is the
    exact optimum; the MILP's own bound is kept as ``milp_bound``, checked; the ties are the
    exact ones; and any disagreement is said in ``message``, never certified.

    A MILP layout is exact on a catalog only under conditions (``reference/ERRATA.md`` F10,
    F14); this is the check the code runs on every answer, so that a layout whose conditions
    fail on some catalog gives an uncertified answer that says why, not a wrong certificate.
    """
    spec, unit = res.spec, OBJECTIVES[res.spec.objective].model_units
    how = f"exhaustive evaluation of {exact.evaluated:,} designs"
    notes = [res.message] if res.message else []
    if res.design is None:
        return _checked_without_design(res, exact, notes)
    point = (res.point if res.point is not None
             else _point_of(spec, catalog, assumptions, res.design))
    value = objective(spec.objective).value(point) * unit
    milp_bound, valid = _checked_milp_bound(res, exact, notes)
    broken = _broken_checks(point, catalog, assumptions, spec)
    if broken or exact.optimum is None:
        notes.append(f"the MILP's pick {res.design} breaks {', '.join(broken) or 'a check'} "
                     "under the exact physics: it is not a design of this problem")
        res.certificate = Certificate(value, exact.value, math.inf, False,
                                      how + ": the pick is not admissible", milp_bound, valid)
        res.ties = []
        res.message = "; ".join(notes)
        return res
    if _same(value, exact.value):
        value = _reported_exact_tie(res, exact, value, notes, catalog, assumptions)
    res.certificate = Certificate.of(value, exact.value, how, milp_bound=milp_bound,
                                     milp_bound_valid=valid)
    if not _exact_tie(value, exact.value):
        notes.append(f"exhaustive evaluation finds {exact.optimum} at {exact.value:.6g} "
                     f"{OBJECTIVES[spec.objective].unit}, "
                     f"{100 * res.certificate.gap:.3g} % better than the MILP's pick: the "
                     f"{spec.layout} layout's answer is not the exact optimum on this catalog")
    res.message = "; ".join(notes)
    return res


def _checked_without_design(res: DesignResult, exact: ExhaustiveAnswer,
                            notes: list[str]) -> DesignResult:
    """A MILP answer without a design: infeasibility proven when enumeration finds none too,
    else the designs the MILP missed said in the message."""
    spec = res.spec
    res.infeasible_proven = exact.optimum is None
    if exact.optimum is not None:
        notes.append(f"the {spec.layout} layout's MILP ({res.status}) found no design, but "
                     f"exhaustive evaluation finds {exact.admissible:,} admissible, the best "
                     f"{exact.optimum} at {exact.value:.6g} "
                     f"{OBJECTIVES[spec.objective].unit} (--solver enumerate)")
    res.message = "; ".join(notes)
    return res


def _checked_milp_bound(res: DesignResult, exact: ExhaustiveAnswer, notes: list[str]
                        ) -> tuple[float | None, bool | None]:
    """The MILP's own bound, and whether it is at most the exact optimum (None when either is
    missing); a bound above it is said in ``notes``."""
    milp = res.certificate
    milp_bound = milp.bound if milp is not None else None
    valid = None
    if milp_bound is not None and exact.optimum is not None:
        valid = bool(milp_bound <= exact.value + TIE_RELATIVE_TOLERANCE * abs(exact.value))
        if not valid:
            notes.append(f"the MILP's bound {milp_bound:.6g} is above the exact optimum "
                         f"{exact.value:.6g}: the {res.spec.layout} layout is not exact on this "
                         "catalog (its bound is not used)")
    return milp_bound, valid


def _reported_exact_tie(res: DesignResult, exact: ExhaustiveAnswer, value: float,
                        notes: list[str], catalog: Catalog, assumptions: Assumptions) -> float:
    """The MILP's pick ties with the exact optimum to the MILP's own tolerance: among such
    ties the exact physics decides, as it does among the MILP's tied candidates. Sets the
    reported design, its point and its ties on ``res``; returns its objective."""
    spec, unit = res.spec, OBJECTIVES[res.spec.objective].model_units
    if not _exact_tie(value, exact.value):
        notes.append(f"the MILP's pick {res.design} is within its tolerance "
                     f"({_gap(value, exact.value):.1e} relative) of the exact optimum "
                     f"{exact.optimum}, which is reported")
    tied = [exact.optimum, *exact.ties]
    design = reported_among_ties(tied)
    if design != res.design:
        res.design = design
        res.point = _point_of(spec, catalog, assumptions, design)
        value = objective(spec.objective).value(res.point) * unit
    res.ties = sorted(d for d in tied if d != design)
    return value


def _broken_checks(point: DesignPoint, catalog: Catalog, assumptions: Assumptions,
                   spec: Spec) -> list[str]:
    """The paper's constraints and the limits a design breaks under the exact physics."""
    from .limit_checks import limit_checks

    broken = [] if point.meets_flight_time else ["eqs. 70-71"]
    if not point.meets_time_constant:
        broken.append("eq. 41")
    broken += ["--" + c.label.removeprefix("limit_").replace("_", "-")
               for c in limit_checks(point, catalog, assumptions, spec.limits) if not c.holds]
    return broken


def _ties_from_pool(form: Formulation, res: SolveResult, design: tuple[int, int, int]
                    ) -> list[tuple[int, int, int]]:
    """The other optimal triples among the B&B's pool, each polished and compared exactly."""
    best: dict[tuple[int, int, int], Any] = {}
    for x in res.stats["pool"]:  # sorted best first: keep each triple's best point
        best.setdefault(form.design_of(x), x)
    ties = []
    for triple, x in best.items():
        if triple == design:
            continue
        polished = polish(form.model, x)
        if polished is not None and _same(polished[1], res.objective):
            ties.append(triple)
    return sorted(ties)


def _same(a: float, b: float) -> bool:
    return abs(a - b) <= MILP_TIE_TOLERANCE * max(abs(a), abs(b))


def _enumerate(catalog: Catalog, assumptions: Assumptions, spec: Spec,
               exact: ExhaustiveAnswer) -> DesignResult:
    """``--solver enumerate``: the exhaustive answer (:mod:`multicopter.exhaustive`) as a
    :class:`DesignResult`."""
    if exact.optimum is None:
        return DesignResult(spec, "enumerate", "infeasible", None, math.nan, None,
                            seconds=exact.seconds, infeasible_proven=True,
                            message=infeasible_reason(catalog, assumptions, spec, "infeasible"))
    optimum = _point_of(spec, catalog, assumptions, exact.optimum)
    # The reported objective is the scalar referee's, so that every solver's number is the same
    # computation; the arrays agree with it bit for bit (tests/multicopter/test_exhaustive.py).
    value = objective(spec.objective).value(optimum) * OBJECTIVES[spec.objective].model_units
    return DesignResult(
        spec, "enumerate", "optimal", exact.optimum, value, optimum, list(exact.ties),
        seconds=exact.seconds,
        certificate=Certificate.of(value, exact.value,
                                   f"exhaustive evaluation of {exact.evaluated:,} designs"),
    )
