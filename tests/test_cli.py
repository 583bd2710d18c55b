"""The command line and the results folder."""
import json
import re
import subprocess
import sys

import numpy as np
import pytest

from vtr_env.cli import format_quantity, main
from vtr_env.log import read_recording
from vtr_env.run import read_metrics


@pytest.mark.parametrize("vehicle", ["sedan", "van", "hmmwv"])
def test_run_writes_results_for_every_shipped_vehicle(tmp_path, vehicle, capsys):
    out = tmp_path / vehicle
    assert main(["run", "--vehicle", vehicle, "--out", str(out), "--set", "hold_time=2", "--set", "speed=15"]) == 0
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["error"] is None and metrics["vehicle"] == vehicle
    assert 0 < metrics["metrics"]["yaw_rate_gain"]["value"] < 1
    assert metrics["metrics"]["yaw_rate_gain"]["unit"] == "1/s" and metrics["metrics"]["speed"]["unit"] == "m/s"
    assert all(m["unit"] for m in metrics["metrics"].values())          # every metric carries its unit
    printed = capsys.readouterr().out
    assert "m/s" in printed and " deg)" in printed                        # the CLI print too (angles in deg as well)
    rec = read_recording(out / "channels.parquet")
    assert rec.units["yaw_rate"] == "rad/s" and len(rec) == 4000
    assert np.isclose(rec["vx"][0], 15.0, rtol=1e-3)
    run = json.loads((out / "run.json").read_text())
    assert run["parameters"]["speed"] == 15.0 and run["vehicle_spec"]["name"] == vehicle
    assert (out / "model.xml").read_text().startswith("<mujoco")


def test_run_with_spec_file_and_vehicle_override(tmp_path):
    from vtr_env.vehicles import VEHICLE_DIR
    out = tmp_path / "r"
    assert main(["run", "--vehicle", str(VEHICLE_DIR / "sedan.toml"), "--out", str(out), "--set", "hold_time=2",
                 "--set", "vehicle.tire.inflation_pressure=200000"]) == 0
    run = json.loads((out / "run.json").read_text())
    assert run["vehicle_spec"]["tire"]["inflation_pressure"] == 200000


