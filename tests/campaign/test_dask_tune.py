"""`strato-campaign tune` (python/strato_campaign.py) against the local `strato tune`: every
candidate is a Dask task running `strato tune --evaluate` on a worker and the optimizer state
stays in strato, so tuned.toml and history.csv must be the local tune's bytes, also when a worker
is killed mid-run (the scheduler reruns its task; each result is told once)."""

from __future__ import annotations

import os
import signal
import subprocess
import typing
from pathlib import Path

import strato_campaign
from distributed import Client

from test_dask_campaign import STRATO, TIMEOUT, Cluster

# Two noisy sampled cases of 20 s, BSMC's eight coordinates: 10 candidates per generation.
CAMPAIGN = """\
runs = 2
seed = 5
laws = ["bsmc"]
setups = [{ measurement = "sampled", dt = 0.01, observer = "discrete" }]
[criteria]
after = 1.0
[scenario]
duration = 20.0
plant_max_step = 0.01
[scenario.sensors]
position_std = 0.05
[vary]
"mismatch.m" = { dist = "uniform", low = -0.1, high = 0.1 }
"disturbance.scale" = { dist = "uniform", low = 0.0, high = 2.0 }
[objective]
rms_position = 1.0
rms_attitude = 10.0
"""

ARGS = ("--law", "bsmc", "--budget", "30", "--seed", "4")


def local_tune(config: Path, out: Path) -> tuple[str, str]:
    p = subprocess.run(
        [str(STRATO), "tune", str(config), *ARGS, "--out", str(out), "--quiet"],
        capture_output=True,
        text=True,
        timeout=TIMEOUT,
        check=False,
    )
    assert p.returncode == 0, p.stderr
    return (out / "tuned.toml").read_text(), (out / "history.csv").read_text()


def test_a_dask_tune_with_a_killed_worker_equals_the_local_tune(tmp_path: Path) -> None:
    config = tmp_path / "tune.toml"
    config.write_text(CAMPAIGN)
    want = local_tune(config, tmp_path / "local")
    c = Cluster(tmp_path, workers=2)
    killed: dict[str, typing.Any] = {}
    try:
        pids: dict[str, int] = {}

        def on_result(client: Client, done: int, total: int) -> None:
            if killed:
                return
            if not pids:
                pids.update(client.run(os.getpid))
            busy = [w for w, tasks in client.processing().items() if tasks and w in pids]
            if busy and done < total:
                killed["worker"] = busy[0]
                os.kill(pids[busy[0]], signal.SIGKILL)

        tune = strato_campaign.Tune(config, "bsmc", budget=30, seed=4, strato=STRATO)
        result = strato_campaign.run_tune(tune, tmp_path / "dask", scheduler=c.address, on_result=on_result)
        assert killed, "a worker was killed while it held a candidate"
        assert sum(p.poll() is not None for p in c.workers) == 1, "exactly one worker died"
    finally:
        c.close()
    assert result["evaluated"] == 30 and result["generations"] == 3
    got = ((tmp_path / "dask" / "tuned.toml").read_text(), (tmp_path / "dask" / "history.csv").read_text())
    assert got == want
    assert "held-out: 2 cases" in result["summary"]


def test_the_tune_command_line_refuses_a_missing_file(tmp_path: Path) -> None:
    assert strato_campaign.main(["tune", str(tmp_path / "none.toml"), "--law", "bsmc"]) == 2
