"""HighsBackend.solve: the HiGHS calls of the paths the search rarely takes, in order.

A real ``highspy.Highs`` object does the work; only the model statuses it reports are
scripted, to reach "infeasible or unbounded" and the statuses we have no name for.
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp

from milp.relax import DUAL_SIMPLEX, PRIMAL_SIMPLEX, HighsBackend, LPData

highspy = pytest.importorskip("highspy")
MS = highspy.HighsModelStatus


class Scripted:
    """The real object, recording each call; ``getModelStatus`` answers from a script."""

    def __init__(self, h, statuses):
        self._h = h
        self._statuses = list(statuses)
        self.calls: list[tuple] = []

    def __getattr__(self, name):
        real = getattr(self._h, name)

        def call(*args):
            self.calls.append((name, *[a if isinstance(a, (int, float, str)) else "…"
                                       for a in args]))
            if name == "getModelStatus":
                return self._statuses.pop(0)
            return real(*args)

        return call


def backend(statuses) -> tuple[HighsBackend, Scripted]:
    """A backend for min x + y s.t. x + y >= 1, 0 <= x, y <= 3, its object scripted."""
    data = LPData(sp.csr_matrix(np.array([[1.0, 1.0]])), np.array([1.0]), np.array([np.inf]),
                  np.array([1.0, 1.0]), np.zeros(2), np.full(2, 3.0))
    b = HighsBackend(data)
    b._h = Scripted(b._h, statuses)
    return b, b._h


def cold(strategy: int, presolve: str) -> list[tuple]:
    """The calls of HighsBackend._cold_solve."""
    return [("clearSolver",), ("setOptionValue", "presolve", presolve),
            ("setOptionValue", "simplex_strategy", strategy), ("run",),
            ("setOptionValue", "simplex_strategy", DUAL_SIMPLEX),
            ("setOptionValue", "presolve", "choose"), ("getModelStatus",), ("getInfo",)]


def test_infeasible_or_unbounded_then_unknown_is_solved_cold_until_decided() -> None:
    b, h = backend([MS.kUnboundedOrInfeasible, MS.kUnknown, MS.kUnknown, MS.kOptimal])
    r = b.solve(np.zeros(2), np.full(2, 3.0))
    assert r.status == "optimal" and r.objective == pytest.approx(1.0)
    assert h.calls == [("run",), ("getModelStatus",), ("getInfo",),
                       *cold(PRIMAL_SIMPLEX, "off"), *cold(DUAL_SIMPLEX, "choose"),
                       *cold(PRIMAL_SIMPLEX, "off"),
                       ("getSolution",), ("getBasicVariables",), ("getBasis",)]
    assert b._current_warm is r.warm


def test_a_status_never_decided_is_an_error_with_highs_words() -> None:
    b, h = backend([MS.kUnknown, MS.kUnknown, MS.kUnknown])
    first = b.solve(np.zeros(2), np.full(2, 3.0))
    assert first.status == "error"
    assert first.message == b._h._h.modelStatusToString(MS.kUnknown)
    assert h.calls == [("run",), ("getModelStatus",), ("getInfo",),
                       *cold(DUAL_SIMPLEX, "choose"), *cold(PRIMAL_SIMPLEX, "off"),
                       ("modelStatusToString", "…")]
    assert b._current_warm is None


def test_a_strict_solve_with_a_time_limit_sets_and_restores_its_options() -> None:
    b, h = backend([MS.kOptimal])
    r = b.solve(np.array([0.5, 0.0]), np.full(2, 3.0), cost=np.array([1.0, 2.0]),
                time_limit=5.0, strict=True)
    assert r.status == "optimal" and r.objective == pytest.approx(1.0)
    names = [c[0] if c[0] != "setOptionValue" else c[:2] for c in h.calls]
    assert names == [
        "clearSolver", ("setOptionValue", "presolve"),
        ("setOptionValue", "primal_feasibility_tolerance"), "changeColsBounds",
        "changeColsCost", "getRunTime", ("setOptionValue", "time_limit"), "run",
        ("setOptionValue", "presolve"), ("setOptionValue", "primal_feasibility_tolerance"),
        "getModelStatus", "getInfo", "getSolution", "getBasicVariables", "getBasis"]
    assert h.calls[2][2] == 1e-10 and h.calls[9][2] == 1e-7
    assert h.calls[1][2] == "off" and h.calls[8][2] == "choose"
