"""An axle's linkage as parts: bodies with their joints, loop closures, two-force links and force
elements, in the chassis frame (origin at the sprung CG, ISO 8855 axes) at design ride height.

The MJCF builder (``mjcf.py``) turns these into MuJoCo elements; the kernel layout (``layout.py``)
and the load recovery (``loads.py``) read the same description, so names and points agree by
construction. Every body's frame sits at its centre of mass with the chassis' orientation at
design (MuJoCo applies body forces at the centre of mass, and loads are given in these frames).

Joint kinds (Table 2.1 of the source book): revolute = MuJoCo hinge, prismatic = slide,
spherical = ball (or a connect equality where it closes a loop), a rubber bushing = three slides
and three hinges with stiffness and damping (six directions), a two-force link with spherical
ends = a distance constraint (a spatial tendon held at its length by an equality), or, with a
bushing, the same tendon as a spring along the link.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ...tire import tire_geometry
from ...vehicles.linkage import BUSHING_DIRECTIONS, MULTILINK_LINKS, Body, Bushing, Linkage
from ...vehicles.spec import G, VehicleSpec

CHASSIS, RACK = "chassis", "rack"


@dataclass
class Joint:
    name: str
    kind: str                      # "hinge", "slide", "ball"
    pos: np.ndarray                # chassis frame [m]
    axis: np.ndarray = field(default_factory=lambda: np.array([0.0, 0.0, 1.0]))
    stiffness: float = 0.0         # [N/m] or [N m/rad]
    damping: float = 0.0           # [N s/m] or [N m s/rad]
    tables: list = field(default_factory=list)   # [(lever, [[x, F], ...])]: kernel force -(sum lever T(lever q) - k q)


@dataclass
class Part:
    name: str
    parent: str
    com: np.ndarray
    mass: float
    inertia: np.ndarray            # 3x3 about the com, chassis axes
    joints: list[Joint]
    segments: list[tuple[np.ndarray, np.ndarray]] = field(default_factory=list)   # visual capsules
    corner: str | None = None      # the corner whose upright this is (or that the part belongs to)


@dataclass
class Closure:                     # a spherical joint closing a loop (connect equality)
    name: str
    outboard: str
    inboard: str
    point: np.ndarray
    loop: tuple[str, ...] = ()     # the hardpoints of the loop it closes (for error messages)


@dataclass
class Link:                        # a two-force member between two bodies (massless)
    name: str
    inboard: str
    point_in: np.ndarray
    outboard: str
    point_out: np.ndarray
    stiffness: float | None = None  # None: rigid (distance constraint)
    damping: float = 0.0
    loop: tuple[str, ...] = ()     # the hardpoints of the loop it closes (for error messages)


@dataclass
class Element:                     # spring or damper (with the stops) between two mount points
    name: str
    kind: str                      # "spring" or "damper"
    corner: str
    inboard: str
    point_in: np.ndarray
    outboard: str
    point_out: np.ndarray


@dataclass
class AntiRollBar:                 # massless bar on the chassis, drop links to the two corners
    name: str
    corners: tuple[str, str]
    pivot: tuple[np.ndarray, np.ndarray]
    arm_end: tuple[np.ndarray, np.ndarray]
    link_body: tuple[str, str]
    link_lower: tuple[np.ndarray, np.ndarray]
    stiffness: float


@dataclass
class AxleParts:
    axle: str
    linkage: Linkage
    parts: list[Part]
    closures: list[Closure]
    links: list[Link]
    elements: list[Element]
    arbs: list[AntiRollBar]
    points: dict[str, dict[str, np.ndarray]]     # corner -> point name -> chassis-frame position
    wheel_centre: dict[str, np.ndarray]
    bushings: dict[str, tuple]                   # name -> (part, Bushing, position, frame 3x3 (rows axial, r1, r2))

    def part(self, name: str) -> Part:
        return next(p for p in self.parts if p.name == name)


def unit(v) -> np.ndarray:
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v)


def bushing_frame(axis) -> np.ndarray:
    """Rows: axial, radial_1, radial_2 (radial_2 = vehicle z normal to the axis; radial_1 = radial_2 x axial)."""
    e = unit(axis)
    z = np.array([0.0, 0.0, 1.0]) if abs(e[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    r2 = unit(z - (z @ e) * e)
    return np.array([e, np.cross(r2, e), r2])


def _point_inertia(mass: float, com, points) -> np.ndarray:
    """An estimate: the mass spread over the part's points (a slender part), with a small floor."""
    pts = np.asarray(points, dtype=float) - com
    m = mass / len(pts)
    inertia = sum(m * (p @ p * np.eye(3) - np.outer(p, p)) for p in pts)
    return inertia + 1e-3 * mass * 0.05 ** 2 * np.eye(3) + 0.02 * np.trace(inertia) * np.eye(3)


