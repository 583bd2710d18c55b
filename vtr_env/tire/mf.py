"""Magic Formula tyre model (MF 6.1 / 6.2 and MF 5.2 / PAC2002) from a .tir property file.

Sources
-------
[B] H. B. Pacejka, Tire and Vehicle Dynamics, 3rd ed., Elsevier 2012, §4.3.2 (eqs. 4.E1-4.E78),
    §7.2 (first-order relaxation, low-speed damping).
[P] I. J. M. Besselink, A. J. C. Schmeitz, H. B. Pacejka, "An improved Magic Formula/Swift tyre
    model that can handle inflation pressure changes", Vehicle System Dynamics 48 sup1 (2010)
    337-352: eqs. A48 (My), A54-A56 (Mz equivalent slips, s), A58 (Bt), A60 (Dt), 1-7
    (radii), 17-19 (carcass stiffness, relaxation lengths); draft version (TU/e repository)
    eq. 49 for Mx with QSX12-QSX14.
[M] MFeval 4.0 (M. Furlan), doc/changesEquations.html: the changes needed to match TNO
    MF-Tyre 6.1, followed here: alpha* = alpha and gamma* = gamma (no tan/sin), A_mu = 1 in
    LMUX'/LMUY' (so LMUX' = LMUX* = LMUX), every epsilon signed like its neighbour, My per
    [P] A48, Bt per [P] A58 (QBZ4 times gamma), Dt per [P] A60 (QDZ3 times signed gamma),
    alpha_t,eq / alpha_r,eq per [P] A54/A55, s per [P] A56 (Fz0, not Fz0'), t times LFZO,
    Fy' of Mz' = Gyk * Fy0(gamma = 0), Mx per the draft paper's eq. 49. For MF 5.2 the
    MF-Tyre 5.2 / PAC2002 forms: SHy with PHY3, camber scaled by LGAX/LGAY/LGAZ,
    Mz' = -t (Fy - SVyk), My = -R0 Fz LMY (QSY1 + ...), relaxation lengths from PTX/PTY.
    No MFeval code is used; the equations are written from [B] and [P] with [M]'s corrections.

Conventions
-----------
ISO-W axes and inputs as in vtr_env.tire.base: kappa = -Vsx/|Vx|, tan(alpha) = Vsy/|Vx|,
Fy < 0 and Mz > 0 for a small positive alpha; My < 0 when rolling forward.
* Turn slip and spin ([B] §4.3.3, the MF 6.1 zeta factors; on with USE_MODE force set 5 or
  ``turn_slip=True``, MF 6.x files with [TURNSLIP_COEFFICIENTS]): the spin
  phi = (psi_dot + (1 - eps_gamma) Omega sin(gamma)) / |Vx|, eps_gamma = PECP1 (1 + PECP2 dfz),
  psi_dot the wheel's yaw rate about the road normal (tire input PSI_DOT), turn slip
  phit = psi_dot / |Vx|, reduce Dx (zeta1), Dy and SVy (zeta2), Kya (zeta3), Dt (zeta5), Br
  (zeta6); camber acts through the spin (zeta0 = 0: SHy = ... + SHyphi - SVyg/Kya', SHyphi from
  PHYP1..4 with KyRphi0 = Kyg0/(1 - eps_gamma)); the residual moment's camber term gives way to the
  spin moment Drphi = DDrphi sin(QDRP1 atan(BDrphi R0 phi)), DDrphi = Mzphi_inf/sin(pi QDRP1/2),
  BDrphi = Kzgr0/(QDRP1 DDrphi (1 - eps_gamma)), Mzphi_inf = QCRP1 |mu_y| R0 Fz sqrt(Fz/Fz0') LMP,
  with Cr = zeta7 = (2/pi) acos(Mzphi90/|Drphi|), Mzphi90 = Mzphi_inf (2/pi) atan(QCRP2 R0 |phit|) Gyk.
  Signs in ISO-W (Omega > 0 rolling forward about +y): the spin about +z of a left turn and of a
  positive camber act alike, as in the brush's picture (tests). The spin moment stays at
  standstill (QCRP1: the turning moment at zero speed, the parking moment); the rest of the
  residual moment fades below VXLOW. The spin is relaxed as a third state: psi_c with
  d psi_c/dt + |Vx| psi_c / sigma_phi = spin rate, phi' = psi_c / sigma_phi, sigma_phi = (dMz/dphi) / C_psi
  (dMz/dphi = R0 |Kzgr0| / (1 - eps_gamma), C_psi = YAW_STIFFNESS, for a rigid ring its residual
  yaw stiffness; sigma_alpha without them), limited to R0 |phi'| <= 10 (the moment saturated):
  standing, the moment builds with the turned angle and holds at Mzphi_inf.
* USE_MODE (``use_mode``): the force set (units digit: 0 Fz only, 1 Fx and My, 2 Fy, Mx, Mz, 3
  uncombined, 4 combined, 5 combined with turn slip) is honoured; the dynamics digit sets
  ``transient`` and ``dynamics`` when they are given as None (0 steady state, 1 and 2 relaxation —
  the non-linear relaxation of 2 is the same first-order model here —, 3 the rigid ring); the
  contact digit sets ``contact_method`` (4, 5: enveloping); a negative USE_MODE mirrors the
  tire. FE_METHOD (friction-ellipse switch of some PAC2002 files) is not interpreted.
* Input limits (range sections of the file): kappa, alpha, gamma and the inflation pressure
  are clipped; Fz above FZMAX is clipped, below FZMIN the model is evaluated at FZMIN and
  all outputs scaled by Fz/FZMIN (so they go to 0 with the load); Fz <= 0: all outputs 0.
  ``limit_slip=False`` replaces the file's slip/camber ranges by wide defaults
  (|kappa| <= 1.5, |alpha|, |gamma| <= pi/2) — e.g. for 335_65R22_5_G275MSA_60psi.tir,
  whose KPUMAX = 0 would remove all driving force.
* Inflation pressure: INFLPRES (or the ``inflation_pressure`` argument), default NOMPRES;
  dpi = (p - NOMPRES)/NOMPRES. MF 5.2 has no pressure dependence.
* mu_road (tire_in MU) multiplies LMUX and LMUY (the friction relative to the test surface).
* Low speed (|Vx| < VXLOW, from the file, default 1 m/s, at least 0.1 m/s): SVx, SHx, SVy,
  SHy, SVyk, the trail t and Mzr are multiplied by 0.5 (1 - cos(pi |Vx| / VXLOW)) as MFeval
  does [M]; so is My (MFeval's own low-speed My reduction depends on kappa; here My simply
  vanishes at standstill). Slips are not reduced: the caller's slip states keep them finite.
* Reverse driving is the forward model of the tyre turned by 180 deg about z (kappa, alpha,
  gamma -> -kappa, -alpha, -gamma; Fx, Fy, Mx, My -> -Fx, -Fy, -Mx, -My; Mz kept). For
  |Vx| < VXLOW the forward and reverse evaluations are blended with the weight
  0.5 (1 + sin(pi/2 Vx/VXLOW)) of the forward one, so every output is continuous through
  Vx = 0 (the MF's sign(kappa), sign(alpha) asymmetries would otherwise jump there).
* Mirroring: a file whose TYRESIDE ('LEFT'/'RIGHT') differs from the side the wheel is on
  (tire_in SIDE: +1 left, -1 right) is evaluated with -alpha, -gamma and Fy, Mz, Mx negated.
  A 'LEFT' file on a left wheel, a 'RIGHT' file on a right wheel and a file with TYRESIDE
  'UNKNOWN' or absent are used as they are.
* Combined slip: the MF weighting functions Gxa, Gyk. A file without them (RBX1 or RCX1
  absent or 0 for Fx, RBY1 or RCY1 for Fy — e.g. Sedan_Pac02Tire.tir, which has pure-slip
  coefficients only) would have no interaction at all; for such a direction the forces are
  combined by normalised slip instead — our construction, in the spirit of the normalised
  slips of Bakker, Nyborg & Pacejka (SAE 870421) and the similarity method of [B] ch. 4:
  n_x = kappa_x/kappa_peak, n_y = alpha_y/alpha_peak (peaks of the pure curves), n = |(n_x, n_y)|,
  F_i = F0_i(n x_peak,i) |n_i|/n + SV_i, which keeps each force within its peak D and the
  pair within the friction ellipse ((F_x - SVx)/Dx)^2 + ((F_y - SVy)/Dy)^2 <= 1.

Missing coefficients: scaling factors default to 1, PKY4 to 2 (its MF 5.2 value — MF 5.2 files
always use 2), LSGKP/LSGAL to 1, all others to 0. FNOMIN, UNLOADED_RADIUS, PCX1, PDX1, PKX1,
PCY1, PDY1, PKY1 and PKY2 are needed by every version: missing, they are a TirError naming the
file and the key; VERTICAL_STIFFNESS (or Q_FZ1/Q_FZ2) is needed for ``vertical_stiffness``.

Transient slip (``mf_tire``): first-order relaxation [B §7.2] with carcass deflections u, v:
    du/dt + |Vx| u / sigma_kappa = -Vsx,   dv/dt + |Vx| v / sigma_alpha = Vsy
(implicit Euler, as vtr_env.tire.physical), kappa' = u/sigma_kappa, tan(alpha') = v/sigma_alpha;
the states are limited to |kappa'| <= max(|KPUMIN|, |KPUMAX|), |alpha'| <= max(|ALPMIN|, |ALPMAX|)
(no wind-up of a wheel spinning at standstill). Relaxation lengths:
* PTX1..3 / PTY1..2 when present (MF 5.2 / PAC2002 form, also used by some MF 6.1 files):
    sigma_kappa = (PTX1 + PTX2 dfz) exp(-PTX3 dfz) R0 Fz/Fz0 LSGKP
    sigma_alpha = PTY1 sin(2 atan(Fz/(PTY2 Fz0'))) (1 - PKY3 |gamma|) R0 LFZO LSGAL
* else from the carcass stiffnesses [P eqs. 17-19]: sigma_kappa = Kxk/Cx, sigma_alpha = |Kya|/Cy,
    Cx = LONGITUDINAL_STIFFNESS (1 + PCFX1 dfz + PCFX2 dfz^2)(1 + PCFX3 dpi), Cy likewise;
* else 0.3 R0. All at least 1 mm.
Low-speed damping (after the k_Vlow slip damping of [B]'s transient model at low speed): below
VXLOW a slip-velocity damping is added to the transient slips,
    kappa' -= w c_x Vsx / Kxk,   tan(alpha') += w c_y Vsy / |Kya|,   w = 0.5 (1 + cos(pi |Vx| / VXLOW)),
so a standing car's carcass spring is damped by forces -c_x Vsx, -c_y Vsy in the linear range
and the Magic Formula itself bounds them. Defaults c_x = 0.5 s/m * FNOMIN, c_y = 1.0 s/m * FNOMIN
(2000 and 4000 N s/m at 4 kN, the physical tires' defaults).

Rigid ring (``dynamics="rigid-ring"``, vtr_env.tire.ring, [B] §9.2): the slips come from the belt
(the simulator's contact stage) and the contact patch sits on the residual springs k_c and dampers
c_r = (DAMP_RESIDUAL + w DAMP_VLOW) k_c: with the same state u, its slip stiffness K and
    (c_r |Vx| + K) du/dt = -K Vsx - k_c |Vx| u,    kappa' = (k_c u + c_r du/dt) / K
(lateral likewise), the first-order relaxation above with sigma_c = K / k_c when c_r = 0; in steady
state kappa' is the belt's slip, so the forces are the plain tire's. The plain low-speed damping
is replaced by DAMP_VLOW's.
"""
from __future__ import annotations

