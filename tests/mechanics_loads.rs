//! Gear loads and shaft torque (issue 5, "How it is checked": loads).

mod common;

use gearpump::geometry::{build_tables, SurfaceTables};
use gearpump::hydraulics::{Network, Operating};
use gearpump::mechanics::loads::LoadModel;
use gearpump::model::{Inputs, ModelParameters, PumpModel};
use gearpump::PumpDefinition;
use std::f64::consts::TAU;
use std::sync::Arc;

fn inputs(rpm: f64, p_out_bar: f64) -> Inputs {
    Inputs {
        p_inlet: 1.12e5,
        p_outlet: p_out_bar * 1e5,
        omega: rpm * TAU / 60.0,
    }
}

fn tables(pump: &PumpDefinition) -> Arc<SurfaceTables> {
    Arc::new(build_tables(pump, ModelParameters::default().table_step).unwrap())
}

fn spur() -> PumpDefinition {
    let mut pump = PumpDefinition::reference();
    pump.gears.helix_angle_deg = 0.0;
    pump
}

/// Same pressure in every control volume: no net pressure force, moment or axial force on
/// either gear, at every angle (sampled and in between), helical and spur.
#[test]
fn uniform_pressure_gives_no_net_pressure_load() {
    for pump in [PumpDefinition::reference(), spur()] {
        let t = tables(&pump);
        let network = Network::new(&pump, t.clone());
        let model = LoadModel::new(&network);
        let p = 150e5;
        let pressures = vec![p; network.chambers()];
        let op = Operating {
            p_inlet: p,
            p_outlet: p,
            omega: 0.0,
        };
        let s = &t.summary;
        // A single chamber's pressure force is of order p b 2 r_a sin(pi / z).
        let force_scale = p * s.face_width_m * s.tip_radius_m;
        let moment_scale = force_scale * s.tip_radius_m;
        let mut worst = [0.0f64; 3];
        for i in 0..720 {
            let phi = i as f64 * TAU / 720.0 + 0.3 * t.dphi;
            let l = model.evaluate(&network, phi, &pressures, &op);
            for g in [&l.drive, &l.driven] {
                worst[0] =
                    worst[0].max(g.pressure_force[0].hypot(g.pressure_force[1]) / force_scale);
                worst[1] = worst[1].max(g.pressure_moment.abs() / moment_scale);
                worst[2] = worst[2].max(g.pressure_axial.abs() / force_scale);
            }
        }
        eprintln!(
            "helix {} deg: largest |F|, |M|, |F_z| relative to p b r_a (r_a): {worst:?}",
            pump.gears.helix_angle_deg
        );
        assert!(worst.iter().all(|w| *w < 1e-9), "{worst:?}");
    }
}

/// Without leakage at 500 rev/min the shaft's pressure work over a revolution is the
/// delivery work (p_out - p_in) x delivered volume, to within the throttling in the mesh
/// and grooves and the compression of the fluid.
#[test]
fn pressure_torque_energy_balance_without_leakage() {
    let mut pump = PumpDefinition::reference();
    pump.housing.tip_gap_um = 0.0;
    pump.housing.lateral_gap_um = 0.0;
    let input = inputs(500.0, 100.0);
    let mut m =
        PumpModel::with_tables(&pump, tables(&pump), ModelParameters::default(), input).unwrap();
    m.run_to_periodic_steady_state(6, 1e-4).unwrap();
    let rev = m.last_revolution().unwrap().clone();
    let work = rev.loads.mean_pressure_torque * TAU;
    let delivered = rev.mean_delivery_flow * rev.duration;
    let hydraulic = (input.p_outlet - input.p_inlet) * delivered;
    let excess = work / hydraulic - 1.0;
    eprintln!(
        "500 rev/min, 100 bar, no leakage: 2 pi T_p = {work:.3} J, dp V = {hydraulic:.3} J, \
         excess {:.3} % (throttling in the mesh and grooves), friction torque {:e} N m, \
         eta_hm {:.4}, eta_v {:.5}",
        100.0 * excess,
        rev.loads.mean_friction_torque,
        rev.loads.hydromechanical_efficiency,
        rev.volumetric_efficiency
    );
    assert!(excess.abs() < 0.02, "excess {excess}");
    // Without gaps there is no viscous gap friction (the remainder of the torque once the
    // pressure, bearing and teeth-friction means are taken off is round-off).
    assert!(rev.loads.mean_friction_torque.abs() < 1e-10 * rev.mean_torque);
    assert!(rev.loads.mean_bearing_friction_torque > 0.0);
}

