"""Reference optimum, certified lower bound and optimality gap of a scenario (SPEC §9.5).

For a scenario (start ``S``, goal ``G``, terrain, box, clearance, threats) this module computes

* ``lb0 = |SG|``, always a valid lower bound on the length of any path;
* ``lb1``, the cut bound (:mod:`pcaoa.uav.planners.reference.bound`): every path crosses each vertical plane
  separating ``S`` and ``G`` at a feasible point ``p``, so ``L >= min_p |S - p| + |p - G|``; the
  largest certified value over many planes. It is strengthened by ordered *pairs* of planes: a path
  crosses the first at ``p1`` before it first reaches the second at ``p2``, so
  ``L >= min |S p1| + |p1 p2| + |p2 G|`` (on the ``paper`` preset this closes the bracket from
  about 0.13 % with one plane to under 0.01 %). Where the bracket is still above 0.5 % (routes that
  twist between several obstacles), more planes are inserted one at a time into an ordered chain
  (:mod:`pcaoa.uav.planners.reference.chain`), whose certified minimum bounds ``L`` the same way;
* ``ub``, the length of a feasible near-optimal polyline (:mod:`pcaoa.uav.planners.reference.path`): lattice
  shortest paths of distinct routes, shortcut, then ground-track refinement with the exact
  altitude profile (upper convex hull of the floor profile); certified by a continuous-safe check.

``lb0 <= lb1 <= L* <= ub`` for the optimum ``L*`` over all feasible curves. Results are cached per
scenario as JSON (key: sha256 of the canonical scenario document and of the algorithm version).

What the reference honours and ignores
--------------------------------------
Honoured: the box, terrain + clearance, threat cylinders (obstacles in the lattice, exact
segment-cylinder tests in every check, raised floor in the altitude profile and in ``lb1``) and
no-fly zones (the same, through the constraint list; ``lb1`` counts a zone where it covers a whole
piece of a cut plane and leaves no room under it).
Climb and descent limits: the hull profile has the smallest steepest slopes over its ground track;
the certificate checks them and ``ub`` is infinite when they are broken. Turn limits
(``min_turn_radius``, ``max_turn_deg``): the ground track's corners are rounded by fillets of the
radius (:func:`pcaoa.uav.fillet.fillet_track`, sampled finely enough for ``max_turn_deg``), the
profile is recomputed over the rounded track and the certificate checks the track's discrete
turn radius and heading changes (:func:`pcaoa.uav.fillet.track_turn_radius`). The rounded track
is a feasible, not the shortest, turn-limited path: ``ub`` stays an upper bound of the limited
optimum, and ``lb1`` (which ignores every flight limit) a valid, looser lower bound.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from ...fillet import fillet_track, track_turn_radius
from ...safety.constraints import certify
from ...safety.settings import SPACING_FACTOR, proof_settings
from ...safety.validity import scale_of
from ...vehicle import climb_limits, turn_limits
from ..band_path import band_ub, has_band
from .bound import CutPlane, cut_lower_bound
from .chain import chain_lower_bound, grow_chain
from .hull import polyline_certificate, track_profile_path
from .path import lattice_routes, refine_track, shortcut

if TYPE_CHECKING:
    from ...scenario import Scenario

__all__ = [
    "ALGORITHM_VERSION",
    "Reference",
    "compute_reference",
    "attach_reference",
    "gap_table",
    "default_cache_dir",
    "scenario_key",
]

#: bump when the computation changes so that cached results are recomputed
ALGORITHM_VERSION = "reference-8"  # 8: lb1 honours no-fly zones

FloatArray = NDArray[np.float64]


@dataclass
class Reference:
    """Bounds on the shortest feasible path of a scenario.

    Attributes
    ----------
    scenario
        Name of the scenario the bounds belong to.
    lb0, lb1, ub
        ``|SG|``, the certified cut bound, the length of the certified ``path``.
    path
        The ``ub`` polyline, shape ``(m, 3)``, from start to goal.
    feasible
        Whether ``path`` passed the continuous-safe certificate (which implies the dense check).
    certificate
        Details of that check (``min_clearance``, ``max_climb_deg``, ``max_turn_deg``, ...).
    info
        How the bounds were found (cut plane, routes, lift, timings).
    time_s
        Computation time (of the original computation when loaded from the cache).
    key
        Cache key.
    cached
        True when this object was read from the cache.
    """

    scenario: str
    lb0: float
    lb1: float
    ub: float
    path: FloatArray
    feasible: bool
    certificate: dict[str, Any] = field(default_factory=dict)
    info: dict[str, Any] = field(default_factory=dict)
    time_s: float = 0.0
    key: str = ""
    cached: bool = False

    @property
    def bracket(self) -> float:
        """Relative width ``(ub - lb1) / lb1`` of the bracket around the optimum (``inf`` without ``ub``)."""
        if not math.isfinite(self.lb1):
            return math.inf if math.isfinite(self.ub) else math.nan
        return (self.ub - self.lb1) / self.lb1

    @property
    def infeasible(self) -> bool:
        """True when ``lb1`` is infinite: some cut plane has no feasible point, so no feasible path exists."""
        return math.isinf(self.lb1)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (the cache file format)."""
        return {
            "scenario": self.scenario,
            "version": ALGORITHM_VERSION,
            "key": self.key,
            "lb0": self.lb0,
            "lb1": _finite_or_none(self.lb1),
            "ub": _finite_or_none(self.ub),
            "bracket": _finite_or_none(self.bracket),
            "feasible": self.feasible,
            "time_s": self.time_s,
            "certificate": _clean(self.certificate),
            "info": _clean(self.info),
            "path": np.asarray(self.path).tolist(),
        }

    @classmethod
    def from_dict(cls, doc: dict[str, Any]) -> Reference:
        return cls(
            scenario=str(doc["scenario"]),
            lb0=float(doc["lb0"]),
            lb1=math.inf if doc["lb1"] is None else float(doc["lb1"]),
            ub=math.inf if doc["ub"] is None else float(doc["ub"]),
            path=np.asarray(doc["path"], dtype=float).reshape(-1, 3),
            feasible=bool(doc["feasible"]),
            certificate=dict(doc.get("certificate", {})),
            info=dict(doc.get("info", {})),
            time_s=float(doc.get("time_s", 0.0)),
            key=str(doc.get("key", "")),
        )


