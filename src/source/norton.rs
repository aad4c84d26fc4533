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
//! The table is read at a pressure rise that is part of the state, the anchor: the
//! operating point's when it was last refreshed, moved to it when p_f - p_in leaves the
//! anchor's cell or moves by more than [`REFRESH_FRACTION`] of its width; the mean flows and
//! torque are linear in dp within a cell and follow p_f exactly. The coefficients read at
//! (omega, anchor) for a step size and a line impedance are cached, and being a function of
//! the state, a restored state replays bit for bit. Per step the ripple costs a turn of the
//! phasor e^{j z phi} (two complex products; its exact sine and cosine every [`RESEED`]
//! steps) and one pass of [`harmonics`] over six series at the step's end: the values, the
//! means over the step (each harmonic's value times the factor of [`step_mean`]) and the
//! line's particular solution at the step's start, so nothing is carried from the last step
//! but the state.

use super::harmonics::{self, Row, Sums, WithSums, SERIES};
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
    /// The pressure rise the table's coefficients are read at \[Pa\]: the operating
    /// point's when it was last refreshed (see [`REFRESH_FRACTION`]).
    pub dp_anchor: f64,
    /// Volumes delivered and sucked since the start \[m3\].
    pub delivered: f64,
    pub sucked: f64,
    /// e^{j z phi} as the evaluator carries it: the exact sine and cosine of z phi every
    /// [`RESEED`] steps, the previous value turned by the step's angle in between (see
    /// [`NortonSource::step`]). Absent from an older saved state: computed afresh.
    #[serde(default)]
    pub phasor: [f64; 2],
    /// Steps since `phasor` was last the exact sine and cosine.
    #[serde(default)]
    pub turns: u32,
}

/// Steps after which the phasor e^{j z phi} is computed exactly again instead of turned on
/// from the last step's. A turn is two complex products, each off by at most a few units of
/// the last place in modulus and angle, so after `RESEED - 1` turns e^{j z phi} is off by
/// at most about 64 x 2 x 2.2e-16 = 2.8e-14 relative to the exact value of z phi, and
/// harmonic k by k times that, 2.8e-13 at k = 10: below the 1e-12 of the amplitude sum the
/// tests hold the ripple to. Measured: 5.5e-15 for the phasor over 10^6 steps at 1500
/// rev/min (`the_carried_phasor_follows_the_angle_of_the_state`), 1.1e-14 of the amplitude
/// sum for the ripple (`the_ripple_matches_the_direct_formula_over_a_million_steps`).
pub const RESEED: u32 = 64;

/// Largest angle [rad] of the correction turn e^{j x} of [`NortonSource::step`] that its
/// two-term series (1 - x^2 / 2, x) gives to rounding; beyond it (z phi above about 1e9
/// rad) the phasor is computed exactly.
const SMALL_TURN: f64 = 1e-6;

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

/// What a [`Cache`] was read for, (anchor, omega, h, Zc), bit for bit: one comparison of
/// four words per step.
fn key(anchor: f64, omega: f64, h: f64, zc: f64) -> [u64; 4] {
    [anchor.to_bits(), omega.to_bits(), h.to_bits(), zc.to_bits()]
}

