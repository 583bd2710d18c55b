"""Vehicle specification: typed, validated parameter sets (TOML files).

Units are SI throughout; angles in rad. Axes follow ISO 8855 (x forward, y left,
z up). Suspension quantities are *at the wheel* (wheel rates, wheel travel):
motion ratios are folded in. Wheel travel is positive in bump (wheel moves up
relative to the body) and zero at the design position, where the wheel centre
sits at the static loaded tire radius above a flat road.
"""
from __future__ import annotations

import math
import tomllib
from pathlib import Path
from typing import Annotated, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, Strict, ValidationError, field_validator, model_validator

G = 9.80665  # standard gravity [m/s^2]


class SpecError(ValueError):
    """A vehicle spec that cannot be used; the message names the file and the field."""


# A real number: an int or float, never a bool or a string, never NaN or infinite (the
# models' allow_inf_nan=False); every field also declares its physical range.
Real = Annotated[float, Strict()]
Integer = Annotated[int, Strict()]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


def _check_table(points, xname, yname, monotone_y=False, x_max=1e6, y_max=1e8, max_points=16):
    arr = np.asarray(points, dtype=float)
    if arr.ndim != 2 or arr.shape[1] != 2 or not 2 <= arr.shape[0] <= max_points:
        raise ValueError(f"needs 2 to {max_points} [{xname}, {yname}] pairs")
    if not np.all(np.isfinite(arr)):
        raise ValueError("values must be finite")
    if np.abs(arr[:, 0]).max() > x_max or np.abs(arr[:, 1]).max() > y_max:
        raise ValueError(f"{xname} must stay within +-{x_max:g} and {yname} within +-{y_max:g}")
    if np.any(np.diff(arr[:, 0]) <= 0):
        raise ValueError(f"{xname} values must increase strictly")
    if monotone_y and np.any(np.diff(arr[:, 1]) < 0):
        raise ValueError(f"{yname} must not decrease with {xname}")
    return [tuple(map(float, p)) for p in arr]


class Spring(_Strict):
    """Suspension spring at the wheel: a linear rate or a force-travel curve.

    ``force_travel`` gives [travel m, force N] pairs (force positive in compression,
    zero at the spring's free position), interpolated linearly and extrapolated
    with the end slopes. ``preload`` is the spring force at the design position:
    ``"static"`` makes the vehicle rest at design ride height; a number fixes it
    (0 puts the spring's free length at the design position).
    """
    rate: Real | None = Field(None, ge=1e3, le=1e7, description="wheel rate [N/m]")
    force_travel: list[tuple[Real, Real]] | None = None
    preload: Annotated[Real, Field(ge=-1e6, le=1e6)] | Literal["static"] = "static"

    @field_validator("force_travel")
    @classmethod
    def _table(cls, v):
        return None if v is None else _check_table(v, "travel", "force", monotone_y=True, x_max=1.0, y_max=1e7)

    @model_validator(mode="after")
    def _one(self):
        if (self.rate is None) == (self.force_travel is None):
            raise ValueError("give exactly one of 'rate' or 'force_travel'")
        return self

    def table(self) -> np.ndarray:
        """[travel, force] table with zero force at travel 0 (before preload)."""
        if self.rate is not None:
            return np.array([[-1.0, -self.rate], [1.0, self.rate]])
        return np.array(self.force_travel)


class Damper(_Strict):
    """Damper at the wheel: bump/rebound coefficients or a force-velocity curve.

    Velocity is wheel travel rate (positive in bump); force positive resists bump.
    """
    bump: Real | None = Field(None, ge=10.0, le=1e6, description="bump damping [N s/m]")
    rebound: Real | None = Field(None, ge=10.0, le=1e6, description="rebound damping [N s/m]")
    force_velocity: list[tuple[Real, Real]] | None = None

    @field_validator("force_velocity")
    @classmethod
    def _table(cls, v):
        return None if v is None else _check_table(v, "velocity", "force", monotone_y=True, x_max=20.0, y_max=1e6)

    @model_validator(mode="after")
    def _one(self):
        linear = self.bump is not None or self.rebound is not None
        if linear == (self.force_velocity is not None):
            raise ValueError("give 'bump' and 'rebound' coefficients or 'force_velocity', not both")
        if linear and (self.bump is None or self.rebound is None):
            raise ValueError("give both 'bump' and 'rebound'")
        return self

    def table(self) -> np.ndarray:
        if self.force_velocity is not None:
            return np.array(self.force_velocity)
        return np.array([[-1.0, -self.rebound], [0.0, 0.0], [1.0, self.bump]])


class Stops(_Strict):
    """Bump and rebound stops: free travel from the design position, then a stiffness."""
    bump_clearance: Real = Field(0.08, ge=0.005, le=0.5, description="travel to bump-stop contact [m]")
    bump_stiffness: Real = Field(2.0e5, ge=0, le=1e8, description="[N/m]")
    rebound_clearance: Real = Field(0.10, ge=0.005, le=0.5, description="droop travel to rebound stop [m]")
    rebound_stiffness: Real = Field(2.0e5, ge=0, le=1e8, description="[N/m]")


