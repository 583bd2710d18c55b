"""Simulator behaviour: determinism, native vs Python path, user tire models, divergence, bad input."""
import math

import mujoco
import numpy as np
import pytest

from vtr_env.scenarios import StepSteer
from vtr_env.sim import SimulationError, Simulator
from vtr_env.vehicles import get_vehicle, override
from vtr_env.tire import TireModel
from vtr_env.tire import base as tb

from vehicle_variants import dot_brush


def _drive(sim, n=1500):
    sim.reset(speed=20.0)
    sim.set_controls(steering_wheel=0.3, throttle=0.2)
    sim.step(n)
    return sim.recording()


def test_same_inputs_give_bit_identical_trajectories():
    a = _drive(Simulator("sedan"))
    b = _drive(Simulator("sedan"))
    for k in a.channels:
        assert np.array_equal(a[k], b[k]), k


def test_native_and_python_paths_agree():
    a = _drive(Simulator("sedan", native=True))
    b = _drive(Simulator("sedan", native=False))
    for k in ("yaw_rate", "vy", "Fy_fl", "Fz_rr", "travel_fl", "spin_rl"):
        np.testing.assert_allclose(a[k], b[k], rtol=1e-9, atol=1e-9)


def test_several_native_simulators_in_one_process_are_independent():
    alone = _drive(Simulator("sedan"))
    s1, s2 = Simulator("sedan"), Simulator("van")
    s1.reset(speed=20.0)
    s2.reset(speed=10.0)
    s1.set_controls(steering_wheel=0.3, throttle=0.2)
    s2.set_controls(steering_wheel=-0.5)
    for _ in range(15):       # interleaved stepping
        s1.step(100)
        s2.step(100)
    np.testing.assert_array_equal(s1.recording()["yaw_rate"], alone["yaw_rate"])
    assert s2.recording()["yaw_rate"][-1] < 0


class PythonLinearTire(TireModel):
    """A user model in plain Python: linear stiffness with the same relaxation as the brush tire."""

    n_state = 2

    def __init__(self, spec_tire):
        self.t = spec_tire
        self.unloaded_radius = spec_tire.unloaded_radius
        self.vertical_stiffness = spec_tire.vertical_stiffness
        self.vertical_damping = spec_tire.vertical_damping
        self.calls = 0

    def compute(self, tin, state, dt, out):
        self.calls += 1
        t = self.t
        fz = tin[:, tb.FZ]
        scale = fz / t.nominal_load
        if dt > 0:
            state[:, 0] = (state[:, 0] - dt * tin[:, tb.VSX]) / (1 + dt * np.abs(tin[:, tb.VX]) / t.relaxation_length_x)
            state[:, 1] = (state[:, 1] + dt * tin[:, tb.VSY]) / (1 + dt * np.abs(tin[:, tb.VX]) / t.relaxation_length_y)
        out[:, tb.FX] = t.longitudinal_stiffness * scale * state[:, 0] / t.relaxation_length_x
        out[:, tb.FY] = -t.cornering_stiffness * scale * state[:, 1] / t.relaxation_length_y
        out[:, tb.MZ] = -t.pneumatic_trail * out[:, tb.FY]
        out[:, tb.MX] = 0.0
        out[:, tb.MY] = -t.rolling_resistance * fz * tin[:, tb.R_LOADED] * np.tanh(tin[:, tb.OMEGA] * tin[:, tb.R_EFF] / 0.05)