def design_wheel_centre(spec: VehicleSpec, axle: str, y: float) -> np.ndarray:
    """The design wheel centre in the chassis frame: axle x, the given y, static loaded radius."""
    ch = spec.chassis
    x = ch.cg_to_front_axle if axle == "front" else -spec.cg_to_rear_axle
    return np.array([x, y, static_radius(spec, axle) - ch.cg_height])


def static_radius(spec: VehicleSpec, axle: str) -> float:
    """The tire's static loaded radius under the linkage model's own static wheel load."""
    fz = static_wheel_loads(spec)[0 if axle == "front" else 1]
    r0, _, kz = tire_geometry(spec.tire)
    return r0 - fz / kz


def static_wheel_loads(spec: VehicleSpec) -> tuple[float, float]:
    """Static vertical load per wheel [N] (front, rear) of the linkage model: the chassis (sprung
    mass at its CG), every linkage body and the wheels, split by the moment balance about the axles."""
    ch = spec.chassis
    a, L = ch.cg_to_front_axle, spec.wheelbase
    mass, moment = ch.sprung_mass, ch.sprung_mass * (L - a)          # moment about the rear axle
    for axle in ("front", "rear"):
        ax = spec.axle(axle)
        lk = ax.linkage
        x_axle = L if axle == "front" else 0.0
        wc = np.array(lk.points["wheel_centre"])
        for body in _bodies(lk):
            per_side = 1 if axle_level(lk, body[0]) else 2
            centre = body[1].centre if body[1].centre is not None else wc
            x = x_axle + (centre[0] - wc[0])
            mass += per_side * body[1].mass
            moment += per_side * body[1].mass * x
        mass += 2 * ax.wheel.mass
        moment += 2 * ax.wheel.mass * x_axle
    front = moment / L * G
    return front / 2, (mass * G - front) / 2


def axle_level(lk: Linkage, name: str) -> bool:
    """Bodies that span the axle (one for both sides)."""
    return name in ("beam", "axle")


def _bodies(lk: Linkage):
    yield "upright", lk.upright
    yield from lk.bodies.items()


class _Side:
    """Chassis-frame points of one side (mirrored for the right) and helpers to make parts."""

    def __init__(self, spec, axle, lk, corner, sign):
        self.lk, self.corner, self.sign, self.path = lk, corner, sign, f"{axle}.linkage"
        wc = np.array(lk.points["wheel_centre"], dtype=float)
        target = design_wheel_centre(spec, axle, wc[1])
        self.shift = np.array([target[0] - wc[0], 0.0, target[2] - wc[2]])
        self.p = {k: self.at(v) for k, v in lk.points.items()}

    def at(self, v) -> np.ndarray:
        """A hardpoint-frame point (left side) in the chassis frame of this side."""
        q = np.array(v, dtype=float) + self.shift
        q[1] *= self.sign
        return q

    def axis(self, v) -> np.ndarray:
        """A direction given for the left side (vehicle axes), as a unit vector of this side."""
        e = unit(v)
        e[1] *= self.sign
        return e

    def body(self, name, parent, spec_body: Body, points, joints, segments=(), default_com=None):
        com = self.at(spec_body.centre) if spec_body.centre is not None else (
            default_com if default_com is not None else np.mean([self.p[k] for k in points], axis=0))
        if spec_body.inertia is not None:
            inertia = spec_body.tensor(self.sign)
        elif name.endswith("upright"):
            inertia = spec_body.mass * 0.15 ** 2 * np.eye(3)
        else:
            inertia = _point_inertia(spec_body.mass, com, [self.p[k] for k in points])
        return Part(name, parent, com, spec_body.mass, inertia, joints,
                    [(self.p[a], self.p[b]) for a, b in segments], self.corner)


