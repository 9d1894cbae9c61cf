"""Bad input never crashes the importer: each case gets the status FMI prescribes and a logger
message naming the variable, the value and the allowed range, and the instance stays usable."""
import math
from ctypes import CFUNCTYPE, POINTER, c_char_p, c_double, c_int, c_uint, c_void_p, cast, pointer

import pytest
from fmpy.fmi2 import (fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, fmi2CoSimulation,
                       fmi2LastSuccessfulTime, fmi2ModelExchange)

from conftest import CTRL, DISCARD, ERROR, OK, SHIP, Fmu, unzipped


# A usable instance steps with fmi2OK (the default discrete observer at 1 ms has no advice, and
# advice would not change the status anyway).
GOOD = (OK,)


def reals(*x):
    return (c_double * len(x))(*x)


def refs(*v):
    return (c_uint * len(v))(*v)


def get1(f, name):
    return f.fmu.getReal([f.vr[name]])[0]


@pytest.mark.parametrize("name", ["y.x", "omega_o[3]", "measurement_noise[2]", "disturbance_rate[6]"])
@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_non_finite_set_real_is_discarded_and_the_value_kept(bad, name):
    c = Fmu(CTRL, "nan").init()
    before = get1(c, name)
    assert c.raw("fmi2SetReal", refs(c.vr["y.z"], c.vr[name]), 2, reals(1.0, bad)) == DISCARD
    assert get1(c, name) == before and get1(c, "y.z") == -19960.0  # nothing stored, not even y.z
    msg = c.messages[-1]
    assert msg[0] == DISCARD and msg[1] == "logStatusWarning"
    shown = str(bad).replace("nan", "NaN")
    assert f"invalid {name} = {shown}: allowed a finite number; the stored value {before!r} is unchanged" in msg[2], msg
    assert c.raw("fmi2DoStep", c_double(0.0), c_double(1e-3), 1) in GOOD  # still usable
    c.free()


def test_unknown_value_reference_is_an_error_and_writes_nothing():
    c = Fmu(CTRL, "vr").init()
    out = reals(42.0, 42.0)
    assert c.raw("fmi2GetReal", refs(c.vr["u.Fx"], 9999), 2, out) == ERROR
    assert list(out) == [42.0, 42.0]
    assert "unknown value reference 9999" in c.text()
    assert c.raw("fmi2SetReal", refs(4242), 1, reals(1.0)) == ERROR
    assert c.raw("fmi2GetReal", refs(c.vr["u.Fx"]), 1, out) == OK  # refused calls change nothing
    c.free()


def test_wrong_guid_fails_instantiation_with_a_message():
    f = Fmu(CTRL, "guid", guid="{00000000-0000-0000-0000-000000000000}", instantiate=False)
    with pytest.raises(Exception, match="Failed to instantiate"):
        f.fmu.instantiate(callbacks=f.callbacks)
    assert "GUID" in f.text() and "does not match" in f.text()


def raw_instantiate(lib, name, kind, guid, callbacks):
    lib.fmi2Instantiate.restype = c_void_p
    lib.fmi2Instantiate.argtypes = [c_char_p, c_int, c_char_p, c_char_p, c_void_p, c_int, c_int]
    return lib.fmi2Instantiate(name, kind, guid, b"file:///tmp", callbacks, 0, 0)


def test_null_logger_empty_name_and_model_exchange_are_refused():
    f = Fmu(CTRL, "probe", instantiate=False)
    lib, guid = f.fmu.dll, f.md.guid.encode()
    no_logger = fmi2CallbackFunctions()
    assert raw_instantiate(lib, b"x", fmi2CoSimulation, guid, cast(pointer(no_logger), c_void_p)) is None
    assert raw_instantiate(lib, b"x", fmi2CoSimulation, guid, None) is None
    cb = cast(pointer(f.callbacks), c_void_p)
    assert raw_instantiate(lib, b"", fmi2CoSimulation, guid, cb) is None
    assert "instanceName is empty" in f.text()
    assert raw_instantiate(lib, b"x", fmi2ModelExchange, guid, cb) is None
    assert "co-simulation" in f.text()


def test_do_step_before_initialization_is_an_illegal_call():
    c = Fmu(CTRL, "early")
    assert c.raw("fmi2DoStep", c_double(0.0), c_double(1e-3), 1) == ERROR
    assert "fmi2DoStep" in c.text() and "state Instantiated" in c.text() and "StepComplete" in c.text()
    c.init()  # the refused call changed nothing
    assert c.raw("fmi2DoStep", c_double(0.0), c_double(1e-3), 1) in GOOD
    c.free()