import copy
import math
import warnings
from enum import IntEnum
from pathlib import Path

import numba as nb
import numpy as np

from .base import (FX, FY, FZ, GAMMA, MU, MX, MY, MZ, OMEGA, PSI_DOT, R_LOADED, SIDE, VSX, VSY, VX, TireModel,
                   load_range_text)
from .ring import MAX_MODE_STEP, contact_modes, residual_compliances, ring_parameters
from .tir import TirError, TirFile, read_tir


class TireFitWarning(UserWarning):
    """A .tir file whose fit is unphysical somewhere in its load range (it loads, and says where)."""

MODEL_ID = 2
DYNAMICS = ("plain", "rigid-ring")
EPS = 1e-4           # the MF's epsilon, signed like its neighbour ([B] p. 177, [M]; MFeval 4.0's code uses 1e-6)
MIN_VXLOW = 0.1      # [m/s]
MIN_SIGMA = 1e-3     # [m]
# "steady state" (transient=False): a relaxation length so short that the slip settles within about
# one 1 ms step above 20 m/s, yet long enough to keep the standstill carcass spring stable at 1 kHz
STEADY_SIGMA = 0.02  # [m]

_SCALING = ("LFZO LCX LMUX LEX LKX LHX LVX LGAX LCY LMUY LEY LKY LHY LVY LGAY LTR LRES LGAZ LXAL LYKA LVYKA "
            "LS LSGKP LSGAL LKYC LKZC LVMX LMX LMY LMP").split()
_COEFFICIENTS = (
    "PCX1 PDX1 PDX2 PDX3 PEX1 PEX2 PEX3 PEX4 PKX1 PKX2 PKX3 PHX1 PHX2 PVX1 PVX2 PPX1 PPX2 PPX3 PPX4 "
    "RBX1 RBX2 RBX3 RCX1 REX1 REX2 RHX1 PTX1 PTX2 PTX3 "
    "QSX1 QSX2 QSX3 QSX4 QSX5 QSX6 QSX7 QSX8 QSX9 QSX10 QSX11 QSX12 QSX13 QSX14 PPMX1 "
    "PCY1 PDY1 PDY2 PDY3 PEY1 PEY2 PEY3 PEY4 PEY5 PKY1 PKY2 PKY3 PKY4 PKY5 PKY6 PKY7 PHY1 PHY2 PHY3 "
    "PVY1 PVY2 PVY3 PVY4 PPY1 PPY2 PPY3 PPY4 PPY5 RBY1 RBY2 RBY3 RBY4 RCY1 REY1 REY2 RHY1 RHY2 "
    "RVY1 RVY2 RVY3 RVY4 RVY5 RVY6 PTY1 PTY2 "
    "QSY1 QSY2 QSY3 QSY4 QSY5 QSY6 QSY7 QSY8 "
    "QBZ1 QBZ2 QBZ3 QBZ4 QBZ5 QBZ9 QBZ10 QCZ1 QDZ1 QDZ2 QDZ3 QDZ4 QDZ6 QDZ7 QDZ8 QDZ9 QDZ10 QDZ11 "
    "QEZ1 QEZ2 QEZ3 QEZ4 QEZ5 QHZ1 QHZ2 QHZ3 QHZ4 PPZ1 PPZ2 SSZ1 SSZ2 SSZ3 SSZ4 "
    "LONGITUDINAL_STIFFNESS LATERAL_STIFFNESS PCFX1 PCFX2 PCFX3 PCFY1 PCFY2 PCFY3 "
    "YAW_STIFFNESS PCMZ1 DAMP_RESIDUAL DAMP_VLOW").split()
TURN_SLIP = ("PDXP1 PDXP2 PDXP3 PKYP1 PDYP1 PDYP2 PDYP3 PDYP4 PHYP1 PHYP2 PHYP3 PHYP4 PECP1 PECP2 "
             "QDTP1 QCRP1 QCRP2 QBRP1 QDRP1").split()
_MF6_ONLY = ("PPX1 PPX2 PPX3 PPX4 RBX3 PPMX1 PEY5 PKY5 PKY6 PKY7 PPY1 PPY2 PPY3 PPY4 PPY5 RBY4 "
             "QSY5 QSY6 QSY7 QSY8 QDZ10 QDZ11 PPZ1 PPZ2 PCFX3 PCFY3").split()
_DIMENSIONS = "FNOMIN UNLOADED_RADIUS LONGVL VXLOW FZMIN FZMAX KPUMIN KPUMAX ALPMIN ALPMAX CAMMIN CAMMAX".split()
# derived entries: version (52/61/62), file side (+1 LEFT, -1 RIGHT, 0), dpi and p/p0, the
# camber scale of SVyg (LVY for 5.2, LKYC for 6.x), normalised-slip combination flags,
# relaxation-length modes (0 PTX/PTY, 1 stiffness ratio, 2 0.3 R0), low-speed damping
# low-speed damping; USE_MODE: force set (units digit), turn slip on, mirrored (negative USE_MODE);
# rigid ring (1 = the contact-patch model of vtr_env.tire.ring): sidewall stiffnesses x (= z),
# wind-up, y, yaw = camber
_DERIVED = ("VERSION FILE_SIDE DPI PRATIO LSVYG FE_X FE_Y SIGX_MODE SIGY_MODE DAMP_X DAMP_Y "
            "FORCE_SET TURN MIRROR RING K_BX K_BTH K_BY K_BG").split()
NAMES = tuple(_DERIVED + _DIMENSIONS + _SCALING + _COEFFICIENTS + TURN_SLIP)
P = IntEnum("P", NAMES, start=0)
N_PARAMS = len(NAMES)
REQUIRED = ("FNOMIN", "UNLOADED_RADIUS", "PCX1", "PDX1", "PKX1", "PCY1", "PDY1", "PKY1", "PKY2")
_WIDE = {"KPUMIN": -1.5, "KPUMAX": 1.5, "ALPMIN": -math.pi / 2, "ALPMAX": math.pi / 2,
         "CAMMIN": -math.pi / 2, "CAMMAX": math.pi / 2}


# --------------------------------------------------------------------------------------
# kernels
# --------------------------------------------------------------------------------------
@nb.njit(cache=True, inline="always", error_model="numpy")
def _sgn(x):
    return 1.0 if x >= 0.0 else -1.0


@nb.njit(cache=True, inline="always", error_model="numpy")
def _clip(x, lo, hi):
    return min(max(x, lo), hi)


@nb.njit(cache=True, inline="always", error_model="numpy")
def _mf(b, c, d, e, x):
    """The Magic Formula D sin(C atan(B x - E (B x - atan(B x))))."""
    bx = b * x
    return d * math.sin(c * math.atan(bx - e * (bx - math.atan(bx))))


@nb.njit(cache=True, inline="always", error_model="numpy")
def _weight(b, c, e, x, shift):
    """Combined-slip weighting cos(C atan(B x - E (B x - atan(B x)))) / (same at x = shift)."""
    bx, bs = b * x, b * shift
    g0 = math.cos(c * math.atan(bs - e * (bs - math.atan(bs))))
    if abs(g0) < 1e-12:
        g0 = 1e-12
    return math.cos(c * math.atan(bx - e * (bx - math.atan(bx)))) / g0


@nb.njit(cache=True, error_model="numpy")
def _peak_slip(b, c, e):
    """Slip x > 0 where D sin(C atan(...)) peaks: (1 - E) B x + E atan(B x) = tan(pi/(2C))."""
    ab = max(abs(b), 1e-9)
    if c <= 1.0 + 1e-6:
        return 3.0 / ab  # no finite peak (C <= 1): a slip well into saturation
    t = math.tan(0.5 * math.pi / c)
    y = t
    for _ in range(12):
        g = (1.0 - e) * y + e * math.atan(y) - t
        y = min(max(y - g / ((1.0 - e) + e / (1.0 + y * y)), 1e-9), 1e3)
    return y / ab


