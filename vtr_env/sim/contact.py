"""Road-contact geometry: the effective road plane a tire stands on.

Each method returns the effective road height under the wheel centre, the effective
road normal and the friction there; the contact stage then intersects the wheel
plane with that road plane (loaded radius, contact point, contact frame).

* ``POINT``: height and normal of the road right under the wheel centre.
* ``FOUR_POINT``: four samples ahead/behind (+-half_length along the wheel heading)
  and left/right (+-half_width) of the centre; height = their mean, normal from the
  two slopes. Filters texture shorter than the contact patch.
* ``ENVELOPING``: the tandem-cam model after Schmeitz (Schmeitz, Besselink & Jansen,
  "TNO MF-SWIFT", VSD 45 sup1, 2007; Schmeitz PhD thesis, TU Delft 2004; Pacejka, *Tire and
  Vehicle Dynamics*, 3rd ed., §10.?, effective road inputs): two cams, +-shift along the
  heading, each a "basic curve" |s/a|^c + |z/b|^c = 1 of half-length a, height b and order c,
  follow the road (each cam rests on the highest road point under it); the effective height
  is the mean of the two cam heights, the effective forward slope their difference over the
  cam spacing, and the effective curvature the change of that slope per distance rolled
  (the contact stage turns it into the rolling-radius slip of a tire rolling over a curved
  effective road). A tire rolling over a cleat, step or pothole feels a smooth height and
  slope change over about a contact length instead of a jump. With shift = 0 and
  a = b = R0, c = 2 the cam is the rigid wheel itself, so the effective height is the
  rigid-wheel centre path minus R0 (a test). Cams only reach ``window`` ahead and behind
  their centre (the part of the curve within ELLIPS_MAX_STEP of its bottom, MF-Swift's
  largest step it envelops). With ``tracks`` > 1 parallel cam pairs span the contact width
  (ELLIPS_NWIDTH): the effective height is their mean, the banking the least-squares slope
  across them; with one pair the banking is the road's own under the centre.
  From a .tir file's [CONTACT_PATCH] (MF-Swift): a = ELLIPS_LENGTH R0, b = ELLIPS_HEIGHT R0,
  c = ELLIPS_ORDER, shift = ELLIPS_SHIFT x the contact half-length, which follows the load:
      a_c = R0 (Q_RA2 rho/R0 + Q_RA1 sqrt(rho/R0)),  b_c = W (Q_RB2 rho/R0 + Q_RB1 (rho/R0)^(1/3))
  (contact half-length and half-width at deflection rho, Besselink, Schmeitz & Pacejka, VSD 48
  sup1 2010, eqs. 8-9; W = WIDTH). ELLIPS_NLENGTH (the number of ellipsoids TNO places along
  the patch sides) is not needed: the cams here sample the road continuously, every ``dx``.

A drum (``drum_radius`` > 0, a tire test rig): the road is wrapped on a drum of that radius
whose top is at x = 0, height 0, turning so that its surface passes under the wheel backwards
at ``drum_speed``: the height at x is sqrt(R^2 - x^2) - R plus the road's own height at the
unrolled arc length R asin(x/R) + drum_speed t (a cleat on the road is a cleat on the drum).
``surface_velocity`` gives the drum surface's velocity under the contact point (plus a road
velocity a rig may set, for a road it moves).
"""
from __future__ import annotations

import math

import numba as nb
import numpy as np

from ..road.base import heights_on_line, road_query

POINT, FOUR_POINT, ENVELOPING = 0, 1, 2
METHODS = {"point": POINT, "four-point": FOUR_POINT, "enveloping": ENVELOPING}
# contact parameter row (the simulator's per-corner block, see ``contact_row``)
(CP_METHOD, CP_LX, CP_LY, CP_A, CP_B, CP_ORDER, CP_SHIFT, CP_SHIFT_SCALE, CP_WINDOW, CP_DX, CP_TRACKS,
 CP_R0, CP_WIDTH, CP_QRA1, CP_QRA2, CP_QRB1, CP_QRB2, CP_DRUM_R, CP_DRUM_V, CP_ROAD_VX, CP_ROAD_VZ) = range(21)
N_CP = 21


