"""Road surfaces: height, normal and friction at any (x, y) — the compiled core.

A road is ONE contiguous float64 vector whose first entry is its kind; ``road_query``
(compiled) evaluates it inside the per-step tire kernel, and the Python classes
evaluate the same function vectorised over points. Axes ISO 8855 (x forward, y left,
z up), SI units. Friction is the road's coefficient of friction relative to the
tire's reference surface (1.0 = dry asphalt, on which tire data are measured): it
scales the tire's peak friction.

Vector layouts
--------------
kind PLANE (0), the legacy ``FlatRoad``: ``[0, h0, dz/dx, dz/dy, mu]``, followed by
``[mpd, water]`` when the road names a texture or a water film (see ``road_grip``).

kind SURFACE (1), a composed surface (built by :mod:`vtr_env.road.surface`)::

    [1, version, n_blocks, mu_base, total_length, grip]       header (HDR = 6 entries)
    layer block 0, layer block 1, ...                          one after the other

Each layer block starts with a 10-entry header ``[type, block_length, xmin, xmax, ymin,
ymax, x0, y0, cos(psi), sin(psi)]``: the world box outside which the layer has no
effect (skipped without further work) and its local frame, u = along psi from
(x0, y0), v = to the left of it. Type-specific parameters follow (offsets ``P + i``
below; array data inline in the block). Height layers add up (height and gradient);
friction layers act in their order on the base friction (replace or scale). The normal is
(-dh/dx, -dh/dy, 1)/norm of the summed analytic gradient. Unbounded extents are
stored as +-1e300 (never inf), so the vector holds finite numbers only.

Layer types and their outside-the-data behaviour (NaN-free, bounded gradients; T_CRG gives NaN
only where the file asks for it):
  T_PLANE     h0 + gx x + gy y (world frame)                         everywhere
  T_SINE      sinusoid, fixed or swept wavelength, per track          0 outside its u-range
  T_PROFILE   2-track profile, left/right heights at uniform ds       constant extension
  T_GRID      regular height grid, bilinear                           constant extension
  T_CRG       OpenCRG curved regular grid on a reference line        the file's border modes
              (default 2, last value; modes 0 and GRID_NAN_MODE 0 give NaN where asked)
  T_OBSTACLE  separable shape f(u) g(v): cleat, bumps, humps, step   0 outside (step: its height)
  T_MU_RECT   friction region in (u, v), optional blend width         no effect outside
  T_MU_GRID   friction field, bilinear                                no effect outside
  T_GRIP      base texture (MPD) and water film depth of the surface  everywhere

Texture and water (vtr_env.road.grip): ``grip`` = 1 in the header when the surface carries
them, in a T_GRIP block (the base values, first) and in T_MU_RECT blocks (texture, water of a
patch, -1 = unchanged, blended like its friction); ``road_grip`` returns them at a point.
"""
from __future__ import annotations

import math

import numba as nb
import numpy as np

PLANE = 0
SURFACE = 1
VERSION = 1
BIG = 1e300            # "unbounded" in a vector

# surface header
S_KIND, S_VERSION, S_NLAYERS, S_MU, S_LEN, S_GRIP = 0, 1, 2, 3, 4, 5
HDR = 6
# layer header
L_TYPE, L_LEN, L_XMIN, L_XMAX, L_YMIN, L_YMAX, L_X0, L_Y0, L_C, L_S = range(10)
P = 10                 # first type-specific entry

T_PLANE, T_SINE, T_PROFILE, T_GRID, T_CRG, T_OBSTACLE, T_MU_RECT, T_MU_GRID, T_GRIP = 1, 2, 3, 4, 5, 6, 7, 8, 9

