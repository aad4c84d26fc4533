//! The oil's temperature laws against published figures, the pump's leakage against
//! Poiseuille's law as the temperature moves the viscosity, and the wave speed of
//! DeliveryLine.fmu against the density and bulk-modulus laws.

mod common;

use gearpump::config::Fluid as FluidConfig;
use gearpump::fluid::Fluid;
use gearpump::geometry::build_tables;
use gearpump::model::{Inputs, ModelParameters, PumpModel, RevolutionStats};
use gearpump::PumpDefinition;
use std::f64::consts::TAU;
use std::sync::Arc;

const ZERO_C: f64 = 273.15;

/// ASTM D341 (D341-09 and later), written out here independently of `gearpump::viscosity`:
/// log10 log10 Z = A - B log10 T through two points, Z = nu + 0.7 + exp(-1.47 - 1.84 nu -
/// 0.51 nu^2), and back.
fn d341(t1: f64, nu1: f64, t2: f64, nu2: f64, t: f64) -> f64 {
    let z = |nu: f64| nu + 0.7 + (-1.47 - 1.84 * nu - 0.51 * nu * nu).exp();
    let (y1, y2) = (z(nu1).log10().log10(), z(nu2).log10().log10());
    let b = (y1 - y2) / (t2.log10() - t1.log10());
    let y = y1 - b * (t.log10() - t1.log10());
    let zt = 10f64.powf(10f64.powf(y));
    let x = zt - 0.7;
    x - (-0.7487 - 3.295 * x + 0.6119 * x * x - 0.3193 * x * x * x).exp()
}

/// Kinematic viscosity of the fluid of `config` at `t_c` deg C [mm2/s].
fn nu(config: &FluidConfig, t_c: f64) -> f64 {
    let f = Fluid::from_config(config).at_temperature(t_c + ZERO_C);
    f.mu_0 / f.rho_0 * 1e6
}

/// ISO VG 32, 46 and 68 of viscosity index 100: at 40 deg C their grade (ISO 3448), at
/// 100 deg C the viscosity that ASTM D2270 Table 1 gives the VI 100 oil of that 40 deg C
/// viscosity (H), interpolated by hand between the table's rows, and in between the
/// D341 line through both.
#[test]
fn iso_vg_oils_follow_d2270_and_d341() {
    // (grade, Y, H(Y), Y + 0.1, H(Y + 0.1)) from D2270-10 Table 1.
    let rows = [
        ("ISO VG 32", 32.0, 5.3, 31.40, 5.4, 32.37),
        ("ISO VG 46", 46.0, 6.7, 45.33, 6.8, 46.44),
        ("ISO VG 68", 68.0, 8.7, 67.64, 8.8, 68.79),
    ];
    for (grade, u, y0, h0, y1, h1) in rows {
        let config = FluidConfig {
            grade: Some(grade.to_string()),
            viscosity_pa_s: gearpump::config::TABLE4_VISCOSITY_PA_S,
            ..Default::default()
        };
        let nu40 = nu(&config, 40.0);
        assert!((nu40 / u - 1.0).abs() < 1e-12, "{grade}: {nu40} at 40 C");
        let published_100 = y0 + (u - h0) / (h1 - h0) * (y1 - y0);
        let nu100 = nu(&config, 100.0);
        eprintln!("{grade}: {nu100:.4} mm2/s at 100 C (D2270 Table 1: {published_100:.4})");
        assert!(
            (nu100 / published_100 - 1.0).abs() < 0.01,
            "{grade}: {nu100}"
        );
        for t in [0.0, 20.0, 60.0, 80.0] {
            let chart = d341(313.15, u, 373.15, published_100, t + ZERO_C);
            let model = nu(&config, t);
            eprintln!("{grade}: {model:.3} mm2/s at {t} C (D341 line: {chart:.3})");
            assert!(
                (model / chart - 1.0).abs() < 0.01,
                "{grade} at {t} C: {model}"
            );
        }
    }
}

