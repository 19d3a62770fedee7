"""The plan document: the one type of ``plan.json`` (written by ``pcaoa plan``, read by export, viewer, reference).

:class:`PlanDocument` is the JSON object itself (a ``dict``, so it serialises as it is and a reader
that only needs ``doc["path"]`` keeps working) with a schema version, one reader
(:meth:`PlanDocument.from_dict`, :meth:`PlanDocument.read`) that checks what every consumer needs,
and typed accessors. :meth:`pcaoa.uav.planner.Plan.to_dict` writes one; a fleet plan is one with a
``fleet`` list.

Keys (schema version 1): ``schema_version``, ``scenario``, ``scenario_doc``, ``algorithm``,
``params``, ``seed``, ``nfev``, ``time_s``, ``length``, ``feasible``, ``min_clearance``,
``clearance_lower_bound``, ``terms``, ``cost``, ``control_points``, ``path``, ``history``,
``problem``, ``certification``; optional ``flight``, ``extra``, ``reference``, ``gap_to_ub``,
``gap_bound``, ``fleet``. A document without ``schema_version`` (written before it existed) reads
as version 1.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..errors import PcaoaError, ScenarioError

__all__ = ["PlanDocument", "PLAN_SCHEMA_VERSION", "PlanDocumentError"]

#: the version :meth:`PlanDocument.to_dict` writes and the newest :meth:`PlanDocument.from_dict` reads
PLAN_SCHEMA_VERSION = 1


class PlanDocumentError(PcaoaError, ValueError):
    """A plan document cannot be read (not JSON, not a plan, a newer schema)."""


class PlanDocument(dict[str, Any]):
    """A ``plan.json`` document (see the module docstring)."""

    @classmethod
    def from_dict(cls, doc: Any, *, error: type[Exception] = PlanDocumentError, where: str = "the plan") \
            -> PlanDocument:
        """Check a plan document and wrap it.

        Parameters
        ----------
        doc
            The JSON object (a mapping with ``path``, or ``fleet`` for a fleet plan).
        error
            The exception type raised (a reader's own, e.g. the export's).
        where
            Names the document in messages (a file name).

        Raises
        ------
        error
            Not a mapping, no ``path`` (nor ``fleet``), or a schema version this pcaoa cannot read.
        """
        if isinstance(doc, PlanDocument):
            return doc
        if not isinstance(doc, Mapping) or ("path" not in doc and "fleet" not in doc):
            raise error(f"{where} is not a plan (no 'path'); give a plan.json written by pcaoa plan")
        version = doc.get("schema_version", PLAN_SCHEMA_VERSION)
        if isinstance(version, bool) or not isinstance(version, int) or version < 1:
            raise error(f"{where}: schema_version must be a positive integer, got {version!r}")
        if version > PLAN_SCHEMA_VERSION:
            raise error(f"{where} has plan schema version {version}; this pcaoa reads up to "
                        f"{PLAN_SCHEMA_VERSION} (upgrade pcaoa)")
        return cls(doc)

    @classmethod
    def read(cls, path: str | Path, *, error: type[Exception] = PlanDocumentError) -> PlanDocument:
        """Read and check a ``plan.json`` file.

        Raises
        ------
        error
            The path is a directory or missing, the file is not UTF-8 JSON, or not a plan.
        """
        p = Path(path)
        if p.is_dir():
            raise error(f"{p} is a directory; give a plan.json written by pcaoa plan")
        if not p.is_file():
            raise error(f"{p} does not exist; give a plan.json written by pcaoa plan")
        try:
            doc = json.loads(p.read_text(encoding="utf-8"))
        except (ValueError, UnicodeDecodeError, RecursionError) as exc:  # ValueError: bad JSON, huge integers
            raise error(f"{p} is not JSON ({exc}); give a plan.json written by pcaoa plan") from None
        return cls.from_dict(doc, error=error, where=str(p))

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
