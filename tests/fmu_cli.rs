//! `gearpump fmu`: packaging from the command line, and its errors.

use gearpump::fmu::default_library;
use std::process::Command;

fn gearpump() -> Command {
    Command::new(env!("CARGO_BIN_EXE_gearpump"))
}

#[test]
fn fmu_command_writes_the_archive_with_its_three_parts() {
    let lib = default_library().unwrap();
    let tmp = tempfile::Builder::new()
        .prefix("gearpump-fmu-cli-")
        .tempdir()
        .unwrap();
    let out = tmp.path().to_path_buf();
    let o = gearpump()
        .args(["fmu", "--json", "--out"])
        .arg(&out)
        .arg("--library")
        .arg(&lib)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let fmu = std::path::PathBuf::from(v["fmu"].as_str().unwrap());
    assert_eq!(fmu, out.join("GearPump.fmu"));
    let mut zip = zip::ZipArchive::new(std::fs::File::open(&fmu).unwrap()).unwrap();
    let names: Vec<String> = zip.file_names().map(String::from).collect();
    for n in [
        "modelDescription.xml",
        "binaries/linux64/GearPump.so",
        "resources/pump.toml",
    ] {
        assert!(names.iter().any(|x| x == n), "{n} missing from {names:?}");
    }
    let mut so = Vec::new();
    std::io::Read::read_to_end(
        &mut zip.by_name("binaries/linux64/GearPump.so").unwrap(),
        &mut so,
    )
    .unwrap();
    assert_eq!(so, std::fs::read(&lib).unwrap());
}

#[test]
fn fmu_command_errors_name_the_problem() {
    let o = gearpump()
        .args(["fmu", "--pump", "/nonexistent/pump.toml"])
        .output()
        .unwrap();
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.starts_with("error: ") && err.contains("/nonexistent/pump.toml"),
        "{err}"
    );
    let o = gearpump()
        .args(["fmu", "--library", "/nonexistent/lib.so", "--out"])
        .arg(tempfile::tempdir().unwrap().path())
        .output()
        .unwrap();
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("/nonexistent/lib.so") && err.contains("cargo build --release"),
        "{err}"
    );
}

fn json_of(args: &[&str]) -> serde_json::Value {
    let o = gearpump().args(args).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).unwrap()
}

/// `fmu --run` prints the summary of `simulate`, filled from the FMU's outputs read through
/// FMI: every key of `simulate --json` is there, and at 1500 rev/min, 200 bar the
/// per-revolution means agree with the model run directly to its periodic steady state to
/// 1e-4 (measured 4e-5 on the bearing loads: integration error at rtol 1e-6, simulate and
/// the FMU are 2.2e-5 above and below the rtol 1e-8 value 5382.44 N; the same revolution
/// index gives the same difference). The extremes of the revolution (flow non-uniformity,
/// peak chamber pressure) depend on how the solver's steps fall on the mesh spikes, which
/// the communication points every 1e-4 s change: within 10 % and 1 % (measured 0.44 %,
/// 4.2e-3); the suction pressure loss, from the orifice flows at the chamber pressures,
/// within 2e-3 (measured 5.2e-4). The human summary has the same lines.
#[test]
fn fmu_run_prints_the_summary_of_simulate_from_the_fmu_outputs() {
    let lib = default_library().unwrap();
    let tmp = tempfile::Builder::new()
        .prefix("gearpump-fmu-run-")
        .tempdir()
        .unwrap();
    let out = tmp.path().to_path_buf();
    let (out_s, lib_s) = (out.to_str().unwrap(), lib.to_str().unwrap());
    let run_args = ["fmu", "--run", "--out", out_s, "--library", lib_s];
    let sim_args = ["simulate", "--speed", "1500", "--p-out", "200"];
    let run = json_of(&[&run_args[..], &["--json"]].concat());
    let sim = json_of(&[&sim_args[..], &["--json"]].concat());
    let run_only = [
        "revolutions",
        "converged",
        "steps",
        "steps_per_revolution",
        "rhs_evaluations",
        "rhs_per_step",
        "jacobian_evaluations",
        "error_test_failures",
        "wall_time_s",
        "mass_balance_error",
    ];
    for (key, expected) in sim.as_object().unwrap() {
        let got = &run[key];
        assert!(!got.is_null() || expected.is_null(), "`{key}` missing");
        if run_only.contains(&key.as_str()) {
            continue;
        }
        let tolerance = match key.as_str() {
            "flow_nonuniformity" => 0.1,
            "max_chamber_pressure_bar" => 1e-2,
            // A mean of the orifice flows at the sampled chamber pressures, which carry the
            // integration error (rtol x beta, about 1.5 kPa against a 75 kPa loss) where
            // the steps fall: measured 5.2e-4.
            "mean_suction_pressure_loss_bar" => 2e-3,
            _ => 1e-4,
        };
        match (expected.as_f64(), got.as_f64()) {
            // The released-gas span counts whole 0.25 deg sample windows: one window apart
            // where a chamber's gas dissolves within the step's error of the other run.
            (Some(e), Some(g)) if key == "released_gas_span_deg" => {
                assert!(
                    (g - e).abs() <= 0.25 + 1e-9,
                    "`{key}`: fmu --run {g}, simulate {e}"
                )
            }
            (Some(e), Some(g)) => assert!(
                (g - e).abs() <= tolerance * e.abs().max(1e-3),
                "`{key}`: fmu --run {g}, simulate {e}"
            ),
            _ => assert_eq!(got, expected, "`{key}`"),
        }
    }
    assert!(run["revolutions"].as_u64().unwrap() >= 4);
    assert!(run["steps"].as_u64().unwrap() > 0 && run["rhs_evaluations"].as_u64().unwrap() > 0);
    assert!(run["mass_balance_error"].as_f64().unwrap().abs() < 1e-9);
    assert!(run["real_time_factor"].as_f64().unwrap() > 0.0);

    let text = |args: &[&str]| {
        let o = gearpump().args(args).output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8(o.stdout).unwrap()
    };
    let run_text = text(&run_args);
    for line in text(&sim_args).lines() {
        // The label: the words before the first number.
        let label: String = line
            .split_whitespace()
            .take_while(|w| !w.starts_with(|c: char| c.is_ascii_digit() || c == '-'))
            .collect::<Vec<_>>()
            .join(" ");
        assert!(
            run_text.lines().any(|l| l
                .split_whitespace()
                .collect::<Vec<_>>()
                .join(" ")
                .starts_with(&label)),
            "simulate's line `{line}` (label `{label}`) is missing from fmu --run:\n{run_text}"
        );
    }
}