class Kinematics(_Strict):
    """Kinematics and compliance vs wheel travel z (polynomials in z, up to z^4).

    Each list is [c1, c2, c3, c4] of c1 z + c2 z^2 + ...; static values separate.
    camber: positive top outward [rad]; toe: positive toe-in [rad];
    lateral_shift: wheel-centre motion outward [m]. ``roll_center_height`` [m],
    when given, sets the linear lateral-shift term so that the contact patch
    moves as a swing arm about that height (replacing lateral_shift[0]).
    """
    static_camber: Real = Field(0.0, ge=-0.2, le=0.2, description="[rad]")
    static_toe: Real = Field(0.0, ge=-0.1, le=0.1, description="[rad]")
    camber: list[Real] = Field(default_factory=lambda: [0.0])
    toe: list[Real] = Field(default_factory=lambda: [0.0])
    lateral_shift: list[Real] = Field(default_factory=lambda: [0.0])
    roll_center_height: Real | None = Field(None, ge=-0.5, le=2.0, description="[m]")

    @field_validator("camber", "toe", "lateral_shift")
    @classmethod
    def _poly(cls, v):
        if not 1 <= len(v) <= 4:
            raise ValueError("polynomial needs 1 to 4 coefficients [c1..c4]")
        z = 0.15          # [m]: the curve over +-0.15 m of travel stays within +-0.5 (rad or m)
        if max(abs(sum(c * x ** (k + 1) for k, c in enumerate(v))) for x in (-z, z)) > 0.5:
            raise ValueError(f"{v} gives more than 0.5 (rad or m) at +-{z} m of travel")
        return v


from .linkage import Linkage  # noqa: E402  (it shares Real, Spring and Damper defined above)


class Wheel(_Strict):
    mass: Real = Field(ge=1.0, le=1000.0, description="rotating wheel+tire mass [kg] (part of unsprung mass)")
    spin_inertia: Real = Field(ge=0.01, le=200.0, description="wheel+tire inertia about the spin axis [kg m^2]")


class Axle(_Strict):
    unsprung_mass: Real = Field(ge=2.0, le=2000.0, description="per corner, including the wheel [kg]")
    wheel: Wheel
    spring: Spring
    damper: Damper
    stops: Stops = Stops()
    kinematics: Kinematics = Kinematics()
    anti_roll_bar: Real = Field(0.0, ge=0, le=1e7, description="rate at the wheel [N/m]: force k (z_l - z_r)")
    linkage: Linkage | None = Field(None, description="the suspension from hardpoints (vtr_env.vehicles.linkage), "
                                    "used when the spec's suspension is \"linkage\"")

    @model_validator(mode="after")
    def _wheel_in_unsprung(self):
        if self.wheel.mass >= self.unsprung_mass:
            raise ValueError("wheel.mass must be less than unsprung_mass (which includes it)")
        return self


class Steering(_Strict):
    ratio: Real = Field(ge=1.0, le=100.0, description="steering-wheel angle / mean road-wheel angle")
    max_road_wheel_angle: Real = Field(ge=0.05, lt=1.4, description="[rad]")
    ackermann: Real = Field(0.5, ge=0, le=1.2, description="fraction of full Ackermann geometry")
    rack_gain: Real = Field(8.0, ge=0.5, le=100.0, description="mean road-wheel angle per rack travel [rad/m]")
    column_stiffness: Real = Field(3000.0, ge=10.0, le=1e6, description="at the steering wheel [N m/rad]")
    kingpin_offset: Real = Field(0.05, ge=0.001, lt=0.3, description="steering axis inboard of the wheel centre [m] (vertical axis)")
    wheel_inertia: Real = Field(0.04, ge=1e-3, le=10.0, description="steering wheel and column about the column axis [kg m^2]")


class TorqueCurve(_Strict):
    torque_curve: list[tuple[Real, Real]] = Field(description="[speed rad/s, max torque N m] pairs")

    @field_validator("torque_curve")
    @classmethod
    def _table(cls, v):
        t = _check_table(v, "speed", "torque", x_max=3000.0, y_max=1e5)
        if t[0][0] < 0 or any(p[1] < 0 for p in t):
            raise ValueError("speeds and torques must be non-negative")
        return t


class Motor(TorqueCurve):
    """Electric motor with a single fixed reduction to the wheels."""
    gear_ratio: Real = Field(ge=0.1, le=50.0, description="motor speed / wheel speed")


class TorqueConverter(_Strict):
    """Hydrodynamic torque converter between engine and gearbox (vtr_env.sim.kernel._torque_converter):
    the engine's speed becomes a state (its and the pump's inertia, held at idle by a governor);
    the pump takes (w_e / K)^2 with K from the stall speed at full throttle, K = w_stall /
    sqrt(T_e(w_stall)); the turbine gets that times the torque ratio, falling linearly from
    ``stall_torque_ratio`` at standstill to 1 at ``coupling_speed_ratio``, above which it is a fluid
    coupling (its torque falling to 0 at equal speeds). No lock-up clutch."""
    stall_speed: Real = Field(gt=20.0, le=1000.0, description="engine speed at stall, full throttle [rad/s]")
    stall_torque_ratio: Real = Field(ge=1.0, le=4.0, description="turbine / pump torque at stall [-]")
    coupling_speed_ratio: Real = Field(0.9, ge=0.5, lt=1.0, description="turbine / pump speed where the "
                                       "torque ratio reaches 1 [-]")
    engine_inertia: Real = Field(gt=0.01, le=20.0, description="engine and pump [kg m^2]")
    idle_speed: Real = Field(78.5, ge=10.0, le=300.0, description="[rad/s]")

    def capacity_factor(self, curve) -> float:
        """K [rad/s / sqrt(N m)] for the engine's full-throttle torque ``curve`` [(rad/s, N m)]."""
        c = np.asarray(curve)
        return self.stall_speed / math.sqrt(float(np.interp(self.stall_speed, c[:, 0], c[:, 1])))


