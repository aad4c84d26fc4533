"""The FMI 3.0 FMUs (GearPump-fmi3.fmu, DeliveryLine-fmi3.fmu) seen by fmpy: validate_fmu
reports no problem for either, simulate_fmu runs both, and at the reference point (1500
rev/min, 200 bar) the pump's FMI 3 outputs equal its FMI 2 outputs bit for bit on the same
communication grid, the chamber pressures read as the array pG."""

import subprocess

import numpy as np
import pytest

from conftest import STEP, start_values

STOP = 0.05  # s: more than one revolution (0.04 s at 1500 rev/min), 500 steps
Z = 12  # teeth of the reference pump
SCALARS = ["outlet.Q", "outlet.Q_avg", "shaft.tau", "Q_mean", "G.F_x", "revolutions"]


@pytest.fixture(scope="session")
def fmus(gearpump, tmp_path_factory):
    out = tmp_path_factory.mktemp("fmu3")
    r = subprocess.run([str(gearpump), "fmu", "--fmi", "both", "--out", str(out)],
                       check=True, capture_output=True, text=True)
    names = ["GearPump.fmu", "GearPump-fmi3.fmu", "DeliveryLine.fmu", "DeliveryLine-fmi3.fmu"]
    for name in names:
        assert (out / name).is_file(), name
        assert name in r.stdout, r.stdout  # the command names every file it wrote
    return {name: out / name for name in names}


@pytest.mark.parametrize("name", ["GearPump-fmi3.fmu", "DeliveryLine-fmi3.fmu"])
def test_fmpy_validates_the_fmi3_fmus(fmus, name):
    from fmpy import read_model_description
    from fmpy.validation import validate_fmu

    assert validate_fmu(str(fmus[name])) == []
    md = read_model_description(str(fmus[name]))
    assert md.fmiVersion == "3.0"
    if name.startswith("GearPump"):
        pg = next(v for v in md.modelVariables if v.name == "pG")
        assert pg.type == "Float64" and [int(d.start) for d in pg.dimensions] == [Z]
        assert next(v for v in md.modelVariables if v.name == "revolutions").type == "UInt64"


def simulate(path, output):
    from fmpy import simulate_fmu

    return simulate_fmu(str(path), fmi_type="CoSimulation", start_values=start_values(),
                        stop_time=STOP, output_interval=STEP, output=output)


def test_the_fmi3_pump_equals_the_fmi2_pump_bit_for_bit(fmus):
    two = simulate(fmus["GearPump.fmu"], SCALARS + [f"pG[{k}]" for k in range(1, Z + 1)])
    three = simulate(fmus["GearPump-fmi3.fmu"], SCALARS + ["pG"])
    assert len(two) == len(three) == round(STOP / STEP) + 1
    assert np.array_equal(two["time"], three["time"])
    for name in SCALARS:
        a, b = np.asarray(two[name]), np.asarray(three[name])
        assert np.array_equal(a.astype(np.float64).view(np.uint64), b.astype(np.float64).view(np.uint64)), name
    pg = np.asarray(three["pG"])
    assert pg.shape == (len(three), Z)
    for k in range(Z):
        assert np.array_equal(np.asarray(two[f"pG[{k + 1}]"]).view(np.uint64), pg[:, k].view(np.uint64)), k
    assert three["revolutions"][-1] >= 1 and three["Q_mean"][-1] > 0


def test_fmpy_simulates_the_fmi3_line(fmus):
    from fmpy import simulate_fmu

    r = simulate_fmu(str(fmus["DeliveryLine-fmi3.fmu"]), fmi_type="CoSimulation",
                     start_values={"pump.Q": 7e-4, "tank.p": 1e5}, stop_time=0.02,
                     output_interval=STEP, output=["pump.p", "tap.p", "orifice.Q"])
    assert np.all(np.isfinite(r["pump.p"]))
    # Flow into the line raises the pressure at the pump end above the tank's.
    assert r["pump.p"][-1] > 1e5
