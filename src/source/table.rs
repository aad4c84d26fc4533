//! The source table (`source.json`): the pump as a Norton source at each node of a grid of
//! shaft speed and pressure rise, and its interpolation between the nodes.
//!
//! Interpolation scheme (one place, used by the FMU's `source` and `mean` levels and by the
//! cell-centre check of `gearpump source`): bilinear in shaft speed omega and pressure rise
//! dp = p_out - p_in over the cell that holds the point, of
//! * the mean delivery flow, suction flow and torque, the fitted source compliance and the
//!   outlet port's compliance;
//! * the complex flow-ripple coefficients divided by the speed (Q_k / omega: the kinematic
//!   ripple is a volume per shaft angle, so this quotient varies little with speed), then
//!   multiplied by the speed of the point;
//! * the complex torque-ripple coefficients as they are.
//!
//! The source conductance at a point is the slope of the interpolated mean delivery flow in
//! dp, G = -dQ_mean/ddp (within a cell the bilinear form is linear in dp, so G is exact for
//! it). A point outside the grid is refused with the range ([`SourceError::OutOfRange`]),
//! never extrapolated.

use crate::config::PumpDefinition;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use thiserror::Error;

/// Name and version of the `source.json` schema.
pub const SCHEMA: &str = "gearpump-source/1";

/// How far the inlet pressure of a use may be from the identification's \[Pa\]: the table
/// holds one inlet pressure (filling and cavitation depend on it), so another one is an
/// extrapolation that is refused.
pub const INLET_PRESSURE_TOLERANCE: f64 = 5e3;

#[derive(Debug, Error, Clone, PartialEq)]
pub enum SourceError {
    #[error(
        "{name} = {value:.6e} {unit} is outside the source table's range [{lo:.6e}, {hi:.6e}] \
         {unit} (the table is never extrapolated: identify a wider grid with `gearpump source`)"
    )]
    OutOfRange {
        name: &'static str,
        value: f64,
        lo: f64,
        hi: f64,
        unit: &'static str,
    },
    #[error("source table `{file}`: {reason}")]
    Invalid { file: String, reason: String },
}

/// One harmonic of a ripple: x(phi) = mean + sum_k amplitude cos(k z phi + phase), phi the
/// driving-shaft angle \[rad\] of the model (0 at the start of a run).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Harmonic {
    /// Order k of the tooth-passing frequency.
    pub k: u32,
    /// k z n \[Hz\] at the node's speed.
    pub frequency_hz: f64,
    /// Amplitude, in the unit of the quantity (m3/s or N m).
    pub amplitude: f64,
    /// Phase \[rad\] against k z phi.
    pub phase_rad: f64,
}

impl Harmonic {
    /// The complex coefficient amplitude e^{j phase}.
    pub fn complex(&self) -> [f64; 2] {
        [
            self.amplitude * self.phase_rad.cos(),
            self.amplitude * self.phase_rad.sin(),
        ]
    }
}

/// The source impedance at one frequency: Z_s = -dp_out / dQ_delivery [Pa s/m3].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ImpedanceSample {
    pub k: u32,
    pub frequency_hz: f64,
    pub re: f64,
    pub im: f64,
}

impl ImpedanceSample {
    pub fn magnitude(&self) -> f64 {
        self.re.hypot(self.im)
    }
}

/// The fit of Y_s = 1 / Z_s = G + j omega C over the identified frequencies.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ImpedanceFit {
    /// Leakage conductance G [m3/(s Pa)] of the least-squares fit.
    pub conductance: f64,
    /// Source compliance C [m3/Pa] of the least-squares fit.
    pub compliance: f64,
    /// RMS over the frequencies of |Y_fit - Y| / |Y| [-].
    pub residual: f64,
    /// The static conductance, -d(mean delivery flow)/d(pressure rise) between the
    /// neighbouring nodes [m3/(s Pa)] (the fit's G on a single-pressure grid): what the
    /// Norton evaluator uses with the fitted C (the least-squares C does not depend on G).
    pub static_conductance: f64,
    /// RMS of |Y - (G_static + j omega C)| / |Y| [-].
    pub residual_static_g: f64,
}

