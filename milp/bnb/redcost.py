"""Reduced-cost bound tightening: what an LP's duals say about columns at their bounds.

LP duality: at an optimal basis of value ``z``, moving a nonbasic column ``t`` units off
its bound raises the LP value by at least ``|d_j|·t`` (``d_j`` its reduced cost). So in
the box that LP was solved over, no point with value below a threshold ``T`` has ``x_j``
further than ``(T − z)/|d_j|`` from that bound; for an integer column, ``floor`` of that
many steps. The search applies the rule at every node with an incumbent, on the node's own
LP: the changes hold in its subtree (at the root, in the whole tree).

What is cut off has value at least ``z + |d_j|·(steps + 1)``; the caller keeps the least
such value as a bound of the region it closed.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: A reduced cost smaller than this (in absolute value) tells nothing.
DUAL_TOL = 1e-7
#: A column is at its bound when within this of it.
AT_BOUND_TOL = 1e-9


@dataclass
class Tightening:
    """New bounds for some columns, and the least value of what they cut off."""

    cols: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    cut_value: float


def tighten(
    value: float,
    reduced_costs: np.ndarray,
    x: np.ndarray,
    lower: np.ndarray,
    upper: np.ndarray,
    cols: np.ndarray,
    threshold: float,
) -> Tightening | None:
    """The bounds of the integer columns ``cols`` that an LP's reduced costs tighten.

    Parameters
    ----------
    value : float
        The LP's (valid) bound ``z``.
    reduced_costs, x : numpy.ndarray
        The LP's reduced costs and point, over all columns.
    lower, upper : numpy.ndarray
        The box the LP was solved over, over all columns.
    cols : numpy.ndarray
        The integer columns to consider.
    threshold : float
        ``T``: only points with value below it are to be kept.

    Returns
    -------
    Tightening or None
        None when no bound moves.
    """
    room = threshold - value
    if not room > 0:
        return None
    d = reduced_costs[cols]
    lo, hi = lower[cols], upper[cols]
    # Only a column that |d_j| says cannot cross its whole range can tighten: most columns
    # are left after this one test. (An infinite range counts as 1e30, so that d_j = 0
    # gives 0 rather than nan.)
    k = np.flatnonzero(np.abs(d) * np.minimum(hi - lo, 1e30) > room)
    if k.size == 0:
        return None
    cols, d, lo, hi = cols[k], d[k], lo[k], hi[k]
    xc = x[cols]
    at_lo = (d > DUAL_TOL) & (np.abs(xc - lo) <= AT_BOUND_TOL)
    at_hi = (d < -DUAL_TOL) & (np.abs(xc - hi) <= AT_BOUND_TOL)
    if not (at_lo.any() or at_hi.any()):
        return None
    # |d| > 0 here; a bound the column sits at is finite, the other side stays as it was.
    steps = np.floor(room / np.abs(d) + 1e-9)
    new_hi = np.where(at_lo, lo + steps, hi)
    new_lo = np.where(at_hi, hi - steps, lo)
    k = np.flatnonzero((new_hi < hi) | (new_lo > lo))
    if k.size == 0:
        return None
    cut_value = float((value + np.abs(d[k]) * (steps[k] + 1.0)).min())
    return Tightening(cols[k], new_lo[k], new_hi[k], cut_value)
