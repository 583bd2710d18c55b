"""Suspension linkages from hardpoints: the spec side (``[front.linkage]``, ``[rear.linkage]``).

A linkage section describes one axle's suspension as bodies, joints and force elements
between their real mount points (vtr_env.model.linkages builds the MuJoCo model, vtr_env.kc
measures it). Points are given for the left side in ISO 8855 vehicle axes [m] (x forward,
y left, z up); the right side is their mirror image (y -> -y), except for the solid axle's
Panhard rod, whose two ends are given as they are. y is measured from the vehicle's centre
plane; x and z may use any origin: the builder moves every point of the axle with the wheel
centre to the spec's design wheel centre (x of the axle, y = track / 2, z = static loaded
tire radius). The pure-geometry checks are here (missing and unknown points, coincident
points, a strut that bottoms at design height); the checks that need the kinematics run when
the model is built: a loop that cannot close over -rebound_travel .. bump_travel
(vtr_env.model.linkages.kinematics.travel_table) and a rack that cannot reach lock
(vtr_env.model.linkages.linkage_spec), each a one-line error naming the points.
"""
from __future__ import annotations

import math
from typing import Literal

import numpy as np
from pydantic import Field, field_validator, model_validator

# imported while spec.py is being read, after the element laws it shares with the K&C-table model
from .spec import Damper, Real, Spring, _Strict

Point = tuple[Real, Real, Real]
COINCIDENT = 1e-3        # [m] two points of one part closer than this coincide


# Each template: its points (required, and optional ones), the bodies whose masses it needs
# (and optional bodies, each given with its points), the bushings it accepts, the bodies a
# spring/damper/anti-roll-bar link may act on, and pairs of points that span one part (they must
# not coincide). Point names read as <part>_<where>.
#
# The multilink's upright is held by five constraints: the tie rod and four of link_1..link_4
# (two-force links), an upper A-arm ``uca`` (a body on a revolute about uca_front-uca_rear, ball
# at uca_outer: it counts for two links) and a trailing link ``trailing_link`` (a body on a
# universal joint at trailing_link_inner, its two axes ``trailing_link_axes``, ball at
# trailing_link_outer, on which the spring and damper may mount: it counts for one), in any mix
# that makes four (Project Chrono's ChMultiLink: the A-arm, one lateral link, the trailing link).
MULTILINK_LINKS = ("link_1", "link_2", "link_3", "link_4")
TEMPLATES = {
    "double-wishbone": dict(
        points=("wheel_centre", "lca_front", "lca_rear", "lca_outer", "uca_front", "uca_rear", "uca_outer",
                "tie_rod_inner", "tie_rod_outer", "spring_upper", "spring_lower", "damper_upper", "damper_lower"),
        bodies=("lca", "uca"), mounts=("lca", "uca", "upright"),
        bushings=("lca_front", "lca_rear", "uca_front", "uca_rear", "tie_rod"),
        parts=(("lca_front", "lca_rear"), ("lca_front", "lca_outer"), ("lca_rear", "lca_outer"),
               ("uca_front", "uca_rear"), ("uca_front", "uca_outer"), ("uca_rear", "uca_outer"),
               ("lca_outer", "uca_outer"), ("tie_rod_inner", "tie_rod_outer"), ("spring_upper", "spring_lower"),
               ("damper_upper", "damper_lower"), ("wheel_centre", "lca_outer")),
        steerable=True, independent=True),
    "macpherson": dict(
        points=("wheel_centre", "lca_front", "lca_rear", "lca_outer", "strut_top", "strut_lower",
                "tie_rod_inner", "tie_rod_outer", "spring_lower"),
        bodies=("lca", "strut"), mounts=("lca", "upright"),
        bushings=("lca_front", "lca_rear", "strut_top", "tie_rod"),
        parts=(("lca_front", "lca_rear"), ("lca_front", "lca_outer"), ("lca_rear", "lca_outer"),
               ("strut_top", "strut_lower"), ("strut_top", "spring_lower"), ("strut_top", "lca_outer"),
               ("tie_rod_inner", "tie_rod_outer"), ("wheel_centre", "lca_outer")),
        steerable=True, independent=True),
    "multilink": dict(
        points=("wheel_centre", "tie_rod_inner", "tie_rod_outer", "spring_upper", "spring_lower", "damper_upper",
                "damper_lower"),
        optional=("link_1_inner", "link_1_outer", "link_2_inner", "link_2_outer", "link_3_inner", "link_3_outer",
                  "link_4_inner", "link_4_outer", "uca_front", "uca_rear", "uca_outer", "trailing_link_inner",
                  "trailing_link_outer"),
        bodies=(), optional_bodies={"uca": ("uca_front", "uca_rear", "uca_outer"),
                                    "trailing_link": ("trailing_link_inner", "trailing_link_outer")},
        mounts=("upright", "uca", "trailing_link"),
        bushings=("link_1", "link_2", "link_3", "link_4", "tie_rod", "uca_front", "uca_rear"),
        parts=(("link_1_inner", "link_1_outer"), ("link_2_inner", "link_2_outer"), ("link_3_inner", "link_3_outer"),
               ("link_4_inner", "link_4_outer"), ("tie_rod_inner", "tie_rod_outer"),
               ("spring_upper", "spring_lower"), ("damper_upper", "damper_lower"),
               ("uca_front", "uca_rear"), ("uca_front", "uca_outer"), ("uca_rear", "uca_outer"),
               ("trailing_link_inner", "trailing_link_outer")),
        steerable=True, independent=True),
    "twist-beam": dict(
        points=("wheel_centre", "pivot", "shear_centre", "spring_upper", "spring_lower", "damper_upper",
                "damper_lower"),
        bodies=("beam",), mounts=("upright",),
        bushings=("pivot",),
        parts=(("pivot", "wheel_centre"), ("pivot", "shear_centre"), ("spring_upper", "spring_lower"),
               ("damper_upper", "damper_lower")),
        steerable=False, independent=False),
    "solid-axle": dict(
        points=("wheel_centre", "lower_link_chassis", "lower_link_axle", "upper_link_chassis", "upper_link_axle",
                "panhard_chassis", "panhard_axle", "spring_upper", "spring_lower", "damper_upper", "damper_lower"),
        bodies=("axle",), mounts=("upright",),
        bushings=("lower_link", "upper_link", "panhard"),
        parts=(("lower_link_chassis", "lower_link_axle"), ("upper_link_chassis", "upper_link_axle"),
               ("panhard_chassis", "panhard_axle"), ("spring_upper", "spring_lower"),
               ("damper_upper", "damper_lower")),
        steerable=False, independent=False),
}
ARB_POINTS = ("arb_pivot", "arb_arm_end", "arb_link_lower")
BUSHING_DIRECTIONS = ("axial", "radial_1", "radial_2", "torsional", "conical_1", "conical_2")
DEFAULT_BUSHING_DAMPING = 2e-3    # [s] damping / stiffness: loss factor about 0.13 at 10 Hz (estimate)


