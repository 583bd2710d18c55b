"""``vtr nvh RUN_DIR``: receiver spectra, path contributions per band and order cuts of a run.

Works from a run folder's files (``channels.parquet``, ``run.json`` with the vehicle spec, which
must have ``[body_modes]``). Writes into ``RUN_DIR/nvh/``:

* ``receivers.parquet``: one-sided PSDs [unit^2/Hz] of the receivers (floor, seat frame, seat
  surface, steering-wheel mount, steering wheel [m/s^2], ear [Pa]) from the simulated body
  motion; column ``frequency`` [Hz]; units in the column metadata. ``receivers.png`` plots them.
* ``contributions.csv``: per receiver body point (floor, seat frame ``seat``, steering-wheel mount
  ``steering_wheel``, ``ear``), octave band and path (the four suspension attachments, z force =
  spring + damper, its static part removed): the path's band r.m.s.
  [receiver unit] and its share of the band's mean square, ranked; ``contributions.png`` the
  ranked bars. The FRFs are the body's own (its elastic modes plus the rigid body's heave,
  roll and pitch, accelerance and noise transfer functions), or a UFF 58 file (``--frf``) whose
  outputs are receiver names and inputs the attachments fl, fr, rl, rr.
* ``orders.csv`` / ``orders.png``: order cuts (amplitude of engine orders against engine
  speed, by complex demodulation of the receivers along the engine angle), when the engine
  speed changes over the run by more than 20 %; with ``[body_modes.engine]`` the receivers
  include the engine mounts' firing-order forces (synthesised, vtr_env.nvh.powertrain), and
  ``campbell.png`` shows their spectrograms against engine speed with the order lines.
"""
from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np

from ..analysis import spectra
from .modal import MOUNTS, vehicle_modal_model
from .powertrain import crank_angle, engine_torque, powertrain_receivers
from .receivers import RECEIVER_UNITS, receiver_signals
from .tpa import path_contributions
from .uff import frf_set_from_model, read_frf58

OCTAVES = ((11.2, 22.4), (22.4, 44.7), (44.7, 89.1), (89.1, 178.0), (178.0, 355.0), (355.0, 708.0))
OCTAVE_LABELS = ("16", "31.5", "63", "125", "250", "500")
ORDERS = (0.5, 1.0, 1.5, 2.0, 3.0, 4.0)


def mount_forces(rec) -> np.ndarray:
    """(4, n) dynamic z forces [N] of the suspension on the body at fl, fr, rl, rr: spring (with
    stops and anti-roll bar) and damper, what drives the body modes in the simulator."""
    f = np.array([rec[f"spring_force_{c}"] + rec[f"damper_force_{c}"] for c in MOUNTS])
    return f - f[:, :1]


def order_cut(x, fs: float, angle, order: float, bandwidth: float = 2.0) -> np.ndarray:
    """Amplitude [unit] of order ``order`` of x along the shaft ``angle`` [rad]: x e^{-j k angle},
    low-passed (4th-order Butterworth, ``bandwidth`` [Hz], forwards and backwards), times 2."""
    from scipy import signal as ss
    z = np.asarray(x, float) * np.exp(-1j * order * np.asarray(angle, float))
    sos = ss.butter(4, bandwidth, fs=fs, output="sos")
    return 2.0 * np.abs(ss.sosfiltfilt(sos, z.real) + 1j * ss.sosfiltfilt(sos, z.imag))


def _campbell(plt, signals, fs, rpm, firing_order, path):
    """Spectrogram of each receiver against engine speed, with the engine-order lines (a Campbell
    diagram: orders are rays, resonances horizontal lines)."""
    names = [n for n in ("seat", "steering_wheel", "ear") if n in signals]
    fig, axes = plt.subplots(1, len(names), figsize=(4.2 * len(names), 4), squeeze=False)
    for a, name in zip(axes[0], names):
        sp = spectra.spectrogram(signals[name], fs, RECEIVER_UNITS[name], segment_duration=0.25, overlap=0.75)
        r = np.interp(sp.time, np.arange(rpm.size) / fs, rpm)
        keep = sp.frequency <= 300.0
        level = 10 * np.log10(np.maximum(sp.values[keep], 1e-30))
        a.pcolormesh(r, sp.frequency[keep], level, shading="nearest", cmap="magma", vmin=level.max() - 60)
        for k in (firing_order / 2, firing_order, 2 * firing_order):
            a.plot(r, k * r / 60, "w--", lw=0.7)
        a.set_xlabel("engine speed [rpm]")
        a.set_ylabel("frequency [Hz]")
        a.set_title(f"{name} [dB re 1 ({RECEIVER_UNITS[name]})^2/Hz]", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)


