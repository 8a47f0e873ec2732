"""Drawing a branch-and-bound tree (:class:`milp.bnb.record.TreeRecord`) as a picture.

Nodes are placed by depth (the root on top), each subtree's leaves side by side, every
parent over the middle of its children. A node's marker says how it ended (branched, pruned,
infeasible, integer, failed, open); the path from the root to the node where the incumbent
was found is drawn thick. Branched nodes are labelled with the column they split on and their
bound (a one-hot group as its first and last column), the incumbent's node with its value, and
the edges of the incumbent's path with their bound changes, while there are few enough labels
to read.

A large tree is cut: only the first levels that hold at most ``max_nodes`` nodes, and at
most ``max_depth`` levels, are drawn (the incumbent's path within them), each cut subtree
shown as a "+n" under its top node; a second panel then counts the nodes of every depth by
status, the whole tree, and the figure says what was left out. Labels beyond ``max_labels``
are kept only on the incumbent's path (the figure says so too).

matplotlib is an optional dependency: it is imported only here, when a picture is drawn,
with the non-interactive Agg canvas (:func:`require_matplotlib` checks for it up front).
"""

from __future__ import annotations

import json
import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .atomic import folder_problem, save_figure, write_text
from .bnb.record import TreeRecord
from .errors import MilpError

IMAGE_ENDINGS = (".png", ".pdf", ".svg")
"""The file endings a tree picture may have (matplotlib picks the format from it)."""

STYLE: dict[str, tuple[str, str, str]] = {
    # status: (marker, face colour, legend text); "pruned-early" is a pruned node without an LP
    "branched": ("o", "#9e9e9e", "branched"),
    "pruned": ("s", "#f0a030", "pruned by bound (its LP)"),
    "pruned-early": ("s", "#f8dcae", "pruned by bound (parent's, no LP)"),
    "infeasible": ("X", "#d62728", "infeasible"),
    "integer": ("D", "#2ca02c", "integer"),
    "failed": ("v", "#000000", "LP failed"),
    "open": ("o", "#ffffff", "open (limit reached)"),
}
PATH_COLOUR = "#1f4fd1"


class OutputPathError(MilpError):
    """A file a command was asked to write cannot be written (said before any work)."""


class MatplotlibMissingError(MilpError):
    """Drawing was asked for but matplotlib is not installed."""


def require_matplotlib(flag: str = "--tree") -> None:
    """Raise :class:`MatplotlibMissingError` (one line, naming ``flag``) without matplotlib."""
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        raise MatplotlibMissingError(
            f"{flag}: drawing needs matplotlib, which is not installed (pip install matplotlib, "
            "or the project's 'plot' extra)"
        ) from None


def check_output_path(path: str | Path, flag: str, endings: Sequence[str] | None = None) -> Path:
    """Check, before any work, that ``path`` can be written.

    Parameters
    ----------
    path : str or Path
    flag : str
        The option named in the message.
    endings : sequence of str, optional
        The accepted endings (case-insensitive); None accepts any name.

    Raises
    ------
    OutputPathError
        An empty name or a folder, an unknown ending, a folder that does not exist or is not
        writable, an existing file that is not writable.
    """
    if not str(path):
        raise OutputPathError(f"{flag}: an empty file name")
    p = Path(path)
    if endings is not None:
        name = p.name.lower()
        if not any(name.endswith(e) and len(name) > len(e) for e in endings):
            raise OutputPathError(f"{flag} {path}: unknown file ending "
                                  f"{''.join(p.suffixes) or '(none)'}; use one of "
                                  + ", ".join(endings))
    if p.is_dir():
        raise OutputPathError(f"{flag} {path}: cannot write: a folder, not a file name")
    target = Path(os.path.realpath(p)) if p.is_symlink() else p
    folder = target.parent
    if not folder.is_dir():
        raise OutputPathError(f"{flag} {path}: cannot write: folder {folder} does not exist")
    problem = folder_problem(folder)
    if problem is not None:
        raise OutputPathError(f"{flag} {path}: cannot write: folder {folder} is not writable "
                              f"({problem})")
    if target.exists() and not os.access(target, os.W_OK):
        raise OutputPathError(f"{flag} {path}: cannot write: the file is not writable")
    return p


