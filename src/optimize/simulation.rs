//! One design simulated: its surface tables built, the constraints checked, and
//! `PumpModel` run to periodic steady state at each operating point; the objective of the
//! simulation stage from the results.
//!
//! Objective (dimensionless; the reference design scores the sum of the weights), the mean
//! over the operating points of
//!
//! ```text
//! w_peak (p_max,G / p_max,G,ref + p_max,N / p_max,N,ref) / 2     peak chamber pressure
//! + w_ripple  delta / delta_ref                                 flow non-uniformity
//! + w_cav     max(0, p_cav - p_min) / max(0, p_cav - p_min,ref) pressure below p_cav
//! + w_leak    (1 - eta_v) / (1 - eta_v,ref)                     loss of volumetric eff.
//! ```
//!
//! p_max,G and p_max,N: the highest pressure of a G and of an N chamber over the last
//! revolution (chamber G0 and N0 every table step: at steady state every chamber of a gear
//! repeats chamber 0's history one pitch later); delta = (max - min) / mean of the delivery
//! flow; p_min the lowest chamber pressure; eta_v delivered volume over the tables'
//! displacement. The cavitation threshold p_cav defaults to the fluid's gas saturation
//! pressure (`fluid.dissolved_gas_reference_pressure_bar`, where gas starts to come out of
//! solution); when the reference stays above it the deficit is scaled by p_cav itself.
//! Peak pressure and non-uniformity are the thesis's aims (V.2, Table 8); the leakage term
//! keeps the mean flow from being traded for them.

use super::constraints::{short_circuit, PlateLimits, ShortCircuit};
use super::parametrisation::Design;
use super::OptimizeError;
use crate::config::PumpDefinition;
use crate::geometry::{build_tables, SurfaceTables};
use crate::model::{Inputs, ModelParameters, PumpModel};
use rayon::prelude::*;
use std::f64::consts::TAU;
use std::sync::Arc;

/// An operating point `rev/min:bar` (outlet pressure, absolute).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OperatingPoint {
    pub speed_rpm: f64,
    pub p_out_bar: f64,
}

/// Parse `--points`: `1500:200,2200:240` (rev/min : outlet bar absolute).
pub fn parse_points(s: &str) -> Result<Vec<OperatingPoint>, OptimizeError> {
    let bad = |v: &str| OptimizeError::Option {
        field: "--points".into(),
        value: v.to_string(),
        allowed: "a comma-separated list of SPEED:P_OUT, speed 50 to 10000 rev/min, outlet \
                  pressure 2 to 400 bar absolute (e.g. 1500:200,2200:240)"
            .into(),
    };
    let points: Vec<OperatingPoint> = s
        .split(',')
        .map(|item| {
            let (a, b) = item.trim().split_once(':').ok_or_else(|| bad(item))?;
            let speed_rpm: f64 = a.trim().parse().map_err(|_| bad(item))?;
            let p_out_bar: f64 = b.trim().parse().map_err(|_| bad(item))?;
            let ok = (50.0..=10000.0).contains(&speed_rpm) && (2.0..=400.0).contains(&p_out_bar);
            ok.then_some(OperatingPoint {
                speed_rpm,
                p_out_bar,
            })
            .ok_or_else(|| bad(item))
        })
        .collect::<Result<_, _>>()?;
    if points.is_empty() || points.len() > 8 {
        return Err(bad(s));
    }
    Ok(points)
}

/// Weights of the simulated objective (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimulationWeights {
    pub peak: f64,
    pub nonuniformity: f64,
    pub cavitation: f64,
    pub leakage: f64,
}

impl Default for SimulationWeights {
    fn default() -> Self {
        SimulationWeights {
            peak: 1.0,
            nonuniformity: 1.0,
            cavitation: 0.25,
            leakage: 1.0,
        }
    }
}

