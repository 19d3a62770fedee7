"""The plan document: the one type of ``plan.json`` (written by ``pcaoa plan``, read by export, viewer, reference).

:class:`PlanDocument` is the JSON object itself (a ``dict``, so it serialises as it is and a reader
that only needs ``doc["path"]`` keeps working) with a schema version, one reader
(:meth:`PlanDocument.from_dict`, :meth:`PlanDocument.read`, on the validation of
:mod:`pcaoa.uav.plan_io`) that checks what every consumer needs, and typed accessors.
:meth:`pcaoa.uav.planner.Plan.to_dict` writes one; a fleet plan is one with a ``fleet`` list.

Keys (schema version 1): ``schema_version``, ``scenario``, ``scenario_doc``, ``algorithm``,
``params``, ``seed``, ``nfev``, ``time_s``, ``length``, ``feasible``, ``min_clearance``,
``clearance_lower_bound``, ``terms``, ``cost``, ``control_points``, ``path``, ``history``,
``problem``, ``certification``; optional ``flight``, ``extra``, ``reference``, ``gap_to_ub``,
``gap_bound``, ``fleet``. A document without ``schema_version`` (written before it existed) reads
as version 1.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..errors import PcaoaError, ScenarioError
from .plan_io import PlanFileError, read_plan_file, validate_plan

__all__ = ["PlanDocument", "PLAN_SCHEMA_VERSION", "PlanDocumentError"]

#: the version :meth:`PlanDocument.to_dict` writes and the newest :meth:`PlanDocument.from_dict` reads
PLAN_SCHEMA_VERSION = 1


class PlanDocumentError(PcaoaError, ValueError):
    """A plan document cannot be read (not JSON, not a plan, a newer schema)."""


class PlanDocument(dict[str, Any]):
    """A ``plan.json`` document (see the module docstring)."""

    @classmethod
    def from_dict(cls, doc: Any, *, error: type[Exception] = PlanDocumentError, where: str = "plan") \
            -> PlanDocument:
        """Check a plan document (:func:`pcaoa.uav.plan_io.validate_plan` and the schema version) and wrap it.

        Parameters
        ----------
        doc
            The JSON object (a mapping with ``path``, or ``fleet`` for a fleet plan).
        error
            The exception type raised (a reader's own, e.g. the export's or the viewer's).
        where
            Names the document in messages (a file name).

        Raises
        ------
        error
            A field of the wrong shape (named), or a schema version this pcaoa cannot read.
        """
        if isinstance(doc, PlanDocument):
            return doc
        try:
            validate_plan(dict(doc) if isinstance(doc, Mapping) else doc, where)
        except PlanFileError as exc:
            raise error(str(exc)) from None
        version = doc.get("schema_version", PLAN_SCHEMA_VERSION)
        if isinstance(version, bool) or not isinstance(version, int) or version < 1:
            raise error(f"{where}: schema_version must be a positive integer, got {version!r}")
        if version > PLAN_SCHEMA_VERSION:
            raise error(f"{where} has plan schema version {version}; this pcaoa reads up to "
                        f"{PLAN_SCHEMA_VERSION} (upgrade pcaoa)")
        return cls(doc)

    @classmethod
    def read(cls, path: str | Path, *, error: type[Exception] = PlanDocumentError) -> PlanDocument:
        """Read and check a ``plan.json`` file (:func:`pcaoa.uav.plan_io.read_plan_file`: size, JSON, fields).

        Raises
        ------
        error
            The path is a folder or missing, the file is too large, not UTF-8 JSON, or not a plan.
        """
        try:
            doc = read_plan_file(path)
        except PlanFileError as exc:
            raise error(str(exc)) from None
        return cls.from_dict(doc, error=error, where=str(path))

    def to_dict(self) -> dict[str, Any]:
        """The JSON object, with ``schema_version``."""
        return {"schema_version": PLAN_SCHEMA_VERSION, **self}

    @property
    def schema_version(self) -> int:
        return int(self.get("schema_version", PLAN_SCHEMA_VERSION))

    @property
    def is_fleet(self) -> bool:
        return bool(self.get("fleet"))

    @property
    def path(self) -> NDArray[np.float64]:
        """The dense path ``(m, 3)``."""
        return np.asarray(self["path"], dtype=float).reshape(-1, 3)

    @property
    def feasible(self) -> bool | None:
        v = self.get("feasible")
        return None if v is None else bool(v)

    @property
    def certification(self) -> dict[str, Any]:
        return dict(self.get("certification") or {})

    def scenario(self, base_dir: Path | str | None = None) -> Any:
        """The scenario rebuilt from ``scenario_doc`` (a fleet's shared world for a fleet plan).

        Raises
        ------
        ScenarioError
            No ``scenario_doc``, or it cannot be rebuilt (a DEM file that moved).
        """
        sd = self.get("scenario_doc")
        if not isinstance(sd, dict):
            raise ScenarioError("the plan has no scenario_doc (the full scenario); use a plan.json written by "
                                "pcaoa plan or give the scenario")
        if "fleet" in sd:
            from .fleet.scenario import fleet_from_dict

            return fleet_from_dict(sd).world
        from .scenario import scenario_from_dict

        return scenario_from_dict(sd, base_dir)
