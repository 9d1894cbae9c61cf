"""Strato robustness campaigns on a Dask cluster.

Every Dask task is a chunk of case indices that a worker runs with the project's own engine,
`strato campaign CONFIG --cases LIST --rows-only`, so every campaign `strato campaign` accepts
runs here and the rows are the native rows by construction: Python draws nothing, computes no
metric and formats no float. The client streams the rows of each finished chunk to
DIR/cases.csv, and `strato campaign --report-only` writes summary.txt and report.html.

    strato-campaign CONFIG.toml [--out DIR] [--scheduler ADDR | --workers W]
        [--fmu | --plant-fmu PLANT.fmu [--plant-names NAMES.toml]] [--chunk N]
    strato-campaign tune CONFIG.toml --law bnftsmc|bsmc [--params LIST] [--budget N] [--seed S]
        [--out DIR] [--scheduler ADDR | --workers W]

Native mode (the default) runs core's closed loop. FMU mode (--fmu, or --plant-fmu) closes the
loop through StratoController.fmu and a plant FMU (the packaged StratoAirship by default); the
strato binary is the co-simulation master (noise and reference on the master side, metrics and
rows from core). Without --scheduler a LocalCluster of W single-threaded worker processes is
started. The client uploads the strato binary (or uses --worker-strato on the workers), the
campaign file and the FMUs to every worker once.

`tune` runs `strato tune` through its ask/tell interface: strato asks each generation's
candidates (the optimizer state stays in strato, DIR/state.jsonl), every candidate is a Dask task
(`strato tune CONFIG --evaluate` on a worker), each result is told to strato as it arrives, and
strato writes tuned.toml, history.csv and report.html: the bytes of a local `strato tune`.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import logging
import math
import os
import shutil
import stat
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Iterable, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, TypedDict

if TYPE_CHECKING:
    from distributed import Client, Future, LocalCluster

log = logging.getLogger(__name__)

CONNECT_TIMEOUT = 10.0
# `--todo` and `--report-only` read and write one CSV: seconds even for large campaigns.
LOCAL_TIMEOUT = 600.0
# A chunk is at most MAX_CHUNK cases of a few seconds each; an hour means a hung process.
CHUNK_TIMEOUT = 3600.0
# Chunks per worker thread: enough that the last chunks balance the load, few enough that the
# per-task cost (scheduling, one strato process) stays small next to the cases' own.
CHUNKS_PER_THREAD = 4
MAX_CHUNK = 256
FMU_HINT = " (package them: cargo run --release -p strato-fmu --bin package-fmus)"

try:
    from distributed.diagnostics.plugin import WorkerPlugin
except ImportError:  # the client checks for dask itself, with a clear message
    WorkerPlugin = object  # type: ignore[assignment,misc]

OnChunk = Callable[["Client", int, int], None]


class CampaignError(Exception):
    """A campaign that cannot run; the message says why and what to change."""


class CampaignResult(TypedDict):
    """What run_campaign returns."""

    summary: str  # strato's summary.txt
    ran: int  # cases run by this call
    appended: int  # rows appended to cases.csv by this call
    chunks: int  # Dask tasks
    seconds: float  # wall time of the cases


def default_strato() -> Path:
    """$STRATO, else target/release/strato of the current directory (a checkout), else `strato`
    on PATH (cargo install --path cli); the first of these is named in errors if none exists."""
    if os.environ.get("STRATO"):
        return Path(os.environ["STRATO"])
    local = Path("target") / "release" / "strato"
    on_path = shutil.which("strato")
    if not local.is_file() and on_path:
        return Path(on_path)
    return local


def default_fmu_dir() -> Path:
    """$STRATO_FMU_DIR, else target/fmu of the current directory (where package-fmus writes)."""
    return Path(os.environ.get("STRATO_FMU_DIR") or Path("target") / "fmu")


class Campaign:
    """A campaign file with its command-line overrides, run by the local strato binary."""

    def __init__(
        self,
        config: str | os.PathLike[str],
        runs: int | None = None,
        seed: int | None = None,
        observer: str | None = None,
        omega_o: str | float | None = None,
        strato: str | os.PathLike[str] | None = None,
        fmu: bool = False,
        controller_fmu: str | os.PathLike[str] | None = None,
        plant_fmu: str | os.PathLike[str] | None = None,
        plant_names: str | os.PathLike[str] | None = None,
    ) -> None:
        self.config = Path(config)
        self.overrides: list[str] = []
        for flag, value in (("--runs", runs), ("--seed", seed), ("--observer", observer), ("--omega-o", omega_o)):
            if value is not None:
                self.overrides += [flag, str(value)]
        self.strato = Path(strato) if strato is not None else default_strato()
        # FMU mode: "controller", "plant" and optionally "names" (the plant's name map).
        self.fmu: dict[str, Path] | None = None
        if fmu or plant_fmu or controller_fmu or plant_names:
            self.fmu = fmu_files(controller_fmu, plant_fmu, plant_names)

    def fmu_args(self, paths: Mapping[str, str | os.PathLike[str]]) -> list[str]:
        """The FMU-mode options of strato, with the given paths of the three files."""
        if self.fmu is None:
            return []
        args = ["--controller-fmu", str(paths["controller"]), "--plant-fmu", str(paths["plant"])]
        if "names" in paths:
            args += ["--plant-names", str(paths["names"])]
        return args

    def run(self, *args: str) -> str:
        """strato campaign CONFIG <overrides> <args> <FMU options> here; its stdout."""
        cmd = [str(self.strato), "campaign", str(self.config), *self.overrides, *args, *self.fmu_args(self.fmu or {})]
        try:
            p = subprocess.run(cmd, capture_output=True, text=True, timeout=LOCAL_TIMEOUT, check=False)
        except subprocess.TimeoutExpired as e:
            raise CampaignError(f"{' '.join(cmd)} did not finish in {LOCAL_TIMEOUT:g} s") from e
        except OSError as e:
            raise CampaignError(
                f"{self.strato}: {e} (build it with `cargo build --release -p strato-cli`, "
                "set $STRATO or pass --strato PATH)"
            ) from e
        if p.returncode != 0:
            raise CampaignError(p.stderr.strip() or f"{' '.join(cmd)} exited with {p.returncode}")
        return p.stdout

    def todo(self, out: Path) -> list[int]:
        """Opens out/cases.csv (checks it holds this campaign, keeps its complete rows) and
        returns the indices still to run."""
        todo: list[int] = []
        for line in self.run("--out", str(out), "--todo").split():
            a, b = line.split("..")
            todo.extend(range(int(a), int(b)))
        return todo


def fmu_files(
    controller_fmu: str | os.PathLike[str] | None,
    plant_fmu: str | os.PathLike[str] | None,
    plant_names: str | os.PathLike[str] | None,
) -> dict[str, Path]:
    """The FMU-mode files (the packaged FMUs where none is given); each must exist."""
    fmu_dir = default_fmu_dir()
    files = {
        "controller": Path(controller_fmu or fmu_dir / "StratoController.fmu"),
        "plant": Path(plant_fmu or fmu_dir / "StratoAirship.fmu"),
    }
    if plant_names is not None:
        files["names"] = Path(plant_names)
    for what, path in files.items():
        if not path.is_file():
            kind, hint = ("file", "") if what == "names" else ("FMU", FMU_HINT)
            raise CampaignError(f"{what} {kind} {path} not found{hint}")
    return files


def ranges(indices: Sequence[int]) -> str:
    """`0..3,5,7..9` for [0, 1, 2, 5, 7, 8] (the --cases syntax)."""
    parts: list[str] = []
    k = 0
    while k < len(indices):
        start = end = indices[k]
        while k + 1 < len(indices) and indices[k + 1] == end + 1:
            end += 1
            k += 1
        parts.append(str(start) if end == start else f"{start}..{end + 1}")
        k += 1
    return ",".join(parts)


def chunk_size(cases: int, threads: int) -> int:
    """Cases per task: about CHUNKS_PER_THREAD tasks per worker thread, at most MAX_CHUNK."""
    return max(1, min(MAX_CHUNK, math.ceil(cases / (max(1, threads) * CHUNKS_PER_THREAD))))


def chunks(todo: Sequence[int], size: int) -> list[list[int]]:
    """`todo` cut into consecutive lists of `size` indices (the last one shorter)."""
    return [list(todo[i : i + size]) for i in range(0, len(todo), size)]


class StratoFiles(WorkerPlugin):
    """The files a worker needs (the strato binary unless it is installed there, the campaign
    file, the FMUs), written once per worker into a private folder from bytes the client sends,
    so that a remote worker needs no checkout and no shared file system."""

    def __init__(self, files: Mapping[str, bytes], name: str) -> None:
        self.files = dict(files)  # file name -> bytes
        self.name = name
        self.root: str | None = None

    def setup(self, worker: Any = None) -> None:  # noqa: ANN401 (distributed's Worker)
        self.root = tempfile.mkdtemp(prefix="strato-worker-")
        for name, data in self.files.items():
            path = Path(self.root) / name
            path.write_bytes(data)
            if name == "strato":
                path.chmod(path.stat().st_mode | stat.S_IXUSR | stat.S_IXGRP | stat.S_IXOTH)

    def teardown(self, worker: Any = None) -> None:  # noqa: ANN401 (distributed's Worker)
        if self.root:
            shutil.rmtree(self.root, ignore_errors=True)
            self.root = None

    def path(self, name: str) -> str:
        """Where file `name` is on this worker."""
        if self.root is None:
            raise RuntimeError(f"worker plugin {self.name} was not set up")
        return str(Path(self.root) / name)


def run_chunk(plugin_name: str, argv: Sequence[str], cases: str, timeout: float = CHUNK_TIMEOUT) -> str:
    """The Dask task: the CSV rows of `cases` (a --cases list), run by strato on this worker.
    `argv` holds `@name` for the files of the worker plugin."""
    from distributed import get_worker

    worker = get_worker()
    files = worker.plugins[plugin_name]
    cmd = [files.path(a[1:]) if a.startswith("@") else a for a in argv]
    cmd += ["--cases", cases, "--rows-only", "--jobs", "1"]
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, check=False)
    except subprocess.TimeoutExpired as e:
        raise RuntimeError(f"strato on {worker.address} did not finish cases {cases} in {timeout:g} s") from e
    if p.returncode != 0:
        raise RuntimeError(f"strato on {worker.address} exited with {p.returncode}: {p.stderr.strip()}")
    return p.stdout


def start_client(
    scheduler: str | None = None, workers: int = 2, timeout: float = CONNECT_TIMEOUT
) -> tuple[Client, LocalCluster | None]:
    """A client of the cluster at `scheduler`, or of a new LocalCluster of `workers` processes."""
    try:
        from distributed import Client, LocalCluster
    except ImportError as e:
        raise CampaignError("dask[distributed] is not installed here (pip install 'dask[distributed]')") from e
    if scheduler:
        try:
            return Client(scheduler, timeout=f"{timeout}s"), None
        except (OSError, TimeoutError, ValueError) as e:
            raise CampaignError(f"cannot reach the Dask scheduler at {scheduler}: {e}") from e
    # One thread per worker process: each task is one single-threaded strato process.
    cluster = LocalCluster(
        n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None, silence_logs=40
    )
    return Client(cluster), cluster


def progress_bar(total: int) -> Any:  # noqa: ANN401 (tqdm's bar; tqdm ships no type hints)
    """A progress bar on stderr (cases done / total, cases per second); silent when stderr is
    not a terminal."""
    from tqdm import tqdm

    return tqdm(
        total=total, unit="case", desc="campaign", file=sys.stderr, dynamic_ncols=True, disable=None, smoothing=0.1
    )


def worker_files(campaign: Campaign, worker_strato: str | None) -> tuple[dict[str, bytes], dict[str, str]]:
    """The files to upload (name -> bytes) and the FMU paths as the task's `@name` arguments."""
    files = {"config.toml": campaign.config.read_bytes()}
    if worker_strato is None:
        try:
            files["strato"] = campaign.strato.read_bytes()
        except OSError as e:
            raise CampaignError(f"{campaign.strato}: {e} (set $STRATO or pass --strato PATH)") from e
    paths = {}
    for what, path in (campaign.fmu or {}).items():
        files[f"{what}{path.suffix}"] = path.read_bytes()
        paths[what] = f"@{what}{path.suffix}"
    return files, paths


