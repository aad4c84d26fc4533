//! Identification of the Norton source from the full model (ISO 10767-1 simulated): at each
//! operating point, from the periodic steady state with the outlet held at constant
//! pressure,
//! * the mean flows and torque, and the source flow ripple Q_s(k z n), suction-flow and
//!   torque ripple: one revolution recorded at M samples uniform in time (and shaft angle),
//!   the flows averaged over each sample interval (quadrature states), their Fourier
//!   coefficients against the shaft angle corrected for that averaging exactly
//!   (a mean over [phi - d, phi] of e^{j m phi} is e^{j m phi} (1 - e^{-j m d}) / (j m d));
//! * the source admittance Y_s = 1 / Z_s at each k z n: two runs from the same saved state
//!   with the outlet pressure modulated by +a and by -a sin(k z (phi - phi_0)) (piecewise
//!   linear between the samples: its component at the frequency is a sinc^2(m d / 2)); the
//!   pump's own ripple, the same in both, cancels in their difference, and so do the even
//!   orders of the response; Y_s = -(dQ)/(dp) of the difference at k z n after one
//!   revolution of settling (the chambers carry no memory over a revolution: each is
//!   refilled from the inlet);
//! * a fit of Y_s = G + j omega C by least squares, with its residual.
//!
//! [`transmission_line_admittance`] is the same measurement with the outlet port as a
//! control volume coupled to a line (the full model's TLM outlet), for the check that the
//! two differ by the port volume's compliance.

use super::table::{
    pump_hash, CentreCheck, Harmonic, Identification, ImpedanceFit, ImpedanceSample, SourcePoint,
    SourceTable, INTERPOLATION, SCHEMA,
};
use crate::config::PumpDefinition;
use crate::fluid::Fluid;
use crate::geometry::SurfaceTables;
use crate::model::{Inputs, ModelError, ModelParameters, OutletCoupling, PumpModel};
use rayon::prelude::*;
use std::f64::consts::TAU;
use std::sync::Arc;
use thiserror::Error;

#[derive(Debug, Error)]
pub enum IdentifyError {
    #[error("operating point {rpm:.1} rev/min, {bar:.3} bar: {source}")]
    Model {
        rpm: f64,
        bar: f64,
        source: ModelError,
    },
    #[error(transparent)]
    Table(#[from] super::table::SourceError),
    #[error("{name} = {value} is out of range: {allowed}")]
    Setting {
        name: &'static str,
        value: f64,
        allowed: &'static str,
    },
}

/// How the identification runs.
#[derive(Debug, Clone)]
pub struct IdentifySettings {
    /// Inlet pressure, absolute \[Pa\].
    pub p_inlet: f64,
    /// Harmonics K of the tooth-passing frequency.
    pub harmonics: u32,
    pub model: ModelParameters,
    /// Largest number of revolutions to the periodic steady state and its tolerance
    /// (relative change of the mean delivery flow between two revolutions).
    pub steady_max_revolutions: u64,
    pub steady_tolerance: f64,
    /// Revolutions of each modulated run before its recorded revolution.
    pub settle_revolutions: u32,
    /// Modulation amplitude as a fraction of the pressure rise (bounded to [0.2, 2] bar).
    pub modulation_fraction: f64,
}

impl Default for IdentifySettings {
    fn default() -> Self {
        Self {
            p_inlet: 1.12e5,
            harmonics: 10,
            model: ModelParameters::default(),
            steady_max_revolutions: 40,
            steady_tolerance: 1e-5,
            settle_revolutions: 1,
            modulation_fraction: 0.01,
        }
    }
}

impl IdentifySettings {
    /// Samples per revolution for `teeth`: at least 16 per period of the highest harmonic
    /// and 1440 (so the sample-interval corrections and the aliases of the piecewise-linear
    /// modulation stay below 1 %).
    pub fn samples_per_revolution(&self, teeth: u32) -> usize {
        (16 * self.harmonics as usize * teeth as usize).max(1440)
    }

