"""multicopter export: the exported files solve to the same optimum in HiGHS as in our solver.

"Our solver" is the project's branch-and-bound (``milp.bnb.solve``) on the in-memory model,
solved once per session with the other golden tests (``conftest.solve_paper_model``). The
exported file is read by ``highspy`` on its own (a separate reader of the MPS / LP text) and
solved with mip_rel_gap 0.
"""

import subprocess
import sys

import numpy as np
import pytest
import scipy.sparse as sp
from scipy.optimize import Bounds, LinearConstraint, milp
from solved_models import solve_paper_model

from milp.lpformat import write_lp
from milp.mps import write_mps
from multicopter.assumptions import paper_assumptions
from multicopter.catalog import paper_catalog
from multicopter.cli import main
from multicopter.formulation import TEST_CASES, Spec, build

highspy = pytest.importorskip("highspy")

CATALOG = paper_catalog()
ASSUMPTIONS = paper_assumptions()
REL = 1e-6


def spec_of(case: str, na: int, layout: str) -> Spec:
    objective, payload, _ = TEST_CASES[case]
    return Spec(na, payload, objective, layout)


def highs_optimum(path, model) -> tuple[float, dict[str, float]]:
    h = highspy.Highs()
    h.setOptionValue("output_flag", False)
    h.setOptionValue("mip_rel_gap", 0.0)
    status = h.readModel(str(path))
    # HiGHS warns (and drops the entries) when A has |a_ij| <= 1e-9; the N_a = 6 models do
    # (cos 90° = 6.1e-17 for the arm on the pitch axis, see the audit's tiny coefficients).
    tiny = bool(np.any(np.abs(model.matrix().A.data) <= 1e-9))
    expected = highspy.HighsStatus.kWarning if tiny else highspy.HighsStatus.kOk
    assert status == expected
    h.run()
    assert h.modelStatusToString(h.getModelStatus()) == "Optimal"
    names = list(h.getLp().col_names_)
    x = dict(zip(names, h.getSolution().col_value, strict=True))
    return h.getInfo().objective_function_value, x


def solved(case: str, na: int, layout: str):
    """The formulation and our branch-and-bound's optimum of one (test case, N_a, layout)."""
    form, ours, _ = solve_paper_model(spec_of(case, na, layout))
    return form, ours


def close(a: float, b: float) -> bool:
    return abs(a - b) <= REL * max(1.0, abs(a), abs(b))


@pytest.mark.parametrize("layout", ["paper", "consistent"])
@pytest.mark.parametrize("na", [4, 6, 8])
@pytest.mark.parametrize("case", ["I", "II", "III"])
def test_exported_mps_solves_to_our_optimum_in_highs(tmp_path, case, na, layout):
    form, ours = solved(case, na, layout)
    path = tmp_path / "model.mps"
    write_mps(form.model, path)
    value, x = highs_optimum(path, form.model)
    assert close(value, ours.objective), (value, ours.objective)
    # HiGHS's point is a design of the same model (it may be a tie of ours)
    point = np.array([x[n] for n in form.model.column_names])
    form.model.check(point, tol=1e-6)
    assert close(form.model.objective_value(point), ours.objective)


@pytest.mark.parametrize(("case", "na", "layout"),
                         [("I", 4, "paper"), ("III", 6, "consistent"), ("II", 8, "paper")])
def test_exported_lp_solves_to_our_optimum_in_highs(tmp_path, case, na, layout):
    form, ours = solved(case, na, layout)
    path = tmp_path / "model.lp"
    write_lp(form.model, path)
    value, x = highs_optimum(path, form.model)
    assert close(value, ours.objective), (value, ours.objective)
    # the LP names of the paper's columns are unchanged (x49, delta12: legal in LP format)
    assert set(x) == set(form.model.column_names)
    point = np.array([x[n] for n in form.model.column_names])
    form.model.check(point, tol=1e-6)


