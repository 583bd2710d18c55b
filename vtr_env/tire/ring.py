"""Rigid-ring (belt) parameters of a tire from its .tir file, after MF-Swift.

The belt is a rigid ring of mass m_b, diametral inertia I_bx and polar inertia I_by, joined to
the rim by the sidewalls: springs and dampers in six directions, in-plane (longitudinal x and
vertical z, wind-up theta about the spin axis) and out-of-plane (lateral y, yaw psi and camber
gamma about the diametral axes). Between the ring and the road sit the residual (tread)
springs and the contact-patch slip model. Sources: Pacejka, *Tire and Vehicle Dynamics*, 3rd
ed. (2012), ch. 9 (§9.2 the contact-patch slip model and the residual stiffness, §9.3 the
rigid ring); Zegelaar (TU Delft thesis 1998, in-plane), Maurice (TU Delft thesis 2000,
out-of-plane); Schmeitz & Versteden, Tire Sci. Technol. 37(3) 2009 (MF-Swift 6.1, its
.tir keys).

From the file ([STRUCTURAL], [INERTIA]; frequencies undamped, with the rim fixed and the tire
free):
* FREQ_LONG is the in-plane translational belt mode; the vertical mode is taken equal
  (the sidewall is isotropic in the wheel plane):  k_x = k_z = m_b (2 pi FREQ_LONG)^2;
* FREQ_LAT, the lateral translation:               k_y = m_b (2 pi FREQ_LAT)^2;
* FREQ_YAW, the yaw and camber rotations (one degenerate pair of the axisymmetric ring about
  its diametral axes):                             k_psi = k_gamma = I_bx (2 pi FREQ_YAW)^2;
* FREQ_WINDUP, the rotation about the spin axis:   k_theta = I_by (2 pi FREQ_WINDUP)^2;
* DAMP_LONG/LAT/YAW/WINDUP are damping ratios of those modes: c = 2 zeta sqrt(k m).
* DAMP_RESIDUAL and DAMP_VLOW [s] are the residual (contact-patch) dampings as fractions of
  the residual stiffnesses: c_r = (DAMP_RESIDUAL + w DAMP_VLOW) k_r, w fading from 1 at
  standstill to 0 at VXLOW (0.5 (1 + cos(pi |Vx| / VXLOW))).
* The residual stiffnesses follow from the file's overall (standing-tire) stiffnesses with
  the sidewall in series, at the wheel load Fz and loaded radius R_l of the moment:
      1/C_x = 1/k_x + R_l^2/k_theta + 1/k_cx     C_x = LONGITUDINAL_STIFFNESS (PCFX1..3)
      1/C_y = 1/k_y + R_l^2/k_gamma + 1/k_cy     C_y = LATERAL_STIFFNESS (PCFY1..3)
      1/C_psi = 1/k_psi + 1/k_cpsi               C_psi = YAW_STIFFNESS (1 + PCMZ1 dpi)
      rho(Fz) = Fz/k_z + rho_r(Fz)               the MF load-deflection law (Q_FZ1, Q_FZ2 ...)
  so the steady state of the ring tire is the plain Magic Formula tire's (the same forces at
  the same slips, the same overall deflection), and its contact-patch relaxation lengths
  sigma_c = K/k_c together with the sidewall compliance give the plain tire's K/C.
  A file whose ring is softer than its overall stiffness allows has no positive residual
  stiffness: that is an error naming the keys.

Missing inertias are derived (as TNO's documentation asks the user to state): BELT_MASS from
MBELT (the PAC2002 key) when positive, else 0.75 x MASS ([INERTIA]; the ratio of the MF-Swift
example data, 7 kg of 9.3 kg in PacejkaBook_Defaults.tir); BELT_IYY and BELT_IXX as a thin
cylindrical shell of radius UNLOADED_RADIUS and width WIDTH: I_by = m_b R0^2,
I_bx = m_b (R0^2/2 + WIDTH^2/12) (for PacejkaBook_Defaults.tir 0.69 and 0.37 kg m^2 against
the file's 0.60 and 0.34). Q_BVX and Q_BVT (load and speed influence on the in-plane sidewall
stiffnesses) are read, and must be 0: their TNO equations are not public, so a file that
sets them is an error rather than a guess.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

from .tir import TirError, TirFile

STRUCTURAL_KEYS = ("FREQ_LONG", "FREQ_LAT", "FREQ_YAW", "FREQ_WINDUP", "LONGITUDINAL_STIFFNESS",
                   "LATERAL_STIFFNESS", "YAW_STIFFNESS")
BELT_MASS_FRACTION = 0.75      # BELT_MASS / MASS when the file gives neither BELT_MASS nor MBELT


@dataclass(frozen=True)
class RingParameters:
    """Belt ring of one tire (SI units; see the module docstring for every relation)."""

    mass: float                  # m_b [kg]
    ixx: float                   # I_bx, diametral [kg m^2]
    iyy: float                   # I_by, polar [kg m^2]
    freq_long: float             # [Hz], rim fixed, undamped
    freq_lat: float
    freq_yaw: float
    freq_windup: float
    damp_long: float             # damping ratios [-]
    damp_lat: float
    damp_yaw: float
    damp_windup: float
    damp_residual: float         # [s]
    damp_vlow: float             # [s]
    derived: tuple[str, ...] = ()   # how missing values were obtained (one sentence each)
    step: float = 0.0            # [s] the simulator step the modes are matched to (0: continuous; for_step)

    @property
    def k_x(self) -> float:
        """In-plane translational sidewall stiffness, x and z [N/m]."""
        return self.mass * (2 * math.pi * self.freq_long) ** 2

    @property
    def k_y(self) -> float:
        return self.mass * (2 * math.pi * self.freq_lat) ** 2

    @property
    def k_tilt(self) -> float:
        """Yaw and camber sidewall stiffness [N m/rad]."""
        return self.ixx * (2 * math.pi * self.freq_yaw) ** 2

    @property
    def k_windup(self) -> float:
        return self.iyy * (2 * math.pi * self.freq_windup) ** 2

    def damping(self, k: float, inertia: float, zeta: float) -> float:
        return 2.0 * zeta * math.sqrt(k * inertia)

    @property
    def c_x(self) -> float:
        return self.damping(self.k_x, self.mass, self.damp_long)

    @property
    def c_y(self) -> float:
        return self.damping(self.k_y, self.mass, self.damp_lat)

    @property
    def c_tilt(self) -> float:
        return self.damping(self.k_tilt, self.ixx, self.damp_yaw)

    @property
    def c_windup(self) -> float:
        return self.damping(self.k_windup, self.iyy, self.damp_windup)

    def for_step(self, h: float) -> "RingParameters":
        """The ring whose modes, integrated by the simulator at step h [s], are the file's.

        The simulator applies the sidewall explicitly (vtr_env.sim.kernel._sidewall): a belt mode
        of inertia m, stiffness k and damping c on the fixed rim steps as v' = v - h (k q + c v)/m,
        q' = q + h v', whose poles r exp(+-i theta) have r^2 = 1 - h c/m and
        2 r cos(theta) = 2 - h c/m - h^2 k/m; they are not exp(s h) of the continuous mode
        s = -zeta w +- i w sqrt(1 - zeta^2) (the 80 Hz mode rings 2.2 % high at 1 ms, 7.2 % at 2 ms). Matched poles:
        with r = exp(-zeta w h), theta = w sqrt(1 - zeta^2) h,
            c/m = (1 - r^2)/h,   k/m = (1 + r^2 - 2 r cos(theta)) / h^2,
        the frequencies and damping ratios returned are those of this k and c (translation and
        wind-up; the tilt's stay the file's, the kernel matches them with the spinning belt's
        gyroscopic coupling), so that the free decay in the simulator has the file's FREQ_* and
        DAMP_* at any step (the stiffness falls by 4.0 % at 1 ms and 11.7 % at 2 ms for 80 Hz). The
        residual (contact-patch) stiffnesses are derived from these sidewall stiffnesses, so the
        tire's overall stiffnesses stay the file's."""
        if not 0.0 < h <= 0.01:
            raise ValueError(f"timestep {h} s is outside 0 .. 0.01 s")
        modes = {}
        for name in ("long", "lat", "yaw", "windup"):
            f, zeta = getattr(self, f"freq_{name}"), getattr(self, f"damp_{name}")
            w = 2.0 * math.pi * f
            if w * h > MAX_MODE_STEP:
                raise ValueError(f"timestep {h} s: the rigid ring's FREQ_{name.upper()} = {f:g} Hz needs a step of at "
                                 f"most {MAX_MODE_STEP / w:.3g} s (omega h <= {MAX_MODE_STEP})")
            if name == "yaw":
                continue
            r = math.exp(-zeta * w * h)
            theta = w * math.sqrt(1.0 - zeta * zeta) * h
            c_m = (1.0 - r * r) / h
            k_m = (1.0 + r * r - 2.0 * r * math.cos(theta)) / (h * h)
            modes[f"freq_{name}"] = math.sqrt(k_m) / (2.0 * math.pi)
            modes[f"damp_{name}"] = c_m / (2.0 * math.sqrt(k_m))
        return replace(self, step=h, **modes)


MAX_MODE_STEP = 1.5   # [rad] largest omega h of a belt mode at the simulator's step (explicit: < 2)


def _positive(tir: TirFile, key: str) -> float:
    v = tir.params[key]
    if not (math.isfinite(v) and v > 0):
        raise TirError(f"{tir.where(key)}: expected {key} > 0 for a rigid-ring tire, got {v:g}")
    return v


def _ratio(tir: TirFile, key: str) -> float:
    v = tir.params.get(key, 0.0)
    if not (math.isfinite(v) and 0.0 <= v < 1.0):
        raise TirError(f"{tir.where(key)}: expected 0 <= {key} < 1 (a damping ratio), got {v:g}")
    return v


def ring_parameters(tir: TirFile) -> RingParameters:
    """The belt ring of a .tir file; a TirError (one line, naming the file and key) when the
    file cannot make one: no [STRUCTURAL] section, a missing or non-positive frequency, mass or
    inertia, a damping ratio outside [0, 1), Q_BVX or Q_BVT set."""
    g = tir.params
    if "STRUCTURAL" not in tir.sections.values():
        raise TirError(f"{tir.path}: a rigid-ring tire needs the [STRUCTURAL] section (FREQ_LONG, FREQ_LAT, "
                       f"FREQ_YAW, FREQ_WINDUP, LONGITUDINAL_STIFFNESS, ...); this file has none")
    for key in STRUCTURAL_KEYS:
        if key not in g:
            raise TirError(f"{tir.path}: {key} is missing; a rigid-ring tire needs it ([STRUCTURAL])")
        _positive(tir, key)
    for key in ("Q_BVX", "Q_BVT"):
        if g.get(key, 0.0) != 0.0:
            raise TirError(f"{tir.where(key)}: {key} = {g[key]:g} is not supported (the load and speed "
                           f"dependence of the sidewall stiffness is not in the public sources); expected 0")
    derived = []
    r0 = g["UNLOADED_RADIUS"]
    if "BELT_MASS" in g:
        mass = _positive(tir, "BELT_MASS")
    elif g.get("MBELT", 0.0) > 0:
        mass = g["MBELT"]
        derived.append(f"BELT_MASS = MBELT = {mass:g} kg")
    elif "MASS" in g:
        mass = BELT_MASS_FRACTION * _positive(tir, "MASS")
        derived.append(f"BELT_MASS = {BELT_MASS_FRACTION:g} x MASS = {mass:g} kg")
    else:
        raise TirError(f"{tir.path}: BELT_MASS is missing and cannot be derived (no MBELT or [INERTIA] MASS); "
                       f"a rigid-ring tire needs it")
    width = g.get("WIDTH", 0.4 * r0)
    if "BELT_IYY" in g:
        iyy = _positive(tir, "BELT_IYY")
    else:
        iyy = mass * r0 ** 2
        derived.append(f"BELT_IYY = BELT_MASS R0^2 = {iyy:.4g} kg m^2 (thin shell at UNLOADED_RADIUS)")
    if "BELT_IXX" in g:
        ixx = _positive(tir, "BELT_IXX")
    else:
        ixx = mass * (0.5 * r0 ** 2 + width ** 2 / 12.0)
        derived.append(f"BELT_IXX = BELT_MASS (R0^2/2 + WIDTH^2/12) = {ixx:.4g} kg m^2 (thin shell)")
    for key in ("DAMP_RESIDUAL", "DAMP_VLOW"):
        v = g.get(key, 0.0)
        if not (math.isfinite(v) and v >= 0):
            raise TirError(f"{tir.where(key)}: expected {key} >= 0 [s], got {v:g}")
    return RingParameters(mass=mass, ixx=ixx, iyy=iyy, freq_long=g["FREQ_LONG"], freq_lat=g["FREQ_LAT"],
                          freq_yaw=g["FREQ_YAW"], freq_windup=g["FREQ_WINDUP"],
                          damp_long=_ratio(tir, "DAMP_LONG"), damp_lat=_ratio(tir, "DAMP_LAT"),
                          damp_yaw=_ratio(tir, "DAMP_YAW"), damp_windup=_ratio(tir, "DAMP_WINDUP"),
                          damp_residual=g.get("DAMP_RESIDUAL", 0.0), damp_vlow=g.get("DAMP_VLOW", 0.0),
                          derived=tuple(derived))


def residual_compliances(ring: RingParameters, c_x: float, c_y: float, c_psi: float,
                         loaded_radius: float) -> tuple[float, float, float]:
    """(1/k_cx [m/N], 1/k_cy [m/N], 1/k_cpsi [rad/(N m)]): the overall compliances less the
    sidewall's in series (module docstring), at loaded radius R_l."""
    r2 = loaded_radius ** 2
    return (1.0 / c_x - 1.0 / ring.k_x - r2 / ring.k_windup,
            1.0 / c_y - 1.0 / ring.k_y - r2 / ring.k_tilt,
            1.0 / c_psi - 1.0 / ring.k_tilt)


