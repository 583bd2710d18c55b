"""The multilink with an upper A-arm and a trailing link (issue 15's passenger-car set: Project
Chrono's Sedan, `chrono_sedan`) against an independent solution of its loop equations and
against static equilibrium; its tire file against the Magic Formula's own closed forms; the
vehicle at rest; and the one-line errors of bad trailing-link points."""
from __future__ import annotations

import copy
import math

import mujoco
import numpy as np
import pytest
from scipy.optimize import least_squares
from scipy.spatial.transform import Rotation

from vtr_env.kc import KC
from vtr_env.model.linkages import CORNERS
from vtr_env.run import with_suspension
from vtr_env.vehicles import get_vehicle
from vtr_env.vehicles.spec import parse_vehicle


@pytest.fixture(scope="module")
def sedan():
    return get_vehicle("chrono_sedan")


@pytest.fixture(scope="module")
def rig(sedan):
    return KC(sedan)


def multilink_loop(lk, travel: np.ndarray) -> dict:
    """Camber, toe and the spring's and damper's lengths of Chrono's multilink vs wheel-centre
    travel, solved independently of the model (Schramm, Hiller & Bardini: loop closure with the
    joints' own coordinates). Unknowns: the upright's rotation vector r and translation t about
    the wheel centre (6), the upper arm's angle about its revolute axis uca_front-uca_rear (1),
    the trailing link's two universal-joint angles, about the chassis-fixed axis and then the
    link-fixed one (2). Equations: the arm's and the upright's ball points coincide (3), the
    trailing link's and the upright's ball points coincide (3), the lateral link and the toe link
    keep their lengths (2), the wheel centre is at the travel (1); scipy's least squares."""
    p = {k: np.array(v, float) for k, v in lk.points.items()}
    wc = p["wheel_centre"]
    a_axis = (p["uca_front"] - p["uca_rear"]) / np.linalg.norm(p["uca_front"] - p["uca_rear"])
    u1, u2 = (np.array(a, float) / np.linalg.norm(a) for a in lk.trailing_link_axes)
    lengths = {k: np.linalg.norm(p[f"{k}_outer"] - p[f"{k}_inner"]) for k in ("link_1", "tie_rod")}

    def upright(x, name):
        return wc + x[3:6] + Rotation.from_rotvec(x[0:3]).as_matrix() @ (p[name] - wc)

    def trailing_link(x, name):
        rot = Rotation.from_rotvec(x[7] * u1).as_matrix() @ Rotation.from_rotvec(x[8] * u2).as_matrix()
        return p["trailing_link_inner"] + rot @ (p[name] - p["trailing_link_inner"])

    def equations(x, z):
        arm_ball = p["uca_front"] + Rotation.from_rotvec(x[6] * a_axis).as_matrix() @ (p["uca_outer"] - p["uca_front"])
        return np.concatenate([upright(x, "uca_outer") - arm_ball,
                               upright(x, "trailing_link_outer") - trailing_link(x, "trailing_link_outer"),
                               [np.linalg.norm(upright(x, f"{k}_outer") - p[f"{k}_inner"]) - n for k, n in lengths.items()],
                               [x[5] - z]])

    out = {k: [] for k in ("camber", "toe", "spring_length", "damper_length")}
    x = np.zeros(9)
    for z in travel:
        x = least_squares(equations, x, args=(z,), method="lm", xtol=1e-15, ftol=1e-15, gtol=1e-15).x
        assert np.abs(equations(x, z)).max() < 1e-10
        spin = Rotation.from_rotvec(x[0:3]).as_matrix() @ [0.0, 1.0, 0.0]
        out["camber"].append(-math.asin(spin[2]))
        out["toe"].append(math.atan2(spin[0], spin[1]))
        out["spring_length"].append(np.linalg.norm(trailing_link(x, "spring_lower") - p["spring_upper"]))
        out["damper_length"].append(np.linalg.norm(trailing_link(x, "damper_lower") - p["damper_upper"]))
    return {k: np.array(v) for k, v in out.items()}


