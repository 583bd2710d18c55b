"""Virtual dynamic tire rigs on the simulator (``vtr tire-test FILE.tir --cleat ...``): cleat tests
on a plank and on a drum with the axle at a fixed height, a free axle on a quarter car, dynamic
spindle-force FRFs, the standing tire, and free decay of the belt ring on a fixed rim.

The rig is the simulator's quarter car on slides x, z and y (model kind "rig": a sprung mass,
the corner with its travel joint, the wheel, for a rigid-ring tire its belt) carrying the tire
under test. A joint is held at its velocity by giving it the armature ``HOLD`` (a huge inertia:
the tire's forces change its speed by less than 1e-5 m/s per second), so the carrier's x slide
moves the axle at constant speed over a plank, and the z and y slides and the corner's joints
make a fixed axle; with the x slide at rest and the road wrapped on a drum (vtr_env.sim.contact)
the tire stands on a turning drum. Prescribed motions (an FRF's axle or road displacement) set
the held joint's velocity, or the road's height and vertical velocity, at every step. The
spindle force is the force the wheel (rim, tire, belt) exerts on the axle: the upright's
interaction force (MuJoCo's cfrc_int after mj_rnePostConstraint) less the upright's own weight
and inertia, in ISO 8855 axes at the wheel centre (x forward, y left, z up: Fz is about the
wheel load, Fx < 0 pushes the axle backwards).

The rig's carrier and corner are the compact sedan's front corner (sprung and unsprung mass,
spring, damper); its wheel is the sedan's, with at least 1.5 times the tire belt's mass and polar
inertia (the belt is part of the wheel). The rigs step at ``RIG_STEP`` = 0.25 ms: the stiffest
standing-tire ring mode (about 110 Hz, in-plane) is then integrated within 0.2 % and the FRFs are
resolved to 150 Hz (the vehicle runs the ring at 2 ms).
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import mujoco
import numpy as np

from ..analysis import spectra
from ..road import Cleat, FlatRoad, Surface, TrapezoidBump
from ..sim import Simulator
from ..sim import kernel as K
from ..sim.contact import CP_DRUM_R, CP_DRUM_V, CP_ROAD_VZ, N_CP, contact_plane, patch_size
from ..tire.mf import MagicFormulaTire, loaded_radius
from ..tire.tir import read_tir
from ..vehicles import VehicleSpec, get_vehicle, override

HOLD = 1e9                     # [kg, kg m^2] armature holding a rig joint at its velocity
DRUM_DIAMETER = 2.5            # [m] the cleat drum (as the TU Delft / TU Eindhoven tyre test drums)
RIG_STEP = 2.5e-4              # [s]
RIG_ROAD_SAMPLING = 1e-3       # [m] the cams sample a cleat every mm (one cam pair: the cleats span the width)
RIG_VEHICLE = "sedan"
# the cleat test's three tire models: (dynamics, contact)
VARIANTS = {"point contact": ("plain", "point"), "enveloping": ("plain", "enveloping"),
            "rigid ring": ("rigid-ring", "enveloping")}


def rig_vehicle(tire_file: str | Path, dynamics: str = "plain", contact: str = "point") -> VehicleSpec:
    """The rig's vehicle: the sedan with the tire under test (module docstring)."""
    base = get_vehicle(RIG_VEHICLE)
    spec_tire = {"model": "mf", "file": str(Path(tire_file).resolve()), "dynamics": dynamics,
                 "contact": {"method": contact, "sample_spacing": RIG_ROAD_SAMPLING, "tracks": 1}}
    updates: dict[str, object] = {"tire": spec_tire}
    if dynamics == "rigid-ring":
        ring = MagicFormulaTire(read_tir(tire_file), dynamics="rigid-ring").ring
        for axle in ("front", "rear"):
            w = base.axle(axle).wheel
            mass, iw = max(w.mass, 1.5 * ring.mass), max(w.spin_inertia, 1.5 * ring.iyy, 1.5 * ring.ixx / 0.6)
            updates[f"{axle}.wheel.mass"] = mass
            updates[f"{axle}.wheel.spin_inertia"] = iw
            updates[f"{axle}.unsprung_mass"] = max(base.axle(axle).unsprung_mass, mass + 5.0)
    return override(base, updates, source="tire rig")


