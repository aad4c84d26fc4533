"""Tolerance studies: the spec is checked against the FMU, the samples are reproducible
common random numbers, and the study's eta_v spread follows the gap spread."""

import numpy as np
import pandas as pd
import pytest

from gearpump_sweep import tolerance
from gearpump_sweep.cli import main
from gearpump_sweep.sweep import read_description

SPEC = """
[operating]
speed_rpm = 1500
p_out_bar = 200
"solver.table_step" = 0.017453292519943295

[parameters."gap.tip"]
distribution = "normal"
std = {tip_std}

[parameters."gap.lateral"]
distribution = "uniform"
low = {lat_low}
high = {lat_high}
"""
TIP, LATERAL = 20e-6, 10e-6  # the reference pump's gaps [m] (the FMU's start values)


def spec(path, scale):
    """Tip gap 20 um +- scale x 2 um (normal), lateral gap 10 um +- scale x 2 um (uniform).
    The surface tables are sampled every degree (the default is 0.25 deg): each sample has
    its own gaps, so its own tables, built 4 times faster (eta_v differs from the default
    resolution's by 1e-4, measured at 1500 rev/min, 200 bar)."""
    path.write_text(SPEC.format(tip_std=2e-6 * scale, lat_low=LATERAL - 2e-6 * scale,
                                lat_high=LATERAL + 2e-6 * scale))
    return path


def read(path):
    """A result file in the order of the points (it is written in the order they finish)."""
    return pd.read_csv(path).sort_values("point").reset_index(drop=True)


def test_samples_are_reproducible_common_random_numbers(fmu, tmp_path):
    """Same seed, same samples; the first k of N are the samples of k; a spec with a
    quarter of the spreads draws the mean plus a quarter of the same deviations; the
    normal mean defaults to the FMU's start value."""
    d = read_description(fmu)
    wide = tolerance.samples(*tolerance.read_spec(spec(tmp_path / "a.toml", 1.0), d), 200, 7)
    again = tolerance.samples(*tolerance.read_spec(spec(tmp_path / "b.toml", 1.0), d), 200, 7)
    pd.testing.assert_frame_equal(wide, again)
    head = tolerance.samples(*tolerance.read_spec(spec(tmp_path / "c.toml", 1.0), d), 5, 7)
    pd.testing.assert_frame_equal(head, wide.head(5))
    narrow = tolerance.samples(*tolerance.read_spec(spec(tmp_path / "d.toml", 0.25), d), 200, 7)
    for name, mid in (("gap.tip", TIP), ("gap.lateral", LATERAL)):
        np.testing.assert_allclose(narrow[name] - mid, 0.25 * (wide[name] - mid), rtol=1e-9,
                                   atol=1e-18)
    assert abs(wide["gap.tip"].mean() - TIP) < 4 * 2e-6 / np.sqrt(200)
    assert abs(wide["gap.tip"].std() - 2e-6) < 0.2 * 2e-6
    assert wide["gap.lateral"].between(LATERAL - 2e-6, LATERAL + 2e-6).all()
    other = tolerance.samples(*tolerance.read_spec(spec(tmp_path / "e.toml", 1.0), d), 200, 8)
    assert not np.allclose(other["gap.tip"], wide["gap.tip"])


@pytest.mark.parametrize("text, message", [
    ('[operating]\nspeed_rpm = 1500\np_out_bar = 200\n[parameters."gap.tipp"]\n'
     'distribution = "normal"\nstd = 1e-6\n', '`parameters."gap.tipp"` is not a Real parameter'),
    ('[operating]\nspeed_rpm = 1500\np_out_bar = 200\n[parameters."gap.tip"]\n'
     'distribution = "normal"\nstd = -1e-6\n', '`parameters."gap.tip".std` = -1e-06: must be > 0'),
    ('[operating]\nspeed_rpm = 1500\np_out_bar = 200\n[parameters."gap.tip"]\n'
     'distribution = "lognormal"\n', '`parameters."gap.tip".distribution` = \'lognormal\''),
    ('[operating]\nspeed_rpm = 1500\n[parameters."gap.tip"]\ndistribution = "normal"\n'
     'std = 1e-6\n', '`operating.p_out_bar` is required'),
])
def test_a_bad_spec_is_refused_with_the_file_and_key(fmu, tmp_path, text, message):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(tolerance.SpecError) as e:
        tolerance.read_spec(path, read_description(fmu))
    assert str(path) in str(e.value) and message in str(e.value), str(e.value)


