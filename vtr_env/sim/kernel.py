"""The per-step vehicle kernel (compiled with numba, cached on disk).

Each physics step, after MuJoCo has computed positions and velocities and before
it computes accelerations, this kernel
  1. finds each wheel's road contact (the effective road plane of the tire's contact
     method, vtr_env.sim.contact), the contact frame (ISO-W), vertical tire force and
     slip velocities, and the road friction at the contact with its texture, slip-speed and
     water-film terms (vtr_env.road.grip.contact_friction)       -> ``contact_stage``
  2. evaluates the tire model in the ISO-W contact frame        -> tire kernels
  3. rotates tire forces and moments to world axes and applies them to the wheel
     bodies; applies spring, damper, stop and anti-roll-bar forces to the travel
     joints, aerodynamic loads to the chassis and the driveline torque to the
     wheel-drive actuators; records the step in the log buffer  -> ``load_stage``
The same stages serve the native MuJoCo callback (vtr_env.sim.native) and the
Python path (any Python tire model), so both give the same physics.

Contact-frame forces act at the contact point C; with the wheel-spin axis a and
road normal n: x_c = (a x n)/|a x n|, y_c = n x x_c, z_c = n. This is the one place
where ISO-W tire axes are turned into the world (and so ISO 8855 vehicle) axes:
F_world = Fx x_c + Fy y_c + Fz n, M_world = Mx x_c + My y_c + Mz n.

A rigid-ring tire (vtr_env.tire.ring; a belt body per wheel, CI_BELT >= 0): the contact point,
its frame and the camber are the rim's (so the steady-state wrench on the rim is the plain
tire's), but the slips and the turn rate come from the belt's motion (its own spin, its
translation and tilt), the wheel load from the residual spring between belt and road
(``ring_vertical_load``, damped by the residual damping), and the tire's loads act on the belt;
the belt is a body of its own, held to the rim by the sidewall (``_sidewall``).

Effective road (enveloping contact): the contact plane's forward slope beta and its change per
distance the wheel centre rolls (the effective curvature) set the rotation rate of the contact
frame, -dbeta/dt; the tread then moves at (Omega_abs + dbeta/dt) R_e relative to it while the
contact point moves along the road at V_W + R_l dbeta/dt, so the slip velocity gains
(R_l - R_e)(pitch rate + curvature Vx) (R_e the effective rolling, R_l the loaded radius): the
rolling-radius slip of a tire over a cleat.
"""
from __future__ import annotations

import cmath
import math

import numba as nb
import numpy as np

from ..road.grip import contact_friction
from ..tire import base as tb
from ..tire.mf import MODEL_ID as MF_ID
from ..tire.mf import mf_tire
from ..tire.physical import BRUSH, FIALA, LINEAR, physical_tire
from .contact import CP_METHOD, ENVELOPING, N_CP, contact_plane, surface_velocity

MAX_POINTS = 16  # spring/damper/torque table points
MAX_GEARS = 8

# corner integer parameters (CI_BELT: the belt body of a rigid-ring tire, -1 without)
(CI_WHEEL, CI_UPRIGHT, CI_ROOT, CI_TRAVEL_Q, CI_TRAVEL_V, CI_SPIN_V, CI_PARTNER, CI_DRIVE_ACT,
 CI_NSPRING, CI_NDAMPER, CI_SIDE, CI_BELT) = range(12)
N_CI = 12
# corner float parameters: suspension, tire radius and vertical stiffness/damping, the contact
# parameter row (vtr_env.sim.contact, N_CP entries from CF_CONTACT), the tire's vertical law
# (CF_KZ1 ... CF_QFCY: TireModel.vertical_law), and the rigid ring's (zeros without one): the
# sidewall's in-plane translational stiffness [N/m] and damping [N s/m] (x and z), lateral (y),
# wind-up [N m/rad, N m s/rad] (matched to the step: vtr_env.tire.ring.RingParameters.for_step) and
# tilt (camber and yaw, the file's: ``_sidewall`` matches them), the residual damping fractions
# DAMP_RESIDUAL, DAMP_VLOW [s] below VXLOW [m/s], the step h [s] and the belt's inertias I_bx, I_by
# [kg m^2]
(CF_PRELOAD, CF_BUMP_CLEAR, CF_BUMP_K, CF_REB_CLEAR, CF_REB_K, CF_ARB, CF_DRIVE_SHARE, CF_R0, CF_KZ,
 CF_CZ) = range(10)
CF_CONTACT = 10
(CF_KZ1, CF_KZ2, CF_KZV, CF_RE_D, CF_RE_B, CF_RE_F, CF_FZ0, CF_R_GROWTH, CF_QFCX, CF_QFCY,
 CF_RING_KZ, CF_RING_CX, CF_RING_KY, CF_RING_CY, CF_RING_KW, CF_RING_CW, CF_TILT_K, CF_TILT_C,
 CF_DAMP_RES, CF_DAMP_VLOW, CF_VXLOW, CF_RING_STEP, CF_BELT_IXX, CF_BELT_IYY,
 CF_HYDROPLANING) = range(CF_CONTACT + N_CP, CF_CONTACT + N_CP + 25)
N_CF = CF_CONTACT + N_CP + 25   # CF_HYDROPLANING: the tire's hydroplaning constant (road.grip.tire_constant)
# vehicle integer parameters
VI_CHASSIS, VI_ROOT, VI_NGEARS, VI_NSRC, VI_TIRE_MODEL = range(5)
N_VI = 5
# vehicle float parameters
# (VF_TC_*: the torque converter, VF_TC_K = 0 without one: capacity factor at stall [rad/s/sqrt(N m)],
# stall torque ratio, coupling speed ratio, engine and pump inertia [kg m^2], idle speed [rad/s])
(VF_DRAG, VF_LIFT_F, VF_LIFT_R, VF_X_F, VF_X_R, VF_FINAL, VF_EFF, VF_UP, VF_DOWN, VF_TC_K, VF_TC_TR0,
 VF_TC_SRC, VF_TC_INERTIA, VF_TC_IDLE) = range(14)
N_VF = 14
# controls
CTL_THROTTLE = 0
CTL_EXTRA_DRIVE = 1      # 4 entries: extra torque per wheel [N m]
CTL_WRENCH = 5           # 6 entries: external force/torque on the chassis CG, world axes
CTL_BRAKE = 11           # 4 entries: brake torque per wheel [N m] (applied as joint friction; logged here)
N_CTL = 15
# vehicle state
# (VS_ENGINE: the engine's speed [rad/s], a state with a torque converter, else the gearbox input's)
VS_T_LAST, VS_GEAR, VS_STATUS, VS_STATUS_CORNER, VS_LOG_N, VS_STATUS_TIME, VS_ENGINE = range(7)
N_VS = 7
# status codes
OK, NAN_STATE, WHEEL_THROUGH_ROAD, MUJOCO_RESET = 0, 1, 2, 3
STATUS_TEXT = {NAN_STATE: "state became NaN or infinite (the simulation diverged)",
               WHEEL_THROUGH_ROAD: "a wheel passed through the road (tire deflection above half the radius)",
               MUJOCO_RESET: "MuJoCo reset the state after an instability (bad accelerations)"}

