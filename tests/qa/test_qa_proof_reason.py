"""QA regressions of the proof's report (validity.py)."""

from __future__ import annotations

from pcaoa.uav import get_preset
from pcaoa.uav.safety.validity import Validity
from pcaoa.uav.scenario import scenario_from_dict


def test_violated_reason_names_the_violated_term() -> None:
    # a straight leg high above the terrain that crosses a threat cylinder: only the threat is violated
    doc = get_preset("paper").to_dict()
    doc["threats"] = [{"x": 50.0, "y": 50.0, "radius": 5.0, "top": 99.0}]
    sc = scenario_from_dict(doc)
    proof = Validity(sc).prove_polyline([[40.0, 50.0, 95.0], [60.0, 50.0, 95.0]])
    assert proof.status == "violated"
    assert proof.sampled["terrain"] > 0 and proof.sampled["threat"] < 0
    assert "threat" in (proof.reason or ""), proof.reason
    assert "terrain" not in (proof.reason or ""), proof.reason
