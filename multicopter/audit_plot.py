"""The nonzero pattern of A, with the Table 4 blocks and the equation groups (``audit --plot``).

Columns are drawn in the order of eq. 11 and cut into the layout's blocks (δ₁…δ₄, x₁…x₂₁, …);
rows in the order they were written and cut into runs of one equation (``eq20``, ``eq60``,
…). matplotlib is an optional extra, imported only here: :func:`check_plot_target` says so
in one line, before any model is built, and checks the file can be written.
"""

from __future__ import annotations

import textwrap
from pathlib import Path
from typing import Any

import numpy as np

from milp.atomic import save_figure

from .audit import equation_key
from .figures import _figure_class
from .formulation import Formulation
from .validate import check_output_file

PLOT_ENDINGS = [".png", ".pdf", ".svg"]
"""The files ``--plot`` writes."""

_LABELLED_SHARE = 0.012
"""A run of rows (or a block of columns) at least this share of the matrix gets a label of
its own; the smaller ones are drawn, labelled together with their neighbours' line only."""


def check_plot_target(path: str | Path, flag: str = "--plot") -> Path:
    """The file to draw to, checked before any work: its ending, its folder (exists,
    writable) and that matplotlib can be imported.

    Raises
    ------
    UserInputError
        A one-line message naming the flag.
    """
    target = check_output_file(path, flag, PLOT_ENDINGS)
    _figure_class()
    return target


def equation_runs(labels: list[str]) -> list[tuple[str, int, int]]:
    """Consecutive rows of one equation: ``(key, first row, last row + 1)`` in row order."""
    runs: list[tuple[str, int, int]] = []
    for i, label in enumerate(labels):
        key = equation_key(label)
        key = "limits" if key.startswith("limit_") else key
        if runs and runs[-1][0] == key:
            runs[-1] = (key, runs[-1][1], i + 1)
        else:
            runs.append((key, i, i + 1))
    return runs


SLIDE_IN = (13.33, 7.5)
"""The picture's size [in]: a 16:9 slide, so that its text (none below 8 pt) stays legible."""
FONT = 9.0


def plot_pattern(form: Formulation, path: str | Path) -> Path:
    """Draw the nonzero pattern of the formulation's A to ``path`` (PNG, PDF or SVG).

    Returns
    -------
    Path
    """
    return save_figure(pattern_figure(form), path)


def pattern_figure(form: Formulation) -> Any:
    """The nonzero pattern of A as a matplotlib figure the size of a slide.

    The matrix on the left: the columns cut into the layout's blocks (green lines, the wide
    blocks numbered above it), the rows into runs of one equation (orange lines, the tall runs
    named beside it); coefficients above 1e5 red, below 1e-5 blue. On the right the key: each
    numbered block's columns and meaning, the narrower blocks and the shorter runs by name.
    A label that would cover another is not drawn; its block or equation is then listed in
    the key with the narrow ones.

    Returns
    -------
    matplotlib.figure.Figure
    """
    figure_class = _figure_class()
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    model, layout, spec = form.model, form.layout, form.spec
    mf = model.matrix()
    m, n = mf.m, mf.n
    fig = figure_class(figsize=SLIDE_IN, dpi=150)
    FigureCanvasAgg(fig)
    ax = fig.add_axes((0.105, 0.08, 0.53, 0.8))
    _draw_coefficients(ax, mf.A.tocoo(), m, n)
    labels = _Labels(fig, ax)
    numbered, narrow_names = _draw_blocks(labels, model, list(layout.blocks.values()), m, n)
    short_runs = _draw_equation_runs(labels, equation_runs(mf.row_names), m, n)
    whose = "Table 4's blocks" if layout.name == "paper" else f"the {layout.name} layout's blocks"
    ax.set_xlabel(f"{n} columns in {whose} (green lines; the numbered ones in the key)",
                  fontsize=FONT)
    ax.set_ylabel(f"{m} rows by equation (orange lines; rows of the run in brackets)",
                  fontsize=FONT, labelpad=78)
    fig.suptitle(
        f"Nonzero pattern of A: N_a = {spec.n_actuators}, {layout.name} layout, {m} rows, "
        f"{n} columns, {mf.A.nnz} nonzeros", fontsize=11, x=0.105, ha="left", y=0.97)
    fig.text(0.655, 0.88, _key(numbered, narrow_names, short_runs), fontsize=FONT, va="top",
             ha="left", wrap=False)
    return fig


