//! `gearpump simulate`: the mechanical JSON keys, the plots, `--micromotion`, and the
//! refusal of a load the bearings cannot carry.
use std::f64::consts::TAU;
use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_gearpump"))
}

fn simulate(extra: &[&str]) -> std::process::Output {
    bin()
        .args([
            "simulate",
            "--speed",
            "1500",
            "--p-out",
            "100",
            "--revs",
            "3",
            "--steady-tolerance",
            "1e-3",
            "--json",
        ])
        .args(extra)
        .output()
        .unwrap()
}

#[test]
fn simulate_json_reports_loads_bearings_and_efficiencies_and_plots() {
    let tmp = tempfile::Builder::new()
        .prefix("gearpump_mech_")
        .tempdir()
        .unwrap();
    let dir = tmp.path().to_path_buf();
    let out = simulate(&["--plot", dir.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for key in [
        "mean_torque_n_m",
        "hydromechanical_efficiency",
        "total_efficiency",
        "drive_bearing_load_n",
        "drive_bearing_load_angle_deg",
        "drive_eccentricity_ratio",
        "drive_min_film_thickness_um",
        "drive_axial_force_n",
        "driven_bearing_load_n",
        "driven_bearing_load_angle_deg",
        "driven_eccentricity_ratio",
        "driven_min_film_thickness_um",
        "driven_axial_force_n",
        "micromotion_iterations",
    ] {
        assert!(json.get(key).is_some_and(|v| !v.is_null()), "missing {key}");
    }
    let f = |k: &str| json[k].as_f64().unwrap();
    // The printed efficiencies are the powers of the printed figures, in the user's units:
    // eta_hm = dp D / (2 pi T), eta = dp Q / (2 pi n T) (bar, cm3/rev, l/min, rev/min; a
    // unit slip in the summary breaks these), and the torque includes friction.
    let dp = (f("p_out_bar") - f("p_in_bar")) * 1e5;
    let (torque, n) = (f("mean_torque_n_m"), f("speed_rpm") / 60.0);
    let eta_hm = dp * f("displacement_cm3") * 1e-6 / (TAU * torque);
    let eta = dp * f("mean_delivery_flow_l_min") / 60e3 / (TAU * n * torque);
    assert!(
        (f("hydromechanical_efficiency") / eta_hm - 1.0).abs() < 1e-6,
        "{eta_hm}"
    );
    assert!((f("total_efficiency") / eta - 1.0).abs() < 1e-3, "{eta}");
    assert!(f("mean_torque_n_m") > f("mean_pressure_torque_n_m"));
    assert!(f("drive_min_film_thickness_um") > 0.0 && f("drive_min_film_thickness_um") < 25.0);
    assert_eq!(json["micromotion"], "fixed_centres");
    assert_eq!(json["micromotion_iterations"], 0);
    for png in ["torque.png", "bearing_load.png"] {
        let len = std::fs::metadata(dir.join(png)).unwrap().len();
        assert!(len > 10_000, "{png}: {len} bytes");
    }
}

#[test]
fn simulate_micromotion_converges_and_moves_the_centres() {
    let out = simulate(&["--micromotion"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(json["micromotion"], "converged");
    assert_eq!(json["micromotion_converged"], true);
    let iterations = json["micromotion_iterations"].as_u64().unwrap();
    assert!((1..10).contains(&iterations), "{iterations}");
    let e = json["drive_eccentricity_ratio"].as_f64().unwrap();
    let offset = &json["drive_centre_offset_um"];
    let r = offset[0]
        .as_f64()
        .unwrap()
        .hypot(offset[1].as_f64().unwrap());
    // The centre sits where the bearing puts the journal: e c with c = 25 um.
    assert!((r - 25.0 * e).abs() < 0.2, "offset {r} um, e {e}");
}

#[test]
fn a_load_no_film_can_carry_is_refused_with_the_numbers() {
    // At 50 rev/min the 200 bar load needs an eccentricity ratio above 0.995.
    let out = bin()
        .args([
            "simulate",
            "--speed",
            "50",
            "--p-out",
            "200",
            "--revs",
            "2",
            "--micromotion",
        ])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.starts_with("error: journal bearings of gear"), "{err}");
    assert!(
        err.contains("0.995") && err.contains("largest load carried"),
        "{err}"
    );
    // With fixed centres the point is still simulated and the JSON says why there is no film.
    let out = bin()
        .args([
            "simulate", "--speed", "50", "--p-out", "200", "--revs", "2", "--json",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(json["drive_eccentricity_ratio"].is_null());
    assert!(json["bearing_error"]
        .as_str()
        .unwrap()
        .contains("cannot be carried"));
}
