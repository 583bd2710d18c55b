"""Rigid-ring tire (vtr_env.tire.ring, the belt in the simulator): the file's own numbers (FREQ_*,
DAMP_*, overall stiffnesses, the MF load-deflection law), closed-form gyroscopics, the plain Magic
Formula's steady state, ISO 4138 / ISO 7401 against the plain tire, and the one-line errors."""
import math
from pathlib import Path

import numpy as np
import pytest

from vtr_env.sim import Simulator
from vtr_env.sim import kernel as K
from vtr_env.scenarios.tire_rig import fixed_rim, free_decay_modes
from vtr_env.tire.mf import MagicFormulaTire, loaded_radius, ring_residual
from vtr_env.tire.rig import steady_state
from vtr_env.tire.ring import ring_parameters
from vtr_env.tire.tir import TirError, read_tir
from vtr_env.vehicles import get_vehicle, override

DATA = Path(__file__).parent / "data" / "tires"
BOOK = DATA / "PacejkaBook_Defaults.tir"      # 205/60R15, [STRUCTURAL] consistent with its ring
STEP = 1e-3                                   # the simulator's default step
RING_STEP = 2e-3                              # a larger step: the belt's free decay still exact


def ring_vehicle(dynamics="rigid-ring", **tire):
    return override(get_vehicle("sedan"), {"tire": {"model": "mf", "file": str(BOOK), "dynamics": dynamics, **tire}})


def edit(tmp_path, replace=None, drop=(), name="edited.tir"):
    """BOOK with lines starting with ``drop`` removed and ``replace`` {old: new} applied."""
    lines = [ln for ln in BOOK.read_text().splitlines() if not ln.startswith(tuple(drop))] if drop else \
        BOOK.read_text().splitlines()
    text = "\n".join(lines)
    for old, new in (replace or {}).items():
        assert old in text
        text = text.replace(old, new)
    path = tmp_path / name
    path.write_text(text)
    return path


# ---------------------------------------------------------------------------------------
# parameters from the file
# ---------------------------------------------------------------------------------------
def test_sidewall_stiffness_from_the_frequencies_and_inertias():
    """k = m (2 pi f)^2 with FREQ_LONG for x and z, FREQ_LAT, FREQ_YAW (I_bx, yaw and camber),
    FREQ_WINDUP (I_by); c = 2 zeta sqrt(k m)."""
    r = ring_parameters(read_tir(BOOK))
    assert (r.mass, r.ixx, r.iyy) == (7.0, 0.34, 0.6) and r.derived == ()
    w = 2 * math.pi
    assert r.k_x == pytest.approx(7.0 * (w * 80) ** 2) and r.k_y == pytest.approx(7.0 * (w * 40) ** 2)
    assert r.k_tilt == pytest.approx(0.34 * (w * 50) ** 2) and r.k_windup == pytest.approx(0.6 * (w * 70) ** 2)
    assert r.c_x == pytest.approx(2 * 0.04 * math.sqrt(r.k_x * 7.0))
    assert r.c_windup == pytest.approx(2 * 0.04 * math.sqrt(r.k_windup * 0.6))
    assert (r.damp_residual, r.damp_vlow) == (0.002, 0.001)


def test_missing_belt_inertias_are_derived_as_documented(tmp_path):
    """BELT_MASS = 0.75 MASS, thin shell at R0: I_by = m R0^2, I_bx = m (R0^2/2 + W^2/12);
    MBELT when the file has it."""
    path = edit(tmp_path, drop=("BELT_MASS", "BELT_IXX", "BELT_IYY"))
    r = ring_parameters(read_tir(path))
    m, r0, w = 0.75 * 9.3, 0.3135, 0.205
    assert r.mass == pytest.approx(m) and r.iyy == pytest.approx(m * r0 ** 2)
    assert r.ixx == pytest.approx(m * (r0 ** 2 / 2 + w ** 2 / 12))
    assert len(r.derived) == 3 and "0.75 x MASS" in r.derived[0]
    mb = edit(tmp_path, drop=("BELT_MASS",), replace={"[INERTIA]": "[INERTIA]\nMBELT = 6.5"}, name="mbelt.tir")
    assert ring_parameters(read_tir(mb)).mass == 6.5