#[derive(Debug, Clone)]
struct Cache {
    key: [u64; 4],
    /// The pressure rise the table was read at, its cell [lo, hi], and the pressure rises
    /// it serves ([`keep_range`]).
    anchor: f64,
    cell: (f64, f64),
    keep: (f64, f64),
    at: SourceAt,
    /// Slopes in dp of the mean suction flow and torque within the cell.
    suction_slope: f64,
    torque_slope: f64,
    /// Per harmonic, the series summed at the step's end angle ([`harmonics`]), in the
    /// slots [`A`], [`A_MEAN`], [`S`], [`S_MEAN`], [`T`], [`A_START`]: A the delivery-flow
    /// ripple Q_k (prescribed outlet pressure) or the port pressure's particular solution
    /// Q_k / (G + 1/Zc + j omega_k C_tot) (transmission line); S the suction-flow ripple, T
    /// the torque ripple; X_MEAN = X_k M_k, whose sum at the end is the mean over the step
    /// (see [`step_mean`]), and A_START = A_k e^{-j theta_k}, the value at the step's start,
    /// theta_k = omega_k h the harmonic's angle over the step. Empty without ripple.
    rows: Vec<Row>,
    /// With a line, the rate lambda = (G + 1/Zc) / C_tot, e^{-lambda h}, its mean over the
    /// step (1 - e^{-lambda h}) / (lambda h), 1/Zc and 1 / (G + 1/Zc).
    decay: f64,
    mean_decay: f64,
    admittance: f64,
    impedance: f64,
    /// C / h, the source compliance over the step.
    compliance_per_h: f64,
    /// e^{-h / tau} of the operating-point lag.
    lag: f64,
    /// The turn of the phasor over a step: e^{j t}, t = z (omega h) rounded, and the
    /// rounding z (omega h) - t (a fused multiply-add gives it exactly).
    turn: [f64; 2],
    turn_residual: f64,
}

/// The pressure rises the anchor `anchor` of cell `cell` serves: those of the cell within
/// [`REFRESH_FRACTION`] of its width of the anchor.
fn keep_range(cell: (f64, f64), anchor: f64) -> (f64, f64) {
    let reach = REFRESH_FRACTION * (cell.1 - cell.0).max(1.0);
    (cell.0.max(anchor - reach), cell.1.min(anchor + reach))
}

/// Whether the anchor `anchor` of cell `cell` serves the pressure rise `dp`.
fn keeps(cell: (f64, f64), anchor: f64, dp: f64) -> bool {
    let (lo, hi) = keep_range(cell, anchor);
    dp >= lo && dp <= hi
}

/// Slots of the series in a [`Row`].
const A: usize = 0;
const A_MEAN: usize = 1;
const S: usize = 2;
const S_MEAN: usize = 3;
const T: usize = 4;
const A_START: usize = 5;

/// M = (1 - e^{-j theta}) / (j theta), the factor that turns the value of a harmonic
/// Re(c e^{j x}) at the end of a step over which x advances by theta into its mean over the
/// step, Re(c M e^{j x}): sin(theta) / theta - j 2 sin^2(theta / 2) / theta, without the
/// cancellation of 1 - cos, and 1 for a harmonic at rest.
fn step_mean(theta: f64) -> [f64; 2] {
    if theta == 0.0 {
        return [1.0, 0.0];
    }
    let half = (0.5 * theta).sin();
    [theta.sin() / theta, -2.0 * half * half / theta]
}

/// The Norton source.
#[derive(Debug, Clone)]
pub struct NortonSource {
    table: Arc<SourceTable>,
    ripple: bool,
    z: f64,
    state: NortonState,
    outputs: NortonOutputs,
    /// How the harmonic sums are computed on this processor (fixed for the instance, so
    /// that it replays bit for bit).
    kernel: harmonics::Kernel,
    /// The table read at the state's anchor: a function of (omega, h, Zc, anchor) only, so
    /// a restored state finds the same coefficients whatever the instance did before.
    cache: Option<Cache>,
}

fn cdiv(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    let d = b[0] * b[0] + b[1] * b[1];
    [
        (a[0] * b[0] + a[1] * b[1]) / d,
        (a[1] * b[0] - a[0] * b[1]) / d,
    ]
}

