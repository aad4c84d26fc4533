//! The thesis's test rig (IV.4.2) simulated directly in Rust: the pump delivering into a
//! rigid duct that ends in a fixed orifice, with a pressure tap near the pump.
//!
//! Coupling: transmission-line modelling (TLM). Every line time step dt = L / (N a), the
//! line gives the wave variable c and impedance Zc of its pump end; the pump, built with
//! its outlet port as a control volume (`OutletCoupling::TransmissionLine`), integrates over
//! dt with p_port = c + Zc Q; the line then takes the pump's delivery flow averaged over the
//! step. The line's wave travel time is one step, so the exchange is exact in the TLM
//! sense and stable whatever the pump's own step sizes.
//!
//! The pump side is the full model ([`run_rig`]) or the Norton source of a source table
//! ([`run_rig_norton`]), through the same coupling loop.

use crate::config::PumpDefinition;
use crate::geometry::SurfaceTables;
use crate::line::{spectral_peaks, DeliveryLine, FarEnd, LineError, LineParams};
use crate::model::{Inputs, ModelError, ModelParameters, OutletCoupling, PumpModel};
use crate::source::{NortonSource, OutletStep, SourceError, SourceTable};
use serde::Serialize;
use std::f64::consts::TAU;
use std::sync::Arc;
use thiserror::Error;

