//! `gearpump tables`: the files it writes and its errors.
use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_gearpump"))
}

#[test]
fn tables_writes_summary_and_csvs() {
    let tmp = tempfile::Builder::new()
        .prefix("gearpump_tables_")
        .tempdir()
        .unwrap();
    let dir = tmp.path().to_path_buf();
    let out = bin()
        .args(["tables", "--dphi", "1", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(dir.join("summary.json")).unwrap();
    let json: serde_json::Value = serde_json::from_str(&text).unwrap();
    for key in [
        "displacement_cm3",
        "displacement_single_flank_formula_cm3",
        "center_distance_mm",
        "tip_radius_mm",
        "root_radius_mm",
        "transverse_contact_ratio",
        "overlap_ratio",
        "chamber_volume_max_mm3",
        "chamber_volume_min_mm3",
        "kinematic_flow_nonuniformity",
        "displacement_single_flank_cm3",
        "kinematic_flow_nonuniformity_single_flank",
    ] {
        assert!(
            json[key].as_f64().is_some_and(f64::is_finite),
            "{key} missing in {text}"
        );
    }
    let d = json["displacement_cm3"].as_f64().unwrap();
    let f = json["displacement_single_flank_formula_cm3"]
        .as_f64()
        .unwrap();
    assert!(d > f && d < 1.08 * f, "{d} vs {f}");
    // The pockets between driving contacts reproduce the single-flank formula (docs/design.md, geometry oracles).
    let dsf = json["displacement_single_flank_cm3"].as_f64().unwrap();
    assert!((dsf / f - 1.0).abs() < 0.015, "{dsf} vs {f}");
    let q = std::fs::read_to_string(dir.join("kinematic_flow.csv")).unwrap();
    let mut lines = q.lines();
    assert_eq!(lines.next(), Some("phi_deg,q_kin_m3_per_rad"));
    assert_eq!(lines.count(), 360);
    for name in [
        "chamber_drive.csv",
        "chamber_driven.csv",
        "loads_drive.csv",
        "mesh_connections.csv",
        "port_loads.csv",
    ] {
        let t = std::fs::read_to_string(dir.join(name)).unwrap();
        let head = t.lines().next().unwrap();
        assert!(head.starts_with("phi_deg,"), "{name}: {head}");
        let cols = head.split(',').count();
        assert!(
            t.lines().skip(1).all(|l| l.split(',').count() == cols),
            "{name}: ragged rows"
        );
    }
}

#[test]
fn bad_input_is_an_error_line_and_a_failure_code() {
    let out = bin()
        .args(["tables", "--dphi", "0", "--out", "/tmp/gearpump_never"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.starts_with("error: ") && err.contains("dphi"), "{err}");
}
