"""Real sensors through the controller FMU (fmu/README.md, "Sensors"): the Boolean inputs
position_fresh and attitude_fresh say which groups of y are new measurements, and the parameters
measurement_noise[1..6] and disturbance_rate[1..6] set the discrete observer's gains. A closed
loop in fmpy that feeds the scenario's sensors (a 10 Hz GNSS under a 100 Hz loop, an outage,
noise) equals core's native Simulation of the same scenario file bit for bit; the native rows come
from the Rust harness (`native-scenario`), which runs core's Simulation on the file and prints
each sample's noise and freshness, so the master here only adds that noise and holds stale groups."""
import math
import subprocess

from conftest import CTRL, HARNESS, OK, SHIP, Fmu, bits_to_float

AXES = ["x", "y", "z", "phi", "theta", "psi"]
FORCES = ["Fx", "Fy", "Fz", "Mx", "My", "Mz"]
RTK_AHRS = [0.02, 0.02, 0.02, 0.0035, 0.0035, 0.017]


def native_scenario(tmp_path, toml, n):
    """core's Simulation of a scenario file over n samples: (rows, end, refused) with rows =
    [(t, x1, nu, u, e1, noise, fresh_bits)] as exact floats."""
    assert HARNESS.exists(), f"{HARNESS} missing: build tests/fmu/import (tests/fmu/run.sh does)"
    path = tmp_path / "scenario.toml"
    path.write_text(toml)
    out = subprocess.run([str(HARNESS), "native-scenario", str(path), str(n)], check=True,
                         capture_output=True, text=True).stdout
    rows, end, refused = [], None, None
    for line in out.splitlines():
        words = line.split()
        if words[0] == "end":
            v = [bits_to_float(w) for w in words[1:]]
            end = (v[:6], v[6:])
        elif words[0] == "refused":
            refused = (bits_to_float(words[1]), " ".join(words[2:]))
        else:
            v = [bits_to_float(w) for w in words[:-1]]
            rows.append((v[0], v[1:7], v[7:13], v[13:19], v[19:25], v[25:31], int(words[-1][1:])))
    return rows, end, refused


def sensor_loop(name, noise_rows, fresh_rule, n, h=0.01, **params):
    """The closed loop of the two FMUs with the scenario's sensors played by the master: y = x1 +
    noise_k where the group is fresh (fresh_rule(k, t) -> (position, attitude)), the group's last
    y where stale (the first sample is a full measurement), position_fresh/attitude_fresh set to
    match. Returns the rows (t, x1, nu, u, err, fresh_bits), every status checked fmi2OK; err is
    the controller's e1 (from y where fresh, from its estimate where stale)."""
    ctrl, ship = Fmu(CTRL, name + "-ctrl"), Fmu(SHIP, name + "-ship")
    ctrl.init(**params)
    ship.init()
    x1_refs, nu_refs = ship.refs(AXES), ship.refs(["vx", "vy", "vz", "p", "q", "r"])
    y_refs, fresh_refs = ctrl.refs(["y." + a for a in AXES]), ctrl.refs(["position_fresh", "attitude_fresh"])
    out_refs = ctrl.refs(["u." + f for f in FORCES] + ["err." + a for a in AXES])
    u_in = ship.refs(["u." + f for f in FORCES])
    rows, held, t = [], None, 0.0
    for k in range(n):
        x1, nu = ship.fmu.getReal(x1_refs), ship.fmu.getReal(nu_refs)
        measured = [a + b for a, b in zip(x1, noise_rows[k])]
        pos, att = fresh_rule(k, t)
        fresh = (pos, pos, pos, att, att, att)
        y = measured if k == 0 or (pos and att) else [m if f else o for m, f, o in zip(measured, fresh, held)]
        ctrl.fmu.setReal(y_refs, y)
        ctrl.fmu.setBoolean(fresh_refs, [pos, att])
        out = ctrl.fmu.getReal(out_refs)
        ship.fmu.setReal(u_in, out[:6])
        s = (ctrl.raw("fmi2DoStep", t, h, 1), ship.raw("fmi2DoStep", t, h, 1))
        assert s == (OK, OK), (k, t, s, ctrl.text(), ship.text())
        rows.append((t, x1, nu, out[:6], out[6:], int(pos) | int(att) << 1))
        held = y
        t = t + h
    end = (ship.fmu.getReal(x1_refs), ship.fmu.getReal(nu_refs))
    assert ctrl.messages == [] and ship.messages == [], (ctrl.messages, ship.messages)
    ctrl.free()
    ship.free()
    return rows, end