def hold(sim: Simulator, *joints: str) -> None:
    """Hold these joints at their current velocity (armature HOLD)."""
    for name in joints:
        sim.model.dof_armature[sim.model.jnt_dofadr[sim.model.joint(name).id]] = HOLD


def free_decay_modes(t: np.ndarray, x: np.ndarray, order: int = 1) -> list[tuple[float, float]]:
    """(undamped natural frequency [Hz], damping ratio [-]) of the modes in a free-decay record,
    from a least-squares linear prediction x[k+1] = a_1 x[k] + ... + a_2n x[k+1-2n] of order 2n
    (exact for n damped sinusoids sampled at a constant step; x may be complex, for whirl: the
    sign of a frequency is then the sense of rotation)."""
    x = np.asarray(x)
    n = 2 * order
    dt = float(t[1] - t[0])
    a = np.column_stack([x[n - 1 - k:len(x) - 1 - k] for k in range(n)])
    coef = np.linalg.lstsq(a, x[n:], rcond=None)[0]
    out = []
    for z in np.roots(np.concatenate(([1.0], -coef))):
        s = np.log(complex(z)) / dt
        wn = abs(s)
        if np.iscomplexobj(x):
            out.append((float(math.copysign(wn, s.imag) / (2 * math.pi)), float(-s.real / wn)))
        elif s.imag > 0:
            out.append((float(wn / (2 * math.pi)), float(-s.real / wn)))
    return sorted(out)


def fixed_rim(tire_file: str | Path, timestep: float = 1e-3, spin: float = 0.0) -> Simulator:
    """A quarter car with a rigid-ring tire 1 m above the road, no gravity, every joint but the
    belt's held, the rim at the spin rate ``spin`` [rad/s]: the belt free on a fixed (or steadily
    spinning) rim."""
    sim = Simulator(rig_vehicle(tire_file, "rigid-ring"), model="quarter", timestep=timestep)
    m = sim.model
    m.opt.gravity[:] = 0.0
    sim.reset()
    sim.data.qpos[m.jnt_qposadr[m.joint("chassis_z").id]] += 1.0
    hold(sim, *(m.joint(j).name for j in range(m.njnt) if "belt" not in m.joint(j).name))
    sim.data.qvel[m.jnt_dofadr[m.joint("fl_spin").id]] = spin
    sim.place_belts({"fl": 0.0})
    return sim


@dataclass
class SpindleRecord:
    """Time histories of one rig run (SI units; spindle wrench in ISO 8855 axes at the wheel centre)."""
    time: np.ndarray                 # [s]
    distance: np.ndarray             # rolled along the road or the drum surface [m]
    spindle: np.ndarray              # (n, 6) Fx, Fy, Fz [N], Mx, My, Mz [N m] of the wheel on the axle
    contact: np.ndarray              # (n, 3) tire Fx, Fy, Fz (ISO-W) [N]
    spin: np.ndarray                 # rim spin [rad/s]
    inputs: dict[str, np.ndarray] = field(default_factory=dict)   # prescribed motions [m]


def spindle_wrench(sim: Simulator) -> np.ndarray:
    """Fx, Fy, Fz [N], Mx, My, Mz [N m] the wheel exerts on the axle now (module docstring); needs
    mj_rnePostConstraint on the current data."""
    m, d = sim.model, sim.data
    up = m.body("fl_upright").id
    root = m.body_rootid[up]
    f_up = -d.cfrc_int[up, 3:6]                            # the upright's subtree on the carrier
    f = f_up + m.body_mass[up] * d.cacc[up, 3:6]          # less the upright's m (a - g)
    arm = d.xipos[up] - d.subtree_com[root]
    tau = -d.cfrc_int[up, 0:3] - np.cross(arm, f_up)       # about the upright's (the wheel's) centre
    return np.concatenate((f, tau))