def contact_row(method: str = "point", *, half_length: float = 0.08, half_width: float = 0.06,
                ellipse_length: float = 0.3, ellipse_height: float = 0.3, ellipse_order: float = 2.0,
                shift: float = 0.06, shift_scale: float = 0.0, window: float | None = None, dx: float = 0.01,
                tracks: int = 1, radius: float = 0.3, width: float = 0.2, q_ra=(0.0, 0.0), q_rb=(0.0, 0.0),
                drum_radius: float = 0.0, drum_speed: float = 0.0) -> np.ndarray:
    """A contact parameter row: the method's name, its lengths [m], the cam order, a load-dependent
    shift (``shift_scale`` x the contact half-length, when > 0, else ``shift``), the cam ``window``
    (default the whole cam), the tire's free radius and width, (Q_RA1, Q_RA2), (Q_RB1, Q_RB2), the drum."""
    row = np.zeros(N_CP)
    row[CP_METHOD] = METHODS[method]
    row[CP_LX], row[CP_LY] = half_length, half_width
    row[CP_A], row[CP_B], row[CP_ORDER] = ellipse_length, ellipse_height, ellipse_order
    row[CP_SHIFT], row[CP_SHIFT_SCALE] = shift, shift_scale
    row[CP_WINDOW] = ellipse_length if window is None else min(window, ellipse_length)
    row[CP_DX], row[CP_TRACKS] = dx, tracks
    row[CP_R0], row[CP_WIDTH] = radius, width
    row[CP_QRA1], row[CP_QRA2] = q_ra
    row[CP_QRB1], row[CP_QRB2] = q_rb
    row[CP_DRUM_R], row[CP_DRUM_V] = drum_radius, drum_speed
    return row


def cam_window(ellipse_length: float, ellipse_height: float, order: float, max_step: float) -> float:
    """Half-length of the part of a basic curve within ``max_step`` of its bottom [m]: the cam
    reaches a step of that height at most (ELLIPS_MAX_STEP)."""
    if max_step >= ellipse_height:
        return ellipse_length
    return ellipse_length * (1.0 - (1.0 - max_step / ellipse_height) ** order) ** (1.0 / order)


@nb.njit(cache=True)
def patch_size(cp, rho):
    """(a_c, b_c) [m]: half-length and half-width of the contact patch at deflection rho
    (module docstring); without Q_RA/Q_RB the chord sqrt(2 R0 rho) and half the width."""
    r0 = cp[CP_R0]
    x = min(max(rho, 0.0), 0.5 * r0) / r0
    if cp[CP_QRA1] != 0.0 or cp[CP_QRA2] != 0.0:
        a = r0 * (cp[CP_QRA2] * x + cp[CP_QRA1] * math.sqrt(x))
    else:
        a = r0 * math.sqrt(2.0 * x)
    if cp[CP_QRB1] != 0.0 or cp[CP_QRB2] != 0.0:
        b = cp[CP_WIDTH] * (cp[CP_QRB2] * x + cp[CP_QRB1] * x ** (1.0 / 3.0))
    else:
        b = 0.5 * cp[CP_WIDTH]
    return max(a, 1e-4), max(b, 1e-4)


@nb.njit(cache=True, inline="always")
def road_point(road, cp, x, y, t):
    """(height, nx, ny, nz, mu) of the road, or of the road wrapped on the drum (module docstring)."""
    rd = cp[CP_DRUM_R]
    if rd <= 0.0:
        return road_query(road, x, y)
    xc = min(max(x, -0.99 * rd), 0.99 * rd)
    root = math.sqrt(rd * rd - xc * xc)
    h0, nx, ny, nz, mu = road_query(road, rd * math.asin(xc / rd) + cp[CP_DRUM_V] * t, y)
    sx = -xc / root - nx / nz * rd / root        # d/dx of the circle plus the unrolled road
    sy = -ny / nz
    inv = 1.0 / math.sqrt(1.0 + sx * sx + sy * sy)
    return root - rd + h0, -sx * inv, -sy * inv, inv, mu


@nb.njit(cache=True)
def surface_velocity(cp, x):
    """(vx, vz) [m/s] of the road surface at x: the drum's (its top moves at -drum_speed) plus the
    row's road velocity (CP_ROAD_VX, CP_ROAD_VZ: a rig moving the road, e.g. a shaker under the tire)."""
    vx, vz = cp[CP_ROAD_VX], cp[CP_ROAD_VZ]
    rd = cp[CP_DRUM_R]
    if rd <= 0.0:
        return vx, vz
    s = min(max(x / rd, -0.99), 0.99)
    v = cp[CP_DRUM_V]
    return vx - v * math.sqrt(1.0 - s * s), vz + v * s


