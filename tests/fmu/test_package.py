"""The packaged FMUs: valid for fmpy, the zip layout of FMI 2.0 with linux64 and win64 binaries,
only the FMI functions exported, nothing but libc/libm (linux64) or system DLLs (win64) needed,
documentation generated from the variable table."""
import os
import re
import subprocess
import zipfile

import pytest
from fmpy import read_model_description
from fmpy.validation import validate_fmu

from conftest import CTRL, ROOT, SHIP

EXPORTS = {
    "fmi2GetTypesPlatform", "fmi2GetVersion", "fmi2SetDebugLogging", "fmi2Instantiate", "fmi2FreeInstance",
    "fmi2SetupExperiment", "fmi2EnterInitializationMode", "fmi2ExitInitializationMode", "fmi2Terminate",
    "fmi2Reset", "fmi2GetReal", "fmi2GetInteger", "fmi2GetBoolean", "fmi2GetString", "fmi2SetReal",
    "fmi2SetInteger", "fmi2SetBoolean", "fmi2SetString", "fmi2GetFMUstate", "fmi2SetFMUstate",
    "fmi2FreeFMUstate", "fmi2SerializedFMUstateSize", "fmi2SerializeFMUstate", "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative", "fmi2SetRealInputDerivatives", "fmi2GetRealOutputDerivatives",
    "fmi2DoStep", "fmi2CancelStep", "fmi2GetStatus", "fmi2GetRealStatus", "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus", "fmi2GetStringStatus",
}
FMUS = [(CTRL, "StratoController"), (SHIP, "StratoAirship")]


@pytest.mark.parametrize("path,ident", FMUS)
def test_fmpy_validation_reports_no_problem(path, ident):
    assert validate_fmu(str(path)) == []


@pytest.mark.parametrize("path,ident", FMUS)
def test_zip_layout(path, ident):
    with zipfile.ZipFile(path) as z:
        assert sorted(z.namelist()) == sorted(
            ["modelDescription.xml", f"binaries/linux64/{ident}.so", f"binaries/win64/{ident}.dll",
             "documentation/index.html"])
        md = read_model_description(str(path))
        assert md.coSimulation.modelIdentifier == ident
        cs = md.coSimulation
        assert cs.canHandleVariableCommunicationStepSize and cs.canGetAndSetFMUstate
        assert cs.canSerializeFMUstate and cs.canNotUseMemoryManagementFunctions
        doc = z.read("documentation/index.html").decode()
        for v in md.modelVariables:  # every variable documented with its unit and start
            assert f"<code>{v.name}</code>" in doc, v.name
        assert "FMU2Slave" in doc  # the example


@pytest.mark.parametrize("path,ident", FMUS)
def test_library_exports_only_fmi_and_needs_only_libc(path, ident, tmp_path):
    with zipfile.ZipFile(path) as z:
        so = tmp_path / f"{ident}.so"
        so.write_bytes(z.read(f"binaries/linux64/{ident}.so"))
    nm = subprocess.run(["nm", "-D", "--defined-only", str(so)], check=True, capture_output=True, text=True).stdout
    assert {line.split()[-1] for line in nm.splitlines() if line.strip()} == EXPORTS
    ldd = subprocess.run(["ldd", str(so)], check=True, capture_output=True, text=True).stdout
    libs = {line.split()[0] for line in ldd.splitlines() if line.strip()}
    allowed = {"linux-vdso.so.1", "libc.so.6", "libm.so.6", "/lib64/ld-linux-x86-64.so.2"}
    assert libs <= allowed, libs - allowed


# What a Windows DLL may import: the kernel, the C runtime Windows ships (msvcrt or the UCRT's
# api sets), and the system libraries Rust's std links (threads, random numbers, sockets, the
# user profile); no mingw or libgcc DLL that a user's machine would not have.
SYSTEM_DLLS = {"kernel32.dll", "msvcrt.dll", "ntdll.dll", "userenv.dll", "ws2_32.dll", "advapi32.dll",
               "bcrypt.dll", "bcryptprimitives.dll"}


def is_system_dll(name):
    name = name.lower()
    return name in SYSTEM_DLLS or name.startswith("api-ms-win-")


@pytest.mark.parametrize("path,ident", FMUS)
def test_win64_dll_exports_only_fmi_and_imports_only_system_dlls(path, ident, tmp_path):
    with zipfile.ZipFile(path) as z:
        dll = tmp_path / f"{ident}.dll"
        dll.write_bytes(z.read(f"binaries/win64/{ident}.dll"))
    dump = subprocess.run(["x86_64-w64-mingw32-objdump", "-p", str(dll)], check=True, capture_output=True,
                          text=True).stdout
    assert "file format pei-x86-64" in subprocess.run(["x86_64-w64-mingw32-objdump", "-f", str(dll)],
                                                      check=True, capture_output=True, text=True).stdout
    imports = {line.split(":", 1)[1].strip() for line in dump.splitlines() if "DLL Name:" in line}
    assert imports and all(is_system_dll(d) for d in imports), imports
    table = dump[dump.index("[Ordinal/Name Pointer] Table"):]
    exported = set()
    for line in table.splitlines()[1:]:
        words = line.split()
        if not (len(words) == 3 and words[0] == "[" or len(words) == 2 and words[0].startswith("[")):
            break
        exported.add(words[-1])
    assert exported == EXPORTS