def _clean(obj: Any) -> Any:
    """A copy with numpy scalars as Python numbers and non-finite floats as None (strict JSON)."""
    if isinstance(obj, dict):
        return {str(k): _clean(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_clean(v) for v in obj]
    if isinstance(obj, (np.floating, float)):
        return float(obj) if math.isfinite(float(obj)) else None
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, np.bool_):
        return bool(obj)
    if isinstance(obj, np.ndarray):
        return _clean(obj.tolist())
    return obj


def _finite_or_none(v: float) -> float | None:
    """JSON has no inf / NaN: a missing bound is written as null."""
    return float(v) if math.isfinite(v) else None


# ---------------------------------------------------------------------------------------- caching
def default_cache_dir() -> Path:
    """``$PCAOA_CACHE_DIR``, else ``$XDG_CACHE_HOME/pcaoa``, else ``~/.cache/pcaoa``."""
    env = os.environ.get("PCAOA_CACHE_DIR")
    if env:
        return Path(env)
    xdg = os.environ.get("XDG_CACHE_HOME")
    return (Path(xdg) if xdg else Path.home() / ".cache") / "pcaoa"


def _scenario_doc(scenario: Scenario) -> dict[str, Any]:
    doc = scenario.to_dict()
    return json.loads(json.dumps(doc, default=_json_default))


def _json_default(obj: Any) -> Any:
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, (np.floating, np.integer)):
        return obj.item()
    if isinstance(obj, Path):
        return str(obj)
    raise TypeError(f"cannot serialise {type(obj).__name__}")


