//! Checks of the journal-bearing model (src/mechanics/bearing.rs) against closed forms,
//! published charts, grid refinement and its own inverse.

use gearpump::mechanics::bearing::*;
use std::f64::consts::PI;

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Short-bearing (Ocvirk) closed form, half-Sommerfeld film: S (L/D)^2 and attitude angle.
fn ocvirk(l_over_d: f64, e: f64) -> (f64, f64) {
    let s = (1.0 - e * e).powi(2)
        / (PI * e * (16.0 * e * e + PI * PI * (1.0 - e * e)).sqrt())
        / (l_over_d * l_over_d);
    let phi = (PI * (1.0 - e * e).sqrt() / (4.0 * e)).atan();
    (s, phi)
}

/// Infinitely long bearing with the Reynolds (Swift-Stieber) condition and the film starting
/// at the maximum film thickness, the conditions the 2D solver uses (Raimondi & Boyd's
/// L/D = infinity case). 1D Reynolds: h^3 p' = h - h_m (p in units of 6 U eta R / c^2),
/// p(0) = 0, rupture at theta_2 with p = p' = 0, so h_m = h(theta_2). The Sommerfeld
/// integrals I_n = int dtheta / h^n are closed forms through the Sommerfeld substitution
/// cos g = (e + cos t) / (1 + e cos t) (Cameron, Basic Lubrication Theory, ch. 6), so the
/// oracle is exact apart from one scalar bisection.
fn long_bearing_reynolds(e: f64) -> (f64, f64) {
    let h = |t: f64| 1.0 + e * t.cos();
    let s = (1.0 - e * e).sqrt();
    let int = |n: i32, t: f64| -> f64 {
        let sg = s * t.sin() / h(t);
        let cg = (e + t.cos()) / h(t);
        let mut g = sg.atan2(cg);
        if g < 0.0 {
            g += 2.0 * PI;
        }
        match n {
            1 => g / s,
            2 => (g - e * g.sin()) / s.powi(3),
            3 => (g - 2.0 * e * g.sin() + e * e * (g / 2.0 + (2.0 * g).sin() / 4.0)) / s.powi(5),
            _ => unreachable!(),
        }
    };
    // p(theta_2) with h_m = h(theta_2): positive before the rupture point, negative after.
    let p_end = |t2: f64| int(2, t2) - h(t2) * int(3, t2);
    let (mut a, mut b) = (PI + 1e-9, 2.0 * PI - 1e-9);
    let fa = p_end(a);
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if (p_end(m) > 0.0) == (fa > 0.0) {
            a = m;
        } else {
            b = m;
        }
    }
    let t2 = 0.5 * (a + b);
    let hm = h(t2);
    // Loads by parts: -int p cos = int p' sin, int p sin = int p' cos, with
    // int sin/h^n = h^(1-n) / (e (n-1)) and int cos/h^n = (I_(n-1) - I_n) / e.
    let sin_int = |n: i32, t: f64| h(t).powi(1 - n) / (e * (n - 1) as f64);
    let along = (sin_int(2, t2) - sin_int(2, 0.0)) - hm * (sin_int(3, t2) - sin_int(3, 0.0));
    let cos_int = |n: i32, t: f64| (int(n - 1, t) - int(n, t)) / e;
    let normal = cos_int(2, t2) - hm * cos_int(3, t2);
    (1.0 / (6.0 * PI * along.hypot(normal)), normal.atan2(along))
}

#[test]
fn short_bearing_matches_ocvirk() {
    let grid = ReynoldsGrid::default();
    for e in [0.2, 0.3, 0.4, 0.5, 0.6] {
        let f = solve_reynolds(0.25, e, &grid).unwrap();
        let (s, phi) = ocvirk(0.25, e);
        // The finite bearing carries less than the short-bearing theory (which drops the
        // circumferential pressure flow), more so at higher e: 4.2 % at e = 0.4, 5.6 % at
        // e = 0.5, 7.8 % at e = 0.6, where the solver gives S = 1.078 against Raimondi & Boyd's 1.07 for
        // L/D = 1/4, so the excess is Ocvirk's, not the solver's.
        let tol = if e <= 0.4 { 0.05 } else { 0.085 };
        assert!(
            rel(f.sommerfeld, s) < tol,
            "e = {e}: S = {} vs Ocvirk {s}",
            f.sommerfeld
        );
        assert!(
            f.sommerfeld > s,
            "finite bearing must carry less than Ocvirk"
        );
        assert!(
            rel(f.attitude_angle, phi) < 0.05,
            "e = {e}: attitude {} vs Ocvirk {}",
            f.attitude_angle.to_degrees(),
            phi.to_degrees()
        );
    }
    // ... and the solver tends to Ocvirk as L/D -> 0: within 2 % at L/D = 0.1.
    for e in [0.2, 0.4, 0.6] {
        let f = solve_reynolds(0.1, e, &grid).unwrap();
        let (s, phi) = ocvirk(0.1, e);
        assert!(
            rel(f.sommerfeld, s) < 0.02,
            "L/D 0.1, e {e}: {} vs {s}",
            f.sommerfeld
        );
        assert!((f.attitude_angle - phi).abs() < 0.5_f64.to_radians());
    }
}

