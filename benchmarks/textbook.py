"""The textbook branch-and-bound (``BnbOptions.textbook()``) beside the full solver and HiGHS.

The 9 designs of the paper (Tests I-III x N_a = 4, 6, 8), in the paper layout and the compact
layout, each solved on the same matrices in this process by: our default branch-and-bound,
the textbook one (best-bound, most-fractional, no presolve, cuts, heuristics, propagation or
hints), and scipy.optimize.milp (HiGHS) as the peer. A table of status, nodes, LP solves and
seconds; the optima are checked to agree (1e-6 relative) when all finish.

With ``--pieces``, one design instead (``--design I-4``, paper layout): the textbook solver
with one piece of the full solver added back at a time, and the full solver with one taken
away, to show what each buys.

    python benchmarks/textbook.py [--time-limit 60] [--layouts paper compact] [--quick]
    python benchmarks/textbook.py --pieces [--design I-4] [--layout paper] [--time-limit 60]
"""

from __future__ import annotations

import argparse
import math
import sys
import time

from tabulate import tabulate

from milp.bnb import BnbOptions, solve
from milp.oracle import solve as oracle_solve
from multicopter.assumptions import paper_assumptions
from multicopter.catalog import paper_catalog
from multicopter.formulation import TEST_CASES, Spec, build


def run(time_limit: float, layouts: list[str], quick: bool) -> list[list[object]]:
    """One row per (layout, case, N_a)."""
    catalog, assumptions = paper_catalog(), paper_assumptions()
    rows = []
    for layout in layouts:
        for case, (objective, payload, _) in TEST_CASES.items():
            for na in (4,) if quick else (4, 6, 8):
                model = build(catalog, assumptions, Spec(na, payload, objective, layout)).model
                quiet = {"progress_interval": None, "time_limit": time_limit}
                start = time.perf_counter()
                full = solve(model, BnbOptions(**quiet))
                full_s = time.perf_counter() - start
                start = time.perf_counter()
                book = solve(model, BnbOptions.textbook(**quiet))
                book_s = time.perf_counter() - start
                start = time.perf_counter()
                peer = oracle_solve(model, time_limit=time_limit)
                peer_s = time.perf_counter() - start
                agree = "-"
                if full.status == book.status == peer.status == "optimal":
                    values = (full.objective, book.objective, peer.objective)
                    agree = "yes" if all(math.isclose(v, peer.objective, rel_tol=1e-6)
                                         for v in values) else "NO"
                rows.append([layout, f"{case}-{na}", full.status, full.nodes, full.lp_solves,
                             f"{full_s:.2f}", book.status, book.nodes, book.lp_solves,
                             f"{book_s:.2f}", _bound(book), f"{peer_s:.2f}", agree])
                print(" ".join(str(v) for v in rows[-1]), file=sys.stderr, flush=True)
    return rows


_CUTS = ("cuts", "gomory_cuts", "mir_cuts", "secant_cuts")
PIECES: dict[str, tuple[dict[str, object], dict[str, object]]] = {
    # name: (added to the textbook solver, taken from the full solver)
    "one-hot group branching": ({"one_hot": True}, {"one_hot": False}),
    # The hints (branching priorities on the component groups) act through group branching,
    # so they are added with it; taken away alone, structure detection stands in for them.
    "hints": ({"hints": True, "one_hot": True}, {"hints": False}),
    "bound propagation": ({"propagate": True}, {"propagate": False}),
    "presolve": ({"presolve": True}, {"presolve": False}),
    "cuts (cover, Gomory, MIR, secant)": (dict.fromkeys(_CUTS, True),
                                          dict.fromkeys(_CUTS, False)),
    "heuristics": ({"heuristics": True}, {"heuristics": False}),
    "pseudo-cost branching": ({"branching": "pseudo-cost"}, {"branching": "most-fractional"}),
    "hybrid node selection": ({"node_selection": "hybrid"}, {"node_selection": "best-bound"}),
}
"""Pieces of the full solver, as option values."""


def pieces(design: str, layout: str, time_limit: float) -> list[list[object]]:
    """The textbook solver plus each piece, and the full solver without each."""
    case, na = design.split("-")
    objective, payload, _ = TEST_CASES[case]
    model = build(paper_catalog(), paper_assumptions(),
                  Spec(int(na), payload, objective, layout)).model
    quiet = {"progress_interval": None, "time_limit": time_limit}
    textbook = BnbOptions.textbook(**quiet)
    default = BnbOptions(**quiet)
    runs = [("textbook", textbook)]
    runs += [(f"textbook + {name}" + (" + one-hot group branching" if name == "hints" else ""),
              BnbOptions.textbook(**quiet, **added)) for name, (added, _) in PIECES.items()]
    runs.append(("full solver", default))
    runs += [(f"full solver − {name}" + (" (structure detection instead)" if name == "hints"
                                          else ""), BnbOptions(**quiet, **taken))
             for name, (_, taken) in PIECES.items()]
    rows = []
    for name, opts in runs:
        start = time.perf_counter()
        r = solve(model, opts)
        seconds = time.perf_counter() - start
        value = f"{r.objective:.8g}" if r.x is not None else "-"
        rows.append([name, r.status, r.nodes, r.lp_solves, f"{seconds:.2f}", value, _bound(r)])
        print(" ".join(str(v) for v in rows[-1]), file=sys.stderr, flush=True)
    return rows


def _bound(result) -> str:
    """The textbook run's proven bound (the optimum when it finished)."""
    return "-" if not math.isfinite(result.bound) else f"{result.bound:.6g}"


def main() -> None:
    """Print the table (Markdown)."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--time-limit", type=float, default=60.0,
                        help="seconds per solve (default 60)")
    parser.add_argument("--layouts", nargs="+", default=["paper", "compact"])
    parser.add_argument("--quick", action="store_true", help="N_a = 4 only")
    parser.add_argument("--pieces", action="store_true",
                        help="one design: textbook plus each piece, full solver minus each")
    parser.add_argument("--design", default="I-4", help="with --pieces (default I-4)")
    parser.add_argument("--layout", default="paper", help="with --pieces (default paper)")
    args = parser.parse_args()
    if args.pieces:
        rows = pieces(args.design, args.layout, args.time_limit)
        print(tabulate(rows, headers=["solver", "status", "nodes", "LPs", "s", "objective",
                                      "bound"], tablefmt="github"))
        return
    rows = run(args.time_limit, args.layouts, args.quick)
    head = ["layout", "design", "default: status", "nodes", "LPs", "s", "textbook: status",
            "nodes", "LPs", "s", "textbook bound", "HiGHS s", "optima agree"]
    print(tabulate(rows, headers=head, tablefmt="github"))


if __name__ == "__main__":
    main()
