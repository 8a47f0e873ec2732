"""The tree search: pop a node, solve its relaxation, prune, close or branch.

Everything is in the internal minimisation sense (see :class:`Problem`);
the caller converts to the model's sense. Reporting goes through the
optional :class:`EventLog` and :class:`Progress` objects only.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..relax import Relaxed
from ..result import relative_gap
from .branching import Brancher, Decision
from .heuristics import DIVE_EVERY_NODES, DIVE_SHARE, HeuristicResult, Heuristics
from .options import BnbOptions
from .problem import Problem
from .propagate import NodePropagation, Propagator
from .record import TreeRecorder
from .redcost import tighten
from .reformulation import lattice_search
from .report import EventLog, Progress
from .submip import NestedSolve, solve_in_box
from .tree import Node, NodeQueue

#: A box of column bounds, (lower, upper).
_Box = tuple[np.ndarray, np.ndarray]

#: Children inherit their parent's propagated box (see Propagator.run's ``start``) and its
#: final bounds (:attr:`Node.base`, read instead of replaying the path from the root) while
#: the open nodes hold fewer bounds than this (two siblings share one box of 2·n floats);
#: beyond, they propagate from their own bounds, all rows again, and replay their path. A
#: budget in floats, not in nodes: on a small model a tree of many thousand open nodes
#: keeps its boxes.
PROPAGATION_BOX_FLOATS = 2**23
#: The RINS sub-MILP (:meth:`Search._rins`) searches at most this many nodes ...
RINS_NODES = 500
#: ... and runs only when at least this share of the integer columns is fixed in it.
RINS_MIN_FIXED = 0.5
#: RINS runs at a node at least this many nodes after its last run (after the root, for
#: its first) when a new incumbent has been found since, ...
RINS_EVERY_NODES = 50
#: ... at most this many times in all.
RINS_MAX_RUNS = 20
#: The root's RENS sub-MILP (:meth:`Search._rens`) searches at most this many nodes (0: no
#: RENS) ...
RENS_NODES = 500
#: ... once its fixing dive has fixed this share of the integer columns free at the root, ...
RENS_FIXING_RATE = 0.7
#: ... with the share halved after a neighbourhood without a point, at most this often.
RENS_ATTEMPTS = 2


#: The search's counters, in the order ``Outcome.stats`` lists them.
_COUNTERS = (
    "pruned",
    "infeasible",
    "integer_leaves",
    "incumbents",
    "heuristic_incumbents",
    "lp_failures",
    "rejected_points",
    "max_depth",
    "reduced_cost_fixings",
    "propagation_fixings",
    "propagation_infeasible",
    "rens_nodes",
    "lattice_nodes",
    "rins_nodes",
    "root_reduced_cost_fixings",
    "infeasible_unproven",
    "tolerance_branches",
    "lp_tolerance_leaves",
)


@dataclass
class Outcome:
    """What the search ended with (internal sense).

    ``status`` is ``optimal``, ``infeasible``, ``time_limit``, ``node_limit``,
    ``relaxation_unbounded`` (the root relaxation is unbounded: the caller
    decides between unbounded and infeasible) or ``error``.
    """

    status: str
    x: np.ndarray | None
    value: float
    bound: float
    nodes: int
    lp_solves: int
    message: str = ""
    stats: dict[str, Any] = field(default_factory=dict)


def _column_max(problem: Problem) -> np.ndarray:
    """Each column's largest coefficient magnitude in the rows (0 for an empty matrix)."""
    A = problem.data.A
    return np.asarray(abs(A).max(axis=0).todense()).ravel() if A.nnz else np.zeros(problem.n)


