"""Command line: ``vtr run``, ``vtr analyze``, ``vtr compare``, ``vtr nvh``, ``vtr modes``, ``vtr sweep``, ``vtr list``,
``vtr tire-test``, ``vtr road-report``, ``vtr kc``, ``vtr build-models``."""
from __future__ import annotations

import argparse
import json
import math
import os
import sys
import warnings


def _parse_sets(items: list[str]) -> tuple[dict, dict]:
    """--set key=value: 'vehicle.<field path>' changes the spec, anything else is a scenario parameter."""
    params, vehicle = {}, {}
    for item in items:
        if "=" not in item:
            raise ValueError(f"--set {item}: expected key=value")
        key, value = item.split("=", 1)
        if key.startswith("vehicle."):
            try:
                vehicle[key[len("vehicle."):]] = json.loads(value)
            except json.JSONDecodeError:
                vehicle[key[len("vehicle."):]] = value
        else:
            params[key] = value
    return params, vehicle


_DEGREES = {"rad": "deg", "rad/s": "deg/s", "rad/s^2": "deg/s^2", "rad/m": "deg/m"}


def format_quantity(value, unit: str) -> str:
    """A metric as a reader wants it: the number with its unit ("-" dimensionless is not shown,
    a "1" verdict reads yes/no), angles in degrees too."""
    if isinstance(value, str):
        return value
    if unit == "1":
        return "yes" if value == 1.0 else "no" if value == 0.0 else f"{value:.5g}"
    text = f"{value:.5g}" + ("" if unit in ("", "-") else f" {unit}")
    if unit in _DEGREES:
        text += f" ({math.degrees(value):.4g} {_DEGREES[unit]})"
    return text


def cmd_run(args) -> int:
    from .run import run_scenario
    from .scenarios import DEFAULT_SCENARIO
    params, vehicle = _parse_sets(args.set or [])
    scenario = args.scenario or DEFAULT_SCENARIO
    if args.seed is not None:
        from .scenarios import get_scenario
        if "seed" not in get_scenario(scenario).parameters():
            raise ValueError(f"--seed: scenario {scenario} is deterministic and takes no seed")
        params["seed"] = args.seed
    summary = run_scenario(scenario, args.vehicle, args.out, params, vehicle, rrd=not args.no_rrd,
                           tire=args.tire, road=args.road, suspension=args.suspension, timestep=args.timestep)
    w = summary["wall_time"]
    rate = summary["steps"] / max(w["simulation"], 1e-9)
    print(f"{scenario} on {summary['vehicle']}: {summary['simulated_time']:.2f} s simulated in "
          f"{w['simulation']:.2f} s ({rate:,.0f} steps/s, real-time factor {summary['simulated_time'] / max(w['simulation'], 1e-9):.0f}), "
          f"setup {w['setup']:.2f} s")
    if summary["error"]:
        print(f"vtr: run stopped: {summary['error']}", file=sys.stderr)
    if summary["note"]:
        print(f"test ended early: {summary['note']}")
    for k, v in summary["metrics"].items():
        print(f"  {k:42s} {format_quantity(v, summary['units'].get(k, ''))}")
    files = "metrics.json, channels.parquet, " + ("" if args.no_rrd else "run.rrd, ") + "model.xml, run.json"
    print(f"results written to {args.out}/ ({files})")
    if not args.no_rrd:
        print(f"view the recording with: rerun {args.out}/run.rrd")
    return 1 if summary["error"] else 0


