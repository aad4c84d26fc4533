//! Issue 15: the CLI defects found by misuse, each reproduced through the `gearpump`
//! binary. Runs that once hung are killed after a bounded time (the test then fails).

mod common;

use gearpump::config::REFERENCE_PUMP_TOML;
use std::io::Read;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn gearpump() -> Command {
    Command::new(env!("CARGO_BIN_EXE_gearpump"))
}

/// Run to completion, or kill it after `seconds` and fail.
fn run_within(mut cmd: Command, seconds: u64) -> Output {
    let mut child = cmd
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    // Drain stdout in a thread so that a full pipe cannot block the child.
    let mut out = child.stdout.take().unwrap();
    let reader = std::thread::spawn(move || {
        let mut v = Vec::new();
        let _ = out.read_to_end(&mut v);
        v
    });
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            let mut stderr = Vec::new();
            child
                .stderr
                .take()
                .unwrap()
                .read_to_end(&mut stderr)
                .unwrap();
            return Output {
                status,
                stdout: reader.join().unwrap(),
                stderr,
            };
        }
        if start.elapsed() > Duration::from_secs(seconds) {
            child.kill().unwrap();
            panic!("{cmd:?} did not finish within {seconds} s (hang)");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
}

/// The reference pump file with `from` replaced by `to`, removed when dropped.
fn pump_file(tag: &str, from: &str, to: &str) -> tempfile::NamedTempFile {
    assert!(REFERENCE_PUMP_TOML.contains(from), "{from}");
    let file = tempfile::Builder::new()
        .prefix(&format!("gearpump-cli-{tag}-"))
        .suffix(".toml")
        .tempfile()
        .unwrap();
    std::fs::write(file.path(), REFERENCE_PUMP_TOML.replace(from, to)).unwrap();
    file
}

/// Defect 1: a tiny bulk-modulus coefficient passed `check` and `simulate` spun forever.
#[test]
fn a_tiny_bulk_modulus_coefficient_simulates() {
    let file = pump_file(
        "tiny-k",
        "bulk_modulus_pressure_coefficient = 9.0",
        "bulk_modulus_pressure_coefficient = 1e-12",
    );
    let mut cmd = gearpump();
    cmd.args([
        "simulate", "--speed", "1500", "--p-out", "100", "--revs", "2", "--json", "--dphi", "1",
    ])
    .arg("--pump")
    .arg(file.path());
    let out = run_within(cmd, 90);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let q = v["mean_delivery_flow_l_min"].as_f64().unwrap();
    let ideal = v["theoretical_flow_l_min"].as_f64().unwrap();
    assert!(q > 0.8 * ideal && q < ideal, "{q} vs {ideal}");
}

/// First use: below the inlet pressure the machine is not pumping: no efficiency (null),
/// and the values given come back as given (1000, not 999.9999999999999); the micromotion
/// result is null when it was not run.
#[test]
fn no_efficiency_when_not_pumping_and_values_round_trip() {
    let mut cmd = gearpump();
    cmd.args([
        "simulate", "--speed", "1000", "--p-in", "5", "--p-out", "2", "--revs", "2", "--json",
        "--dphi", "1",
    ]);
    let out = run_within(cmd, 90);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["speed_rpm"].as_f64(), Some(1000.0));
    assert_eq!(v["p_in_bar"].as_f64(), Some(5.0));
    assert!(v["hydromechanical_efficiency"].is_null(), "{v}");
    assert!(v["total_efficiency"].is_null(), "{v}");
    assert!(v["micromotion_converged"].is_null(), "{v}");
}

/// At 1 rev/min and 150 bar the leakage exceeds the displacement (the mean delivery is
/// negative): before, `simulate` printed a volumetric efficiency of -2.2 to -10.2 and a
/// total efficiency of -10.1; now every efficiency is null and the summary says "not
/// delivering".
#[test]
fn no_efficiency_when_the_leakage_exceeds_the_displacement() {
    let args = [
        "simulate", "--speed", "1", "--p-out", "150", "--revs", "2", "--dphi", "1",
    ];
    let mut cmd = gearpump();
    cmd.args(args).arg("--json");
    let out = run_within(cmd, 120);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(v["mean_delivery_flow_l_min"].as_f64().unwrap() < 0.0, "{v}");
    for key in [
        "volumetric_efficiency",
        "hydromechanical_efficiency",
        "total_efficiency",
    ] {
        assert!(v[key].is_null(), "{key}: {v}");
    }
    let mut cmd = gearpump();
    cmd.args(args);
    let out = run_within(cmd, 120);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("not delivering"), "{text}");
    assert!(!text.contains("efficiency      -"), "{text}");
}

