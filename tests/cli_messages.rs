//! What the CLI tells a new user: every file a command writes is named, an option's error
//! names the option that was typed, a help default can be typed back, an operating point
//! that is not pumping says so, and both displacements are named where either appears.

use std::path::PathBuf;
use std::process::{Command, Output};

fn gearpump(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gearpump"))
        .args(args)
        .output()
        .expect("gearpump runs")
}

fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

/// A directory of its own under the system's temporary directory, removed when dropped.
struct TempDir(PathBuf);

impl TempDir {
    fn new(name: &str) -> Self {
        let p = std::env::temp_dir().join(format!("gearpump-cli-{name}-{}", std::process::id()));
        std::fs::create_dir_all(&p).unwrap();
        TempDir(p)
    }
    fn path(&self) -> &str {
        self.0.to_str().unwrap()
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

#[test]
fn map_help_defaults_are_written_as_they_are_typed_and_errors_name_the_option() {
    let help = text(&gearpump(&["map", "--help"]));
    for default in [
        "[default: 1000,1500,1800,2200]",
        "[default: 20,50,100,150,200,240]",
    ] {
        assert!(help.contains(default), "{help}");
    }
    let out = TempDir::new("map");
    let o = gearpump(&["map", "--pressures", "20,-5", "--out", out.path()]);
    assert!(!o.status.success());
    let t = text(&o);
    assert!(t.contains("`--pressures` = -5 is out of range"), "{t}");
    let o = gearpump(&["map", "--speeds", "1500,0", "--out", out.path()]);
    let t = text(&o);
    assert!(t.contains("`--speeds` = 0 is out of range"), "{t}");
}

#[test]
fn tables_plot_names_every_file_it_writes() {
    let out = TempDir::new("tables");
    let o = gearpump(&["tables", "--plot", "--out", out.path()]);
    assert!(o.status.success(), "{}", text(&o));
    let t = text(&o);
    let named: Vec<&str> = t
        .lines()
        .filter_map(|l| l.trim().strip_prefix("wrote "))
        .collect();
    for entry in std::fs::read_dir(&out.0).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "png") {
            let p = path.display().to_string();
            assert!(
                named.contains(&p.as_str()),
                "{p} written but not named:\n{t}"
            );
        }
    }
    assert!(named.iter().any(|p| p.ends_with("areas_g0.png")), "{t}");
}

#[test]
fn fmu_run_names_both_fmus() {
    let out = TempDir::new("fmu");
    let o = gearpump(&["fmu", "--out", out.path(), "--run", "--duration-s", "0.1"]);
    assert!(o.status.success(), "{}", text(&o));
    let t = text(&o);
    for fmu in ["GearPump.fmu", "DeliveryLine.fmu"] {
        assert!(out.0.join(fmu).exists());
        assert!(
            t.contains(&format!("wrote {}", out.0.join(fmu).display())),
            "{fmu} not named:\n{t}"
        );
    }
}

/// The nominal displacement is the single-flank formula evaluated here from the pump file's
/// gear data; the chambers' displacement is larger in dual-flank contact. Both are named in
/// the summary, the JSON and the FMU's description.
#[test]
fn both_displacements_are_named_and_the_nominal_one_is_the_formula() {
    let o = gearpump(&[
        "simulate", "--speed", "1500", "--p-out", "200", "--revs", "2", "--json",
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let nominal = v["displacement_nominal_cm3"].as_f64().unwrap();
    let chambers = v["displacement_cm3"].as_f64().unwrap();
    let pump = gearpump::PumpDefinition::reference();
    let lay = gearpump::geometry::layout(&pump).unwrap();
    let p = &lay.pair;
    // D = 2 pi b (r_a^2 - r_w^2 - p_bt^2 / 12), p_bt = 2 pi r_b / z (Manring & Kasaragadda).
    let pbt = std::f64::consts::TAU * p.base_radius / pump.gears.teeth as f64;
    let formula = std::f64::consts::TAU
        * p.face_width
        * (p.tip_radius.powi(2) - p.working_pitch_radius().powi(2) - pbt * pbt / 12.0);
    assert!(
        (nominal - formula * 1e6).abs() < 1e-9 * nominal,
        "{nominal} vs {formula}"
    );
    // The thesis's nominal 14.5 cm3/rev; the dual-flank chambers carry some 4.5 % more.
    assert!((nominal - 14.5).abs() < 0.01, "{nominal}");
    assert!(
        chambers > 1.03 * nominal && chambers < 1.06 * nominal,
        "{chambers}"
    );
    let info = gearpump::variables::pump_model_info(&pump);
    assert!(
        info.description
            .contains(&format!("nominal displacement {nominal:.2} cm3/rev")),
        "{}",
        info.description
    );
}

#[test]
fn an_inlet_above_the_outlet_is_said_not_to_pump() {
    let o = gearpump(&[
        "simulate", "--speed", "1500", "--p-in", "250", "--p-out", "200", "--revs", "2",
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let t = text(&o);
    assert!(t.contains("the machine is not pumping"), "{t}");
}