def test_multilink_camber_toe_and_spring_travel_equal_an_independent_loop_solution(sedan, rig):
    """The rig's rear camber and toe over bump equal the loop solution (so the A-arm's revolute,
    the lateral and toe links and the trailing link's ball are where they should be), and so do
    the spring's and damper's lengths on the trailing link (so its universal joint turns it as
    Chrono's does: the two hinges, chassis-fixed then link-fixed)."""
    b = rig.bump(n=17, steering_axis=False)
    z = b["travel_rear"]
    loop = multilink_loop(sedan.rear.linkage, z)
    assert np.ptp(loop["camber"]) > 0.05 and np.ptp(loop["toe"]) > 4e-3        # the curves are not trivial
    for side in ("rl", "rr"):                                                   # the right side mirrors the left
        np.testing.assert_allclose(b[f"camber_{side}"], loop["camber"], atol=1e-7)
        np.testing.assert_allclose(b[f"toe_{side}"], loop["toe"], atol=1e-7)
        np.testing.assert_allclose(b[f"spring_length_{side}"], loop["spring_length"], atol=1e-7)
        np.testing.assert_allclose(b[f"damper_length_{side}"], loop["damper_length"], atol=1e-7)


def test_static_joint_reactions_balance_the_wheel_load_and_the_spring_force(sedan):
    """No gravity, a 5 kN preload in the rear springs: at static equilibrium at design the pad force
    is the spring force times the spring's motion ratio dL/dz (virtual work; dL/dz from the
    independent loop solution), and the forces and moments that the chassis joints (the arm's
    revolute, the trailing link's universal joint), the lateral and toe links, the spring and the
    pad put on the corner (arm, trailing link, upright, wheel) sum to zero."""
    preload = 5000.0
    kc = KC(sedan, gravity=False, preloads={c: (preload if c[0] == "r" else 0.0) for c in CORNERS})
    s = kc.design
    h = 1e-4
    ratio = np.diff(multilink_loop(sedan.rear.linkage, np.array([-h, h]))["spring_length"])[0] / (2 * h)
    assert s.pad_force["rl"] == pytest.approx(-preload * ratio, rel=1e-6)
    loads = kc.joint_loads(s)
    origin = s.xpos[kc.rig.model.body("chassis").id]           # the chassis frame's origin in the world
    pts = {k: v + origin for k, v in kc.rig.axles[1].points["rl"].items()}
    force, moment = np.zeros(3), np.zeros(3)

    def add(f, at, m=np.zeros(3)):
        nonlocal force, moment
        force = force + f
        moment = moment + m + np.cross(at, f)
    for joint, at in (("uca_inner", 0.5 * (pts["uca_front"] + pts["uca_rear"])), ("trailing_link_inner",
                                                                                   pts["trailing_link_inner"])):
        add(np.array([loads[f"load.rl_{joint}.{k}"] for k in ("Fx", "Fy", "Fz")]), at,
            np.array([loads[f"load.rl_{joint}.{k}"] for k in ("Mx", "My", "Mz")]))
    for link, (a, b) in (("link_1", ("link_1_inner", "link_1_outer")), ("tie_rod", ("tie_rod_inner", "tie_rod_outer")),
                         ("spring", ("spring_upper", "spring_lower"))):
        e = (pts[b] - pts[a]) / np.linalg.norm(pts[b] - pts[a])        # + compression pushes the outer end out
        add(loads[f"load.rl_{link}.F"] * e, pts[b])
    assert loads["load.rl_spring.F"] == pytest.approx(preload, rel=1e-9)
    assert loads["load.rl_damper.F"] == pytest.approx(0.0, abs=1e-9)
    add(np.array([0.0, 0.0, s.pad_force["rl"]]), s.contact["rl"])
    assert np.abs(force).max() < 1e-6 * preload
    assert np.abs(moment).max() < 1e-6 * preload


def test_the_sedan_tire_file_gives_the_magic_formulas_own_stiffness_and_friction(sedan):
    """Sedan_Pac02Tire.tir (PAC2002) as read: at the front static load the cornering stiffness is
    PKY1 Fz0' sin(2 atan(Fz / (PKY2 Fz0'))) with Fz0' = LFZO FNOMIN (Pacejka, Tire and Vehicle
    Dynamics, 2012, eq. 4.E25), the peak lateral force mu_y Fz - SVy with mu_y = PDY1 + PDY2 dfz
    (4.E23, 4.E29: the curve's peak D shifted by SVy; at the slip ratio -SHx, where the file, which
has no combined-slip coefficients, combines no longitudinal slip), and both are those of a passenger-car tire
    (cornering stiffness 10-30 per unit load and rad, peak friction 0.8-1.3 on dry asphalt)."""
    from vtr_env.model.linkages import static_wheel_loads
    from vtr_env.tire import make_tire
    from vtr_env.tire.mf import mf_steady, slip_stiffness
    p = make_tire(sedan.tire).params()
    fz = static_wheel_loads(with_suspension(sedan, "linkage"))[0]
    fz0 = 0.81 * 4850.0
    dfz = (fz - fz0) / fz0
    ky = slip_stiffness(p, fz, 0.0)[1]
    assert ky == pytest.approx(21.92 * fz0 * math.sin(2 * math.atan(fz / (2.0012 * fz0))), rel=1e-9)
    alpha = np.radians(np.linspace(0.0, 20.0, 2001))
    kappa_0 = -(0.0012297 + 0.0004318 * dfz)         # -SHx (4.E17): no longitudinal slip, so pure lateral slip
    fy = np.array([mf_steady(p, fz, kappa_0, a, 0.0, 20.0, 1.0, 1.0)[1] for a in alpha])
    svy = fz * (0.037318 - 0.010049 * dfz)
    assert -fy.min() == pytest.approx((1.0489 - 0.18033 * dfz) * fz - svy, rel=1e-6)
    kappa = np.linspace(0.0, 0.5, 1001)
    fx_peak = max(mf_steady(p, fz, k, 0.0, 0.0, 20.0, 1.0, 1.0)[0] for k in kappa)
    assert 10.0 < ky / fz < 30.0 and 0.8 < -fy.min() / fz < 1.3 and 0.8 < fx_peak / fz < 1.3


