"""The benchmarks' one way to measure step rates."""
from __future__ import annotations

import time


def best_rate(fn, steps: int, repeat: int) -> float:
    """Steps per second of this process's CPU time (other load on a shared machine does not count),
    the best of ``repeat`` calls of ``fn`` (which runs ``steps`` steps)."""
    return best_rates({"": fn}, steps, repeat)[""]


def best_rates(jobs: dict, steps: int, repeat: int) -> dict:
    """``best_rate`` of each job, the jobs taken in turn in each of the ``repeat`` rounds, so that a
    change of the (shared, virtual) machine's speed during the run affects them alike and their
    ratios stay meaningful."""
    best = dict.fromkeys(jobs, 0.0)
    for _ in range(repeat):
        for name, fn in jobs.items():
            t = time.process_time()
            fn()
            best[name] = max(best[name], steps / (time.process_time() - t))
    return best