# T_SINE: u-range, sweep mode (0 fixed, 1 linear in n, 2 exponential in n), n1, n2 [cycles/m],
# sweep length D, amplitude, phase of the right track, v of the left and right track lines
SN_SLO, SN_SHI, SN_MODE, SN_N1, SN_N2, SN_D, SN_A, SN_DPHI, SN_VL, SN_VR = range(P, P + 10)
# T_PROFILE: u of the first sample, spacing, count, v of the left and right track lines; data
PR_S0, PR_DS, PR_N, PR_VL, PR_VR = range(P, P + 5)
PR_DATA = P + 5        # N left heights then N right heights
# T_GRID: u0, v0, du, dv, nu, nv; data [iu * nv + iv]
GR_U0, GR_V0, GR_DU, GR_DV, GR_NU, GR_NV = range(P, P + 6)
GR_DATA = P + 6
# T_OBSTACLE: longitudinal shape, height, length, shape parameter a, edge kind, lateral band, lateral edge
OB_SHAPE, OB_H, OB_L, OB_A, OB_EDGE, OB_V1, OB_V2, OB_EV = range(P, P + 8)
SH_CLEAT, SH_HALFSINE, SH_TRAPEZOID, SH_CIRCULAR, SH_PARABOLIC, SH_STEP = range(6)
EDGE_LINEAR, EDGE_COSINE = 0, 1
# T_MU_RECT: mode (0 replace, 1 scale), value, u1, u2, v1, v2, blend width, texture MPD [m] and
# water film depth [m] of the patch (-1: unchanged)
MR_MODE, MR_VALUE, MR_U1, MR_U2, MR_V1, MR_V2, MR_BLEND, MR_MPD, MR_WATER = range(P, P + 9)
# T_GRIP: base texture MPD [m], water film depth [m]
GP_MPD, GP_WATER = P, P + 1
MU_REPLACE, MU_SCALE = 0, 1
# T_MU_GRID: mode, u0, v0, du, dv, nu, nv; data [iu * nv + iv]
MG_MODE, MG_U0, MG_V0, MG_DU, MG_DV, MG_NU, MG_NV = range(P, P + 7)
MG_DATA = P + 7
# T_CRG: u/v sampling, straight flag, coarse cell table, border modes and offsets (u, v), border
# smoothing lengths (start, end), offsets (from the block start) of the arrays: nodes (CG_NODE
# entries per cross section k: x, y, unit normal t_k of the section line, unit chord c_k to the
# next node, 1 / (t_k.c_k), 1 / (t_{k+1}.c_k)), z grid [iu * nv + iv], reference-line elevation
# rz [nu], banking [nu], cells [ix * ncy + iy], valid v range per section (right [nu], left [nu];
# offset 0: no missing values kept); plain = 1: border mode 2 without offsets, smoothing or kept NaN
(CG_U0, CG_DU, CG_NU, CG_V0, CG_DV, CG_NV, CG_STRAIGHT, CG_CX0, CG_CY0, CG_CELL, CG_NCX, CG_NCY,
 CG_ONODE, CG_OZ, CG_ORZ, CG_OB, CG_OCELL, CG_BMU, CG_BMV, CG_BOU, CG_BOV, CG_SMB, CG_SME,
 CG_OVALID, CG_PLAIN) = range(P, P + 25)
CG_HDR = P + 25
CG_NODE = 8
CRG_NAN, CRG_ZERO, CRG_KEEP, CRG_REPEAT, CRG_MIRROR = range(5)     # OpenCRG border modes 0..4
CG_MAXIT = 64

MAX_SLOPE = 1e3        # |dh/ds| cap where a shape has a vertical tangent (rounded cleat edge)


@nb.njit(cache=True, inline="always")
def _interval(t, n):
    """Cell of a uniform index coordinate t on n >= 2 samples: (i, f, inside); NaN-safe.

    i in [0, n-2], f in [0, 1]; outside [0, n-1] the nearest end (constant extension)."""
    if t >= 0.0:
        if t <= n - 1.0:
            i = int(t)
            i = min(i, n - 2)
            return i, t - i, True
        return n - 2, 1.0, False
    return 0, 0.0, False


@nb.njit(cache=True, inline="always")
def _edge(t, kind):
    """Rise from 0 to 1 over t in [0, 1] and its derivative."""
    if kind == EDGE_COSINE:
        return 0.5 - 0.5 * math.cos(math.pi * t), 0.5 * math.pi * math.sin(math.pi * t)
    return t, 1.0


@nb.njit(cache=True, inline="always")
def _window(d1, d2, e, kind):
    """Window over an interval from the distances d1, d2 to its two ends (> 0 inside):
    1 inside, rising over edges of width e inside the interval, 0 outside; and its
    derivative with respect to the coordinate (d1 grows with it, d2 shrinks)."""
    if not (d1 > 0.0 and d2 > 0.0):
        return 0.0, 0.0
    if e <= 0.0:
        return 1.0, 0.0
    if d1 < e:
        w, dw = _edge(d1 / e, kind)
        return w, dw / e
    if d2 < e:
        w, dw = _edge(d2 / e, kind)
        return w, -dw / e
    return 1.0, 0.0


@nb.njit(cache=True, inline="always")
def _lerp2(hl, hr, dl, dr, v, vl, vr):
    """Lateral interpolation between the left/right track lines, constant outside."""
    w = (v - vr) / (vl - vr)
    if w >= 0.0 and w <= 1.0:
        return hr + w * (hl - hr), dr + w * (dl - dr), (hl - hr) / (vl - vr)
    if w > 1.0:
        return hl, dl, 0.0
    return hr, dr, 0.0