def cluster_threads(client: Client) -> int:
    """The worker threads of the cluster, waiting for a first worker if there is none yet."""
    threads = sum(client.nthreads().values())
    if threads == 0:
        client.wait_for_workers(1, timeout=60)
        threads = sum(client.nthreads().values())
    return threads


def install_files(client: Client, files: Mapping[str, bytes]) -> tuple[str, str]:
    """Uploads this module and registers the StratoFiles plugin on every worker (also on those
    that join later); returns the plugin's name and the digest that names the tasks."""
    digest = hashlib.sha256(b"".join(k.encode() + v for k, v in sorted(files.items()))).hexdigest()[:16]
    name = f"strato-files-{digest}"
    # This module (the plugin and the task) too: the workers need no checkout.
    client.upload_file(str(Path(__file__).resolve()))
    client.register_plugin(StratoFiles(files, name), name=name)
    return name, digest


def remove_files(client: Client, name: str) -> None:
    """Unregisters the plugin: each worker removes its folder."""
    try:
        client.unregister_worker_plugin(name)
    except (OSError, TimeoutError, ValueError) as e:
        # A worker gone meanwhile; its folder is a temporary one anyway.
        log.info("unregistering %s: %s", name, e)


def chunk_rows(text: str, part: Sequence[int]) -> list[str]:
    """The rows of a finished chunk, checked to be exactly the chunk's cases in order."""
    lines = text.splitlines()
    got = [line.split(",", 1)[0] for line in lines]
    if got != [str(i) for i in part]:
        raise CampaignError(f"the chunk of cases {ranges(part)} returned rows of cases {got}")
    return lines