def test_pure_python_tire_model_plugs_in():
    spec = dot_brush("sedan")                  # the user model is built from a brush tire's parameters
    tire = PythonLinearTire(spec.tire)
    sim = Simulator(spec, tire=tire)
    assert not sim.native
    with pytest.raises(ValueError, match="native=True needs a built-in"):
        Simulator(spec, tire=PythonLinearTire(spec.tire), native=True)
    res = StepSteer(speed=20.0, lateral_acceleration=0.5, hold_time=3.0).run(sim)
    assert res.error is None and tire.calls >= len(res.recording)
    ref = StepSteer(speed=20.0, lateral_acceleration=0.5, hold_time=3.0).run(Simulator(spec)).metrics
    # the brush model is linear at small slip: the same yaw gain within 2 %
    assert res.metrics["yaw_rate_gain"] == pytest.approx(ref["yaw_rate_gain"], rel=0.02)


def test_aligning_moment_and_lateral_force_signs_iso():
    """A wheel sliding to the left (alpha > 0) gets Fy < 0 and an aligning Mz > 0 (ISO-W)."""
    sim = Simulator("sedan")
    sim.reset(speed=20.0)
    sim.data.qvel[1] = 0.5          # chassis moving left
    sim.step(200)
    s = sim.state()
    for c in sim.corners:
        assert s[f"slip_angle_{c}"] > 0 and s[f"Fy_{c}"] < 0 and s[f"Mz_{c}"] > 0
    sim.reset(speed=10.0)
    sim.set_controls(drive_torque=[0, 0, 300.0, 300.0])
    sim.step(300)
    s = sim.state()
    assert s["slip_ratio_rl"] > 0 and s["Fx_rl"] > 0 and s["ax"] > 0


def test_divergence_ends_with_an_error_and_keeps_the_log():
    spec = dot_brush("sedan", {"tire.vertical_stiffness": 30000.0,    # a far too soft tire
                               "front.stops.bump_stiffness": 0.0, "rear.stops.bump_stiffness": 0.0})
    sim = Simulator(spec)
    sim.data.qpos[2] += 1.5                                                        # dropped from 1.5 m
    with pytest.raises(SimulationError, match=r"t = .* wheel passed through the road .* at wheel") as e:
        sim.step(3000)
    assert 0.5 < e.value.time < 0.7   # when it first happened (fall time ~0.55 s), not when the call returned
    assert len(sim.recording()) == 3000
    res = StepSteer(hold_time=2.0).run(Simulator(override(spec, {"tire.vertical_stiffness": 1.0e4})))
    assert "passed through the road" in res.error and res.metrics == {} and len(res.recording) > 0
    sim = Simulator("sedan")
    sim.step(10)
    sim.data.qvel[8] = math.nan
    with pytest.raises(SimulationError, match="NaN|instability") as e:
        sim.step(10)
    rec = sim.recording()      # ends at the last finite state: MuJoCo does not reset it to the start
    assert len(rec) == 10 and np.isfinite(rec["vx"]).all() and rec.time[-1] == pytest.approx(0.009)
    assert e.value.time == pytest.approx(0.01)


def test_bad_controls_are_rejected():
    sim = Simulator("sedan")
    with pytest.raises(ValueError, match="steering_wheel must be finite"):
        sim.set_controls(steering_wheel=math.nan)
    with pytest.raises(ValueError, match="brake_torque must be non-negative"):
        sim.set_controls(brake_torque=[-1, 0, 0, 0])
    with pytest.raises(ValueError, match="drive_torque needs 4 values"):
        sim.set_controls(drive_torque=[1, 2])
    with pytest.raises(ValueError, match="one of steering_wheel"):
        sim.set_controls(steering_wheel=0.1, rack=0.01)
    sim.set_controls(steering_wheel=100.0)   # clipped to the rack travel
    assert sim.data.ctrl[sim.model.actuator("steer").id] == pytest.approx(sim.spec.steering.max_road_wheel_angle / sim.spec.steering.rack_gain)


def test_brake_pedal_applies_bias_and_log_records_it():
    sim = Simulator("sedan")
    sim.set_controls(brake=0.5)
    spec = sim.spec
    sim.step(10)
    s = sim.state()
    assert s["brake_torque_fl"] == pytest.approx(0.5 * spec.brakes.max_total_torque * spec.brakes.front_bias / 2)
    assert s["brake_torque_fl"] + s["brake_torque_fr"] == pytest.approx(
        spec.brakes.front_bias / (1 - spec.brakes.front_bias) * (s["brake_torque_rl"] + s["brake_torque_rr"]))


