"""The paper's Fig. 3 on the real model: one approximation of a built formulation, its regions,
the catalog's designs on it and the error of each.

The formulation approximates eq. 60's n³ = (n²)^1.5 and, per arm, eqs. 42–45's distances²
(:data:`multicopter.formulation.APPROXIMATED`). Everything here is read from the built model:
the regions from its :class:`milp.rules.PiecewiseLinear` (``paper`` and ``consistent``
layouts) or the pieces of its :class:`milp.rules.TangentEnvelope` (``compact``), the designs'
arguments from :attr:`multicopter.formulation.Formulation.design_arguments`. Each region's
error is max |g(x) − (a·x + k)| over it, in closed form (:func:`milp.rules.convex_line_errors`:
g is convex).
"""

from __future__ import annotations

import textwrap
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from tabulate import tabulate

from milp import rules
from milp.atomic import save_figure

from .errors import UserInputError
from .formulation import (
    APPROXIMATED,
    Formulation,
    cube_of_root_slope_inverse,
    square_slope_inverse,
)

KINDS = {
    "regions": "the model's regions (one boolean δ each, rules 1, 19a, 19b: Fig. 3)",
    "envelope-pieces": "no regions in the model (compact layout): the pieces of the largest "
                       "of its tangent rows, each tangent on the interval where it is the "
                       "largest",
}
"""What a region of :class:`Approximation` is (its ``kind``)."""

LINES = {
    "secants": "secants of g between breakpoints equally spaced in g (the paper's Fig. 3)",
    "tangents": "tangents of g at the catalog's values, each region ending where neighbouring "
                "tangents cross ('multicopter errata F10')",
}
"""What each region's line is (:attr:`Approximation.lines`)."""

ROUND_OFF = 1e-12
"""An error at a design below this fraction of g is round-off: the model is exact there (the
tangents of the consistent and compact layouts give some 1e-16)."""

_SLOPE_INVERSE: dict[str, Callable[[np.ndarray], np.ndarray]] = {
    "n3": cube_of_root_slope_inverse,
    "roll": square_slope_inverse,
    "pitch": square_slope_inverse,
}
"""(g′)⁻¹ of each approximated function, for the regions' errors in closed form."""

FUNCTION_HELP = ("n3 (eq. 60: n³ = (n²)^1.5, x = n²), roll1 … roll{N_a/2} (eqs. 42–43: arm k's "
                 "distance² from the roll axis, x = its distance) and pitch1 … pitch{N_a/2} "
                 "(eqs. 44–45); an arm on an axis has no approximation (N_a = 6: pitch2)")
"""The valid function names, for --help."""


def function_family(name: str) -> str:
    """The key of :data:`APPROXIMATED` a function name belongs to (``"roll2"`` → ``"roll"``)."""
    return name if name == "n3" else name.rstrip("0123456789")


def check_function_name(name: str, valid: tuple[str, ...], n_actuators: int) -> str:
    """``name`` if it is one of the approximations a build makes (``valid``), else a
    :class:`UserInputError` naming --function and the valid names at this N_a."""
    if name in valid:
        return name
    family, arm = function_family(name), name[len(function_family(name)):]
    hint = ""
    if family in ("roll", "pitch") and arm.isdigit() and 1 <= int(arm) <= n_actuators // 2:
        hint = f" (arm {arm} lies on the {family} axis: its distance² is 0, not approximated)"
    raise UserInputError(f"--function {name!r}: not an approximation of the model at N_a = "
                         f"{n_actuators}{hint}; choose one of {', '.join(valid)}")


