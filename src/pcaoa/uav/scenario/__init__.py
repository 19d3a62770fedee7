"""Planning scenarios: box, start, goal, terrain, clearance, threats, limits (SPEC §9.2, §9.6).

A scenario is a JSON document with ``"version": 1``. One reader,
:func:`scenario_from_dict`, validates every kind (analytic terrain, DEM terrain,
geographic points) strictly through one typed field layer
(:mod:`pcaoa.uav.scenario.fields`): unknown keys, wrong types, non-finite or absurd
numbers, a start or goal outside the box, below terrain + clearance or inside a threat
raise :class:`ScenarioError` naming the field and the fix.

Modules: :mod:`.model` (the records), :mod:`.fields` (typed reading, strict JSON),
:mod:`.reader` (the rules), :mod:`.geographic` (the DEM half).
"""

from __future__ import annotations

import os
import stat
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from ...errors import ScenarioError
from ..presets import preset_doc, preset_names
from .fields import MAX_MAGNITUDE, loads
from .model import SCHEMA_VERSION, Limits, Scenario, Threat
from .reader import scenario_from_dict, terrain_from_dict

__all__ = [
    "Threat", "Limits", "Scenario", "ScenarioError", "scenario_from_dict", "terrain_from_dict", "load_scenario",
    "read_scenario_file", "list_presets", "get_preset", "SCHEMA_VERSION", "MAX_MAGNITUDE",
]

#: scenario files larger than this are refused before reading (a scenario is a few kB)
MAX_FILE_BYTES = 64 * 1024 * 1024


def list_presets() -> list[str]:
    """Names of the built-in scenarios, easiest first."""
    return preset_names()


def get_preset(name: str) -> Scenario:
    """The built-in scenario ``name`` (see :mod:`pcaoa.uav.presets`).

    Parameters
    ----------
    name
        A preset name, as :func:`list_presets` gives them (``"paper"``, ``"ridge"``, ...).

    Raises
    ------
    ScenarioError
        If there is no such preset (the message lists them).
    """
    try:
        doc = preset_doc(name)
    except KeyError:
        from ..fleet.presets import fleet_preset_names

        if name in fleet_preset_names():
            raise ScenarioError(f"{name!r} is a fleet preset (several vehicles): plan it with pcaoa plan -s {name} "
                                "or pcaoa.uav.fleet.plan_fleet") from None
        raise ScenarioError(f"unknown scenario preset {name!r}; {_all_presets()} (or pass a path to a scenario JSON "
                            "file; pcaoa scenario list describes them)") from None
    return scenario_from_dict(doc)


def _all_presets() -> str:
    """Every preset name ``pcaoa scenario list`` shows: analytic, real DEM and fleets."""
    from ..fleet.presets import fleet_preset_names
    from ..presets import REAL_PRESETS

    analytic = [n for n in list_presets() if n not in REAL_PRESETS]
    return (f"presets are {', '.join(analytic)}; real DEM: {', '.join(REAL_PRESETS)}; fleets: "
            f"{', '.join(fleet_preset_names())}")


def read_scenario_file(path: str | Path) -> Any:
    """The JSON document of a scenario file (strictly parsed, see :func:`.fields.loads`).

    Raises
    ------
    ScenarioError
        The path is missing, a directory, not a regular file, too large, not UTF-8 or
        not JSON.
    """
    p = Path(path)
    try:
        st = os.stat(p)
    except FileNotFoundError:
        raise ScenarioError(f"scenario file {str(p)!r} does not exist") from None
    except OSError as exc:
        raise ScenarioError(f"scenario file {str(p)!r} cannot be read: {exc.strerror}") from None
    if stat.S_ISDIR(st.st_mode):
        raise ScenarioError(f"{p} is a directory, not a scenario file; give the JSON file inside it")
    if not stat.S_ISREG(st.st_mode):
        raise ScenarioError(f"{p} is not a regular file (a device or pipe?); give a scenario JSON file")
    if st.st_size > MAX_FILE_BYTES:
        raise ScenarioError(f"{p} is {st.st_size} bytes, too large for a scenario (at most {MAX_FILE_BYTES})")
    try:
        text = p.read_text(encoding="utf-8")
    except UnicodeDecodeError:
        raise ScenarioError(f"{p}: not a UTF-8 text file") from None
    except OSError as exc:
        raise ScenarioError(f"{p} cannot be read: {exc.strerror}") from None
    try:
        return loads(text)
    except ScenarioError as exc:
        raise ScenarioError(f"{p}: {exc}") from None


def load_scenario(source: str | Path | Scenario | Mapping[str, Any]) -> Scenario:
    """A scenario from a preset name, a JSON file path, a scenario document or a :class:`Scenario`.

    Parameters
    ----------
    source
        A :class:`Scenario` (returned as is); a mapping (a scenario document, read by
        :func:`scenario_from_dict`); a :class:`~pathlib.Path`, a string ending in
        ``.json`` or naming an existing file (read as a scenario file, relative DEM
        paths resolved against its folder); else a preset name.

    Raises
    ------
    ScenarioError
        If the file is not valid JSON or not a valid scenario, or the name is unknown.
    """
    if isinstance(source, Scenario):
        return source
    if isinstance(source, Mapping):
        return scenario_from_dict(source)
    if not isinstance(source, str | os.PathLike):
        raise ScenarioError(f"a scenario is a preset name, a JSON file path or a document, got "
                            f"{type(source).__name__}")
    text = os.fspath(source)
    path = Path(text)
    if isinstance(source, os.PathLike) or text.endswith(".json") or os.sep in text or path.exists():
        doc = read_scenario_file(path)
        try:
            return scenario_from_dict(doc, path.parent)
        except ScenarioError as exc:
            raise type(exc)(f"{text}: {exc}") from None
    return get_preset(text)
