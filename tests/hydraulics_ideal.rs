//! The hydraulic network and the solver on the analytic test pump (tests/common): oracles
//! that hold for any displacement machine.

mod common;

use gearpump::model::{Inputs, ModelParameters, PumpModel};
use gearpump::PumpDefinition;
use std::f64::consts::PI;
use std::sync::Arc;

const Z: usize = 12;
const DV: f64 = 0.6e-6; // m3 per chamber per revolution

fn model_with(pump: &PumpDefinition, inputs: Inputs, parameters: ModelParameters) -> PumpModel {
    let tip_gap = pump.housing.tip_gap_um * 1e-6;
    let tables = Arc::new(common::ideal_pump_tables(
        Z, 1440, DV, 0.05e-6, 2e-5, tip_gap,
    ));
    PumpModel::with_tables(pump, tables, parameters, inputs).unwrap()
}

fn model(pump: &PumpDefinition, inputs: Inputs) -> PumpModel {
    model_with(pump, inputs, ModelParameters::default())
}

fn rig(p_out_bar: f64, rpm: f64) -> Inputs {
    Inputs {
        p_inlet: 1.12e5,
        p_outlet: p_out_bar * 1e5,
        omega: rpm * std::f64::consts::TAU / 60.0,
    }
}

/// With chamber masses as states the balance is a linear invariant that BDF keeps: it
/// closes to round-off and Newton tolerance, whatever the step.
#[test]
fn mass_balance_closes_every_revolution() {
    let pump = PumpDefinition::reference();
    let mut m = model(&pump, rig(200.0, 1500.0));
    m.run_to_periodic_steady_state(3, 0.0).unwrap();
    let error = m.last_revolution().unwrap().mass_balance_error;
    eprintln!(
        "mass balance per revolution: {error:e}; {:?}",
        m.statistics()
    );
    assert!(error.abs() < 1e-6, "{error:e}");
}

#[test]
fn restoring_a_saved_state_reproduces_the_continuation_exactly() {
    let pump = PumpDefinition::reference();
    let mut m = model(&pump, rig(150.0, 1500.0));
    m.step_to(0.011).unwrap();
    let saved = m.save_state();
    let mut first = Vec::new();
    for i in 1..=30 {
        first.push(*m.step_to(0.011 + i as f64 * 1e-4).unwrap());
    }
    let p_first = m.chamber_pressures();
    m.restore_state(&saved).unwrap();
    for (i, expected) in first.iter().enumerate() {
        let again = *m.step_to(0.011 + (i + 1) as f64 * 1e-4).unwrap();
        assert_eq!(&again, expected, "step {i}");
    }
    assert_eq!(m.chamber_pressures(), p_first);

    // Through bytes, into a fresh model.
    let bytes = m.serialize_state();
    let t0 = m.time();
    let reference: Vec<_> = (1..=20)
        .map(|i| *m.step_to(t0 + i as f64 * 1e-4).unwrap())
        .collect();
    let mut fresh = model(&pump, rig(150.0, 1500.0));
    fresh.deserialize_state(&bytes).unwrap();
    for (i, expected) in reference.iter().enumerate() {
        let again = *fresh.step_to(t0 + (i + 1) as f64 * 1e-4).unwrap();
        assert_eq!(&again, expected, "step {i} after deserialising");
    }
}

#[test]
fn torque_balances_the_hydraulic_power_of_an_ideal_machine() {
    // Without leakage and with a stiff fluid, mean shaft power = (p_out - p_in) Q + friction.
    let mut pump = PumpDefinition::reference();
    pump.housing.tip_gap_um = 0.0;
    pump.housing.lateral_gap_um = 0.0;
    pump.fluid.bulk_modulus_bar = 1e5;
    pump.fluid.air_volume_fraction = 0.0;
    let inputs = rig(100.0, 1000.0);
    let mut m = model(&pump, inputs);
    m.run_to_periodic_steady_state(6, 1e-6).unwrap();
    let rev = m.last_revolution().unwrap().clone();
    let hydraulic = (inputs.p_outlet - inputs.p_inlet) * rev.mean_delivery_flow;
    let shaft = rev.mean_torque * inputs.omega;
    eprintln!("shaft {shaft} W, hydraulic {hydraulic} W");
    assert!(
        shaft >= hydraulic * 0.999,
        "a pump cannot deliver more than it takes"
    );
    assert!((shaft / hydraulic - 1.0).abs() < 0.02);
}