def test_tolerance_command_is_reproducible_and_its_spread_follows_the_gap_spread(
        fmu, client, tmp_path, capsys):
    """`tolerance` with 4 samples, seed 7: every sample converges; rerun with --samples 2 and
    the same seed it gives the first two rows again, equal in every output; with a quarter
    of the gap spreads (the same quantiles) the std of eta_v is below half of the wide
    study's (leakage is smooth in the gaps: about a quarter); it prints the percentiles
    and writes the three histograms."""
    common = ["--fmu", str(fmu), "--seed", "7", "--scheduler", client.scheduler.address]
    wide = tmp_path / "wide.csv"
    assert main(["tolerance", "--spec", str(spec(tmp_path / "w.toml", 1.0)), "--samples", "4",
                 "--out", str(wide), *common]) == 0
    printed = capsys.readouterr().out
    assert "volumetric efficiency eta_v [-]" in printed and "P95" in printed, printed
    for key in ("volumetric_efficiency", "mean_torque_n_m", "max_chamber_pressure_bar"):
        png = tmp_path / f"wide_{key}.png"
        assert png.is_file() and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert str(png) in printed
    a = read(wide)
    assert (a["status"] == "converged").all(), a[["status", "message"]]

    again = tmp_path / "again.csv"
    assert main(["tolerance", "--spec", str(spec(tmp_path / "w2.toml", 1.0)), "--samples", "2",
                 "--out", str(again), *common]) == 0
    b = read(again)
    varying = {"wall_time_s", "init_wall_time_s", "worker"}
    columns = [c for c in a.columns if c not in varying]
    pd.testing.assert_frame_equal(b[columns], a[columns].head(2))

    narrow = tmp_path / "narrow.csv"
    assert main(["tolerance", "--spec", str(spec(tmp_path / "n.toml", 0.25)), "--samples", "4",
                 "--out", str(narrow), *common]) == 0
    c = read(narrow)
    assert (c["status"] == "converged").all(), c[["status", "message"]]
    s_wide, s_narrow = a["volumetric_efficiency"].std(), c["volumetric_efficiency"].std()
    assert s_wide > 0 and s_narrow < 0.5 * s_wide, (s_wide, s_narrow)
    # Linear response with common random numbers: the narrow study's gaps are the mean plus
    # a quarter of the wide study's deviations, so to first order in the deviations
    # eta_narrow - eta_0 = (eta_wide - eta_0) / 4, and 4 eta_narrow - eta_wide = 3 eta_0 is
    # the same for every sample; what is left is the curvature (the drain flow goes with
    # h^3). A model whose eta_v did not follow the gaps smoothly, or a sampler that did not
    # reuse the deviations, spreads it like eta_wide itself.
    residual = 4 * c["volumetric_efficiency"] - a["volumetric_efficiency"]
    print(f"std eta_wide {s_wide:.3e}, std eta_narrow {s_narrow:.3e}, "
          f"std (4 eta_narrow - eta_wide) {residual.std():.3e}")
    assert residual.std() < 0.3 * s_wide, (residual.std(), s_wide)
    # A wider tip gap leaks more: least squares over the eight samples on both gaps, the
    # tip gap's coefficient is negative.
    x = np.column_stack([np.ones(8), np.concatenate([a["gap.tip"], c["gap.tip"]]),
                         np.concatenate([a["gap.lateral"], c["gap.lateral"]])])
    y = np.concatenate([a["volumetric_efficiency"], c["volumetric_efficiency"]])
    coefficients = np.linalg.lstsq(x, y, rcond=None)[0]
    print(f"d eta_v / d h_tip {coefficients[1]:.3e} per m, d eta_v / d h_lateral "
          f"{coefficients[2]:.3e} per m")
    assert coefficients[1] < 0 and coefficients[2] < 0, coefficients
