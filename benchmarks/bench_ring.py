"""Step rates of the rigid-ring tire in one run: the simulator with rings on all four wheels, the
bare mj_step of the same ring model, and the simulator with the plain MF tire (the same file).

    python benchmarks/bench_ring.py [--vehicle sedan] [--tire PacejkaBook_Defaults.tir] [--steps 20000] [--timestep 0.002]

The default --timestep is the ring's step, 2 ms (the simulator's own default is 1 ms): its belt
modes on the road (up to 109 Hz for this file) need omega h <= 1.5, 2.2 ms; at 2 ms the free decay
gives the file's modes within 0.01 % and ISO 4138 / ISO 7401 match the plain tire
(tests/test_tire_ring.py).
Bare: the same MJCF stepped with mj_step and no tire callback for its data (for the ring model
that leaves out the sidewall too: the belts are bodies of their own, held to the rims by the
kernel). Prints
steps/s of CPU time (one core), the ratio to the model's own bare mj_step and the real-time
factor; the jobs in turn in each of --repeat rounds, the best round each.
"""
from __future__ import annotations

import argparse
import json
import platform
from pathlib import Path

import mujoco

from vtr_env.sim import Simulator
from vtr_env.vehicles import get_vehicle, override
from rates import best_rates  # benchmarks/rates.py, beside this script

TIRES = Path(__file__).resolve().parents[1] / "tests" / "data" / "tires"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--vehicle", default="sedan")
    ap.add_argument("--tire", default="PacejkaBook_Defaults.tir")
    ap.add_argument("--steps", type=int, default=20000)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--timestep", type=float, default=2e-3, help="physics step [s] (default: the ring's 2 ms)")
    ap.add_argument("--json", help="also write the figures to this file")
    a = ap.parse_args(argv)
    n = a.steps
    sims, bare = {}, {}
    for dyn in ("rigid-ring", "plain"):
        spec = override(get_vehicle(a.vehicle), {"tire": {"model": "mf", "file": str(TIRES / a.tire), "dynamics": dyn}})
        sims[dyn] = Simulator(spec, log_capacity=n * (a.repeat + 2), timestep=a.timestep)
        m = mujoco.MjModel.from_xml_string(sims[dyn].xml)
        m.opt.timestep = a.timestep
        bare[dyn] = (m, mujoco.MjData(m))

    def run_sim(dyn):
        def f():
            sims[dyn].reset(speed=20.0)
            sims[dyn].set_controls(steering_wheel=0.3)
            sims[dyn].step(n)
        return f

    def run_bare(dyn):
        m, d = bare[dyn]

        def f():
            mujoco.mj_resetData(m, d)
            mujoco.mj_step(m, d, nstep=n)
        return f

    jobs = {"bare mj_step, ring model": run_bare("rigid-ring"), "vtr, rigid ring on 4 wheels": run_sim("rigid-ring"),
            "bare mj_step, plain model": run_bare("plain"), "vtr, plain MF": run_sim("plain")}
    for f in jobs.values():           # warm-up
        f()
    r = best_rates(jobs, n, a.repeat)
    m = bare["rigid-ring"][0]
    print(f"vehicle {a.vehicle}, tire {a.tire}: ring model nv={m.nv}, plain nv={bare['plain'][0].nv}, "
          f"timestep {m.opt.timestep} s; {platform.processor() or platform.machine()}, mujoco {mujoco.__version__}")
    print(f"{'':30s} {'steps/s':>10s} {'us/step':>8s} {'x own bare':>10s} {'real-time x':>12s}")
    for k, v in r.items():
        base = r["bare mj_step, ring model"] if "ring" in k else r["bare mj_step, plain model"]
        print(f"{k:30s} {v:10,.0f} {1e6 / v:8.2f} {v / base:10.2f} {v * m.opt.timestep:12.0f}")
    if a.json:
        Path(a.json).write_text(json.dumps({"vehicle": a.vehicle, "tire": a.tire, "rates": r}, indent=2))
    return r


if __name__ == "__main__":
    main()
