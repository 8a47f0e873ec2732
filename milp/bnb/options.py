"""The options of the branch-and-bound, validated in one place."""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any, TextIO

NODE_SELECTIONS = ("best-bound", "depth-first", "hybrid")
BRANCHINGS = ("most-fractional", "pseudo-cost")


@dataclass(frozen=True)
class BnbOptions:
    """How :func:`milp.bnb.solve` searches.

    Attributes
    ----------
    time_limit : float or None
        Wall-clock seconds; None for no limit. Reaching it gives status ``time_limit``.
    node_limit : int or None
        Nodes to process; reaching it gives status ``node_limit``.
    rel_gap, abs_gap : float
        Stop (status ``optimal``) once ``incumbent − bound <= max(abs_gap,
        rel_gap · max(1, |incumbent|))``. The default 0 proves optimality, up
        to ``obj_tol``.
    int_tol : float
        A value within ``int_tol`` of an integer counts as integral, except where its
        rounding matters: a node whose rounded point is no point of the model, or a worse
        one than its bound, is branched on such a column (``milp.feasibility`` states the
        rule). Incumbents always have their integers rounded exactly.
    feas_tol : float
        Row and bound tolerance for accepting an incumbent: absolute, on each row's
        activity ``a·x`` and each column's value, as :meth:`milp.model.Model.violations`
        measures it (:mod:`milp.feasibility`, beside HiGHS's ``mip_feasibility_tolerance``,
        also 1e-6 and absolute). Below 0.5, so that a row of integer columns with
        integer coefficients is never met by an integer point that misses it.
    obj_tol : float
        Relative tolerance ``obj_tol · max(1, |incumbent|)`` below which a node's
        bound counts as no better than the incumbent (LP round-off, ~1e-9).
    node_selection : str
        ``best-bound`` (smallest bound first, deeper first on ties),
        ``depth-first`` (the preferred child first), or ``hybrid`` (depth-first
        until the first incumbent, then best-bound).
    branching : str
        ``most-fractional`` or ``pseudo-cost`` (per-column average objective
        gain per unit of change, product score, initialised by strong
        branching on up to 8 candidates per node until each column has been
        observed once in each direction).
    one_hot : bool
        When the chosen column belongs to a row ``Σ_{i∈G} δ_i = 1`` over
        binaries with unit coefficients, branch on the group as a whole: its
        free members, in row order, are cut where the relaxation's weight
        reaches one half; one child fixes the first part to 0, the other the
        second part (the children partition the group's choices).
    heuristics : bool
        Simple rounding at every node and a fractional dive at the root and
        periodically, for early incumbents; the sub-MILP heuristics (``sub_mips``) and
        the lattice search (``lattice``).
    sub_mips : bool
        With ``heuristics``: the heuristics that search a sub-MILP with the engine itself
        (:mod:`milp.bnb.submip`): RENS at a root whose dive found no point
        (:meth:`milp.bnb.search.Search._rens`) and RINS in the tree, every 50 nodes or
        more after a new incumbent (:meth:`milp.bnb.search.Search._rins`).
    lattice : bool
        With ``heuristics``: at the root, equalities over integer columns with
        coefficients other than ±1 are rewritten over their integer lattice, ``x = x₀ +
        Qλ`` with an LLL-reduced kernel basis Q, and the rewritten model is searched with a
        node limit (:mod:`milp.bnb.reformulation`, Aardal, Hurkens and Lenstra 2000). Its
        point is offered as an incumbent; when its search ends, it proves the root.
    propagate : bool
        Activity-based bound propagation on the rows at every node, before its
        LP (fixes integer columns, proves some nodes infeasible without an LP).
    presolve : bool
        Before the root: propagate, probe the small one-hot groups, remove the
        columns that are fixed and the rows that can no longer bind, and search
        the smaller problem (see :mod:`milp.bnb.presolve`; linear objectives only).
    cuts : bool
        Lifted knapsack cover cuts at the root (linear objectives only), in
        rounds while they are violated and the root bound moves.
    gomory_cuts : bool
        With ``cuts``: Gomory mixed-integer cuts from the root LP's tableau in
        the same rounds (see :mod:`milp.bnb.gomory`); needs a backend that gives
        its tableau (``highspy``), and is skipped with ``linprog``.
    mir_cuts : bool
        With ``cuts``: complemented mixed-integer rounding cuts from the rows and their
        aggregations, with variable bounds substituted (see :mod:`milp.bnb.mir`), in the
        same rounds.
    secant_cuts : bool
        At every node, the secant rows of the convex (or concave) piecewise-
        linear approximations the model records, where the LP point violates
        them (see :class:`milp.bnb.cuts.SecantCuts`); linear objectives only.
    reduced_cost_fixing : bool
        At each node with an incumbent, tighten the integer columns whose LP reduced cost
        says they cannot leave their bound without the LP value passing the cutoff.
    hints : bool
        Use what the model tells the search beyond its rows when it has it: branching
        priorities (:meth:`milp.model.Model.add_column`) and structure records such as
        the piecewise-linear approximations' (:meth:`milp.model.Model.add_structure`).
        An MPS file carries none. False: solve from the rows alone, as from a file.
    detect_structure : bool or None
        Probe the members of the one-hot groups for implications and rank the small
        groups for branching, from the rows alone (see :mod:`milp.bnb.structure`).
        None (default): only when the model brings no hints (or ``hints`` is False).
    backend : str
        LP backend (see :data:`milp.relax.BACKENDS`): ``linprog`` or ``highspy``;
        by default ``highspy`` when that package is installed, else ``linprog``
        (:func:`default_backend`).
    log : str, Path, text stream or None
        Where to write the node-event log (format in :mod:`milp.bnb`).
    pool_rel_tol : float or None
        Keep a solution pool: every integer point found whose objective is
        within ``pool_rel_tol · max(1, |optimum|)`` of the optimum, returned in
        ``SolveResult.stats["pool"]`` (the ties of an optimum, in one tree).
        Nodes are then pruned only when their bound exceeds the incumbent by
        more than that, and a node whose relaxation is integral is split further
        on any one-hot group with two free members, so no tie that differs in a
        one-hot choice is lost (alternatives of other integer columns at an
        integral node are not enumerated).
        None (default): no pool, ordinary pruning.
    progress_interval : float or None
        Seconds between progress lines on ``progress_stream`` (stderr by
        default); None for none. Short solves print nothing.
    progress_stream : text stream or None
        Where progress lines go (None: ``sys.stderr``).
    qp_eps : float
        OSQP's absolute and relative tolerance for QP relaxations.
    check : bool
        Verify the returned point against the model's rows and bounds and raise
        :class:`milp.errors.SolutionViolationError` if it violates one. Leave on.
    record_tree : bool
        Keep one entry per node of the search (its parent, depth, bound, status, what it
        branched on, its LP's fractional columns) in ``SolveResult.tree``, a
        :class:`milp.bnb.record.TreeRecord`, for drawing or export (:mod:`milp.treeplot`).
        The feasibility search that settles an unbounded relaxation is not recorded.

    See Also
    --------
    BnbOptions.textbook : the algorithm of a course, for comparison with these defaults.
    """

    time_limit: float | None = None
    node_limit: int | None = None
    rel_gap: float = 0.0
    abs_gap: float = 0.0
    int_tol: float = 1e-6
    feas_tol: float = 1e-6
    obj_tol: float = 1e-9
    node_selection: str = "hybrid"
    branching: str = "pseudo-cost"
    one_hot: bool = True
    heuristics: bool = True
    sub_mips: bool = True
    lattice: bool = True
    propagate: bool = True
    presolve: bool = True
    cuts: bool = True
    gomory_cuts: bool = True
    mir_cuts: bool = True
    secant_cuts: bool = True
    reduced_cost_fixing: bool = True
    hints: bool = True
    detect_structure: bool | None = None
    backend: str = field(default_factory=lambda: default_backend())
    log: str | Path | TextIO | None = None
    progress_interval: float | None = 5.0
    progress_stream: TextIO | None = None
    qp_eps: float = 1e-9
    check: bool = True
    pool_rel_tol: float | None = None
    record_tree: bool = False

    def __post_init__(self) -> None:
        validate(self)

    @classmethod
    def textbook(cls, **overrides: object) -> BnbOptions:
        """The branch-and-bound of a course: LP bound, best-bound, most-fractional, nothing else.

        Best-bound node selection, most-fractional branching on one column at a time
        (``x_j <= floor`` / ``x_j >= ceil``, no one-hot groups), and none of presolve,
        cuts (cover, Gomory, MIR, secant), heuristics, bound propagation, the model's hints
        or structure detection. The optimality proof is the same (the tree is explored until
        every node is pruned by its LP bound, infeasible or integral), so the optimum is
        the full solver's; only the work differs. Reduced-cost fixing is off too.

        Parameters
        ----------
        **overrides
            Any other field (``time_limit``, ``node_limit``, ``log``, ``record_tree`` ...).

        Returns
        -------
        BnbOptions
        """
        settings: dict[str, object] = dict(TEXTBOOK)
        settings.update(overrides)
        return cls(**settings)  # type: ignore[arg-type]


