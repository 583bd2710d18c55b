"""Train an active-suspension policy with stable-baselines3 on ``vtr/ActiveSuspension-v0`` and
compare it with the passive car and with skyhook on one fixed evaluation road.

Install the optional extra first: ``pip install -e '.[rl]'`` (stable-baselines3 and torch; on a
machine without a GPU, installing a CPU-only torch wheel first avoids the CUDA packages).

    python scripts/train_active_suspension.py --algo sac --timesteps 60000 --out results/rl
    python scripts/train_active_suspension.py --smoke --out /tmp/rl-smoke      # seconds

Training: ISO 8608 class ``--road-class`` roads (default C) at ``--speed`` (default 60 km/h),
``--train-length`` m each, the road seed drawn afresh for every episode from ``--seed`` (a pool
of ``--train-roads`` roads built once), so the policy cannot learn one profile by heart. The
evaluation road is another seed (``--eval-road-seed``, not in the training pool). The three
controllers drive the same road from the same ``reset(seed=--seed)``:

* passive: zero actuator force (the car's springs and dampers only);
* skyhook: ``controllers.Skyhook`` with c_sky = ``--c-sky`` (Karnopp et al. 1974), as in
  tests/test_envs.py;
* the trained policy, deterministic actions.

The policy sees the environment's task observations only (body vz, roll and pitch rate, the
four travels and travel rates — the signals skyhook uses), divided by fixed physical scales
(``OBS_SCALE``), and is trained on the environment's reward times 1/dt (per-second rather than
per-step units, so that rewards are O(1) against SAC's entropy term). The reported returns are
the environment's own (unscaled) episode returns.

Writes ``--out``/model.zip, ``comparison.json`` and ``comparison.md``: ISO 2631-1 Wk-weighted
body vertical acceleration r.m.s., unweighted az r.m.s., mean wheel-load fluctuation
std(Fz)/mean(Fz), largest suspension working space (peak-to-peak travel) and return per
controller, with the training time.
"""
from __future__ import annotations

import argparse
import json
import math
import time
from pathlib import Path

import gymnasium as gym
import numpy as np

import vtr_env  # noqa: F401  (registers the environments)
from controllers import Skyhook

ENV_ID = "vtr/ActiveSuspension-v0"
# task observations: vz, roll_rate, pitch_rate, travel x4, travel_rate x4 -> O(1) after scaling
OBS_SCALE = np.array([0.2, 0.5, 0.5] + [0.03] * 4 + [0.5] * 4)


class TaskObservation(gym.Wrapper):
    """The task observations of an ActiveSuspension env divided by ``OBS_SCALE``, the reward
    times ``reward_scale``; with several ``roads`` (made envs over different road seeds) each
    reset drives a randomly chosen one."""

    def __init__(self, roads: list[gym.Env], reward_scale: float = 1.0):
        super().__init__(roads[0])
        self.roads, self.reward_scale = roads, reward_scale
        self.n_task = len(roads[0].unwrapped.task_obs_names)
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, shape=(self.n_task,), dtype=np.float32)
        self._pick = np.random.default_rng(0)

    def _task(self, obs):
        return (obs[-self.n_task:] / OBS_SCALE).astype(np.float32)

    def reset(self, *, seed=None, options=None):
        if seed is not None:
            self._pick = np.random.default_rng(seed)
        self.env = self.roads[int(self._pick.integers(len(self.roads)))]
        obs, info = self.env.reset(seed=seed, options=options)
        return self._task(obs), info

    def step(self, action):
        obs, reward, terminated, truncated, info = self.env.step(action)
        return self._task(obs), float(reward) * self.reward_scale, terminated, truncated, info

    def close(self):
        for env in self.roads:
            env.close()


def make_env(args, road_seed: float, length: float) -> gym.Env:
    return gym.make(ENV_ID, road_class=float(args.road_class), speed=args.speed / 3.6, length=length,
                    seed=float(road_seed))


def evaluate(env: gym.Env, policy, seed: int) -> dict:
    """One episode with ``policy(u, obs) -> action``; the env's metrics and return."""
    obs, _ = env.reset(seed=seed)
    u = env.unwrapped
    done, total = False, 0.0
    while not done:
        obs, r, term, trunc, info = env.step(np.asarray(policy(u, obs), dtype=np.float32))
        total += r
        done = term or trunc
    m = info["metrics"]
    corners = ("fl", "fr", "rl", "rr")
    return {"az_weighted_rms": m["az_weighted_rms"], "az_rms": m["az_rms"],
            "wheel_load_fluctuation": float(np.mean([m[f"wheel_load_fluctuation_{c}"] for c in corners])),
            "suspension_working_space": float(max(m[f"suspension_working_space_{c}"] for c in corners)),
            "return": float(total), "terminated": bool(term)}


