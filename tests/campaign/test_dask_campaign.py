"""The Dask campaign (python/strato_campaign.py) against the native `strato campaign`. Each Dask
task runs a chunk of cases with the strato binary, so the rows are the native rows by
construction: cases.csv must equal the native file byte for byte (sorted by case index), in
native mode for the documented example campaign, after a worker is killed mid-run, after a
resume, and in FMU mode (the packaged FMUs, and a plant FMU whose variables carry other names)
for the cases both can express, diverged ones and other sample times included. The cluster is a
`dask scheduler` and `dask worker` processes on loopback, started in an empty folder without this
repository on their path. The module under test is the installed package (pip install ./python,
as tests/setup/python.sh does), which must be the checkout's file."""

from __future__ import annotations

import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time
import typing
import zipfile
from collections.abc import Iterator
from pathlib import Path

import pytest
import strato_campaign
from distributed import Client

ROOT = Path(__file__).resolve().parents[2]
HERE = Path(__file__).resolve().parent

STRATO = Path(os.environ.get("STRATO", ROOT / "target" / "release" / "strato"))
FMU_DIR = Path(os.environ.get("STRATO_FMU_DIR", ROOT / "target" / "fmu"))
CTRL, SHIP = FMU_DIR / "StratoController.fmu", FMU_DIR / "StratoAirship.fmu"
BIN = Path(sys.executable).parent

# Sampled cases both modes express: both observers at 100 Hz, measurement noise, plant
# mismatch, initial offsets and actuator limits (no continuous setup, no disturbance scaling),
# starting on the helix so that the discrete observer's cases pass and the ESO's at 100 Hz fail;
# the plant's RK4 substep (5 ms) differs from the controller's (1 ms).
SAMPLED = """\
runs = 12
seed = 11
laws = ["bnftsmc", "bsmc"]
setups = [
  { measurement = "sampled", dt = 0.01, observer = "discrete" },
  { measurement = "sampled", dt = 0.01, observer = "eso" },
]
[criteria]
after = 10.0
[scenario]
duration = 20.0
plant_max_step = 0.005
[scenario.initial]
position = [0.0, 500.0, -20000.0]
velocity = [5.0, 0.0, -1.0]
[vary]
"mismatch.m" = { dist = "uniform", low = -0.1, high = 0.1 }
"mismatch.Jz" = { dist = "uniform", low = -0.2, high = 0.2 }
"noise.x" = { dist = "uniform", low = 0.0, high = 0.01 }
"noise.psi" = { dist = "uniform", low = 0.0, high = 0.001 }
"offset.x" = { dist = "normal", mean = 0.0, std = 2.0 }
"offset.u" = { dist = "uniform", low = -0.5, high = 0.5 }
"limits.scale" = { dist = "uniform", low = 0.5, high = 1.5 }
"""


# Every subprocess of these tests ends within this (the longest, a native campaign, takes seconds).
TIMEOUT = 300


def strato(*args: str | Path, check: bool = True) -> subprocess.CompletedProcess[str]:
    p = subprocess.run([str(STRATO), *map(str, args)], capture_output=True, text=True, timeout=TIMEOUT, check=False)
    if check:
        assert p.returncode == 0, p.stderr
    return p


def native(config: Path, out: Path, *extra: str) -> Path:
    strato("campaign", config, "--out", out, "--jobs", "2", *extra)
    return Path(out) / "cases.csv"


def example(tmp: Path) -> Path:
    """The example of `strato campaign --print-example`, shortened to 24 cases of 30 s."""
    text = strato("campaign", "--print-example").stdout
    short = (
        text.replace("runs = 200\n", "runs = 24\n")
        .replace("duration = 120.0\n", "duration = 30.0\n")
        .replace("after = 60.0 ", "after = 20.0 ")
    )
    assert short.count("\n") == text.count("\n"), "the example changed: update this shortening"
    assert "runs = 24" in short and "duration = 30.0" in short and "after = 20.0" in short, "the example changed"
    path = Path(tmp) / "example.toml"
    path.write_text(short)
    return path


def case_of(line: str) -> str:
    return line.split(",", 1)[0]


