"""The search-tree record (BnbOptions.record_tree), its JSON and picture, and --textbook."""

from __future__ import annotations

import json
import math
import sys

import numpy as np
import pytest

from milp import LinExpr, Model
from milp.bnb import BnbOptions, solve
from milp.bnb.options import TEXTBOOK
from milp.bnb.record import NODE_KEYS, NODE_STATUSES
from milp.cli import main
from milp.mps import write_mps

QUIET = {"progress_interval": None}


def knapsack(values, weights, capacity) -> Model:
    m = Model("knapsack")
    xs = [m.add_binary(f"x{i}") for i in range(len(values))]
    m.add_row(LinExpr.sum(w * x for w, x in zip(weights, xs, strict=True)), "<=", capacity,
              label="capacity")
    m.set_objective(LinExpr.sum(v * x for v, x in zip(values, xs, strict=True)), "maximize")
    return m


def hard_knapsack(n: int = 14, seed: int = 2) -> Model:
    rng = np.random.default_rng(seed)
    w = rng.integers(20, 60, n)
    v = w + rng.integers(-3, 4, n)
    return knapsack(v.tolist(), w.tolist(), int(w.sum() // 2) + 0.5)


def mixed() -> Model:
    """min −x − y over integers x, y and a continuous z, with an equality: a child of the root
    is proven empty by propagation alone (no LP)."""
    m = Model("mixed")
    x = m.add_column("x", 0, 3, kind="integer")
    y = m.add_column("y", 0, 3, kind="integer")
    z = m.add_column("z", 0, 1)
    m.add_row(2 * x + 2 * y + z, "==", 3, label="e")
    m.add_row(x - y + 0.5 * z, ">=", 0.2, label="f")
    m.set_objective(-x - y)
    return m


def one_hot() -> Model:
    """Choose one of 4 components per slot, with costs and a coupling mass row (minimise)."""
    m = Model("onehot")
    cost = [[5, 3, 8, 4], [2, 7, 6, 1], [4, 4, 2, 9]]
    mass = [[2, 4, 1, 3], [3, 1, 2, 5], [1, 2, 4, 2]]
    ds = []
    for s in range(3):
        row = [m.add_binary(f"d{s}_{k}") for k in range(4)]
        m.add_row(LinExpr.sum(row), "==", 1, label=f"one_of_4_slot{s}")
        ds.append(row)
    m.add_row(LinExpr.sum(mass[s][k] * ds[s][k] for s in range(3) for k in range(4)), "<=",
              6.5, label="mass")
    m.set_objective(LinExpr.sum(cost[s][k] * ds[s][k] for s in range(3) for k in range(4)))
    return m


MODELS = {"knapsack": hard_knapsack, "mixed": mixed, "one_hot": one_hot}


def check_tree(model: Model, result, tree_json: dict) -> None:
    """What every recorded tree must satisfy, checked against the model and the result."""
    nodes = {n["id"]: n for n in tree_json["nodes"]}
    assert all(tuple(n) == NODE_KEYS for n in nodes.values())
    assert all(n["status"] in NODE_STATUSES for n in nodes.values())
    # Every node counted by the solve appears once, processed; the others were pruned
    # before their LP or left open.
    assert tree_json["processed"] == result.nodes
    assert sum(n["processed"] for n in nodes.values()) == result.nodes
    for n in nodes.values():
        if not n["processed"]:
            assert n["status"] == "open" or (n["status"] == "pruned" and not n["lp"])
    minimise = tree_json["sense"] == "minimize"
    assert minimise == (not model.maximize)
    integer_columns = {c.name for c in model.columns() if c.kind.value != "continuous"}
    children: dict[int, list[dict]] = {}
    for n in nodes.values():
        if n["id"] == 0:
            assert n["parent"] == -1 and n["depth"] == 0 and n["change"] is None
            continue
        parent = nodes[n["parent"]]
        children.setdefault(parent["id"], []).append(n)
        assert n["depth"] == parent["depth"] + 1
        assert parent["status"] == "branched"
        assert n["branch_column"] == parent["branched_on"]
        assert n["direction"] in ("down", "up", "group") and n["change"]
        if n["bound"] is not None and parent["bound"] is not None:
            # a child's bound is never weaker than its parent's
            if minimise:
                assert n["bound"] >= parent["bound"] - 1e-9
            else:
                assert n["bound"] <= parent["bound"] + 1e-9
    for n in nodes.values():
        assert (n["status"] == "branched") == (n["id"] in children)
        if n["status"] == "branched":
            assert len(children[n["id"]]) >= 2
        for name, value in n["fractional"].items():
            assert name in integer_columns
            assert abs(value - round(value)) > 1e-6
        if n["lp"] and n["status"] == "branched":
            assert n["fractional"] and not n["integral"]
        if n["status"] == "branched" and n["branch_kind"] == "column":
            assert n["branched_on"] in n["fractional"]
            kids = {c["direction"]: c["change"] for c in children[n["id"]]}
            value = n["fractional"][n["branched_on"]]
            assert kids == {"down": f"{n['branched_on']}<={math.floor(value):g}",
                            "up": f"{n['branched_on']}>={math.floor(value) + 1:g}"}
    inc = tree_json["incumbent"]
    if result.x is None:
        assert inc["node"] is None and inc["path"] == []
        return
    path = inc["path"]
    assert path[0] == 0 and path[-1] == inc["node"]
    assert all(nodes[b]["parent"] == a for a, b in zip(path, path[1:], strict=False))
    assert {k for k, n in nodes.items() if n["on_incumbent_path"]} == set(path)
    assert inc["objective"] == pytest.approx(result.objective, rel=1e-9, abs=1e-9)
    if inc["source"] == "integer":
        leaf = nodes[inc["node"]]
        assert leaf["status"] in ("integer", "branched") and leaf["integral"]
        assert leaf["objective"] == pytest.approx(result.objective, rel=1e-9, abs=1e-9)


@pytest.mark.parametrize("name", sorted(MODELS))
@pytest.mark.parametrize("textbook", [False, True], ids=["default", "textbook"])
def test_recorded_tree_is_consistent_with_the_model_and_the_result(name, textbook):
    model = MODELS[name]()
    opts = (BnbOptions.textbook if textbook else BnbOptions)(record_tree=True, **QUIET)
    r = solve(model, opts)
    assert r.status == "optimal" and r.tree is not None
    data = r.tree.to_json()
    check_tree(model, r, data)
    assert json.loads(json.dumps(data, allow_nan=False)) == data
    if textbook:
        # no heuristics: the incumbent comes from an integer leaf; one column per branching
        assert data["incumbent"]["source"] == "integer"
        leaf = data["nodes"][data["incumbent"]["node"]]
        assert leaf["status"] == "integer"
        assert all(n["branch_kind"] in (None, "column") for n in data["nodes"])


def test_textbook_branches_on_the_most_fractional_column():
    model = hard_knapsack()
    r = solve(model, BnbOptions.textbook(record_tree=True, **QUIET))
    branched = [n for n in r.tree.nodes.values() if n.status == "branched"]
    assert len(branched) > 3
    for n in branched:
        distance = {k: min(v - math.floor(v), math.ceil(v) - v) for k, v in n.fractional.items()}
        assert distance[n.branched_on] == pytest.approx(max(distance.values()), abs=1e-12)


def test_a_node_closed_by_propagation_is_infeasible_without_an_lp():
    r = solve(mixed(), record_tree=True, presolve=False, heuristics=False, cuts=False, **QUIET)
    closed = [n for n in r.tree.nodes.values() if n.reason == "propagation"]
    assert closed and all(n.status == "infeasible" and not n.lp and n.processed
                          and n.bound is None for n in closed)


def test_nodes_open_at_a_node_limit_are_recorded_as_open():
    model = hard_knapsack(30, seed=1)
    r = solve(model, BnbOptions.textbook(record_tree=True, node_limit=5, **QUIET))
    assert r.status == "node_limit" and r.nodes == 5
    data = r.tree.to_json()
    check_tree(model, r, data)
    opened = [n for n in data["nodes"] if n["status"] == "open"]
    assert opened and data["counts"]["open"] == len(opened) == r.stats["open_nodes"]
    assert all(n["reason"] == "limit" and not n["lp"] for n in opened)


def test_a_problem_the_presolve_proves_infeasible_is_a_root_without_an_lp():
    m = Model("odd")
    y = m.add_column("y", 0, 3, kind="integer")
    m.add_row(2 * y, "==", 1, label="two_y_is_one")
    m.set_objective(y)
    r = solve(m, record_tree=True, **QUIET)
    assert r.status == "infeasible"
    (root,) = r.tree.nodes.values()
    assert (root.status, root.reason, root.lp) == ("infeasible", "presolve", False)


def test_textbook_options():
    o = BnbOptions.textbook(time_limit=5)
    assert o.time_limit == 5
    assert (o.node_selection, o.branching) == ("best-bound", "most-fractional")
    assert not any((o.one_hot, o.heuristics, o.propagate, o.presolve, o.cuts, o.gomory_cuts,
                    o.mir_cuts, o.secant_cuts, o.reduced_cost_fixing, o.hints))
    assert o.detect_structure is False
    assert set(TEXTBOOK) < {f for f in BnbOptions.__dataclass_fields__}


@pytest.mark.parametrize("name", sorted(MODELS))
def test_textbook_optimum_equals_the_default_solvers(name):
    model = MODELS[name]()
    default = solve(model, **QUIET)
    textbook = solve(model, BnbOptions.textbook(**QUIET))
    assert default.status == textbook.status == "optimal"
    assert textbook.objective == pytest.approx(default.objective, rel=1e-9, abs=1e-9)
    assert textbook.bound == pytest.approx(textbook.objective, rel=1e-9, abs=1e-9)


# -- the command line ---------------------------------------------------------------------


@pytest.fixture
def knap_file(tmp_path):
    path = tmp_path / "knap.mps"
    write_mps(hard_knapsack(8, seed=2), path)
    return path


def test_cli_writes_the_tree_json_and_picture(knap_file, tmp_path, capsys):
    pytest.importorskip("matplotlib")
    png, js = tmp_path / "tree.png", tmp_path / "tree.json"
    assert main(["solve", str(knap_file), "--textbook", "--tree", str(png), "--tree-json",
                 str(js), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    data = json.loads(js.read_text())
    assert data["file"] == str(knap_file) and data["format"] == "milp.bnb tree v1"
    assert data["processed"] == out["nodes"]
    assert data["incumbent"]["objective"] == pytest.approx(out["objective"])
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_cli_textbook_solves_to_the_same_optimum(knap_file, capsys):
    assert main(["solve", str(knap_file), "--json"]) == 0
    default = json.loads(capsys.readouterr().out)
    assert main(["solve", str(knap_file), "--json", "--textbook"]) == 0
    textbook = json.loads(capsys.readouterr().out)
    assert textbook["objective"] == pytest.approx(default["objective"])
    assert textbook["nodes"] > default["nodes"]


@pytest.mark.parametrize("args, says", [
    (["--tree", "{tmp}/missing/tree.png"], "does not exist"),
    (["--tree", "{tmp}/tree.txt"], "unknown file ending"),
    (["--tree-json", "{tmp}/missing/tree.json"], "does not exist"),
    (["--tree", "{tmp}/tree.png", "--oracle"], "not available with --oracle"),
    (["--tree-json", "{tmp}/t.json", "--compare"], "not available with --compare"),
    (["--textbook", "--oracle"], "not available with --oracle"),
])
def test_cli_refuses_a_bad_tree_request_before_solving(args, says, knap_file, tmp_path,
                                                       capsys, monkeypatch):
    import milp.cli

    def no_solve(*a, **k):
        raise AssertionError("solved before the arguments were checked")

    monkeypatch.setattr(milp.cli, "solve_file", no_solve)
    args = [a.replace("{tmp}", str(tmp_path)) for a in args]
    assert main(["solve", str(knap_file), *args]) == 2
    err = capsys.readouterr().err.strip()
    assert says in err and len(err.splitlines()) == 1 and "Traceback" not in err


def test_cli_without_matplotlib_refuses_tree_before_solving(knap_file, tmp_path, capsys,
                                                            monkeypatch):
    import milp.cli

    monkeypatch.setattr(milp.cli, "solve_file",
                        lambda *a, **k: (_ for _ in ()).throw(AssertionError("solved")))
    monkeypatch.setitem(sys.modules, "matplotlib", None)  # import matplotlib fails
    assert main(["solve", str(knap_file), "--tree", str(tmp_path / "t.png")]) == 2
    err = capsys.readouterr().err.strip()
    assert "--tree" in err and "matplotlib" in err and len(err.splitlines()) == 1


def test_a_large_tree_is_drawn_cut_and_says_so(tmp_path):
    pytest.importorskip("matplotlib")
    from milp.treeplot import _notes, _shown_nodes, draw_tree

    r = solve(hard_knapsack(30, seed=1), BnbOptions.textbook(record_tree=True, node_limit=150,
                                                             **QUIET))
    assert len(r.tree) > 150
    shown, cut = _shown_nodes(r.tree, max_nodes=60, max_depth=30)
    assert cut is not None and len(shown) <= 60
    assert all(r.tree.nodes[k].depth <= cut for k in shown)
    notes = _notes(r.tree, shown, cut, {}, labels_cut=True)
    assert f"Left out: {len(r.tree) - len(shown)} of {len(r.tree)} nodes" in notes[0]
    out = draw_tree(r.tree, tmp_path / "big.svg", max_nodes=60)
    assert "Left out" in out.read_text()
