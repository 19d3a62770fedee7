"""One name space for optimizers, planners and export formats (pcaoa.registries)."""

from __future__ import annotations

import pytest

from pcaoa.errors import RegistryError
from pcaoa.registries import BUILTIN, KINDS, Registry, all_names, kind_of


def test_builtins_of_every_kind_are_registered_once():
    names = all_names()
    assert {"pcaoa", "de", "cmaes"} <= {n for n, k in names.items() if k == "optimizer"}
    assert {"corridor", "aca", "reference"} <= {n for n, k in names.items() if k == "planner"}
    assert {"qgc-plan", "wpl", "geojson", "kml"} <= {n for n, k in names.items() if k == "format"}
    assert set(BUILTIN) == set(KINDS)
    assert kind_of("corridor") == "planner" and kind_of("pcaoa") == "optimizer" and kind_of("nope") is None


@pytest.mark.parametrize("kind, taken", [("planner", "pcaoa"), ("optimizer", "corridor"), ("format", "de"),
                                         ("planner", "kml")])
def test_a_name_taken_by_any_kind_is_refused(kind, taken):
    with pytest.raises(RegistryError, match="already registered"):
        Registry.of(kind).add(taken, object())


def test_public_registration_functions_refuse_collisions_across_kinds():
    from pcaoa.uav.export import ExportFormat, register_format
    from pcaoa.uav.export.mission import ExportError
    from pcaoa.uav.planners.registry import register_planner

    with pytest.raises(RegistryError, match="optimizer named 'de'"):
        register_planner("de", lambda *a, **k: None, "x", "y")
    with pytest.raises(ExportError, match="planner named 'aca'"):
        register_format(ExportFormat("aca", ".x", lambda m: ""))
    with pytest.raises(RegistryError):
        Registry("not-a-kind")
