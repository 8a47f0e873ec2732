"""The public entry point: validate, build, search, decide, verify, report."""

from __future__ import annotations

import dataclasses
import math
import time
from typing import Any

import numpy as np

from ..model import Model
from ..relax import LPRelaxation, QPRelaxation, make_lp_backend
from ..result import SolveResult, relative_gap
from .cuts import RootCuts, SecantCuts, add_root_cuts
from .options import BnbOptions, option_names
from .presolve import Presolved, presolve
from .problem import ImpliedBounds, Problem, build_problem
from .record import TreeRecorder, presolve_infeasible_record
from .report import EventLog, Progress
from .search import Outcome, Search
from .structure import Detected, detect


def solve(model: Model, options: BnbOptions | None = None, **overrides: Any) -> SolveResult:
    """Solve a MILP (or a convex MIQP) by branch-and-bound.

    Parameters
    ----------
    model : Model
        The model; a quadratic objective must be convex (PSD Q when
        minimising, NSD when maximising).
    options : BnbOptions, optional
        How to search (defaults: prove optimality, hybrid node selection,
        pseudo-cost branching with one-hot groups, heuristics on).
    **overrides
        Any :class:`BnbOptions` field, replacing the one in ``options``
        (``solve(m, time_limit=10, log="tree.tsv")``).

    Returns
    -------
    SolveResult
        ``status`` is ``optimal`` (tree exhausted, or within the requested
        gap), ``infeasible``, ``unbounded`` (x is then an integer-feasible
        witness and objective and bound are −∞, or +∞ for a maximisation),
        ``time_limit``, ``node_limit`` or ``error`` (node relaxations failed
        and the bound is not proven; x is the best point found, if any).
        Objective and bound are in the model's own sense.

    Raises
    ------
    ValueError
        For an unknown or invalid option (the message names it).
    milp.errors.ModelError
        For a quadratic objective that is not convex.
    milp.errors.SolutionViolationError
        If the point found violates a row, bound or integrality of the model
        (it names the row): a solver defect, never silenced.

    Notes
    -----
    An unbounded root relaxation means the problem is unbounded or
    infeasible; the solver then searches for any integer-feasible point (a
    depth-first search with objective 0). If one exists the problem is
    unbounded: for rational data the recession cone of the integer hull is
    the relaxation's (Meyer 1974), so an improving ray with integral
    integer part starts from that point. For a convex QP the same holds
    along a ray ``d`` with ``Qd = 0`` and ``cᵀd < 0``, which an exact LP test
    finds (see :meth:`milp.relax.QPRelaxation.has_unbounded_direction`).
    """
    opts = _options(options, overrides)
    start = time.perf_counter()
    original = build_problem(model, opts.int_tol)
    problem, detected = _with_hints(original, opts)
    reduction = presolve(problem, opts.feas_tol) if opts.presolve else None
    if reduction is not None and reduction.infeasible:
        return _proven_infeasible(model, problem, reduction, opts, start)
    if reduction is not None:
        problem = _with_implications_remapped(reduction.problem, problem.implied,
                                              reduction.columns, problem.n)
    cuts = _root_cuts(problem, opts, start)
    if cuts is not None:
        problem = cuts.problem
    tree = TreeRecorder(problem, opts.int_tol) if opts.record_tree else None
    out = _search(problem, opts, start, cuts, tree)
    _add_root_stats(out, problem, cuts, detected)
    if reduction is not None:
        _expand(out, reduction, original)
    result = _result(problem, out, time.perf_counter() - start)
    if tree is not None:
        result.tree = tree.record
    if opts.check and result.x is not None:
        model.check(result.x, tol=opts.feas_tol, int_tol=opts.int_tol)
    return result