#[test]
fn stiff_fluid_without_leakage_delivers_the_displacement() {
    let mut pump = PumpDefinition::reference();
    pump.housing.tip_gap_um = 0.0;
    pump.housing.lateral_gap_um = 0.0;
    pump.fluid.bulk_modulus_bar = 1e5;
    pump.fluid.bulk_modulus_pressure_coefficient = 0.0;
    pump.fluid.air_volume_fraction = 0.0;
    // rtol 1e-7: with a fluid 100 times stiffer than oil a mass error is a 100 times larger
    // pressure error, and at the default 1e-6 the integration error of the mean flow was
    // 1.1e-3 (measured: -2.15e-3 at 1e-6, -1.075e-3 at 1e-7 and 1e-8), which would hide
    // the physics checked here.
    let parameters = ModelParameters {
        rtol: 1e-7,
        ..ModelParameters::default()
    };
    let inputs = rig(100.0, 1000.0);
    let mut m = model_with(&pump, inputs, parameters);
    m.run_to_periodic_steady_state(6, 1e-6).unwrap();
    let rev = m.last_revolution().unwrap();
    eprintln!("{rev:?}");
    // The displaced volume, drawn at the inlet density and delivered at the outlet's: the
    // delivered volume is smaller by the compression, about dp / beta = 1e-3.
    let fluid = gearpump::fluid::Fluid::from_config(&pump.fluid);
    let compression = fluid.density(inputs.p_inlet).rho / fluid.density(inputs.p_outlet).rho;
    let expected = 2.0 * Z as f64 * DV / rev.duration * compression;
    assert!(
        (rev.mean_delivery_flow / expected - 1.0).abs() < 2e-4,
        "{} vs {}",
        rev.mean_delivery_flow,
        expected
    );
}

/// Port areas (the port's opening plus the grooves cut from it) of every chamber at table
/// sample `i`: (outlet, inlet) per chamber index (G_0..G_{z-1}, N_0..N_{z-1}), and the
/// groups of chambers joined by the mesh passages wider than `joined` [m2], as a group
/// index per chamber. Read from the surface tables alone (no network).
fn chamber_groups(
    pump: &PumpDefinition,
    t: &gearpump::geometry::SurfaceTables,
    i: usize,
    joined: f64,
) -> (Vec<(f64, f64)>, Vec<usize>) {
    use gearpump::config::PortSide;
    let n = t.samples();
    let z = t.summary.teeth;
    let m = n / z;
    let at = |k: usize| (i + n - k * m) % n;
    let mut ports = Vec::with_capacity(2 * z);
    for ch in [&t.drive, &t.driven] {
        for k in 0..z {
            let j = at(k);
            let (mut out, mut inl) = (ch.outlet.area.values[j], ch.inlet.area.values[j]);
            for (g, table) in pump.grooves.iter().zip(&ch.grooves) {
                match g.port {
                    PortSide::Outlet => out += table.area.values[j],
                    PortSide::Inlet => inl += table.area.values[j],
                }
            }
            ports.push((out, inl));
        }
    }
    // Union-find over the mesh passages: G chamber k reaches chamber to_index + k of the
    // other gear, its table read at chamber k's phase.
    let mut root: Vec<usize> = (0..2 * z).collect();
    fn find(root: &mut [usize], a: usize) -> usize {
        let mut a = a;
        while root[a] != a {
            root[a] = root[root[a]];
            a = root[a];
        }
        a
    }
    let base = |g: gearpump::geometry::Gear| {
        if g == gearpump::geometry::Gear::Drive {
            0
        } else {
            z
        }
    };
    for c in &t.mesh {
        for k in 0..z {
            if c.orifice.area.values[at(k)] > joined {
                let (a, b) = (base(c.from) + k, base(c.to) + (c.to_index + k) % z);
                let (ra, rb) = (find(&mut root, a), find(&mut root, b));
                root[ra] = rb;
            }
        }
    }
    let groups = (0..2 * z).map(|c| find(&mut root, c)).collect();
    (ports, groups)
}

