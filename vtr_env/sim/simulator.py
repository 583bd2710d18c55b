"""The Simulator: a MuJoCo vehicle model, its tires and the road, stepped at 1 kHz.

    sim = Simulator("sedan")                  # spec name, path or VehicleSpec (road=..., tire=...)
    sim.reset(speed=22.2)                     # design ride height, free rolling
    sim.set_controls(steering_wheel=0.5, throttle=0.2)
    sim.step(1000)                            # one second of physics
    rec = sim.recording()                     # every logged step, as channels

Tire forces are computed every physics step from the wheel kinematics and the
road (see vtr_env.sim.kernel) and applied before MuJoCo integrates — exact
coupling, no lag. With a built-in tire model the kernel runs as MuJoCo's native
control callback (``native=True``, the default); any other TireModel runs through
``mj_step1`` -> Python tire -> ``mj_step2`` with the same contact and load stages.
"""
from __future__ import annotations

import ctypes
import math

import mujoco
import numpy as np

from ..model.mjcf_builder import CORNERS, model_xml, static_loaded_radius
from ..road.base import FlatRoad, Road
from ..road.grip import tire_constant, tire_pressure
from ..vehicles import VehicleSpec, get_vehicle
from ..vehicles.spec import G
from ..tire.base import MAX_STATE, N_IN, N_OUT, TireModel
from ..tire import make_tire, mf, tire_geometry
from ..tire.tir import contact_patch
from . import kernel as K
from . import native as _native
from .contact import cam_window, contact_row
from .observe import VEHICLE_CHANNELS, WHEEL_CHANNELS, observe
from .channels import Recording, channels_from_rows


class SimulationError(RuntimeError):
    """The run diverged; ``time`` is the simulation time at which it was detected."""

    def __init__(self, message: str, time: float):
        super().__init__(f"t = {time:.4f} s: {message}")
        self.time = time


