"""The paper's M against the tightest M (`milp.bigm.tighten_big_m`): HiGHS's nodes and time.

`multicopter audit --numerics` compares the root LP bound of the two; this script asks the
question behind it, whether the tighter constants shorten the search. Both matrices of each
model (the rows as the builder writes them, and the same rows rewritten with the probed
constants) go to `highspy` as arrays (`mip_rel_gap` 0, one thread, our oracle's settings
otherwise), alternately, `--repeat` times (median time). The optimum must agree.

    python benchmarks/tightest_m.py [--repeat 3] [--layout paper] [--actuators 4 6 8]
"""

from __future__ import annotations

import argparse
import statistics
import time
from typing import Any

from tabulate import tabulate

from milp.bigm import tighten_big_m
from milp.oracle import highspy_lp, solver_output_to_stderr
from multicopter.assumptions import paper_assumptions
from multicopter.catalog import paper_catalog
from multicopter.formulation import TEST_CASES, Spec, build


def highs_solve(form: Any) -> tuple[str, float, int, float]:
    """Solve a MatrixForm with highspy: status, objective, nodes, seconds."""
    import highspy

    c, c0, _ = form.minimization()
    sign = -1.0 if form.maximize else 1.0
    start = time.perf_counter()
    with solver_output_to_stderr():
        h = highspy.Highs()
        h.setOptionValue("output_flag", False)
        h.setOptionValue("mip_rel_gap", 0.0)
        h.setOptionValue("threads", 1)
        h.passModel(highspy_lp(form, c))
        h.run()
    seconds = time.perf_counter() - start
    info = h.getInfo()
    status = h.modelStatusToString(h.getModelStatus())
    return (status, sign * (float(info.objective_function_value) + c0),
            int(info.mip_node_count), seconds)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--layout", default="paper")
    parser.add_argument("--actuators", type=int, nargs="+", default=[4, 6, 8])
    args = parser.parse_args()
    catalog, assumptions = paper_catalog(), paper_assumptions()
    table = []
    for case, (objective, payload, _) in TEST_CASES.items():
        for na in args.actuators:
            form = build(catalog, assumptions, Spec(na, payload, objective, args.layout))
            paper = form.model.matrix()
            tight = tighten_big_m(form.model).form
            runs: dict[str, list[tuple[str, float, int, float]]] = {"paper": [], "tight": []}
            for _ in range(args.repeat):
                runs["paper"].append(highs_solve(paper))
                runs["tight"].append(highs_solve(tight))
            (sp_, vp, np_, _), (st, vt, nt, _) = runs["paper"][0], runs["tight"][0]
            tp = statistics.median(r[3] for r in runs["paper"])
            tt = statistics.median(r[3] for r in runs["tight"])
            agree = sp_ == st and abs(vp - vt) <= 1e-6 * max(1.0, abs(vp))
            table.append([f"{case}-{na}", sp_, f"{vp:.6g}", np_, f"{tp:.2f}", nt, f"{tt:.2f}",
                          f"{tt / tp:.2f}", "yes" if agree else f"NO ({st}, {vt:.6g})"])
    print(tabulate(table, headers=["model", "status", "optimum", "nodes (paper M)", "s",
                                   "nodes (tightest M)", "s", "time ratio", "same optimum"]))


if __name__ == "__main__":
    main()
