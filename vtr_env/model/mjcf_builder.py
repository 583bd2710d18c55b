"""Vehicle spec -> MJCF model (dm_control PyMJCF).

Model structure (names are the interface the simulator relies on):

    chassis            free joint; frame at the sprung-mass CG, ISO 8855 axes
      rack             slide joint `rack` (y), position actuator `steer`
      {c}_upright      per corner c in fl, fr, rl, rr; frame at the design wheel centre
                       joints, in this order: {c}_travel (slide z, + = bump),
                       {c}_lateral (slide, + = outward), {c}_toe (hinge, + = toe-in),
                       {c}_steer (front, hinge z, + = left), {c}_camber (hinge, + = top out)
        {c}_wheel      hinge {c}_spin (y, + = forward rolling); static toe/camber in its frame
    {c}_belt           only for a rigid-ring tire (vtr_env.tire.ring): the belt, a body of its own
                       in the world (out of the vehicle's kinematic tree and its constraint solve),
                       on world slides {c}_belt_px, _py, _pz and hinges {c}_belt_heading (z),
                       {c}_belt_roll (x), {c}_belt_spin (y), in that order (singular only with the
                       wheel on its side); the rim keeps the rest of the wheel's mass and inertias.
                       The sidewall between belt and rim is the kernel's (vtr_env.sim.kernel._sidewall)

Kinematics vs travel are joint equality polynomials (a joint exists only where its
polynomial is non-zero); steer angles follow the rack through an Ackermann
polynomial. Springs, dampers, stops and anti-roll bars are not MuJoCo elements:
the simulator's compiled kernel applies them (nonlinear curves), together with
the tire forces. Brakes are Coulomb friction on the spin joints (frictionloss,
set at run time). MuJoCo contact is disabled: the tire kernel is the contact.
"""
from __future__ import annotations

import numpy as np
from dm_control import mjcf

from ..vehicles.spec import G, Axle, VehicleSpec
from ..tire import tire_geometry, tire_ring
from ..nvh import modal as nvh_modal

CORNERS = ("fl", "fr", "rl", "rr")
TIMESTEP = 1e-3
# Stiff, nearly hard equality constraints for kinematics: time constant 2 steps.
EQ_SOLREF = (2 * TIMESTEP, 1.0)
EQ_SOLIMP = (0.99, 0.999, 0.001, 0.5, 2.0)
BRAKE_SOLIMP = (0.9999, 0.9999, 0.001, 0.5, 2.0)


def static_loaded_radius(spec: VehicleSpec, axle: str) -> float:
    front, rear = spec.static_axle_loads()
    fz = (front if axle == "front" else rear) / 2
    r0, _, kz = tire_geometry(spec.tire)
    return r0 - fz / kz


def lateral_shift_poly(spec: VehicleSpec, axle: str) -> list[float]:
    """Wheel-centre lateral shift polynomial; a roll-centre height sets its linear term.

    The contact patch moves outward by dy_c = dy_wc - R dcamber per unit bump; a swing
    arm about the roll centre at height h over the track centre has dy_c/dz = 2 h / t.
    """
    ax = spec.axle(axle)
    kin = ax.kinematics
    poly = list(kin.lateral_shift) + [0.0] * (4 - len(kin.lateral_shift))
    if kin.roll_center_height is not None:
        track = spec.track_front if axle == "front" else spec.track_rear
        r = static_loaded_radius(spec, axle)
        poly[0] = 2 * kin.roll_center_height / track + r * kin.camber[0]
    return poly


def ackermann_poly(spec: VehicleSpec) -> np.ndarray:
    """Quartic coefficients c0..c4 of the left road-wheel angle vs rack travel [m]."""
    st = spec.steering
    L, t = spec.wheelbase, spec.track_front
    # Full Ackermann: turn radius R about the rear-axle centre.
    radius = np.geomspace(L / np.tan(min(st.max_road_wheel_angle * 1.3, 1.3)) * 0.7, 1e5, 4000)
    inner = np.arctan(L / (radius - t / 2))
    outer = np.arctan(L / (radius + t / 2))
    mean, diff = 0.5 * (inner + outer), inner - outer
    order = np.argsort(mean)
    x = np.linspace(-1, 1, 201) * st.max_road_wheel_angle / st.rack_gain
    dm = st.rack_gain * x
    delta_left = dm + 0.5 * st.ackermann * np.interp(np.abs(dm), mean[order], diff[order])
    return np.polyfit(x, delta_left, 4)[::-1]


