"""A vehicle's sources from its logged run (a Recording: positions, speeds, wheel loads, slips, spin,
gear, throttle), never from the live simulator step.

Per-vehicle acoustic data (``VehicleAcoustics``) that the vehicle spec does not carry: powertrain kind
and cylinders, source positions and the interior insertion losses. Insertion losses are typical values
of passenger-car bodies (mass-law rise of about 6 dB per octave from 100 Hz, limited by leaks and
glazing above 2 kHz; cf. Harrison, *Vehicle Refinement* (2004) ch. 3 and 7): stated estimates.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .sources import (aero, cavity_frequency, cnossos_propulsion, cnossos_rolling, engine_orders, energy_sum,
                      motor_orders, octaves_to_thirds, squeal, texture_tyre_road)
from .synthesis import BANDS, Source, Tone

TYRE_SOURCE_HEIGHT = 0.05   # [m] above the contact point (CNOSSOS-EU source height)


def _il_curve(l100: float, slope_per_octave: float, cap: float):
    """Insertion loss [dB]: l100 at 100 Hz, rising slope_per_octave, at most cap."""
    def il(f):
        f = np.maximum(np.asarray(f, float), 10.0)
        return np.clip(l100 + slope_per_octave * np.log2(f / 100.0), 5.0, cap)
    return il


@dataclass(frozen=True)
class VehicleAcoustics:
    """Acoustic data of one vehicle. Offsets [m] from the CG in vehicle axes (x forward, y left), heights
    above the road; insertion loss IL(f) [dB] from 1 m outside each source to the driver's ear."""
    cylinders: int = 4
    powertrain_offset: tuple[float, float] = (1.5, 0.0)
    powertrain_height: float = 0.5
    aero_offset: tuple[float, float] = (0.3, 0.0)
    aero_height: float = 1.1
    rim_radius: float | None = None      # [m]; default unloaded radius - 0.55 width (aspect 55 %)
    cnossos_category: int = 1
    insertion_loss: dict = field(default_factory=lambda: {
        "tyre": _il_curve(18.0, 5.0, 42.0), "powertrain": _il_curve(20.0, 5.0, 45.0),
        "aero": _il_curve(12.0, 4.0, 32.0)})


VEHICLE_ACOUSTICS = {
    "sedan": VehicleAcoustics(cylinders=6, powertrain_offset=(1.4, 0.0)),        # E30 320i: M20B20 inline six
    "van": VehicleAcoustics(cylinders=4, powertrain_offset=(-1.6, 0.0), cnossos_category=1),  # T3: rear flat four
    "hmmwv": VehicleAcoustics(cylinders=8, powertrain_offset=(1.8, 0.0), powertrain_height=0.8,
                              aero_height=1.5, cnossos_category=2),            # 6.5 L V8 diesel, > 3.5 t class
}


def acoustics_for(spec) -> VehicleAcoustics:
    return VEHICLE_ACOUSTICS.get(spec.name, VehicleAcoustics())


def engine_rpm(rec) -> np.ndarray:
    """Engine or motor speed [rpm] of a run (its ``engine_speed`` channel: what the driveline used)."""
    return rec["engine_speed"] * 60 / (2 * np.pi)


def _body_point(rec, offset, height):
    yaw = rec["yaw"]
    dx, dy = offset
    return np.column_stack([rec["x"] + np.cos(yaw) * dx - np.sin(yaw) * dy,
                            rec["y"] + np.sin(yaw) * dx + np.cos(yaw) * dy, np.full(len(rec), height)])


def _cavity_model(spec, ac, temperature_c):
    """The cavity tone pair of a tyre: f(fz [N], v [m/s], spin [rad/s]) -> (lower, upper) [Hz]
    arrays. A Magic Formula tyre takes its own cavity (vtr_env.tire.cavity: the annular duct of its
    .tir geometry, split by the mean wheel load and by rotation); a physical tyre the closed form
    c / (2 pi R_mean) of its radius and width, split by +- the wheel's revolutions per second."""
    if spec.tire.model == "mf":
        from ..tire import make_tire
        from ..tire.cavity import cavity_modes
        tire = make_tire(spec.tire)
        kelvin = temperature_c + 273.15

        def tones(fz, v, spin):
            loaded = fz[fz > 0]
            load = float(loaded.mean()) if loaded.size else 0.0
            grid = np.linspace(0.0, max(float(v.max()), 1.0), 17)      # the modes are smooth in speed
            modes = [cavity_modes(tire, load, s, kelvin) for s in grid]
            return tuple(np.interp(v, grid, [m[k] for m in modes]) for k in ("backward", "forward"))
        return tones
    tire = spec.tire
    f_cav = cavity_frequency(tire.unloaded_radius, ac.rim_radius or (tire.unloaded_radius - 0.55 * tire.width),
                             temperature_c)
    return lambda fz, v, spin: (f_cav - np.abs(spin) / (2 * np.pi), f_cav + np.abs(spin) / (2 * np.pi))