def cmd_list(args) -> int:
    from .scenarios import SCENARIOS
    from .vehicles import get_vehicle, vehicle_names
    print("vehicles:")
    for name in vehicle_names():
        spec = get_vehicle(name)
        print(f"  {name:10s} {spec.description} ({spec.total_mass:.0f} kg, L = {spec.wheelbase:.3f} m)")
    print("scenarios (vtr run NAME --set key=value):")
    for name, cls in SCENARIOS.items():
        print(f"  {name:20s} {cls.summary}")
        defaults = cls.parameters()
        for k, spec in cls.parameter_specs().items():
            v = defaults[k]
            shown = "none" if v is None else f"{v:.4g}" if isinstance(v, float) else repr(v) if v == "" else str(v)
            unit = "" if spec.unit == "-" or spec.choices is not None or spec.text or v is None else f" {spec.unit}"
            print(f"  {'':20s}   {k} = {shown}{unit}: {spec.allowed()}{'; ' + spec.doc if spec.doc else ''}")
    from . import ENVIRONMENTS
    print("environments (gymnasium.make(ID, vehicle=..., **params)):")
    for env_id in ENVIRONMENTS:
        print(f"  {env_id}")
    return 0


def cmd_build_models(args) -> int:
    from .model import ASSET_DIR, write_models
    out = args.out or ASSET_DIR
    changed = write_models(out, check=args.check)
    if args.check:
        if changed:
            print("vtr: error: these models differ from what the specs build (run `vtr build-models`): "
                  + ", ".join(str(p) for p in changed), file=sys.stderr)
            return 1
        print(f"all models in {out} match their specs")
    else:
        print(f"wrote {len(changed)} changed model(s) to {out}")
    return 0


def cmd_sweep(args) -> int:
    from .batch import SweepInterrupted, run_sweep
    if args.address and args.backend != "ray":
        raise ValueError("--address: only with --backend ray")
    try:
        r = run_sweep(args.file, args.out, workers=args.workers, backend=args.backend, resume=args.resume,
                      address=args.address)
    except SweepInterrupted as e:
        r = e.report
        print(f"vtr: {e}: {r['cases'] - r['remaining']} of {r['cases']} cases done "
              f"({r['failed']} failed), {r['remaining']} remaining; results table for the finished ones: "
              f"{r['results']}; continue with: vtr sweep {args.file} --out {args.out} --resume", file=sys.stderr)
        return 128 + e.signum
    except KeyboardInterrupt:           # before the cases started (checking the sweep file)
        print(f"vtr: sweep interrupted; start or continue it with: vtr sweep {args.file} --out {args.out} --resume",
              file=sys.stderr)
        return 130
    print(f"{r['cases']} cases ({r['ran']} run now) in {r['wall_time']:.1f} s: {r['ok']} ok, "
          f"{r['diverged']} diverged, {r['failed']} failed"
          + (f", {r['remaining']} not finished" if r["remaining"] else ""))
    print(f"results table: {r['results']}")
    if r["remaining"]:
        print(f"vtr: {r['remaining']} case(s) did not finish (their folder vanished or their worker was killed); "
              f"run them with: vtr sweep {args.file} --out {args.out} --resume", file=sys.stderr)
    return 0 if r["failed"] == 0 and r["remaining"] == 0 else 1


def cmd_analyze(args) -> int:
    from .reports import analyze_run
    page, written = analyze_run(args.dir, args.out)
    run = page.runs[0]
    print(f"{run.procedure} on {run.info.get('vehicle', '?')} ({args.dir}):")
    for k, v in run.metrics.items():
        print(f"  {k:42s} {format_quantity(v, run.units.get(k, ''))}")
    print(f"report written to {written['folder']}/report.md and report.html ({', '.join(written['plots'])})")
    return 0


def cmd_compare(args) -> int:
    from .reports import compare_runs
    from .reports.common import difference
    page, written = compare_runs(args.dirs, args.out)
    runs = page.runs
    keys = list(dict.fromkeys(k for r in runs for k in r.metrics))
    print(f"{runs[0].procedure}: " + ", ".join(f"{r.label} ({r.info.get('vehicle', '?')})" for r in runs))
    for k in keys:
        unit = next(r.units[k] for r in runs if k in r.units)
        first = runs[0].metrics.get(k)
        values = "  ".join(format_quantity(r.metrics[k], unit) if k in r.metrics else "-" for r in runs)
        diffs = "  ".join(difference(first, r.metrics.get(k), unit) for r in runs[1:])
        print(f"  {k:42s} {values}   difference: {diffs}")
    print(f"comparison written to {written['folder']}/report.md and report.html ({', '.join(written['plots'])})")
    return 0