def _fmt(v):
    return [float(np.round(c, 12)) for c in v]


def _add_belt(model, corner: str, ring, r: float, w: float) -> None:
    """The belt body of a rigid-ring tire (module docstring): a kinematic tree of its own."""
    belt = model.worldbody.add("body", name=f"{corner}_belt")
    belt.add("inertial", pos=[0, 0, 0], mass=ring.mass, diaginertia=_fmt([ring.ixx, ring.iyy, ring.ixx]))
    for name, jtype, axis in (("belt_px", "slide", [1, 0, 0]), ("belt_py", "slide", [0, 1, 0]),
                              ("belt_pz", "slide", [0, 0, 1]), ("belt_heading", "hinge", [0, 0, 1]),
                              ("belt_roll", "hinge", [1, 0, 0]), ("belt_spin", "hinge", [0, 1, 0])):
        belt.add("joint", name=f"{corner}_{name}", type=jtype, axis=axis)
    belt.add("geom", name=f"{corner}_tire", type="cylinder", size=_fmt([r, w / 2]),
             zaxis=[0, 1, 0], rgba=[0.12, 0.12, 0.12, 1], group=1)


def _add_corner(parent, spec: VehicleSpec, corner: str, pos, steered: bool, model, y_sign: float, ring=None):
    axle_name = "front" if corner[0] == "f" else "rear"
    ax: Axle = spec.axle(axle_name)
    kin = ax.kinematics
    up = parent.add("body", name=f"{corner}_upright", pos=_fmt(pos))
    m_up = ax.unsprung_mass - ax.wheel.mass
    i_up = m_up * 0.15 ** 2
    up.add("inertial", pos=[0, 0, 0], mass=m_up, diaginertia=_fmt([i_up, i_up, i_up]))
    up.add("joint", name=f"{corner}_travel", type="slide", axis=[0, 0, 1])

    def coupled(name, jtype, axis, poly):
        poly = list(poly) + [0.0] * (4 - len(poly))
        if not any(abs(c) > 0 for c in poly):
            return
        up.add("joint", name=f"{corner}_{name}", type=jtype, axis=axis)
        model.equality.add("joint", name=f"{corner}_{name}_kin", joint1=f"{corner}_{name}",
                           joint2=f"{corner}_travel", polycoef=_fmt([0.0] + poly),
                           solref=EQ_SOLREF, solimp=EQ_SOLIMP)

    coupled("lateral", "slide", [0, y_sign, 0], lateral_shift_poly(spec, axle_name))
    coupled("toe", "hinge", [0, 0, -y_sign], kin.toe)
    if steered:  # about the steering axis, inboard of the wheel centre (not collinear with toe)
        up.add("joint", name=f"{corner}_steer", type="hinge", axis=[0, 0, 1],
               pos=_fmt([0, -y_sign * spec.steering.kingpin_offset, 0]),
               range=_fmt([-spec.steering.max_road_wheel_angle * 1.2, spec.steering.max_road_wheel_angle * 1.2]))
    coupled("camber", "hinge", [-y_sign, 0, 0], kin.camber)

    add_wheel(up, model, spec, corner, y_sign, kin.static_camber, kin.static_toe, ring)
    model.actuator.add("motor", name=f"drive_{corner}", joint=f"{corner}_spin", gear=[1.0])
    model.actuator.add("motor", name=f"susp_{corner}", joint=f"{corner}_travel", gear=[1.0])
    return up