class Simulator:
    """Owns the MuJoCo model and data, one tire model per wheel, and the road."""

    def __init__(self, vehicle: str | VehicleSpec = "sedan", tire: TireModel | None = None,
                 road: Road | str | None = None, model: str = "full", axle: str = "front",
                 timestep: float = 1e-3, native: bool | None = None, log_capacity: int = 20_000,
                 road_area: tuple[float, float, float, float] = (-20.0, 400.0, -25.0, 25.0)):
        self.spec = vehicle if isinstance(vehicle, VehicleSpec) else get_vehicle(vehicle)
        self.linkage = self.spec.suspension == "linkage"
        if self.linkage:          # the multibody corners (vtr_env.model.linkages): the rack gain is theirs
            from ..model.linkages import linkage_spec
            self.spec = linkage_spec(self.spec)
        self.kind = model
        if not 1e-5 <= timestep <= 0.01:
            raise ValueError(f"timestep {timestep} s is outside 1e-5 .. 0.01 s")
        self.tire = tire if tire is not None else make_tire(self.spec.tire)
        if getattr(self.tire, "ring", None) is not None:     # the belt's modes matched to the step
            self.tire = self.tire.for_step(timestep)
        if isinstance(road, str):        # the --road forms: "flat:surface=porous-asphalt:water=2mm", "iso:C", ...
            from ..road.select import road_from_text
            road = road_from_text(road)
        self.road = road if road is not None else FlatRoad()
        field = None if isinstance(self.road, FlatRoad) else self._road_field(road_area)
        self.ring = getattr(self.tire, "ring", None)     # a rigid-ring tire: belt bodies on the rims
        self.xml = model_xml(self.spec, model, axle=axle, road_field=field and field[0], ring=self.ring)
        self.corners = {"full": CORNERS, "half": ("fl", "rl"), "quarter": ("fl",) if axle == "front" else ("rl",),
                        "rig": ("fl",)}[model]
        self.model = mujoco.MjModel.from_xml_string(self.xml)
        if field is not None:
            self.model.hfield_data[:] = field[1]
        self.model.opt.timestep = timestep
        # a diverging state stays as it is (the kernel stops the run at it), not reset to the start
        self.model.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_AUTORESET
        self.data = mujoco.MjData(self.model)
        self.native = (self.tire.model_id is not None) if native is None else native
        if self.native and self.tire.model_id is None:
            raise ValueError("native=True needs a built-in (compiled) tire model; this one runs in Python")
        self._build_layout(timestep)
        self._alloc(log_capacity)
        self._slot = _native.register(self.data, self._ctx) if self.native else None
        self._extra = []
        self.by_wire = False       # True: throttle and pedal are read by a controller (set_controls)
        self.reset()

    def _road_field(self, area):
        """Road heights over ``area`` (x0, x1, y0, y1) for the model's height field."""
        from ..road import heightfield
        x0, x1, y0, y1 = area
        res = max(0.05, (x1 - x0) / 4000, (y1 - y0) / 400)   # at most about 4000 x 400 samples
        h, x, y = heightfield(self.road, x0, x1, y0, y1, res)
        lo, hi = float(h.min()), float(h.max())
        scaled = (h - lo) / (hi - lo) if hi > lo else np.zeros_like(h)
        return dict(x_range=(x[0], x[-1]), y_range=(y[0], y[-1]), z_range=(lo, hi), shape=h.shape), scaled.ravel()

    # ------------------------------------------------------------------ layout
    def _build_layout(self, timestep: float):
        m, spec = self.model, self.spec
        nc = len(self.corners)
        self.ci = np.zeros((nc, K.N_CI), dtype=np.int64)
        self.cf = np.zeros((nc, K.N_CF))
        self.spring_tab, self.damper_tab, self.gears, self.src = K.empty_tables(nc)
        spring_loads = spec.static_spring_loads()
        dl = spec.driveline
        share_front = dl.front_share()
        axle_share = {"front": share_front, "rear": 1.0 - share_front}
        n_per_axle = {a: sum(1 for c in self.corners if (c[0] == "f") == (a == "front")) for a in axle_share}
        for i, c in enumerate(self.corners):
            axle = "front" if c[0] == "f" else "rear"
            ax = spec.axle(axle)
            wheel, up = m.body(f"{c}_wheel").id, m.body(f"{c}_upright").id
            spin = m.joint(f"{c}_spin")
            # a linkage corner has no travel joint (-1): the kernel's linkage stage does its suspension
            travel_q, travel_v = (-1, -1) if self.linkage else (m.jnt_qposadr[m.joint(f"{c}_travel").id],
                                                               m.jnt_dofadr[m.joint(f"{c}_travel").id])
            partner = -1
            if self.kind == "full" and ax.anti_roll_bar > 0 and not self.linkage:
                partner = self.corners.index(c[0] + ("r" if c[1] == "l" else "l"))
            spring = ax.spring.table()
            damper = ax.damper.table()
            for tab, src_tab, name in ((self.spring_tab, spring, "spring"), (self.damper_tab, damper, "damper")):
                if len(src_tab) > K.MAX_POINTS:
                    raise ValueError(f"{axle}.{name}: at most {K.MAX_POINTS} table points")
                tab[i, 0, :len(src_tab)] = src_tab[:, 0]
                tab[i, 1, :len(src_tab)] = src_tab[:, 1]
            # spring force relative to the design position: preload + (curve(q) - curve(0))
            self.spring_tab[i, 1, :len(spring)] -= np.interp(0.0, spring[:, 0], spring[:, 1])
            preload = ax.spring.preload
            self.ci[i] = (wheel, up, m.body_rootid[up], travel_q, travel_v,
                          m.jnt_dofadr[spin.id], partner, m.actuator(f"drive_{c}").id, len(spring),
                          len(damper), 1 if c[1] == "l" else -1, m.body(f"{c}_belt").id if self.ring else -1)
            self.cf[i] = (spring_loads[0 if axle == "front" else 1] if preload == "static" else preload,
                          ax.stops.bump_clearance, ax.stops.bump_stiffness, ax.stops.rebound_clearance,
                          ax.stops.rebound_stiffness, ax.anti_roll_bar,
                          axle_share[axle] / max(n_per_axle[axle], 1),
                          self.tire.unloaded_radius, self.tire.vertical_stiffness, self.tire.vertical_damping,
                          *self._contact_params(), *self.tire.vertical_law(), *self._ring_params(timestep),
                          tire_constant(tire_pressure(spec.tire, self.tire), spec.tire.tread_depth))
        chassis = m.body("chassis").id
        self.vi = np.array([chassis, m.body_rootid[chassis], 0, 0, self.tire.model_id or 0], dtype=np.int64)
        src = dl.motor or dl.engine
        curve = np.array(src.torque_curve)
        if len(curve) > K.MAX_POINTS:
            raise ValueError(f"driveline torque_curve: at most {K.MAX_POINTS} points")
        self.src[:, :len(curve)] = curve.T
        tc = (0.0, 1.0, 0.9, 1.0, 0.0)        # no torque converter (VF_TC_K = 0)
        if dl.motor is not None:
            ratios, final, up, down = [dl.motor.gear_ratio], 1.0, 1e9, 0.0
        else:
            e = dl.engine
            ratios, final, up, down = e.gear_ratios, e.final_drive, e.upshift_speed, e.downshift_speed
            if e.torque_converter is not None:
                c = e.torque_converter
                tc = (c.capacity_factor(curve), c.stall_torque_ratio, c.coupling_speed_ratio, c.engine_inertia,
                      c.idle_speed)
        if len(ratios) > K.MAX_GEARS:
            raise ValueError(f"driveline: at most {K.MAX_GEARS} gears")
        self.gears[:len(ratios)] = ratios
        self.vi[K.VI_NGEARS], self.vi[K.VI_NSRC] = len(ratios), len(curve)
        a = spec.aero
        q = 0.5 * a.air_density * a.frontal_area
        self.vf = np.array([q * a.drag_coefficient, q * a.lift_coefficient_front, q * a.lift_coefficient_rear,
                            spec.chassis.cg_to_front_axle, -spec.cg_to_rear_axle, final, dl.efficiency, up, down, *tc])
        br = spec.brakes
        self._brake_max = np.array([br.max_total_torque * (br.front_bias if c[0] == "f" else 1 - br.front_bias)
                                    / 2 for c in self.corners])
        self._spin_dofs = self.ci[:, K.CI_SPIN_V].copy()
        self._rack_id = m.actuator("steer").id if self.kind == "full" else None
        self._rack_qadr = m.jnt_qposadr[m.joint("rack").id] if self.kind == "full" else -1
        self.vehicle_state_names = VEHICLE_CHANNELS + tuple(f"{n}_{c}" for c in self.corners for n, _ in WHEEL_CHANNELS)
        self._susp_act = _as_slice([m.actuator(f"susp_{c}").id for c in self.corners])
        # wheel centres in the chassis frame at design height (x forward, y left of the CG), and
        # the joint-equality polynomials that tie camber, toe and lateral shift to the travel
        mujoco.mj_resetData(m, self.data)
        mujoco.mj_kinematics(m, self.data)
        ch = m.body("chassis").id
        rot = self.data.xmat[ch].reshape(3, 3)
        self._wheel_xy = np.array([(rot.T @ (self.data.xpos[w] - self.data.xpos[ch]))[:2] for w in self.ci[:, K.CI_WHEEL]])
        travel_joints = set() if self.linkage else {m.joint(f"{c}_travel").id for c in self.corners}
        self._kinematic_links = [(int(m.eq_obj1id[k]), int(m.eq_obj2id[k]), m.eq_data[k, :5].copy())
                                 for k in range(m.neq) if m.eq_type[k] == mujoco.mjtEq.mjEQ_JOINT
                                 and int(m.eq_obj2id[k]) in travel_joints]
        self._linkage_layout()

    def _linkage_layout(self):
        """The kernel's linkage arrays (empty without linkage corners), the static radii the reset
        aims at and the joint positions vs wheel travel it sets (vtr_env.model.linkages)."""
        if not self.linkage:
            self.lk_i, self.lk_f, self.lk_tab = K.empty_linkage()
            self._log_extra = 0
            self._static_radius = {a: static_loaded_radius(self.spec, a) for a in ("front", "rear")}
            return
        from ..model.linkages import axle_parts, static_radius
        from ..model.linkages.kinematics import travel_table
        from ..model.linkages.layout import layout
        self.axle_parts = [axle_parts(self.spec, a) for a in ("front", "rear")]
        self.lk_i, self.lk_f, self.lk_tab, self._log_extra = layout(self.model, self.axle_parts, self.corners,
                                                                    self.spec)
        self._static_radius = {a: static_radius(self.spec, a) for a in ("front", "rear")}
        grid, table = travel_table(self.spec)
        m = self.model
        self._travel_grid = grid
        self._travel_joints = []          # (qpos address, size, corners whose travel sets it, positions)
        for name, values in table.items():
            j = m.joint(name).id
            corners = [name[:2]] if name[:2] in self.corners else [c for c in self.corners if c[0] == name[0]]
            self._travel_joints.append((m.jnt_qposadr[j], values.shape[1], [self.corners.index(c) for c in corners],
                                        values))

    def _ring_params(self, timestep: float) -> tuple:
        """A corner's rigid-ring entries (kernel CF_RING_KZ ... CF_BELT_IYY); zeros without a ring."""
        r = self.ring
        if r is None:
            return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, timestep, 1.0, 0.0
        return (r.k_x, r.c_x, r.k_y, r.c_y, r.k_windup, r.c_windup, r.k_tilt, r.c_tilt, r.damp_residual,
                r.damp_vlow, self.tire.params()[mf.P.VXLOW], timestep, r.ixx, r.iyy)

    def _contact_params(self) -> np.ndarray:
        """The contact parameter row (vtr_env.sim.contact) of the spec's [tire.contact], for the
        enveloping contact of a Magic Formula tire completed from its file's [CONTACT_PATCH]."""
        c = self.spec.tire.contact
        r0, width = self.tire.unloaded_radius, tire_geometry(self.spec.tire)[1]
        tir = getattr(self.tire, "tir", None)
        patch = contact_patch(tir) if tir is not None else {}
        a = c.ellipse_length or patch.get("ELLIPS_LENGTH", 1.0) * r0
        b = c.ellipse_height or patch.get("ELLIPS_HEIGHT", 1.0) * r0
        order = c.ellipse_order or patch.get("ELLIPS_ORDER", 2.0)
        max_step = c.max_step or patch.get("ELLIPS_MAX_STEP")
        shift_scale = patch.get("ELLIPS_SHIFT", 0.0) if c.ellipse_shift is None else 0.0
        return contact_row(c.method, half_length=c.half_length or 0.25 * r0, half_width=c.half_width or 0.3 * width,
                           ellipse_length=a, ellipse_height=b, ellipse_order=order,
                           shift=0.2 * r0 if c.ellipse_shift is None else c.ellipse_shift, shift_scale=shift_scale,
                           window=None if max_step is None else cam_window(a, b, order, max_step),
                           dx=c.sample_spacing, tracks=c.tracks or int(patch.get("ELLIPS_NWIDTH", 1)),
                           radius=r0, width=width, q_ra=(patch.get("Q_RA1", 0.0), patch.get("Q_RA2", 0.0)),
                           q_rb=(patch.get("Q_RB1", 0.0), patch.get("Q_RB2", 0.0)))

    def _alloc(self, log_capacity: int):
        m, d, nc = self.model, self.data, len(self.corners)
        self.tire_p = np.ascontiguousarray(self.tire.params(), dtype=float)
        self.road_p = np.ascontiguousarray(self.road.params, dtype=float)
        self.ctl = np.zeros(K.N_CTL)
        self.tire_state = np.zeros((nc, MAX_STATE))
        self.vstate = np.zeros(K.N_VS)
        self.wout = np.zeros((nc, K.N_WO))
        self.tire_in = np.zeros((nc, N_IN))
        self.tire_out = np.zeros((nc, N_OUT))
        self.frame = np.zeros((nc, K.N_FRAME))
        self.row_len = K.log_row_length(m.nq, m.nv, m.nu, nc, self._log_extra)
        self.log = np.zeros((max(int(log_capacity), 16), self.row_len))
        self._time = np.ctypeslib.as_array((ctypes.c_double * 1).from_address(_native.time_address(d)))
        self.mode_adr, self.mode_phi, self.mount = self._body_mode_arrays()
        self._arrays = [d.xpos, d.xmat, d.cvel, d.subtree_com, d.qpos, d.qvel, d.qacc, d.ctrl,
                        d.qfrc_applied, d.xfrc_applied, self.ci, self.cf, self.spring_tab, self.damper_tab,
                        self.vi, self.vf, self.gears, self.src, self.tire_p, self.road_p, self.ctl,
                        self.tire_state, self.vstate, self.wout, self.tire_in, self.tire_out, self.frame,
                        self.log, self._time, self.mode_adr, self.mode_phi, self.mount,
                        self.lk_i, self.lk_f, self.lk_tab]
        self._ctx = _native.context(self._arrays)

    def _set_travel(self, travel: np.ndarray):
        """Suspension travel per corner [m] (bump +), with the joints its kinematics couple to it."""
        m, q = self.model, self.data.qpos
        if self.linkage:          # the linkage joints from their static solution at that travel
            grid = self._travel_grid
            for adr, size, corners, values in self._travel_joints:
                z = float(np.mean(travel[corners]))
                v = np.array([np.interp(z, grid, values[:, k]) for k in range(size)])
                q[adr:adr + size] = v / np.linalg.norm(v) if size == 4 else v
            return
        for adr, z in zip(self.ci[:, K.CI_TRAVEL_Q], travel):
            q[adr] = z
        for j1, j2, coef in self._kinematic_links:
            z = q[m.jnt_qposadr[j2]]
            q[m.jnt_qposadr[j1]] = coef[0] + z * (coef[1] + z * (coef[2] + z * (coef[3] + z * coef[4])))

    def _body_mode_arrays(self):
        """The kernel's view of the flexible body (vtr_env.sim.kernel.body_mode_mounts): no modes
        unless the spec has [body_modes] and the model is the full vehicle."""
        nc = len(self.corners)
        if self.spec.body_modes is None or self.kind != "full":
            return np.zeros((2, 1), dtype=np.int64), np.zeros((nc, 1)), np.zeros((nc, 3))
        from ..nvh.modal import mode_joint, vehicle_modal_model
        body = vehicle_modal_model(self.spec)
        adr = np.zeros((2, body.n_modes + 1), dtype=np.int64)
        adr[0, 0] = body.n_modes
        for r in range(body.n_modes):
            j = self.model.joint(mode_joint(r)).id
            adr[0, r + 1], adr[1, r + 1] = self.model.jnt_qposadr[j], self.model.jnt_dofadr[j]
        return adr, np.ascontiguousarray(body.shape_matrix(self.corners)), np.zeros((nc, 3))

    def set_road(self, road: Road) -> np.ndarray:
        """Drive on another road from the next step (the model's height field is not redrawn).
        The returned ``road_p`` is the live parameter vector: changing its entries moves the road
        the tires feel at the next step (as a four-post rig does)."""
        self.road = road
        self.road_p = np.ascontiguousarray(road.params, dtype=float)
        _native.replace(self._arrays, self._ctx, _native.ROAD, self.road_p)
        return self.road_p

    def _grow_log(self, n_more: int):
        n = int(self.vstate[K.VS_LOG_N])
        if n + n_more + 1 <= self.log.shape[0]:
            return
        new = np.zeros((max(2 * self.log.shape[0], n + n_more + 1), self.row_len))
        new[:n] = self.log[:n]
        self.log = new
        _native.replace(self._arrays, self._ctx, _native.LOG, new)

    # ----------------------------------------------------------------- control
    def reset(self, speed: float = 0.0, x: float = 0.0, y: float = 0.0, yaw: float = 0.0, gear: int = 0):
        """Design ride height on the road at (x, y) heading ``yaw``, moving at ``speed`` [m/s]."""
        m, d = self.model, self.data
        mujoco.mj_resetData(m, d)
        self.ctl[:] = 0.0
        self.throttle = self.pedal = 0.0
        for state in (self.tire_state, self.vstate, self.wout, self.tire_in, self.tire_out, self.frame):
            state[:] = 0.0       # nothing of the last run reaches this one (the contact reads the last frame, forces)
        self.vstate[K.VS_T_LAST] = -1e300
        self.vstate[K.VS_GEAR] = gear
        h = float(self.road.height(x, y)[0])
        if self.kind == "full":
            # each wheel on the road under it: the body on the plane through the four contact
            # heights (heave, pitch, roll, in the heading frame), each corner's travel taking
            # the road's departure from that plane, so every tire has its static deflection
            cy, sy = math.cos(yaw), math.sin(yaw)
            fwd, left = self._wheel_xy[:, 0], self._wheel_xy[:, 1]
            wx, wy = x + fwd * cy - left * sy, y + fwd * sy + left * cy
            hw = self.road.height(wx, wy)
            A = np.column_stack([np.ones(len(fwd)), fwd, left])
            (h0, slope_fwd, slope_left), *_ = np.linalg.lstsq(A, hw, rcond=None)
            n_fwd, n_left, nz = np.array([-slope_fwd, -slope_left, 1.0]) / math.hypot(slope_fwd, slope_left, 1.0)
            pitch, roll = math.atan2(n_fwd, nz), math.atan2(-n_left, math.hypot(n_fwd, nz))
            d.qpos[0:3] = (x, y, h0 + self.spec.chassis.cg_height / nz)      # cg_height along the normal
            d.qpos[3:7] = _quat_zyx(yaw, pitch, roll)
            d.qvel[0:3] = speed * _rot_zyx(yaw, pitch, roll)[:, 0]
            travel = (hw - A @ np.array([h0, slope_fwd, slope_left])) * nz
            # then each tire at its static loaded radius as its own contact geometry sees the road
            # under it (a local slope tilts a point contact's plane; the enveloping cams smooth it)
            target = np.array([self._static_radius["front" if c[0] == "f" else "rear"] for c in self.corners])
            for _ in range(20):
                self._set_travel(travel)
                self._evaluate()
                err = target - self.wout[:, K.W_RL]
                if np.abs(err).max() < 1e-7:
                    break
                travel = travel + err
        else:
            d.qpos[0] = x
            d.qpos[1] = h
            d.qvel[0] = speed
        for c, dof in zip(self.corners, self._spin_dofs):
            r = self._static_radius["front" if c[0] == "f" else "rear"]
            rolling = self.tire.unloaded_radius - (self.tire.unloaded_radius - r) / 3
            d.qvel[dof] = speed / rolling
        self.place_belts()            # each rigid-ring belt on its rim at its static deflection
        self.set_brakes(np.zeros(len(self.corners)))
        self._evaluate()
        # the log starts with the first step, so that state set after reset() is what is logged
        self.vstate[K.VS_LOG_N] = 0
        self.vstate[K.VS_T_LAST] = -1e300

    def set_controls(self, *, steering_wheel: float | None = None, road_wheel: float | None = None,
                     rack: float | None = None, throttle: float | None = None, brake: float | None = None,
                     drive_torque=None, brake_torque=None, suspension_force=None, chassis_wrench=None):
        """Driver and actuator inputs; each stays until set again.

        steering_wheel [rad], road_wheel (mean road-wheel angle) [rad] or rack [m] — one of them;
        throttle in [-1, 1] (negative drives backwards); brake pedal in [0, 1] (the spec's
        max torque and front bias); drive_torque, brake_torque, suspension_force per wheel
        [N m, N m, N] on top; chassis_wrench (Fx, Fy, Fz, Mx, My, Mz) at the CG, world axes.
        The driver's throttle and pedal are kept in ``throttle`` and ``pedal``; with ``by_wire``
        set (an electric drive's controller, controllers.EVController) they no longer act on the
        kernel's driveline and the brakes: the controller turns them into wheel torques.
        """
        st = self.spec.steering
        given = [v is not None for v in (steering_wheel, road_wheel, rack)]
        if sum(given) > 1:
            raise ValueError("give one of steering_wheel, road_wheel or rack")
        if any(given):
            if self._rack_id is None:
                raise ValueError(f"the {self.kind} model has no steering")
            if steering_wheel is not None:
                road_wheel = _finite("steering_wheel", steering_wheel) / st.ratio
            if road_wheel is not None:
                rack = _finite("road_wheel", road_wheel) / st.rack_gain
            lim = st.max_road_wheel_angle / st.rack_gain
            self.data.ctrl[self._rack_id] = min(max(_finite("rack", rack), -lim), lim)
        if throttle is not None:
            self.throttle = min(max(_finite("throttle", throttle), -1.0), 1.0)
            self.ctl[K.CTL_THROTTLE] = 0.0 if self.by_wire else self.throttle
        if drive_torque is not None:
            self.ctl[K.CTL_EXTRA_DRIVE:K.CTL_EXTRA_DRIVE + len(self.corners)] = _vec("drive_torque", drive_torque, len(self.corners))
        if chassis_wrench is not None:
            self.ctl[K.CTL_WRENCH:K.CTL_WRENCH + 6] = _vec("chassis_wrench", chassis_wrench, 6)
        if suspension_force is not None:
            self.data.ctrl[self._susp_act] = _vec("suspension_force", suspension_force, len(self.corners))
        if brake is not None:
            self.pedal = min(max(_finite("brake", brake), 0.0), 1.0)
        if brake_torque is not None:
            pedal = 0.0 if brake is None or self.by_wire else self.pedal
            extra = _vec("brake_torque", brake_torque, len(self.corners))
            if np.any(extra < 0):
                raise ValueError("brake_torque must be non-negative")
            self.set_brakes(pedal * self._brake_max + extra)
        elif brake is not None and not self.by_wire:
            if self.pedal != self._pedal:         # a pedal alone: only a change touches the model
                self.set_brakes(self.pedal * self._brake_max)
                self._pedal = self.pedal

    def set_brakes(self, torque: np.ndarray):
        """Brake torque per wheel [N m]: Coulomb friction on the spin joints (holds at standstill)."""
        self.model.dof_frictionloss[self._spin_dofs] = torque
        self.ctl[K.CTL_BRAKE:K.CTL_BRAKE + len(self.corners)] = torque
        self._pedal = None

    # -------------------------------------------------------------------- step
    @property
    def time(self) -> float:
        return self.data.time

    def forward_speed(self) -> float:
        """Chassis CG velocity along its x axis [m/s] (cheap; ``state()`` has every channel)."""
        d, ch = self.data, self.vi[K.VI_CHASSIS]
        if self.kind != "full":
            return float(d.qvel[0])
        return float(d.xmat[ch, [0, 3, 6]] @ d.qvel[0:3])

    def place_belts(self, lift: dict[str, float] | None = None):
        """Put each rigid-ring belt on its rim, moving with it, raised by ``lift[corner]`` [m] in the
        wheel plane (the static sidewall deflection; by default the one under the static wheel
        load); after the vehicle's state is set (the belts are bodies of their own,
        vtr_env.model.mjcf_builder)."""
        if self.ring is None:
            return
        if lift is None:              # the sidewall carries the static wheel load less the belt's own weight
            loads = self.spec.static_axle_loads()
            lift = {c: (0.5 * loads[0 if c[0] == "f" else 1] - self.ring.mass * G) / self.ring.k_x for c in self.corners}
        m, d = self.model, self.data
        mujoco.mj_fwdPosition(m, d)
        mujoco.mj_fwdVelocity(m, d)
        vel = np.zeros(6)
        for c in self.corners:
            wb = m.body(f"{c}_wheel").id
            rot = d.xmat[wb].reshape(3, 3)
            axis = rot[:, 1]
            fwd = np.cross(axis, (0.0, 0.0, 1.0))
            up = np.cross(fwd / np.linalg.norm(fwd), axis)
            pos = d.xpos[wb] + lift.get(c, 0.0) * up
            # R = R_z(heading) R_x(roll) R_y(spin)
            roll = math.asin(np.clip(rot[2, 1], -1.0, 1.0))
            heading = math.atan2(-rot[0, 1], rot[1, 1])
            spin = math.atan2(-rot[2, 0], rot[2, 2])
            mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_BODY, wb, vel, 0)   # (angular, linear), world
            ez = np.array([0.0, 0.0, 1.0])
            ex = np.array([math.cos(heading), math.sin(heading), 0.0])
            rates = np.linalg.solve(np.column_stack((ez, ex, axis)), vel[:3])
            q, v = m.jnt_qposadr[m.joint(f"{c}_belt_px").id], m.jnt_dofadr[m.joint(f"{c}_belt_px").id]
            d.qpos[q:q + 6] = (*pos, heading, roll, spin)
            d.qvel[v:v + 6] = (*vel[3:], *rates)
        mujoco.mj_forward(m, d)

    def _evaluate(self):
        """mj_forward, with the tire kernel (positions, velocities, forces at the current time)."""
        if self.native:
            mujoco.mj_forward(self.model, self.data)
        else:
            mujoco.mj_fwdPosition(self.model, self.data)
            mujoco.mj_fwdVelocity(self.model, self.data)
            self._python_kernel()
            mujoco.mj_forward(self.model, self.data)

    def _python_kernel(self):
        d = self.data
        dt, advanced = K.gate(d.time, self.vstate)
        K.contact_stage(d.xpos, d.xmat, d.cvel, d.subtree_com, d.qvel, self.ci, self.cf, self.road_p,
                        self.tire_in, self.frame, self.wout, self.vi, self.vstate)
        self.tire.compute(self.tire_in, self.tire_state, dt, self.tire_out)
        K.body_mode_mounts(d.qpos, d.qvel, self.mode_adr, self.mode_phi, self.mount)
        if self.linkage:
            K.linkage_forces(d.xpos, d.xmat, d.cvel, d.subtree_com, d.qpos, d.qvel, d.qfrc_applied, d.xfrc_applied,
                             self.vi, self.wout, self.vstate, self.lk_i, self.lk_f, self.lk_tab)
        K.load_stage(d.xpos, d.xmat, d.cvel, d.subtree_com, d.qpos, d.qvel, d.qacc, d.ctrl, d.qfrc_applied,
                     d.xfrc_applied, self.ci, self.cf, self.spring_tab, self.damper_tab, self.vi, self.vf,
                     self.gears, self.src, self.ctl, self.tire_out, self.frame, self.wout, self.vstate,
                     dt, advanced, self.log, d.time, self.mount)
        if self.linkage:
            K.linkage_finish(d.xmat, d.ctrl, d.xfrc_applied, self.vi, self.vstate, self.log, self.lk_i, self.lk_f)
        K.body_mode_forces(d.qfrc_applied, self.mode_adr, self.mode_phi, self.mount)

    def step(self, n: int = 1):
        """Advance n physics steps; raises SimulationError when the state diverges."""
        m, d, vstate = self.model, self.data, self.vstate
        t0 = d.time
        if vstate[K.VS_LOG_N] + n >= self.log.shape[0]:
            self._grow_log(n)
        if self.native:
            mujoco.mj_step(m, d, nstep=n)
        else:
            for _ in range(n):
                mujoco.mj_step1(m, d)
                self._python_kernel()
                mujoco.mj_step2(m, d)
        # the kernel flags NaN and wheels through the road; MuJoCo's own reset of the data
        # after an instability shows as a time other than t0 + n dt
        if vstate[K.VS_STATUS] != K.OK or abs(d.time - t0 - n * m.opt.timestep) > 0.5 * m.opt.timestep:
            self._raise_failure()

    def _raise_failure(self):
        if self.vstate[K.VS_STATUS] == K.OK:
            K._fail(self.vstate, K.MUJOCO_RESET, -1)
        # the log keeps the batch up to its first non-finite row or step back in time (a diverged or
        # reset state)
        n = int(self.vstate[K.VS_LOG_N])
        rows = self.log[:n]
        bad = np.flatnonzero(~np.isfinite(rows).all(axis=1) | (np.diff(rows[:, 0], prepend=-np.inf) <= 0))
        if bad.size:
            self.vstate[K.VS_LOG_N] = bad[0]
        status = int(self.vstate[K.VS_STATUS])
        text = K.STATUS_TEXT[status]
        corner = int(self.vstate[K.VS_STATUS_CORNER])
        if corner >= 0:
            text += f" at wheel {self.corners[corner]}"
        raise SimulationError(text, float(self.vstate[K.VS_STATUS_TIME]))

    def run(self, duration: float, control=None, control_dt: float = 0.01, progress=None):
        """Step ``duration`` s; ``control(sim, dt)`` is called every ``control_dt`` s before stepping.

        ``progress`` (e.g. a tqdm bar) is updated with the simulated seconds.
        """
        dt_phys = self.model.opt.timestep
        steps = max(1, int(round(control_dt / dt_phys)))
        n_total = int(round(duration / dt_phys))
        self._grow_log(n_total)
        done = 0
        while done < n_total:
            if control is not None:
                control(self, steps * dt_phys)
            k = min(steps, n_total - done)
            self.step(k)
            done += k
            if progress is not None:
                progress.update(k * dt_phys)

    # ------------------------------------------------------------------ output
    def _current_row(self) -> np.ndarray:
        d = self.data
        return np.concatenate(([d.time], d.qpos, d.qvel, d.qacc, d.ctrl, self.ctl, [self.vstate[K.VS_GEAR]],
                               [self.vstate[K.VS_ENGINE]], self.wout.ravel()))[None, :]

    def vehicle_state(self) -> dict[str, float]:
        """The main vehicle channels now, cheaply (for control loops; ``state()`` has all channels).

        Names in ``vehicle_state_names``: time; x, y, z, yaw, pitch, roll; vx, vy, vz, ax, ay, az in
        vehicle axes; roll/pitch/yaw rate; sideslip; road_wheel_angle; per wheel Fz, spin,
        slip_ratio, slip_angle (``<name>_<corner>``). ``vehicle_array()`` gives the same as an array.
        """
        return dict(zip(self.vehicle_state_names, self.vehicle_array().tolist(), strict=True))

    def vehicle_array(self, out: np.ndarray | None = None) -> np.ndarray:
        if self.kind != "full":
            raise ValueError("vehicle_state needs the full vehicle model")
        d = self.data
        out = np.empty(len(self.vehicle_state_names)) if out is None else out
        observe(d.time, d.qpos, d.qvel, d.qacc, self.wout, self._rack_qadr, self.spec.steering.rack_gain, out)
        return out

    def state(self) -> dict[str, float]:
        """The current value of every channel (see ``recording`` for names and units)."""
        rec = channels_from_rows(self._current_row(), self._meta(), self.data.qacc)
        return {k: float(v[0]) for k, v in rec.channels.items()}

    def recording(self) -> Recording:
        """All logged steps as channels (simulation time base); with linkage corners also the
        joint, bushing and link loads (``load.*``, vtr_env.model.linkages.loads)."""
        n = int(self.vstate[K.VS_LOG_N])
        rec = channels_from_rows(self.log[:n], self._meta(), self.data.qacc)
        if self.linkage and n > 0:
            loads = self.joint_loads(self.log[:n])
            rec.channels.update(loads)
            rec.units.update({k: self._loads.units()[k] for k in loads})
        return rec

    def joint_loads(self, rows: np.ndarray) -> dict[str, np.ndarray]:
        """The linkage loads of logged rows (see vtr_env.model.linkages.loads)."""
        if not self.linkage:
            raise ValueError("joint loads need the linkage suspension (suspension = \"linkage\")")
        if getattr(self, "_loads", None) is None:
            from ..model.linkages.loads import JointLoads
            self._loads = JointLoads(self.model, self.axle_parts, self.lk_i, self.lk_f, self.lk_tab, self.corners)
        m = self.model
        o_q, o_v, o_a, o_u = 1, 1 + m.nq, 1 + m.nq + m.nv, 1 + m.nq + 2 * m.nv
        qacc = np.empty((len(rows), m.nv))
        qacc[:-1] = rows[1:, o_a:o_a + m.nv]      # each step's accelerations are logged with the next row
        qacc[-1] = self.data.qacc if len(rows) == int(self.vstate[K.VS_LOG_N]) else rows[-1, o_a:o_a + m.nv]
        wrench = rows[:, self.row_len - self._log_extra:].reshape(len(rows), len(self.corners), 6)
        return self._loads.from_rows(rows[:, o_q:o_q + m.nq], rows[:, o_v:o_v + m.nv], qacc,
                                     rows[:, o_u:o_u + m.nu], wrench)

    def _meta(self) -> dict:
        m = self.model
        return {"model": m, "corners": self.corners, "kind": self.kind, "spec": self.spec}

    def thread_datas(self, n: int) -> list[mujoco.MjData]:
        """``n`` more MjData of this model, each with its own kernel context, for threaded
        ``mujoco.rollout`` (one per thread). Tire states start afresh whenever a rollout
        sets the time back; the extra datas do not log."""
        out = []
        for _ in range(n):
            d = mujoco.MjData(self.model)
            own = [np.array(a, copy=True) for a in self._arrays[10:_native.LOG + 1]]   # parameters, states, buffers
            own[_native.LOG - 10] = np.zeros((1, self.row_len))
            arrays = [d.xpos, d.xmat, d.cvel, d.subtree_com, d.qpos, d.qvel, d.qacc, d.ctrl, d.qfrc_applied,
                      d.xfrc_applied, *own,
                      np.ctypeslib.as_array((ctypes.c_double * 1).from_address(_native.time_address(d))),
                      *[np.array(a, copy=True) for a in self._arrays[_native.LOG + 2:]]]   # the flexible body
            ctx = _native.context(arrays)
            self._extra.append((d, arrays, ctx, _native.register(d, ctx)))
            out.append(d)
        return out

    def close(self):
        if self._slot is not None:
            _native.unregister(self._slot)
            self._slot = None
        for *_, slot in self._extra:
            _native.unregister(slot)
        self._extra = []

    def __del__(self):
        try:
            self.close()
        except Exception:
            pass


def _quat_zyx(yaw: float, pitch: float, roll: float) -> np.ndarray:
    """Quaternion (w, x, y, z) of the ISO 8855 yaw-pitch-roll sequence."""
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    return np.array([cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy,
                     cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy])


def _rot_zyx(yaw: float, pitch: float, roll: float) -> np.ndarray:
    mat = np.zeros(9)
    mujoco.mju_quat2Mat(mat, _quat_zyx(yaw, pitch, roll))
    return mat.reshape(3, 3)


def _finite(name, v) -> float:
    v = float(v)
    if not math.isfinite(v):
        raise ValueError(f"{name} must be finite, got {v}")
    return v


def _as_slice(ids):
    """Consecutive ids as a slice (cheaper indexing than an index array)."""
    ids = np.asarray(ids)
    return slice(int(ids[0]), int(ids[-1]) + 1) if np.all(np.diff(ids) == 1) else ids


def _vec(name, v, n) -> np.ndarray:
    a = np.asarray(v, dtype=float).ravel()
    if a.shape != (n,):
        raise ValueError(f"{name} needs {n} values, got {a.size}")
    if not math.isfinite(a.sum()) and not np.isfinite(a).all():   # the sum: the cheap test first
        raise ValueError(f"{name} must be finite")
    return a