def test_residual_stiffness_puts_the_sidewall_in_series_with_the_overall_stiffness():
    """1/C_x = 1/k_x + R_l^2/k_theta + 1/k_cx, 1/C_y = 1/k_y + R_l^2/k_gamma + 1/k_cy,
    1/C_psi = 1/k_psi + 1/k_cpsi, at FNOMIN (PCFX1..2 = PCFY1..2 = 0 in this file)."""
    t = MagicFormulaTire(BOOK, dynamics="rigid-ring")
    r, g = t.ring, t.tir.params
    rl = 0.30
    kcx, kcy, kcpsi = ring_residual(t.params(), 4000.0, rl)
    assert 1 / g["LONGITUDINAL_STIFFNESS"] == pytest.approx(1 / r.k_x + rl ** 2 / r.k_windup + 1 / kcx)
    assert 1 / g["LATERAL_STIFFNESS"] == pytest.approx(1 / r.k_y + rl ** 2 / r.k_tilt + 1 / kcy)
    assert 1 / g["YAW_STIFFNESS"] == pytest.approx(1 / r.k_tilt + 1 / kcpsi)


# ---------------------------------------------------------------------------------------
# the belt on a fixed rim, in the simulator at its step
# ---------------------------------------------------------------------------------------
# the belt's coordinate kicked (its world slides and hinges) and the sidewall deflection it moves
KICKS = {"belt_x": "belt_px", "belt_z": "belt_pz", "belt_y": "belt_py", "belt_camber": "belt_roll",
         "belt_yaw": "belt_heading", "belt_windup": "belt_spin"}


@pytest.mark.parametrize("step", [STEP, RING_STEP])
@pytest.mark.parametrize("channel, freq, damp", [("belt_x", "FREQ_LONG", "DAMP_LONG"), ("belt_z", "FREQ_LONG", "DAMP_LONG"),
                                                 ("belt_y", "FREQ_LAT", "DAMP_LAT"), ("belt_camber", "FREQ_YAW", "DAMP_YAW"),
                                                 ("belt_yaw", "FREQ_YAW", "DAMP_YAW"),
                                                 ("belt_windup", "FREQ_WINDUP", "DAMP_WINDUP")])
def test_free_decay_on_a_fixed_rim_gives_the_files_frequency_and_damping(channel, freq, damp, step):
    """Kick the belt, fit the decay of its deflection: the undamped frequency within 2 % of FREQ_*
    (the stated requirement; the modes matched to the step give it within 0.01 % at 1 and 2 ms,
    measured 4e-8, where the unmatched explicit step is 2.2 % and 7.2 % off for 80 Hz) and the
    damping ratio within 0.0001 of DAMP_*."""
    g = read_tir(BOOK).params
    sim = fixed_rim(BOOK, timestep=step)
    m = sim.model
    sim.data.qvel[m.jnt_dofadr[m.joint(f"fl_{KICKS[channel]}").id]] = 0.01
    sim.step(round(0.3 / step))
    rec = sim.recording()
    (f, zeta), = free_decay_modes(rec.time, rec[f"{channel}_fl"])
    assert f == pytest.approx(g[freq], rel=1e-4)
    assert zeta == pytest.approx(g[damp], abs=1e-4)


@pytest.mark.parametrize("step", [1e-4, STEP, RING_STEP, 2.5e-3])
def test_matched_modes_put_the_discrete_poles_on_the_continuous_ones(step):
    """RingParameters.for_step: the explicit one-mode step v' = v - h (k q + c v)/m, q' = q + h v'
    with the matched k and c has the poles exp(s h) of the file's mode s = -zeta w +- i w sqrt(1 - zeta^2)
    (translation and wind-up; closed form, independent of the simulator); the file's k and c do
    not. The tilt keeps the file's (the kernel's gyroscopic step matches it, tested below)."""
    r = ring_parameters(read_tir(BOOK))
    rs = r.for_step(step)
    for name, inertia in (("long", r.mass), ("lat", r.mass), ("windup", r.iyy)):
        w, zeta = 2 * math.pi * getattr(r, f"freq_{name}"), getattr(r, f"damp_{name}")
        s = complex(-zeta * w, w * math.sqrt(1 - zeta ** 2))

        def poles(ring):
            k = inertia * (2 * math.pi * getattr(ring, f"freq_{name}")) ** 2
            c = ring.damping(k, inertia, getattr(ring, f"damp_{name}"))
            a = np.array([[1 - step ** 2 * k / inertia, step * (1 - step * c / inertia)],
                          [-step * k / inertia, 1 - step * c / inertia]])
            return sorted(np.linalg.eigvals(a), key=lambda z: z.imag)
        assert poles(rs)[1] == pytest.approx(np.exp(s * step), abs=1e-12)
        if step >= STEP:
            assert abs(poles(r)[1] - np.exp(s * step)) > 1e-4
    assert (rs.freq_yaw, rs.damp_yaw) == (r.freq_yaw, r.damp_yaw)
    assert rs.step == step and r.step == 0.0
    with pytest.raises(ValueError, match=r"timestep 0.005 s: the rigid ring's FREQ_LONG = 80 Hz needs a step of at most"):
        r.for_step(5e-3)
    # in the simulator the belt's modes on the road bound the step too (in-plane 2: 108.7 Hz at FNOMIN)
    MagicFormulaTire(BOOK, dynamics="rigid-ring").for_step(RING_STEP)
    with pytest.raises(ValueError, match=r"^timestep 0.0025 s: the rigid ring's in-plane 2 mode on the road \(108.7 Hz "
                                         r"at FNOMIN\) needs a step of at most 0.0022 s \(omega h <= 1.5\)$"):
        Simulator(ring_vehicle(), timestep=2.5e-3)