def write_tree_json(record: TreeRecord, path: str | Path, **extra: Any) -> Path:
    """Write :meth:`TreeRecord.to_json` (with ``extra`` keys added at the top) to ``path``."""
    out = dict(extra)
    out.update(record.to_json())
    return write_text(path, json.dumps(out, allow_nan=False) + "\n")


DPI = 110
"""Dots per inch of a PNG tree (text sizes are in points: they do not depend on it)."""
SLIDE_WIDTH_IN, SLIDE_HEIGHT_IN = 13.33, 7.5
"""A 16:9 slide: the largest figure drawn, so that text in points stays legible on one."""
FONT = {"node": 9.0, "edge": 8.0, "legend": 9.0, "title": 10.0, "note": 8.5, "axis": 9.0}
"""Font sizes [pt]: none below 8, at a figure at most a slide's size."""
TIE_COLOUR = "#2ca02c"
_LEGEND_IN = 3.0
"""The width [in] kept for the legend, right of the tree."""


def draw_tree(
    record: TreeRecord,
    path: str | Path,
    *,
    title: str | None = None,
    label: Callable[[str], str] | None = None,
    max_nodes: int = 250,
    max_depth: int = 30,
    max_labels: int = 40,
) -> Path:
    """Draw the tree to ``path`` (``.png``, ``.pdf`` or ``.svg``).

    Parameters
    ----------
    record : TreeRecord
    path : str or Path
    title, label, max_nodes, max_depth, max_labels
        As for :func:`tree_figure`.

    Returns
    -------
    Path
    """
    fig = tree_figure(record, title=title, label=label, max_nodes=max_nodes,
                      max_depth=max_depth, max_labels=max_labels)
    return save_figure(fig, path, dpi=DPI)


def tree_figure(
    record: TreeRecord,
    *,
    title: str | None = None,
    label: Callable[[str], str] | None = None,
    max_nodes: int = 250,
    max_depth: int = 30,
    max_labels: int = 40,
) -> Any:
    """The tree as a matplotlib figure, at most a slide's size, with no text box over another.

    Parameters
    ----------
    record : TreeRecord
    title : str, optional
        The first title line (the search's status and counts follow it).
    label : callable, optional
        Maps a model's text (column names, bound changes) to what is printed (the paper's
        δ12 for ``delta12``); identity by default.
    max_nodes, max_depth : int
        At most this many nodes and levels are drawn (the first levels that fit); the rest
        are summarised (a "+n" under each cut node, the nodes per depth in a second panel).
    max_labels : int
        Above this many labelled nodes, only the incumbent's path is labelled.

    Returns
    -------
    matplotlib.figure.Figure

    Notes
    -----
    Labels are placed in order of importance (the incumbent's path, its bound changes, then
    the other branched nodes from the root down); one that would cover a label already placed
    is tried at its other places and otherwise left out, and the figure says how many were.
    A node whose LP point was integral but which a solution pool split further, to find the
    optimum's ties, is drawn as an integer point ringed; the search below it (the tie search)
    has dashed edges.
    """
    figure_class = _figure_class()
    name = label if label is not None else (lambda s: s)
    if not record.nodes:
        raise ValueError("the tree record holds no node")
    view = _TreeView.of(record, max_nodes, max_depth)
    width, height = _figure_size(view)
    labels_cut = sum(1 for k in view.shown if record.nodes[k].status == "branched") > max_labels
    fig, ax, title_text = _figure(figure_class, view, width, height, title, labels_cut)
    _draw_edges(ax, view)
    _draw_nodes(ax, view)
    _finish_axes(ax, view, title_text)
    left_out = _place_labels(_LabelPlacer(fig, ax), view, name, labels_cut)
    notes = _notes(record, view.shown, view.cut_depth, view.hidden_below, labels_cut, left_out)
    if notes:
        text = "\n".join(_wrap(note, width - 0.3, FONT["note"]) for note in notes)
        fig.text(0.1 / width, 0.08 / height, text, fontsize=FONT["note"], va="bottom",
                 ha="left", color="#444444")
    return fig


