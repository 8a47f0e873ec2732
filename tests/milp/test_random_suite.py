"""Seeded random suites: the branch-and-bound against the oracle (MILP) and against
exhaustive enumeration (MIQP).

Every problem is drawn from ``numpy.random.default_rng(seed)``, so a failure names
a seed that reproduces it. The MILP suite must contain feasible, infeasible and
unbounded problems, and counts them; the options cycle through every combination
of node selection, branching, one-hot groups, heuristics, propagation, cuts and LP
backend.
"""

import itertools
import math
from collections import Counter

import numpy as np
import pytest
from settling import disagreement

from milp import LinExpr, Model
from milp.bnb import solve
from milp.oracle import solve as oracle_solve

MILP_SEEDS = range(600)
MIQP_SEEDS = range(100)

OPTION_CYCLE = [
    dict(
        node_selection=ns,
        branching=br,
        one_hot=oh,
        heuristics=h,
        backend=be,
        propagate=pr,
        cuts=cu,
    )
    for pr in (True, False)
    for cu in (True, False)
    for ns in ("best-bound", "depth-first", "hybrid")
    for br in ("most-fractional", "pseudo-cost")
    for oh in (True, False)
    for h in (True, False)
    for be in ("linprog", "highspy")
]


def same_value(a: float, b: float) -> bool:
    return abs(a - b) <= 1e-6 * max(1.0, abs(a), abs(b))


# -- MILP ----------------------------------------------------------------------------


def random_milp(seed: int) -> Model:
    """A small MILP: 2–7 columns (binary, general integer, continuous), 1–6 rows.

    Two fifths of the problems leave some columns unbounded (unbounded problems come
    from those); right-hand sides come either from a random point of the box
    (mostly feasible) or at random (often infeasible); one-hot rows appear too.
    """
    rng = np.random.default_rng(seed)
    n = int(rng.integers(2, 8))
    nrows = int(rng.integers(1, 7))
    m = Model(f"random_milp_{seed}")
    open_box = rng.random() < 0.4
    cols = []
    for j in range(n):
        kind = rng.choice(["binary", "integer", "integer", "continuous", "continuous"])
        if kind == "binary":
            lo, hi = 0.0, 1.0
        else:
            lo = float(rng.integers(-4, 1))
            hi = lo + float(rng.integers(1, 9))
            if kind == "continuous" and rng.random() < 0.5:
                lo, hi = lo + 0.5 * rng.random(), hi - 0.5 * rng.random()
            if open_box and rng.random() < 0.5:
                lo, hi = (lo, math.inf) if rng.random() < 0.6 else (-math.inf, hi)
        cols.append(m.add_column(f"x{j}", lo, hi, kind=str(kind)))
    rhs_from_point = rng.random() < 0.7
    is_int = np.array([m.column(c.index).kind != "continuous" for c in cols])
    x0 = np.array([float(np.clip(rng.integers(-3, 4), *m.bounds(c))) for c in cols])
    x0[is_int] = np.ceil(x0[is_int])  # a clipped integer stays inside its integer bounds
    binaries = [c for c, k in zip(cols, is_int, strict=True) if k and m.bounds(c) == (0.0, 1.0)]
    if len(binaries) >= 2 and rng.random() < 0.3:
        group = binaries[: int(rng.integers(2, len(binaries) + 1))]
        m.add_row(LinExpr.sum(group), "==", 1, label="one_hot")
    for i in range(nrows):
        a = rng.integers(-6, 7, n).astype(float)
        a[rng.random(n) < 0.35] = 0.0
        if not a.any():
            a[int(rng.integers(n))] = 1.0
        expr = LinExpr({j: float(a[j]) for j in range(n) if a[j]})
        act = float(a @ x0) if rhs_from_point else float(rng.integers(-10, 11))
        sense = rng.choice(["<=", ">=", "==", "range"], p=[0.4, 0.3, 0.1, 0.2])
        slack = float(rng.integers(0, 5)) + (0.5 if rng.random() < 0.3 else 0.0)
        if sense == "<=":
            m.add_row(expr, "<=", act + slack, label=f"r{i}")
        elif sense == ">=":
            m.add_row(expr, ">=", act - slack, label=f"r{i}")
        elif sense == "==":
            m.add_row(expr, "==", act, label=f"r{i}")
        else:
            m.add_range(expr, act - slack, act + slack + 1, label=f"r{i}")
    c = rng.integers(-9, 10, n).astype(float)
    m.set_objective(
        LinExpr({j: float(c[j]) for j in range(n) if c[j]}, float(rng.integers(-5, 6))),
        "maximize" if rng.random() < 0.3 else "minimize",
    )
    return m


