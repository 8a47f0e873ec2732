"""How a :class:`~milp.model.Model` keeps its rows: numbers in blocks, words on demand.

A model of the paper's size has some 7,000 rows, 6,000 of them written by a
handful of rule calls (a piecewise-linear approximation writes 6 rows per
region). Kept one Python object per row, each with its label, provenance
string and metadata dict, the rows cost far more to write than to solve
with. So the store keeps two things apart:

- **The numbers**, in chunks: rows written one at a time go into plain
  lists (cheap to append to), and a rule that writes thousands of rows at
  once hands over numpy arrays in CSR form (row pointer, column indices,
  values, lower and upper bounds). :meth:`RowStore.csr` concatenates them.
- **The words**, in chunks too: either one label, provenance and meta per
  row (rows written by :meth:`~milp.model.Model.add_row`), or *rule items*.
  A rule item is one application of a rule: its label L, its rule name, its
  row count n, a provenance head and a meta dict. Row k of n of the item is
  labeled ``f"{L}.r{k}"``, its provenance is ``"<head>; <rule>, row k of n"``
  and its meta ``{"rule": rule, "row": "k of n", **meta}``. These strings
  are made when a row is read (``explain``, an audit, an MPS export), not
  when it is written; a provenance head or meta may even be given as a
  function of the item's position, so that nothing at all is formatted
  until somebody asks. The first read of every row keeps what it spelled
  out, so a model read twice (an audit after an export) pays once.

Labels stay unique across both kinds: the store indexes plain labels and
item labels, and a plain label of the form ``L.rK`` is checked against item
L (see :meth:`RowStore.lookup`).
"""

from __future__ import annotations

import bisect
import re
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field
from itertools import accumulate, chain
from typing import Any

import numpy as np

#: Row k of a rule item labeled L is "L.rk" (k without leading zeros).
_ITEM_ROW = re.compile(r"(.*)\.r([1-9][0-9]*)")

Text = Sequence[str] | Callable[[int], str]
Metas = Sequence[dict[str, Any]] | Callable[[int], dict[str, Any]]


def split_item_row(label: str) -> tuple[str, int] | None:
    """``"L.rk"`` → ``("L", k)``; None for a label not of that form."""
    hit = _ITEM_ROW.fullmatch(label)
    return (hit.group(1), int(hit.group(2))) if hit else None


# -- the numbers --------------------------------------------------------------


@dataclass
class _ListRows:
    """Rows as plain lists: the open chunk that single rows are appended to."""

    cols: list[list[int]] = field(default_factory=list)
    vals: list[list[float]] = field(default_factory=list)
    lower: list[float] = field(default_factory=list)
    upper: list[float] = field(default_factory=list)

    def __len__(self) -> int:
        return len(self.lower)

    def row(self, r: int) -> tuple[list[int], list[float], float, float]:
        return self.cols[r], self.vals[r], self.lower[r], self.upper[r]

    def all_rows(self) -> Iterator[tuple[list[int], list[float], float, float]]:
        return zip(self.cols, self.vals, self.lower, self.upper, strict=True)

    def arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        k = len(self.lower)
        lengths = np.fromiter(map(len, self.cols), dtype=np.int64, count=k)
        nnz = int(lengths.sum())
        indices = np.fromiter(chain.from_iterable(self.cols), dtype=np.int64, count=nnz)
        data = np.fromiter(chain.from_iterable(self.vals), dtype=float, count=nnz)
        return (lengths, indices, data, np.array(self.lower, dtype=float),
                np.array(self.upper, dtype=float))


@dataclass
class _ArrayRows:
    """Rows as CSR arrays: ``indptr`` (k + 1 entries, from 0), indices, data, bounds."""

    indptr: np.ndarray
    indices: np.ndarray
    data: np.ndarray
    lower: np.ndarray
    upper: np.ndarray

    def __len__(self) -> int:
        return len(self.lower)

    def row(self, r: int) -> tuple[list[int], list[float], float, float]:
        a, b = int(self.indptr[r]), int(self.indptr[r + 1])
        return (self.indices[a:b].tolist(), self.data[a:b].tolist(), float(self.lower[r]),
                float(self.upper[r]))

    def arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        # Copies: a caller may reorder them in place (scipy's sum_duplicates sorts a row's
        # entries, and with int64 indices it would sort the data but not the stored indices).
        return (np.diff(self.indptr), self.indices.copy(), self.data.copy(), self.lower.copy(),
                self.upper.copy())

    def all_rows(self) -> Iterator[tuple[list[int], list[float], float, float]]:
        ptr, cols, vals = self.indptr.tolist(), self.indices.tolist(), self.data.tolist()
        for r, (lo, hi) in enumerate(zip(self.lower.tolist(), self.upper.tolist(),
                                         strict=True)):
            a, b = ptr[r], ptr[r + 1]
            yield cols[a:b], vals[a:b], lo, hi