@nb.njit(cache=True, inline="always")
def _sine(r, b, u, v):
    s_lo, s_hi = r[b + SN_SLO], r[b + SN_SHI]
    if not (u >= s_lo and u <= s_hi):
        return 0.0, 0.0, 0.0
    mode, n1, n2, d, a = int(r[b + SN_MODE]), r[b + SN_N1], r[b + SN_N2], r[b + SN_D], r[b + SN_A]
    s = u - s_lo if s_lo > -BIG else u
    if mode == 0:
        th, dth = 2.0 * math.pi * n1 * s, 2.0 * math.pi * n1
    elif mode == 1:
        th = 2.0 * math.pi * (n1 * s + 0.5 * (n2 - n1) * s * s / d)
        dth = 2.0 * math.pi * (n1 + (n2 - n1) * s / d)
    else:
        k = math.log(n2 / n1) / d
        e = math.exp(k * s)
        th, dth = 2.0 * math.pi * n1 * (e - 1.0) / k, 2.0 * math.pi * n1 * e
    dphi = r[b + SN_DPHI]
    hl, dl = a * math.sin(th), a * math.cos(th) * dth
    hr, dr = a * math.sin(th + dphi), a * math.cos(th + dphi) * dth
    return _lerp2(hl, hr, dl, dr, v, r[b + SN_VL], r[b + SN_VR])


@nb.njit(cache=True, inline="always")
def _profile(r, b, u, v):
    ds, n = r[b + PR_DS], int(r[b + PR_N])
    i, f, inside = _interval((u - r[b + PR_S0]) / ds, n)
    o = b + PR_DATA
    l0, l1, r0, r1 = r[o + i], r[o + i + 1], r[o + n + i], r[o + n + i + 1]
    hl, hr = l0 + f * (l1 - l0), r0 + f * (r1 - r0)
    if inside:
        dl, dr = (l1 - l0) / ds, (r1 - r0) / ds
    else:
        dl, dr = 0.0, 0.0
    return _lerp2(hl, hr, dl, dr, v, r[b + PR_VL], r[b + PR_VR])


@nb.njit(cache=True, inline="always")
def _bilinear(r, o, nv, iu, fu, iv, fv):
    """Bilinear value and its derivatives in the unit cell coordinates (fu, fv)."""
    k = o + iu * nv + iv
    z00, z01, z10, z11 = r[k], r[k + 1], r[k + nv], r[k + nv + 1]
    z0 = z00 + fv * (z01 - z00)
    z1 = z10 + fv * (z11 - z10)
    return z0 + fu * (z1 - z0), z1 - z0, (z01 - z00) + fu * ((z11 - z10) - (z01 - z00))


@nb.njit(cache=True, inline="always")
def _grid(r, b, u, v):
    du, dv, nu, nv = r[b + GR_DU], r[b + GR_DV], int(r[b + GR_NU]), int(r[b + GR_NV])
    iu, fu, inu = _interval((u - r[b + GR_U0]) / du, nu)
    iv, fv, inv = _interval((v - r[b + GR_V0]) / dv, nv)
    z, zu, zv = _bilinear(r, b + GR_DATA, nv, iu, fu, iv, fv)
    return z, zu / du if inu else 0.0, zv / dv if inv else 0.0


@nb.njit(cache=True, inline="always")
def _obstacle(r, b, u, v):
    shape, hgt, length, a = int(r[b + OB_SHAPE]), r[b + OB_H], r[b + OB_L], r[b + OB_A]
    kind = int(r[b + OB_EDGE])
    g, dg = _window(v - r[b + OB_V1], r[b + OB_V2] - v, r[b + OB_EV], kind)
    if g == 0.0:
        return 0.0, 0.0, 0.0
    f, df = 0.0, 0.0
    if shape == SH_STEP:  # ramp of length a from 0 to hgt, then hgt for ever
        if u >= a:
            f = hgt
        elif u > 0.0:
            w, dw = _edge(u / a, kind)
            f, df = hgt * w, hgt * dw / a
    elif u > 0.0 and u < length:
        if shape == SH_CLEAT:  # flat top, top corners rounded with radius a
            s = min(u, length - u)
            if s < a:
                q = max(a * a - (a - s) * (a - s), 0.0)
                sq = math.sqrt(q)
                f = hgt - a + sq
                df = min((a - s) / sq, MAX_SLOPE) if sq > 0.0 else MAX_SLOPE
                if u > length - u:
                    df = -df
            else:
                f = hgt
        elif shape == SH_HALFSINE:
            f = hgt * math.sin(math.pi * u / length)
            df = hgt * math.pi / length * math.cos(math.pi * u / length)
        elif shape == SH_TRAPEZOID:
            w, dw = _window(u, length - u, a, kind)
            f, df = hgt * w, hgt * dw
        elif shape == SH_CIRCULAR:  # a = radius of the arc through both ends and the top
            c = u - 0.5 * length
            sq = math.sqrt(max(a * a - c * c, 1e-30))
            f, df = sq - (a - hgt), -c / sq
        elif shape == SH_PARABOLIC:
            f = 4.0 * hgt * u * (length - u) / (length * length)
            df = 4.0 * hgt * (length - 2.0 * u) / (length * length)
    return f * g, df * g, f * dg