/// How each design is simulated and judged.
#[derive(Debug, Clone, PartialEq)]
pub struct SimulationSettings {
    pub points: Vec<OperatingPoint>,
    /// Inlet pressure, absolute \[bar\].
    pub p_in_bar: f64,
    /// Model settings (table step, tolerance), the same for every design.
    pub parameters: ModelParameters,
    pub max_revolutions: u64,
    pub steady_tolerance: f64,
    /// Cavitation threshold \[Pa\]; `None`: the fluid's gas saturation pressure.
    pub cavitation_pressure: Option<f64>,
    pub weights: SimulationWeights,
    /// Longest allowed outlet -> inlet path \[rad\] (0: none at any table angle).
    pub max_overlap: f64,
}

impl Default for SimulationSettings {
    /// `gearpump simulate`'s defaults at 1500 rev/min, 1.12 -> 200 bar.
    fn default() -> Self {
        SimulationSettings {
            points: vec![OperatingPoint {
                speed_rpm: 1500.0,
                p_out_bar: 200.0,
            }],
            p_in_bar: 1.12,
            parameters: ModelParameters::default(),
            max_revolutions: 30,
            steady_tolerance: 1e-4,
            cavitation_pressure: None,
            weights: SimulationWeights::default(),
            max_overlap: 0.0,
        }
    }
}

/// The simulated figures of one design at one operating point (last revolution).
#[derive(Debug, Clone, PartialEq)]
pub struct PointMetrics {
    pub point: OperatingPoint,
    /// Mean delivery flow [m3/s].
    pub mean_flow: f64,
    pub volumetric_efficiency: f64,
    pub flow_nonuniformity: f64,
    /// Highest pressure of a G chamber and of an N chamber \[Pa\].
    pub peak_pressure: [f64; 2],
    /// Lowest chamber pressure \[Pa\].
    pub min_pressure: f64,
    pub revolutions: u64,
    pub converged: bool,
    /// Shaft angle within the revolution \[rad\], pressure of G0 and N0 \[Pa\], delivery flow
    /// [m3/s], every table step of the last revolution.
    pub angle: Vec<f64>,
    pub pressure: [Vec<f64>; 2],
    pub delivery_flow: Vec<f64>,
}

/// A design judged.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// Grooves beyond the plate or into a shaft bore by this much \[m_n\] (not simulated).
    OutsidePlate(f64),
    /// An outlet -> inlet path longer than allowed (not simulated).
    ShortCircuit(ShortCircuit),
    /// The tables could not be built or a run failed.
    Failed(String),
    Simulated {
        short_circuit: ShortCircuit,
        points: Vec<PointMetrics>,
    },
}

/// The pump, its plate limits and the settings: what every evaluation shares.
pub struct Evaluator {
    pub pump: PumpDefinition,
    pub limits: PlateLimits,
    pub settings: SimulationSettings,
    /// Cavitation threshold in use \[Pa\].
    pub cavitation_pressure: f64,
}

impl Evaluator {
    pub fn new(pump: &PumpDefinition, settings: SimulationSettings) -> Result<Self, OptimizeError> {
        settings
            .parameters
            .validate()
            .map_err(|e| OptimizeError::NoDesign(e.to_string()))?;
        let tables = build_tables(pump, settings.parameters.table_step)?;
        let cavitation_pressure = settings
            .cavitation_pressure
            .unwrap_or(pump.fluid.dissolved_gas_reference_pressure_bar * 1e5);
        Ok(Evaluator {
            limits: PlateLimits::new(pump, &tables),
            pump: pump.clone(),
            settings,
            cavitation_pressure,
        })
    }

    /// Check `design` and, when admissible, simulate it at every point (in parallel).
    pub fn evaluate(&self, design: &Design) -> Outcome {
        let v = self.limits.violation(design);
        if v > 0.0 {
            return Outcome::OutsidePlate(v);
        }
        self.simulate_if(design, true)
    }

    /// Whether `design` meets the constraints (tables built, nothing simulated).
    pub fn admissible(&self, design: &Design) -> bool {
        if self.limits.violation(design) > 0.0 {
            return false;
        }
        let pump = design.apply(&self.pump);
        match build_tables(&pump, self.settings.parameters.table_step) {
            Ok(t) => short_circuit(&pump, &t).longest <= self.settings.max_overlap + 0.5 * t.dphi,
            Err(_) => false,
        }
    }

