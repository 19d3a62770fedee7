"""The energy back is that of the way home the export writes (SPEC 9.10, 9.12): the same legs, the same energy."""

from __future__ import annotations

import numpy as np
import pytest

from pcaoa.uav.energy import return_energy
from pcaoa.uav.export import build_mission
from pcaoa.uav.flight import segment_energy
from pcaoa.uav.planner import plan
from pcaoa.uav.presets import preset_doc
from pcaoa.uav.scenario import load_scenario

ORIGIN = (46.5, 7.5, 500.0)


def _scenario(**vehicle):
    d = preset_doc("paper")
    d["wind"] = {"speed": 4.0, "from_deg": 200.0}
    d["vehicle"] = {"battery_wh": 100.0, **vehicle}
    return load_scenario(d)


@pytest.fixture(scope="module")
def rtl_plan():
    return plan(_scenario(), "pcaoa", seed=1, max_iter=40, end="rtl")


def test_rtl_energy_back_is_the_exported_return_to_launch(rtl_plan):
    rep = rtl_plan.flight.energy
    m = build_mission(rtl_plan, origin=ORIGIN, force=True, end="rtl")
    ret = m.home_return
    assert ret.proven
    # the same four legs (climb over the goal, line home at R, down to the start), then down to the ground
    assert np.allclose(np.asarray(rep["return_path"])[:4], ret.path, atol=1e-9)
    assert rep["return_path"][1][2] == pytest.approx(ret.return_z, abs=1e-9)
    e, t = return_energy(rtl_plan.scenario, ret.path[:1], ret.return_z)
    assert rep["energy_back_wh"] == pytest.approx(float(e[0]), rel=1e-12)
    s = rtl_plan.scenario.start
    ground = float(rtl_plan.scenario.terrain.height(s[0], s[1]))
    legs = np.vstack([ret.path, [[s[0], s[1], ground]]])
    _, seg = segment_energy(legs, rtl_plan.scenario.vehicle)  # the exported legs' energy, leg by leg
    assert rep["energy_back_wh"] == pytest.approx(float(seg.sum()) / 3600.0, rel=1e-9)
    assert rep["reserve_left_wh"] == pytest.approx(100.0 - rep["energy_out_wh"] - rep["energy_back_wh"])


def test_point_of_no_return_flies_at_least_the_mission_return_altitude(rtl_plan):
    """Halfway battery: the point of no return's RTL is at the return altitude the mission sets, or higher."""
    rep = rtl_plan.flight.energy
    budget = 0.5 * rep["energy_out_wh"] + rep["energy_back_wh"]
    d = _scenario(battery_wh=budget / 0.8, reserve=0.2)
    short = plan(d, "pcaoa", seed=1, max_iter=40, end="rtl")
    pnr = short.flight.energy["point_of_no_return"]
    assert not short.feasible and not pnr["at_goal"]
    p = np.asarray(pnr["point"])
    R = rep["return_path"][1][2]
    e_at_R, _ = return_energy(short.scenario, p[None], max(R, p[2]))
    assert pnr["energy_home_wh"] >= float(e_at_R[0]) * (1 - 1e-9)
    assert pnr["energy_so_far_wh"] + pnr["energy_home_wh"] <= short.flight.energy["budget_wh"]


def test_planned_return_energy_is_that_of_the_exported_return():
    """``--end return``: the planned return of the export (default planner, the plan's seed), flown as waypoints."""
    p = plan(_scenario(), "pcaoa", seed=1, max_iter=40, end="return")
    rep = p.flight.energy
    m = build_mission(p, origin=ORIGIN, force=True, end="return", return_kw={"seed": 1})
    flown = m.home_return.path  # the goal, then the waypoints on the planned return
    path = np.asarray(rep["return_path"])
    assert np.allclose(path[0], flown[0]) and np.allclose(path[-2], flown[-1], atol=1e-6)
    _, seg = segment_energy(np.vstack([flown, path[-1:]]), p.scenario.vehicle)
    assert rep["energy_back_wh"] == pytest.approx(float(seg.sum()) / 3600.0, rel=1e-4)  # chords of the same path


def test_check_spacing_is_the_exports():
    from pcaoa.uav import energy
    from pcaoa.uav.export import mission

    assert energy.MAX_CHECK_SAMPLES == mission.MAX_CHECK_SAMPLES
    line = np.column_stack([np.linspace(0.0, 1e6, 3), np.zeros(3), np.zeros(3)])
    assert energy.check_spacing_of(line, 0.05) == pytest.approx(1e6 / mission.MAX_CHECK_SAMPLES)
    assert energy.check_spacing_of(line[:2] / 1e4, 0.05) == 0.05


def test_geodesic_return_altitude_is_the_exports(tmp_path):
    """A georeferenced 100 km return with a hill on the geodesic only: the energy's return climbs as the export's."""
    pytest.importorskip("rasterio")
    pytest.importorskip("pyproj")
    from uav_mission.test_mission_rtl_geodesic import _scenario as geodesic_scenario

    from pcaoa.uav.energy import energy_report
    from pcaoa.uav.export.home import rtl_return

    sc = geodesic_scenario(tmp_path, hill_north_m=380.0)
    line = np.asarray(sc.start) + np.linspace(0.0, 1.0, 50)[:, None] * (np.asarray(sc.goal) - np.asarray(sc.start))
    rep = energy_report(sc, line, "rtl", spacing=20.0)
    ret = rtl_return(sc, sc.goal, sc.start, spacing=20.0)
    assert rep["return_path"][1][2] == pytest.approx(ret.return_z, abs=1e-9)
    assert ret.return_z > 500.0  # the hill on the geodesic, not the flat under the straight line
