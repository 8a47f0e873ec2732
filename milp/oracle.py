"""The oracle: the same model through ``scipy.optimize.milp`` (HiGHS's MIP solver).

Used to check the branch-and-bound (tests, benchmarks, ``python -m milp
solve --oracle``). ``mip_rel_gap`` defaults to 0 here: scipy's own default,
1e-4, lets HiGHS stop at a point that is not optimal.
"""

from __future__ import annotations

import contextlib
import ctypes
import math
import os
import sys
import time
from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import scipy.sparse as sp
from scipy.optimize import Bounds, LinearConstraint, milp

from .errors import ModelError, SolverError
from .model import MatrixForm, Model
from .result import SolveResult, relative_gap


def _flush_c_stdio() -> None:
    """Flush the C library's stdio buffers (HiGHS prints through them; a buffered line
    flushed after file descriptor 1 is restored would land on the real stdout)."""
    try:
        ctypes.CDLL(None).fflush(None)
    except (OSError, AttributeError, TypeError):  # no C library to call (not POSIX)
        pass


@contextlib.contextmanager
def solver_output_to_stderr() -> Iterator[None]:
    """Send what a solver's C or C++ code prints on file descriptor 1 to fd 2 meanwhile.

    scipy's HiGHS MIP sometimes prints a line (``HighsMipSolverData::...``) to the
    process's stdout, which would corrupt a ``--json`` answer printed there. The
    redirection is of file descriptor 1 itself, whatever ``sys.stdout`` is at the moment
    (``python -m milp`` points ``sys.stdout`` at stderr while it solves, so
    ``sys.stdout.fileno()`` would name the wrong descriptor), and the C library's buffers
    are flushed before it is undone.
    """
    for stream in (sys.stdout, sys.__stdout__):
        with contextlib.suppress(AttributeError, OSError, ValueError):
            stream.flush()
    _flush_c_stdio()
    try:
        saved = os.dup(1)
    except OSError:  # no file descriptor 1 at all: nothing can reach it
        yield
        return
    try:
        try:
            os.dup2(2, 1)
        except OSError:  # no stderr either: discard
            with open(os.devnull, "w") as devnull:
                os.dup2(devnull.fileno(), 1)
        yield
    finally:
        _flush_c_stdio()
        os.dup2(saved, 1)
        os.close(saved)


# scipy.optimize.milp's integer statuses.
_OPTIMAL, _LIMIT, _INFEASIBLE, _UNBOUNDED, _OTHER = 0, 1, 2, 3, 4
#: Ours for each of them (any other is "error").
_SCIPY_STATUS = {_OPTIMAL: "optimal", _LIMIT: "time_limit", _INFEASIBLE: "infeasible",
                 _UNBOUNDED: "unbounded"}


def solve(
    model: Model, *, time_limit: float | None = None, rel_gap: float = 0.0, check: bool = True
) -> SolveResult:
    """Solve a MILP with ``scipy.optimize.milp``.

    Parameters
    ----------
    model : Model
        A model with a linear objective.
    time_limit : float, optional
        Seconds for HiGHS; reaching it gives status ``time_limit``.
    rel_gap : float
        HiGHS's ``mip_rel_gap`` (0: prove optimality).
    check : bool
        Verify the point against the model's rows and bounds (raises
        :class:`milp.errors.SolutionViolationError` naming the row).

    Returns
    -------
    SolveResult
        As :func:`milp.bnb.solve` returns it, with ``solver="oracle"``. When
        HiGHS answers "unbounded" or "infeasible or unbounded", the oracle
        solves the feasibility problem (objective 0) to tell which.

    Raises
    ------
    milp.errors.ModelError
        For a quadratic objective (``scipy.optimize.milp`` is linear only).
    """
    if model.is_quadratic:
        raise ModelError(
            "the oracle (scipy.optimize.milp) cannot solve a quadratic objective; "
            "use milp.bnb.solve"
        )
    if rel_gap < 0:
        raise ValueError(f"rel_gap must be non-negative, got {rel_gap!r}")
    start = time.perf_counter()
    mf = model.matrix()
    c, c0, _ = mf.minimization()
    res = _scipy_milp(mf, c, time_limit, rel_gap)
    nodes = _node_count(res)
    status = _SCIPY_STATUS.get(res.status, "error")
    message = str(res.message)
    x = None if res.x is None else np.asarray(res.x, dtype=float)
    if res.status == _UNBOUNDED or (
        res.status == _OTHER and "unbounded or infeasible" in message.lower()
    ):
        # An unbounded relaxation says "unbounded or infeasible" only; a
        # feasible point settles it (for rational data, Meyer 1974).
        feas = _scipy_milp(mf, np.zeros(mf.n), _time_left(time_limit, start), rel_gap)
        nodes += _node_count(feas)
        point = np.asarray(feas.x, dtype=float) if feas.status == _OPTIMAL else None
        status, x, message = _settled_by_feasibility(
            _SCIPY_STATUS.get(feas.status, "error"), point, x, message)
    sign = -1.0 if mf.maximize else 1.0
    x, objective, bound = _objective_and_bound(
        status, x, res.fun, getattr(res, "mip_dual_bound", None), sign, c0)
    result = SolveResult(
        status=status, x=x, objective=objective, bound=bound,
        gap=relative_gap(objective, bound) if x is not None else math.inf, nodes=nodes,
        lp_solves=0, seconds=time.perf_counter() - start, message=message, solver="oracle",
        stats={"scipy_status": int(res.status)},
    )
    if check and x is not None:
        model.check(x)
    return result


