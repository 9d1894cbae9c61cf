"""Closed loop of the two FMUs from Python (fmpy FMU2Slave): at H = dt it must reproduce the
native `sampled` simulation (scenario.md), so the metrics equal `strato simulate` to 1e-9."""
import json
import subprocess
import sys

import pytest

from conftest import CTRL, DISCARD, ERROR, OK, ROOT, SHIP, STRATO, WARNING, Fmu, Loop, Metrics


def native_metrics(law):
    args = [str(STRATO), "simulate", "--measurement", "sampled", "--duration", "20", "--json"]
    if law == "bsmc":
        args += ["--law", "bsmc"]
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


@pytest.mark.parametrize("law,code", [("bnftsmc", 1), ("bsmc", 2)])
def test_cosimulation_at_1ms_reproduces_the_native_sampled_run(law, code):
    # 20 s of the paper scenario at H = dt = 1 ms; time accumulated t += H from 0.0.
    h, n = 1e-3, 20000
    loop = Loop(law=code, name=law)
    m = Metrics(h)
    for _ in range(n):
        t, e, u = loop.step(h)
        m.record(t, e, u)
    got = m.finish(loop.t, loop.final_error())
    loop.free()
    want = native_metrics(law)
    assert set(got) == set(want)
    for key in want:
        assert_close(got[key], want[key], key)


def test_10ms_warns_once_naming_the_needed_sample_time_and_every_call_has_a_proper_status():
    # h l H = 5 > 0.1: the paper's gains lose control at 100 Hz (scenario.md). What must hold is
    # the warning (once, with the 2e-4 s the gains need) and a proper status on every call.
    h = 1e-2
    ctrl, ship = Fmu(CTRL, "ctrl10"), Fmu(SHIP, "ship10")
    ctrl.init()
    ship.init()
    loop = Loop(ctrl=ctrl, ship=ship)
    statuses = []
    for k in range(2000):
        t = loop.t
        ctrl.fmu.setReal(loop.y, ship.fmu.getReal(loop.x1))
        u = ctrl.fmu.getReal(loop.out)[:6]
        ship.fmu.setReal(loop.uin, u)
        s1 = ctrl.raw("fmi2DoStep", t, h, 1)
        s2 = ship.raw("fmi2DoStep", t, h, 1)
        statuses += [s1, s2]
        assert s1 in (OK, WARNING, DISCARD) and s2 in (OK, WARNING, DISCARD), (k, s1, s2)
        if DISCARD in (s1, s2):
            # A refused step (e.g. the attitude reaching the singularity) is reported honestly.
            f = ctrl if s1 == DISCARD else ship
            assert "refused" in f.text()
            break
        loop.t = t + h
    warnings = [m for s, c, m in ctrl.messages if s == WARNING]
    assert len(warnings) == 1, warnings
    assert "0.0002 s" in warnings[0] and "h*l*H = 5" in warnings[0], warnings[0]
    assert statuses[0] == WARNING and statuses.count(WARNING) == 1
    assert all(c == "logStatusWarning" for s, c, m in ctrl.messages if s == WARNING)
    loop.free()


def test_readme_example_runs():
    # The README's "Use the FMUs" example, run as a user would.
    out = subprocess.run([sys.executable, str(ROOT / "tests" / "fmu" / "example_closed_loop.py"), str(CTRL.parent)],
                         check=True, capture_output=True, text=True, cwd=ROOT).stdout
    lines = out.splitlines()
    assert lines[-1].startswith("t = 5.000 s, position error = "), out
    assert float(lines[-1].split("=")[-1].split()[0]) < 60.0  # started 60 m off the helix, converging
    # fmpy's default logger shows the controller's sampling warning, once.
    assert [l for l in lines if l.startswith("[WARNING]")] == [l for l in lines[:-1]] and len(lines) == 2


def test_readme_includes_the_example_and_the_generated_tables_verbatim():
    readme = (ROOT / "README.md").read_text()
    example = (ROOT / "tests" / "fmu" / "example_closed_loop.py").read_text()
    assert example in readme, "README.md must include tests/fmu/example_closed_loop.py verbatim"
    tables = subprocess.run([str(ROOT / "target" / "release" / "package-fmus"), "--variable-tables"],
                            check=True, capture_output=True, text=True).stdout
    assert tables.strip() in readme, "regenerate the tables: package-fmus --variable-tables"
