"""Time-windowed no-fly zones in a fleet: a vehicle crosses a zone outside its window, and only then."""

from __future__ import annotations

import numpy as np
import pytest
from _fleet import flat_fleet

from pcaoa.uav.fleet import fleet_from_dict, plan_fleet

#: vehicle a flies x = 2 -> 38 along y = 10 at 10 m/s: it is at x = 18..22 from about 1.6 s to 2.0 s
PAIR = [{"id": "a", "start": [2, 10, 10], "goal": [38, 10, 10]},
        {"id": "b", "start": [2, 30, 10], "goal": [38, 30, 10]}]


def _zone(active):
    z = {"name": "gate", "polygon": [[18, 5], [22, 5], [22, 15], [18, 15]], "floor": None, "ceiling": None}
    if active is not None:
        z["active"] = active
    return z


def _fleet(active):
    return fleet_from_dict(flat_fleet(PAIR, separation=2.0, no_fly=[_zone(active)]))


def test_a_zone_closed_after_the_vehicle_passed_is_flown_through():
    fp = plan_fleet(_fleet([10.0, 100.0]), bounds="lb0")
    a = next(v for v in fp.vehicles if v.id == "a")
    assert fp.feasible and a.proven
    assert a.trajectory.length == pytest.approx(36.0, abs=1e-6)  # straight through the gate: it closes at 10 s
    inside = (a.trajectory.path[:, 0] > 18) & (a.trajectory.path[:, 0] < 22)
    assert not inside.any() or a.trajectory.times[inside].max() < 10.0


@pytest.mark.parametrize("active", [None, [0.0, 100.0]])
def test_a_zone_active_while_the_vehicle_passes_is_flown_around(active):
    fp = plan_fleet(_fleet(active), bounds="lb0")
    a = next(v for v in fp.vehicles if v.id == "a")
    assert fp.feasible and a.proven
    assert a.trajectory.length > 36.5  # around the gate
    t = np.linspace(a.trajectory.t_dep, a.trajectory.t_arr, 4001)
    p = a.trajectory.position(t)
    assert not np.any((p[:, 0] > 18) & (p[:, 0] < 22) & (p[:, 1] > 5) & (p[:, 1] < 15))


def test_the_window_proof_catches_a_trajectory_inside_an_active_zone():
    from pcaoa.uav.fleet.trajectory import Trajectory
    from pcaoa.uav.fleet.windows import window_certification

    fl = _fleet([1.0, 3.0])
    sc = fl.vehicle("a").scenario if hasattr(fl, "vehicle") else fl.vehicles[0].scenario
    straight = Trajectory.at_cruise("a", np.array([[2.0, 10.0, 10.0], [38.0, 10.0, 10.0]]), 10.0)
    bad = window_certification(sc, straight, 0.05)
    assert bad is not None and not bad.feasible  # inside the gate at 1.6-2.0 s, in its window
    late = Trajectory.at_cruise("a", straight.path, 10.0, departure_s=5.0)  # leaves at 5 s: after the window
    assert window_certification(sc, late, 0.05) is None