def _scipy_milp(mf: MatrixForm, cost: np.ndarray, limit: float | None, rel_gap: float) -> Any:
    """One ``scipy.optimize.milp`` solve of the arrays with ``cost`` (minimised), what HiGHS
    prints on stdout sent to stderr."""
    options: dict = {"disp": False, "mip_rel_gap": float(rel_gap)}
    if limit is not None:
        options["time_limit"] = max(float(limit), 1e-3)
    constraints = [LinearConstraint(mf.A, mf.row_lower, mf.row_upper)] if mf.m else []
    with solver_output_to_stderr():
        return milp(
            cost,
            integrality=mf.integrality,
            bounds=Bounds(mf.col_lower, mf.col_upper),
            constraints=constraints,
            options=options,
        )


def _node_count(res: Any) -> int:
    """The nodes of a ``scipy.optimize.milp`` answer or a HiGHS info (0 when it has no count)."""
    return int(getattr(res, "mip_node_count", 0) or 0)


def _time_left(time_limit: float | None, start: float) -> float | None:
    """The seconds of ``time_limit`` left since ``start`` (``time.perf_counter``)."""
    return None if time_limit is None else time_limit - (time.perf_counter() - start)


def _settled_by_feasibility(
    verdict: str, point: np.ndarray | None, x: np.ndarray | None, message: str
) -> tuple[str, np.ndarray | None, str]:
    """Status, point and message of an "unbounded (or infeasible)" answer once the
    feasibility solve (objective 0) said ``verdict``, with ``point`` if it found one.

    A feasible point makes the problem unbounded, none makes it infeasible; a feasibility
    solve that stopped (``time_limit``) or failed leaves the first answer's point ``x``.
    """
    if verdict == "optimal":
        return ("unbounded", point,
                message + "; a feasible point exists, so the problem is unbounded")
    if verdict == "infeasible":
        return "infeasible", None, message + "; no feasible point exists"
    return ("time_limit" if verdict == "time_limit" else "error"), x, message


def _objective_and_bound(
    status: str, x: np.ndarray | None, value: Any, dual: Any, sign: float, c0: float
) -> tuple[np.ndarray | None, float, float]:
    """The point, objective and bound of an answer in the model's own sense.

    ``value`` and ``dual`` are the solver's minimised objective and dual bound without the
    constant ``c0`` (``value`` is read only when there is a point); ``sign`` is −1 for a
    maximisation. An unbounded answer has ∓inf for both, an infeasible one no point and a
    bound of ±inf.
    """
    if status == "unbounded":
        return x, sign * -math.inf, sign * -math.inf
    if status == "infeasible":
        return None, math.nan, sign * math.inf
    objective = sign * (float(value) + c0) if x is not None else math.nan
    bound = sign * (float(dual) + c0) if dual is not None and np.isfinite(dual) else math.nan
    return x, objective, bound


# -- an independent referee: highspy called directly ----------------------------------


