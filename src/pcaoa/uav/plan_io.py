"""Reading ``plan.json``: the one validating reader of ``pcaoa view`` and ``pcaoa export``.

A plan document is written by :meth:`pcaoa.uav.planner.Plan.to_dict` (one vehicle: a dense
``path``) or :meth:`pcaoa.uav.fleet.FleetPlan.to_dict` (``"kind": "fleet"``: one
``trajectory`` per vehicle). A file given to ``view`` or ``export`` may have been cut,
hand-edited or be no plan at all, so :func:`read_plan_file` checks, before anything is
computed from it:

* the file: a regular file (not a folder, not ``/dev/zero``) of at most
  :data:`MAX_PLAN_BYTES`, UTF-8 text (UTF-16 is named as such);
* the JSON: integers of at most :data:`MAX_INT_DIGITS` digits, no key twice in an object,
  nesting of at most :data:`MAX_DEPTH` levels (no ``RecursionError``);
* the fields that ``view`` and ``export`` use: ``path`` (2 to :data:`MAX_PATH_POINTS`
  finite ``[x, y, z]`` points), ``feasible`` (``true``, ``false`` or ``null``: the string
  ``"false"`` is refused, not read as true), ``scenario_doc`` (an object), ``certification``
  and ``history`` (objects of the documented shape), and for fleets ``fleet`` (1 to
  :data:`MAX_FLEET` vehicles, each an ``id`` and a ``trajectory`` of 2 to
  :data:`MAX_PATH_POINTS` finite ``[t, x, y, z]`` rows with non-decreasing ``t``).

Every refusal is a :class:`PlanFileError` naming the field and the fix. Other keys are
kept as read (they are only printed).
"""

from __future__ import annotations

import json
import math
import numbers
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import PcaoaError

__all__ = ["PlanFileError", "read_plan_file", "parse_plan_text", "validate_plan", "check_endpoints",
           "MAX_PLAN_BYTES", "MAX_PATH_POINTS", "MAX_DEPTH", "MAX_INT_DIGITS", "MAX_FLEET"]

#: largest plan.json read (pcaoa plan writes well below 1 MiB, a fleet of 64 a few MiB; 200,000 points are about 12 MiB)
MAX_PLAN_BYTES = 32 * 2**20
#: most points of a dense path or rows of a fleet trajectory (pcaoa plan writes about 500)
MAX_PATH_POINTS = 200_000
#: deepest nesting of lists/objects (a plan document needs 5)
MAX_DEPTH = 32
#: integers with more digits are refused (Python refuses 4,300+ by default, with a traceback)
MAX_INT_DIGITS = 300
#: most vehicles of a fleet plan
MAX_FLEET = 1024

_FIX = "give a plan.json written by pcaoa plan"


class PlanFileError(PcaoaError, ValueError):
    """A plan.json cannot be read: not a file, not JSON, or a field of the wrong shape (the message names it)."""


def _field(name: str, message: str) -> PlanFileError:
    return PlanFileError(f"plan field {name!r}: {message}; {_FIX}")


def _parse_int(text: str) -> int:
    if len(text.lstrip("-")) > MAX_INT_DIGITS:
        raise PlanFileError(f"an integer of {len(text)} digits (at most {MAX_INT_DIGITS} are read); {_FIX}")
    return int(text)