def test_npz_holds_the_model_and_the_pure_form_of_eq_10(tmp_path):
    out = tmp_path / "m.npz"
    # --allow-unflyable: the paper's model as printed, which `solved` builds
    assert main(["export", "--actuators", "4", "--case", "I", "--allow-unflyable",
                 "-o", str(out)]) == 0
    form, ours = solved("I", 4, "paper")
    mf = form.model.matrix()
    d = np.load(out)  # no pickled objects: allow_pickle stays False
    A = sp.csr_matrix((d["A_data"], d["A_indices"], d["A_indptr"]), shape=tuple(d["A_shape"]))
    assert (A != mf.A).nnz == 0
    assert list(d["col_names"]) == mf.col_names and list(d["row_names"]) == mf.row_names
    for key, ref in (("row_lower", mf.row_lower), ("row_upper", mf.row_upper), ("g", mf.c),
                     ("col_lower", mf.col_lower), ("col_upper", mf.col_upper),
                     ("integrality", mf.integrality)):
        assert np.array_equal(d[key], ref), key
    # the pure form alone (no bounds, no row sides): A x <= b with integrality is the model
    P = sp.csr_matrix((d["P_A_data"], d["P_A_indices"], d["P_A_indptr"]),
                      shape=tuple(d["P_A_shape"]))
    res = milp(d["g"], integrality=d["integrality"], bounds=Bounds(-np.inf, np.inf),
               constraints=[LinearConstraint(P, -np.inf, d["P_b"])],
               options={"mip_rel_gap": 0.0})
    assert res.status == 0
    assert close(res.fun + float(d["g0"]), ours.objective)
    assert d["P_origin"].shape == (P.shape[0], 2)
    assert "eqs. 32–39: time constant of (p1, m1, b1)" in d["row_provenance"][
        list(d["row_names"]).index("eq35[p1m1b1].r1")]


def test_cli_writes_each_format_and_says_what_it_wrote(tmp_path, capsys):
    columns = build(CATALOG, ASSUMPTIONS, Spec(4, 0.5, "price", "consistent")).model.num_columns
    for name in ("m.mps", "m.mps.gz", "m.lp"):
        assert main(["export", "--actuators", "4", "--objective", "price", "--payload", "0.5",
                     "--layout", "consistent", "-o", str(tmp_path / name)]) == 0
        line = capsys.readouterr().out.strip()
        assert line.startswith(f"wrote {tmp_path / name}")
        assert f"{columns} columns" in line and "x3" in line and "payload 0.5 kg" in line
    text = (tmp_path / "m.lp").read_text()
    for section in ("Minimize", "Subject To", "Bounds", "Binaries", "End"):
        assert f"\n{section}\n" in text
    # each row's provenance (and its label, rewritten for LP) as a comment before it
    assert ("\\ name eq35[p1m1b1].r1; eqs. 32–39: time constant of (p1, m1, b1)" in text)
    assert "\n eq35(p1m1b1).r1: x49 " in text
    assert "\\   x49: time constant of propeller 1, motor 1, battery 1" in text
    mps = (tmp_path / "m.mps").read_text()
    assert "eq35[p1m1b1].r1" in mps


MALFORMED = [
    (["export", "--actuators", "4", "--case", "I", "-o", "out.txt"], "unknown file extension .txt"),
    (["export", "--actuators", "4", "--case", "I", "--payload", "1", "-o", "m.mps"],
     "--case sets the objective and payload"),
    (["export", "--actuators", "4", "--case", "IV", "-o", "m.mps"], "--case: invalid choice"),
    (["export", "--actuators", "4", "-o", "m.mps"], "give --case I|II|III or --objective"),
    (["export", "--actuators", "5", "--case", "I", "-o", "m.mps"], "--actuators 5"),
    (["export", "--actuators", "4", "--case", "I", "-o", "nodir/m.mps"], "cannot write"),
    (["explain", "x9999", "--actuators", "4"], "nearest: x99"),
    (["audit", "--actuators", "4", "--layout", "diagonal"], "--layout: invalid choice"),
]


def _paths(tmp_path, args):
    return [str(tmp_path / a) if a.endswith((".txt", ".mps")) else a for a in args]


def exit_status(args) -> int:
    """``multicopter ARGS`` in this process (argparse's own errors exit from inside main)."""
    try:
        return main(args)
    except SystemExit as exc:
        return int(exc.code)


@pytest.mark.parametrize(("args", "needle"), MALFORMED)
def test_malformed_arguments_exit_2_with_one_line(tmp_path, capsys, args, needle):
    assert exit_status(_paths(tmp_path, args)) == 2
    out, err = capsys.readouterr()
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert needle in lines[0]
    assert out == ""


@pytest.mark.parametrize(("args", "needle"), [MALFORMED[0], MALFORMED[6]])
def test_the_installed_command_exits_2_with_one_line(tmp_path, args, needle):
    res = subprocess.run([sys.executable, "-m", "multicopter", *_paths(tmp_path, args)],
                         capture_output=True, text=True, timeout=120)
    assert res.returncode == 2
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0], res.stderr
    assert res.stdout == ""
