"""Reports of the structure-borne NVH procedures (a vehicle with ``[body_modes]``): the
receivers' spectra (floor, seat, steering wheel, ear), the spindle forces over the cleat, the
firing order against engine speed. ``vtr nvh RUN_DIR`` adds the path contributions per band."""
from __future__ import annotations

import numpy as np

from ..analysis import spectra
from .common import colour, figure, gid, label_panels, legend, point, q

RECEIVERS = ("floor", "seat", "steering_wheel", "ear")
STYLES = ("-", "--", "-.", ":")


def _receivers(run):
    from ..nvh.modal import vehicle_modal_model
    from ..nvh.receivers import receiver_signals
    return receiver_signals(run.rec, vehicle_modal_model(run.spec), run.spec.body_modes)


def receivers(page, runs, signals=None, f_mark: float | None = None):
    """PSD of each receiver after the first second (one panel each)."""
    from ..nvh.receivers import RECEIVER_UNITS
    signals = signals or [_receivers(r) for r in runs]
    names = [n for n in RECEIVERS if any(n in s for s in signals)]
    fig, ax = figure(len(names), height=1.9)
    for k, (run, sig) in enumerate(zip(runs, signals, strict=True)):
        t = run.rec.time
        sel = t > t[0] + min(1.0, 0.2 * (t[-1] - t[0]))
        seg = min(1.0, 0.25 * float(t[-1] - t[0]))
        for a, name in zip(ax, names, strict=True):
            if name in sig:
                sp = spectra.psd(sig[name][sel] - sig[name][sel].mean(), run.fs, RECEIVER_UNITS[name], segment_duration=seg)
                a.loglog(sp.frequency[1:], sp.values[1:], color=colour(k), lw=0.9, gid=gid(f"{name}_psd", k),
                         label=run.label)
                a.set_ylabel(f"{name}\n[{sp.unit}]", fontsize=8)
    for a in ax:
        if f_mark:
            a.axvline(f_mark, color="k", ls=":", lw=0.8)
        top = max((float(np.nanmax(line.get_ydata())) for line in a.get_lines()), default=1.0)
        a.set_ylim(top * 1e-8, top * 3)
        a.set_xlim(1.0, 500.0)
        legend(a, loc="lower left")
    ax[-1].set_xlabel("frequency [Hz]")
    page.heading("Receivers")
    page.figure("receivers", fig, "PSD of the receivers from the body's modal model: floor, seat surface, steering "
                "wheel [m/s^2], sound pressure at the driver's ear [Pa]")
    page.text("Path contributions per octave band and order cuts: `vtr nvh RUN_DIR`.")


def impact_harshness(page, runs):
    """The spindle forces Fz and Fx per wheel (dynamic part) over the analysis window (shaded),
    the peaks the metrics report marked, then the receivers' spectra."""
    fig, ax = figure(2, height=2.2)
    for k, run in enumerate(runs):
        rec = run.rec
        t0, t1 = run.scenario._window(run.spec)
        before = rec.time < max(t0, 0.2)                     # as ImpactHarshness.metrics
        inside = (rec.time >= t0) & (rec.time <= t1)
        for a, ch in zip(ax, ("Fz", "Fx"), strict=True):
            for j, c in enumerate(rec.meta["corners"]):
                d = rec[f"{ch}_{c}"] - rec[f"{ch}_{c}"][before].mean()
                a.plot(rec.time, 1e-3 * d, color=colour(k), ls=STYLES[j % 4], lw=0.8, label=c if k == 0 else None)
            for axle, pair in (("front", ("fl", "fr")), ("rear", ("rl", "rr"))):
                key = f"spindle_{ch.lower()}_peak_{axle}"
                if key in run.metrics:
                    d = np.array([rec[f"{ch}_{c}"] - rec[f"{ch}_{c}"][before].mean() for c in pair])
                    j, i = np.unravel_index(int(np.argmax(np.where(inside, np.abs(d), -1.0))), d.shape)
                    point(a, rec.time[i], 1e-3 * d[j, i], key, k, f"{axle} peak {q(run.metrics[key], 'N')}")
            a.axvspan(t0, t1, color=colour(k), alpha=0.07)
    label_panels(ax, ("dynamic Fz [kN]", "dynamic Fx [kN]"), "time [s]", loc="upper right", ncol=3)
    page.heading("Spindle forces over the cleat")
    page.figure("spindle_forces", fig, "spindle forces less their values before the cleat; shaded: the analysis window")
    receivers(page, runs)


def powertrain(page, runs):
    """Run-up: the firing order's amplitude at each receiver against engine speed (order cut),
    its peak marked; idle: the receivers' spectra with the firing frequency."""
    from ..nvh.modal import vehicle_modal_model
    from ..nvh.powertrain import crank_angle, engine_torque, firing_order, powertrain_receivers
    from ..nvh.receivers import RECEIVER_UNITS
    from ..nvh.report import order_cut
    signals, idle = [], runs[0].param("mode") == "idle"
    for run in runs:
        spec, rec = run.spec, run.rec
        model = vehicle_modal_model(spec)
        free = model.with_rigid_body(spec.chassis.sprung_mass, spec.chassis.inertia[0][0], spec.chassis.inertia[1][1])
        omega = np.full(len(rec), spec.body_modes.engine.idle_speed) if idle else rec["engine_speed"]
        torque = np.zeros(len(rec)) if idle else engine_torque(rec, spec)
        signals.append((powertrain_receivers(model, spec.body_modes, omega, torque, run.fs, idle=idle, free_body=free),
                        omega))
    order = firing_order(runs[0].spec.body_modes.engine.cylinders)
    if idle:
        f = order * runs[0].spec.body_modes.engine.idle_speed / (2 * np.pi)
        receivers(page, runs, [s for s, _ in signals], f_mark=f)
        return
    names = [n for n in RECEIVERS if n in signals[0][0]]
    fig, ax = figure(len(names), height=1.9)
    for k, (run, (sig, omega)) in enumerate(zip(runs, signals, strict=True)):
        sel = run.rec.time > run.rec.time[0] + 0.5              # as Powertrain.metrics
        rpm = omega * 60 / (2 * np.pi)
        theta = crank_angle(omega, run.fs)
        for a, name in zip(ax, names, strict=True):
            amp = order_cut(sig[name], run.fs, theta, order)[sel]
            a.plot(rpm[sel], amp, color=colour(k), lw=0.9, label=run.label)
            i = int(np.argmax(amp))
            point(a, rpm[sel][i], amp[i], f"{name}_order_peak", k, f"peak {q(amp[i], RECEIVER_UNITS[name])} "
                  f"at {rpm[sel][i]:.0f} rpm")
            a.set_ylabel(f"{name}\n[{RECEIVER_UNITS[name]}]", fontsize=8)
    for a in ax:
        legend(a, loc="upper left")
    ax[-1].set_xlabel("engine speed [rpm]")
    page.heading(f"Firing order ({order:g}) against engine speed")
    page.figure("orders", fig, "amplitude of the engine's firing order at the receivers (order cut, 2 Hz bandwidth)")


REPORTS = {"impact-harshness": impact_harshness, "shake": receivers, "road-noise": receivers, "powertrain": powertrain}
