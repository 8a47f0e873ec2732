"""The `multicopter` command line: the list of commands."""

import pytest

from multicopter.cli import main


def test_top_level_help_lists_every_command_with_its_own_line(capsys):
    """A help line with a literal % (simulate's "63 % rise time") is printed as written, not
    %-formatted by argparse into its action's dict."""
    with pytest.raises(SystemExit) as exc:
        main(["--help"])
    assert exc.value.code == 0
    out = capsys.readouterr().out
    assert "63 % rise time" in out
    assert "option_strings" not in out
    for command in ("reproduce", "optimize", "simulate", "export", "audit", "explain"):
        assert command in out


@pytest.mark.parametrize("value", ["0", "-1", "nan", "10.5", "inf"])
@pytest.mark.parametrize("command", [
    ["optimize", "--actuators", "4", "--no-ties"],
    ["sweep", "--payload", "0", "--actuators", "4"],
    ["pareto", "--objectives", "flight-time", "price", "--actuators", "4"],
    ["export", "--actuators", "4", "--case", "I", "-o", "never-written.mps"],
])
def test_a_bad_hover_throttle_is_one_line_and_exit_2(command, value, capsys, tmp_path,
                                                     monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main([*command, "--max-hover-throttle", value]) == 2
    err = capsys.readouterr().err.strip()
    assert "--max-hover-throttle" in err and len(err.splitlines()) == 1, err
    assert "Traceback" not in err
    assert not (tmp_path / "never-written.mps").exists()


def test_enumerate_reports_an_n_a_without_a_design_and_goes_on(capsys):
    """Issue 13: at 5 kg no design of the paper's catalog hovers at N_a = 4, some do at 8."""
    import json

    assert main(["optimize", "--solver", "enumerate", "--objective", "price", "--payload",
                 "5", "--actuators", "4", "8", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    status = {d["actuators"]: d["status"] for d in data["designs"]}
    assert status == {4: "infeasible", 8: "optimal"}
    four = next(d for d in data["designs"] if d["actuators"] == 4)
    assert four["message"].startswith("N_a = 4: infeasible: no design can hover at 5 kg")
    assert data["best"]["actuators"] == 8 and data["best"]["flyable"] is True


def test_power_across_n_a_compares_total_power(capsys):
    import json

    assert main(["optimize", "--objective", "power", "--no-ties", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    totals = {d["actuators"]: d["total_power_w"] for d in data["designs"]}
    for d in data["designs"]:
        # the exact power of all propellers (the MILP's x17 carries the paper's secant excess)
        assert d["total_power_w"] == pytest.approx(
            d["actuators"] * d["certificate"]["exact_objective"], rel=1e-12)
        assert d["total_power_w"] == pytest.approx(d["actuators"] * d["milp"]["x17"], rel=1e-3)
    assert data["best"]["actuators"] == min(totals, key=totals.get)


def test_optimize_names_the_components_of_each_design(capsys):
    import json

    assert main(["optimize", "--objective", "price", "--layout", "compact", "--no-ties",
                 "--quiet", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    for d in [*data["designs"], data["best"]]:
        assert set(d["names"]) == {"propeller", "motor", "battery"}
    assert main(["optimize", "--objective", "price", "--layout", "compact", "--no-ties",
                 "--quiet"]) == 0
    assert data["best"]["names"]["motor"] in capsys.readouterr().out
