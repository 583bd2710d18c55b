"""State-space building blocks against closed forms, and an LQR active suspension designed on
the linearised MuJoCo quarter car."""
import math

import numpy as np
import pytest

from controllers.statespace import (ExtendedKalmanFilter, KalmanFilter, StateSpace, is_controllable, is_observable,
                                    lqr, observer_gain, place_poles, with_integral_action)

from vehicle_variants import dot_brush

MASS = StateSpace([[0, 1], [0, -0.5]], [[0], [1 / 10.0]], [[1, 0]])        # 10 kg on a damper


def test_rank_tests():
    assert is_controllable(MASS) and is_observable(MASS)
    assert not is_observable(StateSpace(MASS.A, MASS.B, [[0, 1]]))          # position from velocity: no
    assert not is_controllable(StateSpace([[-1, 0], [0, -2]], [[1], [0]], [[1, 1]]))


def test_rank_tests_of_a_well_posed_system_the_kalman_matrix_gets_wrong():
    """Twelve decoupled first-order states with distinct poles, each driven and measured: controllable
    and observable (PBH: rank [A - lambda I, B] = n at every eigenvalue, B has no zero entry). The
    Kalman matrix's columns grow like 12^k, its numerical rank is 11."""
    from controllers.statespace import controllability_matrix, controllable_dimension
    A, B, C = np.diag(-np.arange(1.0, 13.0)), np.ones((12, 1)), np.ones((1, 12))
    assert np.linalg.matrix_rank(controllability_matrix(A, B)) < 12
    assert is_controllable(StateSpace(A, B, C)) and is_observable(StateSpace(A, B, C))
    # uncontrollable: a repeated pole driven through one input; a state the input misses
    assert controllable_dimension(np.diag([-1.0, -1.0, -2.0]), np.ones((3, 1))) == 2
    B2 = B.copy()
    B2[5] = 0.0
    assert controllable_dimension(A, B2) == 11 and not is_observable(StateSpace(A, B, B2.T))
    # a coupling below the tolerance counts as none; above it, as one
    weak = StateSpace([[-1.0, 0.0], [1e-18, -2.0]], [[1.0], [0.0]], [[1.0, 0.0]])
    assert not is_controllable(weak) and is_controllable(weak, tol=1e-20)


def test_pole_placement_warns_when_the_poles_obtained_miss_the_request():
    sys = StateSpace(np.diag(-np.arange(1.0, 13.0)), np.ones((12, 1)), np.ones((1, 12)))
    with pytest.warns(RuntimeWarning, match="place_poles: a pole came out at"):
        place_poles(sys, -10.0 * np.arange(1.0, 13.0))     # ill-conditioned: scipy's gain misses them
    with pytest.warns(RuntimeWarning, match="observer_gain"):
        observer_gain(sys, -10.0 * np.arange(1.0, 13.0))
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        place_poles(MASS, [-2.0, -3.0])                           # met: no warning


def test_lqr_cross_weight_as_any_array_like():
    """The cross weight N as a nested list or (one input) a flat list gives the same gain as the
    array; with N the continuous gain is R^-1 (B^T P + N^T)."""
    Q, R = np.eye(2), [[1.0]]
    K, P = lqr(MASS, Q, R, N=np.array([[0.1], [0.0]]))
    for N in ([[0.1], [0.0]], [0.1, 0.0]):
        np.testing.assert_allclose(lqr(MASS, Q, R, N=N)[0], K, rtol=1e-12)
    np.testing.assert_allclose(K, MASS.B.T @ P + np.array([[0.1, 0.0]]), rtol=1e-10)
    with pytest.raises(ValueError, match="N must be 2 x 1"):
        lqr(MASS, Q, R, N=[[0.1, 0.0]])


def test_pole_placement_and_observer():
    K = place_poles(MASS, [-2.0, -3.0])
    np.testing.assert_allclose(sorted(np.linalg.eigvals(MASS.A - MASS.B @ K).real), [-3.0, -2.0], atol=1e-9)
    L = observer_gain(MASS, [-8.0, -9.0])
    np.testing.assert_allclose(sorted(np.linalg.eigvals(MASS.A - L @ MASS.C).real), [-9.0, -8.0], atol=1e-9)


def test_scalar_lqr_closed_form():
    a, b, q, r = 0.7, 2.0, 3.0, 0.5
    K, P = lqr(StateSpace([[a]], [[b]], [[1]]), [[q]], [[r]])
    p = (a + math.sqrt(a * a + b * b * q / r)) * r / (b * b)
    assert P[0, 0] == pytest.approx(p, rel=1e-10) and K[0, 0] == pytest.approx(b * p / r, rel=1e-10)