/// The reference pump's oil at 40 deg C is the thesis's Table 4 state to the bit.
#[test]
fn the_reference_oil_at_40_c_is_table_4() {
    let pump = PumpDefinition::reference();
    let f = Fluid::from_config(&pump.fluid);
    assert_eq!((f.mu_0, f.rho_0, f.beta_0), (0.03763, 851.0, 1.1e9));
    assert_eq!(f.temperature, 313.15);
    let back = f.at_temperature(333.15).at_temperature(313.15);
    assert_eq!(
        (back.mu_0, back.rho_0, back.beta_0),
        (f.mu_0, f.rho_0, f.beta_0)
    );
    // 44.2 mm2/s at 40 C; colder is more viscous, denser and stiffer.
    assert!((f.mu_0 / f.rho_0 * 1e6 - 44.22).abs() < 0.01);
    let cold = f.at_temperature(273.15);
    assert!(cold.mu_0 > 5.0 * f.mu_0 && cold.rho_0 > f.rho_0 && cold.beta_0 > f.beta_0);
}

fn run_at(
    pump: &PumpDefinition,
    t_c: f64,
    p_in_bar: f64,
    p_out_bar: f64,
    revs: u64,
) -> RevolutionStats {
    model_at(pump, t_c, p_in_bar, p_out_bar, revs).0
}

fn model_at(
    pump: &PumpDefinition,
    t_c: f64,
    p_in_bar: f64,
    p_out_bar: f64,
    revs: u64,
) -> (RevolutionStats, PumpModel) {
    let mut pump = pump.clone();
    pump.fluid.temperature_c = t_c;
    let parameters = ModelParameters::default();
    let tables = Arc::new(build_tables(&pump, parameters.table_step).unwrap());
    let inputs = Inputs {
        p_inlet: p_in_bar * 1e5,
        p_outlet: p_out_bar * 1e5,
        omega: 1500.0 * TAU / 60.0,
    };
    let mut m = PumpModel::with_tables(&pump, tables, parameters, inputs).unwrap();
    m.run_to_periodic_steady_state(revs, 1e-4).unwrap();
    (m.last_revolution().unwrap().clone(), m)
}

/// The side and radial leakage of the model at six instants of a tooth period against
/// Poiseuille's law over the pump file's gaps at the model's own chamber pressures, with
/// the viscosity `mu` (`common::Gaps`, written for 40 deg C, scaled by mu_40 / mu):
/// (largest |model / Poiseuille - 1| of the side paths, of the radial paths).
fn per_path_against_poiseuille(m: &mut PumpModel, pump: &PumpDefinition, mu: f64) -> (f64, f64) {
    let mut gaps = common::Gaps::of(pump);
    let scale = pump.fluid.viscosity_pa_s / mu;
    gaps.side *= scale;
    gaps.radial *= scale;
    let period = m.last_revolution().unwrap().duration / gaps.teeth as f64;
    let t0 = m.time();
    let (mut side, mut radial) = (0.0f64, 0.0f64);
    for i in 1..=6 {
        let o = *m.step_to(t0 + i as f64 * period / 6.0).unwrap();
        let (s, r) = gaps.at(&m.chamber_pressures());
        side = side.max((o.side_leakage / s - 1.0).abs());
        radial = radial.max((o.radial_leakage / r - 1.0).abs());
    }
    (side, radial)
}

/// Inlet pressure of the leakage test \[bar\]: boosted so that the chambers fill at every
/// temperature.
const P_IN_BAR: f64 = 5.0;