def main(argv=None) -> dict:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--algo", choices=("sac", "ppo"), default="sac")
    p.add_argument("--timesteps", type=int, default=60_000, help="training environment steps (100 Hz)")
    p.add_argument("--seed", type=int, default=0, help="training and reset seed")
    p.add_argument("--out", type=Path, default=Path("results/rl-active-suspension"))
    p.add_argument("--road-class", type=int, default=2, help="ISO 8608 class index, 0 = A ... 7 = H")
    p.add_argument("--speed", type=float, default=60.0, help="km/h")
    p.add_argument("--train-length", type=float, default=200.0, help="m per training episode")
    p.add_argument("--train-roads", type=int, default=4, help="training road seeds 1..N")
    p.add_argument("--eval-length", type=float, default=400.0, help="m")
    p.add_argument("--eval-road-seed", type=int, default=101)
    p.add_argument("--c-sky", type=float, default=6000.0, help="skyhook damping [N s/m]")
    p.add_argument("--smoke", action="store_true", help="a few hundred steps, short roads (a test of the script)")
    args = p.parse_args(argv)
    if args.smoke:
        args.timesteps, args.train_length, args.eval_length, args.train_roads = 300, 40.0, 60.0, 1

    import torch
    from stable_baselines3 import PPO, SAC
    torch.set_num_threads(1)

    args.out.mkdir(parents=True, exist_ok=True)
    train = TaskObservation([make_env(args, s, args.train_length) for s in range(1, args.train_roads + 1)])
    train.reward_scale = 1.0 / train.unwrapped.dt
    if args.algo == "sac":
        kw = dict(learning_starts=min(5000, args.timesteps // 10), batch_size=256, buffer_size=max(args.timesteps, 1000))
        model = SAC("MlpPolicy", train, seed=args.seed, verbose=0, device="cpu", **kw)
    else:
        model = PPO("MlpPolicy", train, seed=args.seed, verbose=0, device="cpu",
                    n_steps=min(2048, max(64, args.timesteps)), batch_size=64)
    t0 = time.perf_counter()
    model.learn(total_timesteps=args.timesteps)
    train_time = time.perf_counter() - t0
    model.save(args.out / "model.zip")
    train.close()

    env = make_env(args, args.eval_road_seed, args.eval_length)
    u = env.unwrapped
    sky = Skyhook(u.corner_x, u.corner_y, c_sky=args.c_sky, max_force=u.max_force)
    n = len(u.task_obs_names)

    def skyhook(u, obs):
        o = obs[-n:]
        return sky(o[0], o[1], o[2], o[7:11]) / u.max_force

    def learnt(u, obs):
        return model.predict((obs[-n:] / OBS_SCALE).astype(np.float32), deterministic=True)[0]

    results = {name: evaluate(env, pol, args.seed) for name, pol in
               (("passive", lambda u, obs: np.zeros(4)), ("skyhook", skyhook), (args.algo, learnt))}
    env.close()
    report = {"algo": args.algo, "timesteps": args.timesteps, "train_time_s": train_time, "seed": args.seed,
              "road_class": "ABCDEFGH"[args.road_class], "speed_kmh": args.speed, "eval_road_seed": args.eval_road_seed,
              "eval_length_m": args.eval_length, "controllers": results}
    (args.out / "comparison.json").write_text(json.dumps(report, indent=2))
    cols = ("az_weighted_rms", "az_rms", "wheel_load_fluctuation", "suspension_working_space", "return")
    lines = [f"# Active suspension: {args.algo} ({args.timesteps} steps, {train_time:.0f} s) vs passive and skyhook",
             "", f"ISO 8608 class {report['road_class']}, {args.speed:g} km/h, road seed {args.eval_road_seed}, "
             f"{args.eval_length:g} m, reset seed {args.seed}.", "",
             "| controller | az Wk r.m.s. [m/s^2] | az r.m.s. [m/s^2] | wheel-load fluct. [-] | max working space [m] | return |",
             "|---|---|---|---|---|---|"]
    for name, r in results.items():
        lines.append(f"| {name} | " + " | ".join(f"{r[c]:.4g}" for c in cols) + " |")
    (args.out / "comparison.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    assert all(math.isfinite(r[c]) for r in results.values() for c in cols)
    return report


if __name__ == "__main__":
    main()