/// The kinematic delivery of the pump as its ports and grooves route it, from the surface
/// tables alone [m3/rad], per table interval (i - 1, i): every group of chambers joined
/// across the mesh (the single-flank pocket G_k + N_k+o while the backlash gap joins them)
/// sends its volume change to the port it is open to. With a stiff fluid and no leakage
/// that is what the pump delivers, whatever the groove design, provided no group is open
/// to both ports (a short circuit, whose flow the orifices set, not the kinematics) and
/// none is sealed while its volume changes; the counts of such intervals are returned with
/// the flow (the routing taken at both ends of the interval, averaged).
fn routed_kinematic_delivery(
    pump: &PumpDefinition,
    t: &gearpump::geometry::SurfaceTables,
    joined: f64,
) -> (Vec<f64>, usize, f64) {
    let n = t.samples();
    let z = t.summary.teeth;
    let m = n / z;
    let volume = |c: usize, i: usize| {
        let (ch, k) = if c < z {
            (&t.drive, c)
        } else {
            (&t.driven, c - z)
        };
        ch.volume.values[(i + n - k * m) % n]
    };
    let scale = t.drive.volume.max() - t.drive.volume.min();
    let (mut short_circuits, mut sealed_change) = (0, 0.0f64);
    let q = (0..n)
        .map(|i| {
            let before = (i + n - 1) % n;
            let mut delivered = 0.0;
            for end in [before, i] {
                let (ports, groups) = chamber_groups(pump, t, end, joined);
                for g in 0..2 * z {
                    let members: Vec<usize> = (0..2 * z).filter(|&c| groups[c] == g).collect();
                    if members.is_empty() {
                        continue;
                    }
                    let dv: f64 = members
                        .iter()
                        .map(|&c| volume(c, i) - volume(c, before))
                        .sum();
                    let out = members.iter().any(|&c| ports[c].0 > 0.0);
                    let inl = members.iter().any(|&c| ports[c].1 > 0.0);
                    match (out, inl) {
                        (true, false) => delivered -= 0.5 * dv,
                        (true, true) => short_circuits += 1,
                        (false, false) => sealed_change = sealed_change.max(dv.abs() / scale),
                        (false, true) => {}
                    }
                }
            }
            delivered / t.dphi
        })
        .collect();
    (q, short_circuits, sealed_change)
}

