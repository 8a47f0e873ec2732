"""Our branch-and-bound against scipy.optimize.milp (HiGHS) on the paper's own models.

For each model (the 9 designs of Tests I-III x N_a = 4, 6, 8, both layouts, and the four other
objectives of Table 1 at N_a = 4, 6, 8) both solvers run on the same matrices in this process,
`--repeat` times each (median reported); the table gives our time over HiGHS's and checks that
the optima agree (1e-6 relative; a disagreement is settled by milp.oracle.settle, which says
who is right). Also: the time to assemble the paper-layout model for
N_a = 8, beside HiGHS reading the same model from an MPS file (the peer that builds the same
matrices).

    python benchmarks/paper_models.py [--repeat 5] [--quick] [--build-only]
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
import time
from pathlib import Path

from tabulate import tabulate

from milp.bnb import solve
from milp.mps import write_mps
from milp.oracle import settle
from milp.oracle import solve as oracle_solve
from multicopter.assumptions import paper_assumptions
from multicopter.catalog import paper_catalog
from multicopter.formulation import OBJECTIVES, TEST_CASES, Spec, build


def specs(quick: bool) -> list[tuple[str, Spec]]:
    """The models benchmarked: (name, spec)."""
    out = []
    for layout in ("paper", "consistent"):
        for case, (objective, payload, _) in TEST_CASES.items():
            for na in (4, 6, 8):
                out.append((f"{case}-{na}", Spec(na, payload, objective, layout)))
        for objective in OBJECTIVES:
            if objective in ("flight-time", "time-constant"):
                continue
            for na in (4, 6, 8):
                out.append((f"{objective}-{na}", Spec(na, 0.0, objective, layout)))
    return out[:4] if quick else out


def median_time(fn, repeat: int):
    times, result = [], None
    for _ in range(repeat):
        start = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times), result


def assembly(repeat: int, when: str = "") -> list[list[object]]:
    """Build time of the N_a = 8 paper model beside HiGHS reading it from MPS.

    Three rows: the build alone (what the target counts); the build and the arrays a solver
    takes (``Model.matrix()``, row names included, which is what HiGHS's ``readModel`` leaves
    in memory); and the build with every row read back as a record (label, provenance and
    meta, which the model makes on demand: the cost of a full ``explain`` or audit). The four
    are timed in turn in each repetition (so that a change in the machine's load hits all of
    them alike); medians.
    """
    import highspy

    cat, a = paper_catalog(), paper_assumptions()
    spec = Spec(8, 0.0, "flight-time", "paper")
    form = build(cat, a, spec)
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "na8.mps"
        write_mps(form.model, path)

        def read():
            h = highspy.Highs()
            h.setOptionValue("output_flag", False)
            h.readModel(str(path))
            return h

        steps = [lambda: build(cat, a, spec), lambda: build(cat, a, spec).model.matrix(),
                 lambda: build(cat, a, spec).model.rows(), read]
        times: list[list[float]] = [[] for _ in steps]
        for _ in range(repeat):
            for step, out in zip(steps, times, strict=True):
                start = time.perf_counter()
                step()
                out.append(time.perf_counter() - start)
    ours, with_matrix, with_words, peer = (statistics.median(t) for t in times)
    mf = form.model.matrix()
    when = f" ({when})" if when else ""
    peer_text = f"{peer * 1e3:.1f} ms (HiGHS readModel of its MPS)"
    return [[f"build paper model, N_a = 8{when}", f"{mf.n} x {mf.m}", f"{ours * 1e3:.1f} ms",
             peer_text, f"{ours / peer:.2f}"],
            [f"  build + matrix(){when}", "", f"{with_matrix * 1e3:.1f} ms", peer_text,
             f"{with_matrix / peer:.2f}"],
            [f"  build + every row's record{when}", "", f"{with_words * 1e3:.1f} ms", peer_text,
             f"{with_words / peer:.2f}"]]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeat", type=int, default=5, help="repetitions per solver (median)")
    ap.add_argument("--quick", action="store_true", help="only the first four models")
    ap.add_argument("--format", default="github", help="tabulate table format")
    ap.add_argument("--build-only", action="store_true",
                    help="only the build of the N_a = 8 paper model beside HiGHS's readModel "
                    "(no solves)")
    args = ap.parse_args(argv)
    if args.build_only:
        print(tabulate(assembly(max(args.repeat, 7), "fresh process"),
                       headers=["what", "size", "ours", "peer", "ours / peer"],
                       tablefmt=args.format))
        return 0
    cat, a = paper_catalog(), paper_assumptions()
    # Assembly first, as a command builds its model (`multicopter optimize`, `export`): in a
    # young process. After the 42 solves the same build is measured again: a heap that has
    # held many models makes allocation slower (both are printed).
    build_rows = assembly(max(args.repeat, 7), "fresh process")
    rows, ratios = [], []
    for name, spec in specs(args.quick):
        form = build(cat, a, spec)
        t_bnb, r_bnb = median_time(
            lambda form=form: solve(form.model, progress_interval=None), args.repeat)
        t_hi, r_hi = median_time(lambda form=form: oracle_solve(form.model, check=False),
                                 args.repeat)
        # The oracle is not ground truth: a disagreement is settled by the points' own row
        # checks and an independent highspy solve, and the cell says who is right.
        settlement = settle(form.model, {"bnb": r_bnb, "oracle": r_hi})
        same = "yes" if settlement.agree else (
            f"NO: {' and '.join(settlement.right) or 'undecided'} right")
        ratios.append(t_bnb / t_hi)
        rows.append([name, spec.layout, r_bnb.status, r_bnb.nodes, f"{t_bnb:.2f}",
                     r_hi.nodes, f"{t_hi:.2f}", f"{t_bnb / t_hi:.2f}", same])
        print(f"{name} {spec.layout}: ours {t_bnb:.2f} s, HiGHS {t_hi:.2f} s", file=sys.stderr)
    print(tabulate(rows, headers=["model", "layout", "status", "our nodes", "our s",
                                  "HiGHS nodes", "HiGHS s", "ours / HiGHS", "same optimum"],
                   tablefmt=args.format))
    print(f"\nmedian ratio {statistics.median(ratios):.2f}, worst {max(ratios):.2f}, "
          f"best {min(ratios):.2f} over {len(ratios)} models ({args.repeat} repetitions each)")
    print()
    build_rows += assembly(max(args.repeat, 7), "after the solves")
    print(tabulate(build_rows,
                   headers=["what", "size", "ours", "peer", "ours / peer"],
                   tablefmt=args.format))
    return 0


if __name__ == "__main__":
    sys.exit(main())
