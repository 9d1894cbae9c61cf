"""The distributed campaign (python/strato_campaign.py) against the native `strato campaign`:
the same seeds run through the FMUs on a Dask LocalCluster must give the native CSV — every
numeric column to a relative 1e-9, status/pass/reason identical, and in fact the same bytes,
since the co-simulation reproduces the native sampled loop bit for bit. Also: divergence and
failed cases, resume from a partial CSV on an already running cluster, refusal of cases the FMUs
cannot express, the command line, and Rust's float formatting."""
import csv
import json
import math
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(ROOT / "python"))

import rust_format  # noqa: E402
import strato_campaign  # noqa: E402
import strato_case  # noqa: E402

STRATO = Path(os.environ.get("STRATO", ROOT / "target" / "release" / "strato"))
FMU_DIR = Path(os.environ.get("STRATO_FMU_DIR", ROOT / "target" / "fmu"))
TEXT_COLUMNS = {"index", "seed", "law", "measurement", "status", "reason", "pass"}


def native(config, out, jobs=2, runs=None):
    cmd = [str(STRATO), "campaign", str(config), "--out", str(out), "--jobs", str(jobs)]
    if runs is not None:
        cmd += ["--runs", str(runs)]
    subprocess.run(cmd, check=True, capture_output=True)
    return out / "cases.csv"