MODES_SPEED = (0.0, 70.0)          # [m/s] forward speed of `vtr modes`
MODES_F_MAX = (0.1, 200.0)         # [Hz] highest mode frequency listed

def cmd_nvh(args) -> int:
    from .nvh.report import nvh_report
    r = nvh_report(args.dir, frf=args.frf)
    print(f"structure-borne NVH of {args.dir} (FRFs: {r['frf_source']}):")
    for k, v in r["receivers_rms"].items():
        print(f"  {k + ' r.m.s.':28s} {v:.4g} {r['units'][k]}")
    for name, bands in r["top_path_per_band"].items():
        print(f"  largest path at {name:15s} " + ", ".join(f"{b} Hz: {p}" for b, p in bands.items()))
    if r["orders"] != "orders.csv":
        print(f"  {r['orders']}")
    print(f"written to {r['folder']}/ (receivers.parquet, receivers.png, contributions.csv, contributions.png"
          + (", orders.csv, orders.png" if r["orders"] == "orders.csv" else "") + ", summary.json)")
    return 0


def cmd_modes(args) -> int:
    for option, value, (lo, hi), unit in (("--speed", args.speed, MODES_SPEED, "m/s"),
                                          ("--f-max", args.f_max, MODES_F_MAX, "Hz")):
        if not lo <= value <= hi:                  # NaN fails this too
            raise ValueError(f"{option} {value:g}: allowed {lo:g} to {hi:g} {unit}")
    from .sim import Simulator
    from .sim.linearize import linearize, vehicle_modes
    kind, _, axle = args.model.partition("-")
    sim = Simulator(args.vehicle, model=kind, axle=axle or "front")
    sim.reset(speed=args.speed)
    sim.step(3000)
    found = vehicle_modes(linearize(sim, inputs=()), f_max=args.f_max)
    print(f"{sim.spec.name} ({args.model} model) at {args.speed:.1f} m/s, linearised with the tire states "
          f"(modes below {args.f_max:g} Hz; energy: share of the mode's kinetic and elastic energy):")
    print(f"  {'frequency [Hz]':>15s} {'damping ratio':>14s}  {'mode':24s} energy [%]")
    for mode in found:
        shares = ", ".join(f"{name} {100 * s:.0f}" for name, s in mode["energy"].items() if s >= 0.05)
        print(f"  {mode['frequency']:15.3f} {mode['damping_ratio']:14.3f}  {mode['label']:24s} {shares}")
    return 0


def _speeds(text: str) -> list[float]:
    """--speeds 20,40,60 [km/h]: positive finite numbers."""
    try:
        speeds = [float(v) for v in text.split(",")]
    except ValueError:
        raise ValueError(f"--speeds {text}: expected comma-separated speeds in km/h, e.g. 20,40,60") from None
    if not speeds or not all(0 < v < 400 for v in speeds):
        raise ValueError(f"--speeds {text}: each speed must be > 0 and < 400 km/h")
    return speeds


def cmd_tire_dynamics(args) -> int:
    """tire-test FILE.tir --cleat/--frf/--standing: the dynamic rigs (vtr_env.scenarios.tire_rig)."""
    import math
    from pathlib import Path

    from .scenarios.tire_rig import parse_cleat, write_dynamic_report
    from .tire.mf import MagicFormulaTire
    if args.file is None:
        raise ValueError("--cleat, --frf and --standing need a .tir file (with [STRUCTURAL] for the rigid ring)")
    tire = MagicFormulaTire(args.file, dynamics="rigid-ring")          # the ring needs [STRUCTURAL]
    cleat = parse_cleat(args.cleat, args.cleat_shape, tire.unloaded_radius) if args.cleat else None
    if not (math.isfinite(args.drum_diameter) and 0.5 <= args.drum_diameter <= 10.0):
        raise ValueError(f"--drum-diameter {args.drum_diameter}: expected 0.5 .. 10 m")
    speeds = _speeds(args.speeds)
    s = write_dynamic_report(args.file, args.out, cleat, speeds, args.drum_diameter, frf=args.frf,
                             standing=args.standing)
    print(f"{Path(args.file).name} at Fz = {s['wheel_load_N']:.0f} N; belt ring modes standing (rim fixed):")
    print("  " + ", ".join(f"{k} {v:.1f} Hz" for k, v in s["ring_modes_standing_Hz"].items()))
    for row in s.get("cleat", {}).get("runs", []):
        print(f"  {row['rig']:11s} {row['model']:13s} {row['speed_kmh']:5.0f} km/h: Fx {row['Fx_peak_to_peak_N']:7.0f} N p-p "
              f"(rings at {row['Fx_ringing_frequency_Hz']:5.1f} Hz), Fz {row['Fz_peak_to_peak_N']:7.0f} N p-p "
              f"(rings at {row['Fz_ringing_frequency_Hz']:5.1f} Hz)")
    print(f"written to {args.out}/ ({', '.join(s['files'])}, dynamics.json)")
    return 0