class Engine(TorqueCurve):
    """Combustion engine with a stepped gearbox and an automatic shift schedule (on the gearbox's
    input speed), optionally behind a torque converter."""
    gear_ratios: list[Annotated[Real, Field(ge=0.1, le=20.0)]] = Field(min_length=1, max_length=8)
    final_drive: Real = Field(ge=0.5, le=20.0)
    upshift_speed: Real = Field(ge=10.0, le=3000.0, description="gearbox input speed to shift up [rad/s]")
    downshift_speed: Real = Field(ge=10.0, le=3000.0, description="gearbox input speed to shift down [rad/s]")
    torque_converter: TorqueConverter | None = None

    @model_validator(mode="after")
    def _gears(self):
        if any(b >= a for a, b in zip(self.gear_ratios, self.gear_ratios[1:])):
            raise ValueError("gear_ratios must decrease from first to top gear")
        if self.downshift_speed >= self.upshift_speed:
            raise ValueError("downshift_speed must be below upshift_speed")
        tc = self.torque_converter
        if tc is not None:
            c = np.asarray(self.torque_curve)
            if not c[0, 0] <= tc.stall_speed <= c[-1, 0] or np.interp(tc.stall_speed, c[:, 0], c[:, 1]) <= 0:
                raise ValueError(f"torque_converter.stall_speed {tc.stall_speed:g} rad/s must lie where the "
                                 f"torque_curve gives a positive torque ({c[0, 0]:g} .. {c[-1, 0]:g} rad/s)")
            if not tc.idle_speed < tc.stall_speed:
                raise ValueError(f"torque_converter.idle_speed {tc.idle_speed:g} rad/s must be below its "
                                 f"stall_speed {tc.stall_speed:g} rad/s")
        return self


class WheelMotor(_Strict):
    """One electric machine per wheel with a fixed reduction (vtr_env.powertrain): torque
    envelope min(peak_torque, peak_power / |w|) up to max_speed (motoring and generating alike);
    losses P_loss = k_c T^2 + k_i |w| + k_w |w|^3 + C (copper, iron, windage and friction,
    constant: inverter and gear included) at motor torque T and speed w."""
    peak_torque: Real = Field(ge=1.0, le=1e4, description="at the motor shaft [N m]")
    peak_power: Real = Field(ge=1e3, le=2e6, description="[W]")
    max_speed: Real = Field(ge=10.0, le=5000.0, description="motor speed [rad/s]")
    gear_ratio: Real = Field(ge=1.0, le=30.0, description="motor speed / wheel speed")
    copper_loss: Real = Field(ge=0, le=10.0, description="k_c [W/(N m)^2]")
    iron_loss: Real = Field(ge=0, le=100.0, description="k_i [W s/rad]")
    windage_loss: Real = Field(ge=0, le=1e-3, description="k_w [W s^3/rad^3]")
    constant_loss: Real = Field(ge=0, le=5e3, description="C [W] (while the motor is energised)")


class TractionBattery(_Strict):
    """The traction battery as an open-circuit voltage (a table over the state of charge) behind an
    internal resistance (vtr_env.powertrain.battery)."""
    capacity: Real = Field(ge=1.0, le=2000.0, description="[A h]")
    open_circuit_voltage: list[tuple[Real, Real]] = Field(description="[state of charge 0..1, voltage V] pairs")
    internal_resistance: Real = Field(gt=0, le=10.0, description="[ohm]")
    max_discharge_current: Real = Field(gt=0, le=1e4, description="[A]")
    max_charge_current: Real = Field(gt=0, le=1e4, description="[A]")
    initial_soc: Real = Field(0.9, ge=0.05, le=1.0, description="[-]")

    @field_validator("open_circuit_voltage")
    @classmethod
    def _ocv(cls, v):
        t = _check_table(v, "state of charge", "voltage", monotone_y=True, x_max=1.0, y_max=2000.0)
        if t[0][0] > 0.0 or t[-1][0] < 1.0 or t[0][1] <= 0:
            raise ValueError("must cover state of charge 0 to 1 with positive voltages")
        return t


class ElectricDrive(_Strict):
    """Four wheel motors and a traction battery, driven at control rate (controllers.EVController:
    torque vectoring, regenerative/friction brake blending, traction control per motor)."""
    motor: WheelMotor
    battery: TractionBattery
    regen_fade_speed: Real = Field(2.0, ge=0.1, le=20.0, description="regeneration fades out below it [m/s]")
    source: str = ""


class Driveline(_Strict):
    layout: Literal["fwd", "rwd", "awd"]
    differential: Literal["open", "locked"] = "open"
    front_torque_share: Real | None = Field(None, ge=0, le=1, description="AWD only")
    efficiency: Real = Field(0.92, ge=0.3, le=1)
    motor: Motor | None = None
    engine: Engine | None = None

    @model_validator(mode="after")
    def _source(self):
        if (self.motor is None) == (self.engine is None):
            raise ValueError("give exactly one of [driveline.motor] or [driveline.engine]")
        if self.layout == "awd" and self.front_torque_share is None:
            raise ValueError("awd needs front_torque_share")
        if self.layout != "awd" and self.front_torque_share is not None:
            raise ValueError("front_torque_share is for awd only")
        return self

    def front_share(self) -> float:
        return {"fwd": 1.0, "rwd": 0.0}.get(self.layout, self.front_torque_share)


class Brakes(_Strict):
    max_total_torque: Real = Field(ge=100.0, le=1e6, description="all four wheels at full pedal [N m]")
    front_bias: Real = Field(gt=0, lt=1, description="front axle share of brake torque")


class Aero(_Strict):
    drag_coefficient: Real = Field(ge=0, le=3.0)
    frontal_area: Real = Field(ge=0.1, le=20.0, description="[m^2]")
    lift_coefficient_front: Real = Field(0.0, ge=-5.0, le=5.0, description="positive up")
    lift_coefficient_rear: Real = Field(0.0, ge=-5.0, le=5.0, description="positive up")
    air_density: Real = Field(1.204, ge=0.5, le=2.0, description="[kg/m^3]")