def _draw_coefficients(ax: Any, coo: Any, m: int, n: int) -> None:
    """Each nonzero of the m × n matrix ``coo`` as a point: black, red above 1e5, blue
    below 1e-5."""
    big = np.abs(coo.data) > 1e5
    small = np.abs(coo.data) < 1e-5
    plain = ~(big | small)
    ax.plot(coo.col[plain], coo.row[plain], ",", color="black", rasterized=True)
    ax.plot(coo.col[big], coo.row[big], ".", color="tab:red", markersize=2, rasterized=True)
    ax.plot(coo.col[small], coo.row[small], ".", color="tab:blue", markersize=2,
            rasterized=True)
    ax.set_xlim(-0.5, n - 0.5)
    ax.set_ylim(m - 0.5, -0.5)
    ax.set_xticks([])
    ax.set_yticks([])


class _Labels:
    """The labels of the matrix's axes, each kept only where it covers none placed before."""

    def __init__(self, fig: Any, ax: Any):
        self.fig, self.ax = fig, ax
        self.renderer = fig.canvas.get_renderer()
        self.placed: list[Any] = []

    def put(self, *args: Any, **kwargs: Any) -> bool:
        """A text, kept only where it covers no text placed before and stays on the canvas."""
        t = self.ax.text(*args, fontsize=FONT, **kwargs)
        box = t.get_window_extent(self.renderer)
        inside = (box.x0 >= 0 and box.y0 >= 0 and box.x1 <= self.fig.bbox.width
                  and box.y1 <= self.fig.bbox.height)
        if inside and not any(box.overlaps(b) for b in self.placed):
            self.placed.append(box)
            return True
        t.remove()
        return False


def _draw_blocks(labels: _Labels, model: Any, blocks: list[Any], m: int, n: int
                 ) -> tuple[list[tuple[int, Any]], list[str]]:
    """Table 4's blocks: a shade and a line at each start, a number over the wide ones (two
    rows of numbers where neighbours crowd).

    Returns
    -------
    numbered : list of (int, block)
        The blocks numbered on the plot, with their numbers.
    narrow_names : list of str
        The symbols of the others, in column order.
    """
    ax = labels.ax
    numbered: list[tuple[int, Any]] = []
    narrow_names: list[str] = []
    for k, b in enumerate(blocks):
        start = model.index(b.names()[0])
        shade = "0.93" if k % 2 == 0 else "white"
        ax.axvspan(start - 0.5, start + b.size - 0.5, color=shade, zorder=-2, lw=0)
        ax.axvline(start - 0.5, color="tab:green", lw=0.4, zorder=-1)
    for b in blocks:
        start = model.index(b.names()[0])
        number = len(numbered) + 1
        if b.size >= _LABELLED_SHARE * n and any(
                labels.put(start + b.size / 2, -0.5 - lift * m, str(number), ha="center",
                           va="bottom") for lift in (0.008, 0.045)):
            numbered.append((number, b))
        else:
            narrow_names.append(b.symbol)
    return numbered, narrow_names


def _draw_equation_runs(labels: _Labels, runs: list[tuple[str, int, int]], m: int, n: int
                        ) -> list[str]:
    """The equation groups: a line between runs, the name beside the tall ones (tallest
    first); returns the keys of the runs left unnamed, in row order."""
    for _, lo, _hi in runs:
        labels.ax.axhline(lo - 0.5, color="tab:orange", lw=0.3, zorder=-1)
    named: set[tuple[str, int]] = set()
    for key, lo, hi in sorted(runs, key=lambda r: r[1] - r[2]):
        if hi - lo >= _LABELLED_SHARE * m and labels.put(-0.012 * n, (lo + hi) / 2,
                                                           f"{key} ({hi - lo})", ha="right",
                                                           va="center"):
            named.add((key, lo))
    return [key for key, lo, _ in runs if (key, lo) not in named]


def _key(numbered: list[tuple[int, Any]], narrow_names: list[str], short_runs: list[str]
         ) -> str:
    """The key on the right: the colours, each numbered block, the narrower blocks and the
    shorter equation runs."""
    key = [textwrap.fill("Coefficients: black |a| in [1e-5, 1e5], red above 1e5, blue below "
                         "1e-5.", 58), "", "Numbered blocks (columns):"]
    for number, b in numbered:
        key.append(textwrap.fill(f"{number}  {b.symbol}: {b.description} ({b.size})", 58,
                                 subsequent_indent="     "))
    if narrow_names:
        key += ["", textwrap.fill("Narrower blocks, in order: " + ", ".join(narrow_names), 58)]
    if short_runs:
        key += ["", textwrap.fill("Shorter equation runs, in order: " + _compressed(short_runs),
                                  58)]
    return "\n".join(key)


def _compressed(keys: list[str]) -> str:
    """The keys joined by commas, each once, in the order of its first run."""
    seen: list[str] = []
    for k in keys:
        if k not in seen:
            seen.append(k)
    return ", ".join(seen)


__all__ = ["PLOT_ENDINGS", "check_plot_target", "equation_runs", "pattern_figure", "plot_pattern"]