/// The analytic limit of the ripple: a spur pump with backlash (single-flank contact, the
/// pocket between two driving contacts joined across the coast-side gap), no leakage and a
/// stiff fluid, whose relief grooves vent each pocket to the outlet while it shrinks and to
/// the inlet while it grows, delivers the kinematic flow of the region ahead of the driving
/// contact, b omega (r_a^2 - r_w^2 - u^2) per gear pair, u the contact's distance from the
/// pitch point along the line of action, sweeping [-p_b / 2, p_b / 2] once per tooth: a
/// non-uniformity (p_b^2 / 4) / (r_a^2 - r_w^2 - p_b^2 / 12) and, u^2 being a periodic
/// parabola, harmonics of the tooth frequency k z of relative amplitude (p_b^2 / (k^2
/// pi^2)) / (r_a^2 - r_w^2 - p_b^2 / 12) (Manring & Kasaragadda 2003; the Fourier series of
/// x^2 on [-L, L]).
///
/// The grooves matter: the reference grooves are placed for the helical reference pump,
/// whose end sections reach their minimum 10.7 deg apart; on this spur pump with backlash
/// they join the outlet to the inlet through G chamber -> gap -> N chamber for 16.5 deg of
/// every 30 deg pitch, and the orifice flow of that short circuit, not the kinematics, sets
/// the ripple (measured at this fluid: non-uniformity 0.286, first three harmonics 2.1, 2.0
/// and 2.3 times the analytic, eta_v 0.908, the delivery 5.0 % below the kinematics;
/// against 0.1777, 1.00-1.04 times, 0.956 and -0.02 % with the grooves below). So the test
/// first checks from the tables that its grooves open no path (but at the pocket's
/// minimum, for one table interval per pitch) and seal no changing volume, then compares
/// the delivery of the network with the kinematic delivery routed by those grooves
/// (computed from the chamber volumes and port areas alone) and with the formula. The
/// non-uniformity, a max - min, also depends on the table step: at 0.125 deg it is 0.1818,
/// of which a zero-sum pair of samples at 23 deg into the pitch is +-0.35 % of the mean
/// (0.1783 without it); the harmonics do not move (1.004, 1.010, 1.037 times the analytic).
#[test]
fn a_spur_pump_without_leakage_delivers_the_kinematic_ripple() {
    let mut pump = PumpDefinition::reference();
    pump.gears.helix_angle_deg = 0.0;
    pump.gears.backlash_mm = 0.06;
    pump.housing.tip_gap_um = 0.0;
    pump.housing.lateral_gap_um = 0.0;
    pump.fluid.bulk_modulus_bar = 1e6;
    pump.fluid.bulk_modulus_pressure_coefficient = 0.0;
    pump.fluid.air_volume_fraction = 0.0;
    let parameters = ModelParameters::default();
    let m_n = pump.gears.normal_module_mm * 1e-3;
    // Passages across the mesh narrower than this do not join two chambers (the driving
    // contacts of the polygons leave up to 1e-3 m_n^2; the backlash gap is 0.09 m_n^2).
    let joined = 1e-2 * m_n * m_n;
    // The premise fails with the reference grooves: a path for 66 of the 120 intervals of
    // each pitch (1584 interval ends per revolution, both ends of each interval counted).
    let reference = gearpump::geometry::build_tables(&pump, parameters.table_step).unwrap();
    let (_, paths, _) = routed_kinematic_delivery(&pump, &reference, joined);
    eprintln!("reference grooves: outlet -> inlet path at {paths} interval ends per revolution");
    assert!(paths > 20 * pump.gears.teeth as usize, "{paths}");
    // Grooves for the spur section's single-flank pocket: the outlet grooves close, the
    // inlet grooves open, at the pocket's smallest volume (distances from a sweep in steps
    // of 0.02 m_n about the switching angle; at most one interval per pitch, at the
    // minimum, sees both grooves open, through areas of a few 1e-3 mm2).
    for g in pump.grooves.iter_mut() {
        g.distance_module = Some(match g.port {
            gearpump::config::PortSide::Outlet => 1.28,
            gearpump::config::PortSide::Inlet => 1.35,
        });
    }
    pump.validate().unwrap();
    let tables = Arc::new(gearpump::geometry::build_tables(&pump, parameters.table_step).unwrap());
    let pair = gearpump::geometry::layout(&pump).unwrap().pair;
    let (kin, short_circuits, sealed) = routed_kinematic_delivery(&pump, &tables, joined);
    let inputs = rig(100.0, 1000.0);
    let mut m = PumpModel::with_tables(&pump, tables.clone(), parameters, inputs).unwrap();
    m.run_to_periodic_steady_state(6, 1e-5).unwrap();
    let trace = m.last_revolution_trace();
    let q = &trace.delivery_flow;
    let n = tables.samples();
    // The routed kinematics on the trace's intervals, as a flow at the run's speed.
    let kin: Vec<f64> = trace
        .angle
        .iter()
        .map(|a| kin[((a / tables.dphi).round() as usize) % n] * inputs.omega)
        .collect();
    let (r_a, r_w, p_b) = (
        pair.tip_radius,
        pair.working_pitch_radius(),
        pair.base_pitch(),
    );
    let mean_square = r_a * r_a - r_w * r_w - p_b * p_b / 12.0;
    let formula = (p_b * p_b / 4.0) / mean_square;
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let z = pair.teeth;
    let (delta, delta_kin) = (
        gearpump::geometry::kinematics::nonuniformity(q),
        gearpump::geometry::kinematics::nonuniformity(&kin),
    );
    let harmonics: Vec<(f64, f64, f64)> = (1..=3)
        .map(|k| {
            let h =
                |v: &[f64]| gearpump::geometry::kinematics::harmonic_amplitude(v, k * z) / mean(v);
            let analytic = p_b * p_b / (k * k) as f64 / (PI * PI) / mean_square;
            (h(q), h(&kin), analytic)
        })
        .collect();
    let rms = (q
        .iter()
        .zip(&kin)
        .map(|(a, b)| (a - b).powi(2))
        .sum::<f64>()
        / n as f64)
        .sqrt()
        / mean(&kin);
    let worst = q
        .iter()
        .zip(&kin)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max)
        / mean(&kin);
    let rev = m.last_revolution().unwrap();
    eprintln!(
        "spur, backlash, no leakage, stiff, single-flank grooves: short-circuit intervals {short_circuits}, \
         sealed change {sealed:.2e} of the swing; eta_v {:.5}, peak {:.1} bar; non-uniformity {delta:.5}, \
         routed kinematics {delta_kin:.5}, formula {formula:.5}; flow against the kinematics: \
         rms {rms:.2e}, worst {worst:.2e} of the mean; mean {:e} against {:e}; \
         harmonics (model, kinematics, analytic) {harmonics:?}",
        rev.volumetric_efficiency,
        rev.max_chamber_pressure / 1e5,
        mean(q),
        mean(&kin)
    );
    let z = pair.teeth;
    assert!(
        short_circuits <= 2 * z,
        "{short_circuits} interval ends with a path"
    );
    assert!(
        sealed < 1e-6,
        "a sealed group changes its volume by {sealed:e} of the swing"
    );
    // The routed kinematics of the tables against the formula (a geometry oracle, no
    // network): measured +1.09 %; harmonics +0.27, +1.06, +2.4 %.
    assert!(
        (delta_kin / formula - 1.0).abs() < 0.015,
        "{delta_kin} against {formula}"
    );
    for (k, (_, hk, analytic), tol) in [
        (1, harmonics[0], 0.01),
        (2, harmonics[1], 0.015),
        (3, harmonics[2], 0.03),
    ] {
        assert!(
            (hk / analytic - 1.0).abs() < tol,
            "kinematic harmonic {k}: {hk} against {analytic}"
        );
    }
    // The network's delivery against the routed kinematics: measured rms 0.15 % and worst
    // 0.83 % of the mean (at the switching, where the closing groove throttles the pocket:
    // the peak pressure), mean -1.9e-4 (the compression dp / beta = 1e-4 and the pocket's
    // compression at the switching, returned to the inlet), non-uniformity +0.10 %,
    // harmonics +0.16, -0.18, +1.2 %; against the formula +1.19 %, +0.43, +0.88 %.
    assert!(rms < 3e-3, "rms {rms}");
    assert!((mean(q) / mean(&kin) - 1.0).abs() < 3e-4);
    assert!(
        (delta / delta_kin - 1.0).abs() < 0.01,
        "{delta} against {delta_kin}"
    );
    // Against the formula the two errors above add (their bounds: 1.5 % + 1 %): measured
    // +1.19 % and +1.56 % with two integrator versions, the max - min of the delivery
    // moving with where the steps fall at the pocket's pressure spike at the switching
    // (peak 1114 and 1055 bar); the harmonics below do not move with it.
    assert!(
        (delta / formula - 1.0).abs() < 0.02,
        "{delta} against {formula}"
    );
    for (k, (h, hk, analytic), tol) in [
        (1, harmonics[0], 0.01),
        (2, harmonics[1], 0.01),
        (3, harmonics[2], 0.03),
    ] {
        assert!(
            (h / hk - 1.0).abs() < tol,
            "harmonic {k}: {h} against the kinematics' {hk}"
        );
        assert!(
            (h / analytic - 1.0).abs() < tol + 0.01,
            "harmonic {k}: {h} against {analytic}"
        );
    }
}