@dataclass
class Approximation:
    """One approximation of a built model: regions, errors and the catalog's designs on it.

    Attributes
    ----------
    function : str
        ``"n3"``, ``"roll1"``, … (a key of the formulation's ``pwl``).
    equations, description, x_unit, g_unit : str
        From :data:`multicopter.formulation.APPROXIMATED`.
    layout : str
        The formulation's layout.
    n_actuators : int
    payload_kg : float
    kind : str
        A key of :data:`KINDS`.
    lines : str
        A key of :data:`LINES`.
    x_column, y_column : str
        The model's columns x and y ≈ g(x).
    x_max : float
        The domain is [0, x_max].
    g : callable
        The function approximated (the model's own).
    breakpoints_x : numpy.ndarray
        N + 1 region ends.
    slopes, intercepts, max_errors : numpy.ndarray
        Each region's line and its largest |g − line| over the region.
    design_components : numpy.ndarray
        One row per design: (propeller, motor, battery) numbers for n³, (propeller,) for a
        distance².
    design_x, design_g, design_approx : numpy.ndarray
        Each design's x, g(x) and the approximation at x.
    design_region : numpy.ndarray
        The region (1 … N) holding each design's x (at a boundary: the upper one).
    """

    function: str
    equations: str
    description: str
    x_unit: str
    g_unit: str
    layout: str
    n_actuators: int
    payload_kg: float
    kind: str
    lines: str
    x_column: str
    y_column: str
    x_max: float
    g: Callable[[Any], Any]
    breakpoints_x: np.ndarray
    slopes: np.ndarray
    intercepts: np.ndarray
    max_errors: np.ndarray
    design_components: np.ndarray
    design_x: np.ndarray
    design_g: np.ndarray
    design_approx: np.ndarray
    design_region: np.ndarray

    @property
    def n_regions(self) -> int:
        """N, the number of regions."""
        return len(self.slopes)

    @property
    def design_errors(self) -> np.ndarray:
        """Approximation − g at each design (> 0: the model overstates g there)."""
        return self.design_approx - self.design_g

    @property
    def component_keys(self) -> tuple[str, ...]:
        """What the columns of :attr:`design_components` number."""
        return ("propeller", "motor", "battery") if self.function == "n3" else ("propeller",)

    def largest_relative_design_error(self) -> float:
        """max |approximation − g| / |g| over the designs (0 without designs)."""
        if not self.design_g.size:
            return 0.0
        scale = np.maximum(np.abs(self.design_g), np.finfo(float).tiny)
        return float(np.max(np.abs(self.design_errors) / scale))

    def exact_at_designs(self, relative: float = ROUND_OFF) -> bool:
        """Whether the model's value is g at every design, to ``relative`` of g."""
        return self.largest_relative_design_error() <= relative

    def design_label(self, k: int) -> str:
        """Design k (0-based) in words: ``"propeller 4, motor 1, battery 2"``."""
        return ", ".join(f"{key} {c}" for key, c in
                         zip(self.component_keys, self.design_components[k], strict=True))

    def designs_per_region(self) -> np.ndarray:
        """How many designs each region holds."""
        return np.bincount(self.design_region - 1, minlength=self.n_regions)

    def to_json(self) -> dict[str, Any]:
        """The approximation as one JSON object (``regions``, ``designs`` and what they are)."""
        counts = self.designs_per_region()
        regions = [
            {"region": i + 1, "x_low": float(self.breakpoints_x[i]),
             "x_high": float(self.breakpoints_x[i + 1]), "slope": float(self.slopes[i]),
             "intercept": float(self.intercepts[i]), "max_error": float(self.max_errors[i]),
             "n_designs": int(counts[i])}
            for i in range(self.n_regions)]
        keys = self.component_keys
        errors = self.design_errors
        designs = [
            {**{k: int(c) for k, c in zip(keys, comps, strict=True)}, "x": float(x),
             "g_exact": float(gx), "g_approx": float(ax), "error": float(e), "region": int(r)}
            for comps, x, gx, ax, e, r in zip(self.design_components.tolist(),
                                              self.design_x.tolist(), self.design_g.tolist(),
                                              self.design_approx.tolist(), errors.tolist(),
                                              self.design_region.tolist(), strict=True)]
        return {
            "function": self.function, "equations": self.equations,
            "description": self.description, "layout": self.layout,
            "actuators": self.n_actuators, "payload_kg": self.payload_kg,
            "kind": self.kind, "kind_description": KINDS[self.kind],
            "lines": self.lines, "lines_description": LINES[self.lines],
            "x_column": self.x_column, "y_column": self.y_column,
            "x_unit": self.x_unit, "g_unit": self.g_unit, "x_max": self.x_max,
            "n_regions": self.n_regions, "max_error": float(np.max(self.max_errors)),
            "designs_max_error": float(np.max(np.abs(errors))) if errors.size else 0.0,
            "designs_max_relative_error": self.largest_relative_design_error(),
            "exact_at_designs": self.exact_at_designs(),
            "regions": regions, "designs": designs,
        }


