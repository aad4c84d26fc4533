//! The inverse equation of state at a temperature that changes during a run (the FMU's
//! `fluid.T`), without rebuilding a table per step.
//!
//! The table of `eos.rs` is exact for one fluid state, and takes some 0.2 s to build. Here
//! tables are kept at node temperatures T_k = T_start + k dT ([`NODE_SPACING`]), built when
//! the temperature first comes near them (shared by the process and kept on disk by
//! `eos_cache`, so a warm-up run that comes back builds none), and the pressure at
//! temperature T between T_k and T_k+1 is
//!
//!   p(rho, T) = (1 - w) p_k(rho s_k) + w p_k+1(rho s_k+1),
//!   w = (beta_0(T) - beta_0(T_k)) / (beta_0(T_k+1) - beta_0(T_k)),
//!
//! with s_k = rho_0(T_k) / rho_0(T): each node's table is read at the density scaled by the
//! liquid's thermal expansion between the node and T, which carries the largest part of the
//! temperature dependence at a fixed density (some 10 bar/K for a trapped volume of mineral
//! oil), and the weight interpolates the bulk modulus exactly; the liquid's law at a fixed
//! rho / rho_0 is linear in beta_0, so it is exact between the nodes, and what the weight
//! only approximates is the entrained air's and the released gas's part (measured by the
//! unit test below: within 0.05 % of the pressure). With a bulk modulus that does not change
//! with temperature, w = (T - T_k) / dT. d rho / dp is the inverse of the same expression's
//! derivative, so the Jacobian stays consistent with the residual, and p is C1 in rho and
//! continuous in T.
//!
//! One interval located serves both tables: every node's table is laid on the start table's
//! grid in reduced density rho / rho_0 (its densities are the start table's times
//! rho_0(T_k) / rho_0(T_start)), so rho s_k falls at the same grid position x in each, and
//! the blend is the Hermite interpolant of the blended nodes at x: one lookup's arithmetic
//! with twice its loads. The same holds for the lower segment (released gas), whose grid is
//! in ln rho: there every node's grid is the start table's shifted by ln(rho_0(T_k) /
//! rho_0(T_start)), so x = (ln (rho s_0) - c0) / dc in each (one logarithm, as one
//! table's lookup there needs). Where either table's interval is not answered by its
//! interpolant, the two tables' full answers are blended instead.
//!
//! At the start temperature (w = 0, s = 1) the answer is the start table's to the bit: a run
//! at a fixed temperature is the run without this module. The masses are the states, so a
//! temperature change moves the pressures of the chambers through this law (a trapped
//! volume that warms up gains pressure) and needs no restart of the integrator.

use super::eos::{Grid, PressureTable};
use crate::fluid::{DensityState, Fluid};
use std::sync::Arc;

/// Spacing of the node temperatures \[K\].
pub const NODE_SPACING: f64 = 10.0;

/// One node: its temperature's fluid and table.
#[derive(Debug, Clone)]
struct Node {
    index: i32,
    fluid: Fluid,
    table: Arc<PressureTable>,
}

/// The inverse equation of state at the current temperature (see the module docs).
#[derive(Debug, Clone)]
pub struct ThermalEos {
    /// The start temperature T_start \[K\] (node 0).
    start: f64,
    /// c0 and 1 / dc of the start table's upper segment: the grid position of density rho
    /// at temperature T is x = (rho rho_0(T_start) / rho_0(T) - c0) / dc in every node's.
    x0: f64,
    inv_dx: f64,
    /// The same of the lower segment, in ln rho.
    low_x0: f64,
    low_inv_dx: f64,
    /// The nodes built so far, any order.
    nodes: Vec<Node>,
    /// The nodes below and above the current temperature (indices into `nodes`), and the
    /// weight w of the upper one; `upper` is None at a node (w = 0).
    lower: usize,
    upper: Option<usize>,
    weight: f64,
    /// s_k and s_k+1 at the current temperature.
    scale: [f64; 2],
    /// rho_0(T_start) / rho_0(T) at the current temperature (s_0).
    reduce: f64,
}

impl ThermalEos {
    /// The law of `fluid` at its temperature (node 0).
    pub fn new(fluid: &Fluid) -> Self {
        let table = PressureTable::shared(fluid);
        let (x0, inv_dx) = table.upper_grid();
        let (low_x0, low_inv_dx) = table.lower_grid();
        let node = Node {
            index: 0,
            fluid: fluid.clone(),
            table,
        };
        Self {
            start: fluid.temperature,
            x0,
            inv_dx,
            low_x0,
            low_inv_dx,
            nodes: vec![node],
            lower: 0,
            upper: None,
            weight: 0.0,
            scale: [1.0, 1.0],
            reduce: 1.0,
        }
    }