@pytest.mark.parametrize("step", [STEP, RING_STEP])
@pytest.mark.parametrize("omega", [100.0, 400.0])
def test_spinning_belt_whirls_forward_and_backward_as_the_gyroscopic_ring(step, omega):
    """On a rim spinning at Omega the tilt (camber + i yaw) splits into forward and backward whirl:
    I_bx s^2 + (c + i I_by Omega) s + k = 0 (rigid rotor, isotropic support). With the gyroscopic
    step correction the simulator's poles are exp(s h) of these roots at any spin and step: both
    whirls within 0.01 % and their damping within 0.0001 at 100 rad/s (113 km/h on this tire) and
    400 rad/s (a wheel spinning up), 1 and 2 ms (measured: to 1e-9). Without it the explicit step is
    unstable above 73 rad/s at 1 ms and 38 rad/s at 2 ms."""
    r = ring_parameters(read_tir(BOOK))
    sim = fixed_rim(BOOK, timestep=step, spin=omega)
    m = sim.model
    sim.data.qvel[m.jnt_dofadr[m.joint("fl_belt_roll").id]] = 0.01
    sim.step(round(0.3 / step))
    rec = sim.recording()
    measured = free_decay_modes(rec.time, rec["belt_camber_fl"] + 1j * rec["belt_yaw_fl"])
    roots = np.roots([r.ixx, r.c_tilt + 1j * r.iyy * omega, r.k_tilt])
    # the sense of the whirl is the sign of the frequency in z = camber + i yaw: negative = with the spin
    expected = sorted((-abs(s) / (2 * math.pi) if s.imag < 0 else abs(s) / (2 * math.pi), -s.real / abs(s))
                      for s in roots)
    for (f, z), (fe, ze) in zip(measured, expected, strict=True):
        assert f == pytest.approx(fe, rel=1e-4) and z == pytest.approx(ze, abs=1e-4)
    assert expected[0][0] < -55 and 0 < expected[1][0] < 45     # forward up from 50 Hz, backward down


def test_the_belts_stay_out_of_the_vehicles_constraint_solve():
    """Each belt is a kinematic tree of its own, so MuJoCo's constraint island (the suspension's and
    steering's equality constraints) holds only the vehicle's degrees of freedom, as without rings:
    the ring's cost (benchmarks/bench_ring.py)."""
    sims = {dyn: Simulator(ring_vehicle(dyn), timestep=RING_STEP) for dyn in ("plain", "rigid-ring")}
    for sim in sims.values():
        sim.reset(speed=20.0)
        sim.step(10)
    plain, ring = sims["plain"], sims["rigid-ring"]
    assert ring.model.nv == plain.model.nv + 24 and ring.model.ntree == 5
    assert ring.data.nisland == plain.data.nisland == 1
    assert ring.data.island_nv[0] == plain.data.island_nv[0] == plain.model.nv


@pytest.mark.parametrize("step", [STEP, RING_STEP])
def test_the_ring_stays_stable_at_high_spin(step):
    """A kicked belt on a car at 75 m/s (Omega = 250 rad/s) decays at 1 and 2 ms."""
    sim = Simulator(ring_vehicle(), timestep=step)
    sim.reset(speed=75.0)
    sim.data.qvel[sim.model.jnt_dofadr[sim.model.joint("fl_belt_roll").id]] += 2.0
    sim.step(round(1.0 / step))
    tilt = sim.recording()["belt_camber_fl"]
    n = round(0.1 / step)
    assert np.abs(tilt[-3 * n:]).max() < 0.05 * np.abs(tilt[:n]).max()