def collect_rows(
    client: Client,
    futures: Mapping[Future, list[int]],
    csv: Path,
    on_chunk: OnChunk | None,
    total: int,
) -> int:
    """Appends each chunk's rows to `csv` as it finishes; returns the rows appended."""
    from distributed import as_completed

    appended = 0
    bar = progress_bar(total)
    try:
        with csv.open("a") as f:
            for fut in as_completed(futures):
                part = futures[fut]
                try:
                    text = fut.result()
                except Exception as e:  # any failure of the task (its error, KilledWorker, ...)
                    for other in futures:
                        other.cancel()
                    raise CampaignError(
                        f"the chunk of cases {ranges(part)} failed: {type(e).__name__}: {e}; the rows written "
                        f"so far are kept in {csv}: run the campaign again to finish it"
                    ) from e
                lines = chunk_rows(text, part)
                # A chunk's rows are written once, when its (single) result arrives: a chunk
                # retried after a lost worker is never written twice.
                f.write("".join(line + "\n" for line in lines))
                f.flush()
                appended += len(lines)
                bar.update(len(lines))
                if on_chunk:
                    on_chunk(client, appended, total)
    finally:
        bar.close()
    return appended


class DaskRun(TypedDict):
    """What run_chunks did: rows appended, tasks, wall time of the cases, who ran them."""

    appended: int
    chunks: int
    seconds: float
    runner: str