@dataclass
class _TreeView:
    """The part of a tree that is drawn, where each node stands, and the nodes marked."""

    record: TreeRecord
    children: dict[int, list[int]]
    shown: set[int]
    cut_depth: int | None  # the deepest level drawn, None when every node is
    hidden_below: dict[int, int]  # drawn node -> its undrawn descendants
    x: dict[int, float]
    path_ids: set[int]  # the incumbent's path, as far as it is drawn
    tie_search: set[int]  # drawn nodes below an integer point split further for ties

    @classmethod
    def of(cls, record: TreeRecord, max_nodes: int, max_depth: int) -> _TreeView:
        """The view of ``record`` within ``max_nodes`` nodes and ``max_depth`` levels."""
        children = record.children()
        shown, cut_depth = _shown_nodes(record, max_nodes, max_depth)
        split_for_ties = {k for k in shown if _kind(record.nodes[k]) == "integer-split"}
        return cls(record, children, shown, cut_depth, _hidden_counts(children, shown),
                   _positions(children, shown), set(record.incumbent_path()) & shown,
                   _descendants(children, split_for_ties) & shown)

    @property
    def depth_max(self) -> int:
        """The deepest level drawn."""
        return max(self.record.nodes[k].depth for k in self.shown)

    def xy(self, k: int) -> tuple[float, int]:
        """Where node ``k`` is drawn: its x, and minus its depth."""
        return self.x[k], -self.record.nodes[k].depth


def _figure_size(view: _TreeView) -> tuple[float, float]:
    """Width and height [in] of the figure: by the leaves and levels drawn, at most a slide."""
    shown, children = view.shown, view.children
    leaves = sum(1 for k in shown if not any(c in shown for c in children.get(k, [])))
    width = min(max(8.0, 0.2 * leaves + 1.2 + _LEGEND_IN), SLIDE_WIDTH_IN)
    height = min(max(4.5, 0.5 * view.depth_max + 2.6)
                 + (2.0 if view.cut_depth is not None else 0.0), SLIDE_HEIGHT_IN)
    return width, height


def _figure(figure_class: Any, view: _TreeView, width: float, height: float,
            title: str | None, labels_cut: bool) -> tuple[Any, Any, str]:
    """The figure with room for the title, the legend and the notes; its tree axes (and the
    depth panel of a cut tree); the title's text."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    record, cut_depth = view.record, view.cut_depth
    fig = figure_class(figsize=(width, height), dpi=DPI)
    FigureCanvasAgg(fig)  # text extents are measured while the labels are placed
    title_text = _wrap(_title(record, title), width - 0.9, FONT["title"])
    title_lines = title_text.count("\n") + 1
    # The notes' room is set before any label is placed (moving the axes afterwards would
    # move the labels): the notes known now and one line for "labels left out".
    known = _notes(record, view.shown, cut_depth, view.hidden_below, labels_cut)
    note_lines = sum(_wrap(n, width - 0.3, FONT["note"]).count("\n") + 1 for n in known) + 1
    fig.subplots_adjust(left=0.75 / width, right=1.0 - _LEGEND_IN / width,
                        top=1.0 - (0.25 + 0.2 * title_lines) / height,
                        bottom=((0.6 if cut_depth is not None else 0.3) + 0.17 * note_lines)
                        / height, hspace=0.45)
    if cut_depth is None:
        ax = fig.add_subplot(1, 1, 1)
    else:
        grid = fig.add_gridspec(2, 1, height_ratios=(3, 1))
        ax = fig.add_subplot(grid[0])
        _depth_panel(fig.add_subplot(grid[1]), record, cut_depth)
    return fig, ax, title_text


def _draw_edges(ax: Any, view: _TreeView) -> None:
    """The edges: thin grey, thick on the incumbent's path, dashed in a tie search."""
    from matplotlib.collections import LineCollection as line_collection

    record, shown = view.record, view.shown
    edges: dict[str, list] = {"tree": [], "path": [], "ties": []}
    for k in shown:
        n = record.nodes[k]
        if n.parent in shown:
            kind = ("path" if k in view.path_ids and n.parent in view.path_ids
                    else "ties" if k in view.tie_search else "tree")
            edges[kind].append([view.xy(n.parent), view.xy(k)])
    look = {"tree": ("#b0b0b0", 0.8, "solid"), "path": (PATH_COLOUR, 2.8, "solid"),
            "ties": (TIE_COLOUR, 1.2, (0, (3, 2)))}
    for kind, segments in edges.items():
        if segments:
            colour, lw, style = look[kind]
            ax.add_collection(line_collection(segments, colors=colour, linewidths=lw,
                                              linestyles=style, zorder=1 + (kind == "path")))