def scenario_key(scenario: Scenario, **options: Any) -> str:
    """sha256 of the canonical scenario JSON, the algorithm version and non-default options.

    The scenario ``name`` and ``description`` are left out: two scenarios with the same content share the cache entry.
    A gridded (DEM) terrain is also keyed by the sha256 of its height grid, so a changed file (or
    two in-memory grids with the same document) never share an entry.
    """
    doc = _scenario_doc(scenario)
    doc.pop("name", None)
    doc.pop("description", None)
    heights = getattr(scenario.terrain, "heights", None)
    if heights is not None:  # a gridded terrain: key by its content, not only by its file name
        grid = np.ascontiguousarray(np.asarray(heights, dtype=np.float64))
        doc["terrain_grid"] = {"sha256": hashlib.sha256(grid.tobytes()).hexdigest(), "shape": list(grid.shape),
                               "spacing": [float(getattr(scenario.terrain, "dx", 0.0)),
                                           float(getattr(scenario.terrain, "dy", 0.0))]}
    payload = {"scenario": doc, "version": ALGORITHM_VERSION, "options": options}
    text = json.dumps(payload, sort_keys=True, separators=(",", ":"), default=_json_default)
    return hashlib.sha256(text.encode()).hexdigest()


def _cache_file(cache_dir: Path, key: str) -> Path:
    return cache_dir / "reference" / f"{key}.json"


# ------------------------------------------------------------------------------------- computing
def _ub_path(scenario: Scenario, *, spacing: float, opt_step: float, final_step: float, max_vertices: int,
             maxfev: int, n_routes: int, route_keep: float = 0.01,
             scale: float = 1.0) -> tuple[FloatArray, dict[str, Any]]:
    """Best certified route: lattice -> shortcut -> ground-track refinement -> lifted hull profile."""
    S, G = np.asarray(scenario.start, dtype=float), np.asarray(scenario.goal, dtype=float)
    straight = np.vstack([S, G])
    cert = polyline_certificate(scenario, straight, spacing=SPACING_FACTOR * scale)
    if cert["feasible"]:
        return straight, {"routes": [{"route": "straight", "length": cert["length"]}], "lift": 0.0}
    t0 = time.perf_counter()
    routes = lattice_routes(scenario, spacing=spacing, n_routes=n_routes)
    t_lattice = time.perf_counter() - t0
    candidates: list[tuple[float, FloatArray]] = []
    notes: list[dict[str, Any]] = []
    stage1: list[tuple[float, FloatArray, int]] = []
    for k, route in enumerate(routes):
        sc = shortcut(scenario, route)
        sc_len = float(np.linalg.norm(np.diff(sc, axis=0), axis=1).sum())
        if polyline_certificate(scenario, sc, spacing=SPACING_FACTOR * scale)["feasible"]:
            candidates.append((sc_len, sc))
        inner0 = sc[1:-1, :2]
        length, inner = refine_track(scenario, inner0, step=opt_step, max_vertices=max(1, len(inner0)),
                                     maxfev=maxfev)
        notes.append({"route": k, "lattice_length": float(np.linalg.norm(np.diff(route, axis=0), axis=1).sum()),
                      "shortcut_length": sc_len, "first_round_length": float(length)})
        stage1.append((float(length), inner, k))
    # one more start: the straight ground track (over everything), which needs no lattice
    over = (0.5 * (S[:2] + G[:2]))[None]
    length, inner = refine_track(scenario, over, step=opt_step, max_vertices=1, maxfev=maxfev)
    notes.append({"route": "over", "first_round_length": float(length)})
    stage1.append((float(length), inner, len(notes) - 1))
    best1 = min((r[0] for r in stage1), default=math.inf)
    for length, inner, k in stage1:
        if not math.isfinite(length) or length > best1 * (1 + route_keep):
            notes[k]["dropped"] = True  # clearly worse route: not refined further
            continue
        length, inner = refine_track(scenario, inner, step=opt_step, max_vertices=max_vertices, maxfev=maxfev)
        notes[k].update({"refined_length": float(length), "n_vertices": int(len(inner))})
        track = np.vstack([S[:2], inner, G[:2]])
        lift = 1e-4 * scale
        for _ in range(8):
            _, path = track_profile_path(scenario, track, step=final_step, lift=lift)
            c = polyline_certificate(scenario, path, spacing=SPACING_FACTOR * scale)
            if c["feasible"]:
                candidates.append((c["length"], path))
                notes[k]["lift"] = lift
                notes[k]["certified_length"] = float(c["length"])
                break
            lift *= 4.0
    if not candidates:
        return straight, {"routes": notes, "lattice_s": t_lattice, "lift": None}
    candidates.sort(key=lambda c: c[0])
    return candidates[0][1], {"routes": notes, "lattice_s": t_lattice}