@nb.njit(cache=True, error_model="numpy")
def _combine(b, c, d, e, x, n_other, sv):
    """Normalised-slip combination of one direction ([B] §4.3.3): with n_i = x / x_peak and
    n = |(n_i, n_other)|, F = D sin(C atan(...)) at slip n x_peak, times |n_i|/n, plus the shift sv."""
    x_peak = _peak_slip(b, c, e)
    ni = x / x_peak
    n = math.sqrt(ni * ni + n_other * n_other)
    if n < 1e-12:
        return _mf(b, c, d, e, x) + sv
    return _mf(b, c, d, e, math.copysign(n * x_peak, x)) * abs(ni) / n + sv


@nb.njit(cache=True, inline="always", error_model="numpy")
def _load(p, fz):
    """(Fz used by the formulas, output scale): clipped to FZMAX, linear below FZMIN."""
    fzc = min(fz, p[P.FZMAX])
    if fzc < p[P.FZMIN]:
        return p[P.FZMIN], fz / p[P.FZMIN]
    return fzc, 1.0


@nb.njit(cache=True, error_model="numpy")
def _lateral(p, fz, dfz, alpha, gy, w, lmuy, rphi):
    """Pure lateral force [B 4.E19-4.E30; MF 5.2: SHy with PHY3; turn slip [B 4.E? zeta2-4, SHyphi]
    with rphi = R0 phi]: (Fy0, muy, Kya, SHy, SVy, By, Cy, Dy, Ey, alpha_y)."""
    fz0p = p[P.FNOMIN] * p[P.LFZO]
    dpi = p[P.DPI]
    den = (p[P.PKY2] + p[P.PKY5] * gy * gy) * (1.0 + p[P.PPY2] * dpi)
    if abs(den) < 1e-9:
        den = math.copysign(1e-9, den)
    kya0 = p[P.PKY1] * fz0p * (1.0 + p[P.PPY1] * dpi) * math.sin(p[P.PKY4] * math.atan(fz / fz0p / den)) * p[P.LKY]
    kya = kya0 * (1.0 - p[P.PKY3] * abs(gy))
    turn = p[P.TURN] != 0.0
    zeta2 = 1.0
    if turn:   # [B 4.E? : zeta3 on Kya, zeta2 on Dy and SVy]
        kya *= math.cos(math.atan(p[P.PKYP1] * rphi * rphi))
        arphi = abs(rphi)
        zeta2 = math.cos(math.atan(_byphi(p, dfz, alpha) * (arphi + p[P.PDYP4] * math.sqrt(arphi))))
    kyap = kya + EPS * _sgn(kya)
    svyg = fz * (p[P.PVY3] + p[P.PVY4] * dfz) * gy * p[P.LSVYG] * lmuy * zeta2
    svy = (fz * (p[P.PVY1] + p[P.PVY2] * dfz) * p[P.LVY] * lmuy * zeta2 + svyg) * w
    shy = (p[P.PHY1] + p[P.PHY2] * dfz) * p[P.LHY]
    if p[P.VERSION] == 52.0:
        shy += p[P.PHY3] * gy
    else:
        kyg0 = fz * (p[P.PKY6] + p[P.PKY7] * dfz) * (1.0 + p[P.PPY5] * dpi) * p[P.LKYC]
        if turn:   # zeta0 = 0: camber acts through the spin; zeta4 - 1 = SHyphi - SVyg/Kya'
            shy += _shy_phi(p, dfz, kyg0, kya0, rphi) - svyg / kyap
        else:
            shy += (kyg0 * gy - svyg) / kyap
    shy *= w
    ay = alpha + shy
    cy = p[P.PCY1] * p[P.LCY]
    muy = (p[P.PDY1] + p[P.PDY2] * dfz) * (1.0 + p[P.PPY3] * dpi + p[P.PPY4] * dpi * dpi) \
        * (1.0 - p[P.PDY3] * gy * gy) * lmuy
    dy = muy * fz * zeta2
    ey = min((p[P.PEY1] + p[P.PEY2] * dfz) * (1.0 + p[P.PEY5] * gy * gy - (p[P.PEY3] + p[P.PEY4] * gy) * _sgn(ay))
             * p[P.LEY], 1.0)
    by = kya / (cy * dy + EPS * _sgn(dy))
    return _mf(by, cy, dy, ey, ay) + svy, muy, kya, shy, svy, by, cy, dy, ey, ay


@nb.njit(cache=True, error_model="numpy")
def _shy_phi(p, dfz, kyg0, kya0, rphi):
    """Turn-slip horizontal shift SHyphi [B 4.E?]: DHyphi sin(CHyphi atan(BHyphi R0 phi - EHyphi (...)))
    with BHyphi = KyRphi0 / (CHyphi DHyphi Kya0), KyRphi0 = Kyg0 / (1 - eps_gamma)."""
    chp = p[P.PHYP1]
    dhp = p[P.PHYP2] + p[P.PHYP3] * dfz
    if abs(chp * dhp) < 1e-9 or abs(kya0) < 1e-9:
        return 0.0
    ehp = min(p[P.PHYP4], 1.0)
    eps_g = p[P.PECP1] * (1.0 + p[P.PECP2] * dfz)
    kyr0 = kyg0 / max(1.0 - eps_g, 1e-6)
    bhp = kyr0 / (chp * dhp * kya0)
    x = bhp * rphi
    return dhp * math.sin(chp * math.atan(x - ehp * (x - math.atan(x))))


@nb.njit(cache=True, error_model="numpy")
def _longitudinal(p, fz, dfz, kappa, gx, w, lmux, rphi):
    """Pure longitudinal force [B 4.E9-4.E18; turn slip zeta1 on Dx, rphi = R0 phi]:
    (Fx0, mux, Kxk, SHx, SVx, Bx, Cx, Dx, Ex, kappa_x)."""
    dpi = p[P.DPI]
    cx = p[P.PCX1] * p[P.LCX]
    mux = (p[P.PDX1] + p[P.PDX2] * dfz) * (1.0 + p[P.PPX3] * dpi + p[P.PPX4] * dpi * dpi) \
        * (1.0 - p[P.PDX3] * gx * gx) * lmux
    dx = mux * fz
    if p[P.TURN] != 0.0:
        bxp = p[P.PDXP1] * (1.0 + p[P.PDXP2] * dfz) * math.cos(math.atan(p[P.PDXP3] * kappa))
        dx *= math.cos(math.atan(bxp * rphi))
    kxk = fz * (p[P.PKX1] + p[P.PKX2] * dfz) * math.exp(p[P.PKX3] * dfz) \
        * (1.0 + p[P.PPX1] * dpi + p[P.PPX2] * dpi * dpi) * p[P.LKX]
    bx = kxk / (cx * dx + EPS * _sgn(dx))
    shx = (p[P.PHX1] + p[P.PHX2] * dfz) * p[P.LHX] * w
    svx = fz * (p[P.PVX1] + p[P.PVX2] * dfz) * p[P.LVX] * lmux * w
    kx = kappa + shx
    ex = min((p[P.PEX1] + p[P.PEX2] * dfz + p[P.PEX3] * dfz * dfz) * (1.0 - p[P.PEX4] * _sgn(kx)) * p[P.LEX], 1.0)
    return _mf(bx, cx, dx, ex, kx) + svx, mux, kxk, shx, svx, bx, cx, dx, ex, kx