class Contact(_Strict):
    """Road-contact geometry of a tire (see vtr_env.sim.contact); lengths default from the tire size,
    for the enveloping contact of a Magic Formula tire from its file's [CONTACT_PATCH] when it has one."""
    method: Literal["point", "four-point", "enveloping"] = "point"
    half_length: Real | None = Field(None, ge=0.005, le=1.0, description="four-point: samples ahead/behind [m] (0.25 R0)")
    half_width: Real | None = Field(None, ge=0.005, le=1.0, description="four-point: samples left/right [m] (0.3 width)")
    ellipse_length: Real | None = Field(None, ge=0.01, le=2.0, description="enveloping: cam half-length a [m] "
                                        "(ELLIPS_LENGTH R0, else R0)")
    ellipse_height: Real | None = Field(None, ge=0.01, le=2.0, description="enveloping: cam height b [m] "
                                        "(ELLIPS_HEIGHT R0, else R0)")
    ellipse_order: Real | None = Field(None, ge=1, le=10, description="enveloping: cam order c [-] "
                                       "(ELLIPS_ORDER, else 2: an ellipse)")
    ellipse_shift: Real | None = Field(None, ge=0, le=1.0, description="enveloping: cams at +-shift [m] (ELLIPS_SHIFT x "
                                       "the contact half-length, else 0.2 R0)")
    max_step: Real | None = Field(None, ge=1e-4, le=1.0, description="enveloping: highest step a cam envelops [m] "
                                  "(ELLIPS_MAX_STEP, else the whole cam)")
    tracks: Integer | None = Field(None, ge=1, le=25, description="enveloping: cam pairs across the width [-] "
                               "(ELLIPS_NWIDTH, else 1)")
    sample_spacing: Real = Field(0.01, ge=0.001, le=0.1, description="enveloping: road sampling [m]")


TREAD_DEPTHS = {"new": 8.0e-3, "worn": 1.6e-3}   # [m] new passenger tire; EU/UN legal minimum (Directive 89/459/EEC)


def _tread_depth(v):
    """A tread depth [m], or "new" / "worn" (TREAD_DEPTHS)."""
    if isinstance(v, str):
        if v not in TREAD_DEPTHS:
            raise ValueError(f"must be a depth in metres or one of {list(TREAD_DEPTHS)}, got {v!r}")
        return TREAD_DEPTHS[v]
    return v


class PhysicalTire(_Strict):
    """Brush, Fiala or linear tire from physical parameters (see vtr_env.tire.physical)."""
    model: Literal["brush", "fiala", "linear"] = "brush"
    unloaded_radius: Real = Field(gt=0.1, lt=1.5, description="[m]")
    width: Real = Field(ge=0.03, le=1.5, description="[m]")
    vertical_stiffness: Real = Field(ge=1e4, le=1e8, description="[N/m]")
    vertical_damping: Real = Field(ge=0, le=1e5, description="[N s/m]")
    contact: Contact = Contact()
    nominal_load: Real = Field(ge=100.0, le=1e6, description="Fz0 [N]")
    cornering_stiffness: Real = Field(ge=100.0, le=1e7, description="at Fz0, dFy/dalpha [N/rad]")
    longitudinal_stiffness: Real = Field(ge=100.0, le=1e7, description="at Fz0, dFx/dkappa [N]")
    stiffness_load_exponent: Real = Field(1.0, ge=0, le=2, description="C ~ (Fz/Fz0)^e")
    friction_x: Real = Field(ge=0.01, lt=3, description="peak mu_x at Fz0 on the reference surface")
    friction_y: Real = Field(ge=0.01, lt=3, description="peak mu_y at Fz0 on the reference surface")
    friction_load_sensitivity: Real = Field(0.0, gt=-1, le=0.5, description="dmu/mu per dFz/Fz0")
    rolling_resistance: Real = Field(0.010, ge=0, lt=0.2, description="My = f Fz R")
    pneumatic_trail: Real = Field(0.03, ge=0, le=0.5, description="at small slip [m]")
    relaxation_length_x: Real = Field(0.10, ge=0.001, le=5.0, description="[m]")
    relaxation_length_y: Real = Field(0.30, ge=0.001, le=5.0, description="[m]")
    low_speed: Real = Field(2.0, ge=0.01, le=20.0, description="below this speed the slip damping fades in [m/s]")
    low_speed_damping_x: Real = Field(2000.0, ge=0, le=1e6, description="[N s/m]")
    low_speed_damping_y: Real = Field(4000.0, ge=0, le=1e6, description="[N s/m]")
    sliding_friction_ratio: Real = Field(0.85, gt=0, le=1, description="fiala: sliding / peak friction (U_MIN/U_MAX)")
    inflation_pressure: Real = Field(220e3, ge=5e4, le=2e6,
                                     description="[Pa] for the hydroplaning speed (vtr_env.road.grip)")
    tread_depth: Real = Field(TREAD_DEPTHS["new"], ge=0, le=0.03,
                              description="[m] (or \"new\" 8 mm, \"worn\" 1.6 mm) for the hydroplaning speed")
    transient: bool = Field(True, description="first-order slip relaxation; False: steady-state slip "
                            "(relaxation lengths of 20 mm, still regular at standstill)")
    source: str = ""

    @field_validator("tread_depth", mode="before")
    @classmethod
    def _tread(cls, v):
        return _tread_depth(v)


