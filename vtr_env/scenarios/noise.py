"""Noise test procedures: the vehicle drives in the simulator, the acoustics run afterwards on its logged
states (vtr_env.acoustics), and each run writes calibrated WAV files and plots into its folder.

ISO 11819-1 controlled pass-by, UN ECE R117 tyre coast-by, ISO 11819-2 close-proximity (CPX), ISO 362-1
acceleration pass-by (simplified) and interior noise on a coast-down. Microphones for pass-bys: 7.5 m from
the lane centre, 1.2 m high, on the line x = 0 the vehicle's CG crosses half-way through the run.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from controllers import SpeedController

from ..acoustics import levels, plots, procedures, quality
from ..acoustics.sources import REFERENCE_TEXTURES
from ..road.texture import SURFACES as ROAD_SURFACES
from ..road.texture import surface_spectrum
from ..acoustics.synthesis import BANDS, Environment, Source, interior_pressure, microphone_pressure
from ..acoustics.vehicle import acoustics_for, engine_rpm, vehicle_sources
from .base import Scenario, param

MIC_DISTANCE = 7.5
MIC_HEIGHT = 1.2
SQ_WINDOW = 2.0     # [s] of signal around the loudest instant for the sound-quality metrics
CPX_SKIP = 0.5      # [s] of the CPX signals left out of L_Aeq at the start (synthesis onset)
SAMPLE_RATES = {"44100": 44100.0, "48000": 48000.0}
TYRE_MODELS = ("cnossos", "texture")
TEXTURES = tuple(REFERENCE_TEXTURES) + tuple(ROAD_SURFACES)   # reference spectra and the road's named surfaces


def texture_levels(name: str):
    """Band levels [dB re 1 µm] on the ISO 13473-4 bands 500 .. 0.5 mm of a texture name: an acoustic
    reference spectrum or a named road surface (vtr_env.road.texture, the road's own spectra)."""
    return REFERENCE_TEXTURES[name] if name in REFERENCE_TEXTURES else surface_spectrum(name)[1]


def loudest_window(p, fs: float) -> tuple[np.ndarray, int]:
    """The SQ_WINDOW seconds of p [Pa] around its loudest instant (the maximum of L_AF), where
    the sound-quality metrics and the reports' spectra are taken, and its first sample."""
    n = int(SQ_WINDOW * fs)
    i0 = int(np.clip(np.argmax(levels.level_history(p, fs, "A", "F")) - n // 2, 0, max(len(p) - n, 0)))
    return p[i0:i0 + n], i0


@dataclass
class _Noise(Scenario):
    """Common parameters and outputs of the noise procedures.

    Cost: the synthesis takes about 0.1 s of CPU per second of sound and microphone; sound_quality=1 (the
    default) adds about 1.5 s of CPU per microphone, so a default run takes seconds beyond the physics.
    sound_quality=2 adds the time-varying loudness (N5, N_max and the loudness-vs-time plot) and the
    roughness, about 40 s of CPU per microphone (MoSQITo: some 6 s and 13 s per signal second)."""
    sample_rate: float = param(48000.0, "Hz", choices=SAMPLE_RATES, doc="WAV and synthesis sample rate")
    air_temperature: float = param(20.0, "°C", ge=-20.0, le=50.0, doc="air temperature (ISO 9613-1 range)")
    humidity: float = param(70.0, "%", ge=10.0, le=100.0, doc="relative humidity (ISO 9613-1 range)")
    tyre_model: str = param("cnossos", choices=TYRE_MODELS, doc="rolling noise: CNOSSOS-EU or texture-driven")
    texture: str = param("dac11", choices=TEXTURES, doc="road texture spectrum for the texture-driven model")
    seed: float = param(1, integer=True, ge=0, le=2 ** 31 - 1, doc="seed of the synthesised band noise")
    sound_quality: float = param(1, integer=True, ge=0, le=2,
                                 doc="0: none; 1: loudness (stationary), sharpness, tonality, fluctuation strength, "
                                     "speech intelligibility (interior); 2: also time-varying loudness, roughness")

    metrics_from_recording = False   # the metrics need the synthesised sound, made once in the run

    def _env(self):
        return Environment(self.air_temperature, self.humidity)

    def _sources(self, rec, spec, engine_on=True):
        return vehicle_sources(rec, spec, tyre_model=self.tyre_model, texture=texture_levels(self.texture),
                               temperature_c=self.air_temperature, engine_on=engine_on)

    def _sq(self, p, fs, prefix: str) -> dict:
        """Sound-quality metrics of the SQ_WINDOW seconds around the loudest instant (none under 1 s)."""
        if not self.sound_quality:
            return {}
        x, i0 = loudest_window(p, fs)
        if len(x) < int(1.0 * fs):
            return {}
        m = {f"{prefix}_loudness": quality.loudness(x, fs)[0], f"{prefix}_sharpness": quality.sharpness(x, fs),
             f"{prefix}_fluctuation_strength": quality.fluctuation_strength(x, fs)}
        pr, f_pr = quality.prominence_ratio(x, fs)
        if np.isfinite(pr):
            m.update({f"{prefix}_prominence_ratio": pr, f"{prefix}_prominent_tone_frequency": f_pr})
        if prefix == "interior":
            m[f"{prefix}_speech_intelligibility_index"] = quality.speech_intelligibility_in_noise(x, fs)
        if self.sound_quality >= 2:
            t, nt, _, _ = quality.loudness_time_varying(x, fs)
            self._outputs.setdefault("loudness", {})[prefix] = (t + i0 / fs, nt)
            m.update({f"{prefix}_loudness_N5": float(np.percentile(nt, 95)), f"{prefix}_loudness_max": float(nt.max()),
                      f"{prefix}_roughness": quality.roughness(x, fs)})
        return m

    @staticmethod
    def _sq_units(prefix: str) -> dict:
        units = {f"{prefix}_loudness": "sone", f"{prefix}_loudness_N5": "sone", f"{prefix}_loudness_max": "sone",
                 f"{prefix}_sharpness": "acum", f"{prefix}_roughness": "asper",
                 f"{prefix}_fluctuation_strength": "vacil", f"{prefix}_prominence_ratio": "dB",
                 f"{prefix}_prominent_tone_frequency": "Hz"}
        if prefix == "interior":
            units[f"{prefix}_speech_intelligibility_index"] = "-"
        return units

    def write_outputs(self, out_dir, result, sim):
        """WAV files (the pascals at full scale in each file) and plots of the run."""
        out = getattr(self, "_outputs", None)
        if not out or result.error:
            return
        out_dir = Path(out_dir)
        fs = self.sample_rate
        for name, p in out.get("wav", {}).items():
            levels.write_wav(out_dir / f"{name}.wav", p, fs)
        for name, p in out.get("wav", {}).items():
            plots.spectrogram(out_dir / f"spectrogram_{name}.png", p, fs, f"{self.name}: {name}")
        for name, (t, la) in out.get("level", {}).items():
            plots.level_vs_time(out_dir / f"level_{name}.png", t, la, "L_AF", f"{self.name}: {name}")
        for name, (t, n) in out.get("loudness", {}).items():
            plots.loudness_vs_time(out_dir / f"loudness_{name}.png", t, n, f"{self.name}: {name}")
        if "campbell" in out:
            p, t, rpm = out["campbell"]
            plots.campbell(out_dir / "campbell.png", p, fs, t, rpm, title=f"{self.name}: interior, orders")
        if "bands_vs_speed" in out:
            plots.bands_vs_speed(out_dir / "third_octaves_vs_speed.png", *out["bands_vs_speed"], title=self.name)
        if "r117" in out:
            plots.r117_regression(out_dir / "r117_regression.png", *out["r117"], title=self.name)

    # --------------------------------------------------------------- a straight run past the microphones
    def _straight(self, sim, speed, x0, duration, throttle=None, progress=None, hold_speed=True):
        sim.reset(speed=speed, x=x0)
        driver = SpeedController(speed)

        def control(s, dt):
            if throttle is not None:
                s.set_controls(throttle=throttle, brake=0.0, road_wheel=0.0)
            elif hold_speed:
                th, br = driver(s.forward_speed(), dt)
                s.set_controls(throttle=th, brake=br, road_wheel=0.0)
            else:
                s.set_controls(throttle=0.0, brake=0.0, road_wheel=0.0)
        self.drive(sim, duration, control, progress)
        return sim.recording()

    def _passby(self, rec, spec, engine_on=True, sides=("left", "right"), interior=False, seed_offset=0):
        """L_AF(t) and pressure at the pass-by microphones (and the driver's ear)."""
        fs = self.sample_rate
        src = self._sources(rec, spec, engine_on)
        t0, dur = float(rec.time[0]), float(rec.time[-1] - rec.time[0])
        res = {}
        for side in sides:
            y = MIC_DISTANCE if side == "left" else -MIC_DISTANCE
            p = microphone_pressure(src, [0.0, y, MIC_HEIGHT], fs, t0, dur, self._env(), seed=int(self.seed) + seed_offset)
            res[side] = (p, levels.level_history(p, fs, "A", "F"))
        if interior:
            p = interior_pressure(src, acoustics_for(spec).insertion_loss, fs, t0, dur, seed=int(self.seed) + 17)
            res["interior"] = (p, levels.level_history(p, fs, "A", "F"))
        return res, t0 + np.arange(int(round(dur * fs))) / fs


def _speed_at_line(rec) -> float:
    """Speed [km/h] when the CG crosses x = 0 (the microphone line)."""
    x, v = rec["x"], rec["vx"]
    if not (x[0] < 0 < x[-1]):
        raise ValueError("the run did not cross the microphone line x = 0")
    return float(np.interp(0.0, x, v) * 3.6)


@dataclass
class PassBy(_Noise):
    """ISO 11819-1 controlled pass-by (CPB): the vehicle at constant ``speed`` (in gear, speed controlled)
    passes microphones 7.5 m left and right of its lane centre, 1.2 m high; L_Amax (time weighting F)
    at each, with the sound quality of the louder side and at the driver's ear. A default run (80 km/h, 80 m)
    takes about 6 s of CPU beyond the simulator's start-up."""

    name = "pass-by"
    summary = "ISO 11819-1 controlled pass-by: L_Amax at 7.5 m, sound quality, WAV files"
    speed: float = param(80 / 3.6, "m/s", ge=30 / 3.6, le=130 / 3.6, doc="pass-by speed (CPB: 50-130 km/h)")
    half_length: float = param(40.0, "m", ge=10.0, le=200.0, doc="run length before and after the microphones")
    metric_units = {"L_Amax_left": "dB(A)", "L_Amax_right": "dB(A)", "L_Amax": "dB(A)", "speed_at_line": "km/h",
                    "interior_L_Aeq": "dB(A)", **_Noise._sq_units("exterior"), **_Noise._sq_units("interior")}

    def procedure(self, sim, progress=None):
        self._straight(sim, self.speed, -self.half_length, 2 * self.half_length / self.speed, progress=progress)

    def metrics(self, rec, spec, tire=None):
        self._outputs = {"wav": {}, "level": {}}
        res, t = self._passby(rec, spec, interior=True)
        fs = self.sample_rate
        m = {"speed_at_line": _speed_at_line(rec)}
        for side in ("left", "right"):
            p, la = res[side]
            m[f"L_Amax_{side}"] = float(la.max())
            self._outputs["wav"][f"exterior_{side}"] = p
            self._outputs["level"][f"exterior_{side}"] = (t, la)
        m["L_Amax"] = max(m["L_Amax_left"], m["L_Amax_right"])
        loud = "left" if m["L_Amax_left"] >= m["L_Amax_right"] else "right"
        p_int = res["interior"][0]
        self._outputs["wav"]["interior"] = p_int
        m["interior_L_Aeq"] = levels.leq(p_int, fs, "A")
        m.update(self._sq(res[loud][0], fs, "exterior"))
        m.update(self._sq(p_int, fs, "interior"))
        return m


@dataclass
class CoastBy(_Noise):
    """UN ECE R117 Annex 3 tyre rolling-sound coast-by: ``runs`` coasting runs (engine off, throttle 0)
    at speeds spread over the class's range (70-90 km/h for C1 and C2, 60-80 km/h for C3; half below, half
    above the reference speed 80 or 70 km/h) past microphones 7.5 m either side, 1.2 m high; L_Amax per run
    and side, the regression to the reference speed, the correction to a test-surface temperature of 20 °C
    for the tyre class, the final (-1 dB(A), rounded down) level and pass/fail against the stage-2 limit
    (``acoustics.procedures``). Eight runs take about 8 times a pass-by's time."""

    name = "coast-by"
    summary = "UN ECE R117 tyre coast-by: L_R at 80 km/h (C3: 70), temperature corrected, pass/fail by tyre class"
    runs: float = param(8, integer=True, ge=8, le=16, doc="number of runs (at least 4 below and 4 above v_ref)")
    tyre_class: str = param("C1", choices=procedures.TYRE_CLASSES, doc="tyre class (R117 §2)")
    category_of_use: str = param("normal", choices=procedures.CATEGORIES_OF_USE,
                                 doc="R117 category of use (severe_snow: snow tyre for severe snow conditions)")
    extra_load: float = param(0, integer=True, ge=0, le=1, doc="1: extra-load or reinforced C1 tyre (+1 dB(A))")
    traction: float = param(0, integer=True, ge=0, le=1, doc="1: C2/C3 traction tyre (R117 §6.1.2-6.1.3)")
    surface_temperature: float = param(20.0, "°C", ge=5.0, le=50.0,
                                       doc="test surface temperature (R117 Annex 3 §2.2 range, §4.3 correction)")
    section_width: float = param(0.0, "m", ge=0.0, le=0.5, doc="nominal section width (0: the vehicle's tyre)")
    half_length: float = param(20.0, "m", ge=10.0, le=50.0, doc="coasting distance before and after the line")
    metric_units = {"L_R": "dB(A)", "slope": "dB(A)/decade", "L_R_temperature_corrected": "dB(A)",
                    "L_R_final": "dB(A)", "limit": "dB(A)", "pass": "1", "runs": "-", "reference_speed": "km/h",
                    **_Noise._sq_units("exterior")}
    run_units = {"run": "-", "side": "-", "speed_at_line": "km/h", "L_Amax": "dB(A)"}

    def check(self):
        lo, hi = procedures.R117_AIR_TEMPERATURE
        if not lo <= self.air_temperature <= hi:
            raise ValueError(f"scenario {self.name}: air_temperature = {self.air_temperature:g} °C: allowed is "
                             f"{lo:g}-{hi:g} °C (R117 Annex 3 §2.2)")

    def procedure(self, sim, progress=None):
        n = int(self.runs)
        v_lo, v_hi = procedures.R117_SPEED_RANGE[self.tyre_class]
        v_ref = procedures.R117_V_REF[self.tyre_class]
        lo = np.linspace(v_lo + 1.0, v_ref - 1.0, n // 2)
        hi = np.linspace(v_ref + 1.0, v_hi - 1.0, n - n // 2)
        self._outputs, self._table = {"wav": {}, "level": {}}, []
        best = None
        for k, v_kmh in enumerate(np.concatenate([lo, hi])):
            v0 = v_kmh / 3.6 + 0.3   # coasting loses about 0.3 m/s over the run-in
            rec = self._straight(sim, v0, -self.half_length, 2 * self.half_length / v0, progress=progress,
                                 hold_speed=False)
            res, t = self._passby(rec, sim.spec, engine_on=False, seed_offset=k)
            v_line = _speed_at_line(rec)
            for side in ("left", "right"):
                self._table.append({"run": k + 1, "side": side, "speed_at_line": v_line,
                                    "L_Amax": float(res[side][1].max())})
            if best is None or abs(v_line - v_ref) < best[0]:
                best = (abs(v_line - v_ref), res, t)
        _, res, t = best
        for side in ("left", "right"):
            self._outputs["wav"][f"exterior_{side}"] = res[side][0]
            self._outputs["level"][f"exterior_{side}"] = (t, res[side][1])

    def run_table(self) -> list[dict]:
        """L_Amax per run and side against the speed at the microphone line."""
        return getattr(self, "_table", [])

    def metrics(self, rec, spec, tire=None):
        v, lv = (np.array([r[k] for r in self._table]) for k in ("speed_at_line", "L_Amax"))
        r = procedures.r117_normalise(v, lv, self.surface_temperature, self.tyre_class)
        width = self.section_width or float(getattr(spec.tire, "width", 0.205))
        limit = procedures.r117_limit(self.tyre_class, width * 1000.0, self.category_of_use, bool(self.extra_load),
                                      bool(self.traction))
        v_ref = procedures.R117_V_REF[self.tyre_class]
        self._outputs["r117"] = (v, lv, r, v_ref, procedures.R117_SPEED_RANGE[self.tyre_class])
        m = dict(r, limit=limit, runs=float(len(v) // 2), reference_speed=v_ref)
        m["pass"] = float(r["L_R_final"] <= limit)
        m.update(self._sq(self._outputs["wav"]["exterior_left"], self.sample_rate, "exterior"))
        return m


@dataclass
class CPX(_Noise):
    """ISO 11819-2 close-proximity method: microphones 0.2 m outboard of the rear-left tyre's sidewall,
    0.1 m high, 0.2 m ahead of and behind the contact centre, moving with the tyre at ``speed`` (50 or
    80 km/h reference speeds); L_CPX is the energetic mean of the two microphones' L_Aeq over the run.
    A default run (4 s) takes a few seconds of CPU beyond the simulator's start-up."""

    name = "cpx"
    summary = "ISO 11819-2 close-proximity tyre/road noise: L_CPX at the reference speed"
    speed: float = param(80 / 3.6, "m/s", ge=30 / 3.6, le=110 / 3.6, doc="test speed (reference 50 or 80 km/h)")
    duration: float = param(4.0, "s", ge=1.0, le=30.0, doc="measured run time")
    metric_units = {"L_CPX": "dB(A)", "L_front": "dB(A)", "L_rear": "dB(A)", "speed_mean": "km/h",
                    **_Noise._sq_units("cpx")}

    def procedure(self, sim, progress=None):
        self._straight(sim, self.speed, 0.0, self.duration, progress=progress)

    def metrics(self, rec, spec, tire=None):
        corner = "rl" if "rl" in rec.meta["corners"] else rec.meta["corners"][0]
        tyre = next(s for s in self._sources(rec, spec, engine_on=False) if s.name == f"tyre_{corner}")
        # microphones move with the tyre: the source is fixed in the tyre's frame
        still = Source(tyre.name, "tyre", tyre.time, np.tile([0.0, 0.0, 0.05], (tyre.time.size, 1)),
                       tyre.band_level, tyre.tones)
        half_w = 0.5 * float(getattr(spec.tire, "width", 0.2))
        fs = self.sample_rate
        t0, dur = float(rec.time[0]), float(rec.time[-1] - rec.time[0])
        out = {}
        for name, dx in (("front", 0.2), ("rear", -0.2)):
            p = microphone_pressure([still], [dx, half_w + 0.2, 0.1], fs, t0, dur, self._env(), seed=int(self.seed))
            out[name] = p
        skip = int(CPX_SKIP * fs)
        lf, lr = (levels.leq(out[k][skip:], fs, "A") for k in ("front", "rear"))
        self._outputs = {"wav": {"cpx_front": out["front"], "cpx_rear": out["rear"]}}
        m = {"L_front": lf, "L_rear": lr, "L_CPX": float(10 * np.log10(0.5 * (10 ** (lf / 10) + 10 ** (lr / 10)))),
             "speed_mean": float(np.mean(rec["vx"]) * 3.6)}
        m.update(self._sq(out["front"][skip:], fs, "cpx"))
        return m


@dataclass
class AccelerationPassBy(_Noise):
    """ISO 362-1 acceleration pass-by, simplified to one gear: approach at ``speed`` (50 km/h), full
    throttle from line AA' (x = -10 m) to BB' (x = +10 m, plus the vehicle length), then the same pass
    at constant speed; L_wot and L_crs (L_Amax, the louder side), the test acceleration, the power-to-mass
    ratio from the torque curve and mass, and L_urban = L_wot - k_P (L_wot - L_crs). A default run (two
    passes) takes about 10 s of CPU."""

    name = "acceleration-pass-by"
    summary = "ISO 362-1 acceleration pass-by (simplified): L_wot, L_crs, L_urban with the powertrain source"
    speed: float = param(50 / 3.6, "m/s", ge=30 / 3.6, le=70 / 3.6, doc="approach speed at AA'")
    metric_units = {"L_wot": "dB(A)", "L_crs": "dB(A)", "L_urban": "dB(A)", "a_wot_test": "m/s^2",
                    "a_urban": "m/s^2", "k_P": "-", "PMR": "kW/t", **_Noise._sq_units("exterior")}

    def procedure(self, sim, progress=None):
        x0 = -30.0
        length = float(sim.spec.chassis.length)
        out = {}
        self._outputs = {"wav": {}, "level": {}}
        for kind in ("crs", "wot"):
            sim.reset(speed=self.speed, x=x0)
            driver = SpeedController(self.speed)

            def control(s, dt, kind=kind):
                if kind == "wot" and s.data.qpos[0] >= -10.0:
                    s.set_controls(throttle=1.0, brake=0.0, road_wheel=0.0)
                else:
                    th, br = driver(s.forward_speed(), dt)
                    s.set_controls(throttle=th, brake=br, road_wheel=0.0)
            self.drive(sim, (40.0 + length) / self.speed, control, progress)
            rec = sim.recording()
            res, t = self._passby(rec, sim.spec, seed_offset=0 if kind == "crs" else 1)
            side = max(("left", "right"), key=lambda s_: res[s_][1].max())
            x, v = rec["x"], rec["vx"]
            out[kind] = (float(res[side][1].max()), float(np.interp(-10.0, x, v)), float(np.interp(10.0 + length, x, v)))
            self._outputs["wav"][f"exterior_{kind}"] = res[side][0]
            self._outputs["level"][f"exterior_{kind}"] = (t, res[side][1])
            if kind == "wot":
                self._outputs["campbell"] = (res[side][0], rec.time, engine_rpm(rec))
        self._runs = out
        self._length = length

    def metrics(self, rec, spec, tire=None):
        (l_crs, _, _), (l_wot, v_aa, v_bb) = self._runs["crs"], self._runs["wot"]
        a = (v_bb ** 2 - v_aa ** 2) / (2 * (20.0 + self._length))
        src = spec.driveline.motor or spec.driveline.engine
        p_max = max(w * tq for w, tq in src.torque_curve) / 1000.0
        pmr = p_max / (spec.total_mass / 1000.0)
        r = procedures.iso362_urban(l_wot, l_crs, a, pmr)
        m = {"L_wot": l_wot, "L_crs": l_crs, "a_wot_test": a, "PMR": pmr, **r}
        m.update(self._sq(self._outputs["wav"]["exterior_wot"], self.sample_rate, "exterior"))
        return m


INTERIOR_SKIP = 1.0      # [s] of the interior signal left out at the start (synthesis and S-weighting onset)


def interior_level_vs_speed(p, fs: float, time, speed):
    """The coast-down's interior sound: time [s] of each sample of p [Pa] (from the recording's
    start), the vehicle speed vx [m/s] then (from the recording's time [s] and speed) and L_AS
    [dB(A)] (A-weighted, time weighting S)."""
    t = time[0] + np.arange(p.size) / fs
    return t, np.interp(t, time, speed), levels.level_history(p, fs, "A", "S")


def level_at_speed(vt, v: float, fs: float) -> int:
    """The sample (after INTERIOR_SKIP) whose speed is nearest v [m/s]."""
    skip = int(INTERIOR_SKIP * fs)
    return int(np.argmin(np.abs(vt[skip:] - v))) + skip


def level_slope(vt, la, fs: float) -> tuple[float, float]:
    """The least-squares line L_AS = a lg(v) + b over the coast-down (after INTERIOR_SKIP, ten
    samples a second): (a [dB(A)/decade], b [dB(A)] at v = 1 m/s)."""
    sel = slice(int(INTERIOR_SKIP * fs), None, int(fs // 10))
    a, b = np.polyfit(np.log10(vt[sel]), la[sel], 1)
    return float(a), float(b)


@dataclass
class InteriorNoise(_Noise):
    """Interior airborne noise at the driver's ear on a coast-down from ``speed`` to ``end_speed``
    (throttle 0, in gear): L_A vs speed, one-third-octave levels vs speed, orders (Campbell diagram),
    loudness and the other sound-quality metrics around ``reference_speed``. A default run (100 to 60 km/h)
    takes about 10 s of CPU."""

    name = "interior-noise"
    summary = "interior noise vs speed on a coast-down: L_A(v), one-third octaves vs speed, sound quality"
    speed: float = param(100 / 3.6, "m/s", ge=30 / 3.6, le=130 / 3.6, doc="start speed")
    end_speed: float = param(60 / 3.6, "m/s", ge=20 / 3.6, le=120 / 3.6, doc="the coast-down ends here")
    reference_speed: float = param(80 / 3.6, "m/s", ge=20 / 3.6, le=130 / 3.6, doc="speed of the SQ metrics")
    max_time: float = param(60.0, "s", gt=0.0, le=300.0, doc="longest coast-down")
    metric_units = {"L_A_at_start": "dB(A)", "L_A_at_reference": "dB(A)", "L_A_at_end": "dB(A)",
                    "L_A_slope": "dB(A)/decade", **_Noise._sq_units("interior")}

    def check(self):
        if not self.end_speed < self.reference_speed < self.speed:
            raise ValueError(f"scenario {self.name}: end_speed < reference_speed < speed is required "
                             f"(got {self.end_speed:g}, {self.reference_speed:g}, {self.speed:g} m/s)")

    def procedure(self, sim, progress=None):
        from .base import EndOfTest
        sim.reset(speed=self.speed)

        def control(s, dt):
            s.set_controls(throttle=0.0, brake=0.0, road_wheel=0.0)
            if s.forward_speed() <= self.end_speed:
                raise EndOfTest("end speed reached")
        try:
            self.drive(sim, self.max_time, control, progress)
        except EndOfTest as e:
            if "end speed" not in str(e):
                raise

    def metrics(self, rec, spec, tire=None):
        fs = self.sample_rate
        v = rec["vx"]
        if v[-1] > self.reference_speed:
            raise ValueError("the coast-down did not reach the reference speed (raise max_time)")
        src = self._sources(rec, spec)
        t0, dur = float(rec.time[0]), float(rec.time[-1] - rec.time[0])
        p = interior_pressure(src, acoustics_for(spec).insertion_loss, fs, t0, dur, seed=int(self.seed))
        t, vt, la = interior_level_vs_speed(p, fs, rec.time, v)
        skip = int(INTERIOR_SKIP * fs)

        def la_at(vv):
            return float(la[level_at_speed(vt, vv, fs)])
        # one-third octaves in 1 s blocks vs speed
        blk = int(fs)
        rows, vs = [], []
        for i in range(skip, p.size - blk, blk):
            _, lv = levels.third_octave_levels(p[i:i + blk], fs, 50.0, 10000.0)
            rows.append(lv)
            vs.append(vt[i + blk // 2] * 3.6)
        nominal, _ = levels.third_octave_levels(p[:blk], fs, 50.0, 10000.0)
        slope = level_slope(vt, la, fs)[0]
        self._outputs = {"wav": {"interior": p}, "level": {"interior": (t, la)},
                         "bands_vs_speed": (np.array(vs), nominal, np.array(rows)),
                         "campbell": (p, rec.time, engine_rpm(rec))}
        m = {"L_A_at_start": la_at(vt[skip]), "L_A_at_reference": la_at(self.reference_speed),
             "L_A_at_end": la_at(vt[-1]), "L_A_slope": slope}
        i = int(np.argmin(np.abs(vt - self.reference_speed)))
        n = int(SQ_WINDOW * fs)
        seg = p[max(0, i - n // 2): max(0, i - n // 2) + n]
        m.update(self._sq(seg, fs, "interior") if self.sound_quality else {})
        return m


__all__ = ["PassBy", "CoastBy", "CPX", "AccelerationPassBy", "InteriorNoise"]
