"""Strato robustness campaigns on a Dask cluster through the packaged FMUs (issue 6).

The cases are those `strato campaign CONFIG --plan` draws (the same seeds, values and scenarios
as the native campaign); each runs on a Dask worker as a co-simulation of StratoController.fmu and
StratoAirship.fmu (strato_case.py), and the result is DIR/cases.csv with the native campaign's
columns, row for row the bytes `strato campaign` writes for the same cases.

    python python/strato_campaign.py CONFIG.toml --runs N --out DIR [--scheduler ADDR] [--workers W]

Without --scheduler a LocalCluster of W single-threaded worker processes is started. With it the
workers of that cluster need Python with fmpy, numpy and dask[distributed]; the FMUs and this
module's helpers are sent to them by the client. Only cases the FMUs can express are supported
(sampled measurement, no measurement noise, the paper disturbance at scale 1 or none, the paper
helix); any other case is refused before anything runs (or, with --skip-unsupported, becomes an
`error` row saying why).
"""
import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))

import strato_case  # noqa: E402  (after the path: the helpers live next to this file)

# Sent to every worker (in import order), so that a remote worker needs no checkout.
WORKER_MODULES = ("rust_format.py", "strato_metrics.py", "strato_case.py")
DEFAULT_STRATO = ROOT / "target" / "release" / "strato"
DEFAULT_FMU_DIR = ROOT / "target" / "fmu"
CONNECT_TIMEOUT = "10s"


class CampaignError(Exception):
    """A campaign that cannot run; the message says why and what to change."""


def load_plan(config, runs=None, seed=None, strato=None):
    """The cases of `strato campaign CONFIG --plan` (one dict per case, in case order)."""
    exe = str(strato or os.environ.get("STRATO") or DEFAULT_STRATO)
    cmd = [exe, "campaign", str(config), "--plan"]
    if runs is not None:
        cmd += ["--runs", str(runs)]
    if seed is not None:
        cmd += ["--seed", str(seed)]
    try:
        p = subprocess.run(cmd, capture_output=True, text=True)
    except FileNotFoundError:
        raise CampaignError(f"{exe} not found: build it with `cargo build --release -p strato-cli` "
                            "or pass --strato PATH / a --plan-file")
    if p.returncode != 0:
        raise CampaignError(p.stderr.strip() or f"{' '.join(cmd)} exited with {p.returncode}")
    return parse_plan(p.stdout, " ".join(cmd))


def read_plan(path):
    """The cases of a plan file (the output of `strato campaign CONFIG --plan`)."""
    try:
        text = Path(path).read_text()
    except OSError as e:
        raise CampaignError(f"plan file {path}: {e}")
    return parse_plan(text, str(path))


def parse_plan(text, source):
    cases = []
    for n, line in enumerate(text.splitlines(), 1):
        if not line.strip():
            continue
        try:
            case = json.loads(line)
        except json.JSONDecodeError as e:
            raise CampaignError(f"{source}: line {n} is not JSON ({e})")
        missing = [k for k in ("index", "seed", "law", "measurement", "dt", "drawn", "plant", "nominal",
                               "scenario", "columns", "criteria") if k not in case]
        if missing:
            raise CampaignError(f"{source}: line {n} lacks {', '.join(missing)} (not a `strato campaign --plan` line)")
        cases.append(case)
    if not cases:
        raise CampaignError(f"{source}: no cases")
    header = cases[0]["columns"]
    if any(c["columns"] != header for c in cases):
        raise CampaignError(f"{source}: cases with different CSV columns (two campaigns in one plan?)")
    return cases


def read_existing(csv, header):
    """Finished rows of an earlier run of the same campaign, by index (campaign_run::read_existing):
    a torn last line has fewer fields and is simply redone."""
    done = {}
    try:
        lines = csv.read_text().splitlines()
    except OSError:
        return done
    if not lines:
        return done
    if lines[0].split(",") != header:
        raise CampaignError(f"{csv}: exists with other columns; use another --out or remove it")
    for line in lines[1:]:
        fields = line.split(",")
        if len(fields) == len(header) and fields[0].isdigit():
            done[int(fields[0])] = fields
    return done


def start_client(scheduler=None, workers=2):
    """A client of the cluster at `scheduler`, or of a new LocalCluster of `workers` processes."""
    from distributed import Client, LocalCluster
    if scheduler:
        try:
            return Client(scheduler, timeout=CONNECT_TIMEOUT), None
        except (OSError, TimeoutError, ValueError) as e:
            raise CampaignError(f"cannot reach the Dask scheduler at {scheduler}: {e}")
    # One thread per worker: the per-step loop holds the GIL between FMI calls.
    cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                           dashboard_address=None, silence_logs=40)
    return Client(cluster), cluster


