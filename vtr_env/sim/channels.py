"""Named, unit-carrying channels from the simulator's raw log rows.

Vehicle channels are in ISO 8855 vehicle axes (x forward, y left, z up, fixed in
the sprung body, origin at the sprung-mass CG): velocities ``vx, vy, vz`` and
kinematic accelerations ``ax, ay, az`` (gravity not included), angular rates
``roll_rate, pitch_rate, yaw_rate``; attitude ``roll, pitch, yaw`` are the
z-y-x (yaw-pitch-roll) angles of the body to the earth axes; ``sideslip`` is
atan(vy/|vx|) at the CG (|vx| floored at 0.1 m/s). Position ``x, y, z`` of the CG in earth axes. Wheel
channels are named ``<quantity>_<corner>`` (e.g. ``Fz_fl``), forces in ISO-W
contact axes. Every joint also has ``q.<joint>``, ``v.<joint>``, ``a.<joint>``.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import mujoco
import numpy as np

from . import kernel as K


@dataclass
class Recording:
    channels: dict[str, np.ndarray]
    units: dict[str, str]
    meta: dict = field(default_factory=dict)

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            return self.channels[name]
        except KeyError:
            raise KeyError(f"no channel '{name}'; channels include {', '.join(list(self.channels)[:30])}, ...") from None

    def __contains__(self, name):
        return name in self.channels

    def __len__(self):
        return len(self.channels["time"])

    @property
    def time(self) -> np.ndarray:
        return self.channels["time"]

    def wheel(self, quantity: str) -> np.ndarray:
        """(n, n_corners) array of one wheel quantity."""
        return np.column_stack([self.channels[f"{quantity}_{c}"] for c in self.meta["corners"]])

    def to_pandas(self):
        """The channels as a pandas DataFrame, one column per channel (``time`` [s] first); the
        units in ``df.attrs["units"]`` (channel -> unit), the run's meta in ``df.attrs["meta"]``."""
        import pandas as pd
        df = pd.DataFrame(self.channels, copy=False)
        df.attrs["units"] = dict(self.units)
        df.attrs["meta"] = dict(self.meta)
        return df

    @classmethod
    def from_pandas(cls, df) -> "Recording":
        """A Recording from a DataFrame made by ``to_pandas`` (units and meta from ``df.attrs``)."""
        channels = {str(c): df[c].to_numpy(dtype=np.float64) for c in df.columns}
        if "time" not in channels:
            raise ValueError("Recording.from_pandas: the frame has no 'time' column")
        units = df.attrs.get("units", {})
        return cls(channels, {k: units.get(k, "") for k in channels}, dict(df.attrs.get("meta", {})))

    def to_polars(self):
        """The channels as a polars DataFrame (needs polars: ``pip install polars``). Polars frames
        hold no metadata: the units are ``self.units``."""
        try:
            import polars as pl
        except ImportError:
            raise ImportError("Recording.to_polars needs polars (pip install polars); to_pandas needs only "
                              "pandas") from None
        return pl.DataFrame(self.channels)


_JOINT_UNITS = {int(mujoco.mjtJoint.mjJNT_SLIDE): ("m", "m/s", "m/s^2"), int(mujoco.mjtJoint.mjJNT_HINGE): ("rad", "rad/s", "rad/s^2")}


def _quat_to_rot(q):
    w, x, y, z = q.T
    return np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
        np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
        np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1)], -2)


