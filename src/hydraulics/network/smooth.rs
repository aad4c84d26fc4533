//! The smoothed tables the right-hand side reads: monotone C1 cubics through the samples.
#![forbid(unsafe_code)]

use crate::geometry::{ChamberTables, OrificeTable, PeriodicTable};

/// A table of the right-hand side, interpolated by the monotone C1 cubic through its
/// samples ([`PeriodicTable::monotone_slopes`]), packed as (value, slope x dphi) per sample
/// for the lookup.
///
/// Why not linear interpolation: its slope jumps at every sample, and a chamber open to a
/// port follows the opening area quasi-statically (its pressure difference goes with
/// 1 / A^2), so every sample was a small front the error control had to resolve: measured
/// on the reference pump at rtol 1e-7, the steps were spread evenly over the shaft angle
/// at about 5 us and grew with the number of samples (6518 / 8572 / 13079 steps per
/// revolution at 0.5 / 0.25 / 0.125 deg).
#[derive(Debug, Clone, PartialEq)]
pub struct SmoothTable {
    nodes: Vec<[f64; 2]>,
}

impl SmoothTable {
    pub fn new(table: &PeriodicTable, dphi: f64) -> Self {
        let slopes = table.monotone_slopes(dphi);
        Self {
            nodes: table
                .values
                .iter()
                .zip(&slopes.values)
                .map(|(&v, &m)| [v, m * dphi])
                .collect(),
        }
    }

    /// The (value, slope x dphi) pairs per sample, for consumers that lay the table out
    /// their own way (the load evaluation) and evaluate [`SmoothTable::at`]'s cubic.
    pub fn nodes(&self) -> &[[f64; 2]] {
        &self.nodes
    }

    /// The interpolant at the located angle; exactly zero between two zero samples.
    #[inline]
    pub fn at(&self, (i, j, t): (usize, usize, f64)) -> f64 {
        let [y0, m0] = self.nodes[i];
        let [y1, m1] = self.nodes[j];
        if y0 == y1 && m0 == 0.0 && m1 == 0.0 {
            return y0;
        }
        let t2 = t * t;
        let t3 = t2 * t;
        let h01 = 3.0 * t2 - 2.0 * t3;
        y0 + h01 * (y1 - y0) + (t3 - 2.0 * t2 + t) * m0 + (t3 - t2) * m1
    }
}

/// Area and hydraulic diameter of one orifice source, smoothed.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct SmoothOrifice {
    pub(super) area: SmoothTable,
    pub(super) hydraulic_diameter: SmoothTable,
}

/// The tip tables of one gear's leading tooth, smoothed.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct SmoothTip {
    pub(super) gap: SmoothTable,
    pub(super) sealing_length: SmoothTable,
}

impl SmoothOrifice {
    pub(super) fn new(table: &OrificeTable, dphi: f64) -> Self {
        Self {
            area: SmoothTable::new(&table.area, dphi),
            hydraulic_diameter: SmoothTable::new(&table.hydraulic_diameter, dphi),
        }
    }
}

impl SmoothTip {
    pub(super) fn new(chamber: &ChamberTables, dphi: f64) -> Self {
        Self {
            gap: SmoothTable::new(&chamber.tip_gap, dphi),
            sealing_length: SmoothTable::new(&chamber.tip_sealing_length, dphi),
        }
    }
}