def approximation(form: Formulation, function: str) -> Approximation:
    """The approximation ``function`` of a built formulation, its regions' errors and the
    catalog's designs on it.

    Parameters
    ----------
    form : Formulation
        A built model (:func:`multicopter.formulation.build`).
    function : str
        A key of ``form.pwl`` (:func:`multicopter.formulation.approximated_functions`).

    Returns
    -------
    Approximation
    """
    if function not in form.pwl:
        raise UserInputError(f"--function {function!r}: choose one of {', '.join(form.pwl)}")
    obj = form.pwl[function]
    family = function_family(function)
    equations, description, x_unit, g_unit = APPROXIMATED[family]
    if family != "n3":
        description = description.replace("arm k", f"arm {function[len(family):]}")
    args = np.asarray(form.design_arguments[function], dtype=float)
    components = np.column_stack([i.ravel() + 1 for i in np.indices(args.shape)])
    xs = args.ravel()
    if isinstance(obj, rules.PiecewiseLinear):
        kind, x_max = "regions", obj.x_max
        lines = "secants" if form.spec.layout == "paper" else "tangents"
        breakpoints, slopes, intercepts = obj.breakpoints_x, obj.slopes, obj.intercepts
        errors = obj.region_errors(_SLOPE_INVERSE[family])
        region, approx = obj.regions_of(xs), obj.values(xs)
    elif isinstance(obj, rules.TangentEnvelope):
        kind, lines = "envelope-pieces", "tangents"
        x_max = float(form.model.bounds(obj.x)[1])
        breakpoints, slopes, intercepts = obj.pieces(x_max)
        errors = rules.convex_line_errors(obj.g, _SLOPE_INVERSE[family], breakpoints[:-1],
                                          breakpoints[1:], slopes, intercepts)
        # the active piece of the largest tangent: at a boundary both pieces agree
        region = np.clip(np.searchsorted(breakpoints, xs, side="right"), 1, len(slopes))
        approx = slopes[region - 1] * xs + intercepts[region - 1]
    else:  # pragma: no cover - the builders make only these two
        raise TypeError(f"{function}: unknown approximation {type(obj).__name__}")
    return Approximation(
        function=function, equations=equations, description=description, x_unit=x_unit,
        g_unit=g_unit, layout=form.spec.layout, n_actuators=form.spec.n_actuators,
        payload_kg=form.spec.payload_kg, kind=kind, lines=lines, x_column=obj.x.name,
        y_column=obj.y.name, x_max=float(x_max), g=obj.g,
        breakpoints_x=np.asarray(breakpoints, dtype=float), slopes=np.asarray(slopes),
        intercepts=np.asarray(intercepts), max_errors=np.asarray(errors),
        design_components=components, design_x=xs, design_g=np.asarray(obj.g(xs), dtype=float),
        design_approx=np.asarray(approx, dtype=float), design_region=np.asarray(region))