    /// The table at the start temperature.
    pub fn start_table(&self) -> &Arc<PressureTable> {
        &self.nodes[0].table
    }

    /// The node of `index`, built if it is new (`fluid` gives the laws) on the start
    /// table's grid scaled by the node's rho_0.
    fn node(&mut self, fluid: &Fluid, index: i32) -> usize {
        if let Some(i) = self.nodes.iter().position(|n| n.index == index) {
            return i;
        }
        let t = self.start + f64::from(index) * NODE_SPACING;
        // Its laws at t; the starting-guess table of the Newton inversion is `fluid`'s
        // (only a guess: Newton converges from it), not computed again for each node.
        let mut node_fluid = fluid.clone();
        node_fluid.set_temperature(t);
        let start = &self.nodes[0];
        let grid: Grid = start
            .table
            .grid()
            .scaled(node_fluid.rho_0 / start.fluid.rho_0);
        self.nodes.push(Node {
            index,
            table: PressureTable::shared_on_grid(&node_fluid, grid),
            fluid: node_fluid,
        });
        self.nodes.len() - 1
    }

    /// Move to the temperature of `fluid` (already moved by [`Fluid::set_temperature`]).
    pub fn set_temperature(&mut self, fluid: &Fluid) {
        let x = (fluid.temperature - self.start) / NODE_SPACING;
        let k = x.floor();
        let w = x - k;
        let k = k as i32;
        // Within the interval of the last call (a warm-up moves at every evaluation, by
        // some 1e-5 of the node spacing): the same nodes.
        let same = w > 0.0 && self.upper.is_some() && self.nodes[self.lower].index == k;
        if !same {
            self.lower = self.node(fluid, k);
            self.upper = (w > 0.0).then(|| self.node(fluid, k + 1));
        }
        // The weight that interpolates the bulk modulus exactly: the liquid's p(rho) at a
        // fixed rho / rho_0 is linear in beta_0 (p = beta_0 ((rho / rho_0)^K - 1) / K), so
        // the liquid law is then exact between nodes, not only its thermal expansion.
        self.weight = match self.upper {
            Some(u) => {
                let (b0, b1) = (
                    self.nodes[self.lower].fluid.beta_0,
                    self.nodes[u].fluid.beta_0,
                );
                if b1 != b0 {
                    (fluid.beta_0 - b0) / (b1 - b0)
                } else {
                    w
                }
            }
            None => 0.0,
        };
        let scale = |i: usize| self.nodes[i].fluid.rho_0 / fluid.rho_0;
        self.scale = [scale(self.lower), self.upper.map_or(1.0, scale)];
        self.reduce = scale(0);
        if k == 0 && w == 0.0 {
            // Node 0 itself: the start table unscaled (s = 1 exactly).
            self.scale = [1.0, 1.0];
            self.reduce = 1.0;
        }
    }

    /// The pressure at density `rho` and the density state there.
    #[inline(always)]
    pub fn pressure_at_density(&self, rho: f64) -> (f64, DensityState) {
        let lower = &self.nodes[self.lower];
        let Some(upper) = self.upper else {
            if self.scale[0] == 1.0 {
                return lower.table.pressure_at_density(&lower.fluid, rho);
            }
            return Self::scaled(lower, rho, self.scale[0]);
        };
        let upper = &self.nodes[upper];
        // The common case: both tables answer on the interval of rho's grid position.
        let x = (rho * self.reduce - self.x0) * self.inv_dx;
        if let Some((p, dpdx)) = lower.table.blend_upper(&upper.table, self.weight, x) {
            // dp/d rho = dp/dx dx/d rho, x = (rho s_0 - c0) / dc.
            let dpdrho = dpdx * (self.inv_dx * self.reduce);
            if dpdrho > 0.0 {
                return (
                    p,
                    DensityState {
                        rho,
                        drho_dp: 1.0 / dpdrho,
                    },
                );
            }
        }
        self.blend_beyond_upper(lower, upper, rho)
    }

