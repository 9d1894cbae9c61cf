"""StratoLoop.ssp, the closed loop as an SSP 1.0 system, in fmpy's SSP runner (fmpy.ssp): the SSD is
schema-valid, wires x1 -> y and u -> u, binds one nominal model to both FMUs, and the run tracks.

fmpy.ssp is a Jacobi master: every connection starts at 0.0, each component steps with the values
of the previous exchange and outputs are exchanged after all steps. So the controller's first y is
(0, 0, 0) and the next is 20 km away (core restarts the controller from it, logged once), and u
reaches the airship one step late. fmpy.ssp applies no ParameterBindings unless it is given a
parameter set, so what it runs is the FMUs' defaults: hold_output = true among them, which makes
the u it reads right after the controller's step the command of that step's sample."""
import math
import subprocess
import sys
import zipfile

import pytest
from fmpy.ssp.ssd import read_ssd

from conftest import AXES, CTRL, FMU_DIR, ROOT, Fmu

SSP = FMU_DIR / "StratoLoop.ssp"

RUN = """
import json, sys
from types import SimpleNamespace
from fmpy.ssp.simulation import simulate_ssp
# fmpy.ssp applies parameters only from a parameter set given to it (not the SSD's bindings).
params = None
if sys.argv[3] != "default":
    params = SimpleNamespace(parameters=[SimpleNamespace(name="controller.hold_output", value=float(sys.argv[3]))])
r = simulate_ssp(sys.argv[1], stop_time=200.0, step_size=float(sys.argv[2]), parameter_set=params)
h = float(sys.argv[2])
print(json.dumps({"rows": len(r), "end": float(r["time"][-1]) + h,
                  "x1": [float(r["airship." + a][-1]) for a in ("x", "y", "z", "phi", "theta", "psi")],
                  "err": [float(r["controller.err." + a][-1]) for a in ("x", "y", "z")]}))
"""


def tracking_error(t, x1):
    """e1 = x1 - x1_d(t), computed by the controller FMU itself (core's reference at t)."""
    c = Fmu(CTRL, "reference")
    c.init(start=t)
    c.set(**{f"y__{a}": v for a, v in zip(AXES, x1)})
    e = c.fmu.getReal(c.refs(["err." + a for a in AXES]))
    c.free()
    return e


def run_ssp(h, hold_output="default"):
    """simulate_ssp in a child process (fmpy's default logger prints every FMU message);
    hold_output 0.0 or 1.0 is passed to the controller as a parameter set (fmpy.ssp sets a
    Boolean to value != 0.0), "default" leaves the FMU's default."""
    out = subprocess.run([sys.executable, "-c", RUN, str(SSP), repr(h), hold_output], check=True,
                         capture_output=True, text=True, cwd=ROOT).stdout
    lines = out.splitlines()
    import json
    return json.loads(lines[-1]), [l for l in lines[:-1] if l.startswith("[")]


def test_the_ssd_is_schema_valid_and_wires_the_loop():
    ssd = read_ssd(str(SSP), validate=True)  # fmpy checks it against the SSP 1.0 schema
    system = ssd.system
    assert system.name == "StratoLoop"
    wires = {(c.startElement, c.startConnector, c.endElement, c.endConnector) for c in system.connections}
    assert wires == {("airship", a, "controller", "y." + a) for a in AXES} | {
        ("controller", "u." + u, "airship", "u." + u) for u in ("Fx", "Fy", "Fz", "Mx", "My", "Mz")}
    with zipfile.ZipFile(SSP) as z:
        assert sorted(z.namelist()) == ["SystemStructure.ssd", "resources/StratoAirship.fmu",
                                        "resources/StratoController.fmu"]
        # The FMUs inside are the packaged ones, byte for byte.
        assert z.read("resources/StratoController.fmu") == CTRL.read_bytes()
    # One nominal model: every parameter bound for both components has the same value.
    params = {}
    for comp in system.elements:
        for b in comp.parameterBindings:
            for ps in b.parameterValues:
                for p in ps.parameters:
                    value = {"true": 1.0, "false": 0.0}[p.value] if p.type == "Boolean" else float(p.value)
                    params.setdefault(p.name, {})[comp.name] = value
    shared = [n for n, by in params.items() if len(by) == 2]
    assert len(shared) == 21 and all(params[n]["controller"] == params[n]["airship"] for n in shared), shared
    assert params["y.z"]["controller"] == params["z0"]["airship"] == -19960.0
    # Bound for SSP tools that apply bindings; the FMU's default too, for those that do not.
    assert params["hold_output"] == {"controller": 1.0}
    c = Fmu(CTRL, "default").init()
    assert c.fmu.getBoolean(c.refs(["hold_output"])) == [True]
    c.free()


def final_zeta(got):
    e = tracking_error(got["end"], got["x1"])
    return math.sqrt(e[0] ** 2 + e[1] ** 2 + e[2] ** 2)


@pytest.mark.parametrize("h", [0.01, 0.005])
def test_simulate_ssp_runs_200_s_and_tracks(h):
    got, logged = run_ssp(h)
    assert got["rows"] in (round(200 / h), round(200 / h) + 1)  # fmpy accumulates t += h
    zeta = final_zeta(got)
    print(f"StratoLoop.ssp in fmpy.ssp, H = {h * 1e3:g} ms: final |zeta_e| = {zeta:.3e} m at t = {got['end']:.4f} s")
    # The loop tracks despite the Jacobi master's one-step u delay and a start 20 km from the
    # first y: the delayed u is the command the observer assumed, and its disturbance estimate
    # absorbs the delay (core measures the same pattern, core/tests/digital.rs).
    assert zeta < 1e-3, zeta
    # The controller's err.* connectors (wired to nothing) carry each sample's e1 into the
    # result: the row at t_k holds e1(t_k), the sample the controller held over the last step.
    assert math.sqrt(sum(x * x for x in got["err"])) < 1e-3, got["err"]
    restarts = [l for l in logged if "restarted the controller" in l]
    assert len(restarts) == 1 and restarts[0].startswith("[OK] ") and "19959.99" in restarts[0], logged[:5]
    assert not any(l.startswith(("[WARNING]", "[DISCARD]", "[ERROR]", "[FATAL]")) for l in logged), logged[:5]


@pytest.mark.parametrize("h", [0.01, 0.005])
def test_without_the_hold_the_jacobi_master_biases_the_loop(h):
    # Without hold_output the u fmpy.ssp reads after the step is the sample at the new time
    # computed from the previous y: the new prediction corrected with the wrong measurement.
    # The hold set explicitly is the default run; set to false it costs an order of magnitude.
    held = final_zeta(run_ssp(h, "1.0")[0])
    assert held == final_zeta(run_ssp(h)[0]), "true is the default"
    recomputed = final_zeta(run_ssp(h, "0.0")[0])
    print(f"StratoLoop.ssp in fmpy.ssp, H = {h * 1e3:g} ms: final |zeta_e| {held:.3e} m with hold_output, "
          f"{recomputed:.3e} m without")
    assert recomputed > 10 * held, (held, recomputed)
