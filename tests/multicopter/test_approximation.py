"""`multicopter approximation`: the paper's Fig. 3 on the built model (issue 16 item 2)."""

from __future__ import annotations

import json
import sys

import numpy as np
import pytest

from milp import rules
from multicopter.approximation import approximation, format_approximation
from multicopter.assumptions import load_assumptions
from multicopter.catalog import paper_catalog
from multicopter.cli import main
from multicopter.design import hover_table
from multicopter.formulation import Spec, approximated_functions, build
from tests.multicopter.wide_catalogs import wide_catalog

EXACT_G = {"n3": lambda x: np.asarray(x, dtype=float) ** 1.5,
           "roll": lambda x: np.asarray(x, dtype=float) ** 2,
           "pitch": lambda x: np.asarray(x, dtype=float) ** 2}
"""g written out here, not taken from the model."""


def _family(name: str) -> str:
    return name if name == "n3" else name.rstrip("0123456789")


_BUILT: dict[tuple, object] = {}


def _form(layout: str, n_actuators: int = 4, payload: float = 0.0, catalog=None):
    key = (layout, n_actuators, payload, id(catalog))
    if key not in _BUILT:
        _BUILT[key] = build(catalog or paper_catalog(), load_assumptions(),
                            Spec(n_actuators, payload, "flight-time", layout))
    return _BUILT[key]


