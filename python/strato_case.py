"""One campaign case run through the packaged FMUs (fmu.md), exactly as `strato campaign` runs it
natively (cli/src/campaign_run.rs): the sampled closed loop of scenario.md, the metrics of
core/src/metrics.rs, the divergence check, the pass criteria and the CSV row, byte for byte.

A case is one line of `strato campaign CONFIG --plan` (a dict). The FMUs are unpacked once per
process (per Dask worker, by the `StratoFmus` worker plugin); every case instantiates its own
controller and airship and frees them at the end.
"""
import io
import math
import os
import shutil
import tempfile
import zipfile
from ctypes import byref, c_double, c_uint
from pathlib import Path

import numpy as np

from fmpy import calloc, free, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (FMU2Slave, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                       fmi2CallbackFunctions, fmi2CallbackLoggerTYPE)
from fmpy.logging import addLoggerProxy
from distributed.diagnostics.plugin import WorkerPlugin

from rust_format import display, exponent, fixed
from strato_metrics import MetricsAccumulator, position_norm

AXES = ("x", "y", "z", "phi", "theta", "psi")
FORCES = ("Fx", "Fy", "Fz", "Mx", "My", "Mz")
LAW_CODES = {"bnftsmc": 1, "bsmc": 2}
SWITCHING_CODES = {"sign": 1, "sat": 2, "tanh": 3}
CONTROLLER_SCALARS = ("l", "h", "a1", "a2", "a3", "k1", "k2", "boundary_layer", "max_step")
CONTROLLER_VECTORS = ("r1", "r2", "c1", "c2", "rho_s", "eta", "u_max", "u_min")
# The controller FMU's reference_source = 1 is core's default helix (reference.rs); it has no
# parameters for another helix, nor for the observer's initial estimates.
PAPER_HELIX = {"radius": 500.0, "omega": 0.01, "climb_rate": 1.0, "altitude": 20000.0}
# Chunk length of run_case() in campaign_run.rs: a diverged case still runs to the end of its
# chunk there, and a step error inside that chunk then wins over the divergence.
DIVERGENCE_CHUNK = 1000
WARNING = 1
METRIC_COLUMNS = 15


def unsupported(case):
    """Why the FMU path cannot run this case exactly as native does ([] if it can)."""
    s = case["scenario"]
    why = []
    if case["measurement"] != "sampled":
        why.append(f"measurement = {case['measurement']}: allowed sampled (the FMUs are sampled-data)")
    if any(v != 0.0 for v in s["noise"]["std"]):
        why.append(f"noise.std = {s['noise']['std']}: allowed all 0 (the FMU loop has no measurement noise)")
    d = s["disturbance"]
    if d["kind"] == "paper":
        if d.get("scale", 1.0) != 1.0 or d.get("frequency_scale", 1.0) != 1.0:
            why.append(f"disturbance scale = {d.get('scale', 1.0)}, frequency_scale = {d.get('frequency_scale', 1.0)}: "
                       "allowed 1 and 1 (the airship FMU has only paper_disturbance on/off)")
    elif d["kind"] != "none":
        why.append(f"disturbance kind = {d['kind']}: allowed paper or none")
    if s["reference"] != PAPER_HELIX:
        why.append(f"reference = {s['reference']}: allowed the paper helix {PAPER_HELIX} (reference_source = 1)")
    c = s["controller"]
    for key in ("x2_hat0", "d_hat0"):
        if any(v != 0.0 for v in c.get(key, [0.0] * 6)):
            why.append(f"controller.{key} = {c[key]}: allowed all 0 (no such FMU parameter)")
    known = set(CONTROLLER_SCALARS) | set(CONTROLLER_VECTORS) | {"law", "switching", "x2_hat0", "d_hat0"}
    for key in sorted(set(c) - known):
        why.append(f"controller.{key}: no such FMU parameter")
    if c.get("law") not in LAW_CODES or c.get("switching") not in SWITCHING_CODES:
        why.append(f"controller law = {c.get('law')}, switching = {c.get('switching')}: allowed "
                   f"{sorted(LAW_CODES)} and {sorted(SWITCHING_CODES)}")
    return why


