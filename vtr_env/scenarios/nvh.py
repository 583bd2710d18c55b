"""Structure-borne NVH procedures on a vehicle with a flexible body (``[body_modes]``, vtr_env.nvh).

* ``impact-harshness``: a cleat across both tracks at 20-60 km/h (``speed``): peak and r.m.s.
  spindle forces, seat (ISO 2631-1 Wk), steering-wheel (ISO 5349-1 Wh) and floor accelerations.
* ``shake``: an ISO 8608 rough road at constant speed: body bending and torsion, seat,
  steering-wheel and floor vibration (run a sweep over ``speed`` for the curves against speed).
* ``road-noise``: structure-borne interior noise at the driver's ear from the spindle forces on
  a textured road (ISO 8608 profile carried to 2 cm wavelengths), 20-500 Hz, at 4 kHz.
* ``powertrain``: a full-throttle run-up or idle; the engine's torque fluctuation at its firing
  order reacts on the body at two engine mounts (vtr_env.nvh.powertrain), and the receivers'
  responses are synthesised through the body FRFs: order cuts against engine speed, idle shake.

The tire: ``tire`` chooses what carries the road to the spindles. ``enveloping``: the point-mass
wheel on its radial spring with the tandem-cam contact (Schmeitz), which filters the road over
the contact length, so the spindle forces follow road inputs up to about speed / contact length
(50-100 Hz at 40 km/h) but carry no belt modes. ``rigid-ring``: the same contact under the
rigid-ring tire of the vehicle's .tir file (vtr_env.tire.ring; needs its [STRUCTURAL] section,
e.g. ``--tire PacejkaBook_Defaults.tir``), which adds the belt's in-plane and out-of-plane modes
(60-100 Hz) to the spindle forces, valid to about 150 Hz. ``point``: the single road point under
the wheel centre (no enveloping). No tire here carries the belt's flexible modes or the cavity
tone (vtr_env.tire.modal and vtr_env.tire.cavity give them as frequencies and transfer functions):
structure-borne results above about 150 Hz are a lower bound.

The physics step is ``timestep`` (0.5 ms, 0.25 ms for road noise): the body modes' explicit
stiffness loses about (w dt)^2 / 24 of their frequency (under 1 % below 140 Hz at 0.5 ms).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..analysis import comfort, spectra
from ..nvh.modal import MOUNTS, mode_joint, vehicle_modal_model
from ..nvh.powertrain import crank_angle, engine_torque, firing_order, powertrain_receivers
from ..nvh.receivers import RECEIVER_UNITS, RECEIVER_WEIGHTING, receiver_signals
from ..road import Cleat, Surface, iso8608_profile
from .base import Scenario, param
from .ride import _ConstantSpeed

TIRES = ("enveloping", "rigid-ring", "point")
P_REF = 20e-6                              # [Pa] reference sound pressure


def body_of(sim_or_spec):
    """The vehicle's body modes, or a one-line error naming the vehicle."""
    spec = getattr(sim_or_spec, "spec", sim_or_spec)
    if spec.body_modes is None:
        raise ValueError(f"vehicle {spec.name} has no [body_modes] (a flexible body; the shipped van has one): "
                         "NVH procedures need it")
    return spec.body_modes


