"""GearPump.fmu seen by third-party tools: fmpy (validation, co-simulation), the FMU
Manipulation Toolbox (fmutool -check) and OSP libcosim (libcosimpy)."""

import json
import pathlib
import subprocess
import sys

import numpy as np
import pytest

from conftest import P_IN, P_OUT, SPEED_RPM, STEP, STOP_TIME, start_values

HERE = pathlib.Path(__file__).resolve().parent
Z = 12  # teeth of the reference pump


def test_fmpy_validation_reports_no_problem(fmu):
    from fmpy.validation import validate_fmu

    problems = validate_fmu(str(fmu))
    assert problems == [], problems


def test_fmutool_check_passes(fmu):
    fmutool = pathlib.Path(sys.executable).parent / "fmutool"
    r = subprocess.run([str(fmutool), "-input", str(fmu), "-check"], capture_output=True, text=True)
    out = r.stdout + r.stderr
    assert r.returncode == 0, out
    assert "ERROR" not in out, out


def run_mean_flow(result):
    return float(np.mean(result["outlet.Q"]))


def run_mean_step_average(result):
    return float(np.mean(result["outlet.Q_avg"]))


# outlet.Q is the delivery flow at the communication points (averaged over the last table
# step of rotation, from the delivered-volume quadrature), outlet.Q_avg the exact average
# over each communication step (delivered volume / step).


def test_mean_flow_agrees_with_gearpump_simulate(fmpy_run, gearpump):
    """Mean delivery flow of the 0.2 s fmpy run within 0.5 % of `gearpump simulate --json`
    (the model run directly to its periodic steady state)."""
    help_text = subprocess.run([str(gearpump), "--help"], capture_output=True, text=True).stdout
    if " simulate " not in help_text:
        pytest.skip("`gearpump simulate` is not a subcommand of this build")
    r = subprocess.run(
        [str(gearpump), "simulate", "--speed", str(SPEED_RPM), "--p-out", str(P_OUT / 1e5),
         "--p-in", str(P_IN / 1e5), "--json"],
        capture_output=True, text=True, check=True,
    )
    reference = json.loads(r.stdout)["mean_delivery_flow_l_min"] / 6e4
    q = run_mean_flow(fmpy_run)
    assert abs(q - reference) <= 5e-3 * reference, (q * 6e4, reference * 6e4)
    q_avg = run_mean_step_average(fmpy_run)
    assert abs(q_avg - reference) <= 5e-3 * reference, (q_avg * 6e4, reference * 6e4)


def test_mean_flows_agree_with_the_revolution_mean(fmpy_run):
    """Over the run, the mean of outlet.Q_avg is within 0.5 % of the FMU's exact mean of the
    last revolution (Q_mean, from the delivered-volume quadrature; the start-up transient
    of the first revolution is in the run mean: measured 0.03 %); over the last three
    revolutions, within 1e-4 (measured 2e-7). The sampled outlet.Q within 0.5 % too."""
    t = fmpy_run["time"]
    period = 60.0 / SPEED_RPM
    last = t > t[-1] - 3 * period + STEP / 2
    q_mean = fmpy_run["Q_mean"][-1]
    assert q_mean > 0
    q_avg = run_mean_step_average(fmpy_run)
    assert abs(q_avg - q_mean) <= 5e-3 * q_mean, (q_avg * 6e4, q_mean * 6e4)
    q_avg_last = float(np.mean(fmpy_run["outlet.Q_avg"][last]))
    assert abs(q_avg_last - q_mean) <= 1e-4 * q_mean, (q_avg_last * 6e4, q_mean * 6e4)
    q = run_mean_flow(fmpy_run)
    assert abs(q - q_mean) <= 5e-3 * q_mean, (q * 6e4, q_mean * 6e4)


def flow_spectrum(result):
    """Single-sided amplitude spectrum [m3/s] of outlet.Q over the last four revolutions
    (48 ripple periods; Hann window, amplitude-corrected), with its frequencies."""
    q = result["outlet.Q"]
    n = int(round(4 * (60.0 / SPEED_RPM) / STEP))
    tail = q[-n:] - np.mean(q[-n:])
    window = np.hanning(n)
    amplitude = 2.0 * np.abs(np.fft.rfft(tail * window)) / window.sum()
    return np.fft.rfftfreq(n, d=STEP), amplitude


