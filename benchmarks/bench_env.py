"""Environment steps per second at 100 Hz control / 1 kHz physics against the raw physics rate.

The environment's own simulator stepped bare (``sim.step(10)``, same model, road and state)
is the physics reference; blocks of environment steps and of bare physics steps alternate,
and the best block of each counts, so that other load on the machine affects both alike.

    python benchmarks/bench_env.py [--steps 3000]
"""
from __future__ import annotations

import argparse
import time

import gymnasium as gym
import numpy as np

import vtr_env  # noqa: F401  (registers the environments)

ENVS = {"vtr/PathFollowing-v0": {"max_time": 600.0}, "vtr/ActiveSuspension-v0": {"length": 3000.0}}


def best_rate(step, n, repeats=7):
    """Calls per second of ``step`` (best of ``repeats`` blocks of n calls)."""
    best = 0.0
    for _ in range(repeats):
        t = time.perf_counter()
        for _ in range(n):
            step()
        best = max(best, n / (time.perf_counter() - t))
    return best


def single(env_id, kwargs, steps):
    env = gym.make(env_id, **kwargs)
    env.reset(seed=0)
    action = np.zeros(env.action_space.shape, dtype=np.float32)
    sim = env.unwrapped.sim
    block = max(1, steps // 10)
    env_rate = phys_rate = 0.0
    for _ in range(5):                             # alternate: env block, physics block
        env_rate = max(env_rate, best_rate(lambda: env.step(action), block, 1))
        phys_rate = max(phys_rate, best_rate(lambda: sim.step(10), block, 1))
    env.close()
    return env_rate, phys_rate


def vectorised(env_id, kwargs, steps, vector):
    env = vector([lambda: gym.make(env_id, **kwargs) for _ in range(2)])
    env.reset(seed=0)
    action = np.zeros(env.action_space.shape, dtype=np.float32)
    rate = best_rate(lambda: env.step(action), max(1, steps // 10), 5) * 2
    env.close()
    return rate


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--steps", type=int, default=3000)
    a = ap.parse_args(argv)
    for env_id, kwargs in ENVS.items():
        env_rate, phys_rate = single(env_id, kwargs, a.steps)
        print(f"{env_id:26s} physics {phys_rate:8,.0f}/s  env {env_rate:8,.0f}/s  "
              f"({(phys_rate / env_rate - 1) * 100:4.1f} % on top of the physics)")
        for name, vec in (("Sync", gym.vector.SyncVectorEnv), ("Async", gym.vector.AsyncVectorEnv)):
            print(f"{'':26s} {name:5s} x2 {vectorised(env_id, kwargs, a.steps, vec):8,.0f} env steps/s")


if __name__ == "__main__":
    main()