def _bushing_joints(prefix, pos_a, bush_a: Bushing | None, pos_b=None, bush_b: Bushing | None = None,
                    axis=None, free_axial_rotation=False) -> tuple[list[Joint], np.ndarray]:
    """Joints of one or two bushings on a common axis (an arm's two pivots, a beam's two mounts):
    three slides (axial, radial_1, radial_2), hinges about radial_1 and radial_2 through the
    elastic centres of radial_2 and radial_1 (which decouples translation from rotation exactly
    for small deflections), and the hinge about the axis (torsional; free when
    ``free_axial_rotation``). The combined stiffness: slides sum the bushings'; the hinge about
    radial_1 sums k_r2,i (s_i - c)^2 + conical_1,i over the bushings at s_i along the axis."""
    frame = bushing_frame(axis)
    pts, bushes = [np.asarray(pos_a, float)], [bush_a]
    if pos_b is not None:
        pts.append(np.asarray(pos_b, float))
        bushes.append(bush_b)
    centre = np.mean(pts, axis=0)
    s = [(p - centre) @ frame[0] for p in pts]
    k = np.array([[b.linear_stiffness(j) for j in range(6)] for b in bushes])
    c = np.array([b.damping_or_default() for b in bushes])
    joints = []
    names = BUSHING_DIRECTIONS
    for j in range(3):           # slides: axial, radial_1, radial_2
        joints.append(Joint(f"{prefix}_{names[j]}", "slide", centre, frame[j], float(k[:, j].sum()),
                            float(c[:, j].sum()), [(1.0, b.tables[names[j]]) for b in bushes if names[j] in b.tables]))
    # hinge about radial_1 moves the points along radial_2 (and radial_2 along radial_1)
    for hinge, moved, conical in ((1, 2, 4), (2, 1, 5)):
        kk = k[:, moved]
        sc = float(kk @ s / kk.sum()) if kk.sum() > 0 else 0.0
        lever = [si - sc for si in s]
        stiff = float(sum(kk[i] * lever[i] ** 2 + k[i, conical] for i in range(len(s))))
        damp = float(sum(c[i, moved] * lever[i] ** 2 + c[i, conical] for i in range(len(s))))
        tables = [(lever[i], b.tables[names[moved]]) for i, b in enumerate(bushes) if names[moved] in b.tables]
        tables += [(1.0, b.tables[names[conical]]) for b in bushes if names[conical] in b.tables]
        joints.append(Joint(f"{prefix}_{names[conical]}", "hinge", centre + sc * frame[0], frame[hinge],
                            stiff, damp, tables))
    if free_axial_rotation:
        joints.append(Joint(f"{prefix}_rotation", "hinge", centre, frame[0]))
    else:
        joints.append(Joint(f"{prefix}_{names[3]}", "hinge", centre, frame[0], float(k[:, 3].sum()),
                            float(c[:, 3].sum()), [(1.0, b.tables[names[3]]) for b in bushes if names[3] in b.tables]))
    return joints, frame


def _arm(side: _Side, name, front, rear, outer, spec_body, bushings_out):
    """A wishbone (two inner pivots and an outer ball joint): a hinge about the pivot axis, or
    the two pivots' bushings."""
    p, lk, c = side.p, side.lk, side.corner
    axis = unit(p[front] - p[rear])
    bf, br = lk.bushings.get(front), lk.bushings.get(rear)
    if (bf is None) != (br is None):
        raise ValueError(f"{side.path}.bushings: give both {front} and {rear} or neither")
    if bf is None:
        joints = [Joint(f"{c}_{name}_hinge", "hinge", 0.5 * (p[front] + p[rear]), axis)]
    else:
        joints, frame = _bushing_joints(f"{c}_{name}_bushing", p[front], bf, p[rear], br, axis)
        bushings_out[f"{c}_{front}_bushing"] = (f"{c}_{name}", bf, p[front], frame)
        bushings_out[f"{c}_{rear}_bushing"] = (f"{c}_{name}", br, p[rear], frame)
    return side.body(f"{c}_{name}", CHASSIS, spec_body, (front, rear, outer), joints,
                     ((front, outer), (rear, outer)))