def assert_same_run(rows, native_rows, end, native_end):
    """t, the plant's x1 and nu, sat(u) and the freshness of every sample, and the final state,
    exactly. (The native e1 is the true error x1 - x1_d; the FMU's err.* is the controller's e1,
    which on a stale sample comes from its estimate, so the two are not compared.)"""
    assert len(rows) == len(native_rows)
    for k, (got, want) in enumerate(zip(rows, native_rows)):
        # Exact: the FMU calls core's output_fresh and commit as the native loop does.
        assert (got[:4], got[5]) == (want[:4], want[6]), f"sample {k} at t = {got[0]}: FMU {got} vs native {want}"
    assert end == native_end


def declared(noise):
    return {f"measurement_noise[{i + 1}]": v for i, v in enumerate(noise)}


def position_error(rows, t0, t1):
    return max(math.sqrt(sum(e * e for e in r[4][:3])) for r in rows if t0 <= r[0] < t1)


def test_a_10hz_gnss_under_a_100hz_loop_equals_the_native_run_bit_for_bit(tmp_path):
    # position_fresh true every tenth sample, as core's [sensors] position_rate = 10 under dt =
    # 10 ms; 200 s of the paper scenario, defaults otherwise, noiseless.
    n = 20000
    native, end, refused = native_scenario(tmp_path, """\
measurement = "sampled"
dt = 0.01
[sensors]
position_rate = 10.0
""", n)
    assert refused is None and len(native) == n
    assert [r[6] for r in native[:21]] == [3] + [2] * 9 + [3] + [2] * 9 + [3]
    rows, fmu_end = sensor_loop("gnss10", [r[5] for r in native], lambda k, t: (k % 10 == 0, True), n)
    assert_same_run(rows, native, fmu_end, end)
    # On fresh samples the controller's e1 is y - x1_d, here the true error (no noise).
    assert all(r[4] == n[4] for r, n in zip(rows[::10], native[::10]))
    # The inputs matter: the same loop with every sample fresh ends elsewhere.
    every, every_end = sensor_loop("gnss100", [r[5] for r in native], lambda k, t: (True, True), 3000)
    assert every[2999][3] != rows[2999][3]
    print(f"10 Hz GNSS, 200 s: final |zeta_e| = {math.sqrt(sum(e * e for e in native[-1][4][:3])):.3e} m")


def test_a_position_outage_with_rtk_noise_and_declared_noise_equals_the_native_run(tmp_path):
    # RTK and AHRS noise (core's presets, seed 7), the controller told the same noise through
    # measurement_noise[1..6], a 10 Hz GNSS and a 10 s outage from t = 120 s (issue 17's
    # outage window): bit for bit over 160 s. (How far the airship drifts through the outage is
    # core's to bound, measured natively; the peak is printed here.)
    n = 16000
    native, end, refused = native_scenario(tmp_path, f"""\
measurement = "sampled"
dt = 0.01
duration = 160.0
[noise]
seed = 7
[sensors]
position = "rtk"
attitude = "ahrs"
position_rate = 10.0
outages = [[120.0, 130.0]]
[controller]
measurement_noise = {RTK_AHRS}
""", n)
    assert refused is None
    noise = [r[5] for r in native]
    assert any(x != 0.0 for x in noise[5]) and all(abs(x) < 0.2 for row in noise for x in row)

    def rule(k, t):
        return (k % 10 == 0 and not (120.0 <= t < 130.0), True)

    rows, fmu_end = sensor_loop("outage", noise, rule, n, **declared(RTK_AHRS))
    assert sum(1 for r in rows if 120.0 <= r[0] < 130.0 and r[5] & 1) == 0
    assert_same_run(rows, native, fmu_end, end)
    peak = position_error(native, 120.0, 160.0)  # the true error of this same run
    print(f"outage 120-130 s, RTK, 10 Hz, declared noise: peak |zeta_e| over 120-160 s = {peak:.3f} m")


