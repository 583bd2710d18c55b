"""Two models of one vehicle (issue 15): the HMMWV's multibody linkages and the K&C table fitted to
them on the K&C rig give the same ISO 4138 and ISO 7401 metrics within a few percent; the
quasi-static load cases tabulate every joint's peak load."""
from __future__ import annotations

import mujoco
import numpy as np
import pytest

from vtr_env.kc import KC
from vtr_env.kc.loadcases import CASES, loadcases
from vtr_env.run import with_suspension
from vtr_env.sim.simulator import Simulator
from vtr_env.vehicles import get_vehicle


@pytest.mark.slow
@pytest.mark.parametrize("vehicle", ["hmmwv", "e90", "chrono_sedan"])
def test_linkage_and_fitted_kc_table_give_the_same_iso4138_and_iso7401_metrics(vehicle):
    """ISO 7401 step steer (80 km/h, 4 m/s^2) and ISO 4138 constant speed (ramp to 4 m/s^2).
    Neither car has bushings, so the two models differ only by what the table leaves out: the
    links' own inertia and mass split (the table lumps half the arms into the unsprung mass),
    the wheel-centre's fore-aft path and the anti-features (the table's corners move vertically:
    no jacking from longitudinal forces), the real steering axis (caster, kingpin inclination)
    and the rack's coupling of the two front wheels' toe with travel."""
    from vtr_env.scenarios import StepSteer, SteadyStateCircle
    spec = get_vehicle(vehicle)
    m = {}
    for suspension in ("linkage", "kc-table"):
        s = with_suspension(spec, suspension)
        m[suspension] = {**StepSteer().run(Simulator(s)).metrics,
                         **SteadyStateCircle.from_params({"stop_lateral_acceleration": 4.0}).run(Simulator(s)).metrics}
    for key, rel in (("yaw_rate_gain", 0.02), ("lateral_acceleration_gain", 0.02), ("yaw_rate_response_time", 0.05),
                     ("lateral_acceleration_response_time", 0.05), ("steering_wheel_angle_gradient_deg_per_g", 0.03),
                     ("roll_gradient_deg_per_g", 0.05)):
        assert m["kc-table"][key] == pytest.approx(m["linkage"][key], rel=rel), key


def test_the_e90_rests_at_design_height_on_its_linkages():
    """The passenger-car set (Chrono's BMW E90 hardpoints): the springs' static preloads hold the
    car at design height (body drift below 0.1 mm in 2 s, brakes on) with every loop closure within
    0.1 mm (MuJoCo's equality constraints are soft), the spring lengths at design
    are Chrono's design lengths (0.4829 m front strut, 0.2754 m rear: the hardpoints are read right)."""
    spec = with_suspension(get_vehicle("e90"), "linkage")
    sim = Simulator(spec)
    z0 = sim.data.qpos[2]
    sim.set_controls(brake=1.0)
    sim.step(2000)
    assert abs(sim.data.qpos[2] - z0) < 1e-4
    d = sim.data      # MuJoCo's soft loop closures (connect, link lengths) hold under the static load
    eq = d.efc_type[:d.nefc] == mujoco.mjtConstraint.mjCNSTR_EQUALITY
    assert eq.sum() >= 8 and np.abs(d.efc_pos[:d.nefc][eq]).max() < 1e-4
    kc = KC(spec)
    assert kc.element_length(kc.design, "spring", "fl") == pytest.approx(0.482914056, abs=1e-6)
    assert kc.element_length(kc.design, "spring", "rl") == pytest.approx(0.275364585, abs=1e-6)


def test_load_cases_tabulate_the_peak_joint_loads():
    """3 g bump: the spring and the bump stop (on the damper) take the tripled wheel load; under
    1 g braking and 1 g cornering the arms' chassis pivots carry most of the wheel's longitudinal
    and lateral force (the rest goes through the spring, damper and tie rod). Every channel's
    peak is the largest of its four cases."""
    from vtr_env.model.linkages.topology import static_wheel_loads
    kc = KC(get_vehicle("hmmwv"))
    fz0 = static_wheel_loads(kc.spec)[0]
    r = loadcases(kc)
    assert set(r["cases"]) == set(CASES) and not r["failed"]
    bump = r["cases"]["3g-bump"]
    design = kc.joint_loads(kc.design)
    assert bump["load.fl_spring.F"] + bump["load.fl_damper.F"] > 2.5 * design["load.fl_spring.F"]
    assert design["load.fl_damper.F"] == pytest.approx(0.0, abs=1e-6)     # static: the damper carries nothing
    assert bump["load.fl_damper.F"] > 0.1 * fz0                             # at 3 g the bump stop has engaged
    for case, k in (("1g-braking", "Fx"), ("1g-cornering", "Fy")):
        arms = r["cases"][case][f"load.fl_lca_inner.{k}"] + r["cases"][case][f"load.fl_uca_inner.{k}"]
        assert abs(arms) > 0.7 * fz0, case
    for channel, (case, value) in r["peak"].items():
        assert abs(value) == max(abs(r["cases"][c][channel]) for c in CASES)


def test_vtr_kc_writes_the_report_and_a_loadable_kc_table(tmp_path, capsys):
    """`vtr kc`: curves with units in the CSV header and the Parquet metadata, figures with units,
    the plot sheet, and a kc_table.toml that loads as a vehicle spec with the K&C-table
    suspension; a vehicle without hardpoints and a bad --suspension are one-line errors (exit 2)."""
    import json

    import pyarrow.parquet as pq

    from vtr_env.cli import main
    from vtr_env.vehicles import load_vehicle
    out = tmp_path / "kc"
    assert main(["kc", "--vehicle", "hmmwv", "--out", str(out)]) == 0
    for name in ("bump", "roll", "steer"):
        assert (out / f"{name}.csv").read_text().startswith('"')
        fields = pq.read_schema(out / f"{name}.parquet")
        assert all(f.metadata and b"unit" in f.metadata for f in fields)
    figures = json.loads((out / "kc.json").read_text())["figures"]
    assert figures["roll_stiffness_front"]["unit"] == "N m/rad" and figures["roll_stiffness_front"]["value"] > 0
    assert (out / "kc.png").stat().st_size > 10_000
    fitted = load_vehicle(out / "kc_table.toml")
    assert fitted.suspension == "kc-table" and fitted.front.linkage is None
    assert fitted.front.kinematics.camber != [0.0]
    capsys.readouterr()
    assert main(["kc", "--vehicle", "sedan", "--out", str(tmp_path / "no")]) == 2
    err = capsys.readouterr().err.strip()
    assert "[front.linkage]" in err and "\n" not in err
    assert main(["run", "step-steer", "--vehicle", "sedan", "--suspension", "linkage", "--out", str(tmp_path / "r")]) == 2
    err = capsys.readouterr().err.strip()
    assert "--suspension linkage" in err and "\n" not in err