/// A 200 kB text where a number belongs is not echoed whole (before: the whole text was in
/// the message), and 1e-300 where a whole number belongs is printed as 1e-300, not as its
/// 300 digits.
#[test]
fn messages_cut_echoed_text_and_print_numbers_in_exponent_form() {
    use gearpump::PumpDefinition;
    let reference = PumpDefinition::reference().to_toml_string();
    assert!(reference.contains("teeth = "));
    let long = "x".repeat(200_000);
    let text = reference.replacen("teeth = ", &format!("teeth = \"{long}\"\n#"), 1);
    let e = PumpDefinition::from_toml_str(&text)
        .unwrap_err()
        .to_string();
    assert!(e.len() < 600, "{} characters: {}", e.len(), &e[..600]);
    assert!(
        e.contains("200000 characters") && e.contains("teeth"),
        "{e}"
    );
    let text = reference.replacen("teeth = ", "teeth = 1e-300\n#", 1);
    let e = PumpDefinition::from_toml_str(&text)
        .unwrap_err()
        .to_string();
    assert!(e.contains("1e-300") && !e.contains("00000000"), "{e}");

    // `check`'s printed copy of a file that passes: 1e-300 in exponent form (before: its
    // 300 digits), a 200 kB name cut.
    let text = reference
        .replacen("backlash_mm = 0.0", "backlash_mm = 1e-300", 1)
        .replacen("name = \"", &format!("name = \"{long}"), 1);
    assert!(text.contains("1e-300"));
    let file = tempfile::NamedTempFile::new().unwrap();
    std::fs::write(file.path(), &text).unwrap();
    let out = gearpump()
        .args(["check", "--pump"])
        .arg(file.path())
        .output()
        .unwrap();
    let copy = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        copy.contains("backlash_mm = 1e-300") && !copy.contains("00000000"),
        "{copy}"
    );
    assert!(
        copy.contains("characters)") && copy.len() < 10_000,
        "{} bytes",
        copy.len()
    );
}

/// Defect 10: a closed pipe and a full disk are one-line errors, not panics (exit 101).
#[test]
fn a_closed_pipe_and_a_full_disk_are_one_line_errors() {
    let full = std::fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .unwrap();
    let out = gearpump().arg("check").stdout(full).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(74), "{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(err.contains("cannot write to standard output") && !err.contains("panicked"));

    // The reader goes away before the child starts (dropping it after the spawn let the
    // child write into the pipe buffer first and exit 0 now and then).
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    let out = gearpump()
        .arg("check")
        .stdout(writer)
        .stderr(Stdio::piped())
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(74), "{err}");
    assert!(
        err.contains("Broken pipe") && !err.contains("panicked"),
        "{err}"
    );
}

