"""Each FMU alone in fmpy.simulate_fmu, as a user would start: the airship coasting under the
paper disturbance, the controller fed a measured trajectory as an input signal, and the
controller with nothing but its DefaultExperiment."""
import json
import subprocess
import sys

import numpy as np
import pytest
from fmpy import simulate_fmu

from conftest import CTRL, ROOT, SHIP


def test_airship_alone_coasts_forward():
    r = simulate_fmu(str(SHIP), stop_time=2.0, output_interval=1e-3, output=["x", "y", "vx", "dx"])
    assert abs(r["time"][-1] - 2.0) < 1e-9
    # x0 = -40 m, 4.5 m/s body speed; the paper disturbance adds about 0.1 m/s2 along x (+0.2 m in
    # 2 s) and drag takes a little: 9.2 m.
    assert r["x"][0] == -40.0
    assert 9.0 < r["x"][-1] - r["x"][0] < 9.3
    assert np.all(np.diff(r["x"]) > 0)
    assert np.allclose(r["dx"], r["vx"], rtol=1e-2)  # level flight: x2 ~ R nu ~ nu


@pytest.mark.parametrize("observer", [1, 2])
def test_controller_alone_follows_an_input_signal(observer):
    t = np.linspace(0.0, 1.0, 101)
    signal = np.zeros(len(t), dtype=[("time", np.float64), ("y.x", np.float64), ("y.y", np.float64), ("y.z", np.float64)])
    signal["time"] = t
    signal["y.x"] = -40.0 + 4.5 * t
    signal["y.y"] = 460.0
    signal["y.z"] = -19960.0
    r = simulate_fmu(str(CTRL), stop_time=1.0, output_interval=1e-3, input=signal,
                     start_values={"observer": observer}, output=["u.Fx", "u.Mz", "err.x", "err.y", "est.dx"])
    assert len(r) == 1001
    assert np.all(np.abs(r["u.Fx"]) <= 5e4) and np.all(np.abs(r["u.Mz"]) <= 5e5)
    # e1 = y - x1_d with the helix x_d = 500 sin(0.01 t), y_d = 500 cos(0.01 t) at t = 0.
    assert abs(r["err.x"][0] - (-40.0)) < 1e-12 and abs(r["err.y"][0] - (460.0 - 500.0)) < 1e-12
    assert np.all(np.isfinite(r["est.dx"])) and abs(r["est.dx"][-1]) > 0.1  # the observer moved


# simulate_fmu in a child process: its FMI call logger is a ctypes callback that fmpy keeps
# process-wide, and a custom logger must not outlive the run in this process. fmpy's default
# logger prints every FMU message as "[STATUS] text".
DEFAULT_RUN = """
import json, sys
from fmpy import simulate_fmu, read_model_description
ex = read_model_description(sys.argv[1]).defaultExperiment
kw = {"step": {"output_interval": float(ex.stepSize)}, "bare": {}, "200 s": {"stop_time": 200.0}}[sys.argv[2]]
calls, error = [], None
try:
    r = simulate_fmu(sys.argv[1], output=["u.Fx", "err.x", "est.dx"], fmi_call_logger=calls.append, **kw)
    end = float(r["time"][-1])
except Exception as e:
    end, error = None, str(e)
steps = [c for c in calls if c.startswith("fmi2DoStep(")]
print(json.dumps({"stop": ex.stopTime, "step": ex.stepSize, "end": end, "error": error,
                  "statuses": [c.rsplit(" -> ", 1)[1] for c in steps], "first_step": steps[0],
                  "others": sorted({c.rsplit(" -> ", 1)[1] for c in calls if " -> " in c and c not in steps
                                    and not c.startswith("fmi2Instantiate(")})}))
"""


def simulate_default(mode):
    out = subprocess.run([sys.executable, "-c", DEFAULT_RUN, str(CTRL), mode], check=True, capture_output=True,
                         text=True, cwd=ROOT).stdout
    lines = out.splitlines()
    return json.loads(lines[-1]), [l for l in lines[:-1] if l.startswith("[")]


def test_controller_alone_at_its_default_step_size_every_call_is_ok():
    # The DefaultExperiment at its own step: 80 s at H = 10 ms (the discrete observer's default
    # sample time), y held at its start values. Every call returns fmi2OK and the FMU logs nothing.
    got, logged = simulate_default("step")
    assert (got["stop"], got["step"]) == ("80", "0.01"), got
    assert got["error"] is None and abs(got["end"] - 80.0) < 1e-9, got
    assert len(got["statuses"]) == 8000 and set(got["statuses"]) == {"OK"}, got["statuses"][:3]
    assert got["others"] == ["OK"] and "communicationStepSize=0.01" in got["first_step"], got
    assert logged == [], logged


def test_controller_alone_with_its_default_experiment_finishes_without_a_warning_status():
    # Bare `simulate_fmu(path)`: fmpy keeps at most 1000 output points, so it steps at
    # 0.01 * 2^3 = 0.08 s over the 80 s, inside the 0.1 s the discrete observer serves
    # (docs/control.md): no advisory, no fmi2Warning, no Discard, the run reaches its stop time.
    got, logged = simulate_default("bare")
    assert "communicationStepSize=0.08" in got["first_step"], got
    assert got["error"] is None and abs(got["end"] - 80.0) < 1e-9, got
    assert len(got["statuses"]) == 1000 and set(got["statuses"]) == {"OK"}, got["statuses"]
    assert got["others"] == ["OK"], got
    assert logged == [], logged


def test_controller_alone_over_200_s_would_step_at_0_32_s_and_diverge():
    # Why the DefaultExperiment stops at 80 s: over the paper's 200 s fmpy doubles the step to
    # 0.01 * 2^5 = 0.32 s (3 Hz), slower than the 5 Hz at which BNFTSMC diverges
    # (docs/control.md). Alone with y held, its anti-windup loop runs away and the step is
    # refused with Discard, said in that call; fmpy then stops on its next (illegal) step.
    got, logged = simulate_default("200 s")
    assert "communicationStepSize=0.32" in got["first_step"], got
    assert got["end"] is None and "fmi2DoStep failed" in got["error"], got
    assert got["statuses"][:-2] == ["OK"] * (len(got["statuses"]) - 2), got["statuses"]
    assert got["statuses"][-2:] == ["DISCARD", "ERROR"], got["statuses"][-3:]
    discard = [l for l in logged if l.startswith("[DISCARD]")]
    assert len(discard) == 1 and "fmi2DoStep: step from t = 8.96 s refused: diverged" in discard[0], logged