def test_the_sedan_rests_at_design_height_on_its_linkages(sedan, rig):
    """The springs' static preloads hold the car at design height (body drift below 0.1 mm and
    0.01 mrad in 2 s, brakes on) with every loop closure within 0.1 mm; the front spring's
    length at design is Chrono's rest length 0.511468474 m, at which Chrono's preload acts (the
    hardpoints are read right), the rear's the 0.2833 m of Chrono's SPRING_C-SPRING_L."""
    from vtr_env.sim.simulator import Simulator
    sim = Simulator(with_suspension(sedan, "linkage"))
    q0 = sim.data.qpos[:7].copy()
    sim.set_controls(brake=1.0)
    sim.step(2000)
    assert abs(sim.data.qpos[2] - q0[2]) < 1e-4
    assert np.abs(sim.data.qpos[3:7] - q0[3:7]).max() < 1e-5
    d = sim.data
    eq = d.efc_type[:d.nefc] == mujoco.mjtConstraint.mjCNSTR_EQUALITY
    assert eq.sum() >= 16 and np.abs(d.efc_pos[:d.nefc][eq]).max() < 1e-4
    assert rig.element_length(rig.design, "spring", "fl") == pytest.approx(0.511468474, abs=1e-8)
    assert rig.element_length(rig.design, "spring", "rl") == pytest.approx(math.hypot(0.072, 0.274), abs=1e-8)


def _rear(sedan, **changes) -> dict:
    data = sedan.model_dump()
    rear = data["rear"]["linkage"]
    for path, value in changes.items():
        node, keys = rear, path.split("__")
        for k in keys[:-1]:
            node = node[k]
        if value is None:
            del node[keys[-1]]
        else:
            node[keys[-1]] = copy.deepcopy(value)
    return data


@pytest.mark.parametrize("change, message", [
    (dict(points__trailing_link_outer=[0.7232, 0.449, -0.072]), "points: trailing_link_inner and trailing_link_outer coincide"),
    (dict(points__trailing_link_outer=None), "points: trailing_link_inner given without trailing_link_outer"),
    (dict(trailing_link_axes=None), "trailing_link_axes: give them for (and only for) a multilink with a trailing link"),
    (dict(trailing_link_axes=[[0.272, 0.962, 0.0], [0.0, 0.3, 1.0]]), "trailing_link_axes: the universal joint's axes must be perpendicular"),
    (dict(trailing_link_axes=[[-0.723, 0.265, -0.084], [0.265, 0.723, 0.0]]), "trailing_link_axes: the chassis-fixed axis passes 0.0 mm from trailing_link_outer"),
    (dict(bodies__trailing_link=None), "bodies: the multilink template needs the masses of trailing_link"),
    (dict(points__link_1_inner=None, points__link_1_outer=None), "the multilink's upright needs five constraints"),
])
def test_bad_trailing_link_points_are_one_line_errors(sedan, change, message):
    with pytest.raises(ValueError) as e:
        parse_vehicle(_rear(sedan, **change), "<test>")
    assert message in str(e.value) and "\n" not in str(e.value)


def test_the_spring_may_mount_on_the_trailing_link_only_when_there_is_one():
    from linkage_specs import MULTILINK, linkage_vehicle
    with pytest.raises(ValueError) as e:
        linkage_vehicle(rear={**MULTILINK, "spring_on": "trailing_link"})
    assert "spring_on: 'trailing_link' is not a body of this multilink linkage (upright)" in str(e.value)