#[derive(Debug, Error)]
pub enum RigError {
    #[error(transparent)]
    Model(#[from] ModelError),
    #[error(transparent)]
    Source(#[from] SourceError),
    #[error(transparent)]
    Line(#[from] LineError),
    #[error("rig: `{field}` = {value} is out of range: {allowed}")]
    OutOfRange {
        field: &'static str,
        value: f64,
        allowed: &'static str,
    },
}

/// The rig's operating point and settings, SI.
#[derive(Debug, Clone)]
pub struct RigSettings {
    /// Shaft speed [rad/s].
    pub omega: f64,
    /// Inlet pressure, absolute \[Pa\].
    pub p_inlet: f64,
    /// Pressure downstream of the orifice, absolute \[Pa\].
    pub p_tank: f64,
    /// The delivery line (its far end is the orifice).
    pub line: LineParams,
    /// Revolutions run before recording (the line and pump settle).
    pub settle_revolutions: u32,
    /// Revolutions recorded for the ripple analysis.
    pub record_revolutions: u32,
    pub model: ModelParameters,
}

/// What the rig reports.
#[derive(Debug, Clone, Serialize)]
pub struct RigResult {
    /// Mean pressure at the pump's outlet over the recorded revolutions \[Pa\].
    pub mean_delivery_pressure: f64,
    /// Mean delivery flow [m3/s].
    pub mean_flow: f64,
    /// Mean pressure at the tap \[Pa\].
    pub mean_tap_pressure: f64,
    /// Peak-to-peak tap pressure over the recorded revolutions \[Pa\].
    pub tap_ripple_peak_to_peak: f64,
    /// Fundamental of the tap-pressure ripple: its lowest spectral peak with at least 10 %
    /// of the strongest peak's amplitude \[Hz\].
    pub ripple_fundamental: f64,
    /// Tooth-passing frequency z n \[Hz\].
    pub tooth_passing_frequency: f64,
    /// Amplitudes of the tap pressure at 1..5 times the tooth-passing frequency \[Pa\].
    pub harmonics: [f64; 5],
    /// Recorded tap pressure: time \[s\] and pressure \[Pa\].
    pub time: Vec<f64>,
    pub tap_pressure: Vec<f64>,
    /// Line time step \[s\] (the coupling step).
    pub coupling_step: f64,
    pub wall_time_s: f64,
    /// Simulated time \[s\].
    pub simulated_time: f64,
    /// The line as simulated (fluid properties at the operating point, see [`rig_line`])
    /// and its initial steady flow [m3/s]: the DeliveryLine.fmu parameters of this rig.
    pub line: LineParams,
    pub initial_flow: f64,
}

/// Pressure upstream of a turbulent orifice passing `q` (Q = Cd A sqrt(2 dp / rho)).
pub fn orifice_upstream_pressure(
    q: f64,
    diameter: f64,
    cd: f64,
    rho: f64,
    p_downstream: f64,
) -> f64 {
    let area = std::f64::consts::PI * diameter * diameter / 4.0;
    let v = q / (cd * area);
    p_downstream + 0.5 * rho * v * v
}

/// Amplitude of `x` at frequency `f` \[Hz\] by a direct Fourier sum over the samples
/// (`time`, `x`), about the mean `mean`. Exact for a sinusoid that is periodic in a window
/// of uniformly spaced samples (the rig records whole revolutions).
pub fn harmonic_amplitude(time: &[f64], x: &[f64], mean: f64, f: f64) -> f64 {
    let w = TAU * f;
    let (re, im) = time.iter().zip(x).fold((0.0, 0.0), |(re, im), (&t, &p)| {
        (
            re + (p - mean) * (w * t).cos(),
            im - (p - mean) * (w * t).sin(),
        )
    });
    2.0 * (re * re + im * im).sqrt() / x.len() as f64
}

/// The rig's line and its initial flow: `settings.line` with the orifice far end, no
/// lumped pump-end volume (the pump's outlet port is that volume), and the fluid's
/// properties (pump definition) at the orifice pressure of the pump's kinematic flow
/// (times 0.95, a guess of the volumetric efficiency), which is also the initial flow.
pub fn rig_line(
    pump: &PumpDefinition,
    tables: &SurfaceTables,
    settings: &RigSettings,
) -> (LineParams, f64) {
    let mut line_params = settings.line.clone();
    line_params.far_end = FarEnd::Orifice;
    line_params.pump_end_volume_m3 = 0.0;
    let fluid = crate::fluid::Fluid::from_config(&pump.fluid);
    let q_guess = tables.displacement_m3 * settings.omega / TAU * 0.95;
    let p_guess = orifice_upstream_pressure(
        q_guess,
        line_params.orifice_diameter_m,
        line_params.discharge_coefficient,
        fluid.rho_0,
        settings.p_tank,
    );
    line_params.bulk_modulus_pa = fluid.bulk_modulus(p_guess);
    line_params.density_kg_m3 = fluid.density(p_guess).rho;
    line_params.viscosity_pa_s = fluid.viscosity(p_guess);
    (line_params, q_guess)
}

/// Run the pump coupled to the line.
pub fn run_rig(
    pump: &PumpDefinition,
    tables: Arc<SurfaceTables>,
    settings: &RigSettings,
) -> Result<RigResult, RigError> {
    check_settings(settings)?;
    let (line_params, q_guess) = rig_line(pump, &tables, settings);
    let line = DeliveryLine::new(line_params.clone())?;
    let mut parameters = settings.model.clone();
    parameters.outlet_coupling = OutletCoupling::TransmissionLine;
    let mut model: Option<PumpModel> = None;
    let teeth = tables.summary.teeth;
    couple(line, q_guess, teeth, settings, |t, p_start, wave| {
        let model = match model.as_mut() {
            Some(m) => m,
            None => {
                let inputs = Inputs {
                    p_inlet: settings.p_inlet,
                    p_outlet: p_start,
                    omega: settings.omega,
                };
                model.insert(PumpModel::with_tables(
                    pump,
                    tables.clone(),
                    parameters.clone(),
                    inputs,
                )?)
            }
        };
        model.set_outlet_wave(wave.c, wave.zc)?;
        Ok(model.step_to(t)?.delivery_flow_avg)
    })
}

/// The rig with the pump as the Norton source of a source table (`ripple` false: the
/// `mean` level), its outlet port the table's port compliance behind the line's wave.
pub fn run_rig_norton(
    pump: &PumpDefinition,
    tables: Arc<SurfaceTables>,
    table: Arc<SourceTable>,
    ripple: bool,
    settings: &RigSettings,
) -> Result<RigResult, RigError> {
    check_settings(settings)?;
    let (line_params, q_guess) = rig_line(pump, &tables, settings);
    let line = DeliveryLine::new(line_params.clone())?;
    let mut source: Option<(NortonSource, f64)> = None;
    couple(
        line,
        q_guess,
        table.teeth as usize,
        settings,
        |t, p_start, wave| {
            let (source, time) = match source.as_mut() {
                Some(s) => s,
                None => source.insert((
                    NortonSource::new(
                        table.clone(),
                        ripple,
                        settings.p_inlet,
                        p_start,
                        settings.omega,
                    )?,
                    0.0,
                )),
            };
            let h = t - *time;
            *time = t;
            let outlet = OutletStep::Line {
                c: wave.c,
                zc: wave.zc,
            };
            Ok(source
                .step(h, settings.omega, settings.p_inlet, outlet)?
                .delivery_flow_avg)
        },
    )
}

fn check_settings(settings: &RigSettings) -> Result<(), RigError> {
    if !(settings.omega > 0.0 && settings.omega <= 2000.0) {
        return Err(RigError::OutOfRange {
            field: "speed",
            value: settings.omega,
            allowed: "(0, 2000] rad/s",
        });
    }
    if settings.record_revolutions == 0 {
        return Err(RigError::OutOfRange {
            field: "record_revolutions",
            value: 0.0,
            allowed: "at least 1",
        });
    }
    Ok(())
}

/// Complex amplitude (re, im) of `x` at frequency `f` \[Hz\] against cos(2 pi f t), by a
/// direct Fourier sum about the mean `mean`: x ~ mean + re cos(w t) - im sin(w t).
pub fn harmonic_phasor(time: &[f64], x: &[f64], mean: f64, f: f64) -> [f64; 2] {
    let w = TAU * f;
    let (re, im) = time.iter().zip(x).fold((0.0, 0.0), |(re, im), (&t, &p)| {
        (
            re + (p - mean) * (w * t).cos(),
            im + (p - mean) * (w * t).sin(),
        )
    });
    let n = x.len() as f64;
    [2.0 * re / n, 2.0 * im / n]
}

/// The coupling loop: every line step dt, the pump side `step(t_end, p_start, wave)` (the
/// line's pump-end pressure at the start, for the first call) returns its delivery flow
/// averaged over the step, and the line takes it. Both start near the operating point (the
/// line at its steady state with the kinematic flow `q_guess` through the orifice).
fn couple(
    mut line: DeliveryLine,
    q_guess: f64,
    teeth: usize,
    settings: &RigSettings,
    mut step: impl FnMut(f64, f64, crate::line::WaveVariables) -> Result<f64, RigError>,
) -> Result<RigResult, RigError> {
    let start = std::time::Instant::now();
    let line_params = line.params().clone();
    line.set_steady_state(q_guess, settings.p_tank)?;
    let p_start = line.pump_end_pressure();
    let dt = line.time_step();
    let period = TAU / settings.omega;
    let settle_steps = (settings.settle_revolutions as f64 * period / dt).round() as usize;
    let record_steps = (settings.record_revolutions as f64 * period / dt).round() as usize;
    let mut time = Vec::with_capacity(record_steps);
    let mut tap = Vec::with_capacity(record_steps);
    let (mut sum_p, mut sum_q) = (0.0, 0.0);
    let mut t = 0.0;
    for k in 0..settle_steps + record_steps {
        let wave = line.pump_end_wave();
        t = (k + 1) as f64 * dt;
        let q = step(t, p_start, wave)?;
        line.step(q, settings.p_tank)?;
        if k >= settle_steps {
            time.push(t);
            tap.push(line.tap_pressure());
            sum_p += line.pump_end_pressure();
            sum_q += q;
        }
    }
    let n = tap.len() as f64;
    let mean_tap = tap.iter().sum::<f64>() / n;
    let (lo, hi) = tap
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &p| {
            (a.min(p), b.max(p))
        });
    let tooth = teeth as f64 * settings.omega / TAU;
    // Amplitude at frequency f by a direct Fourier sum over the record (a whole number of
    // revolutions, so every tooth-passing harmonic is periodic in the window).
    let amplitude = |f: f64| harmonic_amplitude(&time, &tap, mean_tap, f);
    let mut harmonics = [0.0; 5];
    for (k, h) in harmonics.iter_mut().enumerate() {
        *h = amplitude(tooth * (k + 1) as f64);
    }
    // The ripple's fundamental: the lowest spectral peak carrying at least a tenth of the
    // strongest one's amplitude (a higher harmonic can be the strongest, when it falls near
    // a resonance of the line).
    let centred: Vec<f64> = tap.iter().map(|p| p - mean_tap).collect();
    let peaks: Vec<(f64, f64)> = spectral_peaks(&centred, dt, 40)
        .into_iter()
        .map(|f| (f, amplitude(f)))
        .collect();
    let strongest = peaks.iter().map(|p| p.1).fold(0.0, f64::max);
    let fundamental = peaks
        .iter()
        .find(|p| p.1 >= 0.1 * strongest)
        .map_or(f64::NAN, |p| p.0);
    Ok(RigResult {
        mean_delivery_pressure: sum_p / n,
        mean_flow: sum_q / n,
        mean_tap_pressure: mean_tap,
        tap_ripple_peak_to_peak: hi - lo,
        ripple_fundamental: fundamental,
        tooth_passing_frequency: tooth,
        harmonics,
        time,
        tap_pressure: tap,
        coupling_step: dt,
        wall_time_s: start.elapsed().as_secs_f64(),
        simulated_time: t,
        line: line_params,
        initial_flow: q_guess,
    })
}