class _NVHDrive(_ConstantSpeed):
    """A constant-speed drive on a flexible-bodied vehicle at the procedure's own time step."""

    def spec_changes(self):
        if self.tire == "rigid-ring":
            return {"tire.contact.method": "enveloping", "tire.dynamics": "rigid-ring"}
        return {"tire.contact.method": self.tire}

    def procedure(self, sim, progress=None):
        body_of(sim)
        sim.model.opt.timestep = self.timestep
        super().procedure(sim, progress)

    def receivers(self, rec, spec) -> tuple[dict[str, np.ndarray], float]:
        body = body_of(spec)
        fs = 1.0 / rec.meta["timestep"]
        return receiver_signals(rec, vehicle_modal_model(spec), body), fs

    @staticmethod
    def vibration_metrics(sig: dict, fs: float, sel) -> dict:
        """Peak, r.m.s. and weighted r.m.s. of each vibration receiver over the samples ``sel``."""
        out = {}
        for name, w in RECEIVER_WEIGHTING.items():
            if name not in sig:
                continue
            a = sig[name] - sig[name][sel].mean()
            aw = comfort.apply_weighting(a, fs, w, method="fft")
            out[f"{name}_peak"] = float(np.abs(a[sel]).max())
            out[f"{name}_rms"] = float(spectra.rms(a[sel]))
            out[f"{name}_weighted_rms"] = float(spectra.rms(aw[sel]))
        return out


_VIBRATION_UNITS = {f"{n}_{k}": "m/s^2" for n in RECEIVER_WEIGHTING for k in ("peak", "rms", "weighted_rms")}


@dataclass
class ImpactHarshness(_NVHDrive):
    """A cleat (``height`` x ``length``, across both tracks at x = 10 m) crossed at ``speed``:
    peak and r.m.s. dynamic spindle forces (the tire's road forces Fz, Fx; front and rear, the
    larger wheel) from 0.1 s before the front wheels reach the cleat to ``after`` s after the
    rear wheels leave it; peak,
    r.m.s. and weighted r.m.s. of the seat-surface (Wk), steering-wheel (Wh) and floor (Wk)
    accelerations over the same window. ``vtr nvh`` gives their spectra."""

    name = "impact-harshness"
    summary = "cleat at 20-60 km/h: spindle forces, seat (Wk), steering-wheel (Wh) and floor accelerations"
    metric_units = {**{f"spindle_{q}_{s}_{a}": "N" for q in ("fz", "fx") for s in ("peak", "rms")
                       for a in ("front", "rear")}, **_VIBRATION_UNITS}
    speed: float = param(40 / 3.6, "m/s", gt=1.0, le=40.0, doc="constant speed (20-60 km/h is the procedure's range)")
    height: float = param(0.02, "m", gt=0.0, le=0.1, doc="cleat height")
    length: float = param(0.02, "m", gt=0.0, le=0.5, doc="cleat length along the road")
    after: float = param(1.0, "s", gt=0.1, le=5.0, doc="time analysed after the rear wheels leave the cleat")
    tire: str = param("enveloping", choices=TIRES, doc="road-to-spindle model (module docstring)")
    timestep: float = param(5e-4, "s", ge=1e-4, le=1e-3, doc="physics time step")

    x_cleat = 10.0

    def make_road(self):
        return Surface(Cleat(self.x_cleat, self.height, self.length, y="full"))

    def _window(self, spec):
        a = spec.chassis.cg_to_front_axle
        t0 = (self.x_cleat - a) / self.speed - 0.1
        t1 = (self.x_cleat + self.length + spec.cg_to_rear_axle) / self.speed + self.after
        return t0, t1

    @property
    def duration(self):
        return self.x_cleat / self.speed + 3.0 + self.after

    def metrics(self, rec, spec, tire=None):
        t0, t1 = self._window(spec)
        if rec.time[-1] < t1:
            raise ValueError(f"the run ends at {rec.time[-1]:.2f} s, before the analysis window ends ({t1:.2f} s)")
        sel = (rec.time >= t0) & (rec.time <= t1)
        before = rec.time < max(t0, 0.2)
        out = {}
        for q, ch in (("fz", "Fz"), ("fx", "Fx")):
            for axle in ("front", "rear"):
                worst_peak = worst_rms = 0.0
                for c in (("fl", "fr") if axle == "front" else ("rl", "rr")):
                    x = rec[f"{ch}_{c}"]
                    d = x - x[before].mean()
                    worst_peak = max(worst_peak, float(np.abs(d[sel]).max()))
                    worst_rms = max(worst_rms, float(spectra.rms(d[sel])))
                out[f"spindle_{q}_peak_{axle}"] = worst_peak
                out[f"spindle_{q}_rms_{axle}"] = worst_rms
        sig, fs = self.receivers(rec, spec)
        out.update(self.vibration_metrics(sig, fs, sel))
        return out


