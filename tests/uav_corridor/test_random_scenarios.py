"""Random scenarios: valid documents that keep their promises (issue 12, item 1)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pcaoa.cli import main
from pcaoa.errors import ParameterError
from pcaoa.uav import random_scenario, scenario_from_dict
from pcaoa.uav.random_scenarios import MIN_DIAGONAL_ANGLE


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 2**31), peaks=st.integers(1, 16), clearance=st.sampled_from([0.0, 0.5, 2.0]),
       threats=st.integers(0, 3), size=st.sampled_from([50.0, 100.0, 1000.0]))
def test_documents_load_and_keep_their_promises(seed: int, peaks: int, clearance: float, threats: int,
                                                size: float) -> None:
    doc = random_scenario(seed, peaks=peaks, clearance=clearance, threats=threats, size=size)
    sc = scenario_from_dict(json.loads(json.dumps(doc)))  # valid, and plain JSON
    assert len(sc.terrain.peaks) == peaks and len(sc.threats) == threats and sc.clearance == clearance
    assert np.allclose(sc.bounds, [[0, size]] * 3)
    for p in (sc.start, sc.goal):
        assert np.all(p >= sc.lower) and np.all(p <= sc.upper)
        assert p[2] >= float(sc.terrain.height(p[0], p[1])) + clearance
        for t in sc.threats:  # outside every threat cylinder
            assert math.hypot(p[0] - t.x, p[1] - t.y) > t.radius
    d = sc.goal[:2] - sc.start[:2]
    assert math.hypot(*d) >= 0.6 * size
    ang = math.degrees(math.atan2(d[1], d[0])) % 180.0
    assert min(abs(ang - 45.0), 180.0 - abs(ang - 45.0)) >= MIN_DIAGONAL_ANGLE  # not along x = y
    assert random_scenario(seed, peaks=peaks, clearance=clearance, threats=threats, size=size) == doc


def test_wall_is_above_the_box_between_start_and_goal() -> None:
    sc = scenario_from_dict(random_scenario(4, wall=True))
    mid = 0.5 * (sc.start[:2] + sc.goal[:2])
    d = (sc.goal[:2] - sc.start[:2]) / np.linalg.norm(sc.goal[:2] - sc.start[:2])
    perp = np.array([-d[1], d[0]])
    line = mid + np.linspace(-150, 150, 3001)[:, None] * perp
    inside = np.all((line >= 0) & (line <= 100), axis=1)
    h = sc.terrain.height(line[inside, 0], line[inside, 1])
    assert h.min() > sc.upper[2]  # every point of the bisector inside the box is under the ridge
    assert sc.name == "random-4-wall"


@pytest.mark.parametrize("kw", [{"peaks": 0}, {"threats": -1}, {"size": 0.0}, {"clearance": -1.0},
                                {"clearance": 40.0}, {"peaks": 2.5}])
def test_bad_options_raise(kw: dict[str, float]) -> None:
    with pytest.raises(ParameterError):
        random_scenario(1, **kw)  # type: ignore[arg-type]


def test_cli_prints_a_loadable_scenario(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["scenario", "random", "--seed", "7", "--peaks", "5", "--threats", "2", "--clearance", "1"]) == 0
    doc = json.loads(capsys.readouterr().out)
    sc = scenario_from_dict(doc)
    assert doc == random_scenario(7, peaks=5, threats=2, clearance=1.0)
    assert len(sc.threats) == 2
    assert main(["scenario", "random", "--seed", "7", "--size", "-3"]) == 2
    assert "size" in capsys.readouterr().err
