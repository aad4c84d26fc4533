//! Per-revolution statistics of the gas released in the chambers (`fluid.rs`: dissolved
//! gas comes out of solution below its saturation pressure): the largest released-gas
//! (and vapour) volume fraction of any chamber, and the longest shaft-angle span over which
//! one chamber holds released gas.

use crate::fluid::Fluid;
use serde::{Deserialize, Serialize};

/// Accumulates the statistics over the uniform-angle samples of a revolution.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct ReleaseTracker {
    max_fraction: f64,
    /// Samples of the revolution at which each chamber holds released gas.
    samples: Vec<u32>,
}

impl ReleaseTracker {
    /// One sample of the chamber pressures.
    pub fn observe(&mut self, fluid: &Fluid, pressures: &[f64]) {
        self.samples.resize(pressures.len(), 0);
        for (count, &p) in self.samples.iter_mut().zip(pressures) {
            let fraction = fluid.released_gas_fraction(p);
            if fraction > 0.0 {
                *count += 1;
                self.max_fraction = self.max_fraction.max(fraction);
            }
        }
    }

    /// (largest fraction [-], longest span \[rad\]) of the revolution, with `sample_angle` the
    /// shaft angle between samples; starts the next revolution.
    pub fn finish(&mut self, sample_angle: f64) -> (f64, f64) {
        let longest = self.samples.iter().copied().max().unwrap_or(0);
        let result = (self.max_fraction, longest as f64 * sample_angle);
        self.max_fraction = 0.0;
        self.samples.iter_mut().for_each(|c| *c = 0);
        result
    }
}