def _run_json(capsys, *argv: str) -> dict:
    assert main(["approximation", *argv, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_json_has_the_regions_and_designs_of_the_issue(capsys):
    data = _run_json(capsys, "--function", "n3", "--actuators", "4", "--case", "I")
    assert data["kind"] == "regions" and data["lines"] == "secants"
    assert data["layout"] == "paper" and data["x_column"] == "x5" and data["y_column"] == "x6"
    assert len(data["regions"]) == data["n_regions"] == 230  # Table 4's n³ regions
    for r in data["regions"]:
        assert {"x_low", "x_high", "slope", "intercept", "max_error"} <= set(r)
    assert len(data["designs"]) == 4 * 3 * 4
    for d in data["designs"]:
        assert {"propeller", "motor", "battery", "x", "g_exact", "g_approx", "region"} <= set(d)
    # the designs' x are their hover n² (eqs. 20–22) at N_a = 4, no payload
    n2 = hover_table(paper_catalog(), load_assumptions(), 4, 0.0).n2_rps2
    for d in data["designs"]:
        want = n2[d["propeller"] - 1, d["motor"] - 1, d["battery"] - 1]
        assert d["x"] == pytest.approx(want, rel=1e-15)
        assert d["g_exact"] == pytest.approx(want**1.5, rel=1e-14)
    # regions tile [0, x_max] in order
    xs = [(r["x_low"], r["x_high"]) for r in data["regions"]]
    assert xs[0][0] == 0.0 and xs[-1][1] == data["x_max"]
    assert all(a[1] == b[0] for a, b in zip(xs, xs[1:], strict=False))


def test_a_distance_family_lists_one_design_per_propeller(capsys):
    data = _run_json(capsys, "--function", "roll2", "--actuators", "6", "--payload", "1.5")
    assert data["payload_kg"] == 1.5 and data["g_unit"] == "m²"
    assert [d["propeller"] for d in data["designs"]] == [1, 2, 3, 4]
    assert "motor" not in data["designs"][0]
    assert len(data["regions"]) == 160 // 3  # the paper layout's roll regions per arm (F1)


@pytest.mark.parametrize("layout", ["paper", "consistent", "compact"])
@pytest.mark.parametrize("function", ["n3", "roll1", "pitch2"])
def test_each_regions_max_error_is_the_largest_error_on_a_fine_grid(layout, function):
    approx = approximation(_form(layout), function)
    g = EXACT_G[_family(function)]
    worst_overall = 0.0
    for i in range(approx.n_regions):
        lo, hi = approx.breakpoints_x[i], approx.breakpoints_x[i + 1]
        t = np.linspace(lo, hi, 2001)
        grid_max = float(np.max(np.abs(g(t) - (approx.slopes[i] * t + approx.intercepts[i]))))
        claimed = float(approx.max_errors[i])
        scale = float(g(approx.x_max))
        # never below what the grid sees, and the grid (2000 steps per region) comes within
        # a relative 1e-5 of it
        assert grid_max <= claimed * (1 + 1e-9) + 1e-13 * scale, (i, grid_max, claimed)
        assert grid_max >= claimed * (1 - 1e-5) - 1e-13 * scale, (i, grid_max, claimed)
        worst_overall = max(worst_overall, claimed)
    if approx.kind == "regions":  # the engine's own search over the whole domain agrees
        pwl = _form(layout).pwl[function]
        assert pwl.max_error() == pytest.approx(worst_overall, rel=1e-6)


@pytest.mark.parametrize("layout", ["paper", "consistent", "compact"])
def test_each_designs_approximation_is_its_regions_line_and_the_models_value(layout):
    form = _form(layout, 6)
    for function in form.pwl:
        approx = approximation(form, function)
        data = approx.to_json()
        model = form.pwl[function]
        for d in data["designs"]:
            r = data["regions"][d["region"] - 1]
            assert r["x_low"] <= d["x"] <= r["x_high"]
            assert d["g_approx"] == pytest.approx(r["slope"] * d["x"] + r["intercept"],
                                                  rel=1e-14, abs=1e-15)
            # the model's own evaluation: the region's secant, or the largest tangent row
            assert d["g_approx"] == pytest.approx(model.value(d["x"]), rel=1e-12, abs=1e-15)
        assert sum(r["n_designs"] for r in data["regions"]) == len(data["designs"])


@pytest.mark.parametrize("layout", ["consistent", "compact"])
@pytest.mark.parametrize("n_actuators", [4, 6])
def test_the_consistent_and_compact_layouts_are_exact_at_every_design(layout, n_actuators):
    """reference/ERRATA.md F10: a tangent at every design's value."""
    form = _form(layout, n_actuators)
    for function in form.pwl:
        approx = approximation(form, function)
        g = EXACT_G[_family(function)](approx.design_x)
        np.testing.assert_allclose(approx.design_g, g, rtol=1e-14)
        np.testing.assert_allclose(approx.design_approx, g, rtol=1e-12, atol=0)


def test_exact_at_every_design_of_a_wide_catalog_in_the_consistent_layout():
    catalog = wide_catalog(3, 6, 5, 4)
    approx = approximation(_form("consistent", 4, 0.5, catalog), "n3")
    assert len(approx.design_x) == 6 * 5 * 4
    np.testing.assert_allclose(approx.design_approx, approx.design_x**1.5, rtol=1e-12)


def test_the_paper_layouts_secants_lie_above_n3_at_the_designs():
    approx = approximation(_form("paper"), "n3")
    assert np.all(approx.design_errors >= 0.0) and np.any(approx.design_errors > 0.0)
    # each design's error is within its region's
    assert np.all(np.abs(approx.design_errors)
                  <= approx.max_errors[approx.design_region - 1] * (1 + 1e-12))


@pytest.mark.parametrize("n_actuators", [4, 6, 8])
def test_the_valid_names_are_the_models_approximations(n_actuators):
    names = approximated_functions(paper_catalog(), load_assumptions(), n_actuators)
    assert names == tuple(_form("compact", n_actuators).pwl)


def test_text_caps_the_regions_and_names_the_largest_design_error(capsys):
    assert main(["approximation", "--function", "n3", "--actuators", "4"]) == 0
    out = capsys.readouterr().out
    assert "230 regions" in out and "--json lists every one" in out
    assert "largest |approximation − g| at a design" in out
    table_rows = [ln for ln in out.splitlines() if ln.strip()[:1].isdigit()]
    assert 0 < len(table_rows) <= 40
    short = format_approximation(approximation(_form("compact"), "roll1"))
    assert "more regions" not in short  # 4 pieces: every one listed


def _no_build(*args, **kwargs):
    raise AssertionError("the model was built before the arguments were checked")


@pytest.mark.parametrize(("argv", "words"), [
    (["--function", "n4", "--actuators", "4"],
     ["--function 'n4'", "n3, roll1, roll2, pitch1, pitch2"]),
    (["--function", "pitch2", "--actuators", "6"],
     ["--function 'pitch2'", "lies on the pitch axis", "pitch1, pitch3"]),
    (["--function", "roll9", "--actuators", "8"], ["--function 'roll9'", "roll4"]),
    (["--function", "n3", "--actuators", "4", "--plot", "{tmp}/missing/fig.png"],
     ["--plot", "does not exist"]),
    (["--function", "n3", "--actuators", "4", "--plot", "{tmp}/fig.gif"],
     ["--plot", "unknown file extension"]),
    (["--function", "n3", "--actuators", "4", "--catalog", "{tmp}/nothing"],
     ["nothing: catalog folder not found"]),
])
def test_bad_input_is_one_line_naming_the_field_before_any_build(argv, words, capsys,
                                                                 tmp_path, monkeypatch):
    monkeypatch.setattr("multicopter.commands.export.build", _no_build)
    argv = [a.replace("{tmp}", str(tmp_path)) for a in argv]
    assert main(["approximation", *argv]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "Traceback" not in err
    for w in words:
        assert w in err, err


def test_a_plot_without_matplotlib_is_refused_before_any_build(capsys, tmp_path, monkeypatch):
    monkeypatch.setattr("multicopter.commands.export.build", _no_build)
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    assert main(["approximation", "--function", "n3", "--actuators", "4", "--plot",
                 str(tmp_path / "fig.png")]) == 2
    assert "matplotlib" in capsys.readouterr().err
    assert not (tmp_path / "fig.png").exists()


def test_the_plot_is_written(capsys, tmp_path):
    pytest.importorskip("matplotlib")
    out = tmp_path / "fig3.png"
    data = _run_json(capsys, "--function", "n3", "--actuators", "4", "--layout", "compact",
                     "--plot", str(out))
    assert data["kind"] == "envelope-pieces" and data["plot"] == str(out)
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_the_envelope_pieces_are_the_tangent_rows_of_the_model():
    form = _form("compact")
    env = form.pwl["n3"]
    assert isinstance(env, rules.TangentEnvelope)
    approx = approximation(form, "n3")
    assert approx.n_regions == len(set(env.points))
    t = np.linspace(0.0, approx.x_max, 5001)
    pieces = np.clip(np.searchsorted(approx.breakpoints_x, t, side="right"), 1,
                     approx.n_regions) - 1
    envelope = np.array([env.value(float(v)) for v in t])
    np.testing.assert_allclose(approx.slopes[pieces] * t + approx.intercepts[pieces], envelope,
                               rtol=1e-12, atol=1e-9)