# per-wheel output channels (name, unit)
WHEEL_CHANNELS = (
    ("Fx", "N"), ("Fy", "N"), ("Fz", "N"), ("Mx", "N m"), ("My", "N m"), ("Mz", "N m"),
    ("slip_ratio", "-"), ("slip_angle", "rad"), ("camber", "rad"), ("inclination", "rad"),
    ("travel", "m"), ("travel_rate", "m/s"), ("spring_force", "N"), ("damper_force", "N"),
    ("spin", "rad/s"), ("vx", "m/s"), ("slip_vx", "m/s"), ("slip_vy", "m/s"), ("road_z", "m"),
    ("friction", "-"), ("contact_x", "m"), ("contact_y", "m"), ("contact_z", "m"),
    ("loaded_radius", "m"), ("rolling_radius", "m"), ("drive_torque", "N m"), ("steer", "rad"),
    ("road_slope", "-"), ("road_curvature", "1/m"), ("turn_rate", "rad/s"),
    ("belt_x", "m"), ("belt_y", "m"), ("belt_z", "m"), ("belt_camber", "rad"), ("belt_yaw", "rad"),
    ("belt_windup", "rad"),
)
(W_FX, W_FY, W_FZ, W_MX, W_MY, W_MZ, W_KAPPA, W_ALPHA, W_CAMBER, W_GAMMA, W_TRAVEL, W_TRAVEL_RATE,
 W_SPRING, W_DAMPER, W_OMEGA, W_VX, W_VSX, W_VSY, W_ROAD_Z, W_MU, W_CX, W_CY, W_CZ, W_RL, W_RE,
 W_DRIVE, W_STEER, W_SLOPE, W_CURV, W_PSI_DOT, W_BELT_X, W_BELT_Y, W_BELT_Z, W_BELT_CAMBER, W_BELT_YAW,
 W_BELT_WINDUP) = range(len(WHEEL_CHANNELS))
# belt_*: a rigid ring's sidewall deflection, the belt against the rim (0 without a ring): x forward
# (along a x z_world, a the spin axis), y along a, z = x x a; camber about x, yaw about z, wind-up
# about a
N_WO = len(WHEEL_CHANNELS)
# per-wheel contact frame kept between the stages: x_c (3), y_c (3), n (3), C - W (3); and the
# wheel centre's x, y (kept to the next step, for the effective road's curvature)
N_FRAME = 14
V_SMALL = 0.1  # [m/s] floor of |Vx| in the *reported* slip ratio and slip angle only


@nb.njit(cache=True, inline="always")
def _interp(tab, n, x):
    """Piecewise-linear table tab[0, :n] -> tab[1, :n], extrapolated with the end slopes."""
    if x <= tab[0, 0]:
        k = 0
    elif x >= tab[0, n - 1]:
        k = n - 2
    else:
        k = 0
        while tab[0, k + 1] < x:
            k += 1
    x0, x1 = tab[0, k], tab[0, k + 1]
    return tab[1, k] + (tab[1, k + 1] - tab[1, k]) * (x - x0) / (x1 - x0)


@nb.njit(cache=True, inline="always")
def _interp_clamped(tab, n, x):
    if x <= tab[0, 0]:
        return tab[1, 0]
    if x >= tab[0, n - 1]:
        return tab[1, n - 1]
    return _interp(tab, n, x)


@nb.njit(cache=True)
def _fail(vstate, code, corner):
    """Record the first failure of a run, with its time and wheel."""
    if vstate[VS_STATUS] == OK:
        vstate[VS_STATUS] = code
        vstate[VS_STATUS_CORNER] = corner
        vstate[VS_STATUS_TIME] = vstate[VS_T_LAST]


@nb.njit(cache=True)
def gate(time, vstate):
    """(dt, advanced): time step since the last kernel call, 0 when time did not advance.

    ``advanced`` is True once per new time, which is when states are integrated and a log
    row is written; repeated calls at one time (mj_forward, finite differences) are not.
    """
    t_last = vstate[VS_T_LAST]
    if time < t_last - 1e-12:  # the state was set back (a rollout, or MuJoCo's reset): re-anchor
        vstate[VS_T_LAST] = time
        return 0.0, True
    if time > t_last + 1e-12:
        dt = time - t_last if t_last > -1e299 else 0.0
        vstate[VS_T_LAST] = time
        return dt, True
    return 0.0, False


@nb.njit(cache=True, inline="always")
def ring_vertical_load(rho_r, k1, k2, kb):
    """(Fz [N], dFz/drho_r [N/m]) of the rigid ring's residual spring at residual deflection rho_r:
    the tire's load-deflection law Fz = k1 rho + k2 rho^2 with the belt's sidewall kb in series,
    rho = Fz/kb + rho_r, solved in closed form (with s = dFz/drho of the whole tire:
    s = kb - sqrt((kb - k1)^2 - 4 k2 kb rho_r), Fz = (s^2 - k1^2)/(4 k2)); linear beyond the load at
    which the tire would reach 0.95 kb (never reached by a real tire)."""
    if k2 <= 0.0:
        k = 1.0 / (1.0 / k1 - 1.0 / kb)
        return k * rho_r, k
    smax = 0.95 * kb
    rmax = ((kb - k1) ** 2 - (kb - smax) ** 2) / (4.0 * k2 * kb)
    r = min(rho_r, rmax)
    s = kb - math.sqrt(max((kb - k1) ** 2 - 4.0 * k2 * kb * r, 0.0))
    f = (s * s - k1 * k1) / (4.0 * k2)
    k = s * kb / (kb - s)
    return f + k * (rho_r - r), k


@nb.njit(cache=True, inline="always")
def _point_velocity(cvel, xpos, xmat, subtree_com, b, root, spin, cx, cy, cz):
    """(velocity of the point (cx, cy, cz) moving with body b less the body's spin ``spin`` about its
    own y axis, and the angular velocity of that non-spinning frame), world axes. MuJoCo's cvel is
    (angular, linear at the root's subtree com)."""
    wx, wy, wz = cvel[b, 0], cvel[b, 1], cvel[b, 2]
    px, py, pz = xpos[b, 0] - subtree_com[root, 0], xpos[b, 1] - subtree_com[root, 1], xpos[b, 2] - subtree_com[root, 2]
    vx = cvel[b, 3] + wy * pz - wz * py               # the body's origin
    vy = cvel[b, 4] + wz * px - wx * pz
    vz = cvel[b, 5] + wx * py - wy * px
    ox, oy, oz = wx - spin * xmat[b, 1], wy - spin * xmat[b, 4], wz - spin * xmat[b, 7]
    qx, qy, qz = cx - xpos[b, 0], cy - xpos[b, 1], cz - xpos[b, 2]
    return vx + oy * qz - oz * qy, vy + oz * qx - ox * qz, vz + ox * qy - oy * qx, ox, oy, oz