@pytest.mark.parametrize("h", [-1e-3, 0.0, math.nan])
def test_bad_step_sizes_and_wrong_communication_points_are_refused(h):
    c = Fmu(CTRL, "step").init(stop=1.0)
    assert c.raw("fmi2DoStep", c_double(0.0), c_double(h), 1) == ERROR
    assert "communicationStepSize" in c.text()
    assert c.raw("fmi2DoStep", c_double(0.5), c_double(1e-3), 1) == ERROR
    assert "does not match the FMU time 0 s" in c.text()
    assert c.raw("fmi2DoStep", c_double(0.0), c_double(2.0), 1) == ERROR
    assert "passes stopTime = 1 s" in c.text()
    assert c.raw("fmi2DoStep", c_double(0.0), c_double(1e-3), 1) in GOOD
    c.free()


@pytest.mark.parametrize("path,name,value,text", [
    (CTRL, "k2", 2.5, "invalid k2 = 2.5: allowed 1 < k2 < 2"),
    (CTRL, "m", -1.0, "invalid m = -1: allowed m > 0"),
    (SHIP, "m", -1.0, "invalid m = -1: allowed m > 0"),
    (CTRL, "r1[4]", 0.0, "invalid r1[4] = 0: allowed > 0"),
    (CTRL, "omega_o[1]", 0.0, "invalid omega_o[1] = 0: allowed omega_o > 0 rad/s (and finite)"),
    (CTRL, "omega_o[6]", -1.0, "invalid omega_o[6] = -1: allowed omega_o > 0 rad/s (and finite)"),
    (CTRL, "measurement_noise[1]", -0.02, "invalid measurement_noise[1] = -0.02: allowed >= 0 and finite"),
    (CTRL, "measurement_noise[6]", -1e-9, "invalid measurement_noise[6] = -0.000000001: allowed >= 0 and finite"),
    (CTRL, "disturbance_rate[3]", 0.0, "invalid disturbance_rate[3] = 0: allowed disturbance_rate > 0 (and finite)"),
    (CTRL, "disturbance_rate[4]", -8e-4, "invalid disturbance_rate[4] = -0.0008: allowed disturbance_rate > 0 (and finite)"),
])
def test_out_of_range_parameter_fails_initialization_and_reset_recovers(path, name, value, text):
    f = Fmu(path, "param")
    f.fmu.setupExperiment(startTime=0.0)
    f.fmu.enterInitializationMode()
    f.fmu.setReal([f.vr[name]], [value])
    assert f.raw("fmi2ExitInitializationMode") == ERROR
    assert text in f.text(), f.text()
    assert [s for s, c, m in f.messages if text in m] == [ERROR]
    # In the Error state only reset/restore/free/diagnostics are allowed; reset recovers.
    assert f.raw("fmi2DoStep", c_double(0.0), c_double(1e-3), 1) == ERROR
    f.fmu.reset()
    f.init()
    assert get1(f, name) != value
    assert f.raw("fmi2DoStep", c_double(0.0), c_double(1e-3), 1) in GOOD
    f.free()


@pytest.mark.parametrize("name,text", [
    ("law", "invalid law = 3: allowed 1 (bnftsmc) or 2 (bsmc)"),
    ("observer", "invalid observer = 3: allowed 1 (eso) or 2 (discrete)"),
])
def test_invalid_integer_code_names_the_range(name, text):
    c = Fmu(CTRL, name)
    c.fmu.setupExperiment(startTime=0.0)
    c.fmu.enterInitializationMode()
    c.fmu.setInteger([c.vr[name]], [3])
    assert c.raw("fmi2ExitInitializationMode") == ERROR
    assert [s for s, cat, m in c.messages if text in m] == [ERROR], c.messages
    # The modelDescription declares the same codes (an Enumeration of core's names).
    items = next(v for v in c.md.modelVariables if v.name == name).declaredType.items
    assert [int(i.value) for i in items] == [1, 2]
    c.fmu.reset()
    c.init()
    assert c.fmu.getInteger([c.vr[name]]) != [3]
    c.free()


def test_tunable_change_is_validated_and_fixed_parameters_are_locked():
    c = Fmu(CTRL, "tune").init()
    c.fmu.doStep(0.0, 1e-3)
    c.fmu.setReal([c.vr["eta[1]"]], [0.3])  # a valid re-tune is accepted
    assert get1(c, "eta[1]") == 0.3
    assert c.raw("fmi2SetReal", refs(c.vr["m"]), 1, reals(2000.0)) == ERROR
    assert "m (parameter, fixed) cannot be set in state StepComplete" in c.text()
    assert c.raw("fmi2SetReal", refs(c.vr["k2"]), 1, reals(2.5)) == ERROR
    assert "invalid k2 = 2.5: allowed 1 < k2 < 2; the previous values are kept" in c.text()
    assert get1(c, "k2") == 1.0885
    c.free()


