"""Digests that show a refactoring changed no row: the golden models, random rule cases, root cuts.

Usage::

    .venv/bin/python benchmarks/rows_digest.py [--part models|rules|cuts|main-cuts ...] [--each]

- ``models``: 13 models, every column (name, bounds, kind, description, group, priority), every
  row (label, bounds, coefficients, provenance, meta), the objective and the structures, and the
  formulation's unit scales and objective column: Tests I–III at N_a = 4, 6, 8 in the paper
  layout; Test I at N_a = 6 consistent; Test II at N_a = 4 compact; the price objective at
  N_a = 8 with eight designer limits; a 6 x 5 x 4 synthetic catalog, consistent, with limits.
- ``rules``: 300 seeded applications of the public rules of :mod:`milp.rules` on random
  columns and bounds (products, conjunctions, both exclusions, conditional equalities, their
  batch forms, piecewise-linear approximations with and without given breakpoints, ε and
  premade columns, tangent envelopes, forbidden combinations), each the digest of the model it
  leaves, or of the error it raises.
- ``cuts``: every cut of the root cut loop on the 26 MIPLIB easy instances (``solve`` with a
  node limit of 1; the rows ``add_root_cuts`` appends), from ``../shared/miplib3``, the cut
  loops of the root's sub-MILPs (RENS) included.
- ``main-cuts``: the same, of each instance's own cut loop only: a change to when the
  heuristics run sub-MILPs leaves it as it was.

Each part prints one SHA-256 over its cases (``--each``: one per case). Run it on two checkouts
and compare: a refactoring that writes the same rows prints the same digests.
"""

from __future__ import annotations

import argparse
import hashlib
import math
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def model_digest(model, extra: object = None) -> str:
    h = hashlib.sha256()
    for c in model.columns():
        h.update(repr((c.index, c.name, c.lower, c.upper, str(c.kind), c.description, c.group,
                       c.priority)).encode())
    for r in model.rows():
        h.update(repr((r.index, r.label, r.lower, r.upper, sorted(r.coefficients.items()),
                       r.provenance, sorted(r.meta.items()))).encode())
    obj = model.objective
    h.update(repr((sorted(obj.terms.items()), obj.constant, model.maximize)).encode())
    h.update(repr(model.structures).encode())
    h.update(repr(extra).encode())
    return h.hexdigest()


# -- the golden models ---------------------------------------------------------------------------


def golden_models():
    from multicopter.assumptions import paper_assumptions
    from multicopter.catalog import paper_catalog
    from multicopter.constraints import DesignLimits
    from multicopter.formulation import Spec, build
    from multicopter.synthetic import synthetic_catalog

    catalog, assumptions = paper_catalog(), paper_assumptions()
    cases = {"I": ("flight-time", 0.0), "II": ("flight-time", 1.5), "III": ("time-constant", 0.0)}
    specs = []
    for case, (objective, payload) in cases.items():
        for na in (4, 6, 8):
            specs.append((f"{case}-{na} paper", catalog,
                          Spec(na, payload_kg=payload, objective=objective)))
    specs.append(("I-6 consistent", catalog, Spec(6, objective="flight-time",
                                                  layout="consistent")))
    specs.append(("II-4 compact", catalog, Spec(4, payload_kg=1.5, objective="flight-time",
                                                layout="compact")))
    limits = DesignLimits(min_flight_time_min=5.0, max_time_constant_s=0.2,
                          motor_current="hover", motor_power="full-throttle",
                          battery_current="hover", min_thrust_to_weight=1.5,
                          max_mass_kg=4.0, max_hover_throttle=0.9)
    specs.append(("price-8 paper, limits", catalog, Spec(8, payload_kg=0.5, objective="price",
                                                          limits=limits)))
    synthetic = synthetic_catalog(6, 5, 4, seed=3)
    specs.append(("synthetic 6x5x4 consistent, limits", synthetic,
                  Spec(6, payload_kg=0.3, objective="power", layout="consistent",
                       limits=DesignLimits(max_price_usd=500.0, max_hover_throttle=1.0,
                                           motor_current="full-throttle"))))
    for name, cat, spec in specs:
        form = build(cat, assumptions, spec)
        extra = (sorted(form.units.items()), form.objective_column, sorted(form.pwl))
        yield name, model_digest(form.model, extra)


# -- random rule cases ---------------------------------------------------------------------------