def run_chunks(
    client: Client,
    campaign: Campaign,
    todo: Sequence[int],
    csv: Path,
    *,
    worker_strato: str | None,
    chunk: int | None,
    on_chunk: OnChunk | None,
    chunk_timeout: float,
) -> DaskRun:
    """Runs the cases `todo` on the client's cluster, appending their rows to `csv`."""
    threads = cluster_threads(client)
    files, paths = worker_files(campaign, worker_strato)
    name, digest = install_files(client, files)
    argv = [worker_strato or "@strato", "campaign", "@config.toml", *campaign.overrides, *campaign.fmu_args(paths)]
    parts = chunks(todo, chunk or chunk_size(len(todo), threads))
    start = time.perf_counter()
    futures = {
        client.submit(
            run_chunk,
            name,
            argv,
            ranges(part),
            chunk_timeout,
            pure=False,
            key=f"strato-chunk-{part[0]}-{part[-1]}-{digest}",
        ): part
        for part in parts
    }
    appended = collect_rows(client, futures, csv, on_chunk, len(todo))
    seconds = time.perf_counter() - start
    remove_files(client, name)
    runner = f"{len(client.nthreads())} Dask workers ({threads} threads)"
    return {"appended": appended, "chunks": len(parts), "seconds": seconds, "runner": runner}