class TireRig:
    """One tire on the rig (module docstring): ``axle`` "fixed" (height set for the wheel load
    ``load`` [N], default FNOMIN) or "free" (the quarter car on its spring); ``drum_diameter`` [m]
    > 0 wraps ``road`` on a drum (surface at the drum speed)."""

    def __init__(self, tire_file: str | Path, dynamics: str = "plain", contact: str = "point", *,
                 axle: str = "fixed", load: float | None = None, drum_diameter: float = 0.0, road=None,
                 timestep: float = RIG_STEP):
        if axle not in ("fixed", "free"):
            raise ValueError(f"tire rig: axle must be 'fixed' or 'free', got {axle!r}")
        if not (math.isfinite(drum_diameter) and drum_diameter >= 0):
            raise ValueError(f"tire rig: drum diameter must be >= 0 m, got {drum_diameter}")
        self.spec = rig_vehicle(tire_file, dynamics, contact)
        self.sim = Simulator(self.spec, model="rig", road=road or FlatRoad(), timestep=timestep,
                             log_capacity=1000)
        self.tire = self.sim.tire
        self.axle, self.drum_radius = axle, 0.5 * drum_diameter
        self.load = self.tire.nominal_load if load is None else float(load)
        if not (math.isfinite(self.load) and self.load > 0):
            raise ValueError(f"tire rig: wheel load must be > 0 N, got {load}")

    def run(self, speed: float, duration: float, forcing=None, settle: float = 0.0) -> SpindleRecord:
        """Roll at ``speed`` [m/s] for ``settle`` + ``duration`` [s]; the record starts after
        ``settle`` (its time 0). ``forcing(t)`` -> dict with any of "road_z" [m], "road_vz" [m/s],
        "axle_vx", "axle_vy" [m/s] (added to the axle's velocity) is applied before every recorded
        step (other keys are only recorded, e.g. the displacement they integrate to)."""
        sim = self.sim
        m, d = sim.model, sim.data
        sim.reset(speed=speed)
        self._place(speed)
        dt = m.opt.timestep
        n_settle, n = int(round(settle / dt)), int(round(duration / dt))
        dof = {j: m.jnt_dofadr[m.joint(j).id] for j in ("chassis_x", "chassis_y", "fl_spin")}
        base_vx = d.qvel[dof["chassis_x"]]
        road_p = sim.road_p
        z0 = road_p[1] if road_p[0] == 0 else 0.0
        out = np.zeros((n, 11))
        inputs = {}
        if n_settle:
            sim.step(n_settle)
        for k in range(n):
            t = k * dt
            if forcing is not None:
                u = forcing(t)
                if "road_z" in u:
                    road_p[1] = z0 + u["road_z"]
                    sim.cf[0, K.CF_CONTACT + CP_ROAD_VZ] = u.get("road_vz", 0.0)
                d.qvel[dof["chassis_x"]] = base_vx + u.get("axle_vx", 0.0)
                d.qvel[dof["chassis_y"]] = u.get("axle_vy", 0.0)
                for key, v in u.items():
                    inputs.setdefault(key, np.zeros(n))[k] = v
            sim.step(1)
            mujoco.mj_rnePostConstraint(m, d)
            w = sim.wout[0]
            out[k] = (t, *spindle_wrench(sim), w[K.W_FX], w[K.W_FY], w[K.W_FZ], d.qvel[dof["fl_spin"]])
        if road_p[0] == 0:
            road_p[1] = z0
        sim.cf[0, K.CF_CONTACT + CP_ROAD_VZ] = 0.0
        distance = speed * out[:, 0]
        return SpindleRecord(out[:, 0], distance, out[:, 1:7], out[:, 7:10], out[:, 10], inputs)

    def _place(self, speed: float):
        """Axle height for the wheel load (fixed axle), drum, and the holds (module docstring)."""
        sim = self.sim
        m, d = sim.model, sim.data
        corner = [m.joint(j).name for j in range(m.njnt) if m.joint(j).name.startswith("fl_")
                  and not m.joint(j).name.endswith("spin") and "belt" not in m.joint(j).name]
        hold(sim, "chassis_x", "chassis_y")
        cp = sim.cf[0, K.CF_CONTACT:K.CF_CONTACT + N_CP]
        cp[CP_DRUM_R], cp[CP_DRUM_V] = self.drum_radius, speed if self.drum_radius > 0 else 0.0
        if self.drum_radius > 0:
            d.qvel[m.jnt_dofadr[m.joint("chassis_x").id]] = 0.0
        if self.axle == "fixed":
            hold(sim, "chassis_z", *corner)
            # standing at the load: the wheel centre at the file's loaded radius above the effective road
            mujoco.mj_forward(m, d)
            wheel = d.xpos[m.body("fl_wheel").id]
            rl = self.tire.loaded_radius(self.load)
            h = contact_plane(cp, sim.road_p, wheel[0], wheel[1], 1.0, 0.0, self.tire.unloaded_radius - rl, 0.0)[0]
            d.qpos[m.jnt_qposadr[m.joint("chassis_z").id]] += rl + h - wheel[2]
        if sim.ring is not None:      # the belt on the rim as it now stands (at the load's deflection)
            sim.place_belts({"fl": (self.load - sim.ring.mass * 9.80665) / sim.ring.k_x} if self.axle == "fixed"
                            else None)