def highspy_available() -> bool:
    """Whether the ``highspy`` package (the ``dev`` extra) can be imported."""
    try:
        import highspy  # noqa: F401
    except ImportError:
        return False
    return True


def highspy_lp(mf: MatrixForm, cost: np.ndarray) -> Any:
    """A :class:`milp.model.MatrixForm` as a ``highspy.HighsLp`` (columns, rows, integrality)
    with the given cost vector (minimised)."""
    import highspy

    lp = highspy.HighsLp()
    lp.num_col_, lp.num_row_ = mf.n, mf.m
    lp.col_cost_ = np.asarray(cost, dtype=float)
    lp.col_lower_ = np.asarray(mf.col_lower, dtype=float)
    lp.col_upper_ = np.asarray(mf.col_upper, dtype=float)
    lp.row_lower_ = np.asarray(mf.row_lower, dtype=float)
    lp.row_upper_ = np.asarray(mf.row_upper, dtype=float)
    csc = sp.csc_matrix(mf.A)
    csc.sort_indices()
    lp.a_matrix_.format_ = highspy.MatrixFormat.kColwise
    lp.a_matrix_.start_ = csc.indptr.astype(np.int32)
    lp.a_matrix_.index_ = csc.indices.astype(np.int32)
    lp.a_matrix_.value_ = csc.data.astype(float)
    lp.integrality_ = [highspy.HighsVarType.kInteger if k else highspy.HighsVarType.kContinuous
                       for k in mf.integrality]
    return lp


def solve_highspy(model: Model, *, time_limit: float | None = None) -> SolveResult:
    """Solve a MILP with ``highspy``'s MIP solver called directly, ``mip_rel_gap = 0``.

    An answer independent of :func:`solve` (scipy's wrapper, its options and its status
    mapping) and of :mod:`milp.bnb`, for settling a disagreement between the two
    (:func:`settle`). The point is not checked here (``settle`` checks every point);
    what its check finds is in ``stats["violations"]``. "Unbounded or infeasible" is
    settled as in :func:`solve`, by a feasibility solve.

    Raises
    ------
    milp.errors.SolverError
        When ``highspy`` is not installed.
    milp.errors.ModelError
        For a quadratic objective.
    """
    try:
        import highspy
    except ImportError as exc:
        raise SolverError("the highspy referee needs the highspy package") from exc
    if model.is_quadratic:
        raise ModelError("the highspy referee solves linear objectives only")
    start = time.perf_counter()
    mf = model.matrix()
    c, c0, _ = mf.minimization()
    ms = highspy.HighsModelStatus
    names = {ms.kOptimal: "optimal", ms.kInfeasible: "infeasible", ms.kTimeLimit: "time_limit",
             ms.kUnbounded: "unbounded"}
    h, status_code = _highspy_run(mf, c, time_limit)
    info = h.getInfo()
    nodes = _node_count(info)
    status = names.get(status_code, "error")
    message = f"highspy: {h.modelStatusToString(status_code)}"
    has_point = int(getattr(info, "primal_solution_status", 0) or 0) == 2  # kSolutionStatusFeasible
    x = np.asarray(h.getSolution().col_value, dtype=float) if has_point else None
    value = float(info.objective_function_value) if has_point else math.nan
    dual = float(getattr(info, "mip_dual_bound", math.nan))
    if status_code in (ms.kUnbounded, ms.kUnboundedOrInfeasible):
        feas, feas_status = _highspy_run(mf, np.zeros(mf.n), _time_left(time_limit, start))
        nodes += _node_count(feas.getInfo())
        point = (np.asarray(feas.getSolution().col_value, dtype=float)
                 if feas_status == ms.kOptimal else None)
        status, x, message = _settled_by_feasibility(
            names.get(feas_status, "error"), point, x, message)
    sign = -1.0 if mf.maximize else 1.0
    x, objective, bound = _objective_and_bound(status, x, value, dual, sign, c0)
    stats: dict[str, Any] = {}
    if x is not None:
        stats["violations"] = model.violations(x)
    return SolveResult(
        status=status, x=x, objective=objective, bound=bound,
        gap=relative_gap(objective, bound) if x is not None else math.inf, nodes=nodes,
        lp_solves=0, seconds=time.perf_counter() - start, message=message, solver="highspy",
        stats=stats,
    )