@nb.njit(cache=True, inline="always")
def _rect_weight(r, b, u, v):
    """Weight of a T_MU_RECT patch at (u, v): 1 inside, ramps over the blend width, 0 outside."""
    bl = r[b + MR_BLEND]
    u1, u2, v1, v2 = r[b + MR_U1], r[b + MR_U2], r[b + MR_V1], r[b + MR_V2]
    if bl > 0.0:
        return (min(max((u - u1) / bl + 0.5, 0.0), 1.0) * min(max((u2 - u) / bl + 0.5, 0.0), 1.0)
                * min(max((v - v1) / bl + 0.5, 0.0), 1.0) * min(max((v2 - v) / bl + 0.5, 0.0), 1.0))
    if u >= u1 and u < u2 and v >= v1 and v < v2:
        return 1.0
    return 0.0


@nb.njit(cache=True, inline="always")
def _mu_rect(r, b, u, v, mu):
    w = _rect_weight(r, b, u, v)
    val = r[b + MR_VALUE]
    if int(r[b + MR_MODE]) == MU_SCALE:
        return mu * (1.0 + w * (val - 1.0))
    return mu + w * (val - mu)


@nb.njit(cache=True, inline="always")
def _mu_grid(r, b, u, v, mu):
    du, dv, nu, nv = r[b + MG_DU], r[b + MG_DV], int(r[b + MG_NU]), int(r[b + MG_NV])
    iu, fu, inu = _interval((u - r[b + MG_U0]) / du, nu)
    iv, fv, inv = _interval((v - r[b + MG_V0]) / dv, nv)
    if not (inu and inv):
        return mu
    m = _bilinear(r, b + MG_DATA, nv, iu, fu, iv, fv)[0]
    if int(r[b + MG_MODE]) == MU_SCALE:
        return mu * m
    return m


@nb.njit(cache=True, inline="always")
def _crg_uv(r, b, x, y):
    """World (x, y) -> reference-line (u, v) and the gradients of u and v (world axes).

    The OpenCRG curved regular grid (ASAM OpenCRG 1.2, 3.1; evaluated as the reference tools,
    crgEvalxy2uv / crg_eval_xy2uv, do): the reference line is the polyline of the nodes
    P_k at u_k = u0 + k du; the cross section through P_k is the line perpendicular to
    t_k = (P_{k+1} - P_{k-1}) / |...| (at the first and last node: the adjacent chord).
    For a point p between the sections k and k+1 (a = (p - P_k).t_k >= 0,
    b = (P_{k+1} - p).t_{k+1} >= 0), v is its signed distance from the chord k (left > 0)
    and u = u_k + du A / (A + B), A = a / (t_k.c_k), B = b / (t_{k+1}.c_k), c_k the unit
    chord: A and B are the distances along the chord from the two sections on the line
    through p parallel to the chord, so u is linear along it and exactly arc length on the
    reference line. Before the first / after the last section the line goes on straight
    along the end chord. The interval comes from a coarse cell table (nearest node), then
    Newton-like jumps over the sections."""
    u0, du, nu = r[b + CG_U0], r[b + CG_DU], int(r[b + CG_NU])
    on = b + int(r[b + CG_ONODE])
    if r[b + CG_STRAIGHT] != 0.0:
        tx, ty = r[on + 2], r[on + 3]
        dx, dy = x - r[on], y - r[on + 1]
        return u0 + tx * dx + ty * dy, -ty * dx + tx * dy, tx, ty, -ty, tx
    cell, ncx, ncy = r[b + CG_CELL], int(r[b + CG_NCX]), int(r[b + CG_NCY])
    ix = _interval((x - r[b + CG_CX0]) / cell, ncx + 1)[0]
    iy = _interval((y - r[b + CG_CY0]) / cell, ncy + 1)[0]
    k = int(r[b + int(r[b + CG_OCELL]) + ix * ncy + iy])
    a = 0.0
    bb = 0.0
    for it in range(CG_MAXIT):
        o = on + CG_NODE * k
        a = (x - r[o]) * r[o + 2] + (y - r[o + 1]) * r[o + 3]
        if a < 0.0 and k > 0:
            step = 1 if it >= 8 else max(1, min(k, int(-a / du)))
            k -= step
            continue
        o1 = o + CG_NODE
        bb = (r[o1] - x) * r[o1 + 2] + (r[o1 + 1] - y) * r[o1 + 3]
        if bb < 0.0 and k < nu - 2:
            step = 1 if it >= 8 else max(1, min(nu - 2 - k, int(-bb / du)))
            k += step
            continue
        break
    o = on + CG_NODE * k
    if a < 0.0 and k == 0:
        tx, ty = r[o + 2], r[o + 3]
        dx, dy = x - r[o], y - r[o + 1]
        return u0 + tx * dx + ty * dy, -ty * dx + tx * dy, tx, ty, -ty, tx
    o1 = o + CG_NODE
    if bb < 0.0 and k == nu - 2:
        tx, ty = r[o1 + 2], r[o1 + 3]
        dx, dy = x - r[o1], y - r[o1 + 1]
        return u0 + (nu - 1) * du + tx * dx + ty * dy, -ty * dx + tx * dy, tx, ty, -ty, tx
    # between sections k and k+1 (or not converged: the fraction clamped)
    ia, ib = r[o + 6], r[o + 7]
    aa = max(a, 0.0) * ia
    bb = max(bb, 0.0) * ib
    s = aa + bb
    cx, cy = r[o + 4], r[o + 5]
    if s < 1e-12:
        return u0 + (k + 0.5) * du, 0.0, cx, cy, -cy, cx
    q = du / (s * s)
    gux = q * (bb * ia * r[o + 2] + aa * ib * r[o1 + 2])
    guy = q * (bb * ia * r[o + 3] + aa * ib * r[o1 + 3])
    v = cx * (y - r[o + 1]) - cy * (x - r[o])
    return u0 + (k + aa / s) * du, v, gux, guy, -cy, cx