def add_wheel(up, model, spec: VehicleSpec, corner: str, y_sign: float, camber: float, toe: float, ring=None,
              pos=None):
    """The wheel body ``{corner}_wheel`` on its spin hinge, in the upright ``up`` (at ``pos`` in its
    frame, default its origin), with the static toe-in and camber (top out) as its fixed orientation;
    with a rigid-ring tire (``ring``) its belt body beside it."""
    axle_name = "front" if corner[0] == "f" else "rear"
    ax: Axle = spec.axle(axle_name)
    rz = -y_sign * toe
    rx = -y_sign * camber
    wheel = up.add("body", name=f"{corner}_wheel", euler=_fmt([rx, 0, rz]), pos=None if pos is None else _fmt(pos))
    mass, iw, idiam = ax.wheel.mass, ax.wheel.spin_inertia, 0.6 * ax.wheel.spin_inertia
    if ring is not None:          # the belt is part of the wheel: the rim keeps the rest
        for name, whole, part in (("mass", mass, ring.mass), ("spin_inertia", iw, ring.iyy),
                                  ("diametral inertia 0.6 spin_inertia", idiam, ring.ixx)):
            if not whole > part:
                raise ValueError(f"{axle_name}.wheel.{name} {whole:g} must exceed the tire belt's {part:g} "
                                 f"(BELT_MASS, BELT_IYY, BELT_IXX: the belt is part of the wheel)")
        mass, iw, idiam = mass - ring.mass, iw - ring.iyy, idiam - ring.ixx
    wheel.add("inertial", pos=[0, 0, 0], mass=mass, diaginertia=_fmt([idiam, iw, idiam]))
    # brakes: Coulomb friction on the spin joint, made nearly hard so a held wheel does not creep
    wheel.add("joint", name=f"{corner}_spin", type="hinge", axis=[0, 1, 0], frictionloss=0.0,
              solreffriction=EQ_SOLREF, solimpfriction=BRAKE_SOLIMP)
    r, w, _ = tire_geometry(spec.tire)
    if ring is not None:
        _add_belt(model, corner, ring, r, w)
    else:
        wheel.add("geom", name=f"{corner}_tire", type="cylinder", size=_fmt([r, w / 2]),
                  zaxis=[0, 1, 0], rgba=[0.12, 0.12, 0.12, 1], group=1)
    wheel.add("geom", name=f"{corner}_rim", type="cylinder", size=_fmt([0.62 * r, w / 2 + 0.004]),
              zaxis=[0, 1, 0], rgba=[0.75, 0.75, 0.78, 1], group=1)
    wheel.add("geom", name=f"{corner}_spoke", type="box", size=_fmt([0.58 * r, w / 2 + 0.006, 0.04]),
              rgba=[0.35, 0.35, 0.4, 1], group=1)
    return wheel


def _base_model(name: str) -> mjcf.RootElement:
    model = mjcf.RootElement(model=name)
    model.compiler.angle = "radian"
    model.compiler.autolimits = True
    model.option.timestep = TIMESTEP
    model.option.integrator = "implicitfast"
    model.option.gravity = [0, 0, -G]
    model.option.flag.contact = "disable"
    model.default.geom.contype = 0
    model.default.geom.conaffinity = 0
    model.default.geom.mass = 0
    model.visual.headlight.ambient = [0.4, 0.4, 0.4]
    model.visual.quality.shadowsize = 4096
    model.visual.__getattr__("global").offwidth = 1280
    model.visual.__getattr__("global").offheight = 720
    tex = model.asset.add("texture", name="grid", type="2d", builtin="checker", width=512, height=512,
                          rgb1=[0.32, 0.33, 0.35], rgb2=[0.28, 0.29, 0.31])
    model.asset.add("material", name="road", texture=tex, texrepeat=[200, 200], reflectance=0.05)
    model.worldbody.add("light", name="sun", pos=[0, 0, 30], dir=[0.2, 0.3, -1], directional=True)
    model.worldbody.add("geom", name="ground", type="plane", size=[1000, 1000, 0.1], material="road")
    return model