def test_integral_action_rejects_a_constant_disturbance():
    d = MASS.to_discrete(0.01)
    aug = with_integral_action(d, [0])
    K, _ = lqr(aug, np.diag([100.0, 1.0, 1000.0]), [[0.01]])
    x, z, ref = np.zeros(2), 0.0, 1.0
    for _ in range(3000):                          # 30 s, with a constant 5 N disturbance
        u = -K @ np.array([x[0] - ref, x[1], z])
        x = d.A @ x + d.B @ (u + 5.0)
        z += (x[0] - ref) * d.dt
    assert x[0] == pytest.approx(ref, abs=1e-3)


def test_kalman_filter_converges_to_its_riccati_covariance():
    sys = StateSpace([[1.0, 0.01], [0.0, 1.0]], [[0.0], [0.01]], [[1.0, 0.0]], dt=0.01)
    Qw, Rv = np.diag([1e-6, 1e-4]), [[1e-2]]
    kf = KalmanFilter(sys, Qw, Rv)
    rng = np.random.default_rng(0)
    x, errors = np.zeros(2), []
    for k in range(20000):
        x = sys.A @ x + rng.multivariate_normal([0, 0], Qw)
        kf.predict([0.0])
        prior = kf.x.copy()
        if k > 2000:
            errors.append(x - prior)
        kf.update(sys.C @ x + rng.normal(0, 0.1))
    P = kf.steady_state_covariance()
    np.testing.assert_allclose(np.cov(np.array(errors).T).diagonal(), P.diagonal(), rtol=0.1)
    # on a linear model the EKF is the same filter
    ekf = ExtendedKalmanFilter(lambda s, u: sys.A @ s, lambda s: sys.C @ s, lambda s, u: sys.A, lambda s: sys.C,
                               Qw, Rv, np.zeros(2))
    kf2 = KalmanFilter(sys, Qw, Rv)
    for y in rng.normal(0, 1, 50):
        kf2.predict([0.0])
        ekf.predict(None)
        np.testing.assert_allclose(ekf.update(y), kf2.update(y), rtol=1e-12, atol=1e-14)


@pytest.fixture(scope="module")
def quarter_car_lqr():
    """LQR design on the MuJoCo quarter car linearised at speed on a flat road (vertical states
    body height, travel and their rates) and a runner over one class C road."""
    from vtr_env.road import iso8608_profile
    from vtr_env.sim import Simulator
    from vtr_env.sim.linearize import linearize
    from vtr_env.vehicles import get_vehicle, override
    spec = override(dot_brush("sedan"), {"front.kinematics.camber": [0.0], "front.kinematics.roll_center_height": None})
    flat = Simulator(spec, model="quarter", axle="front")
    flat.reset(speed=15.0)
    flat.step(2000)
    lm = linearize(flat, inputs=("susp_fl",))
    names = ["q.chassis_z", "q.fl_travel", "v.chassis_z", "v.fl_travel"]
    idx = [lm.index(n) for n in names]
    sub = StateSpace(lm.Ad[np.ix_(idx, idx)], lm.Bd[idx], np.eye(4), dt=lm.dt)
    assert is_controllable(sub)
    K, _ = lqr(sub, np.diag([1e3, 1e4, 1e4, 10.0]), [[1e-6]])
    x_eq = np.array([flat.data.qpos[1], flat.data.qpos[2], 0.0, 0.0])
    road = iso8608_profile("C", 400.0, 0.05, seed=2, start=-20.0)

    def run(control=None):
        """Body acceleration r.m.s. over 8 s with ``control(data) -> force`` every step (1 kHz, the
        gain's rate); also the true states and the controller's estimates if it keeps them."""
        sim = Simulator(spec, model="quarter", axle="front", road=road, log_capacity=12000)
        sim.reset(speed=15.0)
        for _ in range(10000):
            if control is not None:
                sim.set_controls(suspension_force=np.clip(control(sim.data), -3000.0, 3000.0))
            sim.step(1)
        a = sim.recording()["a.chassis_z"][2000:]
        return float(np.sqrt(np.mean((a - a.mean()) ** 2)))
    return sub, K, x_eq, run


def test_lqr_active_suspension_designed_on_the_linearised_quarter_car(quarter_car_lqr):
    sub, K, x_eq, run = quarter_car_lqr
    full_state = run(lambda d: -K @ (np.array([d.qpos[1], d.qpos[2], d.qvel[1], d.qvel[2]]) - x_eq))
    assert full_state < 0.8 * run()


