"""Run a scenario on a vehicle and write a results folder.

Folder contents: ``metrics.json`` (scenario metrics, or the error), ``runs.json`` (the table of
the single runs of a procedure made of several, e.g. FMVSS 126, the R117 coast-by: ``units`` and
``runs``, from ``Scenario.run_table``), ``channels.parquet`` (every logged channel; schema in
vtr_env.log.columnar), ``run.rrd`` (a rerun recording, unless disabled), ``model.xml`` (the MJCF
that ran) and ``run.json`` (what was run: scenario, parameters, vehicle, versions, timings).
"""
from __future__ import annotations

import json
import math
import os
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import mujoco
import numpy as np

from . import __version__
from .log import write_recording, write_rrd
from .scenarios import get_scenario
from .sim import Simulator
from .road import road_from_text
from .vehicles import get_vehicle, override


PHYSICAL_TIRES = ("brush", "fiala", "linear")


def _clean(obj):
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    if isinstance(obj, dict):
        return {k: _clean(v) for k, v in obj.items()}
    if isinstance(obj, list):
        return [_clean(v) for v in obj]
    return obj


def metrics_document(summary: dict) -> dict:
    """The ``metrics.json`` of a run: scenario, vehicle, error, note, and each metric as
    ``{"value": number or name, "unit": "m/s"}`` (SI; "-" dimensionless, "1" a 0/1 verdict)."""
    return {**{k: summary[k] for k in ("scenario", "vehicle", "error", "note")},
            "metrics": {k: {"value": v, "unit": summary["units"].get(k, "")} for k, v in summary["metrics"].items()}}


def read_metrics(run_dir: str | Path) -> tuple[dict, dict]:
    """(values, units) of a run folder's ``metrics.json``."""
    data = json.loads((Path(run_dir) / "metrics.json").read_text()).get("metrics", {})
    return {k: m["value"] for k, m in data.items()}, {k: m["unit"] for k, m in data.items()}


def course_cones(sc, spec):
    """Rows (x, y, base radius) [m] of the cones of a procedure's course, if it has one."""
    if not hasattr(sc, "placed_course"):
        return None
    course = sc.placed_course(spec)
    xy = course.cones()
    return np.column_stack([xy, np.full(len(xy), course.cone_radius)])


def check_memory(steps: float, row_length: int, what: str) -> None:
    """Refuse a run whose log (every step, ``row_length`` values; held about three times over
    while it grows and is written) would need more than half of the memory available now."""
    need = 3 * 8 * steps * row_length
    try:
        avail = os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError, AttributeError):
        return
    if need > 0.5 * avail:
        raise ValueError(f"{what}: the run would need about {need / 2**30:.1f} GiB for its log ({steps:.3g} steps x "
                         f"{row_length} channels); {avail / 2**30:.1f} GiB of memory is available")


def with_suspension(spec, suspension: str | None):
    """The spec with the given suspension model (see run_scenario)."""
    if suspension is None:
        return spec
    if suspension not in ("linkage", "kc-table"):
        raise ValueError(f"--suspension {suspension}: must be linkage or kc-table")
    if spec.front.linkage is None or spec.rear.linkage is None:
        raise ValueError(f"--suspension {suspension}: vehicle {spec.name} has no [front.linkage] and [rear.linkage]")
    if suspension == "linkage":
        return override(spec, {"suspension": "linkage"})
    from .kc.report import kc_table_spec
    return kc_table_spec(spec)


def check_timestep(timestep: float | None, control_dt: float) -> float:
    """The physics step [s] to run at (default 1 ms), checked: 1e-5 .. 0.01 s, and ``control_dt``
    (the scenario's control period) a whole number of steps, so the drivers act when they mean to."""
    if timestep is None:
        timestep = 1e-3
    if isinstance(timestep, bool) or not isinstance(timestep, (int, float)) or not 1e-5 <= timestep <= 0.01:
        raise ValueError(f"--timestep {timestep}: must be a number of seconds within 1e-05 .. 0.01")
    steps = control_dt / timestep
    if abs(steps - round(steps)) > 1e-6 * steps:
        raise ValueError(f"--timestep {timestep}: the scenario's control_dt {control_dt} s must be a whole number "
                         f"of physics steps (it is {steps:.3f})")
    return float(timestep)


