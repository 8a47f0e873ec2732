r"""Tangent rows: y ≥ g(x) for a convex g, as the envelope of its tangents (no boolean).

:data:`TABLE` is the one row per tangent point a; :func:`tangent_envelope` writes them,
:func:`tangent_points` and :func:`tangent_breakpoints` choose the points (the latter for a
:func:`milp.rules.piecewise_linear` whose regions are the tangents' own).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import ModelError
from ..model import Model, Var
from .common import check_label
from .table import Constant, Items, Slot, Table

x = Slot("x", "x")
y = Slot("y", "y")
a = Constant("a", "a")
g_a = Constant("g_a", "g(a)")
slope = Constant("slope", "g′(a)")

TABLE = Table("tangent", "y is at least the tangent of the convex g at a", [
    y >= g_a + slope * (x - a),
])
"""The tangent row at a point a: g(a) and g′(a) are numbers when it is written."""


def tangent_points(values: Sequence[float] | np.ndarray, x_max: float = math.inf, *,
                   merge_relative: float = 1e-6) -> np.ndarray:
    """The distinct values in (0, x_max], sorted, those closer than ``merge_relative``
    (relative) to the previous one left out.

    A tangent at a within a relative δ of x underestimates a smooth convex g at x by about
    g″(x)·(δx)²/2: for δ = 1e-6, some 1e-12 of g(x) for the powers used here.
    """
    v = np.unique(np.asarray(values, dtype=float).ravel())
    if v.size and not (np.all(np.isfinite(v)) and v[0] > 0.0 and v[-1] <= x_max):
        raise ModelError(f"tangent points must lie in (0, x_max = {x_max}]")
    keep: list[float] = []
    for t in v.tolist():
        if not keep or t > keep[-1] * (1.0 + merge_relative):
            keep.append(t)
    return np.array(keep)


def tangent_breakpoints(
    points: Sequence[float] | np.ndarray,
    x_max: float,
    n_regions: int,
    g: Callable[[float], float],
    derivative: Callable[[float], float],
) -> tuple[np.ndarray, np.ndarray]:
    r"""Breakpoints and values for :func:`piecewise_linear` that make it the envelope of the
    tangents of a convex g at given points.

    The largest of the tangents ℓₐ(x) = g(a) + g′(a)(x − a) at points a₁ < … < aₙ is a
    convex piecewise-linear function: tangent i rules between the crossings
    cᵢ₋₁ < aᵢ < cᵢ of tangent i with its neighbours. It equals g at every aᵢ and lies
    below g everywhere else, since a convex g lies above each tangent. Used as the
    approximation, it is exact at every aᵢ, each aᵢ lies inside one region (no
    breakpoint sits on it, so no point has two representations), and the model stays a
    relaxation of y = g(x): its bound is a valid bound of the exact problem.

    While there are fewer than ``n_regions`` points, a tangent is added where the envelope
    lies furthest below g (at the crossing with the largest gap, or at the domain's ends),
    which tightens the relaxation and changes nothing at the given points.

    Parameters
    ----------
    points : array of float
        Strictly increasing, in (0, x_max] (see :func:`tangent_points`); at most
        ``n_regions`` of them.
    x_max : float
        The domain is [0, x_max].
    n_regions : int
        The number of regions (= tangents) to make.
    g, derivative : callable
        The convex, increasing function and its derivative.

    Returns
    -------
    (breakpoints_x, breakpoints_y) : numpy.ndarray
        n_regions + 1 breakpoints from 0 to x_max and the envelope's value at each.
    """
    pts = _increasing_points(points, x_max, n_regions)
    while len(pts) < n_regions:
        at = _widest_gap(pts, x_max, g, derivative)
        if at in pts:
            break
        pts = sorted([*pts, at])
    if len(pts) < n_regions:
        raise ModelError(f"could not place {n_regions} distinct tangents on [0, {x_max}]")
    xs, slopes, intercepts = envelope_pieces(pts, x_max, g, derivative)
    ys = np.concatenate(([slopes[0] * xs[0] + intercepts[0]], slopes * xs[1:] + intercepts))
    return xs, ys


def _increasing_points(points: Sequence[float] | np.ndarray, x_max: float, n_regions: int
                       ) -> list[float]:
    """The tangent points as floats, once checked: 1 to ``n_regions`` of them, strictly
    increasing within (0, x_max]."""
    pts = [float(a) for a in np.asarray(points, dtype=float).ravel()]
    if not pts or len(pts) > n_regions:
        raise ModelError(f"{len(pts)} tangent points for {n_regions} regions")
    if not (pts[0] > 0.0 and pts[-1] <= x_max and all(b > a for a, b in zip(pts, pts[1:],
                                                                             strict=False))):
        raise ModelError(f"tangent points must increase strictly within (0, x_max = {x_max}]")
    return pts


def _widest_gap(pts: list[float], x_max: float, g: Callable[[float], float],
                derivative: Callable[[float], float]) -> float:
    """Where the envelope of the tangents at ``pts`` lies furthest below g, among the
    crossings of neighbouring tangents and the middles of [0, a₁] and of [aₙ, x_max]."""

    def gap(c: float, a: float) -> float:
        s, k = _line(g, derivative, a)
        return float(g(c)) - (s * c + k)

    # (gap, where to add a tangent); the ends count as gaps too.
    candidates = [(gap(0.5 * pts[0], pts[0]), 0.5 * pts[0])]
    if pts[-1] < x_max:
        mid = 0.5 * (pts[-1] + x_max)
        candidates.append((gap(mid, pts[-1]), mid))
    for a, b in zip(pts, pts[1:], strict=False):
        c = _crossing(g, derivative, a, b)
        if a < c < b:
            candidates.append((gap(c, a), c))
    _, at = max(candidates)
    return at


def _line(g: Callable[[float], float], derivative: Callable[[float], float], a: float
          ) -> tuple[float, float]:
    """The tangent of g at a as (slope, intercept)."""
    slope = float(derivative(a))
    return slope, float(g(a)) - slope * a


def _crossing(g: Callable[[float], float], derivative: Callable[[float], float], a: float,
              b: float) -> float:
    """Where the tangents at a < b cross, in [a, b]."""
    (sa, ka), (sb, kb) = _line(g, derivative, a), _line(g, derivative, b)
    c = (kb - ka) / (sa - sb) if sa != sb else 0.5 * (a + b)
    return min(max(c, a), b)  # rounding may put it a hair outside [a, b]


def envelope_pieces(
    points: Sequence[float] | np.ndarray,
    x_max: float,
    g: Callable[[float], float],
    derivative: Callable[[float], float],
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    r"""The pieces of the largest of the tangents of a convex g at strictly increasing points.

    Tangent i (at aᵢ) is the largest on [cᵢ₋₁, cᵢ], between its crossings with its neighbours
    (c₀ = 0, cₙ = x_max): the envelope's linear pieces, one per tangent.

    Parameters
    ----------
    points : array of float
        a₁ < … < aₙ in (0, x_max].
    x_max : float
        The domain is [0, x_max].
    g, derivative : callable
        The convex function and its derivative.

    Returns
    -------
    (breakpoints_x, slopes, intercepts) : numpy.ndarray
        n + 1 piece ends from 0 to x_max, and tangent i's slope g′(aᵢ) and intercept
        g(aᵢ) − aᵢ g′(aᵢ).
    """
    pts = [float(a) for a in np.asarray(points, dtype=float).ravel()]
    if not pts:
        raise ModelError("no tangent points: an envelope needs at least one")
    lines = np.array([_line(g, derivative, a) for a in pts])
    xs = [0.0] + [_crossing(g, derivative, a, b) for a, b in zip(pts, pts[1:], strict=False)]
    return np.array([*xs, float(x_max)]), lines[:, 0].copy(), lines[:, 1].copy()


@dataclass
class TangentEnvelope:
    """The rows y ≥ g(a) + g′(a)·(x − a) of a convex g at its tangent points a.

    Attributes
    ----------
    name : str
        Row labels are ``f"{name}.t{k}"``.
    x, y : Var
        The argument and the value bounded from below.
    g, derivative : callable
        The convex function and its derivative.
    points : list of float
        The tangent points, in the order their rows were written.
    rows : list of int
        One row per point.
    provenance : str
        The head of each row's provenance.
    meta : dict
        More for each row's meta.
    """

    name: str
    x: Var
    y: Var
    g: Callable[[float], float]
    derivative: Callable[[float], float]
    points: list[float]
    rows: list[int]
    provenance: str = ""
    meta: dict[str, Any] = field(default_factory=dict)

    def value(self, x: float) -> float:
        """The envelope at x: the largest tangent, the least y the rows allow."""
        return max(float(self.g(a)) + float(self.derivative(a)) * (x - a) for a in self.points)

    def pieces(self, x_max: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The envelope's linear pieces on [0, x_max] (:func:`envelope_pieces`): each tangent
        where it is the largest, the points taken in increasing order (a refinement appends
        its point at the end of :attr:`points`)."""
        return envelope_pieces(np.unique(np.asarray(self.points, dtype=float)), x_max, self.g,
                               self.derivative)

    def is_exact_at(self, x: float, rel_tol: float = 1e-12) -> bool:
        """Whether the envelope equals g at x (to ``rel_tol``): some tangent touches there."""
        gx = float(self.g(x))
        return gx - self.value(x) <= rel_tol * max(1.0, abs(gx))

    def add_point(self, model: Model, a: float) -> int:
        """Write the tangent at one more point (a refinement); return its row index."""
        return self._add(model, [float(a)])[0]

    def _add(self, model: Model, points: list[float]) -> list[int]:
        """Write the tangents at ``points`` (labels ``t{k}`` on from the last), all at once."""
        values = [float(self.g(p)) for p in points]
        slopes = [float(self.derivative(p)) for p in points]
        for p, ga, s in zip(points, values, slopes, strict=True):
            if not (math.isfinite(ga) and math.isfinite(s)):
                raise ModelError(f"{self.name}: g({p}) = {ga} or g'({p}) = {s} is not finite")
        block = TABLE.block(Items(
            len(points), columns={"x": np.full(len(points), self.x.index, dtype=np.int64),
                                  "y": np.full(len(points), self.y.index, dtype=np.int64)},
            constants={"a": np.array(points), "g_a": np.array(values),
                       "slope": np.array(slopes)}))
        head = f"{self.provenance}; " if self.provenance else ""
        first = len(self.points) + 1
        ptr, cols, vals = block.indptr.tolist(), block.indices.tolist(), block.data.tolist()
        rows = model.add_rows(
            [cols[ptr[r]:ptr[r + 1]] for r in range(len(points))],
            [vals[ptr[r]:ptr[r + 1]] for r in range(len(points))],
            block.lower.tolist(), block.upper.tolist(),
            labels=[f"{self.name}.t{first + r}" for r in range(len(points))],
            provenances=[f"{head}tangent of the convex g at x = {p:.10g}: y ≥ g(a) + g′(a)(x − a), "
                         f"g(a) = {ga:.10g}, g′(a) = {s:.10g}"
                         for p, ga, s in zip(points, values, slopes, strict=True)],
            metas=[{"rule": TABLE.rule, "row": "1 of 1", "point": p, "g": ga, "slope": s,
                    **self.meta} for p, ga, s in zip(points, values, slopes, strict=True)])
        self.points += points
        self.rows += rows
        return rows


def tangent_envelope(
    model: Model,
    x: Var,
    y: Var,
    g: Callable[[float], float],
    derivative: Callable[[float], float],
    points: Sequence[float] | np.ndarray,
    *,
    name: str,
    provenance: str = "",
    meta: Mapping[str, Any] | None = None,
) -> TangentEnvelope:
    r"""y ≥ g(x) for a convex g, as the tangents at given points (an outer approximation).

    A convex g lies above each of its tangents, g(x) ≥ g(a) + g′(a)(x − a), so
    the rows

        y − g′(a)·x ≥ g(a) − a·g′(a)        (one per tangent point a)

    hold at every point with y = g(x): they relax y = g(x) and never exclude it.
    Where a model only needs y as small as possible (y is minimised, or every
    row it enters is easier with a smaller y), the least y they allow is the
    largest tangent, which equals g(x) wherever x is a tangent point. So if x
    can take only finitely many values and each is a tangent point, the
    envelope is exact at every one of them, without a boolean; elsewhere it
    underestimates g, which keeps the model a relaxation (its bound is a valid
    bound of the exact problem). :meth:`TangentEnvelope.add_point` adds a
    tangent where a solution shows the envelope below g.

    Parameters
    ----------
    model : Model
    x, y : Var
        The argument and the column that must be at least g(x).
    g, derivative : callable
        The convex function and its derivative (float → float).
    points : array of float
        The tangent points (each finite, where g and g′ are finite).
    name : str
        Row labels ``f"{name}.t1"``, ``f"{name}.t2"``, …
    provenance : str
        The head of each row's provenance.
    meta : dict, optional
        More for each row's meta (e.g. ``{"equations": ("60",)}``).

    Returns
    -------
    TangentEnvelope
    """
    check_label(name, "name")
    for v, argname in ((x, "x"), (y, "y")):
        if not isinstance(v, Var):
            raise ModelError(f"{name}: {argname} must be a column handle (Var)")
    if x.index == y.index:
        raise ModelError(f"{name}: x and y must be different columns")
    pts = [float(a) for a in np.asarray(points, dtype=float).ravel()]
    if not pts:
        raise ModelError(f"{name}: at least one tangent point is needed")
    env = TangentEnvelope(name, x, y, g, derivative, [], [], provenance, dict(meta or {}))
    env._add(model, pts)
    return env