RULES = ("product", "products", "product_all", "product_alls", "rule19a", "rule19b",
         "conditional_equality", "conditional_equalities", "piecewise", "piecewise_given",
         "piecewise_premade", "tangent_envelope", "forbid")


def _columns(model, rng, n):
    out = []
    for j in range(n):
        lo = float(rng.choice([-1.0, 0.0, 0.5]) * rng.uniform(0, 10))
        hi = lo + float(rng.uniform(0.1, 20))
        out.append(model.add_column(f"x{j}", lo, hi))
    return out


def _affine(rng, cols):
    from milp import LinExpr

    picked = rng.choice(len(cols), size=int(rng.integers(1, len(cols) + 1)), replace=False)
    return LinExpr.sum(float(rng.uniform(-3, 3)) * cols[j] for j in picked) + float(
        rng.uniform(-5, 5))


def rule_case(seed: int) -> str:
    from milp import Model, rules

    rng = np.random.default_rng(seed)
    kind = RULES[seed % len(RULES)]
    model = Model(f"case{seed}")
    xs = _columns(model, rng, int(rng.integers(1, 4)))
    ds = [model.add_binary(f"d{k}") for k in range(4)]
    zs = [model.add_column(f"z{k}", -100, 100) for k in range(3)]
    bounds = None if rng.random() < 0.7 else (-50.0, 60.0)
    meta = {"equations": (int(rng.integers(1, 80)),)} if rng.random() < 0.5 else None
    try:
        if kind == "product":
            rules.product(model, zs[0], ds[0], _affine(rng, xs), label="p", provenance="pv",
                          bounds=bounds, meta=meta)
        elif kind == "products":
            n = int(rng.integers(1, 4))
            rules.products(model, [(zs[i], ds[i], _affine(rng, xs)) for i in range(n)],
                           labels=[f"p{i}" for i in range(n)],
                           provenances=[f"pv{i}" for i in range(n)], meta=meta)
        elif kind == "product_all":
            k = int(rng.integers(1, 4))
            rules.product_all(model, zs[0], ds[:k], _affine(rng, xs), label="q",
                              bounds=bounds, tighten=bool(rng.random() < 0.5), meta=meta)
        elif kind == "product_alls":
            n = int(rng.integers(1, 4))
            rules.product_alls(model, [(zs[i], ds[:int(rng.integers(1, 4))], _affine(rng, xs))
                                       for i in range(n)],
                               labels=[f"q{i}" for i in range(n)],
                               provenances=[f"qv{i}" for i in range(n)], meta=meta)
        elif kind in ("rule19a", "rule19b"):
            fn = (rules.nonpositive_implies_off if kind == "rule19a"
                  else rules.nonnegative_implies_off)
            eps = None if rng.random() < 0.5 else float(rng.choice([0.0, 1e-3, 0.5]))
            fn(model, ds[0], _affine(rng, xs), label="e", provenance="ev", eps=eps,
               bounds=bounds, meta=meta)
        elif kind == "conditional_equality":
            rules.conditional_equality(model, zs[0], _affine(rng, xs),
                                       ds[:int(rng.integers(1, 4))], label="c", bounds=bounds,
                                       meta=meta)
        elif kind == "conditional_equalities":
            n = int(rng.integers(1, 4))
            rules.conditional_equalities(
                model, [(zs[i], _affine(rng, xs), ds[:int(rng.integers(1, 4))])
                        for i in range(n)],
                labels=[f"c{i}" for i in range(n)], provenances=[f"cv{i}" for i in range(n)],
                meta=meta)
        elif kind.startswith("piecewise"):
            _piecewise(model, rng, kind, meta)
        elif kind == "tangent_envelope":
            x = model.add_column("tx", 0, float(rng.uniform(1, 10)))
            y = model.add_column("ty", -10, 1e4)
            pts = np.sort(rng.uniform(0, model.bounds(x)[1], int(rng.integers(1, 6))))
            rules.tangent_envelope(model, x, y, lambda v: v * v, lambda v: 2 * v, pts,
                                   name="t", provenance="tv", meta=meta)
        elif kind == "forbid":
            k = int(rng.integers(1, 3))
            rules.forbid_combination(model, ds[:k], ds[k:k + int(rng.integers(0, 3))],
                                     label="f", provenance="fv", meta=meta)
    except Exception as exc:  # the error is part of the behaviour
        return hashlib.sha256(f"{type(exc).__name__}: {exc}".encode()).hexdigest()
    return model_digest(model)


