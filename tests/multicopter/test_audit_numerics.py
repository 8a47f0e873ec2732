"""multicopter audit --numerics / --plot and explain's f(x) (issue 16, items 5-7), checked
against the model's own matrix."""

import json
import sys
from collections import defaultdict

import numpy as np
import pytest

from multicopter.assumptions import paper_assumptions
from multicopter.audit import Explainer, equation_key, format_numerics, numerics
from multicopter.audit_plot import equation_runs, plot_pattern
from multicopter.catalog import paper_catalog
from multicopter.cli import main
from multicopter.formulation import Spec, build

CATALOG = paper_catalog()
ASSUMPTIONS = paper_assumptions()


@pytest.fixture(scope="module")
def form():
    return build(CATALOG, ASSUMPTIONS, Spec(4, 0.0, "flight-time", "paper"))


@pytest.fixture(scope="module")
def compact():
    # The compact layout: few booleans to probe, so the numerics (every probe, twelve LPs)
    # take a fraction of a second; its tightest M raises root bounds (power, inertias).
    return build(CATALOG, ASSUMPTIONS, Spec(4, 0.0, "flight-time", "compact"))


@pytest.fixture(scope="module")
def nm(compact):
    return numerics(compact)


@pytest.fixture(scope="module")
def paper_nm(form):
    return numerics(form, tighten=False)  # no probing: the ranges and flags only


def test_keys(nm):
    assert set(nm) == {"int_tol", "coefficient_limits", "ranges", "outside", "trickle",
                       "big_m"}
    assert nm["int_tol"] == 1e-6  # the branch-and-bound's (milp/bnb/options.py)
    assert set(nm["ranges"]) == {"overall", "by_equation", "by_block"}
    for part in ("matrix", "rhs", "bounds", "objective"):
        assert set(nm["ranges"]["overall"][part]) == {"count", "min_abs", "max_abs", "ratio"}
    assert set(nm["big_m"]) >= {"applications", "per_rule", "root_lp", "changed_rows",
                                "tightest_ranges", "tightest_outside"}
    assert set(nm["big_m"]["root_lp"]["flight-time"]) == {"column", "sense", "paper_M",
                                                          "tightest_M"}
    json.dumps(nm)  # JSON-ready
    assert "Coefficient ranges" in format_numerics(nm)


@pytest.mark.parametrize("which", ["paper", "compact"])
def test_ranges_per_equation_and_block_recomputed_from_A(which, form, compact, nm, paper_nm):
    form, nm = (form, paper_nm) if which == "paper" else (compact, nm)
    mf = form.model.matrix()
    A = mf.A.tocsr()
    rows_of = defaultdict(list)
    for i, label in enumerate(mf.row_names):
        rows_of[equation_key(label)].append(i)
    got = {e["key"]: e for e in nm["ranges"]["by_equation"]}
    assert set(got) == set(rows_of)
    for key, idx in rows_of.items():
        vals = np.abs(A[idx].data)
        vals = vals[vals > 0]
        assert got[key]["matrix"]["min_abs"] == vals.min()
        assert got[key]["matrix"]["max_abs"] == vals.max()
    csc = A.tocsc()
    for b in nm["ranges"]["by_block"]:
        block = form.layout.blocks[b["key"]]
        cols = [form.model.index(n) for n in block.names()]
        vals = np.abs(csc[:, cols].data)
        vals = vals[vals > 0]
        assert b["matrix"]["min_abs"] == (vals.min() if vals.size else None)
        assert b["matrix"]["max_abs"] == (vals.max() if vals.size else None)
    overall = np.abs(A.data[A.data != 0])
    assert nm["ranges"]["overall"]["matrix"]["max_abs"] == overall.max()


def test_flagged_coefficients_are_outside_and_all_are_listed(form, paper_nm):
    nm = paper_nm
    mf = form.model.matrix()
    A = mf.A.tocsr()
    lo, hi = nm["coefficient_limits"]
    mag = np.abs(A.data)
    assert len(nm["outside"]) == int(((mag > 0) & ((mag < lo) | (mag > hi))).sum()) > 0
    index = {label: i for i, label in enumerate(mf.row_names)}
    for e in nm["outside"]:
        a = A[index[e["row"]], form.model.index(e["column"])]
        assert a == e["value"] and not lo <= abs(a) <= hi
        assert e["equation"] == equation_key(e["row"])


def test_trickle_is_the_rows_own_numbers(compact, nm):
    form = compact
    mf = form.model.matrix()
    A = mf.A.tocsr()
    index = {label: i for i, label in enumerate(mf.row_names)}
    big_m_rows = sum(1 for r in compact.model.rows() if r.meta.get("M") is not None)
    assert 0 < nm["trickle"]["rows"] <= big_m_rows  # the big-M rows with a δ term
    for t in nm["trickle"]["worst"][:5]:
        i = index[t["row"]]
        assert t["rule"] is not None  # big-M rows only
        a_int = abs(A[i, form.model.index(t["integer_column"])])
        a_x = abs(A[i, form.model.index(t["column"])])
        assert t["trickle"] == pytest.approx(a_int * nm["int_tol"] / a_x)
    assert all(t["ratio"] > 1 for t in nm["trickle"]["flagged"])


