"""The paper's model from its exported MPS file alone (issue 14, item 3).

The file carries no branching priorities and no piecewise-linear records: `python -m milp
solve` must find the structure in the rows (milp/bnb/structure.py) and prove the optimum the
hinted in-process solve proves. A node limit makes a regression fail rather than hang (the
file took 4,485 nodes without reaching the optimum before the detection; it takes about 40).
"""

import pytest

from milp.bnb import solve
from milp.cli import solve_file
from milp.mps import read_mps
from multicopter.assumptions import paper_assumptions
from multicopter.catalog import paper_catalog
from multicopter.cli import main
from multicopter.constraints import DesignLimits
from multicopter.formulation import TEST_CASES, Spec, build

NODE_LIMIT = 300


@pytest.mark.parametrize(("case", "na"), [("I", 4), ("III", 4)])
def test_the_exported_model_is_solved_from_the_file_alone(tmp_path, capsys, case, na):
    path = tmp_path / f"{case}-{na}.mps"
    assert main(["export", "--actuators", str(na), "--case", case, "-o", str(path)]) == 0
    capsys.readouterr()
    back = read_mps(path)
    assert back.matrix().priority is None and back.structures == []
    objective, payload, _ = TEST_CASES[case]
    # export's default model: the paper's with the hover limit (--max-hover-throttle 1)
    form = build(paper_catalog(), paper_assumptions(),
                 Spec(na, payload, objective, "paper", DesignLimits(max_hover_throttle=1.0)))
    hinted = solve(form.model, progress_interval=None)
    _, plain = solve_file(str(path), node_limit=NODE_LIMIT, progress_interval=None)
    assert hinted.status == "optimal"
    assert plain.status == "optimal", plain.message
    assert plain.bound == pytest.approx(plain.objective, rel=1e-9)
    assert plain.objective == pytest.approx(hinted.objective, rel=1e-9)
    assert plain.stats["structure_priority_groups"] == 3  # propeller, motor, battery
    assert form.design_of(plain.x) == form.design_of(hinted.x)
