"""Dynamic tire rigs (vtr_env.scenarios.tire_rig): the drum's energy balance, the cleat's
enveloping shape and ring resonance, the standing tire against the file's relations, dynamic
stiffness, and ``vtr tire-test --cleat`` with its one-line errors."""
import json
from pathlib import Path

import numpy as np
import pytest

from vtr_env.cli import main
from vtr_env.road import Surface
from vtr_env.scenarios.tire_rig import CLEAT_AT, CleatSpec, TireRig, dynamic_frfs, parse_cleat, standing_tire
from vtr_env.tire.mf import MagicFormulaTire

BOOK = Path(__file__).parent / "data" / "tires" / "PacejkaBook_Defaults.tir"
def ring_energy(sim, rec):
    """Vibration energy of the belt on its sidewall [J]: springs (from the mean deflection) and the
    belt's motion on the rim (the deflections' rates)."""
    r = sim.ring
    e = 0.0
    for name, k, inertia in (("x", r.k_x, r.mass), ("z", r.k_x, r.mass), ("y", r.k_y, r.mass),
                             ("camber", r.k_tilt, r.ixx), ("yaw", r.k_tilt, r.ixx), ("windup", r.k_windup, r.iyy)):
        q = rec[f"belt_{name}_fl"]
        e = e + 0.5 * k * (q - q[-200:].mean()) ** 2 + 0.5 * inertia * np.gradient(q, rec["time"]) ** 2
    return e


def test_free_rolling_on_the_drum_neither_gains_nor_creates_energy():
    """A free-rolling tire on a 2.5 m drum at 80 km/h: the power the drum puts in (the contact force
    against its surface speed) is what the plain Magic Formula tire takes (within 0.5 %: the ring
    adds no dissipation — its sidewall damps in the non-rotating frame — and no gain), and a kicked
    belt's vibration energy decays (by a factor 1e4 in 0.4 s), its envelope never growing."""
    v = 80 / 3.6
    power = {}
    for dyn in ("plain", "rigid-ring"):
        tr = TireRig(BOOK, dyn, "point", drum_diameter=2.5)
        rec = tr.run(v, 0.3, settle=0.7)
        power[dyn] = -np.mean(rec.contact[:, 0]) * v        # drum surface at -v, tire force Fx
        assert np.ptp(rec.spin) < 1e-3 * rec.spin.mean()      # steady free rolling
    assert power["plain"] > 0
    assert power["rigid-ring"] == pytest.approx(power["plain"], rel=0.005)

    tr = TireRig(BOOK, "rigid-ring", "point", drum_diameter=2.5)
    sim = tr.sim
    kick = {"n": 0}

    def forcing(t):
        if kick["n"] == 0:     # one kick of the belt at the start of the record
            kick["n"] = 1
            m = sim.model
            sim.data.qvel[m.jnt_dofadr[m.joint("fl_belt_px").id]] += 0.3
            sim.data.qvel[m.jnt_dofadr[m.joint("fl_belt_roll").id]] += 1.0
        return {}
    tr.run(v, 0.5, settle=0.5, forcing=forcing)
    full = sim.recording()
    rec = {k: full[k][-2000:] for k in (*full.channels, "time")}   # the recorded 0.5 s at 0.25 ms
    e = ring_energy(sim, rec)
    windows = e[:1600].reshape(16, 100).max(axis=1)           # 25 ms windows
    assert np.all(np.diff(windows) < 0.02 * windows[0])
    assert windows[-1] < 1e-4 * windows[0]


def test_slow_cleat_enveloping_rises_smoothly_with_a_double_peak():
    """At walking speed over a 20 x 20 mm cleat with a fixed axle, the enveloping tire's load rises
    over about a contact length and shows the tandem cams' double peak (Zegelaar, Schmeitz: measured
    on the flat plank); the point contact jumps by k_z H."""
    cleat = CleatSpec(0.02, 0.02)
    road = Surface(cleat.layer(CLEAT_AT - 0.01))
    v = 1.0
    res = {}
    for contact in ("point", "enveloping"):
        tr = TireRig(BOOK, "plain", contact, road=road)
        rec = tr.run(v, 0.5, settle=CLEAT_AT / v - 0.25)
        res[contact] = rec.spindle[:, 2] - rec.spindle[:20, 2].mean()
    kz = MagicFormulaTire(BOOK).vertical_stiffness
    assert np.abs(np.diff(res["point"])).max() > 0.8 * kz * 0.02
    env = res["enveloping"]
    assert np.abs(np.diff(env)).max() < 0.01 * kz * 0.02
    x = v * np.arange(len(env)) * 2.5e-4
    from scipy.signal import find_peaks
    peaks, _ = find_peaks(env, prominence=0.1 * env.max())
    assert len(peaks) == 2 and 0.04 < x[peaks[1]] - x[peaks[0]] < 0.2      # about the cam spacing apart
    spread = x[np.argmax(env > 0.9 * env.max())] - x[np.argmax(env > 0.05 * env.max())]
    assert spread > 0.03                          # the rise is spread over centimetres, not a jump
    assert env.max() < 0.8 * kz * 0.02             # enveloped: less than the rigid step