class FmuFile:
    """One unpacked FMU: its directory, model description and value references by name."""

    def __init__(self, fmu_bytes, directory):
        with zipfile.ZipFile(io.BytesIO(fmu_bytes)) as z:
            z.extractall(directory)
        self.directory = directory
        self.md = read_model_description(os.path.join(directory, "modelDescription.xml"))
        self.vars = {v.name: v for v in self.md.modelVariables}

    def vr(self, names):
        return (c_uint * len(names))(*[self.vars[n].valueReference for n in names])


class StratoFmus(WorkerPlugin):
    """The controller and airship FMUs unpacked once into a private directory. As a Dask worker
    plugin it does that once per worker, from bytes sent by the client, so that a remote worker
    never needs the repository on its disk."""

    name = "strato-fmus"

    def __init__(self, controller_bytes, airship_bytes):
        self.controller_bytes = controller_bytes
        self.airship_bytes = airship_bytes
        self.root = None

    @classmethod
    def from_dir(cls, fmu_dir):
        d = Path(fmu_dir)
        return cls((d / "StratoController.fmu").read_bytes(), (d / "StratoAirship.fmu").read_bytes())

    def setup(self, worker=None):
        self.root = tempfile.mkdtemp(prefix="strato-fmus-")
        self.controller = FmuFile(self.controller_bytes, os.path.join(self.root, "controller"))
        self.airship = FmuFile(self.airship_bytes, os.path.join(self.root, "airship"))
        return self

    def teardown(self, worker=None):
        if self.root:
            shutil.rmtree(self.root, ignore_errors=True)
            self.root = None

    def __getstate__(self):
        # Only the bytes travel; each process unpacks its own copy in setup().
        return {"controller_bytes": self.controller_bytes, "airship_bytes": self.airship_bytes}

    def __setstate__(self, state):
        self.__init__(state["controller_bytes"], state["airship_bytes"])


class FmuError(Exception):
    """An FMI call returned Error/Discard/Fatal; the message is what the FMU logged."""


def _log(env, name, status, category, message):
    if status > WARNING:
        _ERRORS.setdefault(name.decode(errors="replace"), []).append(message.decode(errors="replace"))


# fmpy's logger proxy (it formats the variadic message) keeps ONE Python logger per process, so
# every instance registers this same one, which files messages by instance name.
_ERRORS = {}
_LOGGER = fmi2CallbackLoggerTYPE(_log)


class Instance:
    """An FMU2Slave with a logger that keeps the last error message, and raw FMI calls for the
    per-step path (preallocated ctypes arrays, no list building per call)."""

    def __init__(self, fmu, name):
        self.file = fmu
        self.name = name
        self.errors = _ERRORS.setdefault(name, [])
        self.slave = FMU2Slave(guid=fmu.md.guid, unzipDirectory=fmu.directory,
                               modelIdentifier=fmu.md.coSimulation.modelIdentifier, instanceName=name)
        cb = fmi2CallbackFunctions()
        cb.logger = _LOGGER
        cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        addLoggerProxy(byref(cb))
        self.callbacks = cb  # must outlive the instance
        self.slave.instantiate(callbacks=cb, loggingOn=False)
        f = self.slave._functions
        self.c = self.slave.component
        self._set_real, self._get_real, self._do_step = f["fmi2SetReal"], f["fmi2GetReal"], f["fmi2DoStep"]

    def fail(self, what):
        msg = self.errors[-1] if self.errors else f"{what} failed"
        return FmuError(f"{self.name}: {msg}")

    def initialize(self, values):
        """setupExperiment(0), then every parameter in initialization mode. A refused value
        (the FMU validates them as core does) is an FmuError with the FMU's message."""
        try:
            self.slave.setupExperiment(startTime=0.0)
            self.slave.enterInitializationMode()
            for name, value in values.items():
                v = self.file.vars[name]
                if v.type == "Boolean":
                    self.slave.setBoolean([v.valueReference], [bool(value)])
                elif v.type == "Integer":
                    self.slave.setInteger([v.valueReference], [int(value)])
                else:
                    self.slave.setReal([v.valueReference], [float(value)])
            self.slave.exitInitializationMode()
        except FMICallException as e:
            raise self.fail(str(e))

    def set_real(self, vr, n, buf):
        if self._set_real(self.c, vr, n, buf) > WARNING:
            raise self.fail("fmi2SetReal")

    def get_real(self, vr, n, buf):
        if self._get_real(self.c, vr, n, buf) > WARNING:
            raise self.fail("fmi2GetReal")

    def do_step(self, t, h):
        if self._do_step(self.c, t, h, 1) > WARNING:
            raise self.fail("fmi2DoStep")

    def free(self):
        try:
            self.slave.terminate()
        except Exception:
            pass  # an instance in error cannot terminate; freeing it is still allowed
        self.slave.freeInstance()
        _ERRORS.pop(self.name, None)