fn cmul(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] * b[0] - a[1] * b[1], a[0] * b[1] + a[1] * b[0]]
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
                dp_anchor: p_outlet - p_inlet,
                ..Default::default()
            },
            outputs: NortonOutputs::default(),
            kernel: harmonics::Kernel::detect(),
            cache: None,
        };
        s.outputs = s.instant(omega, p_inlet, p_outlet)?;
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

    /// Install a saved state. The cache of the table's coefficients stays: it is keyed by
    /// what it was read at, so it serves the restored state exactly as a fresh read would.
    /// A phasor that is not of modulus 1 to rounding (a state saved by an older version,
    /// or not by this source) is replaced by the exact e^{j z phi} of the state's angle.
    pub fn restore(&mut self, state: NortonState, outputs: NortonOutputs) {
        let [re, im] = state.phasor;
        let unit = (re * re + im * im - 1.0).abs() <= 1e-12;
        self.state = if unit {
            state
        } else {
            NortonState {
                phasor: self.phasor(state.phi),
                turns: 0,
                ..state
            }
        };
        self.outputs = outputs;
    }

    /// The cell [lo, hi] of the pressure-rise axis that holds `dp`.
    fn cell_of(&self, dp: f64) -> (f64, f64) {
        let axis = &self.table.pressure_rises_pa;
        if axis.len() == 1 {
            (axis[0], axis[0])
        } else {
            let i = axis.partition_point(|&a| a <= dp).clamp(1, axis.len() - 1) - 1;
            (axis[i], axis[i + 1])
        }
    }

    /// The anchor of a step from the state's: kept while the operating point's pressure
    /// rise `dp` stays in its cell and within [`REFRESH_FRACTION`] of the cell's width of
    /// it, else moved to `dp`. A function of the state and the inputs only.
    fn anchor_for(&self, dp: f64, omega: f64, h: f64, zc: f64) -> f64 {
        let anchor = self.state.dp_anchor;
        let cell = match &self.cache {
            Some(c) if c.key == key(anchor, omega, h, zc) => c.cell,
            _ => self.cell_of(anchor),
        };
        if keeps(cell, anchor, dp) {
            anchor
        } else {
            dp
        }
    }

    /// The coefficients at (omega, anchor) for steps of `h` with a line of impedance `zc`
    /// (infinite: prescribed pressure), read from the table unless the cache holds them.
    #[inline(never)]
    fn refresh(&mut self, omega: f64, anchor: f64, h: f64, zc: f64) -> Result<(), SourceError> {
        let fresh = matches!(&self.cache, Some(c)
            if c.key == key(anchor, omega, h, zc));
        if fresh {
            return Ok(());
        }
        let table = &self.table;
        let at = table.at(omega, anchor)?;
        let cell = self.cell_of(anchor);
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
        let c_tot = at.compliance + at.port_compliance;
        let a = at.conductance + 1.0 / zc;
        let line = zc.is_finite();
        let mut rows = Vec::new();
        if self.ripple {
            for k in 0..at.delivery_ripple.len() {
                let wk = (k + 1) as f64 * self.z * omega;
                let first = if line {
                    cdiv(at.delivery_ripple[k], [a, wk * c_tot])
                } else {
                    at.delivery_ripple[k]
                };
                let (s, t) = (at.suction_ripple[k], at.torque_ripple[k]);
                let theta = wk * h;
                let mean = step_mean(theta);
                let mut row = Row::default();
                row.set(A, first);
                row.set(A_MEAN, cmul(first, mean));
                row.set(S, s);
                row.set(S_MEAN, cmul(s, mean));
                row.set(T, t);
                row.set(A_START, cmul(first, [theta.cos(), -theta.sin()]));
                rows.push(row);
            }
        }
        let lambda = a / c_tot;
        let lh = lambda * h;
        let t = self.z * (omega * h);
        let tau = if omega > 0.0 {
            TAU / omega
        } else {
            f64::INFINITY
        };
        self.cache = Some(Cache {
            key: key(anchor, omega, h, zc),
            anchor,
            cell,
            keep: keep_range(cell, anchor),
            compliance_per_h: at.compliance / h,
            at,
            suction_slope,
            torque_slope,
            rows,
            decay: (-lh).exp(),
            mean_decay: if lh > 1e-12 {
                (1.0 - (-lh).exp()) / lh
            } else {
                1.0
            },
            admittance: 1.0 / zc,
            impedance: 1.0 / a,
            lag: (-h / tau).exp(),
            turn: {
                let (s, c) = t.sin_cos();
                [c, s]
            },
            turn_residual: self.z.mul_add(omega * h, -t),
        });
        Ok(())
    }

    /// e^{j z phi}, of z phi without its rounding: z phi = p + e exactly (a fused
    /// multiply-add gives e), e^{j p} (1 + j e), e below an ulp of z phi.
    fn phasor(&self, phi: f64) -> [f64; 2] {
        let p = self.z * phi;
        let e = self.z.mul_add(phi, -p);
        let (s, c) = p.sin_cos();
        [c - e * s, s + e * c]
    }

    /// Outputs at the present state with the outlet at `p` (no step behind: averages are
    /// the instantaneous values).
    fn instant(&mut self, omega: f64, p_inlet: f64, p: f64) -> Result<NortonOutputs, SourceError> {
        let (phi, p_f) = (self.state.phi, self.state.p_filtered);
        let anchor = self.state.dp_anchor;
        self.refresh(omega, anchor, 0.0, f64::INFINITY)?;
        let e = self.phasor(phi);
        self.state.phasor = e;
        self.state.turns = 0;
        let c = self.cache.as_ref().expect("cache just filled");
        let dpf = (p_f - p_inlet) - c.anchor;
        let mean_q = c.at.delivery_flow - c.at.conductance * dpf;
        let mean_s = c.at.suction_flow + c.suction_slope * dpf;
        let mean_t = c.at.torque + c.torque_slope * dpf;
        let r = self.kernel.sums(&c.rows, e);
        let q = mean_q - c.at.conductance * (p - p_f) + r[A];
        let s = mean_s + r[S];
        Ok(NortonOutputs {
            delivery_flow: q,
            suction_flow: s,
            delivery_flow_avg: q,
            suction_flow_avg: s,
            torque: mean_t + r[T],
            outlet_pressure: p,
            mean_delivery_flow: mean_q,
            mean_suction_flow: mean_s,
            mean_torque: mean_t,
        })
    }

    /// Advance by `h` > 0 at speed `omega` and inlet pressure `p_inlet` (held over the
    /// step) with the outlet as `outlet`. A step whose operating point leaves the table is
    /// refused before anything changes.
    #[inline]
    pub fn step(
        &mut self,
        h: f64,
        omega: f64,
        p_inlet: f64,
        outlet: OutletStep,
    ) -> Result<&NortonOutputs, SourceError> {
        struct Step<'a> {
            source: &'a mut NortonSource,
            h: f64,
            omega: f64,
            p_inlet: f64,
            outlet: OutletStep,
        }
        impl WithSums for Step<'_> {
            type Output = Result<(), Box<SourceError>>;
            #[inline(always)]
            fn call<S: Sums>(self, sums: S) -> Self::Output {
                self.source
                    .step_with(sums, self.h, self.omega, self.p_inlet, self.outlet)
            }
        }
        let kernel = self.kernel;
        kernel
            .run(Step {
                source: self,
                h,
                omega,
                p_inlet,
                outlet,
            })
            .map_err(|e| *e)?;
        Ok(&self.outputs)
    }

    /// [`Self::step`] with the sums of `sums`, inlined into the kernel's copy.
    #[inline(always)]
    fn step_with<S: Sums>(
        &mut self,
        sums: S,
        h: f64,
        omega: f64,
        p_inlet: f64,
        outlet: OutletStep,
    ) -> Result<(), Box<SourceError>> {
        self.table.check_inlet(p_inlet)?;
        let zc = match outlet {
            OutletStep::Line { zc, .. } => zc,
            OutletStep::Pressure { .. } => f64::INFINITY,
        };
        let st = self.state;
        let dp = st.p_filtered - p_inlet;
        // The common case first: the cache holds the state's anchor for these inputs, and
        // the operating point has not moved off it.
        let hit = match &self.cache {
            Some(c) => c.key == key(st.dp_anchor, omega, h, zc) && dp >= c.keep.0 && dp <= c.keep.1,
            None => false,
        };
        let anchor = if hit {
            st.dp_anchor
        } else {
            let anchor = self.anchor_for(dp, omega, h, zc);
            self.refresh(omega, anchor, h, zc)?;
            anchor
        };
        let wh = omega * h;
        let phi1 = st.phi + wh;
        let c = self.cache.as_ref().expect("refreshed");
        let mut r = [0.0; SERIES];
        let (mut phasor, mut turns) = (st.phasor, st.turns);
        if !c.rows.is_empty() {
            // e^{j z phi1}: the last step's turned by the step's angle z (phi1 - phi), which
            // is t of the cache, plus its rounding, minus z times the rounding of phi1
            // (exact: a two-sum), a small angle x; the exact value every RESEED steps.
            let back = phi1 - st.phi;
            let err = (st.phi - (phi1 - back)) + (wh - back);
            let x = c.turn_residual - self.z * err;
            turns += 1;
            phasor = if turns < RESEED && x.abs() <= SMALL_TURN {
                sums.cmul(st.phasor, sums.cmul(c.turn, [1.0 - 0.5 * x * x, x]))
            } else {
                turns = 0;
                self.phasor(phi1)
            };
            r = sums.sums(&c.rows, phasor);
        }
        let dpf = dp - c.anchor;
        let at = &c.at;
        let mean_q = at.delivery_flow - at.conductance * dpf;
        let mean_s = at.suction_flow + c.suction_slope * dpf;
        let mean_t = at.torque + c.torque_slope * dpf;
        let g = at.conductance;
        let (p1, p_avg, q_end, q_avg) = match outlet {
            OutletStep::Pressure { start, end } => {
                let p_avg = 0.5 * (start + end);
                let jump = end - st.p_outlet;
                let q_end =
                    mean_q - g * (end - st.p_filtered) + r[A] - c.compliance_per_h * (end - start);
                let q_avg =
                    mean_q - g * (p_avg - st.p_filtered) + r[A_MEAN] - c.compliance_per_h * jump;
                (end, p_avg, q_end, q_avg)
            }
            OutletStep::Line { c: wave, .. } => {
                let p_eq = (mean_q + g * st.p_filtered + wave * c.admittance) * c.impedance;
                let offset = st.p_outlet - (p_eq + r[A_START]);
                let p1 = p_eq + r[A] + offset * c.decay;
                let p_avg = p_eq + r[A_MEAN] + offset * c.mean_decay;
                (
                    p1,
                    p_avg,
                    (p1 - wave) * c.admittance,
                    (p_avg - wave) * c.admittance,
                )
            }
        };
        let suction_flow = mean_s + r[S];
        let suction_flow_avg = mean_s + r[S_MEAN];
        let torque = mean_t + r[T];
        let p_filtered = p_avg + (st.p_filtered - p_avg) * c.lag;
        // A sum of finite values of the sizes of pressures and flows is finite, of any value
        // that is not, not; and x * 0 is NaN for an infinite or NaN x only.
        let sum = p1 + p_avg + q_end + q_avg + torque + p_filtered;
        if (sum * 0.0).is_nan() {
            return Err(Box::new(not_finite(h, st.time)));
        }
        // The new operating point must lie in the table too (it does when it stays in the
        // anchor's cell, at the speed the cache was read at).
        let dp1 = p_filtered - p_inlet;
        if !(dp1 >= c.cell.0 && dp1 <= c.cell.1) {
            self.table.check(omega, dp1)?;
        }
        self.outputs = NortonOutputs {
            delivery_flow: q_end,
            suction_flow,
            delivery_flow_avg: q_avg,
            suction_flow_avg,
            torque,
            outlet_pressure: p1,
            mean_delivery_flow: mean_q,
            mean_suction_flow: mean_s,
            mean_torque: mean_t,
        };
        self.state = NortonState {
            time: st.time + h,
            phi: phi1,
            p_outlet: p1,
            p_filtered,
            dp_anchor: anchor,
            delivered: st.delivered + q_avg * h,
            sucked: st.sucked + suction_flow_avg * h,
            phasor,
            turns,
        };
        Ok(())
    }
}