def _highspy_run(mf: MatrixForm, cost: np.ndarray, limit: float | None) -> tuple[Any, Any]:
    """One MIP solve of the arrays with ``cost`` (minimised) by a new ``highspy.Highs``,
    ``mip_rel_gap = 0``: the object and its model status."""
    import highspy

    with solver_output_to_stderr():
        h = highspy.Highs()
        h.setOptionValue("output_flag", False)
        h.setOptionValue("mip_rel_gap", 0.0)
        if limit is not None:
            h.setOptionValue("time_limit", max(float(limit), 1e-3))
        lp = highspy_lp(mf, cost)
        if h.passModel(lp) == highspy.HighsStatus.kError:
            raise SolverError("highspy refused the model (passModel returned an error)")
        h.run()
    return h, h.getModelStatus()


# -- settling a disagreement ----------------------------------------------------------------

#: Statuses that claim something about the model (the others say a search stopped).
VERDICTS = ("optimal", "infeasible", "unbounded")


@dataclass
class Settlement:
    """How two (or more) solvers' answers on one model compare, and who is right.

    Attributes
    ----------
    agree : bool
        Every answer gives the same verdict (status, and objective within the tolerance).
    right, wrong : list of str
        The answers (by name) the checks confirm, and those they refute. Both empty when
        the answers agree, or when nothing settles the disagreement.
    reasons : list of str
        One line per finding (a point's row check, a better checked point, the referee).
    referee : SolveResult or None
        The independent highspy solve, when one was run.
    """

    agree: bool
    right: list[str] = field(default_factory=list)
    wrong: list[str] = field(default_factory=list)
    reasons: list[str] = field(default_factory=list)
    referee: SolveResult | None = None

    @property
    def settled(self) -> bool:
        """Whether the answers agree or the checks name a right one."""
        return self.agree or bool(self.right)

    def describe(self) -> str:
        """One line for a person: agreement, or who is right and why."""
        if self.agree:
            return "the answers agree"
        head = (f"{' and '.join(self.right)} right, {' and '.join(self.wrong) or 'none'} wrong"
                if self.right else
                f"undecided{' (' + ' and '.join(self.wrong) + ' wrong)' if self.wrong else ''}")
        return f"{head}: " + "; ".join(self.reasons)

    def to_json(self) -> dict[str, Any]:
        """A JSON-ready dict (the referee as :meth:`SolveResult.to_json`, without x)."""
        ref = None
        if self.referee is not None:
            ref = self.referee.to_json()
            ref.pop("x")
        return {"agree": self.agree, "right": self.right, "wrong": self.wrong,
                "reasons": self.reasons, "referee": ref, "summary": self.describe()}


def _claim(r: SolveResult) -> str:
    if r.status == "optimal":
        return f"optimal {r.objective:.10g}"
    return r.status


def settle(
    model: Model,
    answers: dict[str, SolveResult],
    *,
    rel_tol: float = 1e-6,
    referee: bool = True,
    time_limit: float | None = None,
) -> Settlement:
    """Compare solvers' answers on ``model``; on a disagreement, find out who is right.

    The oracle is not ground truth. A disagreement (different verdicts, or optimal
    objectives more than ``rel_tol · max(1, |objective|)`` apart) is settled by exact
    checks, strongest first:

    1. every point is checked against the model's rows, bounds and integrality
       (:meth:`milp.model.Model.violations`, the absolute rule of :mod:`milp.feasibility`);
       an "optimal" answer whose point fails is wrong;
    2. a point that passes is attainable: it refutes an "infeasible" answer, and an
       "optimal" answer whose objective it beats by more than the tolerance;
    3. with ``referee`` and ``highspy`` installed, an independent solve
       (:func:`solve_highspy`, its point held to the same checks) confirms the answers that
       match its verdict and refutes those that do not.

    Parameters
    ----------
    model : Model
    answers : dict of str to SolveResult
        The answers by name (``{"bnb": ..., "oracle": ...}``).
    rel_tol : float
        How far apart two optimal objectives may be and still agree.
    referee : bool
        Run the highspy referee on a disagreement (when highspy is installed).
    time_limit : float, optional
        Seconds for the referee.
    """
    sense = -1.0 if model.matrix().maximize else 1.0  # a smaller sense·value is better
    results = list(answers.values())
    if all(r.status in VERDICTS for r in results) and all(
            _same(results[0], r, rel_tol) for r in results):
        return Settlement(True)
    out = Settlement(False)
    out.reasons.append(", ".join(f"{name} {_claim(r)}" for name, r in answers.items()))
    pool = dict(answers)
    if referee and highspy_available() and not model.is_quadratic:
        out.referee = pool[_REFEREE] = solve_highspy(model, time_limit=time_limit)
    # 1. every point's own row check; the attainable values of those that pass.
    valid, refuted = _row_checks(model, pool)
    # 2. what the checked points refute.
    refuted.update(_refuted_by_points(pool, valid, refuted, sense, rel_tol))
    out.reasons.extend(refuted.values())
    # 3. the referee, if it stands.
    _judge(out, answers, refuted, rel_tol)
    return out