/// The contact force balances the driven gear's moment (pressure, gap, bearing and teeth
/// friction) at every communication point, acts
/// along the line of action through the pitch point, and the driving gear's balance gives
/// the shaft torque. Checked with the force vectors' own moments about the gear centres.
#[test]
fn contact_force_balances_the_driven_gear_at_every_step() {
    let pump = PumpDefinition::reference();
    let input = inputs(1500.0, 200.0);
    let mut m =
        PumpModel::with_tables(&pump, tables(&pump), ModelParameters::default(), input).unwrap();
    m.run_to_periodic_steady_state(2, 1e-3).unwrap();
    let s = m.tables().summary.clone();
    let (a, r_w) = (s.center_distance_m, s.working_pitch_radius_m);
    let period = TAU / input.omega;
    let t0 = m.time();
    let mut worst: f64 = 0.0;
    let mut mean_contact = 0.0;
    let steps = 240;
    for i in 1..=steps {
        m.step_to(t0 + period * i as f64 / steps as f64).unwrap();
        let l = *m.loads();
        let (g, n) = (l.drive, l.driven);
        let scale = n.pressure_moment.abs().max(1.0);
        // Moment of the contact force on N about N's centre (a, 0), applied at the pitch
        // point (r_w, 0): r x F with r = (r_w - a, 0).
        let m_contact_n = (r_w - a) * n.contact_force[1];
        let m_contact_g = r_w * g.contact_force[1];
        let balance_n = n.pressure_moment
            + n.friction_moment()
            + n.bearing_friction_moment
            + n.mesh_friction_moment
            + m_contact_n;
        worst = worst.max(balance_n.abs() / scale);
        // Action and reaction, and the shaft torque from G's balance (G turns clockwise).
        worst = worst.max((g.contact_force[0] + n.contact_force[0]).abs() / scale);
        worst = worst.max((g.contact_force[1] + n.contact_force[1]).abs() / scale);
        let shaft = g.pressure_moment
            + g.friction_moment()
            + g.bearing_friction_moment
            + g.mesh_friction_moment
            + m_contact_g;
        worst = worst.max((shaft - l.shaft_torque).abs() / scale);
        // The force lies on the line of action (angle alpha_w from the y axis).
        let alpha = s.working_pressure_angle_rad;
        let cross = n.contact_force[0] * alpha.cos() + n.contact_force[1] * alpha.sin();
        worst = worst.max(cross.abs() / n.contact_force[0].hypot(n.contact_force[1]).max(1.0));
        assert!((m.outputs().torque - l.shaft_torque).abs() < 1e-12);
        mean_contact += l.contact_force / steps as f64;
    }
    eprintln!("worst relative imbalance {worst:e}, mean contact force {mean_contact:.1} N");
    assert!(worst < 1e-9, "{worst}");
    // On average G drives N through its drive flanks.
    assert!(mean_contact > 0.0);
}

/// The helical reference pump has a net axial thrust on G; the spur variant has none. On a
/// helicoid every normal load has F_z = -tau M_z, so with N in moment balance its axial
/// force is only the friction moment's share and G carries (Delta / b) (T - M_f,G).
#[test]
fn helical_gears_have_axial_thrust_spur_gears_none() {
    let input = inputs(1500.0, 200.0);
    let mut results = Vec::new();
    for pump in [PumpDefinition::reference(), spur()] {
        let t = tables(&pump);
        let twist = t.summary.helix_shift_rad / t.summary.face_width_m;
        let mut m = PumpModel::with_tables(&pump, t, ModelParameters::default(), input).unwrap();
        m.run_to_periodic_steady_state(2, 1e-3).unwrap();
        let l = m.last_revolution().unwrap().loads.clone();
        let torque = m.last_revolution().unwrap().mean_torque;
        eprintln!(
            "helix {} deg: axial G {:.2} N, N {:.2} N, (Delta/b) T = {:.2} N",
            pump.gears.helix_angle_deg,
            l.drive.axial_force,
            l.driven.axial_force,
            twist * torque
        );
        results.push((l, twist * torque));
    }
    let (helical, expected) = &results[0];
    assert!(helical.drive.axial_force > 100.0);
    assert!((helical.drive.axial_force / expected - 1.0).abs() < 0.03);
    assert!(helical.driven.axial_force.abs() < 0.03 * helical.drive.axial_force);
    let (spur, _) = &results[1];
    assert!(spur.drive.axial_force.abs() < 1e-9 && spur.driven.axial_force.abs() < 1e-9);
}