#[test]
fn long_bearing_limit_is_the_swift_stieber_solution() {
    let grid = ReynoldsGrid {
        n_axial: 48,
        ..Default::default()
    };
    for e in [0.2, 0.4, 0.6, 0.8, 0.9] {
        let a = solve_reynolds(10.0, e, &grid).unwrap();
        let b = solve_reynolds(20.0, e, &grid).unwrap();
        // End leakage lowers the load by a boundary layer of the order of R at each edge,
        // a relative loss proportional to D/L: extrapolate linearly in D/L to D/L = 0.
        let s_inf = 2.0 * b.sommerfeld - a.sommerfeld;
        let phi_inf = 2.0 * b.attitude_angle - a.attitude_angle;
        let (s, phi) = long_bearing_reynolds(e);
        assert!(rel(s_inf, s) < 0.015, "e = {e}: S_inf {s_inf} vs {s}");
        assert!(
            (phi_inf - phi).abs() < 1.0_f64.to_radians(),
            "e = {e}: phi_inf {} vs {}",
            phi_inf.to_degrees(),
            phi.to_degrees()
        );
        // The longer bearing is closer to the limit from above (less end leakage).
        assert!(a.sommerfeld > b.sommerfeld && b.sommerfeld > s);
    }
    // The oracle itself against Raimondi & Boyd's L/D = infinity row (e = 0.1: S = 0.240,
    // attitude 69.10 deg; e = 0.2: 0.123, 67.26 deg).
    let (s, phi) = long_bearing_reynolds(0.1);
    assert!(rel(s, 0.240) < 0.01 && (phi.to_degrees() - 69.10).abs() < 0.3);
    let (s, _) = long_bearing_reynolds(0.2);
    assert!(rel(s, 0.123) < 0.01);
}

#[test]
fn square_bearing_matches_raimondi_boyd() {
    // Raimondi & Boyd (ASLE Trans. 1, 1958), full journal bearing, L/D = 1, as tabulated in
    // Shigley's Mechanical Engineering Design (journal-bearing chapter):
    // (e, S, attitude [deg], P/p_max).
    let table = [
        (0.1, 1.33, 79.5, 0.540),
        (0.2, 0.631, 74.02, 0.529),
        (0.4, 0.264, 63.10, 0.484),
        (0.6, 0.121, 50.58, 0.415),
        (0.8, 0.0446, 36.24, 0.313),
        (0.9, 0.0188, 26.45, 0.247),
        (0.97, 0.00474, 15.47, 0.152),
    ];
    let grid = ReynoldsGrid::default();
    for (e, s, phi, ratio) in table {
        let f = solve_reynolds(1.0, e, &grid).unwrap();
        assert!(
            rel(f.sommerfeld, s) < 0.02,
            "e {e}: S {} vs {s}",
            f.sommerfeld
        );
        assert!(
            (f.attitude_angle.to_degrees() - phi).abs() < 1.0,
            "e {e}: attitude {} vs {phi}",
            f.attitude_angle.to_degrees()
        );
        assert!(
            rel(f.mean_to_peak_pressure_ratio, ratio) < 0.035,
            "e {e}: P/pmax {} vs {ratio}",
            f.mean_to_peak_pressure_ratio
        );
    }
}

#[test]
fn halving_the_grid_changes_sommerfeld_by_less_than_half_a_percent() {
    let coarse = ReynoldsGrid::default();
    let fine = ReynoldsGrid {
        n_theta: 2 * coarse.n_theta,
        n_axial: 2 * coarse.n_axial,
        ..coarse
    };
    for l_over_d in [0.25, 1.0] {
        let a = solve_reynolds(l_over_d, 0.9, &coarse).unwrap();
        let b = solve_reynolds(l_over_d, 0.9, &fine).unwrap();
        let change = rel(a.sommerfeld, b.sommerfeld);
        assert!(change < 0.005, "L/D {l_over_d}: change {change}");
        assert!((a.attitude_angle - b.attitude_angle).abs() < 0.1_f64.to_radians());
    }
}