def cmd_tire_test(args) -> int:
    from pathlib import Path

    from .vehicles import get_vehicle, override
    from .tire import make_tire
    from .tire.base import load_range_text
    from .tire.report import write_report
    if args.cleat or args.frf or args.standing:
        return cmd_tire_dynamics(args)
    if (args.file is None) == (args.vehicle is None):
        raise ValueError("give a .tir file or --vehicle NAME (the vehicle's tire)")
    if args.file is not None:
        from .tire.mf import MagicFormulaTire
        tire = MagicFormulaTire(args.file)
        name, fz0 = Path(args.file).name, tire.nominal_load
    else:
        spec = get_vehicle(args.vehicle)
        if args.model:
            spec = override(spec, {"tire.model": args.model})
        tire = make_tire(spec.tire)
        name = f"{spec.name} tire ({spec.tire.model})"
        fz0 = getattr(spec.tire, "nominal_load", None) or tire.nominal_load
    if args.load is not None and not (math.isfinite(args.load) and 0 < args.load <= 1e6):
        raise ValueError(f"--load {args.load:g}: must be a wheel load in (0, 1e6] N")
    summary = write_report(tire, name, args.out, args.load or fz0)
    print(f"{name} at Fz = {summary['nominal_load']:.0f} N:")
    print(f"  cornering stiffness     {summary['cornering_stiffness']:12.1f} N/rad")
    print(f"  longitudinal stiffness  {summary['longitudinal_stiffness']:12.1f} N")
    print(f"  peak mu_x, mu_y         {summary['peak_mu_x']:8.3f} {summary['peak_mu_y']:8.3f}")
    print(f"  pneumatic trail (0.5 deg) {summary['pneumatic_trail'] * 1000:8.1f} mm")
    for r in summary["unphysical_load_ranges"]:
        print(f"  unphysical fit: {r['what']} {load_range_text(r['from_N'], r['to_N'] or math.inf)}")
    print(f"curves written to {args.out}/ (curves.parquet, curves.csv, curves.png, characteristics.json)")
    return 0


def cmd_kc(args) -> int:
    import time

    from .kc.report import write_report
    from .vehicles import get_vehicle
    spec = get_vehicle(args.vehicle)
    if spec.front.linkage is None or spec.rear.linkage is None:
        raise ValueError(f"--vehicle {args.vehicle}: the K&C rig needs [front.linkage] and [rear.linkage] hardpoints")
    start = time.perf_counter()
    result = write_report(spec, args.out)
    print(f"{spec.name} on the K&C rig (body held, pads moved) in {time.perf_counter() - start:.1f} s:")
    for name, (value, unit) in result["summary"].items():
        print(f"  {name:36s} {format_quantity(value, unit)}")
    files = "bump/roll/steer .csv and .parquet, kc.json, kc.png, kc_table.toml: the fitted K&C-table spec"
    if args.loadcases:
        from .kc import KC
        from .kc.loadcases import write_loadcases
        result = write_loadcases(KC(spec), args.out)
        worst = sorted(result["peak"].items(), key=lambda kv: -abs(kv[1][1]))[:8]
        print("peak loads (quasi-static load cases):")
        for channel, (case, value) in worst:
            print(f"  {channel:36s} {value:10.0f} {peak_unit(channel)}  ({case})")
        for case, why in result["failed"].items():
            print(f"  {case}: {why}")
        files += ", loadcases.csv"
    print(f"written to {args.out}/ ({files})")
    return 0


