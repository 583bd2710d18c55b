"""State estimation from the sensors an ordinary car has."""
from __future__ import annotations

import numpy as np

from .statespace import KalmanFilter, StateSpace


class SideslipEstimator:
    """Vehicle sideslip angle from yaw rate, lateral acceleration and roll rate (IMU) and the
    road-wheel angle, with a Kalman filter on the linear single-track model at the measured speed.

    States (beta, r); input delta; measurements yaw rate r and lateral acceleration
    ay = V (beta_dot + r). ``bicycle`` is a vtr_env.analysis.bicycle.Bicycle of the vehicle
    (its A, B are rebuilt at each speed); noise levels are the sensors' standard deviations.
    The single-track model's sideslip is that of the vehicle's planar motion; a reference point
    ``roll_lever`` [m] above the roll axis (vtr's sideslip channel is at the sprung-mass CG:
    ``roll_lever_of``) also moves sideways as the body rolls, v_y = -roll_lever p, so the estimate
    returned is beta - roll_lever p / V (p the roll rate). On the soft-rolling sedan (9 deg/g) at
    40 km/h this is half the sideslip signal (tests/test_statespace.py).
    """

    def __init__(self, bicycle, dt: float, yaw_rate_noise: float = 0.005, ay_noise: float = 0.2,
                 process_noise: float = 1e-3, roll_lever: float = 0.0):
        if not (np.isfinite(roll_lever) and abs(roll_lever) <= 5.0):
            raise ValueError(f"roll_lever {roll_lever} m: must be within -5 .. 5 m (the reference point's "
                             f"height above the roll axis)")
        self.bike, self.dt, self.roll_lever = bicycle, dt, float(roll_lever)
        self.Rv = np.diag([yaw_rate_noise ** 2, ay_noise ** 2])
        self.Qw = np.eye(2) * process_noise ** 2
        self.kf = None

    def _model(self, speed):
        A, B = self.bike.state_space(speed)
        # ay = V (beta_dot + r) = V (A[0] x + B[0] delta) + V r
        C = np.vstack([[0.0, 1.0], speed * (A[0] + np.array([0.0, 1.0]))])
        D = np.vstack([[0.0], speed * B[0:1]])
        return StateSpace(A, B, C, D).to_discrete(self.dt)

    def __call__(self, yaw_rate: float, lateral_acceleration: float, road_wheel_angle: float, speed: float,
                 roll_rate: float = 0.0) -> float:
        speed = max(speed, 3.0)
        sys = self._model(speed)
        if self.kf is None:
            self.kf = KalmanFilter(sys, self.Qw, self.Rv)
        self.kf.sys = sys
        self.kf.predict([road_wheel_angle])
        self.kf.update([yaw_rate, lateral_acceleration], [road_wheel_angle])
        return float(self.kf.x[0]) - self.roll_lever * roll_rate / speed


def roll_lever_of(spec) -> float:
    """Height of a spec's sprung-mass CG above its kinematic roll axis [m]
    (vtr_env.sim.linearize.roll_axis_height), the ``roll_lever`` of SideslipEstimator."""
    from vtr_env.sim.linearize import roll_axis_height
    return spec.chassis.cg_height - roll_axis_height(spec)


G = 9.80665


def brush_force(slip, stiffness, mu):
    """Normalised longitudinal force Fx/Fz of the brush model with a parabolic pressure
    distribution (Pacejka, Tire and Vehicle Dynamics, 3rd ed., §3.2.2, eqs. 3.13–3.16), and its
    derivatives with respect to ``stiffness`` and ``mu``.

    ``slip`` is the theoretical slip sigma_x = kappa / (1 + kappa); ``stiffness`` the normalised
    slip stiffness C_kappa / Fz [-]; with u = stiffness |sigma_x| / (3 mu),
    Fx/Fz = sign(sigma_x) mu (3u - 3u^2 + u^3) below full sliding (u < 1), sign(sigma_x) mu beyond.
    Returns (g, dg/dstiffness, dg/dmu); dg/dmu = f(u) - u f'(u) runs from 0 (small slip: only the
    stiffness is seen) to 1 (full sliding: the force is mu Fz), which makes it the excitation
    measure of the estimator below.
    """
    s = np.asarray(slip, dtype=float)
    sign, a = np.sign(s), np.abs(s)
    u = stiffness * a / (3.0 * mu)
    sliding = u >= 1.0
    uc = np.minimum(u, 1.0)
    f = 3.0 * uc - 3.0 * uc ** 2 + uc ** 3
    fp = 3.0 * (1.0 - uc) ** 2
    g = sign * mu * f
    dg_dc = np.where(sliding, 0.0, sign * fp * a / 3.0)
    dg_dmu = sign * (f - uc * fp)
    return g, dg_dc, dg_dmu


