"""Joint, bushing and link loads of the linkage corners, from MuJoCo's constraint forces.

For each logged step the state (positions, velocities and the accelerations the forward dynamics
produced) is replayed through ``mj_inverse``, whose constraint forces (``efc_force``) follow from
the accelerations by the inverse of MuJoCo's soft-constraint model, so they equal the forward
step's; the applied body wrenches are those of the step (the tire wrenches logged by the kernel,
the linkage forces recomputed by the kernel's own function). ``mj_rnePostConstraint`` then gives
each body's interaction wrench with its parent, ``cfrc_int``: with connect/weld constraints,
spatial tendons and applied forces collected as external forces (MuJoCo 4 documents this), it is
the wrench transmitted through the body's joints. Channels (ISO 8855 axes at design):

    load.<corner>_<joint>.Fx ... Mz   tree joints: force [N] and moment [N m] on the outboard part
                                      from the inboard part at the joint's point, in the inboard
                                      part's frame (the chassis frame for body mounts);
    load.<corner>_<joint>.Fx, Fy, Fz  loop-closing ball joints, likewise;
    load.<corner>_<link>.F            two-force links, springs, dampers (with their stops) and
                                      anti-roll-bar drop links: axial force [N], + in compression;
    load.<corner>_<bushing>.Fx ... Mz each bushing's force and moment from its own deflection
                                      (stiffness and damping), on the part, in the chassis frame.
"""
from __future__ import annotations

import mujoco
import numpy as np

from ...sim import kernel as K
from .topology import CHASSIS, AxleParts

FORCE, MOMENT = ("Fx", "Fy", "Fz"), ("Mx", "My", "Mz")