# ------------------------------------------------------------------------------------------ cleat
@dataclass(frozen=True)
class CleatSpec:
    """A cleat across the road: ``height`` and ``length`` (along the road) [m]; "rectangular" or
    "trapezoidal" (ramps of ``length`` / 4 up and down)."""
    height: float
    length: float
    shape: str = "rectangular"

    def layer(self, x: float):
        if self.shape == "rectangular":
            return Cleat(x=x, height=self.height, length=self.length)
        return TrapezoidBump(x=x, height=self.height, length=self.length, ramp=self.length / 4)


def parse_cleat(text: str, shape: str, free_radius: float) -> CleatSpec:
    """``HxL`` in mm (e.g. "20x20": 20 mm high, 20 mm long), checked: 0 < H < the free radius, L > 0."""
    try:
        h_mm, l_mm = (float(v) for v in text.lower().split("x"))
    except ValueError:
        raise ValueError(f"--cleat {text}: expected HEIGHTxLENGTH in mm, e.g. 20x20") from None
    if shape not in ("rectangular", "trapezoidal"):
        raise ValueError(f"--cleat-shape {shape}: expected rectangular or trapezoidal")
    if not (math.isfinite(h_mm) and math.isfinite(l_mm) and h_mm > 0 and l_mm > 0):
        raise ValueError(f"--cleat {text}: height and length must be positive numbers of mm")
    if h_mm / 1000 >= free_radius:
        raise ValueError(f"--cleat {text}: a {h_mm:g} mm cleat is taller than the tire's free radius "
                         f"{free_radius * 1000:.1f} mm")
    return CleatSpec(h_mm / 1000, l_mm / 1000, shape)


CLEAT_AT = 6.0          # [m] the cleat's distance from the start (at least 0.35 s of settling at 60 km/h)


