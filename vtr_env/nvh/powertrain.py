"""Powertrain excitation of the body: the engine's firing-order torque on its mounts (arrays only).

A four-stroke engine of z cylinders fires z/2 times per crank revolution; its gas torque has
its strongest harmonic at that order k = z/2 (Heisler, *Advanced Vehicle Technology*, 2nd ed.
2002, ch. 1; Rahnejat, *Multi-body Dynamics: Vehicles, Machines and Mechanisms*, 1998,
ch. 9). The harmonic T_k(t) cos(k theta(t)) (theta the crank angle) reacts on the body about
the crank axis, taken longitudinal (x), through two roll-restraint mounts a lateral distance
d = y_left - y_right apart: F_left = -T/d, F_right = +T/d (body z). The mean torque comes
from the run (the driven wheels' torque through the gear and final drive), the harmonic's
amplitude is the spec's ratio ``torque_harmonic`` of it, or ``idle_torque_harmonic`` at idle.

The engine mounts are not coupled in the simulator: the body's response to them is
synthesised through its FRFs (one way: 50-300 Hz engine orders do not change the vehicle's
motion) and added to the simulated receivers (vtr_env.nvh.report, the ``powertrain``
procedure).
"""
from __future__ import annotations

import numpy as np

from .modal import ENGINE_MOUNTS, ModalModel
from .receivers import finish_receivers
from .tpa import synthesize
from .uff import frf_set_from_model


def firing_order(cylinders: int) -> float:
    """Firing events per crank revolution of a four-stroke engine [-]."""
    return cylinders / 2.0


def crank_angle(omega, fs: float) -> np.ndarray:
    """Crank angle [rad] from the engine speed [rad/s] sampled at fs [Hz] (trapezoidal)."""
    w = np.asarray(omega, dtype=float)
    return np.concatenate([[0.0], np.cumsum(0.5 * (w[1:] + w[:-1]) / fs)])


def engine_torque(rec, spec) -> np.ndarray:
    """Mean engine (source) torque [N m] of a run: the driven wheels' torque back through the
    gear, final drive and efficiency (behind a torque converter: its turbine's, the engine's times
    the converter's torque ratio)."""
    dl = spec.driveline
    wheels = sum(rec[f"drive_torque_{c}"] for c in ("fl", "fr", "rl", "rr"))
    if dl.engine is not None:
        ratios = np.array(dl.engine.gear_ratios) * dl.engine.final_drive
        gear = np.clip(np.round(rec["gear"]).astype(int) - 1, 0, len(ratios) - 1)
        return wheels / (ratios[gear] * dl.efficiency)
    return wheels / (dl.motor.gear_ratio * dl.efficiency)


def engine_mount_forces(omega, torque, fs: float, engine, idle: bool = False) -> np.ndarray:
    """(2, n) z forces [N] on the body at engine_left, engine_right from the firing-order torque."""
    k = firing_order(engine.cylinders)
    theta = crank_angle(omega, fs)
    amp = np.full(theta.shape, engine.idle_torque_harmonic) if idle else engine.torque_harmonic * np.asarray(torque)
    t_k = amp * np.cos(k * theta)
    d = engine.left[1] - engine.right[1]
    return np.array([-t_k / d, t_k / d])


def powertrain_receivers(model: ModalModel, body, omega, torque, fs: float, idle: bool = False,
                         free_body=None) -> dict[str, np.ndarray]:
    """Receiver signals (as vtr_env.nvh.receivers.receiver_signals) from the engine mounts alone,
    through the body's FRFs (``free_body``: the model with its rigid-body modes, default the
    elastic model)."""
    forces = engine_mount_forces(omega, torque, fs, body.engine, idle)
    free = free_body if free_body is not None else model
    outputs = [p for p in ("floor", "seat", "steering_wheel", "ear") if p in free.shapes]
    frfs = frf_set_from_model(free, outputs, ENGINE_MOUNTS, np.arange(0.05, fs / 2, 0.05))
    y = synthesize(frfs, forces, fs, pad=1.0)
    points = dict(zip(outputs, y))
    return finish_receivers(points, fs, body)


__all__ = ["firing_order", "crank_angle", "engine_torque", "engine_mount_forces", "powertrain_receivers"]
