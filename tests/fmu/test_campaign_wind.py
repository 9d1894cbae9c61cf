"""The CLI's FMU-mode master (cli/src/fmi/cosim.rs) in wind: a campaign whose scenario holds a
point nose into a mean wind with Dryden turbulence and a gust runs through the packaged FMUs
exactly as natively, byte for byte, since the master sets the airship FMU's wind.<key>
parameters from core's wind table (the airship then draws the same turbulence from the same
seed). What the airship FMU has no parameter for (an altitude profile, the ISA) is refused by
name rather than flown in still air."""
import subprocess

from conftest import CTRL, SHIP, STRATO

CAMPAIGN = """\
runs = 4
seed = 3
laws = ["bnftsmc", "bsmc"]
setups = [{{ measurement = "sampled", dt = 0.01, observer = "discrete" }}]
[criteria]
after = 10.0
[scenario]
duration = 30.0
{extra}
[scenario.initial]
position = [0.0, 0.0, -20000.0]
attitude = [0.0, 0.0, -1.5707963267948966]
velocity = [0.0, 0.0, 0.0]
[scenario.reference]
kind = "hold"
point = [0.0, 0.0, -20000.0]
heading = "into_wind"
[scenario.wind]
mean = [0.0, 8.0, 0.0]
turbulence_sigma = 1.0
gust_start = 10.0
gust_duration = 5.0
gust_amplitude = [1.0, 2.0, 0.0]
{wind}
[vary]
"wind.seed" = {{ dist = "uniform", low = 0.0, high = 1000.0 }}
"""


def campaign(tmp_path, name, *fmu, wind="", extra=""):
    path = tmp_path / f"{name}.toml"
    path.write_text(CAMPAIGN.format(wind=wind, extra=extra))
    out = tmp_path / name
    return subprocess.run([str(STRATO), "campaign", str(path), "--out", str(out), "--jobs", "2", *fmu],
                          capture_output=True, text=True, timeout=600, check=False), out


FMUS = ["--controller-fmu", str(CTRL), "--plant-fmu", str(SHIP)]


def test_fmu_mode_in_wind_equals_the_native_campaign_byte_for_byte(tmp_path):
    native, n_out = campaign(tmp_path, "native")
    fmu, f_out = campaign(tmp_path, "fmu", *FMUS)
    assert native.returncode == 0 and fmu.returncode == 0, native.stderr + fmu.stderr
    rows = (n_out / "cases.csv").read_text()
    assert len(rows.splitlines()) == 5, rows
    assert (f_out / "cases.csv").read_text() == rows


def test_what_the_airship_fmu_cannot_fly_is_refused_by_name(tmp_path):
    for name, wind, extra, said in [
        ("profile", 'profile = "qzw"', "", "wind.profile"),
        ("isa", "", 'atmosphere = "isa"', "atmosphere"),
    ]:
        p, _ = campaign(tmp_path, name, *FMUS, wind=wind, extra=extra)
        assert p.returncode != 0, name
        assert said in p.stderr, p.stderr