def _rounded_ub(scenario: Scenario, path: FloatArray, *, final_step: float, scale: float
                ) -> tuple[FloatArray, dict[str, Any]]:
    """The ``ub`` path with its ground track's corners rounded for the turn limits, re-profiled and certified."""
    radius, max_turn = turn_limits(scenario)
    r = 1.02 * float(radius) if radius is not None else 0.5 * scale  # 2 %: the chords of a sampled arc
    track, smallest = fillet_track(path, r, step=0.04 * scale, max_turn_deg=max_turn)
    info: dict[str, Any] = {"radius": r, "smallest_radius": smallest, "n_track": int(track.shape[0])}
    lift = 1e-4 * scale
    out = track
    for _ in range(8):
        _, out = track_profile_path(scenario, track[:, :2], step=final_step, lift=lift)
        if has_band(scenario):
            out = band_ub(scenario, out)
        if polyline_certificate(scenario, out, spacing=SPACING_FACTOR * scale)["feasible"]:
            info["lift"] = lift
            break
        lift *= 4.0
    return out, info


def _core_certificate(scenario: Scenario, path: FloatArray) -> dict[str, Any] | None:
    """The UAV core's certification of ``path`` (all flight terms); ``None`` for a scenario without limits."""
    if getattr(scenario, "limits", None) is None:  # a duck-typed scenario (tests): no flight terms to check
        return None
    c = certify(scenario, path, proof_settings(scenario).spacing)
    return {"feasible": bool(c.feasible), "min_clearance": float(c.min_clearance),
            "terms": {k: float(v) for k, v in c.terms.items()}, "spacing": float(c.spacing)}


