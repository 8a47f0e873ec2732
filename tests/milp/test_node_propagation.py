"""The rule that stops node propagation where it does not pay (milp.bnb.propagate.
NodePropagation): its verdicts, and a search that stops propagating with an honest bound."""

import itertools

from milp import LinExpr, Model
from milp.bnb import solve
from milp.bnb.propagate import JUDGED_AFTER_NODES, KEPT_FIXINGS_PER_NODE, NodePropagation


def judged(infeasible_at: int | None, fixings_per_node: int) -> bool:
    rule = NodePropagation()
    for k in range(JUDGED_AFTER_NODES):
        assert rule.wanted()  # every node is propagated until the verdict
        rule.record(k == infeasible_at, fixings_per_node)
    return rule.wanted()


def test_the_verdict():
    assert not judged(None, 0)
    assert not judged(None, int(KEPT_FIXINGS_PER_NODE) - 1)
    assert judged(None, int(KEPT_FIXINGS_PER_NODE))  # many fixings: it pays
    assert judged(JUDGED_AFTER_NODES - 1, 0)  # one node proved infeasible: it pays


def steiner_covering() -> Model:
    """MIPLIB's stein27: cover every line {a, b, c} (a + b + c = 0) of the affine space
    GF(3)³ by points; optimum 18. Propagation fixes about one point per node and proves
    nothing infeasible, and the tree is thousands of nodes."""
    points = list(itertools.product(range(3), repeat=3))
    m = Model("stein27")
    x = {p: m.add_binary("x" + "".join(map(str, p))) for p in points}
    lines = set()
    for a, b in itertools.combinations(points, 2):
        c = tuple((-u - v) % 3 for u, v in zip(a, b, strict=True))
        lines.add(tuple(sorted((a, b, c))))
    for k, line in enumerate(sorted(lines)):
        m.add_row(LinExpr.sum(x[p] for p in line), ">=", 1, label=f"line{k}")
    m.set_objective(LinExpr.sum(x.values()))
    return m


def test_a_search_that_stops_propagating_keeps_an_honest_bound():
    model = steiner_covering()
    assert model.matrix().m == 117
    ours = solve(model, node_limit=2 * JUDGED_AFTER_NODES, cuts=False)
    assert ours.status == "node_limit"
    assert ours.stats["node_propagation_stopped"] == 1
    assert ours.bound <= 18 <= ours.objective
