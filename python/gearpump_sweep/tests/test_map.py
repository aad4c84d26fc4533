"""A sweep through fmpy and Dask against `gearpump map` and `gearpump simulate` (the model
run in-process by the Rust CLI: an independent driver of the same model), and refused
points."""

import json
import subprocess

import numpy as np
import pandas as pd

from gearpump_sweep import sweep
from gearpump_sweep.outputs import OUTPUTS

SPEEDS = [1500.0, 2200.0]
PRESSURES = [50.0, 100.0, 200.0, 240.0]


def test_eight_points_agree_with_gearpump_map(fmu, gearpump, client, tmp_path):
    """The 8 points of a 2 x 4 map (default rule: 1e-4, at most 30 revolutions) through the
    FMU on 2 workers give the mean flow, eta_v, torque, peak chamber pressure and
    revolutions of `gearpump map` to 1e-6 relative (the issue asks 1e-4; the FMU is stepped
    at the communication points at which `simulate` steps the model, so they agree to the
    6 digits map.csv prints), and one point has every key of `simulate --json` the sweep
    returns equal to 1e-9 (measured: equal), but the solver's RHS and Jacobian counts: the
    FMU counts them from the end of its initialisation, and the model evaluates 2 RHS and
    1 Jacobian before (measured), so the FMU's are at most 5 below."""
    points = pd.DataFrame([{"speed_rpm": s, "p_out_bar": p} for s in SPEEDS for p in PRESSURES])
    rows = sweep(fmu, points, client=client)
    assert len(rows) == 8 and set(rows["point"]) == set(range(8))
    assert (rows["status"] == "converged").all(), rows[["status", "message"]]

    subprocess.run([str(gearpump), "map", "--speeds", ",".join(map(str, SPEEDS)),
                    "--pressures", ",".join(map(str, PRESSURES)), "--out", str(tmp_path)],
                   check=True, capture_output=True)
    ref = pd.read_csv(tmp_path / "map.csv").astype({"speed_rpm": float, "p_out_bar": float})
    assert len(ref) == 8
    merged = rows.merge(ref, on=["speed_rpm", "p_out_bar"], suffixes=("", "_map"))
    assert len(merged) == 8
    for key in ["mean_delivery_flow_l_min", "volumetric_efficiency", "mean_torque_n_m",
                "max_chamber_pressure_bar", "theoretical_flow_l_min"]:
        a, b = merged[key].to_numpy(float), merged[f"{key}_map"].to_numpy(float)
        assert np.all(np.abs(a - b) <= 1e-6 * np.abs(b)), (key, a, b)
    assert (merged["revolutions"] == merged["revolutions_map"]).all()
    assert (merged["steps"] == merged["steps_map"]).all()
    # eta_v falls with the delivery pressure at each speed (leakage grows with it).
    for s in SPEEDS:
        eta = rows[rows["speed_rpm"] == s].sort_values("p_out_bar")["volumetric_efficiency"]
        assert np.all(np.diff(eta.to_numpy()) < 0)

    r = subprocess.run([str(gearpump), "simulate", "--speed", "1500", "--p-out", "200",
                        "--json"], check=True, capture_output=True, text=True)
    sim = json.loads(r.stdout)
    row = rows[(rows["speed_rpm"] == 1500.0) & (rows["p_out_bar"] == 200.0)].iloc[0]
    compared = 0
    for o in OUTPUTS:
        key = o.key
        if key.endswith(("_x_um", "_y_um")):
            expected = sim[key.replace("_x_um", "_um").replace("_y_um", "_um")][key.endswith("_y_um")]
        else:
            expected = sim[key]
        got = row[key]
        if key in ("rhs_evaluations", "jacobian_evaluations"):
            assert 0 <= expected - got <= 5, (key, got, expected)
        elif key == "rhs_per_step":
            assert abs(got - expected) <= 5 / row["steps"], (key, got, expected)
        elif expected is None:
            assert np.isnan(got), key
        elif isinstance(expected, bool):
            assert bool(got) == expected, key
        else:
            assert abs(got - expected) <= 1e-9 * abs(expected) + 1e-300, (key, got, expected)
        compared += 1
    assert compared == len(OUTPUTS)
    assert bool(row["converged"]) == sim["converged"]


def test_a_refused_point_is_a_status_row_and_the_sweep_goes_on(fmu, client, tmp_path):
    """A negative tip gap is refused by the FMU: its row has status `refused`, no values
    and the FMU's message naming the parameter and the allowed range; the other points
    run."""
    points = pd.DataFrame([
        {"speed_rpm": 1500.0, "p_out_bar": 200.0, "gap.tip": 20e-6},
        {"speed_rpm": 1500.0, "p_out_bar": 200.0, "gap.tip": -5e-6},
        {"speed_rpm": 1500.0, "p_out_bar": 200.0, "fluid.mu": 0.0},
    ])
    out = tmp_path / "refused.csv"
    rows = sweep(fmu, points, client=client, out=out)
    assert list(rows["status"]) == ["converged", "refused", "refused"], rows["message"]
    gap = rows.iloc[1]
    assert "gap.tip" in gap["message"] and "range [0.1, 500]" in gap["message"], gap["message"]
    assert "fluid.mu" in rows.iloc[2]["message"], rows.iloc[2]["message"]
    assert np.isnan(gap["volumetric_efficiency"]) and np.isnan(gap["mean_torque_n_m"])
    # The converged point's values: the same point (1500 rev/min, 200 bar, the reference
    # gaps) is compared output by output with `gearpump simulate` in the test above, and its
    # eta_v with the leakage and compression balance in tests/hydraulics_reference.rs.
    assert not np.isnan(rows.iloc[0]["volumetric_efficiency"])
    on_disk = pd.read_csv(out).sort_values("point")  # in the order the points finished
    assert list(on_disk["status"]) == ["converged", "refused", "refused"]
    assert on_disk["volumetric_efficiency"].isna().sum() == 2


def test_fluid_temperature_is_a_sweep_parameter(fmu, gearpump, client, tmp_path):
    """`fluid.T` [K] as a column of the points: 1500 rev/min and 200 bar at 20 and 80 deg C
    give the eta_v, mean flow and torque of `gearpump map --temperatures 20,80` (the model
    run by the Rust CLI at the pump file's temperature) to 1e-6 relative, and the warmer,
    thinner oil leaks more."""
    points = pd.DataFrame([{"speed_rpm": 1500.0, "p_out_bar": 200.0, "fluid.T": t + 273.15}
                           for t in (20.0, 80.0)])
    rows = sweep(fmu, points, client=client)
    assert (rows["status"] == "converged").all(), rows[["status", "message"]]
    subprocess.run([str(gearpump), "map", "--speeds", "1500", "--pressures", "200",
                    "--temperatures", "20,80", "--out", str(tmp_path)],
                   check=True, capture_output=True)
    ref = pd.read_csv(tmp_path / "map.csv")
    rows = rows.assign(temperature_c=(rows["fluid.T"] - 273.15).round(6))
    merged = rows.merge(ref.assign(temperature_c=ref["temperature_c"].round(6)),
                        on="temperature_c", suffixes=("", "_map"))
    assert len(merged) == 2
    for key in ["mean_delivery_flow_l_min", "volumetric_efficiency", "mean_torque_n_m"]:
        a, b = merged[key].to_numpy(float), merged[f"{key}_map"].to_numpy(float)
        assert np.all(np.abs(a - b) <= 1e-6 * np.abs(b)), (key, a, b)
    eta = merged.sort_values("temperature_c")["volumetric_efficiency"].to_numpy()
    assert eta[1] < eta[0]