def cleat_test(tire_file, cleat: CleatSpec, speeds_kmh, drum_diameter: float = DRUM_DIAMETER,
               rigs=("plank", "drum", "quarter car"), after: float = 0.4) -> dict:
    """Every cleat passage (each rig, speed and model of VARIANTS): {"curves": columns, "spectra":
    columns, "summary": rows}. Rigs: "plank" and "drum" with a fixed axle at FNOMIN, "quarter car"
    a free axle on the plank; time 0 when the wheel centre is over the cleat's middle."""
    curves = {k: [] for k in ("rig", "model", "speed", "time", "distance", "Fx", "Fz", "My")}
    spec_cols = {k: [] for k in ("rig", "model", "speed", "frequency", "Fx", "Fz")}
    summary = []
    road = Surface(cleat.layer(CLEAT_AT - 0.5 * cleat.length))
    for rig in rigs:
        for variant, (dynamics, contact) in VARIANTS.items():
            tr = TireRig(tire_file, dynamics, contact, axle="free" if rig == "quarter car" else "fixed",
                         drum_diameter=drum_diameter if rig == "drum" else 0.0, road=road)
            for v_kmh in speeds_kmh:
                v = v_kmh / 3.6
                reach = CLEAT_AT / v
                rec = tr.run(v, 0.15 + after, settle=reach - 0.15)
                t = rec.time - 0.15
                n = len(t)
                for key, col in (("Fx", 0), ("Fz", 2), ("My", 4)):
                    curves[key].append(rec.spindle[:, col])
                curves["time"].append(t)
                curves["distance"].append(v * t)
                for key, val in (("rig", rig), ("model", variant), ("speed", v_kmh)):
                    curves[key].append(np.full(n, val))
                pre = t < -0.1
                off = t > (0.25 + cleat.length) / v          # the tire off the cleat: its free ringing
                row = {"rig": rig, "model": variant, "speed_kmh": v_kmh}
                for key, col in (("Fx", 0), ("Fz", 2)):
                    f, a = _spectrum(t, rec.spindle[:, col], pre)
                    spec_cols[key].append(a)
                    dev = rec.spindle[:, col] - rec.spindle[pre, col].mean()
                    row[f"{key}_peak_to_peak_N"] = float(dev.max() - dev.min())
                    ring_f = np.fft.rfftfreq(off.sum(), t[1] - t[0])
                    ring_a = np.abs(np.fft.rfft((dev[off] - dev[off].mean()) * np.hanning(off.sum())))
                    band = (ring_f >= 15) & (ring_f <= 200)
                    row[f"{key}_ringing_frequency_Hz"] = float(ring_f[band][np.argmax(ring_a[band])])
                spec_cols["frequency"].append(f)
                for key, val in (("rig", rig), ("model", variant), ("speed", v_kmh)):
                    spec_cols[key].append(np.full(len(f), val))
                summary.append(row)
    return {"curves": {k: np.concatenate(v) for k, v in curves.items()},
            "spectra": {k: np.concatenate(v) for k, v in spec_cols.items()}, "summary": summary}


def _spectrum(t, x, pre):
    """Fourier amplitude [unit/Hz] of x less its mean before the impact (``pre``), over the record."""
    dt = t[1] - t[0]
    f = np.fft.rfftfreq(len(x), dt)
    return f, np.abs(np.fft.rfft(x - x[pre].mean())) * dt


# ------------------------------------------------------------------------------------------- FRFs
def _band_noise(n, dt, f_lo, f_hi, rms, seed):
    """Band-limited white displacement (flat between f_lo and f_hi) and its velocity."""
    rng = np.random.default_rng(seed)
    spec = np.fft.rfft(rng.standard_normal(n))
    f = np.fft.rfftfreq(n, dt)
    spec[(f < f_lo) | (f > f_hi)] = 0.0
    u = np.fft.irfft(spec, n)
    u *= rms / u.std()
    v = np.fft.irfft(spec * 2j * np.pi * f, n)
    v *= rms / np.fft.irfft(spec, n).std()
    return u, v