def test_lqg_active_suspension_observes_the_states_from_travel_and_body_acceleration(quarter_car_lqr):
    """The same LQR on the states a Kalman filter estimates from the sensors an active
    suspension has: a travel sensor and a body accelerometer (with noise). The unknown road
    height enters as process noise on the body height (the tire sees body height above the road)."""
    sub, K, x_eq, run = quarter_car_lqr
    A, B, dt = sub.A, sub.B, sub.dt
    C = np.vstack([[0.0, 1.0, 0.0, 0.0], (A[2] - np.eye(4)[2]) / dt])      # travel; body acceleration
    D = np.vstack([[0.0], B[2:3] / dt])
    sensors = StateSpace(A, B, C, D, dt=dt)
    assert is_observable(sensors)
    noise = np.array([1e-4, 0.05])                          # 0.1 mm, 0.05 m/s^2
    kf = KalmanFilter(sensors, np.diag([1e-3 ** 2, 1e-10, 1e-8, 1e-8]), np.diag(noise ** 2))
    rng = np.random.default_rng(0)
    state = {"u": np.zeros(1)}
    errors = []

    def lqg(d):
        y = np.array([d.qpos[2] - x_eq[1], d.qacc[1]]) + noise * rng.standard_normal(2)
        x_hat = kf.update(y, state["u"])
        errors.append((x_hat[2], d.qvel[1]))
        state["u"] = np.clip(-K @ x_hat, -3000.0, 3000.0)
        kf.predict(state["u"])
        return state["u"]
    observed = run(lqg)
    assert observed < 0.6 * run()                           # close to full-state feedback (about 0.4)
    est, truth = np.array(errors[2000:]).T
    assert np.corrcoef(est, truth)[0, 1] > 0.95             # the observer tracks the body velocity


def test_sideslip_estimated_from_imu_and_steering_tracks_the_truth():
    """The sedan (soft roll, 9 deg/g) in a 0.2-0.6 Hz sine sweep at 40 km/h, 3 m/s^2, 100 Hz sensors
    with noise: the Kalman filter on the single-track model, with the sprung CG's sideways motion
    from roll (roll_lever_of: its height above the roll axis times the roll rate), tracks the
    sprung-CG sideslip within 0.2 of the signal (r.m.s.; measured 0.09), correlation above 0.97
    (0.996). Without the roll term the same filter misses by 0.46, correlation 0.89: at this speed
    the roll's share is half the signal."""
    from controllers import SideslipEstimator, roll_lever_of
    from vtr_env.analysis.bicycle import bicycle_from_spec
    from vtr_env.scenarios import SineSteer
    from vtr_env.sim import Simulator
    sim = Simulator(dot_brush("sedan"), log_capacity=40000)   # a tire the single-track model describes (no camber thrust)
    rec = SineSteer(speed=40 / 3.6, lateral_acceleration=3.0, f_start=0.2, f_end=0.6, sweep_time=15.0).run(sim).recording
    k = np.arange(0, len(rec), 10)                      # a 100 Hz sensor stream with noise
    truth = rec["sideslip"][k]
    sel = rec.time[k] > 3.0
    assert roll_lever_of(sim.spec) == pytest.approx(0.614, abs=0.001)   # roll centres on the ground

    def errors(lever):
        est = SideslipEstimator(bicycle_from_spec(sim.spec, sim.tire), dt=0.01, roll_lever=lever)
        rng = np.random.default_rng(1)
        beta = np.array([est(rec["yaw_rate"][i] + rng.normal(0, 0.005), rec["ay"][i] + rng.normal(0, 0.2),
                             rec["road_wheel_angle"][i], rec["vx"][i], rec["roll_rate"][i] + rng.normal(0, 0.005))
                         for i in k])
        err = np.sqrt(np.mean((beta[sel] - truth[sel]) ** 2)) / np.sqrt(np.mean(truth[sel] ** 2))
        return err, np.corrcoef(beta[sel], truth[sel])[0, 1]
    err, corr = errors(roll_lever_of(sim.spec))
    assert err < 0.2 and corr > 0.97
    err0, corr0 = errors(0.0)                           # the planar sideslip alone
    assert err0 > 0.4 and corr0 < 0.9
    with pytest.raises(ValueError, match="roll_lever nan m: must be within -5 .. 5 m"):
        SideslipEstimator(bicycle_from_spec(sim.spec, sim.tire), dt=0.01, roll_lever=math.nan)