@pytest.mark.parametrize("args, words", [
    (["run", "--vehicle", "nope"], "unknown vehicle 'nope'"),
    (["run", "no-such-test"], "unknown scenario 'no-such-test'"),
    (["run", "--set", "speed=fast"], "speed = 'fast' m/s: must be a number in (0, 100] m/s"),
    (["run", "--set", "vehicle.tire.inflation_pressure=-1"], "tire.inflation_pressure = -1"),
    (["run", "--set", "warp=9"], "unknown parameter 'warp'"),
    (["run", "--timestep", "0"], "--timestep 0.0: must be a number of seconds within 1e-05 .. 0.01"),
    (["run", "--timestep", "nan"], "--timestep nan: must be a number"),
    (["run", "--timestep", "0.0015"], "control_dt 0.01 s must be a whole number of physics steps (it is 6.667)"),
])
def test_errors_are_one_clear_line(tmp_path, capsys, args, words):
    assert main(args + ["--out", str(tmp_path / "x")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("vtr: error:") and words in err


def test_list_and_console_script():
    out = subprocess.run([sys.executable, "-m", "vtr_env.cli", "list"], capture_output=True, text=True, check=True).stdout
    for word in ("sedan", "van", "hmmwv", "step-steer"):
        assert word in out
    r = subprocess.run([sys.executable, "-m", "vtr_env.cli", "build-models", "--check"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr


def test_tire_test_writes_curves_plot_and_characteristics(tmp_path, capsys):
    from vehicle_variants import write_dot_brush_toml
    spec = tmp_path / "sedan_brush.toml"          # the shipped vehicles run on .tir files; --model needs a physical tire
    write_dot_brush_toml("sedan", spec)
    assert main(["tire-test", "--vehicle", str(spec), "--model", "fiala", "--out", str(tmp_path)]) == 0
    for f in ("curves.parquet", "curves.csv", "curves.png", "characteristics.json"):
        assert (tmp_path / f).stat().st_size > 0
    summary = json.loads((tmp_path / "characteristics.json").read_text())
    assert summary["cornering_stiffness"] == pytest.approx(87680.0, rel=2e-3)
    assert "cornering stiffness" in capsys.readouterr().out
    assert main(["tire-test", "--out", str(tmp_path)]) == 2


def test_analyze_writes_the_report_of_the_procedure(tmp_path, capsys):
    out = tmp_path / "run"
    assert main(["run", "--out", str(out), "--no-rrd", "--set", "hold_time=2"]) == 0
    assert not (out / "run.rrd").exists()
    capsys.readouterr()
    assert main(["analyze", str(out)]) == 0
    printed = capsys.readouterr().out
    run_metrics, units = read_metrics(out)
    report = (out / "analysis" / "report.md").read_text()
    results = report[report.index("## Metrics"):]        # after the parameters as set
    for k, v in run_metrics.items():             # each metric once, with its unit, on the page and the terminal
        assert results.count(f"| {k} | ") == 1
        assert f"| {k} | {format_quantity(v, units[k])} |" in report
        assert f"{k:42s} {format_quantity(v, units[k])}" in printed
    assert "step_steer.png" in report and (out / "analysis" / "step_steer.png").stat().st_size > 0
    assert "data:image/png;base64," in (out / "analysis" / "report.html").read_text()
    assert main(["analyze", str(tmp_path / "nothing")]) == 2


@pytest.mark.parametrize("scenario", ["double-lane-change", "fmvss126"])
def test_analyze_of_closed_loop_and_multi_run_procedures(tmp_path, scenario):
    """A lane change's course and reference path are made again from the spec; the FMVSS 126
    sequence's metrics come from several runs, as the run reported them, with its table of runs."""
    from vtr_env.reports import analyze_run, find
    out = tmp_path / scenario
    assert main(["run", scenario, "--out", str(out), "--no-rrd"]) == 0
    page, _ = analyze_run(out)
    run_metrics, units = read_metrics(out)
    report = (out / "analysis" / "report.md").read_text()
    for k, v in run_metrics.items():
        assert f"| {k} | {format_quantity(v, units[k])} |" in report
    if scenario == "fmvss126":
        runs = json.loads((out / "runs.json").read_text())
        assert len(runs["runs"]) == run_metrics["runs"] and runs["units"]["yaw_rate_ratio_1s"] == "-"
        assert len(re.findall(r"^\| \d\.\d\d A \| (left|right) \|", report, re.M)) == run_metrics["runs"]
        fig = page.figures["fmvss126_series"]
        assert find(fig, "ratio_limit_1s")[0].get_ydata()[0] == 35.0
        assert find(fig, "ratio_limit_1_75s")[0].get_ydata()[0] == 20.0
    else:
        assert {"path", "lane_change"} <= set(page.figures)


def test_tire_test_with_a_property_file(tmp_path, capsys):
    from vtr_env.tire import DATA_DIR
    assert main(["tire-test", str(DATA_DIR / "MagicFormula61_Parameters.tir"), "--out", str(tmp_path)]) == 0
    summary = json.loads((tmp_path / "characteristics.json").read_text())
    assert summary["nominal_load"] == 6752 and 0.8 < summary["peak_mu_y"] < 1.3
    assert main(["tire-test", str(tmp_path / "missing.tir"), "--out", str(tmp_path)]) == 2


def test_run_with_tire_and_road_options(tmp_path):
    from vtr_env.tire import DATA_DIR
    out = tmp_path / "r"
    assert main(["run", "--out", str(out), "--no-rrd", "--set", "hold_time=2",
                 "--tire", str(DATA_DIR / "Sedan_Pac02Tire.tir"), "--road", "iso:B:3:300"]) == 0
    run = json.loads((out / "run.json").read_text())
    assert run["vehicle_spec"]["tire"]["model"] == "mf" and run["road"] == "iso:B:3:300"
    rec = read_recording(out / "channels.parquet")
    assert np.std(rec["road_z_fl"]) > 1e-4            # the wheels drove the random road
    assert main(["run", "--road", "iso:Q", "--out", str(tmp_path / "q")]) == 2


def test_timestep_option_runs_at_that_step(tmp_path):
    """--timestep 0.002: run.json and the recording at 2 ms, and the ISO 7401 steady-state yaw-rate
    gain within 0.5 % of the 1 ms run's (handling is converged in the step there)."""
    gains = {}
    for dt in ("0.001", "0.002"):
        out = tmp_path / dt
        assert main(["run", "--out", str(out), "--no-rrd", "--set", "hold_time=2", "--timestep", dt]) == 0
        assert json.loads((out / "run.json").read_text())["timestep"] == float(dt)
        assert np.diff(read_recording(out / "channels.parquet").time[:3]) == pytest.approx([float(dt)] * 2)
        gains[dt] = json.loads((out / "metrics.json").read_text())["metrics"]["yaw_rate_gain"]["value"]
    assert gains["0.002"] == pytest.approx(gains["0.001"], rel=0.005)


def test_seed_selects_the_random_road(tmp_path):
    runs = []
    for seed, name in ((3, "a"), (3, "b"), (4, "c")):
        out = tmp_path / name
        assert main(["run", "random-road", "--seed", str(seed), "--set", "length=60", "--no-rrd", "--out", str(out)]) == 0
        runs.append(read_recording(out / "channels.parquet")["road_z_fl"])
    assert np.array_equal(runs[0], runs[1]) and not np.array_equal(runs[0], runs[2])
    assert main(["run", "step-steer", "--seed", "1", "--out", str(tmp_path / "d")]) == 2


def test_road_drive_over_a_measured_profile_file(tmp_path):
    x = np.arange(-50.0, 400.0, 0.05)
    z = 0.01 * np.sin(2 * np.pi * x / 5.0)                    # a 5 m, 10 mm sine on both tracks
    np.savetxt(tmp_path / "profile.csv", np.column_stack([x, z, z]), delimiter=",", header="distance,left,right")
    out = tmp_path / "r"
    assert main(["run", "road-drive", "--road", f"csv:{tmp_path / 'profile.csv'}", "--set", "length=200",
                 "--no-rrd", "--out", str(out)]) == 0
    m, _ = read_metrics(out)
    rec = read_recording(out / "channels.parquet")
    assert np.std(rec["road_z_fl"]) == pytest.approx(0.01 / np.sqrt(2), rel=0.05)   # it drove the file's road
    assert m["iri_m_per_km"] > 1.0 and m["az_weighted_rms"] > 0.03
