"""PlanRequest (termination, SeedSequence, proof settings given to planners) and the plan document type."""

from __future__ import annotations

import json

import numpy as np
import pytest

from pcaoa.errors import ParameterError
from pcaoa.uav.export.mission import ExportError, read_plan
from pcaoa.uav.plandoc import PLAN_SCHEMA_VERSION, PlanDocument, PlanDocumentError
from pcaoa.uav.planner import plan
from pcaoa.uav.planners.registry import PlannerOutput, register_planner
from pcaoa.uav.request import Termination, make_request
from pcaoa.uav.scenario import get_preset

SEEN: dict[str, object] = {}


def _echo(scenario, *, n_control=5, rng=None, max_iter=None, time_limit=None, request=None):
    SEEN["request"] = request
    S, G = np.asarray(scenario.start, float), np.asarray(scenario.goal, float)
    ctrl = S + np.linspace(0, 1, 7)[1:-1, None] * (G - S)
    ctrl[:, 2] = 99.0
    return PlannerOutput(control_points=ctrl, params={"spacing_seen": request.proof.spacing})


@pytest.fixture
def echo():
    """A planner that records its request, registered for one test only."""
    from pcaoa.registries import Registry

    register_planner("test-request-echo", _echo, "records its request (tests)", "tests")
    yield "test-request-echo"
    Registry.of("planner")._items.pop("test-request-echo")


def test_plan_gives_its_request_to_a_planner_that_asks_for_it(echo):
    p = plan("paper", echo, seed=7, spacing=0.1, time_limit=30.0)
    req = SEEN["request"]
    assert req.proof.spacing == 0.1 and req.proof.ds == 0.5 and req.seed == 7 and p.seed == 7
    assert req.termination.time_limit == 30.0 and not req.termination.expired()
    assert p.params["spacing_seen"] == 0.1 and p.problem["certification_spacing"] == 0.1


def test_request_spawns_independent_reproducible_streams():
    r = make_request(get_preset("paper"), seed=3)
    a, b = r.spawn(2)
    xa, xb = a.rng.random(4), b.rng.random(4)
    assert not np.allclose(xa, xb)
    assert np.allclose(xa, make_request(get_preset("paper"), seed=3).spawn(2)[0].rng.random(4))
    assert np.allclose(r.rng.random(3), r.rng.random(3))  # the same root stream each time
    with pytest.raises(ParameterError, match="time_limit"):
        Termination(time_limit=-1.0)


def test_plan_document_round_trip_and_versions(tmp_path, echo):
    doc = plan("paper", echo, seed=1).to_dict()
    assert isinstance(doc, PlanDocument) and doc["schema_version"] == PLAN_SCHEMA_VERSION
    f = tmp_path / "plan.json"
    f.write_text(json.dumps(doc))
    back = read_plan(f)
    assert isinstance(back, PlanDocument) and back.path.shape[1] == 3 and back.feasible == doc["feasible"]
    assert back.scenario().name == "paper" and not back.is_fleet
    legacy = {k: v for k, v in doc.items() if k != "schema_version"}
    assert PlanDocument.from_dict(legacy).schema_version == 1
    with pytest.raises(PlanDocumentError, match="schema version 99"):
        PlanDocument.from_dict({**doc, "schema_version": 99})
    with pytest.raises(ExportError, match="not a plan"):
        PlanDocument.from_dict({"length": 3}, error=ExportError)
