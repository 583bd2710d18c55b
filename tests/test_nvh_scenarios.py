"""NVH procedures and `vtr nvh` on the van (its flexible body), and their one-line errors."""
import csv
import json

import numpy as np
import pytest

from vtr_env.cli import main
from vtr_env.run import read_metrics
from vtr_env.nvh.modal import vehicle_modal_model
from vtr_env.nvh.uff import frf_set_from_model, write_frf58
from vtr_env.scenarios import SCENARIOS, ImpactHarshness, Powertrain, RoadNoise, Shake
from vtr_env.vehicles import get_vehicle

from pathlib import Path

DATA = Path(__file__).parent / "data" / "tires"


@pytest.fixture(scope="module")
def harshness_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("ih")
    assert main(["run", "impact-harshness", "--vehicle", "van", "--no-rrd", "--out", str(out),
                 "--set", "after=0.5"]) == 0
    return out


def test_impact_harshness_metrics(harshness_run):
    m, _ = read_metrics(harshness_run)
    assert set(m) == set(ImpactHarshness.metric_units)
    # the cleat loads the spindles: dynamic peaks well above the r.m.s. over the window
    assert m["spindle_fz_peak_front"] > 3 * m["spindle_fz_rms_front"] > 0
    # the cushion and occupant (resonance near 4 Hz) attenuate the harshness the seat frame carries
    assert 0 < m["seat_rms"] < m["floor_rms"]
    assert m["steering_wheel_weighted_rms"] > 0


def test_vtr_nvh_report(harshness_run, capsys):
    assert main(["nvh", str(harshness_run)]) == 0
    folder = harshness_run / "nvh"
    for name in ("receivers.parquet", "receivers.png", "contributions.csv", "contributions.png", "summary.json"):
        assert (folder / name).exists()
    rows = list(csv.DictReader(open(folder / "contributions.csv")))
    by_band = {}
    for r in rows:
        by_band.setdefault((r["receiver"], r["band_Hz"]), []).append(float(r["share"]))
        assert r["unit"] in ("m/s^2", "Pa")
    for shares in by_band.values():          # the shares of one band add up to the band total
        assert sum(shares) == pytest.approx(1.0, abs=1e-6)
    assert "no order cuts" in capsys.readouterr().out


def test_vtr_nvh_with_a_uff_file(harshness_run, tmp_path):
    """Measured FRFs in UFF 58 replace the modal ones; a file without the paths is one line."""
    body = vehicle_modal_model(get_vehicle("van"))
    f = np.arange(0.05, 1000.0, 0.05)
    path = write_frf58(tmp_path / "frf.uff", frf_set_from_model(body, ["floor"], ["fl", "fr", "rl", "rr"], f))
    assert main(["nvh", str(harshness_run), "--frf", str(path)]) == 0
    wrong = write_frf58(tmp_path / "wrong.uff", frf_set_from_model(body, ["floor"], ["fl"], f[:100]))
    assert main(["nvh", str(harshness_run), "--frf", str(wrong)]) == 2


def test_errors_one_line(tmp_path, capsys):
    """A vehicle without [body_modes], a band above what the time step resolves, a bad tire."""
    assert main(["run", "impact-harshness", "--vehicle", "sedan", "--no-rrd", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip()
    assert "vehicle sedan has no [body_modes]" in err and "\n" not in err
    with pytest.raises(ValueError, match="f_high = 900.0 Hz needs timestep <= 0.000444"):
        RoadNoise(f_high=900.0, timestep=5e-4)
    with pytest.raises(ValueError, match="tire = 'ring': must be one of enveloping, rigid-ring, point"):
        Shake(tire="ring")
    # the van's tire file (PAC2002) has no belt data: the ring needs a .tir file with [STRUCTURAL]
    assert main(["run", "impact-harshness", "--vehicle", "van", "--no-rrd", "--out", str(tmp_path),
                 "--set", "tire=rigid-ring"]) == 2
    err = capsys.readouterr().err.strip()
    assert "mf_185_80R14.tir: a rigid-ring tire needs the [STRUCTURAL] section" in err and "\n" not in err
    # a Magic Formula field on a physical tire names the tire model
    assert main(["run", "impact-harshness", "--vehicle", "e90", "--no-rrd", "--out", str(tmp_path),
                 "--set", "tire=rigid-ring"]) == 2
    err = capsys.readouterr().err.strip()
    assert "tire.dynamics: no such field of a brush tire" in err and "--tire FILE.tir" in err and "\n" not in err


def test_impact_harshness_on_the_rigid_ring_tire(tmp_path):
    """tire=rigid-ring runs the belt ring of the .tir file under the enveloping contact: the belt
    moves on its sidewall over the cleat, and before the cleat the wheel loads are the plain
    tire's (the ring's steady state is the Magic Formula's, the sidewall and residual springs in
    series give the file's vertical law)."""
    from vtr_env.log import read_recording
    tir = str(DATA / "PacejkaBook_Defaults.tir")
    recs = {}
    for tire in ("enveloping", "rigid-ring"):
        out = tmp_path / tire
        assert main(["run", "impact-harshness", "--vehicle", "van", "--tire", tir, "--no-rrd", "--out", str(out),
                     "--set", f"tire={tire}", "--set", "after=0.3"]) == 0
        recs[tire] = read_recording(out / "channels.parquet")
    ring, plain = recs["rigid-ring"], recs["enveloping"]
    assert not np.any(plain["belt_z_fl"])                              # no belt: no sidewall deflection
    t0, _ = ImpactHarshness(after=0.3)._window(get_vehicle("van"))  # 0.1 s before the front wheels reach the cleat
    before = (ring.time > t0 - 0.3) & (ring.time < t0)
    for c in ("fl", "rr"):
        assert np.mean(ring[f"Fz_{c}"][before]) == pytest.approx(np.mean(plain[f"Fz_{c}"][before]), rel=2e-3)
    belt = ring["belt_z_fl"]
    assert np.ptp(belt[ring.time > t0]) > 10 * np.ptp(belt[before]) > 0


def test_every_nvh_metric_has_a_unit():
    for cls in (ImpactHarshness, Shake, RoadNoise, Powertrain):
        assert SCENARIOS[cls.name] is cls
        assert cls.metric_units and all(cls.metric_units.values())
        for name, spec in cls.parameter_specs().items():
            assert spec is not None, (cls.name, name)


def test_shake_and_idle_run(tmp_path):
    """Short runs of the other procedures: every metric they report has its unit."""
    for name, sets, cls in (("shake", ["length=30"], Shake), ("powertrain", ["mode=idle", "idle_time=1.5"], Powertrain)):
        out = tmp_path / name
        args = ["run", name, "--vehicle", "van", "--no-rrd", "--out", str(out)]
        for item in sets:
            args += ["--set", item]
        assert main(args) == 0
        m, _ = read_metrics(out)
        assert m and set(m) <= set(cls.metric_units)
        assert all(np.isfinite(v) and v >= 0 for v in m.values())