# -- the words ------------------------------------------------------------------


@dataclass
class _Explicit:
    """One label, provenance and meta per row."""

    labels: list[str] = field(default_factory=list)
    provenances: list[str] = field(default_factory=list)
    metas: list[dict[str, Any]] = field(default_factory=list)
    # a rule's rows may share one meta dict; each row's own "row" entry ("2 of 4")
    positions: list[str | None] = field(default_factory=list)

    def __len__(self) -> int:
        return len(self.labels)

    def label(self, r: int) -> str:
        return self.labels[r]

    def words(self, own_meta: bool = True) -> Iterator[tuple[str, str, dict[str, Any]]]:
        """(label, provenance, meta) of every row, in order (``own_meta``: see _Items)."""
        if not own_meta:
            return zip(self.labels, self.provenances, self.metas, strict=True)
        return ((label, provenance, self.meta(r)) for r, (label, provenance)
                in enumerate(zip(self.labels, self.provenances, strict=True)))

    def provenance(self, r: int) -> str:
        return self.provenances[r]

    def meta(self, r: int) -> dict[str, Any]:
        meta, position = self.metas[r], self.positions[r]
        if position is None:
            return meta
        own = meta.copy()
        own["row"] = position
        return own


@dataclass
class _Items:
    """Rule items: item i wrote ``counts[i]`` rows, named from its label, rule and head."""

    rules: list[str]
    labels: list[str]
    counts: list[int]
    provenances: Text
    metas: Metas
    rows: int
    _firsts: list[int] | None = None
    # every row's (labels, provenances, metas), spelled out by the first full read and kept:
    # a model that is read once (an MPS export, an audit) is often read again
    _spelled: tuple[list[str], list[str], list[dict[str, Any]]] | None = None

    def __len__(self) -> int:
        return self.rows

    def extendable(self) -> bool:
        return not (callable(self.provenances) or callable(self.metas))

    def extend(self, rules: Sequence[str], labels: Sequence[str], counts: Sequence[int],
               provenances: Sequence[str], metas: Sequence[dict[str, Any]]) -> int:
        """Append items; returns the number of rows they add."""
        self.rules += rules
        self.labels += labels
        self.counts += counts
        self.provenances += provenances  # type: ignore[operator]
        self.metas += metas  # type: ignore[operator]
        added = counts[0] if len(counts) == 1 else sum(counts)
        self.rows += added
        self._firsts = self._spelled = None
        return added

    def where(self, r: int) -> tuple[int, int]:
        """(item, position k ≥ 1) of the chunk's row r."""
        if self._firsts is None:
            firsts, at = [], 0
            for n in self.counts:
                firsts.append(at)
                at += n
            self._firsts = firsts
        item = bisect.bisect_right(self._firsts, r) - 1
        return item, r - self._firsts[item] + 1

    def head(self, item: int) -> str:
        p = self.provenances
        return p(item) if callable(p) else p[item]

    def item_meta(self, item: int) -> dict[str, Any]:
        m = self.metas
        return m(item) if callable(m) else m[item]

    def label(self, r: int) -> str:
        if self._spelled is not None:
            return self._spelled[0][r]
        item, k = self.where(r)
        return f"{self.labels[item]}.r{k}"

    def provenance(self, r: int) -> str:
        if self._spelled is not None:
            return self._spelled[1][r]
        item, k = self.where(r)
        head, rule, n = self.head(item), self.rules[item], self.counts[item]
        return f"{head}; {rule}, row {k} of {n}" if head else f"{rule}, row {k} of {n}"

    def meta(self, r: int) -> dict[str, Any]:
        if self._spelled is not None:
            return dict(self._spelled[2][r])
        item, k = self.where(r)
        return {"rule": self.rules[item], "row": f"{k} of {self.counts[item]}",
                **self.item_meta(item)}

    def words(self, own_meta: bool = True) -> Iterator[tuple[str, str, dict[str, Any]]]:
        """(label, provenance, meta) of every row, in order.

        The first full read spells every row out and keeps the result. With
        ``own_meta=False`` the metas are the kept dicts themselves, not copies (for a
        reader that only looks).
        """
        if self._spelled is None:
            labels, provenances, metas = [], [], []
            for label, provenance, meta in self._spell():
                labels.append(label)
                provenances.append(provenance)
                metas.append(meta)
            self._spelled = labels, provenances, metas
        labels, provenances, metas = self._spelled
        if not own_meta:
            return zip(labels, provenances, metas, strict=True)
        return zip(labels, provenances, map(dict, metas), strict=True)

    def _spell(self) -> Iterator[tuple[str, str, dict[str, Any]]]:
        """Every row's words made from its item's, each item's head and meta asked once."""
        positions: dict[int, list[str]] = {}
        for item, (label, rule, n) in enumerate(zip(self.labels, self.rules, self.counts,
                                                    strict=True)):
            head, meta = self.head(item), self.item_meta(item)
            prefix = f"{head}; {rule}, row " if head else f"{rule}, row "
            where = positions.get(n)
            if where is None:
                where = positions[n] = [f"{k} of {n}" for k in range(1, n + 1)]
            for k, position in enumerate(where, start=1):
                own = {"rule": rule, "row": position}
                own.update(meta)
                yield f"{label}.r{k}", prefix + position, own

    def all_labels(self) -> list[str]:
        if self._spelled is not None:
            return self._spelled[0]
        return [f"{label}.r{k}" for label, n in zip(self.labels, self.counts, strict=True)
                for k in range(1, n + 1)]


