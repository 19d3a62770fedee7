"""Fuzzing the scenario reader: a mutated document loads into a valid scenario or raises ScenarioError.

Valid documents of both kinds (analytic presets and a DEM scenario over a small UTM
GeoTIFF) are mutated at random places: values replaced by other JSON types, NaN, inf,
huge floats and integers, tiny numbers, deep nesting; keys removed or added; lists
lengthened or shortened. Each mutated document is loaded from Python objects and from
its JSON text; anything but a :class:`Scenario` that satisfies the scenario invariants
or a :class:`ScenarioError` fails the test.
"""

from __future__ import annotations

import copy
import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pcaoa.errors import ScenarioError
from pcaoa.uav.presets import preset_doc
from pcaoa.uav.scenario import Scenario, scenario_from_dict
from pcaoa.uav.scenario.fields import loads

SPECIAL_NUMBERS = [math.nan, math.inf, -math.inf, 1e308, -1e308, 1e-300, 1e-200, 0, -0.0, -1, 10**400, 2**63,
                   1e13, -5e12, 0.5]

scalars = st.one_of(
    st.none(), st.booleans(), st.integers(-10**6, 10**6), st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from(SPECIAL_NUMBERS), st.text(max_size=5), st.sampled_from(["100", "1e3", "nan", "", "dem"]),
)
json_values = st.recursive(scalars, lambda inner: st.one_of(st.lists(inner, max_size=4),
                                                            st.dictionaries(st.text(max_size=4), inner, max_size=3)),
                           max_leaves=8)


def _paths(doc: Any, prefix: tuple = ()) -> list[tuple]:
    out = [prefix]
    if isinstance(doc, dict):
        for k, v in doc.items():
            out += _paths(v, (*prefix, k))
    elif isinstance(doc, list):
        for i, v in enumerate(doc):
            out += _paths(v, (*prefix, i))
    return out


def _get(doc: Any, path: tuple) -> Any:
    for k in path:
        doc = doc[k]
    return doc


@st.composite
def mutations(draw: Any, base: dict) -> dict:
    doc = copy.deepcopy(base)
    for _ in range(draw(st.integers(1, 3))):
        paths = _paths(doc)
        path = draw(st.sampled_from(paths[1:] if len(paths) > 1 else paths))
        parent, key = _get(doc, path[:-1]), path[-1]
        old = parent[key]
        kind = draw(st.sampled_from(["replace", "special", "delete", "add-key", "nest", "scale", "resize"]))
        if kind == "replace":
            parent[key] = draw(json_values)
        elif kind == "special":
            parent[key] = draw(st.sampled_from(SPECIAL_NUMBERS))
        elif kind == "delete":
            del parent[key]
        elif kind == "add-key" and isinstance(old, dict):
            old[draw(st.sampled_from(["colour", "x", "lat", "radius", "kind", "extra"]))] = draw(json_values)
        elif kind == "nest":
            v: Any = old
            for _ in range(draw(st.integers(1, 60))):
                v = [v]
            parent[key] = v
        elif kind == "scale" and isinstance(old, int | float) and not isinstance(old, bool):
            parent[key] = old * draw(st.sampled_from([-1, 0, 1e-300, 1e300, 1e6, 2]))
        elif kind == "resize" and isinstance(old, list):
            parent[key] = old[:-1] if draw(st.booleans()) else [*old, draw(scalars)]
        if not isinstance(doc, dict):
            break
    return doc


def _check(doc: Any, base_dir: Path | None) -> None:
    for source in ("objects", "text"):
        try:
            if source == "objects":
                s = scenario_from_dict(doc, base_dir)
            else:
                try:
                    text = json.dumps(doc)
                except (ValueError, TypeError, RecursionError):
                    continue
                s = scenario_from_dict(loads(text), base_dir)
        except ScenarioError:
            continue
        assert isinstance(s, Scenario)
        b = s.bounds
        assert b.shape == (3, 2) and np.all(np.isfinite(b)) and np.all(b[:, 0] < b[:, 1])
        for p in (s.start, s.goal):
            assert p.shape == (3,) and np.all(np.isfinite(p))
            assert np.all(p >= b[:, 0]) and np.all(p <= b[:, 1])
            assert p[2] >= float(s.terrain.height(p[0], p[1])) + s.clearance - 1e-6 * max(1.0, abs(p[2]))
            for t in s.threats:
                assert t.radius > 0 and math.isfinite(t.top)
                assert math.hypot(p[0] - t.x, p[1] - t.y) >= t.radius or p[2] >= t.top
        assert not np.array_equal(s.start, s.goal)
        assert isinstance(s.name, str) and s.name and s.clearance >= 0
        assert np.all(np.isfinite(s.terrain.height(np.linspace(*b[0], 7), np.linspace(*b[1], 7))))


def _analytic_base() -> dict:
    doc = preset_doc("paper")
    doc["threats"] = [{"x": 50.0, "y": 20.0, "radius": 5.0, "top": 60.0}]
    doc["limits"] = {"max_climb_deg": 45.0, "max_turn_deg": None}
    return doc


FUZZ = settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@FUZZ
@given(mutations(_analytic_base()))
def test_mutated_analytic_scenarios(doc):
    _check(doc, None)


@pytest.fixture(scope="module")
def utm_dem(tmp_path_factory) -> Path:
    pytest.importorskip("rasterio")
    pytest.importorskip("pyproj")
    from uav_geo._geo_synth import write_geotiff

    d = tmp_path_factory.mktemp("fuzzdem")
    e0, n_top, res, rows, cols = 400000.0, 5150000.0, 100.0, 40, 50
    ee, nn = np.meshgrid(e0 + (np.arange(cols) + 0.5) * res, n_top - (np.arange(rows) + 0.5) * res)
    h = 1000.0 + 300.0 * np.exp(-(((ee - e0 - 2500) / 800) ** 2) - ((nn - n_top + 2000) / 700) ** 2)
    return write_geotiff(d / "utm.tif", h, (e0, n_top, res, res), "EPSG:32632")


def _dem_base(path: Path) -> dict:
    return {
        "version": 1, "name": "fuzz-dem",
        "terrain": {"kind": "dem", "path": path.name, "fill": "nearest"},
        "bounds": {"x": [100.0, 4800.0], "y": [100.0, 3800.0]},
        "start": [300.0, 300.0, 1100.0],
        "goal": [4500.0, 3500.0, 1200.0],
        "clearance": 20.0,
        "z_margin": 100.0,
        "threats": [{"x": 2500.0, "y": 2000.0, "radius": 300.0, "top": 1500.0}],
        "limits": {"max_climb_deg": 30.0},
    }


def test_mutated_dem_scenarios(utm_dem):
    base = _dem_base(utm_dem)
    _check(base, utm_dem.parent)  # the unmutated base is valid
    assert isinstance(scenario_from_dict(base, utm_dem.parent), Scenario)

    @settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.too_slow,
                                                                     HealthCheck.function_scoped_fixture])
    @given(mutations(base))
    def run(doc):
        _check(doc, utm_dem.parent)

    run()
