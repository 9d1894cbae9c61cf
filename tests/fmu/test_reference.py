"""The controller FMU's reference kinds (fmu/README.md, "References"): reference_source = 3 holds
a point (reference.point[1..3], reference.heading) and 4 flies a waypoint route
(reference.waypoint_count, reference.waypoints[k].*, reference.speed, reference.blend_time), each
core's reference (`ReferenceSource::from_code`, `Hold::new`, `Route::new`), so a closed loop of
the two FMUs equals core's native Simulation of the scenario file with the same [reference]
table bit for bit (the native rows from the Rust harness, as in test_sensors.py); 5 (a table)
needs a file and is refused with core's codes and names."""
from conftest import ERROR, Fmu, CTRL
from test_sensors import assert_same_run, native_scenario, sensor_loop

ZERO = [0.0] * 6


def test_a_hold_equals_the_native_run_of_the_same_scenario_bit_for_bit(tmp_path):
    # Station keeping 100 m north-east of the start, 30 m higher, nose at 0.4 rad; 60 s at 100 Hz.
    n = 6000
    native, end, refused = native_scenario(tmp_path, """\
measurement = "sampled"
dt = 0.01
[reference]
kind = "hold"
point = [60.0, 540.0, -19990.0]
heading = 0.4
""", n)
    assert refused is None and len(native) == n
    params = {"reference_source": 3, "reference.point[1]": 60.0, "reference.point[2]": 540.0,
              "reference.point[3]": -19990.0, "reference.heading": 0.4}
    rows, fmu_end = sensor_loop("hold", [ZERO] * n, lambda k, t: (True, True), n, **params)
    assert_same_run(rows, native, fmu_end, end)
    # e1 is y - x1_d with the hold's constant x1_d: the error of every sample equals the native.
    assert all(r[4] == m[4] for r, m in zip(rows, native))
    final = [abs(e) for e in native[-1][4][:3]]
    print(f"hold through the FMU, 60 s: final |e1| per axis {final} m, bit for bit with native")
    assert max(final) < max(abs(e) for e in native[0][4][:3]), "the loop approaches the point"


def test_a_route_equals_the_native_run_of_the_same_scenario_bit_for_bit(tmp_path):
    n = 3000
    native, end, refused = native_scenario(tmp_path, """\
measurement = "sampled"
dt = 0.01
[reference]
kind = "route"
waypoints = [[-40.0, 460.0, -19960.0], [1960.0, 460.0, -19960.0], [1960.0, 2460.0, -19960.0]]
speed = 5.0
blend_time = 60.0
""", n)
    assert refused is None and len(native) == n
    params = {"reference_source": 4, "reference.waypoint_count": 3, "reference.speed": 5.0,
              "reference.blend_time": 60.0}
    for k, p in enumerate([[-40.0, 460.0, -19960.0], [1960.0, 460.0, -19960.0], [1960.0, 2460.0, -19960.0]]):
        for d, v in zip(["north", "east", "down"], p):
            params[f"reference.waypoints[{k + 1}].{d}"] = v
    rows, fmu_end = sensor_loop("route", [ZERO] * n, lambda k, t: (True, True), n, **params)
    assert_same_run(rows, native, fmu_end, end)


def test_a_table_or_a_bad_route_is_refused_with_core_s_words():
    for params, words in [
        ({"reference_source": 5}, "invalid reference_source = 5: allowed 1 (helix), 2 (external), 3 (hold), "
                                  "4 (route), 5 (table, scenario files only)"),
        ({"reference_source": 4, "reference.waypoint_count": 9},
         "invalid reference.waypoint_count = 9: allowed 2 to 8 waypoints (MAX_WAYPOINTS)"),
        ({"reference_source": 4, "reference.speed": 0.0}, "invalid reference.speed = 0: allowed speed > 0 m/s"),
    ]:
        c = Fmu(CTRL, "bad-reference")
        c.fmu.setupExperiment(startTime=0.0)
        c.fmu.enterInitializationMode()
        for name, v in params.items():
            if isinstance(v, int):
                c.fmu.setInteger([c.vr[name]], [v])
            else:
                c.fmu.setReal([c.vr[name]], [v])
        assert c.raw("fmi2ExitInitializationMode") == ERROR
        assert words in c.text(), c.text()
        c.free()