def _with_hints(problem: Problem, opts: BnbOptions) -> tuple[Problem, Detected | None]:
    """The problem with the modeller's hints (priorities, structures) kept or dropped as
    ``opts.hints`` says, and the structure found by :func:`.structure.detect` when it runs
    (by default, only on a model without hints)."""
    has_hints = problem.priority is not None or bool(problem.structures)
    if not opts.hints and has_hints:
        problem = dataclasses.replace(problem, priority=None, structures=[])
        has_hints = False
    if opts.detect_structure or (opts.detect_structure is None and not has_hints):
        return detect(problem, opts.feas_tol)
    return problem, None


def _root_cuts(problem: Problem, opts: BnbOptions, start: float) -> RootCuts | None:
    """The root's cut loop (:func:`.cuts.add_root_cuts`) when cuts are on and the objective
    is linear, within the time limit; None otherwise."""
    if not opts.cuts or problem.is_quadratic:
        return None
    deadline = None if opts.time_limit is None else start + opts.time_limit
    return add_root_cuts(problem, opts.backend, deadline, opts.int_tol, opts.gomory_cuts,
                         opts.mir_cuts)


def _search(
    problem: Problem, opts: BnbOptions, start: float, cuts: RootCuts | None,
    tree: TreeRecorder | None,
) -> Outcome:
    """The tree search with the reporters ``opts`` asks for; an unbounded root relaxation
    settled (:func:`_unbounded_or_infeasible`)."""
    relaxation = _relaxation(problem, opts, cuts.backend if cuts is not None else None)
    events = EventLog(opts.log) if opts.log is not None else None
    progress = (
        Progress(opts.progress_interval, opts.progress_stream)
        if opts.progress_interval is not None
        else None
    )
    try:
        out = Search(problem, relaxation, opts, events=events, progress=progress, start=start,
                     tree=tree, nested_solve=solve).run()
        if out.status == "relaxation_unbounded":
            out = _unbounded_or_infeasible(problem, opts, start, out)
    finally:
        if events is not None:
            events.close()
    return out


def _add_root_stats(
    out: Outcome, problem: Problem, cuts: RootCuts | None, detected: Detected | None
) -> None:
    """Add the root cut loop's work and the structure detection's findings to ``out``."""
    if cuts is not None:
        out.lp_solves += cuts.lp_solves
        out.stats.update(
            cover_cuts=cuts.cuts - cuts.gomory - cuts.mir,
            gomory_cuts=cuts.gomory,
            gomory_cuts_dropped=cuts.gomory_dropped,
            mir_cuts=cuts.mir,
            mir_cuts_dropped=cuts.mir_dropped,
            cut_rounds=cuts.rounds,
            root_lp_bound=problem.to_model_sense(cuts.bound_before),
            root_bound_after_cuts=problem.to_model_sense(cuts.bound_after),
        )
    if detected is not None:
        out.stats.update(
            structure_probes=detected.probes,
            structure_fixed_to_zero=detected.fixed_to_zero,
            structure_implications=detected.implications,
            structure_priority_groups=detected.priority_groups,
        )


def _expand(out: Outcome, reduction: Presolved, original: Problem) -> None:
    """Bring ``out``'s point and pool back to the original columns and add what the
    presolve removed to its stats."""
    out.x = reduction.expand(out.x)
    if "pool" in out.stats:
        out.stats["pool"] = [reduction.expand(x) for x in out.stats["pool"]]
    out.stats.update(reduction.stats(original))


def _proven_infeasible(
    model: Model, problem: Problem, reduction: Presolved, opts: BnbOptions, start: float
) -> SolveResult:
    """The result when the presolve proves that no integer point exists (no search)."""
    if opts.log is not None:  # the log a caller asked for exists, with no node in it
        EventLog(opts.log).close()
    stats = reduction.stats(problem)
    out = Outcome("infeasible", None, math.inf, math.inf, 0, 0, reduction.infeasible, stats)
    result = _result(problem, out, time.perf_counter() - start)
    if opts.record_tree:
        result.tree = presolve_infeasible_record(
            "maximize" if problem.sign < 0 else "minimize", reduction.infeasible)
    return result