def nvh_report(run_dir: str | Path, frf: str | Path | None = None) -> dict:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import pyarrow as pa
    import pyarrow.parquet as pq

    from ..log import read_recording
    from ..vehicles import parse_vehicle
    run_dir = Path(run_dir)
    for need in ("channels.parquet", "run.json"):
        if not (run_dir / need).exists():
            raise ValueError(f"{run_dir}: no {need} (a folder written by vtr run)")
    rec = read_recording(run_dir / "channels.parquet")
    run = json.loads((run_dir / "run.json").read_text())
    spec = parse_vehicle(run["vehicle_spec"], f"{run_dir}/run.json")
    if spec.body_modes is None:
        raise ValueError(f"{run_dir}: vehicle {spec.name} has no [body_modes]: no structure-borne analysis")
    out = run_dir / "nvh"
    out.mkdir(exist_ok=True)
    t = rec.time
    fs = 1.0 / float(np.median(np.diff(t)))
    model = vehicle_modal_model(spec)
    sig = receiver_signals(rec, model, spec.body_modes)
    settle = t > t[0] + min(1.0, 0.2 * (t[-1] - t[0]))

    # receiver spectra
    seg = min(1.0, 0.25 * (t[-1] - t[0]))
    cols, fields = {}, []
    for name, x in sig.items():
        sp = spectra.psd(x[settle], fs, RECEIVER_UNITS[name], segment_duration=seg)
        cols.setdefault("frequency", sp.frequency)
        cols[name] = sp.values
    fields = [pa.field(k, pa.float64(), metadata={"unit": "Hz" if k == "frequency" else f"({RECEIVER_UNITS[k]})^2/Hz"})
              for k in cols]
    pq.write_table(pa.Table.from_arrays([pa.array(v) for v in cols.values()], schema=pa.schema(fields)),
                   out / "receivers.parquet")
    fig, ax = plt.subplots(2, 1, figsize=(8, 7), sharex=True)
    f = cols["frequency"]
    for name in sig:
        (ax[1] if name == "ear" else ax[0]).loglog(f[1:], cols[name][1:], label=name, lw=0.9)
    ax[0].set_ylabel("PSD [(m/s^2)^2/Hz]")
    ax[1].set_ylabel("PSD [Pa^2/Hz]")
    ax[1].set_xlabel("frequency [Hz]")
    for a, group in zip(ax, ([k for k in sig if k != "ear"], [k for k in sig if k == "ear"])):
        top = max([cols[k][1:].max() for k in group] + [1e-30])
        a.set_ylim(top * 1e-8, top * 3)                    # eight decades: the tick layout stays cheap
        a.grid(True, which="major", alpha=0.3)
        if group:
            a.legend(fontsize=8)
    ax[0].set_title(f"{run.get('scenario', '')} on {spec.name}: receivers")
    fig.tight_layout()
    fig.savefig(out / "receivers.png", dpi=90)
    plt.close(fig)

    # path contributions per octave band
    outputs = [p for p in ("floor", "seat", "steering_wheel", "ear") if p in model.shapes]
    free = model.with_rigid_body(spec.chassis.sprung_mass, spec.chassis.inertia[0][0], spec.chassis.inertia[1][1])
    if frf is not None:
        frfs = read_frf58(frf).select(inputs=MOUNTS)
        outputs = [o for o in frfs.outputs]
        source = str(frf)
    else:
        # 0.05 Hz lines: finer than the half-power bandwidth 2 zeta f of a 20 Hz mode with zeta = 0.01
        frfs = frf_set_from_model(free, outputs, MOUNTS, np.arange(0.05, fs / 2, 0.05))
        source = "the body's modal model (elastic modes and rigid body)"
    bands = [(lo, hi) for lo, hi in OCTAVES if hi < fs / 2]
    labels = OCTAVE_LABELS[:len(bands)]
    forces = mount_forces(rec)
    c = path_contributions(frfs, forces[:, settle], fs, bands)
    rows = []
    for o, name in enumerate(c.outputs):
        unit = frfs.units[o].rsplit("/", 1)[0].strip("()")
        for b, lab in enumerate(labels):
            for rank, (path, value) in enumerate(c.ranking(name, b), start=1):
                p = c.paths.index(path)
                rows.append({"receiver": name, "band_Hz": lab, "band_low_Hz": bands[b][0], "band_high_Hz": bands[b][1],
                             "rank": rank, "path": path, "rms": value, "unit": unit,
                             "share": float(c.share[o, p, b]), "band_total_rms": float(c.total[o, b])})
    with open(out / "contributions.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    fig, axes = plt.subplots(len(c.outputs), 1, figsize=(8, 2.4 * len(c.outputs)), squeeze=False)
    width = 0.8 / len(c.paths)
    for o, name in enumerate(c.outputs):
        a = axes[o, 0]
        for p, path in enumerate(c.paths):
            a.bar(np.arange(len(labels)) + (p - 1.5) * width, c.rms[o, p], width, label=path)
        a.plot(np.arange(len(labels)), c.total[o], "k_", ms=20, mew=2, label="total")
        a.set_yscale("log")
        top = max(float(c.rms[o].max()), float(c.total[o].max()), 1e-30)
        a.set_ylim(top * 1e-4, top * 2)
        unit = frfs.units[o].rsplit("/", 1)[0].strip("()")
        a.set_ylabel(f"{name} [{unit}]")
        a.set_xticks(np.arange(len(labels)), [f"{lab} Hz" for lab in labels])
        a.grid(True, axis="y", which="major", alpha=0.3)
    axes[0, 0].legend(fontsize=7, ncol=5)
    axes[0, 0].set_title("path contributions per octave band (band r.m.s.)")
    fig.tight_layout()
    fig.savefig(out / "contributions.png", dpi=90)
    plt.close(fig)

    # order cuts
    omega = rec["engine_speed"]
    order_note = None
    moving = omega[settle]
    if moving.size and moving.max() > 1.2 * max(moving.min(), 1e-9) and moving.min() > 10.0:
        angle = crank_angle(omega, fs)
        rpm = omega * 60 / (2 * np.pi)
        total = dict(sig)
        if spec.body_modes.engine is not None:    # the engine mounts' part, synthesised (vtr_env.nvh.powertrain)
            pt = powertrain_receivers(model, spec.body_modes, omega, engine_torque(rec, spec), fs, free_body=free)
            total = {k: v + pt[k] for k, v in sig.items() if k in pt}
            _campbell(plt, total, fs, rpm, spec.body_modes.engine.cylinders / 2, out / "campbell.png")
        order_rows = []
        fig, axes = plt.subplots(len(total), 1, figsize=(8, 2.2 * len(total)), sharex=True, squeeze=False)
        for k, (name, x) in enumerate(total.items()):
            for order in ORDERS:
                amp = order_cut(x, fs, angle, order)
                axes[k, 0].plot(rpm[settle], amp[settle], lw=0.8, label=f"order {order:g}")
                step = max(1, int(fs / 20))
                order_rows += [{"receiver": name, "order": order, "engine_speed_rpm": float(r_), "amplitude": float(a_),
                                "unit": RECEIVER_UNITS[name]} for r_, a_ in zip(rpm[settle][::step], amp[settle][::step])]
            axes[k, 0].set_ylabel(f"{name} [{RECEIVER_UNITS[name]}]")
            axes[k, 0].grid(True, alpha=0.3)
        axes[0, 0].legend(fontsize=7, ncol=3)
        axes[-1, 0].set_xlabel("engine speed [rpm]")
        fig.tight_layout()
        fig.savefig(out / "orders.png", dpi=90)
        plt.close(fig)
        with open(out / "orders.csv", "w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=list(order_rows[0]))
            w.writeheader()
            w.writerows(order_rows)
    else:
        order_note = "no order cuts: the engine speed does not change by 20 % over the run"
    summary = {
        "receivers_rms": {k: float(spectra.rms(v[settle] - v[settle].mean())) for k, v in sig.items()},
        "units": {k: RECEIVER_UNITS[k] for k in sig},
        "frf_source": source,
        "top_path_per_band": {name: {lab: c.ranking(name, b)[0][0] for b, lab in enumerate(labels)} for name in c.outputs},
        "orders": order_note or "orders.csv",
    }
    (out / "summary.json").write_text(json.dumps(summary, indent=2))
    return {"folder": str(out), **summary}


__all__ = ["nvh_report", "mount_forces", "order_cut"]