TEXTBOOK: dict[str, object] = {
    "node_selection": "best-bound",
    "branching": "most-fractional",
    "one_hot": False,
    "heuristics": False,
    "sub_mips": False,
    "lattice": False,
    "propagate": False,
    "presolve": False,
    "cuts": False,
    "gomory_cuts": False,
    "mir_cuts": False,
    "secant_cuts": False,
    "reduced_cost_fixing": False,
    "hints": False,
    "detect_structure": False,
}
"""The fields :meth:`BnbOptions.textbook` sets (every other field keeps its default)."""


@functools.cache
def default_backend() -> str:
    """``highspy`` (warm-started, ~5× faster per LP; see benchmarks/README.md) when that
    package is installed (the ``dev`` extra), else ``linprog`` (scipy alone)."""
    try:
        import highspy  # noqa: F401
    except ImportError:
        return "linprog"
    return "highspy"


# Decided (and highspy imported) with this module, not inside the first solve of a process,
# whose time (`multicopter optimize`'s `seconds`) would hold the import.
default_backend()


def _seconds_or_none(v: Any) -> bool:
    """None, or a number of seconds: not negative, not NaN."""
    return v is None or (v >= 0 and not math.isnan(v))


def _count_or_none(v: Any) -> bool:
    """None, or an integer that is not negative."""
    return v is None or (isinstance(v, int) and v >= 0)