class JointLoads:
    """Load recovery for one compiled linkage model (on its own MjData)."""

    def __init__(self, model: mujoco.MjModel, axles: list[AxleParts], lk_i, lk_f, lk_tab, corners):
        m = self.m = model
        self.d = mujoco.MjData(model)
        self.lk_i, self.lk_f, self.lk_tab = lk_i.copy(), lk_f.copy(), lk_tab.copy()
        self.corners = list(corners)
        ch = m.body(CHASSIS).id
        self.vi = np.array([ch, m.body_rootid[ch], 0, 0, 0], dtype=np.int64)
        self.wout = np.zeros((len(corners), K.N_WO))
        self.vstate = np.zeros(K.N_VS)
        self.trees = []          # (channel, child body id, parent body id, joint point in the child's frame)
        self.closures = []       # (channel, equality id, inboard body id)
        self.links = []          # (channel, tendon id, equality id or -1 for a compliant link)
        self.bushings = []       # (channel, part, Bushing, position, frame)
        self.element_names = []
        for ax in axles:
            for part in ax.parts:
                if _free(part):         # a body on six free joints transmits nothing
                    continue
                self.trees.append((_tree_name(part), m.body(part.name).id, m.body(part.parent).id,
                                   _joint_point(part) - part.com))
            for c in ax.wheel_centre:
                self.trees.append((f"{c}_wheel_bearing", m.body(f"{c}_wheel").id, m.body(f"{c}_upright").id, np.zeros(3)))
            self.closures += [(cl.name, m.equality(cl.name).id, m.body(cl.inboard).id) for cl in ax.closures]
            self.links += [(link.name, m.tendon(link.name).id, m.equality(link.name).id if link.stiffness is None else -1)
                           for link in ax.links]
            self.bushings += [(name, ax.part(pname), b, pos, frame) for name, (pname, b, pos, frame) in ax.bushings.items()]
            self.element_names += [e.name for e in ax.elements]
            for arb in ax.arbs:
                self.element_names += [f"{arb.name}_{c}_link" for c in arb.corners]
        # drive actuators whose torque the kernel applies as wheel and chassis wrenches (logged with
        # the wheel's wrench): zero in the replay, or the wheel would get it twice
        self.body_drive = [int(lk_i[r, K.LK_DRIVE_ACT]) for r in range(len(lk_i))
                           if lk_i[r, K.LK_KIND] == K.LK_CORNER and lk_i[r, K.LK_DRIVE_ACT] >= 0]
        self.elements = [(r, int(lk_i[r, K.LK_KIND])) for r in range(len(lk_i))
                         if lk_i[r, K.LK_KIND] in (K.LK_SPRING, K.LK_DAMPER, K.LK_ARB)]
        self.names = self._names()

    def _names(self) -> list[tuple[str, str]]:
        out = []
        for name, *_ in self.trees:
            out += [(f"load.{name}.{k}", "N") for k in FORCE] + [(f"load.{name}.{k}", "N m") for k in MOMENT]
        for name, *_ in self.closures:
            out += [(f"load.{name}.{k}", "N") for k in FORCE]
        out += [(f"load.{name}.F", "N") for name, *_ in self.links]
        out += [(f"load.{name}.F", "N") for name in self.element_names]
        for name, *_ in self.bushings:
            out += [(f"load.{name}.{k}", "N") for k in FORCE] + [(f"load.{name}.{k}", "N m") for k in MOMENT]
        return out

    def _eq_rows(self):
        """Equality constraint id -> its rows in efc (equalities come first, in id order)."""
        m = self.m
        size = {int(mujoco.mjtEq.mjEQ_CONNECT): 3, int(mujoco.mjtEq.mjEQ_WELD): 6}
        rows, k = {}, 0
        for eq in range(m.neq):
            n = size.get(int(m.eq_type[eq]), 1)
            rows[eq] = list(range(k, k + n))
            k += n
        return rows, k

    def kernel_forces(self, d):
        """The kernel's linkage forces for the state in ``d`` (into its xfrc_applied, qfrc_applied)."""
        d.xfrc_applied[:] = 0.0
        d.qfrc_applied[:] = 0.0
        K.linkage_forces(d.xpos, d.xmat, d.cvel, d.subtree_com, d.qpos, d.qvel, d.qfrc_applied, d.xfrc_applied,
                         self.vi, self.wout, self.vstate, self.lk_i, self.lk_f, self.lk_tab)

    def from_data(self, snapshots) -> np.ndarray:
        """Loads (n, channels) from per-state snapshots (see ``_snapshot``), vectorised over states."""
        m = self.m
        eq_rows, _ = self._eq_rows()
        cols = []
        n = len(snapshots["cfrc_int"])
        child = np.array([t[1] for t in self.trees], dtype=int)
        parent = np.array([t[2] for t in self.trees], dtype=int)
        local = np.array([t[3] for t in self.trees]).reshape(-1, 3)
        if len(child):
            xmat = snapshots["xmat"]
            p = snapshots["xpos"][:, child] + np.einsum("nbij,bj->nbi", xmat[:, child], local)
            f = snapshots["cfrc_int"][:, child, 3:]
            root = snapshots["subtree_com"][:, m.body_rootid[child]]
            mom = snapshots["cfrc_int"][:, child, :3] - np.cross(p - root, f)
            rp = xmat[:, parent]
            fl, ml = np.einsum("nbji,nbj->nbi", rp, f), np.einsum("nbji,nbj->nbi", rp, mom)
            cols.append(np.concatenate([fl, ml], axis=2).reshape(n, -1))
        efc = snapshots["efc_force"]
        for _, eq, inboard in self.closures:
            r = snapshots["xmat"][:, inboard]
            cols.append(np.einsum("nji,nj->ni", r, efc[:, eq_rows[eq]]))
        for _, t, eq in self.links:
            if eq >= 0:
                cols.append(efc[:, eq_rows[eq][0], None])
            else:
                cols.append((-m.tendon_stiffness[t] * (snapshots["ten_length"][:, t] - m.tendon_lengthspring[t, 0])
                             - m.tendon_damping[t] * snapshots["ten_velocity"][:, t])[:, None])
        for r, kind in self.elements:
            cols.append(snapshots["lk"][:, r, K.LK_SCRATCH + (1 if kind == K.LK_ARB else 0), None])
        for _, part, bushing, pos, frame in self.bushings:
            cols.append(_bushing_load(m, snapshots["qpos"], snapshots["qvel"], part, bushing, pos, frame))
        return np.concatenate(cols, axis=1) if cols else np.zeros((n, 0))

    def _snapshot(self, d, store, k):
        store["cfrc_int"][k] = d.cfrc_int
        store["xpos"][k] = d.xpos
        store["xmat"][k] = d.xmat.reshape(-1, 3, 3)
        store["subtree_com"][k] = d.subtree_com
        store["efc_force"][k] = d.efc_force[:store["efc_force"].shape[1]]
        store["ten_length"][k] = d.ten_length
        store["ten_velocity"][k] = d.ten_velocity
        store["lk"][k] = self.lk_f
        store["qpos"][k] = d.qpos
        store["qvel"][k] = d.qvel

    def _store(self, n):
        m = self.m
        return {"cfrc_int": np.zeros((n, m.nbody, 6)), "xpos": np.zeros((n, m.nbody, 3)),
                "xmat": np.zeros((n, m.nbody, 3, 3)), "subtree_com": np.zeros((n, m.nbody, 3)),
                "efc_force": np.zeros((n, self._eq_rows()[1])), "ten_length": np.zeros((n, m.ntendon)),
                "ten_velocity": np.zeros((n, m.ntendon)), "lk": np.zeros((n,) + self.lk_f.shape),
                "qpos": np.zeros((n, m.nq)), "qvel": np.zeros((n, m.nv))}

    def values(self, d) -> np.ndarray:
        """The loads of the one state in ``d`` (after mj_rnePostConstraint and the kernel's forces)."""
        store = self._store(1)
        self._snapshot(d, store, 0)
        return self.from_data(store)[0]

    def from_rows(self, qpos, qvel, qacc, ctrl, wheel_wrench) -> dict[str, np.ndarray]:
        """Channels from logged states: arrays (n, nq), (n, nv), (n, nv), (n, nu), (n, corners, 6)."""
        m, d = self.m, self.d
        wheels = [m.body(f"{c}_wheel").id for c in self.corners]
        values = np.zeros((len(qpos), len(self.names)))
        chunk = 1000
        store = self._store(min(chunk, len(qpos)))
        for start in range(0, len(qpos), chunk):
            rows = range(start, min(start + chunk, len(qpos)))
            for k in rows:
                d.qpos[:], d.qvel[:], d.ctrl[:], d.qacc[:] = qpos[k], qvel[k], ctrl[k], qacc[k]
                d.ctrl[self.body_drive] = 0.0
                mujoco.mj_inverse(m, d)
                mujoco.mj_fwdActuation(m, d)
                self.kernel_forces(d)
                d.xfrc_applied[wheels] = wheel_wrench[k]
                mujoco.mj_rnePostConstraint(m, d)
                self._snapshot(d, store, k - start)
            values[rows.start:rows.stop] = self.from_data({k: v[:len(rows)] for k, v in store.items()})
        return {name: values[:, j] for j, (name, _) in enumerate(self.names)}

    def units(self) -> dict[str, str]:
        return dict(self.names)


