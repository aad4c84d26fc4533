//! Gear micromotion (thesis III.2.5, Figure 8, Eq. 85-86): from the revolution-averaged
//! radial load of each gear to the journal centres, and from them to the gear-centre
//! offsets that the hydraulic network applies to the tip gaps.
//!
//! Decisions:
//!
//! * Each gear runs in two identical plain journal bearings (front and rear plate), each
//!   carrying half of the gear's net radial force; the force the journal puts on the film is
//!   the gear's net radial force (the bearing's reaction on the gear is its opposite), so the
//!   bearing load direction is the direction of that force (Eq. 70-71).
//! * G turns clockwise, N counter-clockwise (`geometry::tables`); the journal speed is the
//!   shaft speed; the film viscosity is the fluid's at the drain pressure (the bearings are
//!   fed by the drain).
//! * The gear centre is displaced from its bore centre by the journal centre's offset in its
//!   bearing (the gear, its journals and the housing bores are coaxial when centred). The
//!   offsets change the local tip gaps only (`Network::tip_gap`); the mesh geometry (chamber
//!   volumes, mesh orifices, load coefficients) is kept from the centred tables: a
//!   documented simplification, the offsets (tens of um) being small against the module.
//! * Loop (`PumpModel::converge_micromotion`): steady state -> mean loads -> operating points
//!   -> offsets, until the centres move less than [`CENTRE_TOLERANCE`] or
//!   [`MAX_ITERATIONS`] updates were made.
//! * In a running co-simulation the offsets follow the target of the last revolution's mean
//!   loads with a first-order lag whose time constant is one revolution ([`lagged`]).
//!
//! | name | unit | default | description |
//! |---|---|---|---|
//! | [`CENTRE_TOLERANCE`] | m | 0.1e-6 | convergence: largest centre move of an iteration |
//! | [`MAX_ITERATIONS`] | - | 10 | largest number of centre updates |
//! | [`BEARINGS_PER_GEAR`] | - | 2 | identical bearings sharing a gear's load |

use super::bearing::{
    BearingError, BearingLoad, BearingOperatingPoint, BearingTable, JournalBearing, Rotation,
};
use crate::config::PumpDefinition;
use crate::geometry::Gear;
use serde::{Deserialize, Serialize};
use std::sync::{Arc, Mutex};

/// Convergence tolerance of the micromotion loop: largest move of a gear centre \[m\].
pub const CENTRE_TOLERANCE: f64 = 0.1e-6;
/// Largest number of centre updates of the micromotion loop.
pub const MAX_ITERATIONS: u32 = 10;
/// Identical journal bearings per gear; each carries 1 / this of the gear's radial load.
pub const BEARINGS_PER_GEAR: f64 = 2.0;

/// How the gear centres are placed.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MicromotionMode {
    /// Gear centres at the bore centres (the tables' geometry); bearing operating points are
    /// reported but do not act on the gaps.
    #[default]
    FixedCentres,
    /// Gear centres at the bearings' journal centres under the revolution-averaged loads
    /// (closed loop of thesis Figure 8).
    Converged,
}

/// The bearings of one gear under a mean load.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BearingReport {
    /// Load on each of the two bearings \[N\].
    pub load: f64,
    /// Direction of the load from +x towards +y \[rad\].
    pub load_angle: f64,
    pub sommerfeld: f64,
    pub eccentricity_ratio: f64,
    /// Attitude angle \[rad\].
    pub attitude_angle: f64,
    /// Minimum film thickness \[m\].
    pub min_film_thickness: f64,
    /// Journal (= gear) centre relative to the bearing centre \[m\], Eq. 85-86.
    pub centre: [f64; 2],
}

impl BearingReport {
    fn new(load: &BearingLoad, op: &BearingOperatingPoint) -> Self {
        Self {
            load: load.magnitude,
            load_angle: load.direction,
            sommerfeld: op.sommerfeld,
            eccentricity_ratio: op.eccentricity_ratio,
            attitude_angle: op.attitude_angle,
            min_film_thickness: op.min_film_thickness,
            centre: [op.centre_x, op.centre_y],
        }
    }
}

/// The journal bearings of the pump and their dimensionless table.
#[derive(Debug, Clone)]
pub struct Bearings {
    pub bearing: JournalBearing,
    pub table: Arc<BearingTable>,
}

/// The bearing table of an L/D, once per process and shared: from the on-disk cache of
/// `bearing_cache`, or built there (0.5-0.8 s) and stored for the next process.
pub fn shared_table(l_over_d: f64) -> Result<Arc<BearingTable>, BearingError> {
    let key = l_over_d.to_bits();
    let lock = || SHARED_TABLES.lock().unwrap_or_else(|e| e.into_inner());
    if let Some((_, t)) = lock().iter().find(|(k, _)| *k == key) {
        return Ok(t.clone());
    }
    let table = Arc::new(super::bearing_cache::load_or_build(l_over_d)?);
    lock().push((key, table.clone()));
    Ok(table)
}