def _chassis_visual(body, spec: VehicleSpec, ground_z: float):
    ch = spec.chassis
    clearance = 0.15
    cz = ground_z + clearance + 0.5 * (ch.height - clearance)
    x_mid = 0.5 * (spec.chassis.cg_to_front_axle - spec.cg_to_rear_axle)
    body.add("geom", name="body", type="box",
             size=_fmt([ch.length / 2, ch.width / 2 * 0.96, (ch.height - clearance) / 4]),
             pos=_fmt([x_mid, 0, cz - (ch.height - clearance) / 4]), rgba=[0.15, 0.35, 0.7, 1], group=1)
    body.add("geom", name="cabin", type="box",
             size=_fmt([ch.length / 4, ch.width / 2 * 0.86, (ch.height - clearance) / 4]),
             pos=_fmt([x_mid - ch.length * 0.05, 0, cz + (ch.height - clearance) / 4]),
             rgba=[0.6, 0.75, 0.9, 0.6], group=1)
    body.add("site", name="cg", pos=[0, 0, 0], size=[0.03])


def build_vehicle(spec: VehicleSpec, ring=None, rack_axis: float | None = None) -> mjcf.RootElement:
    """Full four-corner vehicle: K&C-table corners, or with ``spec.suspension == "linkage"`` the
    multibody linkages of vtr_env.model.linkages (``ring``: the tires' belt ring,
    vtr_env.tire.ring.RingParameters). ``rack_axis`` (+1 or -1): the direction of the rack's slide
    along y (default +1; for linkages, the one in which positive travel steers left)."""
    if spec.suspension == "linkage" and rack_axis is None:
        from .linkages import rack_axis as linkage_rack_axis
        rack_axis = linkage_rack_axis(spec)
    model = _base_model(spec.name)
    ch = spec.chassis
    a, b = ch.cg_to_front_axle, spec.cg_to_rear_axle
    chassis = model.worldbody.add("body", name="chassis", pos=[0, 0, ch.cg_height])
    chassis.add("freejoint", name="chassis")
    chassis.add("inertial", pos=[0, 0, 0], mass=ch.sprung_mass, fullinertia=_fmt(
        [ch.inertia[0][0], ch.inertia[1][1], ch.inertia[2][2], ch.inertia[0][1], ch.inertia[0][2], ch.inertia[1][2]]))
    _chassis_visual(chassis, spec, -ch.cg_height)
    model.worldbody.add("camera", name="chase", mode="trackcom", pos=[-7, -3, 2.5],
                        xyaxes=[0.394, -0.919, 0, 0.3, 0.13, 0.945])

    rack = chassis.add("body", name="rack", pos=_fmt([a, 0, 0]))
    m_rack = 1e-3  # the reflected steering-wheel inertia (armature) dominates
    rack.add("inertial", pos=[0, 0, 0], mass=m_rack, diaginertia=[1e-6, 1e-6, 1e-6])
    st = spec.steering
    x_max = st.max_road_wheel_angle / st.rack_gain
    # Steering-wheel inertia and column stiffness reflected to the rack (gain ratio * rack_gain);
    # the actuator is critically damped with the total reflected inertia.
    reflect = (st.ratio * st.rack_gain) ** 2
    armature = st.wheel_inertia * reflect
    rack.add("joint", name="rack", type="slide", axis=[0, rack_axis or 1, 0], range=_fmt([-x_max, x_max]),
             armature=float(np.round(armature, 9)))
    k_rack = st.column_stiffness * reflect
    m_eff = m_rack + armature + 2 * 0.6 * spec.front.wheel.spin_inertia * st.rack_gain ** 2
    model.actuator.add("position", name="steer", joint="rack", kp=float(np.round(k_rack, 6)),
                       kv=float(np.round(2 * np.sqrt(k_rack * m_eff), 6)), ctrlrange=_fmt([-x_max, x_max]))

    if spec.suspension == "linkage":
        from .linkages import add_linkages
        add_linkages(model, chassis, rack, spec, ring)
    else:
        for c in CORNERS:
            axle = "front" if c[0] == "f" else "rear"
            track = spec.track_front if axle == "front" else spec.track_rear
            y_sign = 1.0 if c[1] == "l" else -1.0
            x = a if axle == "front" else -b
            z = static_loaded_radius(spec, axle) - ch.cg_height
            _add_corner(chassis, spec, c, [x, y_sign * track / 2, z], axle == "front", model, y_sign, ring)
        if spec.body_modes is not None:
            add_body_modes(chassis, spec)

        poly = ackermann_poly(spec)
        for c, p in (("fl", poly), ("fr", poly * np.array([-1, 1, -1, 1, -1]))):  # delta_R(x) = -delta_L(-x)
            model.equality.add("joint", name=f"{c}_steer_rack", joint1=f"{c}_steer", joint2="rack",
                               polycoef=_fmt(p), solref=EQ_SOLREF, solimp=EQ_SOLIMP)
    if spec.driveline.differential == "locked":
        for axle, share in (("f", spec.driveline.front_share()), ("r", 1 - spec.driveline.front_share())):
            if share > 0:
                model.equality.add("joint", name=f"{axle}_diff_lock", joint1=f"{axle}l_spin",
                                   joint2=f"{axle}r_spin", polycoef=[0, 1, 0, 0, 0],
                                   solref=EQ_SOLREF, solimp=EQ_SOLIMP)
    return model


