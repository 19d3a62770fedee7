"""Fleet missions exported as flown: speeds, start times, and separation proven again (SPEC §9.9, §9.6).

A fleet vehicle's trajectory (:class:`~pcaoa.uav.fleet.trajectory.Trajectory`) is its polyline
flown at piecewise-constant speeds from its departure time. Its mission
(:func:`timed_mission`) is the single-plan mission of :func:`~pcaoa.uav.export.mission.build_mission`
on that polyline, plus what makes the timing:

* a ``NAV_DELAY`` (93) first, on the ground: the vehicle's departure time relative to the
  fleet's time zero, the moment every mission is started (also in the ``.plan`` / GeoJSON /
  KML notes as ``timing.start_time_s``);
* one speed per leg, ``the leg's length (the chord the autopilot flies) / the trajectory's time
  between its waypoints``, so the vehicle reaches every waypoint when the trajectory does (to
  the speeds' rounding to 1 mm/s); a ``DO_CHANGE_SPEED``
  (178) precedes every leg whose speed differs from the one before
  (:func:`~pcaoa.uav.export.formats.mission_items`).

The timed trajectory starts at the take-off point at its departure time. The take-off climb
before it is part of the mission as flown: the vehicle climbs straight up from the ground at
its start at the vehicle's ``climb_rate`` (set by a ``DO_CHANGE_SPEED`` of type 2, climb speed,
before the take-off), so its ``NAV_DELAY`` is the departure time less the climb's duration,
and it reaches the take-off point exactly at its departure whatever its climb height. When some
vehicle's climb would have to start before the fleet's time zero, every delay grows by the same
``time_zero_offset_s``: the missions' clock then starts that much before the plan's time zero
(in ``timing``). The replay includes the climbs, so separation is proven on them too. An
autopilot that ignores the climb-speed item must have its climb speed set to ``climb_rate``
(ArduPilot ``WPNAV_SPEED_UP``, PX4 ``MPC_Z_V_AUTO_UP``) for the timing to hold. Between two
waypoints the replay is on the chord while the trajectory follows the dense path's arc; that
difference in position is what the separation proof on the replays sees. (Speeds of arc length
over time, as before, made every replay early by the summed chord shortfall: 0.6 s on a
200-vehicle depot fleet, whose exports then failed their proof.)

:func:`export_fleet` builds every mission, replays each one **from its items**
(:func:`replay_items`: positions back from latitude / longitude / altitude, times from the
delay and the speeds) and proves the separation of the replayed trajectories again
(:func:`~pcaoa.uav.fleet.separation.prove_separation`). A pair that fails gets both its
missions rebuilt with half the waypoint spacing (chords closer to the proven path), up to
``refine`` times; if it still fails, or the fleet plan itself is not proven, nothing is written
unless ``force``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from .formats import FORMATS, MAV_CMD, mission_items, parse_formats, render
from .mission import DEFAULT_LEGS, ExportError, Mission, build_mission

if TYPE_CHECKING:
    from ..fleet.plan import FleetPlan
    from ..fleet.trajectory import Trajectory
    from ..scenario import Scenario

__all__ = ["timed_mission", "replay_items", "export_fleet", "FleetExport", "waypoint_arcs", "TIMING_TOL_S", "climb_of",
           "set_lead"]

FloatArray = NDArray[np.float64]
#: largest allowed difference (s) between a replayed mission's waypoint times and the trajectory's
TIMING_TOL_S = 1.0


def waypoint_arcs(path: FloatArray, points: FloatArray) -> FloatArray:
    """Arc length along ``path`` of the points nearest to ``points`` (in order: never going back)."""
    path = np.asarray(path, dtype=float)
    a, b = path[:-1], path[1:]
    d = b - a
    seg = np.linalg.norm(d, axis=1)
    arc0 = np.concatenate([[0.0], np.cumsum(seg)])
    out = np.empty(len(points))
    last = 0.0
    for k, p in enumerate(np.asarray(points, dtype=float)):
        u = np.clip(np.einsum("ij,ij->i", p - a, d) / np.maximum(seg**2, 1e-300), 0.0, 1.0)
        dist = np.linalg.norm(a + u[:, None] * d - p, axis=1)
        s = arc0[:-1] + u * seg
        dist[s < last - 1e-9] = np.inf
        j = int(np.argmin(dist))
        last = out[k] = float(s[j])
    return out


def climb_of(m: Mission, scenario: Scenario) -> tuple[float, float]:
    """The take-off climb of a mission: its duration (s) from the ground under the take-off point, its rate (m/s)."""
    from ..vehicle import DEFAULT_VEHICLE

    veh = getattr(scenario, "vehicle", None) or DEFAULT_VEHICLE
    rate = float(getattr(veh, "climb_rate", None) or DEFAULT_VEHICLE.climb_rate)
    ground = float(np.asarray(m.ground, dtype=float)[0]) - m.geo.alt0
    return max(0.0, float(m.takeoff_z) - ground) / rate, rate


def set_lead(m: Mission, lead_s: float) -> None:
    """Start the missions' clock ``lead_s`` before the plan's time zero: the ground hold before the climb grows."""
    t = m.report["timing"]
    delay = t["start_time_s"] - t["climb_s"] + float(lead_s)
    if delay < -1e-9:
        raise ExportError(f"vehicle mission {m.name!r}: its take-off climb ({t['climb_s']:.3g} s) would start before "
                          f"the missions' clock (lead {lead_s:g} s)")
    t["start_delay_s"], t["time_zero_offset_s"] = max(0.0, delay), float(lead_s)


def timed_mission(tr: Trajectory, scenario: Scenario, *, name: str | None = None, force: bool = False,
                  lead_s: float | None = None, **build_kw: Any) -> Mission:
    """The mission of a timed trajectory (see the module docstring).

    Parameters
    ----------
    tr
        The vehicle's trajectory (polyline, speeds, departure time relative to the fleet's time zero).
    scenario
        The vehicle's scenario (terrain, box, threats; georeference or ``origin`` in ``build_kw``).
    name
        Mission name (default: the trajectory's id).
    force
        As for :func:`~pcaoa.uav.export.mission.build_mission`.
    lead_s
        How long before the plan's time zero the missions' clock starts (``time_zero_offset_s``;
        default: just long enough for this mission's take-off climb; :func:`export_fleet` sets one
        lead for the whole fleet with :func:`set_lead`).
    **build_kw
        :func:`~pcaoa.uav.export.mission.build_mission`'s keywords (``origin``, ``spacing``,
        ``altitude``, ``end``, ...); ``cruise_speed`` defaults to the trajectory's.

    Returns
    -------
    Mission
        With ``report["timing"]``: ``start_time_s``, ``start_delay_s``, ``leg_speeds``,
        ``waypoint_times_s`` (the trajectory's time at every waypoint) and ``speed_changes``.
    """
    kw = dict(build_kw)
    kw.setdefault("cruise_speed", tr.cruise_speed)
    plan = {"path": tr.path.tolist(), "feasible": True, "scenario": name or tr.id}
    m = build_mission(plan, scenario=scenario, force=force, **kw)
    arcs = waypoint_arcs(tr.path, m.local)
    arcs[0] = 0.0
    times = np.interp(arcs, tr.arc, tr.times)
    dt = np.diff(times)
    flown = np.array(m.local, dtype=float)
    flown[0, 2] = m.takeoff_z  # the take-off climbs to the first waypoint's height, then the first leg starts
    chords = np.linalg.norm(np.diff(flown, axis=0), axis=1)  # what the autopilot flies between waypoints
    speeds = chords / np.maximum(dt, 1e-12)
    speeds = np.minimum(np.round(speeds, 3), round(tr.speed_bound, 3))  # ground speeds (> airspeed in a tail wind)
    if not np.all(speeds > 0):
        raise ExportError(f"vehicle {tr.id!r}: two waypoints of its mission coincide (a leg of zero length); "
                          "use a larger --export-spacing")
    changes = 1 + int(np.count_nonzero(np.diff(speeds)))
    climb_s, rate = climb_of(m, scenario)
    m.report["timing"] = {"start_time_s": float(tr.t_dep), "climb_s": climb_s, "climb_rate": rate,
                          "arrival_s": float(tr.t_arr), "leg_speeds": speeds.tolist(),
                          "waypoint_times_s": times.tolist(), "speed_changes": changes,
                          "time_zero": "the moment every mission of the fleet is started, time_zero_offset_s before "
                                       "the plan's time zero"}
    set_lead(m, max(0.0, climb_s - float(tr.t_dep)) if lead_s is None else lead_s)
    return m


def replay_items(items: Sequence[Mapping[str, Any]], mission: Mission, vid: str, cruise_speed: float,
                 departure_s: float = 0.0) -> Trajectory:
    """The trajectory a mission's items fly: delay, take-off point, waypoints at the items' speeds.

    Positions come back from the items' latitude / longitude / altitude (in ``mission.altitude``'s
    reference) through ``mission.geo``; the speed of a leg is the last ``DO_CHANGE_SPEED`` before
    its waypoint; the departure is the ``NAV_DELAY`` before the take-off (0 without one). The replay
    ends at the goal (the mission's last own waypoint): the end items after it (the way home) are
    the autopilot's and not part of the fleet's timed trajectories.
    """
    from ..fleet.trajectory import Trajectory

    geo = mission.geo
    if geo is None:
        raise ExportError("the mission has no georeference to replay its items with")
    t_dep, speed, climb, pts, speeds = 0.0, float(cruise_speed), None, [], []
    for it in items:
        if len(speeds) == mission.local.shape[0] - 1:  # the goal: the way home after it is not timed
            break
        cmd, p = int(it["command"]), it["params"]
        if cmd == MAV_CMD["delay"] and not pts:
            t_dep = float(p[0])
        elif cmd == MAV_CMD["speed"] and int(p[0]) == 2:  # climb speed: the take-off's
            climb = float(p[1])
        elif cmd == MAV_CMD["speed"]:
            speed = float(p[1])
        elif cmd in (MAV_CMD["takeoff"], MAV_CMD["waypoint"]):
            pts.append((float(p[5]), float(p[4]), float(p[6])))
            if cmd == MAV_CMD["waypoint"]:
                speeds.append(speed)
    lon, lat, alt = (np.array(c) for c in zip(*pts, strict=True))
    x, y = geo.from_lonlat(lon, lat)
    if mission.altitude == "amsl":
        amsl = alt
    elif mission.altitude == "relative":
        amsl = alt + mission.home[2]
    else:
        amsl = alt + np.asarray(mission.ground, dtype=float)[: len(alt)]  # the take-off is over waypoint 0
    path = np.column_stack([x, y, amsl - geo.alt0])
    lead = float((mission.report.get("timing") or {}).get("time_zero_offset_s", 0.0))
    if climb is not None:  # the climb from the ground under the take-off point, at the item's climb speed
        ground = float(np.asarray(mission.ground, dtype=float)[0]) - geo.alt0
        path = np.vstack([[path[0, 0], path[0, 1], min(ground, path[0, 2])], path])
        speeds.insert(0, climb)
    return Trajectory(vid, path, np.asarray(speeds, dtype=float), t_dep - lead, float(cruise_speed),
                      float(departure_s))


@dataclass
class FleetExport:
    """What :func:`export_fleet` did.

    Attributes
    ----------
    files
        The files written (none if refused).
    missions
        Vehicle id to its :class:`Mission` (with ``report["timing"]``).
    replayed
        The trajectories replayed from the missions' items, in the fleet's order.
    proof
        The separation proof of ``replayed``.
    report
        JSON-ready: per vehicle ``start_time_s``, ``speed_changes``, ``max_timing_error_s``,
        ``max_position_error``, ``waypoints``, ``spacing``; and ``separation_proven``,
        ``min_separation``, ``refinements``, ``timing_ok``.
    """

    files: list[Path] = field(default_factory=list)
    missions: dict[str, Mission] = field(default_factory=dict)
    replayed: list[Trajectory] = field(default_factory=list)
    proof: Any = None
    report: dict[str, Any] = field(default_factory=dict)


def _check_replay(tr: Trajectory, m: Mission, rp: Trajectory) -> dict[str, float]:
    """Timing and position differences of a replay ``rp`` against its trajectory ``tr`` at the waypoints."""
    want = np.asarray(m.report["timing"]["waypoint_times_s"], dtype=float)
    skip = rp.times.size - want.size  # the take-off climb's ground point, when the replay has it
    got, where = rp.times[skip:], rp.path[skip:]
    err_t = float(np.max(np.abs(got - want)))
    err_p = float(np.max(np.linalg.norm(tr.position(got) - where, axis=1)))
    return {"max_timing_error_s": err_t, "max_position_error": err_p}


def _mission_job(tr: Trajectory, scenario: Scenario, force: bool, kw: Mapping[str, Any]) -> Mission:
    """One vehicle's timed mission (module level: picklable, for a Dask worker)."""
    return timed_mission(tr, scenario, force=force, **kw)


def _build_all(fp: FleetPlan, idx: Sequence[int], spacing: list[float], force: bool, kw: Mapping[str, Any],
               missions: dict[str, Mission], replayed: list[Any], client: Any = None) -> None:
    args = [(fp.vehicles[i].trajectory, fp.fleet.vehicle(fp.vehicles[i].id).scenario, force,
             {**kw, "spacing": spacing[i]}) for i in idx]
    if client is not None:  # every mission on the cluster, in the fleet's order
        futures = [client.submit(_mission_job, *a, pure=False) for a in args]
        built = client.gather(futures)
    else:
        built = [_mission_job(*a) for a in args]
    for i, m in zip(idx, built, strict=True):
        missions[fp.vehicles[i].id] = m
    lead = max(m.report["timing"]["climb_s"] - m.report["timing"]["start_time_s"] for m in missions.values())
    lead = max(0.0, lead)  # one clock for the fleet: every climb fits before its departure
    for i, v in enumerate(fp.vehicles):
        m = missions.get(v.id)
        if m is None:
            continue
        if i in idx or m.report["timing"]["time_zero_offset_s"] != lead:
            set_lead(m, lead)
            replayed[i] = replay_items(mission_items(m), m, v.id, v.trajectory.cruise_speed,
                                       v.trajectory.departure_s)


def export_fleet(fp: FleetPlan, out_dir: str | Path, formats: str | Sequence[str], *, force: bool = False,
                 refine: int = 4, writer_options: Mapping[str, Any] | None = None, client: Any = None,
                 **build_kw: Any) -> FleetExport:
    """Export every vehicle of a fleet plan as flown, with the separation proven on the replayed missions.

    Parameters
    ----------
    fp
        A fleet plan (:func:`pcaoa.uav.fleet.plan_fleet`).
    out_dir
        Folder of the mission files ``plan-<id>.<ext>``.
    formats
        Format names, a comma-separated string or ``"all"``.
    force
        Write even if the fleet plan or the replayed missions' separation is not proven (the
        report says so); also passed to :func:`~pcaoa.uav.export.mission.build_mission`.
    refine
        Times the waypoint spacing of the vehicles of a failing pair is halved.
    writer_options
        The formats' own options (``firmware``, ``vehicle``, ...).
    client
        A ``distributed.Client``: the missions are built on its workers (same missions).
    **build_kw
        :func:`~pcaoa.uav.export.mission.build_mission`'s keywords (``origin``, ``spacing``, ...).

    Returns
    -------
    FleetExport

    Raises
    ------
    ExportError
        The fleet is not proven (feasibility or separation), a replay is off by more than
        :data:`TIMING_TOL_S`, or the replayed missions' separation is not proven; without ``force``
        nothing is written.
    """
    from ..fleet.separation import prove_separation

    names = parse_formats(formats)
    if not fp.feasible and not force:
        raise ExportError(f"the fleet plan is not proven ({fp.reason()}); no mission was written: re-plan "
                          "(other limits, seed or planner), or export anyway with --force")
    kw = {k: v for k, v in build_kw.items() if v is not None or k == "origin"}
    user = kw.pop("spacing", None)
    spacing = [float(user) if user is not None else v.trajectory.length / DEFAULT_LEGS for v in fp.vehicles]
    n = len(fp.vehicles)
    missions: dict[str, Mission] = {}
    replayed: list[Any] = [None] * n
    _build_all(fp, list(range(n)), spacing, force, kw, missions, replayed, client)
    sep = fp.fleet.separation
    rounds = 0
    proof = prove_separation(replayed, sep)
    while not proof.proven and rounds < refine:
        ids = {v.id: i for i, v in enumerate(fp.vehicles)}
        redo = sorted({ids[p.a] for p in proof.failures()} | {ids[p.b] for p in proof.failures()})
        for i in redo:
            spacing[i] *= 0.5
        _build_all(fp, redo, spacing, force, kw, missions, replayed, client)
        proof = prove_separation(replayed, sep)
        rounds += 1
    per = {}
    for i, v in enumerate(fp.vehicles):
        m = missions[v.id]
        per[v.id] = {"start_time_s": m.report["timing"]["start_time_s"],
                     "speed_changes": m.report["timing"]["speed_changes"], "waypoints": m.report["waypoints"],
                     "spacing": spacing[i], **_check_replay(v.trajectory, m, replayed[i])}
    worst_t = max(p["max_timing_error_s"] for p in per.values())
    ms = proof.min_separation
    report = {"separation": sep, "separation_proven": proof.proven,
              "min_separation": float(ms) if math.isfinite(ms) else None, "refinements": rounds,
              "max_timing_error_s": worst_t, "timing_ok": worst_t <= TIMING_TOL_S, "vehicles": per,
              "formats": names, "forced": bool(force and not (proof.proven and fp.feasible))}
    res = FleetExport(missions=missions, replayed=replayed, proof=proof, report=report)
    if not force:
        if worst_t > TIMING_TOL_S:
            raise ExportError(f"a replayed mission is {worst_t:.3g} s off its trajectory (more than "
                              f"{TIMING_TOL_S:g} s); no mission was written")
        if not proof.proven:
            bad = proof.failures()[0]
            raise ExportError(f"the separation of the missions as flown is not proven (vehicles {bad.a!r} and "
                              f"{bad.b!r}: bound {bad.lower_bound:.4g} < {sep:g}) even at "
                              f"{2 ** -rounds:g} x the waypoint spacing; no mission was written: use a smaller "
                              "--export-spacing, or export anyway with --force")
    opts = dict(writer_options or {})
    texts = [(v.id, f, render(missions[v.id], f, **{k: o for k, o in opts.items() if k in FORMATS[f].options}))
             for v in fp.vehicles for f in names]  # render every file before writing any
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    for vid, f, text in texts:
        p = out / f"plan-{vid}{FORMATS[f].extension}"
        p.write_text(text, encoding="utf-8")
        res.files.append(p)
    return res
