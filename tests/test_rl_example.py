"""The RL example (scripts/train_active_suspension.py) in its smoke mode: a few hundred SAC
steps, then passive, skyhook and the policy on one short evaluation road."""
import json
import math
import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("stable_baselines3")

SCRIPT = Path(__file__).resolve().parents[1] / "scripts" / "train_active_suspension.py"


def test_smoke_run_writes_the_comparison(tmp_path):
    out = tmp_path / "rl"
    subprocess.run([sys.executable, str(SCRIPT), "--smoke", "--out", str(out)], check=True, timeout=300,
                   capture_output=True, text=True)
    report = json.loads((out / "comparison.json").read_text())
    ctl = report["controllers"]
    assert set(ctl) == {"passive", "skyhook", "sac"}
    for r in ctl.values():
        for key in ("az_weighted_rms", "az_rms", "wheel_load_fluctuation", "suspension_working_space", "return"):
            assert math.isfinite(r[key])
        assert r["az_rms"] > 0.1 and 0.0 < r["wheel_load_fluctuation"] < 1.0   # a car on a class C road
    # skyhook damps the body against the passive car on the same road (az r.m.s. about -15 %)
    assert ctl["skyhook"]["az_rms"] < 0.95 * ctl["passive"]["az_rms"]
    assert ctl["skyhook"]["return"] > ctl["passive"]["return"]
    assert (out / "model.zip").stat().st_size > 0
    assert "| skyhook |" in (out / "comparison.md").read_text()