def run_campaign(
    campaign: Campaign,
    out: str | os.PathLike[str],
    scheduler: str | None = None,
    workers: int = 2,
    worker_strato: str | None = None,
    chunk: int | None = None,
    on_chunk: OnChunk | None = None,
    connect_timeout: float = CONNECT_TIMEOUT,
    chunk_timeout: float = CHUNK_TIMEOUT,
) -> CampaignResult:
    """Runs (or resumes) the campaign on Dask into out/cases.csv, then writes summary.txt and
    report.html with strato. A LocalCluster (no `scheduler`) starts worker processes: call this
    under `if __name__ == "__main__":` in a script."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    todo = campaign.todo(out)
    done: DaskRun = {"appended": 0, "chunks": 0, "seconds": 0.0, "runner": ""}
    report: list[str] = []
    if todo:
        client, cluster = start_client(scheduler, workers, connect_timeout)
        try:
            done = run_chunks(
                client,
                campaign,
                todo,
                out / "cases.csv",
                worker_strato=worker_strato,
                chunk=chunk,
                on_chunk=on_chunk,
                chunk_timeout=chunk_timeout,
            )
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
        report = ["--ran", str(len(todo)), "--elapsed", repr(done["seconds"]), "--runner", done["runner"]]
    summary = campaign.run("--out", str(out), "--report-only", *report)
    return {
        "summary": summary,
        "ran": len(todo),
        "appended": done["appended"],
        "chunks": done["chunks"],
        "seconds": done["seconds"],
    }


class Tune(Campaign):
    """A `strato tune` of a campaign file, driven through its ask/tell interface: the optimizer
    state stays in strato (DIR/state.jsonl), Python only moves JSON lines between strato calls."""

    def __init__(
        self,
        config: str | os.PathLike[str],
        law: str,
        params: str | None = None,
        budget: int | None = None,
        seed: int | None = None,
        strato: str | os.PathLike[str] | None = None,
        held_out_runs: int | None = None,
        held_out_duration: float | None = None,
    ) -> None:
        super().__init__(config, strato=strato)
        self.overrides = ["--law", law]
        for flag, value in (
            ("--params", params),
            ("--budget", budget),
            ("--seed", seed),
            ("--held-out-runs", held_out_runs),
            ("--held-out-duration", held_out_duration),
        ):
            if value is not None:
                self.overrides += [flag, str(value)]

    def run(self, *args: str, stdin: str | None = None) -> str:
        """strato tune CONFIG <overrides> <args> here, with `stdin` as its input; its stdout."""
        cmd = [str(self.strato), "tune", str(self.config), *self.overrides, *args]
        try:
            p = subprocess.run(cmd, input=stdin, capture_output=True, text=True, timeout=LOCAL_TIMEOUT, check=False)
        except subprocess.TimeoutExpired as e:
            raise CampaignError(f"{' '.join(cmd)} did not finish in {LOCAL_TIMEOUT:g} s") from e
        except OSError as e:
            raise CampaignError(f"{self.strato}: {e} (set $STRATO or pass --strato PATH)") from e
        if p.returncode != 0:
            raise CampaignError(p.stderr.strip() or f"{' '.join(cmd)} exited with {p.returncode}")
        return p.stdout


class TuneResult(TypedDict):
    """What run_tune returns."""

    summary: str  # strato tune's summary (tables, held-out comparison)
    evaluated: int  # candidates evaluated on Dask by this call
    generations: int  # generations asked by this call
    seconds: float  # wall time of those evaluations
    runner: str  # who ran them


def run_candidate(plugin_name: str, argv: Sequence[str], ask: str, timeout: float = CHUNK_TIMEOUT) -> str:
    """The Dask task of a tune: the result line of one candidate (a line of `strato tune --ask`),
    evaluated on every case of the campaign by strato on this worker."""
    from distributed import get_worker

    worker = get_worker()
    files = worker.plugins[plugin_name]
    cmd = [files.path(a[1:]) if a.startswith("@") else a for a in argv]
    cmd += ["--evaluate", "--jobs", "1"]
    try:
        p = subprocess.run(cmd, input=ask + "\n", capture_output=True, text=True, timeout=timeout, check=False)
    except subprocess.TimeoutExpired as e:
        raise RuntimeError(f"strato on {worker.address} did not evaluate a candidate in {timeout:g} s") from e
    if p.returncode != 0:
        raise RuntimeError(f"strato on {worker.address} exited with {p.returncode}: {p.stderr.strip()}")
    return p.stdout


def tell_results(tune: Tune, out: Path, futures: Mapping[Future, int], on_result: OnChunk | None, bar: Any) -> int:  # noqa: ANN401 (tqdm)
    """Tells strato each candidate's result as it arrives (so a killed client or worker loses no
    finished evaluation); returns how many were told."""
    from distributed import as_completed

    told = 0
    for fut in as_completed(futures):
        try:
            line = fut.result()
        except Exception as e:  # any failure of the task (its error, KilledWorker, ...)
            for other in futures:
                other.cancel()
            raise CampaignError(
                f"candidate {futures[fut]} failed: {type(e).__name__}: {e}; the evaluations told so far are kept "
                f"in {out / 'state.jsonl'}: run the tune again to finish it"
            ) from e
        tune.run("--out", str(out), "--tell", "-", stdin=line)
        told += 1
        bar.update(1)
        if on_result:
            on_result(fut.client, told, len(futures))
    return told


def run_generations(
    client: Client,
    tune: Tune,
    out: Path,
    *,
    worker_strato: str | None,
    on_result: OnChunk | None,
    task_timeout: float,
) -> tuple[int, int, float]:
    """Asks strato for each generation's candidates and evaluates them as Dask tasks, one task
    per candidate, until the budget is spent; returns (evaluated, generations, seconds)."""
    from tqdm import tqdm

    threads = cluster_threads(client)
    files, _ = worker_files(tune, worker_strato)
    name, digest = install_files(client, files)
    argv = [worker_strato or "@strato", "tune", "@config.toml", *tune.overrides]
    evaluated = generations = 0
    bar = tqdm(unit="candidate", desc="tune", file=sys.stderr, dynamic_ncols=True, disable=None)
    start = time.perf_counter()
    try:
        while asks := tune.run("--out", str(out), "--ask").splitlines():
            indices = [int(json.loads(line)["index"]) for line in asks]
            futures = {
                client.submit(
                    run_candidate, name, argv, line, task_timeout, pure=False, key=f"strato-tune-{i}-{digest}"
                ): i
                for line, i in zip(asks, indices, strict=True)
            }
            evaluated += tell_results(tune, out, futures, on_result, bar)
            generations += 1
    finally:
        bar.close()
    seconds = time.perf_counter() - start
    remove_files(client, name)
    log.info("%d candidates on %d worker threads", evaluated, threads)
    return evaluated, generations, seconds


def run_tune(
    tune: Tune,
    out: str | os.PathLike[str],
    scheduler: str | None = None,
    workers: int = 2,
    worker_strato: str | None = None,
    on_result: OnChunk | None = None,
    connect_timeout: float = CONNECT_TIMEOUT,
    task_timeout: float = CHUNK_TIMEOUT,
) -> TuneResult:
    """Runs (or resumes) the tune with every candidate evaluated on Dask, then lets strato write
    tuned.toml, history.csv, report.html and the held-out comparison: the same bytes as a local
    `strato tune` of the same file, law, parameters, seed and budget. Call it under
    `if __name__ == "__main__":` when it starts a LocalCluster."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    evaluated = generations = 0
    seconds = 0.0
    runner = ""
    if tune.run("--out", str(out), "--ask"):
        client, cluster = start_client(scheduler, workers, connect_timeout)
        try:
            evaluated, generations, seconds = run_generations(
                client, tune, out, worker_strato=worker_strato, on_result=on_result, task_timeout=task_timeout
            )
            runner = f"{len(client.nthreads())} Dask workers ({sum(client.nthreads().values())} threads)"
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
    summary = tune.run("--out", str(out), "--quiet")
    return {
        "summary": summary,
        "evaluated": evaluated,
        "generations": generations,
        "seconds": seconds,
        "runner": runner,
    }