# a massless-in-effect body for the joints of the flexible body (MuJoCo needs a positive mass)
_TINY_MASS, _TINY_INERTIA = 1e-6, 1e-9


def add_body_modes(chassis, spec: VehicleSpec) -> None:
    """The flexible body's modal coordinates (only when the spec has ``[body_modes]``).

    Each elastic mode r is a slide joint ``body_mode_<r>`` on a body of negligible mass in the
    chassis (six to a body, MuJoCo's limit); its position is the modal coordinate q_r, and MuJoCo
    integrates it with its own joint elements: armature = modal mass m_r (so the coordinate adds
    no rigid-body inertia), stiffness m_r w_r^2, damping 2 zeta_r m_r w_r. The attachments are
    coupled by the kernel (vtr_env.sim.kernel.body_mode_mounts / body_mode_forces): the
    suspension deflects by travel - sum_r phi_cr q_r, and its force drives the modes with
    sum_c phi_cr F_c. The springs' static forces are balanced at q = 0 (``springref``), so the
    body's design geometry is its statically loaded one.
    """
    body = nvh_modal.vehicle_modal_model(spec)
    fs, rs = spec.static_spring_loads()
    static = {}
    for c in CORNERS:
        ax = spec.axle("front" if c[0] == "f" else "rear")
        static[c] = (fs if c[0] == "f" else rs) if ax.spring.preload == "static" else ax.spring.preload
    q0 = body.static_coordinates(static)
    for r in range(body.n_modes):
        if r % 6 == 0:
            host = chassis.add("body", name=f"body_modes_{r // 6 + 1}")
            host.add("inertial", pos=[0, 0, 0], mass=_TINY_MASS, diaginertia=[_TINY_INERTIA] * 3)
        w = 2 * np.pi * body.frequencies[r]
        m = body.masses[r]
        host.add("joint", name=nvh_modal.mode_joint(r), type="slide", axis=[0, 0, 1], armature=float(m),
                 stiffness=float(np.round(m * w * w, 9)), damping=float(np.round(2 * body.damping[r] * m * w, 9)),
                 springref=float(np.round(-q0[r], 12)))


def build_quarter_car(spec: VehicleSpec, axle: str = "front", ring=None, lateral: bool = False) -> mjcf.RootElement:
    """One corner under its share of the sprung mass; body free in x and z only (``lateral``: and
    in y, the tire rig's ``chassis_y``)."""
    model = _base_model(f"{spec.name}_{'rig' if lateral else 'quarter'}_{axle}")
    fs, rs = spec.static_spring_loads()
    m_s = (fs if axle == "front" else rs) / G
    h = spec.chassis.cg_height
    body = model.worldbody.add("body", name="chassis", pos=[0, 0, h])
    body.add("joint", name="chassis_x", type="slide", axis=[1, 0, 0])
    body.add("joint", name="chassis_z", type="slide", axis=[0, 0, 1])
    if lateral:
        body.add("joint", name="chassis_y", type="slide", axis=[0, 1, 0])
    body.add("inertial", pos=[0, 0, 0], mass=m_s, diaginertia=[1, 1, 1])
    body.add("geom", name="body", type="box", size=[0.3, 0.3, 0.1], rgba=[0.15, 0.35, 0.7, 1], group=1)
    c = "fl" if axle == "front" else "rl"
    _add_corner(body, spec, c, [0, 0, static_loaded_radius(spec, axle) - h], False, model, 1.0, ring)
    return model