class MagicFormulaTireSpec(_Strict):
    """A Magic Formula tire from a TNO/ADAMS .tir property file (see vtr_env.tire.mf).

    ``file`` is a path (relative to the spec file) or the name of a file shipped in
    vtr_env/tire/data (e.g. "HMMWV_Pac02Tire.tir").
    """
    model: Literal["mf"]
    file: str
    inflation_pressure: Real | None = Field(None, ge=5e4, le=2e6, description="[Pa] (default: the file's INFLPRES)")
    transient: bool = Field(True, description="relaxation lengths from the file; False: steady-state slip")
    max_load: Real | None = Field(None, ge=100.0, le=1e6, description="[N] load-range limit: above it the file's "
                                  "formulas are evaluated at this load (its FZMAX lowered), for a fit that is "
                                  "unphysical at higher loads (default: the file's FZMAX)")
    friction_scale_x: Real = Field(1.0, gt=0.1, le=2.0, description="multiplies the file's LMUX (longitudinal peak "
                                   "friction scaling factor) for a surface other than the file's test surface")
    friction_scale_y: Real = Field(1.0, gt=0.1, le=2.0, description="multiplies the file's LMUY (lateral peak "
                                   "friction scaling factor) for a surface other than the file's test surface")
    tread_depth: Real = Field(TREAD_DEPTHS["new"], ge=0, le=0.03,
                               description="[m] (or \"new\" 8 mm, \"worn\" 1.6 mm) for the hydroplaning speed")
    dynamics: Literal["plain", "rigid-ring"] = Field("plain", description="plain: the Magic Formula on the "
                                                     "wheel; rigid-ring: a belt ring on the rim from the file's "
                                                     "[STRUCTURAL] (vtr_env.tire.ring)")
    turn_slip: bool | None = Field(None, description="MF turn-slip and spin terms (default: USE_MODE force set 5)")
    contact: Contact = Contact()
    source: str = ""

    @field_validator("tread_depth", mode="before")
    @classmethod
    def _tread(cls, v):
        return _tread_depth(v)


class Chassis(_Strict):
    """The sprung mass (body + everything above the springs)."""
    sprung_mass: Real = Field(ge=20.0, le=1e5, description="[kg]")
    cg_to_front_axle: Real = Field(description="sprung CG behind the front axle [m]")
    cg_height: Real = Field(ge=0.05, le=5.0, description="sprung CG above the ground at design ride height [m]")
    inertia: list[list[Real]] = Field(description="sprung-mass inertia about its CG, vehicle axes [kg m^2]")
    length: Real = Field(4.5, ge=0.5, le=30.0, description="overall length, bumper to bumper [m] (body drawing, cone checks)")
    width: Real = Field(1.8, ge=0.3, le=5.0, description="overall width without mirrors [m] (body drawing, ISO 3888 lane widths)")
    height: Real = Field(1.4, ge=0.3, le=6.0, description="overall height at design ride height [m] (body drawing)")
    ground_clearance: Real = Field(0.15, ge=0.02, le=2.0, description="lowest point of the body above a flat road at "
                                   "design ride height [m] (body drawing)")

    @model_validator(mode="after")
    def _clearance(self):
        if self.ground_clearance >= self.height:
            raise ValueError(f"ground_clearance {self.ground_clearance} m must be below height {self.height} m")
        return self

    @field_validator("inertia")
    @classmethod
    def _inertia(cls, v):
        a = np.asarray(v, dtype=float)
        if a.shape != (3, 3) or not np.all(np.isfinite(a)):
            raise ValueError("must be a 3x3 matrix of finite numbers")
        if not np.allclose(a, a.T, rtol=0, atol=1e-9 * np.abs(a).max()):
            raise ValueError("must be symmetric")
        if np.abs(a).max() > 1e7:
            raise ValueError("entries must stay within +-1e7 kg m^2")
        ev = np.linalg.eigvalsh(a)
        if ev.min() < 0.1:
            raise ValueError(f"must be positive definite with principal moments >= 0.1 kg m^2 "
                             f"(eigenvalues {ev.round(3).tolist()})")
        s = np.sort(ev)
        if s[0] + s[1] < s[2] * (1 - 1e-9):
            raise ValueError(f"principal moments {s.round(3).tolist()} violate the triangle inequality")
        return a.tolist()


MOUNT_POINTS = ("fl", "fr", "rl", "rr")        # the suspension attachments (the corners' travel joints)
RECEIVER_POINTS = ("seat", "steering_wheel", "floor", "ear")
ENGINE_POINTS = ("engine_left", "engine_right")  # the engine's roll-restraint mounts
BODY_POINTS = MOUNT_POINTS + RECEIVER_POINTS + ENGINE_POINTS


def _finite_list(v, what, lo=None, lo_open=False, hi=None):
    for x in v:
        low = lo is not None and (x <= lo if lo_open else x < lo)
        if not math.isfinite(x) or low or (hi is not None and x >= hi):
            rng = f"{'(' if lo_open else '['}{lo}, {hi if hi is not None else 'inf'})"
            raise ValueError(f"{what}: {x} is outside {rng}")
    return v


class SeatReceiver(_Strict):
    """Seat cushion and occupant (vtr_env.nvh.receivers.seat_transmissibility): the cushion a spring
    and damper between the seat frame on the floor and the occupant, whose apparent mass is the
    single-degree-of-freedom model after Fairley & Griffin (1989) scaled by body mass (Giacomin 2007)."""
    cushion_stiffness: Real = Field(9.0e4, ge=1e3, le=1e7, description="[N/m] (estimate: cushion with occupant, about 4 Hz)")
    cushion_damping: Real = Field(1.2e3, ge=0, le=1e5, description="[N s/m] (estimate)")
    occupant_mass: Real = Field(75.0, gt=20, lt=150, description="seated body mass [kg]")


class SteeringColumnReceiver(_Strict):
    """The steering column's first vertical bending mode, carrying the wheel on the body (one way)."""
    frequency: Real = Field(35.0, gt=1, lt=500, description="[Hz] (estimate; 30-40 Hz is usual in cars)")
    damping_ratio: Real = Field(0.03, gt=0, lt=1, description="[-]")


