"""Both FMUs in FMI++ (the PyPI package fmipp, built by tests/fmu/fmipp/install.sh), an importer
that advances its own time only when fmi2DoStep returns fmi2OK and refuses every later step
otherwise: the closed loop of docs/scenario.md, the controller alone, a bad parameter and the
diverging 5 Hz loop, each against the same calls through fmpy."""
import importlib.metadata
import sys
from ctypes import c_double, c_uint
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from conftest import AXES, CTRL, DISCARD, ERROR, FORCES, OK, SHIP, Fmu, Loop  # noqa: E402

import fmipp  # noqa: E402  (missing: this module fails to import; never skipped)

VERSION = importlib.metadata.version("fmipp")
H = 0.01
U = ["u." + f for f in FORCES]
OUT = U + ["err." + a for a in AXES]
Y = ["y." + a for a in AXES]
# fmipp's default loggers write to this process-wide buffer once it is activated.
LOG = fmipp.LogBuffer.getLogBuffer()
LOG.activate()


def test_fmipp_statuses_are_the_fmi2_codes():
    # The comparisons below use conftest's fmi2 codes for fmipp's statuses.
    assert (fmipp.statusOK, fmipp.statusWarning, fmipp.statusDiscard, fmipp.statusError) == (0, 1, DISCARD, ERROR)
    assert VERSION == "2.1.0", VERSION


@pytest.fixture
def log():
    LOG.clear()
    yield LOG
    LOG.clear()


class Fipp:
    """One instance through fmipp's FMUCoSimulationV2. fmipp's initialize() runs setupExperiment,
    enterInitializationMode and exitInitializationMode in one call, so parameters are set right
    after instantiate (Instantiated state), and it returns the first status that was not OK."""

    def __init__(self, path, name, where, logging=False, **params):
        where.mkdir()
        uri = fmipp.extractFMU(str(path), str(where))
        assert uri, f"fmipp could not extract {path}"
        self.fmu = fmipp.FMUCoSimulationV2(uri, path.stem, logging, 1e-9)
        assert self.fmu.getLastStatus() == OK
        assert self.fmu.instantiate(name, 0.0, False, False) == OK
        for key, v in params.items():
            setter = self.fmu.setIntegerValue if isinstance(v, int) else self.fmu.setRealValue
            assert setter(key, v) == OK, key
        self.initialized = self.fmu.initialize(0.0, False, 0.0)

    def get(self, names):
        """The values, or None if the FMU refused one: fmipp returns an unwritten double then, and
        only getLastStatus() tells."""
        values = []
        for n in names:
            values.append(self.fmu.getRealValue(n))
            if self.fmu.getLastStatus() != OK:
                return None
        return values

    def set(self, names, values):
        for n, v in zip(names, values):
            assert self.fmu.setRealValue(n, v) == OK, n


def fmipp_loop(tmp_path, n, h, logging=False):
    """The closed loop of tests/fmu/conftest.py's Loop through fmipp, stopping at the first status
    that is not OK: (rows, refused, ctrl, ship) with rows = [(t, x1, u + e1)] and refused = (k, t,
    status of the get of u and e1, status of the controller's doStep) or None."""
    ctrl = Fipp(CTRL, "ctrl", tmp_path / "ctrl", logging, law=1)
    ship = Fipp(SHIP, "ship", tmp_path / "ship", logging)
    assert (ctrl.initialized, ship.initialized) == (OK, OK)
    rows, t = [], 0.0
    for k in range(n):
        x1 = ship.get(AXES)
        ctrl.set(Y, x1)
        out = ctrl.get(OUT)
        got = ctrl.fmu.getLastStatus()
        if out is not None:
            ship.set(["u." + f for f in FORCES], out[:6])
        step = ctrl.fmu.doStep(t, h, True)
        if got != OK or step != OK:
            return rows, (k, t, got, step), ctrl, ship
        assert ship.fmu.doStep(t, h, True) == OK, (k, t)
        rows.append((t, x1, out))
        t = t + h  # accumulated, as fmipp accumulates its own time
        assert ctrl.fmu.getTime() == t and ship.fmu.getTime() == t
    return rows, None, ctrl, ship


def fmpy_loop(n, h, name):
    """The same loop through fmpy's raw calls, so that every status is seen."""
    ctrl, ship = Fmu(CTRL, name + "-ctrl"), Fmu(SHIP, name + "-ship")
    ctrl.init(law=1)
    ship.init()
    loop = Loop(ctrl=ctrl, ship=ship)
    out, vrs = (c_double * 12)(), (c_uint * 12)(*loop.out)
    rows = []
    for k in range(n):
        t = loop.t
        x1 = ship.fmu.getReal(loop.x1)
        ctrl.fmu.setReal(loop.y, x1)
        got = ctrl.raw("fmi2GetReal", vrs, 12, out)
        step = ctrl.raw("fmi2DoStep", c_double(t), c_double(h), 1)
        if got != OK or step != OK:
            return rows, (k, t, got, step), loop
        ship.fmu.setReal(loop.uin, list(out)[:6])
        assert ship.raw("fmi2DoStep", c_double(t), c_double(h), 1) == OK, (k, t, ship.text())
        rows.append((t, x1, list(out)))
        loop.t = t + h
    return rows, None, loop