@nb.njit(cache=True)
def contact_stage(xpos, xmat, cvel, subtree_com, qvel, ci, cf, road, tire_in, frame, wout, vi, vstate):
    ch = vi[VI_CHASSIS]
    t = max(vstate[VS_T_LAST], 0.0)
    for i in range(ci.shape[0]):
        wb, ub, root, bb = ci[i, CI_WHEEL], ci[i, CI_UPRIGHT], ci[i, CI_ROOT], ci[i, CI_BELT]
        ring = bb >= 0
        cp = cf[i, CF_CONTACT:CF_CONTACT + N_CP]
        if ring:        # the belt's own spin: its angular velocity about its axis against the upright's
            omega = ((cvel[bb, 0] - cvel[ub, 0]) * xmat[bb, 1] + (cvel[bb, 1] - cvel[ub, 1]) * xmat[bb, 4]
                     + (cvel[bb, 2] - cvel[ub, 2]) * xmat[bb, 7])
        else:
            omega = qvel[ci[i, CI_SPIN_V]]
        r0 = cf[i, CF_R0] + cf[i, CF_R_GROWTH] * omega * omega     # free radius, centrifugal growth
        kz, cz = cf[i, CF_KZ], cf[i, CF_CZ]
        wx, wy, wz = xpos[wb, 0], xpos[wb, 1], xpos[wb, 2]
        ax, ay, az = xmat[wb, 1], xmat[wb, 4], xmat[wb, 7]  # spin axis: wheel-frame y in world
        hn = math.hypot(ax, ay)  # horizontal heading of the wheel, for sampling the road
        hx, hy = ay / hn, -ax / hn
        rho_prev = cf[i, CF_R0] - wout[i, W_RL] if wout[i, W_RL] > 0.0 else 0.0
        h, nx, ny, nz, mu = contact_plane(cp, road, wx, wy, hx, hy, rho_prev, t)
        # forward direction x_c = a x n, lateral y_c = n x x_c
        xcx, xcy, xcz = ay * nz - az * ny, az * nx - ax * nz, ax * ny - ay * nx
        norm = math.sqrt(xcx * xcx + xcy * xcy + xcz * xcz)
        if norm < 1e-6:  # wheel lying flat: no contact
            norm = 1e-6
        xcx, xcy, xcz = xcx / norm, xcy / norm, xcz / norm
        ycx, ycy, ycz = ny * xcz - nz * xcy, nz * xcx - nx * xcz, nx * xcy - ny * xcx
        # radial direction towards the road in the wheel plane: -(n - (n.a) a), normalised
        na = nx * ax + ny * ay + nz * az
        rx, ry, rz = nx - na * ax, ny - na * ay, nz - na * az
        rn = math.sqrt(rx * rx + ry * ry + rz * rz)
        rx, ry, rz = rx / rn, ry / rn, rz / rn
        cosr = rx * nx + ry * ny + rz * nz
        r_loaded = (wz - h) * nz / cosr
        defl = r0 - r_loaded
        cx, cy, cz_ = wx - r_loaded * rx, wy - r_loaded * ry, wz - r_loaded * rz
        # velocity of the contact point moving with the upright (non-spinning); for a rigid ring,
        # moving with the belt less its spin; relative to the road surface (a drum moves)
        vx_, vy_, vz_, ox, oy, oz = _point_velocity(cvel, xpos, xmat, subtree_com, bb if ring else ub,
                                                    bb if ring else root, omega if ring else 0.0, cx, cy, cz_)
        svx, svz = surface_velocity(cp, cx)
        vx_ -= svx
        vz_ -= svz
        vlong = vx_ * xcx + vy_ * xcy + vz_ * xcz
        vlat = vx_ * ycx + vy_ * ycy + vz_ * ycz
        vnorm = vx_ * nx + vy_ * ny + vz_ * nz
        psi_dot = ox * nx + oy * ny + oz * nz           # yaw rate about the road normal (turn slip)
        fz0 = cf[i, CF_FZ0]
        shear = (cf[i, CF_QFCX] * wout[i, W_FX] / fz0) ** 2 + (cf[i, CF_QFCY] * wout[i, W_FY] / fz0) ** 2
        factor = (1.0 + cf[i, CF_KZV] * abs(omega)) * (1.0 - shear)
        fs = 0.0
        if ring:        # the residual spring between the belt and the road carries the load
            rho_r = defl - ((xpos[bb, 0] - wx) * rx + (xpos[bb, 1] - wy) * ry + (xpos[bb, 2] - wz) * rz)
            if rho_r > 0.0:
                fs, k_r = ring_vertical_load(rho_r, cf[i, CF_KZ1] * factor, cf[i, CF_KZ2] * factor,
                                             cf[i, CF_RING_KZ])
                avx = abs(vlong)
                vxlow = cf[i, CF_VXLOW]
                wl = 0.5 * (1.0 + math.cos(math.pi * avx / vxlow)) if avx < vxlow else 0.0
                cz = (cf[i, CF_DAMP_RES] + wl * cf[i, CF_DAMP_VLOW]) * k_r
        elif defl > 0.0:     # the tire's vertical law (TireModel.vertical_law)
            fs = (cf[i, CF_KZ1] + cf[i, CF_KZ2] * defl) * defl * factor
        if fs > 0.0:
            fz = fs - cz * vnorm
            if fz < 0.0:
                fz = 0.0
            r_eff = r0 - (fz0 * cf[i, CF_RE_D] * math.atan(cf[i, CF_RE_B] * fs / fz0) + cf[i, CF_RE_F] * fs) / kz
        else:
            fz = 0.0
            r_eff = r0
        vsx = vlong - omega * r_eff
        # effective road: the forward slope, its change per distance rolled (curvature), and the
        # rolling-radius slip of a tire over the curved effective road (module docstring)
        slope = -(nx * hx + ny * hy) / nz
        curv = wout[i, W_CURV]
        ds = (wx - frame[i, 12]) * hx + (wy - frame[i, 13]) * hy      # the wheel centre's travel
        if abs(ds) > 0.2:                       # a jump (the first step after a reset)
            curv = 0.0
        elif abs(ds) > 1e-6:
            curv = (math.atan(slope) - math.atan(wout[i, W_SLOPE])) / ds
        if cp[CP_METHOD] == ENVELOPING:
            vsx += (r_loaded - r_eff) * ((cvel[ub, 0] * ax + cvel[ub, 1] * ay + cvel[ub, 2] * az) + curv * vlong)
        # texture, speed and water act on the road friction (vtr_env.road.grip)
        mu = contact_friction(road, cx, cy, mu, vsx, vlat, vlong, cf[i, CF_HYDROPLANING])
        gamma = math.asin(min(1.0, max(-1.0, na)))
        vdiv = max(abs(vlong), V_SMALL)
        tire_in[i, tb.FZ] = fz
        tire_in[i, tb.VX] = vlong
        tire_in[i, tb.VSX] = vsx
        tire_in[i, tb.VSY] = vlat
        tire_in[i, tb.OMEGA] = omega
        tire_in[i, tb.R_EFF] = r_eff
        tire_in[i, tb.R_LOADED] = r_loaded
        tire_in[i, tb.GAMMA] = gamma
        tire_in[i, tb.MU] = mu
        tire_in[i, tb.KAPPA] = -vsx / vdiv
        tire_in[i, tb.TAN_ALPHA] = vlat / vdiv
        tire_in[i, tb.SIDE] = ci[i, CI_SIDE]
        tire_in[i, tb.PSI_DOT] = psi_dot
        # the contact frame and the lever from the body the tire loads act on (wheel or belt)
        lb = bb if ring else wb
        frame[i, 0], frame[i, 1], frame[i, 2] = xcx, xcy, xcz
        frame[i, 3], frame[i, 4], frame[i, 5] = ycx, ycy, ycz
        frame[i, 6], frame[i, 7], frame[i, 8] = nx, ny, nz
        frame[i, 9], frame[i, 10], frame[i, 11] = cx - xpos[lb, 0], cy - xpos[lb, 1], cz_ - xpos[lb, 2]
        frame[i, 12], frame[i, 13] = wx, wy
        wout[i, W_KAPPA] = -vsx / vdiv
        wout[i, W_ALPHA] = math.atan(vlat / vdiv)
        wout[i, W_GAMMA] = gamma
        wout[i, W_CAMBER] = -ci[i, CI_SIDE] * gamma
        wout[i, W_OMEGA] = omega
        wout[i, W_VX] = vlong
        wout[i, W_VSX] = vsx
        wout[i, W_VSY] = vlat
        wout[i, W_ROAD_Z] = h
        wout[i, W_MU] = mu
        wout[i, W_CX], wout[i, W_CY], wout[i, W_CZ] = cx, cy, cz_
        wout[i, W_RL] = r_loaded
        wout[i, W_RE] = r_eff
        wout[i, W_FZ] = fz
        wout[i, W_SLOPE] = slope
        wout[i, W_CURV] = curv
        wout[i, W_PSI_DOT] = psi_dot
        wout[i, W_STEER] = math.atan2(xcx * xmat[ch, 1] + xcy * xmat[ch, 4] + xcz * xmat[ch, 7],
                                      xcx * xmat[ch, 0] + xcy * xmat[ch, 3] + xcz * xmat[ch, 6])
        if not (math.isfinite(fz) and math.isfinite(vsx) and math.isfinite(vlat)):
            _fail(vstate, NAN_STATE, i)
        elif defl > 0.5 * r0:
            _fail(vstate, WHEEL_THROUGH_ROAD, i)


