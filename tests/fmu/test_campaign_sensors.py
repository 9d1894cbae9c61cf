"""The CLI's FMU-mode master (cli/src/cosim.rs) with real sensors: a campaign whose scenario has a
[sensors] table (RTK and AHRS noise, a 10 Hz GNSS under a 100 Hz loop, a position outage) and
a controller told the noise runs through the packaged FMUs exactly as natively, row for row and
byte for byte, since the master samples the measurement through core's Sensors::sample, draws
core's noise and drives position_fresh/attitude_fresh from the same table."""
import subprocess

from conftest import CTRL, SHIP, STRATO

CAMPAIGN = """\
runs = 6
seed = 5
laws = ["bnftsmc", "bsmc"]
setups = [{{ measurement = "sampled", dt = 0.01, observer = "discrete" }}]
[criteria]
after = 10.0
[scenario]
duration = 20.0
measurement = "sampled"
dt = 0.01
[scenario.noise]
seed = 9
{sensors}
[scenario.controller]
measurement_noise = [0.02, 0.02, 0.02, 0.0035, 0.0035, 0.017]
[vary]
"mismatch.m" = {{ dist = "uniform", low = -0.1, high = 0.1 }}
"offset.x" = {{ dist = "normal", mean = 0.0, std = 2.0 }}
"""

SENSORS = """\
[scenario.sensors]
position = "rtk"
attitude = "ahrs"
position_rate = 10.0
outages = [[6.0, 9.5]]
"""


def campaign(tmp_path, name, sensors, *fmu):
    path = tmp_path / f"{name}.toml"
    path.write_text(CAMPAIGN.format(sensors=sensors))
    out = tmp_path / name
    p = subprocess.run([str(STRATO), "campaign", str(path), "--out", str(out), "--jobs", "2", *fmu],
                       capture_output=True, text=True, timeout=600, check=False)
    assert p.returncode == 0, p.stderr
    return (out / "cases.csv").read_text()


def test_fmu_mode_with_sensors_equals_the_native_campaign_byte_for_byte(tmp_path):
    fmus = ["--controller-fmu", str(CTRL), "--plant-fmu", str(SHIP)]
    native = campaign(tmp_path, "native", SENSORS)
    through_fmus = campaign(tmp_path, "fmu", SENSORS, *fmus)
    lines = native.splitlines()
    assert len(lines) == 7, native
    assert through_fmus == native
    # The sensors reach both loops: without the rate and the outage (same noise) every row differs.
    every_sample = SENSORS.replace("position_rate = 10.0\n", "").replace("outages = [[6.0, 9.5]]\n", "")
    fresh = campaign(tmp_path, "fresh-native", every_sample)
    assert campaign(tmp_path, "fresh-fmu", every_sample, *fmus) == fresh
    assert all(a != b for a, b in zip(fresh.splitlines()[1:], lines[1:]))
    # And without [sensors] at all (noiseless) every row differs again.
    assert all(a != b for a, b in zip(campaign(tmp_path, "none", "").splitlines()[1:], fresh.splitlines()[1:]))