def controller_values(case):
    c = case["scenario"]["controller"]
    v = {"law": LAW_CODES[c["law"]], "reference_source": 1, "switching": SWITCHING_CODES[c["switching"]]}
    for key in CONTROLLER_SCALARS:
        v[key] = c[key]
    for key in CONTROLLER_VECTORS:
        for i, x in enumerate(c[key]):
            v[f"{key}[{i + 1}]"] = x
    v.update(case["nominal"])
    return v


def airship_values(case):
    s = case["scenario"]
    init = s["initial"]
    x0 = init["position"] + init["attitude"] + init["velocity"] + init["angular_velocity"]
    v = dict(zip(("x0", "y0", "z0", "phi0", "theta0", "psi0", "u0", "v0", "w0", "p0", "q0", "r0"), x0))
    v["paper_disturbance"] = s["disturbance"]["kind"] == "paper"
    # The native sampled mode advances the plant with the controller's max_step too.
    v["max_step"] = s["controller"]["max_step"]
    v.update(case["plant"])
    return v


def steps(duration, dt):
    """Scenario::steps(): libm::round(duration / dt), halves away from zero."""
    x = duration / dt
    r = math.floor(x)
    return int(r + 1 if x - r >= 0.5 else r)


def _norm3(v):
    return math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])


def run_case(case, fmus):
    """Runs one case to the end or to its first failure; the outcome of campaign_run::run_case."""
    why = unsupported(case)
    if why:
        return {"metrics": None, "failure": "not expressible through the FMUs: " + "; ".join(why),
                "missed": None, "pass": False}
    ctrl = ship = None
    try:
        ctrl = Instance(fmus.controller, f"controller-{case['index']}")
        ship = Instance(fmus.airship, f"airship-{case['index']}")
        ctrl.initialize(controller_values(case))
        ship.initialize(airship_values(case))
        return _closed_loop(case, ctrl, ship)
    except FmuError as e:
        return {"metrics": None, "failure": str(e), "missed": None, "pass": False}
    except Exception as e:  # an fmpy exception during setup: still one failed case
        return {"metrics": None, "failure": f"{type(e).__name__}: {e}", "missed": None, "pass": False}
    finally:
        for inst in (ctrl, ship):
            if inst is not None:
                inst.free()


def _closed_loop(case, ctrl, ship):
    s = case["scenario"]
    dt = s["dt"]
    n = steps(s["duration"], dt)
    limit = case["criteria"]["divergence"]
    x1_vr = ship.file.vr(list(AXES))
    y_vr = ctrl.file.vr([f"y.{a}" for a in AXES])
    out_vr = ctrl.file.vr([f"u.{f}" for f in FORCES] + [f"err.{a}" for a in AXES])
    err_vr = ctrl.file.vr([f"err.{a}" for a in AXES])
    u_vr = ship.file.vr([f"u.{f}" for f in FORCES])
    y = (c_double * 6)()
    # One chunk of samples (sat(u_k), e1_k) written by fmi2GetReal straight into numpy rows.
    chunk = np.zeros((DIVERGENCE_CHUNK, 12))
    rows = [(c_double * 12).from_buffer(chunk, 96 * j) for j in range(DIVERGENCE_CHUNK)]
    ts = np.zeros(DIVERGENCE_CHUNK)
    cc, sc = ctrl.c, ship.c
    c_set, c_get, c_step = ctrl._set_real, ctrl._get_real, ctrl._do_step
    s_set, s_get, s_step = ship._set_real, ship._get_real, ship._do_step
    metrics = MetricsAccumulator(dt)
    t = 0.0
    k = 0
    try:
        while k < n:
            m = min(DIVERGENCE_CHUNK, n - k)
            for j in range(m):
                row = rows[j]
                if s_get(sc, x1_vr, 6, y) > WARNING:          # y_k = x1(t_k) (no noise)
                    raise ship.fail("fmi2GetReal")
                if c_set(cc, y_vr, 6, y) > WARNING:
                    raise ctrl.fail("fmi2SetReal")
                if c_get(cc, out_vr, 12, row) > WARNING:      # sat(u_k), e1_k
                    raise ctrl.fail("fmi2GetReal")
                if s_set(sc, u_vr, 6, row) > WARNING:         # the first 6 of the row are u
                    raise ship.fail("fmi2SetReal")
                if c_step(cc, t, dt, 1) > WARNING:
                    raise ctrl.fail("fmi2DoStep")
                if s_step(sc, t, dt, 1) > WARNING:
                    raise ship.fail("fmi2DoStep")
                ts[j] = t
                t = t + dt  # accumulated, never k * dt
            k += m
            u, e = chunk[:m, :6], chunk[:m, 6:]
            # Checked per sample, acted on at the end of the chunk, as the native run does.
            norm = position_norm(e)
            over = np.flatnonzero(~(norm <= limit))
            if len(over):
                first = over[0]
                return {"metrics": None, "missed": None, "pass": False,
                        "failure": f"diverged: |zeta_e| = {exponent(float(norm[first]), 3)} m > {display(limit)} m "
                                   f"at t = {fixed(float(ts[first]), 3)} s"}
            metrics.record(ts[:m], e, u)
        ship.get_real(x1_vr, 6, y)
        ctrl.set_real(y_vr, 6, y)
        final = (c_double * 6)()
        ctrl.get_real(err_vr, 6, final)
    except FmuError as e:
        return {"metrics": None, "failure": f"{e} at t = {fixed(t, 3)} s", "missed": None, "pass": False}
    return judge(metrics.finish(t, final[:]), case["criteria"])