@nb.njit(cache=True, inline="always")
def _sidewall(cii, cfi, xpos, xmat, cvel, subtree_com, xfrc_applied, wo):
    """The rigid ring's sidewall between the belt (a body of its own, on world slides and hinges:
    outside the vehicle's kinematic tree, so out of its constraint solve) and the rim: the belt's
    deflection against the rim, measured in the non-rotating wheel carrier (as MF-Swift's ring
    equations, so a steady deflection dissipates nothing), its springs and dampers, applied to the
    belt and, reversed, to the rim; the deflections go to ``wo`` (W_BELT_*). Call after the tire's
    loads are on the belt (xfrc_applied).

    With a the rim's spin axis, d the belt's offset from the rim centre and d' its rate in the
    carrier (angular velocity w_u, the upright's), the force is -K d - C d', K = k_x (1 - a a^T) +
    k_y a a^T (C alike). The belt's rotation against the rim, theta (world axes), splits into the
    wind-up theta.a and the tilt tau = theta - (theta.a) a, whose rate in the carrier is
    (w_b - w_r)_perp - Omega tau x a (Omega the belt's spin). Translation and wind-up take the
    stiffness and damping matched to the explicit step (RingParameters.for_step); the tilt takes
    the file's k and c and the moment D below, which also makes MuJoCo's explicit gyroscopic step
    exact. In the complex tilt z = tau.u + i tau.w (u = a x z_world / |.|, forward; w = u x a) the
    belt is I_bx z'' + (c + i L) z' + k z = T, L = I_by Omega, T the tire's moment; the explicit
    step I_bx (v' - v) = h (T - k z - (c + i L) v + D), z' = z + h v', with
        D = alpha (z - T/k) + beta v,
        alpha = k + I_bx (e1 + e2 - 1 - e1 e2) / h^2,  beta = c + i L - I_bx (1 - e1 e2) / h,
    e1, e2 = exp(s h) of the roots s of I_bx s^2 + (c + i L) s + k, has exactly the poles e1, e2 at
    any spin: both whirl modes keep the gyroscopic ring's frequency and damping (a test), stable at
    any spin, and the static deflection stays T/k."""
    bb, wb, ub = cii[CI_BELT], cii[CI_WHEEL], cii[CI_UPRIGHT]
    ax, ay, az = xmat[wb, 1], xmat[wb, 4], xmat[wb, 7]
    # translation: the offset, the rim centre's velocity and the offset's rate in the carrier
    dx, dy, dz = xpos[bb, 0] - xpos[wb, 0], xpos[bb, 1] - xpos[wb, 1], xpos[bb, 2] - xpos[wb, 2]
    rvx, rvy, rvz, wx, wy, wz = _point_velocity(cvel, xpos, xmat, subtree_com, wb, cii[CI_ROOT], 0.0,
                                                xpos[wb, 0], xpos[wb, 1], xpos[wb, 2])
    ux_, uy_, uz_ = cvel[ub, 0], cvel[ub, 1], cvel[ub, 2]
    vdx = cvel[bb, 3] - rvx - (uy_ * dz - uz_ * dy)     # the belt's centre is its subtree's com
    vdy = cvel[bb, 4] - rvy - (uz_ * dx - ux_ * dz)
    vdz = cvel[bb, 5] - rvz - (ux_ * dy - uy_ * dx)
    da, vda = dx * ax + dy * ay + dz * az, vdx * ax + vdy * ay + vdz * az
    kx, cx, ky, cy = cfi[CF_RING_KZ], cfi[CF_RING_CX], cfi[CF_RING_KY], cfi[CF_RING_CY]
    fa = -(ky - kx) * da - (cy - cx) * vda
    fx = -kx * dx - cx * vdx + fa * ax
    fy = -kx * dy - cx * vdy + fa * ay
    fz = -kx * dz - cx * vdz + fa * az
    # rotation: R_b R_r^T = exp([theta]), theta in world axes
    r00 = r01 = r02 = r10 = r11 = r12 = r20 = r21 = r22 = 0.0
    for c in range(3):
        b0, b1, b2 = xmat[bb, c], xmat[bb, 3 + c], xmat[bb, 6 + c]
        w0, w1, w2 = xmat[wb, c], xmat[wb, 3 + c], xmat[wb, 6 + c]
        r00 += b0 * w0
        r01 += b0 * w1
        r02 += b0 * w2
        r10 += b1 * w0
        r11 += b1 * w1
        r12 += b1 * w2
        r20 += b2 * w0
        r21 += b2 * w1
        r22 += b2 * w2
    sx, sy, sz = 0.5 * (r21 - r12), 0.5 * (r02 - r20), 0.5 * (r10 - r01)
    sn = math.sqrt(sx * sx + sy * sy + sz * sz)
    f = math.atan2(sn, 0.5 * (r00 + r11 + r22 - 1.0)) / sn if sn > 1e-12 else 1.0
    tx, ty, tz = f * sx, f * sy, f * sz
    wind = tx * ax + ty * ay + tz * az
    tx, ty, tz = tx - wind * ax, ty - wind * ay, tz - wind * az
    ox, oy, oz = cvel[bb, 0] - wx, cvel[bb, 1] - wy, cvel[bb, 2] - wz
    vwind = ox * ax + oy * ay + oz * az
    spin = (cvel[bb, 0] - ux_) * ax + (cvel[bb, 1] - uy_) * ay + (cvel[bb, 2] - uz_) * az
    vtx = ox - vwind * ax - spin * (ty * az - tz * ay)
    vty = oy - vwind * ay - spin * (tz * ax - tx * az)
    vtz = oz - vwind * az - spin * (tx * ay - ty * ax)
    # the tilt plane: u forward, w = u x a
    hn = math.hypot(ax, ay)
    ex, ey = ay / hn, -ax / hn
    gx, gy, gz = ey * az, -ex * az, ex * ay - ey * ax
    h, ixx, k, c = cfi[CF_RING_STEP], cfi[CF_BELT_IXX], cfi[CF_TILT_K], cfi[CF_TILT_C]
    lam = cfi[CF_BELT_IYY] * spin
    b = c + 1j * lam
    root = cmath.sqrt(b * b - 4.0 * ixx * k)
    e1 = cmath.exp((root - b) * (0.5 * h / ixx))
    e2 = cmath.exp((-root - b) * (0.5 * h / ixx))
    alpha = k + ixx * (e1 + e2 - 1.0 - e1 * e2) / (h * h)
    beta = c + 1j * lam - ixx * (1.0 - e1 * e2) / h
    z = (tx * ex + ty * ey) + 1j * (tx * gx + ty * gy + tz * gz)
    v = (vtx * ex + vty * ey) + 1j * (vtx * gx + vty * gy + vtz * gz)
    t_tire = (xfrc_applied[bb, 3] * ex + xfrc_applied[bb, 4] * ey) + 1j * (
        xfrc_applied[bb, 3] * gx + xfrc_applied[bb, 4] * gy + xfrc_applied[bb, 5] * gz)
    dm = alpha * (z - t_tire / k) + beta * v - k * z - c * v
    mw = -cfi[CF_RING_KW] * wind - cfi[CF_RING_CW] * vwind
    mx = dm.real * ex + dm.imag * gx + mw * ax
    my = dm.real * ey + dm.imag * gy + mw * ay
    mz = dm.imag * gz + mw * az
    xfrc_applied[bb, 0] += fx
    xfrc_applied[bb, 1] += fy
    xfrc_applied[bb, 2] += fz
    xfrc_applied[bb, 3] += mx
    xfrc_applied[bb, 4] += my
    xfrc_applied[bb, 5] += mz
    xfrc_applied[wb, 0], xfrc_applied[wb, 1], xfrc_applied[wb, 2] = -fx, -fy, -fz
    xfrc_applied[wb, 3] = -mx - (dy * fz - dz * fy)
    xfrc_applied[wb, 4] = -my - (dz * fx - dx * fz)
    xfrc_applied[wb, 5] = -mz - (dx * fy - dy * fx)
    wo[W_BELT_X] = dx * ex + dy * ey
    wo[W_BELT_Y] = da
    wo[W_BELT_Z] = dx * gx + dy * gy + dz * gz
    wo[W_BELT_CAMBER] = z.real
    wo[W_BELT_YAW] = z.imag
    wo[W_BELT_WINDUP] = wind