#[cold]
#[inline(never)]
fn not_finite(h: f64, time: f64) -> SourceError {
    SourceError::Invalid {
        file: "the source table".into(),
        reason: format!("the step of {h:e} s from t = {time} s gave a value that is not finite"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::source::table::{
        Harmonic, Identification, ImpedanceFit, SourcePoint, INTERPOLATION, SCHEMA,
    };

    const TEETH: u32 = 12;
    const K: u32 = 10;

    /// A table of one speed and two pressure rises with K harmonics of arbitrary amplitude
    /// and phase (an input to the evaluator's arithmetic, not a pump).
    fn table(omega: f64) -> SourceTable {
        let harmonics = |scale: f64, seed: f64| -> Vec<Harmonic> {
            (1..=K)
                .map(|k| Harmonic {
                    k,
                    frequency_hz: 0.0,
                    amplitude: scale / k as f64,
                    phase_rad: (seed * k as f64).sin() * 3.0,
                })
                .collect()
        };
        let point = |dp: f64, q: f64| SourcePoint {
            speed_rad_s: omega,
            p_outlet_pa: dp + 1e5,
            pressure_rise_pa: dp,
            delivery_flow_m3_s: q,
            suction_flow_m3_s: q * 1.01,
            torque_n_m: dp * 2e-6,
            volumetric_efficiency: 0.97,
            hydromechanical_efficiency: 0.95,
            delivery_ripple: harmonics(2e-5 * dp / 1e7, 1.3),
            suction_ripple: harmonics(1e-5, 2.1),
            torque_ripple: harmonics(3.0, 0.7),
            impedance: Vec::new(),
            fit: ImpedanceFit {
                conductance: 2e-12,
                compliance: 2e-15,
                residual: 0.0,
                static_conductance: 2e-12,
                residual_static_g: 0.0,
            },
            port_compliance: 1e-14,
            steady_revolutions: 1,
            steady_converged: true,
        };
        SourceTable {
            schema: SCHEMA.into(),
            pump_hash: String::new(),
            teeth: TEETH,
            displacement_m3: 1.5e-5,
            outlet_port_volume_m3: 1e-5,
            p_inlet_pa: 1e5,
            harmonics: K,
            speeds_rad_s: vec![omega],
            pressure_rises_pa: vec![100e5, 200e5],
            points: vec![point(100e5, 3.7e-4), point(200e5, 3.6e-4)],
            interpolation: INTERPOLATION.into(),
            centre_checks: Vec::new(),
            identification: Identification {
                rtol: 1e-6,
                table_step_rad: 1e-3,
                samples_per_revolution: 1440,
                settle_revolutions: 1,
                record_revolutions: 1,
                modulation_fraction: 0.01,
            },
        }
    }

    /// Re(sum_k c_k e^{j k x}) and its mean over [x0, x1], one cosine and one sine per
    /// harmonic: the direct formula.
    fn direct(c: &[[f64; 2]], x0: f64, x1: f64) -> (f64, f64) {
        let (mut value, mut mean) = (0.0, 0.0);
        for (k, c) in c.iter().enumerate() {
            let k = (k + 1) as f64;
            let (s1, c1) = (k * x1).sin_cos();
            let (s0, c0) = (k * x0).sin_cos();
            value += c[0] * c1 - c[1] * s1;
            // Mean of Re(c e^{j k x}) = Im(c e^{j k x}) / (k (x1 - x0)) between the ends.
            mean += ((c[0] * s1 + c[1] * c1) - (c[0] * s0 + c[1] * c0)) / (k * (x1 - x0));
        }
        (value, mean)
    }

    /// A million steps of 2^-13 s at 128 rad/s (the angle advances by 2^-6 rad a step, so
    /// that every k z phi is exact in floating point and the direct formula is a reference
    /// to rounding), 2 500 revolutions: the delivery flow, suction flow and torque at each
    /// step's end and the flows' means over the step against the direct formula, within
    /// 1e-12 of the sum of the harmonics' amplitudes, and no growth with the revolutions.
    #[test]
    fn the_ripple_matches_the_direct_formula_over_a_million_steps() {
        let omega = 128.0;
        let h = 2f64.powi(-13);
        let table = Arc::new(table(omega));
        let (p_in, p) = (1e5, 1e5 + 150e5);
        let at = table.at(omega, p - p_in).unwrap();
        let amplitude = |c: &[[f64; 2]]| c.iter().map(|c| c[0].hypot(c[1])).sum::<f64>();
        let mut s = NortonSource::new(table.clone(), true, p_in, p, omega).unwrap();
        let outlet = OutletStep::Pressure { start: p, end: p };
        let z = TEETH as f64;
        let mut worst = [0.0f64; 5];
        for n in 0..1_000_000u64 {
            let o = *s.step(h, omega, p_in, outlet).unwrap();
            let (x0, x1) = (z * n as f64 / 64.0, z * (n + 1) as f64 / 64.0);
            assert_eq!(s.state().phi, (n + 1) as f64 / 64.0);
            let (q, qa) = direct(&at.delivery_ripple, x0, x1);
            let (sq, sa) = direct(&at.suction_ripple, x0, x1);
            let (t, _) = direct(&at.torque_ripple, x0, x1);
            let errors = [
                (o.delivery_flow - o.mean_delivery_flow - q) / amplitude(&at.delivery_ripple),
                (o.delivery_flow_avg - o.mean_delivery_flow - qa) / amplitude(&at.delivery_ripple),
                (o.suction_flow - o.mean_suction_flow - sq) / amplitude(&at.suction_ripple),
                (o.suction_flow_avg - o.mean_suction_flow - sa) / amplitude(&at.suction_ripple),
                (o.torque - o.mean_torque - t) / amplitude(&at.torque_ripple),
            ];
            for (w, e) in worst.iter_mut().zip(errors) {
                *w = w.max(e.abs());
            }
        }
        eprintln!(
            "largest errors over 1e6 steps, of the amplitude sum: delivery {:.1e}, its mean \
             {:.1e}, suction {:.1e}, its mean {:.1e}, torque {:.1e}",
            worst[0], worst[1], worst[2], worst[3], worst[4]
        );
        assert!(worst.iter().all(|&w| w < 1e-12), "{worst:?}");
    }

    /// The phasor the steps carry (turned from step to step, exact every [`RESEED`] steps)
    /// against e^{j z phi} of the state's angle computed afresh, the rounding of z phi
    /// removed: a million steps of 1e-4 s at 1500 rev/min (15 700 rad), where omega h is
    /// not a binary fraction and each step's sum phi + omega h rounds. Without the two-sum
    /// correction of the turn the phasor would drift off the state's angle by about the
    /// rounding of phi each step, up to 7e-10 rad over 64 steps at this angle; with it the
    /// two agree to 1e-14 (the turns' own rounding).
    #[test]
    fn the_carried_phasor_follows_the_angle_of_the_state() {
        let omega = 1500.0 * TAU / 60.0;
        let h = 1e-4;
        let table = Arc::new(table(omega));
        let (p_in, p) = (1e5, 1e5 + 150e5);
        let mut s = NortonSource::new(table, true, p_in, p, omega).unwrap();
        let outlet = OutletStep::Pressure { start: p, end: p };
        let z = TEETH as f64;
        let mut worst: f64 = 0.0;
        for _ in 0..1_000_000 {
            s.step(h, omega, p_in, outlet).unwrap();
            let st = s.state();
            let x = z * st.phi;
            let e = z.mul_add(st.phi, -x);
            let (sn, cs) = x.sin_cos();
            let exact = [cs - e * sn, sn + e * cs];
            worst = worst.max((st.phasor[0] - exact[0]).hypot(st.phasor[1] - exact[1]));
        }
        eprintln!("largest distance of the carried phasor from the exact one: {worst:.1e}");
        assert!(worst < 1e-13, "{worst:e}");
    }
}
