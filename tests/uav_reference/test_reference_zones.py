"""The reference's lower bound ``lb1`` honours no-fly zones, and stays below every feasible length."""

from __future__ import annotations

import numpy as np
import pytest
from _uav_reference_support import GOAL, START, zone_scenario
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pcaoa.uav.planners.reference import compute_reference
from pcaoa.uav.planners.reference.bound import cut_lower_bound
from pcaoa.uav.planners.reference.hull import polyline_certificate

FAST = {"maxfev": 400, "max_vertices": 3, "n_routes": 2, "n_planes": 30, "chain": 0}

def _wall(floor=None, ceiling=None, x=(27.0, 33.0), y=(10.0, 50.0)) -> dict:
    return {"name": "wall", "polygon": [[x[0], y[0]], [x[1], y[0]], [x[1], y[1]], [x[0], y[1]]],
            "floor": floor, "ceiling": ceiling}


def test_zone_across_the_direct_route_raises_lb1_and_keeps_it_below_ub():
    r = compute_reference(zone_scenario(_wall()), use_cache=False, **FAST)
    assert r.feasible and r.lb0 == pytest.approx(50.0)
    # around the wall's ends (y = 10 or 50 from y = 30): at least 2 * hypot(25, 20) = 64.03
    assert r.lb1 > 1.25 * r.lb0
    assert r.lb1 <= r.ub * (1 + 1e-9)
    assert r.bracket < 0.05


def test_a_zone_with_room_under_it_leaves_the_straight_route_open():
    r = compute_reference(zone_scenario(_wall(floor=6.0)), use_cache=False, **FAST)
    assert r.feasible and r.lb1 == pytest.approx(r.lb0) and r.ub == pytest.approx(r.lb0)


def _detours(zone: dict) -> list[np.ndarray]:
    """Polylines around (both sides) and over (below the box top) a rectangular zone, one unit clear of it."""
    (x0, y0), (x1, _), (_, y1) = zone["polygon"][0], zone["polygon"][1], zone["polygon"][2]
    S, G = np.array(START), np.array(GOAL)
    out = [np.array([S, [x0 - 1, yy, 3.0], [x1 + 1, yy, 3.0], G]) for yy in (y0 - 1, y1 + 1) if 0 < yy < 60]
    if zone["ceiling"] is not None and zone["ceiling"] + 1 < 30:
        z = zone["ceiling"] + 1
        out.append(np.array([S, [x0 - 1, 30.0, z], [x1 + 1, 30.0, z], G]))
    return out


@settings(max_examples=6, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(x0=st.floats(15.0, 40.0), width=st.floats(2.0, 10.0), y0=st.floats(2.0, 28.0), y1=st.floats(32.0, 58.0),
       ceiling=st.one_of(st.none(), st.floats(5.0, 25.0)))
def test_lb1_with_a_zone_never_exceeds_a_certified_path(x0, width, y0, y1, ceiling):
    zone = _wall(ceiling=ceiling, x=(x0, x0 + width), y=(y0, y1))
    sc = zone_scenario(zone)
    lengths = [c["length"] for p in _detours(zone) if (c := polyline_certificate(sc, p, spacing=0.05))["feasible"]]
    assert lengths  # one side of the wall is always open
    lb1, _ = cut_lower_bound(sc, n_t=20, n_theta=5, n_refine=1, n_certify=1, two_planes=False)
    assert 50.0 <= lb1 <= min(lengths) * (1 + 1e-9)
    if ceiling is None:  # no way over: the path goes around an end of the wall
        assert lb1 > 50.0 + 1e-6