class _RoughRoad(_NVHDrive):
    """``length`` [m] of an ISO 8608 road of class ``road_class`` (random ``seed``) at constant
    speed, generated at ``road_spacing`` [m] up to ``road_n_max`` [cycles/m]."""

    road_spacing, road_n_max = 0.02, 10.0      # [m], [cycles/m]

    def make_road(self):
        return iso8608_profile(self.road_class, self.length + 60.0, self.road_spacing, seed=int(self.seed),
                               start=-20.0, n_range=(0.011, self.road_n_max))

    def road_area(self):
        return (-20.0, self.length + 40.0, -4.0, 4.0)

    @property
    def duration(self):
        return self.length / self.speed


@dataclass
class Shake(_RoughRoad):
    """Constant ``speed`` over an ISO 8608 class ``road_class`` road (``length`` m from ``seed``):
    body torsion (r.m.s. warp of the four attachments, (u_fl - u_fr - u_rl + u_rr) / 2) and
    bending (r.m.s. of the floor point's elastic deflection less the attachments' mean), and the
    seat (Wk), steering-wheel (Wh) and floor (Wk) vibration after the first second."""

    name = "shake"
    summary = "rough road at speed: body bending and torsion, seat, steering-wheel and floor vibration"
    metric_units = {"torsion_rms": "m", "bending_rms": "m", **_VIBRATION_UNITS}
    speed: float = param(80 / 3.6, "m/s", gt=1.0, le=60.0, doc="constant speed")
    road_class: str = param("C", choices=tuple("ABCDEFGH"), doc="ISO 8608 road class")
    seed: float = param(1, integer=True, ge=0, doc="random seed of the road")
    length: float = param(300.0, "m", gt=20.0, le=5000.0, doc="road length driven")
    tire: str = param("enveloping", choices=TIRES, doc="road-to-spindle model (module docstring)")
    timestep: float = param(5e-4, "s", ge=1e-4, le=1e-3, doc="physics time step")


    def metrics(self, rec, spec, tire=None):
        sel = rec.time > 1.0
        if sel.sum() < 100:
            raise ValueError("the run is shorter than 1.1 s: nothing to analyse after the first second")
        body = vehicle_modal_model(spec)
        q = np.array([rec[f"q.{mode_joint(r)}"] for r in range(body.n_modes)])
        u = dict(zip(MOUNTS, body.shape_matrix(MOUNTS) @ q))
        warp = 0.5 * (u["fl"] - u["fr"] - u["rl"] + u["rr"])
        out = {"torsion_rms": float(spectra.rms(warp[sel] - warp[sel].mean()))}
        if "floor" in body.shapes:
            sag = body.shapes["floor"] @ q - 0.25 * sum(u.values())
            out["bending_rms"] = float(spectra.rms(sag[sel] - sag[sel].mean()))
        sig, fs = self.receivers(rec, spec)
        out.update(self.vibration_metrics(sig, fs, sel))
        return out


def _a_weighted(p, fs):
    """A-weighted pressure (IEC 61672-1 A weighting applied in the frequency domain)."""
    from ..nvh.receivers import apply_transfer
    return apply_transfer(p, fs, lambda f: spectra.a_weighting(np.maximum(f, 1e-3), gain=True), pad=0.1)