class Search:
    """One branch-and-bound search over a problem and a relaxation.

    Parameters
    ----------
    problem : Problem
    relaxation : LPRelaxation or QPRelaxation
    options : BnbOptions
    events, progress : optional reporters
    start : float
        ``time.perf_counter()`` at the start of the solve (time limits count from it).
    first_solution : bool
        Stop at the first incumbent (a feasibility search).
    tree : TreeRecorder or None
        Told of every node (:mod:`milp.bnb.record`).
    """

    def __init__(
        self,
        problem: Problem,
        relaxation: Any,
        options: BnbOptions,
        *,
        events: EventLog | None = None,
        progress: Progress | None = None,
        start: float | None = None,
        first_solution: bool = False,
        tree: TreeRecorder | None = None,
        nested_solve: NestedSolve | None = None,
    ):
        self.p = problem
        self.relax = relaxation
        self.o = options
        self.events = events
        self.progress = progress
        self.start = time.perf_counter() if start is None else start
        self.first_solution = first_solution
        # The engine's own entry point, for the sub-MILPs and the lattice search; handed in
        # by milp.bnb.solve, which imports this module (so no import cycle).
        self.nested_solve = nested_solve
        self.tree = tree
        self.queue = NodeQueue(options.node_selection)
        self.brancher = Brancher(problem, options.branching, options.one_hot, options.int_tol)
        self.heur = Heuristics(problem, relaxation, options.int_tol, options.feas_tol)
        self.propagator = Propagator(problem, options.feas_tol) if options.propagate else None
        self.node_propagation = NodePropagation()
        self._set_up_dives()
        self.inc_x: np.ndarray | None = None
        self.inc_value = math.inf
        self.pool: list[tuple[float, np.ndarray]] = []  # (internal value, point), pool mode
        # The smallest bound of every leaf closed without proof that it holds
        # nothing better than the incumbent (pruned within the gap, integral,
        # or failed): with the open nodes, it makes the reported bound honest.
        self.closed_bound = math.inf
        self.holes = 0  # leaves closed without a valid verdict (LP failure, rejected point)
        # The largest gap between an integer leaf's LP value and its own point's value when
        # no integer column was off its value at all (_tolerance_branching): the LP's rows
        # hold only to their feasibility tolerance, so its value can sit that far below
        # the point's, and no branching can close it.
        self.lp_tolerance_gap = 0.0
        self.nodes = 0
        self.lp_solves = 0
        self.next_id = 1
        self.stats: dict[str, int] = dict.fromkeys(_COUNTERS, 0)
        # Each column's largest coefficient magnitude in the rows (_tolerance_branching).
        self._col_max = _column_max(problem)
        self._last_dive = 0
        # The root's last LP (its bound, reduced costs, point and box), kept for the
        # reduced-cost fixing that every new incumbent repeats on it (_root_fixing), and
        # the global bounds that fixing has found so far (None: none yet).
        self._root_lp: tuple[float, np.ndarray, np.ndarray, np.ndarray, np.ndarray] | None = None
        self._global: tuple[np.ndarray, np.ndarray] | None = None
        # RINS runs so far, the node count at the last one and the incumbent it ran for.
        self._rins_runs = 0
        self._rins_at = 0
        self._rins_for = math.inf

    def _set_up_dives(self) -> None:
        """Hand the dives the propagator and the modeller's priority groups."""
        # Each dive fixing is propagated: a component chosen fixes the booleans that follow
        # from it without an LP each, and on MIPLIB gt2 the propagated dive finds the
        # incumbent that closes the tree in 116 nodes (46,695 without; bell3a pays 8 % more).
        self.heur.use_propagator(self.propagator)
        priority = self.brancher.group_priority
        # Groups the search decides first (the modeller's, or found by structure): read by
        # the dives here and by _rins_wanted at every node.
        self._priority_groups = bool(self.brancher.one_hot and priority.max(initial=0) > 0)
        if self._priority_groups:
            # The modeller's priority groups are decided first in a dive.
            order = np.argsort(-priority, kind="stable")
            self.heur.use_priority_groups([self.p.groups[g].members for g in order
                                           if priority[g] > 0])

    # -- small helpers -------------------------------------------------------------

    def elapsed(self) -> float:
        return time.perf_counter() - self.start

    def time_left(self) -> float | None:
        if self.o.time_limit is None:
            return None
        return max(0.0, self.o.time_limit - self.elapsed())

    def cutoff(self) -> float:
        """Nodes whose bound reaches this value cannot hold a better enough point."""
        if self.inc_x is None:
            return math.inf
        inc_model = abs(self.p.to_model_sense(self.inc_value))
        if self.o.pool_rel_tol is not None:  # keep every node that may hold a near-tie
            return self.inc_value + self.o.pool_rel_tol * max(1.0, inc_model)
        slack = max(
            self.o.abs_gap,
            self.o.rel_gap * max(1.0, inc_model),
            self.o.obj_tol * max(1.0, inc_model),
        )
        if self.p.integral_objective:
            # Any better integer point is at least 1 better, and node bounds are integers
            # then (Problem.round_bound): a bound above inc − 1 is at least inc. Half a unit,
            # not 1 − 1e-9: from |inc| ≈ 1e7 on, inc − (1 − 1e-9) rounds to inc − 1 in
            # floating point, and a node whose bound is inc − 1 was pruned with the better
            # point it held.
            slack = max(slack, 0.5)
        return self.inc_value - slack

    def global_bound(self) -> float:
        """A valid lower bound on the optimum now (between nodes)."""
        return min(self.closed_bound, self.queue.min_bound(), self.inc_value)

    def _log(
        self,
        event: str,
        node: Node,
        bound: float | None,
        objective: float | None = None,
        variable: str = "",
    ) -> None:
        if self.tree is not None:
            self.tree.event(event, node, bound, objective, variable)
        if self.events is None:
            return
        to = self.p.to_model_sense
        self.events.event(
            self.elapsed(),
            event,
            node.id,
            node.parent_id,
            node.depth,
            None if bound is None else to(bound),
            None if objective is None else to(objective),
            variable,
            node.change,
        )

    def _progress(self, force: bool = False) -> None:
        if self.progress is None:
            return
        t = self.elapsed()
        if not (force or self.progress.due(t)):
            return
        to = self.p.to_model_sense
        inc = to(self.inc_value) if self.inc_x is not None else math.nan
        bd = self.global_bound()
        bound = to(bd) if math.isfinite(bd) else (-self.p.sign * math.inf)
        self.progress.line(
            t,
            self.nodes,
            len(self.queue),
            self.lp_solves,
            inc if self.inc_x is not None else math.inf,
            bound,
            relative_gap(inc, bound) if self.inc_x is not None else math.inf,
        )

    # -- incumbents -------------------------------------------------------------------

    def offer(self, x: np.ndarray | None, node: Node, source: str) -> bool:
        """Make x the incumbent if it is a point of the model and better.

        The one gate of every incumbent (heuristics, integral leaves, the pool): x must pass
        :meth:`Problem.feasible`, the absolute rule of :mod:`milp.feasibility`. The
        heuristics check their points already (to try another); a point that fails here
        anyway is counted in ``rejected_points`` and dropped.
        """
        if x is None:
            return False
        if not self.p.feasible(x, self.o.feas_tol, self.o.int_tol):
            self.stats["rejected_points"] += 1
            return False
        value = self.p.objective(x)
        if self.o.pool_rel_tol is not None:
            self.pool.append((value, x.copy()))
        if value >= self.inc_value - 1e-12 * max(1.0, abs(self.inc_value)):
            return False
        self.inc_x = x
        self.inc_value = value
        if self.tree is not None:
            self.tree.incumbent(node, source, value)
        self.stats["incumbents"] += 1
        if source != "integer":
            self.stats["heuristic_incumbents"] += 1
            self._log("heuristic", node, None, value, source)
        self.queue.switch_to_best_bound()
        self._root_fixing()
        return True

    def _root_fixing(self) -> None:
        """Reduced-cost fixing on the root's LP with the new incumbent's threshold
        (:mod:`milp.bnb.redcost`): the root LP relaxes every node, so what its duals rule
        out holds in the whole tree, and a better incumbent rules out more. The bounds go to
        :attr:`_global`, which every node's box is intersected with; the least value cut off
        joins the closed bound, as at a node."""
        if self._root_lp is None or not self.o.reduced_cost_fixing:
            return
        value, d, x, lo, hi = self._root_lp
        glo, ghi = self._global if self._global is not None else (lo, hi)
        t = tighten(value, d, x, lo, hi, self.p.int_idx, self._threshold())
        if t is None:
            return
        new_lo = np.maximum(glo[t.cols], t.lower)
        new_hi = np.minimum(ghi[t.cols], t.upper)
        moved = (new_lo > glo[t.cols]) | (new_hi < ghi[t.cols])
        if not moved.any():
            return
        glo, ghi = glo.copy(), ghi.copy()
        glo[t.cols], ghi[t.cols] = new_lo, new_hi
        self._global = (glo, ghi)
        self.closed_bound = min(self.closed_bound, self.p.round_bound(t.cut_value))
        self.stats["root_reduced_cost_fixings"] += int(np.count_nonzero(moved))

    def _integral_point(self, x: np.ndarray) -> HeuristicResult:
        """A checked point from an integral relaxation point: rounded, else re-solved.

        Its integer columns are integers exactly: an LP point whose y is 3e-7 (integral
        within the tolerance) under ``x <= 1e8·y`` is not a point of the model, only its
        rounding can be (:meth:`_close_integral`)."""
        r = self.heur.rounding(x)
        if r.x is not None:
            return r
        fs = self.heur.fix_and_solve(x, self.time_left())
        self.lp_solves += fs.lp_solves
        return fs

    def _run_heuristics(
        self, node: Node, rel: Relaxed, lower: np.ndarray, upper: np.ndarray
    ) -> float:
        """Look for points from the node's LP point; a bound on the node the lattice search
        proved (−inf: none)."""
        r = self.heur.rounding(rel.x)
        self.offer(r.x, node, "rounding")
        want_dive = node.id == 0 or (
            self.nodes - self._last_dive >= DIVE_EVERY_NODES
            and self.heur.dive_lps <= DIVE_SHARE * self.lp_solves
        )
        if want_dive:
            self._last_dive = self.nodes
            d = self.heur.dive(rel.x, lower, upper, self.cutoff(), self.time_left)
            self.lp_solves += d.lp_solves
            self.offer(d.x, node, "diving")
        proven = -math.inf
        if node.id == 0 and self.o.lattice and not self.p.is_quadratic:
            proven = self._lattice(node, rel.x, lower, upper)
        if node.id == 0 and self.inc_x is None and self.o.sub_mips and not self.p.is_quadratic:
            self.offer(self._rens(rel.x, lower, upper), node, "rens")
        if self._rins_wanted():
            self._rins_runs += 1
            self._rins_at = self.nodes
            self._rins_for = self.inc_value
            self.offer(self._rins(rel.x, lower, upper), node, "rins")
        return proven

    def _rins_wanted(self) -> bool:
        """Whether to run RINS at the node in hand: with an incumbent new since its last run, and
        :data:`RINS_EVERY_NODES` nodes after it (after the root, for the first run).

        Not at the root: a sub-MILP there costs its own root (cuts, strong branching) before
        the search knows whether its point is needed, and a tree that closes within
        :data:`RINS_EVERY_NODES` nodes did not need it. SCIP's RINS waits in the same way
        (``heuristics/rins/nwaitingnodes``, 200 nodes since the incumbent was found). The
        MIPLIB tiers with and without a root RINS are in ``benchmarks/README.md``.

        Not on a model with priority groups (the modeller's, or found by
        :mod:`milp.bnb.structure`: groups whose choice decides the rest): the dive decides
        them first, and on the paper's models RINS improved a third of the dives' points and
        changed no tree, for a fifth more time."""
        if not self.o.sub_mips or self.inc_x is None or self.p.is_quadratic:
            return False
        if self._priority_groups:
            return False
        return (self._rins_runs < RINS_MAX_RUNS and self.inc_value < self._rins_for
                and self.nodes - self._rins_at >= RINS_EVERY_NODES)

    def _rins(self, x: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> np.ndarray | None:
        """RINS (Danna, Rothberg and Le Pape 2005) at a node: the integer columns on which
        the incumbent and the node's LP point x agree fixed there, the others left in the
        node's box, searched by the engine itself as a sub-MILP of at most
        :data:`RINS_NODES` nodes (:mod:`milp.bnb.submip`: presolved, so the fixed columns
        leave). Its best point, or None; a point of the whole problem."""
        ints = self.p.int_idx
        near = np.round(x[ints])
        agree = (np.abs(x[ints] - near) <= self.o.int_tol) & (self.inc_x[ints] == near)
        free = lower[ints] < upper[ints]
        fixed = agree & free
        if fixed.all() or np.count_nonzero(fixed) < RINS_MIN_FIXED * max(1, free.sum()):
            return None
        lo, hi = lower.copy(), upper.copy()
        lo[ints[fixed]] = hi[ints[fixed]] = near[fixed]
        point, nodes, lps = solve_in_box(self.p, lo, hi, self.o, RINS_NODES, self.time_left,
                                         self.nested_solve)
        self.lp_solves += lps
        self.stats["rins_nodes"] += nodes
        return point

    def _lattice(self, node: Node, x: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> float:
        """The root's integer points through the lattice of its equalities over general
        integers (:mod:`milp.bnb.reformulation`): its best point offered, and the bound it
        proves for the root (−inf: none, or no system to rewrite).

        A proof counts only when the incumbent is as good as the point it proves optimal
        (the point rejected here, the root stays open), or, when it proves the root empty,
        with no incumbent.
        """
        out = lattice_search(self.p, x, lower, upper, self.time_left, self.o,
                             self.nested_solve)
        if out is None:
            return -math.inf
        self.lp_solves += out.lp_solves
        self.stats["lattice_nodes"] += out.nodes
        self.offer(out.x, node, "lattice")
        if not out.proven:
            return -math.inf
        if out.x is None:
            return out.bound if self.inc_x is None else -math.inf
        value = self.p.objective(out.x)
        if self.inc_x is not None and self.inc_value <= value + 1e-12 * max(1.0, abs(value)):
            return out.bound
        return -math.inf

    def _rens(self, x: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> np.ndarray | None:
        """RENS (Berthold, "RENS: the optimal rounding", Math. Prog. Comp. 6, 2014), at a
        root whose dive found no point, with its neighbourhood found by a fixing dive (as
        HiGHS's RENS does): the integer columns integral at the LP point are fixed there,
        a tenth of the free ones at a time, each batch propagated and the LP solved again,
        until :data:`RENS_FIXING_RATE` of the integer columns are fixed; the rest is
        searched as a sub-MILP of at most :data:`RENS_NODES` nodes by the engine itself
        (:mod:`milp.bnb.submip`). A neighbourhood without a point (a batch infeasible, or
        the sub-MILP's search empty) is tried again with half the fixing rate, up to
        :data:`RENS_ATTEMPTS` times. Its point, or None; a point of the whole problem, as
        only bounds were tightened.

        Fixing every column integral at the root's LP at once, as RENS first did, often
        leaves no point at all (MIPLIB l152lav and 10teams: 97 and 90 % of the integers
        integral there, the neighbourhood empty).
        """
        ints = self.p.int_idx
        free_at_root = int(np.count_nonzero(lower[ints] < upper[ints]))
        if RENS_NODES <= 0 or free_at_root == 0:
            return None
        target = RENS_FIXING_RATE
        for _ in range(RENS_ATTEMPTS):
            box = self._rens_neighbourhood(x, lower, upper, free_at_root, target)
            if box is not None:
                point, nodes, lps = solve_in_box(self.p, box[0], box[1], self.o, RENS_NODES,
                                                 self.time_left, self.nested_solve)
                self.lp_solves += lps
                self.stats["rens_nodes"] += nodes
                if point is not None:
                    return point
            target /= 2
        return None

    def _rens_neighbourhood(
        self, x: np.ndarray, lower: np.ndarray, upper: np.ndarray, free_at_root: int,
        target: float,
    ) -> tuple[np.ndarray, np.ndarray] | None:
        """RENS's fixing dive (see :meth:`_rens`): the box once ``target`` of the integer
        columns free at the root are fixed, or None when a batch proves infeasible."""
        ints = self.p.int_idx
        lo, hi = lower.copy(), upper.copy()
        cur, box = x, None
        while True:
            free = lo[ints] < hi[ints]
            rate = 1.0 - np.count_nonzero(free) / free_at_root
            if rate >= target:
                return lo, hi
            near = np.round(cur[ints])
            candidates = np.flatnonzero(free & (np.abs(cur[ints] - near) <= self.o.int_tol))
            if candidates.size == 0:
                return lo, hi  # nothing integral left to fix: search what is left
            step = min(target, 1.0 - 0.9 * (1.0 - rate)) - rate
            chosen = candidates[: max(1, int(np.ceil(step * free_at_root)))]
            lo[ints[chosen]] = hi[ints[chosen]] = near[chosen]
            if self.propagator is not None:
                pr = self.propagator.run(lo, hi, box)
                if pr.infeasible:
                    return None
                lo[pr.cols], hi[pr.cols] = pr.lower[pr.cols], pr.upper[pr.cols]
                box = pr.box
            r = self.relax.solve_lp(lo, hi, time_limit=self.time_left())
            self.lp_solves += 1
            if r.status != "optimal":
                return None
            cur = r.x

    # -- the loop ---------------------------------------------------------------------

    def run(self) -> Outcome:
        """Search until the tree is empty or a limit is reached."""
        root = Node(0, -1, 0, -math.inf)
        if np.any(self.p.lower > self.p.upper):
            return self._finish("infeasible", "an integer column has no integer in its bounds")
        self.queue.push(root)
        while len(self.queue):
            limit = self._limit_reached()
            if limit is not None:
                return limit
            node = self.queue.pop()
            if node.bound >= self.cutoff():
                self._prune(node, node.bound)
                continue
            outcome = self._process(node)
            if outcome is not None:
                return outcome
            if self.first_solution and self.inc_x is not None:
                return self._finish("optimal", "found a feasible point")
            self._progress()
        return self._exhausted()

    def _limit_reached(self) -> Outcome | None:
        """The outcome when the node or time limit is reached before the next node, else
        None."""
        if self.o.node_limit is not None and self.nodes >= self.o.node_limit:
            return self._finish("node_limit", f"node limit {self.o.node_limit} reached")
        tl = self.time_left()
        if tl is not None and tl <= 0:
            return self._finish("time_limit", f"time limit {self.o.time_limit:g} s reached")
        return None

    def _exhausted(self) -> Outcome:
        """The outcome once the tree is empty: optimal, infeasible, or an error when nodes
        that could not be solved leave the answer unproven."""
        if self.inc_x is None:
            if self.holes:
                return self._finish(
                    "error", f"{self.holes} node(s) could not be solved; no feasible point found"
                )
            return self._finish("infeasible", "the tree holds no integer-feasible point")
        if self.holes and self.inc_value - self.global_bound() > self._gap_allowance():
            return self._finish(
                "error",
                f"{self.holes} node(s) could not be solved or closed; optimality not proven",
            )
        return self._finish(
            "optimal",
            "optimal"
            if self.o.rel_gap == self.o.abs_gap == 0
            else "optimal within the requested gap",
        )

    def _gap_allowance(self) -> float:
        inc = abs(self.p.to_model_sense(self.inc_value))
        return max(self.o.abs_gap, self.o.rel_gap * max(1.0, inc), self.o.obj_tol * max(1.0, inc))

    def _prune(self, node: Node, bound: float) -> None:
        self.stats["pruned"] += 1
        self.closed_bound = min(self.closed_bound, bound)
        self._log("pruned", node, bound)

    def _process(self, node: Node) -> Outcome | None:
        """Solve one node and act on it; an Outcome only when the search must stop."""
        self.nodes += 1
        self.stats["max_depth"] = max(self.stats["max_depth"], node.depth)
        bounds = self._node_bounds(node)
        if bounds is None:
            return None
        lower, upper, box = bounds
        rel = self._solve_node(node, lower, upper, box)
        if rel.status == "time_limit":
            self.queue.push(node)  # still open: its bound stays in the reported bound
            self.nodes -= 1
            return self._finish("time_limit", f"time limit {self.o.time_limit:g} s reached")
        if rel.status == "unbounded" and node.id == 0:
            return self._finish("relaxation_unbounded", "the root relaxation is unbounded")
        if rel.status != "optimal":
            self._close_unsolved(node, rel)
            return None
        self._act_on_lp(node, rel, lower, upper, box)
        return None

    def _node_bounds(self, node: Node) -> tuple[np.ndarray, np.ndarray, _Box | None] | None:
        """The node's bounds, within the root's fixings (:attr:`_global`) and propagated when
        the search propagates, and the propagated box (None: not propagated); None when
        they prove the node empty."""
        lower, upper = node.bounds(self.p.lower, self.p.upper)
        if self._global is not None:
            np.maximum(lower, self._global[0], out=lower)
            np.minimum(upper, self._global[1], out=upper)
            if np.any(lower > upper):  # all its points cut off by the root's fixing
                self.stats["infeasible"] += 1
                self._log("infeasible", node, None)
                return None
        if self.propagator is None or not (node.id == 0 or self.node_propagation.wanted()):
            return lower, upper, None
        return self._propagate(node, lower, upper)

    def _propagate(
        self, node: Node, lower: np.ndarray, upper: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, _Box | None] | None:
        """The node's bounds propagated from its parent's box, the integer bounds that moved
        added to its own changes, and the propagated box; None when the rows prove it
        empty."""
        pr = self.propagator.run(lower, upper, node.prop_start)
        node.prop_start = None
        self.node_propagation.record(pr.infeasible, int(pr.cols.size))
        if pr.infeasible:
            self.stats["infeasible"] += 1
            self.stats["propagation_infeasible"] += 1
            self._log("infeasible", node, None)
            return None
        if pr.cols.size:
            self._add_changes(node, pr.cols, pr.lower[pr.cols], pr.upper[pr.cols])
            lower, upper = pr.lower, pr.upper
            self.stats["propagation_fixings"] += int(pr.cols.size)
        return lower, upper, pr.box

    def _solve_node(
        self, node: Node, lower: np.ndarray, upper: np.ndarray, box: _Box | None
    ) -> Relaxed:
        """The node's relaxation, warm-started from its parent's basis; a root said to be
        infeasible is solved again (the relaxation's ``recheck``)."""
        rel = self.relax.solve(lower, upper, warm=node.warm, time_limit=self.time_left(),
                               box=box)
        self.lp_solves += rel.lp_solves
        if rel.status == "infeasible" and node.id == 0:
            rel = self.relax.recheck(lower, upper, time_limit=self.time_left())
            self.lp_solves += rel.lp_solves
        if self.tree is not None:
            self.tree.lp(node, rel)
        return rel

    def _close_unsolved(self, node: Node, rel: Relaxed) -> None:
        """Close a node whose relaxation is infeasible or failed (any status but optimal and
        the time limit; an unbounded one below a bounded root is a failure too)."""
        if rel.status == "infeasible":
            self.stats["infeasible"] += 1
            if not rel.proven:
                # Said twice, proven by neither: closed, but its bound stays in the answer's.
                self.stats["infeasible_unproven"] += 1
                self.holes += 1
                self.closed_bound = min(self.closed_bound, node.bound)
            self._log("infeasible", node, None)
            return
        self.stats["lp_failures"] += 1
        self.holes += 1
        self.closed_bound = min(self.closed_bound, node.bound)
        self._log("pruned", node, node.bound, variable="lp-failure")

    def _act_on_lp(
        self, node: Node, rel: Relaxed, lower: np.ndarray, upper: np.ndarray, box: _Box | None
    ) -> None:
        """Act on a node's optimal relaxation: prune it on its bound, close it when its point
        is integral (:meth:`_integral_leaf`), else look for points, fix columns on reduced
        costs and branch."""
        self.brancher.record(node.pc, rel.value)
        bound = max(node.bound, self.p.round_bound(rel.bound))
        if bound >= self.cutoff():
            self._prune(node, bound)
            return
        fractional = self.brancher.fractional(rel.x)
        if fractional[0].size == 0:
            self._integral_leaf(node, rel, bound, lower, upper, box)
            return
        if self.o.heuristics:
            bound = max(bound, self._run_heuristics(node, rel, lower, upper))
            if bound >= self.cutoff():
                self._prune(node, bound)
                return
        if node.id == 0 and rel.reduced_costs is not None:
            self._root_lp = (rel.bound, rel.reduced_costs, rel.x, lower.copy(), upper.copy())
        if self.o.reduced_cost_fixing and rel.reduced_costs is not None and self.inc_x is not None:
            self._reduced_cost_fixing(node, rel, lower, upper)
        decision = self.brancher.select(
            rel.x, lower, upper, rel.value, self._prober(lower, upper, rel), fractional
        )
        self._branch(node, decision, bound, rel, box, (lower, upper))

    def _integral_leaf(
        self, node: Node, rel: Relaxed, bound: float, lower: np.ndarray, upper: np.ndarray,
        box: _Box | None,
    ) -> None:
        """A node whose LP point is integral within ``int_tol``: branched on once more when
        that tolerance matters (:meth:`_tolerance_branching`), else closed on its point."""
        point = self._integral_point(rel.x)
        decision = self._tolerance_branching(rel, bound, point.x, upper - lower)
        if decision is not None:  # integral only within the tolerance, and it matters
            self.offer(point.x, node, "rounding")
            self._branch(node, decision, bound, rel, box, (lower, upper))
            return
        self._close_integral(node, rel, bound, point)
        if self.o.pool_rel_tol is not None and bound < self.cutoff():
            # A pool wants the other integer points of this node too: split an undecided
            # one-hot group (alternatives of other integer columns are not enumerated).
            decision = self.brancher.unfixed_group_decision(rel.x, upper)
            if decision is not None:
                self._branch(node, decision, bound, rel, box, (lower, upper))

    def _threshold(self) -> float:
        """Points of value below this are the ones still wanted (reduced-cost fixing's T):
        the cutoff, or for an integral objective midway to the next integer below."""
        if self.p.integral_objective and self.o.pool_rel_tol is None:
            return self.inc_value - 0.5
        return self.cutoff()

    def _reduced_cost_fixing(
        self, node: Node, rel: Relaxed, lower: np.ndarray, upper: np.ndarray
    ) -> None:
        """Tighten integer columns that cannot move off their bound without passing the cutoff
        (:mod:`milp.bnb.redcost`, on this node's LP).

        The changes are added to the node, so all its descendants inherit them; at the root
        they hold for the whole tree. The least value of what was cut off joins the closed
        bound.
        """
        t = tighten(rel.bound, rel.reduced_costs, rel.x, lower, upper, self.p.int_idx,
                    self._threshold())
        if t is None:
            return
        self.closed_bound = min(self.closed_bound, self.p.round_bound(t.cut_value))
        self._add_changes(node, t.cols, t.lower, t.upper)
        lower[t.cols] = t.lower
        upper[t.cols] = t.upper
        self.stats["reduced_cost_fixings"] += int(t.cols.size)

    @staticmethod
    def _add_changes(node: Node, cols: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> None:
        """Tighten a node's own bounds (its descendants inherit them)."""
        node.chg_idx = np.concatenate([node.chg_idx, cols])
        node.chg_lower = np.concatenate([node.chg_lower, lo])
        node.chg_upper = np.concatenate([node.chg_upper, hi])

    def _prober(self, lower: np.ndarray, upper: np.ndarray, rel: Relaxed):
        """Strong branching's child solves, warm-started from this node's basis."""

        def probe(j: int, lo: float, hi: float) -> float:
            lo_, hi_ = lower.copy(), upper.copy()
            lo_[j] = max(lo_[j], lo)
            hi_[j] = min(hi_[j], hi)
            if lo_[j] > hi_[j]:
                return math.inf
            r = self.relax.solve(lo_, hi_, warm=rel.warm, time_limit=self.time_left())
            self.lp_solves += r.lp_solves
            if r.status == "infeasible":
                return math.inf
            if r.status != "optimal":
                return rel.bound  # no information: the parent's bound is still valid
            return self.p.round_bound(r.bound)

        return probe

    def _tolerance_branching(
        self, rel: Relaxed, bound: float, point: np.ndarray | None, width: np.ndarray
    ) -> Decision | None:
        """At an LP point integral within ``int_tol``: a branching when that tolerance
        matters, else None (the node closes).

        It matters when the point's rounding (:meth:`_integral_point`) is no point of the
        model, or one worse than the node's bound (by more than the gap allowance): the
        relaxation then took its value from integers that are not integers, as ``x <=
        1e8·y`` with y = 3e-7 carries a flow of 30 for free, and closing the node would lose
        the branch (y = 1) that holds the optimum. The branching is on the free integer
        column whose distance to its integer, times its largest coefficient, is largest and
        above ``feas_tol`` (the rounding moves a row by more than the tolerance): the rule
        :mod:`milp.feasibility` states. None for a QP (its bound lies below its
        point's value by construction) or when no column qualifies.
        """
        if self.p.is_quadratic:
            return None
        value = None if point is None else self.p.objective(point)
        if value is not None and value <= bound + self._gap_allowance_at(bound):
            return None
        ints = self.p.int_idx
        xi = rel.x[ints]
        off = np.abs(xi - np.round(xi))
        off[width[ints] <= 0] = 0.0
        moved = off * self._col_max[ints]
        k = int(np.argmax(moved)) if moved.size else -1
        if k < 0 or not moved[k] > self.o.feas_tol:
            # No rounding moves a row beyond the tolerance, yet the rounded point is worse
            # than the bound. Any column off its integer at all still gives a branching that
            # cuts this LP point off; with none, the gap is the LP's own tolerance on the
            # rows (_lp_tolerance_leaf) and the node closes.
            k = int(np.argmax(off)) if off.size else -1
            if k < 0 or not off[k] > 0.0:
                if value is not None:
                    self._lp_tolerance_leaf(value - bound, bound)
                return None
        self.stats["tolerance_branches"] += 1
        return self.brancher.column_decision(int(ints[k]), rel.x, rel.value)

    def _lp_tolerance_leaf(self, gap: float, bound: float) -> None:
        """Note a leaf whose LP value lies ``gap`` below its own integral point's value.

        Up to ``feas_tol · max(1, |bound|)`` that is the LP's feasibility tolerance on the
        rows (a row scaled by its largest coefficient holds to ``feas_tol`` times that
        coefficient): the proven bound stays the LP's, and :meth:`_finish` reports the gap
        instead of calling the search unfinished. A larger gap is not noted: it is no
        tolerance, and the search ends in ``error`` as before.
        """
        scale = max(1.0, abs(self.p.to_model_sense(bound)))
        if gap <= self.o.feas_tol * scale:
            self.stats["lp_tolerance_leaves"] += 1
            self.lp_tolerance_gap = max(self.lp_tolerance_gap, gap)

    def _gap_allowance_at(self, value: float) -> float:
        """The allowance within which a value counts as equal to a bound (internal sense)."""
        scale = max(1.0, abs(self.p.to_model_sense(value)))
        return max(self.o.abs_gap, self.o.rel_gap * scale, self.o.obj_tol * scale)

    def _close_integral(self, node: Node, rel: Relaxed, bound: float,
                        point: HeuristicResult) -> None:
        self.stats["integer_leaves"] += 1
        # The node's best point is its relaxation's (integral) optimum; for a
        # QP the true value lies between `bound` and the point's value.
        self.closed_bound = min(self.closed_bound, bound)
        if point.x is None:
            self.stats["rejected_points"] += 1
            self.holes += 1
            self._log("integer", node, bound, rel.value, "rejected")
            return
        self.offer(point.x, node, "integer")
        self._log("integer", node, bound, self.p.objective(point.x))

    def _branch(
        self,
        node: Node,
        decision: Decision,
        bound: float,
        rel: Relaxed,
        box: tuple[np.ndarray, np.ndarray] | None = None,
        base: tuple[np.ndarray, np.ndarray] | None = None,
    ) -> None:
        """Push the decision's children; ``base`` is this node's final bounds."""
        self._log("branched", node, bound, rel.value, decision.label)
        if self.tree is not None:
            self.tree.branched(node, decision)
        if len(self.queue) * self.p.n > PROPAGATION_BOX_FLOATS:
            box = base = None
        children = [
            Node(
                self.next_id + k,
                node.id,
                node.depth + 1,
                bound,
                node,
                ch.idx,
                ch.lower,
                ch.upper,
                ch.change,
                rel.warm,
                ch.pc,
                box,
                base,
            )
            for k, ch in enumerate(decision.children)
        ]
        self.next_id += len(children)
        self.queue.push_children(children)

    def _finish(self, status: str, message: str) -> Outcome:
        """The outcome: the one place where status, incumbent and bound are put together.

        ``optimal`` (tree exhausted) stands only when the proven bound meets the incumbent
        within the gap allowed (:meth:`_gap_allowance`; for an integral objective, within
        the next integer): a leaf closed on a relaxation value its point does not reach
        would otherwise be an "optimal" with an open gap. It becomes ``error``, saying so.
        """
        bound = self.global_bound()
        if status == "optimal" and self.inc_x is not None and not self.first_solution:
            # An integral objective's bound rounds up to its integer (never down: at 1e11
            # round_bound's slack against roundoff exceeds one unit).
            proven = max(bound, self.p.round_bound(bound)) if self.o.pool_rel_tol is None \
                else bound
            to = self.p.to_model_sense
            gap = self.inc_value - proven
            if self._gap_allowance() < gap <= self.lp_tolerance_gap * (1 + 1e-9):
                message = (f"optimal up to the LP's feasibility tolerance: the incumbent "
                           f"{to(self.inc_value):.10g}, the proven bound {to(bound):.10g} "
                           f"({self.stats['lp_tolerance_leaves']} integer leaf/leaves whose "
                           "LP value lies that far below their own point)")
            elif gap > self._gap_allowance():
                status = "error"
                message = (f"the search ended with the incumbent {to(self.inc_value):.10g} "
                           f"and a proven bound of {to(bound):.10g}, a gap it was not "
                           "allowed: not proven optimal")
            bound = min(bound, self.inc_value)
        if status == "infeasible":
            bound = math.inf
        self._progress(force=self.progress is not None and self.progress.printed > 0)
        if self.tree is not None:
            self.tree.finish(status, message, self.queue.nodes())
        stats: dict[str, Any] = dict(self.stats)
        stats.update(
            group_branches=self.brancher.group_branches,
            column_branches=self.brancher.column_branches,
            one_hot_groups=len(self.p.groups),
            dive_lp_solves=self.heur.dive_lps,
            strong_branch_lp_solves=self.brancher.strong_probes,
            node_propagation_stopped=int(not self.node_propagation.on),
            open_nodes=len(self.queue),
            lp_infeasible_rechecks=getattr(self.relax, "infeasible_rechecks", 0),
            lp_infeasible_overturned=getattr(self.relax, "infeasible_overturned", 0),
        )
        if self.o.pool_rel_tol is not None and self.inc_x is not None:
            limit = self.cutoff()
            stats["pool"] = [x for v, x in sorted(self.pool, key=lambda t: t[0]) if v <= limit]
        return Outcome(
            status, self.inc_x, self.inc_value, bound, self.nodes, self.lp_solves, message, stats
        )