@nb.njit(cache=True, error_model="numpy")
def _forward(p, fz, kappa, alpha, gamma, avx, mu_road, phi, phit):
    """All outputs of the tyre rolling forward at speed avx >= 0, inputs already limited; phi,
    phit the spin and turn slip [1/m] (used with turn slip on, p[TURN])."""
    fz0, r0 = p[P.FNOMIN], p[P.UNLOADED_RADIUS]
    fz0p = fz0 * p[P.LFZO]
    dfz = (fz - fz0p) / fz0p
    vxlow = p[P.VXLOW]
    w = 0.5 * (1.0 - math.cos(math.pi * avx / vxlow)) if avx < vxlow else 1.0
    gx, gy, gz = gamma * p[P.LGAX], gamma * p[P.LGAY], gamma * p[P.LGAZ]
    mu_road = max(mu_road, 1e-6)  # a frictionless road: forces ~0, no division by zero
    lmux, lmuy = p[P.LMUX] * mu_road, p[P.LMUY] * mu_road
    is52 = p[P.VERSION] == 52.0
    turn = p[P.TURN] != 0.0
    rphi = r0 * phi if turn else 0.0
    fset = p[P.FORCE_SET]          # USE_MODE units digit: 1 Fx, My; 2 Fy, Mx, Mz; 3 uncombined; 4, 5 combined
    if fset == 1.0:
        alpha = 0.0
    elif fset == 2.0:
        kappa = 0.0
    combined = fset >= 4.0

    fx0, _, kxk, _, svx, bx, cx, dx, ex, kx = _longitudinal(p, fz, dfz, kappa, gx, w, lmux, rphi)
    fy0, muy, kya, shy, svy, by, cy, dy, ey, ay = _lateral(p, fz, dfz, alpha, gy, w, lmuy, rphi)
    kyap = kya + EPS * _sgn(kya)

    # combined slip [B 4.E50-4.E67]
    fe_x, fe_y = p[P.FE_X] != 0.0, p[P.FE_Y] != 0.0
    nx = ny = 0.0
    gyk = 1.0
    svyk = 0.0
    if not combined:
        fx, fy = fx0, fy0
    else:
        if fe_x or fe_y:  # normalised slips for files without Gxa / Gyk coefficients
            nx, ny = kx / _peak_slip(bx, cx, ex), ay / _peak_slip(by, cy, ey)
        if fe_x:
            fx = _combine(bx, cx, dx, ex, kx, ny, svx)
        else:
            bxa = (p[P.RBX1] + p[P.RBX3] * gx * gx) * math.cos(math.atan(p[P.RBX2] * kappa)) * p[P.LXAL]
            exa = min(p[P.REX1] + p[P.REX2] * dfz, 1.0)
            fx = _weight(bxa, p[P.RCX1], exa, alpha + p[P.RHX1], p[P.RHX1]) * fx0
        if fe_y:
            fy = _combine(by, cy, dy, ey, ay, nx, svy)
        else:
            byk = (p[P.RBY1] + p[P.RBY4] * gy * gy) * math.cos(math.atan(p[P.RBY2] * (alpha - p[P.RBY3]))) \
                * p[P.LYKA]
            eyk = min(p[P.REY1] + p[P.REY2] * dfz, 1.0)
            shyk = p[P.RHY1] + p[P.RHY2] * dfz
            gyk = _weight(byk, p[P.RCY1], eyk, kappa + shyk, shyk)
            dvyk = muy * fz * (p[P.RVY1] + p[P.RVY2] * dfz + p[P.RVY3] * gy) * math.cos(math.atan(p[P.RVY4] * alpha))
            svyk = dvyk * math.sin(p[P.RVY5] * math.atan(p[P.RVY6] * kappa)) * p[P.LVYKA] * w
            fy = gyk * fy0 + svyk

    # aligning moment [B 4.E31-4.E49, 4.E71-4.E78; P A54-A60]
    sht = p[P.QHZ1] + p[P.QHZ2] * dfz + (p[P.QHZ3] + p[P.QHZ4] * dfz) * gz
    alpha_r = alpha + shy + svy / kyap
    alpha_t = alpha + sht
    bt = (p[P.QBZ1] + p[P.QBZ2] * dfz + p[P.QBZ3] * dfz * dfz) * (1.0 + p[P.QBZ4] * gz + p[P.QBZ5] * abs(gz)) \
        * p[P.LKY] / lmuy
    ct = p[P.QCZ1]
    dt = (p[P.QDZ1] + p[P.QDZ2] * dfz) * (1.0 - p[P.PPZ1] * p[P.DPI]) * (1.0 + p[P.QDZ3] * gz + p[P.QDZ4] * gz * gz) \
        * fz * (r0 / fz0p) * p[P.LTR]
    et = min((p[P.QEZ1] + p[P.QEZ2] * dfz + p[P.QEZ3] * dfz * dfz)
             * (1.0 + (p[P.QEZ4] + p[P.QEZ5] * gz) * (2.0 / math.pi) * math.atan(bt * ct * alpha_t)), 1.0)
    cos_a = math.cos(alpha)
    br = p[P.QBZ9] * p[P.LKY] / lmuy + p[P.QBZ10] * by * cy
    dr_res = (p[P.QDZ6] + p[P.QDZ7] * dfz) * p[P.LRES]
    dr_cam = ((p[P.QDZ8] + p[P.QDZ9] * dfz) * (1.0 + p[P.PPZ2] * p[P.DPI])
              + (p[P.QDZ10] + p[P.QDZ11] * dfz) * abs(gz)) * gz * p[P.LKZC]
    cr = 1.0
    dr_phi = 0.0
    if turn:   # [B 4.E? zeta0 = 0, zeta2, zeta5-zeta8]: the spin moment replaces the camber term
        dt *= math.cos(math.atan(p[P.QDTP1] * rphi))                       # zeta5
        br *= math.cos(math.atan(p[P.QBRP1] * rphi))                       # zeta6
        dr_res *= math.cos(math.atan(_byphi(p, dfz, alpha) * (abs(rphi) + p[P.PDYP4] * math.sqrt(abs(rphi)))))
        dr_cam = 0.0
        mz_inf = max(p[P.QCRP1] * abs(muy) * r0 * fz * math.sqrt(fz / fz0p) * p[P.LMP], 1e-6)
        cdr = p[P.QDRP1]
        ddr = mz_inf / math.sin(0.5 * math.pi * cdr)
        eps_g = p[P.PECP1] * (1.0 + p[P.PECP2] * dfz)
        kzgr0 = fz * r0 * (p[P.QDZ8] + p[P.QDZ9] * dfz) * p[P.LKZC]
        bdr = kzgr0 / (cdr * ddr * (1.0 - eps_g) + EPS)
        dr_phi = ddr * math.sin(cdr * math.atan(bdr * rphi))              # zeta8 - 1
        mz90 = mz_inf * (2.0 / math.pi) * math.atan(p[P.QCRP2] * r0 * abs(phit)) * gyk
        cr = (2.0 / math.pi) * math.acos(min(mz90 / (abs(dr_phi) + EPS), 1.0))   # zeta7
    dr = fz * r0 * (dr_res + dr_cam) * lmuy * cos_a
    k2 = (kxk / kyap * kappa) ** 2 if combined else 0.0
    alpha_t_eq = math.atan(math.sqrt(math.tan(alpha_t) ** 2 + k2)) * _sgn(alpha_t)
    alpha_r_eq = math.atan(math.sqrt(math.tan(alpha_r) ** 2 + k2)) * _sgn(alpha_r)
    t = dt * math.cos(ct * math.atan(bt * alpha_t_eq - et * (bt * alpha_t_eq - math.atan(bt * alpha_t_eq)))) \
        * cos_a * p[P.LFZO] * w
    # the spin moment stays at standstill (QCRP1: turning moment at zero speed), the rest fades with w
    mzr = (dr * w + dr_phi) * math.cos(cr * math.atan(br * alpha_r_eq))
    s = r0 * (p[P.SSZ1] + p[P.SSZ2] * fy / fz0 + (p[P.SSZ3] + p[P.SSZ4] * dfz) * gz) * p[P.LS] if combined else 0.0
    if is52:
        fy_prime = fy - svyk
    else:  # Fy' = Gyk * Fy0 at gamma = 0 [M]
        fy00, _, _, _, svy0, by0, cy0, dy0, ey0, ay0 = _lateral(p, fz, dfz, alpha, 0.0, w, lmuy, rphi)
        fy_prime = _combine(by0, cy0, dy0, ey0, ay0, nx, svy0) if (fe_y and combined) else gyk * fy00
    mz = -t * fy_prime + mzr + s * fx

    # overturning moment [P draft eq. 49; reduces to the MF 5.2 form when QSX4.. are 0]
    g = gamma
    mx = r0 * fz * p[P.LMX] * (p[P.QSX1] * p[P.LVMX] - p[P.QSX2] * g * (1.0 + p[P.PPMX1] * p[P.DPI])
                               - p[P.QSX12] * g * abs(g) + p[P.QSX3] * fy / fz0
                               + p[P.QSX4] * math.cos(p[P.QSX5] * math.atan((p[P.QSX6] * fz / fz0) ** 2))
                               * math.sin(p[P.QSX7] * g + p[P.QSX8] * math.atan(p[P.QSX9] * fy / fz0))
                               + p[P.QSX10] * math.atan(p[P.QSX11] * fz / fz0) * g) \
        + r0 * fy * p[P.LMX] * (p[P.QSX13] + p[P.QSX14] * abs(g))

    # rolling resistance [P A48; MF 5.2: proportional to Fz]
    vr = avx / p[P.LONGVL]
    poly = p[P.QSY1] + p[P.QSY2] * fx / fz0 + p[P.QSY3] * vr + p[P.QSY4] * vr ** 4
    if is52:
        my = -r0 * fz * p[P.LMY] * poly
    else:
        my = -r0 * fz0 * p[P.LMY] * (poly + (p[P.QSY5] + p[P.QSY6] * fz / fz0) * g * g) \
            * (fz / fz0) ** p[P.QSY7] * p[P.PRATIO] ** p[P.QSY8]
    if fset == 0.0:
        return 0.0, 0.0, 0.0, 0.0, 0.0
    if fset == 1.0:
        return fx, 0.0, 0.0, my * w, 0.0
    if fset == 2.0:
        return 0.0, fy, mx, 0.0, mz
    return fx, fy, mx, my * w, mz


@nb.njit(cache=True, inline="always", error_model="numpy")
def _byphi(p, dfz, alpha):
    """Byphi = PDYP1 (1 + PDYP2 dfz) cos(atan(PDYP3 tan(alpha))) of zeta2 [B 4.E?]."""
    return p[P.PDYP1] * (1.0 + p[P.PDYP2] * dfz) * math.cos(math.atan(p[P.PDYP3] * math.tan(alpha)))


@nb.njit(cache=True, error_model="numpy")
def mf_steady(p, fz, kappa, alpha, gamma, vx, mu_road, side):
    """Steady-state Fx, Fy, Mx, My, Mz [N, N m] (ISO-W) at load fz, slip ratio kappa, slip
    angle alpha, inclination gamma [rad], speed vx [m/s], road friction mu_road, wheel side
    (+1 left, -1 right). Scalar; see the module docstring for limits, low speed and mirroring.
    With turn slip on, the spin is that of the camber alone (no yaw rate): ``mf_steady_spin``."""
    phi = 0.0
    if p[P.TURN] != 0.0:   # spin of a rolling cambered wheel, Omega Re = Vx (1 + kappa)
        eps_g = p[P.PECP1] * (1.0 + p[P.PECP2] * (fz - p[P.FNOMIN] * p[P.LFZO]) / (p[P.FNOMIN] * p[P.LFZO]))
        phi = (1.0 - eps_g) * (1.0 + kappa) * math.sin(gamma) / p[P.UNLOADED_RADIUS]
    return mf_steady_spin(p, fz, kappa, alpha, gamma, vx, mu_road, side, phi, 0.0)