def _link(side: _Side, name, inboard, point_in, outboard, point_out, bushing: Bushing | None):
    stiffness, damping = (None, 0.0) if bushing is None else (bushing.linear_stiffness(0), bushing.damping_or_default()[0])
    return Link(f"{side.corner}_{name}", inboard, side.p[point_in], outboard, side.p[point_out], stiffness, damping,
                (point_in, point_out))


def _elements(side: _Side, lk: Linkage, default_mount: str, strut: str | None = None) -> list[Element]:
    c = side.corner
    su, sl = lk.spring_points()
    du, dl = lk.damper_points()
    inboard = strut or CHASSIS
    return [Element(f"{c}_spring", "spring", c, inboard, side.p[su], f"{c}_{lk.spring_on or default_mount}", side.p[sl]),
            Element(f"{c}_damper", "damper", c, inboard, side.p[du], f"{c}_{lk.damper_on or default_mount}", side.p[dl])]


def _independent_side(side: _Side, steered: bool, bushings):
    """Parts of one side of an independent suspension (double wishbone, MacPherson, multilink)."""
    lk, c, p = side.lk, side.corner, side.p
    tie_inboard = RACK if steered else CHASSIS
    parts, closures, links = [], [], []
    if lk.template == "double-wishbone":
        parts.append(_arm(side, "lca", "lca_front", "lca_rear", "lca_outer", lk.bodies["lca"], bushings))
        parts.append(_arm(side, "uca", "uca_front", "uca_rear", "uca_outer", lk.bodies["uca"], bushings))
        parts.append(side.body(f"{c}_upright", f"{c}_lca", lk.upright, ("lca_outer", "uca_outer", "wheel_centre"),
                               [Joint(f"{c}_lower_ball", "ball", p["lca_outer"])],
                               (("lca_outer", "uca_outer"), ("lca_outer", "wheel_centre"),
                                ("uca_outer", "wheel_centre"), ("tie_rod_outer", "wheel_centre"))))
        closures.append(Closure(f"{c}_upper_ball", f"{c}_upright", f"{c}_uca", p["uca_outer"],
                                ("lca_outer", "uca_outer", "uca_front", "uca_rear")))
        elements = _elements(side, lk, "lca")
    elif lk.template == "macpherson":
        parts.append(_arm(side, "lca", "lca_front", "lca_rear", "lca_outer", lk.bodies["lca"], bushings))
        axis = unit(p["strut_top"] - p["strut_lower"])
        top = lk.bushings.get("strut_top")
        if top is None:
            joints = [Joint(f"{c}_strut_top", "ball", p["strut_top"])]
        else:     # the top mount: rubber in translation and tilt, the bearing free about the strut axis
            joints, frame = _bushing_joints(f"{c}_strut_top_bushing", p["strut_top"], top, axis=axis,
                                            free_axial_rotation=True)
            bushings[f"{c}_strut_top_bushing"] = (f"{c}_strut", top, p["strut_top"], frame)
        parts.append(side.body(f"{c}_strut", CHASSIS, lk.bodies["strut"], ("strut_top",), joints,
                               default_com=p["strut_top"] - 0.1 * axis))
        parts.append(side.body(f"{c}_upright", f"{c}_strut", lk.upright, ("strut_lower", "lca_outer", "wheel_centre"),
                               [Joint(f"{c}_strut_slide", "slide", p["strut_lower"], -axis)],
                               (("strut_top", "strut_lower"), ("strut_lower", "lca_outer"),
                                ("strut_lower", "wheel_centre"), ("tie_rod_outer", "strut_lower"))))
        closures.append(Closure(f"{c}_lower_ball", f"{c}_upright", f"{c}_lca", p["lca_outer"],
                                ("strut_top", "strut_lower", "lca_outer", "lca_front", "lca_rear")))
        elements = _elements(side, lk, "upright", strut=f"{c}_strut")
    else:       # multilink: five constraints on the upright (links, upper A-arm, trailing link)
        wc = p["wheel_centre"]
        outer = [k for k in ("uca_outer", "trailing_link_outer", *(f"{n}_outer" for n in MULTILINK_LINKS)) if k in p]
        segments = [(k, "wheel_centre") for k in outer] + [("tie_rod_outer", "wheel_centre")]
        if "trailing_link" in lk.bodies:     # a universal joint on the body (two hinges), the upright on its ball
            axes = [side.axis(a) for a in lk.trailing_link_axes]
            inner = p["trailing_link_inner"]
            parts.append(side.body(f"{c}_trailing_link", CHASSIS, lk.bodies["trailing_link"],
                                   ("trailing_link_inner", "trailing_link_outer"),
                                   [Joint(f"{c}_trailing_link_universal_{k + 1}", "hinge", inner, a)
                                    for k, a in enumerate(axes)],
                                   (("trailing_link_inner", "trailing_link_outer"),)))
            parts.append(side.body(f"{c}_upright", f"{c}_trailing_link", lk.upright, outer,
                                   [Joint(f"{c}_trailing_link_ball", "ball", p["trailing_link_outer"])],
                                   segments, default_com=wc))
        else:                                # the upright free on six joints
            joints = [Joint(f"{c}_upright_{a}", "slide", wc, e) for a, e in zip("xyz", np.eye(3))]
            joints.append(Joint(f"{c}_upright_rotation", "ball", wc))
            parts.append(side.body(f"{c}_upright", CHASSIS, lk.upright, outer, joints, segments, default_com=wc))
        if "uca" in lk.bodies:               # the upper A-arm: revolute on the body, ball on the upright
            parts.append(_arm(side, "uca", "uca_front", "uca_rear", "uca_outer", lk.bodies["uca"], bushings))
            closures.append(Closure(f"{c}_upper_ball", f"{c}_upright", f"{c}_uca", p["uca_outer"],
                                    tuple(k for k in ("uca_outer", "uca_front", "uca_rear", "trailing_link_inner",
                                                      "trailing_link_outer") if k in p)))
        for name in MULTILINK_LINKS:
            if f"{name}_inner" in p:
                links.append(_link(side, name, CHASSIS, f"{name}_inner", f"{c}_upright", f"{name}_outer",
                                   lk.bushings.get(name)))
        elements = _elements(side, lk, "upright")
    links.append(_link(side, "tie_rod", tie_inboard, "tie_rod_inner", f"{c}_upright", "tie_rod_outer",
                       lk.bushings.get("tie_rod")))
    return parts, closures, links, elements