def test_tightest_M_is_never_looser_and_its_root_bound_not_weaker(nm):
    apps = nm["big_m"]["applications"]
    moved = [a for a in apps if any(a[k] is not None and a[k] > a["m"] for k in ("m_on", "m_off"))
             or any(a[k] is not None and a[k] < a["M"] for k in ("M_on", "M_off"))]
    assert moved  # e.g. eq61: x6's column bound starts at 0, the probe lifts m
    for a in apps:
        for low in ("m_on", "m_off"):
            assert a[low] is None or a[low] >= a["m"]
        for high in ("M_on", "M_off"):
            assert a[high] is None or a[high] <= a["M"]
    raised = 0
    for objective, r in nm["big_m"]["root_lp"].items():
        assert r["sense"] == "minimize"
        paper, tight = r["paper_M"]["bound"], r["tightest_M"]["bound"]
        assert paper is not None and tight is not None, objective
        # Every tightened row implies the row as written (min sense: the bound cannot fall).
        assert tight >= paper - 1e-6 * max(1.0, abs(paper)), objective
        raised += tight > paper + 1e-6 * max(1.0, abs(paper))
    assert raised >= 1  # the compact layout's power and inertia bounds leave 0


def test_paper_layout_coefficients_above_1e5_are_eq60_region_booleans(form, paper_nm):
    assert paper_nm["big_m"] is None
    big = [e for e in paper_nm["outside"] if abs(e["value"]) > 1e5]
    assert big and {e["equation"] for e in big} == {"eq60"}
    assert {e["block"] for e in big} == {"n3_regions"}


def test_plot_writes_a_png(compact, tmp_path):
    pytest.importorskip("matplotlib")
    out = plot_pattern(compact, tmp_path / "pattern.png")
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_equation_runs_cover_the_rows_in_order(form):
    labels = form.model.matrix().row_names
    runs = equation_runs(labels)
    assert runs[0][1] == 0 and runs[-1][2] == len(labels)
    assert all(a[2] == b[1] and a[0] != b[0] for a, b in zip(runs, runs[1:], strict=False))
    assert {k for k, *_ in runs} >= {"eq60", "eq35", "eq20"}


def test_plot_checks_the_folder_first(tmp_path, capsys):
    code = main(["audit", "--actuators", "4", "--plot", str(tmp_path / "no" / "p.png")])
    assert code != 0
    assert "--plot" in capsys.readouterr().err
    assert main(["audit", "--actuators", "4", "--plot", str(tmp_path / "p.gif")]) != 0
    assert "unknown file extension" in capsys.readouterr().err


def test_plot_without_matplotlib_says_so_in_one_line(tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "matplotlib.figure", None)  # import fails
    assert main(["audit", "--actuators", "4", "--plot", str(tmp_path / "p.png")]) != 0
    err = capsys.readouterr().err.strip()
    assert "matplotlib" in err and len(err.splitlines()) == 1
    assert not (tmp_path / "p.png").exists()


def test_explain_rule_1_row(form):
    e = Explainer(form).explain("eq20[p1].r1")
    assert e["function"]["algebra"] == "401.234·x4"
    assert any("m = min f(x)" in d and "x4 ∈" in d for d in e["definitions"])


def test_explain_rule_4_rows_that_coincide(form):
    e = Explainer(form).explain("eq35[p1m1b1].r1")
    assert any(d.startswith("M̃ = max(0, −m) = 0") for d in e["definitions"])
    assert any(d.startswith("m̃ = min(0, −M)") for d in e["definitions"])
    (note,) = e["notes"]
    assert "coinciding rows" in note and "r1 = r2" in note


def test_explain_rule_19a_row_without_delta(form):
    e = Explainer(form).explain("eq60.lo1.r1")
    assert e["rule"] == "rule 19a" and e["algebra"] == "−x595 ≤ 0"
    assert e["function"]["algebra"] == "x595"
    assert any(n.startswith("ε = 0") for n in e["notes"])
    assert any(n.startswith("no δ term") for n in e["notes"])
    with_delta = Explainer(form).explain("eq60.lo5.r1")
    assert not any(n.startswith("no δ term") for n in with_delta["notes"])


def test_cli_numerics_json_and_text(capsys):
    assert main(["audit", "--actuators", "4", "--layout", "compact", "--numerics", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert set(out["numerics"]) >= {"ranges", "outside", "trickle", "big_m"}
    assert main(["audit", "--actuators", "4", "--layout", "compact", "--numerics"]) == 0
    text = capsys.readouterr().out
    assert "Coefficient ranges" in text and "Root LP bound under each" in text