def sorted_rows(path: Path) -> list[str]:
    """cases.csv with its rows sorted by case index (the header first)."""
    lines = Path(path).read_text().splitlines(keepends=True)
    return lines[:1] + sorted(lines[1:], key=lambda line: int(case_of(line)))


def assert_same_csv(got: Path, want: Path) -> None:
    g, w = sorted_rows(got), sorted_rows(want)
    assert g[0] == w[0], "headers differ"
    assert [case_of(x) for x in g] == [case_of(x) for x in w], "other cases, or a case twice"
    for a, b in zip(g, w, strict=True):
        assert a == b, f"case {b.split(',', 1)[0]}:\n dask   {a}\n native {b}"
    assert Path(got).read_bytes() == Path(want).read_bytes()


class Cluster:
    """`dask scheduler` and single-threaded `dask worker` processes (no nanny, so that killing
    one really loses it) in an empty folder, with an environment that knows nothing of strato."""

    def __init__(self, tmp: Path, workers: int = 2) -> None:
        self.dir = Path(tmp) / "cluster"
        self.dir.mkdir()
        self.procs: list[subprocess.Popen[bytes]] = []
        self.logs: list[typing.IO[str]] = []
        self.env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "STRATO", "STRATO_FMU_DIR")}
        self.env["PATH"] = "/usr/bin:/bin"
        sched_file = self.dir / "scheduler.json"
        self.procs.append(self._start("scheduler", "--port", "0", "--no-dashboard", "--scheduler-file", sched_file))
        for _ in range(300):
            if sched_file.exists() and sched_file.stat().st_size > 0:
                break
            time.sleep(0.1)
        self.address = json.loads(sched_file.read_text())["address"]
        args = ("--nthreads", "1", "--no-nanny", "--no-dashboard", "--local-directory", self.dir)
        self.workers = [self._start("worker", self.address, *args) for _ in range(workers)]
        self.procs += self.workers
        with Client(self.address, timeout="30s") as c:
            c.wait_for_workers(workers, timeout=60)

    def _start(self, what: str, *args: str | Path) -> subprocess.Popen[bytes]:
        log = (self.dir / f"{what}-{len(self.procs)}.log").open("w")
        self.logs.append(log)  # closed in close(), after the process
        return subprocess.Popen(
            [str(BIN / "dask"), what, *map(str, args)], cwd=self.dir, env=self.env, stdout=log, stderr=subprocess.STDOUT
        )

    def close(self) -> None:
        # The scheduler stops its workers and itself (quicker than a signal each).
        try:
            with Client(self.address, timeout="10s") as c:
                c.shutdown()
        except (OSError, TimeoutError):
            pass
        for p in self.procs:
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait(timeout=20)
        for log in self.logs:
            log.close()


@pytest.fixture(scope="module")
def cluster(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Cluster]:
    c = Cluster(tmp_path_factory.mktemp("dask"))
    yield c
    c.close()