@nb.njit(cache=True, inline="always")
def _torque_converter(vf, src, nsrc, throttle, w_turbine, dt, advanced, vstate):
    """The turbine torque [N m] of a torque converter (vtr_env.vehicles.spec.TorqueConverter) at
    turbine speed ``w_turbine`` [rad/s], and one explicit step of the engine's speed w_e (VS_ENGINE):
    I_e dw_e/dt = |throttle| T_e(w_e) - T_p, held at the idle speed from below (the idle governor).
    Speed ratio SR = w_t / w_e: below the coupling ratio SR_c the converter multiplies the pump
    torque T_p = (w_e / K)^2 by TR0 + (1 - TR0) SR / SR_c (K the capacity factor at stall, TR0 the
    stall torque ratio); above it it is a fluid coupling (TR = 1) whose torque falls linearly to 0
    at SR = 1; the turbine overrunning the pump (SR > 1) drives it back alike (engine braking). A
    negative throttle (reverse) reverses the turbine torque."""
    we = vstate[VS_ENGINE]
    if we <= 0.0:              # a fresh start (reset, or the state set back): the engine turns with the gearbox
        we = w_turbine
    we = max(we, vf[VF_TC_IDLE])
    sr = w_turbine / we
    src_ = vf[VF_TC_SRC]
    tr = 1.0
    if sr < src_:
        cap = 1.0
        tr = vf[VF_TC_TR0] + (1.0 - vf[VF_TC_TR0]) * sr / src_
    elif sr < 1.0:
        cap = (1.0 - sr) / (1.0 - src_)
    else:
        cap = -min((sr - 1.0) / (1.0 - src_), 1.0)
    t_pump = cap * (we / vf[VF_TC_K]) ** 2
    if advanced and dt > 0.0:
        t_eng = abs(throttle) * _interp_clamped(src, nsrc, we)
        we = max(we + dt * (t_eng - t_pump) / vf[VF_TC_INERTIA], vf[VF_TC_IDLE])
    vstate[VS_ENGINE] = we
    return -tr * t_pump if throttle < 0.0 else tr * t_pump


@nb.njit(cache=True)
def load_stage(xpos, xmat, cvel, subtree_com, qpos, qvel, qacc, ctrl, qfrc_applied, xfrc_applied,
               ci, cf, spring_tab, damper_tab, vi, vf, gears, src, ctl, tire_out, frame, wout, vstate,
               dt, advanced, log, time, mount):
    nc = ci.shape[0]
    # --- tire loads on the wheel bodies ---
    for i in range(nc):
        wb = ci[i, CI_BELT] if ci[i, CI_BELT] >= 0 else ci[i, CI_WHEEL]    # a rigid ring takes the loads
        fx, fy, fz = tire_out[i, tb.FX], tire_out[i, tb.FY], wout[i, W_FZ]
        mx, my, mz = tire_out[i, tb.MX], tire_out[i, tb.MY], tire_out[i, tb.MZ]
        f0 = fx * frame[i, 0] + fy * frame[i, 3] + fz * frame[i, 6]
        f1 = fx * frame[i, 1] + fy * frame[i, 4] + fz * frame[i, 7]
        f2 = fx * frame[i, 2] + fy * frame[i, 5] + fz * frame[i, 8]
        rx, ry, rz = frame[i, 9], frame[i, 10], frame[i, 11]
        xfrc_applied[wb, 0] = f0
        xfrc_applied[wb, 1] = f1
        xfrc_applied[wb, 2] = f2
        xfrc_applied[wb, 3] = ry * f2 - rz * f1 + mx * frame[i, 0] + my * frame[i, 3] + mz * frame[i, 6]
        xfrc_applied[wb, 4] = rz * f0 - rx * f2 + mx * frame[i, 1] + my * frame[i, 4] + mz * frame[i, 7]
        xfrc_applied[wb, 5] = rx * f1 - ry * f0 + mx * frame[i, 2] + my * frame[i, 5] + mz * frame[i, 8]
        wout[i, W_FX], wout[i, W_FY] = fx, fy
        wout[i, W_MX], wout[i, W_MY], wout[i, W_MZ] = mx, my, mz
        if ci[i, CI_BELT] >= 0:
            _sidewall(ci[i], cf[i], xpos, xmat, cvel, subtree_com, xfrc_applied, wout[i])
    # --- suspension: spring, damper, stops, anti-roll bar (force > 0 pushes the wheel down) ---
    for i in range(nc):
        if ci[i, CI_TRAVEL_Q] < 0:      # a linkage corner: its forces come from linkage_forces
            continue
        # deflection: the travel less the attachment's own motion (a flexible body; else mount = 0)
        q = qpos[ci[i, CI_TRAVEL_Q]] - mount[i, 0]
        qd = qvel[ci[i, CI_TRAVEL_V]] - mount[i, 1]
        fs = cf[i, CF_PRELOAD] + _interp(spring_tab[i], ci[i, CI_NSPRING], q)
        if q > cf[i, CF_BUMP_CLEAR]:
            fs += cf[i, CF_BUMP_K] * (q - cf[i, CF_BUMP_CLEAR])
        elif q < -cf[i, CF_REB_CLEAR]:
            fs += cf[i, CF_REB_K] * (q + cf[i, CF_REB_CLEAR])
        p = ci[i, CI_PARTNER]
        if p >= 0:
            fs += cf[i, CF_ARB] * (q - (qpos[ci[p, CI_TRAVEL_Q]] - mount[p, 0]))
        fd = _interp(damper_tab[i], ci[i, CI_NDAMPER], qd)
        qfrc_applied[ci[i, CI_TRAVEL_V]] = -(fs + fd)
        mount[i, 2] = fs + fd
        wout[i, W_TRAVEL] = q
        wout[i, W_TRAVEL_RATE] = qd
        wout[i, W_SPRING] = fs
        wout[i, W_DAMPER] = fd
    # --- driveline: torque source, gearbox with automatic shifts, open differentials ---
    share_sum = 0.0
    w_mean = 0.0
    for i in range(nc):
        s = cf[i, CF_DRIVE_SHARE]
        share_sum += s
        w_mean += s * qvel[ci[i, CI_SPIN_V]]
    w_mean = w_mean / share_sum if share_sum > 0 else 0.0
    ngears = vi[VI_NGEARS]
    g = int(vstate[VS_GEAR])
    ratio = gears[g] * vf[VF_FINAL]
    w_src = abs(w_mean) * ratio
    if advanced and dt > 0.0 and ngears > 1:
        if w_src > vf[VF_UP] and g < ngears - 1:
            g += 1
        elif w_src < vf[VF_DOWN] and g > 0:
            g -= 1
        vstate[VS_GEAR] = g
        ratio = gears[g] * vf[VF_FINAL]
        w_src = abs(w_mean) * ratio
    if vf[VF_TC_K] > 0.0:      # the torque converter between engine and gearbox (w_src: its turbine)
        t_src = _torque_converter(vf, src, vi[VI_NSRC], ctl[CTL_THROTTLE], w_src, dt, advanced, vstate)
    else:
        vstate[VS_ENGINE] = w_src
        t_src = ctl[CTL_THROTTLE] * _interp_clamped(src, vi[VI_NSRC], w_src)
    t_wheels = t_src * ratio * vf[VF_EFF]
    for i in range(nc):
        t = cf[i, CF_DRIVE_SHARE] * t_wheels + ctl[CTL_EXTRA_DRIVE + i]
        ctrl[ci[i, CI_DRIVE_ACT]] = t
        wout[i, W_DRIVE] = t
    # --- aerodynamics and external wrench on the chassis ---
    ch, root = vi[VI_CHASSIS], vi[VI_ROOT]
    ox, oy, oz = cvel[ch, 0], cvel[ch, 1], cvel[ch, 2]
    px, py, pz = xpos[ch, 0] - subtree_com[root, 0], xpos[ch, 1] - subtree_com[root, 1], xpos[ch, 2] - subtree_com[root, 2]
    vx_ = cvel[ch, 3] + oy * pz - oz * py
    vy_ = cvel[ch, 4] + oz * px - ox * pz
    vz_ = cvel[ch, 5] + ox * py - oy * px
    u = vx_ * xmat[ch, 0] + vy_ * xmat[ch, 3] + vz_ * xmat[ch, 6]
    fbx = -vf[VF_DRAG] * u * abs(u)
    lf, lr = vf[VF_LIFT_F] * u * u, vf[VF_LIFT_R] * u * u
    fbz = lf + lr
    tby = -(vf[VF_X_F] * lf + vf[VF_X_R] * lr)
    for k in range(3):
        xfrc_applied[ch, k] = xmat[ch, 3 * k] * fbx + xmat[ch, 3 * k + 2] * fbz + ctl[CTL_WRENCH + k]
        xfrc_applied[ch, 3 + k] = xmat[ch, 3 * k + 1] * tby + ctl[CTL_WRENCH + 3 + k]
    # --- log one row per advanced step ---
    for k in range(qpos.shape[0]):
        if not math.isfinite(qpos[k]):
            _fail(vstate, NAN_STATE, -1)
    if advanced:
        n = int(vstate[VS_LOG_N])
        if n < log.shape[0]:
            row = log[n]
            row[0] = time
            j = _put(row, 1, qpos)
            j = _put(row, j, qvel)
            j = _put(row, j, qacc)
            j = _put(row, j, ctrl)
            j = _put(row, j, ctl)
            row[j] = vstate[VS_GEAR]
            row[j + 1] = vstate[VS_ENGINE]
            _put(row, j + 2, wout.ravel())
            vstate[VS_LOG_N] = n + 1


