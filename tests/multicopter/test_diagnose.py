"""multicopter.diagnose: deliberately infeasible specifications, diagnosed in the paper's terms."""

import math

import pytest
from reworded import reworded_build

from milp import LinExpr, Model
from milp.oracle import solve
from multicopter.assumptions import paper_assumptions
from multicopter.catalog import paper_catalog
from multicopter.constraints import DesignLimits
from multicopter.design import enumerate_designs
from multicopter.diagnose import diagnose
from multicopter.formulation import Spec, build

CATALOG = paper_catalog()
ASSUMPTIONS = paper_assumptions()
DESIGNS_4 = enumerate_designs(CATALOG, ASSUMPTIONS, 4, 0.0)


def subset_is_infeasible(model: Model, rows: set[str], bounds: set[str]) -> bool:
    """Independent check: the rows (and bounds) alone, binaries' domains kept, via the oracle."""
    sub = Model("subset")
    for c in model.columns():
        keep = c.name in bounds or c.kind.value == "binary"
        sub.add_column(c.name, c.lower if keep else -math.inf, c.upper if keep else math.inf,
                       c.kind)
    for r in model.rows():
        if r.label in rows:
            sub.add_range(LinExpr(r.coefficients), r.lower, r.upper, label=r.label)
    return solve(sub, check=False).status == "infeasible"


@pytest.fixture(scope="module")
def tau_case():
    form = build(CATALOG, ASSUMPTIONS.replace(max_time_constant_s=0.03),
                 Spec(4, 0.0, "flight-time", "paper"))
    return form, diagnose(form)


def test_tau_max_below_every_design_names_eq_41_and_the_time_constant_rows(tau_case):
    form, d = tau_case
    assert d.infeasible
    fastest = min(DESIGNS_4, key=lambda p: p.time_constant_s)
    assert fastest.time_constant_ms > 30
    assert [c.key for c in d.conflicts if c.is_limit] == ["eq41"]
    assert d.equations == [13, 14, *range(32, 41)]
    (lim,) = d.limits
    assert lim.closest == pytest.approx(fastest.time_constant_ms)
    assert lim.design == fastest.components and not lim.met_by_exact_physics
    assert d.message == (
        "eq. 41 (τ ≤ τ_max = 0.03 s) conflicts with eqs. 13–14, 32–40: the fastest design has "
        f"τ = {fastest.time_constant_ms:.1f} ms (propeller {fastest.propeller}, motor "
        f"{fastest.motor}, battery {fastest.battery})")


def test_a_reworded_provenance_changes_no_equation_of_the_diagnosis(tau_case, monkeypatch):
    """The conflict's equations come from the rows' meta, not their words."""
    _, d = tau_case
    form = reworded_build(monkeypatch, CATALOG, ASSUMPTIONS.replace(max_time_constant_s=0.03),
                          Spec(4, 0.0, "flight-time", "paper"))
    again = diagnose(form)
    assert again.equations == d.equations == [13, 14, *range(32, 41)]
    assert [(c.key, c.equations) for c in again.conflicts] == \
        [(c.key, c.equations) for c in d.conflicts]


def test_the_tau_conflict_is_infeasible_and_irreducible_by_equation(tau_case):
    form, d = tau_case
    rows = {r for c in d.conflicts for r in c.rows}
    bounds = {b for c in d.conflicts for b in c.bounds}
    assert bounds == set()  # the rows alone conflict (the derived bounds were dropped first)
    assert subset_is_infeasible(form.model, rows, bounds)
    for c in d.conflicts:  # dropping any one equation makes it feasible
        assert not subset_is_infeasible(form.model, rows - set(c.rows), bounds), c.key


def test_json_of_a_diagnosis(tau_case):
    _, d = tau_case
    j = d.to_json()
    assert j["infeasible"] and j["message"] == d.message
    assert j["equations"] == d.equations
    assert j["limits"][0]["label"] == "eq41" and j["limits"][0]["unit"] == "ms"
    assert {c["key"] for c in j["conflicts"]} == {"eq13", "eq14", "eq35", "eq40", "eq41"}
    assert j["iis"]["irreducible"] == "groups" and "eq41" in j["iis"]["rows"]


def test_a_minimum_flight_time_of_100_min():
    form = build(CATALOG, ASSUMPTIONS,
                 Spec(4, 0.0, "flight-time", "paper",
                      limits=DesignLimits(min_flight_time_min=100.0)))
    d = diagnose(form)
    longest = max(DESIGNS_4, key=lambda p: p.flight_time_min)
    assert d.infeasible and [lim.label for lim in d.limits] == ["limit_min_flight_time"]
    assert d.limits[0].closest == pytest.approx(longest.flight_time_min)
    assert d.message.startswith("limit_min_flight_time (flight time ≥ 100 min) conflicts with "
                                "eqs. 13–14, 16–17, 19–21")
    assert f"the longest flight time of any design is {longest.flight_time_min:.1f} min" in \
        d.message


def test_t_f_of_eqs_70_71_above_every_design():
    # eq. 71 goes through the piecewise-linear n³ of eq. 60; a coarse consistent layout keeps
    # the MILP tests quick (the paper layout gives the same equations, in about 15 s).
    coarse = ASSUMPTIONS.replace(required_flight_time_min=100.0, pwl_regions_n3=20,
                                 pwl_regions_arm_distance=8)
    d = diagnose(build(CATALOG, coarse, Spec(4, 0.0, "flight-time", "consistent")))
    assert [lim.label for lim in d.limits] == ["eq71"]
    assert {60, 61, 62, 63, 66, 67, 68, 69, 70} <= set(d.equations)
    assert d.message.startswith("eq. 71 (flight time ≥ T_F = 100 min, i.e. x20 ≥ x19) "
                                "conflicts with eqs. ")
    assert "60–70" in d.message and "62.5 min" in d.message


def test_two_limits_that_only_conflict_together():
    limits = DesignLimits(max_time_constant_s=0.045, min_flight_time_min=55.0)
    ok_tau = [p for p in DESIGNS_4 if p.time_constant_s <= 0.045]
    ok_ft = [p for p in DESIGNS_4 if p.flight_time_min >= 55.0]
    assert ok_tau and ok_ft and not set(map(id, ok_tau)) & set(map(id, ok_ft))
    d = diagnose(build(CATALOG, ASSUMPTIONS, Spec(4, 0.0, "flight-time", "paper",
                                                  limits=limits)))
    by = {lim.label: lim for lim in d.limits}
    assert set(by) == {"limit_max_time_constant", "limit_min_flight_time"}
    assert by["limit_min_flight_time"].closest == pytest.approx(
        max(p.flight_time_min for p in ok_tau))
    assert by["limit_max_time_constant"].closest == pytest.approx(
        min(p.time_constant_ms for p in ok_ft))
    assert " conflict with " in d.message and "among the designs that meet" in d.message


def test_a_feasible_problem_has_nothing_to_diagnose():
    d = diagnose(build(CATALOG, ASSUMPTIONS, Spec(4, 0.0, "price", "paper")))
    assert not d.infeasible and d.iis is None and "feasible" in d.message
    assert d.to_json()["conflicts"] == []