def channels_from_rows(rows: np.ndarray, meta: dict, final_qacc: np.ndarray) -> Recording:
    """Channels from log rows (n, row_len). The kernel logs each step's qacc with the next row
    (accelerations are computed after the callback), so they are shifted back by one here and
    the last comes from ``final_qacc`` (mjData.qacc after the last step)."""
    m: mujoco.MjModel = meta["model"]
    spec = meta["spec"]
    corners = meta["corners"]
    nq, nv, nu = m.nq, m.nv, m.nu
    cols = rows.T                                # a view: each channel is copied out once, below
    o_q, o_v, o_a = 1, 1 + nq, 1 + nq + nv
    o_u = 1 + nq + 2 * nv
    o_ctl = o_u + nu
    o_gear = o_ctl + K.N_CTL
    o_w = K.log_wheel_offset(nq, nv, nu)
    qpos, qvel = cols[o_q:o_q + nq], cols[o_v:o_v + nv]
    acc = np.empty((nv, rows.shape[0]))
    acc[:, :-1] = cols[o_a:o_a + nv, 1:]
    acc[:, -1] = final_qacc
    ch: dict[str, np.ndarray] = {"time": cols[0]}
    un: dict[str, str] = {"time": "s"}

    def put(name, value, unit):
        ch[name] = np.ascontiguousarray(value)
        un[name] = unit

    for j in range(m.njnt):
        jt = int(m.jnt_type[j])
        if jt not in _JOINT_UNITS:
            continue
        name = m.joint(j).name
        uq, uv, ua = _JOINT_UNITS[jt]
        qa, va = m.jnt_qposadr[j], m.jnt_dofadr[j]
        put(f"q.{name}", qpos[qa], uq)
        put(f"v.{name}", qvel[va], uv)
        put(f"a.{name}", acc[va], ua)
    if m.jnt_type[0] == mujoco.mjtJoint.mjJNT_FREE:
        R = _quat_to_rot(qpos[3:7].T)
        v_body = np.einsum("nji,jn->in", R, qvel[0:3])
        a_body = np.einsum("nji,jn->in", R, acc[0:3])
        for k, axis in enumerate("xyz"):
            put(axis, qpos[k], "m")
            put(f"v{axis}", v_body[k], "m/s")
            put(f"a{axis}", a_body[k], "m/s^2")
        w, x, y, z = qpos[3:7]
        put("roll", np.arctan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y)), "rad")
        put("pitch", np.arcsin(np.clip(2 * (w * y - z * x), -1, 1)), "rad")
        put("yaw", np.unwrap(np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))), "rad")
        for k, name in enumerate(("roll_rate", "pitch_rate", "yaw_rate")):
            put(name, qvel[3 + k], "rad/s")
        for k, name in enumerate(("roll_acceleration", "pitch_acceleration", "yaw_acceleration")):
            put(name, acc[3 + k], "rad/s^2")      # body axes, like the rates
        put("speed", np.sqrt(qvel[0] ** 2 + qvel[1] ** 2 + qvel[2] ** 2), "m/s")
        put("sideslip", np.arctan2(v_body[1], np.maximum(np.abs(v_body[0]), 0.1)), "rad")
    if "q.rack" in ch:
        st = spec.steering
        put("road_wheel_angle", ch["q.rack"] * st.rack_gain, "rad")
        put("steering_wheel_angle", ch["q.rack"] * st.rack_gain * st.ratio, "rad")
        put("steering_wheel_command", cols[o_u + m.actuator("steer").id] * st.rack_gain * st.ratio, "rad")
    put("throttle", cols[o_ctl + K.CTL_THROTTLE], "-")
    put("gear", cols[o_gear] + 1, "-")
    put("engine_speed", cols[o_gear + 1], "rad/s")
    for i, c in enumerate(corners):
        put(f"brake_torque_{c}", cols[o_ctl + K.CTL_BRAKE + i], "N m")
        put(f"suspension_actuator_{c}", cols[o_u + m.actuator(f"susp_{c}").id], "N")
        base = o_w + i * K.N_WO
        for k, (name, unit) in enumerate(K.WHEEL_CHANNELS):
            put(f"{name}_{c}", cols[base + k], unit)
    return Recording(ch, un, {"vehicle": spec.name, "kind": meta["kind"], "corners": list(corners),
                              "timestep": float(m.opt.timestep)})