def test_flow_ripple_fundamental_is_the_tooth_frequency(fmpy_run):
    """FFT of outlet.Q after the first revolution: the strongest line is a harmonic of the
    tooth-passing frequency z n / 60. For the reference pump (identical gears, zero
    backlash: dual-flank contact) the model is symmetric under G <-> N with half a pitch of
    rotation, so the odd harmonics of z n / 60 cancel and the strongest line is 2 z n / 60
    (measured through fmpy on the 14.5 cm3/rev pump: 0.001 L/min at z, 0.84 L/min at 2 z)."""
    t = fmpy_run["time"]
    q = fmpy_run["outlet.Q"]
    period = 60.0 / SPEED_RPM
    n = int(round(4 * period / STEP))  # the last four revolutions: 48 ripple periods
    tail = q[-n:] - np.mean(q[-n:])
    spectrum = np.abs(np.fft.rfft(tail * np.hanning(n)))
    freqs = np.fft.rfftfreq(n, d=STEP)
    f_peak = freqs[1 + np.argmax(spectrum[1:])]
    f_tooth = Z * SPEED_RPM / 60.0
    assert abs(f_peak - 2 * f_tooth) <= freqs[1], (f_peak, 2 * f_tooth)


def test_libcosim_steps_the_fmu_to_the_same_mean_flow(fmu, fmpy_run):
    """OSP libcosim (libcosimpy) in a subprocess steps the FMU at the same communication
    points: the same mean outlet.Q as fmpy to 0.5 % (the same samples: measured equal), and
    the same last-revolution mean Q_mean."""
    omega = start_values()["shaft.w"]
    r = subprocess.run(
        [sys.executable, str(HERE / "cosim_run.py"), str(fmu), str(STOP_TIME), str(STEP),
         str(omega), str(P_OUT), str(P_IN)],
        capture_output=True, text=True, timeout=600,
    )
    assert r.returncode == 0, r.stdout + r.stderr
    lines = [l for l in r.stdout.splitlines() if l.startswith("RESULT ")]
    assert len(lines) == 1, r.stdout + r.stderr
    out = json.loads(lines[0][len("RESULT "):])
    assert out["steps"] == int(round(STOP_TIME / STEP))
    q = run_mean_flow(fmpy_run)
    assert abs(out["mean_outlet_Q"] - q) <= 5e-3 * q, (out["mean_outlet_Q"] * 6e4, q * 6e4)
    q_mean = fmpy_run["Q_mean"][-1]
    assert abs(out["Q_mean"] - q_mean) <= 5e-3 * q_mean, (out["Q_mean"] * 6e4, q_mean * 6e4)


def test_flow_ripple_of_a_pump_with_backlash_peaks_at_the_tooth_frequency(fmpy_backlash_run, fmpy_run):
    """With 0.1 mm backlash (single-flank contact, `pumpFile`) the G <-> N symmetry that
    cancels the odd harmonics is broken: the strongest line of the outlet.Q spectrum is at
    z n / 60 = 300 Hz, above 1.5 times the line at 2 z n and 100 times the noise floor
    (the median of the spectrum). Measured: 6.00 L/min at z n, 2.47 L/min at 2 z n, floor
    0.0024 L/min; the reference pump: 0.0034 L/min at z n, 0.85 L/min at 2 z n."""
    f_tooth = Z * SPEED_RPM / 60.0
    freqs, a = flow_spectrum(fmpy_backlash_run)
    i1 = int(round(f_tooth / freqs[1]))
    assert abs(freqs[i1] - f_tooth) < 1e-9 * f_tooth
    f_peak = freqs[1 + np.argmax(a[1:])]
    assert abs(f_peak - f_tooth) <= freqs[1], (f_peak, f_tooth)
    assert a[i1] > 1.5 * a[2 * i1], (a[i1] * 6e4, a[2 * i1] * 6e4)
    floor = float(np.median(a[1:]))
    assert a[i1] > 100 * floor, (a[i1] * 6e4, floor * 6e4)
    # The same FMU with the packaged (dual-flank) pump: its z n line is below 1 % of 2 z n.
    _, a_ref = flow_spectrum(fmpy_run)
    assert a_ref[i1] < 0.01 * a_ref[2 * i1], (a_ref[i1] * 6e4, a_ref[2 * i1] * 6e4)
    # And the backlash pump delivers less (the backlash opens the mesh): a different pump
    # really was loaded.
    assert fmpy_backlash_run["Q_mean"][-1] < 0.95 * fmpy_run["Q_mean"][-1]