def read_rows(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def assert_same_campaign(dask_csv, native_csv):
    """Row by row: text columns identical, numeric ones within a relative 1e-9 (both empty, or
    both numbers), then byte equality of the files (the stronger property that holds)."""
    h_d, rows_d = read_rows(dask_csv)
    h_n, rows_n = read_rows(native_csv)
    assert h_d == h_n, "CSV headers differ"
    assert [r[0] for r in rows_d] == [r[0] for r in rows_n], "different cases"
    for rd, rn in zip(rows_d, rows_n):
        for name, a, b in zip(h_n, rd, rn):
            where = f"case {rn[0]} column {name}: dask {a!r} native {b!r}"
            if name in TEXT_COLUMNS or a == "" or b == "":
                assert a == b, where
            else:
                x, y = float(a), float(b)
                assert math.isfinite(x) and math.isfinite(y), where
                assert abs(x - y) <= 1e-9 * max(abs(x), abs(y)), where
    assert Path(dask_csv).read_bytes() == Path(native_csv).read_bytes()


@pytest.fixture(scope="session", autouse=True)
def built():
    assert STRATO.is_file(), f"{STRATO} missing: cargo build --release -p strato-cli"
    for name in ("StratoController.fmu", "StratoAirship.fmu"):
        assert (FMU_DIR / name).is_file(), f"{FMU_DIR / name} missing: package-fmus"


@pytest.fixture(scope="module")
def twenty(tmp_path_factory):
    """The 20-case campaign of mismatch.toml, natively and on a 2-worker LocalCluster."""
    tmp = tmp_path_factory.mktemp("twenty")
    native_csv = native(HERE / "mismatch.toml", tmp / "native")
    cases = strato_campaign.load_plan(HERE / "mismatch.toml", strato=STRATO)
    rows = strato_campaign.run_campaign(cases, tmp / "dask", workers=2, fmu_dir=FMU_DIR)
    return cases, rows, tmp / "dask" / "cases.csv", native_csv


def test_twenty_cases_equal_the_native_campaign(twenty):
    cases, rows, dask_csv, native_csv = twenty
    assert len(cases) == 20 and len(rows) == 20
    assert_same_campaign(dask_csv, native_csv)


def test_the_twenty_cases_cover_both_laws_and_both_outcomes(twenty):
    # Otherwise the comparison above would not exercise what it claims to.
    _, rows, dask_csv, _ = twenty
    header, rows = read_rows(dask_csv)
    col = {n: i for i, n in enumerate(header)}
    assert {r[col["law"]] for r in rows} == {"bnftsmc", "bsmc"}
    assert {r[col["measurement"]] for r in rows} == {"sampled"}
    statuses = {r[col["status"]] for r in rows}
    assert {"passed", "failed"} <= statuses
    assert any(r[col["reason"]].startswith("|zeta_e| stayed below 1 m only from") for r in rows)
    assert any(r[col["reason"]].startswith("|zeta_e| never stayed below 1 m") for r in rows)
    for key in ("mismatch.m", "mismatch.Jz", "offset.x", "offset.psi", "limits.scale"):
        assert len({r[col[key]] for r in rows}) == 20, f"{key} is not varied"


def test_diverged_and_failed_cases_equal_the_native_campaign(tmp_path):
    native_csv = native(HERE / "divergence.toml", tmp_path / "native")
    cases = strato_campaign.load_plan(HERE / "divergence.toml", strato=STRATO)
    strato_campaign.run_campaign(cases, tmp_path / "dask", workers=2, fmu_dir=FMU_DIR)
    assert_same_campaign(tmp_path / "dask" / "cases.csv", native_csv)
    header, rows = read_rows(native_csv)
    col = {n: i for i, n in enumerate(header)}
    diverged = [r for r in rows if r[col["status"]] == "error"]
    assert len(diverged) == 1 and diverged[0][col["reason"]].startswith("diverged: |zeta_e| = ")
    assert diverged[0][col["iae_pos"]] == "" and diverged[0][col["pass"]] == "0"
    assert sum(r[col["status"]] == "failed" for r in rows) == 3


def test_resume_on_a_running_cluster_redoes_only_missing_cases(twenty, tmp_path):
    """A CSV cut after 17 rows (the last one torn) resumes on a cluster given by its scheduler
    address: the kept rows are not recomputed, the missing three are, in case order."""
    from distributed import LocalCluster
    cases, _, _, native_csv = twenty
    lines = Path(native_csv).read_text().splitlines(keepends=True)
    kept = lines[:18]
    marked = kept[5].split(",")
    marked[11] = "kept-by-resume"  # reason column: proves row 4 was not recomputed
    kept[5] = ",".join(marked)
    out = tmp_path / "resume"
    out.mkdir()
    (out / "cases.csv").write_text("".join(kept) + lines[18][: len(lines[18]) // 2])
    with LocalCluster(n_workers=1, threads_per_worker=1, dashboard_address=None, silence_logs=40) as cluster:
        strato_campaign.run_campaign(cases, out, scheduler=cluster.scheduler_address, fmu_dir=FMU_DIR)
    got = (out / "cases.csv").read_text().splitlines(keepends=True)
    assert got[5] == kept[5]
    assert got[:5] + got[6:] == lines[:5] + lines[6:]


def test_cases_the_fmus_cannot_express_are_refused(twenty, tmp_path):
    cases = [dict(c) for c in twenty[0][:2]]
    scen = dict(cases[1]["scenario"], measurement="continuous", noise={"std": [0.01] + [0.0] * 5, "seed": 1})
    cases[1] = dict(cases[1], measurement="continuous", scenario=scen)
    with pytest.raises(strato_campaign.CampaignError) as e:
        strato_campaign.run_campaign(cases, tmp_path, fmu_dir=FMU_DIR)
    assert "case 1 cannot run through the FMUs" in str(e.value)
    assert "measurement = continuous: allowed sampled" in str(e.value)
    assert "noise.std" in str(e.value)
    assert not (tmp_path / "cases.csv").exists(), "nothing may run or be written"
    # --skip-unsupported: the case becomes an error row saying why (run here without Dask).
    r = strato_case.row(cases[1], strato_case.run_case(cases[1], None))
    col = {n: i for i, n in enumerate(cases[1]["columns"])}
    assert r[col["status"]] == "error" and r[col["pass"]] == "0"
    assert r[col["reason"]].startswith("not expressible through the FMUs: measurement = continuous")
    scaled = dict(cases[0], scenario=dict(cases[0]["scenario"],
                                          disturbance={"kind": "paper", "scale": 2.0, "frequency_scale": 1.0}))
    assert "disturbance scale = 2.0" in strato_case.unsupported(scaled)[0]


def test_the_command_line(twenty, tmp_path):
    _, _, _, native_csv = twenty
    py, script = sys.executable, str(ROOT / "python" / "strato_campaign.py")
    env = dict(os.environ, STRATO=str(STRATO), STRATO_FMU_DIR=str(FMU_DIR))
    p = subprocess.run([py, script, str(HERE / "mismatch.toml"), "--runs", "3", "--out", str(tmp_path / "cli"),
                        "--workers", "1"], capture_output=True, text=True, env=env)
    assert p.returncode == 0, p.stderr
    assert "3 cases on a LocalCluster of 1 workers" in p.stdout
    first3 = "".join(Path(native_csv).read_text().splitlines(keepends=True)[:4])
    assert (tmp_path / "cli" / "cases.csv").read_text() == first3
    # Bad input: a clear message and exit status 2, never a traceback.
    p = subprocess.run([py, script, str(tmp_path / "nope.toml"), "--out", str(tmp_path / "x")],
                       capture_output=True, text=True, env=env)
    assert p.returncode == 2 and "nope.toml" in p.stderr and "Traceback" not in p.stderr
    p = subprocess.run([py, script, str(HERE / "mismatch.toml"), "--workers", "0"], capture_output=True, text=True, env=env)
    assert p.returncode == 2 and "invalid --workers 0: allowed >= 1" in p.stderr
    p = subprocess.run([py, script, str(HERE / "mismatch.toml"), "--runs", "1", "--out", str(tmp_path / "y"),
                        "--scheduler", "nonsense://host"], capture_output=True, text=True, env=env)
    assert p.returncode == 2 and "cannot reach the Dask scheduler at nonsense://host" in p.stderr
    assert "Traceback" not in p.stderr


@pytest.mark.parametrize("x, text", [
    (1.0, "1"), (0.001, "0.001"), (1e-7, "0.0000001"), (-0.0, "-0"), (1e21, "1000000000000000000000"),
    (4.142999999999718, "4.142999999999718"), (55211.740268415735, "55211.740268415735"),
    (float("nan"), "NaN"), (float("inf"), "inf"),
])
def test_floats_are_written_as_rust_writes_them(x, text):
    assert rust_format.display(x) == text


def test_rust_exponent_and_fixed_formats():
    assert rust_format.exponent(72.01, 3) == "7.201e1"
    assert rust_format.exponent(1.2345e-5, 4) == "1.2345e-5"
    assert rust_format.exponent(7.8671, 4) == "7.8671e0"
    assert rust_format.fixed(5.7249999, 3) == "5.725"


@pytest.mark.parametrize("law", ["bnftsmc", "bsmc"])
def test_every_metric_of_one_case_equals_strato_simulate(law, tmp_path):
    """The per-channel metrics behind the CSV columns (peak_u, tv_u, final_error per axis, ...)
    of the paper's scenario, sampled, 20 s, equal `strato simulate --json` exactly."""
    config = tmp_path / "one.toml"
    config.write_text(f'runs = 1\nlaws = ["{law}"]\nmeasurements = ["sampled"]\n[scenario]\nduration = 20.0\n')
    [case] = strato_campaign.load_plan(config, strato=STRATO)
    p = subprocess.run([str(STRATO), "simulate", "--measurement", "sampled", "--duration", "20", "--law", law,
                        "--json"], check=True, capture_output=True, text=True)
    expected = json.loads(p.stdout)
    fmus = strato_case.StratoFmus.from_dir(FMU_DIR).setup()
    try:
        got = strato_case.run_case(case, fmus)
    finally:
        fmus.teardown()
    assert got["failure"] is None, got["failure"]
    assert got["metrics"] == expected


def test_a_case_the_fmu_refuses_is_an_error_row_with_the_fmus_reason(tmp_path):
    """Actuator limits scaled to 0 (u_max = u_min): natively "invalid case: ..."; through the FMUs
    the controller refuses the parameters, and the row says so in the controller's own words
    (the logger must file each message under its own instance, not the last one created)."""
    config = tmp_path / "zero.toml"
    config.write_text('runs = 2\nmeasurements = ["sampled"]\n[scenario]\nduration = 1.0\n'
                      '[vary]\n"limits.scale" = { dist = "uniform", low = 0.0, high = 0.0 }\n')
    _, native_rows = read_rows(native(config, tmp_path / "native"))
    cases = strato_campaign.load_plan(config, strato=STRATO)
    fmus = strato_case.StratoFmus.from_dir(FMU_DIR).setup()
    try:
        rows = [strato_case.row(c, strato_case.run_case(c, fmus)) for c in cases]
    finally:
        fmus.teardown()
    col = {n: i for i, n in enumerate(cases[0]["columns"])}
    for r, n in zip(rows, native_rows):
        assert r[col["status"]] == n[col["status"]] == "error"
        assert "invalid controller.u_max[1] = 0: allowed u_max > u_min" in n[col["reason"]]
        assert r[col["reason"]].startswith("controller-")
        assert "invalid u_max[1] = 0: allowed u_max > u_min" in r[col["reason"]]
        assert r[col["reason"] + 1:] == n[col["reason"] + 1:]  # empty metrics, pass = 0


def test_a_separate_cluster_needs_no_checkout(twenty, tmp_path):
    """`dask scheduler` + `dask worker` started as their own processes, in an empty folder,
    without this repository on their Python path and without access to the FMU folder's name:
    the client ships the helper modules and the FMU bytes, and the rows equal native."""
    cases, _, _, native_csv = twenty
    bindir = Path(sys.executable).parent
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "STRATO_FMU_DIR")}
    sched_file = tmp_path / "scheduler.json"
    cwd = tmp_path / "elsewhere"
    cwd.mkdir()
    procs = [subprocess.Popen([str(bindir / "dask"), "scheduler", "--port", "0", "--no-dashboard",
                               "--scheduler-file", str(sched_file)], cwd=cwd, env=env,
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)]
    try:
        for _ in range(300):
            if sched_file.exists() and sched_file.stat().st_size > 0:
                break
            time.sleep(0.1)
        address = json.loads(sched_file.read_text())["address"]
        procs.append(subprocess.Popen([str(bindir / "dask"), "worker", address, "--nworkers", "1", "--nthreads", "1",
                                       "--no-dashboard", "--local-directory", str(cwd)], cwd=cwd, env=env,
                                      stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        from distributed import Client
        with Client(address, timeout="30s") as c:
            c.wait_for_workers(1, timeout=60)
            assert c.run(lambda: any("python" == Path(p).name and (Path(p) / "strato_case.py").exists()
                                     for p in sys.path)) == {next(iter(c.scheduler_info()["workers"])): False}
        rows = strato_campaign.run_campaign(cases[:3], tmp_path / "out", scheduler=address, fmu_dir=FMU_DIR)
        assert len(rows) == 3
        expected = "".join(Path(native_csv).read_text().splitlines(keepends=True)[:4])
        assert (tmp_path / "out" / "cases.csv").read_text() == expected
    finally:
        for p in reversed(procs):
            p.terminate()
        for p in procs:
            p.wait(timeout=30)


def test_sample_times_other_than_max_step_equal_the_native_campaign(tmp_path):
    native_csv = native(HERE / "sample_times.toml", tmp_path / "native")
    cases = strato_campaign.load_plan(HERE / "sample_times.toml", strato=STRATO)
    assert {c["dt"] for c in cases} == {0.002, 0.0025, 0.0005}
    strato_campaign.run_campaign(cases, tmp_path / "dask", workers=2, fmu_dir=FMU_DIR)
    assert_same_campaign(tmp_path / "dask" / "cases.csv", native_csv)