@pytest.fixture(scope="module")
def sampled(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    tmp = tmp_path_factory.mktemp("sampled")
    config = tmp / "sampled.toml"
    config.write_text(SAMPLED)
    return config, native(config, tmp / "native")


@pytest.fixture(scope="session", autouse=True)
def built() -> None:
    assert STRATO.is_file(), f"{STRATO} missing: cargo build --release -p strato-cli"
    for f in (CTRL, SHIP):
        assert f.is_file(), f"{f} missing: package-fmus"


def test_the_example_campaign_equals_the_native_one(cluster: Cluster, tmp_path: Path) -> None:
    config = example(tmp_path)
    want = native(config, tmp_path / "native")
    result = strato_campaign.run_campaign(
        strato_campaign.Campaign(config, strato=STRATO), tmp_path / "dask", scheduler=cluster.address
    )
    assert_same_csv(tmp_path / "dask" / "cases.csv", want)
    assert result["ran"] == result["appended"] == 24, "every row written once"
    assert result["chunks"] > 2, "more than one chunk per worker"
    # The comparison must exercise what the example declares: the continuous analysis beside
    # both sampled observers, both laws, the sensor noise (true / datasheet) and disturbance
    # scaling drawn per case.
    lines = Path(want).read_text().splitlines()
    header = lines[0].split(",")
    rows = [line.split(",") for line in lines[1:]]
    col = {n: i for i, n in enumerate(header)}
    assert {(r[col["measurement"]], r[col["observer"]]) for r in rows} == {
        ("continuous", "eso"),
        ("sampled", "discrete"),
        ("sampled", "eso"),
    }
    assert {r[col["law"]] for r in rows} == {"bnftsmc", "bsmc"}
    assert len({r[col["sensors.position_scale"]] for r in rows}) == 24
    assert len({r[col["disturbance.scale"]] for r in rows}) == 24

    # summary.txt is strato's, from the CSV: the native one but for the throughput line.
    def summary(d: Path) -> list[str]:
        return [x for x in (d / "summary.txt").read_text().splitlines() if not x.startswith("throughput:")]

    assert summary(tmp_path / "dask") == summary(tmp_path / "native")
    assert re.search(
        r"throughput: 24 cases in [0-9.]+ s on 2 Dask workers \(2 threads\) = [0-9.]+ cases per second",
        (tmp_path / "dask" / "summary.txt").read_text(),
    )
    assert "<h1>Strato robustness campaign</h1>" in (tmp_path / "dask" / "report.html").read_text()


def test_the_workers_need_no_checkout(cluster: Cluster) -> None:
    """The workers run where neither this repository nor a strato binary is on any path: the
    client uploads the binary, the campaign file, the FMUs and the module itself (the workers
    run the uploaded module, not a copy installed beside dask)."""

    def where(dask_worker: typing.Any) -> tuple[str | None, bool, bool]:  # noqa: ANN401 (a distributed Worker)
        checkout = any(Path(p).name == "python" and (Path(p) / "strato_campaign.py").exists() for p in sys.path)
        module = sys.modules.get("strato_campaign")
        uploaded = module is not None and Path(module.__file__ or "").parent == Path(dask_worker.local_directory)
        return shutil.which("strato"), checkout, uploaded

    with Client(cluster.address, timeout="30s") as c:
        name, _ = strato_campaign.install_files(c, {"config.toml": b""})
        seen = c.run(where)
        strato_campaign.remove_files(c, name)
    assert set(seen.values()) == {(None, False, True)}, seen


def test_the_package_is_installed_from_this_checkout() -> None:
    """The tests import the installed package (pip install ./python); it is this checkout's
    module, with the console entry point next to python."""
    installed = Path(strato_campaign.__file__)
    assert installed.parent != ROOT / "python", "imported from the checkout: install the package"
    assert installed.read_bytes() == (ROOT / "python" / "strato_campaign.py").read_bytes(), "stale install"
    assert (BIN / "strato-campaign").is_file()


def test_a_worker_killed_mid_run_loses_no_row_and_duplicates_none(tmp_path: Path) -> None:
    """SIGKILL one of two workers while it runs a chunk: the scheduler gives that chunk to the
    other worker, and the client still writes each row exactly once."""
    config = example(tmp_path)
    want = native(config, tmp_path / "native")
    c = Cluster(tmp_path, workers=2)
    killed: dict[str, typing.Any] = {}
    try:
        pids: dict[str, int] = {}

        def on_chunk(client: Client, done: int, total: int) -> None:
            if killed:
                return
            if not pids:
                pids.update(client.run(os.getpid))
            busy = [w for w, tasks in client.processing().items() if tasks and w in pids]
            if busy and done < total:
                victim = busy[0]
                killed["worker"], killed["tasks"], killed["done"] = victim, list(client.processing()[victim]), done
                os.kill(pids[victim], signal.SIGKILL)

        result = strato_campaign.run_campaign(
            strato_campaign.Campaign(config, strato=STRATO),
            tmp_path / "dask",
            scheduler=c.address,
            chunk=1,
            on_chunk=on_chunk,
        )
        assert killed and killed["tasks"], "a worker was killed while it ran a chunk"
        assert killed["done"] < 24
        assert sum(p.poll() is not None for p in c.workers) == 1, "exactly one worker died"
    finally:
        c.close()
    assert result["appended"] == 24, "each row written exactly once"
    assert_same_csv(tmp_path / "dask" / "cases.csv", want)


def test_resume_redoes_only_the_missing_cases(cluster: Cluster, tmp_path: Path) -> None:
    """A CSV cut after 7 rows, the last one torn: the kept rows are not recomputed (a marked one
    survives), the missing cases are, and the file is the native one."""
    config = example(tmp_path)
    want = native(config, tmp_path / "native")
    lines = Path(want).read_text().splitlines(keepends=True)
    kept = lines[:8]
    reason = lines[0].split(",").index("reason")
    marked = kept[3].split(",")
    marked[reason] = "kept-by-resume"  # proves that case 2 was not recomputed
    kept[3] = ",".join(marked)
    out = tmp_path / "resume"
    out.mkdir()
    (out / "cases.csv").write_text("".join(kept) + lines[8][: len(lines[8]) // 2])
    result = strato_campaign.run_campaign(
        strato_campaign.Campaign(config, strato=STRATO), out, scheduler=cluster.address
    )
    assert result["ran"] == result["appended"] == 17
    got = (out / "cases.csv").read_text().splitlines(keepends=True)
    assert got[3] == kept[3]
    assert got[:3] + got[4:] == lines[:3] + lines[4:]


def test_a_hung_chunk_stops_at_its_timeout(cluster: Cluster, tmp_path: Path) -> None:
    """Every strato process of a task has a timeout: 24 cases of 30 s (about a second of
    compute) in one chunk cannot finish in 0.05 s; the campaign stops naming it, and the rows
    of other chunks (none here) are kept."""
    config = example(tmp_path)
    campaign = strato_campaign.Campaign(config, strato=STRATO)
    with pytest.raises(strato_campaign.CampaignError) as e:
        strato_campaign.run_campaign(campaign, tmp_path / "t", scheduler=cluster.address, chunk=24, chunk_timeout=0.05)
    assert "did not finish cases 0..24 in 0.05 s" in str(e.value), str(e.value)
    assert (tmp_path / "t" / "cases.csv").read_text().count("\n") == 1, "the header only"


def test_fmu_mode_with_the_packaged_airship_equals_the_native_campaign(
    cluster: Cluster, sampled: tuple[Path, Path], tmp_path: Path
) -> None:
    config, want = sampled
    campaign = strato_campaign.Campaign(config, strato=STRATO, controller_fmu=CTRL, plant_fmu=SHIP)
    result = strato_campaign.run_campaign(campaign, tmp_path / "fmu", scheduler=cluster.address)
    assert result["appended"] == 12
    assert_same_csv(tmp_path / "fmu" / "cases.csv", want)
    text = Path(want).read_text()
    assert ",discrete," in text and ",eso," in text and ",passed," in text and ",failed," in text


RENAMED = {
    **{"x": "pos_n", "y": "pos_e", "z": "pos_d", "phi": "roll", "theta": "pitch", "psi": "yaw"},
    **{"u.Fx": "F_x", "u.Fy": "F_y", "u.Fz": "F_z", "u.Mx": "M_x", "u.My": "M_y", "u.Mz": "M_z"},
    **{"x0": "north0", "m": "mass"},
}


def renamed_airship(tmp: Path) -> tuple[Path, Path]:
    """StratoAirship.fmu with other names for its x1 outputs, inputs, x0 and mass in
    modelDescription.xml (the binary finds variables by value reference, so it runs as before)."""
    path = Path(tmp) / "Renamed.fmu"
    with zipfile.ZipFile(SHIP) as zi, zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as zo:
        for item in zi.infolist():
            data = zi.read(item)
            if item.filename == "modelDescription.xml":
                xml = data.decode()
                for a, b in RENAMED.items():
                    xml, n = re.subn(f'<ScalarVariable name="{re.escape(a)}"', f'<ScalarVariable name="{b}"', xml)
                    assert n == 1, a
                data = xml.encode()
            zo.writestr(item, data)
    table = Path(tmp) / "names.toml"
    table.write_text("".join(f'"{a}" = "{b}"\n' for a, b in RENAMED.items()))
    return path, table


def test_a_plant_fmu_with_other_names_runs_with_a_name_map(
    cluster: Cluster, sampled: tuple[Path, Path], tmp_path: Path
) -> None:
    config, want = sampled
    plant, table = renamed_airship(tmp_path)
    campaign = strato_campaign.Campaign(config, strato=STRATO, controller_fmu=CTRL, plant_fmu=plant, plant_names=table)
    strato_campaign.run_campaign(campaign, tmp_path / "renamed", scheduler=cluster.address)
    assert_same_csv(tmp_path / "renamed" / "cases.csv", want)
    # Without the map the missing names are refused before anything runs, saying what to do.
    campaign = strato_campaign.Campaign(config, strato=STRATO, controller_fmu=CTRL, plant_fmu=plant)
    with pytest.raises(strato_campaign.CampaignError) as e:
        strato_campaign.run_campaign(campaign, tmp_path / "unmapped", scheduler=cluster.address)
    assert "no variable `x` (the plant's output x)" in str(e.value) and "--plant-names" in str(e.value)
    assert not (tmp_path / "unmapped" / "cases.csv").exists()


def test_fmu_mode_refuses_what_it_cannot_express(tmp_path: Path) -> None:
    """The example's continuous analysis and disturbance scaling have no FMU counterpart: the
    campaign is refused before anything runs, naming the case and the field."""
    config = example(tmp_path)
    campaign = strato_campaign.Campaign(config, strato=STRATO, fmu=True)
    with pytest.raises(strato_campaign.CampaignError) as e:
        strato_campaign.run_campaign(campaign, tmp_path / "fmu")
    msg = str(e.value)
    assert msg.startswith("strato campaign: case 0 cannot run in FMU mode: ")
    assert "disturbance.scale = " in msg and "allowed 1 and 1" in msg and "(24 of 24 cases)" in msg
    assert not (tmp_path / "fmu" / "cases.csv").exists()
    text = SAMPLED.replace("setups = [\n", 'setups = [\n  { measurement = "continuous", dt = 0.001 },\n')
    (tmp_path / "c.toml").write_text(text)
    with pytest.raises(strato_campaign.CampaignError) as e:
        strato_campaign.run_campaign(
            strato_campaign.Campaign(tmp_path / "c.toml", strato=STRATO, fmu=True), tmp_path / "c"
        )
    assert "measurement = continuous: allowed sampled" in str(e.value)


def run_cli(*args: str, env: dict[str, str]) -> subprocess.CompletedProcess[str]:
    """The installed console entry point `strato-campaign`."""
    cmd = [str(BIN / "strato-campaign"), *args]
    return subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=TIMEOUT, check=False)


def test_the_command_line(sampled: tuple[Path, Path], tmp_path: Path) -> None:
    config, want = sampled
    env = dict(os.environ, STRATO=str(STRATO), STRATO_FMU_DIR=str(FMU_DIR))
    p = run_cli(str(config), "--runs", "3", "--out", str(tmp_path / "cli"), "--workers", "1", "--fmu", env=env)
    assert p.returncode == 0, p.stderr
    assert p.stdout.startswith("3 cases, 3 ran to the end") and "on 1 Dask workers (1 threads)" in p.stdout
    first3 = "".join(Path(want).read_text().splitlines(keepends=True)[:4])
    assert (tmp_path / "cli" / "cases.csv").read_text() == first3
    # Bad input: a clear message and exit status 2, never a traceback.
    unreachable = ["--runs", "1", "--out", str(tmp_path / "y"), "--scheduler", "tcp://127.0.0.1:9"]
    for args, message in [
        ([str(tmp_path / "nope.toml")], "nope.toml: no such campaign file"),
        ([str(config), "--workers", "0"], "invalid --workers 0: allowed >= 1"),
        ([str(config), "--chunk", "0"], "invalid --chunk 0: allowed >= 1"),
        ([str(config), "--chunk-timeout", "0"], "invalid --chunk-timeout 0: allowed > 0"),
        ([str(config), *unreachable, "--connect-timeout", "2"], "cannot reach the Dask scheduler at tcp://127.0.0.1:9"),
        ([str(config), "--plant-fmu", str(tmp_path / "none.fmu")], "none.fmu not found"),
        ([str(config), "--strato", str(tmp_path / "no-strato")], "no-strato: [Errno 2]"),
    ]:
        p = run_cli(*args, env=env)
        assert p.returncode == 2 and message in p.stderr and "Traceback" not in p.stderr, (args, p.stderr)


def readme_python_block() -> str:
    """The one ```python block of python/README.md, as written."""
    blocks = re.findall(r"^```python\n(.*?)^```$", (ROOT / "python" / "README.md").read_text(), re.M | re.S)
    assert len(blocks) == 1, "python/README.md should have one Python block"
    return blocks[0]


def test_the_readme_python_snippet_runs_as_written(tmp_path: Path) -> None:
    """python/README.md's Python block, run as a script by the venv's python in an empty folder
    with campaign.toml (the shortened example) and $STRATO: it starts its own LocalCluster
    (which needs its `__main__` guard) and prints the native summary."""
    (tmp_path / "snippet.py").write_text(readme_python_block())
    example(tmp_path).rename(tmp_path / "campaign.toml")
    want = native(tmp_path / "campaign.toml", tmp_path / "native")
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["STRATO"] = str(STRATO)
    cmd = [sys.executable, "snippet.py"]
    p = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True, env=env, timeout=TIMEOUT, check=False)
    assert p.returncode == 0, p.stderr
    assert p.stdout.startswith("24 cases, 24 ran to the end"), p.stdout
    assert_same_csv(tmp_path / "out" / "dask" / "cases.csv", want)


def test_workers_can_run_an_installed_strato(cluster: Cluster, sampled: tuple[Path, Path], tmp_path: Path) -> None:
    """--worker-strato: the workers run a binary installed at that path instead of an upload."""
    config, want = sampled
    campaign = strato_campaign.Campaign(config, runs=3, strato=STRATO)
    r = strato_campaign.run_campaign(campaign, tmp_path / "w", scheduler=cluster.address, worker_strato=str(STRATO))
    assert r["appended"] == 3
    assert (tmp_path / "w" / "cases.csv").read_text() == "".join(Path(want).read_text().splitlines(keepends=True)[:4])
    with pytest.raises(strato_campaign.CampaignError) as e:
        strato_campaign.run_campaign(
            campaign, tmp_path / "x", scheduler=cluster.address, worker_strato="/nonexistent/strato"
        )
    assert "failed" in str(e.value) and "/nonexistent/strato" in str(e.value), str(e.value)


def test_chunks_cover_the_cases_once() -> None:
    assert strato_campaign.ranges([0, 1, 2, 5, 7, 8]) == "0..3,5,7..9"
    todo = [0, 1, 2, 5, 7, 8, 9, 10, 11]
    parts = strato_campaign.chunks(todo, strato_campaign.chunk_size(len(todo), 2))
    assert [i for part in parts for i in part] == todo and len(parts) == 5
    # Small enough for balance (about 4 per thread), capped for large campaigns.
    assert strato_campaign.chunk_size(24, 2) == 3
    assert strato_campaign.chunk_size(10**6, 2) == strato_campaign.MAX_CHUNK


@pytest.mark.parametrize("name", ["divergence.toml", "sample_times.toml", "mismatch.toml"])
def test_fmu_mode_equals_native_on_divergence_and_other_sample_times(
    cluster: Cluster, tmp_path: Path, name: str
) -> None:
    """divergence.toml: a case stopped as diverged mid-chunk and failed ones; sample_times.toml:
    dt of 2, 2.5 and 0.5 ms against the 1 ms substeps; mismatch.toml: passed and failed cases at
    1 kHz. Through the FMUs each row is the native row (the master is core's sampled loop)."""
    want = native(HERE / name, tmp_path / "native")
    campaign = strato_campaign.Campaign(HERE / name, strato=STRATO, fmu=True)
    strato_campaign.run_campaign(campaign, tmp_path / "fmu", scheduler=cluster.address)
    assert_same_csv(tmp_path / "fmu" / "cases.csv", want)
    if name == "divergence.toml":
        reasons = [line.split(",")[9] for line in Path(want).read_text().splitlines()[1:]]
        diverged = sum(r.startswith("diverged: |zeta_e| = ") for r in reasons)
        assert 0 < diverged < len(reasons), reasons
