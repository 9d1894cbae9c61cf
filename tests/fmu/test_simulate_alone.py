"""Each FMU alone in fmpy.simulate_fmu, as a user would start: the airship coasting under the
paper disturbance, the controller fed a measured trajectory as an input signal."""
import numpy as np
from fmpy import simulate_fmu

from conftest import CTRL, SHIP


def test_airship_alone_coasts_forward():
    r = simulate_fmu(str(SHIP), stop_time=2.0, output_interval=1e-3, output=["x", "y", "vx", "dx"])
    assert abs(r["time"][-1] - 2.0) < 1e-9
    # x0 = -40 m, 4.5 m/s body speed; the paper disturbance adds about 0.1 m/s2 along x (+0.2 m in
    # 2 s) and drag takes a little: 9.2 m.
    assert r["x"][0] == -40.0
    assert 9.0 < r["x"][-1] - r["x"][0] < 9.3
    assert np.all(np.diff(r["x"]) > 0)
    assert np.allclose(r["dx"], r["vx"], rtol=1e-2)  # level flight: x2 ~ R nu ~ nu


def test_controller_alone_follows_an_input_signal():
    t = np.linspace(0.0, 1.0, 101)
    signal = np.zeros(len(t), dtype=[("time", np.float64), ("y.x", np.float64), ("y.y", np.float64), ("y.z", np.float64)])
    signal["time"] = t
    signal["y.x"] = -40.0 + 4.5 * t
    signal["y.y"] = 460.0
    signal["y.z"] = -19960.0
    r = simulate_fmu(str(CTRL), stop_time=1.0, output_interval=1e-3, input=signal,
                     output=["u.Fx", "u.Mz", "err.x", "err.y", "est.dx"])
    assert len(r) == 1001
    assert np.all(np.abs(r["u.Fx"]) <= 5e4) and np.all(np.abs(r["u.Mz"]) <= 5e5)
    # e1 = y - x1_d with the helix x_d = 500 sin(0.01 t), y_d = 500 cos(0.01 t) at t = 0.
    assert abs(r["err.x"][0] - (-40.0)) < 1e-12 and abs(r["err.y"][0] - (460.0 - 500.0)) < 1e-12
    assert np.all(np.isfinite(r["est.dx"])) and abs(r["est.dx"][-1]) > 0.1  # the observer moved