class EngineExcitation(_Strict):
    """The engine's torque fluctuation at its firing order, reacting on the body at two mounts
    (vtr_env.nvh.powertrain): a four-stroke engine of ``cylinders`` fires cylinders/2 times per
    crank revolution; the harmonic's amplitude is ``torque_harmonic`` x the mean engine torque
    (at idle ``idle_torque_harmonic`` N m); its reaction about the crank axis (longitudinal)
    loads the mounts ``left``/``right`` (positions from the sprung CG, vehicle axes [m]; shapes
    ``engine_left``/``engine_right``) with -+T / (y_left - y_right)."""
    cylinders: Integer = Field(4, ge=1, le=16)
    torque_harmonic: Real = Field(1.0, ge=0, le=10, description="firing-order amplitude / mean torque [-]")
    idle_speed: Real = Field(90.0, gt=0, lt=1000, description="[rad/s]")
    idle_torque_harmonic: Real = Field(30.0, ge=0, le=1e4, description="firing-order amplitude at idle [N m]")
    left: tuple[Real, Real, Real]
    right: tuple[Real, Real, Real]

    @model_validator(mode="after")
    def _mounts(self):
        if not all(math.isfinite(x) for x in self.left + self.right):
            raise ValueError("left, right: positions must be finite")
        if not self.left[1] > self.right[1]:
            raise ValueError(f"left.y = {self.left[1]} must be greater than right.y = {self.right[1]} (y points left)")
        return self


class BodyModes(_Strict):
    """The body as a modal model (vtr_env.nvh.modal): its free-free elastic modes, vertical (body z).

    Each mode has a natural frequency [Hz], a viscous damping ratio and a modal mass (1 kg by
    default: mass-normalised shapes, kg^-1/2). ``shapes`` gives, per point and mode, the body-z
    displacement per unit modal coordinate at the four suspension attachments fl, fr, rl, rr (the
    corners' travel joints; required) and at the receivers seat, steering_wheel, floor (their body
    positions in ``receivers``, from the sprung CG in vehicle axes [m]); the driver's ``ear`` gives
    the sound pressure per unit modal coordinate [Pa] (the cabin air's compliance). Or ``file``
    (relative to the spec file): a Universal File Format dataset 55 (.unv/.uff; ``nodes`` maps the
    point names to node numbers, the z translation is used) or an NPZ (vtr_env.nvh.modal.read_npz).
    """
    frequencies: list[Real] | None = Field(None, min_length=1, max_length=64, description="[Hz]")
    damping_ratios: list[Real] | None = None
    modal_masses: list[Real] | None = None
    shapes: dict[str, list[Real]] | None = None
    file: str | None = None
    nodes: dict[str, int] | None = None
    receivers: dict[str, tuple[Real, Real, Real]] = Field(default_factory=dict)
    seat: SeatReceiver = SeatReceiver()
    steering_column: SteeringColumnReceiver = SteeringColumnReceiver()
    engine: EngineExcitation | None = None
    source: str = ""

    @model_validator(mode="after")
    def _check(self):
        inline = self.frequencies is not None or self.shapes is not None
        if inline == (self.file is not None):
            raise ValueError("give 'frequencies', 'damping_ratios' and 'shapes', or a 'file', not both")
        for name in self.receivers:
            if name not in RECEIVER_POINTS[:3]:
                raise ValueError(f"receivers.{name}: unknown receiver; receivers with a position are "
                                 f"{', '.join(RECEIVER_POINTS[:3])}")
        for name, pos in self.receivers.items():
            if not all(math.isfinite(x) for x in pos):
                raise ValueError(f"receivers.{name}: position must be finite")
        if self.file is not None:
            if self.nodes is not None:
                for name in self.nodes:
                    if name not in BODY_POINTS:
                        raise ValueError(f"nodes.{name}: unknown point; points are {', '.join(BODY_POINTS)}")
            from ..nvh.modal import read_modes      # the file formats live with the NVH code
            model = read_modes(self.file, self.nodes)
            check_body_points({k: list(v) for k, v in model.shapes.items()}, model.n_modes, self.receivers)
            return self
        n = len(self.frequencies or [])
        if n == 0 or self.damping_ratios is None or self.shapes is None:
            raise ValueError("needs 'frequencies', 'damping_ratios' and 'shapes'")
        _finite_list(self.frequencies, "frequencies", 0.0, True, 5000.0)
        if len(self.damping_ratios) != n:
            raise ValueError(f"damping_ratios: {len(self.damping_ratios)} values for {n} modes")
        _finite_list(self.damping_ratios, "damping_ratios", 0.0, False, 1.0)
        if self.modal_masses is not None:
            if len(self.modal_masses) != n:
                raise ValueError(f"modal_masses: {len(self.modal_masses)} values for {n} modes")
            _finite_list(self.modal_masses, "modal_masses", 0.0, True)
        check_body_points(self.shapes, n, self.receivers)
        if self.engine is not None and not all(p in self.shapes for p in ENGINE_POINTS):
            raise ValueError("engine: shapes at engine_left and engine_right are needed for the engine mounts")
        return self

    def modal_masses_or_unit(self) -> list[Real]:
        return list(self.modal_masses) if self.modal_masses is not None else [1.0] * len(self.frequencies)