/// The suction pressure loss (`dp_suction_mean`) of the analytic machine against the
/// orifice law evaluated here: a chamber of phase theta in (0, pi) grows at
/// omega dV sin(theta) / 2 through an inlet opening of area A0 sin(theta), so without
/// leakage every opening passes the same velocity u = omega dV / (2 A0) and loses the same
/// pressure, the root of u = C_d,max tanh(2 lambda / lambda_crit) s with s = sqrt(2 dp / rho)
/// and lambda = D_h s / nu (Eq. 2-4). At 1000 and 2000 rev/min (0.113 and 0.243 bar: the
/// law is between its laminar and turbulent limits here, the loss grows 2.15 times for
/// twice the speed, so a loss proportional to u or to u^2 fails) the loss is that root to
/// 0.1 % (measured 3e-5 and 1.7e-4). The outlet at 5 bar and no air: the decompression of
/// the smallest volume as it opens to the inlet dissipates < 0.3 % of the suction loss;
/// rtol 1e-8 keeps the chamber pressures' integration error (rtol x beta = 15 Pa) below
/// 0.2 % of it.
#[test]
fn suction_pressure_loss_is_the_orifice_law_of_the_analytic_machine() {
    let mut pump = PumpDefinition::reference();
    pump.housing.tip_gap_um = 0.0;
    pump.housing.lateral_gap_um = 0.0;
    pump.fluid.air_volume_fraction = 0.0;
    pump.fluid.dissolved_gas_mass_fraction = 0.0;
    pump.fluid.viscosity_pressure_coefficient_per_bar = 0.0;
    let parameters = ModelParameters {
        rtol: 1e-8,
        ..ModelParameters::default()
    };
    let (port_area, dh) = (2e-5, 2e-3); // of common::ideal_pump_tables
    let rho = pump.fluid.density_kg_m3;
    let nu = pump.fluid.viscosity_pa_s / rho;
    let (cd, lambda_crit) = (
        pump.orifice.discharge_coefficient_max,
        pump.orifice.critical_flow_number,
    );
    for rpm in [1000.0, 2000.0] {
        let inputs = rig(5.0, rpm);
        let mut m = model_with(&pump, inputs, parameters.clone());
        m.run_to_periodic_steady_state(6, 1e-6).unwrap();
        let loss = m.last_revolution().unwrap().suction_pressure_loss;
        let u = inputs.omega * DV / (2.0 * port_area);
        // u(s) = cd tanh(2 dh s / (nu lambda_crit)) s rises with s: bisection.
        let velocity = |s: f64| cd * (2.0 * dh * s / (nu * lambda_crit)).tanh() * s;
        let (mut lo, mut hi) = (0.0, 1e3);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if velocity(mid) < u {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let s = 0.5 * (lo + hi);
        let expected = rho * s * s / 2.0;
        eprintln!(
            "{rpm} rev/min: suction pressure loss {loss:.2} Pa, orifice law {expected:.2} Pa, \
             ratio {:.5}",
            loss / expected
        );
        assert!(
            (loss / expected - 1.0).abs() < 1e-3,
            "{loss} against {expected}"
        );
    }
}