@dataclass
class RoadNoise(_RoughRoad):
    """Structure-borne road noise: constant ``speed`` on a textured road (ISO 8608 class
    ``road_class`` generated at 1 cm spacing up to 50 cycles/m), sound pressure at the driver's
    ear from the body modes (``ear`` in [body_modes]; the cabin air's compliance, valid below
    the first cavity mode) and floor vibration, in ``f_low``-``f_high`` [Hz]: level [dB re
    20 uPa], A-weighted level [dB(A)], floor r.m.s. [m/s^2]. The tire's cavity tone and the
    airborne path are not modelled yet (see the module docstring)."""

    name = "road-noise"
    summary = "structure-borne interior noise at the driver's ear on a textured road, 20-500 Hz"
    metric_units = {"ear_level": "dB re 20 uPa", "ear_level_a": "dB(A)", "floor_band_rms": "m/s^2"}
    road_spacing, road_n_max = 0.01, 50.0      # [m], [cycles/m]: texture to 2 cm wavelengths
    speed: float = param(60 / 3.6, "m/s", gt=1.0, le=60.0, doc="constant speed")
    road_class: str = param("B", choices=tuple("ABCDEFGH"), doc="ISO 8608 road class")
    seed: float = param(1, integer=True, ge=0, doc="random seed of the road")
    length: float = param(100.0, "m", gt=20.0, le=2000.0, doc="road length driven")
    f_low: float = param(20.0, "Hz", gt=0.0, doc="lower band edge")
    f_high: float = param(500.0, "Hz", gt=0.0, doc="upper band edge")
    tire: str = param("enveloping", choices=TIRES, doc="road-to-spindle model (module docstring)")
    timestep: float = param(2.5e-4, "s", ge=1e-4, le=1e-3, doc="physics time step")

    def check(self):
        if not self.f_high > self.f_low:
            raise ValueError(f"scenario road-noise: f_high = {self.f_high} Hz must be above f_low = {self.f_low} Hz")
        if self.f_high > 0.4 / self.timestep:
            raise ValueError(f"scenario road-noise: f_high = {self.f_high} Hz needs timestep <= {0.4 / self.f_high:.3g} s "
                             f"(is {self.timestep} s)")


    def metrics(self, rec, spec, tire=None):
        sel = rec.time > 1.0
        if sel.sum() < 1000:
            raise ValueError("the run is too short: nothing to analyse after the first second")
        sig, fs = self.receivers(rec, spec)
        out = {}
        if "ear" in sig:
            p = sig["ear"]
            band = spectra.band_energy(p[sel], fs, {"band": (self.f_low, self.f_high)}, segment_duration=0.5)["band"]
            out["ear_level"] = float(10 * np.log10(max(band, 1e-30) / P_REF ** 2))
            pa = _a_weighted(p, fs)
            band_a = spectra.band_energy(pa[sel], fs, {"band": (self.f_low, self.f_high)}, segment_duration=0.5)["band"]
            out["ear_level_a"] = float(10 * np.log10(max(band_a, 1e-30) / P_REF ** 2))
        if "floor" in sig:
            e = spectra.band_energy(sig["floor"][sel], fs, {"band": (self.f_low, self.f_high)}, segment_duration=0.5)
            out["floor_band_rms"] = float(np.sqrt(e["band"]))
        return out


POWERTRAIN_RECEIVERS = ("floor", "seat", "steering_wheel", "ear")