def test_random_milps_agree_with_the_oracle():
    counts: Counter[str] = Counter()
    mismatches = []
    for seed in MILP_SEEDS:
        model = random_milp(seed)
        opts = OPTION_CYCLE[seed % len(OPTION_CYCLE)]
        ours = solve(model, node_limit=20000, **opts)
        ref = oracle_solve(model, check=False)
        counts[ref.status] += 1
        found = disagreement(model, ours, ref)
        if found is not None:
            mismatches.append((seed, opts, found))
        elif ours.status == ref.status == "optimal" and same_value(ours.objective,
                                                                    ref.objective):
            # The bound is a valid bound on the oracle's optimum.
            tol = 1e-6 * max(1.0, abs(ref.objective))
            if model.maximize:
                assert ours.bound >= ref.objective - tol, seed
            else:
                assert ours.bound <= ref.objective + tol, seed
    print(f"\nrandom MILPs by oracle status: {dict(counts)}")
    assert not mismatches, mismatches[:5]
    assert sum(counts.values()) == len(MILP_SEEDS)
    # All three kinds must be present in numbers that mean something.
    assert counts["optimal"] >= 300, counts
    assert counts["infeasible"] >= 60, counts
    assert counts["unbounded"] >= 30, counts


# -- MIQP --------------------------------------------------------------------------------


def random_miqp(seed: int):
    """A small convex MIQP and the data to enumerate it.

    Pure-integer problems (even seeds) have a PSD, often singular, Q; mixed
    problems (odd seeds) have 1–2 continuous columns on which Q is positive
    definite, so that each integer assignment's continuous QP has a unique
    minimiser that active-set enumeration finds.
    """
    rng = np.random.default_rng(10_000 + seed)
    n_int = int(rng.integers(2, 5)) if seed % 2 == 0 else int(rng.integers(1, 4))
    n_con = 0 if seed % 2 == 0 else int(rng.integers(1, 3))
    n = n_int + n_con
    B = rng.normal(size=(int(rng.integers(1, n + 1)), n))
    Q = B.T @ B
    if n_con:
        Q[n_int:, n_int:] += np.eye(n_con) * (0.2 + rng.random())
    g = rng.normal(size=n) * 4
    lo = np.concatenate([rng.integers(-2, 1, n_int), -rng.random(n_con) * 3 - 0.5]).astype(float)
    hi = np.concatenate([lo[:n_int] + rng.integers(1, 4, n_int), rng.random(n_con) * 3 + 0.5])
    nrows = int(rng.integers(1, 4))
    A = rng.integers(-3, 4, (nrows, n)).astype(float)
    mid = (lo + hi) / 2
    b = (
        A @ mid
        + rng.normal(size=nrows) * (2.0 if rng.random() < 0.8 else 0.0)
        - 1.5 * (rng.random() < 0.15) * np.abs(A).sum(axis=1)
    )
    m = Model(f"random_miqp_{seed}")
    xs = [
        m.add_column(f"x{j}", lo[j], hi[j], kind="integer" if j < n_int else "continuous")
        for j in range(n)
    ]
    for i in range(nrows):
        m.add_row(
            LinExpr({j: float(A[i, j]) for j in range(n) if A[i, j]}),
            "<=",
            float(b[i]),
            label=f"r{i}",
        )
    maximize = rng.random() < 0.25
    sign = -1.0 if maximize else 1.0
    m.set_objective(
        LinExpr.sum(float(sign * g[j]) * xs[j] for j in range(n)),
        "maximize" if maximize else "minimize",
        quadratic=sign * Q,
    )
    return m, dict(Q=Q, g=g, A=A, b=b, lo=lo, hi=hi, n_int=n_int, sign=sign)