def dynamic_frfs(tire_file, dynamics: str, speed: float = 10.0, duration: float = 4.0, rms: float = 5e-4,
                 seed: int = 1, directions=("vertical", "longitudinal", "lateral"),
                 timestep: float = RIG_STEP) -> dict[str, spectra.FRF]:
    """Spindle-force FRFs 1..150 Hz of the tire rolling at ``speed`` [m/s] on a fixed axle at FNOMIN:
    vertical Fz per road displacement, longitudinal Fx and lateral Fy per axle displacement (band-limited
    random inputs of ``rms`` [m], each alone; H1 estimates with coherence)."""
    out = {}
    tr = TireRig(tire_file, dynamics, "point", timestep=timestep)
    dt = tr.sim.model.opt.timestep
    n = int(round(duration / dt))
    u, v = _band_noise(n, dt, 1.0, 160.0, rms, seed)
    inputs = {"vertical": ("road_z", "road_vz", 2), "longitudinal": ("axle_x", "axle_vx", 0),
              "lateral": ("axle_y", "axle_vy", 1)}
    for name in directions:
        key, vel_key, col = inputs[name]
        def forcing(t, key=key, vel_key=vel_key):
            k = min(int(round(t / dt)), n - 1)
            return {key: u[k], vel_key: v[k]}
        rec = tr.run(speed, duration, forcing=forcing, settle=0.5)
        sign = -1.0 if name != "vertical" else 1.0      # force on the axle per its own displacement
        out[name] = spectra.frf(rec.inputs[key], sign * rec.spindle[:, col], 1.0 / dt, "m", "N",
                                segment_duration=1.0)
    return out


# ---------------------------------------------------------------------------------- standing tire
def standing_tire(tire_file, dynamics: str, loads) -> dict[str, np.ndarray]:
    """Standing on a fixed axle lowered to each load: the simulated wheel load, loaded radius, the
    tire's vertical stiffness dFz/drho (from the axle 0.2 mm lower) and contact length, beside the
    file's own relations (loaded_radius, the load-deflection slope, 2 a_c from Q_RA1/Q_RA2)."""
    tir = read_tir(tire_file)
    g = tir.params
    rows = {k: [] for k in ("load", "Fz", "loaded_radius", "loaded_radius_file", "vertical_stiffness",
                            "vertical_stiffness_file", "contact_length", "contact_length_file")}
    tr = TireRig(tire_file, dynamics, "point")
    k1, k2 = tr.tire.vertical_law()[:2]
    cp = tr.sim.cf[0, K.CF_CONTACT:K.CF_CONTACT + N_CP]
    dz = 2e-4
    for load in loads:
        tr.load = load
        fz = []
        for lift in (0.0, dz):              # the road raised by dz: the axle dz lower
            rec = tr.run(0.0, 0.05, settle=0.5, forcing=lambda t, lift=lift: {"road_z": lift})
            fz.append(rec.contact[:, 2].mean())
            if lift == 0.0:
                rl = tr.sim.wout[0, K.W_RL]
        rho = tr.tire.unloaded_radius - rl
        x = rho / g["UNLOADED_RADIUS"]
        for key, val in (("load", load), ("Fz", fz[0]), ("loaded_radius", rl),
                         ("loaded_radius_file", loaded_radius(tir, fz[0])),
                         ("vertical_stiffness", (fz[1] - fz[0]) / dz), ("vertical_stiffness_file", k1 + 2 * k2 * rho),
                         ("contact_length", 2 * patch_size(cp, rho)[0]),
                         ("contact_length_file", 2 * g["UNLOADED_RADIUS"] * (g.get("Q_RA2", 0.0) * x
                                                                              + g.get("Q_RA1", 0.0) * math.sqrt(x)))):
            rows[key].append(val)
    return {k: np.asarray(v) for k, v in rows.items()}


# ---------------------------------------------------------------------------------------- report
def _table(cols: dict, path: Path, csv: bool = False) -> list[str]:
    import pyarrow as pa
    import pyarrow.csv as pacsv
    import pyarrow.parquet as pq
    table = pa.table(cols)
    pq.write_table(table, path.with_suffix(".parquet"))
    if csv:
        pacsv.write_csv(table, path.with_suffix(".csv"))
    return [path.with_suffix(".parquet").name] + ([path.with_suffix(".csv").name] if csv else [])