@dataclass
class Powertrain(Scenario):
    """The engine's firing-order torque on the body (vtr_env.nvh.powertrain; the spec's
    ``[body_modes.engine]``). ``mode`` "run-up": full throttle from ``start_speed`` until
    ``end_speed`` (or ``max_time``), shifting as the gearbox does; the firing order's amplitude
    at floor, seat, steering wheel [m/s^2] and ear [Pa] along the engine speed (an order cut by
    complex demodulation along the crank angle, 2 Hz bandwidth): its peak and the engine speed
    [rpm] of the peak. "idle": standing, brakes on, the engine at its idle speed for
    ``idle_time``: the firing-order amplitude at the receivers (idle shake). The engine forces
    are synthesised through the body's FRFs (elastic modes and rigid body), not fed back."""

    name = "powertrain"
    summary = "engine firing order on the body: full-throttle run-up (order cuts) or idle shake"
    metric_units = {**{f"{r}_order_peak": RECEIVER_UNITS[r] for r in POWERTRAIN_RECEIVERS},
                    **{f"{r}_order_peak_rpm": "rpm" for r in POWERTRAIN_RECEIVERS},
                    **{f"{r}_idle_amplitude": RECEIVER_UNITS[r] for r in POWERTRAIN_RECEIVERS}}
    mode: str = param("run-up", choices=("run-up", "idle"), doc="full-throttle run-up or idle shake")
    start_speed: float = param(3.0, "m/s", gt=0.5, le=40.0, doc="run-up: initial speed")
    end_speed: float = param(25.0, "m/s", gt=1.0, le=60.0, doc="run-up: final speed")
    max_time: float = param(40.0, "s", gt=1.0, le=120.0, doc="run-up: longest time")
    idle_time: float = param(3.0, "s", gt=1.0, le=30.0, doc="idle: duration")
    timestep: float = param(5e-4, "s", ge=1e-4, le=1e-3, doc="physics time step (sets the synthesis rate)")

    def check(self):
        if self.mode == "run-up" and not self.end_speed > self.start_speed:
            raise ValueError(f"scenario powertrain: end_speed = {self.end_speed} m/s must be above start_speed = "
                             f"{self.start_speed} m/s")

    def procedure(self, sim, progress=None):
        body = body_of(sim)
        if body.engine is None:
            raise ValueError(f"vehicle {sim.spec.name}: [body_modes.engine] is missing (the firing-order excitation)")
        sim.model.opt.timestep = self.timestep
        if self.mode == "idle":
            sim.reset()
            sim.set_controls(brake=1.0)
            self.drive(sim, self.idle_time, lambda s, dt: None, progress)
            return
        sim.reset(speed=self.start_speed)
        t_end = self.max_time
        while sim.time < t_end and sim.forward_speed() < self.end_speed:
            self.drive(sim, 0.1, lambda s, dt: s.set_controls(throttle=1.0), progress)

    def metrics(self, rec, spec, tire=None):
        body = body_of(spec)
        if body.engine is None:
            raise ValueError(f"vehicle {spec.name}: [body_modes.engine] is missing")
        fs = 1.0 / rec.meta["timestep"]
        model = vehicle_modal_model(spec)
        free = model.with_rigid_body(spec.chassis.sprung_mass, spec.chassis.inertia[0][0], spec.chassis.inertia[1][1])
        k = firing_order(body.engine.cylinders)
        out = {}
        if self.mode == "idle":
            omega = np.full(len(rec), body.engine.idle_speed)
            sig = powertrain_receivers(model, body, omega, np.zeros(len(rec)), fs, idle=True, free_body=free)
            sel = rec.time > rec.time[0] + 0.5
            for r in POWERTRAIN_RECEIVERS:
                if r in sig:
                    out[f"{r}_idle_amplitude"] = float(np.sqrt(2.0) * spectra.rms(sig[r][sel]))
            return out
        from ..nvh.report import order_cut
        omega = rec["engine_speed"]
        sig = powertrain_receivers(model, body, omega, engine_torque(rec, spec), fs, free_body=free)
        theta = crank_angle(omega, fs)
        rpm = omega * 60 / (2 * np.pi)
        sel = rec.time > rec.time[0] + 0.5
        for r in POWERTRAIN_RECEIVERS:
            if r in sig:
                amp = order_cut(sig[r], fs, theta, k)[sel]
                i = int(np.argmax(amp))
                out[f"{r}_order_peak"] = float(amp[i])
                if amp[i] > 0:       # a receiver the engine does not reach has no peak speed
                    out[f"{r}_order_peak_rpm"] = float(rpm[sel][i])
        return out


__all__ = ["ImpactHarshness", "Shake", "RoadNoise", "Powertrain", "TIRES", "body_of"]
