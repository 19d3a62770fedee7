"""Fleet documents are validated as strictly as single scenarios, naming the field."""

from __future__ import annotations

import copy

import pytest
from _fleet import HEAD_ON, flat_fleet

from pcaoa.uav.fleet.presets import crossing_doc, fleet_preset_names, random_fleet_scenario
from pcaoa.uav.fleet.scenario import fleet_from_dict, load_fleet
from pcaoa.uav.scenario import ScenarioError


def test_crossing_preset_loads_with_eight_vehicles_through_the_pass() -> None:
    fl = load_fleet("crossing")
    assert len(fl.vehicles) == 8 and fl.separation == 2.5
    assert {v.id[0] for v in fl.vehicles} == {"e", "w"}
    assert "crossing" in fleet_preset_names()
    for v in fl.vehicles:  # south-west side to north-east side or back: the wall lies between
        assert (v.start[0] + v.start[1] - 100) * (v.goal[0] + v.goal[1] - 100) < 0


@pytest.mark.parametrize("n", [2, 4, 16, 20])
def test_crossing_sizes_are_valid(n: int) -> None:
    assert len(fleet_from_dict(crossing_doc(n)).vehicles) == n


def _raises(doc: dict, field: str) -> str:
    with pytest.raises(ScenarioError) as exc:
        fleet_from_dict(doc)
    assert f"'{field}" in str(exc.value), str(exc.value)
    return str(exc.value)


def test_duplicate_ids_are_refused() -> None:
    v = copy.deepcopy(HEAD_ON)
    v[1]["id"] = "a"
    assert "duplicate id" in _raises(flat_fleet(v), "fleet[1].id")


def test_starts_closer_than_the_separation_are_refused() -> None:
    v = copy.deepcopy(HEAD_ON)
    v[1]["start"] = [3, 21, 10]
    v[1]["goal"] = [30, 30, 10]
    msg = _raises(flat_fleet(v), "fleet[1].start")
    assert "closer than the separation" in msg and "'a'" in msg and "'b'" in msg


def test_start_inside_the_terrain_names_the_vehicle_field() -> None:
    v = copy.deepcopy(HEAD_ON)
    v[0]["start"] = [2, 20, -1]
    _raises(flat_fleet(v), "fleet[0].start")


def test_start_inside_a_threat_is_refused() -> None:
    doc = flat_fleet(HEAD_ON)
    doc["threats"] = [{"x": 38, "y": 20, "radius": 2, "top": 15}]
    assert "inside threats[0]" in _raises(doc, "fleet[0].goal")


@pytest.mark.parametrize("edit, field", [
    (lambda d: d.update(fleet=d["fleet"][:1]), "fleet"),
    (lambda d: d.update(separation=0), "separation"),
    (lambda d: d.pop("separation"), "separation"),
    (lambda d: d.update(start=[1, 1, 1]), "start"),
    (lambda d: d["fleet"][0].update(speed=3), "fleet[0].speed"),
    (lambda d: d["fleet"][0].update(cruise_speed=0), "fleet[0].cruise_speed"),
    (lambda d: d["fleet"][1].update(departure_s=-1), "fleet[1].departure_s"),
    (lambda d: d["fleet"][1].update(id="a b"), "fleet[1].id"),
])
def test_malformed_fleet_fields_are_named(edit, field) -> None:
    doc = flat_fleet(HEAD_ON)
    edit(doc)
    _raises(doc, field)


def test_random_fleet_is_valid_and_reproducible() -> None:
    a, b = random_fleet_scenario(5, 6), random_fleet_scenario(5, 6)
    assert a == b and a != random_fleet_scenario(6, 6)
    fl = fleet_from_dict(a)
    assert len(fl.vehicles) == 6 and fl.separation == 3.0
