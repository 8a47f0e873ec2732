"""Payload sweeps and Pareto fronts, checked against exhaustive enumeration; plots written.

MILP solves use the oracle (HiGHS); switch to solver="bnb" once the project's branch-and-bound
keeps up on these models.
"""

import json

import pytest

from multicopter.assumptions import paper_assumptions
from multicopter.catalog import paper_catalog
from multicopter.cli import main
from multicopter.commands.catalog import template_catalog
from multicopter.constraints import DesignLimits
from multicopter.design import objective
from multicopter.errors import UserInputError
from multicopter.formulation import Spec
from multicopter.limit_checks import admissible_designs, best_within_limits
from multicopter.sweep import exact_front, pareto_front, parse_grid, payload_sweep, plot_sweep

A = paper_assumptions()
PAPER = paper_catalog()


def test_grid():
    assert parse_grid("0:2:0.25") == [0.0, 0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0]
    assert parse_grid("0:1:0.3") == [0.0, 0.3, 0.6, 0.9]  # 1.0 is off the grid
    assert parse_grid("0:0.3:0.1") == [0.0, 0.1, 0.2, 0.3]  # 0.3 is on it despite rounding
    assert parse_grid("1.5") == [1.5]
    assert parse_grid("1:1:0.5") == [1.0]
    for bad in ("0:2", "a:2:1", "0:2:0", "2:1:0.5", "-1:2:1", "0:inf:1", "0:1e6:1e-3"):
        with pytest.raises(UserInputError, match="--payload"):
            parse_grid(bad)


def test_sweep_equals_enumeration_per_point_and_plots(tmp_path):
    limits = DesignLimits(max_price_usd=250.0)
    sweep = payload_sweep(PAPER, A, [0.0, 1.5], [4, 8], "flight-time", layout="paper",
                          solver="oracle", limits=limits)
    assert [(r.spec.payload_kg, r.spec.n_actuators) for r in sweep.results] == [
        (0.0, 4), (0.0, 8), (1.5, 4), (1.5, 8)]
    for r in sweep.results:
        opt, ties = best_within_limits(PAPER, A, r.spec)
        if opt is None:
            assert r.status == "infeasible" and r.design is None
            continue
        assert r.status == "optimal"
        assert r.design in {opt.components} | {t.components for t in ties}
        assert r.point.price_usd <= 250.0
    assert any(r.status == "infeasible" for r in sweep.results)  # N_a 8 cannot cost <= 250
    rows = sweep.table()
    assert rows[0][:2] == [0.0, 4] and rows[0][-1] == "optimal"
    out = plot_sweep(sweep, tmp_path / "sweep.png")
    assert out.stat().st_size > 1000


def test_enumerate_solver_honours_the_limits():
    limits = DesignLimits(max_time_constant_s=0.08)
    sweep = payload_sweep(PAPER, A, [0.0, 0.5], [4, 6], "flight-time", solver="enumerate",
                          limits=limits)
    for r in sweep.results:
        assert r.point.time_constant_s <= 0.08
        assert r.design == best_within_limits(PAPER, A, r.spec)[0].components


def test_exact_front_is_the_non_dominated_set():
    designs = admissible_designs(PAPER, A, 6, 0.5, None)
    objs = ("flight-time", "price")
    f1, f2 = (objective(o).value for o in objs)
    front = exact_front(designs, objs)
    members = [d for g in front for d in g]
    assert len(front) >= 3

    def dominates(a, b):
        return f1(a) <= f1(b) and f2(a) <= f2(b) and (f1(a) < f1(b) or f2(a) < f2(b))

    for d in designs:
        dominated = any(dominates(e, d) for e in designs)
        assert dominated == (d not in members), d.components
    for g in front:  # ties share their values
        assert len({(f1(d), f2(d)) for d in g}) == 1


@pytest.mark.parametrize("catalog,layout,limits,objs", [
    (template_catalog(), "consistent", None, ("time-constant", "price")),
    (PAPER, "paper", DesignLimits(min_flight_time_min=50.0), ("flight-time", "price")),
], ids=["template", "paper-min-flight-time"])
def test_pareto_front_equals_enumerations(catalog, layout, limits, objs):
    front = pareto_front(catalog, A, objs, 4, 0.0, layout=layout, solver="oracle",
                         limits=limits)
    assert front.agrees, front.differences()
    assert len(front.points) == len(front.exact) >= 2
    assert front.solves == 2 * len(front.points) + 1
    if limits is not None:
        assert all(p.point.flight_time_min >= 50.0 for p in front.points)
    # enumerate solver: the exact front itself
    same = pareto_front(catalog, A, objs, 4, 0.0, layout=layout, solver="enumerate",
                        limits=limits)
    assert [p.design for p in same.points] == [g[0].components for g in front.exact]


def test_pareto_rejects_bad_objectives():
    with pytest.raises(UserInputError, match="--objectives"):
        pareto_front(PAPER, A, ("price", "price"), 4)
    with pytest.raises(UserInputError, match="--objectives"):
        pareto_front(PAPER, A, ("price",), 4)


def test_sweep_command_json_and_plot(tmp_path, capsys):
    plot = tmp_path / "s.png"
    rc = main(["sweep", "--payload", "0:1:1", "--actuators", "4", "--solver", "oracle",
               "--objective", "time-constant", "--max-price", "260", "--json", "--plot",
               str(plot)])
    assert rc == 0
    out = capsys.readouterr()
    data = json.loads(out.out)
    assert data["objective_name"] == "time-constant"
    assert data["limits"] == {"max_price_usd": 260.0, "max_hover_throttle": 1.0}
    assert [p["payload_kg"] for p in data["points"]] == [0.0, 1.0]
    for p in data["points"]:
        spec = Spec(4, p["payload_kg"], "time-constant", "paper",
                    DesignLimits(max_price_usd=260.0, max_hover_throttle=1.0))
        opt, ties = best_within_limits(PAPER, A, spec)
        assert (p["propeller"], p["motor"], p["battery"]) in (
            {opt.components} | {t.components for t in ties})
    assert "[2/2, " in out.err and "] payload 1.00 kg, N_a 4: optimal (" in out.err
    assert plot.stat().st_size > 1000


def test_pareto_command_json_and_plot(tmp_path, capsys):
    folder = tmp_path / "cat"
    assert main(["catalog", "--template", str(folder)]) == 0
    capsys.readouterr()
    plot = tmp_path / "p.png"
    rc = main(["pareto", "--objectives", "flight-time", "price", "--catalog", str(folder),
               "--layout", "consistent", "--solver", "oracle", "--json", "--quiet",
               "--plot", str(plot)])
    assert rc == 0
    out = capsys.readouterr()
    data = json.loads(out.out)
    assert data["agrees"] is True and data["fronts"][0]["differences"] == []
    assert out.err == ""
    assert plot.stat().st_size > 1000


def test_text_tables_name_the_components(capsys):
    """Issue 17 item 5: the numbers in a sweep or Pareto table come with the catalog's names."""
    assert main(["sweep", "--payload", "0:1:1", "--actuators", "4", "--objective",
                 "flight-time", "--solver", "enumerate", "--quiet"]) == 0
    out = capsys.readouterr().out
    assert "flight time [min]" in out and "components:" in out
    assert f"propeller 4: {PAPER.propeller(4).name}" in out
    assert main(["pareto", "--objectives", "flight-time", "price", "--actuators", "4",
                 "--solver", "enumerate", "--quiet"]) == 0
    out = capsys.readouterr().out
    legend = out[out.index("components:"):].splitlines()
    assert f"  motor 1: {PAPER.motor(1).name}" in legend