def run_scenario(scenario: str, vehicle: str = "sedan", out: str | Path = "results/run",
                 params: dict | None = None, vehicle_overrides: dict | None = None,
                 progress: bool | None = None, rrd: bool = True, recording_id: str | None = None,
                 channels: bool = True, tire: str | None = None, road: str | None = None,
                 suspension: str | None = None, timestep: float | None = None) -> dict:
    """Run and write the folder; returns the summary (metrics, error, paths, timing).

    ``timestep``: the physics step [s] (default 1 ms; 1e-5 .. 0.01 s and a whole number of steps per
    control period of the scenario, ``control_dt``).
    ``suspension``: "linkage" (the multibody linkages of the spec's [front.linkage] and
    [rear.linkage]) or "kc-table" (the K&C-table model fitted to those linkages on the K&C rig,
    vtr_env.kc.report.kc_table_spec); default the spec's own.
    ``tire``: "brush", "fiala", "linear" (the spec's physical parameters) or a .tir file;
    ``road``: see vtr_env.road.road_from_text (default: the scenario's road, else flat)."""
    if not str(out).strip():
        raise ValueError("--out: give a results folder (the path is empty)")
    cls = get_scenario(scenario)
    sc = cls.from_params(params or {})
    spec = get_vehicle(vehicle)
    if tire:
        if tire.endswith(".tir"):
            if not Path(tire).is_file():
                raise ValueError(f"--tire {tire}: no such .tir file")
            spec = override(spec, {"tire": {"model": "mf", "file": str(Path(tire).resolve()),
                                          "contact": spec.tire.contact.model_dump()}}, "--tire")
        elif tire not in PHYSICAL_TIRES:
            raise ValueError(f"--tire {tire}: must be one of {', '.join(PHYSICAL_TIRES)} (the spec's tire parameters) "
                             "or a .tir file")
        elif spec.tire.model == "mf":
            raise ValueError(f"--tire {tire}: the vehicle's tire is a .tir file (no {tire} parameters); give another "
                             ".tir file")
        else:
            spec = override(spec, {"tire.model": tire}, "--tire")
    # the tire first: the procedure's needs (e.g. an enveloping contact), then the user's --set apply to it
    spec = override(spec, sc.spec_changes(), f"scenario {scenario}")
    if vehicle_overrides:
        spec = override(spec, vehicle_overrides)
    spec = with_suspension(spec, suspension)
    timestep = check_timestep(timestep, sc.control_dt)
    road_obj = road_from_text(road) if road else sc.make_road()
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    t_start = time.perf_counter()
    sim = Simulator(spec, road=road_obj, road_area=sc.road_area(), timestep=timestep)
    t_ready = time.perf_counter()
    total = sc.simulated_time()
    if total is not None:
        check_memory(total / sim.model.opt.timestep, sim.row_len, f"scenario {scenario}")
    bar = None
    if progress or (progress is None and sys.stderr.isatty()):
        from tqdm import tqdm
        bar = tqdm(total=round(total, 3) if total else None, unit="sim-s", desc=f"{scenario} {spec.name}",
                   leave=False)
    try:
        result = sc.run(sim, bar)
    finally:
        if bar is not None:
            bar.close()
    t_done = time.perf_counter()
    units = cls.units()
    # both writers spend their time in native code without the GIL: write them side by side
    with ThreadPoolExecutor(max_workers=2) as pool:
        jobs = [pool.submit(write_recording, result.recording, out / "channels.parquet")] if channels else []
        if rrd:
            jobs.append(pool.submit(write_rrd, result.recording, out / "run.rrd", recording_id=recording_id,
                                    extra_scalars=result.metrics, units=units, road=sim.road, spec=spec,
                                    course=sc.course_lines(spec), cones=course_cones(sc, spec)))
        for job in jobs:
            job.result()
    t_logs = time.perf_counter()
    (out / "model.xml").write_text(sim.xml)
    sc.write_outputs(out, result, sim)
    summary = {
        "scenario": scenario, "vehicle": spec.name, "error": result.error, "note": result.note,
        "metrics": result.metrics, "units": {k: units.get(k, "") for k in result.metrics},
        "simulated_time": float(result.recording.time[-1]) if len(result.recording) else 0.0,
        "steps": len(result.recording),
        "wall_time": {"setup": t_ready - t_start, "simulation": t_done - t_ready, "logs": t_logs - t_done},
    }
    (out / "metrics.json").write_text(json.dumps(_clean(metrics_document(summary)), indent=2))
    table = sc.run_table()
    if table:                           # a procedure of several runs: its per-run table
        (out / "runs.json").write_text(json.dumps(_clean({"units": sc.run_units, "runs": table}), indent=2))
    (out / "run.json").write_text(json.dumps(_clean({
        "scenario": scenario, "parameters": {k: getattr(sc, k) for k in cls.parameters()},
        "parameter_units": {k: p.unit for k, p in cls.parameter_specs().items()},
        "tire": tire, "road": road or (repr(road_obj) if road_obj is not None else None),
        "vehicle": spec.name, "vehicle_overrides": vehicle_overrides or {},
        "vehicle_spec": spec.model_dump(), "timestep": sim.model.opt.timestep,
        "versions": {"vtr": __version__, "mujoco": mujoco.__version__},
        "steps": summary["steps"], "wall_time": summary["wall_time"],
    }), indent=2))
    sim.close()
    return summary