def test_omega_o_is_tunable_and_a_bad_retune_is_refused_keeping_the_old_value():
    c = Fmu(CTRL, "omega").init()
    c.fmu.doStep(0.0, 1e-2)
    c.fmu.setReal([c.vr["omega_o[1]"]], [5.0])  # lower the position bandwidth during the run
    assert get1(c, "omega_o[1]") == 5.0
    c.fmu.doStep(1e-2, 1e-2)
    for bad in (0.0, -1.0):
        assert c.raw("fmi2SetReal", refs(c.vr["omega_o[2]"]), 1, reals(bad)) == ERROR
        assert f"invalid omega_o[2] = {bad:g}: allowed omega_o > 0 rad/s (and finite); the previous values are kept" in c.text()
        assert get1(c, "omega_o[2]") == 20.0
        c.fmu.reset()
        c.init()
        c.fmu.doStep(0.0, 1e-2)
    assert c.raw("fmi2SetInteger", refs(c.vr["observer"]), 1, (c_int * 1)(1)) == ERROR
    assert "observer (parameter, fixed) cannot be set in state StepComplete" in c.text()
    c.free()


def test_unknown_log_category_is_an_error():
    c = Fmu(CTRL, "log")
    with pytest.raises(Exception):
        c.fmu.setDebugLogging(True, ["logNonsense"])
    assert 'unknown log category "logNonsense"' in c.text()
    c.fmu.setDebugLogging(False, ["logStatusError"])  # honoured: errors are now silent
    n = len(c.messages)
    assert c.raw("fmi2DoStep", c_double(0.0), c_double(1e-3), 1) == ERROR
    assert len(c.messages) == n
    c.free()


def test_events_are_logged_only_when_logging_is_on():
    quiet, loud = Fmu(CTRL, "quiet"), Fmu(CTRL, "loud", logging_on=True)
    quiet.init(), loud.init()
    assert quiet.messages == []
    assert any(cat == "logEvents" and "initialization done" in m for s, cat, m in loud.messages)
    assert any(cat == "logAll" for s, cat, m in loud.messages)
    quiet.free(), loud.free()


def test_singular_attitude_is_discarded_with_an_honest_last_successful_time():
    # Controller: y at theta = 90 deg cannot be controlled (R2 singular).
    c = Fmu(CTRL, "sing").init()
    c.set(y__theta=math.pi / 2)
    out = reals(7.0)
    assert c.raw("fmi2GetReal", refs(c.vr["u.Fx"]), 1, out) == DISCARD and out[0] == 7.0
    assert c.raw("fmi2DoStep", c_double(0.0), c_double(1e-3), 1) == DISCARD
    assert "singular attitude" in c.text()
    assert c.fmu.getRealStatus(fmi2LastSuccessfulTime) == 0.0
    c.free()
    # Airship: pitching up through 90 deg within one step; the state stays where it was.
    s = Fmu(SHIP, "pitch").init(theta0=math.pi / 2 - 0.01, q0=5.0)
    s.fmu.doStep(0.0, 1e-3)
    theta = get1(s, "theta")
    assert s.raw("fmi2DoStep", c_double(1e-3), c_double(0.05), 1) == DISCARD
    assert get1(s, "theta") == theta
    assert s.fmu.getRealStatus(fmi2LastSuccessfulTime) == 1e-3
    assert "refused" in s.text() and "last successful time 0.001 s" in s.text()
    assert s.raw("fmi2DoStep", c_double(1e-3), c_double(1e-3), 1) == ERROR  # StepFailed: no more steps
    s.fmu.terminate()
    s.free()


def test_null_arrays_and_null_instances_are_refused():
    c = Fmu(CTRL, "null").init()
    assert c.raw("fmi2GetReal", None, 1, reals(0.0)) == ERROR
    assert "NULL vr array" in c.text()
    assert c.fmu._functions["fmi2DoStep"](None, c_double(0.0), c_double(1e-3), 1) == ERROR
    c.free()


@pytest.mark.parametrize("name,bad,allowed", [
    ("measurement_noise[1]", -0.4, ">= 0 and finite"),
    ("measurement_noise[5]", -1.0, ">= 0 and finite"),
    ("disturbance_rate[2]", 0.0, "disturbance_rate > 0 (and finite)"),
    ("disturbance_rate[6]", -1e-3, "disturbance_rate > 0 (and finite)"),
])
def test_the_declared_noise_parameters_are_tunable_and_a_bad_retune_keeps_the_old_values(name, bad, allowed):
    # Tunable like omega_o: a valid value during the run is taken (the gains follow), an invalid
    # one is an Error naming the variable, value and range, and the previous values stay.
    c = Fmu(CTRL, "noise-tune").init()
    c.fmu.doStep(0.0, 1e-2)
    before = get1(c, name)
    good = 0.4 if name.startswith("measurement_noise") else 0.05
    c.fmu.setReal([c.vr[name]], [good])
    assert get1(c, name) == good
    assert c.raw("fmi2DoStep", c_double(1e-2), c_double(1e-2), 1) == OK
    c.fmu.reset()
    c.init()
    c.fmu.doStep(0.0, 1e-2)
    assert c.raw("fmi2SetReal", refs(c.vr[name]), 1, reals(bad)) == ERROR
    text = f"invalid {name} = {bad:g}: allowed {allowed}; the previous values are kept"
    assert [s for s, cat, m in c.messages if text in m] == [ERROR], c.messages
    assert get1(c, name) == before
    c.free()
