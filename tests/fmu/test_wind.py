"""The airship FMU in wind (fmu/README.md, "Wind"): the inputs wind.north, wind.east, wind.down
are added to the airship's own wind field (the wind.* parameters, core's wind table) and held
over the step; the outputs airspeed, alpha, beta are core's air data at the output time.

Galilean invariance (issue 20's goal): in a steady uniform wind w the motion is the still-air
motion carried by the air mass, x_w(t) = x_0(t) + w t with the same attitude, given the same
air-relative initial velocity (nu_w(0) = nu_0(0) + R^T w) and the same inputs. The aerodynamic
forces and the added-mass terms see only the air-relative velocity, which then obeys the same
equations in both runs; a difference beyond round-off is a wind that leaks into the dynamics."""
import math
from ctypes import c_double, c_uint

from conftest import DISCARD, ERROR, OK, SHIP, Fmu

AXES = ["x", "y", "z", "phi", "theta", "psi"]
BODY = ["vx", "vy", "vz", "p", "q", "r"]
FORCES = ["Fx", "Fy", "Fz", "Mx", "My", "Mz"]
INITIAL = ["x0", "y0", "z0", "phi0", "theta0", "psi0", "u0", "v0", "w0", "p0", "q0", "r0"]
# Thrust, side force and a yaw torque: the hull turns, pitches and rolls (core/tests/wind.rs).
U = [300.0, 40.0, -20.0, 50.0, -200.0, 800.0]
X0 = [-40.0, 460.0, -19960.0, 0.02, -0.03, 0.7, 4.5, 0.3, -0.1, 0.001, 0.002, 0.01]
W = [6.0, -8.0, 0.4]


def body_of(phi, theta, psi, w):
    """R1^T w: an earth-frame (NED) vector in body axes (ZYX Euler angles, docs/model.md)."""
    cf, sf, ct, st, cp, sp = math.cos(phi), math.sin(phi), math.cos(theta), math.sin(theta), math.cos(psi), math.sin(psi)
    r1 = [[ct * cp, sf * st * cp - cf * sp, cf * st * cp + sf * sp],
          [ct * sp, sf * st * sp + cf * cp, cf * st * sp - sf * cp],
          [-st, sf * ct, cf * ct]]
    return [sum(r1[i][j] * w[i] for i in range(3)) for j in range(3)]


def open_loop(name, wind, x0, h=0.01, steps=30_000):
    """The airship alone with constant u and the wind inputs `wind` (start values x0): each
    sample's (t, x1, air data), every call fmi2OK and nothing logged."""
    ship = Fmu(SHIP, name)
    ship.fmu.setupExperiment(startTime=0.0)
    ship.fmu.enterInitializationMode()
    ship.fmu.setReal(ship.refs(INITIAL), x0)
    ship.fmu.exitInitializationMode()
    ship.fmu.setReal(ship.refs(["u." + f for f in FORCES]), U)
    ship.fmu.setReal(ship.refs(["wind.north", "wind.east", "wind.down"]), wind)
    x1_refs, air_refs = ship.refs(AXES), ship.refs(["airspeed", "alpha", "beta"])
    rows, t = [], 0.0
    for k in range(steps):
        assert ship.raw("fmi2DoStep", t, h, 1) == OK, (k, ship.text())
        t = (k + 1) * h
        rows.append((t, ship.fmu.getReal(x1_refs), ship.fmu.getReal(air_refs)))
    assert ship.messages == [], ship.messages
    ship.free()
    return rows