    /// Simulate `design` whatever its constraints (the reference of a comparison); its
    /// short circuit is reported in the outcome.
    pub fn simulate(&self, design: &Design) -> Outcome {
        self.simulate_if(design, false)
    }

    fn simulate_if(&self, design: &Design, constrained: bool) -> Outcome {
        let pump = design.apply(&self.pump);
        let tables = match build_tables(&pump, self.settings.parameters.table_step) {
            Ok(t) => Arc::new(t),
            Err(e) => return Outcome::Failed(e.to_string()),
        };
        let sc = short_circuit(&pump, &tables);
        // Half a table step of slack: the span is counted in whole steps.
        if constrained && sc.longest > self.settings.max_overlap + 0.5 * tables.dphi {
            return Outcome::ShortCircuit(sc);
        }
        let runs: Result<Vec<PointMetrics>, String> = self
            .settings
            .points
            .par_iter()
            .map(|p| self.run_point(&pump, tables.clone(), *p))
            .collect();
        match runs {
            Ok(points) => Outcome::Simulated {
                short_circuit: sc,
                points,
            },
            Err(e) => Outcome::Failed(e),
        }
    }

    fn run_point(
        &self,
        pump: &PumpDefinition,
        tables: Arc<SurfaceTables>,
        point: OperatingPoint,
    ) -> Result<PointMetrics, String> {
        let s = &self.settings;
        let inputs = Inputs {
            p_inlet: s.p_in_bar * 1e5,
            p_outlet: point.p_out_bar * 1e5,
            omega: point.speed_rpm * TAU / 60.0,
        };
        let mut model = PumpModel::with_tables(pump, tables, s.parameters.clone(), inputs)
            .map_err(|e| e.to_string())?;
        let steady = model
            .run_to_periodic_steady_state(s.max_revolutions.max(2), s.steady_tolerance)
            .map_err(|e| e.to_string())?;
        let rev = model
            .last_revolution()
            .ok_or("no revolution was completed")?
            .clone();
        let trace = model.last_revolution_trace();
        let peak = |v: &[f64]| v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        Ok(PointMetrics {
            point,
            mean_flow: rev.mean_delivery_flow,
            volumetric_efficiency: rev.volumetric_efficiency,
            flow_nonuniformity: rev.flow_nonuniformity,
            peak_pressure: [
                peak(&trace.chamber_pressure),
                peak(&trace.driven_chamber_pressure),
            ],
            min_pressure: rev.min_chamber_pressure,
            revolutions: steady.revolutions,
            converged: steady.converged,
            angle: trace.angle.clone(),
            pressure: [
                trace.chamber_pressure.clone(),
                trace.driven_chamber_pressure.clone(),
            ],
            delivery_flow: trace.delivery_flow.clone(),
        })
    }

    /// The objective of `points` against the reference design's `reference` (module docs).
    pub fn objective(&self, points: &[PointMetrics], reference: &[PointMetrics]) -> f64 {
        let w = &self.settings.weights;
        let p_cav = self.cavitation_pressure;
        let sum: f64 = points
            .iter()
            .zip(reference)
            .map(|(x, r)| {
                let peak = 0.5
                    * (x.peak_pressure[0] / r.peak_pressure[0]
                        + x.peak_pressure[1] / r.peak_pressure[1]);
                let ripple = x.flow_nonuniformity / r.flow_nonuniformity;
                let deficit = |p: f64| (p_cav - p).max(0.0);
                let scale = if deficit(r.min_pressure) > 0.0 {
                    deficit(r.min_pressure)
                } else {
                    p_cav
                };
                let cav = deficit(x.min_pressure) / scale;
                let leak =
                    (1.0 - x.volumetric_efficiency) / (1.0 - r.volumetric_efficiency).max(1e-6);
                w.peak * peak + w.nonuniformity * ripple + w.cavitation * cav + w.leakage * leak
            })
            .sum();
        sum / points.len() as f64
    }
}