# ---------------------------------------------------------------------------------------
# steady state: the plain Magic Formula's
# ---------------------------------------------------------------------------------------
def test_ring_tire_steady_state_equals_the_plain_magic_formula():
    """The contact patch on the residual springs relaxes to the same slip: the rig's steady state
    of the ring tire is the plain tire's (pure and combined slip, camber), and its relaxation is
    shorter (the sidewall supplies the rest)."""
    plain, ring = MagicFormulaTire(BOOK), MagicFormulaTire(BOOK, dynamics="rigid-ring")
    k, a, g = np.meshgrid([-0.2, -0.03, 0.0, 0.05], np.radians([-8, -1, 0, 2, 12]), [0.0, 0.04])
    for fz in (2000.0, 4000.0, 6500.0):
        np.testing.assert_allclose(steady_state(ring, fz, k, a, g),
                                   steady_state(plain, fz, k, a, g), rtol=1e-9, atol=1e-6)
    kxk = plain.longitudinal_stiffness(4000.0)
    kcx = ring_residual(ring.params(), 4000.0, 0.3)[0]
    assert kxk / kcx < 0.5 * plain.relaxation_lengths(4000.0)[0]


def test_standing_and_rolling_ring_tire_keeps_the_files_vertical_law():
    """Standing and rolling, the sidewall in series with the residual spring gives the file's
    load-deflection law: loaded radius = loaded_radius(Fz) within 0.05 mm; the belt sits at
    (Fz - m_b g) / k_z on the sidewall (which carries the load less the belt's own weight)."""
    tir = read_tir(BOOK)
    for speed in (0.0, 25.0):
        sim = Simulator(ring_vehicle())
        sim.reset(speed=speed)
        sim.set_controls(brake=1.0) if speed == 0.0 else None
        sim.step(2500)
        w = sim.wout
        for i, c in enumerate(sim.corners):
            fz = w[i, K.W_FZ]
            assert w[i, K.W_RL] == pytest.approx(loaded_radius(tir, fz, w[i, K.W_OMEGA]), abs=5e-5)
            assert np.hypot(w[i, K.W_BELT_X], w[i, K.W_BELT_Z]) == pytest.approx((fz - sim.ring.mass * 9.80665) / sim.ring.k_x, rel=0.005)


@pytest.mark.parametrize("speed, steering_wheel, throttle", [(20.0, 0.6, 0.08), (40.0, 0.25, 0.3)])
def test_steady_cornering_spindle_loads_equal_the_plain_tires(speed, steering_wheel, throttle):
    """Same car, same steady turn (0.35 g at 20 and 40 m/s, fixed steer): every wheel's forces with
    the ring equal the plain tire's within 0.03 % of the load (measured 0.016 %) and its aligning
    moment within 0.02 N m (0.007). The spinning belt's step correction keeps the static tilt
    under the tire's moment: without that moment in it the forces were 0.09 % and Mz 0.06 N m off."""
    res = {}
    for dyn in ("plain", "rigid-ring"):
        sim = Simulator(ring_vehicle(dyn))
        sim.reset(speed=speed)
        sim.set_controls(steering_wheel=steering_wheel, throttle=throttle)
        sim.step(5000)
        res[dyn] = sim.wout[:, [K.W_FX, K.W_FY, K.W_FZ, K.W_MZ]].copy()
    fz = res["plain"][:, 2:3]
    assert np.abs(res["plain"][:, 1]).min() > 500                       # cornering
    np.testing.assert_allclose(res["rigid-ring"][:, :3] / fz, res["plain"][:, :3] / fz, atol=3e-4)
    np.testing.assert_allclose(res["rigid-ring"][:, 3], res["plain"][:, 3], atol=0.02)


@pytest.mark.slow
@pytest.mark.parametrize("step", [STEP, RING_STEP])
def test_iso4138_steady_state_circle_with_the_ring_matches_the_plain_tire(step):
    """ISO 4138 constant speed: the ring tire's gradients at 1 and 2 ms within 1 % of the plain MF
    tire's (at 1 ms; measured within 0.07 %); to the limit, where the unloaded inner rear wheel spins
    up to 290 rad/s (the belt's whirl stays stable: the gyroscopic step correction)."""
    from vtr_env.scenarios import SteadyStateCircle
    plain = SteadyStateCircle().run(Simulator(ring_vehicle("plain"))).metrics
    ring = SteadyStateCircle().run(Simulator(ring_vehicle(), timestep=step)).metrics
    for key in ("understeer_gradient_deg_per_g", "steering_wheel_angle_gradient_deg_per_g",
                "sideslip_gradient_deg_per_g", "roll_gradient_deg_per_g", "max_lateral_acceleration"):
        assert ring[key] == pytest.approx(plain[key], rel=0.01)