def _twist_beam(sides, bushings):
    left, right = sides
    lk = left.lk
    axle = left.corner[0]
    pl, pr = left.p["pivot"], right.p["pivot"]
    b = lk.bushings.get("pivot")
    if b is None:
        joints = [Joint(f"{axle}_beam_pivot", "hinge", 0.5 * (pl + pr), unit(pl - pr))]
    else:
        joints, frame = _bushing_joints(f"{axle}_beam_bushing", pl, b, pr, b, unit(pl - pr))
        for s in sides:
            bushings[f"{s.corner}_pivot_bushing"] = (f"{axle}_beam", b, s.p["pivot"], frame)
    beam = lk.bodies["beam"]
    com = left.at(beam.centre) if beam.centre is not None else 0.5 * (pl + pr)
    com[1] = 0.0
    inertia = beam.tensor() if beam.inertia is not None else _point_inertia(beam.mass, com, [pl, pr])
    parts = [Part(f"{axle}_beam", CHASSIS, com, beam.mass, inertia, joints, [(pl, pr)])]
    for s in sides:
        sc = s.p["shear_centre"].copy()
        sc[1] = 0.0
        hinge = Joint(f"{s.corner}_twist", "hinge", s.p["pivot"], unit(sc - s.p["pivot"]) * s.sign,
                      2 * lk.beam_torsional_stiffness, 2 * lk.beam_torsional_stiffness * DEFAULT_STRUCTURE_DAMPING)
        parts.append(s.body(f"{s.corner}_upright", f"{axle}_beam", s.lk.upright, ("pivot", "wheel_centre"), [hinge],
                            (("pivot", "wheel_centre"),), default_com=s.p["wheel_centre"]))
    return parts, [], [], [e for s in sides for e in _elements(s, lk, "upright")]