def check_body_points(shapes: dict, n: int, receivers: dict) -> None:
    """Mode shapes at known points, n values each, every mount, a position for every vibration receiver."""
    for name, values in shapes.items():
        if name not in BODY_POINTS:
            raise ValueError(f"shapes.{name}: unknown point; points are {', '.join(BODY_POINTS)}")
        if len(values) != n:
            raise ValueError(f"shapes.{name}: {len(values)} values for {n} modes")
        if not all(math.isfinite(x) for x in values):
            raise ValueError(f"shapes.{name}: values must be finite")
    missing = [c for c in MOUNT_POINTS if c not in shapes]
    if missing:
        raise ValueError(f"shapes: the suspension attachments {', '.join(missing)} are missing")
    for name in shapes:
        if name in RECEIVER_POINTS[:3] and name not in receivers:
            raise ValueError(f"receivers.{name}: the receiver has a shape but no position [x, y, z]")


FIGURES = {   # published figure -> its unit; vtr_env.scenarios.figures measures each on the model
    "curb_mass": "kg", "front_axle_load_share": "-", "cg_height": "m", "static_stability_factor": "-",
    "wheelbase": "m", "track_front": "m", "track_rear": "m", "tire_unloaded_radius": "m",
    "max_lateral_acceleration": "m/s^2", "understeer_gradient": "deg/g", "roll_gradient": "deg/g",
    "braking_distance_100_0": "m", "time_0_100": "s"}


class PublishedFigure(_Strict):
    """A figure published for the real vehicle, with its source: a ``value`` the model must meet
    within the relative ``tolerance``, or a class range ``low``..``high``. ``unmatched`` says why
    the model does not meet it or why there is no figure (the figure stays listed; nothing is
    checked)."""
    value: Real | None = Field(None, description="the published figure [in the figure's unit]")
    low: Real | None = Field(None, description="lower end of a published class range")
    high: Real | None = Field(None, description="upper end of a published class range")
    unit: str
    tolerance: Real = Field(0.05, gt=0, le=0.5, description="relative, for a value [-]")
    source: str = Field(min_length=1)
    unmatched: str = ""

    @model_validator(mode="after")
    def _one(self):
        ranged = self.low is not None or self.high is not None
        if self.value is not None and ranged:
            raise ValueError("give a 'value' or a class range 'low' and 'high', not both")
        if self.value is None and not ranged and not self.unmatched:
            raise ValueError("give a 'value', a class range 'low' and 'high', or the reason there is none ('unmatched')")
        if ranged and (self.low is None or self.high is None or not self.low < self.high):
            raise ValueError("a class range needs low < high")
        return self


class VehicleSpec(_Strict):
    name: str
    description: str = ""
    sources: dict[str, str] = Field(default_factory=dict, description="where each group of numbers comes from")
    wheelbase: Real = Field(ge=0.5, le=20.0, description="[m]")
    track_front: Real = Field(ge=0.3, le=5.0, description="[m]")
    track_rear: Real = Field(ge=0.3, le=5.0, description="[m]")
    chassis: Chassis
    front: Axle
    rear: Axle
    steering: Steering
    driveline: Driveline
    brakes: Brakes
    aero: Aero
    tire: PhysicalTire | MagicFormulaTireSpec = Field(discriminator="model")
    gvwr: Real | None = Field(None, ge=100.0, le=1e5, description="gross vehicle weight rating [kg] (selects the FMVSS 126 "
                               "S5.2.3 displacement limit; not part of the model)")

    body_modes: BodyModes | None = Field(None, description="flexible body (vtr_env.nvh); none: a rigid body")
    suspension: Literal["kc-table", "linkage"] = Field(
        "kc-table", description="the corners' model: travel joints with kinematics tables (the axles' spring, damper, "
        "kinematics), or the multibody linkages of [front.linkage] and [rear.linkage]")
    electric: ElectricDrive | None = Field(None, description="four wheel motors and a battery (vtr_env.powertrain)")
    published: dict[str, PublishedFigure] = Field(default_factory=dict, description="figures published for the "
                                                  "real vehicle (vtr_env.scenarios.figures)")

    @field_validator("published")
    @classmethod
    def _figures(cls, v):
        for name, fig in v.items():
            if name not in FIGURES:
                raise ValueError(f"{name}: unknown figure; figures are {', '.join(FIGURES)}")
            if fig.unit != FIGURES[name]:
                raise ValueError(f"{name}.unit = {fig.unit!r}: the figure is in {FIGURES[name]}")
        return v

    @model_validator(mode="after")
    def _geometry(self):
        a = self.chassis.cg_to_front_axle
        if not 0 < a < self.wheelbase:
            raise ValueError(f"chassis.cg_to_front_axle: {a} puts the CG outside the wheelbase (0, {self.wheelbase})")
        if self.gvwr is not None and self.gvwr < self.total_mass:
            raise ValueError(f"gvwr: {self.gvwr} kg is below the vehicle's own mass {self.total_mass:.1f} kg")
        if self.tire.model != "mf" and self.tire.unloaded_radius >= self.chassis.cg_height * 3:
            raise ValueError("tire.unloaded_radius: implausibly large against chassis.cg_height")
        self._check_linkages()
        return self

    def _check_linkages(self):
        for axle in ("front", "rear"):
            lk = self.axle(axle).linkage
            if lk is None:
                if self.suspension == "linkage":
                    raise ValueError(f"suspension = \"linkage\" needs [{axle}.linkage]")
                continue
            half = (self.track_front if axle == "front" else self.track_rear) / 2
            y = lk.points["wheel_centre"][1]
            if abs(y - half) > 2e-3:
                raise ValueError(f"{axle}.linkage.points.wheel_centre: y = {y} m is not half the {axle} track "
                                 f"({half} m, within 2 mm)")
            if axle == "front" and not lk.steerable:
                raise ValueError(f"front.linkage.template: {lk.template} is for unsteered axles; the front axle steers")
        if self.suspension == "linkage" and self.body_modes is not None:
            raise ValueError("suspension = \"linkage\": the flexible body ([body_modes]) is coupled to the K&C-table "
                             "corners only")

    # ---- derived quantities (used by the builder, the tests and the analysis) ----
    @property
    def cg_to_rear_axle(self) -> float:
        return self.wheelbase - self.chassis.cg_to_front_axle

    @property
    def total_mass(self) -> float:
        return self.chassis.sprung_mass + 2 * (self.front.unsprung_mass + self.rear.unsprung_mass)

    def static_axle_loads(self) -> tuple[float, float]:
        """Static vertical load per axle [N] (front, rear) on a flat road."""
        L, a = self.wheelbase, self.chassis.cg_to_front_axle
        ms = self.chassis.sprung_mass
        front = (ms * (L - a) / L + 2 * self.front.unsprung_mass) * G
        rear = (ms * a / L + 2 * self.rear.unsprung_mass) * G
        return front, rear

    def static_spring_loads(self) -> tuple[float, float]:
        """Static sprung load per corner [N] carried by each corner's spring (front, rear)."""
        L, a = self.wheelbase, self.chassis.cg_to_front_axle
        ms = self.chassis.sprung_mass
        return ms * G * (L - a) / L / 2, ms * G * a / L / 2

    def axle(self, which: str) -> Axle:
        return {"front": self.front, "rear": self.rear}[which]