def test_a_steady_uniform_wind_carries_the_still_air_motion():
    still = open_loop("still", [0.0, 0.0, 0.0], X0)
    v_c = body_of(X0[3], X0[4], X0[5], W)
    windy = open_loop("windy", W, X0[:6] + [X0[6] + v_c[0], X0[7] + v_c[1], X0[8] + v_c[2]] + X0[9:])
    dpos = max(abs(b[1][i] - W[i] * b[0] - a[1][i]) for a, b in zip(still, windy) for i in range(3))
    datt = max(abs(b[1][i] - a[1][i]) for a, b in zip(still, windy) for i in range(3, 6))
    # The air data see the same air-relative motion: equal to round-off. The angles are compared
    # where they are well conditioned: asin(v_r / |v_r|) amplifies a velocity round-off by
    # 1 / cos(beta), unbounded at beta = +-90 deg, which this turning flight passes (t = 53.7 s).
    dspeed = max(abs(b[2][0] - a[2][0]) for a, b in zip(still, windy))
    conditioned = [(a, b) for a, b in zip(still, windy) if abs(a[2][2]) < 1.4]
    dangle = max(abs(b[2][i] - a[2][i]) for a, b in conditioned for i in (1, 2))
    near = max(abs(b[2][i] - a[2][i]) for a, b in zip(still, windy) for i in (1, 2))
    last = still[-1][1]
    travelled = math.hypot(last[0] - X0[0], last[1] - X0[1])
    print(f"Galilean invariance of the airship FMU over 300 s: position {dpos:.3e} m, attitude {datt:.3e} rad, "
          f"airspeed {dspeed:.3e} m/s, alpha and beta {dangle:.3e} rad where |beta| < 1.4 rad "
          f"({len(conditioned)} of {len(still)} samples; {near:.3e} rad at beta near 90 deg) (still-air path {travelled:.0f} m, yaw {last[5] - X0[5]:.2f} rad)")
    assert travelled > 500.0 and abs(last[5] - X0[5]) > 0.5, "the flight must move and turn"
    assert dpos < 1e-6, dpos
    assert datt < 1e-9, datt
    assert dspeed < 1e-8, dspeed
    assert dangle < 1e-8, dangle
    assert len(conditioned) > len(still) // 2
    # In still air the airspeed is the body speed |v| and the wind run flies 300 s downwind.
    assert abs(still[0][2][0] - 4.5) < 0.5 and windy[-1][1][0] - still[-1][1][0] > 1000.0


def test_the_wind_inputs_are_the_field_s_mean():
    # The inputs are added to the field: an input w and a field of mean w fly the same, bit for
    # bit (core's set_external_wind and the [wind] mean agree).
    a = open_loop("input", W, X0, steps=2000)
    ship = Fmu(SHIP, "field")
    ship.fmu.setupExperiment(startTime=0.0)
    ship.fmu.enterInitializationMode()
    ship.fmu.setReal(ship.refs(INITIAL), X0)
    ship.fmu.setReal(ship.refs(["wind.mean[1]", "wind.mean[2]", "wind.mean[3]"]), W)
    ship.fmu.exitInitializationMode()
    ship.fmu.setReal(ship.refs(["u." + f for f in FORCES]), U)
    for k in range(2000):
        assert ship.raw("fmi2DoStep", k * 0.01, 0.01, 1) == OK
        assert ship.fmu.getReal(ship.refs(AXES)) == a[k][1], k
    ship.free()


def test_a_non_finite_wind_input_is_discarded_and_the_value_kept():
    # fmi2SetReal of NaN: fmi2Discard (FMI 2.0: the value cannot be used), logged with the name,
    # nothing stored, and the instance steps on.
    ship = Fmu(SHIP, "nan-wind").init()
    ship.fmu.setReal([ship.vr["wind.east"]], [2.0])
    status = ship.raw("fmi2SetReal", (c_uint * 1)(ship.vr["wind.east"]), 1, (c_double * 1)(math.nan))
    assert status == DISCARD
    assert ship.messages[-1][0] == DISCARD and ship.messages[-1][1] == "logStatusWarning"
    assert "invalid wind.east = NaN: allowed a finite number; the stored value 2.0 is unchanged" in ship.messages[-1][2]
    assert ship.fmu.getReal([ship.vr["wind.east"]]) == [2.0]
    assert ship.raw("fmi2DoStep", 0.0, 0.01, 1) == OK
    ship.free()


def test_a_wind_field_value_out_of_range_is_refused_at_initialisation():
    # core's table and message, under the FMU's name; fmi2ExitInitializationMode returns Error.
    ship = Fmu(SHIP, "bad-field")
    ship.fmu.setupExperiment(startTime=0.0)
    ship.fmu.enterInitializationMode()
    ship.fmu.setReal([ship.vr["wind.turbulence_probability"]], [0.5])
    assert ship.raw("fmi2ExitInitializationMode") == ERROR
    assert "invalid wind.turbulence_probability = 0.5: allowed 0 or one of" in ship.text(), ship.text()
    ship.free()