def _draw_nodes(ax: Any, view: _TreeView) -> None:
    """A marker per node by how it ended (the legend counts the whole tree), and a ring
    around each node of the incumbent's path."""
    record, shown = view.record, view.shown
    size = 80 if len(shown) <= 120 else 36 if len(shown) <= 600 else 14
    styles = {**STYLE, "integer-split": ("D", "#2ca02c",
                                         "integer point, split further for ties")}
    for status, (marker, colour, text) in styles.items():
        ids = [k for k in shown if _kind(record.nodes[k]) == status]
        count = sum(1 for n in record.nodes.values() if _kind(n) == status)
        if not count:
            continue
        ring = status == "integer-split"
        ax.scatter([view.x[k] for k in ids], [-record.nodes[k].depth for k in ids], s=size,
                   marker=marker, c=colour, edgecolors="black" if ring else "#333333",
                   linewidths=1.8 if ring else 0.6, zorder=3, label=f"{text} ({count})")
    if view.path_ids:
        ids = [k for k in shown if k in view.path_ids]
        ax.scatter([view.x[k] for k in ids], [-record.nodes[k].depth for k in ids],
                   s=size * 2.4, facecolors="none", edgecolors=PATH_COLOUR, linewidths=1.8,
                   zorder=4, label="incumbent's path (bound changes on its edges)")


def _finish_axes(ax: Any, view: _TreeView, title_text: str) -> None:
    """The depth axis, the limits, the legend beside the tree and the title."""
    from matplotlib.lines import Line2D

    handles, texts = ax.get_legend_handles_labels()
    if view.tie_search:
        handles.append(Line2D([], [], color=TIE_COLOUR, lw=1.2, linestyle=(0, (3, 2))))
        texts.append(f"tie search below such points ({len(view.tie_search)} shown)")
    depth_max = view.depth_max
    ax.set_yticks([-d for d in range(depth_max + 1)])
    ax.set_yticklabels([str(d) for d in range(depth_max + 1)], fontsize=FONT["axis"])
    ax.set_ylabel("depth", fontsize=FONT["axis"])
    ax.set_xticks([])
    for side in ("top", "right", "bottom"):
        ax.spines[side].set_visible(False)
    ax.set_ylim(-depth_max - 0.75, 0.95)
    x = view.x
    span = max(x.values()) - min(x.values())
    ax.set_xlim(min(x.values()) - 0.6 - 0.03 * span, max(x.values()) + 0.6 + 0.03 * span)
    ax.legend(handles, [_wrap(t, _LEGEND_IN - 0.5, FONT["legend"]) for t in texts],
              loc="upper left", bbox_to_anchor=(1.0, 1.0), fontsize=FONT["legend"],
              frameon=False)
    ax.set_title(title_text, fontsize=FONT["title"], loc="left")


def _place_labels(placer: _LabelPlacer, view: _TreeView, name: Callable[[str], str],
                  labels_cut: bool) -> int:
    """Label the nodes, most important first, each only where it covers no label placed
    before: the incumbent's path, its bound changes, the other nodes, the "+n" of cut
    subtrees. Return how many labels were left out."""
    record, shown, path_ids = view.record, view.shown, view.path_ids
    labelled = [k for k in shown if record.nodes[k].status == "branched"
                or k == record.incumbent_node]
    if labels_cut:
        labelled = [k for k in labelled if k in path_ids] or [min(shown)]
    labelled.sort(key=lambda k: (k not in path_ids, record.nodes[k].depth, view.x[k]))
    on_path = [k for k in labelled if k in path_ids]
    off_path = [k for k in labelled if k not in path_ids]
    node_offsets = [((0, 8), "center", "bottom"), ((0, -10), "center", "top"),
                    ((9, 4), "left", "bottom"), ((-9, 4), "right", "bottom")]
    for k in on_path:
        placer.place(_node_text(record.nodes[k], name, k == record.incumbent_node),
                     view.xy(k), node_offsets, FONT["node"])
    for k in sorted(path_ids, key=lambda k: record.nodes[k].depth):
        n = record.nodes[k]
        if n.parent in path_ids and n.change:
            mid = (0.5 * (view.x[k] + view.x[n.parent]), -n.depth + 0.5)
            placer.place(_short(name(n.change)), mid,
                         [((6, 0), "left", "center"), ((-6, 0), "right", "center"),
                          ((0, 6), "center", "bottom")], FONT["edge"], colour=PATH_COLOUR)
    for k in off_path:
        placer.place(_node_text(record.nodes[k], name, k == record.incumbent_node),
                     view.xy(k), node_offsets, FONT["node"])
    for k, count in view.hidden_below.items():
        placer.place(f"+{count}", view.xy(k), [((0, -9), "center", "top")], FONT["edge"],
                     colour="#555555")
    return placer.left_out