@nb.njit(cache=True, inline="always")
def _crg_border(t, n1, mode):
    """Index coordinate t of a CRG axis with n1 + 1 samples after its border mode (OpenCRG
    1.2, 3.4.4: 3 repeats the data, 4 mirrors them): (t, sign of dt/dt_query, inside)."""
    if t >= 0.0 and t <= n1:
        return t, 1.0, True
    if mode == CRG_REPEAT:
        return t - n1 * math.floor(t / n1), 1.0, True
    if mode == CRG_MIRROR:
        t = t - 2.0 * n1 * math.floor(t / (2.0 * n1))
        if t > n1:
            return 2.0 * n1 - t, -1.0, True
        return t, 1.0, True
    return t, 1.0, False


@nb.njit(cache=True, inline="always")
def _crg_z(r, b, u, v):
    """Height of an OpenCRG layer at (u, v) and its derivatives dh/du, dh/dv.

    h = grid(u, v) bilinear + rz(u) + v_c banking(u) (rz, banking linear between sections,
    v_c = v limited to the data), as the reference tools (crgEvaluv2z / crg_eval_uv2z).
    Outside the data the last valid value (border mode 2, the default): the fast path; any
    other option in ``_crg_z_options``."""
    if r[b + CG_PLAIN] == 0.0:
        return _crg_z_options(r, b, u, v)
    du, nu, dv, nv = r[b + CG_DU], int(r[b + CG_NU]), r[b + CG_DV], int(r[b + CG_NV])
    iu, fu, inu = _interval((u - r[b + CG_U0]) / du, nu)
    v0 = r[b + CG_V0]
    iv, fv, inv = _interval((v - v0) / dv, nv)
    z, zu, zv = _bilinear(r, b + int(r[b + CG_OZ]), nv, iu, fu, iv, fv)
    orz, ob = b + int(r[b + CG_ORZ]) + iu, b + int(r[b + CG_OB]) + iu
    rz0, rz1, b0, b1 = r[orz], r[orz + 1], r[ob], r[ob + 1]
    vc = v0 + (iv + fv) * dv                  # v limited to the data
    bank = b0 + fu * (b1 - b0)
    h = z + rz0 + fu * (rz1 - rz0) + vc * bank
    hu = (zu + (rz1 - rz0) + vc * (b1 - b0)) / du if inu else 0.0
    hv = (zv / dv + bank) if inv else 0.0
    return h, hu, hv