def build_half_car(spec: VehicleSpec, ring=None) -> mjcf.RootElement:
    """Pitch-plane model: half the sprung mass and pitch inertia, one front and one rear corner."""
    model = _base_model(f"{spec.name}_half")
    ch = spec.chassis
    body = model.worldbody.add("body", name="chassis", pos=[0, 0, ch.cg_height])
    body.add("joint", name="chassis_x", type="slide", axis=[1, 0, 0])
    body.add("joint", name="chassis_z", type="slide", axis=[0, 0, 1])
    body.add("joint", name="chassis_pitch", type="hinge", axis=[0, 1, 0])
    iyy = ch.inertia[1][1] / 2
    body.add("inertial", pos=[0, 0, 0], mass=ch.sprung_mass / 2, diaginertia=_fmt([iyy, iyy, iyy]))
    _chassis_visual(body, spec, -ch.cg_height)
    for c, axle, x in (("fl", "front", ch.cg_to_front_axle), ("rl", "rear", -spec.cg_to_rear_axle)):
        _add_corner(body, spec, c, [x, 0, static_loaded_radius(spec, axle) - ch.cg_height], False, model, 1.0,
                    ring)
    return model


def build_tire_rig(spec: VehicleSpec, ring=None) -> mjcf.RootElement:
    """The tire rig (vtr_env.sim.tire_rig): the front quarter car, free in x, z and y."""
    return build_quarter_car(spec, "front", ring, lateral=True)


BUILDERS = {"full": build_vehicle, "quarter": build_quarter_car, "half": build_half_car, "rig": build_tire_rig}


def add_road_field(root: mjcf.RootElement, x_range, y_range, z_range, shape) -> None:
    """A height field ``road`` over the driven area, for rendering only (contact is off; the
    tire kernel feels the road itself). Its data (rows along y, scaled to [0, 1]) is set
    after compilation: ``model.hfield_data``."""
    (x0, x1), (y0, y1), (z0, z1) = x_range, y_range, z_range
    nrow, ncol = shape
    root.asset.add("hfield", name="road", nrow=int(nrow), ncol=int(ncol),
                   size=_fmt([(x1 - x0) / 2, (y1 - y0) / 2, max(z1 - z0, 1e-6), 0.05]))
    root.worldbody.add("geom", name="road_surface", type="hfield", hfield="road",
                       pos=_fmt([(x0 + x1) / 2, (y0 + y1) / 2, z0]), material="road", group=0)
    root.find("geom", "ground").pos = _fmt([0, 0, z0 - 0.05])   # the plain floor goes under the road


def model_xml(spec: VehicleSpec, kind: str = "full", axle: str = "front", road_field: dict | None = None,
              ring="spec") -> str:
    """The MJCF text of a model kind ('full', 'quarter', 'half', 'rig') — deterministic.

    ``road_field`` (keyword arguments of ``add_road_field``) adds a road height field; ``ring``
    the tires' belt ring (RingParameters, or None for none; by default the spec tire's own)."""
    if kind not in BUILDERS:
        raise ValueError(f"unknown model kind '{kind}': choose from {', '.join(BUILDERS)}")
    if spec.suspension == "linkage" and kind != "full":
        raise ValueError(f"the {kind} model has K&C-table corners only; suspension = \"linkage\" builds the full vehicle")
    if axle not in ("front", "rear"):
        raise ValueError(f"axle must be 'front' or 'rear', got '{axle}'")
    if ring == "spec":
        ring = tire_ring(spec.tire)
    root = build_quarter_car(spec, axle, ring) if kind == "quarter" else BUILDERS[kind](spec, ring)
    if road_field is not None:
        add_road_field(root, **road_field)
    return root.to_xml_string(precision=12, zero_threshold=1e-12)
