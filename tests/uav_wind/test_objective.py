"""``objective="time"|"energy"`` never does worse than ``"length"`` on its own measure, and stays proven."""

from __future__ import annotations

import json

import pytest
from _wind_scen import FLAT_ALONG_Y0, scenario

from pcaoa.cli import main
from pcaoa.errors import ParameterError
from pcaoa.uav.planner import plan

SHEAR = {"layers": [{"alt": 0, "speed": 1.0, "from_deg": 300}, {"alt": 30, "speed": 8.0, "from_deg": 300}]}


@pytest.fixture(scope="module")
def by_length():
    return plan(scenario(wind=SHEAR), seed=1)


@pytest.mark.parametrize(("objective", "measure"), [("time", "time_s"), ("energy", "energy_wh")])
def test_objective_is_no_worse_and_proven(by_length, objective, measure):
    p = plan(scenario(wind=SHEAR), seed=1, objective=objective)
    assert p.feasible and p.certification.proven
    assert getattr(p.flight, measure) <= getattr(by_length.flight, measure) * (1 + 1e-12)
    info = p.extra["objective"]
    assert info["objective"] == objective and info["kept"] in ("planner", "polished")
    if info["kept"] == "polished":
        assert getattr(p.flight, measure) < info["planner_value"]


def test_unknown_objective_and_end_are_refused():
    with pytest.raises(ParameterError, match="objective"):
        plan("paper", seed=1, objective="speed")
    with pytest.raises(ParameterError, match="end"):
        plan("paper", seed=1, end="crash")


def test_cli_objective_and_loiter(tmp_path, capsys):
    doc = dict(FLAT_ALONG_Y0, wind=SHEAR, vehicle={"battery_wh": 20.0, "min_turn_radius": 8.0}, goal=[70, 0, 20])
    f = tmp_path / "s.json"
    f.write_text(json.dumps(doc))
    out = tmp_path / "o"
    assert main(["plan", "-s", str(f), "--objective", "time", "--end", "loiter", "--no-plots", "-o", str(out)]) == 0
    d = json.loads((out / "plan.json").read_text())
    assert d["feasible"] and d["extra"]["loiter"]["proven"] and d["flight"]["end"] == "loiter"
    assert d["flight"]["reserve_left_wh"] > 0.2 * 20.0
    assert "reserve left" in capsys.readouterr().out
    with pytest.raises(SystemExit) as exc:
        main(["plan", "-s", str(f), "--objective", "speed", "--no-plots", "-o", str(out)])
    assert exc.value.code == 2


def test_figures_with_wind_and_energy(tmp_path):
    pytest.importorskip("matplotlib")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from pcaoa.viz.wind import draw_energy, draw_wind

    p = plan(scenario(wind=SHEAR, vehicle={"battery_wh": 0.5}), seed=1)
    fig, ax = plt.subplots()
    draw_wind(ax, p.scenario)
    assert len(ax.collections) == 1  # the arrows
    assert "wind layers" in ax.get_legend_handles_labels()[1][0]
    ax2 = draw_energy(ax, p.scenario, p.path, p.flight)
    labels = ax2.get_legend_handles_labels()[1]
    assert any("usable" in s for s in labels) and "point of no return" in labels
    plt.close(fig)
    assert draw_energy(ax, scenario(), p.path, plan(scenario(), seed=1).flight) is None  # nothing to draw


def test_plan_page_shows_the_reserve():
    pytest.importorskip("plotly")
    from pcaoa.viz.plan_page import plan_page

    p = plan(scenario(vehicle={"battery_wh": 5.0}), seed=1)
    page = plan_page(p.to_dict(), p.scenario)
    assert "point of no return" in page and "reserve left" in page
