"""The rule tables' two writers against one: the build under each choice of writer, in one process.

A rule's applications are written by one of two writers of its table
(`milp.rules.table.Table.rows_of`): up to `Table.SMALL_BATCH` of them one by one as lists, by
the function the table generates (`Table.rows_for`), more as arrays (`Table.block`). This
script builds the same models under three choices, in turn within each repetition (the order
rotated, so that a change of the machine's load hits all of them alike), medians:

- "two writers": the choice as shipped;
- "arrays only": every application through `Table.block` (`rows_for` too, as a batch of one),
  so that the generated writer could go;
- "generated only": every batch through the generated writer (`Table.block` still writes
  what the approximations and tangents ask of it directly).

The N_a = 8 paper model (flight time, paper layout) is timed beside HiGHS's `readModel` of its
MPS file, as in `paper_models.py --build-only`, and the other models against "two writers".
Each choice's rows are checked to be those of the shipped one (every row's label, bounds,
coefficients in order, provenance and meta).

    python benchmarks/table_writers.py [--repeat 21] [--scale-repeat 5] [--no-scale]
"""

from __future__ import annotations

import argparse
import hashlib
import statistics
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from types import SimpleNamespace
from typing import Any

from tabulate import tabulate

from milp.mps import write_mps
from milp.rules import table
from multicopter.assumptions import paper_assumptions
from multicopter.catalog import paper_catalog
from multicopter.formulation import Spec, build
from multicopter.synthetic import synthetic_catalog

Table = table.Table
_SHIPPED = (Table.SMALL_BATCH, Table.rows_for)


def _rows_for_by_block(self: Table, columns: Any, affine: Any, constants: Any) -> list[Any]:
    """``Table.rows_for`` written by ``Table.block``, as a batch of one application."""
    app = SimpleNamespace(columns=columns, affine=affine, constants=constants)
    block = self.block(table._items([app]))
    indptr, cols, vals = block.indptr.tolist(), block.indices.tolist(), block.data.tolist()
    lower, upper = block.lower.tolist(), block.upper.tolist()
    return [(cols[a:b], vals[a:b], lower[r], upper[r])
            for r, (a, b) in enumerate(zip(indptr, indptr[1:], strict=False))]


CHOICES: dict[str, tuple[int, Callable[..., Any]]] = {
    "two writers": _SHIPPED,
    "arrays only": (-1, _rows_for_by_block),
    "generated only": (10**9, _SHIPPED[1]),
}


def use(choice: str) -> None:
    """Make every table write as ``choice`` says."""
    Table.SMALL_BATCH, Table.rows_for = CHOICES[choice]  # type: ignore[method-assign]


def digest(model: Any) -> str:
    """Every row (label, bounds, coefficients in their order, provenance, meta), hashed."""
    h = hashlib.sha256()
    for r in model.rows():
        h.update(repr((r.label, r.lower, r.upper, list(r.coefficients.items()), r.provenance,
                       sorted(r.meta.items()))).encode())
    return h.hexdigest()


def interleaved(steps: dict[str, Callable[[], object]], repeat: int) -> dict[str, float]:
    """Median seconds of each step, the steps run in turn in each repetition (order rotated)."""
    names = list(steps)
    times: dict[str, list[float]] = {n: [] for n in names}
    for r in range(repeat):
        for name in names[r % len(names):] + names[:r % len(names)]:
            start = time.perf_counter()
            steps[name]()
            times[name].append(time.perf_counter() - start)
    return {n: statistics.median(t) for n, t in times.items()}


def builds(cat: Any, spec: Spec) -> dict[str, Callable[[], object]]:
    """One step per choice: the build of ``spec`` under it."""
    def step(choice: str) -> Callable[[], object]:
        def run() -> object:
            use(choice)
            try:
                return build(cat, paper_assumptions(), spec)
            finally:
                use("two writers")
        return run
    return {choice: step(choice) for choice in CHOICES}


def check_rows(cat: Any, spec: Spec) -> None:
    """Every choice writes the shipped rows, byte for byte."""
    got = {choice: digest(step().model) for choice, step in builds(cat, spec).items()}
    if len(set(got.values())) != 1:
        raise SystemExit(f"the choices write different rows: {got}")


def paper_rows(repeat: int) -> list[list[object]]:
    """The N_a = 8 paper build under each choice beside HiGHS's readModel of its MPS."""
    import highspy

    cat, spec = paper_catalog(), Spec(8, 0.0, "flight-time", "paper")
    check_rows(cat, spec)
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "na8.mps"
        write_mps(build(cat, paper_assumptions(), spec).model, path)

        def read() -> object:
            h = highspy.Highs()
            h.setOptionValue("output_flag", False)
            h.readModel(str(path))
            return h

        med = interleaved({**builds(cat, spec), "readModel": read}, repeat)
    peer = med.pop("readModel")
    return [[f"build paper model, N_a = 8, {choice}", f"{t * 1e3:.1f} ms",
             f"{peer * 1e3:.1f} ms", f"{t / peer:.2f}"] for choice, t in med.items()]


SCALE_MODELS = {
    "paper catalog, N_a = 8, consistent": (paper_catalog, Spec(8, 0.0, "flight-time",
                                                                  "consistent")),
    "paper catalog, N_a = 8, compact": (paper_catalog, Spec(8, 0.0, "flight-time", "compact")),
    "synthetic 30x30x15, N_a = 4, consistent": (
        lambda: synthetic_catalog(30, 30, 15, seed=0), Spec(4, 0.0, "flight-time",
                                                            "consistent")),
    "synthetic 30x30x15, N_a = 4, compact": (
        lambda: synthetic_catalog(30, 30, 15, seed=0), Spec(4, 0.0, "flight-time", "compact")),
}


def scale_rows(repeat: int) -> list[list[object]]:
    """Other layouts and a large synthetic catalog: each choice's build over the shipped one."""
    out = []
    for name, (catalog, spec) in SCALE_MODELS.items():
        cat = catalog()
        check_rows(cat, spec)
        med = interleaved(builds(cat, spec), repeat)
        base = med["two writers"]
        out.append([name] + [f"{t * 1e3:.0f} ms ({t / base:.2f})" for t in med.values()])
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeat", type=int, default=21, help="repetitions of the paper build")
    ap.add_argument("--scale-repeat", type=int, default=5, help="repetitions of the others")
    ap.add_argument("--no-scale", action="store_true", help="only the N_a = 8 paper build")
    ap.add_argument("--format", default="github", help="tabulate table format")
    args = ap.parse_args(argv)
    print(tabulate(paper_rows(args.repeat), headers=["what", "ours", "HiGHS readModel",
                                                     "ours / HiGHS"], tablefmt=args.format))
    if not args.no_scale:
        print()
        print(tabulate(scale_rows(args.scale_repeat), headers=["build", *CHOICES],
                       tablefmt=args.format))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
