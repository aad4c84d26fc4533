//! The pump as a Norton source (the FMU's `source` and `mean` fidelity levels): the source
//! flow of the table, Q_mean(omega, dp) + sum_k Re(Q_k e^{j k z phi}), behind the source
//! admittance G + j omega C, G the slope of the mean delivery flow in pressure and C the
//! source compliance of the table (see [`super::table`] for the interpolation).
//!
//! States: the shaft angle phi, the outlet-port pressure p (with a transmission-line
//! outlet) and the operating-point pressure p_f, the outlet pressure through a first-order
//! lag of one revolution: the table is read at (omega, p_f - p_in), the instantaneous
//! pressure enters through the admittance only (the linear Norton model about the
//! operating point), so the ripple of the pressure does not modulate the ripple
//! coefficients.
//!
//! Outlet boundaries, as the full model's:
//! * prescribed pressure: delivery flow = Q_mean - G (p - p_f) + ripple - C dp/dt;
//! * transmission line (c, Zc): (C + C_port) dp/dt = Q_mean - G (p - p_f) + ripple minus
//!   (p - c) / Zc, C_port the outlet port volume's compliance (the control volume of the
//!   full model's port). Over a step with omega, c, Zc and p_f held this equation is linear
//!   with sinusoidal forcing, and is integrated exactly (exponential of the homogeneous part
//!   plus the particular solution of each harmonic): no stability limit, any step size.
//!
//! The ripple coefficients, compliances and decay factors are cached per (omega, step,
//! Zc) and refreshed when p_f moves by more than [`REFRESH_FRACTION`] of its cell's width
//! or leaves the cell; the mean flows and torque are linear in dp within a cell and follow
//! p_f exactly.

use super::table::{SourceAt, SourceError, SourceTable};
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;
use std::sync::Arc;

/// Change of p_f, as a fraction of its cell's width, above which the cached ripple
/// coefficients are interpolated again.
pub const REFRESH_FRACTION: f64 = 1e-3;

/// The evolving part of the source (part of every FMU state).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct NortonState {
    pub time: f64,
    /// Driving-shaft angle, accumulated \[rad\].
    pub phi: f64,
    /// Outlet pressure at the end of the last step \[Pa\] (the port's with a line).
    pub p_outlet: f64,
    /// Operating-point pressure \[Pa\].
    pub p_filtered: f64,
    /// Volumes delivered and sucked since the start \[m3\].
    pub delivered: f64,
    pub sucked: f64,
}

/// Outputs at the end of a step, SI.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct NortonOutputs {
    pub delivery_flow: f64,
    pub suction_flow: f64,
    pub delivery_flow_avg: f64,
    pub suction_flow_avg: f64,
    pub torque: f64,
    pub outlet_pressure: f64,
    /// The table at the operating point: mean delivery, suction flow and torque.
    pub mean_delivery_flow: f64,
    pub mean_suction_flow: f64,
    pub mean_torque: f64,
}

#[derive(Debug, Clone)]
struct Cache {
    omega: f64,
    h: f64,
    zc: f64,
    p_c: f64,
    /// The pressure-rise cell [lo, hi] of p_c.
    cell: (f64, f64),
    at: SourceAt,
    /// Slopes in dp of the mean suction flow and torque within the cell.
    suction_slope: f64,
    torque_slope: f64,
    /// 1 / (j omega_k h) of each harmonic (re, im), zero at rest.
    avg: Vec<[f64; 2]>,
    /// With a line: the particular solution's coefficient of each harmonic, Q_k / (G + 1/Zc
    /// + j omega_k C_tot), the rate lambda = (G + 1/Zc) / C_tot and e^{-lambda h}.
    particular: Vec<[f64; 2]>,
    lambda: f64,
    decay: f64,
    /// e^{-h / tau} of the operating-point lag.
    lag: f64,
}

/// The Norton source.
#[derive(Debug, Clone)]
pub struct NortonSource {
    table: Arc<SourceTable>,
    ripple: bool,
    z: f64,
    state: NortonState,
    outputs: NortonOutputs,
    cache: Option<Cache>,
    /// e^{j z phi} at the last step's end angle (phi, value): the next step starts there.
    last_phasor: (f64, [f64; 2]),
}

