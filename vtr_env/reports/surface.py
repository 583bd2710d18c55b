"""Reports of the procedures on real surfaces (vtr_env.scenarios.surface): ABS braking (the
braking report and the friction the road gave each tire), the wet steady-state circle (the ISO
4138 report and the friction against lateral acceleration) and the hydroplaning test (spin-down
and friction per wheel against speed, the onset speeds and the model's hydroplaning speeds).

The friction drawn is the recording's ``friction_<corner>``: the road's factor on the tire's
own friction (vtr_env.road.grip: mu_patch on a dry road, mu_patch W(S) H(V) on a wet one)."""
from __future__ import annotations

from dataclasses import replace

import numpy as np

from ..road.grip import lift_factor
from ..road.surface import surface_friction
from ..road.texture import SURFACES, texture_mpd
from ..scenarios.surface import Hydroplaning
from .common import KMH, colour, figure, gid, legend, vline
from .handling import steady_state
from .longitudinal import braking

STYLES = ("-", "--", "-.", ":")
MU_LABEL = "road friction factor\nmu_road [-]"


def _friction(ax, run, k, x, sel):
    """friction_<corner> of every wheel against x (over the samples ``sel``)."""
    rec = run.rec
    for j, c in enumerate(rec.meta["corners"]):
        ax.plot(x, rec[f"friction_{c}"][sel], color=colour(k), ls=STYLES[j % 4], lw=0.9,
                label=c if k == 0 else None)


def _surface_text(run) -> str:
    """The surface and its water film, as run."""
    def one(surface, water):
        mu, texture = surface_friction(surface)
        mpd = f", MPD {1e3 * texture_mpd(texture):.2g} mm" if texture in SURFACES else ""
        wet = f", water film {1e3 * water:.3g} mm" if water > 0 else ", dry"
        return f"{surface} (dry friction factor {mu:.3g}{mpd}{wet})"
    text = one(run.param("surface"), run.param("water"))
    if run.param("right_surface") is not None:
        text = f"left {text}, right {one(run.param('right_surface'), run.param('right_water'))}"
    return f"`{run.label}`: {text}"


def _friction_figure(page, runs, abscissa, xlabel, caption, mark=None):
    """The friction factor per wheel of every run against ``abscissa(run)`` -> (x, selected
    samples), the dry levels, ``mark(ax, run, k)`` and the surface's description per run."""
    fig, ax = figure(1, height=2.6)
    for k, run in enumerate(runs):
        x, sel = abscissa(run)
        _friction(ax[0], run, k, x, sel)
        _dry_levels(ax[0], run, k)
        if mark is not None:
            mark(ax[0], run, k)
        page.text(_surface_text(run) + ".")
    ax[0].set_xlabel(xlabel)
    ax[0].set_ylabel(MU_LABEL)
    legend(ax[0], ncol=3)
    page.figure("surface_friction", fig, caption)


def _dry_levels(ax, run, k):
    """The surfaces' dry friction factors mu_patch (the level a wet road's W(S) H(V) scales)."""
    for name, key in (("dry_friction", "surface"), ("right_dry_friction", "right_surface")):
        if run.param(key) is not None:
            mu = surface_friction(run.param(key))[0]
            ax.axhline(mu, color=colour(k), ls=":", lw=1.0, gid=gid(name, k),
                       label=f"{'right, ' if key[0] == 'r' else ''}dry: {mu:.3g}")


def surface_braking(page, runs):
    """The braking report of the run (stopping distance, MFDD, slip, deviations), then the
    friction factor per wheel against the time from brake application with the surfaces' dry
    levels."""
    braking(page, [replace(run, scenario=run.scenario._braking()) for run in runs])
    page.heading("Road friction")

    def against_time(run):
        sel = run.rec.time >= run.scenario._braking().brake_onset - 1e-9
        return run.rec.time[sel] - run.rec.time[sel][0], sel
    _friction_figure(page, runs, against_time, "time from brake application [s]",
                     "the road's friction factor at each tire (1: the tire's test surface, dry); a water film "
                     "lowers it with the slip speed and the forward speed (vtr_env.road.grip)")