def format_approximation(approx: Approximation, max_rows: int = 40) -> str:
    """A readable summary: what is approximated, the regions (all when at most ``max_rows``,
    else those that hold a design, up to ``max_rows``) and the designs' largest error."""
    a = approx
    counts = a.designs_per_region()
    head = [
        f"{a.function}: {a.equations}, {a.description} [{a.x_unit} → {a.g_unit}]; "
        f"{a.layout} layout, N_a = {a.n_actuators}, payload {a.payload_kg:g} kg",
        f"{a.n_regions} regions on [0, {a.x_max:.6g}] {a.x_unit} ({a.x_column} → "
        f"{a.y_column}): {KINDS[a.kind]}; lines: {LINES[a.lines]}",
        f"largest error of a region: {float(np.max(a.max_errors)):.6g} {a.g_unit} (region "
        f"{int(np.argmax(a.max_errors)) + 1})",
    ]
    shown = np.arange(a.n_regions)
    note = ""
    if a.n_regions > max_rows:
        shown = np.flatnonzero(counts)[:max_rows]
        held = int(np.count_nonzero(counts))
        note = (f"{a.n_regions} regions, {held} of them hold a design: showing "
                f"{len(shown)} of those ({a.n_regions - len(shown)} more regions: --json "
                "lists every one)")
    rows = [[i + 1, a.breakpoints_x[i], a.breakpoints_x[i + 1], a.slopes[i], a.intercepts[i],
             a.max_errors[i], counts[i]] for i in shown]
    table = tabulate(rows, headers=["region", "x_low", "x_high", "slope", "intercept",
                                    "max_error", "designs"], floatfmt=".6g")
    errors = a.design_errors
    if errors.size and a.exact_at_designs():
        tail = (f"{errors.size} designs: the model is exact at every design (to round-off: at "
                f"most {a.largest_relative_design_error():.2g} of g)")
    elif errors.size:
        k = int(np.argmax(np.abs(errors)))
        which = a.design_label(k)
        relative = abs(errors[k]) / a.design_g[k] if a.design_g[k] else float("inf")
        tail = (f"{errors.size} designs; largest |approximation − g| at a design: "
                f"{abs(errors[k]):.6g} {a.g_unit} ({relative:.3g} of g) at {which}, x = "
                f"{a.design_x[k]:.6g} {a.x_unit}, region {a.design_region[k]}")
        scale = np.maximum(np.abs(a.design_g), np.finfo(float).tiny)
        j = int(np.argmax(np.abs(errors) / scale))
        if j != k:
            which = a.design_label(j)
            tail += (f"; largest relative: {abs(errors[j]) / scale[j]:.3g} of g at {which}, "
                     f"x = {a.design_x[j]:.6g} {a.x_unit}, region {a.design_region[j]}")
    else:
        tail = "no designs"
    return "\n".join([*head, *([note] if note else []), table, tail])


def plot_approximation(approx: Approximation, path: str | Path) -> Path:
    """Draw the approximation like the paper's Fig. 3 to ``path`` (:func:`approximation_figure`)."""
    return save_figure(approximation_figure(approx), path, dpi=130)