fn cmul(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] * b[0] - a[1] * b[1], a[0] * b[1] + a[1] * b[0]]
}

fn cdiv(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    let d = b[0] * b[0] + b[1] * b[1];
    [
        (a[0] * b[0] + a[1] * b[1]) / d,
        (a[1] * b[0] - a[0] * b[1]) / d,
    ]
}

/// How the outlet is held over a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum OutletStep {
    /// Prescribed pressure, from `start` to `end` linearly over the step (equal for a
    /// zero-order hold).
    Pressure { start: f64, end: f64 },
    /// Transmission line: wave variable c \[Pa\] and impedance Zc [Pa s/m3].
    Line { c: f64, zc: f64 },
}

impl NortonSource {
    /// A source at rest at time 0, shaft angle 0, outlet pressure `p_outlet`; `ripple` false
    /// for the `mean` level. The point (omega, p_outlet - p_inlet) and the inlet pressure
    /// are checked against the table.
    pub fn new(
        table: Arc<SourceTable>,
        ripple: bool,
        p_inlet: f64,
        p_outlet: f64,
        omega: f64,
    ) -> Result<Self, SourceError> {
        table.check_inlet(p_inlet)?;
        table.check(omega, p_outlet - p_inlet)?;
        let z = table.teeth as f64;
        let mut s = Self {
            table,
            ripple,
            z,
            state: NortonState {
                p_outlet,
                p_filtered: p_outlet,
                ..Default::default()
            },
            outputs: NortonOutputs::default(),
            cache: None,
            last_phasor: (0.0, [1.0, 0.0]),
        };
        s.outputs = s.instant(omega, p_inlet, p_outlet, 0.0)?;
        Ok(s)
    }

    pub fn table(&self) -> &SourceTable {
        &self.table
    }

    pub fn state(&self) -> NortonState {
        self.state
    }

    pub fn outputs(&self) -> &NortonOutputs {
        &self.outputs
    }

    pub fn restore(&mut self, state: NortonState, outputs: NortonOutputs) {
        self.state = state;
        self.outputs = outputs;
        self.cache = None;
        self.last_phasor = (f64::NAN, [1.0, 0.0]);
    }

    fn refresh(
        &mut self,
        omega: f64,
        p_inlet: f64,
        h: f64,
        zc: f64,
    ) -> Result<&Cache, SourceError> {
        let p_f = self.state.p_filtered;
        let dp = p_f - p_inlet;
        let stale = match &self.cache {
            None => true,
            Some(c) => {
                let width = (c.cell.1 - c.cell.0).max(1.0);
                c.omega != omega
                    || c.h != h
                    || c.zc != zc
                    || !(dp >= c.cell.0 && dp <= c.cell.1)
                    || (p_f - c.p_c).abs() > REFRESH_FRACTION * width
            }
        };
        if stale {
            let table = &self.table;
            let at = table.at(omega, dp)?;
            let axis = &table.pressure_rises_pa;
            let cell = if axis.len() == 1 {
                (axis[0], axis[0])
            } else {
                let i = axis.partition_point(|&a| a <= dp).clamp(1, axis.len() - 1) - 1;
                (axis[i], axis[i + 1])
            };
            let slope = |f: fn(&SourceAt) -> f64| -> Result<f64, SourceError> {
                if cell.1 > cell.0 {
                    let a = table.at(omega, cell.0)?;
                    let b = table.at(omega, cell.1)?;
                    Ok((f(&b) - f(&a)) / (cell.1 - cell.0))
                } else {
                    Ok(0.0)
                }
            };
            let suction_slope = slope(|a| a.suction_flow)?;
            let torque_slope = slope(|a| a.torque)?;
            let k = table.harmonics as usize;
            let w: Vec<f64> = (1..=k).map(|k| k as f64 * self.z * omega).collect();
            let avg = w
                .iter()
                .map(|&wk| {
                    if wk * h > 1e-12 {
                        [0.0, -1.0 / (wk * h)]
                    } else {
                        [0.0, 0.0]
                    }
                })
                .collect();
            let c_tot = at.compliance + at.port_compliance;
            let a = at.conductance + 1.0 / zc;
            let particular = w
                .iter()
                .zip(&at.delivery_ripple)
                .map(|(&wk, &q)| cdiv(q, [a, wk * c_tot]))
                .collect();
            let lambda = a / c_tot;
            let tau = if omega > 0.0 {
                TAU / omega
            } else {
                f64::INFINITY
            };
            self.cache = Some(Cache {
                omega,
                h,
                zc,
                p_c: p_f,
                cell,
                at,
                suction_slope,
                torque_slope,
                avg,
                particular,
                lambda,
                decay: (-lambda * h).exp(),
                lag: (-h / tau).exp(),
            });
        }
        Ok(self.cache.as_ref().expect("cache just filled"))
    }