@nb.njit(cache=True, inline="always")
def _put(row, j, values):
    row[j:j + values.shape[0]] = values
    return j + values.shape[0]


@nb.njit(cache=True)
def builtin_tire(model_id, tire_p, tire_in, tire_state, dt, tire_out):
    if model_id == BRUSH or model_id == FIALA or model_id == LINEAR:
        physical_tire(tire_p, tire_in, tire_state, dt, tire_out)
    elif model_id == MF_ID:
        mf_tire(tire_p, tire_in, tire_state, dt, tire_out)
    else:
        for i in range(tire_out.shape[0]):
            for k in range(tire_out.shape[1]):
                tire_out[i, k] = 0.0


@nb.njit(cache=True)
def vehicle_step(time, xpos, xmat, cvel, subtree_com, qpos, qvel, qacc, ctrl, qfrc_applied, xfrc_applied,
                 ci, cf, spring_tab, damper_tab, vi, vf, gears, src, tire_p, road, ctl, tire_state,
                 vstate, wout, tire_in, tire_out, frame, log, mode_adr, mode_phi, mount, lk_i, lk_f, lk_tab):
    """One full kernel call (native path, built-in tire models)."""
    if time < vstate[VS_T_LAST] - 1e-12:
        # the state was set back (a rollout starting a new trajectory): start the tires afresh
        tire_state[:] = 0.0
        vstate[VS_GEAR] = 0.0
        vstate[VS_ENGINE] = 0.0
    dt, advanced = gate(time, vstate)
    contact_stage(xpos, xmat, cvel, subtree_com, qvel, ci, cf, road, tire_in, frame, wout, vi, vstate)
    builtin_tire(vi[VI_TIRE_MODEL], tire_p, tire_in, tire_state, dt, tire_out)
    body_mode_mounts(qpos, qvel, mode_adr, mode_phi, mount)
    linked = lk_i.shape[0] > 0
    if linked:
        linkage_forces(xpos, xmat, cvel, subtree_com, qpos, qvel, qfrc_applied, xfrc_applied, vi, wout, vstate,
                       lk_i, lk_f, lk_tab)
    load_stage(xpos, xmat, cvel, subtree_com, qpos, qvel, qacc, ctrl, qfrc_applied, xfrc_applied,
               ci, cf, spring_tab, damper_tab, vi, vf, gears, src, ctl, tire_out, frame, wout, vstate,
               dt, advanced, log, time, mount)
    if linked:
        linkage_finish(xmat, ctrl, xfrc_applied, vi, vstate, log, lk_i, lk_f)
    body_mode_forces(qfrc_applied, mode_adr, mode_phi, mount)


# ---- the flexible body (vtr_env.nvh; active only with a spec's [body_modes]) ----
# The modes are MuJoCo slide joints (vtr_env.model.mjcf_builder.add_body_modes); the kernel couples
# them to the suspension. mode_adr (2, n + 1): [0, 0] = n modes, [0, 1:] their qpos addresses,
# [1, 1:] their dof addresses; mode_phi (corners, >= n): the shape values at the attachments;
# mount (corners, 3): the attachment's displacement u = sum_r phi_r q_r and velocity (body z),
# and the suspension force on the body there, F (spring + damper, > 0 pushing the body up).


@nb.njit(cache=True)
def body_mode_mounts(qpos, qvel, mode_adr, mode_phi, mount):
    """The attachments' displacement and velocity from the modal coordinates (before load_stage)."""
    n = mode_adr[0, 0]
    for i in range(mount.shape[0]):
        u = 0.0
        v = 0.0
        for r in range(n):
            u += mode_phi[i, r] * qpos[mode_adr[0, r + 1]]
            v += mode_phi[i, r] * qvel[mode_adr[1, r + 1]]
        mount[i, 0] = u
        mount[i, 1] = v


@nb.njit(cache=True)
def body_mode_forces(qfrc_applied, mode_adr, mode_phi, mount):
    """Modal forces Q_r = sum_c phi_cr F_c of the suspension forces (after load_stage)."""
    n = mode_adr[0, 0]
    for r in range(n):
        f = 0.0
        for i in range(mount.shape[0]):
            f += mode_phi[i, r] * mount[i, 2]
        qfrc_applied[mode_adr[1, r + 1]] = f