def compute_reference(
    scenario: Scenario,
    *,
    cache_dir: str | Path | None = None,
    use_cache: bool = True,
    lattice_spacing: float = 2.0,
    opt_step: float = 0.25,
    final_step: float = 0.02,
    max_vertices: int = 11,
    maxfev: int = 3000,
    n_routes: int = 3,
    n_planes: int = 120,
    two_planes: bool = True,
    chain: int = 6,
    chain_threshold: float = 0.005,
) -> Reference:
    """Compute (or read from the cache) ``lb0 <= lb1 <= ub`` for a scenario.

    Parameters
    ----------
    scenario
        A :class:`pcaoa.uav.scenario.Scenario` (or any object with ``name``, ``bounds``, ``start``,
        ``goal``, ``terrain`` (``height``, ``slope_bound``, ``to_dict``), ``clearance``, ``threats``,
        ``to_dict()``).
    cache_dir
        Cache directory; default :func:`default_cache_dir`. Files go to ``<cache_dir>/reference/``.
    use_cache
        Read and write the cache (``False``: always recompute, write nothing).
    lattice_spacing
        Lattice spacing of the initial routes. This and the other spacings are in units of the
        100 x 100 presets: they are multiplied by the scenario's scale (box diagonal over 100√2, at
        least 1), as the plan's sample and certification spacings are.
    opt_step, final_step
        Floor sampling along the ground track while optimising, and for the final path.
    max_vertices, maxfev
        Ground-track refinement: largest number of interior vertices, Nelder-Mead budget per round.
    n_routes
        Number of distinct lattice routes refined.
    n_planes, two_planes
        Cut bound: number of plane positions along ``SG`` in the coarse search (times 13 angles),
        and whether ordered pairs of planes are tried too.
    chain, chain_threshold
        When the bracket ``(ub - lb1) / lb1`` is still above ``chain_threshold``, up to ``chain``
        more planes are added to the best pair (:func:`pcaoa.uav.planners.reference.chain.grow_chain`) and the
        chain's minimum is certified (:func:`pcaoa.uav.planners.reference.chain.chain_lower_bound`); ``0``
        turns this off.

    Returns
    -------
    Reference

    References
    ----------
    SPEC §9.5 of this project (beyond the seed paper).

    Examples
    --------
    >>> ref = compute_reference(scenario, use_cache=False)  # doctest: +SKIP
    >>> ref.lb0 <= ref.lb1 <= ref.ub  # doctest: +SKIP
    True
    """
    options = _cache_options(scenario, lattice_spacing=lattice_spacing, opt_step=opt_step, final_step=final_step,
                             max_vertices=max_vertices, maxfev=maxfev, n_routes=n_routes, n_planes=n_planes,
                             two_planes=two_planes, chain=chain, chain_threshold=chain_threshold)
    key = scenario_key(scenario, **options)
    cdir = Path(cache_dir) if cache_dir is not None else default_cache_dir()
    cfile = _cache_file(cdir, key)
    if use_cache and (cached := _read_cache(cfile, key, scenario)) is not None:
        return cached
    t0 = time.perf_counter()
    S, G = np.asarray(scenario.start, dtype=float), np.asarray(scenario.goal, dtype=float)
    lb0 = float(np.linalg.norm(G - S))
    scale = scale_of(scenario)
    path, path_info = _ub_path(scenario, spacing=lattice_spacing * scale, opt_step=opt_step * scale,
                               final_step=final_step * scale, max_vertices=max_vertices, maxfev=maxfev,
                               n_routes=n_routes, scale=scale)
    if has_band(scenario):  # the altitude band (SPEC 9.8): the same ground track, the taut string in the band
        path = band_ub(scenario, path)
    radius, max_turn = turn_limits(scenario)
    if radius is not None or max_turn is not None:  # turn limits (SPEC 9.8): round the track's corners
        path, path_info["rounded"] = _rounded_ub(scenario, path, final_step=final_step * scale, scale=scale)
    t_ub = time.perf_counter() - t0
    cert = _ub_certificate(scenario, path, scale)
    ub = float(cert["length"])
    if cert["feasible"] and ub <= lb0 * (1 + 1e-12):  # the straight line is clear: the bracket is closed
        lb1, lb_info = lb0, {"plane": None, "plane_upper": lb0, "n_planes": 0}
        ub = lb0
    else:
        lb1, lb_info = cut_lower_bound(scenario, scale=scale, n_t=n_planes, two_planes=two_planes)
        if chain > 0 and cert["feasible"] and ub - lb1 > chain_threshold * lb1:
            lb1, lb_info = _chain_stage(scenario, lb1, lb_info, ub, n_add=chain, scale=scale)
    warning = None
    if cert["feasible"] and lb1 > ub:  # impossible for a valid bound beyond rounding
        if lb1 - ub <= 1e-9 * ub:
            lb1 = ub
        else:
            warning = f"lb1 ({lb1!r}) exceeds the certified ub ({ub!r}): please report this as a bug"
    elapsed = time.perf_counter() - t0
    ref = Reference(
        scenario=str(getattr(scenario, "name", "")),
        lb0=lb0,
        lb1=float(lb1),
        ub=ub if cert["feasible"] else math.inf,
        path=path,
        feasible=bool(cert["feasible"]),
        certificate=cert,
        info={"lb1": lb_info, "ub": path_info, "ub_s": t_ub, "lb1_s": elapsed - t_ub, "options": options,
              "warning": warning},
        time_s=elapsed,
        key=key,
    )
    if use_cache:
        _write_cache(cfile, ref)
    return ref