_TIRE_TAGS = {"brush", "fiala", "linear", "mf"}


def _format_loc(loc) -> str:
    # a discriminated union puts its tag in the location ("tire.brush.width"): drop it
    loc = [p for k, p in enumerate(loc) if not (k > 0 and loc[k - 1] == "tire" and p in _TIRE_TAGS)]
    out = ""
    for p in loc:
        out += f"[{p}]" if isinstance(p, int) else (f".{p}" if out else str(p))
    return out


def _field_unit(loc) -> str:
    """The unit ("[m]" in the field's description) of the spec field at ``loc``, or ""."""
    import re
    import typing
    models, info = [VehicleSpec], None
    for p in loc:
        found = [m.model_fields[p] for m in models if p in m.model_fields] if isinstance(p, str) else []
        if not found:
            continue          # a list index or a union's tag
        info = found[0]
        models = [a for a in typing.get_args(info.annotation) or (info.annotation,)
                  if isinstance(a, type) and issubclass(a, BaseModel)]
    m = re.search(r"\[([^\]]+)\]", (info.description or "") if info else "")
    return f" {m.group(1)}" if m and "," not in m.group(1) else ""


def parse_vehicle(data: dict, source: str = "<dict>") -> VehicleSpec:
    """Validate a spec dictionary; errors name the source and the field."""
    try:
        return VehicleSpec.model_validate(data)
    except ValidationError as e:
        lines = []
        for err in e.errors():
            msg = err["msg"].removeprefix("Value error, ").replace("Input should be", "must be")
            if err["type"] in ("greater_than", "greater_than_equal", "less_than", "less_than_equal"):
                msg += _field_unit(err["loc"])
            if err["type"] == "extra_forbidden":
                msg = "unknown key"
            loc = _format_loc(err["loc"])
            value = err.get("input")
            if loc and err["type"] != "extra_forbidden" and not isinstance(value, (dict, list)):
                loc = f"{loc} = {value!r}"
            # whole-spec checks name their fields in the message
            lines.append(f"{source}: {loc}: {msg}" if loc else f"{source}: {msg}")
        raise SpecError("\n".join(lines)) from None


def read_toml(path: str | Path, error: type[Exception] = SpecError, kind: str = "vehicle") -> dict:
    """A TOML file's contents; a missing or malformed file raises ``error`` naming it."""
    try:
        with open(path, "rb") as f:
            return tomllib.load(f)
    except FileNotFoundError:
        raise error(f"{path}: no such {kind} file") from None
    except tomllib.TOMLDecodeError as e:
        raise error(f"{path}: not valid TOML: {e}") from None
    except UnicodeDecodeError as e:
        raise error(f"{path}: not UTF-8 text (byte {e.start}); TOML files are UTF-8") from None
    except IsADirectoryError:
        raise error(f"{path}: is a folder, not a {kind} file") from None


def load_vehicle(path: str | Path) -> VehicleSpec:
    path = Path(path)
    data = read_toml(path)
    tire = data.get("tire")
    if isinstance(tire, dict) and isinstance(tire.get("file"), str) and (path.parent / tire["file"]).exists():
        tire["file"] = str((path.parent / tire["file"]).resolve())   # relative to the spec file
    body = data.get("body_modes")
    if isinstance(body, dict) and isinstance(body.get("file"), str) and (path.parent / body["file"]).exists():
        body["file"] = str((path.parent / body["file"]).resolve())
    return parse_vehicle(data, str(path))


def override(spec: VehicleSpec, updates: dict[str, object], source: str = "--set") -> VehicleSpec:
    """A copy of ``spec`` with dotted-path fields replaced, e.g. {"tire.friction_y": 0.9}; re-validated."""
    data = spec.model_dump()
    for path, value in updates.items():
        node = data
        keys = path.split(".")
        for k in keys[:-1]:
            if not isinstance(node, dict) or k not in node or not isinstance(node[k], dict):
                raise SpecError(f"{source}: {path}: no such field")
            node = node[k]
        if keys[-1] not in node:
            model = data["tire"].get("model")
            hint = (f" of a {model} tire (a Magic Formula field: give a .tir file, --tire FILE.tir)"
                    if keys[0] == "tire" and model != "mf" and keys[-1] in MagicFormulaTireSpec.model_fields else "")
            raise SpecError(f"{source}: {path}: no such field{hint}")
        node[keys[-1]] = value
    return parse_vehicle(data, source)
