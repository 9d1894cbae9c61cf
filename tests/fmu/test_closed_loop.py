"""Closed loop of the two FMUs from Python (fmpy FMU2Slave): at H = dt it must reproduce the
native `sampled` simulation (docs/scenario.md), so the metrics equal `strato simulate` to 1e-9, and on
any time grid (a varying H) it equals core's Simulation::step_over on that grid bit for bit."""
import json
import subprocess
import sys

import pytest

from conftest import (CTRL, DISCARD, OK, ROOT, SHIP, STRATO, WARNING, Fmu, Loop, native_grid,
                      score)


def native_metrics(law, observer):
    args = [str(STRATO), "simulate", "--measurement", "sampled", "--duration", "20", "--json",
            "--law", law, "--observer", observer]
    out = subprocess.run(args, check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def assert_close(a, b, path="metrics"):
    if isinstance(a, list):
        assert len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b)):
            assert_close(x, y, f"{path}[{i}]")
    elif a is None or b is None:
        assert a is None and b is None, f"{path}: {a} vs {b}"
    else:
        assert abs(a - b) <= 1e-9 * max(abs(a), abs(b), 1e-300), f"{path}: FMU {a!r} vs native {b!r}"


@pytest.mark.parametrize("observer,obs_code", [("eso", 1), ("discrete", 2)])
@pytest.mark.parametrize("law,code", [("bnftsmc", 1), ("bsmc", 2)])
def test_cosimulation_at_1ms_reproduces_the_native_sampled_run(law, code, observer, obs_code):
    # 20 s of the paper scenario at H = dt = 1 ms; time accumulated t += H from 0.0.
    h, n = 1e-3, 20000
    loop = Loop(law=code, name=f"{law}-{observer}", observer=obs_code)
    samples = [loop.step(h) for _ in range(n)]
    got = score(samples, h, loop.t, loop.final_error())
    loop.free()
    want = native_metrics(law, observer)
    # The observer's gains and poles (discrete observer) describe the configuration, not the
    # trace, so `score` has no such field; the FMU logs them instead (test_sensors.py).
    assert observer == "eso" or "channels" in want.pop("observer")
    assert set(got) == set(want)
    for key in want:
        assert_close(got[key], want[key], key)


def raw_loop(grid, n, law=1, name="grid", **params):
    """n closed-loop samples on the grid H_k = grid[k % len(grid)] through raw calls, so that
    every status is seen. Returns (rows, statuses, ctrl, ship, loop) with rows like native_grid's."""
    ctrl, ship = Fmu(CTRL, name + "-ctrl"), Fmu(SHIP, name + "-ship")
    ctrl.init(law=law, **params)
    ship.init()
    loop = Loop(ctrl=ctrl, ship=ship)
    nu = ship.refs(["vx", "vy", "vz", "p", "q", "r"])
    rows, statuses = [], []
    for k in range(n):
        h, t = grid[k % len(grid)], loop.t
        x1, v = ship.fmu.getReal(loop.x1), ship.fmu.getReal(nu)
        ctrl.fmu.setReal(loop.y, x1)
        out = ctrl.fmu.getReal(loop.out)
        u, e = out[:6], out[6:]
        ship.fmu.setReal(loop.uin, u)
        s = (ctrl.raw("fmi2DoStep", t, h, 1), ship.raw("fmi2DoStep", t, h, 1))
        statuses.append(s)
        assert s == (OK, OK), (k, t, s, ctrl.text(), ship.text())
        rows.append((t, x1, v, u, e))
        loop.t = t + h
    return rows, statuses, ctrl, ship, loop


def assert_same_run(rows, native_rows, loop, end):
    assert len(rows) == len(native_rows)
    for k, (got, want) in enumerate(zip(rows, native_rows)):
        # Exact float equality: the FMU calls core's one sampled step, as the native loop does.
        assert got == want, f"sample {k} at t = {got[0]}: FMU {got} vs native {want}"
    x1 = loop.ship.fmu.getReal(loop.x1)
    nu = loop.ship.fmu.getReal(loop.ship.refs(["vx", "vy", "vz", "p", "q", "r"]))
    assert (x1, nu) == end