def observer_log(**params):
    c = Fmu(CTRL, "report", logging_on=True).init(**params)
    lines = [(s, cat, m) for s, cat, m in c.messages if m.startswith("fmi2ExitInitializationMode: ")]
    c.free()
    return lines


def test_initialization_logs_the_gains_and_poles_and_declared_noise_changes_them():
    # With logging on, ExitInitializationMode logs core's observer report (category logEvents,
    # status fmi2OK) at the DefaultExperiment's 10 ms: a header and one line per channel.
    default = observer_log()
    assert len(default) == 7 and all(s == OK and cat == "logEvents" for s, cat, _ in default), default
    assert "T = 0.01 s (the DefaultExperiment's stepSize;" in default[0][2]
    assert default[1][2].startswith("fmi2ExitInitializationMode: channel x: omega_o[1] = 20 rad/s")
    assert "L1 = 0.451188, L2 = 8.96413 1/s, L3 = 59.5624 1/s2" in default[1][2], default[1][2]
    noisy = observer_log(**declared(RTK_AHRS))
    for axis, (_, _, line) in zip(AXES, noisy[1:]):
        assert line.startswith(f"fmi2ExitInitializationMode: channel {axis}: measurement_noise["), line
        assert "(steady-state Kalman gains)" in line
    assert "measurement_noise[1] = 0.02 m, disturbance_rate[1] = 0.04 m/s2.5" in noisy[1][2]
    assert "measurement_noise[6] = 0.017 rad, disturbance_rate[6] = 0.0008 rad/s2.5" in noisy[6][2]
    gains = [line.split("; ")[1] for _, _, line in noisy[1:]]
    assert gains[0] != default[1][2].split("; ")[1], "declared noise changes L1, L2, L3"
    # disturbance_rate changes them too; without logging on nothing is logged at all.
    faster = observer_log(**declared(RTK_AHRS), **{"disturbance_rate[1]": 0.4})
    assert faster[1][2].split("; ")[1] != gains[0] and faster[2][2] == noisy[2][2]
    quiet = Fmu(CTRL, "quiet-report").init(**declared(RTK_AHRS))
    assert quiet.messages == []
    quiet.free()


def test_declared_noise_set_through_fmpy_changes_the_closed_loop(tmp_path):
    # The same noisy measurements (RTK/AHRS from core's source, every sample fresh) with and
    # without the declared noise: the commands differ, and the declared-noise run equals the
    # native run of the scenario that declares it.
    n = 2000
    toml = """\
measurement = "sampled"
dt = 0.01
duration = 20.0
[noise]
seed = 3
[sensors]
position = "rtk"
attitude = "ahrs"
"""
    plain, plain_end, _ = native_scenario(tmp_path, toml, n)
    told, told_end, _ = native_scenario(tmp_path, toml + f"[controller]\nmeasurement_noise = {RTK_AHRS}\n", n)
    noise = [r[5] for r in plain]
    assert noise == [r[5] for r in told]
    everything = lambda k, t: (True, True)
    a, a_end = sensor_loop("plain", noise, everything, n)
    b, b_end = sensor_loop("told", noise, everything, n, **declared(RTK_AHRS))
    assert_same_run(a, plain, a_end, plain_end)
    assert_same_run(b, told, b_end, told_end)
    assert a[n - 1][3] != b[n - 1][3]
