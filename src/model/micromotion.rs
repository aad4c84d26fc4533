//! The micromotion iteration (thesis Figure 8) on the running model: gear centres placed by
//! the journal bearings under the revolution-averaged loads (`mechanics::micromotion` holds
//! the bearing side, which knows nothing of the model).

use super::{lock, ModelError, PumpModel};
use crate::mechanics::micromotion::{
    largest_move, MicromotionMode, MicromotionReport, CENTRE_TOLERANCE, MAX_ITERATIONS,
};
use std::f64::consts::TAU;
use std::sync::Arc;

impl PumpModel {
    /// Present gear-centre offsets from the bore centres [m] (G, N).
    pub fn centre_offsets(&self) -> [[f64; 2]; 2] {
        self.network.centre_offsets
    }

    /// Install new gear-centre offsets in the network (no restart).
    pub(super) fn install_offsets(&mut self, offsets: [[f64; 2]; 2]) {
        if offsets == self.network.centre_offsets {
            return;
        }
        let mut network = (*self.network).clone();
        network.centre_offsets = offsets;
        self.network = Arc::new(network);
        let mut s = lock(&self.shared);
        s.network = self.network.clone();
        s.linearised_at = None;
        s.volumes_phi = None;
        s.output_volumes_phi = None;
    }

    /// Displace the gear centres from their bore centres by `offsets` [m] (G, N), which
    /// changes the local tip gaps from now on. Offsets beyond the bearings' radial clearance
    /// are refused. A change is a discontinuity of the right-hand side: the integrator is
    /// restarted from the current state.
    pub fn set_centre_offsets(&mut self, offsets: [[f64; 2]; 2]) -> Result<(), ModelError> {
        let c = self.bearings.bearing.radial_clearance;
        for e in offsets.iter() {
            let r = e[0].hypot(e[1]);
            if !(r.is_finite() && r <= c) {
                return Err(ModelError::InvalidParameter {
                    name: "centre_offsets",
                    value: r,
                    allowed: "gear-centre offset within the bearings' radial clearance",
                });
            }
        }
        if offsets == self.network.centre_offsets {
            return Ok(());
        }
        self.install_offsets(offsets);
        let t = self.time();
        self.integrator.solution_into(&mut self.y);
        lock(&self.shared).evaluate(&self.y, t, &mut self.dy);
        self.integrator.restart(&self.y, &self.dy)?;
        Ok(())
    }

    /// Target offsets of the last completed revolution: the journal centres under its mean
    /// loads, or an error when a bearing cannot carry its load.
    pub(super) fn target_offsets(&self) -> Result<Option<[[f64; 2]; 2]>, ModelError> {
        let Some(rev) = self.last.as_ref() else {
            return Ok(None);
        };
        let omega = TAU / rev.duration;
        let viscosity = self.network.fluid.viscosity(self.network.drain_pressure);
        let centre = |gear, name, force| {
            self.bearings
                .operating_point(gear, force, omega, viscosity)
                .map(|b| b.centre)
                .map_err(|source| ModelError::GearBearing { gear: name, source })
        };
        Ok(Some([
            centre(crate::geometry::Gear::Drive, "G", rev.loads.drive.force)?,
            centre(crate::geometry::Gear::Driven, "N", rev.loads.driven.force)?,
        ]))
    }

    /// The micromotion loop (thesis Figure 8): run to periodic steady state, place the gear
    /// centres at the journal centres under the revolution-averaged loads, and repeat until
    /// the centres move less than 0.1 um ([`CENTRE_TOLERANCE`]) or [`MAX_ITERATIONS`]
    /// updates were made. Afterwards, with [`MicromotionMode::Converged`], the centres follow
    /// the mean loads of each revolution with a lag of one revolution (see [`PumpModel::step_to`]).
    pub fn converge_micromotion(
        &mut self,
        max_revolutions: u64,
        tolerance: f64,
    ) -> Result<MicromotionReport, ModelError> {
        self.follow_loads = false;
        let mut iterations = 0;
        let (last_move, converged) = loop {
            self.run_to_periodic_steady_state(max_revolutions, tolerance)?;
            let target = self
                .target_offsets()?
                .ok_or(ModelError::State("no revolution was completed".into()))?;
            let moved = largest_move(&target, &self.network.centre_offsets);
            if moved < CENTRE_TOLERANCE {
                break (moved, true);
            }
            if iterations == MAX_ITERATIONS {
                break (moved, false);
            }
            self.set_centre_offsets(target)?;
            iterations += 1;
        };
        self.follow_loads = self.parameters.micromotion == MicromotionMode::Converged;
        Ok(MicromotionReport {
            iterations,
            converged,
            last_move,
            centre_offsets: self.network.centre_offsets,
        })
    }

    /// The micromotion loop for a co-simulation's initialisation: converge at the present
    /// inputs (as [`PumpModel::converge_micromotion`], on a saved copy of the state), then go
    /// back to the present time and state with the converged gear centres installed. The
    /// model's time does not advance; the loop costs its revolutions in wall time.
    pub fn initialise_micromotion(
        &mut self,
        max_revolutions: u64,
        tolerance: f64,
    ) -> Result<MicromotionReport, ModelError> {
        let saved = self.save_state();
        let result = self.converge_micromotion(max_revolutions, tolerance);
        self.restore_state(&saved)?;
        let report = result?;
        self.set_centre_offsets(report.centre_offsets)?;
        self.follow_loads = self.parameters.micromotion == MicromotionMode::Converged;
        Ok(report)
    }
}