def _mark(a, modes: dict[str, float], text: bool = False):
    for label, f in modes.items():
        a.axvline(f, color="0.6", lw=0.7, ls=":")
        if text:
            a.text(f, a.get_ylim()[1], label, rotation=90, fontsize=6, va="top")


def _cleat_report(plt, tire_file, out: Path, cleat: CleatSpec, speeds_kmh, drum_diameter, fz0, modes, summary):
    res = cleat_test(tire_file, cleat, speeds_kmh, drum_diameter)
    summary["cleat"] = {"height_m": cleat.height, "length_m": cleat.length, "shape": cleat.shape,
                        "drum_diameter_m": drum_diameter, "runs": res["summary"]}
    files = _table(res["curves"], out / "cleat_curves", csv=True) + _table(res["spectra"], out / "cleat_spectra", csv=True)
    c, s = res["curves"], res["spectra"]
    panels = (("Fx", "time", "Fx [N]", "spindle Fx"), ("Fz", "time", "Fz [N]", "spindle Fz"),
              ("Fx", "frequency", "|Fx| [N/Hz]", "Fx spectrum"), ("Fz", "frequency", "|Fz| [N/Hz]", "Fz spectrum"))
    for rig in ("plank", "drum", "quarter car"):
        fig, ax = plt.subplots(len(speeds_kmh), 4, figsize=(16, 3.2 * len(speeds_kmh)), squeeze=False)
        for r, v in enumerate(speeds_kmh):
            for k, (key, x, ylabel, title) in enumerate(panels):
                cols = c if x == "time" else s
                a = ax[r, k]
                for variant in VARIANTS:
                    sel = (cols["rig"] == rig) & (cols["speed"] == v) & (cols["model"] == variant)
                    if x == "frequency":
                        sel &= cols["frequency"] <= 200
                    a.plot(cols[x][sel], cols[key][sel], label=variant)
                a.set(title=f"{title}, {v:g} km/h", ylabel=ylabel, xlabel=f"{x} [{'s' if x == 'time' else 'Hz'}]")
                a.grid(True, alpha=0.3)
                if x == "time":
                    a.set_xlim(-0.1, 0.35)
                else:
                    _mark(a, modes)
                a.legend(fontsize=7)
        where = {"drum": f"drum {drum_diameter:g} m", "quarter car": "free axle"}.get(rig, "fixed axle")
        fig.suptitle(f"{Path(tire_file).name}: {cleat.height * 1000:g} x {cleat.length * 1000:g} mm {cleat.shape} "
                     f"cleat, {rig} ({where}), Fz = {fz0:.0f} N; dotted: ring modes standing")
        fig.tight_layout()
        name = f"cleat_{rig.replace(' ', '_')}.png"
        fig.savefig(out / name, dpi=100)
        plt.close(fig)
        files.append(name)
    return files


