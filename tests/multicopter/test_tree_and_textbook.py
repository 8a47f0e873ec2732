"""`multicopter optimize --tree/--tree-json/--textbook` (issue 16 items 3 and 4)."""

from __future__ import annotations

import json

import pytest

from milp.bnb import BnbOptions, solve
from multicopter.assumptions import load_assumptions
from multicopter.catalog import load_catalog
from multicopter.cli import main
from multicopter.commands.optimize import paper_name, tree_file
from multicopter.formulation import TEST_CASES, Spec, build

QUIET = {"progress_interval": None}


def test_case_one_textbook_optimum_equals_the_default_solvers():
    """Test I at N_a = 4 in the compact layout (the paper layout's textbook search does not
    finish in minutes: see benchmarks/README.md): same optimum, more nodes."""
    objective, payload, _ = TEST_CASES["I"]
    model = build(load_catalog(None), load_assumptions(),
                  Spec(4, payload, objective, "compact")).model
    default = solve(model, **QUIET)
    textbook = solve(model, BnbOptions.textbook(**QUIET))
    assert default.status == textbook.status == "optimal"
    assert textbook.objective == pytest.approx(default.objective, rel=1e-9)
    assert textbook.nodes > default.nodes


def test_case_one_paper_layout_textbook_stopped_early_keeps_an_honest_bound():
    objective, payload, _ = TEST_CASES["I"]
    model = build(load_catalog(None), load_assumptions(),
                  Spec(4, payload, objective, "paper")).model
    default = solve(model, **QUIET)
    stopped = solve(model, BnbOptions.textbook(node_limit=20, record_tree=True, **QUIET))
    assert stopped.status == "node_limit" and stopped.nodes == 20
    assert stopped.bound <= default.objective + 1e-9
    counts = stopped.tree.counts()
    assert counts["open"] == stopped.stats["open_nodes"] > 0
    assert stopped.tree.processed == 20


def test_optimize_writes_one_tree_per_n_a(tmp_path, capsys):
    pytest.importorskip("matplotlib")
    png, js = tmp_path / "tree.png", tmp_path / "tree.json"
    assert main(["optimize", "--case", "I", "--actuators", "4", "6", "--layout", "compact",
                 "--textbook", "--no-ties", "--quiet", "--json", "--tree", str(png),
                 "--tree-json", str(js)]) == 0
    designs = {d["actuators"]: d for d in json.loads(capsys.readouterr().out)["designs"]}
    for n in (4, 6):
        assert (tmp_path / f"tree-{n}.png").read_bytes()[:4] == b"\x89PNG"
        data = json.loads((tmp_path / f"tree-{n}.json").read_text())
        assert (data["actuators"], data["layout"], data["textbook"]) == (n, "compact", True)
        assert data["status"] == designs[n]["status"] == "optimal"
        if data["refinements"] == 0:  # one solve: its nodes are the design's
            assert data["processed"] == designs[n]["nodes"]
        leaf = data["nodes"][data["incumbent"]["node"]]
        assert leaf["status"] == "integer" and leaf["on_incumbent_path"]
        # the raw incumbent, before polishing, is the reported MILP objective to the
        # integrality tolerance's slack
        assert data["incumbent"]["objective"] == pytest.approx(designs[n]["objective"],
                                                               rel=1e-4)
        # textbook branching is on single columns of the model (δ's, or general integers)
        names = {c["branch_column"] for c in data["nodes"] if c["branch_column"]}
        assert names and all(c.startswith(("delta", "x")) for c in names)
    assert not png.exists() and not js.exists()


def test_one_n_a_writes_the_file_itself(tmp_path, capsys):
    js = tmp_path / "t.json"
    assert main(["optimize", "--case", "I", "--actuators", "4", "--layout", "compact",
                 "--no-ties", "--quiet", "--tree-json", str(js)]) == 0
    data = json.loads(js.read_text())
    assert data["textbook"] is False and data["nodes"][0]["id"] == 0


@pytest.mark.parametrize("args, says", [
    (["--tree", "{tmp}/missing/t.png"], "does not exist"),
    (["--tree-json", "{tmp}/missing/t.json"], "does not exist"),
    (["--tree", "{tmp}/t.bmp"], "unknown file extension"),
    (["--textbook", "--solver", "oracle"], "--solver bnb"),
    (["--tree", "{tmp}/t.png", "--solver", "enumerate"], "--solver bnb"),
])
def test_optimize_refuses_a_bad_tree_request_before_any_solve(args, says, tmp_path, capsys,
                                                              monkeypatch):
    import multicopter.commands.optimize as command

    monkeypatch.setattr(command, "solve_many",
                        lambda *a, **k: (_ for _ in ()).throw(AssertionError("solved")))
    args = [a.replace("{tmp}", str(tmp_path)) for a in args]
    assert main(["optimize", "--case", "I", *args]) == 2
    err = capsys.readouterr().err.strip()
    assert says in err and len(err.splitlines()) == 1 and "Traceback" not in err


def test_tree_file_names_and_paper_names(tmp_path):
    assert tree_file("out/tree.png", 6, several=True).as_posix() == "out/tree-6.png"
    assert tree_file("out/tree.png", 6, several=False).as_posix() == "out/tree.png"
    assert paper_name("delta12<=0") == "δ12<=0" and paper_name("x17") == "x17"
    assert paper_name("delta1..delta4") == "δ1..δ4"
