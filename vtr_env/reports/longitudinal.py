"""Reports of straight-line braking (uniform, split-mu, mu-jump; straight or in a turn) and
acceleration: speed against distance and time, per-wheel slip, yaw and lateral deviation."""
from __future__ import annotations

import math

import numpy as np

from .common import KMH, colour, figure, gid, label_panels, point, q, vline

RAD = math.degrees(1.0)
STYLES = ("-", "--", "-.", ":")


def _distance(x, y):
    return np.r_[0.0, np.cumsum(np.hypot(np.diff(x), np.diff(y)))]


def _wheels(ax, run, t, sel, k, quantity):
    rec = run.rec
    for j, corner in enumerate(rec.meta["corners"]):
        ax.plot(t, rec[f"{quantity}_{corner}"][sel], color=colour(k), ls=STYLES[j % 4], lw=0.9,
                label=corner if k == 0 else None)


def _label(ax, since: str):
    """The five panels' labels (distance; then time, sharing its axis): ``since`` e.g. "from brake
    application "."""
    ax[0].set_xlabel(f"distance {since}[m]")
    for a in ax[1:]:
        a.sharex(ax[1])
    label_panels(ax, ("speed [km/h]", "speed [km/h]", "slip ratio [-]", "yaw deviation [deg]",
                      "lateral\ndisplacement [m]"), f"time {since}[s]", loc="upper right")


def _deviations(ax, k, t, yaw_dev, lateral, mark_lateral, end=None):
    """Yaw deviation [rad] and lateral displacement [m] against t on panels 3 and 4, their largest
    magnitudes (within the first ``end`` samples) marked."""
    c = colour(k)
    ax[3].plot(t, RAD * yaw_dev, color=c)
    i = int(np.argmax(np.abs(yaw_dev[:end])))
    point(ax[3], t[i], RAD * yaw_dev[i], "yaw_deviation", k, f"max {RAD * abs(yaw_dev[i]):.3g} deg")
    ax[4].plot(t, lateral, color=c)
    if mark_lateral:
        i = int(np.argmax(np.abs(lateral[:end])))
        point(ax[4], t[i], lateral[i], "lateral_deviation", k, f"max {q(abs(lateral[i]), 'm')}")


def _surface(ax, run):
    if run.param("surface") == "mu-jump":
        ax.axvline(run.param("jump_distance"), color="k", lw=0.8, ls="-.",
                   label=f"friction {run.param('mu_high'):g} -> {run.param('mu_low'):g}")


def braking(page, runs):
    """Speed against distance (stopping distance marked) and against time (the mean fully
    developed deceleration's line over 80 % to 10 % of the initial speed, ECE R13-H), the
    wheels' slip ratios, the yaw deviation from the unbraked path and the lateral deviation."""
    fig, ax = figure(5, height=1.9, sharex=False)
    for k, run in enumerate(runs):
        rec, c, m = run.rec, colour(k), run.metrics
        t_b = run.scenario.brake_onset
        sel = rec.time >= t_b - 1e-9                         # as Braking.metrics
        t, v = rec.time[sel] - t_b, rec["speed"][sel]
        d = _distance(rec["x"][sel], rec["y"][sel])
        ax[0].plot(d, KMH * v, color=c, label=run.label)
        if "stopping_distance" in m:
            vline(ax[0], m["stopping_distance"], "stopping_distance", k, f"stopping distance {q(m['stopping_distance'], 'm')}")
        ax[1].plot(t, KMH * v, color=c)
        band = (v <= 0.8 * v[0]) & (v >= 0.1 * v[0])
        if "mean_deceleration" in m:
            slope, icpt = np.polyfit(t[band], v[band], 1)
            ends = t[band][[0, -1]]
            ax[1].plot(ends, KMH * (icpt + slope * ends), color=c, lw=3, alpha=0.6, gid=gid("mean_deceleration", k),
                       label=f"MFDD {q(-slope, 'm/s^2')} (80 % to 10 % of the initial speed)")
        _wheels(ax[2], run, t, sel, k, "slip_ratio")
        stop = int(np.argmax(v < 0.1)) + 1 if np.any(v < 0.1) else len(v)     # up to the standstill
        yaw, r = rec["yaw"][sel][:stop], rec["yaw_rate"][sel][:stop]
        dev = yaw - (yaw[0] + r[0] * t[:stop])               # from the yaw the unbraked turn would have
        _deviations(ax, k, t[:stop], dev, rec["y"][sel][:stop] - rec["y"][sel][0], "lateral_deviation" in m)
        _surface(ax[0], run)
    _label(ax, "from brake application ")
    page.heading("Braking")
    page.figure("braking", fig, "speed against distance and time (thick: the MFDD line), slip ratio per wheel, yaw "
                "deviation from the path of the unbraked vehicle, lateral displacement")


def acceleration(page, runs):
    """Speed against distance and time (the end speed reached marked), the wheels' slip ratios
    (drive slip, its peak above 3 m/s marked), yaw and lateral deviation."""
    fig, ax = figure(5, height=1.9, sharex=False)
    for k, run in enumerate(runs):
        rec, c, m = run.rec, colour(k), run.metrics
        t, v = rec.time, rec["vx"]
        sel = np.ones(len(t), dtype=bool)
        d = _distance(rec["x"], rec["y"])
        ax[0].plot(d, KMH * v, color=c, label=run.label)
        ax[1].plot(t, KMH * v, color=c)
        if "time_to_end_speed" in m:
            vline(ax[0], m["distance_to_end_speed"], "distance_to_end_speed", k,
                  f"end speed after {q(m['distance_to_end_speed'], 'm')}")
            point(ax[1], m["time_to_end_speed"], KMH * run.param("end_speed"), "time_to_end_speed", k,
                  f"end speed after {q(m['time_to_end_speed'], 's')}")
        _wheels(ax[2], run, t, sel, k, "slip_ratio")
        end = int(np.searchsorted(t, m.get("time_to_end_speed", t[-1]))) + 1
        slip = rec.wheel("slip_ratio")[:end]
        rolling = v[:end] > 3.0                              # as Acceleration.metrics
        if rolling.any():
            i, j = np.unravel_index(int(np.argmax(np.where(rolling[:, None], slip, -np.inf))), slip.shape)
            point(ax[2], t[i], slip[i, j], "peak_drive_slip", k, f"peak {slip[i, j]:.3g} ({rec.meta['corners'][j]})")
        _deviations(ax, k, t, rec["yaw"] - rec["yaw"][0], rec["y"] - rec["y"][0], True, end)
        _surface(ax[0], run)
    _label(ax, "")
    page.heading("Acceleration")
    page.figure("acceleration", fig, "speed against distance and time, slip ratio per wheel, yaw and lateral deviation "
                "up to the end speed")


REPORTS = {"braking": braking, "acceleration": acceleration}
