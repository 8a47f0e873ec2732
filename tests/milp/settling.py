"""Comparing an answer with the oracle's, which is not ground truth."""

from __future__ import annotations


def disagreement(model, ours, oracle, rel_tol: float = 1e-6) -> str | None:
    """None when our answer agrees with the oracle's, or when the settlement of their
    disagreement (:func:`milp.oracle.settle`: each point's row check, a better checked
    point, an independent highspy solve) finds ours right; else what it found.

    The oracle (scipy.optimize.milp) is not ground truth: a test that compares against it
    fails only when the checks do not back our answer.
    """
    from milp.oracle import settle

    settlement = settle(model, {"bnb": ours, "oracle": oracle}, rel_tol=rel_tol)
    if settlement.agree or "bnb" in settlement.right:
        if not settlement.agree:
            print(f"\n{model.name}: the oracle was wrong: {settlement.describe()}")
        return None
    return settlement.describe()