/// The friction terms resist the motion on both gears, the gap friction is the Couette
/// shear mu omega / h over the faces computed here from the pump file, and the pressure
/// torque is the indicator work by virtual work.
#[test]
fn friction_resists_and_efficiencies_are_consistent() {
    let pump = PumpDefinition::reference();
    let input = inputs(1500.0, 200.0);
    let mut m =
        PumpModel::with_tables(&pump, tables(&pump), ModelParameters::default(), input).unwrap();
    m.run_to_periodic_steady_state(3, 1e-3).unwrap();
    let rev = m.last_revolution().unwrap().clone();
    let l = *m.loads();
    // G turns clockwise: its friction moment is counter-clockwise (positive); N's negative.
    assert!(l.drive.friction_moment() > 0.0 && l.driven.friction_moment() < 0.0);
    assert!(l.drive.side_friction_moment > 0.0 && l.drive.radial_friction_moment > 0.0);
    let e = &rev.loads;
    eprintln!(
        "T = {:.3} N m (pressure {:.3}, friction {:.3}), eta_hm {:.4}, eta_v {:.4}, eta {:.4}",
        rev.mean_torque,
        e.mean_pressure_torque,
        e.mean_friction_torque,
        e.hydromechanical_efficiency,
        rev.volumetric_efficiency,
        e.total_efficiency
    );
    // Radial gap: Couette shear over the annulus from the shaft to the root circle on both
    // faces, 2 x mu omega / h x 2 pi (r_f^4 - r_s^4) / 4 (its Poiseuille part is radial and
    // has no moment). Side gaps: the teeth's faces, mu omega / h x z A (r_a^2 + r_f^2) / 2
    // on both faces, A the involute tooth's area (the pressure parts cancel round a gear).
    let inv = common::Involute::of(&pump);
    let (mu, h) = (
        pump.fluid.viscosity_pa_s,
        pump.housing.lateral_gap_um * 1e-6,
    );
    let r_s = pump.housing.shaft_diameter_mm * 1e-3 / 2.0;
    let couette = mu * input.omega / h;
    let radial = 2.0 * couette * TAU * (inv.r_f.powi(4) - r_s.powi(4)) / 4.0;
    let z = pump.gears.teeth as f64;
    let side = 2.0 * couette * z * inv.tooth_area() * (inv.r_a * inv.r_a + inv.r_f * inv.r_f) / 2.0;
    eprintln!(
        "radial friction {} (by hand {radial}), side {} (by hand {side}) N m",
        l.drive.radial_friction_moment, l.drive.side_friction_moment
    );
    for (moment, expected, tol) in [
        (l.drive.radial_friction_moment, radial, 1e-6),
        (-l.driven.radial_friction_moment, radial, 1e-6),
        (l.drive.side_friction_moment, side, 1e-3),
        (-l.driven.side_friction_moment, side, 1e-3),
    ] {
        assert!(
            (moment / expected - 1.0).abs() < tol,
            "{moment} vs {expected} by hand"
        );
    }
    // Virtual work: the pressure torque is the indicator work over 2 pi, (p_out - p_in) D /
    // (2 pi), to within what compression and port throttling add (measured -0.16 %;
    // eta_total = eta_v eta_hm and the friction torque as the remainder are definitions,
    // not checked here). Measured: radial friction equal to 2e-16, side -8e-5.
    let virtual_work = (input.p_outlet - input.p_inlet) * m.displacement() / TAU;
    assert!(
        (e.mean_pressure_torque / virtual_work - 1.0).abs() < 5e-3,
        "pressure torque {} against (p_out - p_in) D / (2 pi) = {virtual_work}",
        e.mean_pressure_torque
    );
    assert!((0.8..1.0).contains(&e.hydromechanical_efficiency));
    // Each of G's two bearings carries half its net radial force.
    let b = e.drive.bearing.unwrap();
    assert!((b.load - 0.5 * e.drive.force[0].hypot(e.drive.force[1])).abs() < 1e-9 * b.load);
}