def test_model_structure_declares_feedthrough():
    # u and err depend on the inputs; est and every airship output are state (no dependency).
    md = read_model_description(str(CTRL))
    deps = {u.variable.name: [d.name for d in u.dependencies] for u in md.outputs}
    assert "y.theta" in deps["u.Fx"] and "y.x" in deps["err.x"]
    assert deps["est.dx"] == [] and deps["est.Dpsi"] == []
    ship = read_model_description(str(SHIP))
    assert all(u.dependencies == [] for u in ship.outputs)


@pytest.mark.parametrize("path,ident,stop", [(CTRL, "StratoController", 80.0), (SHIP, "StratoAirship", 200.0)])
def test_default_experiment_steps_at_the_discrete_observers_sample_time(path, ident, stop):
    # The controller's 80 s keep fmpy's coarsened output step (stop / 1000, doubled from 10 ms)
    # at 0.08 s, within the 0.1 s the discrete observer serves; the airship runs the paper's 200 s.
    ex = read_model_description(str(path)).defaultExperiment
    assert (float(ex.startTime), float(ex.stopTime), float(ex.stepSize)) == (0.0, stop, 0.01)


def test_generation_date_is_reproducible(tmp_path):
    # SOURCE_DATE_EPOCH when set, else the commit time: packaging the same sources twice gives the
    # same bytes, and the date is the one given.
    for path in FMUS:
        date = read_model_description(str(path[0])).generationDateAndTime
        assert re.fullmatch(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ", date), date
    # The libraries package-fmus built, wherever the caller points cargo.
    env = {**os.environ, "SOURCE_DATE_EPOCH": "951782400", "CARGO_TARGET_DIR": str(ROOT / "target")}
    for out in ("a", "b"):
        subprocess.run([str(ROOT / "target" / "release" / "package-fmus"), "--no-build", "--out", str(tmp_path / out)],
                       env=env, check=True, capture_output=True)
    for name in ("StratoController.fmu", "StratoAirship.fmu", "StratoLoop.ssp"):
        assert (tmp_path / "a" / name).read_bytes() == (tmp_path / "b" / name).read_bytes(), name
    md = read_model_description(str(tmp_path / "a" / "StratoController.fmu"))
    assert md.generationDateAndTime == "2000-02-29T00:00:00Z"


def test_mode_codes_are_enumerations_with_core_names():
    md = read_model_description(str(CTRL))
    v = {x.name: x for x in md.modelVariables}
    for name, items in [("law", ["bnftsmc", "bsmc"]), ("observer", ["eso", "discrete"]),
                        ("switching", ["sign", "sat", "tanh"]), ("reference_source", ["helix", "external", "hold", "route"])]:
        assert v[name].type == "Enumeration", name
        assert [(i.name, int(i.value)) for i in v[name].declaredType.items] == list(zip(items, range(1, 9))), name


def test_observer_parameters_are_declared_with_range_unit_and_variability():
    md = read_model_description(str(CTRL))
    v = {x.name: x for x in md.modelVariables}
    obs = v["observer"]
    assert (obs.type, obs.causality, obs.variability, obs.start) == ("Enumeration", "parameter", "fixed", "2")
    for i in range(1, 7):
        w = v[f"omega_o[{i}]"]
        assert (w.type, w.causality, w.variability, float(w.start)) == ("Real", "parameter", "tunable", 20.0)
        assert w.declaredType.unit == "rad/s"
        assert "discrete-observer bandwidth" in w.description and "(allowed: omega_o > 0 rad/s" in w.description
    # The y start values are the airship's initial position (one core constant).
    ship = {x.name: x for x in read_model_description(str(SHIP)).modelVariables}
    for a, p in zip(("x", "y", "z", "phi", "theta", "psi"), ("x0", "y0", "z0", "phi0", "theta0", "psi0")):
        assert float(v[f"y.{a}"].start) == float(ship[p].start), a


def test_the_packager_skips_a_platform_without_its_toolchain_and_says_why(tmp_path):
    # A rustc that knows no Windows target: linux64 is still packaged, win64 is skipped with the
    # reason, and the FMUs list only the binaries that exist.
    env = {**os.environ, "RUSTC": "/bin/false", "CARGO_TARGET_DIR": str(ROOT / "target")}
    r = subprocess.run([str(ROOT / "target" / "release" / "package-fmus"), "--no-build", "--out", str(tmp_path)],
                       env=env, check=True, capture_output=True, text=True)
    assert "package-fmus: win64 skipped: the Rust target x86_64-pc-windows-gnu is not installed" in r.stdout, r.stdout
    assert "StratoController.fmu (linux64)" in r.stdout, r.stdout
    with zipfile.ZipFile(tmp_path / "StratoController.fmu") as z:
        assert [n for n in z.namelist() if n.startswith("binaries/")] == ["binaries/linux64/StratoController.so"]