def _no_duplicates(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for key, value in pairs:
        if key in out:
            raise PlanFileError(f"key {key!r} appears twice in the same object; keep one")
        out[key] = value
    return out


def _check_depth(doc: Any) -> None:
    stack: list[tuple[Any, int]] = [(doc, 1)]
    while stack:
        value, depth = stack.pop()
        if isinstance(value, dict):
            children: Any = value.values()
        elif isinstance(value, list):
            children = value
        else:
            continue
        if depth > MAX_DEPTH:
            raise PlanFileError(f"the document is nested more than {MAX_DEPTH} levels deep; {_FIX}")
        stack.extend((c, depth + 1) for c in children if isinstance(c, dict | list))


def parse_plan_text(text: str, where: str = "plan") -> dict[str, Any]:
    """Parse and validate the text of a plan.json (see the module doc); ``where`` names it in messages."""
    try:
        doc = json.loads(text, parse_int=_parse_int, object_pairs_hook=_no_duplicates)
    except json.JSONDecodeError as exc:
        raise PlanFileError(f"{where} is not JSON (line {exc.lineno}, column {exc.colno}: {exc.msg}); "
                            f"{_FIX}") from None
    except RecursionError:
        raise PlanFileError(f"{where} is nested too deeply to read (at most {MAX_DEPTH} levels); {_FIX}") from None
    _check_depth(doc)
    return validate_plan(doc, where)


def read_plan_file(path: str | Path) -> dict[str, Any]:
    """Read and validate a ``plan.json`` file (see the module doc).

    Raises
    ------
    PlanFileError
        Not a regular file, larger than :data:`MAX_PLAN_BYTES`, not UTF-8, not JSON, or a
        field of the wrong shape.
    """
    p = Path(path)
    if p.is_dir():
        raise PlanFileError(f"{p} is a folder; {_FIX}")
    if not p.exists():
        raise PlanFileError(f"{p} does not exist; {_FIX}")
    if not p.is_file():
        raise PlanFileError(f"{p} is not a regular file (a device or a pipe); {_FIX}")
    size = p.stat().st_size
    if size > MAX_PLAN_BYTES:
        raise PlanFileError(f"{p} has {size / 2**20:.0f} MiB; a plan.json has at most {MAX_PLAN_BYTES // 2**20} "
                            f"MiB ({MAX_PATH_POINTS:,} path points); {_FIX}")
    with p.open("rb") as fh:
        data = fh.read(MAX_PLAN_BYTES + 1)
    if len(data) > MAX_PLAN_BYTES:
        raise PlanFileError(f"{p} grew beyond {MAX_PLAN_BYTES // 2**20} MiB while being read; {_FIX}")
    if data[:2] in (b"\xff\xfe", b"\xfe\xff"):
        raise PlanFileError(f"{p} is UTF-16 text; save it as UTF-8 (pcaoa plan writes UTF-8)")
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise PlanFileError(f"{p} is not UTF-8 text (byte {exc.start}); save it as UTF-8 or {_FIX}") from None
    return parse_plan_text(text, str(p))


# ------------------------------------------------------------------ fields
def _is_number(v: Any) -> bool:
    return isinstance(v, numbers.Real) and not isinstance(v, bool)


def _points(value: Any, name: str, n: int, what: str) -> list[list[float]]:
    """A list of 2 to MAX_PATH_POINTS rows of ``n`` finite numbers."""
    if not isinstance(value, list):
        raise _field(name, f"must be a list of {what} points, got {_show(value)}")
    if not 2 <= len(value) <= MAX_PATH_POINTS:
        raise _field(name, f"must have 2 to {MAX_PATH_POINTS:,} {what} points, got {len(value):,}")
    for i, row in enumerate(value):
        if not (isinstance(row, list) and len(row) == n and all(_is_number(v) and math.isfinite(v) for v in row)):
            raise _field(f"{name}[{i}]", f"must be {n} finite numbers {what}, got {_show(row)}")
    return value


def _show(v: Any) -> str:
    if isinstance(v, dict):
        return "an object"
    if isinstance(v, list):
        if len(v) <= 4 and all(not isinstance(e, dict | list) for e in v):
            return "[" + ", ".join(_show(e) for e in v) + "]"
        return f"a list of {len(v)} items"
    text = json.dumps(v) if isinstance(v, str | bool) or v is None else repr(v)
    return text if len(text) <= 40 else text[:37] + "..."


def _flag(doc: dict[str, Any], key: str, name: str) -> None:
    v = doc.get(key)
    if v is not None and not isinstance(v, bool):
        hint = " (a string: remove the quotes)" if isinstance(v, str) else ""
        raise _field(name, f"must be true, false or null, got {_show(v)}{hint}")


def _number_or_null(doc: dict[str, Any], key: str, name: str) -> None:
    v = doc.get(key)
    if v is not None and not _is_number(v):
        raise _field(name, f"must be a number or null, got {_show(v)}")


def _object(doc: dict[str, Any], key: str) -> dict[str, Any]:
    v = doc.get(key)
    if v is None:
        return {}
    if not isinstance(v, dict):
        raise _field(key, f"must be an object, got {_show(v)}")
    return v


def _history(doc: dict[str, Any]) -> None:
    h = _object(doc, "history")
    if not h:
        return
    for key in ("nit", "nfev", "best"):
        if not isinstance(h.get(key), list):
            raise _field(f"history.{key}", f"must be a list, got {_show(h.get(key))}")
    if not len(h["nit"]) == len(h["nfev"]) == len(h["best"]):
        raise _field("history", "nit, nfev and best must have the same length")
    for key in ("nit", "nfev"):
        if not all(_is_number(v) and math.isfinite(v) for v in h[key]):
            raise _field(f"history.{key}", "must hold finite numbers")
    if not all((_is_number(v) and not math.isnan(v)) or v in (None, "inf", "-inf") for v in h["best"]):
        raise _field("history.best", "must hold numbers (or null / \"inf\" for none yet)")


def _fleet(doc: dict[str, Any]) -> None:
    fleet = doc["fleet"]
    if not isinstance(fleet, list) or not 1 <= len(fleet) <= MAX_FLEET:
        got = f"{len(fleet)} vehicles" if isinstance(fleet, list) else _show(fleet)
        raise _field("fleet", f"must be a list of 1 to {MAX_FLEET} vehicles, got {got}")
    seen: set[str] = set()
    for k, v in enumerate(fleet):
        name = f"fleet[{k}]"
        if not isinstance(v, dict):
            raise _field(name, f"must be an object with id and trajectory, got {_show(v)}")
        vid = v.get("id")
        if not isinstance(vid, str) or not vid.isprintable() or not vid.strip() or vid in seen:
            raise _field(f"{name}.id", f"must be a unique printable string, got {_show(vid)}")
        seen.add(vid)
        rows = _points(v.get("trajectory"), f"{name}.trajectory", 4, "[t, x, y, z]")
        if any(b[0] < a[0] for a, b in zip(rows, rows[1:], strict=False)):
            raise _field(f"{name}.trajectory", "times t must not decrease")
        _flag(v, "feasible", f"{name}.feasible")
        for key in ("length", "flight_time_s", "delay_s"):
            _number_or_null(v, key, f"{name}.{key}")


def validate_plan(doc: Any, where: str = "plan") -> dict[str, Any]:
    """Check the fields of a plan document that ``view`` and ``export`` use (see the module doc).

    Returns
    -------
    dict
        ``doc`` itself.

    Raises
    ------
    PlanFileError
        Naming the first field of the wrong shape.
    """
    if not isinstance(doc, dict):
        raise PlanFileError(f"{where} is not a plan (a JSON object with 'path' or 'fleet'); {_FIX}")
    if "fleet" in doc:
        _fleet(doc)
    elif "path" in doc:
        _points(doc["path"], "path", 3, "[x, y, z]")
    else:
        raise PlanFileError(f"{where} is not a plan (no 'path' or 'fleet'); {_FIX}")
    _flag(doc, "feasible", "feasible")
    sd = doc.get("scenario_doc")
    if sd is not None and not isinstance(sd, dict):
        raise _field("scenario_doc", f"must be the scenario object, got {_show(sd)}")
    for key in ("scenario", "algorithm", "run_id"):
        if doc.get(key) is not None and not isinstance(doc[key], str):
            raise _field(key, f"must be a string, got {_show(doc[key])}")
    cert = _object(doc, "certification")
    _flag(cert, "proven", "certification.proven")
    for key in ("clearance_lower_bound", "spacing"):
        _number_or_null(cert, key, f"certification.{key}")
    _history(doc)
    for key in ("length", "min_clearance", "time_s", "nfev", "clearance_lower_bound"):
        _number_or_null(doc, key, key)
    for key in ("problem", "flight", "params", "terms"):
        _object(doc, key)
    return doc


def check_endpoints(path: Any, start: Any, goal: Any, *, tol: float) -> None:
    """Refuse a dense path that does not run from ``start`` to ``goal`` (a cut or reversed plan).

    Raises
    ------
    PlanFileError
        If the first point is farther than ``tol`` from ``start`` or the last from ``goal``.
    """
    p = np.asarray(path, dtype=float)
    for where, point, want in (("first", p[0], start), ("last", p[-1], goal)):
        d = float(np.linalg.norm(point - np.asarray(want, dtype=float)))
        if not d <= tol:
            end = "start" if where == "first" else "goal"
            raise PlanFileError(
                f"plan field 'path': its {where} point {np.round(point, 6).tolist()} is {d:.4g} from the scenario's "
                f"{end} {np.round(np.asarray(want, float), 6).tolist()} (a cut, reversed or edited plan); re-plan, "
                "or export the plan.json that pcaoa plan wrote")
