"""The torque converter (vtr_env.sim.kernel._torque_converter, the SUV's AW-4): its law against the
spec's numbers, the stall test in the simulator against the closed form, and bad inputs."""
import numpy as np
import pytest

from vtr_env.sim import Simulator
from vtr_env.sim import kernel as K
from vtr_env.vehicles import SpecError, get_vehicle, override


def converter(spec):
    sim = Simulator(spec)
    return sim, sim.spec.driveline.engine.torque_converter


def test_stall_test_holds_the_engine_at_the_stall_speed_and_multiplies_its_torque():
    """Full throttle against the brakes (the workshop stall test): the engine settles where its
    torque equals the pump's, (w / K)^2 with K from the stall speed, so at the stall speed (within
    0.1 %), and the wheels get the stall torque ratio x the engine's torque there x first gear x
    final drive x efficiency (within 0.1 %)."""
    spec = get_vehicle("suv")
    sim, tc = converter(spec)
    sim.reset(speed=0.0)
    sim.set_controls(throttle=1.0, brake=1.0)
    sim.step(4000)
    rec = sim.recording()
    assert abs(rec["vx"][-1]) < 0.01
    we = rec["engine_speed"][-1]
    assert we == pytest.approx(tc.stall_speed, rel=1e-3)
    e = spec.driveline.engine
    curve = np.array(e.torque_curve)
    t_stall = np.interp(tc.stall_speed, curve[:, 0], curve[:, 1])
    wheels = sum(rec[f"drive_torque_{c}"][-1] for c in sim.corners)
    expected = tc.stall_torque_ratio * t_stall * e.gear_ratios[0] * e.final_drive * spec.driveline.efficiency
    assert wheels == pytest.approx(expected, rel=1e-3)


def test_converter_law_takes_no_energy_in_and_is_continuous():
    """Turbine power never exceeds pump power (efficiency TR x SR <= 1: at most SR_c in the
    converter range, SR in the coupling), the torque ratio falls from its stall value to 1 at the
    coupling point and the pump torque to 0 at equal speeds, continuously; the turbine
    overrunning drives the engine (negative pump torque); a reverse throttle reverses the output."""
    sim, tc = converter(get_vehicle("suv"))
    vf, src, nsrc = sim.vf, sim.src, int(sim.vi[K.VI_NSRC])
    we = 300.0
    k = tc.capacity_factor(sim.spec.driveline.engine.torque_curve)

    def turbine(sr, throttle=0.5):
        vstate = np.zeros(K.N_VS)
        vstate[K.VS_ENGINE] = we
        return K._torque_converter(vf, src, nsrc, throttle, sr * we, 0.0, False, vstate)
    t_pump0 = (we / k) ** 2
    assert turbine(0.0) == pytest.approx(tc.stall_torque_ratio * t_pump0)
    src_ = tc.coupling_speed_ratio
    for sr in np.linspace(0.0, 0.999, 400):
        t = turbine(sr)
        assert 0 <= t * sr * we <= t_pump0 * we * max(src_, sr) + 1e-9      # turbine power <= pump power
    assert turbine(src_ - 1e-9) == pytest.approx(turbine(src_ + 1e-9), rel=1e-6) == pytest.approx(t_pump0)
    assert turbine(1.0) == pytest.approx(0.0, abs=1e-9)
    assert turbine(1.05) < 0 and turbine(1.05) == pytest.approx(-0.5 * t_pump0)
    assert turbine(0.3, throttle=-0.5) == pytest.approx(-turbine(0.3, throttle=0.5))


def test_launch_with_the_converter_is_quicker_and_the_engine_runs_ahead_of_the_gearbox():
    """From standstill at full throttle the engine runs up towards its stall speed at once (the
    gearbox input still at rest) and ahead of the gearbox throughout (the converter's slip); the
    same SUV without its converter (the engine tied to the wheels) reaches 100 km/h later."""
    times = {}
    for tc in (True, False):
        spec = get_vehicle("suv") if tc else override(get_vehicle("suv"), {"driveline.engine.torque_converter": None})
        sim = Simulator(spec)
        sim.reset(speed=0.0)
        sim.set_controls(throttle=1.0)
        sim.step(16000)
        rec = sim.recording()
        assert rec["vx"].max() >= 100 / 3.6
        times[tc] = rec.time[np.argmax(rec["vx"] >= 100 / 3.6)]
        if tc:
            e = spec.driveline.engine
            gear = np.round(rec["gear"]).astype(int)
            turbine = np.abs(rec.wheel("spin").mean(axis=1)) * np.array(e.gear_ratios)[gear - 1] * e.final_drive
            assert rec["engine_speed"][rec.time < 1.0].max() > 0.9 * e.torque_converter.stall_speed
            assert np.all(rec["engine_speed"][100:] > turbine[100:])
    assert times[True] < times[False] - 1.0


@pytest.mark.parametrize("update, message", [
    ({"driveline.engine.torque_converter.stall_speed": 900.0}, r"stall_speed 900 rad/s must lie where the torque_curve"),
    ({"driveline.engine.torque_converter.idle_speed": 250.0}, r"idle_speed 250 rad/s must be below its stall_speed"),
    ({"driveline.engine.torque_converter.stall_torque_ratio": 0.5}, r"stall_torque_ratio"),
    ({"driveline.engine.torque_converter.engine_inertia": 0.0}, r"engine_inertia"),
])
def test_bad_converter_values_are_one_line_errors(update, message):
    with pytest.raises(SpecError, match=message) as e:
        override(get_vehicle("suv"), update)
    assert "\n" not in str(e.value)