/// One node of the grid.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SourcePoint {
    /// Shaft speed [rad/s].
    pub speed_rad_s: f64,
    /// Outlet pressure, absolute \[Pa\], and the pressure rise p_out - p_in \[Pa\].
    pub p_outlet_pa: f64,
    pub pressure_rise_pa: f64,
    /// Mean delivery flow (outlet density) and suction flow (inlet density) [m3/s].
    pub delivery_flow_m3_s: f64,
    pub suction_flow_m3_s: f64,
    /// Mean shaft torque [N m].
    pub torque_n_m: f64,
    /// Volumetric efficiency Q_mean / (D n) and hydromechanical efficiency dp D / (2 pi T).
    pub volumetric_efficiency: f64,
    pub hydromechanical_efficiency: f64,
    /// Source flow ripple with the outlet held at constant pressure [m3/s].
    pub delivery_ripple: Vec<Harmonic>,
    /// Suction-flow ripple [m3/s] and torque ripple [N m] at the same condition.
    pub suction_ripple: Vec<Harmonic>,
    pub torque_ripple: Vec<Harmonic>,
    /// Source impedance at the ripple's frequencies (outlet-pressure modulation).
    pub impedance: Vec<ImpedanceSample>,
    pub fit: ImpedanceFit,
    /// Compliance of the outlet port volume at the node's pressure, V rho'/rho [m3/Pa]:
    /// what the transmission-line boundary adds to the source compliance (the full model's
    /// port control volume).
    pub port_compliance: f64,
    /// Revolutions run to the periodic steady state, and whether it converged.
    pub steady_revolutions: u64,
    pub steady_converged: bool,
}

/// The relative error of the interpolation at one cell centre, against a full-model run
/// there.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CentreCheck {
    pub speed_rad_s: f64,
    pub pressure_rise_pa: f64,
    /// (interpolated - full) / full of the mean delivery flow and the mean torque [-].
    pub delivery_flow_error: f64,
    pub torque_error: f64,
    /// Of the amplitude of the largest delivery-ripple harmonic [-].
    pub ripple_error: f64,
}

/// How the table was identified.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Identification {
    /// Relative tolerance and table step of the full model \[-\], \[rad\].
    pub rtol: f64,
    pub table_step_rad: f64,
    /// Samples per revolution of the records (uniform in time at constant speed).
    pub samples_per_revolution: usize,
    /// Revolutions before each modulated record and recorded.
    pub settle_revolutions: u32,
    pub record_revolutions: u32,
    /// Amplitude of the outlet-pressure modulation, as a fraction of the pressure rise
    /// (bounded to [0.2, 2] bar) [-].
    pub modulation_fraction: f64,
}

/// The whole table (`source.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SourceTable {
    pub schema: String,
    /// "sha256:" and the SHA-256 of the pump definition's canonical TOML ([`pump_hash`]).
    pub pump_hash: String,
    pub teeth: u32,
    /// Displacement of the surface tables [m3/rev].
    pub displacement_m3: f64,
    /// Outlet port volume \[m3\].
    pub outlet_port_volume_m3: f64,
    /// Inlet pressure of the identification, absolute \[Pa\].
    pub p_inlet_pa: f64,
    /// Number of harmonics K of each ripple.
    pub harmonics: u32,
    /// The grid axes, ascending: shaft speed [rad/s] and pressure rise \[Pa\].
    pub speeds_rad_s: Vec<f64>,
    pub pressure_rises_pa: Vec<f64>,
    /// The nodes, speed-major: `points[i * pressure_rises.len() + j]`.
    pub points: Vec<SourcePoint>,
    /// The interpolation scheme, in words.
    pub interpolation: String,
    /// The interpolation's error at the cell centres (empty for a single cell-less axis).
    #[serde(default)]
    pub centre_checks: Vec<CentreCheck>,
    pub identification: Identification,
}

/// The interpolation scheme, as written into every table.
pub const INTERPOLATION: &str = "bilinear in shaft speed and pressure rise over the cell \
holding the point: mean flows, mean torque, compliances; flow-ripple coefficients (complex) \
divided by the speed, then times the speed; torque-ripple coefficients (complex); source \
conductance = -d(mean delivery flow)/d(pressure rise) of the bilinear form";

/// "sha256:<hex>" of the pump definition's canonical TOML text.
pub fn pump_hash(pump: &PumpDefinition) -> String {
    let digest = Sha256::digest(pump.to_toml_string().as_bytes());
    let mut s = String::from("sha256:");
    for b in digest {
        s.push_str(&format!("{b:02x}"));
    }
    s
}