    /// The blend where the upper segment does not answer: the lower segment's one-lookup
    /// blend (released gas, the suction side's chambers), else the full answers' blend.
    #[cold]
    #[inline(never)]
    fn blend_beyond_upper(&self, lower: &Node, upper: &Node, rho: f64) -> (f64, DensityState) {
        let reduced = rho * self.reduce;
        if reduced < self.x0 {
            // x = (ln (rho s_0) - c0) / dc of the lower segment (ln of rho <= 0 is not a
            // number or -inf, which no interval takes).
            let x = (reduced.ln() - self.low_x0) * self.low_inv_dx;
            if let Some((p, dpdx)) = lower.table.blend_lower(&upper.table, self.weight, x) {
                // d rho / dp = rho / (dp/du), dp/du = dp/dx / dc.
                let dpdu = dpdx * self.low_inv_dx;
                if dpdu > 0.0 {
                    return (
                        p,
                        DensityState {
                            rho,
                            drho_dp: rho / dpdu,
                        },
                    );
                }
            }
        }
        self.blend(lower, upper, rho)
    }

    /// The pressure, density and d rho / dp at the density m / V of every chamber, as
    /// [`ThermalEos::pressure_at_density`] gives them (the same operations). Between two
    /// nodes (a warm-up) what does not change from chamber to chamber is taken out of the
    /// loop.
    #[inline(always)]
    pub fn pressures_at_densities(
        &self,
        masses: &[f64],
        volumes: &[f64],
        pressure: &mut [f64],
        rho: &mut [f64],
        drho: &mut [f64],
    ) {
        let Some(upper) = self.upper else {
            let chambers = masses.iter().zip(volumes).zip(pressure.iter_mut());
            for (((m, v), p), (rho, drho)) in chambers.zip(rho.iter_mut().zip(drho.iter_mut())) {
                let d;
                (*p, d) = self.pressure_at_density(m / v);
                (*rho, *drho) = (d.rho, d.drho_dp);
            }
            return;
        };
        self.blended_pressures(upper, masses, volumes, pressure, rho, drho);
    }

    /// [`ThermalEos::pressures_at_densities`] between the nodes `self.lower` and `upper`, out of
    /// line (a run at a fixed temperature does not carry this loop).
    #[inline(never)]
    fn blended_pressures(
        &self,
        upper: usize,
        masses: &[f64],
        volumes: &[f64],
        pressure: &mut [f64],
        rho: &mut [f64],
        drho: &mut [f64],
    ) {
        let (lower, upper) = (&self.nodes[self.lower], &self.nodes[upper]);
        let pair = lower.table.upper_pair(&upper.table);
        let (w, reduce, x0, inv_dx) = (self.weight, self.reduce, self.x0, self.inv_dx);
        let slope = inv_dx * reduce;
        let chambers = masses.iter().zip(volumes).zip(pressure.iter_mut());
        for (((m, v), p), (rho, drho)) in chambers.zip(rho.iter_mut().zip(drho.iter_mut())) {
            let r = m / v;
            let x = (r * reduce - x0) * inv_dx;
            let blended = pair.blend(w, x).and_then(|(q, dpdx)| {
                let dpdrho = dpdx * slope;
                (dpdrho > 0.0).then_some((q, 1.0 / dpdrho))
            });
            (*p, *rho, *drho) = match blended {
                Some((q, d)) => (q, r, d),
                None => {
                    let (q, d) = self.blend_beyond_upper(lower, upper, r);
                    (q, d.rho, d.drho_dp)
                }
            };
        }
    }

    /// Node `node`'s pressure at rho s and the state at rho (d rho / dp = (dp/d rho)^-1 with
    /// dp/d rho = s dp_k / d rho').
    fn scaled(node: &Node, rho: f64, s: f64) -> (f64, DensityState) {
        let (p, d) = node.table.pressure_at_density(&node.fluid, rho * s);
        (
            p,
            DensityState {
                rho,
                drho_dp: d.drho_dp / s,
            },
        )
    }