DEFAULT_STRUCTURE_DAMPING = 2e-3   # [s] damping / stiffness of the twist beam's torsion (estimate, as the bushings')


def _solid_axle(sides, bushings):
    left, right = sides
    lk = left.lk
    axle = left.corner[0]
    wl, wr = left.p["wheel_centre"], right.p["wheel_centre"]
    centre = 0.5 * (wl + wr)
    body = lk.bodies["axle"]
    com = left.at(body.centre) if body.centre is not None else centre
    com[1] = 0.0
    joints = [Joint(f"{axle}_axle_{a}", "slide", com, e) for a, e in zip("xyz", np.eye(3))]
    joints.append(Joint(f"{axle}_axle_rotation", "ball", com))
    inertia = body.tensor() if body.inertia is not None else _point_inertia(body.mass, com, [wl, wr])
    parts = [Part(f"{axle}_axle", CHASSIS, com, body.mass, inertia, joints, [(wl, wr)])]
    links = []
    for s in sides:     # the wheel carriers: fixed to the axle (no joints)
        parts.append(s.body(f"{s.corner}_upright", f"{axle}_axle", s.lk.upright, ("wheel_centre",), [],
                            default_com=s.p["wheel_centre"]))
        for name in ("lower_link", "upper_link"):
            links.append(_link(s, name, CHASSIS, f"{name}_chassis", f"{s.corner}_upright", f"{name}_axle",
                               lk.bushings.get(name)))
    pan = lk.bushings.get("panhard")
    p_ch, p_ax = (left.at(lk.points[k]) for k in ("panhard_chassis", "panhard_axle"))
    for p, k in ((p_ch, "panhard_chassis"), (p_ax, "panhard_axle")):
        p[1] = lk.points[k][1]           # the rod's two ends are given as they are, not mirrored
    side = left if p_ax[1] > 0 else right
    links.append(Link(f"{axle}_panhard", CHASSIS, p_ch, f"{side.corner}_upright", p_ax,
                      None if pan is None else pan.linear_stiffness(0), 0.0 if pan is None else pan.damping_or_default()[0],
                      ("panhard_chassis", "panhard_axle")))
    return parts, [], links, [e for s in sides for e in _elements(s, lk, "upright")]


def axle_parts(spec: VehicleSpec, axle: str) -> AxleParts:
    """The parts of one axle's linkage (spec.<axle>.linkage), left then right."""
    lk = spec.axle(axle).linkage
    corners = ("fl", "fr") if axle == "front" else ("rl", "rr")
    sides = [_Side(spec, axle, lk, c, s) for c, s in zip(corners, (1.0, -1.0))]
    bushings: dict = {}
    parts, closures, links, elements = [], [], [], []
    if lk.template in ("twist-beam", "solid-axle"):
        parts, closures, links, elements = (_twist_beam if lk.template == "twist-beam" else _solid_axle)(sides, bushings)
    else:
        for s in sides:
            out = _independent_side(s, axle == "front", bushings)
            for acc, new in zip((parts, closures, links, elements), out):
                acc.extend(new)
    arbs = []
    if lk.anti_roll_bar is not None:
        arb = lk.anti_roll_bar
        arbs.append(AntiRollBar(f"{axle[0]}_arb", corners, tuple(s.p["arb_pivot"] for s in sides),
                                tuple(s.p["arb_arm_end"] for s in sides),
                                tuple(f"{s.corner}_{arb.link_on}" for s in sides),
                                tuple(s.p["arb_link_lower"] for s in sides), arb.torsional_stiffness))
    return AxleParts(axle, lk, parts, closures, links, elements, arbs, {s.corner: s.p for s in sides},
                     {s.corner: s.p["wheel_centre"] for s in sides}, bushings)
