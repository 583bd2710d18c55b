"""Standard drive cycles (speed against time) and the ``drive-cycle`` energy procedure.

Traces (vtr_env/scenarios/data/drive_cycles, 1 s steps, the regulation's own units):
- ``wltc-class3b``: WLTC class 3b, UN GTR No. 15, Annex 1 (low 3, medium 3b, high 3b, extra high 3),
  1800 s, 23.27 km, km/h;
- ``udds``: EPA Urban Dynamometer Driving Schedule, 40 CFR Part 86, Appendix I (a), 1369 s,
  7.45 mi, mph;
- ``hwfet``: EPA Highway Fuel Economy Driving Schedule, 40 CFR Part 600, Appendix I, 765 s,
  10.26 mi, mph.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from controllers import EVController, SpeedController

from ..sim import kernel as K
from .base import Scenario, param

DATA = Path(__file__).parent / "data" / "drive_cycles"
CYCLES = {"wltc-class3b": "wltc_class3b.csv", "udds": "udds.csv", "hwfet": "hwfet.csv"}
_TO_MS = {"speed_km_h": 1 / 3.6, "speed_mph": 0.44704}
CHUNK = 10.0          # [s]: the log is read and rewound every CHUNK seconds (a cycle at 1 kHz is long)


def load_cycle(name: str) -> tuple[np.ndarray, np.ndarray]:
    """(time [s], speed [m/s]) of a shipped cycle (``CYCLES``)."""
    if name not in CYCLES:
        raise ValueError(f"unknown drive cycle '{name}': cycles are {', '.join(CYCLES)}")
    lines = [ln for ln in (DATA / CYCLES[name]).read_text().splitlines() if ln and not ln.startswith("#")]
    header = lines[0].split(",")
    data = np.array([[float(x) for x in ln.split(",")] for ln in lines[1:]])
    return data[:, 0], data[:, 1] * _TO_MS[header[1]]


@dataclass
class DriveCycle(Scenario):
    """Follow a drive cycle's speed trace (a PI speed driver aiming ``preview`` s ahead on the
    trace) on a flat road, straight, and account for the energy: the tire rolling resistance (the
    tire model's rolling-resistance moment, sum of |My omega| over the wheels; the Magic Formula's
    My with its QSY coefficients), the aerodynamic drag (0.5 rho Cd A V^3), the positive tractive
    work at the wheels, and for a vehicle with ``[electric]`` the battery (controllers.EVController
    with regenerative braking: chemical energy drawn, regenerated energy, motor losses, end state of
    charge). Per km: in kWh/100 km. ``charging_efficiency`` converts the battery's energy to the
    energy at the plug, as published consumption figures (WLTP, EPA) are stated. Speed-trace
    tracking: the largest deviation from the trace and the share of time outside GTR 15's +-2 km/h.
    The recording keeps the last ``CHUNK`` seconds (the log is read and rewound as the cycle runs)."""

    name = "drive-cycle"
    summary = "WLTC class 3b, UDDS, HWFET speed traces: energy per km (battery, rolling resistance, drag)"
    cycle: str = param("wltc-class3b", choices=tuple(CYCLES))
    preview: float = param(0.5, "s", ge=0.0, le=3.0, doc="the driver aims this far ahead on the trace")
    charging_efficiency: float = param(0.90, gt=0.3, le=1.0, doc="plug to battery (published figures are at the plug)")
    settle_time = 0.0

    def check(self):
        self._t, self._v = load_cycle(self.cycle)

    @property
    def duration(self):
        return float(self._t[-1])

    def target(self, t: float) -> float:
        return float(np.interp(t, self._t, self._v))

    metrics_from_recording = False
    metric_units = {"distance": "m", "duration": "s", "max_speed_error": "m/s", "time_outside_tolerance": "-",
                    "rolling_resistance_energy_per_km": "kWh/100km", "aero_drag_energy_per_km": "kWh/100km",
                    "tractive_energy_per_km": "kWh/100km", "battery_energy_per_km": "kWh/100km",
                    "regenerated_energy_per_km": "kWh/100km", "motor_loss_energy_per_km": "kWh/100km",
                    "plug_energy_per_km": "kWh/100km", "final_soc": "-", "mean_battery_power": "W"}

    def procedure(self, sim, progress=None):
        sim.reset(speed=0.0)
        driver = SpeedController(0.0, kp=0.8, ki=0.4)
        ev = EVController(sim, torque_vectoring=False) if sim.spec.electric is not None else None
        m = sim.model
        base = K.log_wheel_offset(m.nq, m.nv, m.nu)
        nc = len(sim.corners)
        cols = {k: [base + i * K.N_WO + w for i in range(nc)] for k, w in
                (("my", K.W_MY), ("omega", K.W_OMEGA), ("vx", K.W_VX), ("drive", K.W_DRIVE))}
        drag = sim.vf[K.VF_DRAG]
        self._acc = dict(rolling=0.0, aero=0.0, tractive=0.0, distance=0.0, err=0.0, outside=0.0, n=0)
        dt_phys = m.opt.timestep

        def consume():
            n = int(sim.vstate[K.VS_LOG_N])
            log = sim.log[:n]
            omega = log[:, cols["omega"]]
            u = log[:, cols["vx"]].mean(axis=1)
            t = log[:, 0]
            self._acc["rolling"] += float(np.abs(log[:, cols["my"]] * omega).sum() * dt_phys)
            self._acc["aero"] += float((drag * np.abs(u) ** 3).sum() * dt_phys)
            self._acc["tractive"] += float(np.maximum(log[:, cols["drive"]] * omega, 0.0).sum() * dt_phys)
            self._acc["distance"] += float(u.sum() * dt_phys)
            err = np.abs(u - np.interp(t, self._t, self._v))
            self._acc["err"] = max(self._acc["err"], float(err.max()) if n else 0.0)
            self._acc["outside"] += float((err > 2 / 3.6).sum())
            self._acc["n"] += n
            sim.vstate[K.VS_LOG_N] = 0

        def control(s, dt):
            driver.target = self.target(s.time + self.preview)
            throttle, brake = driver(s.forward_speed(), dt)
            s.set_controls(road_wheel=0.0, throttle=throttle, brake=brake)
            if ev is not None:
                ev(s, dt)
        done = 0.0
        while done < self.duration - 1e-9:
            span = min(CHUNK, self.duration - done)
            self.drive(sim, span, control, progress)
            done += span
            if done < self.duration - 1e-9:
                consume()
        self._last = consume                # the final chunk stays in the recording
        self._ev = ev

    def metrics(self, rec, spec, tire=None):
        if not hasattr(self, "_acc"):
            raise ValueError("drive-cycle: the metrics come from the procedure's own run")
        self._last()
        a = self._acc
        km = a["distance"] / 1000.0
        per_km = (lambda joules: joules / 3.6e6 / km * 100.0) if km > 0 else (lambda joules: math.nan)
        out = {"distance": a["distance"], "duration": self.duration, "max_speed_error": a["err"],
               "time_outside_tolerance": a["outside"] / max(a["n"], 1),
               "rolling_resistance_energy_per_km": per_km(a["rolling"]), "aero_drag_energy_per_km": per_km(a["aero"]),
               "tractive_energy_per_km": per_km(a["tractive"])}
        if self._ev is not None:
            e = self._ev.energies()
            out.update({"battery_energy_per_km": per_km(e["battery_chemical"]),
                        "regenerated_energy_per_km": per_km(e["regenerated_mechanical"]),
                        "motor_loss_energy_per_km": per_km(e["motor_losses"]),
                        "plug_energy_per_km": per_km(e["battery_chemical"]) / self.charging_efficiency,
                        "final_soc": self._ev.powertrain.soc,
                        "mean_battery_power": e["battery_chemical"] / self.duration})
        return out


__all__ = ["DriveCycle", "load_cycle", "CYCLES"]