/// eta_v at 20, 40, 60 and 80 deg C, 1500 rev/min and 200 bar against the Poiseuille gap
/// flows b h^3 dp / (12 mu l) at each viscosity.
///
/// The fluid is made stiff (and density and bulk modulus held at their 40 deg C values), so
/// that the compression of the delivered fluid is no loss and the leakage is all that
/// separates the flow from D n: Q_th - Q = Q_c + G / mu, with Q_c the tips' Couette flow
/// (viscosity-free) and G the gaps' Poiseuille conductance times the pressure difference.
/// Checked per path: at every temperature the side and radial leakage of the model are
/// Poiseuille's law at that viscosity over the pump file's gaps at the model's own chamber
/// pressures (`common::Gaps`, the oracle of tests/hydraulics_reference.rs at 40 deg C:
/// within 1e-3 and 1e-6; measured 1.5e-4 and 1.7e-9 at each temperature). Checked overall: the loss is linear in the fluidity 1/mu (fitted through 40 and 80 deg C, it
/// predicts 20 and 60 deg C within 5 % of the loss; measured 3.4 % and 0.6 %), and its slope G is within a factor 1.5 of the sum
/// computed here from the pump file (the teeth of each sealing arc in series, the radial
/// paths of the outlet chambers in parallel).
#[test]
fn the_leakage_follows_the_viscosity() {
    let mut pump = PumpDefinition::reference();
    pump.fluid.thermal_expansion_per_k = 0.0;
    pump.fluid.bulk_modulus_temperature_coefficient_per_k = 0.0;
    pump.fluid.bulk_modulus_bar = 1e6;
    pump.fluid.bulk_modulus_pressure_coefficient = 0.0;
    pump.fluid.air_volume_fraction = 1e-6;
    let temperatures = [20.0, 40.0, 60.0, 80.0];
    let mu: Vec<f64> = temperatures
        .iter()
        .map(|t| {
            Fluid::from_config(&pump.fluid)
                .at_temperature(t + ZERO_C)
                .mu_0
        })
        .collect();
    let stats: Vec<RevolutionStats> = temperatures
        .iter()
        .zip(&mu)
        .map(|(&t, &mu)| {
            let (stats, mut m) = model_at(&pump, t, P_IN_BAR, 200.0, 6);
            // Per path: the side and radial gaps are Poiseuille's law at each viscosity.
            let (side, radial) = per_path_against_poiseuille(&mut m, &pump, mu);
            eprintln!(
                "{t} C: side paths within {side:.1e}, radial within {radial:.1e} of Poiseuille"
            );
            assert!(
                side < 1e-3 && radial < 1e-6,
                "{t} C: side {side}, radial {radial}"
            );
            stats
        })
        .collect();
    let tables = build_tables(&pump, ModelParameters::default().table_step).unwrap();
    let q_th = tables.displacement_m3 * 1500.0 / 60.0;
    let loss = |s: &RevolutionStats| q_th - s.mean_delivery_flow;
    // Poiseuille conductance (times mu) of the gaps, from the pump file's geometry.
    let si = pump.si();
    let (h_tip, h_lat) = (si.housing.tip_gap, si.housing.lateral_gap);
    let lk = &tables.leakage;
    let b = tables.summary.face_width_m;
    let z = tables.summary.teeth as f64;
    // Per tooth between two chambers: its tip land and its two side faces (Eq. 6, 7).
    let tooth = b * h_tip.powi(3) / (12.0 * lk.tip_land_width)
        + 2.0 * lk.side_slices_width_over_length * h_lat.powi(3) / 12.0;
    // Teeth in series across the sealing arc of each gear: the chambers that are open to
    // neither port (directly or through a relief groove), plus one.
    let sealing_teeth = |gear: &gearpump::geometry::ChamberTables| {
        let n = gear.inlet.area.values.len();
        let open = |i: usize| {
            gear.inlet.area.values[i] > 0.0
                || gear.outlet.area.values[i] > 0.0
                || gear.grooves.iter().any(|g| g.area.values[i] > 0.0)
        };
        let closed = (0..n).filter(|&i| !open(i)).count() as f64;
        // The closed share of one chamber's revolution, in chambers.
        closed / n as f64 * z + 1.0
    };
    let dp = 200e5 - P_IN_BAR * 1e5;
    let arcs = [&tables.drive, &tables.driven].map(|g| tooth * dp / sealing_teeth(g));
    // Radial paths of the chambers at outlet pressure to the drain (Eq. 8).
    let radial = |gear: &gearpump::geometry::ChamberTables| {
        let n = gear.outlet.area.values.len();
        let open = (0..n).filter(|&i| gear.outlet.area.values[i] > 0.0).count() as f64;
        open / n as f64 * z * 2.0 * lk.radial_width_over_length * h_lat.powi(3) / 12.0
            * (200e5 - si.leakage.drain_pressure)
    };
    let poiseuille = arcs[0] + arcs[1] + radial(&tables.drive) + radial(&tables.driven);
    let couette = 2.0 * b * h_tip * 1500.0 / 60.0 * TAU * tables.summary.tip_radius_m / 2.0;
    // The model's loss against the fluidity: slope and intercept through 40 and 80 deg C.
    let (f40, f80) = (1.0 / mu[1], 1.0 / mu[3]);
    let slope = (loss(&stats[3]) - loss(&stats[1])) / (f80 - f40);
    let intercept = loss(&stats[1]) - slope * f40;
    for (k, &t) in temperatures.iter().enumerate() {
        let s = &stats[k];
        let line = intercept + slope / mu[k];
        eprintln!(
            "{t} C: mu {:.4} Pa s, eta_v {:.4}, loss {:.4} l/min (linear in 1/mu: {:.4}; \
             Couette {:.3} + Poiseuille sum {:.4} l/min)",
            mu[k],
            s.volumetric_efficiency,
            loss(s) * 6e4,
            line * 6e4,
            couette * 6e4,
            poiseuille / mu[k] * 6e4,
        );
        assert!(
            (loss(s) / line - 1.0).abs() < 0.05,
            "{t} C: {} vs {line}",
            loss(s)
        );
        assert!(s.mass_balance_error.abs() < 1e-6);
    }
    eprintln!(
        "loss = {:.4} l/min + {:.3e} m3/s Pa s / mu; Poiseuille sum {poiseuille:.3e} (ratio \
         {:.2}), Couette {:.4} l/min",
        intercept * 6e4,
        slope,
        slope / poiseuille,
        couette * 6e4
    );
    assert!(
        (slope / poiseuille).ln().abs() < 1.5f64.ln(),
        "{slope:e} vs {poiseuille:e}"
    );
    assert!(intercept > 0.0 && intercept < 2.0 * couette);
}