/// Defects 8 and 9: values that `simulate` cannot run are refused by `check` with the key,
/// the value in exponent form and the range; a wrong type names the key; a negative speed
/// reaches the range check instead of being taken for a flag.
#[test]
fn check_refuses_what_simulate_cannot_run_and_says_why() {
    for (from, to, key) in [
        (
            "face_width_mm = 17.47",
            "face_width_mm = 1e-300",
            "gears.face_width_mm",
        ),
        (
            "helix_angle_deg = 12.0",
            "helix_angle_deg = 1e-300",
            "gears.helix_angle_deg",
        ),
        (
            "lateral_gap_um = 10.0",
            "lateral_gap_um = 1e-300",
            "housing.lateral_gap_um",
        ),
        (
            "viscosity_pa_s = 0.03763",
            "viscosity_pa_s = 1e-300",
            "fluid.viscosity_pa_s",
        ),
        ("depth_mm = 1.0", "depth_mm = 1e-300", "grooves[0].depth_mm"),
        ("teeth = 12", "teeth = \"abc\"", "gears.teeth"),
    ] {
        let file = pump_file("check", from, to);
        let out = gearpump()
            .arg("check")
            .arg("--pump")
            .arg(file.path())
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{to} passed check");
        assert!(err.contains(key), "{to}: {err}");
        assert!(
            !err.contains("u32") && !err.contains("000000000"),
            "{to}: {err}"
        );
    }
    let out = gearpump()
        .args(["simulate", "--speed", "-1000", "--p-out", "100"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("`--speed` = -1000 is out of range"), "{err}");
}

/// Defect 7: the advertised speed range [1, 19098] rev/min runs at its ends and at points
/// of 1-20 rev/min where the default tolerance failed ("Too many nonlinear solver
/// failures": (1, 200), (2, 100), (10, 20) bar, measured on 6ad417e), and a speed above the
/// model's 2000 rad/s is refused by the CLI with the range (it was advertised to 20000 and
/// then refused by the model).
#[test]
fn the_whole_speed_range_simulates() {
    let points = [(1.0, 200.0), (2.0, 100.0), (10.0, 20.0), (19098.0, 240.0)];
    // Conductance of one tooth, tip land and both side gaps, by the plane-gap formula.
    let pump = gearpump::PumpDefinition::reference();
    let inv = common::Involute::of(&pump);
    let (h_t, mu) = (pump.housing.tip_gap_um * 1e-6, pump.fluid.viscosity_pa_s);
    let b = pump.gears.face_width_mm * 1e-3;
    let chain =
        b * h_t.powi(3) / (12.0 * mu * inv.thickness(inv.r_a)) + common::Gaps::of(&pump).side;
    let runs: Vec<_> = points
        .iter()
        .map(|&(speed, p_out)| {
            std::thread::spawn(move || {
                let mut cmd = gearpump();
                cmd.args(["simulate", "--revs", "2", "--json", "--speed"])
                    .arg(speed.to_string())
                    .arg("--p-out")
                    .arg(p_out.to_string());
                (speed, p_out, run_within(cmd, 120))
            })
        })
        .collect();
    for run in runs {
        let (speed, p_out, out) = run.join().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(
            out.status.success(),
            "{speed} rev/min, {p_out} bar: {stderr}"
        );
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(v["revolutions"], 2, "{speed}, {p_out}");
        let q = v["mean_delivery_flow_l_min"].as_f64().unwrap();
        let q_th = v["theoretical_flow_l_min"].as_f64().unwrap();
        assert!(q.is_finite() && q < q_th, "{speed}, {p_out}: {q} of {q_th}");
        if speed < 50.0 {
            // Creeping: the sealed chambers' pressures settle to a linear drop across the
            // chain of tip lands between the ports (the chambers' compression needs no flow
            // at this speed), so each gear leaks (G_tip + G_side) dp / N back, N the lands
            // in the chain: at least the plane-gap flow with N = 9, as many lands as can
            // touch the 225 deg sealed arc (the tip land is the involute's thickness at
            // the tip; tests/common). It exceeds what is displaced at 1 rev/min.
            let p_in = v["p_in_bar"].as_f64().unwrap();
            let bound = q_th - 2.0 * chain * (p_out - p_in) * 1e5 / 9.0 * 6e4;
            eprintln!("{speed} rev/min, {p_out} bar: {q} l/min, at most {bound} (D n {q_th})");
            assert!(q < bound, "{speed}, {p_out}: {q} l/min above {bound}");
        }
        let rtol = v["rtol"].as_f64().unwrap();
        assert_eq!(rtol, if speed < 50.0 { 1e-8 } else { 1e-6 }, "{speed}");
    }
    let out = run_within(
        {
            let mut cmd = gearpump();
            cmd.args(["simulate", "--speed", "20000", "--p-out", "200"]);
            cmd
        },
        30,
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(
        stderr.contains("`--speed` = 20000") && stderr.contains("[1, 19098] rev/min"),
        "{stderr}"
    );
}