/// The table interpolated at one operating point (SI), complex coefficients as [re, im].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SourceAt {
    pub delivery_flow: f64,
    pub suction_flow: f64,
    pub torque: f64,
    /// -d(delivery flow)/dp [m3/(s Pa)].
    pub conductance: f64,
    /// Source compliance of the fit [m3/Pa].
    pub compliance: f64,
    pub port_compliance: f64,
    pub delivery_ripple: Vec<[f64; 2]>,
    pub suction_ripple: Vec<[f64; 2]>,
    pub torque_ripple: Vec<[f64; 2]>,
}

impl SourceTable {
    /// Read and check a table file.
    pub fn from_file(path: &std::path::Path) -> Result<Self, SourceError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| SourceError::Invalid {
            file: file.clone(),
            reason: format!("cannot read it: {e}"),
        })?;
        Self::from_json(&text, &file)
    }

    /// Parse and check a table (`file` names it in messages).
    pub fn from_json(text: &str, file: &str) -> Result<Self, SourceError> {
        let table: Self = serde_json::from_str(text).map_err(|e| SourceError::Invalid {
            file: file.to_string(),
            reason: format!("not a source table: {e}"),
        })?;
        table.validate(file)?;
        Ok(table)
    }

    /// Check the structure: schema, ascending axes, a node for each pair, K harmonics each.
    pub fn validate(&self, file: &str) -> Result<(), SourceError> {
        let bad = |reason: String| {
            Err(SourceError::Invalid {
                file: file.to_string(),
                reason,
            })
        };
        if self.schema != SCHEMA {
            return bad(format!(
                "schema `{}` (this build reads `{SCHEMA}`)",
                self.schema
            ));
        }
        for (name, axis) in [
            ("speeds_rad_s", &self.speeds_rad_s),
            ("pressure_rises_pa", &self.pressure_rises_pa),
        ] {
            if axis.is_empty()
                || axis
                    .windows(2)
                    .any(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater))
            {
                return bad(format!("`{name}` must be non-empty and strictly ascending"));
            }
            if axis.iter().any(|v| !v.is_finite()) {
                return bad(format!("`{name}` holds a value that is not finite"));
            }
        }
        let n = self.speeds_rad_s.len() * self.pressure_rises_pa.len();
        if self.points.len() != n {
            return bad(format!(
                "{} points for a grid of {} speeds x {} pressures",
                self.points.len(),
                self.speeds_rad_s.len(),
                self.pressure_rises_pa.len()
            ));
        }
        let k = self.harmonics as usize;
        for (i, p) in self.points.iter().enumerate() {
            if p.delivery_ripple.len() != k
                || p.suction_ripple.len() != k
                || p.torque_ripple.len() != k
            {
                return bad(format!("point {i}: not {k} harmonics in each ripple"));
            }
            let sp = self.speeds_rad_s[i / self.pressure_rises_pa.len()];
            let dp = self.pressure_rises_pa[i % self.pressure_rises_pa.len()];
            if (p.speed_rad_s - sp).abs() > 1e-9 * sp || (p.pressure_rise_pa - dp).abs() > 1e-6 {
                return bad(format!("point {i} is not at its grid node"));
            }
        }
        Ok(())
    }

    /// The speed range [rad/s] and the pressure-rise range \[Pa\].
    pub fn speed_range(&self) -> (f64, f64) {
        range(&self.speeds_rad_s)
    }
    pub fn pressure_rise_range(&self) -> (f64, f64) {
        range(&self.pressure_rises_pa)
    }

    /// Refuse a point outside the grid.
    pub fn check(&self, omega: f64, dp: f64) -> Result<(), SourceError> {
        let (lo, hi) = self.speed_range();
        if !(omega >= lo * (1.0 - 1e-12) && omega <= hi * (1.0 + 1e-12)) {
            return Err(SourceError::OutOfRange {
                name: "shaft speed shaft.w",
                value: omega,
                lo,
                hi,
                unit: "rad/s",
            });
        }
        let (lo, hi) = self.pressure_rise_range();
        let slack = 1e-9 * hi.abs().max(1.0);
        if !(dp >= lo - slack && dp <= hi + slack) {
            return Err(SourceError::OutOfRange {
                name: "pressure rise p_outlet - p_inlet",
                value: dp,
                lo,
                hi,
                unit: "Pa",
            });
        }
        Ok(())
    }

    /// Refuse an inlet pressure other than the identification's.
    pub fn check_inlet(&self, p_inlet: f64) -> Result<(), SourceError> {
        let (lo, hi) = (
            self.p_inlet_pa - INLET_PRESSURE_TOLERANCE,
            self.p_inlet_pa + INLET_PRESSURE_TOLERANCE,
        );
        if !(p_inlet >= lo && p_inlet <= hi) {
            return Err(SourceError::OutOfRange {
                name: "inlet pressure inlet.p",
                value: p_inlet,
                lo,
                hi,
                unit: "Pa",
            });
        }
        Ok(())
    }

    fn point(&self, i: usize, j: usize) -> &SourcePoint {
        &self.points[i * self.pressure_rises_pa.len() + j]
    }

    /// The table at (omega, dp), refused outside the grid.
    pub fn at(&self, omega: f64, dp: f64) -> Result<SourceAt, SourceError> {
        self.check(omega, dp)?;
        let (i, s) = cell(&self.speeds_rad_s, omega);
        let (j, r) = cell(&self.pressure_rises_pa, dp);
        let ni = (i + 1).min(self.speeds_rad_s.len() - 1);
        let nj = (j + 1).min(self.pressure_rises_pa.len() - 1);
        let corners = [
            (self.point(i, j), (1.0 - s) * (1.0 - r)),
            (self.point(ni, j), s * (1.0 - r)),
            (self.point(i, nj), (1.0 - s) * r),
            (self.point(ni, nj), s * r),
        ];
        let mix = |f: &dyn Fn(&SourcePoint) -> f64| corners.iter().map(|(p, w)| w * f(p)).sum();
        // Slope in dp of the bilinear delivery flow at this speed.
        let width = self.pressure_rises_pa[nj] - self.pressure_rises_pa[j];
        let conductance = if width > 0.0 {
            let q = |jj| {
                (1.0 - s) * self.point(i, jj).delivery_flow_m3_s
                    + s * self.point(ni, jj).delivery_flow_m3_s
            };
            -(q(nj) - q(j)) / width
        } else {
            // A single pressure: the slope of the node's fit (its leakage conductance).
            mix(&|p| p.fit.conductance)
        };
        let k = self.harmonics as usize;
        let ripple = |get: &dyn Fn(&SourcePoint) -> &Vec<Harmonic>, per_speed: bool| {
            (0..k)
                .map(|h| {
                    let mut c = [0.0; 2];
                    for (p, w) in &corners {
                        let z = get(p)[h].complex();
                        let scale = if per_speed { w / p.speed_rad_s } else { *w };
                        c[0] += scale * z[0];
                        c[1] += scale * z[1];
                    }
                    if per_speed {
                        c = [c[0] * omega, c[1] * omega];
                    }
                    c
                })
                .collect::<Vec<_>>()
        };
        Ok(SourceAt {
            delivery_flow: mix(&|p| p.delivery_flow_m3_s),
            suction_flow: mix(&|p| p.suction_flow_m3_s),
            torque: mix(&|p| p.torque_n_m),
            conductance,
            compliance: mix(&|p| p.fit.compliance),
            port_compliance: mix(&|p| p.port_compliance),
            delivery_ripple: ripple(&|p| &p.delivery_ripple, true),
            suction_ripple: ripple(&|p| &p.suction_ripple, true),
            torque_ripple: ripple(&|p| &p.torque_ripple, false),
        })
    }
}

fn range(axis: &[f64]) -> (f64, f64) {
    (axis[0], axis[axis.len() - 1])
}

/// Index of the cell's lower node and the fraction within it (0 for a single node).
fn cell(axis: &[f64], x: f64) -> (usize, f64) {
    let n = axis.len();
    if n == 1 {
        return (0, 0.0);
    }
    let i = axis.partition_point(|&a| a <= x).clamp(1, n - 1) - 1;
    let s = ((x - axis[i]) / (axis[i + 1] - axis[i])).clamp(0.0, 1.0);
    (i, s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cells_are_found_and_bounded() {
        let axis = [1.0, 2.0, 4.0];
        assert_eq!(cell(&axis, 1.0), (0, 0.0));
        assert_eq!(cell(&axis, 1.5), (0, 0.5));
        assert_eq!(cell(&axis, 3.0), (1, 0.5));
        assert_eq!(cell(&axis, 4.0), (1, 1.0));
        assert_eq!(cell(&[3.0], 3.0), (0, 0.0));
    }
}