def approximation_figure(approx: Approximation) -> Any:
    """The approximation like the paper's Fig. 3, as a matplotlib figure the size of a slide
    (13.33 × 7.5 in, no text below 8 pt; matplotlib imported here).

    Three panels: on the left g over the whole domain with the regions' lines, their boundaries
    (faint vertical lines) and the designs on the curve (log-log when the smallest design's x is
    below a twentieth of the domain); a close-up of the model's value − g over the regions
    around the design with the largest error (or, where every design is exact, around one of the
    region holding the most designs); the error of each region (steps) and at each design
    (markers), log scale.
    """
    try:
        from matplotlib.figure import Figure
    except ModuleNotFoundError:
        raise UserInputError("--plot: drawing needs matplotlib, which is not installed "
                             "(pip install 'multicopter-milp[plot]')") from None

    a = approx
    fig = Figure(figsize=(13.33, 7.5), layout="constrained")
    grid = fig.add_gridspec(2, 2, width_ratios=[1.15, 1])
    ax_all = fig.add_subplot(grid[:, 0])
    ax_zoom, ax_err = fig.add_subplot(grid[0, 1]), fig.add_subplot(grid[1, 1])
    title = (f"{a.function}: {a.equations}, {a.description}; {a.layout} layout, N_a = "
             f"{a.n_actuators}, payload {a.payload_kg:g} kg: {a.n_regions} "
             f"{'regions' if a.kind == 'regions' else 'envelope pieces'}, lines: {a.lines}")
    fig.suptitle(textwrap.fill(title, 150), fontsize=10.5)
    exact = a.exact_at_designs()
    k = _close_up_design(a, exact)
    logarithmic, left = _x_axis(a)
    _draw_curve(ax_all, a, logarithmic, left)
    if k is not None:
        _draw_close_up(ax_zoom, a, k, exact)
    _draw_errors(ax_err, a, exact, logarithmic, left)
    for ax in (ax_all, ax_zoom, ax_err):
        ax.tick_params(labelsize=9)
        ax.xaxis.label.set_size(9.5)
        ax.yaxis.label.set_size(9.5)
    return fig


def _close_up_design(a: Approximation, exact: bool) -> int | None:
    """The design the close-up is drawn around: the worst, or (where every design is exact)
    the first in the region holding the most designs; None without designs."""
    if not a.design_errors.size:
        return None
    if not exact:
        return int(np.argmax(np.abs(a.design_errors)))
    return int(np.flatnonzero(a.design_region == np.argmax(a.designs_per_region()) + 1)[0])


def _x_axis(a: Approximation) -> tuple[bool, float]:
    """Whether x is drawn on a logarithmic axis, and its left end.

    Designs crowded near 0 (a wide catalog's big propellers, at low n²) are drawn on
    logarithmic axes, from below the smallest design and the first boundary.
    """
    logarithmic = bool(a.design_x.size) and float(a.design_x.min()) < a.x_max / 20
    left = (0.5 * min(float(a.design_x.min()), float(a.breakpoints_x[1]))
            if logarithmic else 0.0)
    return logarithmic, left


def _draw_curve(ax: Any, a: Approximation, logarithmic: bool, left: float) -> None:
    """The left panel: g over the whole domain, the regions' lines, their boundaries and the
    designs on g."""
    from matplotlib.collections import LineCollection

    t = np.geomspace(left, a.x_max, 1500) if logarithmic else np.linspace(0.0, a.x_max, 1500)
    ax.plot(t, a.g(t), color="black", lw=1.0, label="g(x)", zorder=3)
    ends = np.column_stack([np.maximum(a.breakpoints_x[:-1], left), a.breakpoints_x[1:]])
    segs = np.stack([ends, a.slopes[:, None] * ends + a.intercepts[:, None]], axis=-1)
    ax.add_collection(LineCollection(segs, colors="tab:blue", linewidths=0.6,
                                     label="the regions' lines", zorder=2))
    _boundaries(ax, a.breakpoints_x[1:-1])
    ax.plot(a.design_x, a.design_g, "o", ms=2.5, mfc="none", color="tab:orange",
            label="designs (x, g(x))", zorder=4, rasterized=len(a.design_x) > 2000)
    ax.set_xlim(left, a.x_max)
    if logarithmic:
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_ylim(0.5 * float(a.g(left)), 2.0 * float(a.g(a.x_max)))
    else:
        ax.set_ylim(min(0.0, float(a.g(0.0))), float(a.g(a.x_max)) * 1.02)
    ax.set_xlabel(f"x [{a.x_unit}]")
    ax.set_ylabel(f"g(x) [{a.g_unit}]")
    ax.grid(True, alpha=0.2)
    ax.legend(fontsize=9, loc="upper left")