@nb.njit(cache=True, error_model="numpy")
def mf_steady_spin(p, fz, kappa, alpha, gamma, vx, mu_road, side, phi, phit):
    """``mf_steady`` with the spin phi and the turn slip phit [1/m] given (used with turn slip on):
    phi = (psi_dot + (1 - eps_gamma) Omega sin(gamma)) / |Vx|, phit = psi_dot / |Vx| (module docstring)."""
    if not fz > 0.0:
        return 0.0, 0.0, 0.0, 0.0, 0.0
    mirror = (p[P.FILE_SIDE] * side < 0.0) != (p[P.MIRROR] != 0.0)
    if mirror:
        alpha, gamma, phi, phit = -alpha, -gamma, -phi, -phit
    fze, scale = _load(p, fz)
    vxlow = p[P.VXLOW]
    wf = 1.0 if vx >= vxlow else (0.0 if vx <= -vxlow else 0.5 * (1.0 + math.sin(0.5 * math.pi * vx / vxlow)))
    fx = fy = mx = my = mz = 0.0
    if wf > 0.0:
        a = _forward(p, fze, _clip(kappa, p[P.KPUMIN], p[P.KPUMAX]), _clip(alpha, p[P.ALPMIN], p[P.ALPMAX]),
                     _clip(gamma, p[P.CAMMIN], p[P.CAMMAX]), abs(vx), mu_road, phi, phit)
        fx, fy, mx, my, mz = wf * a[0], wf * a[1], wf * a[2], wf * a[3], wf * a[4]
    if wf < 1.0:  # reverse: the tyre turned by 180 deg about z, rolling forward; limits apply to its slips
        b = _forward(p, fze, _clip(-kappa, p[P.KPUMIN], p[P.KPUMAX]), _clip(-alpha, p[P.ALPMIN], p[P.ALPMAX]),
                     _clip(-gamma, p[P.CAMMIN], p[P.CAMMAX]), abs(vx), mu_road, phi, phit)
        wr = 1.0 - wf
        fx -= wr * b[0]
        fy -= wr * b[1]
        mx -= wr * b[2]
        my -= wr * b[3]
        mz += wr * b[4]
    if mirror:
        fy, mz, mx = -fy, -mz, -mx
    return fx * scale, fy * scale, mx * scale, my * scale, mz * scale


@nb.njit(cache=True, error_model="numpy")
def signed_slip_stiffness(p, fz, gamma):
    """(Kxk, Kya) [N/-, N/rad] at load fz, inclination gamma (nominal road, limits applied),
    with their signs: Kxk > 0 and Kya of the sign of PKY1 are physical; the other sign means
    the file's fit makes the tire push the wrong way (it creates energy)."""
    if not fz > 0.0:
        return 0.0, 0.0
    fze, scale = _load(p, fz)
    gamma = _clip(gamma, p[P.CAMMIN], p[P.CAMMAX])
    fz0p = p[P.FNOMIN] * p[P.LFZO]
    dfz = (fze - fz0p) / fz0p
    kxk = _longitudinal(p, fze, dfz, 0.0, gamma * p[P.LGAX], 1.0, p[P.LMUX], 0.0)[2]
    kya = _lateral(p, fze, dfz, 0.0, gamma * p[P.LGAY], 1.0, p[P.LMUY], 0.0)[2]
    return kxk * scale, kya * scale


@nb.njit(cache=True, error_model="numpy")
def slip_stiffness(p, fz, gamma):
    """(|Kxk|, |Kya|) [N/-, N/rad]: the magnitudes (relaxation lengths; see signed_slip_stiffness)."""
    kxk, kya = signed_slip_stiffness(p, fz, gamma)
    return abs(kxk), abs(kya)


@nb.njit(cache=True, error_model="numpy")
def relaxation_lengths(p, fz, gamma):
    """(sigma_kappa, sigma_alpha) [m] at load fz, inclination gamma (module docstring)."""
    kxk, kya = slip_stiffness(p, fz, gamma)
    return _sigmas(p, fz, gamma, kxk, kya)


@nb.njit(cache=True, error_model="numpy")
def _sigmas(p, fz, gamma, kxk, kya):
    r0, fz0 = p[P.UNLOADED_RADIUS], p[P.FNOMIN]
    fz0p = fz0 * p[P.LFZO]
    f = min(max(fz, 0.0), p[P.FZMAX])
    dfz = (f - fz0p) / fz0p
    if p[P.SIGX_MODE] == 0.0:
        sx = (p[P.PTX1] + p[P.PTX2] * dfz) * math.exp(-p[P.PTX3] * dfz) * r0 * f / fz0 * p[P.LSGKP]
    elif p[P.SIGX_MODE] == 1.0:
        sx = kxk / carcass_stiffness(p, f)[0]
    elif p[P.SIGX_MODE] == 3.0:
        sx = STEADY_SIGMA
    else:
        sx = 0.3 * r0
    if p[P.SIGY_MODE] == 0.0:
        sy = p[P.PTY1] * math.sin(2.0 * math.atan(f / (p[P.PTY2] * fz0p))) * (1.0 - p[P.PKY3] * abs(gamma)) \
            * r0 * p[P.LFZO] * p[P.LSGAL]
    elif p[P.SIGY_MODE] == 1.0:
        sy = kya / carcass_stiffness(p, f)[1]
    elif p[P.SIGY_MODE] == 3.0:
        sy = STEADY_SIGMA
    else:
        sy = 0.3 * r0
    return max(abs(sx), MIN_SIGMA), max(abs(sy), MIN_SIGMA)


@nb.njit(cache=True, error_model="numpy")
def carcass_stiffness(p, fz):
    """(C_x, C_y) [N/m]: the overall longitudinal and lateral carcass stiffness at load fz
    [P eqs. 17-19]: LONGITUDINAL_STIFFNESS (1 + PCFX1 dfz + PCFX2 dfz^2)(1 + PCFX3 dpi), C_y likewise
    (at least 1e-3 of the nominal value)."""
    fz0p = p[P.FNOMIN] * p[P.LFZO]
    dfz = (min(max(fz, 0.0), p[P.FZMAX]) - fz0p) / fz0p
    cx0, cy0 = p[P.LONGITUDINAL_STIFFNESS], p[P.LATERAL_STIFFNESS]
    cx = cx0 * (1.0 + p[P.PCFX1] * dfz + p[P.PCFX2] * dfz * dfz) * (1.0 + p[P.PCFX3] * p[P.DPI])
    cy = cy0 * (1.0 + p[P.PCFY1] * dfz + p[P.PCFY2] * dfz * dfz) * (1.0 + p[P.PCFY3] * p[P.DPI])
    return max(cx, 1e-3 * cx0), max(cy, 1e-3 * cy0)


@nb.njit(cache=True, error_model="numpy")
def ring_residual(p, fz, loaded_radius):
    """Residual (contact-patch) stiffnesses (k_cx, k_cy) [N/m] and yaw stiffness k_cpsi [N m/rad]
    of the rigid ring at load fz and loaded radius R_l: the overall stiffnesses less the
    sidewall's in series (vtr_env.tire.ring); each residual compliance at least 5 % of the overall."""
    cx, cy = carcass_stiffness(p, fz)
    r2 = loaded_radius * loaded_radius
    comp_x = max(1.0 / cx - 1.0 / p[P.K_BX] - r2 / p[P.K_BTH], 0.05 / cx)
    comp_y = max(1.0 / cy - 1.0 / p[P.K_BY] - r2 / p[P.K_BG], 0.05 / cy)
    cpsi = p[P.YAW_STIFFNESS] * (1.0 + p[P.PCMZ1] * p[P.DPI])
    comp_psi = max(1.0 / cpsi - 1.0 / p[P.K_BG], 0.05 / cpsi) if cpsi > 0.0 else 0.0
    return 1.0 / comp_x, 1.0 / comp_y, (1.0 / comp_psi if comp_psi > 0.0 else 0.0)


@nb.njit(cache=True, inline="always", error_model="numpy")
def _patch(x, rate, k, c, K, avx, dt, lim):
    """One implicit-Euler step of a contact-patch deflection x with stiffness k, damping c, slip
    stiffness K and deflection rate source ``rate`` (module docstring): (x_new, equivalent slip)."""
    d = c * avx + K
    if dt > 0.0:
        x = _clip((x + dt * K * rate / d) / (1.0 + dt * k * avx / d), -lim, lim)
    xdot = (K * rate - k * avx * x) / d
    return x, (k * x + c * xdot) / K