def test_log_grows_past_its_capacity_and_time_base_is_simulation_time():
    sim = Simulator("sedan", log_capacity=100)
    sim.step(250)
    sim.step(250)
    rec = sim.recording()
    assert len(rec) == 500
    np.testing.assert_allclose(np.diff(rec.time), 1e-3, rtol=1e-9)
    assert rec.units["Fz_fl"] == "N" and rec.units["yaw_rate"] == "rad/s"


def test_engine_shifts_up_under_throttle():
    """At 70 % throttle: at full throttle from 3 m/s the sedan's rear tires (Magic Formula, mu 1.0)
    spin, and the shift schedule, which reads the engine speed, then hunts between 1st and 2nd
    for the first 1.4 s (the model has no clutch slip and no wheel-speed-based shift logic)."""
    sim = Simulator("sedan")
    sim.reset(speed=3.0)
    sim.set_controls(throttle=0.7)
    sim.step(12000)
    rec = sim.recording()
    gears = rec["gear"]
    assert gears[0] == 1 and gears[-1] >= 3
    assert np.all(np.diff(gears) >= 0)          # only upshifts while accelerating
    assert rec["vx"][-1] > 25.0



@pytest.mark.parametrize("vehicle", ["sedan", "hmmwv", "chrono_sedan"])
def test_engine_speed_of_a_run_is_the_one_the_driveline_used(vehicle):
    """The ``engine_speed`` channel (the NVH and noise scenarios' engine speed) is the speed the
    kernel read the torque curve at: in every gear of a 70 % throttle run the wheels' drive
    torques sum to throttle x curve(engine speed) x gear x final drive x efficiency (rear, all-wheel
    and front drive), and without a
    torque converter the engine speed is the driven wheels' spin through the gear and final drive."""
    sim = Simulator(vehicle)
    spec = sim.spec
    sim.reset(speed=3.0)
    sim.set_controls(throttle=0.7)
    sim.step(8000)
    rec = sim.recording()
    e = spec.driveline.engine
    curve = np.array(e.torque_curve)
    gear = np.round(rec["gear"]).astype(int)
    ratio = np.array(e.gear_ratios)[gear - 1] * e.final_drive
    expected = 0.7 * np.interp(rec["engine_speed"], curve[:, 0], curve[:, 1]) * ratio * spec.driveline.efficiency
    total = sum(rec[f"drive_torque_{c}"] for c in sim.corners)
    steady = np.r_[False, gear[1:] == gear[:-1]]          # the step after a shift reads the new gear
    assert len(set(gear)) >= 2
    np.testing.assert_allclose(total[steady], expected[steady], rtol=1e-9, atol=1e-6)
    front = spec.driveline.front_share()
    share = np.array([front if c[0] == "f" else 1 - front for c in sim.corners])
    np.testing.assert_allclose(rec["engine_speed"], np.abs(rec.wheel("spin") @ share / share.sum()) * ratio, rtol=1e-9)

def test_rollout_runs_the_native_kernel_in_threads():
    """mujoco.rollout calls mjcb_control; the tire kernel then runs natively for registered data."""
    from mujoco import rollout
    sim = Simulator("sedan")
    sim.reset(speed=15.0)
    state = np.zeros(mujoco.mj_stateSize(sim.model, mujoco.mjtState.mjSTATE_FULLPHYSICS))
    mujoco.mj_getState(sim.model, sim.data, state, mujoco.mjtState.mjSTATE_FULLPHYSICS)
    states, _ = rollout.rollout(sim.model, sim.data, state[None, :], nstep=500)
    # had the tires not acted, the car would have fallen 0.5 g t^2 ~ 1.2 m in 0.5 s
    z_index = 1 + 2  # time, then qpos x, y, z
    assert abs(states[0, -1, z_index] - sim.spec.chassis.cg_height) < 0.02