def _cache_options(scenario: Scenario, **options: Any) -> dict[str, Any]:
    """The options that key the cache entry: the arguments, and which ``ub`` variants the scenario needs."""
    if has_band(scenario):  # the band's ub (band_path.band_ub) is another algorithm: another cache entry
        options["band_ub"] = "taut-string-2"
    if any(v is not None for v in turn_limits(scenario)):  # the rounded track (_rounded_ub): another entry
        options["turn_ub"] = "fillet-1"
    return options


def _read_cache(cfile: Path, key: str, scenario: Scenario) -> Reference | None:
    """The cached reference of ``key``, or ``None`` when there is none (or it is unreadable or stale)."""
    if not cfile.is_file():
        return None
    try:
        doc = json.loads(cfile.read_text())
        if doc.get("version") == ALGORITHM_VERSION and doc.get("key") == key:
            ref = Reference.from_dict(doc)
            ref.scenario = str(getattr(scenario, "name", ref.scenario))
            ref.cached = True
            return ref
    except (OSError, ValueError, KeyError):
        pass  # unreadable cache entry: recompute and overwrite
    return None


def _write_cache(cfile: Path, ref: Reference) -> None:
    """Write ``ref`` atomically (a temporary file, then a rename); a read-only cache is not an error."""
    try:
        cfile.parent.mkdir(parents=True, exist_ok=True)
        tmp = cfile.with_suffix(".tmp")
        tmp.write_text(json.dumps(ref.to_dict(), default=_json_default))
        tmp.replace(cfile)
    except OSError:
        pass


def _ub_certificate(scenario: Scenario, path: FloatArray, scale: float) -> dict[str, Any]:
    """The continuous-safe certificate of the ``ub`` path, with the flight limits it honours.

    The proof covers the box, terrain, threats, zones and band; climb limits (when set) and turn
    limits (on the rounded track) are then checked by the UAV core's certification and the track's
    discrete turn radius and heading changes.
    """
    cert = polyline_certificate(scenario, path, spacing=SPACING_FACTOR * scale)  # the proof covers the band too
    core = _core_certificate(scenario, path)
    if core is None:
        return cert
    radius, max_turn = turn_limits(scenario)
    cert["core"] = core
    cert["limits_ok"] = bool(core["terms"].get("climb", 0.0) <= 1e-9 and core["terms"].get("turn", 0.0) <= 1e-9)
    if any(v is not None for v in climb_limits(scenario)):  # climb limits are honoured by ub, not ignored
        cert["feasible"] = bool(cert["feasible"] and core["terms"].get("climb", 0.0) <= 1e-9)
    if radius is not None or max_turn is not None:  # so are the turn limits, on the rounded track
        r_min, turn_max = track_turn_radius(path)
        cert["turn_radius"], cert["max_turn_deg"] = r_min, turn_max
        cert["feasible"] = bool(cert["feasible"] and (radius is None or r_min >= radius * (1 - 1e-9))
                                and (max_turn is None or turn_max <= max_turn + 1e-9))
    return cert