    /// Outputs at the present state with the outlet at `p` (no step behind: averages are
    /// the instantaneous values).
    fn instant(
        &mut self,
        omega: f64,
        p_inlet: f64,
        p: f64,
        dpdt: f64,
    ) -> Result<NortonOutputs, SourceError> {
        let (ripple, z, phi, p_f) = (self.ripple, self.z, self.state.phi, self.state.p_filtered);
        let c = self.refresh(omega, p_inlet, 0.0, f64::INFINITY)?.clone();
        let dpf = p_f - c.p_c;
        let mean_q = c.at.delivery_flow - c.at.conductance * dpf;
        let mean_s = c.at.suction_flow + c.suction_slope * dpf;
        let mean_t = c.at.torque + c.torque_slope * dpf;
        let (mut rq, mut rs, mut rt) = (0.0, 0.0, 0.0);
        if ripple {
            let e = [(z * phi).cos(), (z * phi).sin()];
            let mut ek = [1.0, 0.0];
            for h in 0..c.at.delivery_ripple.len() {
                ek = cmul(ek, e);
                rq += cmul(c.at.delivery_ripple[h], ek)[0];
                rs += cmul(c.at.suction_ripple[h], ek)[0];
                rt += cmul(c.at.torque_ripple[h], ek)[0];
            }
        }
        let q = mean_q - c.at.conductance * (p - p_f) + rq - c.at.compliance * dpdt;
        let s = mean_s + rs;
        self.cache = None;
        Ok(NortonOutputs {
            delivery_flow: q,
            suction_flow: s,
            delivery_flow_avg: q,
            suction_flow_avg: s,
            torque: mean_t + rt,
            outlet_pressure: p,
            mean_delivery_flow: mean_q,
            mean_suction_flow: mean_s,
            mean_torque: mean_t,
        })
    }