def contact_modes(ring: RingParameters, k_cx: float, k_cy: float, k_cpsi: float, k_rz: float,
                  loaded_radius: float) -> dict[str, float]:
    """Undamped natural frequencies [Hz] of the belt on a fixed rim standing on the road, the
    contact patch held by its residual springs (a standing tire; rolling, the patch slips and these
    soften): vertical (k_z + k_rz)/m_b; in plane x and wind-up, coupled by the longitudinal residual
    spring at the contact point (u_c = x - R_l theta); out of plane y and camber (v_c = y + R_l gamma);
    yaw (k_psi + k_cpsi)/I_bx."""
    import numpy as np
    r = loaded_radius

    def pair(m, i, k, kt, kc, sign):
        kk = np.array([[k + kc, sign * r * kc], [sign * r * kc, kt + r * r * kc]])
        w2 = np.sort(np.linalg.eigvals(np.linalg.solve(np.diag([m, i]), kk)).real)
        return np.sqrt(w2) / (2 * math.pi)

    x_lo, x_hi = pair(ring.mass, ring.iyy, ring.k_x, ring.k_windup, k_cx, -1.0)
    y_lo, y_hi = pair(ring.mass, ring.ixx, ring.k_y, ring.k_tilt, k_cy, 1.0)
    return {"vertical": math.sqrt((ring.k_x + k_rz) / ring.mass) / (2 * math.pi),
            "in-plane 1": float(x_lo), "in-plane 2": float(x_hi),
            "out-of-plane 1": float(y_lo), "out-of-plane 2": float(y_hi),
            "yaw": math.sqrt((ring.k_tilt + k_cpsi) / ring.ixx) / (2 * math.pi)}