@nb.njit(cache=True, error_model="numpy")
def mf_tire(p, tin, state, dt, tout):
    """All wheels: tin (n, N_IN), state (n, >=3) [u, v, psi] updated when dt > 0, tout (n, N_OUT)."""
    vlow = p[P.VXLOW]
    ring, turn = p[P.RING] != 0.0, p[P.TURN] != 0.0
    r0 = p[P.UNLOADED_RADIUS]
    # the carcass deflection states are limited to the slip ranges (symmetric: reverse uses -kappa)
    kmax = max(abs(p[P.KPUMIN]), abs(p[P.KPUMAX]))
    tmax = math.tan(min(max(abs(p[P.ALPMIN]), abs(p[P.ALPMAX])), 1.55))
    for i in range(tin.shape[0]):
        fz = tin[i, FZ]
        for k in range(5):
            tout[i, k] = 0.0
        if not fz > 0.0:
            state[i, 0] = 0.0
            state[i, 1] = 0.0
            if turn:
                state[i, 2] = 0.0
            continue
        vx, vsx, vsy, gamma = tin[i, VX], tin[i, VSX], tin[i, VSY], tin[i, GAMMA]
        avx = abs(vx)
        kxk, kya = slip_stiffness(p, fz, gamma)
        kxk, kya = max(kxk, 1.0), max(kya, 1.0)
        wd = 0.5 * (1.0 + math.cos(math.pi * avx / vlow)) if avx < vlow else 0.0
        if ring:     # contact patch on the residual springs and dampers [B §9.2]
            kcx, kcy, kcpsi = ring_residual(p, fz, tin[i, R_LOADED])
            cres = p[P.DAMP_RESIDUAL] + wd * p[P.DAMP_VLOW]
            cx_, cy_ = cres * kcx, cres * kcy
        else:        # first-order relaxation [B §7.2]
            sx, sy = _sigmas(p, fz, gamma, kxk, kya)
            kcx, kcy, cx_, cy_ = kxk / sx, kya / sy, 0.0, 0.0
        u, kappa = _patch(state[i, 0], -vsx, kcx, cx_, kxk, avx, dt, kmax * kxk / kcx)
        v, tana = _patch(state[i, 1], vsy, kcy, cy_, kya, avx, dt, tmax * kya / kcy)
        if dt > 0.0:
            state[i, 0] = u
            state[i, 1] = v
        if wd > 0.0 and not ring:  # low-speed slip-velocity damping [B §7.2]
            kappa -= wd * p[P.DAMP_X] * vsx / kxk
            tana += wd * p[P.DAMP_Y] * vsy / kya
        phi = phit = 0.0
        if turn:     # spin and turn slip [B §4.3.3], the spin relaxed like the slips
            fz0p = p[P.FNOMIN] * p[P.LFZO]
            dfz = (fz - fz0p) / fz0p
            eps_g = p[P.PECP1] * (1.0 + p[P.PECP2] * dfz)
            psi_dot = tin[i, PSI_DOT]
            spin = psi_dot + (1.0 - eps_g) * tin[i, OMEGA] * math.sin(gamma)
            kphi = r0 * abs(fz * r0 * (p[P.QDZ8] + p[P.QDZ9] * dfz) * p[P.LKZC]) / (1.0 - eps_g)   # dMz/dphi
            if not ring:
                kcpsi = p[P.YAW_STIFFNESS] * (1.0 + p[P.PCMZ1] * p[P.DPI])
            if kcpsi <= 0.0 or kphi < 1e-3:   # no yaw stiffness: relax the spin like the slip angle
                kphi = kya * r0
                kcpsi = kphi / (kya / kcy)
            cpsi = p[P.DAMP_RESIDUAL] * kcpsi if ring else 0.0
            psi, phi = _patch(state[i, 2], spin, kcpsi, cpsi, kphi, avx, dt, 10.0 * kphi / (r0 * kcpsi))
            if dt > 0.0:
                state[i, 2] = psi
            phit = psi_dot / max(avx, vlow)
        fx, fy, mx, my, mz = mf_steady_spin(p, fz, kappa, math.atan(tana), gamma, vx, tin[i, MU], tin[i, SIDE],
                                            phi, phit)
        tout[i, FX] = fx
        tout[i, FY] = fy
        tout[i, MX] = mx
        tout[i, MY] = my
        tout[i, MZ] = mz


@nb.njit(cache=True, error_model="numpy")
def mf_steady_many(p, fz, kappa, alpha, gamma, vx, mu_road, side, out):
    """mf_steady over 1-d arrays of equal length; out (n, 5)."""
    for i in range(fz.shape[0]):
        r = mf_steady(p, fz[i], kappa[i], alpha[i], gamma[i], vx[i], mu_road[i], side[i])
        for k in range(5):
            out[i, k] = r[k]