def peak_unit(channel: str) -> str:
    return "N m" if channel.rsplit(".", 1)[-1] in ("Mx", "My", "Mz") else "N"


def cmd_road_report(args) -> int:
    """Measures of a road profile file: a texture profile (2 columns, spacing <= 1 mm: MPD, ETD,
    r.m.s. texture, ISO 13473-4 spectrum) and/or a long profile (one or two tracks, at least
    20 m: IRI, ISO 8608 class)."""
    import numpy as np

    from .analysis import road_measures
    from .road.files import read_profile_csv
    from .road.texture import (BAND_CENTRES, BAND_NOMINAL, MAX_SPACING, mean_profile_depth, read_texture_csv,
                               rms_texture, texture_spectrum)
    out: dict = {}
    units: dict = {}
    LONG = 20.0     # [m] shortest long profile (IRI: 11 m lead-in)

    def put(key, value, unit, text, shown=None):
        """Record a value [SI unit] and print it (``shown``: (value, unit) as printed)."""
        out[key], units[key] = value, unit
        v, u = shown or (value, unit)
        print(f"  {text:34s} {v:.5g} {u}" if isinstance(v, float) else f"  {text:34s} {v} {u}")
    if _columns(args.file) == 3:
        prof = read_profile_csv(args.file)
        tracks = {"left": prof.left, "right": prof.right}
        distance = prof.distance
        print(f"{args.file}: two-track profile, {distance.size} samples at {prof.ds * 1e3:.4g} mm, "
              f"{distance[-1] - distance[0]:.4g} m")
    else:
        tex = read_texture_csv(args.file)
        distance = tex.distance
        tracks = {"": np.interp(np.arange(tex.height.size), np.nonzero(tex.valid)[0], tex.height[tex.valid])}
        print(f"{args.file}: profile, {distance.size} samples at {tex.spacing * 1e3:.4g} mm, {tex.length:.4g} m, "
              f"{int((~tex.valid).sum())} drop-outs")
        if tex.spacing <= MAX_SPACING * (1 + 1e-9) or tex.length < LONG:
            r = mean_profile_depth(tex)         # too coarse a short profile: its one-line error
            print("texture (ISO 13473-1:2019, ISO 13473-4):")
            rms = rms_texture(tex)
            put("mpd", r.mpd, "m", "mean profile depth MPD", (r.mpd * 1e3, "mm"))
            put("etd", r.etd, "m", "estimated texture depth ETD", (r.etd * 1e3, "mm"))
            put("rms_texture", rms, "m", "r.m.s. texture", (rms * 1e3, "mm"))
            put("valid_segments", float(r.segment_valid.sum()), "1", "valid 100 mm segments",
                (f"{int(r.segment_valid.sum())} of {r.segment_valid.size}", ""))
            put("mpd_valid", float(r.valid), "1", "MPD valid (half the segments)", ("yes" if r.valid else "no", ""))
            put("dropout_ratio", float(np.mean(r.dropout_ratio)), "-", "drop-out ratio")
            put("spike_ratio", float(np.mean(r.spike_ratio)), "-", "spike ratio")
            centres, levels = texture_spectrum(tex)
            print("  texture spectrum (one-third octaves): wavelength [mm]  level [dB re 1 um]")
            for c, lv in zip(centres, levels, strict=True):
                nominal = BAND_NOMINAL[int(np.argmin(np.abs(BAND_CENTRES - c)))]
                print(f"    {nominal * 1e3:8.3g} {lv:8.1f}")
                out[f"texture_level_{nominal * 1e3:g}mm"], units[f"texture_level_{nominal * 1e3:g}mm"] = float(lv), "dB"
    length = float(distance[-1] - distance[0])
    if length >= LONG:
        print("long profile (IRI, ISO 8608):")
        for name, z in tracks.items():
            tag = f"_{name}" if name else ""
            put(f"iri{tag}", float(road_measures.iri(distance, z)), "m/km", f"IRI {name}".strip())
            try:
                c = road_measures.iso8608_class(distance, z)
            except ValueError as e:
                print(f"  ISO 8608 {name}: not computed ({e})")
                continue
            put(f"iso8608_gd_n0{tag}", c["gd_n0"], "m^3", f"ISO 8608 Gd(n0) {name}".strip())
            put(f"iso8608_class{tag}", c["class"], "", f"ISO 8608 class {name}".strip())
    elif not out:
        raise ValueError(f"{args.file}: a two-track profile of {length:.4g} m is too short for the IRI and ISO 8608 "
                         f"(at least {LONG:g} m)")
    if args.json:
        from pathlib import Path
        Path(args.json).write_text(json.dumps({"values": out, "units": units}, indent=2))
        print(f"written to {args.json}")
    return 0