/// A cold start: ISO VG 46 at 0 deg C (some 10 x its 40 deg C viscosity) runs, and the
/// suction side's pressure drop is reported.
#[test]
fn a_cold_start_runs() {
    let mut pump = PumpDefinition::reference();
    pump.fluid.grade = Some("ISO VG 46".into());
    let s = run_at(&pump, 0.0, 1.12, 200.0, 4);
    let drop = 1.12e5 - s.min_chamber_pressure;
    eprintln!(
        "ISO VG 46 at 0 C: eta_v {:.4}, lowest chamber pressure {:.3} bar (suction-side drop \
         {:.3} bar), peak released gas {:.2e}",
        s.volumetric_efficiency,
        s.min_chamber_pressure / 1e5,
        drop / 1e5,
        s.max_released_gas_fraction
    );
    assert!(s.mass_balance_error.abs() < 1e-6);
    assert!(s.min_chamber_pressure > 0.0 && s.volumetric_efficiency < 1.0);
}

/// The Korteweg wave speed of the default line (1 m, 10 mm bore, 2 mm steel wall) with the
/// fluid at `t_c` deg C by the laws' constants, written out here: the density by the
/// thermal expansion alpha = 7e-4 1/K from 15 deg C through Table 4's 851 kg/m3 at 40 deg C,
/// the bulk modulus 11000 bar exp(-6.5e-3 (T - 40 C)).
fn korteweg_at(t_c: f64) -> f64 {
    let alpha = 7e-4;
    let rho_15 = 851.0 * (1.0 + alpha * 25.0);
    let rho = rho_15 / (1.0 + alpha * (t_c - 15.0));
    let beta = 1.1e9 * (-6.5e-3 * (t_c - 40.0)).exp();
    let (d, e, young) = (0.010, 0.002, 2.1e11);
    (beta / rho / (1.0 + beta * d / (young * e))).sqrt()
}