    fn modulation(&self, dp: f64) -> f64 {
        (self.modulation_fraction * dp).clamp(0.2e5, 2e5)
    }
}

/// One recorded stretch: at each sample (end of a step of 1/M revolution) the shaft angle,
/// the delivery and suction flow averaged over the step, the torque, the outlet pressure.
#[derive(Debug, Default)]
struct Record {
    phi: Vec<f64>,
    delivery: Vec<f64>,
    suction: Vec<f64>,
    torque: Vec<f64>,
    outlet: Vec<f64>,
}

/// (2/N) sum x_i e^{-j m phi_i}: the complex Fourier coefficient of harmonic m of the
/// revolution.
fn coefficient(phi: &[f64], x: &[f64], m: f64) -> [f64; 2] {
    let n = x.len() as f64;
    let (re, im) = phi.iter().zip(x).fold((0.0, 0.0), |(re, im), (&p, &v)| {
        let (s, c) = (m * p).sin_cos();
        (re + v * c, im - v * s)
    });
    [2.0 * re / n, 2.0 * im / n]
}

fn cdiv(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    let d = b[0] * b[0] + b[1] * b[1];
    [
        (a[0] * b[0] + a[1] * b[1]) / d,
        (a[1] * b[0] - a[0] * b[1]) / d,
    ]
}

/// The factor of a mean over the last sample interval d: (1 - e^{-j m d}) / (j m d).
fn window_factor(m: f64, d: f64) -> [f64; 2] {
    let x = m * d;
    cdiv([1.0 - x.cos(), x.sin()], [0.0, x])
}

/// What the outlet does over a record.
#[derive(Clone, Copy)]
enum Drive {
    /// Outlet pressure P + a sin(m (phi - phi_0)), piecewise linear between the samples.
    Pressure { p: f64, a: f64, m: f64 },
    /// Line wave variable c + a sin(m (phi - phi_0)) held over each sample step, impedance zc.
    Line { c: f64, zc: f64, a: f64, m: f64 },
}

/// Run `settle + 1` revolutions of M steps each from the present state, recording the last.
fn record(
    model: &mut PumpModel,
    omega: f64,
    p_inlet: f64,
    samples: usize,
    settle: u32,
    drive: Drive,
) -> Result<Record, ModelError> {
    let h = TAU / omega / samples as f64;
    let (t0, phi0) = (model.time(), model.outputs().shaft_angle);
    let total = (settle as usize + 1) * samples;
    let mut r = Record::default();
    for i in 1..=total {
        let t = t0 + i as f64 * h;
        let phase = omega * (t - t0);
        match drive {
            Drive::Pressure { p, a, m } => {
                let end = Inputs {
                    p_inlet,
                    p_outlet: p + a * (m * phase).sin(),
                    omega,
                };
                model.ramp_inputs(end, t)?;
            }
            Drive::Line { c, zc, a, m } => {
                // Held over the step: the value at its middle.
                let mid = omega * (t - 0.5 * h - t0);
                model.set_outlet_wave(c + a * (m * mid).sin(), zc)?;
            }
        }
        let out = *model.step_to(t)?;
        if i > total - samples {
            r.phi.push(phi0 + phase);
            r.delivery.push(out.delivery_flow_avg);
            r.suction.push(out.suction_flow_avg);
            r.torque.push(out.torque);
            r.outlet.push(out.outlet_pressure);
        }
    }
    Ok(r)
}

/// A model at the operating point, run to its periodic steady state.
fn steady_model(
    pump: &PumpDefinition,
    tables: Arc<SurfaceTables>,
    omega: f64,
    p_outlet: f64,
    settings: &IdentifySettings,
    coupling: OutletCoupling,
) -> Result<(PumpModel, crate::model::SteadyState), ModelError> {
    let mut parameters = settings.model.clone();
    parameters.outlet_coupling = coupling;
    let inputs = Inputs {
        p_inlet: settings.p_inlet,
        p_outlet,
        omega,
    };
    let mut model = PumpModel::with_tables(pump, tables, parameters, inputs)?;
    let steady = model
        .run_to_periodic_steady_state(settings.steady_max_revolutions, settings.steady_tolerance)?;
    Ok((model, steady))
}

/// The means and ripples of one recorded revolution at constant outlet pressure.
struct Blocked {
    delivery: f64,
    suction: f64,
    torque: f64,
    delivery_ripple: Vec<[f64; 2]>,
    suction_ripple: Vec<[f64; 2]>,
    torque_ripple: Vec<[f64; 2]>,
}

fn blocked(r: &Record, teeth: u32, harmonics: u32) -> Blocked {
    let n = r.phi.len() as f64;
    let d = TAU / n;
    let mean = |x: &[f64]| x.iter().sum::<f64>() / n;
    let mut b = Blocked {
        delivery: mean(&r.delivery),
        suction: mean(&r.suction),
        torque: mean(&r.torque),
        delivery_ripple: Vec::new(),
        suction_ripple: Vec::new(),
        torque_ripple: Vec::new(),
    };
    for k in 1..=harmonics {
        let m = (k * teeth) as f64;
        let w = window_factor(m, d);
        b.delivery_ripple
            .push(cdiv(coefficient(&r.phi, &r.delivery, m), w));
        b.suction_ripple
            .push(cdiv(coefficient(&r.phi, &r.suction, m), w));
        b.torque_ripple.push(coefficient(&r.phi, &r.torque, m));
    }
    b
}

fn harmonics_of(c: &[[f64; 2]], teeth: u32, omega: f64) -> Vec<Harmonic> {
    c.iter()
        .enumerate()
        .map(|(i, z)| {
            let k = i as u32 + 1;
            Harmonic {
                k,
                frequency_hz: (k * teeth) as f64 * omega / TAU,
                amplitude: z[0].hypot(z[1]),
                phase_rad: z[1].atan2(z[0]),
            }
        })
        .collect()
}

/// Least-squares fit of Y = G + j omega C to admittances `y` at angular frequencies `w`:
/// (G, C, RMS relative residual). Real and imaginary parts separate: G = mean Re Y,
/// C = sum w Im Y / sum w^2.
pub fn fit_admittance(w: &[f64], y: &[[f64; 2]]) -> (f64, f64, f64) {
    let n = y.len().max(1) as f64;
    let g = y.iter().map(|v| v[0]).sum::<f64>() / n;
    let c =
        w.iter().zip(y).map(|(w, v)| w * v[1]).sum::<f64>() / w.iter().map(|w| w * w).sum::<f64>();
    (g, c, admittance_residual(w, y, g, c))
}

/// RMS over the frequencies of |G + j w C - Y| / |Y|.
pub fn admittance_residual(w: &[f64], y: &[[f64; 2]], g: f64, c: f64) -> f64 {
    let n = y.len().max(1) as f64;
    (w.iter()
        .zip(y)
        .map(|(w, v)| {
            let (dr, di) = (g - v[0], w * c - v[1]);
            (dr * dr + di * di) / (v[0] * v[0] + v[1] * v[1])
        })
        .sum::<f64>()
        / n)
        .sqrt()
}

/// The source admittance Y_s(k z n), k = 1..K, of the model `model` at its steady state
/// (outlet prescribed at `p_outlet`), by the two-phase modulation; `tick` after each run.
fn admittance(
    model: &mut PumpModel,
    omega: f64,
    p_outlet: f64,
    settings: &IdentifySettings,
    tick: &(dyn Fn() + Sync),
) -> Result<Vec<[f64; 2]>, ModelError> {
    let teeth = model.tables().summary.teeth as u32;
    let samples = settings.samples_per_revolution(teeth);
    let d = TAU / samples as f64;
    let a = settings.modulation(p_outlet - settings.p_inlet);
    let saved = model.save_state();
    let mut y = Vec::new();
    for k in 1..=settings.harmonics {
        let m = (k * teeth) as f64;
        let mut runs = Vec::new();
        for sign in [1.0, -1.0] {
            model.restore_state(&saved)?;
            let drive = Drive::Pressure {
                p: p_outlet,
                a: sign * a,
                m,
            };
            runs.push(record(
                model,
                omega,
                settings.p_inlet,
                samples,
                settings.settle_revolutions,
                drive,
            )?);
            tick();
        }
        let dq: Vec<f64> = runs[0]
            .delivery
            .iter()
            .zip(&runs[1].delivery)
            .map(|(a, b)| a - b)
            .collect();
        let dp: Vec<f64> = runs[0]
            .outlet
            .iter()
            .zip(&runs[1].outlet)
            .map(|(a, b)| a - b)
            .collect();
        let q = cdiv(coefficient(&runs[0].phi, &dq, m), window_factor(m, d));
        let sinc = (0.5 * m * d).sin() / (0.5 * m * d);
        let p = coefficient(&runs[0].phi, &dp, m);
        let p = [p[0] * sinc * sinc, p[1] * sinc * sinc];
        let yk = cdiv(q, p);
        y.push([-yk[0], -yk[1]]);
    }
    model.restore_state(&saved)?;
    Ok(y)
}

/// The admittance seen at the outlet interface with the port as a control volume coupled
/// to a line of impedance `zc` (the full model's TLM outlet), at k z n for k = 1..K, from
/// the port pressure at the samples and the flow into the line over each sample step (the
/// line's wave variable modulated in two phases): Y = -(dQ_line)/(dp_port), which holds the port volume's
/// compliance besides the source's. The mean port pressure is set near `p_outlet` by the
/// wave variable c = p_outlet - zc Q, Q the kinematic flow times 0.95.
pub fn transmission_line_admittance(
    pump: &PumpDefinition,
    tables: Arc<SurfaceTables>,
    omega: f64,
    p_outlet: f64,
    zc: f64,
    settings: &IdentifySettings,
) -> Result<Vec<[f64; 2]>, IdentifyError> {
    let err = |source| IdentifyError::Model {
        rpm: omega * 60.0 / TAU,
        bar: p_outlet / 1e5,
        source,
    };
    let teeth = tables.summary.teeth as u32;
    let q = 0.95 * tables.displacement_m3 * omega / TAU;
    let c = p_outlet - zc * q;
    let mut parameters = settings.model.clone();
    parameters.outlet_coupling = OutletCoupling::TransmissionLine;
    let inputs = Inputs {
        p_inlet: settings.p_inlet,
        p_outlet,
        omega,
    };
    let mut model = PumpModel::with_tables(pump, tables, parameters, inputs).map_err(err)?;
    model.set_outlet_wave(c, zc).map_err(err)?;
    model
        .run_to_periodic_steady_state(settings.steady_max_revolutions, settings.steady_tolerance)
        .map_err(err)?;
    let samples = settings.samples_per_revolution(teeth);
    let a = settings.modulation(p_outlet - settings.p_inlet);
    let saved = model.save_state();
    let mut y = Vec::new();
    for k in 1..=settings.harmonics {
        let m = (k * teeth) as f64;
        let mut runs = Vec::new();
        for sign in [1.0, -1.0] {
            model.restore_state(&saved).map_err(err)?;
            let drive = Drive::Line {
                c,
                zc,
                a: sign * a,
                m,
            };
            runs.push(
                record(
                    &mut model,
                    omega,
                    settings.p_inlet,
                    samples,
                    settings.settle_revolutions,
                    drive,
                )
                .map_err(err)?,
            );
        }
        let diff = |f: fn(&Record) -> &Vec<f64>| -> Vec<f64> {
            f(&runs[0])
                .iter()
                .zip(f(&runs[1]))
                .map(|(a, b)| a - b)
                .collect()
        };
        // The flow into the line from its step means (the delivered-volume quadrature),
        // the port pressure from its samples (smooth).
        let dq = cdiv(
            coefficient(&runs[0].phi, &diff(|r| &r.delivery), m),
            window_factor(m, TAU / samples as f64),
        );
        let dp = coefficient(&runs[0].phi, &diff(|r| &r.outlet), m);
        let yk = cdiv(dq, dp);
        y.push([-yk[0], -yk[1]]);
    }
    Ok(y)
}

/// Compliance of the outlet port volume at pressure `p`: V rho'(p) / rho(p) [m3/Pa].
pub fn port_compliance(pump: &PumpDefinition, p: f64) -> f64 {
    let fluid = Fluid::from_config(&pump.fluid);
    let d = fluid.density(p);
    pump.ports.si().outlet_volume * d.drho_dp / d.rho
}

/// One node: everything but the static conductance and its residual (set by the grid).
pub fn identify_point(
    pump: &PumpDefinition,
    tables: Arc<SurfaceTables>,
    omega: f64,
    p_outlet: f64,
    settings: &IdentifySettings,
    tick: &(dyn Fn() + Sync),
) -> Result<SourcePoint, IdentifyError> {
    let err = |source| IdentifyError::Model {
        rpm: omega * 60.0 / TAU,
        bar: p_outlet / 1e5,
        source,
    };
    let teeth = tables.summary.teeth as u32;
    let displacement = tables.displacement_m3;
    let (mut model, steady) = steady_model(
        pump,
        tables,
        omega,
        p_outlet,
        settings,
        OutletCoupling::Pressure,
    )
    .map_err(err)?;
    tick();
    let samples = settings.samples_per_revolution(teeth);
    let saved = model.save_state();
    let drive = Drive::Pressure {
        p: p_outlet,
        a: 0.0,
        m: 0.0,
    };
    let r = record(&mut model, omega, settings.p_inlet, samples, 0, drive).map_err(err)?;
    model.restore_state(&saved).map_err(err)?;
    tick();
    let b = blocked(&r, teeth, settings.harmonics);
    let y = admittance(&mut model, omega, p_outlet, settings, tick).map_err(err)?;
    let w: Vec<f64> = (1..=settings.harmonics)
        .map(|k| (k * teeth) as f64 * omega)
        .collect();
    let (g, c, residual) = fit_admittance(&w, &y);
    let dp = p_outlet - settings.p_inlet;
    Ok(SourcePoint {
        speed_rad_s: omega,
        p_outlet_pa: p_outlet,
        pressure_rise_pa: dp,
        delivery_flow_m3_s: b.delivery,
        suction_flow_m3_s: b.suction,
        torque_n_m: b.torque,
        volumetric_efficiency: b.delivery / (displacement * omega / TAU),
        hydromechanical_efficiency: dp * displacement / (TAU * b.torque),
        delivery_ripple: harmonics_of(&b.delivery_ripple, teeth, omega),
        suction_ripple: harmonics_of(&b.suction_ripple, teeth, omega),
        torque_ripple: harmonics_of(&b.torque_ripple, teeth, omega),
        impedance: y
            .iter()
            .zip(&w)
            .enumerate()
            .map(|(i, (v, w))| {
                let z = cdiv([1.0, 0.0], *v);
                ImpedanceSample {
                    k: i as u32 + 1,
                    frequency_hz: w / TAU,
                    re: z[0],
                    im: z[1],
                }
            })
            .collect(),
        fit: ImpedanceFit {
            conductance: g,
            compliance: c,
            residual,
            static_conductance: g,
            residual_static_g: residual,
        },
        port_compliance: port_compliance(pump, p_outlet),
        steady_revolutions: steady.revolutions,
        steady_converged: steady.converged,
    })
}

/// The mean delivery flow, torque and largest delivery-ripple amplitude of the full model
/// at a point (steady state, one recorded revolution).
pub fn full_means(
    pump: &PumpDefinition,
    tables: Arc<SurfaceTables>,
    omega: f64,
    p_outlet: f64,
    settings: &IdentifySettings,
) -> Result<(f64, f64, Vec<[f64; 2]>), IdentifyError> {
    let err = |source| IdentifyError::Model {
        rpm: omega * 60.0 / TAU,
        bar: p_outlet / 1e5,
        source,
    };
    let teeth = tables.summary.teeth as u32;
    let (mut model, _) = steady_model(
        pump,
        tables,
        omega,
        p_outlet,
        settings,
        OutletCoupling::Pressure,
    )
    .map_err(err)?;
    let samples = settings.samples_per_revolution(teeth);
    let drive = Drive::Pressure {
        p: p_outlet,
        a: 0.0,
        m: 0.0,
    };
    let r = record(&mut model, omega, settings.p_inlet, samples, 0, drive).map_err(err)?;
    let b = blocked(&r, teeth, settings.harmonics);
    Ok((b.delivery, b.torque, b.delivery_ripple))
}

/// Work units of [`identify_grid`] for a progress bar: per node 2 + 2 K, per cell centre 1.
pub fn grid_work(
    speeds: usize,
    pressures: usize,
    settings: &IdentifySettings,
    centres: bool,
) -> u64 {
    let nodes = (speeds * pressures) as u64 * (2 + 2 * settings.harmonics as u64);
    let cells = if centres {
        (speeds.saturating_sub(1) * pressures.saturating_sub(1)) as u64
    } else {
        0
    };
    nodes + cells
}

/// The whole table over `speeds` [rad/s] x `p_outlets` (absolute \[Pa\]), nodes in
/// parallel (rayon); with `centres`, the interpolation is checked against the full model
/// at every cell centre. `tick` is called once per work unit ([`grid_work`]).
pub fn identify_grid(
    pump: &PumpDefinition,
    tables: Arc<SurfaceTables>,
    speeds: &[f64],
    p_outlets: &[f64],
    settings: &IdentifySettings,
    centres: bool,
    tick: &(dyn Fn() + Sync),
) -> Result<SourceTable, IdentifyError> {
    if !(1..=50).contains(&settings.harmonics) {
        return Err(IdentifyError::Setting {
            name: "--harmonics",
            value: settings.harmonics as f64,
            allowed: "1 to 50",
        });
    }
    let mut speeds = speeds.to_vec();
    let mut p_outlets = p_outlets.to_vec();
    speeds.sort_by(f64::total_cmp);
    p_outlets.sort_by(f64::total_cmp);
    speeds.dedup();
    p_outlets.dedup();
    for &p in &p_outlets {
        if p.is_nan() || p <= settings.p_inlet {
            return Err(IdentifyError::Setting {
                name: "--pressures",
                value: p / 1e5,
                allowed: "outlet pressures above the inlet pressure [bar, absolute]",
            });
        }
    }
    let nodes: Vec<(f64, f64)> = speeds
        .iter()
        .flat_map(|&w| p_outlets.iter().map(move |&p| (w, p)))
        .collect();
    let points = nodes
        .par_iter()
        .map(|&(w, p)| identify_point(pump, tables.clone(), w, p, settings, tick))
        .collect::<Result<Vec<_>, _>>()?;
    let samples = settings.samples_per_revolution(tables.summary.teeth as u32);
    let table = SourceTable {
        schema: SCHEMA.to_string(),
        pump_hash: pump_hash(pump),
        teeth: tables.summary.teeth as u32,
        displacement_m3: tables.displacement_m3,
        outlet_port_volume_m3: pump.ports.si().outlet_volume,
        p_inlet_pa: settings.p_inlet,
        harmonics: settings.harmonics,
        speeds_rad_s: Vec::new(),
        pressure_rises_pa: Vec::new(),
        points,
        interpolation: INTERPOLATION.to_string(),
        centre_checks: Vec::new(),
        identification: Identification {
            rtol: settings.model.rtol,
            table_step_rad: settings.model.table_step,
            samples_per_revolution: samples,
            settle_revolutions: settings.settle_revolutions,
            record_revolutions: 1,
            modulation_fraction: settings.modulation_fraction,
        },
    };
    let mut table = finish_table(table)?;
    let np = p_outlets.len();
    if centres && speeds.len() > 1 && np > 1 {
        let cells: Vec<(f64, f64)> = speeds
            .windows(2)
            .flat_map(|w| {
                let p = &p_outlets;
                (0..np - 1).map(move |j| (0.5 * (w[0] + w[1]), 0.5 * (p[j] + p[j + 1])))
            })
            .collect();
        let checks = cells
            .par_iter()
            .map(|&(w, p)| {
                let (q, t, ripple) = full_means(pump, tables.clone(), w, p, settings)?;
                tick();
                Ok((w, p, q, t, ripple))
            })
            .collect::<Result<Vec<_>, IdentifyError>>()?;
        for (w, p, q, t, ripple) in checks {
            let dp = p - settings.p_inlet;
            let at = table.at(w, dp)?;
            let amp = |c: &[[f64; 2]]| -> (usize, f64) {
                c.iter()
                    .enumerate()
                    .map(|(i, z)| (i, z[0].hypot(z[1])))
                    .fold((0, 0.0), |a, b| if b.1 > a.1 { b } else { a })
            };
            let (largest, full_amp) = amp(&ripple);
            let z = at.delivery_ripple[largest];
            table.centre_checks.push(CentreCheck {
                speed_rad_s: w,
                pressure_rise_pa: dp,
                delivery_flow_error: at.delivery_flow / q - 1.0,
                torque_error: at.torque / t - 1.0,
                ripple_error: z[0].hypot(z[1]) / full_amp - 1.0,
            });
        }
    }
    table.validate("the identified table")?;
    Ok(table)
}

/// Complete a table from its points (in any order, from one run or merged from several):
/// sorted speed-major, the axes taken from the points, the static conductance of every node
/// from its neighbours in pressure and the residual of the fit with it; checked.
pub fn finish_table(mut table: SourceTable) -> Result<SourceTable, IdentifyError> {
    let points = &mut table.points;
    points.sort_by(|a, b| {
        a.speed_rad_s
            .total_cmp(&b.speed_rad_s)
            .then(a.pressure_rise_pa.total_cmp(&b.pressure_rise_pa))
    });
    let axis = |f: fn(&SourcePoint) -> f64| {
        let mut v: Vec<f64> = points.iter().map(f).collect();
        v.sort_by(f64::total_cmp);
        v.dedup_by(|a, b| (*a - *b).abs() <= 1e-9 * b.abs().max(1.0));
        v
    };
    table.speeds_rad_s = axis(|p| p.speed_rad_s);
    table.pressure_rises_pa = axis(|p| p.pressure_rise_pa);
    let np = table.pressure_rises_pa.len();
    let ns = table.speeds_rad_s.len();
    if points.len() != np * ns {
        return Err(super::table::SourceError::Invalid {
            file: "the merged table".into(),
            reason: format!(
                "{} points do not fill the grid of {ns} speeds x {np} pressure rises",
                points.len()
            ),
        }
        .into());
    }
    for i in 0..ns {
        for j in 0..np {
            let g = if np < 2 {
                points[i * np + j].fit.conductance
            } else {
                let (a, b) = (j.saturating_sub(1), (j + 1).min(np - 1));
                let (pa, pb) = (&points[i * np + a], &points[i * np + b]);
                -(pb.delivery_flow_m3_s - pa.delivery_flow_m3_s)
                    / (pb.pressure_rise_pa - pa.pressure_rise_pa)
            };
            let point = &mut points[i * np + j];
            let w: Vec<f64> = point
                .impedance
                .iter()
                .map(|z| z.frequency_hz * TAU)
                .collect();
            let y: Vec<[f64; 2]> = point
                .impedance
                .iter()
                .map(|z| cdiv([1.0, 0.0], [z.re, z.im]))
                .collect();
            point.fit.static_conductance = g;
            point.fit.residual_static_g = admittance_residual(&w, &y, g, point.fit.compliance);
        }
    }
    table.validate("the identified table")?;
    Ok(table)
}