def test_readme_tire_example_runs():
    import re
    from pathlib import Path
    readme = (Path(__file__).resolve().parents[1] / "README.md").read_text()
    block = re.search(r"```python\n(import numpy as np\nfrom vtr_env.tire import TireModel.*?)```", readme, re.S).group(1)
    namespace = {"Simulator": Simulator}
    exec(block, namespace)
    sim = namespace["sim"]
    sim.reset(speed=15.0)
    sim.set_controls(steering_wheel=0.2)
    sim.step(2000)
    s = sim.state()
    assert s["yaw_rate"] > 0 and abs(sum(s[f"Fz_{c}"] for c in sim.corners) / (sim.spec.total_mass * 9.80665) - 1) < 0.05


def test_threaded_rollout_matches_sequential_runs():
    from mujoco import rollout
    sim = Simulator("sedan")
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    speeds, nstep = [10.0, 14.0, 18.0, 22.0], 400
    states, finals = [], []
    for v in speeds:
        sim.reset(speed=v)
        x = np.zeros(mujoco.mj_stateSize(sim.model, spec))
        mujoco.mj_getState(sim.model, sim.data, x, spec)
        states.append(x)
        sim.set_controls(rack=0.004)
        sim.step(nstep)
        x = np.zeros_like(states[-1])
        mujoco.mj_getState(sim.model, sim.data, x, spec)
        finals.append(x)
    control = np.zeros((len(speeds), nstep, sim.model.nu))
    control[:, :, sim.model.actuator("steer").id] = 0.004
    out, _ = rollout.rollout(sim.model, sim.thread_datas(2), np.array(states), control, nstep=nstep)
    np.testing.assert_allclose(out[:, -1, :], np.array(finals), rtol=1e-9, atol=1e-9)


def test_magic_formula_tire_in_the_simulator():
    """The HMMWV ships with its PAC2002 file: equilibrium holds, native = Python path."""
    spec = get_vehicle("hmmwv")
    assert spec.tire.model == "mf"
    a = Simulator(spec)
    b = Simulator(spec, native=False)
    for sim in (a, b):
        sim.reset(speed=15.0)
        sim.set_controls(steering_wheel=0.5)
        sim.step(1500)
    ra, rb = a.recording(), b.recording()
    np.testing.assert_allclose(ra["yaw_rate"], rb["yaw_rate"], rtol=1e-9, atol=1e-9)
    assert ra["yaw_rate"][-1] > 0.05
    rest = Simulator(spec)
    rest.step(3000)
    s = rest.state()
    assert sum(s[f"Fz_{c}"] for c in rest.corners) == pytest.approx(spec.total_mass * 9.80665, rel=0.005)


def test_reset_after_a_run_is_a_fresh_start():
    """Nothing of a run reaches the next after reset() (the contact stage reads the last step's
    contact frame and shear forces): the same bits as a new simulator's first run."""
    def run(sim):
        sim.reset(speed=20.0)
        sim.set_controls(steering_wheel=0.0, throttle=0.0, brake=0.0)
        start = np.concatenate((sim.data.qpos, sim.wout.ravel()))      # the state and the wheel loads
        sim.set_controls(steering_wheel=0.5, brake=0.2)
        sim.step(300)
        return start, sim.data.qpos.copy()
    from vtr_env.scenarios import Bump
    spec, road = override(get_vehicle("sedan"), Bump().spec_changes()), Bump().make_road()   # enveloping contact
    assert spec.tire.model == "mf"
    used = Simulator(spec, road=road)
    run(used)
    for a, b in zip(run(used), run(Simulator(spec, road=road)), strict=True):
        assert np.array_equal(a, b)
