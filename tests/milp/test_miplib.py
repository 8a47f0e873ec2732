"""MIPLIB 3, easy tier: our branch-and-bound proves the known optimum (1e-6 relative).

The subset is the part of the easy tier that this branch-and-bound (cover cuts at
the root, no presolve) solves in about 4 s or less each on a shared 2-core
machine, about 38 s in all;
``benchmarks/miplib.py`` runs every tier and records the rest in
``benchmarks/README.md``. The folder is ``../shared/miplib3`` from the project
root or ``$MIPLIB3_DIR``; the tests skip, saying so, when it is absent.
"""

import pytest

from milp.bnb import solve
from milp.mps import read_mps

#: Easy-tier instances solved quickly by our B&B, with the seconds they took in
#: the benchmark of benchmarks/README.md (2026-12-14), for orientation only.
FAST = {
    "p0033": 0.06,
    "flugpl": 0.26,
    "misc06": 0.3,
    "egout": 1.62,
    "p0282": 1.67,
    "gen": 1.7,
    "misc03": 1.88,
    "rgn": 1.89,
    "qnet1": 2.0,
    "p0201": 2.23,
    "stein27": 2.75,
    "dcmulti": 3.2,
    "lseu": 3.33,
    "khb05250": 3.4,
    "mod010": 3.57,
    "mod008": 4.07,
}

#: Generous, so that a loaded CI machine does not turn a pass into a time-out;
#: reaching it fails the test (the status is not ``optimal``).
TIME_LIMIT_S = 60.0


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(FAST))
def test_easy_instance_is_solved_to_the_known_optimum(miplib3, name):
    inst = miplib3.solutions[name]
    assert inst.tier == "easy"
    model = read_mps(miplib3.path(name))
    r = solve(model, time_limit=TIME_LIMIT_S, progress_interval=None)
    assert r.status == "optimal", (r.status, r.message, r.nodes, r.seconds)
    tol = 1e-6 * max(1.0, abs(inst.optimum))
    assert abs(r.objective - inst.optimum) <= tol, (r.objective, inst.optimum)
    assert r.bound <= inst.optimum + tol  # a valid lower bound (all are minimisations)
    model.check(r.x)


#: Root bounds after the cut loop (node limit 1) that a change of the loop once lost:
#: MIPLIB's name, a bound the root must reach, and what lost it. The optima are 20 and 8,691.
ROOT_AFTER_CUTS = {
    # the c-MIR trial over 10 base rows finds nothing: without the wide trial of 50 the loop
    # ends at the root LP's 16.43
    "vpm1": 19.99,
    # a first c-MIR round over 50 base rows steers the later rounds to 8,129
    "p0548": 8500.0,
}


@pytest.mark.parametrize("name", sorted(ROOT_AFTER_CUTS))
def test_the_root_cut_loop_reaches_its_bound(miplib3, name):
    r = solve(read_mps(miplib3.path(name)), node_limit=1, progress_interval=None)
    assert r.stats["root_bound_after_cuts"] >= ROOT_AFTER_CUTS[name]
    assert r.stats["root_bound_after_cuts"] <= miplib3.solutions[name].optimum + 1e-6


def test_bell5s_redundant_rows_are_not_tightened(miplib3):
    # rows 84 and 85 hold over the root's box at either value of their binary: tightened,
    # they changed no relaxation point but made the box's bounds the columns' own, and the
    # tree grew from 5,379 nodes to more than 80,000
    r = solve(read_mps(miplib3.path("bell5")), node_limit=1, progress_interval=None)
    assert r.stats["presolve_coefficients_tightened"] == 0
