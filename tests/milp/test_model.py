"""The labeled model: building, array exports, interval bounds, solution checks."""

import math

import numpy as np
import pytest

from milp import Kind, Model, ModelError, SolutionViolationError, UnboundedExpressionError


def small_model() -> Model:
    m = Model("small")
    x = m.add_column("x", 0, 5, description="a length [m]")
    y = m.add_column("y", -1, 2, kind="integer")
    d = m.add_binary("d")
    m.add_row(x + 2 * y - 3, "==", d, label="balance", provenance="eq. 1")
    m.add_range(x - y, -1, 4, label="window", provenance="eq. 2")
    m.add_row(x, ">=", 1, label="floor", provenance="eq. 3")
    m.set_objective(x + y + 1)
    return m


def test_columns_by_name_and_index_both_ways():
    m = small_model()
    assert [m.index(n) for n in ("x", "y", "d")] == [0, 1, 2]
    assert [m.column_name(j) for j in range(3)] == ["x", "y", "d"]
    assert m.column("d").kind is Kind.BINARY
    assert m.column("x").description == "a length [m]"


def test_senses_and_rhs():
    m = small_model()
    assert [r.sense for r in m.rows()] == ["==", "range", ">="]
    assert m.row("balance").rhs == 3.0
    assert m.row("balance").provenance == "eq. 1"


def test_matrix_export():
    mf = small_model().matrix()
    np.testing.assert_array_equal(mf.A.toarray(), [[1, 2, -1], [1, -1, 0], [1, 0, 0]])
    np.testing.assert_array_equal(mf.row_lower, [3, -1, 1])
    np.testing.assert_array_equal(mf.row_upper, [3, 4, math.inf])
    np.testing.assert_array_equal(mf.integrality, [0, 1, 1])
    assert mf.c0 == 1.0


def test_pure_form_is_equivalent_to_the_rows():
    m = small_model()
    pf = m.pure_form(include_bounds=True)
    rng = np.random.default_rng(0)
    for _ in range(500):
        x = rng.uniform(-2, 6, size=3)
        pure_ok = bool(np.all(pf.A @ x <= pf.b + 1e-12))
        model_ok = not m.violations(x, tol=0, int_tol=1.0)
        assert pure_ok == model_ok
    # each equality became two rows
    assert sum(1 for i, _ in pf.origin if i == 0) == 2


def test_mixed_form_keeps_equalities_apart():
    mx = small_model().mixed_form()
    assert mx.A_eq.shape == (1, 3) and mx.eq_origin == [0]
    assert mx.A_ub.shape == (3, 3)


def test_interval_bounds_and_unbounded_error():
    m = small_model()
    x, y, d = (m.var(n) for n in "xyd")
    assert m.bounds_of(x - 2 * y + 3 * d + 1) == (0 - 4 + 0 + 1, 5 + 2 + 3 + 1)
    z = m.add_column("z", 0, math.inf)
    with pytest.raises(UnboundedExpressionError, match="'z'"):
        m.bounds_of(x + z, context="rule 1 for w")


def test_check_names_the_violated_row():
    m = small_model()
    with pytest.raises(SolutionViolationError, match="balance"):
        m.check([1.0, 0.0, 0.0])
    m.check([1.0, 1.0, 0.0])


def test_bad_input_errors():
    m = Model()
    m.add_column("x", 0, 1)
    with pytest.raises(ModelError, match="duplicate column"):
        m.add_column("x")
    with pytest.raises(ModelError, match="above upper"):
        m.add_column("w", 2, 1)
    with pytest.raises(ModelError, match="whitespace"):
        m.add_column("a b")
    m.add_row(m.var("x"), "<=", 1, label="r")
    with pytest.raises(ModelError, match="duplicate row"):
        m.add_row(m.var("x"), "<=", 1, label="r")
    with pytest.raises(ModelError, match="sense"):
        m.add_row(m.var("x"), "<", 1, label="s")


def test_quadratic_objective_is_symmetrised():
    m = Model()
    x = m.add_column("x", -1, 1)
    y = m.add_column("y", -1, 1)
    m.set_objective(x + y, quadratic={(0, 1): 2.0})
    assert m.matrix().Q.toarray().tolist() == [[0, 1], [1, 0]]
    assert m.objective_value([1.0, 2.0]) == pytest.approx(3 + 2 * 1 * 2)


def test_set_column_bounds_changes_all_or_nothing():
    m = small_model()
    x, y = m.var("x"), m.var("y")
    assert m.matrix().col_lower.tolist() == [0.0, -1.0, 0.0]
    m.set_column_bounds([x, y], [1.0, 0.0], [2.0, 1.0])
    assert (m.bounds(x), m.bounds(y)) == ((1.0, 2.0), (0.0, 1.0))
    with pytest.raises(ModelError, match="column 'y': lower bound 3.0 above upper bound 1.0"):
        m.set_column_bounds([x, y], [0.0, 3.0], [4.0, 1.0])
    assert (m.bounds(x), m.bounds(y)) == ((1.0, 2.0), (0.0, 1.0))
    assert m.kinds([x, "y", 2]) == [Kind.CONTINUOUS, Kind.INTEGER, Kind.BINARY]
    assert m.matrix().col_lower.tolist() == [1.0, 0.0, 0.0]  # the cached arrays are redone


def test_bulk_assembly_pauses_the_collector_and_leaves_what_it_made_to_the_oldest_generation():
    import gc

    from milp.model import bulk_assembly

    assert gc.isenabled()
    gc.collect()
    with bulk_assembly():
        assert not gc.isenabled()
        with bulk_assembly():  # nested: leaves it as it found it
            pass
        assert not gc.isenabled()
        made = [[k] for k in range(50_000)]  # tracked containers, all alive
        assert gc.get_count()[0] >= 50_000
    assert gc.isenabled()
    # Not in the youngest generation: the next collection there does not traverse them.
    assert gc.get_count()[0] < 1_000
    assert len(gc.get_objects(generation=0)) < 1_000
    assert any(o is made for o in gc.get_objects(generation=2))
    try:
        with bulk_assembly():
            raise ValueError("a failed build")
    except ValueError:
        pass
    assert gc.isenabled()