def _draw_close_up(ax: Any, a: Approximation, k: int, exact: bool) -> None:
    """The upper right panel: the model's value − g(x) over the regions around design ``k``,
    where the lines' arcs (secants above g, tangents below) can be seen."""
    r = int(a.design_region[k]) - 1
    first, last = max(0, r - 2), min(a.n_regions, r + 3)
    lo, hi = float(a.breakpoints_x[first]), float(a.breakpoints_x[last])
    t = np.linspace(lo, hi, 3000)
    i = np.clip(np.searchsorted(a.breakpoints_x, t, side="right"), 1, a.n_regions) - 1
    ax.plot(t, a.slopes[i] * t + a.intercepts[i] - a.g(t), color="tab:blue", lw=1.0,
            label="line of the region − g(x)")
    ax.axhline(0.0, color="black", lw=0.6)
    _boundaries(ax, a.breakpoints_x[first + 1:last])
    near = (a.design_x >= lo) & (a.design_x <= hi)
    ax.plot(a.design_x[near], a.design_errors[near], "o", ms=4, mfc="none",
            color="tab:red", label="the model's value − g at each design", zorder=4)
    ax.set_xlim(lo, hi)
    ax.set_xlabel(f"x [{a.x_unit}]")
    ax.set_ylabel(f"model − g [{a.g_unit}]")
    ax.grid(True, alpha=0.2)
    which = a.design_label(k)
    what = ("exact at every design: a design of the region holding the most" if exact
            else "the largest error at a design")
    ax.set_title(textwrap.fill(
        f"close-up of regions {first + 1}–{last} around {which} at x = "
        f"{a.design_x[k]:.6g} {a.x_unit}, error {a.design_errors[k]:+.3g} {a.g_unit} "
        f"({what})", 80), fontsize=9)
    ax.legend(fontsize=8.5, loc="best")


def _draw_errors(ax: Any, a: Approximation, exact: bool, logarithmic: bool,
                 left: float) -> None:
    """The lower right panel: each region's error as a step over its interval, each design's
    as a marker, on a logarithmic scale."""
    errors = np.abs(a.design_errors)
    positive = a.max_errors[a.max_errors > 0]
    floor = float(positive.min()) * 0.5 if positive.size else 1e-300
    ax.stairs(np.maximum(a.max_errors, floor),
              np.concatenate(([left], a.breakpoints_x[1:])), baseline=None, color="tab:blue",
              lw=0.8, zorder=3,
              label="max |g − line| over each region")
    shown = errors > 0
    note = (f" (exact: round-off, at most {a.largest_relative_design_error():.2g} of g)"
            if errors.size and exact else "")
    many = int(shown.sum()) > 2000
    ax.plot(a.design_x[shown], errors[shown], "o", ms=1.2 if many else 2.5, mfc="none",
            color="tab:red", alpha=0.25 if many else 1.0, zorder=2,
            label=f"|model − g| at each design{note}", rasterized=many)
    ax.set_yscale("log")
    ax.set_xlim(left, a.x_max)
    if logarithmic:
        ax.set_xscale("log")
    ax.set_title("error of each region and at each design", fontsize=9)
    ax.set_xlabel(f"x [{a.x_unit}]")
    ax.set_ylabel(f"error [{a.g_unit}]")
    ax.grid(True, alpha=0.2)
    ax.legend(fontsize=8.5, loc="best")


def _boundaries(ax: Any, xs: np.ndarray, most: int = 2000) -> None:
    """Faint vertical lines at the region boundaries (none when there are more than
    ``most``: a grey wall says nothing)."""
    if len(xs) <= most:
        ax.vlines(xs, 0, 1, transform=ax.get_xaxis_transform(), colors="0.55",
                  linewidths=0.3, alpha=0.5, label="region boundaries", zorder=1)
    else:
        ax.plot([], [], color="0.55", lw=0.3, label=f"{len(xs)} region boundaries (not drawn)")


__all__ = [
    "FUNCTION_HELP",
    "KINDS",
    "LINES",
    "Approximation",
    "approximation",
    "check_function_name",
    "format_approximation",
    "function_family",
    "plot_approximation",
]