    /// The blend of both tables' full answers (densities outside the upper segment, the
    /// intervals Newton's method polishes).
    #[cold]
    #[inline(never)]
    fn blend(&self, lower: &Node, upper: &Node, rho: f64) -> (f64, DensityState) {
        let w = self.weight;
        let (pa, da) = lower
            .table
            .pressure_at_density(&lower.fluid, rho * self.scale[0]);
        let (pb, db) = upper
            .table
            .pressure_at_density(&upper.fluid, rho * self.scale[1]);
        let dpdrho = (1.0 - w) * self.scale[0] / da.drho_dp + w * self.scale[1] / db.drho_dp;
        (
            (1.0 - w) * pa + w * pb,
            DensityState {
                rho,
                drho_dp: 1.0 / dpdrho,
            },
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config;

    fn fluid() -> Fluid {
        Fluid::from_config(&config::Fluid::default())
    }

    /// Between two nodes the blended law agrees with the exact inverse of the density law at
    /// that temperature, its one-lookup form with the blend of both tables' full answers,
    /// and at the start temperature it is the start table.
    #[test]
    fn the_blend_follows_the_exact_law_between_nodes() {
        let base = fluid();
        let mut law = ThermalEos::new(&base);
        let exact_start = PressureTable::shared(&base);
        for p in [2e4, 1e5, 1e6, 2e7] {
            let rho = base.density(p).rho;
            let (a, _) = law.pressure_at_density(rho);
            assert_eq!(a, exact_start.pressure_at_density(&base, rho).0);
        }
        let mut worst = 0.0f64;
        let mut worst_gas = 0.0f64;
        for dt in [2.5, 5.0, 7.5, 12.5, -5.0] {
            let mut f = base.clone();
            f.set_temperature(base.temperature + dt);
            law.set_temperature(&f);
            let exact = base.at_temperature(base.temperature + dt);
            for p_bar in [0.5, 1.0, 5.0, 50.0, 200.0, 300.0] {
                let p = p_bar * 1e5;
                let rho = exact.density(p).rho;
                let (q, d) = law.pressure_at_density(rho);
                let error = (q - p).abs();
                // Within 1e-5 of the pressure plus 100 Pa (the chamber pressures' own error
                // is rtol x beta, some 1 kPa).
                assert!(error < 1e-5 * p + 100.0, "dT {dt} p {p_bar} bar: {q}");
                // The one-lookup blend is the blend of both tables' full answers.
                let upper = &law.nodes[law.upper.unwrap()];
                let (full, e) = law.blend(&law.nodes[law.lower], upper, rho);
                assert!(
                    (q - full).abs() <= 1e-12 * p,
                    "dT {dt} p {p_bar} bar: {q} vs {full}"
                );
                // The slopes to the Jacobian's accuracy (eos::SLOPE_ACCURACY is 1e-7): the two
                // forms round differently where the Hermite derivative's terms cancel.
                let slopes = (d.drho_dp / e.drho_dp - 1.0).abs();
                assert!(
                    slopes < 1e-9,
                    "dT {dt} p {p_bar} bar: slopes differ by {slopes:e}"
                );
                let slope = d.drho_dp / exact.density(p).drho_dp;
                assert!(
                    (slope - 1.0).abs() < 1e-3,
                    "dT {dt} p {p_bar} bar: slope {slope}"
                );
                worst = worst.max(error / p);
            }
            // Released gas (the lower segment, in ln rho): the one-lookup blend there against
            // the blend of both tables' full answers and the exact law.
            for p_bar in [0.003, 0.02, 0.1, 0.2] {
                let p = p_bar * 1e5;
                let rho = exact.density(p).rho;
                assert!(
                    rho * law.reduce < law.x0,
                    "{p_bar} bar is on the lower segment"
                );
                let (q, d) = law.pressure_at_density(rho);
                let upper = &law.nodes[law.upper.unwrap()];
                let (full, e) = law.blend(&law.nodes[law.lower], upper, rho);
                let apart = (q - full).abs() / p;
                let slopes = (d.drho_dp / e.drho_dp - 1.0).abs();
                let error = (q - p).abs() / p;
                eprintln!(
                    "dT {dt} p {p_bar} bar: one lookup vs full {apart:.1e}, slopes {slopes:.1e}, \
                     vs the law {error:.1e}"
                );
                assert!(apart <= 1e-12, "dT {dt} p {p_bar} bar: {q} vs {full}");
                assert!(slopes < 1e-9, "dT {dt} p {p_bar} bar: slopes {slopes:e}");
                worst_gas = worst_gas.max(error);
            }
        }
        eprintln!("worst relative pressure error between nodes: {worst:.2e}");
        eprintln!("with released gas: {worst_gas:.2e}");
        // The blend's approximation of the gas's part (the weight interpolates the liquid's
        // bulk modulus exactly, not the gas's p ~ T at a fixed density): within the 0.05 %
        // of the module docs.
        assert!(worst_gas < 5e-4, "released gas: {worst_gas:e}");
        // Each node was built once: 40, 50, 60 and 30 C.
        assert_eq!(law.nodes.len(), 4);
    }
}