def _chain_stage(scenario: Scenario, lb1: float, lb_info: dict[str, Any], ub: float, *, n_add: int,
                 scale: float) -> tuple[float, dict[str, Any]]:
    """Raise ``lb1`` with a chain of planes grown from the cut bound's plane(s) (SPEC §9.5)."""
    t0 = time.perf_counter()
    base = [CutPlane(tuple(lb_info[k]["point"]), tuple(lb_info[k]["direction"]))  # type: ignore[arg-type]
            for k in ("plane", "plane2") if lb_info.get(k)]
    planes, estimate = grow_chain(scenario, base, upper=ub, n_add=n_add, scale=scale, target=ub / 1.002,
                                  time_limit=60.0)
    info = dict(lb_info)
    chain_info: dict[str, Any] = {"n_planes": len(planes), "estimate": float(estimate)}
    if len(planes) > len(base):
        lo, up, extra = chain_lower_bound(scenario, planes, upper=ub, w0=2.0 * scale, h0=2.0 * scale, tol=2e-4,
                                          max_levels=40, max_states=40_000, time_limit=60.0)
        chain_info.update({"lower": float(lo), "upper": float(up), "levels": extra["levels"],
                           "planes": [p.to_dict() for p in planes]})
        if lo > lb1:
            info["kind"] = "chain"
            lb1 = float(lo)
    chain_info["time_s"] = time.perf_counter() - t0
    info["chain"] = chain_info
    return lb1, info


# ------------------------------------------------------------------------------------------ gaps
def attach_reference(plan_dict: dict[str, Any], reference: Reference) -> dict[str, Any]:
    """Add ``reference: {lb0, lb1, ub}``, ``gap_to_ub`` and ``gap_bound`` to a plan document.

    ``gap_to_ub = (L - ub) / ub`` (negative when the plan beats the reference path, which can happen
    with turn limits, where ``ub``'s filleted track is feasible but not the shortest, or by a hair because a plan is
    certified on samples while ``ub`` and ``lb1`` treat the constraint continuously) and
    ``gap_bound = (L - lb1) / lb1``, a certified upper bound on the plan's relative excess over the
    optimum. Both are ``None`` when the plan has no finite ``length`` (or the reference proved the
    scenario infeasible); an unknown bound is written as ``null``. Returns the same dict.
    """
    plan_dict["reference"] = {"lb0": reference.lb0, "lb1": _finite_or_none(reference.lb1),
                              "ub": _finite_or_none(reference.ub)}
    length = plan_dict.get("length")
    if length is None or not math.isfinite(float(length)) or not math.isfinite(reference.lb1):
        plan_dict["gap_to_ub"] = None
        plan_dict["gap_bound"] = None
    else:
        L = float(length)
        plan_dict["gap_to_ub"] = (L - reference.ub) / reference.ub if math.isfinite(reference.ub) else None
        plan_dict["gap_bound"] = (L - reference.lb1) / reference.lb1
    return plan_dict


def gap_table(lengths: dict[str, Any], reference: Reference) -> dict[str, dict[str, float | int | None]]:
    """Mean gaps per algorithm (for Table 6 style reports).

    Parameters
    ----------
    lengths
        ``{algorithm: sequence of plan lengths}``; non-finite lengths (failed or infeasible runs
        reported as ``inf`` / ``None``) are left out of the means and counted in ``n_failed``.
    reference
        The scenario's :class:`Reference`.

    Returns
    -------
    dict
        ``{algorithm: {"n", "n_failed", "mean_length", "mean_gap_to_ub", "mean_gap_bound"}}``; the
        means are ``None`` when no run has a finite length.
    """
    out: dict[str, dict[str, float | int | None]] = {}
    for name, values in lengths.items():
        arr = np.array([math.inf if v is None else float(v) for v in values], dtype=float)
        ok = arr[np.isfinite(arr)]
        row: dict[str, float | int | None] = {"n": int(arr.size), "n_failed": int(arr.size - ok.size)}
        if ok.size and math.isfinite(reference.lb1):
            mean = float(ok.mean())
            row["mean_length"] = mean
            row["mean_gap_to_ub"] = float(np.mean((ok - reference.ub) / reference.ub)) \
                if math.isfinite(reference.ub) else None
            row["mean_gap_bound"] = float(np.mean((ok - reference.lb1) / reference.lb1))
        else:
            row.update({"mean_length": float(ok.mean()) if ok.size else None, "mean_gap_to_ub": None,
                        "mean_gap_bound": None})
        out[name] = row
    return out