# --------------------------------------------------------------------------------------
# parameter vector
# --------------------------------------------------------------------------------------
def use_mode(tir: TirFile) -> tuple[int, int, int, bool]:
    """The digits of USE_MODE (MF-Tyre 6.1 user manual; default 4 when absent): (force set
    0..5 — 0 Fz only, 1 Fx and My only, 2 Fy, Mx and Mz only, 3 uncombined, 4 combined, 5 combined
    with turn slip; dynamics 0..3 — 0 steady state, 1 relaxation, 2 non-linear relaxation, 3 rigid
    ring; contact 0..5 — 1 smooth road, 2 smooth road with a circular cross section, 3 moving
    road, 4 2-D road (travelled distance), 5 3-D road; mirrored — a negative value)."""
    value = tir.params.get("USE_MODE", 4.0)
    mode = int(abs(value))
    digits = (mode % 10, mode // 10 % 10, mode // 100 % 10)
    if mode != abs(value) or mode >= 1000 or digits[0] > 5 or digits[1] > 3 or digits[2] > 5:
        raise TirError(f"{tir.where('USE_MODE')}: expected USE_MODE with digits force set 0-5, dynamics 0-3 "
                       f"and contact 0-5 (e.g. 124), got {value:g}")
    return digits[0], digits[1], digits[2], value < 0


def _set_ring(p, ring):
    """The rigid ring's entries of a parameter vector: its sidewall stiffnesses."""
    p[P.RING] = 1.0
    p[P.K_BX], p[P.K_BTH], p[P.K_BY], p[P.K_BG] = ring.k_x, ring.k_windup, ring.k_y, ring.k_tilt


def build_params(tir: TirFile, inflation_pressure: float | None = None, limit_slip: bool = True,
                 damping: tuple[float, float] | None = None, turn_slip: bool | None = None,
                 ring=None) -> np.ndarray:
    """The kernel parameter vector of a .tir file (layout ``P``; see the module docstring);
    ``turn_slip`` None follows USE_MODE (force set 5), ``ring`` a vtr_env.tire.ring.RingParameters
    selects the rigid ring's contact-patch model."""
    g = tir.params
    for key in REQUIRED:
        if key not in g:
            raise TirError(f"{tir.path}: {key} is missing; the {tir.version} Magic Formula needs it")
    for key in ("FNOMIN", "UNLOADED_RADIUS"):
        if not g[key] > 0:
            raise TirError(f"{tir.where(key)}: expected {key} > 0, got {g[key]:g}")
    for name in _SCALING:
        v = g.get(name, 1.0)
        if not (0.0 < v <= 100.0 if name == "LFZO" else 0.0 <= v <= 100.0):
            raise TirError(f"{tir.where(name)}: {name} = {v:g}: a scaling factor must be in "
                           f"{'(0' if name == 'LFZO' else '[0'}, 100]")
    for lo, hi in (("KPUMIN", "KPUMAX"), ("ALPMIN", "ALPMAX"), ("CAMMIN", "CAMMAX")):
        a, b = g.get(lo, -1.0), g.get(hi, 1.0)
        if not a <= 0.0 <= b or a == b:
            raise TirError(f"{tir.where(hi if b <= 0 else lo)}: {lo} = {a:g}, {hi} = {b:g}: the range must contain 0 "
                           f"and {lo} < {hi}")
    if g["PKY2"] == 0:
        raise TirError(f"{tir.where('PKY2')}: expected PKY2 != 0 (Kya divides by it)")
    is52 = tir.version == "MF52"
    p = np.zeros(N_PARAMS)
    for name in _SCALING:
        p[P[name]] = g.get(name, 1.0)
    for name in _COEFFICIENTS:
        p[P[name]] = g.get(name, 0.0)
    if is52:
        p[P.PKY4] = 2.0
        for name in _MF6_ONLY:
            p[P[name]] = 0.0
    else:
        p[P.PKY4] = g.get("PKY4", 2.0)
        p[P.PHY3] = 0.0
        p[P.LGAX] = p[P.LGAY] = p[P.LGAZ] = 1.0
    force_set, _, _, mirrored = use_mode(tir)
    turn = force_set == 5 if turn_slip is None else bool(turn_slip)
    p[P.FORCE_SET] = float(force_set)
    p[P.MIRROR] = float(mirrored)
    if turn:
        _turn_slip_params(tir, p)
    if ring is not None:
        _set_ring(p, ring)
    p[P.VERSION] = {"MF52": 52.0, "MF61": 61.0, "MF62": 62.0}[tir.version]
    p[P.FILE_SIDE] = {"LEFT": 1.0, "RIGHT": -1.0}.get(tir.side, 0.0)
    p[P.FNOMIN] = g["FNOMIN"]
    p[P.UNLOADED_RADIUS] = g["UNLOADED_RADIUS"]
    p[P.LONGVL] = g.get("LONGVL", 16.7)
    if not p[P.LONGVL] > 0:
        raise TirError(f"{tir.where('LONGVL')}: expected LONGVL > 0")
    p[P.VXLOW] = max(g.get("VXLOW", 1.0), MIN_VXLOW)
    p[P.FZMIN] = max(g.get("FZMIN", 0.0), 0.0)
    p[P.FZMAX] = g.get("FZMAX", math.inf)
    if not p[P.FZMAX] > p[P.FZMIN]:
        raise TirError(f"{tir.where('FZMAX')}: expected FZMAX > FZMIN")
    for key, wide in _WIDE.items():
        p[P[key]] = g.get(key, wide) if limit_slip else wide
    # inflation pressure (MF 6.x)
    p0 = g.get("NOMPRES", g.get("INFLPRES", 0.0))
    pres = inflation_pressure if inflation_pressure is not None else g.get("INFLPRES", p0)
    if p0 > 0 and not is52:
        pres = min(max(pres, g.get("PRESMIN", 0.0)), g.get("PRESMAX", math.inf))
        p[P.DPI], p[P.PRATIO] = (pres - p0) / p0, max(pres / p0, 1e-6)
    else:
        p[P.DPI], p[P.PRATIO] = 0.0, 1.0
    p[P.LSVYG] = p[P.LVY] if is52 else p[P.LKYC]
    p[P.FE_X] = float(p[P.RBX1] == 0.0 or p[P.RCX1] == 0.0)
    p[P.FE_Y] = float(p[P.RBY1] == 0.0 or p[P.RCY1] == 0.0)
    if g.get("PTX1", 0.0) > 0:
        p[P.SIGX_MODE] = 0.0
    elif g.get("LONGITUDINAL_STIFFNESS", 0.0) > 0:
        p[P.SIGX_MODE] = 1.0
    else:
        p[P.SIGX_MODE] = 2.0
    if g.get("PTY1", 0.0) > 0 and g.get("PTY2", 0.0) > 0:
        p[P.SIGY_MODE] = 0.0
    elif g.get("LATERAL_STIFFNESS", 0.0) > 0:
        p[P.SIGY_MODE] = 1.0
    else:
        p[P.SIGY_MODE] = 2.0
    cx, cy = damping if damping is not None else (0.5 * p[P.FNOMIN], 1.0 * p[P.FNOMIN])
    p[P.DAMP_X], p[P.DAMP_Y] = cx, cy
    return p


def _turn_slip_params(tir: TirFile, p: np.ndarray) -> None:
    """Turn-slip coefficients ([TURNSLIP_COEFFICIENTS], MF 6.x): all needed, QDRP1 in (0, 2),
    PHYP1 > 0, PHYP4 <= 1, PECP1 (1 + PECP2 dfz) < 1 at Fz0."""
    g = tir.params
    if tir.version == "MF52":
        raise TirError(f"{tir.path}: turn slip needs an MF 6.1/6.2 file (FITTYP 61/62); this one is MF 5.2")
    for key in TURN_SLIP:
        if key not in g:
            raise TirError(f"{tir.path}: {key} is missing; turn slip needs the [TURNSLIP_COEFFICIENTS] section")
        p[P[key]] = g[key]
    checks = (("QDRP1", 0.0 < g["QDRP1"] < 2.0, "0 < QDRP1 < 2"), ("PHYP1", g["PHYP1"] > 0, "PHYP1 > 0"),
              ("PHYP4", g["PHYP4"] <= 1.0, "PHYP4 <= 1"), ("PECP1", g["PECP1"] < 1.0, "PECP1 < 1"))
    for key, ok, text in checks:
        if not ok:
            raise TirError(f"{tir.where(key)}: expected {text}, got {key} = {g[key]:g}")
    p[P.TURN] = 1.0


# --------------------------------------------------------------------------------------
# radii (plain functions, MF 6.1: [P] eqs. 1-7; Pacejka 2012 appendix 3, eq. A3.3)
# --------------------------------------------------------------------------------------
def _get(tir: TirFile, key: str, default: float) -> float:
    """A vertical coefficient, also under ExternData's names without the underscore (QV1 ...)."""
    if key in tir.params:
        return tir.params[key]
    return tir.params.get(key.replace("Q_", "Q", 1), default)


def _dpi(tir: TirFile, pressure: float | None) -> float:
    p0 = tir.params.get("NOMPRES", tir.params.get("INFLPRES", 0.0))
    if tir.version == "MF52" or not p0 > 0:
        return 0.0
    p = pressure if pressure is not None else tir.params.get("INFLPRES", p0)
    return (p - p0) / p0


def vertical_coefficients(tir: TirFile) -> tuple[float, float]:
    """(Q_FZ1, Q_FZ2) of Fz = Fz0 (Q_FZ1 rho/R0 + Q_FZ2 (rho/R0)^2); Q_FZ1 from VERTICAL_STIFFNESS
    Cz (the stiffness at Fz0) when not given: Q_FZ1 = sqrt((Cz R0/Fz0)^2 - 4 Q_FZ2) [P eq. 4]."""
    fz0, r0 = tir.params["FNOMIN"], tir.params["UNLOADED_RADIUS"]
    q2 = _get(tir, "Q_FZ2", 0.0)
    q1 = _get(tir, "Q_FZ1", 0.0)
    if q1 == 0.0:
        cz = tir.params.get("VERTICAL_STIFFNESS")
        if cz is None:
            raise TirError(f"{tir.path}: VERTICAL_STIFFNESS (or Q_FZ1) is missing; the vertical stiffness needs it")
        arg = (cz * r0 / fz0) ** 2 - 4.0 * q2
        if arg <= 0:
            raise TirError(f"{tir.where('Q_FZ2')}: expected (VERTICAL_STIFFNESS R0/FNOMIN)^2 > 4 Q_FZ2")
        q1 = math.sqrt(arg)
    return q1, q2


def free_radius(tir: TirFile, omega: float = 0.0) -> float:
    """Centrifugal growth of the free radius [P eq. 1]: R_omega = R0 (Q_RE0 + Q_V1 (omega R0/V0)^2)."""
    r0, v0 = tir.params["UNLOADED_RADIUS"], tir.params.get("LONGVL", 16.7)
    return r0 * (_get(tir, "Q_RE0", 1.0) + _get(tir, "Q_V1", 0.0) * (omega * r0 / v0) ** 2)


def effective_rolling_radius(tir: TirFile, fz: float, omega: float = 0.0, pressure: float | None = None) -> float:
    """Re = R_omega - (Fz0/Cz) (DREFF atan(BREFF Fz/Fz0) + FREFF Fz/Fz0) [P eq. 7],
    Cz = VERTICAL_STIFFNESS (1 + PFZ1 dpi) (from Q_FZ1/Q_FZ2 when absent)."""
    fz0 = tir.params["FNOMIN"]
    cz = vertical_stiffness(tir) * (1.0 + tir.params.get("PFZ1", 0.0) * _dpi(tir, pressure))
    x = max(fz, 0.0) / fz0
    g = tir.params
    return free_radius(tir, omega) - fz0 / cz * (g.get("DREFF", 0.0) * math.atan(g.get("BREFF", 0.0) * x)
                                                  + g.get("FREFF", 0.0) * x)


def loaded_radius(tir: TirFile, fz: float, omega: float = 0.0, fx: float = 0.0, fy: float = 0.0,
                  pressure: float | None = None) -> float:
    """Loaded radius R_l = R_omega - rho from the MF 6.1 load-deflection relation
    [B eq. A3.3; P eqs. 3-5]:
        Fz = (1 + Q_V2 |omega| R0/V0 - (Q_FCX Fx/Fz0)^2 - (Q_FCY Fy/Fz0)^2) (1 + PFZ1 dpi)
             * (Q_FZ1 rho/R0 + Q_FZ2 (rho/R0)^2) Fz0
    solved for the deflection rho >= 0 (MF 6.2's camber and Fy-shift terms are not included)."""
    fz0, r0, v0 = tir.params["FNOMIN"], tir.params["UNLOADED_RADIUS"], tir.params.get("LONGVL", 16.7)
    q1, q2 = vertical_coefficients(tir)
    corr = (1.0 + _get(tir, "Q_V2", 0.0) * abs(omega) * r0 / v0 - (_get(tir, "Q_FCX", 0.0) * fx / fz0) ** 2
            - (_get(tir, "Q_FCY", 0.0) * fy / fz0) ** 2) * (1.0 + tir.params.get("PFZ1", 0.0) * _dpi(tir, pressure))
    c = max(fz, 0.0) / (fz0 * corr)
    x = c / q1 if q2 == 0.0 else (-q1 + math.sqrt(q1 * q1 + 4.0 * q2 * c)) / (2.0 * q2)
    return free_radius(tir, omega) - max(x, 0.0) * r0


def vertical_stiffness(tir: TirFile) -> float:
    """VERTICAL_STIFFNESS [N/m], else the slope of the load-deflection curve at Fz0:
    Fz0/R0 sqrt(Q_FZ1^2 + 4 Q_FZ2) (= Q_FZ1 Fz0/R0 when Q_FZ2 = 0)."""
    if "VERTICAL_STIFFNESS" in tir.params:
        return tir.params["VERTICAL_STIFFNESS"]
    q1, q2 = vertical_coefficients(tir)
    return tir.params["FNOMIN"] / tir.params["UNLOADED_RADIUS"] * math.sqrt(q1 * q1 + 4.0 * q2)


# --------------------------------------------------------------------------------------
# the TireModel
# --------------------------------------------------------------------------------------
class MagicFormulaTire(TireModel):
    """Magic Formula tyre from a .tir file (path or TirFile); see the module docstring.

    ``inflation_pressure`` [Pa] overrides INFLPRES; ``limit_slip=False`` lifts the file's
    slip/camber ranges; ``damping`` = (c_x, c_y) [N s/m] of the low-speed slip damping.
    ``vertical_stiffness``: VERTICAL_STIFFNESS (else from Q_FZ1/Q_FZ2) times (1 + PFZ1 dpi);
    ``vertical_damping``: VERTICAL_DAMPING, 0 when the file has none.
    ``transient``: relaxation (True), steady-state slip (False), or None for the file's USE_MODE
    (dynamics digit 0: steady state). ``dynamics``: "plain" (the Magic Formula on the wheel) or
    "rigid-ring" (the belt ring of vtr_env.tire.ring: in the simulator a belt body joined to the
    rim, the slips from the belt, the contact patch on the residual springs), None for the file's
    USE_MODE (dynamics digit 3: rigid ring). ``turn_slip``: None follows USE_MODE (force set 5).
    """

    n_state = 2
    model_id = MODEL_ID

    def __init__(self, source: str | Path | TirFile, inflation_pressure: float | None = None,
                 limit_slip: bool = True, damping: tuple[float, float] | None = None,
                 transient: bool | None = True, dynamics: str | None = "plain", turn_slip: bool | None = None):
        self.tir = source if isinstance(source, TirFile) else read_tir(source)
        self.version = self.tir.version
        self.inflation_pressure = inflation_pressure
        _, dyn_digit, contact_digit, _ = use_mode(self.tir)
        if dynamics is None:
            dynamics = "rigid-ring" if dyn_digit == 3 else "plain"
        if dynamics not in DYNAMICS:
            raise ValueError(f"tire dynamics: expected one of {', '.join(DYNAMICS)}, got {dynamics!r}")
        if transient is None:
            transient = dyn_digit != 0
        if dynamics == "rigid-ring" and not transient:
            raise ValueError("tire: transient = false is for the plain tire; the rigid ring's contact patch "
                             "relaxes through its residual stiffness")
        self.dynamics = dynamics
        self.ring = ring_parameters(self.tir) if dynamics == "rigid-ring" else None
        self._p = build_params(self.tir, inflation_pressure, limit_slip, damping, turn_slip, self.ring)
        if not transient:   # steady-state slip (see STEADY_SIGMA)
            self._p[P.SIGX_MODE] = self._p[P.SIGY_MODE] = 3.0
        self.turn_slip = self._p[P.TURN] != 0.0
        self.n_state = 3 if self.turn_slip else 2
        # the contact method USE_MODE's contact digit selects (4, 5: the road enveloped)
        self.contact_method = "enveloping" if contact_digit in (4, 5) else "point"
        self.unloaded_radius = free_radius(self.tir)          # UNLOADED_RADIUS x Q_RE0, standing
        # at Fz0, with the pressure effect Cz = Cz0 (1 + PFZ1 dpi) of [P] eq. 5 (MF 6.x)
        self.vertical_stiffness = vertical_stiffness(self.tir) * (
            1.0 + self.tir.params.get("PFZ1", 0.0) * _dpi(self.tir, inflation_pressure))
        self.vertical_damping = self.tir.params.get("VERTICAL_DAMPING", 0.0)
        self.nominal_load = self.tir.params["FNOMIN"]
        for lo, hi, what in self.unphysical_loads():
            warnings.warn(f"{self.tir.path}: {what} {load_range_text(lo, hi)}: the file's fit creates energy there "
                          "(a run that enters that range says so in its note)", TireFitWarning, stacklevel=2)
        if self.ring is not None:
            self._check_ring()

    def _check_ring(self):
        """A positive residual stiffness in every direction at FNOMIN (vtr_env.tire.ring)."""
        ring, g, where = self.ring, self.tir.params, self.tir.path
        fz0 = self.nominal_load
        rl = self.loaded_radius(fz0)
        cx, cy = carcass_stiffness(self._p, fz0)
        cpsi = g["YAW_STIFFNESS"] * (1.0 + g.get("PCMZ1", 0.0) * self._p[P.DPI])
        comp = residual_compliances(ring, cx, cy, cpsi, rl)
        belt = (f"BELT_MASS {ring.mass:g} kg, BELT_IXX {ring.ixx:g} kg m^2, BELT_IYY {ring.iyy:g} kg m^2, "
                f"FREQ_LONG {ring.freq_long:g} Hz, FREQ_LAT {ring.freq_lat:g} Hz, FREQ_YAW {ring.freq_yaw:g} Hz, "
                f"FREQ_WINDUP {ring.freq_windup:g} Hz")
        for (key, total, unit), c in zip((("LONGITUDINAL_STIFFNESS", cx, "N/m"), ("LATERAL_STIFFNESS", cy, "N/m"),
                                          ("YAW_STIFFNESS", cpsi, "N m/rad")), comp, strict=True):
            if not c > 0.0:
                raise TirError(f"{where}: {key} {total:.6g} {unit} at FNOMIN is stiffer than the belt ring alone "
                               f"({belt}; loaded radius {rl:.4g} m): no residual stiffness is left for the "
                               f"contact patch")
        if not self.vertical_stiffness < ring.k_x:
            raise TirError(f"{where}: VERTICAL_STIFFNESS {self.vertical_stiffness:.6g} N/m is stiffer than the "
                           f"belt's vertical sidewall {ring.k_x:.6g} N/m ({belt}): no residual vertical stiffness")

    def params(self) -> np.ndarray:
        return self._p

    def for_step(self, h: float) -> "MagicFormulaTire":
        """This tire as the simulator integrates it at step h [s]: a rigid ring's belt modes matched
        to the step (vtr_env.tire.ring.RingParameters.for_step), the plain tire itself. The
        step must also resolve the belt's modes standing on the road (ring_modes at FNOMIN, where
        the residual springs stiffen them: up to 109 Hz for PacejkaBook_Defaults.tir, whose free
        modes end at 80 Hz): omega h <= MAX_MODE_STEP, else a one-line ValueError (2 ms passes)."""
        if self.ring is None:
            return self
        name, f = max(self.ring_modes(self.tir.params["FNOMIN"]).items(), key=lambda kv: kv[1])
        if 2.0 * math.pi * f * h > MAX_MODE_STEP:
            raise ValueError(f"timestep {h} s: the rigid ring's {name} mode on the road ({f:.1f} Hz at FNOMIN) needs "
                             f"a step of at most {MAX_MODE_STEP / (2.0 * math.pi * f):.3g} s "
                             f"(omega h <= {MAX_MODE_STEP})")
        tire = copy.copy(self)
        tire.ring = self.ring.for_step(h)
        tire._p = self._p.copy()
        _set_ring(tire._p, tire.ring)
        return tire

    def ring_modes(self, fz: float) -> dict[str, float]:
        """The rigid ring's natural frequencies [Hz] standing on the road at load fz with the rim
        fixed (vtr_env.tire.ring.contact_modes), from the residual stiffnesses at that load."""
        if self.ring is None:
            raise ValueError("ring_modes: this tire has no rigid ring (dynamics = 'plain')")
        rl = self.loaded_radius(fz)
        kcx, kcy, kcpsi = ring_residual(self._p, fz, rl)
        k1, k2 = self.vertical_law()[:2]
        s = k1 + 2.0 * k2 * (self.unloaded_radius - rl)      # the whole tire's dFz/drho at this load
        k_rz = s * self.ring.k_x / (self.ring.k_x - s)
        return contact_modes(self.ring, kcx, kcy, kcpsi, k_rz, rl)

    def vertical_law(self):
        """The MF 6.1 free radius (``free_radius``: Q_RE0, Q_V1), load-deflection relation
        (``loaded_radius``: Q_FZ1, Q_FZ2, Q_V2, Q_FCX, Q_FCY, the pressure factor) and effective
        rolling radius (``effective_rolling_radius``: DREFF, BREFF, FREFF) in the simulator's
        contact stage."""
        g = self.tir.params
        fz0, r0 = g["FNOMIN"], g["UNLOADED_RADIUS"]
        q1, q2 = vertical_coefficients(self.tir)
        pressure = 1.0 + g.get("PFZ1", 0.0) * _dpi(self.tir, self.inflation_pressure)
        v0 = g.get("LONGVL", 16.7)
        return (fz0 * q1 / r0 * pressure, fz0 * q2 / r0 ** 2 * pressure, _get(self.tir, "Q_V2", 0.0) * r0 / v0,
                g.get("DREFF", 0.0), g.get("BREFF", 0.0), g.get("FREFF", 0.0), fz0,
                r0 * _get(self.tir, "Q_V1", 0.0) * (r0 / v0) ** 2, _get(self.tir, "Q_FCX", 0.0),
                _get(self.tir, "Q_FCY", 0.0))

    def compute(self, tire_in, state, dt, tire_out):
        mf_tire(self._p, tire_in, state, dt, tire_out)

    def steady_state(self, fz, kappa=0.0, alpha=0.0, gamma=0.0, vx: float = 16.7, mu: float = 1.0,
                     side: float | None = None) -> np.ndarray:
        """Steady-state (..., 5) Fx, Fy, Mx, My, Mz for broadcast operating points (mf_steady);
        ``side`` is the wheel's side (+1 left, -1 right; default: the file's own TYRESIDE, left
        when it has none): a file is mirrored on the other side. An operating point with a
        NaN or infinite input gives NaN outputs."""
        if side is None:
            side = -1.0 if self.tir.side == "RIGHT" else 1.0
        arrs = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in (fz, kappa, alpha, gamma, vx, mu, side)))
        shape = arrs[0].shape
        flat = [np.ascontiguousarray(a.ravel()) for a in arrs]
        out = np.zeros((flat[0].size, 5))
        mf_steady_many(self._p, *flat, out)
        out[~np.all(np.isfinite(np.stack(flat)), axis=0)] = np.nan
        return out.reshape(shape + (5,))

    def cornering_stiffness(self, fz: float) -> float:
        """|Kya| = |By Cy Dy| [N/rad] at load fz, camber 0, nominal pressure of this tyre."""
        return float(slip_stiffness(self._p, float(fz), 0.0)[1])

    def longitudinal_stiffness(self, fz: float) -> float:
        """Kxk = Bx Cx Dx [N] at load fz, camber 0, with its sign (<= 0: see ``unphysical_loads``)."""
        return float(signed_slip_stiffness(self._p, float(fz), 0.0)[0])

    def unphysical_loads(self, fz_max: float | None = None, n: int = 400) -> list[tuple[float, float, str]]:
        """Load ranges (lo, hi [N], what) up to ``fz_max`` (default max(FZMAX, 3 Fz0)) where the
        file's slip stiffnesses have the unphysical sign: Kxk <= 0 (the tire drives when it
        should brake and spins a free-rolling wheel up) or Kya of the sign opposite to its
        value at Fz0. Found on a grid of ``n`` loads."""
        fz0 = self.nominal_load
        top = fz_max or max(min(self._p[P.FZMAX], 1e7), 3.0 * fz0)
        loads = np.linspace(top / n, top, n)
        k = np.array([signed_slip_stiffness(self._p, float(f), 0.0) for f in loads])
        ky0 = signed_slip_stiffness(self._p, float(fz0), 0.0)[1]
        out = []
        for bad, what in ((k[:, 0] <= 0, "longitudinal slip stiffness Kxk <= 0"),
                          (k[:, 1] * np.sign(ky0) <= 0, "cornering stiffness Kya of the wrong sign")):
            edges = np.flatnonzero(np.diff(np.concatenate([[0], bad.astype(int), [0]])))
            for a, b in zip(edges[::2], edges[1::2]):
                out.append((float(loads[a - 1] if a else 0.0), float(loads[b - 1]) if b < n else math.inf, what))
        return out

    def relaxation_lengths(self, fz: float, gamma: float = 0.0) -> tuple[float, float]:
        sx, sy = relaxation_lengths(self._p, float(fz), float(gamma))
        return float(sx), float(sy)

    def loaded_radius(self, fz: float, omega: float = 0.0, fx: float = 0.0, fy: float = 0.0) -> float:
        return loaded_radius(self.tir, fz, omega, fx, fy, self.inflation_pressure)

    def effective_rolling_radius(self, fz: float, omega: float = 0.0) -> float:
        return effective_rolling_radius(self.tir, fz, omega, self.inflation_pressure)