/// DeliveryLine.fmu's `fluid.T`: at 20, 40, 60 and 80 deg C set before initialisation, and
/// 80 deg C set while running after an initialisation at 20 deg C, the wave speed the line
/// reports is the one of the laws, and so is the wave's travel time: a flow step at the
/// pump end of a line at rest first reaches the far-end orifice L / a later (measured on a
/// 400-reach grid with 1 us communication steps: within 0.5 %; between 20 and 80 deg C the
/// speed changes by some 20 %).
#[test]
fn the_line_fmu_wave_speed_follows_the_temperature() {
    use fmi::fmi2::instance::{CoSimulation, Common};
    use gearpump::variables::line_vr;
    let imp: fmi::fmi2::import::Fmi2Import = fmi::import::from_path(common::line_fmu()).unwrap();
    let reaches = 400;
    let length = 1.0;
    // (temperature at initialisation, temperature while the wave travels) [deg C]
    let cases = [
        (20.0, 20.0),
        (40.0, 40.0),
        (60.0, 60.0),
        (80.0, 80.0),
        (20.0, 80.0),
    ];
    let mut speeds = Vec::new();
    for (k, &(t_init, t_run)) in cases.iter().enumerate() {
        let mut inst = imp
            .instantiate_cs(&format!("line{k}"), false, true)
            .unwrap();
        inst.setup_experiment(None, 0.0, None).unwrap();
        inst.set_integer(&[line_vr::REACHES], &[reaches]).unwrap();
        inst.set_real(
            &[line_vr::PUMP_Q, line_vr::TANK_P, line_vr::FLUID_T],
            &[0.0, 1e5, t_init + ZERO_C],
        )
        .unwrap();
        inst.enter_initialization_mode().unwrap();
        inst.exit_initialization_mode().unwrap();
        let mut a = [0.0; 2];
        inst.get_real(&[line_vr::WAVE_SPEED, line_vr::WAVE_SPEED_T], &mut a)
            .unwrap();
        let law_init = korteweg_at(t_init);
        assert!(
            (a[0] / law_init - 1.0).abs() < 1e-12,
            "{t_init} C: line.a {}",
            a[0]
        );
        assert!(
            (a[1] / law_init - 1.0).abs() < 1e-12,
            "{t_init} C: line.a_T {}",
            a[1]
        );
        if t_run != t_init {
            inst.set_real(&[line_vr::FLUID_T], &[t_run + ZERO_C])
                .unwrap();
            let mut a_t = [0.0];
            inst.get_real(&[line_vr::WAVE_SPEED_T], &mut a_t).unwrap();
            let mut a_0 = [0.0];
            inst.get_real(&[line_vr::WAVE_SPEED], &mut a_0).unwrap();
            assert!((a_t[0] / korteweg_at(t_run) - 1.0).abs() < 1e-12);
            // `line.a` is a fixed calculated parameter: that of initialisation.
            assert_eq!(a_0[0], a[0]);
        }
        let law = korteweg_at(t_run);
        let h = 1e-6;
        let (mut t, mut arrival) = (0.0, None);
        inst.set_real(&[line_vr::PUMP_Q], &[4e-4]).unwrap();
        while t < 3.0 * length / law {
            inst.do_step(t, h, true).unwrap();
            t += h;
            let mut q = [0.0];
            inst.get_real(&[line_vr::ORIFICE_Q], &mut q).unwrap();
            if q[0] > 0.0 {
                arrival = Some(t);
                break;
            }
        }
        let arrival = arrival.expect("the wave reached the far end");
        let measured = length / arrival;
        eprintln!(
            "fluid.T {t_init} -> {t_run} C: a = {measured:.2} m/s from the travel time, {law:.2} m/s by the laws"
        );
        assert!(
            (measured / law - 1.0).abs() < 5e-3,
            "{t_run} C: {measured} vs {law}"
        );
        speeds.push(law);
    }
    // The laws move the wave speed: 20 deg C against 80 deg C.
    assert!(speeds[0] / speeds[3] > 1.15, "{speeds:?}");
}