@pytest.mark.slow
@pytest.mark.parametrize("step", [STEP, RING_STEP])
def test_iso7401_step_steer_with_the_ring_matches_the_plain_tire(step):
    """ISO 7401 step steer: the ring tire's steady-state values at 1 and 2 ms within 1 %, response
    times within 5 % of the plain MF tire's at 1 ms (the ring's contact patch plus sidewall relax
    like the plain tire's K/C)."""
    from vtr_env.scenarios import StepSteer
    plain = StepSteer().run(Simulator(ring_vehicle("plain"))).metrics
    ring = StepSteer().run(Simulator(ring_vehicle(), timestep=step)).metrics
    for key in ("yaw_rate_steady_state", "lateral_acceleration_steady_state", "yaw_rate_gain",
                "lateral_acceleration_gain"):
        assert ring[key] == pytest.approx(plain[key], rel=0.01)
    for key in ("yaw_rate_response_time", "lateral_acceleration_response_time", "yaw_rate_peak_response_time",
                "lateral_acceleration_peak_response_time"):
        assert ring[key] == pytest.approx(plain[key], rel=0.05)


# ---------------------------------------------------------------------------------------
# bad inputs: one line naming the file and key
# ---------------------------------------------------------------------------------------
def test_a_file_without_structural_asked_for_a_ring():
    path = DATA / "HMMWV_Pac02Tire.tir"
    with pytest.raises(TirError, match=rf"^{path}: a rigid-ring tire needs the \[STRUCTURAL\] section [^\n]*$"):
        MagicFormulaTire(path, dynamics="rigid-ring")
    spec = override(get_vehicle("sedan"), {"tire": {"model": "mf", "file": str(path), "dynamics": "rigid-ring"}})
    with pytest.raises(TirError, match="needs the \\[STRUCTURAL\\] section"):
        Simulator(spec)


@pytest.mark.parametrize("old, new, message", [
    ("FREQ_LONG                =    80", "FREQ_LONG = 0", r"edited.tir:\d+: expected FREQ_LONG > 0 for a rigid-ring tire, got 0"),
    ("FREQ_LAT                 =    40", "FREQ_LAT = -40", r"expected FREQ_LAT > 0 for a rigid-ring tire, got -40"),
    ("BELT_MASS                =    7", "BELT_MASS = 0", r"expected BELT_MASS > 0 for a rigid-ring tire, got 0"),
    ("BELT_IXX                 =    0.34", "BELT_IXX = -1", r"expected BELT_IXX > 0"),
    ("DAMP_LONG                =    0.04", "DAMP_LONG = 1.5", r"expected 0 <= DAMP_LONG < 1 \(a damping ratio\), got 1.5"),
    ("Q_BVX                    =    0", "Q_BVX = 0.1", r"Q_BVX = 0.1 is not supported"),
])
def test_bad_ring_parameters_are_one_line_errors(tmp_path, old, new, message):
    path = edit(tmp_path, replace={old: new})
    with pytest.raises(TirError, match=message) as e:
        MagicFormulaTire(path, dynamics="rigid-ring")
    assert "\n" not in str(e.value)


def test_a_ring_softer_than_the_files_overall_stiffness_is_an_error():
    """MagicFormula61_Parameters.tir: its belt (the MFeval defaults: 7 kg, 0.34 kg m^2, 40 and
    50 Hz) is laterally softer than its own LATERAL_STIFFNESS allows (6.9e-6 m/N of ring compliance
    at the contact against 4.25e-6 m/N overall): no residual stiffness is left."""
    path = DATA / "MagicFormula61_Parameters.tir"
    with pytest.raises(TirError, match=r"LATERAL_STIFFNESS 235337 N/m at FNOMIN is stiffer than the belt ring alone"):
        MagicFormulaTire(path, dynamics="rigid-ring")


def test_ring_spec_errors():
    with pytest.raises(ValueError, match="transient = false is for the plain tire"):
        MagicFormulaTire(BOOK, dynamics="rigid-ring", transient=False)
    with pytest.raises(ValueError, match="tire dynamics: expected one of plain, rigid-ring, got 'ring'"):
        MagicFormulaTire(BOOK, dynamics="ring")
    heavy = override(ring_vehicle(), {"front.wheel.mass": 6.0, "front.unsprung_mass": 20.0})
    with pytest.raises(ValueError, match=r"^front.wheel.mass 6 must exceed the tire belt's 7 "):
        Simulator(heavy)
    from vtr_env.vehicles.spec import SpecError
    with pytest.raises(SpecError, match="tire.dynamics"):
        override(get_vehicle("sedan"), {"tire": {"model": "mf", "file": str(BOOK), "dynamics": "flexible"}})