#[test]
fn attitude_angle_tends_to_ninety_degrees_in_the_short_bearing_limit() {
    // As e -> 0 the problem becomes linear in e, the cavitation boundary stops moving and
    // the attitude angle tends to a limit set by the film extent. The short bearing
    // (Ocvirk, half-Sommerfeld film over 180 deg) gives 90 deg; with the Reynolds condition
    // the film of a longer bearing spans more than 180 deg and the limit is lower. Raimondi
    // & Boyd (1958) list it at e = 0: 89.5 deg (L/D = 1/4), 88.5 (1/2), 85 (1), 70.92 (inf).
    let grid = ReynoldsGrid::default();
    for (l_over_d, limit) in [(0.1, 90.0), (0.25, 89.5), (0.5, 88.5), (1.0, 85.0)] {
        let mut last = 0.0;
        for e in [0.1, 0.03, 0.01, 0.001, 1e-4] {
            let phi = solve_reynolds(l_over_d, e, &grid).unwrap().attitude_angle;
            assert!(phi > last && phi < 0.5 * PI, "L/D {l_over_d}, e {e}");
            last = phi;
        }
        assert!(
            (last.to_degrees() - limit).abs() < 0.2,
            "L/D {l_over_d}: {} vs {limit}",
            last.to_degrees()
        );
    }
    let (_, phi) = long_bearing_reynolds(1e-4);
    assert!(
        (phi.to_degrees() - 70.92).abs() < 0.1,
        "{}",
        phi.to_degrees()
    );
}

#[test]
fn inverse_recovers_the_eccentricity_and_refuses_overload() {
    let table = BearingTable::build(1.0).unwrap();
    let bearing = JournalBearing {
        diameter: 0.022,
        length: 0.022,
        radial_clearance: 25e-6,
    };
    let (r, c): (f64, f64) = (0.011, 25e-6);
    let speed = 1500.0 * 2.0 * PI / 60.0;
    let mu = 0.04;
    let load_for = |s: f64| (r / c).powi(2) * mu * (speed / (2.0 * PI)) * 0.022 * 0.022 / s;
    let grid = ReynoldsGrid::default();
    // Eccentricities between the table nodes, forward by a Reynolds solve.
    for e in [0.005, 0.05, 0.3, 0.55, 0.83, 0.95, 0.99] {
        let f = solve_reynolds(1.0, e, &grid).unwrap();
        for (direction, rotation) in [
            (-2.0, Rotation::CounterClockwise),
            (0.7, Rotation::Clockwise),
        ] {
            let load = BearingLoad {
                magnitude: load_for(f.sommerfeld),
                direction,
                speed,
                rotation,
                viscosity: mu,
            };
            let op = table.operating_point(&bearing, &load).unwrap();
            assert!(
                (op.eccentricity_ratio - e).abs() < 1e-3,
                "e {e}: recovered {}",
                op.eccentricity_ratio
            );
            assert!((op.attitude_angle - f.attitude_angle).abs() < 0.2_f64.to_radians());
            assert!(rel(op.min_film_thickness, c * (1.0 - op.eccentricity_ratio)) < 1e-12);
            // Eq. 85-86: the centre is e c away, turned by the attitude angle from the load
            // in the sense of rotation.
            assert!(rel(op.centre_x.hypot(op.centre_y), op.eccentricity_ratio * c) < 1e-12);
            let sense = if rotation == Rotation::CounterClockwise {
                1.0
            } else {
                -1.0
            };
            let turn = (op.centre_y.atan2(op.centre_x) - direction).rem_euclid(2.0 * PI);
            let expected = (sense * op.attitude_angle).rem_euclid(2.0 * PI);
            assert!((turn - expected).abs() < 1e-9);
        }
    }
    // Overload: above the load at e = 0.995.
    let s_max_e = table.sommerfeld(MAX_ECCENTRICITY).unwrap();
    let mut load = BearingLoad {
        magnitude: load_for(s_max_e) * 1.01,
        direction: 0.0,
        speed,
        rotation: Rotation::CounterClockwise,
        viscosity: mu,
    };
    match table.operating_point(&bearing, &load) {
        Err(BearingError::Overload { max_load_n, .. }) => {
            assert!(rel(max_load_n, load_for(s_max_e)) < 1e-9)
        }
        other => panic!("overload not refused: {other:?}"),
    }
    load.magnitude = load_for(s_max_e) * 0.99;
    assert!(
        table
            .operating_point(&bearing, &load)
            .unwrap()
            .eccentricity_ratio
            <= MAX_ECCENTRICITY
    );
    // Zero load: the journal runs centred.
    load.magnitude = 0.0;
    let op = table.operating_point(&bearing, &load).unwrap();
    assert_eq!(op.eccentricity_ratio, 0.0);
    assert!((op.min_film_thickness - c).abs() < 1e-18);
    // Zero or negative speed and viscosity are refused with the field named.
    for (speed, viscosity, field) in [
        (0.0, mu, "journal speed"),
        (-10.0, mu, "journal speed"),
        (speed, 0.0, "viscosity"),
        (speed, -1.0, "viscosity"),
    ] {
        let l = BearingLoad {
            magnitude: 100.0,
            speed,
            viscosity,
            ..load
        };
        match table.operating_point(&bearing, &l) {
            Err(BearingError::OutOfRange { field: f, .. }) => assert_eq!(f, field),
            other => panic!("not refused: {other:?}"),
        }
    }
    // A bearing of another L/D is refused by this table.
    let other = JournalBearing {
        length: 0.011,
        ..bearing
    };
    assert!(table.operating_point(&other, &load).is_err());
}

