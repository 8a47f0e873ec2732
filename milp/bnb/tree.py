"""Nodes of the search tree and the queue of open nodes."""

from __future__ import annotations

import heapq
import itertools
from dataclasses import dataclass, field
from typing import Any

import numpy as np


@dataclass(eq=False)
class Node:
    """An open or processed node: its place in the tree and its own bound changes.

    A node stores only the bound changes its branching added (``chg_*``),
    plus a reference to its parent; :meth:`bounds` replays the chain from the
    root. Branching only ever tightens, so replaying with max/min is exact.

    Attributes
    ----------
    id, parent_id, depth : int
        Tree position (the root is 0 with parent −1).
    bound : float
        A valid lower bound on the node (internal minimisation sense): the
        parent's relaxation bound until the node's own relaxation is solved.
    change : str
        The bound change that created the node from its parent (``x3<=2``).
    warm : object
        The parent's LP basis, for a warm start.
    pc : tuple or None
        ``(column, direction, distance, parent value)`` if created by branching
        on a single column (for pseudo-cost updates).
    prop_start : (ndarray, ndarray) or None
        The parent's propagated box (continuous columns included), where this
        node's propagation starts; dropped once the node is processed.
    base : (ndarray, ndarray) or None
        The parent's own bounds as it ended (every change on the path, its own
        included): with it, :meth:`bounds` applies this node's changes to it instead of
        replaying the whole path. Shared by siblings; dropped once read.
    """

    id: int
    parent_id: int
    depth: int
    bound: float
    parent: Node | None = None
    chg_idx: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    chg_lower: np.ndarray = field(default_factory=lambda: np.zeros(0))
    chg_upper: np.ndarray = field(default_factory=lambda: np.zeros(0))
    change: str = ""
    warm: Any = None
    pc: tuple[int, int, float, float] | None = None
    prop_start: tuple[np.ndarray, np.ndarray] | None = None
    base: tuple[np.ndarray, np.ndarray] | None = None

    def bounds(
        self, root_lower: np.ndarray, root_upper: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """The node's column bounds: the root's, tightened by every change on the path.

        Fresh arrays, the caller's to change.
        """
        if self.base is not None:
            lower, upper = self.base[0].copy(), self.base[1].copy()
            self.base = None  # the parent's arrays live on only while a child needs them
            if self.chg_idx.size:
                np.maximum.at(lower, self.chg_idx, self.chg_lower)
                np.minimum.at(upper, self.chg_idx, self.chg_upper)
            return lower, upper
        idx, lo, hi = [], [], []
        node: Node | None = self
        while node is not None:
            if node.chg_idx.size:
                idx.append(node.chg_idx)
                lo.append(node.chg_lower)
                hi.append(node.chg_upper)
            node = node.parent
        lower = root_lower.copy()
        upper = root_upper.copy()
        if idx:
            all_idx = np.concatenate(idx)
            np.maximum.at(lower, all_idx, np.concatenate(lo))
            np.minimum.at(upper, all_idx, np.concatenate(hi))
        return lower, upper


class NodeQueue:
    """The open nodes, in the order the node-selection rule asks for.

    ``best-bound``: a heap on (bound, −depth, arrival). ``depth-first``: a stack
    (the last child pushed is processed first). ``hybrid``: a stack until
    :meth:`switch_to_best_bound` is called (at the first incumbent), a heap after.
    """

    def __init__(self, rule: str):
        self.rule = rule
        self._heap_mode = rule == "best-bound"
        self._stack: list[Node] = []
        self._heap: list[tuple[float, int, int, Node]] = []
        self._seq = itertools.count()

    def __len__(self) -> int:
        return len(self._heap) if self._heap_mode else len(self._stack)

    def push(self, node: Node) -> None:
        """Add an open node."""
        if self._heap_mode:
            heapq.heappush(self._heap, (node.bound, -node.depth, next(self._seq), node))
        else:
            self._stack.append(node)

    def push_children(self, children: list[Node]) -> None:
        """Add a node's children, given preferred first, so that the preferred pops first.

        A stack pops the last pushed first; a heap, among equal keys, the first pushed.
        """
        for child in children if self._heap_mode else reversed(children):
            self.push(child)

    def pop(self) -> Node:
        """Remove and return the next node to process."""
        if self._heap_mode:
            return heapq.heappop(self._heap)[3]
        return self._stack.pop()

    def switch_to_best_bound(self) -> None:
        """From now on, best-bound (the ``hybrid`` rule's second phase)."""
        if self.rule != "hybrid" or self._heap_mode:
            return
        self._heap_mode = True
        for node in self._stack:
            self._heap.append((node.bound, -node.depth, next(self._seq), node))
        heapq.heapify(self._heap)
        self._stack = []

    def min_bound(self) -> float:
        """The smallest bound among open nodes (``inf`` when empty)."""
        if self._heap_mode:
            return self._heap[0][0] if self._heap else float("inf")
        return min((n.bound for n in self._stack), default=float("inf"))

    def nodes(self) -> list[Node]:
        """A snapshot of the open nodes (in no particular order)."""
        if self._heap_mode:
            return [t[3] for t in self._heap]
        return list(self._stack)