@nb.njit(cache=True)
def _crg_z_options(r, b, u, v):
    """``_crg_z`` with the file's options: outside the data in u or v the border mode of that
    direction (OpenCRG 1.2, 3.4.4): 0 NaN, 1 the border offset(s) alone, 2 the last valid
    value plus the border offset, 3 repeat, 4 mirror; border smoothing scales h - rz(start)
    linearly from 0 over the first BORDER_SMOOTH_UBEG metres (and to rz(end) over the last
    BORDER_SMOOTH_UEND); cells touching a missing value kept by GRID_NAN_MODE 0 give NaN."""
    u0, du, nu = r[b + CG_U0], r[b + CG_DU], int(r[b + CG_NU])
    v0, dv, nv = r[b + CG_V0], r[b + CG_DV], int(r[b + CG_NV])
    mode_u, mode_v = int(r[b + CG_BMU]), int(r[b + CG_BMV])
    tu, su, inu = _crg_border((u - u0) / du, nu - 1.0, mode_u)
    tv, sv, inv = _crg_border((v - v0) / dv, nv - 1.0, mode_v)
    off = 0.0
    zero = False
    if not inu:
        if mode_u == CRG_NAN:
            return math.nan, math.nan, math.nan
        off += r[b + CG_BOU]
        zero = mode_u == CRG_ZERO
    if not inv:
        if mode_v == CRG_NAN:
            return math.nan, math.nan, math.nan
        off += r[b + CG_BOV]
        zero = zero or mode_v == CRG_ZERO
    if zero:
        h, hu, hv = off, 0.0, 0.0
    else:
        iu, fu, _ = _interval(tu, nu)
        iv, fv, _ = _interval(tv, nv)
        vc = v0 + (iv + fv) * dv                  # v limited to the data
        ovalid = int(r[b + CG_OVALID])
        if ovalid:
            ov = b + ovalid + iu
            if vc < max(r[ov], r[ov + 1]) or vc > min(r[ov + nu], r[ov + nu + 1]):
                return math.nan, math.nan, math.nan
        z, zu, zv = _bilinear(r, b + int(r[b + CG_OZ]), nv, iu, fu, iv, fv)
        orz, ob = b + int(r[b + CG_ORZ]) + iu, b + int(r[b + CG_OB]) + iu
        rz0, rz1, b0, b1 = r[orz], r[orz + 1], r[ob], r[ob + 1]
        bank = b0 + fu * (b1 - b0)
        h = z + rz0 + fu * (rz1 - rz0) + vc * bank + off
        hu = su * (zu + (rz1 - rz0) + vc * (b1 - b0)) / du if inu else 0.0
        hv = sv * (zv / dv + bank) if inv else 0.0
    smb, sme = r[b + CG_SMB], r[b + CG_SME]
    if smb > 0.0 or sme > 0.0:
        ue = tu * du if inu else u - u0           # from the start, after repeat / mirror
        orz = b + int(r[b + CG_ORZ])
        length = (nu - 1) * du
        if smb > 0.0 and ue < smb:
            base = r[orz]
            w, dw = (ue / smb, su / smb) if ue > 0.0 else (0.0, 0.0)
            h, hu, hv = base + w * (h - base), w * hu + dw * (h - base), w * hv
        if sme > 0.0 and length - ue < sme:
            base = r[orz + nu - 1]
            w, dw = ((length - ue) / sme, -su / sme) if ue < length else (0.0, 0.0)
            h, hu, hv = base + w * (h - base), w * hu + dw * (h - base), w * hv
    return h, hu, hv


@nb.njit(cache=True, inline="always")
def _crg(r, b, x, y):
    """Height and world gradient of an OpenCRG layer."""
    u, v, gux, guy, gvx, gvy = _crg_uv(r, b, x, y)
    h, hu, hv = _crg_z(r, b, u, v)
    return h, hu * gux + hv * gvx, hu * guy + hv * gvy


@nb.njit(cache=True, nogil=True)
def crg_uv_many(block, x, y, out):
    """(u, v) of the points (x, y) on the OpenCRG layer ``block`` (one layer block)."""
    for i in range(x.shape[0]):
        u, v, _, _, _, _ = _crg_uv(block, 0, x[i], y[i])
        out[i, 0] = u
        out[i, 1] = v


@nb.njit(cache=True, nogil=True)
def crg_z_many(block, u, v, out):
    """Heights at (u, v) on the OpenCRG layer ``block`` (one layer block)."""
    for i in range(u.shape[0]):
        out[i] = _crg_z(block, 0, u[i], v[i])[0]