def _with_implications_remapped(
    reduced: Problem, implied: ImpliedBounds | None, columns: np.ndarray, n: int
) -> Problem:
    """The presolved problem with the implications in its own columns (``columns[k]`` is
    the original index of its column k)."""
    if implied is None:
        return reduced
    new_index = np.full(n, -1, dtype=np.int64)
    new_index[columns] = np.arange(columns.size)
    return dataclasses.replace(reduced, implied=implied.remapped(new_index, columns.size))


def _options(options: BnbOptions | None, overrides: dict[str, Any]) -> BnbOptions:
    base = options if options is not None else BnbOptions()
    unknown = sorted(set(overrides) - set(option_names()))
    if unknown:
        raise ValueError(
            f"unknown option(s) {', '.join(unknown)}; BnbOptions has {', '.join(option_names())}"
        )
    return dataclasses.replace(base, **overrides) if overrides else base


def _relaxation(
    problem: Problem, opts: BnbOptions, backend: Any = None
) -> LPRelaxation | QPRelaxation:
    """The node relaxation; ``backend``, if given, is an LP backend of ``problem.data`` that
    has already solved the root (the root cut loop's)."""
    if problem.is_quadratic:
        return QPRelaxation(problem.data, opts.backend, eps=opts.qp_eps)
    lp = backend if backend is not None else make_lp_backend(opts.backend, problem.data)
    secants = SecantCuts(problem, opts.feas_tol) if opts.secant_cuts else None
    return LPRelaxation(lp, secants if secants else None)


def _unbounded_or_infeasible(
    problem: Problem, opts: BnbOptions, start: float, root: Outcome
) -> Outcome:
    """Settle an unbounded root relaxation by looking for any integer-feasible point."""
    feas = problem.zero_objective()
    node_limit = None if opts.node_limit is None else max(0, opts.node_limit - root.nodes)
    feas_opts = dataclasses.replace(
        opts, node_selection="depth-first", node_limit=node_limit, rel_gap=0.0, abs_gap=0.0
    )
    relax = LPRelaxation(make_lp_backend(opts.backend, feas.data))
    out = Search(feas, relax, feas_opts, start=start, first_solution=True,
                 nested_solve=solve).run()
    nodes, lps = root.nodes + out.nodes, root.lp_solves + out.lp_solves
    stats = dict(out.stats, feasibility_search=True)
    if out.status == "optimal" and out.x is not None:
        return Outcome(
            "unbounded",
            out.x,
            -math.inf,
            -math.inf,
            nodes,
            lps,
            "the relaxation is unbounded and x is integer-feasible, so the problem is unbounded",
            stats,
        )
    if out.status == "infeasible":
        return Outcome(
            "infeasible",
            None,
            math.inf,
            math.inf,
            nodes,
            lps,
            "the relaxation is unbounded but no integer point is feasible",
            stats,
        )
    return Outcome(
        out.status,
        None,
        math.nan,
        -math.inf,
        nodes,
        lps,
        f"the relaxation is unbounded; {out.message} before an integer-feasible "
        "point was found (unbounded or infeasible)",
        stats,
    )


def _result(problem: Problem, out: Outcome, seconds: float) -> SolveResult:
    to = problem.to_model_sense
    has_x = out.x is not None
    if out.status == "unbounded":
        objective = bound = to(-math.inf)
    else:
        objective = to(out.value) if has_x else math.nan
        bound = to(out.bound) if not math.isnan(out.bound) else math.nan
    gap = relative_gap(objective, bound) if has_x else math.inf
    return SolveResult(
        status=out.status,
        x=out.x,
        objective=objective,
        bound=bound,
        gap=gap,
        nodes=out.nodes,
        lp_solves=out.lp_solves,
        seconds=seconds,
        message=out.message,
        solver="bnb",
        stats=out.stats,
    )