#[test]
fn table_is_monotone_and_consistent_with_its_nodes() {
    let table = BearingTable::build(0.5).unwrap();
    let nodes = table.nodes();
    assert_eq!(nodes.len(), TABLE_NODES);
    assert!(nodes.windows(2).all(|w| w[1].sommerfeld < w[0].sommerfeld));
    for n in nodes {
        let s = table.sommerfeld(n.eccentricity).unwrap();
        assert!(rel(s, n.sommerfeld) < 1e-12);
        let e = table
            .eccentricity_for_sommerfeld(n.sommerfeld)
            .unwrap()
            .unwrap();
        assert!((e - n.eccentricity).abs() < 1e-9);
    }
    assert!(table.sommerfeld(0.999).is_err());
}

#[test]
fn cli_prints_the_raimondi_boyd_quantities_and_refuses_bad_flags() {
    use std::process::Command;
    let exe = env!("CARGO_BIN_EXE_gearpump");
    let out = Command::new(exe)
        .args([
            "bearing",
            "--l-over-d",
            "1",
            "--eccentricity",
            "0.6",
            "--json",
        ])
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    // Raimondi & Boyd, L/D = 1, e = 0.6: S = 0.121, 50.58 deg, P/p_max = 0.415.
    assert!(rel(v["sommerfeld_number"].as_f64().unwrap(), 0.121) < 0.02);
    assert!((v["attitude_angle_deg"].as_f64().unwrap() - 50.58).abs() < 1.0);
    assert!(rel(v["mean_to_peak_pressure_ratio"].as_f64().unwrap(), 0.415) < 0.02);
    for bad in [
        ["--l-over-d", "0.05", "--eccentricity", "0.5"],
        ["--l-over-d", "1", "--eccentricity", "1.0"],
        ["--l-over-d", "1", "--eccentricity", "0"],
    ] {
        let out = Command::new(exe).arg("bearing").args(bad).output().unwrap();
        assert!(!out.status.success());
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.starts_with("error: `--"), "{err}");
    }
}

/// Raimondi & Boyd (ASLE Trans. 1, 1958), full journal bearing, as tabulated in Shigley's
/// Mechanical Engineering Design (journal-bearing chapter): (e, friction variable (r/c) f,
/// flow variable Q / (r c N l), side-flow ratio Q_s / Q) at L/D = 1 and 1/2.
/// (e, (r/c) f, Q / (r c N l), Q_s / Q).
type FrictionRow = (f64, f64, f64, f64);
// Q_s / Q = 0.318 at L/D = 1/2, e = 0.2 is a table value, not 1 / pi.
#[allow(clippy::approx_constant)]
const RAIMONDI_BOYD_FRICTION: [(f64, [FrictionRow; 5]); 2] = [
    (
        1.0,
        [
            (0.2, 12.8, 3.59, 0.280),
            (0.4, 5.79, 3.99, 0.497),
            (0.6, 3.22, 4.33, 0.680),
            (0.8, 1.70, 4.62, 0.842),
            (0.9, 1.05, 4.74, 0.919),
        ],
    ),
    (
        0.5,
        [
            (0.2, 40.9, 3.72, 0.318),
            (0.4, 17.0, 4.29, 0.552),
            (0.6, 8.10, 4.85, 0.730),
            (0.8, 3.26, 5.41, 0.874),
            (0.9, 1.60, 5.69, 0.939),
        ],
    ),
];