def judge(m, criteria):
    """The pass criteria of campaign_run::run_case on finished metrics."""
    mpe, after = criteria["max_position_error"], criteria["after"]
    settle = m["settle_1m"] if mpe >= 1.0 else m["settle_0p1m"]
    ok = settle is not None and settle <= after
    missed = None
    if not ok:
        if settle is not None:
            missed = (f"|zeta_e| stayed below {display(mpe)} m only from t = {fixed(settle, 3)} s "
                      f"(criterion: {display(after)} s)")
        else:
            missed = f"|zeta_e| never stayed below {display(mpe)} m (final {exponent(_norm3(m['final_error']), 4)} m)"
    return {"metrics": m, "failure": None, "missed": missed, "pass": ok}


def _fmax(values):
    acc = 0.0
    for v in values:  # fold(0.0, f64::max)
        acc = v if acc != acc else (acc if v != v else (acc if acc >= v else v))
    return acc


def row(case, outcome):
    """The CSV row of campaign_run::row (fields already escaped), in `case['columns']` order."""
    columns = case["columns"]
    drawn_keys = columns[5:columns.index("status")]
    r = [str(case["index"]), case["seed"], case["law"], case["measurement"], display(case["dt"])]
    r += [display(case["drawn"][k]) for k in drawn_keys]
    o = outcome
    r.append("error" if o["failure"] is not None else ("passed" if o["pass"] else "failed"))
    reason = o["failure"] if o["failure"] is not None else (o["missed"] or "")
    r.append(reason.replace(",", ";").replace("\n", ";").replace('"', ";"))
    m = o["metrics"]
    if m is not None:
        r += [display(m[k]) for k in ("iae_pos", "iae_att", "itae_pos", "itae_att", "ise_force", "ise_torque")]
        fe = m["final_error"]
        r.append(display(_norm3(fe[:3])))
        r.append(display(_norm3(fe[3:])))
        r += ["" if m[k] is None else display(m[k]) for k in ("settle_1m", "settle_0p1m")]
        r.append(display(_fmax(m["peak_u"][:3])))
        r.append(display(_fmax(m["peak_u"][3:])))
        tv = m["tv_u"]
        r.append(display(tv[0] + tv[1] + tv[2]))  # Iterator::sum, left to right
        r.append(display(tv[3] + tv[4] + tv[5]))
    else:
        r += [""] * (METRIC_COLUMNS - 1)
    r.append("1" if o["pass"] else "0")
    if len(r) != len(columns):
        raise ValueError(f"row of case {case['index']} has {len(r)} fields, header {len(columns)}")
    return r


def run_case_on_worker(case):
    """The Dask task: (index, CSV row) of one case, with this worker's unpacked FMUs."""
    from distributed import get_worker
    fmus = get_worker().plugins[StratoFmus.name]
    return case["index"], row(case, run_case(case, fmus))