@nb.njit(cache=True, inline="always")
def _surface(r, x, y):
    h, gx, gy, mu = 0.0, 0.0, 0.0, r[S_MU]
    b = HDR
    for _ in range(int(r[S_NLAYERS])):
        t, ln = int(r[b + L_TYPE]), int(r[b + L_LEN])
        if x >= r[b + L_XMIN] and x <= r[b + L_XMAX] and y >= r[b + L_YMIN] and y <= r[b + L_YMAX]:
            if t == T_PLANE:
                h += r[b + P] + r[b + P + 1] * x + r[b + P + 2] * y
                gx += r[b + P + 1]
                gy += r[b + P + 2]
            elif t == T_CRG:
                lh, lx, ly = _crg(r, b, x, y)
                h += lh
                gx += lx
                gy += ly
            else:
                c, s = r[b + L_C], r[b + L_S]
                dx, dy = x - r[b + L_X0], y - r[b + L_Y0]
                u, v = c * dx + s * dy, -s * dx + c * dy
                if t == T_MU_RECT:
                    mu = _mu_rect(r, b, u, v, mu)
                elif t == T_MU_GRID:
                    mu = _mu_grid(r, b, u, v, mu)
                else:
                    if t == T_OBSTACLE:
                        lh, hu, hv = _obstacle(r, b, u, v)
                    elif t == T_PROFILE:
                        lh, hu, hv = _profile(r, b, u, v)
                    elif t == T_GRID:
                        lh, hu, hv = _grid(r, b, u, v)
                    elif t == T_SINE:
                        lh, hu, hv = _sine(r, b, u, v)
                    else:
                        lh, hu, hv = 0.0, 0.0, 0.0
                    h += lh
                    gx += c * hu - s * hv
                    gy += s * hu + c * hv
        b += ln
    inv = 1.0 / math.sqrt(1.0 + gx * gx + gy * gy)
    return h, -gx * inv, -gy * inv, inv, mu


@nb.njit(cache=True, fastmath=False)
def road_query(road, x, y):
    """(height, nx, ny, nz, mu) at (x, y)."""
    kind = int(road[0])
    if kind == PLANE:
        h0, gx, gy, mu = road[1], road[2], road[3], road[4]
        inv = 1.0 / math.sqrt(1.0 + gx * gx + gy * gy)
        return h0 + gx * x + gy * y, -gx * inv, -gy * inv, inv, mu
    if kind == SURFACE:
        return _surface(road, x, y)
    return 0.0, 0.0, 0.0, 1.0, 1.0


@nb.njit(cache=True)
def heights_on_line(road, ox, oy, ex, ey, k0, ds, out):
    """Road heights [m] at the points (ox, oy) + (k0 + i) ds (ex, ey), i = 0 .. len(out) - 1, into
    ``out``: one call for a row of samples (the enveloping cams'), without the normals and friction
    of ``road_query`` and its per-call cost. A sample's position is a whole multiple of ds from the
    line's origin, the same to the last bit whichever part of the line is asked for."""
    kind = int(road[0])
    if kind == PLANE:
        h0, gx, gy = road[1], road[2], road[3]
        for i in range(out.shape[0]):
            s = (k0 + i) * ds
            out[i] = h0 + gx * (ox + s * ex) + gy * (oy + s * ey)
    elif kind == SURFACE:
        for i in range(out.shape[0]):
            s = (k0 + i) * ds
            out[i] = _surface(road, ox + s * ex, oy + s * ey)[0]
    else:
        out[:] = 0.0


@nb.njit(cache=True)
def road_grip(road, x, y):
    """(texture MPD [m], water film depth [m]) at (x, y); (0, 0) on a road without them (dry)."""
    kind = int(road[0])
    if kind == PLANE:
        if road.shape[0] > 6:
            return road[5], road[6]
        return 0.0, 0.0
    if kind != SURFACE or road[S_GRIP] == 0.0:
        return 0.0, 0.0
    mpd, water = 0.0, 0.0
    b = HDR
    for _ in range(int(road[S_NLAYERS])):
        t, ln = int(road[b + L_TYPE]), int(road[b + L_LEN])
        if t == T_GRIP:
            mpd, water = road[b + GP_MPD], road[b + GP_WATER]
        elif (t == T_MU_RECT and (road[b + MR_MPD] >= 0.0 or road[b + MR_WATER] >= 0.0)
              and x >= road[b + L_XMIN] and x <= road[b + L_XMAX] and y >= road[b + L_YMIN]
              and y <= road[b + L_YMAX]):
            c, s = road[b + L_C], road[b + L_S]
            dx, dy = x - road[b + L_X0], y - road[b + L_Y0]
            w = _rect_weight(road, b, c * dx + s * dy, -s * dx + c * dy)
            if road[b + MR_MPD] >= 0.0:
                mpd += w * (road[b + MR_MPD] - mpd)
            if road[b + MR_WATER] >= 0.0:
                water += w * (road[b + MR_WATER] - water)
        b += ln
    return mpd, water


@nb.njit(cache=True, nogil=True)
def _query_many(road, x, y, out):
    for i in range(x.shape[0]):
        h, nx, ny, nz, mu = road_query(road, x[i], y[i])
        out[i, 0] = h
        out[i, 1] = nx
        out[i, 2] = ny
        out[i, 3] = nz
        out[i, 4] = mu


