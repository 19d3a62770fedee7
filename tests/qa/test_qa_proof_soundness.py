"""QA: the proof never proves a curve that an independent dense evaluation finds below the clearance."""

from __future__ import annotations

import numpy as np
from _dense import curve_points
from hypothesis import given, settings
from hypothesis import strategies as st

from pcaoa.uav import random_scenario
from pcaoa.uav.safety.validity import Validity
from pcaoa.uav.scenario import scenario_from_dict


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 10_000), n=st.integers(1, 10), kind=st.sampled_from(["bspline", "interp"]),
       dip=st.sampled_from([1e-4, 1e-2]))
def test_a_curve_dipping_below_the_clearance_is_never_proven(seed: int, n: int, kind: str, dip: float) -> None:
    sc = scenario_from_dict(random_scenario(seed, peaks=1 + seed % 25))
    rng = np.random.default_rng(seed)
    ctrl = np.column_stack([rng.uniform(0, 100, n), rng.uniform(0, 100, n), rng.uniform(50, 90, n)])
    P = curve_points(sc, ctrl, kind, 200_001)
    above = P[:, 2] - sc.terrain.height(P[:, 0], P[:, 1])
    clearance = float(above.min()) + dip  # the curve is `dip` too low at its lowest dense sample (may be < 0)
    proof = Validity(sc, clearance=clearance).prove_spline(ctrl, kind)  # type: ignore[arg-type]
    assert not proof.proven
    assert proof.lower["terrain"] < 0