# ---- linkage corners (vtr_env.model.linkages; only with a spec's suspension = "linkage") ----
# The corners are multibody linkages: their springs, dampers, stops and anti-roll bars act between
# real mount points, as equal and opposite point forces on the two bodies (xfrc_applied; every
# linkage body's frame is at its centre of mass, where MuJoCo applies body forces). One row of
# lk_i / lk_f / lk_tab per item (layout: vtr_env.model.linkages.layout):
#   LK_SPRING, LK_DAMPER: bodies A (inboard) and B, mount points in their frames, design length,
#     spring preload and table (force vs compression), damper table (force vs compression rate)
#     and the stops (by the damper's length); the force pushes the mounts apart when positive.
#   LK_ARB: one side of a massless torsion bar on the chassis; its arm angle follows from the drop
#     link (a sphere-circle intersection in closed form), the torsion couples it to the partner row.
#   LK_BUSHING_TABLE: the nonlinear remainder of a bushing joint's tabulated stiffness.
#   LK_CORNER: a corner's travel channels and, for an independent suspension (the differential on
#     the body, drive shafts to the wheels), its drive actuator (LK_DRIVE_ACT): its torque is moved
#     from the actuator (which would react on the upright, as a hub motor) to a wrench on the wheel
#     and the opposite one on the chassis; -1 for a solid axle or twist beam (reaction on the axle);
#     LK_ACCUMULATOR: the chassis' share of the forces (added
#     after load_stage has set the chassis' aerodynamic load) and where the log row's extra columns
#     (each wheel's applied wrench, for the joint loads, vtr_env.model.linkages.loads) begin.
LK_SPRING, LK_DAMPER, LK_ARB, LK_BUSHING_TABLE, LK_CORNER, LK_ACCUMULATOR = 1, 2, 3, 4, 5, 6
(LK_KIND, LK_BODY_A, LK_BODY_B, LK_CORNER_I, LK_N0, LK_N1, LK_QADR, LK_DADR, LK_PARTNER, LK_DRIVE_ACT) = range(10)
N_LK_I = 10
N_LK_F = 24
LK_SCRATCH = 20      # lk_f column: the row's last force [N] (or the arm angle of an LK_ARB row)


@nb.njit(cache=True, inline="always")
def _point(xpos, xmat, b, lf, k):
    """World position of the point lf[k:k+3] given in body b's frame."""
    x, y, z = lf[k], lf[k + 1], lf[k + 2]
    return (xpos[b, 0] + xmat[b, 0] * x + xmat[b, 1] * y + xmat[b, 2] * z,
            xpos[b, 1] + xmat[b, 3] * x + xmat[b, 4] * y + xmat[b, 5] * z,
            xpos[b, 2] + xmat[b, 6] * x + xmat[b, 7] * y + xmat[b, 8] * z)


@nb.njit(cache=True, inline="always")
def _push(xpos, xfrc, acc, ch, b, px, py, pz, fx, fy, fz):
    """Add the force (fx, fy, fz) at world point p to body b (the chassis' share to ``acc``)."""
    rx, ry, rz = px - xpos[b, 0], py - xpos[b, 1], pz - xpos[b, 2]
    if b == ch:
        acc[0] += fx
        acc[1] += fy
        acc[2] += fz
        acc[3] += ry * fz - rz * fy
        acc[4] += rz * fx - rx * fz
        acc[5] += rx * fy - ry * fx
    else:
        xfrc[b, 0] += fx
        xfrc[b, 1] += fy
        xfrc[b, 2] += fz
        xfrc[b, 3] += ry * fz - rz * fy
        xfrc[b, 4] += rz * fx - rx * fz
        xfrc[b, 5] += rx * fy - ry * fx


@nb.njit(cache=True)
def _arb_angle(xpos, xmat, ch, b, lf):
    """The bar arm's angle [rad] from its design position, and the drop link's lower point (world)."""
    px, py, pz = _point(xpos, xmat, b, lf, 0)
    dx, dy, dz = px - xpos[ch, 0], py - xpos[ch, 1], pz - xpos[ch, 2]
    # the lower point in the chassis frame, then d = O - P
    qx = xmat[ch, 0] * dx + xmat[ch, 3] * dy + xmat[ch, 6] * dz
    qy = xmat[ch, 1] * dx + xmat[ch, 4] * dy + xmat[ch, 7] * dz
    qz = xmat[ch, 2] * dx + xmat[ch, 5] * dy + xmat[ch, 8] * dz
    ox, oy, oz = lf[3] - qx, lf[4] - qy, lf[5] - qz
    r, ell = lf[12], lf[13]
    a = 2.0 * r * (ox * lf[6] + oy * lf[7] + oz * lf[8])
    bb = 2.0 * r * (ox * lf[9] + oy * lf[10] + oz * lf[11])
    c = ell * ell - (ox * ox + oy * oy + oz * oz) - r * r
    rho = math.hypot(a, bb)
    cosv = min(1.0, max(-1.0, c / rho)) if rho > 0.0 else 1.0
    return math.atan2(bb, a) + lf[14] * math.acos(cosv) - lf[15], px, py, pz