def _finite_table(v, what, x_max, y_max):
    arr = np.asarray(v, dtype=float)
    if arr.ndim != 2 or arr.shape[1] != 2 or not 2 <= arr.shape[0] <= 16:
        raise ValueError(f"{what}: needs 2 to 16 [deflection, force] pairs")
    if np.abs(arr[:, 0]).max() > x_max or np.abs(arr[:, 1]).max() > y_max:
        raise ValueError(f"{what}: deflections must stay within +-{x_max:g} and forces within +-{y_max:g}")
    if np.any(np.diff(arr[:, 0]) <= 0) or np.any(np.diff(arr[:, 1]) < 0):
        raise ValueError(f"{what}: deflections must increase strictly and forces must not decrease")
    if not arr[0, 0] < 0 < arr[-1, 0]:
        raise ValueError(f"{what}: the table must span zero deflection")
    return [tuple(map(float, p)) for p in arr]


class Body(_Strict):
    """A rigid part of the linkage: mass, centre of mass (default: the centroid of its points)
    and moments of inertia about it in vehicle axes at design (default: an estimate, that of a
    slender rod along the part's points, or of a 0.15 m radius of gyration for an upright);
    ``products`` (Ixy, Ixz, Iyz) complete the tensor where the part's principal axes are not the
    vehicle's (the left side's; the right side mirrors them)."""
    mass: Real = Field(ge=0.05, le=5000.0, description="[kg]")
    centre: Point | None = Field(None, description="[m], in the axle's hardpoint frame")
    inertia: Point | None = Field(None, description="moments Ixx, Iyy, Izz [kg m^2] (principal without products)")
    products: Point | None = Field(None, description="products of inertia Ixy, Ixz, Iyz [kg m^2]")

    @model_validator(mode="after")
    def _inertia(self):
        if self.products is not None and self.inertia is None:
            raise ValueError("products: give them with the moments (inertia)")
        if self.inertia is not None:
            s = np.linalg.eigvalsh(self.tensor())
            if s[0] <= 0 or s[0] + s[1] < s[2] * (1 - 1e-9):
                raise ValueError(f"inertia {list(self.inertia)}, products {list(self.products or (0, 0, 0))}: the "
                                 f"principal moments {np.round(s, 6).tolist()} must be positive and satisfy the "
                                 "triangle inequality")
        return self

    def tensor(self, side: float = 1.0) -> np.ndarray:
        """The inertia tensor [kg m^2] in vehicle axes, of the left side (or mirrored, side = -1)."""
        ixy, ixz, iyz = self.products or (0.0, 0.0, 0.0)
        ixy, iyz = side * ixy, side * iyz
        return np.array([[self.inertia[0], ixy, ixz], [ixy, self.inertia[1], iyz], [ixz, iyz, self.inertia[2]]])