#: The name of the highspy referee's answer among those :func:`settle` checks.
_REFEREE = "highspy (referee)"


def _close(a: float, b: float, rel_tol: float) -> bool:
    """Whether two objectives agree to ``rel_tol · max(1, |a|, |b|)``."""
    return abs(a - b) <= rel_tol * max(1.0, abs(a), abs(b))


def _same(a: SolveResult, b: SolveResult, rel_tol: float) -> bool:
    """Whether two answers give the same verdict (and optimal objectives that agree)."""
    if a.status != b.status:
        return False
    return a.status != "optimal" or _close(a.objective, b.objective, rel_tol)


def _row_checks(model: Model, pool: dict[str, SolveResult]
                ) -> tuple[dict[str, float], dict[str, str]]:
    """Step 1 of :func:`settle`: the objective of each point that holds every row, and why
    each "optimal" or "unbounded" answer whose point fails one is wrong."""
    valid: dict[str, float] = {}
    refuted: dict[str, str] = {}
    for name, r in pool.items():
        if r.x is None:
            continue
        bad = model.violations(r.x)
        if bad:
            what, amount = bad[0]
            if r.status in ("optimal", "unbounded"):
                refuted[name] = f"{name}'s point violates {what} by {amount:.3g}"
            continue
        valid[name] = model.objective_value(r.x)
    return valid, refuted


def _refuted_by_points(pool: dict[str, SolveResult], valid: dict[str, float],
                       refuted: dict[str, str], sense: float, rel_tol: float) -> dict[str, str]:
    """Step 2 of :func:`settle`: the verdicts not yet ``refuted`` that the best checked
    point refutes (an "infeasible", or an "optimal" it beats), and why."""
    if not valid:
        return {}
    best_name = min(valid, key=lambda k: sense * valid[k])
    best = valid[best_name]
    more: dict[str, str] = {}
    for name, r in pool.items():
        if name in refuted or r.status not in VERDICTS:
            continue
        if r.status == "infeasible":
            more[name] = f"{best_name}'s point holds every row (objective {best:.10g})"
        elif (r.status == "optimal" and sense * (r.objective - best) > 0
              and not _close(r.objective, best, rel_tol)):
            more[name] = (f"{best_name}'s checked point has objective {best:.10g}, better "
                          f"than {name}'s optimum {r.objective:.10g}")
    return more


def _judge(out: Settlement, answers: dict[str, SolveResult], refuted: dict[str, str],
           rel_tol: float) -> None:
    """Step 3 of :func:`settle`: fill ``out``'s right and wrong answers from what the checks
    refuted and from the referee's verdict, if it stands (one the checks did not refute)."""
    ref = out.referee
    ref_stands = ref is not None and ref.status in VERDICTS and _REFEREE not in refuted
    for name, r in answers.items():
        if name in refuted:
            out.wrong.append(name)
        elif ref_stands and r.status in VERDICTS:
            (out.right if _same(r, ref, rel_tol) else out.wrong).append(name)
    if ref_stands:
        out.reasons.append(f"the referee (highspy, called directly) says {_claim(ref)}")
    elif ref is not None:
        why = refuted.get(_REFEREE) or ref.status
        out.reasons.append(f"the referee (highspy) settles nothing: {why}")
    if not out.right and out.wrong:
        # Without a referee that stands, an answer the checks do not refute, while they
        # refute the others, is the right one (e.g. the better of two checked optima).
        out.right = [name for name, r in answers.items()
                     if name not in out.wrong and r.status in VERDICTS]