@nb.njit(cache=True)
def linkage_forces(xpos, xmat, cvel, subtree_com, qpos, qvel, qfrc_applied, xfrc_applied, vi, wout, vstate,
                   lk_i, lk_f, lk_tab):
    """Spring, damper, stop and anti-roll-bar forces of the linkage corners, bushing tables, and the
    corners' travel channels (before load_stage)."""
    ch, root = vi[VI_CHASSIS], vi[VI_ROOT]
    n = lk_i.shape[0]
    acc = lk_f[n - 1]                        # the LK_ACCUMULATOR row is last
    for k in range(6):
        acc[k] = 0.0
    acc[6] = vstate[VS_LOG_N]
    for r in range(n):
        kind = lk_i[r, LK_KIND]
        if kind == LK_SPRING or kind == LK_DAMPER or kind == LK_ARB:
            b = lk_i[r, LK_BODY_B]
            for k in range(6):
                xfrc_applied[b, k] = 0.0
            if lk_i[r, LK_BODY_A] != ch:
                for k in range(6):
                    xfrc_applied[lk_i[r, LK_BODY_A], k] = 0.0
    for r in range(n):
        kind = lk_i[r, LK_KIND]
        lf = lk_f[r]
        if kind == LK_SPRING or kind == LK_DAMPER:
            ba, bb = lk_i[r, LK_BODY_A], lk_i[r, LK_BODY_B]
            ax, ay, az = _point(xpos, xmat, ba, lf, 0)
            bx, by, bz = _point(xpos, xmat, bb, lf, 3)
            ux, uy, uz = bx - ax, by - ay, bz - az
            length = math.sqrt(ux * ux + uy * uy + uz * uz)
            ux, uy, uz = ux / length, uy / length, uz / length
            i = lk_i[r, LK_CORNER_I]
            if kind == LK_SPRING:
                f = lf[7] + _interp(lk_tab[r, 0:2], lk_i[r, LK_N0], lf[6] - length)
                wout[i, W_SPRING] = f
            else:
                va = _point_velocity(cvel, xpos, xmat, subtree_com, ba, root, 0.0, ax, ay, az)
                vb = _point_velocity(cvel, xpos, xmat, subtree_com, bb, root, 0.0, bx, by, bz)
                rate = -((vb[0] - va[0]) * ux + (vb[1] - va[1]) * uy + (vb[2] - va[2]) * uz)
                f = _interp(lk_tab[r, 0:2], lk_i[r, LK_N0], rate)
                if length < lf[8]:
                    f += lf[9] * (lf[8] - length)
                elif length > lf[10]:
                    f -= lf[11] * (length - lf[10])
                wout[i, W_DAMPER] = f
            lf[LK_SCRATCH] = f
            _push(xpos, xfrc_applied, acc, ch, bb, bx, by, bz, f * ux, f * uy, f * uz)
            _push(xpos, xfrc_applied, acc, ch, ba, ax, ay, az, -f * ux, -f * uy, -f * uz)
        elif kind == LK_ARB:
            lf[LK_SCRATCH] = _arb_angle(xpos, xmat, ch, lk_i[r, LK_BODY_B], lf)[0]
        elif kind == LK_BUSHING_TABLE:
            q = qpos[lk_i[r, LK_QADR]]
            f = -lf[0] * q
            for t in range(2):
                nt = lk_i[r, LK_N0 + t]
                if nt > 0:
                    lever = lf[1 + t]
                    f += lever * _interp(lk_tab[r, 2 * t:2 * t + 2], nt, lever * q)
            qfrc_applied[lk_i[r, LK_DADR]] = -f
        elif kind == LK_CORNER:
            w, i = lk_i[r, LK_BODY_B], lk_i[r, LK_CORNER_I]
            dx, dy, dz = xpos[w, 0] - xpos[ch, 0], xpos[w, 1] - xpos[ch, 1], xpos[w, 2] - xpos[ch, 2]
            wout[i, W_TRAVEL] = xmat[ch, 2] * dx + xmat[ch, 5] * dy + xmat[ch, 8] * dz - lf[2]
            vw = _point_velocity(cvel, xpos, xmat, subtree_com, w, root, 0.0, xpos[w, 0], xpos[w, 1], xpos[w, 2])
            vc = _point_velocity(cvel, xpos, xmat, subtree_com, ch, root, 0.0, xpos[w, 0], xpos[w, 1], xpos[w, 2])
            wout[i, W_TRAVEL_RATE] = (xmat[ch, 2] * (vw[0] - vc[0]) + xmat[ch, 5] * (vw[1] - vc[1])
                                      + xmat[ch, 8] * (vw[2] - vc[2]))
    for r in range(n):          # the anti-roll bars, once both arm angles are known
        if lk_i[r, LK_KIND] != LK_ARB:
            continue
        lf = lk_f[r]
        b = lk_i[r, LK_BODY_B]
        theta, px, py, pz = _arb_angle(xpos, xmat, ch, b, lf)
        torque = -lf[16] * (theta - lk_f[lk_i[r, LK_PARTNER], LK_SCRATCH])
        c, s_ = math.cos(theta + lf[15]), math.sin(theta + lf[15])
        ex = lf[3] + lf[12] * (c * lf[6] + s_ * lf[9])          # the arm end, chassis frame
        ey = lf[4] + lf[12] * (c * lf[7] + s_ * lf[10])
        ez = lf[5] + lf[12] * (c * lf[8] + s_ * lf[11])
        wx = xpos[ch, 0] + xmat[ch, 0] * ex + xmat[ch, 1] * ey + xmat[ch, 2] * ez
        wy = xpos[ch, 1] + xmat[ch, 3] * ex + xmat[ch, 4] * ey + xmat[ch, 5] * ez
        wz = xpos[ch, 2] + xmat[ch, 6] * ex + xmat[ch, 7] * ey + xmat[ch, 8] * ez
        dx, dy, dz = px - wx, py - wy, pz - wz
        ell = math.sqrt(dx * dx + dy * dy + dz * dz)
        dx, dy, dz = dx / ell, dy / ell, dz / ell
        # the bar's axis a = e1 x e2 in world axes; moment arm of the drop link about it
        a0 = lf[7] * lf[11] - lf[8] * lf[10]
        a1 = lf[8] * lf[9] - lf[6] * lf[11]
        a2 = lf[6] * lf[10] - lf[7] * lf[9]
        awx = xmat[ch, 0] * a0 + xmat[ch, 1] * a1 + xmat[ch, 2] * a2
        awy = xmat[ch, 3] * a0 + xmat[ch, 4] * a1 + xmat[ch, 5] * a2
        awz = xmat[ch, 6] * a0 + xmat[ch, 7] * a1 + xmat[ch, 8] * a2
        ox = wx - (xpos[ch, 0] + xmat[ch, 0] * lf[3] + xmat[ch, 1] * lf[4] + xmat[ch, 2] * lf[5])
        oy = wy - (xpos[ch, 1] + xmat[ch, 3] * lf[3] + xmat[ch, 4] * lf[4] + xmat[ch, 5] * lf[5])
        oz = wz - (xpos[ch, 2] + xmat[ch, 6] * lf[3] + xmat[ch, 7] * lf[4] + xmat[ch, 8] * lf[5])
        h = (oy * dz - oz * dy) * awx + (oz * dx - ox * dz) * awy + (ox * dy - oy * dx) * awz
        f = torque / h
        lf[LK_SCRATCH + 1] = f
        _push(xpos, xfrc_applied, acc, ch, b, px, py, pz, f * dx, f * dy, f * dz)
        _push(xpos, xfrc_applied, acc, ch, ch, wx, wy, wz, -f * dx, -f * dy, -f * dz)


@nb.njit(cache=True)
def linkage_finish(xmat, ctrl, xfrc_applied, vi, vstate, log, lk_i, lk_f):
    """After load_stage: the drive torques of body-mounted differentials as wrenches on the wheel and
    the chassis, the chassis' share of the linkage forces, and each wheel's applied wrench into the
    extra columns of the log row load_stage has just written."""
    ch = vi[VI_CHASSIS]
    n = lk_i.shape[0]
    acc = lk_f[n - 1]
    for k in range(6):
        xfrc_applied[ch, k] += acc[k]
    for r in range(n):
        a = lk_i[r, LK_DRIVE_ACT]
        if lk_i[r, LK_KIND] == LK_CORNER and a >= 0:
            w, t = lk_i[r, LK_BODY_B], ctrl[a]
            ctrl[a] = 0.0
            for k in range(3):       # about the wheel's spin axis (its frame's y)
                xfrc_applied[w, 3 + k] += t * xmat[w, 3 * k + 1]
                xfrc_applied[ch, 3 + k] -= t * xmat[w, 3 * k + 1]
    row_n = int(acc[6])
    if vstate[VS_LOG_N] == row_n + 1:
        row = log[row_n]
        j = lk_i[n - 1, LK_N0]
        for r in range(n):
            if lk_i[r, LK_KIND] == LK_CORNER:
                w = lk_i[r, LK_BODY_B]
                for k in range(6):
                    row[j + k] = xfrc_applied[w, k]
                j += 6


def log_wheel_offset(nq: int, nv: int, nu: int) -> int:
    """Column of the first wheel output in a log row: time, qpos, qvel, qacc, ctrl, controls,
    gear, engine speed, then N_WO per wheel (``load_stage``)."""
    return 1 + nq + 2 * nv + nu + N_CTL + 2


def log_row_length(nq: int, nv: int, nu: int, ncorner: int, extra: int = 0) -> int:
    """Values per log row; ``extra``: the linkage corners' wheel wrenches (6 per wheel, else 0)."""
    return log_wheel_offset(nq, nv, nu) + ncorner * N_WO + extra


def empty_linkage():
    """The linkage arrays of a model without linkage corners."""
    return np.zeros((0, N_LK_I), dtype=np.int64), np.zeros((0, N_LK_F)), np.zeros((0, 4, MAX_POINTS))


def empty_tables(ncorner: int):
    return (np.zeros((ncorner, 2, MAX_POINTS)), np.zeros((ncorner, 2, MAX_POINTS)),
            np.zeros(MAX_GEARS), np.zeros((2, MAX_POINTS)))