def test_10ms_with_the_defaults_tracks_below_1mm_with_only_ok_statuses():
    # The default discrete-time observer is exact for the sampled double integrator, so 100 Hz
    # tracks (docs/control.md: 1.7e-4 m after 200 s); no call warns or advises.
    n, h = 20000, 1e-2
    rows, statuses, ctrl, ship, loop = raw_loop([h], n, name="h10")
    e = loop.final_error()
    assert (e[0] ** 2 + e[1] ** 2 + e[2] ** 2) ** 0.5 < 1e-3, e
    assert ctrl.messages == [] and ship.messages == []  # not even an advisory
    native_rows, end, refused = native_grid("bnftsmc", "discrete", n, [h])
    assert refused is None
    assert_same_run(rows, native_rows, loop, end)
    loop.free()


def test_variable_communication_step_equals_the_native_run_on_the_same_grid():
    # H alternating 5 ms and 15 ms: the discrete observer's gains follow each interval (the FMU
    # declares canHandleVariableCommunicationStepSize), and the loop is the native one sample for
    # sample, bit for bit, over 200 s.
    grid, n = [5e-3, 15e-3], 20000
    rows, statuses, ctrl, ship, loop = raw_loop(grid, n, name="varh")
    assert abs(loop.t - 200.0) < 1e-9
    e = loop.final_error()
    assert (e[0] ** 2 + e[1] ** 2 + e[2] ** 2) ** 0.5 < 1e-3, e  # the loop closes and tracks
    native_rows, end, refused = native_grid("bnftsmc", "discrete", n, grid)
    assert refused is None
    assert_same_run(rows, native_rows, loop, end)
    loop.free()


def test_the_paper_eso_at_10ms_advises_once_with_status_ok():
    # h l H = 5 > 0.1: the paper's ESO is biased at 100 Hz (docs/control.md). The advisory (once,
    # naming the 2e-4 s these gains need and the discrete observer) is a log message with
    # category logStatusWarning and status fmi2OK; every step still returns fmi2OK.
    rows, statuses, ctrl, ship, loop = raw_loop([1e-2], 2000, name="eso10", observer=1)
    assert all(s == (OK, OK) for s in statuses)
    advisories = [(s, c, m) for s, c, m in ctrl.messages if "too long" in m]
    assert len(advisories) == 1, ctrl.messages
    status, category, text = advisories[0]
    assert status == OK and category == "logStatusWarning", advisories
    assert "0.0002 s" in text and "h*l*T = 5" in text and "observer = discrete" in text, text
    assert not [m for m in ctrl.messages + ship.messages if m[0] in (WARNING, DISCARD)]
    loop.free()


def test_readme_example_runs():
    # The README's "Use the FMUs" example, run as a user would: 200 s at H = 10 ms with the
    # defaults ends below 1 mm, and fmpy's default logger prints nothing (no warning, no advisory).
    out = subprocess.run([sys.executable, str(ROOT / "tests" / "fmu" / "example_closed_loop.py"), str(CTRL.parent)],
                         check=True, capture_output=True, text=True, cwd=ROOT).stdout
    lines = out.splitlines()
    assert len(lines) == 1 and lines[0].startswith("t = 200.000 s, position error = "), out
    assert float(lines[0].split("=")[-1].split()[0]) < 1e-3, out


def test_readme_includes_the_example_and_the_generated_tables_verbatim():
    readme = (ROOT / "README.md").read_text()
    example = (ROOT / "tests" / "fmu" / "example_closed_loop.py").read_text()
    assert example in readme, "README.md must include tests/fmu/example_closed_loop.py verbatim"
    tables = subprocess.run([str(ROOT / "target" / "release" / "package-fmus"), "--variable-tables"],
                            check=True, capture_output=True, text=True).stdout
    assert tables.strip() in readme, "regenerate the tables: package-fmus --variable-tables"