def run_campaign(cases, out, scheduler=None, workers=2, fmu_dir=None, skip_unsupported=False,
                 progress=None):
    """Runs (or resumes) the cases on Dask and writes out/cases.csv in case order; returns the
    rows (lists of fields) in case order."""
    header = cases[0]["columns"]
    refused = [(c["index"], strato_case.unsupported(c)) for c in cases]
    refused = [(i, why) for i, why in refused if why]
    if refused and not skip_unsupported:
        i, why = refused[0]
        raise CampaignError(f"case {i} cannot run through the FMUs: {'; '.join(why)} "
                            f"({len(refused)} of {len(cases)} cases; --skip-unsupported writes them as error rows)")
    fmu_dir = Path(fmu_dir or os.environ.get("STRATO_FMU_DIR") or DEFAULT_FMU_DIR)
    for name in ("StratoController.fmu", "StratoAirship.fmu"):
        if not (fmu_dir / name).is_file():
            raise CampaignError(f"{fmu_dir / name} missing: run `cargo run --release -p strato-fmu --bin package-fmus`")
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    csv = out / "cases.csv"
    wanted = {c["index"] for c in cases}
    done = {i: r for i, r in read_existing(csv, header).items() if i in wanted}
    todo = [c for c in cases if c["index"] not in done]
    # Rewrite what is kept (drops a torn line), then append rows as they finish.
    with open(csv, "w") as f:
        f.write(",".join(header) + "\n")
        for r in done.values():
            f.write(",".join(r) + "\n")
    if todo:
        from distributed import as_completed
        client, cluster = start_client(scheduler, workers)
        try:
            for name in WORKER_MODULES:
                client.upload_file(str(HERE / name))
            client.register_plugin(strato_case.StratoFmus.from_dir(fmu_dir), name=strato_case.StratoFmus.name)
            futures = {client.submit(strato_case.run_case_on_worker, c, pure=False): c for c in todo}
            with open(csv, "a") as f:
                for n, fut in enumerate(as_completed(futures), 1):
                    case = futures[fut]
                    try:
                        index, r = fut.result()
                    except Exception as e:  # a worker lost mid-case: still one failed case
                        index = case["index"]
                        r = strato_case.row(case, {"metrics": None, "missed": None, "pass": False,
                                                   "failure": f"Dask task failed: {type(e).__name__}: {e}"})
                    done[index] = r
                    f.write(",".join(r) + "\n")
                    f.flush()
                    if progress:
                        progress(n, len(todo))
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
    rows = [done[i] for i in sorted(done)]
    # The final file in case order: the same bytes whatever the worker count or resume history.
    tmp = csv.with_suffix(".csv.tmp")
    tmp.write_text("".join(",".join(r) + "\n" for r in [header] + rows))
    tmp.replace(csv)
    return rows


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("config", nargs="?", help="campaign file (TOML) given to `strato campaign --plan`")
    ap.add_argument("--runs", type=int, help="number of cases (overrides the file)")
    ap.add_argument("--seed", type=int, help="campaign seed (overrides the file)")
    ap.add_argument("--out", default="out/campaign-dask", help="output folder (cases.csv)")
    ap.add_argument("--scheduler", help="address of a Dask scheduler (default: a LocalCluster)")
    ap.add_argument("--workers", type=int, default=2, help="LocalCluster worker processes (default 2)")
    ap.add_argument("--plan-file", help="read the cases from this file instead of running `strato campaign --plan`")
    ap.add_argument("--strato", help=f"the strato CLI (default $STRATO or {DEFAULT_STRATO})")
    ap.add_argument("--fmu-dir", help=f"folder of the packaged FMUs (default $STRATO_FMU_DIR or {DEFAULT_FMU_DIR})")
    ap.add_argument("--skip-unsupported", action="store_true",
                    help="write cases the FMUs cannot express as error rows instead of refusing the campaign")
    a = ap.parse_args(argv)
    if a.workers < 1:
        ap.error(f"invalid --workers {a.workers}: allowed >= 1")
    if (a.config is None) == (a.plan_file is None):
        ap.error("give either CONFIG.toml or --plan-file")
    try:
        if a.plan_file:
            cases = read_plan(a.plan_file)
            if a.runs is not None:
                cases = cases[:a.runs]
        else:
            cases = load_plan(a.config, a.runs, a.seed, a.strato)
        start = time.perf_counter()
        tty = sys.stderr.isatty()
        bar = (lambda n, total: print(f"\rcampaign {n}/{total} cases", end="", file=sys.stderr)) if tty else None
        rows = run_campaign(cases, a.out, a.scheduler, a.workers, a.fmu_dir, a.skip_unsupported, bar)
        if tty:
            print(file=sys.stderr)
        took = time.perf_counter() - start
    except CampaignError as e:
        print(f"strato_campaign: {e}", file=sys.stderr)
        return 2
    status = cases[0]["columns"].index("status")
    count = {s: sum(r[status] == s for r in rows) for s in ("passed", "failed", "error")}
    where = a.scheduler or f"a LocalCluster of {a.workers} workers"
    print(f"{len(rows)} cases on {where} in {took:.1f} s: {count['passed']} passed, {count['failed']} failed, "
          f"{count['error']} errors; wrote {Path(a.out) / 'cases.csv'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