def tune_parser() -> argparse.ArgumentParser:
    """The command line of `strato-campaign tune`."""
    ap = argparse.ArgumentParser(
        prog="strato-campaign tune",
        description="`strato tune` of a campaign file with every candidate evaluated as a Dask task.",
    )
    add = ap.add_argument
    add("config", help="campaign file (TOML, with an optional [objective] table; docs/scenario.md)")
    add("--law", required=True, choices=["bnftsmc", "bsmc"], help="the law to tune")
    add("--params", help="parameters to tune, comma-separated core names (as strato tune)")
    add("--budget", type=int, help="candidate evaluations (as strato tune, default 600)")
    add("--seed", type=int, help="seed of the optimizer (as strato tune, default 1)")
    add("--held-out-runs", type=int, help="held-out cases (as strato tune)")
    add("--held-out-duration", type=float, help="duration of the held-out cases [s] (as strato tune)")
    add("--out", default="out/tune-dask", help="output folder (state.jsonl, tuned.toml, history.csv, report.html)")
    add("--scheduler", help="address of a running Dask scheduler (default: start a LocalCluster)")
    add("--workers", type=int, default=2, help="LocalCluster worker processes (default 2)")
    add("--connect-timeout", type=float, default=CONNECT_TIMEOUT, help="seconds to wait for the scheduler")
    add("--task-timeout", type=float, default=CHUNK_TIMEOUT, help="seconds one candidate's strato process may take")
    add("--strato", help="the strato binary here (default $STRATO, else target/release/strato, else strato on PATH)")
    add("--worker-strato", help="path of an installed strato binary on the workers (default: upload this one)")
    return ap