    /// Advance by `h` > 0 at speed `omega` and inlet pressure `p_inlet` (held over the
    /// step) with the outlet as `outlet`. A step whose operating point leaves the table is
    /// refused before anything changes.
    pub fn step(
        &mut self,
        h: f64,
        omega: f64,
        p_inlet: f64,
        outlet: OutletStep,
    ) -> Result<&NortonOutputs, SourceError> {
        self.table.check_inlet(p_inlet)?;
        let zc = match outlet {
            OutletStep::Line { zc, .. } => zc,
            OutletStep::Pressure { .. } => f64::INFINITY,
        };
        let (ripple, z) = (self.ripple, self.z);
        let st = self.state;
        let e0 = if self.last_phasor.0 == st.phi {
            self.last_phasor.1
        } else {
            let (s, c) = (z * st.phi).sin_cos();
            [c, s]
        };
        let c = self.refresh(omega, p_inlet, h, zc)?;
        let dpf = st.p_filtered - c.p_c;
        let at = &c.at;
        let mean_q = at.delivery_flow - at.conductance * dpf;
        let mean_s = at.suction_flow + c.suction_slope * dpf;
        let mean_t = at.torque + c.torque_slope * dpf;
        let phi1 = st.phi + omega * h;
        let (s1, c1) = (z * phi1).sin_cos();
        let e1 = [c1, s1];
        // Sums over the harmonics: at phi1 and averaged over the step, of the delivery,
        // suction and torque ripple and (with a line) of the port pressure's particular
        // solution at phi0 and phi1 and averaged.
        let (mut q1, mut qa, mut s1, mut sa, mut t1) = (0.0, 0.0, 0.0, 0.0, 0.0);
        let (mut pp0, mut pp1, mut ppa) = (0.0, 0.0, 0.0);
        let line = matches!(outlet, OutletStep::Line { .. });
        if ripple {
            let (mut k0, mut k1) = ([1.0, 0.0], [1.0, 0.0]);
            for h in 0..at.delivery_ripple.len() {
                k0 = cmul(k0, e0);
                k1 = cmul(k1, e1);
                let diff = cmul([k1[0] - k0[0], k1[1] - k0[1]], c.avg[h]);
                // At rest (avg = 0) the ripple is frozen: its mean is its value.
                let mean_factor = if c.avg[h] == [0.0, 0.0] { k1 } else { diff };
                let (dq, ds, dt) = (
                    at.delivery_ripple[h],
                    at.suction_ripple[h],
                    at.torque_ripple[h],
                );
                q1 += cmul(dq, k1)[0];
                qa += cmul(dq, mean_factor)[0];
                s1 += cmul(ds, k1)[0];
                sa += cmul(ds, mean_factor)[0];
                t1 += cmul(dt, k1)[0];
                if line {
                    let pk = c.particular[h];
                    pp0 += cmul(pk, k0)[0];
                    pp1 += cmul(pk, k1)[0];
                    ppa += cmul(pk, mean_factor)[0];
                }
            }
        }
        let g = at.conductance;
        let (p1, p_avg, q_end, q_avg) = match outlet {
            OutletStep::Pressure { start, end } => {
                let p_avg = 0.5 * (start + end);
                let jump = end - st.p_outlet;
                let q_end =
                    mean_q - g * (end - st.p_filtered) + q1 - at.compliance * (end - start) / h;
                let q_avg = mean_q - g * (p_avg - st.p_filtered) + qa - at.compliance * jump / h;
                (end, p_avg, q_end, q_avg)
            }
            OutletStep::Line { c: wave, zc } => {
                let a = g + 1.0 / zc;
                let p_eq = (mean_q + g * st.p_filtered + wave / zc) / a;
                let offset = st.p_outlet - (p_eq + pp0);
                let lh = c.lambda * h;
                let mean_decay = if lh > 1e-12 {
                    (1.0 - c.decay) / lh
                } else {
                    1.0
                };
                let p1 = p_eq + pp1 + offset * c.decay;
                let p_avg = p_eq + ppa + offset * mean_decay;
                (p1, p_avg, (p1 - wave) / zc, (p_avg - wave) / zc)
            }
        };
        let lag = c.lag;
        let outputs = NortonOutputs {
            delivery_flow: q_end,
            suction_flow: mean_s + s1,
            delivery_flow_avg: q_avg,
            suction_flow_avg: mean_s + sa,
            torque: mean_t + t1,
            outlet_pressure: p1,
            mean_delivery_flow: mean_q,
            mean_suction_flow: mean_s,
            mean_torque: mean_t,
        };
        let p_filtered = p_avg + (st.p_filtered - p_avg) * lag;
        let finite = [p1, p_avg, q_end, q_avg, outputs.torque, p_filtered]
            .iter()
            .all(|v| v.is_finite());
        if !finite {
            return Err(SourceError::Invalid {
                file: "the source table".into(),
                reason: format!(
                    "the step of {h:e} s from t = {} s gave a value that is not finite",
                    st.time
                ),
            });
        }
        // The new operating point must lie in the table too.
        self.table.check(omega, p_filtered - p_inlet)?;
        self.state = NortonState {
            time: st.time + h,
            phi: phi1,
            p_outlet: p1,
            p_filtered,
            delivered: st.delivered + q_avg * h,
            sucked: st.sucked + outputs.suction_flow_avg * h,
        };
        self.outputs = outputs;
        self.last_phasor = (phi1, e1);
        Ok(&self.outputs)
    }
}