def min_convex_qp_by_active_sets(H, q, G, h):
    """min yᵀHy + qᵀy s.t. G y <= h, H positive definite: best feasible KKT point over
    every set of at most dim(y) independent active constraints (exact, tiny sizes)."""
    p = H.shape[0]
    best = math.inf
    for size in range(0, p + 1):
        for S in itertools.combinations(range(G.shape[0]), size):
            GS = G[list(S)]
            if size and np.linalg.matrix_rank(GS) < size:
                continue
            K = np.block([[2 * H, GS.T], [GS, np.zeros((size, size))]])
            rhs = np.concatenate([-q, h[list(S)]])
            y = np.linalg.solve(K, rhs)[:p]
            if np.all(G @ y <= h + 1e-9):
                best = min(best, float(y @ H @ y + q @ y))
    return best


def enumerate_miqp(d) -> float:
    """The minimum of the (minimisation) MIQP by enumeration; inf if infeasible."""
    Q, g, A, b, lo, hi, k = d["Q"], d["g"], d["A"], d["b"], d["lo"], d["hi"], d["n_int"]
    n = Q.shape[0]
    best = math.inf
    ranges = [range(int(lo[j]), int(hi[j]) + 1) for j in range(k)]
    for z in itertools.product(*ranges):
        z = np.array(z, dtype=float)
        if k == n:
            if np.all(A @ z <= b + 1e-9):
                best = min(best, float(z @ Q @ z + g @ z))
            continue
        H = Q[k:, k:]
        q = 2 * Q[k:, :k] @ z + g[k:]
        const = float(z @ Q[:k, :k] @ z + g[:k] @ z)
        p = n - k
        G = np.vstack([A[:, k:], np.eye(p), -np.eye(p)])
        h = np.concatenate([b - A[:, :k] @ z, hi[k:], -lo[k:]])
        best = min(best, const + min_convex_qp_by_active_sets(H, q, G, h))
    return best


def test_random_miqps_agree_with_enumeration():
    counts: Counter[str] = Counter()
    mismatches = []
    for seed in MIQP_SEEDS:
        model, data = random_miqp(seed)
        opts = OPTION_CYCLE[(7 * seed) % len(OPTION_CYCLE)]
        ours = solve(model, **opts)
        best = enumerate_miqp(data)
        expected = "infeasible" if best == math.inf else "optimal"
        counts[expected + (" mixed" if seed % 2 else " pure")] += 1
        if ours.status != expected:
            mismatches.append((seed, ours.status, expected, ours.message))
            continue
        if expected == "optimal":
            value = data["sign"] * best  # in the model's sense
            if not same_value(ours.objective, value):
                mismatches.append((seed, ours.objective, value))
            # The bound is valid (below the minimum when minimising, above when maximising).
            tol = 1e-6 * max(1.0, abs(value))
            assert data["sign"] * (ours.bound - value) <= tol, (seed, ours.bound, value)
    print(f"\nrandom MIQPs: {dict(counts)}")
    assert not mismatches, mismatches[:5]
    assert counts["optimal pure"] >= 30 and counts["optimal mixed"] >= 30, counts
    assert counts["infeasible pure"] + counts["infeasible mixed"] >= 15, counts


@pytest.mark.parametrize("seed", [0, 1])
def test_generators_are_reproducible(seed):
    a, b = random_milp(seed).matrix(), random_milp(seed).matrix()
    assert (a.A != b.A).nnz == 0 and np.array_equal(a.c, b.c)