def tune_main(argv: list[str]) -> int:
    """`strato-campaign tune`; its exit status (0, 2 for a tune that cannot run, 130 when interrupted)."""
    ap = tune_parser()
    a = ap.parse_args(argv)
    if a.workers < 1 or a.task_timeout <= 0:
        ap.error("invalid --workers or --task-timeout: allowed >= 1 and > 0")
    try:
        if not Path(a.config).is_file():
            raise CampaignError(f"{a.config}: no such campaign file")
        tune = Tune(a.config, a.law, a.params, a.budget, a.seed, a.strato, a.held_out_runs, a.held_out_duration)
        r = run_tune(
            tune,
            a.out,
            a.scheduler,
            a.workers,
            a.worker_strato,
            connect_timeout=a.connect_timeout,
            task_timeout=a.task_timeout,
        )
    except CampaignError as e:
        print(f"strato-campaign tune: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"strato-campaign tune: interrupted; run again to resume from {a.out}", file=sys.stderr)
        return 130
    print(r["summary"], end="")
    if r["evaluated"]:
        rate = r["evaluated"] / r["seconds"] if r["seconds"] > 0 else float("nan")
        n, secs = r["evaluated"], r["seconds"]
        print(f"this call: {n} evaluations in {secs:.1f} s on {r['runner']}: {rate:.2f} evaluations/s")
    return 0


def parser() -> argparse.ArgumentParser:
    """The command line of strato-campaign."""
    ap = argparse.ArgumentParser(prog="strato-campaign", description=(__doc__ or "").split("\n\n")[0])
    add = ap.add_argument
    add("config", help="campaign file (TOML; see `strato campaign --print-example`)")
    add("--runs", type=int, help="number of cases (overrides the file)")
    add("--seed", type=int, help="campaign seed (overrides the file)")
    add("--observer", choices=["eso", "discrete"], help="observer of every sampled case (as strato campaign)")
    add("--omega-o", help="discrete-observer bandwidth, one number or six comma-separated (as strato campaign)")
    add("--out", default="out/campaign-dask", help="output folder (cases.csv, summary.txt, report.html)")
    add("--scheduler", help="address of a running Dask scheduler (default: start a LocalCluster)")
    add("--workers", type=int, default=2, help="LocalCluster worker processes (default 2)")
    add(
        "--connect-timeout",
        type=float,
        default=CONNECT_TIMEOUT,
        help=f"seconds to wait for the scheduler (default {CONNECT_TIMEOUT:g})",
    )
    add("--chunk", type=int, help="cases per Dask task (default: about 4 tasks per worker thread)")
    add(
        "--chunk-timeout",
        type=float,
        default=CHUNK_TIMEOUT,
        help=f"seconds one task's strato process may take (default {CHUNK_TIMEOUT:g})",
    )
    add("--strato", help="the strato binary here (default $STRATO, else target/release/strato, else strato on PATH)")
    add("--worker-strato", help="path of an installed strato binary on the workers (default: upload this one)")
    add("--fmu", action="store_true", help="FMU mode with the packaged FMUs ($STRATO_FMU_DIR or target/fmu)")
    add("--plant-fmu", help="FMU mode: the plant FMU (default the packaged StratoAirship.fmu)")
    add("--controller-fmu", help="FMU mode: the controller FMU (default the packaged StratoController.fmu)")
    add("--plant-names", help="FMU mode: TOML map of the packaged airship's variable names to the plant's")
    return ap


def main(argv: Iterable[str] | None = None) -> int:
    """The strato-campaign command; its exit status (0, 2 for a campaign that cannot run, 130
    when interrupted)."""
    args = sys.argv[1:] if argv is None else list(argv)
    if args[:1] == ["tune"]:
        return tune_main(args[1:])
    ap = parser()
    a = ap.parse_args(args)
    for flag, value in (("--workers", a.workers), ("--chunk", a.chunk)):
        if value is not None and value < 1:
            ap.error(f"invalid {flag} {value}: allowed >= 1")
    if a.chunk_timeout <= 0:
        ap.error(f"invalid --chunk-timeout {a.chunk_timeout:g}: allowed > 0")
    try:
        if not Path(a.config).is_file():
            raise CampaignError(f"{a.config}: no such campaign file")
        campaign = Campaign(
            a.config,
            a.runs,
            a.seed,
            a.observer,
            a.omega_o,
            a.strato,
            fmu=a.fmu,
            controller_fmu=a.controller_fmu,
            plant_fmu=a.plant_fmu,
            plant_names=a.plant_names,
        )
        result = run_campaign(
            campaign,
            a.out,
            a.scheduler,
            a.workers,
            a.worker_strato,
            a.chunk,
            connect_timeout=a.connect_timeout,
            chunk_timeout=a.chunk_timeout,
        )
    except CampaignError as e:
        print(f"strato-campaign: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(
            f"strato-campaign: interrupted; the finished rows are in {Path(a.out) / 'cases.csv'} (run again to resume)",
            file=sys.stderr,
        )
        return 130
    print(result["summary"], end="")
    return 0


if __name__ == "__main__":
    sys.exit(main())
