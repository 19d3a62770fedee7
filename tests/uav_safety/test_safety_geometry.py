"""The one place for heading change, the cylinder tests and terrain + clearance (uav/safety, uav/safety/threats)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pcaoa.uav.safety.builtin import terrain_floor
from pcaoa.uav.safety.threats import DENSE_MAX, ThreatIndex
from pcaoa.uav.safety.turns import heading_change, vertex_turns
from pcaoa.uav.safety.validity import validity_of
from pcaoa.uav.safety.zones import NoFlyZone, NoFlyZones
from pcaoa.uav.scenario import Threat, get_preset


def test_heading_change_is_signed_and_zero_without_a_horizontal_leg():
    assert float(heading_change(1.0, 0.0, 0.0, 1.0)) == pytest.approx(math.pi / 2)  # left
    assert float(heading_change(1.0, 0.0, 0.0, -1.0)) == pytest.approx(-math.pi / 2)  # right
    assert float(heading_change(1.0, 0.0, -1.0, 0.0)) == pytest.approx(math.pi)
    assert float(heading_change(0.0, 0.0, 1.0, 1.0)) == 0.0  # a vertical leg has no heading


def test_vertex_turns_of_a_square_and_of_a_batch_of_polylines():
    square = np.array([[0, 0, 0], [1, 0, 5], [1, 1, 0], [0, 1, 2], [0, 0, 0]], dtype=float)
    assert np.allclose(vertex_turns(square), [math.pi / 2] * 3)
    batch = np.stack([square, square[:, [1, 0, 2]]])  # mirrored: right turns, the same absolute angles
    assert vertex_turns(batch).shape == (2, 3) and np.allclose(vertex_turns(batch), math.pi / 2)


def _threats(rng: np.random.Generator, n: int) -> list[Threat]:
    return [Threat(x=float(x), y=float(y), radius=float(r), top=float(t))
            for x, y, r, t in zip(rng.uniform(0, 50, n), rng.uniform(0, 50, n), rng.uniform(1, 6, n),
                                  rng.uniform(5, 30, n), strict=True)]


@pytest.mark.parametrize("n", [3, DENSE_MAX + 20])  # the dense comparison and the k-d tree
def test_cylinder_queries_match_the_definition(n):
    rng = np.random.default_rng(n)
    thr = _threats(rng, n)
    index = ThreatIndex(thr)
    e0, e1 = rng.uniform(0, 50, (200, 2)), None
    e1 = e0 + rng.uniform(-3, 3, (200, 2))
    want = np.full(200, -np.inf)
    for t in thr:
        both = (np.hypot(*(e0 - (t.x, t.y)).T) < t.radius) & (np.hypot(*(e1 - (t.x, t.y)).T) < t.radius)
        want = np.where(both, np.maximum(want, t.top), want)
    assert np.array_equal(index.covering_top(e0, e1), want)
    for p in np.column_stack([e0, rng.uniform(0, 35, 200)])[:60]:
        hits = [k for k, t in enumerate(thr) if math.hypot(p[0] - t.x, p[1] - t.y) < t.radius and p[2] < t.top]
        got = index.containing(*p)
        assert (got is None) == (not hits)
        if hits:
            t = thr[hits[0]]
            assert got[0] == hits[0] and got[1] == pytest.approx(math.hypot(p[0] - t.x, p[1] - t.y))


@settings(max_examples=25, deadline=None)
@given(st.lists(st.tuples(st.floats(0, 50), st.floats(0, 50)), min_size=2, max_size=6))
def test_track_distance_is_the_distance_of_the_ground_track_to_each_axis(track):
    thr = _threats(np.random.default_rng(7), 5)
    poly = np.column_stack([np.asarray(track), np.zeros(len(track))])
    t = np.linspace(0.0, 1.0, 2001)[:, None]
    dense = np.vstack([a + t * (b - a) for a, b in zip(poly[:-1, :2], poly[1:, :2], strict=True)])
    got = ThreatIndex(thr).track_distance(poly)
    for k, th in enumerate(thr):
        sampled = float(np.min(np.hypot(dense[:, 0] - th.x, dense[:, 1] - th.y)))
        assert got[k] <= sampled + 1e-9 and sampled - got[k] <= 50.0 / 2000 * math.sqrt(2)


def test_terrain_floor_is_the_upper_envelope_plus_clearance():
    sc = get_preset("ridge")
    x, y = np.linspace(0, 100, 7), np.linspace(0, 100, 7)
    assert np.array_equal(terrain_floor(sc.terrain, 2.0, x, y), np.asarray(sc.terrain.height(x, y)) + 2.0)

    class Enveloped:  # a DEM with a source-raster bound: (low, high, source)
        def height(self, x, y):
            return np.zeros(np.shape(x))

        def envelope(self, x, y):
            return np.zeros(np.shape(x)), np.full(np.shape(x), 3.0), np.ones(np.shape(x))

    assert np.array_equal(terrain_floor(Enveloped(), 0.5, x, y), np.full(7, 3.5))
    v = validity_of(sc)
    assert np.array_equal(v.terrain_floor(x, y), terrain_floor(sc.terrain, v.clearance, x, y))


def test_piece_floor_of_a_zone_counts_only_covered_pieces_without_room_under():
    square = ((10.0, 10.0), (30.0, 10.0), (30.0, 30.0), (10.0, 30.0))
    e0 = np.array([[15.0, 20.0], [5.0, 20.0], [15.0, 20.0]])
    e1 = np.array([[25.0, 20.0], [25.0, 20.0], [25.0, 20.0]])  # inside; sticking out; inside
    low = np.array([1.0, 1.0, 1.0])
    zones = NoFlyZones([NoFlyZone("roof", square, floor=None, ceiling=12.0)])
    assert np.array_equal(zones.piece_floor(e0, e1, low, above_box=99.0), [12.0, -np.inf, 12.0])
    under = NoFlyZones([NoFlyZone("arch", square, floor=4.0, ceiling=None)])  # room under it above z = 1
    assert np.array_equal(under.piece_floor(e0, e1, low, above_box=99.0), [-np.inf] * 3)
    assert np.array_equal(under.piece_floor(e0, e1, np.full(3, 5.0), above_box=99.0), [99.0, -np.inf, 99.0])