class _LabelPlacer:
    """Puts annotations where they cover none placed before (and stay inside the axes)."""

    def __init__(self, fig: Any, ax: Any):
        self.fig, self.ax = fig, ax
        self.renderer = fig.canvas.get_renderer()
        self.boxes: list[Any] = []
        self.left_out = 0

    def place(self, text: str, xy: tuple[float, float],
              offsets: Sequence[tuple[tuple[float, float], str, str]], size: float,
              colour: str = "black") -> bool:
        inside = self.ax.get_window_extent(self.renderer).expanded(1.0, 1.0)
        for offset, ha, va in offsets:
            a = self.ax.annotate(text, xy, xytext=offset, textcoords="offset points", ha=ha,
                                 va=va, fontsize=size, color=colour, zorder=5,
                                 bbox={"boxstyle": "round,pad=0.12", "fc": "white",
                                       "ec": "none", "alpha": 0.8})
            box = a.get_window_extent(self.renderer)
            fits = (box.x0 >= inside.x0 and box.x1 <= inside.x1 and box.y0 >= inside.y0
                    and box.y1 <= inside.y1 + 2)
            if fits and not any(box.overlaps(b) for b in self.boxes):
                self.boxes.append(box)
                return True
            a.remove()
        self.left_out += 1
        return False


def _wrap(text: str, width_in: float, size: float) -> str:
    """``text`` broken into lines of at most ``width_in`` inches at ``size`` points (an average
    character of the default font is about 0.6 of its size)."""
    import textwrap

    chars = max(20, int(width_in * 72.0 / (0.6 * size)))
    return "\n".join(textwrap.fill(line, chars) for line in text.split("\n"))


def _descendants(children: dict[int, list[int]], tops: set[int]) -> set[int]:
    out: set[int] = set()
    stack = [c for k in tops for c in children.get(k, [])]
    while stack:
        c = stack.pop()
        out.add(c)
        stack.extend(children.get(c, []))
    return out


def _figure_class() -> Any:
    require_matplotlib()
    from matplotlib.figure import Figure

    return Figure


def _kind(n: Any) -> str:
    if n.status == "branched" and n.integral:
        return "integer-split"
    return "pruned-early" if n.status == "pruned" and not n.lp else n.status


def _short(text: str, limit: int = 18) -> str:
    text = text.split(" (")[0]  # a member choice's "(row label)"
    return text if len(text) <= limit else text[: limit - 1] + "…"


def _node_text(n: Any, name: Callable[[str], str], incumbent: bool = False) -> str:
    bound = "-" if n.bound is None else f"{n.bound:.6g}"
    if n.status == "branched" and n.integral and incumbent:
        value = "-" if n.objective is None else f"{n.objective:.6g}"
        what = _short(name(n.branch_group or n.branched_on or "?"))
        return f"integer {value}\nthen split on {what}"
    if n.status == "branched":
        what = n.branch_group if n.branch_group else n.branched_on
        return f"{_short(name(what or '?'))}\n{bound}"
    value = "-" if n.objective is None else f"{n.objective:.6g}"
    return f"integer\n{value}"


def _title(record: TreeRecord, title: str | None) -> str:
    counts = record.counts()
    parts = ", ".join(f"{v} {k}" for k, v in counts.items() if v)
    head = f"{title}\n" if title else ""
    inc = ""
    if record.incumbent_node is not None and record.incumbent_objective is not None:
        inc = (f"; incumbent {record.incumbent_objective:.8g} found at node "
               f"{record.incumbent_node} ({record.incumbent_source})")
    return (f"{head}{record.status}: {len(record)} nodes ({parts}), {record.processed} "
            f"processed{inc}")