class Bushing(_Strict):
    """A rubber bushing: stiffness and damping in six directions of its own frame, in the order
    ``axial, radial_1, radial_2, torsional, conical_1, conical_2`` ([N/m] x 3, [N m/rad] x 3).
    The axial direction is the part's pivot axis (an arm's two inner pivots, rear to front; the
    strut axis at the top mount; the beam's lateral pivot axis); radial_2 is the component of
    vehicle z normal to it (vertical for a horizontal axis), radial_1 = radial_2 x axial.
    ``damping`` defaults to 2 ms x the stiffness (estimate: loss factor about 0.13 at 10 Hz).
    ``tables`` (per direction name, [deflection m or rad, force N or N m] pairs, monotone, through
    zero) replace the linear stiffness in that direction; their slope at zero is the linear part
    MuJoCo integrates. A two-force link (tie rod, multilink link, Panhard rod, solid-axle link)
    uses the axial entries only: the series stiffness of its two end bushings along the link."""
    stiffness: tuple[Real, Real, Real, Real, Real, Real]
    damping: tuple[Real, Real, Real, Real, Real, Real] | None = None
    tables: dict[str, list[tuple[Real, Real]]] = Field(default_factory=dict)

    @field_validator("stiffness", "damping")
    @classmethod
    def _range(cls, v):
        if v is not None:
            for name, x in zip(BUSHING_DIRECTIONS, v):
                if not 0 <= x <= 1e10:
                    raise ValueError(f"{name}: {x} is outside [0, 1e10]")
        return v

    @field_validator("tables")
    @classmethod
    def _tables(cls, v):
        out = {}
        for name, tab in v.items():
            if name not in BUSHING_DIRECTIONS:
                raise ValueError(f"{name}: unknown direction; directions are {', '.join(BUSHING_DIRECTIONS)}")
            out[name] = _finite_table(tab, name, 0.5, 1e8)
        return out

    def damping_or_default(self) -> tuple:
        return self.damping if self.damping is not None else tuple(DEFAULT_BUSHING_DAMPING * k for k in self.stiffness)

    def linear_stiffness(self, k: int) -> float:
        """Stiffness in direction k: the table's slope at zero deflection where a table is given."""
        name = BUSHING_DIRECTIONS[k]
        if name not in self.tables:
            return self.stiffness[k]
        t = np.asarray(self.tables[name])
        return float(np.interp(1e-9, t[:, 0], t[:, 1]) - np.interp(-1e-9, t[:, 0], t[:, 1])) / 2e-9


class AntiRollBar(_Strict):
    """A torsion bar on bearings on the body, its axis lateral (y) through ``arb_pivot``; each arm
    ends at ``arb_arm_end``, whence a drop link (a two-force member) runs to ``arb_link_lower`` on
    the body named by ``link_on``. The bar is massless; its torsional rate acts between the two
    arms' angles."""
    torsional_stiffness: Real = Field(ge=1.0, le=1e7, description="between the two arms [N m/rad]")
    link_on: str = "lca"


class LinkageStops(_Strict):
    """Bump and rebound stops on the damper, by its length between damper_upper and damper_lower
    (MacPherson: strut_top and strut_lower): contact below ``bump_length``, above ``rebound_length``."""
    bump_length: Real = Field(gt=0.01, lt=5.0, description="damper length at bump-stop contact [m]")
    bump_stiffness: Real = Field(1e6, ge=0, le=1e9, description="[N/m]")
    rebound_length: Real = Field(gt=0.01, lt=5.0, description="damper length at rebound-stop contact [m]")
    rebound_stiffness: Real = Field(1e6, ge=0, le=1e9, description="[N/m]")


