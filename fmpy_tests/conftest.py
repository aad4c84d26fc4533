"""Fixtures of the FMU tests: the release build, the packaged GearPump.fmu and one fmpy
co-simulation at the reference operating point (1500 rev/min, 200 bar) shared by tests."""

import math
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parent.parent
GEARPUMP = ROOT / "target" / "release" / "gearpump"

SPEED_RPM = 1500.0
P_OUT = 200e5  # Pa, absolute
P_IN = 1.12e5  # Pa, absolute
STOP_TIME = 0.2  # s
STEP = 1e-4  # s, output interval = communication step


@pytest.fixture(scope="session")
def gearpump():
    """The release CLI and cdylib (cargo does nothing when they are up to date)."""
    subprocess.run(
        ["cargo", "build", "--release", "--lib", "--bin", "gearpump"],
        cwd=ROOT,
        check=True,
    )
    return GEARPUMP


@pytest.fixture(scope="session")
def fmu(gearpump, tmp_path_factory):
    out = tmp_path_factory.mktemp("fmu")
    subprocess.run([str(gearpump), "fmu", "--out", str(out)], check=True)
    path = out / "GearPump.fmu"
    assert path.is_file()
    return path


def start_values():
    return {
        "inlet.p": P_IN,
        "outlet.p": P_OUT,
        "shaft.w": SPEED_RPM * 2.0 * math.pi / 60.0,
    }


@pytest.fixture(scope="session")
def fmpy_run(fmu):
    """fmpy.simulate_fmu in Co-Simulation over 0.2 s with a 1e-4 s output interval."""
    from fmpy import simulate_fmu

    return simulate_fmu(
        str(fmu),
        fmi_type="CoSimulation",
        start_values=start_values(),
        stop_time=STOP_TIME,
        output_interval=STEP,
        output=["outlet.Q", "outlet.Q_avg", "Q_mean", "eta_v", "shaft.tau", "pG[1]",
                "G.F_x", "G.F_y", "contact.F", "tau_mean", "G.bearing.eccentricity",
                "N.bearing.h_min", "solver.steps", "revolutions", "G.bearing.carried"],
    )


BACKLASH_MM = 0.1


@pytest.fixture(scope="session")
def backlash_pump_file(tmp_path_factory):
    """The reference pump with 0.1 mm backlash (single-flank contact), same teeth: usable
    as the FMU's `pumpFile`."""
    import re

    text = (ROOT / "resources" / "reference_pump.toml").read_text()
    changed, count = re.subn(r"(?m)^backlash_mm\s*=\s*0\.0\b", f"backlash_mm = {BACKLASH_MM}", text)
    assert count == 1, "the reference pump file has no `backlash_mm = 0.0` line"
    path = tmp_path_factory.mktemp("pump") / "backlash.toml"
    path.write_text(changed)
    return path


@pytest.fixture(scope="session")
def fmpy_backlash_run(fmu, backlash_pump_file):
    """The same co-simulation as fmpy_run with the backlash pump passed as `pumpFile`."""
    from fmpy import simulate_fmu

    return simulate_fmu(
        str(fmu),
        fmi_type="CoSimulation",
        start_values={**start_values(), "pumpFile": str(backlash_pump_file)},
        stop_time=STOP_TIME,
        output_interval=STEP,
        output=["outlet.Q", "Q_mean", "eta_v"],
    )