def vehicle_sources(rec, spec, *, tyre_model: str = "cnossos", texture=None, temperature_c: float = 20.0,
                    engine_on: bool = True, stride: int = 10, acoustics: VehicleAcoustics | None = None,
                    cavity: bool = True) -> list[Source]:
    """Sources of a logged run: one per tyre at its contact point (rolling noise from ``tyre_model``
    "cnossos" (a quarter of the vehicle's CNOSSOS-EU rolling noise each) or "texture" (the texture-driven
    model with ``texture``), the cavity tone, squeal), the powertrain (CNOSSOS-EU propulsion noise plus
    engine or motor orders; none when ``engine_on`` is False, as in a coast-by) and the aero source.
    ``stride``: every stride-th logged step is used (the sources change slowly)."""
    ac = acoustics or acoustics_for(spec)
    sel = slice(None, None, max(1, int(stride)))
    t = rec.time[sel]
    v = np.maximum(np.abs(rec["vx"][sel]), 0.0)
    v_lim = np.clip(v, 20 / 3.6, 130 / 3.6)            # CNOSSOS-EU inside its range; see the check below
    if tyre_model not in ("cnossos", "texture"):
        raise ValueError(f"tyre_model = {tyre_model!r}: allowed is one of cnossos, texture")
    cavity_tones = _cavity_model(spec, ac, temperature_c) if cavity else None
    out = []
    fade = np.clip((v - 1.0) / 4.0, 0.0, 1.0)           # sources fade out below 5 m/s (-inf at standstill)
    fade_db = 10 * np.log10(np.maximum(fade, 1e-10))
    for c in rec.meta["corners"]:
        pos = np.column_stack([rec[f"contact_x_{c}"][sel], rec[f"contact_y_{c}"][sel],
                               rec[f"contact_z_{c}"][sel] + TYRE_SOURCE_HEIGHT])
        fz = rec[f"Fz_{c}"][sel]
        if tyre_model == "texture":
            lw = texture_tyre_road(np.clip(v, 10 / 3.6, 200 / 3.6), fz, texture, width, temperature_c=temperature_c)
        else:
            lw = octaves_to_thirds(cnossos_rolling(v_lim, ac.cnossos_category, temperature_c)) - 10 * np.log10(4)
            lw = np.where((fz < 50.0)[:, None], -100.0, lw)
        lw = lw + fade_db[:, None]
        tones = []
        if cavity_tones is not None:
            for f, name in zip(cavity_tones(fz, v, rec[f"spin_{c}"][sel]), ("cavity_-", "cavity_+"), strict=True):
                k = int(np.argmin(np.abs(BANDS - np.median(f))))
                tones.append(Tone(f, lw[:, k] - 13.0, name))
        for i, (f, lv) in enumerate(squeal(rec[f"slip_ratio_{c}"][sel], rec[f"slip_angle_{c}"][sel], v)):
            if np.any(lv > 0):
                tones.append(Tone(f, lv, f"squeal_{i + 1}"))
        out.append(Source(f"tyre_{c}", "tyre", t, pos, lw, tones))
    if engine_on:
        rpm = engine_rpm(rec)[sel]
        thr = rec["throttle"][sel]
        prop = octaves_to_thirds(cnossos_propulsion(v_lim, ac.cnossos_category))
        prop += 10 * np.log10(0.3 + 0.7 * np.clip(thr, 0, 1))[:, None]      # load: -5 dB coasting in gear
        orders = (motor_orders(rpm, thr) if spec.driveline.motor is not None
                  else engine_orders(rpm, thr, ac.cylinders))
        tones = [Tone(f, lv, f"order_{i + 1}") for i, (f, lv) in enumerate(orders)]
        out.append(Source("powertrain", "powertrain", t, _body_point(rec, ac.powertrain_offset, ac.powertrain_height)[sel],
                          prop, tones))
    out.append(Source("aero", "aero", t, _body_point(rec, ac.aero_offset, ac.aero_height)[sel], aero(v)))
    return out


def total_power_a(sources: list[Source]) -> np.ndarray:
    """A-weighted total sound power [dB(A) re 1 pW] of the band noise of all sources vs their time."""
    from ..analysis.spectra import a_weighting
    aw = a_weighting(BANDS)
    tot = [s.band_level + aw for s in sources if s.band_level is not None]
    return 10 * np.log10(np.sum([np.sum(10 ** (x / 10), axis=1) for x in tot], axis=0))


__all__ = ["VehicleAcoustics", "VEHICLE_ACOUSTICS", "acoustics_for", "engine_rpm", "vehicle_sources",
           "total_power_a", "energy_sum"]
