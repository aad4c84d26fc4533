"""GearPump.fmu with a packaged source table (`gearpump fmu --fidelity source`): fmpy
validation and fmutool -check of the archive, and an fmpy co-simulation at each fidelity
level (full, source, mean) with the plain outlet, whose mean delivery flows agree."""

import math
import pathlib
import subprocess
import sys

import numpy as np
import pytest

from conftest import P_IN

SPEED_RPM = 1500.0
P_OUT = 150e5


@pytest.fixture(scope="session")
def source_fmu(gearpump, tmp_path_factory):
    """One speed, two pressures, three harmonics: a small table (about 15 s to identify)."""
    out = tmp_path_factory.mktemp("source_fmu")
    subprocess.run(
        [str(gearpump), "fmu", "--fidelity", "source", "--speeds", "1500",
         "--pressures", "100,200", "--harmonics", "3", "--out", str(out)],
        check=True,
    )
    path = out / "GearPump.fmu"
    assert path.is_file()
    return path


def test_fmpy_validation_and_fmutool_of_the_source_fmu(source_fmu):
    from fmpy.validation import validate_fmu

    assert validate_fmu(str(source_fmu)) == []
    fmutool = pathlib.Path(sys.executable).parent / "fmutool"
    r = subprocess.run([str(fmutool), "-input", str(source_fmu), "-check"],
                       capture_output=True, text=True)
    out = r.stdout + r.stderr
    assert r.returncode == 0, out
    assert "ERROR" not in out, out


def run(fmu, fidelity, stop):
    from fmpy import simulate_fmu

    return simulate_fmu(
        str(fmu), fmi_type="CoSimulation",
        start_values={"fidelity": fidelity, "inlet.p": P_IN, "outlet.p": P_OUT,
                      "shaft.w": SPEED_RPM * 2.0 * math.pi / 60.0},
        stop_time=stop, output_interval=1e-4,
        output=["outlet.Q_avg", "shaft.tau", "Q_mean", "revolutions"],
    )


def test_every_fidelity_level_runs_in_fmpy_to_the_same_mean_flow(source_fmu):
    period = 60.0 / SPEED_RPM
    full = run(source_fmu, "full", 4 * period)
    # The full model's last two revolutions (past the start-up), a whole number of them.
    last = full["time"] > 2 * period + 1e-9
    q_full = float(np.mean(full["outlet.Q_avg"][last]))
    for level in ["source", "mean"]:
        r = run(source_fmu, level, 2 * period)
        q = float(np.mean(r["outlet.Q_avg"][1:]))
        assert abs(q / q_full - 1.0) < 2e-3, (level, q, q_full)
        assert r["revolutions"][-1] == 2


def test_a_point_outside_the_table_is_refused(source_fmu):
    from fmpy import simulate_fmu

    with pytest.raises(Exception):
        simulate_fmu(
            str(source_fmu), fmi_type="CoSimulation",
            start_values={"fidelity": "source", "inlet.p": P_IN, "outlet.p": 250e5,
                          "shaft.w": SPEED_RPM * 2.0 * math.pi / 60.0},
            stop_time=0.01, output_interval=1e-4,
        )