#[test]
fn friction_and_flow_variables_match_raimondi_boyd() {
    let grid = ReynoldsGrid::default();
    let mut worst = [0.0f64; 3];
    for (l_over_d, rows) in RAIMONDI_BOYD_FRICTION {
        for (e, friction, flow, side) in rows {
            let f = solve_reynolds(l_over_d, e, &grid).unwrap();
            let msg = format!("L/D {l_over_d}, e {e}");
            for (w, d) in worst.iter_mut().zip([
                rel(f.friction_variable, friction),
                rel(f.inflow, flow),
                rel(f.side_flow_ratio, side),
            ]) {
                *w = w.max(d);
            }
            assert!(
                rel(f.friction_variable, friction) < 0.05,
                "{msg}: (r/c) f {} vs {friction}",
                f.friction_variable
            );
            assert!(
                rel(f.inflow, flow) < 0.05,
                "{msg}: Q/(rcNl) {} vs {flow}",
                f.inflow
            );
            assert!(
                rel(f.side_flow_ratio, side) < 0.05,
                "{msg}: Qs/Q {} vs {side}",
                f.side_flow_ratio
            );
        }
    }
    eprintln!(
        "largest deviation from Raimondi & Boyd: (r/c) f {:.2} %, Q {:.2} %, Qs/Q {:.2} %",
        100.0 * worst[0],
        100.0 * worst[1],
        100.0 * worst[2]
    );
}

#[test]
fn friction_tends_to_petroff_at_small_eccentricity() {
    // Petroff (1883): a concentric journal, T = 2 pi eta omega R^3 L / c, i.e.
    // (r/c) f = 2 pi^2 S. The eccentric film adds O(e^2) to the Couette shear and the
    // pressure-flow shear (e/2) sin(phi), both small at e = 0.02.
    let grid = ReynoldsGrid::default();
    for l_over_d in [0.5, 1.0] {
        let f = solve_reynolds(l_over_d, 0.02, &grid).unwrap();
        let petroff = 2.0 * PI * PI * f.sommerfeld;
        assert!(
            rel(f.friction_variable, petroff) < 2e-3,
            "L/D {l_over_d}: {} vs Petroff {petroff}",
            f.friction_variable
        );
        assert!(rel(f.friction_torque, 2.0 * PI) < 2e-3);
        // Flow: the Couette flow of a concentric film, pi, no side leakage.
        assert!(rel(f.inflow, PI) < 0.03, "{}", f.inflow);
        assert!(f.side_flow_ratio < 0.05);
    }
    // The table: torque in N m from the dimensional groups, Petroff's at a light load.
    let table = BearingTable::build(1.0).unwrap();
    let bearing = JournalBearing {
        diameter: 0.022,
        length: 0.022,
        radial_clearance: 25e-6,
    };
    let load = BearingLoad {
        magnitude: 1.0,
        direction: 0.0,
        speed: 157.0,
        rotation: Rotation::CounterClockwise,
        viscosity: 0.0376,
    };
    let fr = table.friction_torque(&bearing, &load).unwrap();
    let petroff = TAU_PETROFF * 0.0376 * 157.0 * 0.011f64.powi(3) * 0.022 / 25e-6;
    assert!(
        !fr.overloaded && rel(fr.torque, petroff) < 1e-3,
        "{fr:?} vs {petroff}"
    );
    // Heavier loads raise the eccentricity and the torque; an overload is flagged.
    let mut last = fr.torque;
    for w in [500.0, 2000.0, 5000.0, 1e6] {
        let fr = table
            .friction_torque(
                &bearing,
                &BearingLoad {
                    magnitude: w,
                    ..load
                },
            )
            .unwrap();
        assert!(fr.torque > last, "{w}: {fr:?}");
        assert_eq!(fr.overloaded, w == 1e6);
        last = fr.torque;
    }
    // The torque is taken at the operating point's eccentricity (computed without its
    // attitude angle) and does not depend on the load's direction or rotation sense.
    for w in [1.0, 500.0, 2000.0, 5000.0] {
        let at = |direction: f64, rotation: Rotation| BearingLoad {
            magnitude: w,
            direction,
            rotation,
            ..load
        };
        let op = table
            .operating_point(&bearing, &at(0.0, load.rotation))
            .unwrap();
        let fr = table
            .friction_torque(&bearing, &at(0.0, load.rotation))
            .unwrap();
        assert_eq!(fr.eccentricity_ratio, op.eccentricity_ratio, "{w}");
        for (direction, rotation) in [(2.1, Rotation::Clockwise), (-0.7, load.rotation)] {
            let other = table
                .friction_torque(&bearing, &at(direction, rotation))
                .unwrap();
            assert_eq!(other, fr, "{w} N at {direction} rad, {rotation:?}");
        }
    }
}

const TAU_PETROFF: f64 = 2.0 * PI;