class FrictionEstimator:
    """Tire–road friction coefficient mu from the sensors an ordinary car has: IMU longitudinal
    and lateral acceleration and yaw rate, the four wheel speeds, the road-wheel angle and the
    drive and brake torques (a brake ECU knows the torque it commands from its pressures; the
    driveline torque is the engine map times the gear ratio). Wheel order fl, fr, rl, rr.

    Each call (every ``dt``):

    1. Longitudinal tire force per wheel from its rotational dynamics,
       Fx = (T_drive - T_brake sign(omega) - I omega_dot) / R_loaded - f_r Fz, with omega_dot the
       derivative of the first-order low-pass filtered wheel speed (time constant ``tau``) and the
       torques through the same filter, so that both terms have the same lag (f_r: rolling
       resistance coefficient).
    2. Normal load: the static loads plus steady longitudinal and lateral load transfer from the
       filtered IMU accelerations, dFz_front = -m ax h / L, dFz_left = -m ay h / t per axle in
       proportion to its static load (roll-stiffness distribution and aerodynamic lift ignored);
       the tire deflection Fz / k_z gives R_loaded = R0 - Fz/k_z (the force arm) and the
       effective rolling radius R_e = R0 - Fz/(3 k_z).
    3. Vehicle speed reference: the IMU ax integrated, corrected by the wheel speeds (each
       projected to the CG with the yaw rate and road-wheel angle): while braking no wheel turns
       faster than the car rolls, so the reference is at least the fastest wheel's speed; while
       driving it is pulled to the slowest wheel (time constant ``v_tau``) and kept below it; with
       no torque for ``v_hold`` s (the wheels have spun up again) it is pulled to their mean.
       The slip kappa = (omega R_e - v_wheel) / v_wheel follows (from the filtered omega).
    4. The brush relation (``brush_force``) between Fx/Fz and sigma_x = kappa/(1 + kappa), with
       parameters theta = (normalised slip stiffness C_kappa/Fz, mu), is fitted to the four
       wheels' samples by recursive nonlinear least squares (Gauss–Newton / extended-Kalman
       form with a random-walk parameter model, process noise ``q`` per second, measurement
       standard deviation ``noise`` per filter time constant; the stiffness is kept within
       ``stiffness_range``, as it is unobservable in full sliding), as in the recursive slip-slope estimator of Gustafsson,
       "Slip-based tire-road friction estimation", Automatica 33(6), 1997, but on the whole
       force–slip curve so that mu itself, not only the slope, is estimated.

    mu is observable only when the tires use a good part of the friction: the information on
    mu per sample is (dg/dmu)^2, about 9 u^4 at small utilisation u. ``excitation`` is the
    low-pass filtered mean of |dg/dmu| (0 free rolling, 1 full sliding); ``valid`` is True
    while the standard deviation of the mu estimate is below ``valid_std`` (the covariance
    grows back by ``q`` when nothing excites the tires) once the excitation has been above
    0.3 for ``settle`` s (the first ABS cycles do not yet settle the fit). ``mu`` is also held above the friction
    the car demonstrably uses, |(ax, ay)| / g (filtered).

    Limitations: the brush curve's shape is assumed: on a tire whose force peaks at a larger
    slip than the brush curve saturates (the sedan's Magic Formula tire under a 12 % slip ABS:
    0.81 for a true 1.20) the estimate stays near the friction in use and ``valid`` does not
    flag it; the peak coefficient of the *longitudinal* force is estimated; combined
    lateral slip reduces the longitudinal force the model expects (only the |a|/g bound uses
    cornering); one mu for all four wheels (split-mu gives a mix); the ax used must be the
    kinematic acceleration (an IMU's specific force minus gravity, i.e. corrected for pitch
    and road grade); the speed reference drifts with the integrated ax over long hard braking.
    """

    def __init__(self, mass: float, cg_height: float, wheelbase: float, cg_to_front_axle: float,
                 track: float | tuple[float, float], unloaded_radius: float, tire_vertical_stiffness: float,
                 wheel_inertia: float | tuple[float, float] = 1.0, rolling_resistance: float = 0.0,
                 dt: float = 0.001, tau: float = 0.02, v_tau: float = 0.1, v_hold: float = 0.3,
                 stiffness: float = 20.0, stiffness_range: tuple[float, float] = (8.0, 50.0), mu: float = 0.8,
                 noise: float = 0.1, q: tuple[float, float] = (0.1, 1.25e-3), valid_std: float = 0.05,
                 settle: float = 0.3, min_speed: float = 3.0):
        self.m, self.h, self.L, self.a = mass, cg_height, wheelbase, cg_to_front_axle
        tf, tr = (track, track) if np.isscalar(track) else track
        self.x = np.array([self.a, self.a, self.a - self.L, self.a - self.L])        # wheel positions from CG
        self.y = np.array([tf / 2, -tf / 2, tr / 2, -tr / 2])
        self.track = np.array([tf, tf, tr, tr])
        self.R0, self.kz, self.fr = float(unloaded_radius), float(tire_vertical_stiffness), float(rolling_resistance)
        iw = (wheel_inertia, wheel_inertia) if np.isscalar(wheel_inertia) else wheel_inertia
        self.I = np.array([iw[0], iw[0], iw[1], iw[1]], dtype=float)
        b = self.L - self.a
        self.share = np.array([b, b, self.a, self.a]) / self.L                       # static axle share
        self.fz_static = mass * G * self.share / 2
        self.v_hold, self.settle = v_hold, settle
        self.dt, self.tau, self.v_tau, self.noise, self.valid_std = dt, tau, v_tau, noise, valid_std
        self.min_speed = min_speed
        self.Q = np.diag(q) * dt
        self.R = noise ** 2 * max(1.0, tau / dt)              # samples within tau count as one
        self.theta0 = np.array([stiffness, mu], dtype=float)
        self.lo, self.hi = np.array([stiffness_range[0], 0.05]), np.array([stiffness_range[1], 2.0])
        self.P0 = np.diag([5.0 ** 2, 0.5 ** 2])
        self.reset()

    @classmethod
    def from_spec(cls, spec, dt: float = 0.001, **kwargs) -> "FrictionEstimator":
        """From a vtr_env VehicleSpec: total mass, CG height of the whole car (unsprung masses at
        the wheel centres), tire radius, vertical stiffness and rolling resistance, wheel spin
        inertias."""
        m_s, m_u = spec.chassis.sprung_mass, 2 * (spec.front.unsprung_mass + spec.rear.unsprung_mass)
        from vtr_env.tire import tire_geometry
        r0, _, kz = tire_geometry(spec.tire)
        h = (m_s * spec.chassis.cg_height + m_u * r0) / (m_s + m_u)
        return cls(mass=m_s + m_u, cg_height=h, wheelbase=spec.wheelbase, cg_to_front_axle=spec.chassis.cg_to_front_axle,
                   track=(spec.track_front, spec.track_rear), unloaded_radius=r0, tire_vertical_stiffness=kz,
                   wheel_inertia=(spec.front.wheel.spin_inertia, spec.rear.wheel.spin_inertia),
                   rolling_resistance=getattr(spec.tire, "rolling_resistance", 0.0), dt=dt, **kwargs)

    def reset(self):
        self.theta = self.theta0.copy()
        self.P = self.P0.copy()
        self.v = None
        self.excitation, self.valid, self._excited = 0.0, False, 0.0
        self.fx = self.fz = self.slip = np.zeros(4)

    @property
    def mu(self) -> float:
        """The friction coefficient estimate (not below the friction in use, |a|/g)."""
        return float(max(self.theta[1], self._a_used)) if self.v is not None else float(self.theta[1])

    @property
    def mu_std(self) -> float:
        return float(np.sqrt(self.P[1, 1]))

    def _wheel_speed(self, v, yaw_rate, delta):
        """Longitudinal speed of each wheel centre in its own heading for CG speed v."""
        steer = np.array([delta, delta, 0.0, 0.0])
        return (v - yaw_rate * self.y) * np.cos(steer) + yaw_rate * self.x * np.sin(steer)

    def __call__(self, ax: float, ay: float, yaw_rate: float, wheel_speed, road_wheel_angle: float,
                 drive_torque, brake_torque) -> float:
        """One sample (SI units, ISO 8855; wheel speeds in rad/s, torques in N m per wheel,
        brake torques as magnitudes). Returns ``mu``."""
        omega = np.asarray(wheel_speed, dtype=float)
        t_brake = np.asarray(brake_torque, dtype=float)
        t_drive = np.asarray(drive_torque, dtype=float)
        t_net = t_drive - t_brake * np.sign(omega)
        braking = bool(np.any(t_brake > 20.0))
        driving = not braking and bool(np.any(np.abs(t_drive) > 20.0))
        k = 1.0 - np.exp(-self.dt / self.tau)
        if self.v is None:                                   # first sample: start the filters
            self._w, self._t, self._ax, self._ay = omega.copy(), t_net.copy(), ax, ay
            self._a_used, self._since_torque = 0.0, 0.0
            self._loads()
            self.v = float(np.mean(self._v_from_wheels(omega, yaw_rate, road_wheel_angle)))
            return self.mu
        # 1.-2. filtered signals, normal loads, radii, wheel forces
        w_old = self._w
        self._w = self._w + k * (omega - self._w)
        self._t = self._t + k * (t_net - self._t)
        self._ax += k * (ax - self._ax)
        self._ay += k * (ay - self._ay)
        self._a_used += k * (np.hypot(self._ax, self._ay) / G - self._a_used)
        self._loads()
        omega_dot = (self._w - w_old) / self.dt
        self.fx = (self._t - self.I * omega_dot) / self.Rl - self.fr * self.fz * np.tanh(self._w)
        # 3. speed reference and slip
        v = self.v + ax * self.dt
        v_w = self._v_from_wheels(self._w, yaw_rate, road_wheel_angle)
        self._since_torque = 0.0 if (braking or driving) else self._since_torque + self.dt
        pull = self.dt / self.v_tau
        if braking or self._since_torque < self.v_hold:     # braked wheels (or spinning up after)
            v = max(v, float(v_w.max()))
        elif driving:                                       # the slowest wheel slips least
            v = min(v + pull * (float(v_w.min()) - v), float(v_w.min()))
        else:                                               # free rolling: all wheels say the speed
            v += pull * (float(v_w.mean()) - v)
        self.v = v
        vx = self._wheel_speed(v, yaw_rate, road_wheel_angle)
        self.slip = (self._w * self.Re - vx) / np.maximum(np.abs(vx), 0.1)
        # 4. recursive fit of the brush curve: random-walk parameters, covariance bounded by P0
        self.P = self.P + self.Q
        scale = np.sqrt(np.minimum(1.0, np.diag(self.P0) / np.diag(self.P)))
        self.P *= np.outer(scale, scale)                     # (a congruence: P stays positive definite)
        if v < self.min_speed:
            self.excitation += k * (0.0 - self.excitation)
            self.valid = False
            return self.mu
        sigma = self.slip / np.maximum(1.0 + self.slip, 0.05)
        n = self.fx / self.fz
        sens = 0.0
        for i in range(4):
            g, dc, dmu = brush_force(sigma[i], self.theta[0], self.theta[1])
            H = np.array([float(dc), float(dmu)])
            PH = self.P @ H
            K = PH / (H @ PH + self.R)
            self.theta = np.clip(self.theta + K * (n[i] - float(g)), self.lo, self.hi)
            self.P = self.P - np.outer(K, PH)
            sens += abs(float(dmu)) / 4
        self.excitation += k * (sens - self.excitation)
        confident = self.mu_std < self.valid_std
        self._excited = (self._excited + self.dt * (self.excitation > 0.3)) if confident else 0.0
        self.valid = confident and self._excited >= self.settle
        return self.mu

    def _loads(self):
        """Normal loads from the filtered accelerations, and the radii they give."""
        dfz_long = -self.m * self._ax * self.h / self.L / 2 * np.array([1.0, 1.0, -1.0, -1.0])
        dfz_lat = -self.m * self._ay * self.h / self.track * self.share * np.sign(self.y)
        self.fz = np.maximum(self.fz_static + dfz_long + dfz_lat, 0.05 * self.fz_static)
        deflection = self.fz / self.kz
        self.Rl = self.R0 - deflection                       # force arm: the contact is R_loaded below the hub
        self.Re = self.R0 - deflection / 3                   # effective rolling radius (brush contact)

    def _v_from_wheels(self, omega, yaw_rate, delta):
        """CG speed each wheel's speed says (free rolling): inverse of ``_wheel_speed``."""
        steer = np.array([delta, delta, 0.0, 0.0])
        return (omega * self.Re - yaw_rate * self.x * np.sin(steer)) / np.cos(steer) + yaw_rate * self.y