# -- the store --------------------------------------------------------------------


class RowStore:
    """The rows of one model (see the module docstring); validation is the model's job."""

    def __init__(self) -> None:
        self.count = 0
        self._numeric: list[_ListRows | _ArrayRows] = []
        self._numeric_starts: list[int] = []
        self._words: list[_Explicit | _Items] = []
        self._words_starts: list[int] = []
        self._plain: dict[str, int] = {}
        self._items: dict[str, tuple[int, int]] = {}  # item label → (first row, count)
        self._plain_items: set[str] = set()  # L of every plain label "L.rk"
        self._labels: list[str] | None = None

    # -- labels ------------------------------------------------------------------

    def lookup(self, label: str) -> int | None:
        """The index of the row labeled ``label``, or None."""
        i = self._plain.get(label)
        if i is not None:
            return i
        parts = split_item_row(label)
        if parts is None:
            return None
        first_count = self._items.get(parts[0])
        if first_count is None or parts[1] > first_count[1]:
            return None
        return first_count[0] + parts[1] - 1

    def plain_clash(self, labels: Sequence[str]) -> str | None:
        """The first of these labels already taken, or repeated among them, else None."""
        plain, items = self._plain, self._items
        if not (plain.keys() & labels) and len(set(labels)) == len(labels) and not any(
                (p := split_item_row(label)) is not None and p[0] in items
                and p[1] <= items[p[0]][1] for label in labels):
            return None
        seen: set[str] = set()
        for label in labels:
            if label in seen or self.lookup(label) is not None:
                return label
            seen.add(label)
        return None

    def item_clash(self, labels: Sequence[str], counts: Sequence[int]) -> str | None:
        """The first row label these rule items would write that exists (or repeats)."""
        items, plain_items = self._items, self._plain_items
        if len(labels) == 1:
            if labels[0] not in items and labels[0] not in plain_items:
                return None
        elif (len(set(labels)) == len(labels) and not (items.keys() & labels)
                and (not plain_items or plain_items.isdisjoint(labels))):
            return None
        seen: set[str] = set()
        for label, n in zip(labels, counts, strict=True):
            for k in range(1, n + 1):
                row = f"{label}.r{k}"
                if row in seen or self.lookup(row) is not None:
                    return row
                seen.add(row)
        return None

    def labels(self) -> list[str]:
        """Every row label in index order (made once, until rows are added)."""
        if self._labels is None:
            self._labels = [label for w in self._words for label in
                            (w.labels if isinstance(w, _Explicit) else w.all_labels())]
        return self._labels

    # -- writing ---------------------------------------------------------------------

    def _put_numbers(self, rows: tuple[Any, ...]) -> None:
        if len(rows) == 4:
            lists = self._numeric[-1] if self._numeric else None
            if type(lists) is not _ListRows:
                lists = _ListRows()
                self._numeric.append(lists)
                self._numeric_starts.append(self.count)
            cols, vals, lower, upper = rows
            lists.cols += cols
            lists.vals += vals
            lists.lower += lower
            lists.upper += upper
        else:
            self._numeric.append(_ArrayRows(*rows))
            self._numeric_starts.append(self.count)

    def add_explicit(
        self,
        rows: tuple[list[list[int]], list[list[float]], list[float], list[float]],
        labels: Sequence[str],
        provenances: Sequence[str],
        metas: Sequence[dict[str, Any]],
        positions: Sequence[str | None],
    ) -> int:
        """Rows with their own labels (checked by the caller); returns the first index."""
        first = self.count
        self._put_numbers(rows)
        if not self._words or not isinstance(self._words[-1], _Explicit):
            self._words.append(_Explicit())
            self._words_starts.append(first)
        words: _Explicit = self._words[-1]  # type: ignore[assignment]
        words.labels += labels
        words.provenances += provenances
        words.metas += metas
        words.positions += positions
        self._plain.update(zip(labels, range(first, first + len(labels)), strict=True))
        self._plain_items.update(p[0] for p in map(split_item_row, labels) if p is not None)
        self.count += len(labels)
        self._labels = None
        return first

    def add_one(self, cols: list[int], vals: list[float], lower: float, upper: float,
                label: str, provenance: str, meta: dict[str, Any]) -> int:
        """One row with its own label (checked by the caller); returns its index."""
        i = self.count
        lists = self._numeric[-1] if self._numeric else None
        if type(lists) is not _ListRows:
            lists = _ListRows()
            self._numeric.append(lists)
            self._numeric_starts.append(i)
        lists.cols.append(cols)
        lists.vals.append(vals)
        lists.lower.append(lower)
        lists.upper.append(upper)
        words = self._words[-1] if self._words else None
        if type(words) is not _Explicit:
            words = _Explicit()
            self._words.append(words)
            self._words_starts.append(i)
        words.labels.append(label)
        words.provenances.append(provenance)
        words.metas.append(meta)
        words.positions.append(None)
        self._plain[label] = i
        if ".r" in label and (parts := split_item_row(label)) is not None:
            self._plain_items.add(parts[0])
        self.count = i + 1
        self._labels = None
        return i

    def add_items(
        self,
        rows: tuple[Any, ...],
        rules: Sequence[str],
        labels: Sequence[str],
        counts: Sequence[int],
        provenances: Text,
        metas: Metas,
    ) -> int:
        """Rule items (checked by the caller); ``rows`` is 4 lists or 5 CSR arrays."""
        first = self.count
        self._put_numbers(rows)
        last = self._words[-1] if self._words else None
        if (type(last) is _Items and last.extendable() and not callable(provenances)
                and not callable(metas)):
            total = last.extend(rules, labels, counts, provenances, metas)  # type: ignore[arg-type]
        else:
            total = sum(counts)
            self._words.append(_Items(list(rules), list(labels), list(counts),
                                      provenances if callable(provenances) else list(provenances),
                                      metas if callable(metas) else list(metas), total))
            self._words_starts.append(first)
        items = self._items
        if len(labels) == 1:
            items[labels[0]] = (first, total)
        else:
            # accumulate gives one start more than there are items: the end of the last
            firsts = accumulate(counts, initial=first)
            items.update(zip(labels, zip(firsts, counts, strict=False), strict=True))
        self.count += total
        self._labels = None
        return first

    # -- reading -----------------------------------------------------------------------

    def _word_chunk(self, i: int) -> tuple[_Explicit | _Items, int]:
        c = bisect.bisect_right(self._words_starts, i) - 1
        return self._words[c], i - self._words_starts[c]

    def label(self, i: int) -> str:
        """Row i's label."""
        chunk, r = self._word_chunk(i)
        return chunk.label(r)

    def provenance(self, i: int) -> str:
        """Row i's provenance."""
        chunk, r = self._word_chunk(i)
        return chunk.provenance(r)

    def meta(self, i: int) -> dict[str, Any]:
        """Row i's meta (with its own ``"row"`` entry)."""
        chunk, r = self._word_chunk(i)
        return chunk.meta(r)

    def numbers(self, i: int) -> tuple[list[int], list[float], float, float]:
        """Row i's (columns, coefficients, lower, upper)."""
        c = bisect.bisect_right(self._numeric_starts, i) - 1
        return self._numeric[c].row(i - self._numeric_starts[c])

    def words(self, own_meta: bool = True) -> Iterator[tuple[str, str, dict[str, Any]]]:
        """(label, provenance, meta) of every row in index order, without searching.

        ``own_meta=False``: a row's meta may be the store's own dict, shared with other
        rows of its rule; read it, do not change it.
        """
        return chain.from_iterable(chunk.words(own_meta) for chunk in self._words)

    def records(self) -> Iterator[tuple[str, str, dict[str, Any], list[int], list[float],
                                        float, float]]:
        """(label, provenance, meta, columns, coefficients, lower, upper) of every row."""
        numbers = chain.from_iterable(chunk.all_rows() for chunk in self._numeric)
        for words, nums in zip(self.words(), numbers, strict=True):
            yield (*words, *nums)

    def csr(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Every row as (lengths, indices, data, lower, upper) arrays, in index order."""
        parts = [chunk.arrays() for chunk in self._numeric]
        if not parts:
            empty_i, empty_f = np.zeros(0, dtype=np.int64), np.zeros(0)
            return empty_i, empty_i, empty_f, empty_f, empty_f
        if len(parts) == 1:
            return parts[0]
        return tuple(np.concatenate(p) for p in zip(*parts, strict=True))  # type: ignore[return-value]