def short_enough(text):
    """fmipp's default loggers format each message into a static 1028-byte buffer and then write a
    newline at the untruncated length: a longer message would overflow it."""
    return max(len(l) for l in text.splitlines()) < 1000


def problems(text):
    """Log lines of refusals: the FMU's logStatusWarning/logStatusError and fmipp's own ABORT."""
    return [l for l in text.splitlines() if any(c in l for c in ("[logStatusWarning]", "[logStatusError]", "[ABORT]"))]


def test_closed_loop_20s_at_10ms_equals_fmpy_bit_for_bit(tmp_path, log):
    # Both importers call the same exported functions with the same values in the same order and
    # accumulate time the same way, so every u, e1 and the final x1 must be the same doubles.
    n = 2000
    rows, refused, ctrl, ship = fmipp_loop(tmp_path, n, H, logging=True)
    assert refused is None, (refused, problems(log.readFromBuffer()))
    final = ship.get(AXES)
    want, want_refused, loop = fmpy_loop(n, H, "fmipp-ref")
    assert want_refused is None, want_refused
    assert len(rows) == len(want) == n
    for k, (got, ref) in enumerate(zip(rows, want)):
        assert got == ref, f"sample {k} at t = {got[0]}: fmipp {got} vs fmpy {ref}"
    assert final == loop.ship.fmu.getReal(loop.x1)
    assert final != rows[0][1]  # the airship moved: the comparison is not of two frozen runs
    assert ctrl.fmu.getTime() == loop.t
    # At 10 ms with the discrete observer nothing is refused and no advisory is due.
    assert problems(log.readFromBuffer()) == []
    assert short_enough(log.readFromBuffer())
    loop.free()


def test_controller_alone_with_y_held_2s_equals_fmpy(tmp_path, log):
    n = 200
    ctrl = Fipp(CTRL, "alone", tmp_path / "alone", law=1)
    assert ctrl.initialized == OK
    y0 = ctrl.get(Y)  # the start values: the airship's initial position
    ref = Fmu(CTRL, "alone-ref").init(law=1)
    assert y0 == ref.fmu.getReal(ref.refs(Y))
    got, want, t = [], [], 0.0
    for k in range(n):
        ctrl.set(Y, y0)
        got.append(ctrl.get(OUT))
        assert ctrl.fmu.doStep(t, H, True) == OK, (k, t)
        ref.fmu.setReal(ref.refs(Y), y0)
        want.append(ref.fmu.getReal(ref.refs(OUT)))
        assert ref.raw("fmi2DoStep", c_double(t), c_double(H), 1) == OK, (k, t)
        t = t + H
    assert got == want
    # With y held the observer and the auxiliary system still move between samples, so u changes.
    assert len({tuple(u) for u in got}) > 1
    assert ctrl.fmu.getTime() == t
    assert log.readFromBuffer() == ""  # loggingOn = false: the FMU logs nothing, fmipp refused nothing
    ref.free()


def test_a_bad_parameter_fails_initialize_with_the_reason_logged(tmp_path, log):
    # fmipp's initialize() reports the fmi2Error of exitInitializationMode; the FMU names the
    # field, the value and the allowed range.
    ctrl = Fipp(CTRL, "bad", tmp_path / "bad", logging=True, **{"omega_o[1]": 0.0})
    assert ctrl.initialized == ERROR
    assert "invalid omega_o[1] = 0: allowed omega_o > 0 rad/s (and finite)" in log.readFromBuffer()


def test_the_5hz_loop_ends_with_discard_in_fmipp_and_fmipp_carries_on(tmp_path, log):
    # At 5 Hz BNFTSMC loses the airship (docs/control.md): the step whose command is not finite is
    # refused by fmi2DoStep itself; fmipp must see Discard there, keep its time and not crash.
    h = 0.2
    rows, refused, ctrl, ship = fmipp_loop(tmp_path, 1000, h, logging=True)
    want, want_refused, loop = fmpy_loop(1000, h, "fmipp-5hz-ref")
    assert want_refused is not None and want_refused[2:] == (DISCARD, DISCARD), want_refused
    assert refused == want_refused  # same sample, same time, Discard from the get and the step
    assert rows == want
    k, t = refused[:2]
    text = log.readFromBuffer()
    assert f"[logStatusWarning]: fmi2DoStep: step from t = {t} s refused: diverged: u[" in text, problems(text)
    assert f"last successful time {t} s" in text
    # The slow sample time was advice only (status OK), so fmipp kept stepping after the first step.
    assert "advisory, the step succeeded (fmi2OK)" in text and k > 1
    assert ctrl.fmu.getTime() == t  # fmipp did not advance over the refused step
    # fmipp refuses the next communication point itself; the FMU (StepFailed) refuses a retry.
    assert ctrl.fmu.doStep(t + h, h, True) == ERROR
    assert "[ABORT]: requested current communication point does not match FMU-internal time" in log.readFromBuffer()
    assert ctrl.fmu.doStep(t, h, True) == ERROR
    assert "fmi2DoStep: illegal call in state StepFailed" in log.readFromBuffer()
    assert short_enough(log.readFromBuffer())
    ctrl.fmu.terminate()
    ship.fmu.terminate()
    loop.free()