/// The bearing tables of the process, by the bits of their L/D.
static SHARED_TABLES: Mutex<Vec<(u64, Arc<BearingTable>)>> = Mutex::new(Vec::new());

/// Drop the process's bearing tables (the FMU library calls it when it is unloaded).
pub fn release_shared_tables() {
    if let Ok(mut cache) = SHARED_TABLES.try_lock() {
        drop(std::mem::take(&mut *cache));
    }
}

impl Bearings {
    /// The bearings of the pump definition file.
    pub fn from_pump(pump: &PumpDefinition) -> Result<Self, BearingError> {
        let bearing = JournalBearing::from_config(&pump.bearings);
        bearing.validate()?;
        Ok(Self {
            bearing,
            table: shared_table(bearing.l_over_d())?,
        })
    }

    /// Operating point of the bearings of `gear` under its net radial force `force` \[N\]
    /// at shaft speed `omega` [rad/s] and film viscosity `viscosity` [Pa s].
    pub fn operating_point(
        &self,
        gear: Gear,
        force: [f64; 2],
        omega: f64,
        viscosity: f64,
    ) -> Result<BearingReport, BearingError> {
        let load = bearing_load(gear, force, omega, viscosity);
        let op = self.table.operating_point(&self.bearing, &load)?;
        Ok(BearingReport::new(&load, &op))
    }
}

/// The load on each of the two bearings of `gear` (half its net radial force `force` [N])
/// at shaft speed `omega` [rad/s] and film viscosity `viscosity` [Pa s].
fn bearing_load(gear: Gear, force: [f64; 2], omega: f64, viscosity: f64) -> BearingLoad {
    BearingLoad {
        direction: force[1].atan2(force[0]),
        ..friction_load(gear, force, omega, viscosity)
    }
}

/// [`bearing_load`] without the direction of the load (left at 0), which the friction torque
/// does not depend on (the bearing is axisymmetric): no atan2 per evaluation of the loads.
fn friction_load(gear: Gear, force: [f64; 2], omega: f64, viscosity: f64) -> BearingLoad {
    BearingLoad {
        magnitude: force[0].hypot(force[1]) / BEARINGS_PER_GEAR,
        direction: 0.0,
        speed: omega,
        rotation: match gear {
            Gear::Drive => Rotation::Clockwise,
            Gear::Driven => Rotation::CounterClockwise,
        },
        viscosity,
    }
}

impl Bearings {
    /// Friction torque of the two bearings of a gear [N m] under its net radial force
    /// `force` \[N\] at journal speed `omega` [rad/s] (>= 0; 0 gives 0) and film viscosity
    /// `viscosity` [Pa s] (`BearingTable::friction_torque`, each bearing carrying half the
    /// force). NaN for invalid inputs (non-finite force), which the model reports.
    pub fn friction_torque(&self, gear: Gear, force: [f64; 2], omega: f64, viscosity: f64) -> f64 {
        if omega == 0.0 {
            return 0.0;
        }
        let load = friction_load(gear, force, omega, viscosity);
        match self.table.friction_torque(&self.bearing, &load) {
            Ok(f) => BEARINGS_PER_GEAR * f.torque,
            Err(_) => f64::NAN,
        }
    }
}

/// Largest distance between two sets of gear-centre offsets \[m\].
pub fn largest_move(a: &[[f64; 2]; 2], b: &[[f64; 2]; 2]) -> f64 {
    (0..2)
        .map(|g| (a[g][0] - b[g][0]).hypot(a[g][1] - b[g][1]))
        .fold(0.0, f64::max)
}

/// One step of a first-order lag with time constant `tau` over `dt` towards `target`:
/// x + (1 - exp(-dt / tau)) (target - x), exact for a target held over the step.
pub fn lagged(current: [[f64; 2]; 2], target: [[f64; 2]; 2], dt: f64, tau: f64) -> [[f64; 2]; 2] {
    let w = if tau > 0.0 {
        1.0 - (-dt / tau).exp()
    } else {
        1.0
    };
    let mut out = current;
    for g in 0..2 {
        for i in 0..2 {
            out[g][i] += w * (target[g][i] - current[g][i]);
        }
    }
    out
}

/// What the micromotion loop did.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MicromotionReport {
    /// Centre updates made (each followed by a run to periodic steady state).
    pub iterations: u32,
    /// Whether the last computed move was below [`CENTRE_TOLERANCE`].
    pub converged: bool,
    /// The last computed move \[m\].
    pub last_move: f64,
    /// Final gear-centre offsets \[m\] (G, N).
    pub centre_offsets: [[f64; 2]; 2],
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lag_of_one_time_constant_covers_63_percent() {
        let x = lagged([[0.0; 2]; 2], [[1.0, -2.0], [0.0, 3.0]], 1.0, 1.0);
        let w = 1.0 - (-1.0f64).exp();
        assert!((x[0][0] - w).abs() < 1e-15 && (x[1][1] - 3.0 * w).abs() < 1e-15);
        assert_eq!(largest_move(&x, &x), 0.0);
    }
}