def _non_negative(v: Any) -> bool:
    """A number that is not negative."""
    return isinstance(v, (int, float)) and v >= 0


def _tolerance(v: Any) -> bool:
    """A number in [0, 0.5)."""
    return isinstance(v, (int, float)) and 0 <= v < 0.5


def _finite_share_or_none(v: Any) -> bool:
    """None, or a finite number that is not negative."""
    return v is None or (math.isfinite(v) and v >= 0)


def _positive_or_none(v: Any) -> bool:
    """None, or a number above 0."""
    return v is None or v > 0


def _checks() -> list[tuple[tuple[str, ...], Callable[[Any], bool], str]]:
    """Per group of options: the test each value must pass and the message's words if it
    does not, in the order :func:`validate` applies them."""
    from ..relax import BACKENDS

    return [
        (("time_limit",), _seconds_or_none, "must be a non-negative number of seconds or None"),
        (("node_limit",), _count_or_none, "must be a non-negative integer or None"),
        (("rel_gap", "abs_gap"), _non_negative, "must be a non-negative number"),
        (("int_tol", "feas_tol", "obj_tol", "qp_eps"), _tolerance,
         "must be a number in [0, 0.5)"),
        (("node_selection",), NODE_SELECTIONS.__contains__,
         f"must be one of {NODE_SELECTIONS}"),
        (("branching",), BRANCHINGS.__contains__, f"must be one of {BRANCHINGS}"),
        (("pool_rel_tol",), _finite_share_or_none, "must be None or a finite number >= 0"),
        (("backend",), BACKENDS.__contains__, f"must be one of {tuple(sorted(BACKENDS))}"),
        (("record_tree",), lambda v: isinstance(v, bool), "must be True or False"),
        (("progress_interval",), _positive_or_none,
         "must be a positive number of seconds or None"),
    ]


def validate(o: BnbOptions) -> None:
    """Raise ValueError naming the first option with a bad value."""
    for names, ok, why in _checks():
        for name in names:
            value = getattr(o, name)
            if not ok(value):
                raise ValueError(f"BnbOptions.{name} {why}, got {value!r}")


def option_names() -> list[str]:
    """The names of every option (for messages about unknown overrides)."""
    return [f.name for f in fields(BnbOptions)]