def wet_steady_state(page, runs):
    """The ISO 4138 steady-state report, then the friction factor per wheel against the
    lateral acceleration with the maximum lateral acceleration marked."""
    steady_state(page, runs)
    page.heading("Road friction on the wet circle")

    def against_ay(run):
        sel = run.rec.time > run.param("settle_time")
        return np.abs(run.rec["ay"][sel]), sel

    def mark(ax, run, k):
        if "max_lateral_acceleration" in run.metrics:
            a = run.metrics["max_lateral_acceleration"]
            vline(ax, a, "max_lateral_acceleration", k, f"max lateral acceleration {a:.4g} m/s^2", style="--")
    _friction_figure(page, runs, against_ay, "|lateral acceleration| [m/s^2]",
                     "the road's friction factor at each tire over the ramp: the wet road's W(S) falls as the "
                     "tires' slip speed grows with the lateral acceleration", mark)


def hydroplaning(page, runs):
    """Spin-down (slip ratio in the water) and the friction factor per wheel against the
    forward speed, the 10 % criterion and the onset speed the metrics report, the model's
    H(V) line mu_patch H(V) at zero slip speed with its Vp, and Horne's and Gallaway's
    hydroplaning speeds."""
    page.heading("Hydroplaning")
    for run in runs:
        page.text(f"{_surface_text(run)} from x = {Hydroplaning.WATER_X:g} m, {run.param('propulsion')}.")
    fig, ax = figure(2, height=2.6)
    lines = (("horne_speed", "Horne (NASA TN D-2056)", "-."), ("gallaway_speed", "Gallaway (FHWA-RD-79-31)", ":"),
             ("hydroplaning_speed", "the model's Vp", "--"))
    for k, run in enumerate(runs):
        rec, m, c = run.rec, run.metrics, colour(k)
        v = rec["vx"] * KMH
        wet = rec.wheel("contact_x") >= Hydroplaning.WATER_X
        slip = np.where(wet, rec.wheel("slip_ratio"), np.nan)
        for j, corner in enumerate(rec.meta["corners"]):
            ax[0].plot(v, slip[:, j], color=c, ls=STYLES[j % 4], lw=0.9, label=corner if k == 0 else None)
        _friction(ax[1], run, k, v, slice(None))
        mu = surface_friction(run.param("surface"))[0]
        if "hydroplaning_speed" in m:
            vv = np.linspace(0.0, max(v.max(), 1.2 * m["hydroplaning_speed"] * KMH), 200)
            ax[1].plot(vv, [mu * lift_factor(x / KMH, m["hydroplaning_speed"]) for x in vv], color=c, lw=2.0,
                       alpha=0.5, gid=gid("lift_factor", k), label="mu_patch H(V) (zero slip speed)")
        for key, what, style in lines:
            if key in m:
                vline(ax[1], m[key] * KMH, key, k, f"{what}: {m[key] * KMH:.4g} km/h", style=style)
        for key, what in (("spin_down_speed", "spin-down"), ("spin_up_speed", "spin-up")):
            if key in m:
                for a in ax:
                    vline(a, m[key] * KMH, key, k, f"{what} onset {m[key] * KMH:.4g} km/h" if a is ax[0] else None,
                          style="-")
        if wet.any():
            ax[0].axvline(v[int(np.argmax(wet.any(axis=1)))], color=c, lw=0.6, alpha=0.5)
    for s in (-Hydroplaning.SPIN, Hydroplaning.SPIN):
        ax[0].axhline(s, color="r", ls=":", lw=0.8, gid="spin_criterion",
                      label="10 % spin-down / spin-up" if s < 0 else None)
    ax[0].set_ylabel("slip ratio in the\nwater [-]")
    ax[1].set_ylabel(MU_LABEL)
    ax[1].set_xlabel("forward speed [km/h]")
    for a in ax:
        legend(a, loc="lower left", ncol=2)
    page.figure("hydroplaning", fig, "slip ratio of the wheels in the water and the road's friction factor against "
                "speed (thin line: the first wheel enters the water); onset at 10 % spin-down of a free wheel "
                "(spin-up of a driven one); the model's hydroplaning speeds")


REPORTS = {"surface-braking": surface_braking, "wet-steady-state-circle": wet_steady_state,
           "hydroplaning": hydroplaning}