def _shown_nodes(record: TreeRecord, max_nodes: int,
                 max_depth: int) -> tuple[set[int], int | None]:
    """The nodes drawn: every level while the total fits in ``max_nodes`` and the depth in
    ``max_depth`` (at least the root); the depth of the cut, or None when all are drawn."""
    per_depth: dict[int, int] = {}
    for n in record.nodes.values():
        per_depth[n.depth] = per_depth.get(n.depth, 0) + 1
    if len(record) <= max_nodes and max(per_depth) <= max_depth:
        return set(record.nodes), None
    total, cut = 0, 0
    for d in sorted(per_depth):
        if d > 0 and (total + per_depth[d] > max_nodes or d > max_depth):
            break
        total += per_depth[d]
        cut = d
    return {k for k, n in record.nodes.items() if n.depth <= cut}, cut


def _depth_panel(ax: Any, record: TreeRecord, cut_depth: int) -> None:
    """Nodes per depth, stacked by status: the whole tree, drawn or not."""
    deepest = max(n.depth for n in record.nodes.values())
    depths = list(range(deepest + 1))
    bottom = [0] * len(depths)
    for status, (_, colour, text) in STYLE.items():
        counts = [0] * len(depths)
        for n in record.nodes.values():
            if _kind(n) == status:
                counts[n.depth] += 1
        if not any(counts):
            continue
        ax.bar(depths, counts, bottom=bottom, width=1.0, color=colour, edgecolor="#555555",
               linewidth=0.2, label=text)
        bottom = [b + c for b, c in zip(bottom, counts, strict=True)]
    ax.axvline(cut_depth + 0.5, color="#444444", linestyle=":", linewidth=1.0)
    ax.annotate(f"drawn above: depth 0–{cut_depth}", (cut_depth + 0.5, max(bottom)),
                xytext=(4, -2), textcoords="offset points", fontsize=FONT["edge"], va="top")
    ax.set_xlim(-0.5, deepest + 0.5)
    ax.set_xlabel("depth", fontsize=FONT["axis"])
    ax.set_ylabel("nodes", fontsize=FONT["axis"])
    ax.tick_params(labelsize=FONT["edge"])
    ax.set_title(f"every node of the tree ({len(record)}), per depth and status",
                 fontsize=FONT["axis"], loc="left")


def _hidden_counts(children: dict[int, list[int]], shown: set[int]) -> dict[int, int]:
    """For each drawn node with undrawn descendants: how many."""
    out: dict[int, int] = {}
    for k in shown:
        hidden = [c for c in children.get(k, []) if c not in shown]
        if not hidden:
            continue
        total, stack = 0, list(hidden)
        while stack:
            c = stack.pop()
            total += 1
            stack.extend(children.get(c, []))
        out[k] = total
    return out


def _positions(children: dict[int, list[int]], shown: set[int]) -> dict[int, float]:
    """x of each drawn node: leaves in order 0, 1, 2 ..., a parent over its children."""
    x: dict[int, float] = {}
    next_leaf = 0.0
    root = min(shown)
    # Iterative post-order (trees of thousands of levels would overflow recursion).
    stack: list[tuple[int, bool]] = [(root, False)]
    while stack:
        k, done = stack.pop()
        kids = [c for c in children.get(k, []) if c in shown]
        if not kids:
            x[k] = next_leaf
            next_leaf += 1.0
        elif done:
            x[k] = 0.5 * (x[kids[0]] + x[kids[-1]])
        else:
            stack.append((k, True))
            stack.extend((c, False) for c in reversed(kids))
    return x


def _notes(record: TreeRecord, shown: set[int], cut_depth: int | None,
           hidden_below: dict[int, int], labels_cut: bool, labels_left_out: int = 0) -> list[str]:
    notes = []
    if cut_depth is not None:
        left_out = len(record) - len(shown)
        deepest = max(n.depth for n in record.nodes.values())
        notes.append(f"Left out: {left_out} of {len(record)} nodes below depth {cut_depth} "
                     f"(the tree reaches depth {deepest}); '+n' under a node counts its "
                     "undrawn descendants; the lower panel counts every node.")
        inc = record.incumbent_node
        if inc is not None and inc not in shown:
            notes.append(f"The incumbent's node {inc} is at depth {record.nodes[inc].depth}: "
                         f"its path is highlighted down to depth {cut_depth}.")
    if labels_cut:
        notes.append("Labels (branching column, bound) only on the incumbent's path: too many "
                     "nodes to label all.")
    if labels_left_out:
        many = labels_left_out > 1
        notes.append(f"{labels_left_out} label{'s' if many else ''} left out where "
                     f"{'they' if many else 'it'} would cover another.")
    return notes