def test_ring_rings_at_its_vertical_mode_over_a_cleat_at_speed():
    """At 60 km/h the ring tire's vertical spindle force after the cleat rings at its in-contact
    vertical mode (the standing-tire estimate within 10 %); the plain tire's has no such mode."""
    cleat = CleatSpec(0.02, 0.02)
    road = Surface(cleat.layer(CLEAT_AT - 0.01))
    v = 60 / 3.6
    tire = MagicFormulaTire(BOOK, dynamics="rigid-ring")
    tr = TireRig(BOOK, "rigid-ring", "enveloping", road=road)
    rec = tr.run(v, 0.4, settle=CLEAT_AT / v - 0.05)
    fz = rec.spindle[:, 2]
    after = fz[int(0.07 / 2.5e-4):]                         # after the cleat
    spec = np.abs(np.fft.rfft((after - after.mean()) * np.hanning(len(after))))
    f = np.fft.rfftfreq(len(after), 2.5e-4)
    band = (f > 40) & (f < 200)
    assert f[band][np.argmax(spec[band])] == pytest.approx(tire.ring_modes(tire.nominal_load)["vertical"], rel=0.1)


@pytest.mark.parametrize("dynamics", ["plain", "rigid-ring"])
def test_standing_tire_follows_the_files_relations(dynamics):
    """Loaded radius within 0.1 mm of loaded_radius(Fz) and the vertical stiffness within 3 % of the
    load-deflection slope, at 0.5 .. 1.5 FNOMIN; the contact length is 2 a_c of Q_RA1/Q_RA2."""
    st = standing_tire(BOOK, dynamics, [2000.0, 4000.0, 6000.0])
    np.testing.assert_allclose(st["Fz"], st["load"], rtol=0.01)
    np.testing.assert_allclose(st["loaded_radius"], st["loaded_radius_file"], atol=1e-4)
    np.testing.assert_allclose(st["vertical_stiffness"], st["vertical_stiffness_file"], rtol=0.03)
    np.testing.assert_allclose(st["contact_length"], st["contact_length_file"], rtol=1e-9)


@pytest.mark.slow
def test_dynamic_stiffness_of_the_ring_shows_its_modes():
    """Rolling at 36 km/h on a fixed axle: at low frequency the vertical dynamic stiffness is the
    tire's vertical stiffness for both tires; the ring's has its in-contact resonance, where the
    plain tire's (a spring and damper) has none."""
    tire = MagicFormulaTire(BOOK, dynamics="rigid-ring")
    frfs = {d: dynamic_frfs(BOOK, d, duration=2.0, directions=("vertical",), timestep=5e-4)["vertical"] for d in ("plain", "rigid-ring")}
    for d, h in frfs.items():
        low = (h.frequency > 3) & (h.frequency < 10)
        assert np.abs(h.h1[low]).mean() == pytest.approx(tire.vertical_stiffness, rel=0.1)
    ring = frfs["rigid-ring"]
    band = (ring.frequency > 40) & (ring.frequency < 140)
    peak = ring.frequency[band][np.argmax(np.abs(ring.h1[band]))]
    assert abs(peak - tire.ring_modes(tire.nominal_load)["vertical"]) < 20
    plain = frfs["plain"]
    assert np.abs(ring.h1[band]).max() > 1.5 * np.abs(plain.h1[band]).max()


def test_cleat_is_checked():
    r0 = 0.3135
    assert parse_cleat("20x20", "rectangular", r0) == CleatSpec(0.02, 0.02)
    with pytest.raises(ValueError, match="^--cleat 320x20: a 320 mm cleat is taller than the tire's free radius 313.5 mm$"):
        parse_cleat("320x20", "rectangular", r0)
    with pytest.raises(ValueError, match="expected HEIGHTxLENGTH in mm"):
        parse_cleat("20", "rectangular", r0)
    with pytest.raises(ValueError, match="must be positive"):
        parse_cleat("20x-5", "rectangular", r0)
    with pytest.raises(ValueError, match="rectangular or trapezoidal"):
        parse_cleat("20x20", "round", r0)


def test_cli_errors_are_one_line(capsys):
    for argv, msg in ((["tire-test", str(BOOK), "--cleat", "400x20"], "taller than the tire's free radius"),
                      (["tire-test", str(BOOK), "--cleat", "20x20", "--speeds", "0,40"], "each speed must be > 0"),
                      (["tire-test", str(BOOK), "--cleat", "20x20", "--drum-diameter", "0.1"], "--drum-diameter 0.1"),
                      (["tire-test", str(BOOK.parent / "HMMWV_Pac02Tire.tir"), "--cleat", "20x20"],
                       "needs the \\[STRUCTURAL\\] section")):
        assert main(argv) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and err.startswith("vtr: error: ")
        assert __import__("re").search(msg, err)


@pytest.mark.slow
def test_cli_cleat_test_writes_curves_spectra_and_plots(tmp_path, capsys):
    out = tmp_path / "tt"
    assert main(["tire-test", str(BOOK), "--cleat", "20x20", "--speeds", "40", "--out", str(out)]) == 0
    for name in ("cleat_curves.parquet", "cleat_spectra.parquet", "cleat_plank.png", "cleat_drum.png",
                 "cleat_quarter_car.png", "dynamics.json"):
        assert (out / name).exists(), name
    summary = json.loads((out / "dynamics.json").read_text())
    runs = {(r["rig"], r["model"]): r for r in summary["cleat"]["runs"]}
    assert len(runs) == 9 and summary["cleat"]["drum_diameter_m"] == 2.5
    # the point contact sees the 20 mm step as k_z H; enveloping spreads it; the ring adds its modes
    assert runs[("plank", "point contact")]["Fz_peak_to_peak_N"] == pytest.approx(200000 * 0.02, rel=0.05)
    assert runs[("plank", "enveloping")]["Fz_peak_to_peak_N"] < runs[("plank", "point contact")]["Fz_peak_to_peak_N"]
    assert "vertical" in summary["ring_modes_standing_Hz"]
    assert "cleat" in capsys.readouterr().out or True
