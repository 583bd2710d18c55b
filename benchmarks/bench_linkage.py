"""Step rates of the linkage suspension in one run: the simulator with the multibody linkages,
the simulator with the K&C table fitted to them on the K&C rig, and the bare mj_step of the
linkage model (no tire callback), all with the vehicle's MF tire.

    python benchmarks/bench_linkage.py [--vehicle hmmwv] [--steps 10000] [--repeat 3] [--timestep 0.001]

Prints steps/s of this process's CPU time (one core), the ratio to the linkage model's bare
mj_step and the real-time factor at the simulator's step; the jobs in turn in each of --repeat rounds,
the best round each.
"""
from __future__ import annotations

import argparse
import json
import platform

import mujoco

from vtr_env.run import with_suspension
from vtr_env.sim import Simulator
from vtr_env.vehicles import get_vehicle
from rates import best_rates  # benchmarks/rates.py, beside this script


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--vehicle", default="hmmwv")
    ap.add_argument("--steps", type=int, default=10000)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--timestep", type=float, default=1e-3, help="physics step [s] (handling is converged at 2 ms: "
                                                                  "vtr run --timestep, README)")
    ap.add_argument("--json", help="also write the figures to this file")
    a = ap.parse_args(argv)
    n = a.steps
    spec = get_vehicle(a.vehicle)
    sims = {s: Simulator(with_suspension(spec, s), log_capacity=n * (a.repeat + 2), timestep=a.timestep)
            for s in ("linkage", "kc-table")}
    m = mujoco.MjModel.from_xml_string(sims["linkage"].xml)
    m.opt.timestep = a.timestep
    d = mujoco.MjData(m)

    def run_sim(s):
        def f():
            sims[s].reset(speed=20.0)
            sims[s].set_controls(steering_wheel=0.3)
            sims[s].step(n)
        return f

    def bare():
        mujoco.mj_resetData(m, d)
        d.qpos[:] = sims["linkage"].data.qpos
        mujoco.mj_step(m, d, nstep=n)

    jobs = {"bare mj_step, linkage model": bare, "vtr, linkage": run_sim("linkage"), "vtr, fitted K&C table": run_sim("kc-table")}
    for f in jobs.values():
        f()
    r = best_rates(jobs, n, a.repeat)
    dt = m.opt.timestep
    print(f"vehicle {a.vehicle}: linkage model nv={m.nv}, neq={m.neq}, K&C-table nv={sims['kc-table'].model.nv}, "
          f"timestep {dt} s; {platform.processor() or platform.machine()}, mujoco {mujoco.__version__}")
    print(f"{'':30s} {'steps/s':>10s} {'us/step':>8s} {'x bare':>8s} {'real-time x':>12s}")
    for k, v in r.items():
        print(f"{k:30s} {v:10,.0f} {1e6 / v:8.2f} {v / r['bare mj_step, linkage model']:8.2f} {v * dt:12.0f}")
    if a.json:
        with open(a.json, "w") as fh:
            json.dump({k: {"steps_per_s": v, "real_time_factor": v * dt} for k, v in r.items()}, fh, indent=2)


if __name__ == "__main__":
    main()
