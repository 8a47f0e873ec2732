"""Solve time against catalog size: our branch-and-bound, HiGHS and exhaustive enumeration.

Seeded synthetic catalogs (`multicopter.synthetic`, props 8-18 in, motors 200-1000 KV,
batteries 1-8 Ah) from the paper's 4 x 3 x 4 up to 30 x 30 x 15, the flight-time objective at
N_a = 4 without payload, in the consistent layout (the paper's formulation: time constants per
(propeller, motor, battery)) and the compact one (per (propeller, motor); see
`multicopter/layout.py`). Enumeration is exact and, at these sizes, the fastest possible
answer: it is the floor. Each solver gets `--time-limit` seconds per model. A pick "= exact"
when it is enumeration's optimum or one of its ties.

    python benchmarks/scale.py [--sizes 4x3x4 8x6x6 ...] [--layouts consistent compact]
                               [--time-limit 60] [--plot scale.png]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from tabulate import tabulate

from milp.bnb import solve
from milp.oracle import solve as oracle_solve
from multicopter.assumptions import paper_assumptions
from multicopter.design import best, enumerate_designs
from multicopter.formulation import Spec, build
from multicopter.synthetic import synthetic_catalog

DEFAULT_SIZES = ["4x3x4", "8x6x6", "12x10x8", "20x15x10", "30x30x15"]
DEFAULT_LAYOUTS = ["consistent", "compact"]
HEADERS = ["catalog P x M x B", "layout", "columns x rows", "build s", "our status",
           "our nodes", "our s", "HiGHS status", "HiGHS s", "enumeration s", "ours / HiGHS",
           "picks = exact (ours, HiGHS)"]


def _pick(form, result, exact: set[tuple[int, int, int]]) -> str:
    if result.x is None:
        return "-"
    pick = form.design_of(result.x)
    return "yes" if pick in exact else str(pick)


def measure(size: str, layouts: list[str], time_limit: float, seed: int) -> list[dict]:
    """One row per layout for one catalog size (the enumeration is run once)."""
    p, m, b = (int(v) for v in size.split("x"))
    cat = synthetic_catalog(p, m, b, seed=seed)
    a = paper_assumptions()
    t0 = time.perf_counter()
    opt, ties = best(enumerate_designs(cat, a, 4, 0.0), "flight-time")
    t_enum = time.perf_counter() - t0
    exact = {opt.components} | {t.components for t in ties}
    out = []
    for layout in layouts:
        t0 = time.perf_counter()
        form = build(cat, a, Spec(4, 0.0, "flight-time", layout))
        t_build = time.perf_counter() - t0
        mf = form.model.matrix()
        t0 = time.perf_counter()
        ours = solve(form.model, time_limit=time_limit, progress_interval=None)
        t_ours = time.perf_counter() - t0
        t0 = time.perf_counter()
        peer = oracle_solve(form.model, time_limit=time_limit)
        t_peer = time.perf_counter() - t0
        out.append({
            "size": size, "pmb": p * m * b, "layout": layout, "columns": mf.n, "rows": mf.m,
            "build_s": t_build, "ours_status": ours.status, "ours_nodes": ours.nodes,
            "ours_s": t_ours, "highs_status": peer.status, "highs_s": t_peer,
            "enum_s": t_enum, "picks": f"{_pick(form, ours, exact)}, {_pick(form, peer, exact)}",
        })
        print(f"{size} {layout}: {mf.n} x {mf.m}, build {t_build:.1f} s, ours {ours.status} "
              f"{t_ours:.1f} s, HiGHS {peer.status} {t_peer:.1f} s, enumeration {t_enum:.3f} s",
              file=sys.stderr, flush=True)
        del form, mf
    return out


def build_only(sizes: list[str], layouts: list[str], seed: int, repeat: int) -> list[list]:
    """Build time (best of ``repeat``) beside HiGHS reading the same model's MPS file."""
    import tempfile

    import highspy

    from milp.mps import write_mps

    a = paper_assumptions()
    out = []
    for size in sizes:
        p, m, b = (int(v) for v in size.split("x"))
        cat = synthetic_catalog(p, m, b, seed=seed)
        for layout in layouts:
            spec = Spec(4, 0.0, "flight-time", layout)
            builds, reads = [], []
            for _ in range(repeat):
                t0 = time.perf_counter()
                form = build(cat, a, spec)
                builds.append(time.perf_counter() - t0)
            with tempfile.TemporaryDirectory() as tmp:
                path = Path(tmp) / "model.mps"
                write_mps(form.model, path)
                for _ in range(repeat):
                    t0 = time.perf_counter()
                    h = highspy.Highs()
                    h.setOptionValue("output_flag", False)
                    h.readModel(str(path))
                    reads.append(time.perf_counter() - t0)
            mf = form.model.matrix()
            out.append([size, layout, f"{mf.n} x {mf.m}", f"{min(builds):.3f}",
                        f"{min(reads):.3f}", f"{min(builds) / min(reads):.2f}"])
            print(f"{size} {layout}: build {min(builds):.3f} s, readModel {min(reads):.3f} s",
                  file=sys.stderr, flush=True)
            del form, mf
    return out


