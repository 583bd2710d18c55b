"""Environment steps per second at 100 Hz control / 1 kHz physics against the raw physics rate.

The environment's own simulator stepped bare (``sim.step(10)``, same model, road and state)
is the physics reference; blocks of environment steps and of bare physics steps alternate
(each from a fresh episode), and the best block of each counts, so that other load on the
machine affects both alike. Vectorised: two environments, Sync and Async.

    python benchmarks/bench_env.py [--steps 3000]
"""
from __future__ import annotations

import argparse
import time

import gymnasium as gym
import numpy as np

import vtr_env  # noqa: F401  (registers the environments)

ENVS = {"vtr/PathFollowing-v0": {}, "vtr/ActiveSuspension-v0": {}}     # their defaults


def single(env_id, kwargs, steps, repeats=7):
    """(env steps/s, bare physics control steps/s): the best of ``repeats`` blocks each; resets
    (when an episode ends) happen between timed steps, not inside them."""
    env = gym.make(env_id, **kwargs)
    env.reset(seed=0)
    action = np.zeros(env.action_space.shape, dtype=np.float32)
    sim = env.unwrapped.sim
    block = max(1, steps // repeats)
    env_best = phys_best = 0.0
    for _ in range(repeats):
        spent = 0.0
        for _ in range(block):
            t = time.perf_counter()
            _, _, term, trunc, _ = env.step(action)
            spent += time.perf_counter() - t
            if term or trunc:
                env.reset()
        env_best = max(env_best, block / spent)
        t = time.perf_counter()
        for _ in range(block):
            sim.step(10)
        phys_best = max(phys_best, block / (time.perf_counter() - t))
        env.reset()
    env.close()
    return env_best, phys_best


def vectorised(env_id, kwargs, steps, vector):
    env = vector([lambda: gym.make(env_id, **kwargs) for _ in range(2)])
    env.reset(seed=0)
    action = np.zeros(env.action_space.shape, dtype=np.float32)
    n = max(1, steps // 2)
    t = time.perf_counter()
    for _ in range(n):
        env.step(action)                               # vector envs reset finished episodes themselves
    rate = 2 * n / (time.perf_counter() - t)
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