def _frf_report(plt, tire_file, out: Path, fz0, modes, summary):
    rows = {k: [] for k in ("model", "direction", "frequency", "magnitude", "phase_deg", "coherence")}
    fig, ax = plt.subplots(1, 3, figsize=(16, 4.5))
    for dynamics in ("plain", "rigid-ring"):
        for a, (direction, h) in zip(ax, dynamic_frfs(tire_file, dynamics).items(), strict=True):
            sel = (h.frequency >= 1) & (h.frequency <= 150)
            a.semilogy(h.frequency[sel], np.abs(h.h1[sel]), label=dynamics)
            a.set_title(f"{direction}: spindle force per {'road' if direction == 'vertical' else 'axle'} displacement")
            for key, val in (("frequency", h.frequency[sel]), ("magnitude", np.abs(h.h1[sel])),
                             ("phase_deg", np.degrees(np.angle(h.h1[sel]))), ("coherence", h.coherence[sel]),
                             ("model", np.full(sel.sum(), dynamics)), ("direction", np.full(sel.sum(), direction))):
                rows[key].append(val)
    for a in ax:
        _mark(a, modes, text=True)
        a.set(xlabel="frequency [Hz]", ylabel="|H| [N/m]")
        a.grid(True, which="both", alpha=0.3)
        a.legend(fontsize=8)
    fig.suptitle(f"{Path(tire_file).name}: dynamic stiffness rolling at 36 km/h, fixed axle, Fz = {fz0:.0f} N")
    fig.tight_layout()
    fig.savefig(out / "frf.png", dpi=100)
    plt.close(fig)
    summary["frf_units"] = {"magnitude": "N/m", "phase_deg": "deg", "frequency": "Hz"}
    return _table({k: np.concatenate(v) for k, v in rows.items()}, out / "frf") + ["frf.png"]


def _standing_report(plt, tire_file, out: Path, fz0, summary):
    loads = np.linspace(0.25, 2.0, 8) * fz0
    st = {d: standing_tire(tire_file, d, loads) for d in ("plain", "rigid-ring")}
    summary["standing"] = {d: {k: v.tolist() for k, v in cols.items()} for d, cols in st.items()}
    summary["standing_units"] = {"load": "N", "Fz": "N", "loaded_radius": "m", "vertical_stiffness": "N/m",
                                 "contact_length": "m"}
    fig, ax = plt.subplots(1, 3, figsize=(15, 4))
    panels = (("loaded_radius", 1000, "loaded radius [mm]"), ("vertical_stiffness", 1e-3, "vertical stiffness [kN/m]"),
              ("contact_length", 1000, "contact length [mm]"))
    for a, (key, scale, ylabel) in zip(ax, panels, strict=True):
        for d, cols in st.items():
            a.plot(cols["Fz"], cols[key] * scale, "o", label=f"{d} (simulated)")
        a.plot(st["plain"]["Fz"], st["plain"][f"{key}_file"] * scale, "k-", label="file")
        a.set(xlabel="wheel load [N]", ylabel=ylabel)
        a.grid(True, alpha=0.3)
        a.legend(fontsize=8)
    fig.suptitle(f"{Path(tire_file).name}: standing tire")
    fig.tight_layout()
    fig.savefig(out / "standing.png", dpi=100)
    plt.close(fig)
    return _table({f"{d}_{k}": v for d, cols in st.items() for k, v in cols.items()}, out / "standing") + ["standing.png"]


def write_dynamic_report(tire_file, out_dir, cleat: CleatSpec | None, speeds_kmh, drum_diameter: float = DRUM_DIAMETER,
                         frf: bool = True, standing: bool = True) -> dict:
    """``vtr tire-test FILE.tir --cleat ...``: curves, spectra, plots and a summary (dynamics.json) in
    out_dir (units in the summary)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    ring = MagicFormulaTire(read_tir(tire_file), dynamics="rigid-ring")
    fz0 = ring.nominal_load
    modes = ring.ring_modes(fz0)
    summary: dict = {"tire": Path(tire_file).name, "wheel_load_N": fz0, "rig_step_s": RIG_STEP,
                     "ring_modes_standing_Hz": modes, "units": {"time": "s", "distance": "m", "Fx": "N", "Fz": "N",
                                                                "My": "N m", "frequency": "Hz", "spectra": "N/Hz"}}
    files = []
    if cleat is not None:
        files += _cleat_report(plt, tire_file, out, cleat, speeds_kmh, drum_diameter, fz0, modes, summary)
    if frf:
        files += _frf_report(plt, tire_file, out, fz0, modes, summary)
    if standing:
        files += _standing_report(plt, tire_file, out, fz0, summary)
    summary["files"] = files
    (out / "dynamics.json").write_text(json.dumps(summary, indent=2))
    return summary