def _piecewise(model, rng, kind, meta):
    from milp import rules

    shape = int(rng.integers(0, 3))
    g, g_inv = [(lambda v: v ** 1.5, lambda v: v ** (2 / 3)),
                (lambda v: v * v, math.sqrt),
                (lambda v: 1.0 + 2.0 * v, lambda v: (v - 1.0) / 2.0)][shape]
    x_max = float(rng.uniform(0.5, 20))
    n = int(rng.integers(1, 6))
    x = model.add_column("px", 0, x_max if rng.random() < 0.8 else x_max * 1.5)
    y = model.add_column("py", -1e3, 1e4)
    kwargs = {}
    if rng.random() < 0.5:
        kwargs["g_inverse"] = g_inv
    if rng.random() < 0.3:
        kwargs["eps"] = float(rng.choice([0.0, 1e-4, 1e-2]))
    if rng.random() < 0.3:
        kwargs["secant_cuts"] = True
    if kind == "piecewise_given":
        xs = np.sort(np.concatenate([[0.0, x_max], rng.uniform(0, x_max, n - 1)]))
        kwargs["breakpoints"] = xs
        if rng.random() < 0.5:
            kwargs["breakpoint_values"] = np.array([g(v) for v in xs])
    if kind == "piecewise_premade":
        kwargs["deltas"] = [model.add_binary(f"r{i}") for i in range(n)]
        kwargs["zs"] = [model.add_column(f"w{i}", 0, 0) for i in range(n)]
    if rng.random() < 0.3:
        kwargs["one_hot_meta"] = {"equations": (14,)}
    rules.piecewise_linear(model, x, y, g, x_max, n, name="g", provenance="gv", meta=meta,
                           **kwargs)


def rule_cases(n: int = 300):
    for seed in range(n):
        yield f"rule case {seed} ({RULES[seed % len(RULES)]})", rule_case(seed)


# -- root cuts -----------------------------------------------------------------------------------


def root_cuts(main_only: bool = False):
    import importlib

    from milp.mps import read_mps

    solve_module = importlib.import_module("milp.bnb.solve")  # the module, not milp.bnb.solve()

    folder = ROOT.parent / "shared" / "miplib3"
    names = [line.split()[0] for line in (folder / "solutions.txt").read_text().splitlines()
             if line.strip() and not line.startswith("#") and line.split()[-1] == "easy"]
    original = solve_module.add_root_cuts
    seen = []

    def recording(problem, *args, **kwargs):
        out = original(problem, *args, **kwargs)
        seen.append((problem.data, out))
        return out

    solve_module.add_root_cuts = recording
    try:
        for name in names:
            seen.clear()
            solve_module.solve(read_mps(folder / f"{name}.mps.gz"), node_limit=1,
                               progress_interval=None)
            h = hashlib.sha256()
            for before, out in seen[:1] if main_only else seen:
                a = out.problem.data.A.tocsr()
                m0 = before.A.shape[0]
                for i in range(m0, a.shape[0]):
                    lo, hi = a.indptr[i], a.indptr[i + 1]
                    h.update(a.indices[lo:hi].tobytes() + a.data[lo:hi].tobytes())
                h.update(out.problem.data.row_lower[m0:].tobytes())
                h.update(out.problem.data.row_upper[m0:].tobytes())
                h.update(repr((out.cuts, out.rounds, out.lp_solves, out.bound_before,
                               out.bound_after, out.gomory, out.gomory_dropped, out.mir,
                               out.mir_dropped)).encode())
            yield f"{name} ({seen[0][1].cuts if seen else 0} cuts)", h.hexdigest()
    finally:
        solve_module.add_root_cuts = original


def main_cuts():
    return root_cuts(main_only=True)


PARTS = {"models": golden_models, "rules": rule_cases, "cuts": root_cuts,
         "main-cuts": main_cuts}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--part", nargs="+", choices=list(PARTS), default=list(PARTS))
    ap.add_argument("--each", action="store_true", help="one digest per case")
    args = ap.parse_args()
    for part in args.part:
        total = hashlib.sha256()
        count = 0
        for name, digest in PARTS[part]():
            total.update(digest.encode())
            count += 1
            if args.each:
                print(f"  {digest[:16]}  {name}")
        print(f"{part}: {count} cases, sha256 {total.hexdigest()}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
