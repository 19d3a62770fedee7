"""The ``reference`` planner's spline fit beside a no-fly zone without a ceiling (no lift can clear it)."""

from __future__ import annotations

import numpy as np
import pytest
from _uav_reference_support import GOAL, START, zone_scenario

from pcaoa.uav.planners.reference.hull import polyline_certificate
from pcaoa.uav.planners.reference.planner import _lift_until_feasible, fit_reference_spline
from pcaoa.uav.safety.lift import prove_curve
from pcaoa.uav.safety.settings import proof_settings
from pcaoa.uav.spline import fit_control_points


def test_reference_fit_beside_a_zone_without_a_ceiling_goes_sideways():
    zone = {"name": "wedge", "polygon": [[30, 16], [15, 60], [45, 60]], "floor": None, "ceiling": None}
    sc = zone_scenario(zone)
    around = np.array([START, [30.0, 15.0, 3.0], GOAL])  # under the wedge's tip: a sharp turn the fit rounds
    assert polyline_certificate(sc, around, spacing=0.05)["feasible"]
    proof = proof_settings(sc)
    fit = fit_control_points(around, 5, sc.start, sc.goal, bounds=sc.bounds)
    lifts = (0.0, *(0.25 * 2.0 ** k for k in range(10)))
    assert _lift_until_feasible(sc, fit, proof.ds, proof.spacing, lifts) is None  # no lift clears a wall
    ctrl, info = fit_reference_spline(sc, around, 5, restarts=0, proof=proof)
    assert np.isfinite(info["length"]) and info["length"] == pytest.approx(info["fit_length"])
    c1, c2, _ = prove_curve(sc, ctrl, kind="bspline", ds=proof.ds, spacing=proof.spacing)
    assert c1.feasible and c2.feasible and c1.proof.lower["no_fly"] >= 0.0
