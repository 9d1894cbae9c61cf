"""Throughput of the Dask runner (a benchmark, not a test): cases per second of the 60 s cases of
bench60.toml in native and FMU mode, on a `dask scheduler` with two single-threaded `dask worker`
processes on this machine (the cluster already running: the time from the first task submitted
to the last row written, then end to end including connecting and uploading the files)."""

import os
import sys
import tempfile
import time
from pathlib import Path

import strato_campaign  # the installed package (tests/setup/python.sh)

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(Path(__file__).resolve().parent))
from test_dask_campaign import Cluster  # noqa: E402

config = Path(__file__).resolve().parent / "bench60.toml"
strato = Path(os.environ.get("STRATO", ROOT / "target" / "release" / "strato"))
fmu_dir = Path(os.environ.get("STRATO_FMU_DIR", ROOT / "target" / "campaign-tests" / "fmu"))
repeat = int(os.environ.get("REPEAT", "3"))
with tempfile.TemporaryDirectory() as tmp:
    cluster = Cluster(tmp, workers=2)
    try:
        for mode, kw in [
            ("native", {}),
            ("FMU", {"controller_fmu": fmu_dir / "StratoController.fmu", "plant_fmu": fmu_dir / "StratoAirship.fmu"}),
        ]:
            best = None
            for k in range(repeat):
                out = Path(tmp) / f"{mode}-{k}"
                t0 = time.perf_counter()
                r = strato_campaign.run_campaign(
                    strato_campaign.Campaign(config, strato=strato, **kw), out, scheduler=cluster.address
                )
                total = time.perf_counter() - t0
                if best is None or r["seconds"] < best[0]:
                    best = (r["seconds"], total, r["ran"], r["chunks"])
            s, total, n, chunks = best
            print(
                f"dask {mode}, 2 workers (running cluster, {chunks} chunks): {n} cases in {s:.2f} s = "
                f"{n / s:.2f} cases/s; end to end {total:.2f} s = {n / total:.2f} cases/s"
            )
    finally:
        cluster.close()
