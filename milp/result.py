"""The result of a solve, shared by the branch-and-bound and the oracle."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

STATUSES = ("optimal", "infeasible", "unbounded", "time_limit", "node_limit", "error")


@dataclass
class SolveResult:
    """What a solver found.

    Attributes
    ----------
    status : str
        One of ``optimal``, ``infeasible``, ``unbounded``, ``time_limit``,
        ``node_limit`` (``error`` only for a backend failure with a message).
    x : numpy.ndarray or None
        The best point found (in the model's column order), or None.
    objective : float
        Its objective in the model's own sense (``nan`` without a point).
    bound : float
        The best proven bound on the optimum, in the model's own sense (a
        lower bound when minimising, an upper bound when maximising).
    gap : float
        ``|objective − bound| / max(1, |objective|)`` (``inf`` without a point).
    nodes : int
        Branch-and-bound nodes processed.
    lp_solves : int
        Relaxations solved (LP or QP).
    seconds : float
        Wall-clock time of the solve.
    message : str
        One line for a person.
    solver : str
        Which solver produced it (``bnb`` or ``oracle``).
    stats : dict
        Solver-specific figures (heuristic incumbents, pruned nodes, ...).
    tree : milp.bnb.record.TreeRecord or None
        The search tree, when the branch-and-bound was asked to record it
        (``BnbOptions.record_tree``).
    """

    status: str
    x: np.ndarray | None = None
    objective: float = math.nan
    bound: float = math.nan
    gap: float = math.inf
    nodes: int = 0
    lp_solves: int = 0
    seconds: float = 0.0
    message: str = ""
    solver: str = ""
    stats: dict[str, Any] = field(default_factory=dict)
    tree: Any = field(default=None, repr=False)

    def __post_init__(self) -> None:
        if self.status not in STATUSES:
            raise ValueError(f"status must be one of {STATUSES}, not {self.status!r}")

    def to_json(self, column_names: list[str] | None = None) -> dict[str, Any]:
        """A JSON-ready dict: status, objective, bound, gap, nodes, seconds, x (name → value)."""

        def num(v: float) -> float | None:
            return None if v is None or not math.isfinite(v) else float(v)

        x: dict[str, float] | list[float] | None = None
        if self.x is not None:
            vals = [float(v) for v in self.x]
            x = dict(zip(column_names, vals, strict=True)) if column_names else vals
        return {
            "status": self.status,
            "objective": num(self.objective),
            "bound": num(self.bound),
            "gap": num(self.gap),
            "nodes": int(self.nodes),
            "lp_solves": int(self.lp_solves),
            "seconds": float(self.seconds),
            "solver": self.solver,
            "message": self.message,
            "x": x,
        }


def relative_gap(objective: float, bound: float) -> float:
    """``|objective − bound| / max(1, |objective|)``; ``inf`` if either is not finite."""
    if not (math.isfinite(objective) and math.isfinite(bound)):
        return math.inf
    return abs(objective - bound) / max(1.0, abs(objective))