class Linkage(_Strict):
    """One axle's suspension linkage (see the module docstring and README "Suspension linkages").

    ``spring`` and ``damper`` act between their upper (body) and lower points; their rates,
    tables and preload are *at the element* (spring compression and damper compression rate,
    positive in bump): the motion ratios follow from the geometry. ``upright`` is the
    non-rotating wheel carrier (knuckle, hub, brake: the axle's ``wheel`` is the rotating part).
    ``bump_travel`` and ``rebound_travel`` are the wheel travel over which the linkage must
    close (checked when the model is built) and over which the K&C rig sweeps."""
    template: Literal["double-wishbone", "macpherson", "multilink", "twist-beam", "solid-axle"]
    source: str = ""
    points: dict[str, Point]
    upright: Body
    bodies: dict[str, Body] = Field(default_factory=dict)
    spring: Spring
    damper: Damper
    stops: LinkageStops
    spring_on: str | None = Field(None, description="body of spring_lower (default: the template's lower arm)")
    damper_on: str | None = Field(None, description="body of damper_lower")
    bushings: dict[str, Bushing] = Field(default_factory=dict)
    anti_roll_bar: AntiRollBar | None = None
    trailing_link_axes: tuple[Point, Point] | None = Field(
        None, description="multilink trailing link: the universal joint's axes at trailing_link_inner, "
                          "(chassis-fixed, link-fixed) in vehicle axes at design, left side (mirrored for the right)")
    beam_torsional_stiffness: Real | None = Field(None, ge=1.0, le=1e8,
                                                  description="twist beam: torsion of the cross member [N m/rad]")
    static_camber: Real = Field(0.0, ge=-0.2, le=0.2, description="[rad], + top out")
    static_toe: Real = Field(0.0, ge=-0.1, le=0.1, description="[rad], + toe-in")
    bump_travel: Real = Field(0.08, ge=0.01, le=0.5, description="[m]")
    rebound_travel: Real = Field(0.08, ge=0.01, le=0.5, description="[m]")

    @model_validator(mode="after")
    def _check(self):
        t = TEMPLATES[self.template]
        optional = t.get("optional", ())
        allowed = set(t["points"]) | set(optional) | set(ARB_POINTS)
        unknown = sorted(set(self.points) - allowed)
        if unknown:
            raise ValueError(f"points: unknown {', '.join(unknown)}; the {self.template} template takes "
                             f"{', '.join(t['points'] + optional)} (and {', '.join(ARB_POINTS)} with an anti-roll bar)")
        needed = [p for p in t["points"] if p not in self.points and not (self.template == "macpherson"
                                                                          and p == "spring_lower")]
        if self.anti_roll_bar is not None:
            needed += [p for p in ARB_POINTS if p not in self.points]
        if needed:
            raise ValueError(f"points: the {self.template} template needs {', '.join(needed)}")
        for a, b in t["parts"] + ((("arb_pivot", "arb_arm_end"), ("arb_arm_end", "arb_link_lower"))
                                  if self.anti_roll_bar else ()):
            if a in self.points and b in self.points:
                d = math.dist(self.points[a], self.points[b])
                if d < COINCIDENT:
                    raise ValueError(f"points: {a} and {b} coincide ({d * 1e3:.2f} mm apart)")
        if self.template == "multilink":
            self._check_multilink()
        optional_bodies = t.get("optional_bodies", {})
        missing = [b for b in t["bodies"] if b not in self.bodies]
        missing += [b for b, pts in optional_bodies.items() if pts[0] in self.points and b not in self.bodies]
        if missing:
            raise ValueError(f"bodies: the {self.template} template needs the masses of {', '.join(missing)}")
        extra = sorted(set(self.bodies) - set(t["bodies"]) - set(optional_bodies))
        if extra:
            raise ValueError(f"bodies: unknown {', '.join(extra)}; the {self.template} template has "
                             f"{', '.join(t['bodies'] + tuple(optional_bodies)) or 'no bodies besides the upright'}")
        for b, pts in optional_bodies.items():
            if b in self.bodies and pts[0] not in self.points:
                raise ValueError(f"bodies: {b} is given without its points {', '.join(pts)}")
        mounts = [b for b in t["mounts"] if b not in optional_bodies or b in self.bodies]
        bad = sorted(set(self.bushings) - set(t["bushings"]))
        if bad:
            raise ValueError(f"bushings: unknown {', '.join(bad)}; the {self.template} template takes "
                             f"{', '.join(t['bushings'])}")
        for field, body in (("spring_on", self.spring_on), ("damper_on", self.damper_on),
                            ("anti_roll_bar.link_on", self.anti_roll_bar and self.anti_roll_bar.link_on)):
            if body is not None and body not in mounts:
                raise ValueError(f"{field}: {body!r} is not a body of this {self.template} linkage "
                                 f"({', '.join(mounts)})")
        if self.template == "macpherson" and (self.spring_on not in (None, "upright") or
                                              self.damper_on not in (None, "upright")):
            raise ValueError("spring_on, damper_on: a MacPherson strut's spring and damper act on the upright")
        if self.template != "multilink" and self.trailing_link_axes is not None:
            raise ValueError("trailing_link_axes: give them for (and only for) a multilink with a trailing link")
        if (self.template == "twist-beam") != (self.beam_torsional_stiffness is not None):
            raise ValueError("beam_torsional_stiffness: give it for (and only for) the twist-beam template")
        upper, lower = self.damper_points()
        length = math.dist(self.points[upper], self.points[lower])
        s = self.stops
        if not s.bump_length < s.rebound_length:
            raise ValueError(f"stops: bump_length {s.bump_length} m must be below rebound_length {s.rebound_length} m")
        if length <= s.bump_length:
            raise ValueError(f"the damper ({upper}-{lower}) bottoms at design height: its length {length:.4f} m is at or "
                             f"below the bump-stop contact length stops.bump_length = {s.bump_length} m")
        if length >= s.rebound_length:
            raise ValueError(f"the damper ({upper}-{lower}) tops out at design height: its length {length:.4f} m is at "
                             f"or above stops.rebound_length = {s.rebound_length} m")
        return self

    def _check_multilink(self):
        """Which of the multilink's locators are given, each with all its points, five constraints
        on the upright in all; the trailing link's universal joint has two perpendicular axes, and
        the ball point lies on neither (or the link could spin about it)."""
        groups = {k: (f"{k}_inner", f"{k}_outer") for k in MULTILINK_LINKS}
        groups.update(TEMPLATES["multilink"]["optional_bodies"])
        count = 1                                          # the tie rod
        for name, pts in groups.items():
            given = [p for p in pts if p in self.points]
            if given and len(given) < len(pts):
                raise ValueError(f"points: {', '.join(given)} given without {', '.join(p for p in pts if p not in given)}")
            if given:
                count += 2 if name == "uca" else 1
        if count != 5:
            raise ValueError(f"points: the multilink's upright needs five constraints (the tie rod, each of link_1..4 "
                             f"one, the upper A-arm uca two, the trailing link one); these points give {count}")
        has_tl = "trailing_link_inner" in self.points
        if has_tl != (self.trailing_link_axes is not None):
            raise ValueError("trailing_link_axes: give them for (and only for) a multilink with a trailing link")
        if has_tl:
            axes = [np.asarray(a, float) for a in self.trailing_link_axes]
            if min(np.linalg.norm(a) for a in axes) < 1e-6:
                raise ValueError(f"trailing_link_axes: {[list(a) for a in axes]}: an axis has zero length")
            e1, e2 = (a / np.linalg.norm(a) for a in axes)
            if abs(e1 @ e2) > math.sin(math.radians(1.0)):
                raise ValueError(f"trailing_link_axes: the universal joint's axes must be perpendicular (within 1 deg); "
                                 f"they are {math.degrees(math.acos(min(1.0, abs(e1 @ e2)))):.1f} deg apart")
            arm = np.subtract(self.points["trailing_link_outer"], self.points["trailing_link_inner"])
            for e, which in ((e1, "chassis-fixed"), (e2, "link-fixed")):
                off = np.linalg.norm(arm - (arm @ e) * e)
                if off < COINCIDENT * 10:
                    raise ValueError(f"trailing_link_axes: the {which} axis passes {off * 1e3:.1f} mm from "
                                     "trailing_link_outer (trailing_link_inner to trailing_link_outer lies along it)")

    def damper_points(self) -> tuple[str, str]:
        return ("strut_top", "strut_lower") if self.template == "macpherson" else ("damper_upper", "damper_lower")

    def spring_points(self) -> tuple[str, str]:
        if self.template == "macpherson":
            return "strut_top", "spring_lower" if "spring_lower" in self.points else "strut_lower"
        return "spring_upper", "spring_lower"

    @property
    def steerable(self) -> bool:
        return TEMPLATES[self.template]["steerable"]