def test_mechanics_outputs_through_fmpy(fmpy_run, gearpump):
    """fmpy records the Real, Integer and Boolean mechanics outputs; at the end of the run
    the last revolution's mean torque, eccentricity of G and minimum film of N agree with
    `gearpump simulate --json` (the model at its periodic steady state) to 1e-4 (measured
    about 1e-7); the instantaneous force on G has the sign of the mean bearing load
    direction of simulate (about -143 deg: F_x < 0, F_y < 0)."""
    r = subprocess.run(
        [str(gearpump), "simulate", "--speed", str(SPEED_RPM), "--p-out", str(P_OUT / 1e5),
         "--p-in", str(P_IN / 1e5), "--json"],
        capture_output=True, text=True, check=True,
    )
    sim = json.loads(r.stdout)
    assert abs(fmpy_run["tau_mean"][-1] - sim["mean_torque_n_m"]) <= 1e-4 * sim["mean_torque_n_m"]
    e = sim["drive_eccentricity_ratio"]
    assert abs(fmpy_run["G.bearing.eccentricity"][-1] - e) <= 1e-4 * e
    h = sim["driven_min_film_thickness_um"] * 1e-6
    assert abs(fmpy_run["N.bearing.h_min"][-1] - h) <= 1e-4 * h
    assert bool(fmpy_run["G.bearing.carried"][-1])
    assert int(fmpy_run["revolutions"][-1]) >= 4
    steps = np.asarray(fmpy_run["solver.steps"])
    assert steps[-1] > 0 and np.all(np.diff(steps) >= 0)
    assert np.all(fmpy_run["G.F_x"] < 0) and np.all(fmpy_run["G.F_y"] < 0)
    assert np.all(fmpy_run["contact.F"] > 0)


def test_an_optimized_pump_file_packages_into_a_valid_fmu(gearpump, tmp_path):
    """`gearpump optimize` writes a pump file that `check` accepts and that packages into an
    FMU which fmpy validates and runs to the volumetric efficiency `simulate` gives for the
    same file (the geometric stage: seconds, the pump file is the same kind as the
    simulation stage's)."""
    from fmpy import simulate_fmu
    from fmpy.validation import validate_fmu

    opt = tmp_path / "opt"
    subprocess.run([str(gearpump), "optimize", "--stage", "geometric", "--out", str(opt)],
                   check=True, capture_output=True)
    pump = opt / "optimized_pump.toml"
    subprocess.run([str(gearpump), "check", "--pump", str(pump)], check=True,
                   capture_output=True)
    out = tmp_path / "fmu"
    subprocess.run([str(gearpump), "fmu", "--pump", str(pump), "--out", str(out)], check=True,
                   capture_output=True)
    fmu = out / "GearPump.fmu"
    assert validate_fmu(str(fmu)) == []
    import zipfile

    with zipfile.ZipFile(fmu) as z:
        assert z.read("resources/pump.toml").decode() == pump.read_text()
    result = simulate_fmu(str(fmu), fmi_type="CoSimulation", start_values=start_values(),
                          stop_time=0.12, output_interval=1e-3, output=["eta_v"])
    sim = subprocess.run([str(gearpump), "simulate", "--pump", str(pump), "--speed",
                          str(SPEED_RPM), "--p-out", str(P_OUT / 1e5), "--json"],
                         check=True, capture_output=True, text=True)
    eta_sim = json.loads(sim.stdout)["volumetric_efficiency"]
    eta_fmu = float(result["eta_v"][-1])
    assert abs(eta_fmu / eta_sim - 1.0) < 1e-3, (eta_fmu, eta_sim)