@nb.njit(cache=True, inline="always")
def _cam_offsets(cp, s0, k_lo, out):
    """b (shape - 1) [m] of a basic curve (half-length a, height b, order c) centred at ``s0`` along
    the heading line, at the samples k dx, k = k_lo + i (-inf outside the cam's window): the cam
    resting on the road stands at max(road height + offset) over the samples."""
    a, b, c, dx, win = cp[CP_A], cp[CP_B], cp[CP_ORDER], cp[CP_DX], cp[CP_WINDOW]
    for i in range(out.shape[0]):
        s = (k_lo + i) * dx - s0             # sample relative to the cam centre
        if abs(s) > win:
            out[i] = -math.inf
            continue
        q = 1.0 - abs(s / a) ** c if c != 2.0 else 1.0 - (s / a) ** 2
        shape = 0.0 if q <= 0.0 else (math.sqrt(q) if c == 2.0 else q ** (1.0 / c))
        out[i] = b * shape - b


@nb.njit(cache=True, inline="always")
def _highest(heights, offsets):
    best = -1e300
    for i in range(heights.shape[0]):
        z = heights[i] + offsets[i]
        if z > best:
            best = z
    return best


@nb.njit(cache=True)
def contact_plane(cp, road, x, y, hx, hy, rho, t):
    """(height, nx, ny, nz, mu) of the effective road plane at (x, y); (hx, hy) the unit heading,
    rho the tire's deflection (for the load-dependent cam spacing and patch width), t the time
    (for a drum)."""
    h0, nx, ny, nz, mu = road_point(road, cp, x, y, t)
    method = cp[CP_METHOD]
    if method == POINT:
        return h0, nx, ny, nz, mu
    lx, ly = -hy, hx  # lateral (left) direction
    if method == FOUR_POINT:
        hl_, hw = cp[CP_LX], cp[CP_LY]
        hf = road_point(road, cp, x + hl_ * hx, y + hl_ * hy, t)[0]
        hr = road_point(road, cp, x - hl_ * hx, y - hl_ * hy, t)[0]
        hl = road_point(road, cp, x + hw * lx, y + hw * ly, t)[0]
        hrt = road_point(road, cp, x - hw * lx, y - hw * ly, t)[0]
        h = 0.25 * (hf + hr + hl + hrt)
        sx = (hf - hr) / (2.0 * hl_)
        sy = (hl - hrt) / (2.0 * hw)
    else:
        shift = cp[CP_SHIFT]
        a_c, b_c = patch_size(cp, rho)
        if cp[CP_SHIFT_SCALE] > 0.0:
            shift = cp[CP_SHIFT_SCALE] * a_c
        # The road is sampled at points fixed along the heading line (every dx from its origin), not
        # fixed to the wheel, so the cam heights change continuously as the wheel moves (no sampling
        # jumps on short obstacles). The tracks are offset across the heading, so all of them share
        # the samples' positions along it, and the cams' shapes there.
        dx = cp[CP_DX]
        p = x * hx + y * hy                  # the wheel centre's coordinate along the heading line
        reach = shift + cp[CP_WINDOW]
        k_lo = int(math.ceil((p - reach) / dx))
        m = int(math.floor((p + reach) / dx)) - k_lo + 1
        buf = np.empty((3, m))
        heights, front, rear = buf[0], buf[1], buf[2]
        _cam_offsets(cp, p + shift, k_lo, front)
        _cam_offsets(cp, p - shift, k_lo, rear)
        n = max(int(cp[CP_TRACKS]), 1)
        h = sx = 0.0
        sv = svv = svh = 0.0
        for j in range(n):
            v = b_c * (2.0 * j / (n - 1) - 1.0) if n > 1 else 0.0
            ox, oy = x + v * lx - p * hx, y + v * ly - p * hy     # the track's heading line at s = 0
            if cp[CP_DRUM_R] > 0.0:
                for k in range(m):
                    r = (k_lo + k) * dx
                    heights[k] = road_point(road, cp, ox + r * hx, oy + r * hy, t)[0]
            else:
                heights_on_line(road, ox, oy, hx, hy, k_lo, dx, heights)
            zf, zr = _highest(heights, front), _highest(heights, rear)
            hj = 0.5 * (zf + zr)
            h += hj
            sx += (zf - zr) / (2.0 * shift) if shift > 0 else 0.0
            sv += v
            svv += v * v
            svh += v * hj
        h /= n
        sx /= n
        if n > 1:     # least-squares banking across the tracks
            sy = (svh - sv * h) / (svv - sv * sv / n)
        else:         # lateral slope of the road itself under the centre (normal in the heading frame)
            sy = -(nx * lx + ny * ly) / nz
    # normal (-sx, -sy, 1) in the heading frame, rotated to world
    inv = 1.0 / math.sqrt(1.0 + sx * sx + sy * sy)
    return h, (-sx * hx - sy * lx) * inv, (-sx * hy - sy * ly) * inv, inv, mu