def _columns(path) -> int:
    """Columns of the first data line of a text profile file."""
    import re
    try:
        with open(path, encoding="utf-8-sig") as f:
            for line in f:
                s = line.strip()
                if s and not s.startswith("#") and re.match(r"^[-+0-9.]", s):
                    return len(re.split(r"[,;\t]", s) if re.search(r"[,;\t]", s) else s.split())
    except (OSError, UnicodeDecodeError) as e:
        raise OSError(f"{path}: cannot read: {e}") from None
    return 0


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="vtr", description="Vehicle/tire/road dynamics on MuJoCo.")
    sub = p.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run", help="run a scenario headless and write a results folder",
                       description="Run a scenario (default: ISO 7401 step steer at 80 km/h) and write "
                                   "metrics.json, channels.parquet, model.xml and run.json.")
    r.add_argument("scenario", nargs="?", help="scenario name (see `vtr list`); default step-steer")
    r.add_argument("--vehicle", default="sedan", help="shipped vehicle name or path to a spec .toml (default sedan)")
    r.add_argument("--tire", help="brush, fiala or linear (the spec's parameters), or a .tir file (Magic Formula)")
    r.add_argument("--road", help="flat[:MU], iso:CLASS[:SEED[:LENGTH]], crg:PATH, csv:PATH, png:PATH:DX:Z_SCALE, "
                                  "split-mu:LEFT:RIGHT (default: the scenario's road)")
    r.add_argument("--set", action="append", metavar="KEY=VALUE",
                   help="scenario parameter (e.g. speed=25) or vehicle field (e.g. vehicle.tire.friction_y=0.9); repeatable")
    r.add_argument("--suspension", choices=["linkage", "kc-table"],
                   help="linkage: the multibody linkages from the spec's hardpoints; kc-table: the K&C table fitted "
                        "to them on the K&C rig (default: the spec's own suspension)")
    r.add_argument("--seed", type=int, help="random seed of scenarios with random inputs (e.g. random-road)")
    r.add_argument("--timestep", type=float, help="physics step [s] (default 0.001; 1e-05 .. 0.01, a whole number "
                                                 "of steps per control period)")
    r.add_argument("--out", default="results/run", help="results folder (default results/run)")
    r.add_argument("--no-rrd", action="store_true", help="do not write the rerun recording run.rrd")
    r.set_defaults(func=cmd_run)
    ls = sub.add_parser("list", help="list vehicles and scenarios")
    ls.set_defaults(func=cmd_list)
    an = sub.add_parser("analyze", help="the report of a run: the procedure's plots with the standard's quantities "
                                        "marked, metrics with units",
                        description="Write the report of a run folder (the procedure from run.json, the recording, "
                                    "metrics.json): report.md and report.html (the same page, plots embedded) and "
                                    "the PNG plots, into RUN_DIR/analysis/ or --out.")
    an.add_argument("dir", help="a results folder written by vtr run")
    an.add_argument("--out", help="folder for the report (default RUN_DIR/analysis)")
    an.set_defaults(func=cmd_analyze)
    co = sub.add_parser("compare", help="several runs of one procedure: the report's plots overlaid, metric differences",
                        description="Overlay the report plots of several runs of the same procedure (other vehicles, "
                                    "tires, controllers, parameters) and tabulate every metric with its difference "
                                    "from the first run; written as report.md, report.html and PNGs into --out.")
    co.add_argument("dirs", nargs="+", metavar="RUN_DIR", help="results folders written by vtr run (two or more)")
    co.add_argument("--out", default="results/compare", help="output folder (default results/compare)")
    co.set_defaults(func=cmd_compare)
    nv = sub.add_parser("nvh", help="structure-borne NVH of a run: receiver spectra, path contributions, order cuts",
                        description="From a run of a vehicle with [body_modes]: receiver PSDs (floor, seat, steering "
                                    "wheel, ear), path contributions of the suspension attachments per octave band, "
                                    "order cuts when the engine speed changes; written to RUN_DIR/nvh/.")
    nv.add_argument("dir", help="a results folder written by vtr run")
    nv.add_argument("--frf", help="a UFF 58 file of measured FRFs (outputs: receivers; inputs: fl, fr, rl, rr) "
                                  "instead of the body's modal model")
    nv.set_defaults(func=cmd_nvh)
    mo = sub.add_parser("modes", help="natural frequencies and damping of the vehicle, linearised at a speed",
                        description="Linearise the vehicle (MuJoCo state and tire slip states) about straight "
                                    "running at --speed and list its modes below --f-max, each named by its "
                                    "dominant motion (bounce, pitch, roll, lateral/yaw, wheel hop, axle tramp, "
                                    "tire, steering) from its energy shares.")
    mo.add_argument("--vehicle", default="sedan", help="shipped vehicle name or path to a spec .toml (default sedan)")
    mo.add_argument("--model", choices=["full", "half", "quarter-front", "quarter-rear"], default="full",
                    help="full vehicle (default), half car (pitch plane) or quarter car of one axle")
    mo.add_argument("--speed", type=float, default=20.0,
                    help=f"forward speed, {MODES_SPEED[0]:g} to {MODES_SPEED[1]:g} m/s (default 20)")
    mo.add_argument("--f-max", type=float, default=30.0,
                    help=f"list modes up to this frequency, {MODES_F_MAX[0]:g} to {MODES_F_MAX[1]:g} Hz (default 30)")
    mo.set_defaults(func=cmd_modes)
    w = sub.add_parser("sweep", help="run a parameter sweep (grid and random samples) across workers",
                       description="Check a sweep file whole (see vtr_env.batch.sweep for the format), then run "
                                   "every case; writes cases/<case_id>/ and results.parquet (case_id, status, error, "
                                   "note, wall_time, parameters, metric.*; units in the field metadata). Ctrl-C "
                                   "stops it with the table written; --resume continues it.")
    w.add_argument("file", help="sweep file (.toml)")
    w.add_argument("--workers", type=int, default=os.cpu_count() or 1,
                   help="worker processes (local backend; default: the number of CPUs)")
    w.add_argument("--backend", choices=["local", "ray"], default="local")
    w.add_argument("--address", help="Ray cluster address (default: start a local Ray instance)")
    w.add_argument("--out", default="results/sweep", help="output folder (default results/sweep)")
    w.add_argument("--resume", action="store_true", help="continue an interrupted sweep in --out (runs the cases "
                   "without a summary.json)")
    w.set_defaults(func=cmd_sweep)
    t = sub.add_parser("tire-test", help="sweep a tire on the virtual rig: curves, plot, key numbers",
                       description="Sweep slip angle and slip ratio (pure and combined) at 0.5, 1 and 1.5 x the "
                                   "nominal load and two cambers; write curves.parquet/.csv, curves.png and "
                                   "characteristics.json. With --cleat, --frf or --standing: the dynamic rigs "
                                   "(vtr_env.scenarios.tire_rig) instead, writing their curves, spectra, plots "
                                   "and dynamics.json.")
    t.add_argument("file", nargs="?", help="a .tir property file (Magic Formula)")
    t.add_argument("--vehicle", help="use this vehicle's tire instead of a file")
    t.add_argument("--model", choices=["brush", "fiala", "linear"], help="with --vehicle: another physical model "
                   "with the same parameters")
    t.add_argument("--load", type=float, help="nominal load for the sweep and the summary [N]")
    t.add_argument("--cleat", metavar="HxL", help="cleat test: HEIGHTxLENGTH [mm] (e.g. 20x20) on a plank and a "
                   "drum (fixed axle at FNOMIN) and under a quarter car (free axle), point contact vs enveloping "
                   "vs rigid ring")
    t.add_argument("--cleat-shape", default="rectangular", help="rectangular or trapezoidal (ramps of L/4)")
    t.add_argument("--speeds", default="20,40,60", help="cleat test speeds [km/h], comma-separated (default 20,40,60)")
    t.add_argument("--drum-diameter", type=float, default=2.5, help="cleat drum diameter [m] (default 2.5)")
    t.add_argument("--frf", action="store_true", help="dynamic spindle-force FRFs 1..150 Hz (vertical, longitudinal, "
                   "lateral), plain vs rigid ring, modes marked")
    t.add_argument("--standing", action="store_true", help="standing tire: vertical stiffness, loaded radius and "
                   "contact length vs load against the file's relations")
    t.add_argument("--out", default="results/tire-test", help="output folder (default results/tire-test)")
    t.set_defaults(func=cmd_tire_test)
    kc = sub.add_parser("kc", help="the virtual K&C rig of a linkage vehicle: curves, figures, a fitted K&C-table spec",
                        description="Body held, wheel pads moved: bump (parallel travel), roll (opposite travel), "
                                    "steer sweep and compliance tests of the vehicle's [front.linkage] and "
                                    "[rear.linkage]; writes bump/roll/steer.csv and .parquet, kc.json (figures with "
                                    "units), kc.png (plot sheet) and kc_table.toml (the K&C-table spec fitted to it).")
    kc.add_argument("--vehicle", required=True, help="shipped vehicle name or path to a spec .toml with linkages")
    kc.add_argument("--loadcases", action="store_true", help="also the quasi-static load cases (3 g bump, 1 g "
                    "braking, 1 g cornering, pothole): peak load per joint, link and bushing in loadcases.csv")
    kc.add_argument("--out", default="results/kc", help="output folder (default results/kc)")
    kc.set_defaults(func=cmd_kc)
    rr = sub.add_parser("road-report", help="measures of a road profile file: texture (MPD, spectrum) or IRI/ISO 8608",
                        description="A texture profile (distance, height; spacing <= 1 mm; a header may name units, "
                                    "e.g. distance_mm,height_um; an empty height is a drop-out): mean profile depth "
                                    "(ISO 13473-1:2019), ETD, r.m.s. texture and the ISO 13473-4 spectrum. A long "
                                    "profile (one track, or distance, left, right in metres; >= 20 m): IRI and the "
                                    "ISO 8608 class.")
    rr.add_argument("file", help="profile CSV")
    rr.add_argument("--json", help="also write the values and their units to this JSON file")
    rr.set_defaults(func=cmd_road_report)
    b = sub.add_parser("build-models", help="regenerate the MJCF models in assets/mjcf from the vehicle specs")
    b.add_argument("--check", action="store_true", help="only compare; exit 1 if a checked-in model differs")
    b.add_argument("--out", help="folder (default: the repository's assets/mjcf)")
    b.set_defaults(func=cmd_build_models)
    args = p.parse_args(argv)
    warnings.showwarning = lambda message, category, *a, **k: print(f"vtr: warning: {message}", file=sys.stderr)
    warnings.simplefilter("once")
    try:
        return args.func(args)
    except BrokenPipeError:             # `vtr ... | head`: the reader has gone; the work is done
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except (ValueError, OSError) as e:  # SpecError is a ValueError
        msg = str(e).replace("\n", "\n  ")
        print(f"vtr: error: {msg}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