def table_row(r: dict) -> list:
    return [r["size"], r["layout"], f"{r['columns']} x {r['rows']}", f"{r['build_s']:.2f}",
            r["ours_status"], r["ours_nodes"], f"{r['ours_s']:.2f}", r["highs_status"],
            f"{r['highs_s']:.2f}", f"{r['enum_s']:.3f}", f"{r['ours_s'] / r['highs_s']:.2f}",
            r["picks"]]


def plot(rows: list[dict], path: str, time_limit: float) -> None:
    """Solve time against P·M·B, log scales, one line per solver and layout (and enumeration).

    A hollow marker is a solve stopped at the time limit."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print(f"--plot {path}: matplotlib is not installed (pip install .[plot]); no plot",
              file=sys.stderr)
        return
    fig, ax = plt.subplots(figsize=(7.0, 4.5))
    styles = {"consistent": "-", "compact": "--"}
    for layout in dict.fromkeys(r["layout"] for r in rows):
        rs = sorted((r for r in rows if r["layout"] == layout), key=lambda r: r["pmb"])
        for solver, key, status, color in (("ours", "ours_s", "ours_status", "C0"),
                                           ("HiGHS", "highs_s", "highs_status", "C1")):
            xs, ys = [r["pmb"] for r in rs], [r[key] for r in rs]
            ax.plot(xs, ys, styles.get(layout, ":"), color=color, label=f"{solver}, {layout}")
            for x, y, r in zip(xs, ys, rs, strict=True):
                done = r[status] == "optimal"
                ax.plot(x, y, "o" if layout == "consistent" else "s", color=color,
                        markerfacecolor=color if done else "none")
    enum = sorted({(r["pmb"], r["enum_s"]) for r in rows})
    ax.plot([e[0] for e in enum], [e[1] for e in enum], ":", color="0.4", marker=".",
            label="enumeration (exact)")
    ax.axhline(time_limit, color="0.7", linewidth=0.8)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("catalog size P·M·B (designs)")
    ax.set_ylabel("solve time [s]")
    ax.set_title("Flight time, N_a = 4: solve time against catalog size\n"
                 f"(hollow: stopped at the {time_limit:g} s limit)", fontsize=9)
    ax.legend(fontsize=8)
    fig.tight_layout()
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
    print(f"plot written to {path}", file=sys.stderr)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--sizes", nargs="+", default=DEFAULT_SIZES, help="P x M x B catalog sizes")
    ap.add_argument("--layouts", nargs="+", default=DEFAULT_LAYOUTS,
                    choices=["paper", "consistent", "compact"],
                    help="formulations to compare (default: consistent compact)")
    ap.add_argument("--time-limit", type=float, default=60.0, help="seconds per solver and model")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--plot", metavar="FILE", help="also plot solve time against P·M·B (PNG)")
    ap.add_argument("--format", default="github")
    ap.add_argument("--build-only", action="store_true",
                    help="only time the builds (best of 3) beside HiGHS's readModel of their MPS")
    args = ap.parse_args(argv)
    if args.build_only:
        print(tabulate(build_only(args.sizes, args.layouts, args.seed, 3),
                       headers=["catalog P x M x B", "layout", "columns x rows", "build s",
                                "HiGHS readModel s", "build / readModel"],
                       tablefmt=args.format))
        return 0
    rows = []
    for size in args.sizes:
        rows += measure(size, args.layouts, args.time_limit, args.seed)
    print(tabulate([table_row(r) for r in rows], headers=HEADERS, tablefmt=args.format))
    if args.plot:
        plot(rows, args.plot, args.time_limit)
    return 0


if __name__ == "__main__":
    sys.exit(main())