class RoadError(ValueError):
    """A road definition or road file that cannot be used; the message names the file and reason."""


class Road:
    """Base class: subclasses fill ``self.params`` (kind first)."""

    params: np.ndarray

    def query(self, x, y) -> np.ndarray:
        """Columns height [m], normal nx, ny, nz, friction for each point (x, y broadcast)."""
        x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
        x = np.ascontiguousarray(x.ravel())
        y = np.ascontiguousarray(y.ravel())
        out = np.empty((x.size, 5))
        _query_many(np.ascontiguousarray(self.params, dtype=float), x, y, out)
        return out

    def height(self, x, y):
        return self.query(x, y)[:, 0]

    def grip(self, x, y) -> np.ndarray:
        """Columns texture MPD [m] and water film depth [m] (0 = dry) for each point."""
        x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
        r = np.ascontiguousarray(self.params, dtype=float)
        return np.array([road_grip(r, a, b) for a, b in zip(x.ravel(), y.ravel(), strict=True)]).reshape(-1, 2)

    def friction(self, x, y):
        return self.query(x, y)[:, 4]

    def course(self) -> tuple[np.ndarray, np.ndarray] | None:
        """The line (x, y) [m] a drive over this road follows, from its start (an OpenCRG
        road's reference line); None: the road has no course (drive anywhere)."""
        return None


class FlatRoad(Road):
    """A plane z = height + grade x + crossfall y with uniform friction.

    grade and crossfall are slopes (dz/dx, dz/dy), e.g. 0.1 for a 10 % hill. ``texture`` (a
    vtr_env.road.texture surface name, a TextureProfile or an MPD [m]) and ``water`` (the film
    depth [m] above the texture; 0 dry) set the wet-grip terms of vtr_env.road.grip; a wet road
    without a texture has the default surface's (dense asphalt).
    """

    def __init__(self, friction: float = 1.0, height: float = 0.0, grade: float = 0.0, crossfall: float = 0.0,
                 texture=None, water: float = 0.0):
        for name, v in (("friction", friction), ("height", height), ("grade", grade), ("crossfall", crossfall),
                        ("water", water)):
            if not math.isfinite(v):
                raise ValueError(f"FlatRoad: {name} must be finite, got {v}")
        if friction <= 0:
            raise ValueError(f"FlatRoad: friction must be positive, got {friction}")
        if not 0.0 <= water <= 0.1:
            raise ValueError(f"FlatRoad: water film depth {water} m: allowed is 0 to 0.1 m")
        self.friction, self.grade, self.crossfall, self.texture, self.water = friction, grade, crossfall, texture, water
        self.params = np.array([PLANE, height, grade, crossfall, friction], dtype=float)
        if texture is not None or water > 0.0:
            from .texture import DEFAULT_SURFACE, texture_mpd
            mpd = texture_mpd(DEFAULT_SURFACE if texture is None else texture)
            self.params = np.append(self.params, [mpd, water])

    def __repr__(self):
        extra = "" if self.params.size <= 5 else f", mpd={self.params[5]:.3g} m, water={self.water:.3g} m"
        return f"FlatRoad(friction={self.friction}, grade={self.grade}, crossfall={self.crossfall}{extra})"


def heightfield(road: Road, x_min: float, x_max: float, y_min: float, y_max: float, resolution: float):
    """Sample the road's height on a regular grid: ``(heights, x, y)``.

    ``heights[j, i]`` is the height at ``(x[i], y[j])``: rows along y from y_min (row 0) to
    y_max, columns along x — the row-major layout of MuJoCo's ``hfield_data`` (nrow = y
    samples, ncol = x samples; MuJoCo additionally wants the data scaled to [0, 1] with the
    elevation range in the hfield's size). The spacing is at most ``resolution`` [m] and
    both ends are included."""
    if not (resolution > 0 and math.isfinite(resolution)):
        raise ValueError(f"heightfield: resolution must be positive, got {resolution}")
    if not (x_max > x_min and y_max > y_min):
        raise ValueError("heightfield: need x_max > x_min and y_max > y_min")
    nx = math.ceil((x_max - x_min) / resolution - 1e-9) + 1
    ny = math.ceil((y_max - y_min) / resolution - 1e-9) + 1
    x = np.linspace(x_min, x_max, nx)
    y = np.linspace(y_min, y_max, ny)
    xx, yy = np.meshgrid(x, y)
    return road.height(xx, yy).reshape(ny, nx), x, y


def is_number(text: str) -> bool:
    """Whether ``text`` reads as a number (a header cell of a data file does not)."""
    try:
        float(text)
        return True
    except ValueError:
        return False