def _free(part) -> bool:
    j = part.joints
    return len(j) == 4 and j[0].kind == "slide" and j[-1].kind == "ball" and all(x.stiffness == 0 for x in j)


def _joint_point(part):
    """The point whose load a tree joint reports: its ball/hinge centre (a bushing set's centre)."""
    if not part.joints:
        return part.com
    return part.joints[0].pos


def _tree_name(part) -> str:
    """The channel name of a part's connection to its parent."""
    c, _, role = part.name.partition("_")
    return {"lca": f"{c}_lca_inner", "uca": f"{c}_uca_inner", "strut": f"{c}_strut_top", "beam": f"{c}_beam_mount",
            "trailing_link": f"{c}_trailing_link_inner"}.get(
        role, f"{c}_{part.joints[0].name.partition('_')[2]}" if part.joints else f"{c}_spindle")


def _bushing_load(m, qpos, qvel, part, bushing, pos, frame) -> np.ndarray:
    """Force and moment (n, 6) on the part from one of its bushings (deflection x stiffness or table,
    plus deflection rate x damping), in the chassis frame. The part's bushing joints (topology.
    _bushing_joints): slides axial, radial_1, radial_2; hinges about radial_1 (at the radial_2
    elastic centre), about radial_2 (at the radial_1 centre) and about the axis."""
    from ...vehicles.linkage import BUSHING_DIRECTIONS
    j = part.joints
    q = qpos[:, [m.jnt_qposadr[m.joint(x.name).id] for x in j]]
    v = qvel[:, [m.jnt_dofadr[m.joint(x.name).id] for x in j]]
    e = frame[0]
    s = (pos - j[0].pos) @ e
    c2, c1 = (j[3].pos - j[0].pos) @ e, (j[4].pos - j[0].pos) @ e
    lever = np.array([[1, 0, 0, 0, 0, 0], [0, 1, 0, 0, s - c1, 0], [0, 0, 1, -(s - c2), 0, 0],
                      [0, 0, 0, 0, 0, 1], [0, 0, 0, 1, 0, 0], [0, 0, 0, 0, 1, 0]], dtype=float)
    defl, rate = q @ lever.T, v @ lever.T      # axial, radial_1, radial_2, torsional, conical_1, conical_2
    damp = bushing.damping_or_default()
    load = np.zeros_like(defl)
    for k, name in enumerate(BUSHING_DIRECTIONS):
        if k == 3 and j[5].name.endswith("_rotation"):       # a bearing, free about the axis
            continue
        spring = (np.interp(defl[:, k], *np.array(bushing.tables[name]).T) if name in bushing.tables
                  else bushing.stiffness[k] * defl[:, k])
        load[:, k] = -(spring + damp[k] * rate[:, k])
    return np.concatenate([load[:, :3] @ frame, load[:, 3:] @ frame], axis=1)


__all__ = ["JointLoads"]
